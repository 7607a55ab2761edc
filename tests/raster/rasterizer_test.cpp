// Rasterizer behaviour against independent truth: exact coverage rules, analytic
// perspective-correct interpolation, clipping, depth order, culling and determinism.
#include <glint/io.h>
#include <glint/raster.h>
#include <glint/shapes.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace glint {
namespace {

Material emissive(glm::vec3 c) {
  Material m;
  m.ambient = glm::vec4(0, 0, 0, 1);
  m.diffuse = glm::vec4(0, 0, 0, 1);
  m.emission = glm::vec4(c, 1);
  return m;
}

// A camera whose world x/y are OpenGL window coordinates in pixels (y up), looking down -z.
Scene pixelScene(int w, int h) {
  Scene s;
  s.image.width = w;
  s.image.height = h;
  s.camera.projection = Projection::Orthographic;
  s.camera.left = 0;
  s.camera.right = float(w);
  s.camera.bottom = 0;
  s.camera.top = float(h);
  s.camera.near = 0.5f;
  s.camera.far = 10.0f;
  s.camera.eye = {0, 0, 1};
  s.camera.center = {0, 0, 0};
  s.lightModel.ambient = glm::vec4(0, 0, 0, 1);
  return s;
}

void addTriangles(Scene& s, std::vector<glm::vec3> pts, Material m, Shading shading = Shading::Flat) {
  auto mesh = std::make_shared<Mesh>();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    mesh->positions.push_back(pts[i]);
    mesh->normals.push_back({0, 0, 1});
    mesh->indices.push_back(std::uint32_t(i));
  }
  Object o;
  o.mesh = mesh;
  o.material = m;
  o.shading = shading;
  s.objects.push_back(o);
}

// Pixel (x, row) of an image; row 0 is the top.
const std::uint8_t* px(const Image& img, int x, int row) { return img.pixel(x, row); }

int coveredCount(const Image& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += px(img, x, y)[0] > 0 || px(img, x, y)[1] > 0 || px(img, x, y)[2] > 0;
  return n;
}

TEST(RasterFillRule, AxisAlignedSquareCoversPixelCentresInside) {
  // A square from (2,2) to (6,6) covers pixels whose centres (x+0.5) lie inside: x = 2..5, GL rows 2..5.
  Scene s = pixelScene(10, 10);
  addTriangles(s, {{2, 2, 0}, {6, 2, 0}, {6, 6, 0}, {2, 2, 0}, {6, 6, 0}, {2, 6, 0}}, emissive({1, 1, 1}));
  Image img = rasterize(s);
  EXPECT_EQ(coveredCount(img), 16);
  for (int glY = 2; glY <= 5; ++glY)
    for (int x = 2; x <= 5; ++x) EXPECT_EQ(px(img, x, 9 - glY)[0], 255) << x << "," << glY;
}

TEST(RasterFillRule, EdgeThroughPixelCentresIsOwnedByExactlyOneTriangle) {
  // Two triangles sharing a diagonal that passes exactly through pixel centres (k+0.5, k+0.5), and
  // a fan of triangles around a centre point with edges at awkward slopes: every pixel of the union
  // is covered by exactly one triangle (no cracks, no double hits).
  std::vector<std::vector<glm::vec3>> sets;
  sets.push_back({{0.5f, 0.5f, 0}, {12.5f, 0.5f, 0}, {12.5f, 12.5f, 0}, {0.5f, 0.5f, 0}, {12.5f, 12.5f, 0}, {0.5f, 12.5f, 0}});
  std::vector<glm::vec3> fan;
  const glm::vec3 c(16.25f, 15.75f, 0);
  const int n = 13;
  for (int i = 0; i < n; ++i) {
    float a0 = 6.2831853f * float(i) / n, a1 = 6.2831853f * float(i + 1) / n;
    glm::vec3 p0 = c + glm::vec3(std::cos(a0), std::sin(a0), 0) * 13.3f;
    glm::vec3 p1 = c + glm::vec3(std::cos(a1), std::sin(a1), 0) * 13.3f;
    if (i == n - 1) p1 = c + glm::vec3(13.3f, 0, 0);
    fan.insert(fan.end(), {c, p0, p1});
  }
  sets.push_back(fan);
  for (const auto& pts : sets) {
    const int w = 33, h = 32;
    std::vector<int> hits(std::size_t(w * h), 0);
    for (std::size_t t = 0; t < pts.size(); t += 3) {
      Scene s = pixelScene(w, h);
      addTriangles(s, {pts[t], pts[t + 1], pts[t + 2]}, emissive({1, 1, 1}));
      Image img = rasterize(s);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) hits[std::size_t(y * w + x)] += px(img, x, y)[0] == 255;
    }
    Scene all = pixelScene(w, h);
    addTriangles(all, pts, emissive({1, 1, 1}));
    Image img = rasterize(all);
    int covered = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        int hit = hits[std::size_t(y * w + x)];
        EXPECT_LE(hit, 1) << "pixel " << x << "," << y << " is hit twice";
        EXPECT_EQ(hit == 1, px(img, x, y)[0] == 255) << "pixel " << x << "," << y;
        covered += hit;
      }
    EXPECT_GT(covered, 100);
  }
}

