// render.gl.lighting "clustered" and "deferred" (src/gl/light_clusters.h, the looping shade() of
// lighting_glsl.cpp): against forward (gl) and the raster backend on every scene file in every
// shading, culling on against off with 1, 64 and 1024 ranged lights (the window makes a culled
// light's part exactly zero), 1024 lights against the rasterizer, the cluster lists by hand and at
// the float margin, and forward's light limit.
#include "gl_test_util.h"

#include "../mesa/mesa_test_util.h"
#include "gl/light_clusters.h"

#include <glint/error.h>
#include <glint/gl.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;

const char* modeName(GlLighting m) { return m == GlLighting::Clustered ? "clustered" : m == GlLighting::Deferred ? "deferred" : "forward"; }

Scene withLighting(Scene s, GlLighting mode, bool culling = true) {
  s.render.gl.lighting = mode;
  s.render.lightCulling = culling;
  return s;
}

// Pixels with some channel off by more than `tolerance`.
int pixelsOver(const Image& a, const Image& b, int tolerance) {
  return mesa::test::compareImages(a, b, tolerance).over;
}
int maxDifference(const Image& a, const Image& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.rgba.size() && i < b.rgba.size(); ++i) worst = std::max(worst, std::abs(int(a.rgba[i]) - int(b.rgba[i])));
  return worst;
}

struct Case {
  fs::path file;
  std::optional<Shading> shading;
  GlLighting mode;
};
void PrintTo(const Case& c, std::ostream* os) { *os << sceneName(c.file) << " " << shadingName(c.shading) << " " << modeName(c.mode); }

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const fs::path& f : allSceneFiles())
    for (std::optional<Shading> s : {std::optional<Shading>(), std::optional<Shading>(Shading::Flat),
                                     std::optional<Shading>(Shading::Gouraud), std::optional<Shading>(Shading::Phong)})
      for (GlLighting m : {GlLighting::Clustered, GlLighting::Deferred})
        // Deferred draws flat and Gouraud objects by the clustered path: those cases are the
        // clustered ones again.
        if (!(m == GlLighting::Deferred && s && *s != Shading::Phong)) out.push_back({f, s, m});
  return out;
}
std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  return sceneName(info.param.file) + "_" + shadingName(info.param.shading) + "_" + modeName(info.param.mode);
}

// Every scene file (Blinn-Phong, Phong, GGX, toon, separate specular, spots, attenuation, two-sided
// lighting, colour material, textures, fog, alpha, shadow maps, outlines): the same image as
// forward but for a handful of pixels, and the rasterizer's within the suite's tolerance.
class ClusteredVsForward : public ::testing::TestWithParam<Case> {};

TEST_P(ClusteredVsForward, ImagesAgree) {
  const Scene scene = withShading(loadScene(GetParam().file), GetParam().shading);
  const Image forward = renderGl(scene);
  const Image looped = renderGl(withLighting(scene, GetParam().mode));
  const std::string label = sceneName(GetParam().file) + "_" + shadingName(GetParam().shading) + "_" + modeName(GetParam().mode);
  const int over = pixelsOver(looped, forward, kTolerance);
  std::printf("[ stats    ] %s: %d pixels over 3/255 against forward, max %d/255\n", label.c_str(), over, maxDifference(looped, forward));
  EXPECT_LE(over, 4) << label;
  expectAgree(looped, rasterize(scene), label, modeName(GetParam().mode), "raster");
}

INSTANTIATE_TEST_SUITE_P(Scenes, ClusteredVsForward, ::testing::ValuesIn(cases()), caseName);

// A floor and a row of spheres under `count` ranged lights (every fourth a spot, attenuated ones
// among them), from a fixed seed, ranges shrinking as lights multiply; two-sided, separate specular.
Scene rangedScene(int count, Shading shading) {
  Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / "shadows.json");
  s.render.shadows = Shadows::None;
  s.render.shading = shading;
  s.image.width = 160;
  s.image.height = 120;
  s.lightModel.ambient = glm::vec4(0.02f, 0.02f, 0.02f, 1.0f);
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  s.lights.clear();
  std::uint32_t seed = 13;
  auto uniform = [&](float lo, float hi) {
    seed = seed * 1664525u + 1013904223u;
    return lo + (hi - lo) * float(seed >> 8) / float(1u << 24);
  };
  for (int i = 0; i < count; ++i) {
    Light l;
    l.frame = LightFrame::World;
    l.position = glm::vec4(uniform(-4.0f, 4.0f), uniform(0.2f, 2.5f), uniform(-4.0f, 3.0f), 1.0f);
    l.diffuse = glm::vec4(uniform(0.2f, 1.0f), uniform(0.2f, 1.0f), uniform(0.2f, 1.0f), 1.0f);
    l.ambient = glm::vec4(0.02f, 0.02f, 0.02f, 1.0f);
    l.specular = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
    if (i % 3 == 1) l.attenuation = glm::vec3(1.0f, 0.0f, 0.5f);
    l.range = (count > 64 ? 0.8f : 2.0f) * uniform(1.0f, 2.0f);
    if (count == 1) l.position = glm::vec4(0.0f, 1.8f, 0.5f, 1.0f), l.range = 4.0f;  // over the middle
    if (i % 4 == 3) {
      l.spotDirection = glm::vec3(uniform(-0.3f, 0.3f), -1.0f, uniform(-0.3f, 0.3f));
      l.spotCutoff = 50.0f;
      l.spotExponent = 4.0f;
    }
    s.lights.push_back(l);
  }
  return s;
}

