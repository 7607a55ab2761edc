// The lanes' instruction sets (lighting_batch.h) on whole images: every scene in scenes/, in every
// shading, rendered by the raster backend on each path this CPU has. SSE2 and AVX2 compute the
// same IEEE operations, so their bytes are the same; the fused paths (AVX2 with FMA, AVX-512) move
// the last bits of the lighting, which may change a channel by at most 1 level of 255, and agree
// with each other byte for byte. Their bytes do not depend on the thread count either.
#include <glint/raster.h>
#include <glint/io.h>
#include <glint/scene.h>
#include <glint/shapes.h>

#include "simd_guard.h"
#include "test_util.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace glint {
namespace {

namespace fs = std::filesystem;

Image renderOn(SimdPath path, const Scene& s, int threads = 2) {
  const ScopedSimd pin(path);
  RasterOptions o;
  o.threads = threads;
  return rasterize(s, o);
}

Film filmOn(SimdPath path, const Scene& s) {
  const ScopedSimd pin(path);
  Film film;
  RasterRenderer(s).render(film);
  return film;
}

std::vector<std::uint32_t> itemsOn(SimdPath path, const Scene& s) {
  const ScopedSimd pin(path);
  std::vector<std::uint32_t> items;
  RasterRenderer(s).renderItems(items);
  return items;
}

TEST(SimdPaths, EverySceneOnEveryPathWithinOneLevel) {
  const std::vector<fs::path> files = glint::testing::sceneFiles(fs::path(GLINT_SOURCE_DIR) / "scenes");
  ASSERT_GE(files.size(), 20u);
  const bool avx2 = simdSupported(SimdPath::Avx2), fma = simdSupported(SimdPath::Avx2Fma),
             avx512 = simdSupported(SimdPath::Avx512);
  if (!avx2) GTEST_SKIP() << "this CPU has SSE2 only: one path, nothing to compare";
  std::size_t pixels = 0, changed = 0;
  int images = 0;
  for (const fs::path& file : files) {
    Scene base = loadScene(file);
    // A quarter of the size (at least 64), the aspect kept: every feature, less time.
    const int w = std::max(64, base.image.width / 4);
    base.image.height = std::max(1, int(std::lround(double(base.image.height) * w / base.image.width)));
    base.image.width = w;
    if (base.camera.fit) fitSceneCamera(base);
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      Scene s = base;
      s.render.shading = shading;
      for (Object& o : s.objects) o.shading.reset();
      const std::string where = file.filename().string() + " " + nameOf(shading);
      const Image reference = renderOn(SimdPath::Sse2, s);
      const Image wide = renderOn(SimdPath::Avx2, s);
      ASSERT_EQ(wide.rgba, reference.rgba) << where << ": AVX2 is not SSE2's bytes";
      ++images;
      if (!fma) continue;
      const Image fused = renderOn(SimdPath::Avx2Fma, s);
      ASSERT_EQ(fused.rgba.size(), reference.rgba.size());
      int worst = 0;
      for (std::size_t i = 0; i < fused.rgba.size(); i += 4) {
        bool differs = false;
        for (std::size_t k = 0; k < 4; ++k) {
          const int d = std::abs(int(fused.rgba[i + k]) - int(reference.rgba[i + k]));
          worst = std::max(worst, d);
          differs |= d != 0;
        }
        changed += differs;
      }
      pixels += fused.rgba.size() / 4;
      EXPECT_LE(worst, 1) << where << ": the FMA path is more than 1/255 from SSE2's image";
      if (avx512) {
        ASSERT_EQ(renderOn(SimdPath::Avx512, s).rgba, fused.rgba) << where << ": AVX-512 is not AVX2 with FMA's bytes";
      }
      if (shading == Shading::Phong) {
        ASSERT_EQ(renderOn(bestSimd(), s, 1).rgba, renderOn(bestSimd(), s, 3).rgba) << where << ": 1 thread against 3";
      }
    }
  }
  std::printf("[ simd     ] %d images on SSE2 = AVX2%s; fused: %zu of %zu pixels moved by one level\n", images,
              avx512 ? ", AVX2 with FMA = AVX-512" : "", changed, pixels);
}