TEST(RasterFillRule, DiagonalBelongsToTheTriangleWhoseLeftEdgeItIs) {
  // Square split along the diagonal (0.5,0.5)-(12.5,12.5) in GL window space; which triangle owns
  // the pixel centres on the diagonal is checked by colour.
  Scene s = pixelScene(14, 14);
  addTriangles(s, {{0.5f, 0.5f, 0}, {12.5f, 0.5f, 0}, {12.5f, 12.5f, 0}}, emissive({1, 0, 0}));  // lower-right
  addTriangles(s, {{0.5f, 0.5f, 0}, {12.5f, 12.5f, 0}, {0.5f, 12.5f, 0}}, emissive({0, 1, 0}));  // upper-left
  Image img = rasterize(s);
  // Pixel k (GL row k) has centre (k+0.5, k+0.5) on the diagonal. In image space (y down) the
  // diagonal runs from bottom-left to top-right; for the lower-right (red) triangle it is a left
  // edge, so under the left-edge rule red owns those centres.
  for (int k = 1; k < 12; ++k) {
    const std::uint8_t* p = px(img, k, 13 - k);
    EXPECT_EQ(p[0], 255) << k;
    EXPECT_EQ(p[1], 0) << k;
  }
}

TEST(RasterFillRule, HorizontalEdgesOwnTheirCentresOnlyWithTheInteriorAbove) {
  // A square whose horizontal edges pass through pixel centres: bottom edge y = 2.5, top edge
  // y = 8.5 (GL window space, y up), vertical edges between centres. With OpenGL's convention as
  // Mesa applies it, the bottom edge (interior at larger y) owns row 2 and the top edge does not
  // own row 8: rows 2..7 are covered.
  Scene s = pixelScene(12, 12);
  addTriangles(s, {{2, 2.5f, 0}, {9, 2.5f, 0}, {9, 8.5f, 0}, {2, 2.5f, 0}, {9, 8.5f, 0}, {2, 8.5f, 0}}, emissive({1, 1, 1}));
  Image img = rasterize(s);
  for (int glY = 0; glY < 12; ++glY)
    EXPECT_EQ(px(img, 5, 11 - glY)[0], (glY >= 2 && glY <= 7) ? 255 : 0) << "GL row " << glY;
}

TEST(RasterFlat, ProvokingVertexIsTheLastVertex) {
  // One triangle, three different normals; directional light (0,0,1), diffuse 1, no ambient:
  // the lit colour of a vertex is its unit normal's z. Flat shading uses the last vertex: z = 0.9.
  Scene s = pixelScene(16, 16);
  Light l;
  l.position = {0, 0, 1, 0};
  l.specular = glm::vec4(0, 0, 0, 1);
  s.lights.push_back(l);
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{1, 1, 0}, {15, 1, 0}, {8, 15, 0}};
  auto unitWithZ = [](float z) { return glm::vec3(std::sqrt(1 - z * z), 0, z); };
  mesh->normals = {unitWithZ(0.2f), unitWithZ(0.5f), unitWithZ(0.9f)};
  mesh->indices = {0, 1, 2};
  Object o;
  o.mesh = mesh;
  o.material.ambient = glm::vec4(0, 0, 0, 1);
  o.material.diffuse = glm::vec4(1, 1, 1, 1);
  o.shading = Shading::Flat;
  s.objects.push_back(o);
  Image img = rasterize(s);
  // 0.9 * 255 + 0.5 = 230
  EXPECT_EQ(px(img, 8, 8)[0], 230);
  EXPECT_EQ(px(img, 3, 13)[1], 230);
  EXPECT_EQ(px(img, 13, 13)[2], 230);
}