int litPixels(const Image& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) n += img.pixel(x, y)[0] > 40 || img.pixel(x, y)[1] > 40 || img.pixel(x, y)[2] > 40;
  return n;
}

// Culling leaves out only lights whose window is zero where they are left out: the same image as
// every light in every cluster (render.light_culling false), to 1/255.
TEST(ClusteredGl, CullingChangesNothing) {
  for (int count : {1, 64, 1024})
    for (Shading shading : {Shading::Phong, Shading::Gouraud, Shading::Flat})
      for (GlLighting mode : {GlLighting::Clustered, GlLighting::Deferred}) {
        const Scene s = rangedScene(count, shading);
        const Image culled = renderGl(withLighting(s, mode, true)), all = renderGl(withLighting(s, mode, false));
        const std::string label = std::to_string(count) + " lights " + nameOf(shading) + " " + modeName(mode);
        EXPECT_GT(litPixels(all), 150) << label << ": the lights show";
        EXPECT_LE(maxDifference(culled, all), 1) << label;
        std::printf("[ stats    ] %s: culled vs all max %d/255, %d pixels over 0\n", label.c_str(), maxDifference(culled, all),
                    pixelsOver(culled, all, 0));
      }
  // The lists do cull: with 1024 lights no cluster holds them all.
  const Scene s = rangedScene(1024, Shading::Phong);
  const gl::ClusterGrid grid = gl::clusterGrid(s.camera, s.image.width, s.image.height);
  const gl::ClusterLists lists = gl::buildClusterLists(grid, makeLightingState(s, s.camera.eyeFromWorld()).lights, true);
  const double mean = double(lists.indices.size() - 1024) / grid.clusterCount();
  std::printf("[ stats    ] 1024 lights: at most %zu in a cluster, %.1f on average\n", lists.maxPerCluster, mean);
  EXPECT_LT(lists.maxPerCluster, 1024u);
  EXPECT_LT(mean, 64.0);
}

// Forward with 64 ranged lights, and the rasterizer (any number of lights) with 64 and 1024.
TEST(ClusteredGl, RangedLightsAgreeWithForwardAndRaster) {
  for (int count : {64, 1024})
    for (Shading shading : {Shading::Phong, Shading::Gouraud, Shading::Flat})
      for (GlLighting mode : {GlLighting::Clustered, GlLighting::Deferred}) {
        const Scene s = rangedScene(count, shading);
        const Image img = renderGl(withLighting(s, mode));
        const std::string label = std::to_string(count) + "_lights_" + nameOf(shading) + "_" + modeName(mode);
        if (count <= 64) {
          const int over = pixelsOver(img, renderGl(s), kTolerance);
          EXPECT_LE(over, 4) << label << " against forward";
        }
        const Image raster = rasterize(s);
        std::printf("[ stats    ] %s: %d pixels over 3/255 against raster\n", label.c_str(), pixelsOver(img, raster, kTolerance));
        expectAgree(img, raster, label, modeName(mode), "raster");
      }
}

// The lists by hand: a 64 x 64 view of 90 degrees (2 x 2 tiles), near 1, far 100 (slice k from
// 100^(k/16) to 100^((k+1)/16)). A light of range 0.3 at (2, 2, -7) (slice 6: 5.62 to 7.50) sits
// in the upper right tile only; one at (-2, -2, -7.5) (the boundary of slices 6 and 7), in the
// lower left tile of both; a directional light in all 64 clusters.
// The grid of a 64 x 64 view from the origin down -z, 90° field of view, near 1 and far 100: 2 x 2
// tiles of 32 pixels, 16 slices with boundaries at 100^(s/16).
gl::ClusterGrid squareGrid() {
  Camera c;
  c.eye = glm::vec3(0.0f);
  c.center = glm::vec3(0.0f, 0.0f, -1.0f);
  c.fovy = 90.0f;
  c.near = 1.0f;
  c.far = 100.0f;
  return gl::clusterGrid(c, 64, 64);
}