// A mesh of n random triangles inside [-1, 1]^2 x [-0.5, 0.5] (so they overlap in depth and cross
// tile and cell edges), their sizes spread over three orders of magnitude: sub-pixel slivers and
// triangles of a pixel or two (many cover no pixel centre), triangles up to 8 pixels wide (two rows
// per AVX-512 step), small ones up to 64 pixels, and large ones across tiles. Vertex colours
// random; the normals face the camera.
std::shared_ptr<Mesh> randomTriangles(int n, unsigned seed) {
  auto mesh = std::make_shared<Mesh>();
  std::srand(seed);
  auto uniform = [](float lo, float hi) { return lo + (hi - lo) * float(std::rand()) / float(RAND_MAX); };
  const float sizes[] = {0.004f, 0.004f, 0.004f, 0.02f, 0.02f, 0.02f, 0.06f, 0.06f, 0.06f, 0.3f};  // 250 px span 2
  for (int i = 0; i < n; ++i) {
    const bool large = i % 100 == 0;  // behind the others, so that they stay visible
    const float size = large ? 1.2f : sizes[i % 10];
    const glm::vec3 c(uniform(-1, 1), uniform(-1, 1), large ? -0.6f : uniform(-0.4f, 0.5f));
    for (int k = 0; k < 3; ++k) {
      mesh->positions.push_back(c + glm::vec3(uniform(-size, size), uniform(-size, size), uniform(-0.2f, 0.2f)));
      mesh->normals.push_back(glm::vec3(0, 0, 1));
      mesh->colors.push_back(glm::vec4(uniform(0, 1), uniform(0, 1), uniform(0, 1), uniform(0.5f, 1)));
      mesh->indices.push_back(std::uint32_t(3 * i + k));
    }
  }
  return mesh;
}

// The AVX-512 coverage, Gouraud spans, fills and run search (the raster's own, used when the lanes'
// path is AVX-512) against the scalar and AVX2 loops, byte for byte: unlit triangles (their colours
// exact, so no lighting difference between the paths) of every size, flat and Gouraud, to bytes and
// to linear floats, and the item buffer (visibility alone); then lit ones under light culling (runs
// split at cell edges), against AVX2 with FMA, whose lighting is AVX-512's bit for bit.
TEST(SimdPaths, RasterSpansOnAvx512AreTheScalarSpans) {
  if (!simdSupported(SimdPath::Avx512)) GTEST_SKIP() << "this CPU has no AVX-512";
  Scene s;
  s.image.width = 250;
  s.image.height = 200;  // partial tiles at the right and the bottom
  s.image.background = {0.1f, 0.2f, 0.3f, 1.0f};
  s.camera.eye = {0.3f, -0.2f, 3.0f};  // perspective, off axis: 1/w varies across each triangle
  Object o;
  o.mesh = randomTriangles(3000, 7);
  o.lighting = false;
  s.objects.push_back(o);
  s.render.cull = Cull::None;
  for (Shading shading : {Shading::Flat, Shading::Gouraud}) {
    s.render.shading = shading;
    const std::string where = std::string("unlit ") + nameOf(shading);
    const Image scalar = renderOn(SimdPath::Sse2, s), wide = renderOn(SimdPath::Avx512, s);
    ASSERT_EQ(wide.rgba, scalar.rgba) << where << ": AVX-512 spans are not the scalar bytes";
    ASSERT_EQ(filmOn(SimdPath::Sse2, s).rgba, filmOn(SimdPath::Avx512, s).rgba) << where << ": AVX-512 is not the scalar film";
  }
  const std::vector<std::uint32_t> itemsScalar = itemsOn(SimdPath::Sse2, s);
  ASSERT_EQ(itemsOn(SimdPath::Avx512, s), itemsScalar) << "AVX-512 coverage is not the scalar coverage";
  // Some background, and many triangles visible.
  const auto background = std::count(itemsScalar.begin(), itemsScalar.end(), RasterRenderer::kNoItem);
  EXPECT_GT(background, 100) << "no background to fill";
  EXPECT_LT(background, std::ptrdiff_t(itemsScalar.size() / 2)) << "too little covered";
  std::vector<bool> seen(3000);
  for (std::uint32_t item : itemsScalar)
    if (item != RasterRenderer::kNoItem) seen[item] = true;
  EXPECT_GT(std::count(seen.begin(), seen.end(), true), 1000) << "too few triangles visible to test coverage";

  // Lit, with light culling: every run also ends at a 16-pixel cell's edge.
  s.objects[0].lighting = true;
  for (int i = 0; i < 6; ++i) {
    Light l;
    l.position = glm::vec4(-1.0f + 0.4f * float(i), 0.3f * float(i % 3) - 0.3f, 0.8f, 1.0f);
    l.range = 0.9f;
    s.lights.push_back(l);
  }
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    s.render.shading = shading;
    const Image fused = renderOn(SimdPath::Avx2Fma, s), wide = renderOn(SimdPath::Avx512, s);
    ASSERT_EQ(wide.rgba, fused.rgba) << "lit, culled " << nameOf(shading) << ": AVX-512 is not AVX2 with FMA's bytes";
  }
  {
    const ScopedSimd pin(SimdPath::Avx512);
    RasterRenderer r(s);
    Image im;
    r.render(im);
    const std::vector<std::uint32_t>& counts = r.lightListCounts();
    ASSERT_FALSE(counts.empty()) << "light culling was off";
    EXPECT_LT(*std::min_element(counts.begin(), counts.end()), 6u) << "no cell culled a light";
  }
}

