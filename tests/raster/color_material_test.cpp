// Colour material (OpenGL 2.1 §2.14.3) by hand: a screen-facing quad lit by one directional light
// at n·L = 0.6, its every vertex coloured c = (0.6, 0.3, 0.1, 0.5). Each pixel is eq. 2.1 with the
// tracked properties replaced by c; the values below are computed by hand from the scene's numbers:
//   e_m = (0.05, 0, 0), a_m = d_m = 0.2 (alpha 1), s_m = 0 (shininess 0: no highlight to speak of),
//   a_global = 0.2, a_light = 0.1, d_light = 0.8.
// ambient_and_diffuse: e + c (a_global + a_light + 0.6 d_light) = e + 0.78 c.
#include <glint/lighting.h>
#include <glint/raster.h>
#include <glint/scene.h>

#include "shading/lighting_batch.h"

#include <gtest/gtest.h>

#include <memory>

namespace glint {
namespace {

const glm::vec4 kColor{0.6f, 0.3f, 0.1f, 0.5f};

Scene quadScene(ColorMaterialMode mode, Shading shading, bool vertexColors) {
  Scene s;
  s.image.width = s.image.height = 16;
  s.camera.projection = Projection::Orthographic;
  s.camera.left = -1;
  s.camera.right = 1;
  s.camera.bottom = -1;
  s.camera.top = 1;
  s.camera.eye = {0, 0, 2};
  s.camera.center = {0, 0, 0};
  s.lightModel.ambient = glm::vec4(0.2f, 0.2f, 0.2f, 1.0f);
  s.lightModel.colorMaterial.mode = mode;
  s.render.shading = shading;
  Light l;
  l.position = {0.0f, 0.8f, 0.6f, 0.0f};  // unit: n·L = 0.6 for n = +z
  l.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  l.diffuse = {0.8f, 0.8f, 0.8f, 1.0f};
  l.specular = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  s.lights.push_back(l);
  Mesh m;
  m.positions = {{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, 2, 0}};
  m.normals.assign(4, glm::vec3(0, 0, 1));
  m.indices = {0, 1, 2, 0, 2, 3};
  if (vertexColors) m.colors.assign(4, kColor);
  Object o;
  o.mesh = std::make_shared<const Mesh>(std::move(m));
  o.material.emission = {0.05f, 0.0f, 0.0f, 1.0f};
  o.material.ambient = o.material.diffuse = {0.2f, 0.2f, 0.2f, 1.0f};
  o.material.specular = {0.0f, 0.0f, 0.0f, 1.0f};
  if (!vertexColors) o.color = kColor;
  s.objects.push_back(o);
  return s;
}

glm::vec4 centre(const Scene& s) {
  RasterRenderer r(s);
  Film f;
  r.render(f);
  const float* p = f.pixel(8, 8);
  return {p[0], p[1], p[2], p[3]};
}

void expectColor(const glm::vec4& got, const glm::vec4& want, const std::string& what) {
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(got[k], want[k], 2e-6f) << what << " channel " << k;
}

TEST(ColorMaterial, HandComputedPixelInEveryModeAndShading) {
  struct Case {
    ColorMaterialMode mode;
    glm::vec4 want;
  };
  const Case cases[] = {
      // e + 0.78 c; alpha c.a (the diffuse is tracked)
      {ColorMaterialMode::AmbientAndDiffuse, {0.05f + 0.78f * 0.6f, 0.78f * 0.3f, 0.78f * 0.1f, 0.5f}},
      // e + 0.3 a_m + 0.48 c
      {ColorMaterialMode::Diffuse, {0.05f + 0.06f + 0.48f * 0.6f, 0.06f + 0.48f * 0.3f, 0.06f + 0.48f * 0.1f, 0.5f}},
      // e + 0.3 c + 0.48 d_m; alpha the material's
      {ColorMaterialMode::Ambient, {0.05f + 0.3f * 0.6f + 0.096f, 0.3f * 0.3f + 0.096f, 0.3f * 0.1f + 0.096f, 1.0f}},
      // c + 0.3 a_m + 0.48 d_m
      {ColorMaterialMode::Emission, {0.6f + 0.156f, 0.3f + 0.156f, 0.1f + 0.156f, 1.0f}},
      // off: e + 0.3 a_m + 0.48 d_m
      {ColorMaterialMode::None, {0.05f + 0.156f, 0.156f, 0.156f, 1.0f}},
  };
  for (const Case& c : cases)
    for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong})
      for (bool vertexColors : {true, false}) {
        const std::string what = std::string(nameOf(c.mode)) + " " + nameOf(sh) + (vertexColors ? " vertex" : " constant");
        expectColor(centre(quadScene(c.mode, sh, vertexColors)), c.want, what);
      }
}

