// render.normalize against Mesa's GL_NORMALIZE and GL_RESCALE_NORMAL (OpenGL 2.1 §2.11.3), on the
// differential scenes 18 (scaled spheres) and 19 (rotated, uniformly and non-uniformly scaled
// spheres) rendered in all three modes. Each glint mode must match Mesa in the same mode within the
// suite's tolerance, and must NOT match Mesa in the modes that should differ: "off" against
// GL_NORMALIZE on every scaled object, "rescale" against GL_NORMALIZE on the non-uniformly scaled
// one only. Without the second half, a mode that silently behaved as "always" would pass.
#include "mesa_gl.h"
#include "mesa_test_util.h"

#include <glint/io.h>
#include <glint/raster.h>

#include <GL/gl.h>
#include <GL/glext.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace glint::mesa::test {
namespace {

constexpr int kTolerance = 3;              // per channel, in 1/255, as differential_test.cpp
constexpr double kMaxOverFraction = 0.01;  // of pixels
constexpr double kMaxMeanAbs = 0.5;        // in 1/255

constexpr NormalizeMode kModes[] = {NormalizeMode::Always, NormalizeMode::Rescale, NormalizeMode::Off};

Scene withMode(Scene s, NormalizeMode mode) {
  s.render.normalize = mode;
  return s;
}

bool agrees(const DiffStats& d) { return d.overFraction <= kMaxOverFraction && d.meanAbs <= kMaxMeanAbs; }

void print(const char* scene, NormalizeMode glintMode, NormalizeMode mesaMode, const DiffStats& d) {
  std::printf("[ normalize] %s: glint %-7s vs Mesa %-7s: %7.3f%% of pixels over %d/255, mean |diff| %7.4f/255, max %3d/255\n",
              scene, nameOf(glintMode), nameOf(mesaMode), 100.0 * d.overFraction, kTolerance, d.meanAbs, d.maxAbs);
}

// applySceneState sets exactly the GL state the scene asks for.
TEST(MesaNormalize, SceneStateSetsGlNormalizeAndRescaleNormal) {
  MesaContext& ctx = MesaContext::instance();
  ctx.bindFramebuffer(8, 8);
  for (NormalizeMode mode : kModes) {
    Scene s;
    s.render.normalize = mode;
    applySceneState(s, ctx.maxLights());
    EXPECT_EQ(glIsEnabled(GL_NORMALIZE) == GL_TRUE, mode == NormalizeMode::Always) << nameOf(mode);
    EXPECT_EQ(glIsEnabled(GL_RESCALE_NORMAL) == GL_TRUE, mode == NormalizeMode::Rescale) << nameOf(mode);
  }
}

// Every (glint mode, Mesa mode) pair on one scene; `shouldAgree(glint, mesa)` says which pairs must
// match. Returns nothing: the expectations are the test.
template <class Pred>
void checkPairs(const char* file, Pred shouldAgree) {
  const Scene base = loadScene(sceneDir() / file);
  Image mesa[3], glint[3];
  for (int i = 0; i < 3; ++i) {
    mesa[i] = renderWithMesa(withMode(base, kModes[i]));
    glint[i] = rasterize(withMode(base, kModes[i]));
  }
  for (int g = 0; g < 3; ++g)
    for (int m = 0; m < 3; ++m) {
      const DiffStats d = compareImages(glint[g], mesa[m], kTolerance);
      print(file, kModes[g], kModes[m], d);
      if (shouldAgree(kModes[g], kModes[m]))
        EXPECT_TRUE(agrees(d)) << file << ": glint " << nameOf(kModes[g]) << " vs Mesa " << nameOf(kModes[m]) << ": "
                               << 100.0 * d.overFraction << "% over, mean " << d.meanAbs << "/255";
      else
        // Far outside the tolerance (either limit, as the differential test fails on either), so
        // that the differential test of the scene fails when a mode behaves as another.
        EXPECT_TRUE(d.overFraction > 5.0 * kMaxOverFraction || d.meanAbs > 4.0 * kMaxMeanAbs)
            << file << ": glint " << nameOf(kModes[g]) << " vs Mesa " << nameOf(kModes[m]) << " should differ, but only "
            << 100.0 * d.overFraction << "% of pixels are over, mean " << d.meanAbs << "/255";
    }
}

// Scene 18: every object is scaled, so no two modes light alike... except "rescale" and "always"
// on the two uniformly scaled spheres; the squashed (non-uniform) one tells them apart.
TEST(MesaNormalize, Scene18EachModeMatchesOnlyItself) {
  checkPairs("18_normalize_off.json", [](NormalizeMode g, NormalizeMode m) { return g == m; });
}

// Scene 19 likewise; its camera is off-axis, so the modelview carries a rotation too.
TEST(MesaNormalize, Scene19EachModeMatchesOnlyItself) {
  checkPairs("19_normalize_rescale.json", [](NormalizeMode g, NormalizeMode m) { return g == m; });
}

}  // namespace
}  // namespace glint::mesa::test