TEST(RasterGouraud, PerspectiveCorrectInterpolationMatchesRayHit) {
  // A triangle receding in depth, lit so that vertex colours are 1, 1/sqrt(2) and 1/sqrt(5).
  // Perspective-correct interpolation equals interpolation with the object-space barycentrics of
  // the point the pixel's ray hits (computed here by ray-plane intersection).
  const int W = 128, H = 128;
  Scene s;
  s.image.width = W;
  s.image.height = H;
  s.camera.eye = {0, 0, 3};
  s.camera.center = {0, 0, 0};
  s.camera.fovy = 60;
  s.lightModel.ambient = glm::vec4(0, 0, 0, 1);
  Light l;
  l.position = {0, 0, 1, 0};
  l.specular = glm::vec4(0, 0, 0, 1);
  s.lights.push_back(l);
  const glm::vec3 A(-2, -1, 0), B(2, -1, -6), C(0, 2, -3);
  const float cA = 1.0f, cB = 1.0f / std::sqrt(2.0f), cC = 1.0f / std::sqrt(5.0f);
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {A, B, C};
  mesh->normals = {{0, 0, 1}, {1, 0, 1}, {0, 2, 1}};
  mesh->indices = {0, 1, 2};
  Object o;
  o.mesh = mesh;
  o.material.ambient = glm::vec4(0, 0, 0, 1);
  o.material.diffuse = glm::vec4(1, 1, 1, 1);
  o.shading = Shading::Gouraud;
  s.objects.push_back(o);
  Image img = rasterize(s);

  const double t = std::tan(30.0 * 3.14159265358979 / 180.0);
  const glm::dvec3 eye(0, 0, 3), a(A), b(B), c(C);
  const glm::dvec3 nrm = glm::cross(b - a, c - a);
  int checked = 0, discriminating = 0;
  for (int row = 2; row < H; row += 5)
    for (int x = 2; x < W; x += 5) {
      double ndcX = (x + 0.5) / (W / 2.0) - 1.0, ndcY = 1.0 - (row + 0.5) / (H / 2.0);
      glm::dvec3 d(ndcX * t, ndcY * t, -1.0);
      double tt = glm::dot(a - eye, nrm) / glm::dot(d, nrm);
      glm::dvec3 p = eye + tt * d;
      // Barycentrics of p.
      double area = glm::dot(glm::cross(b - a, c - a), nrm);
      double la = glm::dot(glm::cross(c - b, p - b), nrm) / area;
      double lb = glm::dot(glm::cross(a - c, p - c), nrm) / area;
      double lc = 1.0 - la - lb;
      if (la < 0.03 || lb < 0.03 || lc < 0.03) continue;
      double expected = la * cA + lb * cB + lc * cC;
      EXPECT_NEAR(px(img, x, row)[0], expected * 255.0, 1.0) << x << "," << row;
      ++checked;
      // The same point's screen-space (affine) barycentrics differ: the test can tell them apart.
      auto project = [&](glm::dvec3 q) {
        glm::dvec3 e = q - eye;
        return glm::dvec2(e.x / (-e.z * t), e.y / (-e.z * t));
      };
      glm::dvec2 sa = project(a), sb = project(b), sc = project(c), sp(ndcX, ndcY);
      auto cross2 = [](glm::dvec2 u, glm::dvec2 v) { return u.x * v.y - u.y * v.x; };
      double sArea = cross2(sb - sa, sc - sa);
      double sla = cross2(sc - sb, sp - sb) / sArea, slb = cross2(sa - sc, sp - sc) / sArea;
      double affine = sla * cA + slb * cB + (1 - sla - slb) * cC;
      discriminating += std::abs(affine - expected) * 255.0 > 3.0;
    }
  EXPECT_GT(checked, 40);
  EXPECT_GT(discriminating, 10);
}

