// The radiosity backend end to end: the Cornell box against the path tracer from the same camera,
// solutions independent of the thread count, solution files, the display's continuity.
#include <glint/io.h>
#include <glint/radiosity.h>
#include <glint/renderer.h>

#include <glint/error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>

namespace fs = std::filesystem;
using namespace glint;

namespace {

Scene cornell(int size) {
  Scene scene = loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / "cornell-box.json");
  scene.image.width = scene.image.height = size;
  return scene;
}

Film renderWith(Scene scene, Backend backend) {
  scene.render.backend = backend;
  auto r = makeRenderer(scene);
  if (backend == Backend::Radiosity) std::printf("%s\n", r->description().c_str());
  return renderFilm(*r);
}

struct Comparison {
  double rmse = 0.0, meanRadiance = 0.0, blockMeanRelative = 0.0, blockMaxRelative = 0.0;
};

// RMSE of linear radiance over all pixels and channels, and the relative error of 16x16 block means.
Comparison compare(const Film& a, const Film& ref) {
  Comparison c;
  double se = 0.0, sum = 0.0;
  const std::size_t n = std::size_t(a.width) * std::size_t(a.height);
  for (std::size_t p = 0; p < n; ++p)
    for (int k = 0; k < 3; ++k) {
      const double d = double(a.rgba[4 * p + std::size_t(k)]) - double(ref.rgba[4 * p + std::size_t(k)]);
      se += d * d;
      sum += ref.rgba[4 * p + std::size_t(k)];
    }
  c.rmse = std::sqrt(se / double(3 * n));
  c.meanRadiance = sum / double(3 * n);
  int blocks = 0;
  for (int by = 0; by + 16 <= a.height; by += 16)
    for (int bx = 0; bx + 16 <= a.width; bx += 16) {
      double sa = 0.0, sr = 0.0;
      for (int y = by; y < by + 16; ++y)
        for (int x = bx; x < bx + 16; ++x)
          for (int k = 0; k < 3; ++k) {
            sa += a.pixel(x, y)[k];
            sr += ref.pixel(x, y)[k];
          }
      if (!(sr > 0.0)) continue;
      const double rel = std::fabs(sa - sr) / sr;
      c.blockMeanRelative += rel;
      c.blockMaxRelative = std::max(c.blockMaxRelative, rel);
      ++blocks;
    }
  c.blockMeanRelative /= std::max(1, blocks);
  return c;
}

}  // namespace

// The Cornell box (all diffuse; light from its emitting quad only) at 64x64: radiosity (60 mm
// patches as grids: 1,456 elements, ray form factors, progressive) against the path tracer at 512
// samples per pixel, whose own noise is ~6% per pixel but ~0.4% over a 16x16 block. Measured:
// RMSE 0.19 in linear radiance (mean radiance 0.12: the emitter's edge pixels dominate, radiance
// 17 against 0), block means within 5.2% on average, 23% at worst (a corner block, where constant
// elements cannot follow the darkening; 2,466 elements at 45 mm give 4.3% and 16%).
TEST(RadiosityCornellBox, AgreesWithThePathTracer) {
  Scene scene = cornell(64);
  scene.render.path.samples = 512;
  const Film path = renderWith(scene, Backend::Path);
  scene.render.radiosity.patchSize = 60.0f;
  const Film rad = renderWith(scene, Backend::Radiosity);
  const Comparison c = compare(rad, path);
  std::printf("rmse %.4f (mean radiance %.4f), 16x16 blocks: mean relative error %.4f, max %.4f\n", c.rmse, c.meanRadiance,
              c.blockMeanRelative, c.blockMaxRelative);
  EXPECT_LT(c.blockMeanRelative, 0.06);
  EXPECT_LT(c.blockMaxRelative, 0.25);
  EXPECT_LT(c.rmse, 0.20);
}