// A lit mesh for the vertex and set-up stages on AVX-512 (16 vertices, then 8 triangles, per
// step): a wavy grid of n x n vertices, jittered, reaching past the view at the right, the top and
// the bottom, with a spike through the near plane (clipped triangles among unclipped ones, so the
// set-up's batches break), its normals
// of random length and direction (some zero), and two materials, one per vertex block of 16 for
// most of it and alternating per vertex for a part (blocks of mixed materials); squares of 6 x 6
// quads alternate their winding, so each facing is culled in a checkerboard.
std::shared_ptr<Mesh> litGrid(int n, unsigned seed) {
  auto mesh = std::make_shared<Mesh>();
  std::srand(seed);
  auto uniform = [](float lo, float hi) { return lo + (hi - lo) * float(std::rand()) / float(RAND_MAX); };
  Material red, blue;
  red.diffuse = {0.9f, 0.2f, 0.1f, 1.0f};
  red.specular = {0.5f, 0.5f, 0.5f, 1.0f};
  red.shininess = 20.0f;
  blue.diffuse = {0.1f, 0.3f, 0.9f, 0.7f};
  blue.emission = {0.05f, 0.0f, 0.05f, 1.0f};
  mesh->materials = {red, blue};
  mesh->materialNames = {"red", "blue"};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * n + i;
      const float x = -0.6f + 3.2f * float(i) / float(n - 1) + uniform(-0.01f, 0.01f);
      const float y = -1.4f + 2.8f * float(j) / float(n - 1) + uniform(-0.01f, 0.01f);
      const bool spike = (x - 0.4f) * (x - 0.4f) + (y - 0.2f) * (y - 0.2f) < 0.03f;  // through the near plane
      const float z = spike ? 4.5f : 0.5f * std::sin(3.0f * x) * std::cos(2.0f * y) + uniform(-0.05f, 0.05f);
      mesh->positions.push_back({x, y, z});
      const glm::vec3 nrm = v % 37 == 0 ? glm::vec3(0.0f) : glm::vec3(uniform(-1, 1), uniform(-1, 1), uniform(0.2f, 2.0f));
      mesh->normals.push_back(nrm);
      mesh->vertexMaterial.push_back(std::uint16_t(v < n * n / 4 ? v % 2 : (v / 16) % 2));
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const std::uint32_t a = std::uint32_t(j * n + i), b = a + 1, c = a + std::uint32_t(n), d = c + 1;
      if ((i / 6 + j / 6) % 2 == 0)  // a checkerboard of both windings: each cull mode removes half
        for (std::uint32_t k : {a, b, d, a, d, c}) mesh->indices.push_back(k);
      else
        for (std::uint32_t k : {a, d, b, a, c, d}) mesh->indices.push_back(k);
    }
  return mesh;
}