TEST(ClusteredGl, ListsByHand) {
  const gl::ClusterGrid g = squareGrid();
  ASSERT_EQ(g.tilesX, 2);
  ASSERT_EQ(g.tilesY, 2);
  ASSERT_EQ(g.clusterCount(), 64);
  EXPECT_EQ(g.slice(7.0f), 6);
  EXPECT_EQ(g.slice(7.6f), 7);
  EyeLight a, b, sun;
  a.directional = b.directional = false;
  a.position = glm::vec3(2.0f, 2.0f, -7.0f);
  a.range = 0.3f;
  b.position = glm::vec3(-2.0f, -2.0f, -std::pow(100.0f, 7.0f / 16.0f));
  b.range = 0.3f;
  const gl::ClusterLists l = gl::buildClusterLists(g, {a, b, sun}, true);
  auto list = [&](int tx, int ty, int s) {
    const int k = g.index(tx, ty, s);
    return std::vector<std::uint32_t>(l.indices.begin() + l.cells[2 * k], l.indices.begin() + l.cells[2 * k] + l.cells[2 * k + 1]);
  };
  for (int s = 0; s < g.slices; ++s)
    for (int ty = 0; ty < 2; ++ty)
      for (int tx = 0; tx < 2; ++tx) {
        std::vector<std::uint32_t> expected;
        if (tx == 1 && ty == 1 && s == 6) expected.push_back(0);
        if (tx == 0 && ty == 0 && (s == 6 || s == 7)) expected.push_back(1);
        expected.push_back(2);
        EXPECT_EQ(list(tx, ty, s), expected) << "tile " << tx << "," << ty << " slice " << s;
      }
  // The last cell: every light, for vertices outside the grid.
  EXPECT_EQ(l.cells[2 * 64], l.indices.size() - 3);
  EXPECT_EQ(l.cells[2 * 64 + 1], 3u);
  // Without culling every cluster lists every light.
  const gl::ClusterLists all = gl::buildClusterLists(g, {a, b, sun}, false);
  for (int k = 0; k <= 64; ++k) EXPECT_EQ(all.cells[2 * k + 1], 3u);
}

// The float margin: a point on the boundary of slices 6 and 7 (eye depth 100^(7/16)) in tile
// (1, 1), and a light nearer the eye at a distance that rounds to just under its range: its
// window there is positive in float, so slice 7, which the point may be assigned to, lists it
// (and slice 6, which holds the light's centre). A light farther by a hundredth of its range
// reaches slice 6 but not slice 7.
TEST(ClusteredGl, FloatMarginAtAClusterBoundary) {
  const gl::ClusterGrid g = squareGrid();
  const float boundary = std::pow(100.0f, 7.0f / 16.0f);
  const glm::vec3 p(0.5f, 0.5f, -boundary);
  const float range = 2.0f;
  EyeLight inside, beyond;
  inside.directional = beyond.directional = false;
  inside.range = beyond.range = range;
  // The farthest offset whose float distance still has a positive window.
  float t = range;
  do {
    t = std::nextafter(t, 0.0f);
    inside.position = p + glm::vec3(0.0f, 0.0f, t);
  } while (!(rangeWindow(glm::length(inside.position - p), range) > 0.0f));
  ASSERT_GT(t, range * 0.9999f);
  beyond.position = p + glm::vec3(0.0f, 0.0f, range * 1.01f);
  const float d = glm::length(inside.position - p);
  ASSERT_GT(rangeWindow(d, range), 0.0f) << "the point is just inside the range";
  ASSERT_EQ(rangeWindow(glm::length(beyond.position - p), range), 0.0f);
  const gl::ClusterLists l = gl::buildClusterLists(g, {inside, beyond}, true);
  auto list = [&](int s) {
    const int k = g.index(1, 1, s);
    return std::vector<std::uint32_t>(l.indices.begin() + l.cells[2 * k], l.indices.begin() + l.cells[2 * k] + l.cells[2 * k + 1]);
  };
  EXPECT_EQ(list(7), std::vector<std::uint32_t>{0});
  EXPECT_EQ(list(6), (std::vector<std::uint32_t>{0, 1}));
  // The slices' boxes overlap by the depth margin: the boundary point is in both.
  for (int s : {6, 7}) {
    const gl::ClusterGrid::Box b = g.box(1, 1, s);
    EXPECT_TRUE(p.z >= b.min.z && p.z <= b.max.z && p.x >= b.min.x && p.x <= b.max.x) << s;
  }
}

// Forward's limit: more than 64 lights is refused, naming clustered; clustered and deferred take them.
TEST(ClusteredGl, ForwardRefusesMoreThan64LightsAndSuggestsClustered) {
  Scene s = rangedScene(65, Shading::Phong);
  try {
    renderGl(s);
    ADD_FAILURE() << "forward drew 65 lights";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("render.gl.lighting \"clustered\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("65"), std::string::npos) << e.what();
  }
  for (GlLighting mode : {GlLighting::Clustered, GlLighting::Deferred}) EXPECT_NO_THROW(renderGl(withLighting(s, mode)));
}

}  // namespace
}  // namespace glint::gltest
