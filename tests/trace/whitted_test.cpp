// The `trace` backend against independent truth: the rasterizer's Phong image (same equation, same
// camera) when shadows are off, and closed-form optics and shadow geometry.
#include <glint/compare.h>
#include <glint/io.h>
#include <glint/raster.h>
#include <glint/trace.h>

#include <gtest/gtest.h>

#include "../test_util.h"

#include <cmath>
#include <filesystem>
#include <string>

namespace glint {
namespace {

const std::filesystem::path kSource = GLINT_SOURCE_DIR;

Scene sceneFrom(const std::string& json) { return parseScene(json, "test.json", kSource); }

Film trace(const Scene& scene, int threads = 2) {
  TraceRenderer r(scene, testing::withThreads(threads));
  Film film;
  r.render(film);
  return film;
}

// Every mesh scene in scenes/ (spheres drawn as their tessellation, so both backends see the same
// triangles), shadows off: the trace must be the rasterizer's Phong image within the Mesa suite's
// tolerance (3/255 on at most 1% of the pixels).
TEST(Trace, WithoutShadowsEqualsTheRasterizersPhongImage) {
  for (const char* name : {"default", "light_torus", "teapots", "two_sided", "spotlights", "viewer_local",
                           "viewer_infinite", "mesh", "obj_materials", "shapes", "materials"}) {
    Scene s = loadScene(kSource / "scenes" / (std::string(name) + ".json"));
    s.image.width = std::max(1, s.image.width / 2);
    s.image.height = std::max(1, s.image.height / 2);
    for (Object& o : s.objects) o.sphere.reset();
    s.render.trace.shadows = false;
    s.render.shading = Shading::Phong;
    for (Object& o : s.objects) o.shading.reset();
    // The ray tracers ignore alpha_mode (OBJ's d < 1 makes a material blend): the rasterizer's
    // opaque reading of the scene is the one to match.
    for (Object& o : s.objects) {
      o.material.alphaMode = AlphaMode::Opaque;
      if (o.mesh && !o.mesh->materials.empty()) {
        auto mesh = std::make_shared<Mesh>(*o.mesh);
        for (Material& m : mesh->materials) m.alphaMode = AlphaMode::Opaque;
        o.mesh = mesh;
      }
    }
    TraceRenderer t(s, testing::withThreads(2));
    RasterRenderer r(s, testing::withThreads(2));
    const Image traced = renderImage(t), rasterized = renderImage(r);
    const ImageDiff d = compareImages(traced, rasterized, 3);
    EXPECT_LE(d.fractionOver, 0.01) << name << ": " << d.pixelsOver << " pixels over 3/255, max " << d.maxAbs;
  }
}

constexpr const char* kMirror = R"({
  "image": {"width": 9, "height": 9},
  "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "fovy": 20},
  "light_model": {"ambient": [0, 0, 0]},
  "render": {"trace": {"max_depth": DEPTH}},
  "objects": [
    {"name": "mirror", "shape": {"type": "plane", "size": [20, 20]},
     "material": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "reflective": [1, 1, 1]}},
    {"name": "emitter", "shape": {"type": "plane", "size": [40, 40]}, "transform": [{"translate": [0, 0, 10]}, {"rotate": [180, 0, 1, 0]}],
     "material": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "emission": [0.25, 0.5, 0.75]}}
  ]
})";

std::string withDepth(int depth) {
  std::string s = kMirror;
  s.replace(s.find("DEPTH"), 5, std::to_string(depth));
  return s;
}

TEST(Trace, AMirrorShowsWhatItReflects) {
  const Film f = trace(sceneFrom(withDepth(5)));
  EXPECT_EQ(f.pixel(4, 4)[0], 0.25f);
  EXPECT_EQ(f.pixel(4, 4)[1], 0.5f);
  EXPECT_EQ(f.pixel(4, 4)[2], 0.75f);
  EXPECT_EQ(f.pixel(4, 4)[3], 1.0f);
  // max_depth 0: no secondary rays, the mirror's own (black) colour.
  const Film f0 = trace(sceneFrom(withDepth(0)));
  EXPECT_EQ(f0.pixel(4, 4)[0], 0.0f);
  EXPECT_EQ(f0.pixel(4, 4)[2], 0.0f);
}