// The specular colour: a light straight along +z, so h = n and (n·h)^s = 1 at every pixel.
TEST(ColorMaterial, SpecularIsTheColourTimesTheLightsSpecular) {
  for (Shading sh : {Shading::Gouraud, Shading::Phong}) {
    Scene s = quadScene(ColorMaterialMode::Specular, sh, true);
    s.lights[0].position = {0, 0, 1, 0};
    s.lights[0].specular = {0.5f, 0.5f, 0.5f, 1.0f};
    s.objects[0].material.shininess = 20.0f;
    // e + a_m (0.3) + d_m (0.8) + 0.5 c
    expectColor(centre(s), {0.05f + 0.06f + 0.16f + 0.3f, 0.22f + 0.15f, 0.22f + 0.05f, 1.0f}, nameOf(sh));
  }
}

// Face: only the chosen side takes the colour (two-sided lighting shows the back of the quad).
TEST(ColorMaterial, FaceChoosesTheMaterialTheColourReplaces) {
  Scene s = quadScene(ColorMaterialMode::AmbientAndDiffuse, Shading::Gouraud, true);
  s.lightModel.twoSide = true;
  s.camera.eye = {0, 0, -2};  // the back; the light (eye frame) still at n·L = 0.6 for its negated normal
  const glm::vec4 lit{0.05f + 0.78f * 0.6f, 0.78f * 0.3f, 0.78f * 0.1f, 0.5f};
  const glm::vec4 plain{0.05f + 0.156f, 0.156f, 0.156f, 1.0f};
  s.lightModel.colorMaterial.face = Face::Back;
  expectColor(centre(s), lit, "back");
  s.lightModel.colorMaterial.face = Face::Front;
  expectColor(centre(s), plain, "front only: the back keeps its material");
  s.lightModel.colorMaterial.face = Face::FrontAndBack;
  expectColor(centre(s), lit, "front and back");
}

// Flat shading lights each triangle with its provoking (last) vertex's colour; Gouraud
// interpolates the lit colours; an object's own colour material overrides the scene's.
TEST(ColorMaterial, FlatTakesTheProvokingVertexColour) {
  Scene s = quadScene(ColorMaterialMode::Emission, Shading::Flat, true);
  Mesh m = *s.objects[0].mesh;
  m.colors = {{0, 0, 0, 1}, {0, 0, 0, 1}, {0.5f, 0, 0, 1}, {0, 0, 0.5f, 1}};  // triangles end on vertices 2 and 3
  s.objects[0].mesh = std::make_shared<const Mesh>(std::move(m));
  RasterRenderer r(s);
  Film f;
  r.render(f);
  // Triangle (0, 1, 2) covers the lower right, (0, 2, 3) the upper left.
  EXPECT_NEAR(f.pixel(12, 12)[0], 0.5f + 0.156f, 2e-6f);
  EXPECT_NEAR(f.pixel(12, 12)[2], 0.156f, 2e-6f);
  EXPECT_NEAR(f.pixel(3, 3)[0], 0.156f, 2e-6f);
  EXPECT_NEAR(f.pixel(3, 3)[2], 0.5f + 0.156f, 2e-6f);
  s.objects[0].colorMaterial = ColorMaterial{};  // "none" on the object
  RasterRenderer off(s);
  off.render(f);
  EXPECT_NEAR(f.pixel(12, 12)[0], 0.05f + 0.156f, 2e-6f);
}