TEST(RadiosityCornellBox, SameSolutionForAnyThreadCount) {
  Scene scene = cornell(32);
  scene.render.radiosity.patchSize = 150.0f;
  scene.render.radiosity.refine = 0.05f;
  scene.render.radiosity.refineLevels = 1;
  RenderOptions one, two;
  one.threads = 1;
  two.threads = 3;
  const RadiositySolution a = solveRadiosity(scene, one), b = solveRadiosity(scene, two);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  ASSERT_EQ(a.indices, b.indices);
  EXPECT_EQ(0, std::memcmp(a.radiance.data(), b.radiance.data(), a.radiance.size() * sizeof(glm::vec3)));
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(RadiosityCornellBox, ProgressiveAndGaussSeidelAgree) {
  Scene scene = cornell(32);
  scene.render.radiosity.patchSize = 150.0f;
  scene.render.radiosity.tolerance = 1e-5f;
  scene.render.radiosity.solver = RadiositySolver::Progressive;
  const RadiositySolution p = solveRadiosity(scene);
  scene.render.radiosity.solver = RadiositySolver::GaussSeidel;
  const RadiositySolution g = solveRadiosity(scene);
  ASSERT_EQ(p.radiance.size(), g.radiance.size());
  EXPECT_TRUE(p.converged && g.converged);
  double worst = 0.0;
  for (std::size_t v = 0; v < p.radiance.size(); ++v)
    for (int k = 0; k < 3; ++k) worst = std::max(worst, double(std::fabs(p.radiance[v][k] - g.radiance[v][k])) / (double(g.radiance[v][k]) + 1e-3));
  EXPECT_LT(worst, 1e-3);
}

// Refinement splits where light changes fast (the shadow edges, the light's surround) and keeps
// the broad walls coarse; a split element's children straddle its radiance.
TEST(RadiosityCornellBox, RefinementSplitsWhereTheSolutionChanges) {
  Scene scene = cornell(32);
  scene.render.radiosity.patchSize = 150.0f;
  const RadiositySolution coarse = solveRadiosity(scene);
  scene.render.radiosity.refine = 0.1f;
  scene.render.radiosity.refineLevels = 2;
  const RadiositySolution fine = solveRadiosity(scene);
  EXPECT_GT(fine.elements, coarse.elements);
  EXPECT_LT(fine.elements, 16 * coarse.elements);  // not everything: 2 levels of everything would be 16x
}

TEST(RadiositySolutionFile, JsonAndBinaryRoundTrip) {
  Scene scene = cornell(32);
  scene.render.radiosity.patchSize = 200.0f;
  const RadiositySolution s = solveRadiosity(scene);
  for (const char* name : {"solution.json", "solution.bin"}) {
    const fs::path path = fs::path(::testing::TempDir()) / name;
    writeRadiositySolution(s, path.string());
    const RadiositySolution r = readRadiositySolution(path.string());
    EXPECT_EQ(r.positions.size(), s.positions.size()) << name;
    EXPECT_EQ(r.indices, s.indices) << name;
    EXPECT_EQ(r.element, s.element) << name;
    EXPECT_EQ(r.elements, s.elements) << name;
    EXPECT_EQ(r.method, s.method) << name;
    ASSERT_EQ(r.radiance.size(), s.radiance.size());
    EXPECT_EQ(0, std::memcmp(r.radiance.data(), s.radiance.data(), s.radiance.size() * sizeof(glm::vec3))) << name;
    EXPECT_EQ(0, std::memcmp(r.positions.data(), s.positions.data(), s.positions.size() * sizeof(glm::vec3))) << name;
  }
}

TEST(RadiositySolutionFile, DamagedFilesAreErrorsNamingTheFile) {
  Scene scene = cornell(32);
  scene.render.radiosity.patchSize = 300.0f;
  const RadiositySolution s = solveRadiosity(scene);
  const fs::path bin = fs::path(::testing::TempDir()) / "damaged.bin";
  writeRadiositySolution(s, bin.string());
  fs::resize_file(bin, fs::file_size(bin) - 5);
  try {
    readRadiositySolution(bin.string());
    FAIL() << "a truncated file was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), bin.string());
  }
  RadiositySolution bad = s;
  bad.indices[0] = std::uint32_t(bad.positions.size());
  const fs::path json = fs::path(::testing::TempDir()) / "bad.json";
  writeRadiositySolution(bad, json.string());
  try {
    readRadiositySolution(json.string());
    FAIL() << "an index past the vertices was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), json.string());
    EXPECT_EQ(e.where(), "indices/0");
  }
  EXPECT_THROW(writeRadiositySolution(s, (fs::path(::testing::TempDir()) / "s.txt").string()), Error);
  // A number past a double (found by fuzz/radiosity_solution_fuzz.cpp): an error naming the file.
  const fs::path huge = fs::path(::testing::TempDir()) / "huge.json";
  { std::ofstream(huge) << R"({"glint_radiosity_solution": 1, "elements": 1, "positions": [1e999999]})"; }
  try {
    readRadiositySolution(huge.string());
    FAIL() << "an overflowing number was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), huge.string());
  }
  // Numbers that fit a double but not their field (found by the fuzzer too: converting them was
  // undefined behaviour): errors naming the file and the field.
  const std::pair<const char*, const char*> cases[] = {
      {R"({"glint_radiosity_solution": 1, "elements": 1, "positions": [], "radiance": [], "indices": [5.1e44], "element": []})", "indices"},
      {R"({"glint_radiosity_solution": 1, "elements": -1, "positions": [], "radiance": [], "indices": [], "element": []})", "elements"},
      {R"({"glint_radiosity_solution": 1, "elements": 1, "positions": [1e300, 0, 0], "radiance": [], "indices": [], "element": []})", "positions"},
      {R"({"glint_radiosity_solution": 1, "iterations": 1e30, "elements": 1, "positions": [], "radiance": [], "indices": [], "element": []})", "iterations"},
      {R"({"glint_radiosity_solution": 1, "elements": 1, "positions": [], "radiance": [], "indices": [], "element": [4294967296]})", "element"}};
  for (const auto& [text, field] : cases) {
    const fs::path f = fs::path(::testing::TempDir()) / "field.json";
    { std::ofstream(f) << text; }
    try {
      readRadiositySolution(f.string());
      FAIL() << text;
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), f.string());
      EXPECT_EQ(e.where(), field) << e.message();
    }
  }
}