// The vertex stage 16 vertices at a time and the set-up 8 triangles at a time (AVX-512) against
// the scalar stages: the item buffer (which triangle covers each pixel: clipping, culling, the
// edges, the sub-pixel rejection and depth) against SSE2's, and the lit images (vertex lighting of
// the positions and normals they compute) against AVX2 with FMA, whose lighting is AVX-512's bit
// for bit; under every normalize mode, one- and two-sided, each cull mode, flat and Gouraud.
TEST(SimdPaths, GeometryOnAvx512IsTheScalarGeometry) {
  if (!simdSupported(SimdPath::Avx512)) GTEST_SKIP() << "this CPU has no AVX-512";
  Scene s;
  s.image.width = 200;
  s.image.height = 170;
  s.camera.eye = {0.2f, -0.3f, 3.0f};  // the grid's spike reaches behind it
  s.camera.near = 0.05f;
  Object o;
  o.mesh = litGrid(120, 11);
  o.useMeshMaterials = true;
  o.worldFromObject = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 1.3f, 0.8f));  // a normal matrix that is not a rotation
  s.objects.push_back(o);
  for (int i = 0; i < 3; ++i) {
    Light l;
    l.position = glm::vec4(-0.5f + 1.2f * float(i), 0.5f, 2.0f, i == 2 ? 0.0f : 1.0f);
    l.diffuse = glm::vec4(0.8f);
    l.specular = glm::vec4(0.6f);
    s.lights.push_back(l);
  }
  int compared = 0;
  for (Cull cull : {Cull::None, Cull::Back, Cull::Front}) {
    s.render.cull = cull;
    const std::vector<std::uint32_t> items = itemsOn(SimdPath::Sse2, s);
    ASSERT_EQ(itemsOn(SimdPath::Avx512, s), items) << "cull " << int(cull) << ": AVX-512 geometry is not the scalar geometry";
    const auto background = std::count(items.begin(), items.end(), RasterRenderer::kNoItem);
    EXPECT_GT(background, std::ptrdiff_t(items.size() / 20)) << "no background at the left";
    EXPECT_LT(background, std::ptrdiff_t(items.size() * 3 / 4)) << "too little of the grid is visible";
    for (NormalizeMode normalize : {NormalizeMode::Always, NormalizeMode::Rescale, NormalizeMode::Off})
      for (bool twoSide : {false, true})
        for (Shading shading : {Shading::Flat, Shading::Gouraud}) {
          s.render.normalize = normalize;
          s.lightModel.twoSide = twoSide;
          s.render.shading = shading;
          const Image fused = renderOn(SimdPath::Avx2Fma, s), wide = renderOn(SimdPath::Avx512, s);
          ASSERT_EQ(wide.rgba, fused.rgba) << "cull " << int(cull) << ", normalize " << int(normalize) << ", two-sided "
                                           << twoSide << ", " << nameOf(shading) << ": AVX-512 is not AVX2 with FMA's bytes";
          ++compared;
        }
  }
  EXPECT_EQ(compared, 36);
}

// A frame of many small triangles: one sphere of 262,144 triangles (bench/scenes/spheres.json's
// lights and material) filling a 1024 x 1024 view, 259,299 triangle records after set-up (counted),
// over the count (128k) above which the resolve prefetches each run's planes two rows ahead. The
// prefetching only reads ahead, so the images are those of every other frame: AVX-512's item
// buffer is SSE2's, AVX-512's Gouraud and Phong bytes are AVX2 with FMA's, and one thread gives
// two threads' bytes. Under the sanitizers this runs the prefetching loop's reads of the records.
TEST(SimdPaths, DenseFrameOverThePrefetchThreshold) {
  Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "bench/scenes/spheres.json");
  Object o = s.objects.front();
  o.sphere.reset();
  o.mesh = std::make_shared<Mesh>(makeSphere(3.0f, 8, SphereBase::Tetrahedron, SphereNormals::Vertex));
  o.worldFromObject = glm::mat4(1.0f);
  s.objects = {o};
  s.image.width = s.image.height = 1024;
  ASSERT_EQ(o.mesh->indices.size(), 3u * 262144u);
  const SimdPath best = bestSimd();
  const std::vector<std::uint32_t> items = itemsOn(SimdPath::Sse2, s);
  const auto background = std::count(items.begin(), items.end(), RasterRenderer::kNoItem);
  EXPECT_GT(background, std::ptrdiff_t(items.size() / 10)) << "the sphere should leave the corners empty";
  EXPECT_LT(background, std::ptrdiff_t(items.size() / 2)) << "the sphere should fill most of the view";
  if (best != SimdPath::Sse2) {
    EXPECT_EQ(itemsOn(best, s), items) << simdName(best) << " items are not SSE2's";
  }
  for (Shading shading : {Shading::Gouraud, Shading::Phong}) {
    s.render.shading = shading;
    const Image image = renderOn(best, s, 2);
    EXPECT_EQ(renderOn(best, s, 1).rgba, image.rgba) << nameOf(shading) << ": 1 thread against 2";
    if (best == SimdPath::Avx512) {
      EXPECT_EQ(renderOn(SimdPath::Avx2Fma, s, 2).rgba, image.rgba) << nameOf(shading) << ": AVX-512 against AVX2 with FMA";
    }
  }
}

}  // namespace
}  // namespace glint