// The 8-wide path with per-lane colours against applyColor + shade, lane by lane.
TEST(ColorMaterial, BatchMatchesScalarPerLane) {
  Scene s = quadScene(ColorMaterialMode::AmbientAndDiffuse, Shading::Phong, true);
  Light p;
  p.position = {1, 2, 3, 1};
  p.attenuation = {1, 0.1f, 0.02f};
  p.specular = {0.9f, 0.8f, 0.7f, 1};
  s.lights.push_back(p);
  s.lightModel.localViewer = true;
  s.objects[0].material.specular = {0.5f, 0.5f, 0.5f, 1};
  s.objects[0].material.shininess = 30;
  const LightingState state = makeLightingState(s, s.camera.eyeFromWorld());
  for (ColorMaterialMode mode : {ColorMaterialMode::Ambient, ColorMaterialMode::Diffuse, ColorMaterialMode::AmbientAndDiffuse,
                                 ColorMaterialMode::Specular, ColorMaterialMode::Emission}) {
    const ColorMaterialTerms terms = prepareColorMaterial(state, s.objects[0].material, mode);
    SurfaceBatch in;
    ColorBatch colors, out;
    for (int j = 0; j < kBatch; ++j) {
      in.px[j] = 0.1f * float(j) - 0.3f, in.py[j] = 0.05f * float(j), in.pz[j] = -2.0f;
      const glm::vec3 n = glm::normalize(glm::vec3(0.1f * float(j) - 0.4f, 0.2f, 1.0f));
      in.nx[j] = n.x, in.ny[j] = n.y, in.nz[j] = n.z;
      colors.r[j] = 0.1f * float(j), colors.g[j] = 1.0f - 0.1f * float(j), colors.b[j] = 0.5f, colors.a[j] = 0.125f * float(j);
    }
    shadeBatch(state, terms, in, colors, out);
    PreparedMaterial pm;
    for (int j = 0; j < kBatch; ++j) {
      applyColor(terms, {colors.r[j], colors.g[j], colors.b[j], colors.a[j]}, pm);
      // The prepared material equals the material with the property replaced, prepared directly.
      Material direct = s.objects[0].material;
      const glm::vec4 c{colors.r[j], colors.g[j], colors.b[j], colors.a[j]};
      if (mode == ColorMaterialMode::Ambient || mode == ColorMaterialMode::AmbientAndDiffuse) direct.ambient = c;
      if (mode == ColorMaterialMode::Diffuse || mode == ColorMaterialMode::AmbientAndDiffuse) direct.diffuse = c;
      if (mode == ColorMaterialMode::Specular) direct.specular = c;
      if (mode == ColorMaterialMode::Emission) direct.emission = c;
      const glm::vec4 want = combine(shade(state, direct, {in.px[j], in.py[j], in.pz[j]}, {in.nx[j], in.ny[j], in.nz[j]}));
      const glm::vec4 scalar = combine(shade(state, pm, {in.px[j], in.py[j], in.pz[j]}, {in.nx[j], in.ny[j], in.nz[j]}));
      const glm::vec4 batch{out.r[j], out.g[j], out.b[j], out.a[j]};
      for (int k = 0; k < 4; ++k) {
        EXPECT_NEAR(scalar[k], want[k], 1e-6f) << nameOf(mode) << " lane " << j << " channel " << k;
        EXPECT_NEAR(batch[k], want[k], 2e-6f) << nameOf(mode) << " lane " << j << " channel " << k;
      }
    }
  }
}

}  // namespace
}  // namespace glint