// A solution drawn with the rasterizer is the radiance interpolated between vertices: a pixel on
// the emitter shows its radiance, exactly through the film.
TEST(RadiosityDisplay, FilmHoldsRadiance) {
  Scene scene = cornell(32);
  scene.render.radiosity.patchSize = 300.0f;
  const Film film = renderWith(scene, Backend::Radiosity);
  // The centre of the light, near the top of the image (the emitter's radiance, shared by every
  // vertex of the light, so interpolation keeps it).
  float best = 0.0f;
  for (int x = 0; x < 32; ++x)
    for (int y = 0; y < 8; ++y) best = std::max(best, film.pixel(x, y)[0]);
  // MTL Ke of the light: (17, 12, 4); the light also reflects (Kd 0.78) a little of what the
  // floor sends back up (floor radiance ~0.5: 0.78 x 0.5 x F(light -> floor) ~ 0.2).
  EXPECT_GE(best, 17.0f);
  EXPECT_LE(best, 17.3f);
}

// The hierarchical solver and the hemicube form factors through the backend, against the path
// tracer as above. Measured at 512 samples per pixel: hierarchical (150 mm patches, epsilon 3e-4,
// 4 levels: 7,000 leaves) 4.2% mean block error, 9.9% worst; hemicube at 64 pixels (80 mm
// patches: 828 elements) 6.1%, 17.6%.
TEST(RadiosityCornellBox, HierarchicalAndHemicubeAgreeWithThePathTracer) {
  Scene scene = cornell(64);
  scene.render.path.samples = 512;
  const Film path = renderWith(scene, Backend::Path);
  scene.render.radiosity.patchSize = 150.0f;
  scene.render.radiosity.solver = RadiositySolver::Hierarchical;
  scene.render.radiosity.epsilon = 3e-4f;
  scene.render.radiosity.maxDepth = 4;
  const Comparison h = compare(renderWith(scene, Backend::Radiosity), path);
  scene.render.radiosity.patchSize = 80.0f;
  scene.render.radiosity.solver = RadiositySolver::Progressive;
  scene.render.radiosity.formFactors = FormFactorMethod::Hemicube;
  scene.render.radiosity.hemicubeResolution = 64;
  const Comparison c = compare(renderWith(scene, Backend::Radiosity), path);
  std::printf("hierarchical: rmse %.4f, blocks mean %.4f max %.4f; hemicube: rmse %.4f, blocks mean %.4f max %.4f\n", h.rmse,
              h.blockMeanRelative, h.blockMaxRelative, c.rmse, c.blockMeanRelative, c.blockMaxRelative);
  EXPECT_LT(h.blockMeanRelative, 0.05);
  EXPECT_LT(h.blockMaxRelative, 0.12);
  EXPECT_LT(c.blockMeanRelative, 0.07);
  EXPECT_LT(c.blockMaxRelative, 0.20);
}