TEST(RasterClip, QuadCrossingTheNearPlaneMatchesThePreClippedQuad) {
  // A floor that extends behind the eye renders like the same floor cut at the near plane.
  auto floorScene = [](float zNear) {
    Scene s;
    s.image.width = 96;
    s.image.height = 64;
    s.camera.eye = {0, 0, 5};
    s.camera.center = {0, 0, 0};
    s.camera.near = 0.5f;
    auto mesh = std::make_shared<Mesh>();
    mesh->positions = {{-20, -1, zNear}, {20, -1, zNear}, {20, -1, -40}, {-20, -1, -40}};
    mesh->normals.assign(4, {0, 1, 0});
    mesh->indices = {0, 1, 2, 0, 2, 3};
    Object o;
    o.mesh = mesh;
    o.material = emissive({0.2f, 0.6f, 1.0f});
    s.objects.push_back(o);
    return s;
  };
  Image crossing = rasterize(floorScene(30.0f));  // far behind the eye at z = 5
  Image cut = rasterize(floorScene(4.5f));        // exactly on the near plane (eye z 5 - near 0.5)
  ASSERT_EQ(crossing.rgba.size(), cut.rgba.size());
  int differ = 0;
  for (std::size_t i = 0; i < crossing.rgba.size(); ++i) differ += crossing.rgba[i] != cut.rgba[i];
  EXPECT_EQ(differ, 0);
  // The bottom row is floor, the top row is background.
  EXPECT_EQ(px(crossing, 48, 63)[2], 255);
  EXPECT_EQ(px(crossing, 48, 0)[2], 0);
  // Without near-plane clipping the part behind the eye would project upside down: the top half
  // must stay empty.
  for (int row = 0; row < 30; ++row) EXPECT_EQ(px(crossing, 10, row)[2], 0) << row;
}

TEST(RasterClip, TriangleClippedAtTheSidesKeepsItsInterior) {
  // A triangle much larger than the view (clipped against left, right, top, bottom) fills it.
  Scene s = pixelScene(20, 20);
  addTriangles(s, {{-1000, -1000, 0}, {3000, -1000, 0}, {-1000, 3000, 0}}, emissive({1, 1, 1}));
  EXPECT_EQ(coveredCount(rasterize(s)), 400);
}

TEST(RasterDepth, NearerWinsAndEqualDepthKeepsTheFirst) {
  Scene s = pixelScene(8, 8);
  addTriangles(s, {{0, 0, -2}, {8, 0, -2}, {0, 8, -2}}, emissive({1, 0, 0}));     // farther (eye z 1)
  addTriangles(s, {{0, 0, -1}, {8, 0, -1}, {0, 8, -1}}, emissive({0, 1, 0}));     // nearer, drawn second
  addTriangles(s, {{0, 0, -1}, {8, 0, -1}, {0, 8, -1}}, emissive({0, 0, 1}));     // same depth, drawn third
  Image img = rasterize(s);
  EXPECT_EQ(px(img, 1, 6)[0], 0);
  EXPECT_EQ(px(img, 1, 6)[1], 255);
  EXPECT_EQ(px(img, 1, 6)[2], 0);
}

TEST(RasterCull, BackAndFrontCullingAndTwoSidedMaterial) {
  // A counter-clockwise (front) and a clockwise (back) triangle in GL window space.
  auto make = [](Cull cull, bool twoSide) {
    Scene s = pixelScene(20, 10);
    s.render.cull = cull;
    s.lightModel.twoSide = twoSide;
    auto mesh = std::make_shared<Mesh>();
    mesh->positions = {{1, 1, 0}, {9, 1, 0}, {5, 9, 0}, {11, 1, 0}, {15, 9, 0}, {19, 1, 0}};
    mesh->normals.assign(6, {0, 0, 1});
    mesh->indices = {0, 1, 2, 3, 4, 5};
    Object o;
    o.mesh = mesh;
    o.material = emissive({1, 0, 0});
    o.backMaterial = emissive({0, 1, 0});
    o.shading = Shading::Flat;
    s.objects.push_back(o);
    return rasterize(s);
  };
  Image none = make(Cull::None, false), back = make(Cull::Back, false), front = make(Cull::Front, false);
  Image two = make(Cull::None, true);
  const int frontX = 5, backX = 15, row = 5;
  EXPECT_EQ(px(none, frontX, row)[0], 255);
  EXPECT_EQ(px(none, backX, row)[0], 255);  // one-sided: back faces use the front material
  EXPECT_EQ(px(back, frontX, row)[0], 255);
  EXPECT_EQ(px(back, backX, row)[0], 0);
  EXPECT_EQ(px(front, frontX, row)[0], 0);
  EXPECT_EQ(px(front, backX, row)[0], 255);
  EXPECT_EQ(px(two, frontX, row)[0], 255);
  EXPECT_EQ(px(two, backX, row)[1], 255);  // two-sided: the back material
  EXPECT_EQ(px(two, backX, row)[0], 0);
}

