// The trace backend against POV-Ray, an independent ray tracer (tests/data/povray: the twin
// scenes, the stored references and how they were rendered).
#include <glint/compare.h>
#include <glint/io.h>
#include <glint/trace.h>

#include <gtest/gtest.h>

#include "../test_util.h"

#include <filesystem>

namespace glint {
namespace {

const std::filesystem::path kData = std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "data" / "povray";

void expectMatchesPovray(const char* name) {
  const Scene scene = loadScene(kData / (std::string(name) + ".json"));
  TraceRenderer renderer(scene, testing::withThreads(2));
  const Image traced = renderImage(renderer);
  const Image povray = readPng(kData / (std::string(name) + "_povray.png"));
  ASSERT_EQ(traced.width, povray.width);
  ASSERT_EQ(traced.height, povray.height);
  // Measured: at most 1/255 anywhere. 2/255 leaves room for another CPU's Embree code path; a
  // pixel or two may flip where a silhouette or shadow edge passes through a pixel centre.
  const ImageDiff d = compareImages(traced, povray, 2);
  EXPECT_LE(d.pixelsOver, 3) << name << ": max difference " << d.maxAbs;
  EXPECT_LT(d.meanAbs, 0.2) << name;
}

TEST(TracePovray, MirrorAndShadowsMatchPovray) { expectMatchesPovray("mirror_spheres"); }
TEST(TracePovray, GlassMatchesPovray) { expectMatchesPovray("glass_spheres"); }

}  // namespace
}  // namespace glint