TEST(Trace, GlassAtNormalIncidenceTransmitsOneMinusFresnelSquared) {
  // An ortho view straight through a slab of ior 1.5 onto an emitter of 0.5: F = 0.04 at each face,
  // so (1 - F)^2 E = 0.4608; the internally reflected light falls under the 1/512 weight cut-off
  // after it leaves towards the black background.
  const Film f = trace(sceneFrom(R"({
    "image": {"width": 5, "height": 5},
    "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "projection": "orthographic", "left": -1, "right": 1, "bottom": -1, "top": 1},
    "light_model": {"ambient": [0, 0, 0]},
    "objects": [
      {"name": "slab", "shape": {"type": "cube", "size": [4, 4, 0.5]},
       "material": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "transmissive": [1, 1, 1], "ior": 1.5}},
      {"name": "emitter", "shape": {"type": "plane", "size": [10, 10]}, "transform": [{"translate": [0, 0, -5]}],
       "material": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "emission": [0.5, 0.5, 0.5]}}
    ]})"));
  EXPECT_NEAR(f.pixel(2, 2)[0], 0.96f * 0.96f * 0.5f, 1e-6f);
}

TEST(Trace, AParallelSlabDisplacesTheRayByTheClosedFormOffset) {
  // A slab of thickness 1 turned 45 degrees about y, in front of an emitter covering x > 0: seen
  // straight on (orthographic), the edge moves to x = T sin(i - t) / cos t with sin t = sin i / n.
  const Film f = trace(sceneFrom(R"({
    "image": {"width": 800, "height": 1},
    "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "projection": "orthographic", "left": -2, "right": 2, "bottom": -0.0025, "top": 0.0025},
    "light_model": {"ambient": [0, 0, 0]},
    "objects": [
      {"name": "slab", "shape": {"type": "cube", "size": [20, 20, 1]}, "transform": [{"rotate": [45, 0, 1, 0]}],
       "material": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "transmissive": [1, 1, 1], "ior": 1.5}},
      {"name": "emitter", "shape": {"type": "plane", "size": [50, 50]}, "transform": [{"translate": [25, 0, -10]}],
       "material": {"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "emission": [1, 1, 1]}}
    ]})"));
  const double i = M_PI / 4, t = std::asin(std::sin(i) / 1.5);
  const double offset = 1.0 * std::sin(i - t) / std::cos(t);  // 0.3291
  int edge = -1;
  for (int x = 0; x < 800; ++x)
    if (f.pixel(x, 0)[0] > 0.5f) {
      edge = x;
      break;
    }
  // Pixel x covers [-2 + 0.005 x, -2 + 0.005 (x + 1)); its centre is the first past the edge.
  const double expected = (offset + 2.0) / 0.005 - 0.5;
  EXPECT_NEAR(edge, expected, 1.0) << "offset " << offset;
  EXPECT_NEAR(offset, 0.3291, 1e-4);
}

// A sphere of radius r at height h above the floor y = 0 under a point light at height H straight
// above it, seen from above (orthographic): the shadow is the disc of radius H tan(asin(r/(H-h)))
// around the foot of the light; the sphere itself hides the central disc of radius r.
TEST(Trace, TheShadowOfASphereFallsWhereTheGeometryPutsIt) {
  const Film f = trace(sceneFrom(R"({
    "image": {"width": 101, "height": 101},
    "camera": {"eye": [0, 20, 0], "center": [0, 0, 0], "up": [0, 0, -1], "projection": "orthographic",
               "left": -2.5, "right": 2.5, "bottom": -2.5, "top": 2.5, "near": 1, "far": 30},
    "light_model": {"ambient": [0.1, 0.1, 0.1]},
    "lights": [{"frame": "world", "position": [0, 5, 0, 1]}],
    "objects": [
      {"name": "ball", "shape": {"type": "sphere", "radius": 1}, "transform": [{"translate": [0, 2, 0]}],
       "material": {"ambient": [1, 1, 1], "diffuse": [0.8, 0.8, 0.8]}},
      {"name": "floor", "shape": {"type": "plane", "size": [10, 10]}, "transform": [{"rotate": [-90, 1, 0, 0]}],
       "material": {"ambient": [1, 1, 1], "diffuse": [0.8, 0.8, 0.8]}}
    ]})"));
  const double r = 1, h = 2, H = 5;
  const double shadowRadius = H * std::tan(std::asin(r / (H - h)));  // 1.7678
  const double pixel = 5.0 / 101.0;
  int shadowed = 0, lit = 0;
  for (int y = 0; y < 101; ++y)
    for (int x = 0; x < 101; ++x) {
      const double wx = -2.5 + (x + 0.5) * pixel, wz = -2.5 + (y + 0.5) * pixel;
      const double rho = std::hypot(wx, wz);
      if (rho < r + 2 * pixel) continue;                          // the sphere, seen from above
      if (std::fabs(rho - shadowRadius) < 1.5 * pixel) continue;  // the edge's own pixels
      const float v = f.pixel(x, y)[0];
      if (rho < shadowRadius) {
        EXPECT_NEAR(v, 0.1f, 1e-6f) << x << "," << y;  // ambient only: 1 * 0.1
        ++shadowed;
      } else {
        EXPECT_GT(v, 0.2f) << x << "," << y;
        ++lit;
      }
    }
  EXPECT_GT(shadowed, 500);
  EXPECT_GT(lit, 3000);
}

// The same with the light a sphere of radius R < r: the umbra is bounded by the cone of the outer
// tangents (sin g = (r - R)/D, apex above the light), the penumbra by the inner tangents
// (sin b = (r + R)/D, apex between the spheres). Inside the umbra only ambient light, outside the
// penumbra every light sample, in between a fraction.
TEST(Trace, AnAreaLightGivesUmbraAndPenumbra) {
  Scene s = sceneFrom(R"({
    "image": {"width": 101, "height": 101},
    "camera": {"eye": [0, 20, 0], "center": [0, 0, 0], "up": [0, 0, -1], "projection": "orthographic",
               "left": -3, "right": 3, "bottom": -3, "top": 3, "near": 1, "far": 30},
    "light_model": {"ambient": [0.1, 0.1, 0.1]},
    "render": {"trace": {"light_samples": 64}},
    "lights": [{"frame": "world", "position": [0, 5, 0, 1], "radius": 0.5}],
    "objects": [
      {"name": "ball", "shape": {"type": "sphere", "radius": 1}, "transform": [{"translate": [0, 2, 0]}],
       "material": {"ambient": [1, 1, 1], "diffuse": [0.8, 0.8, 0.8]}},
      {"name": "floor", "shape": {"type": "plane", "size": [10, 10]}, "transform": [{"rotate": [-90, 1, 0, 0]}],
       "material": {"ambient": [1, 1, 1], "diffuse": [0.8, 0.8, 0.8]}}
    ]})");
  const Film f = trace(s);
  const double r = 1, h = 2, H = 5, R = 0.5, D = H - h;
  const double g = std::asin((r - R) / D), apexU = H + D * R / (r - R);  // outer tangents' apex height
  const double umbra = apexU * std::tan(g);
  const double b = std::asin((r + R) / D), apexP = H - D * R / (r + R);  // inner tangents' apex height
  const double penumbra = apexP * std::tan(b);
  const double pixel = 6.0 / 101.0;
  int dark = 0, partial = 0, full = 0;
  for (int y = 0; y < 101; ++y)
    for (int x = 0; x < 101; ++x) {
      const double wx = -3 + (x + 0.5) * pixel, wz = -3 + (y + 0.5) * pixel;
      const double rho = std::hypot(wx, wz);
      if (rho < r + 2 * pixel) continue;
      if (std::fabs(rho - umbra) < 1.5 * pixel || std::fabs(rho - penumbra) < 1.5 * pixel) continue;
      const float v = f.pixel(x, y)[0];
      if (rho < umbra) {
        EXPECT_NEAR(v, 0.1f, 1e-6f);
        ++dark;
      } else if (rho > penumbra) {
        // Fully lit: eq. 2.1 with the light's centre, as without a radius.
        const double d2 = wx * wx + wz * wz + H * H;
        EXPECT_NEAR(v, 0.1 + 0.8 * H / std::sqrt(d2), 1e-5);
        ++full;
      } else if (v > 0.1f + 1e-3f && v < 0.1 + 0.8 * H / std::sqrt(wx * wx + wz * wz + H * H) - 1e-3) {
        ++partial;
      }
    }
  EXPECT_GT(dark, 100);
  EXPECT_GT(full, 1000);
  EXPECT_GT(partial, 300);
}