TEST(RasterTwoSided, BackFaceNormalIsNegated) {
  // A clockwise triangle whose normal points at the light (0,0,1). One-sided: lit (n.L = 1).
  // Two-sided: the back face uses -n, so n.L = -1 and only ambient remains (here none).
  auto make = [](bool twoSide) {
    Scene s = pixelScene(10, 10);
    s.lightModel.twoSide = twoSide;
    Light l;
    l.position = {0, 0, 1, 0};
    s.lights.push_back(l);
    auto mesh = std::make_shared<Mesh>();
    mesh->positions = {{1, 1, 0}, {5, 9, 0}, {9, 1, 0}};
    mesh->normals.assign(3, {0, 0, 1});
    mesh->indices = {0, 1, 2};
    Object o;
    o.mesh = mesh;
    o.material.ambient = glm::vec4(0, 0, 0, 1);
    o.material.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 1);
    s.objects.push_back(o);
    return rasterize(s);
  };
  EXPECT_EQ(px(make(false), 5, 5)[0], 128);  // 0.5 * 255 + 0.5 = 128
  EXPECT_EQ(px(make(true), 5, 5)[0], 0);
}

TEST(RasterPhong, AgreesWithGouraudOnAFineSphere) {
  Scene s;
  s.image.width = 200;
  s.image.height = 200;
  s.camera.eye = {0, 0, 3.2f};
  Light l;
  l.position = {1, 1, 1, 0};
  s.lights.push_back(l);
  Object o;
  o.mesh = std::make_shared<Mesh>(makeSphere(1, 6, SphereBase::Tetrahedron, SphereNormals::Vertex));
  o.material.diffuse = {0.7f, 0.3f, 0.2f, 1};
  o.material.specular = {0.5f, 0.5f, 0.5f, 1};
  o.material.shininess = 10;
  s.objects.push_back(o);
  s.render.shading = Shading::Gouraud;
  Image g = rasterize(s);
  s.render.shading = Shading::Phong;
  Image p = rasterize(s);
  double sum = 0;
  int maxDiff = 0;
  for (std::size_t i = 0; i < g.rgba.size(); ++i) {
    int d = std::abs(int(g.rgba[i]) - int(p.rgba[i]));
    sum += d;
    maxDiff = std::max(maxDiff, d);
  }
  // 16384 triangles, edges of about 2.8 degrees: the interpolation error of the lit colour is
  // well under a level on average and a few levels at worst.
  EXPECT_LT(sum / double(g.rgba.size()), 0.25);
  EXPECT_LE(maxDiff, 4);
}

