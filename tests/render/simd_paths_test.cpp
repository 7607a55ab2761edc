// The lanes' instruction sets (lighting_batch.h) on whole images: every scene in scenes/, in every
// shading, rendered by the raster backend on each path this CPU has. SSE2 and AVX2 compute the
// same IEEE operations, so their bytes are the same; the fused paths (AVX2 with FMA, AVX-512) move
// the last bits of the lighting, which may change a channel by at most 1 level of 255, and agree
// with each other byte for byte. Their bytes do not depend on the thread count either.
#include <glint/raster.h>
#include <glint/io.h>
#include <glint/scene.h>

#include "simd_guard.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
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

}  // namespace
}  // namespace glint