TEST(Trace, ShadowsThroughGlassAreFilteredByItsColour) {
  // Red glass (ior 1: no bending) between an oblique directional light and the floor: the red part
  // of the light passes, green and blue leave only the ambient term.
  const Film f = trace(sceneFrom(R"({
    "image": {"width": 33, "height": 33},
    "camera": {"eye": [-2, 10, 0], "center": [-2, 0, 0], "up": [0, 0, -1], "projection": "orthographic",
               "left": -1, "right": 1, "bottom": -1, "top": 1},
    "light_model": {"ambient": [0.1, 0.1, 0.1]},
    "lights": [{"frame": "world", "position": [1, 1, 0, 0]}],
    "objects": [
      {"name": "glass", "shape": {"type": "sphere", "radius": 0.5}, "transform": [{"translate": [0, 2, 0]}],
       "material": {"transmissive": [1, 0, 0], "ior": 1}},
      {"name": "floor", "shape": {"type": "plane", "size": [10, 10]}, "transform": [{"rotate": [-90, 1, 0, 0]}],
       "material": {"ambient": [1, 1, 1], "diffuse": [0.5, 0.5, 0.5]}}
    ]})"));
  const float* p = f.pixel(16, 16);  // world (-2, 0, 0): the centre of the shadow
  const float lit = 0.1f + 0.5f * std::sqrt(0.5f);
  EXPECT_NEAR(p[0], lit, 1e-6f);
  EXPECT_NEAR(p[1], 0.1f, 1e-6f);
  EXPECT_NEAR(p[2], 0.1f, 1e-6f);
  const float* q = f.pixel(16, 1);  // outside the shadow: white light
  EXPECT_NEAR(q[1], lit, 1e-6f);
}

TEST(Trace, TheImageDoesNotDependOnTheThreadCount) {
  Scene s = loadScene(kSource / "scenes" / "default.json");
  s.image.width = 96;
  s.image.height = 54;
  s.render.trace.samples = 3;
  for (Light& l : s.lights)
    if (l.position.w != 0.0f) l.radius = 0.3f;
  s.render.trace.lightSamples = 5;
  const Film one = trace(s, 1), three = trace(s, 3);
  EXPECT_EQ(one.rgba, three.rgba);
}

TEST(Trace, RowsEqualTheWholeFrame) {
  Scene s = loadScene(kSource / "scenes" / "default.json");
  s.image.width = 64;
  s.image.height = 36;
  TraceRenderer r(s, testing::withThreads(2));
  Film whole, rows;
  r.render(whole);
  r.renderRows(rows, 10, 23);
  ASSERT_EQ(rows.height, 13);
  for (int y = 0; y < 13; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 4; ++c) ASSERT_EQ(rows.pixel(x, y)[c], whole.pixel(x, y + 10)[c]);
}

}  // namespace
}  // namespace glint