TEST(RasterPhong, FindsAHighlightInsideATriangleThatGouraudMisses) {
  // A subdivision-1 tetrahedron sphere turned so that the centre of a face looks at the camera;
  // light and viewer along +z put the Blinn-Phong peak (n = h = +z) at that face's centre, where
  // no vertex lies. The face's vertices make 70.5 degrees or more with +z: (cos)^100 ~ 0.
  Scene s;
  s.image.width = 128;
  s.image.height = 128;
  s.camera.eye = {0, 0, 4};
  s.lightModel.ambient = glm::vec4(0, 0, 0, 1);
  Light l;
  l.position = {0, 0, 1, 0};
  s.lights.push_back(l);
  Object o;
  o.mesh = std::make_shared<Mesh>(makeSphere(1, 1, SphereBase::Tetrahedron, SphereNormals::Vertex));
  o.worldFromObject = glm::rotate(glm::mat4(1.0f), glm::radians(180.0f), glm::vec3(1, 0, 0));
  o.material.ambient = glm::vec4(0, 0, 0, 1);
  o.material.diffuse = {0.3f, 0.3f, 0.3f, 1};
  o.material.specular = {0.7f, 0.7f, 0.7f, 1};
  o.material.shininess = 100;
  s.objects.push_back(o);
  s.render.shading = Shading::Gouraud;
  Image g = rasterize(s);
  s.render.shading = Shading::Phong;
  Image p = rasterize(s);
  // Pixel (64,64) has its centre half a pixel off the image centre; the sphere's radius is about
  // 38 pixels, so n is ~0.026 rad from +z there: 0.3 + 0.7 * cos(0.026)^100 = 0.976 -> 249.
  EXPECT_GE(px(p, 64, 64)[0], 245);
  EXPECT_LT(px(g, 64, 64)[0], 150);
}

TEST(RasterDeterminism, SameBytesForAnyThreadCount) {
  Scene s = defaultScene();
  s.image.width = 301;  // not a multiple of the tile size
  s.image.height = 170;
  RasterOptions one;
  one.threads = 1;
  Image ref = rasterize(s, one);
  for (int t : {2, 3, 7}) {
    RasterOptions o;
    o.threads = t;
    Image img = rasterize(s, o);
    EXPECT_TRUE(img.rgba == ref.rgba) << t << " threads";
  }
}

TEST(RasterImage, OddSizesAndSinglePixel) {
  Scene s = pixelScene(1, 1);
  addTriangles(s, {{-1, -1, 0}, {3, -1, 0}, {-1, 3, 0}}, emissive({0, 1, 0}));
  Image img = rasterize(s);
  ASSERT_EQ(img.width, 1);
  EXPECT_EQ(px(img, 0, 0)[1], 255);
  s.image.background = {0.5f, 0, 0, 1};
  s.objects.clear();
  EXPECT_EQ(px(rasterize(s), 0, 0)[0], 128);
}