// A point light over a floor: the direct light radiosity reflects is ρ I cos θ / (π d²) at
// each element (here straight below, cos θ = 1), the path backend's reading of a delta light.
TEST(RadiosityDirectLight, PointLightOverAFloorIsInverseSquare) {
  Scene scene = loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / "cornell-box.json");  // for the defaults only
  scene.objects.clear();
  scene.lights.clear();
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
  mesh->normals.assign(4, glm::vec3(0, 1, 0));
  mesh->indices = {0, 2, 1, 0, 3, 2};
  Object floor;
  floor.mesh = mesh;
  floor.material.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  scene.objects.push_back(floor);
  Light light;
  light.position = glm::vec4(0, 2, 0, 1);
  light.diffuse = glm::vec4(1, 1, 1, 1);
  light.intensity = 3.0f;
  light.frame = LightFrame::World;
  scene.lights.push_back(light);
  scene.render.radiosity.patchSize = 0.18f;  // 16 splits of the diagonal: a vertex at its midpoint, the origin
  scene.render.radiosity.solver = RadiositySolver::GaussSeidel;
  const RadiositySolution s = solveRadiosity(scene);
  // The vertex nearest the point below the light.
  std::size_t best = 0;
  for (std::size_t v = 0; v < s.positions.size(); ++v)
    if (glm::length(s.positions[v]) < glm::length(s.positions[best])) best = v;
  ASSERT_LT(glm::length(s.positions[best]), 1e-5f);
  const double expected = 0.5 * 3.0 / (std::numbers::pi * 4.0);
  EXPECT_NEAR(s.radiance[best].r, expected, 0.01 * expected);
  // Refined elements take their own direct light, once (not also their parent's): the same value.
  scene.render.radiosity.refine = 0.01f;
  scene.render.radiosity.refineLevels = 1;
  const RadiositySolution r = solveRadiosity(scene);
  EXPECT_GT(r.elements, s.elements);
  std::size_t near = 0;
  for (std::size_t v = 0; v < r.positions.size(); ++v)
    if (glm::length(r.positions[v]) < glm::length(r.positions[near])) near = v;
  ASSERT_LT(glm::length(r.positions[near]), 1e-5f);
  EXPECT_NEAR(r.radiance[near].r, expected, 0.01 * expected);
  // The hierarchical solver's leaves take their own direct light in place of their patch's.
  scene.render.radiosity.refine = 0.0f;
  scene.render.radiosity.solver = RadiositySolver::Hierarchical;
  scene.render.radiosity.epsilon = 1e-4f;
  scene.render.radiosity.maxDepth = 2;
  const RadiositySolution h = solveRadiosity(scene);
  near = 0;
  for (std::size_t v = 0; v < h.positions.size(); ++v)
    if (glm::length(h.positions[v]) < glm::length(h.positions[near])) near = v;
  ASSERT_LT(glm::length(h.positions[near]), 1e-5f);
  EXPECT_NEAR(h.radiance[near].r, expected, 0.01 * expected);
}