TEST(RasterImage, SrgbEncodingAppliesTheTransferFunction) {
  Scene s = pixelScene(4, 4);
  s.image.encoding = Encoding::Srgb;
  addTriangles(s, {{-1, -1, 0}, {9, -1, 0}, {-1, 9, 0}}, emissive({0.5f, 0.0031308f, 1}));
  Image img = rasterize(s);
  // sRGB(0.5) = 1.055 * 0.5^(1/2.4) - 0.055 = 0.735357 -> 188; sRGB(0.0031308) = 0.04045 -> 10.
  EXPECT_EQ(px(img, 1, 1)[0], 188);
  EXPECT_EQ(px(img, 1, 1)[1], 10);
  EXPECT_EQ(px(img, 1, 1)[2], 255);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(RasterLights, MoreThanEightLightsAllContribute) {
  // 20 directional lights along +z, each with diffuse 0.03: n.L = 1 gives 20 * 0.03 * 1.0 = 0.6
  // (material diffuse 1, no ambient anywhere) -> 0.6 * 255 + 0.5 = 153.5 -> 153.
  Scene s = pixelScene(8, 8);
  for (int i = 0; i < 20; ++i) {
    Light l;
    l.position = {0, 0, 1, 0};
    l.diffuse = {0.03f, 0.03f, 0.03f, 1};
    l.specular = {0, 0, 0, 1};
    s.lights.push_back(l);
  }
  Material m;
  m.ambient = {0, 0, 0, 1};
  m.diffuse = {1, 1, 1, 1};
  addTriangles(s, {{-1, -1, 0}, {20, -1, 0}, {-1, 20, 0}}, m, Shading::Gouraud);
  EXPECT_EQ(px(rasterize(s), 2, 2)[0], 153);
  s.lights[7].enabled = false;  // 19 lights: 0.57 * 255 + 0.5 = 145.85 -> 145
  EXPECT_EQ(px(rasterize(s), 2, 2)[0], 145);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(RasterMaterials, MeshMaterialsPerTriangleAndTheObjectOverride) {
  // Two triangles, each with its own vertices and mesh material (red, green emission); Gouraud
  // and Phong both light each with its own material, and without useMeshMaterials the object's
  // material (blue) applies to both.
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    Scene s = pixelScene(20, 10);
    auto mesh = std::make_shared<Mesh>();
    mesh->positions = {{1, 1, 0}, {9, 1, 0}, {5, 9, 0}, {11, 1, 0}, {19, 1, 0}, {15, 9, 0}};
    mesh->normals.assign(6, {0, 0, 1});
    mesh->indices = {0, 1, 2, 3, 4, 5};
    mesh->materials = {emissive({1, 0, 0}), emissive({0, 1, 0})};
    mesh->vertexMaterial = {0, 0, 0, 1, 1, 1};
    Object o;
    o.mesh = mesh;
    o.material = emissive({0, 0, 1});
    o.shading = shading;
    o.useMeshMaterials = true;
    s.objects.push_back(o);
    Image img = rasterize(s);
    EXPECT_EQ(px(img, 5, 5)[0], 255);
    EXPECT_EQ(px(img, 5, 5)[1], 0);
    EXPECT_EQ(px(img, 15, 5)[1], 255);
    EXPECT_EQ(px(img, 15, 5)[0], 0);
    s.objects[0].useMeshMaterials = false;
    img = rasterize(s);
    EXPECT_EQ(px(img, 5, 5)[2], 255);
    EXPECT_EQ(px(img, 15, 5)[2], 255);
  }
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// The film holds the linear values the 8-bit image encodes: encode(film) is the image, byte for
// byte, for both encodings, every shading mode and any exposure.
TEST(RasterFilm, TheImageIsTheFilmEncoded) {
  for (Encoding e : {Encoding::Linear, Encoding::Srgb})
    for (float exposure : {1.0f, 0.7f})
      for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        SCOPED_TRACE(std::string(nameOf(sh)) + (e == Encoding::Srgb ? " srgb" : " linear") + " exposure " + std::to_string(exposure));
        Scene s = defaultScene();
        s.image.width = 150;
        s.image.height = 90;
        s.image.encoding = e;
        s.image.exposure = exposure;
        s.render.shading = sh;
        for (auto& o : s.objects) o.shading.reset();
        RasterRenderer r(s);
        Film film = renderFilm(r);
        Image img = renderImage(r);
        ASSERT_EQ(film.width, 150);
        ASSERT_EQ(film.height, 90);
        EXPECT_TRUE(encode(film, encoderFor(s.image)).rgba == img.rgba);
      }
}

TEST(RasterFilm, ExposureScalesTheLinearValueBeforeEncoding) {
  Scene s = pixelScene(2, 2);
  s.image.background = {0.2f, 0.4f, 0.1f, 0.5f};
  s.image.exposure = 2.0f;
  Image img = rasterize(s);
  EXPECT_EQ(px(img, 0, 0)[0], 102);  // 0.4 * 255 = 102
  EXPECT_EQ(px(img, 0, 0)[1], 204);  // 0.8 * 255 = 204
  EXPECT_EQ(px(img, 0, 0)[2], 51);   // 0.2 * 255 = 51
  EXPECT_EQ(px(img, 0, 0)[3], 128);  // alpha is not exposed: 0.5 -> 127.5 -> 128 (ties to even)
  RasterRenderer r(s);
  Film film = renderFilm(r);
  EXPECT_EQ(film.pixel(1, 1)[0], 0.2f);  // the film is before exposure
}

// A view other than the scene's camera renders what a scene with that camera and size renders
// (the seam a shadow-map pass uses).
TEST(RasterView, AnotherViewIsTheSceneSeenFromThere) {
  Scene s = defaultScene();
  s.image.width = 120;
  s.image.height = 80;
  View v;
  v.camera = s.camera;
  v.camera.eye = {4.0f, 6.0f, 3.0f};
  v.camera.fovy = 60.0f;
  v.width = 64;
  v.height = 48;
  RasterRenderer fromView(s, v);
  Image a = renderImage(fromView);
  Scene moved = s;
  moved.camera = v.camera;
  moved.image.width = v.width;
  moved.image.height = v.height;
  Image b = rasterize(moved);
  ASSERT_EQ(a.width, 64);
  ASSERT_EQ(a.height, 48);
  EXPECT_TRUE(a.rgba == b.rgba);
  EXPECT_FALSE(rasterize(s).rgba.size() == a.rgba.size());  // not the scene's own view
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

// Hardening class 10: vertices that are NaN or infinite (made in code: the readers refuse them)
// drop their triangles without undefined behaviour (llrint of NaN, overflowing edge functions),
// and the other triangles are drawn as ever.
TEST(RasterGuard, NonFiniteVerticesDropTheirTrianglesOnly) {
  Scene s = pixelScene(16, 16);
  const float nan = std::nanf(""), inf = INFINITY;
  addTriangles(s, {{nan, 1, 0}, {8, 1, 0}, {1, 8, 0}, {1, 1, 0}, {inf, 1, 0}, {1, 8, 0}}, emissive({1, 0, 0}));
  addTriangles(s, {{9, 9, 0}, {15, 9, 0}, {9, 15, 0}}, emissive({0, 1, 0}));
  for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    for (auto& o : s.objects) o.shading = sh;
    Image img = rasterize(s);
    EXPECT_EQ(px(img, 2, 13)[0], 0) << nameOf(sh);   // the non-finite triangles are not drawn
    EXPECT_EQ(px(img, 10, 5)[1], 255) << nameOf(sh);  // the finite one is (image row 5 is GL y 10)
  }
}

// Fog (§3.10): a square facing the eye at eye depth 5, lit the same at every point (a directional
// light, infinite viewer), so every shading gives the same fragment colour C and the fogged pixel is
// f*C + (1 - f)*C_fog with f from |z_eye| = 5; alpha stays the material's.
namespace fogtest {
Scene fogScene(FogMode mode, Shading shading) {
  Scene s = parseScene(R"({
    "image": {"width": 32, "height": 32, "background": [0, 0, 0, 1]},
    "camera": {"eye": [0, 0, 5], "fovy": 30},
    "light_model": {"ambient": [0, 0, 0]},
    "lights": [{"position": [0, 0, 1, 0]}],
    "objects": [{"shape": {"type": "plane", "size": [4, 4], "segments": 3},
                 "material": {"ambient": [0, 0, 0], "diffuse": [0.8, 0.4, 0.2, 0.6]}}]})", "fog.json", ".");
  Fog fog;
  fog.mode = mode;
  fog.start = 1.0f;
  fog.end = 11.0f;
  fog.density = 0.15f;
  fog.color = {0.2f, 0.6f, 1.0f, 0.0f};
  s.fog = fog;
  s.render.shading = shading;
  return s;
}
}  // namespace fogtest

TEST(RasterFog, EveryShadingFogsByTheEyePlaneDistance) {
  for (FogMode mode : {FogMode::Linear, FogMode::Exp, FogMode::Exp2}) {
    const float c = 5.0f;
    const float f = mode == FogMode::Linear ? (11.0f - c) / 10.0f
                    : mode == FogMode::Exp  ? std::exp(-0.15f * c)
                                            : std::exp(-(0.15f * c) * (0.15f * c));
    const float want[3] = {f * 0.8f + (1 - f) * 0.2f, f * 0.4f + (1 - f) * 0.6f, f * 0.2f + (1 - f) * 1.0f};
    for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      const Image im = rasterize(fogtest::fogScene(mode, sh));
      for (int y = 4; y < 28; y += 5)
        for (int x = 4; x < 28; x += 5) {
          const std::uint8_t* p = im.pixel(x, y);
          for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], want[k] * 255.0f, 1.0f) << "mode " << int(mode) << " shading " << int(sh);
          EXPECT_EQ(p[3], 153);  // alpha 0.6, not fogged
        }
    }
  }
}

TEST(RasterFog, AbsentFogLeavesTheImageAsItWasAndDensityZeroIsNoFog) {
  Scene s = fogtest::fogScene(FogMode::Exp, Shading::Gouraud);
  s.fog->density = 0.0f;
  Scene plain = s;
  plain.fog.reset();
  EXPECT_EQ(rasterize(s).rgba, rasterize(plain).rgba);
}

}  // namespace
}  // namespace glint
