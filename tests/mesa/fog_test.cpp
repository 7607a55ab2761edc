// Which fog coordinate Mesa uses for legacy GL (OpenGL 2.1 §3.10 allows the eye-plane distance
// |z_eye| as an approximation of the Euclidean distance), pinned two ways: Mesa reports its fog
// distance mode (NV_fog_distance), and an image of a wide-angle scene rendered with Mesa switched to
// the Euclidean (radial) distance no longer matches glint, while Mesa's default does (the
// differential suite, scenes 15-17).
#include "mesa_gl.h"
#include "mesa_test_util.h"

#include <glint/io.h>
#include <glint/raster.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>

#ifndef GL_FOG_DISTANCE_MODE_NV
#define GL_FOG_DISTANCE_MODE_NV 0x855A
#define GL_EYE_RADIAL_NV 0x855B
#define GL_EYE_PLANE_ABSOLUTE_NV 0x855C
#endif

namespace glint::mesa::test {
namespace {

bool hasExtension(const char* name) {
  GLint n = 0;
  glGetIntegerv(GL_NUM_EXTENSIONS, &n);
  for (GLint i = 0; i < n; ++i) {
    const GLubyte* e = glGetStringi(GL_EXTENSIONS, GLuint(i));
    if (e && std::strcmp(reinterpret_cast<const char*>(e), name) == 0) return true;
  }
  return false;
}

// renderWithMesa() with Mesa's fog distance mode set after the scene state.
Image renderWithFogDistance(const Scene& scene, GLint mode) {
  MesaContext& ctx = MesaContext::instance();
  ctx.bindFramebuffer(scene.image.width, scene.image.height);
  applySceneState(scene, ctx.maxLights());
  glFogi(GL_FOG_DISTANCE_MODE_NV, mode);
  SceneBuffers buffers(scene);
  clearFrame();
  buffers.draw(scene);
  finishFrame();
  Image out = ctx.readPixels();
  glFogi(GL_FOG_DISTANCE_MODE_NV, GL_EYE_PLANE_ABSOLUTE_NV);
  return out;
}

TEST(MesaFog, DefaultDistanceIsTheEyePlane) {
  MesaContext::instance().bindFramebuffer(8, 8);
  if (!hasExtension("GL_NV_fog_distance")) GTEST_SKIP() << "Mesa without GL_NV_fog_distance";
  GLint mode = 0;
  glGetIntegerv(GL_FOG_DISTANCE_MODE_NV, &mode);
  std::printf("[ fog      ] GL_FOG_DISTANCE_MODE_NV = 0x%04x (GL_EYE_PLANE_ABSOLUTE_NV = 0x%04x)\n", unsigned(mode),
              unsigned(GL_EYE_PLANE_ABSOLUTE_NV));
  EXPECT_EQ(mode, GL_EYE_PLANE_ABSOLUTE_NV);
}

// glint (|z_eye|) against Mesa's default and against Mesa with the Euclidean distance: the first
// agrees within the suite's tolerance, the second not (the scene's 80 degree view makes the two
// distances differ by up to ~30% at the image's corners).
TEST(MesaFog, GlintMatchesTheEyePlaneNotTheRadialDistance) {
  MesaContext::instance().bindFramebuffer(8, 8);
  if (!hasExtension("GL_NV_fog_distance")) GTEST_SKIP() << "Mesa without GL_NV_fog_distance";
  const Scene scene = loadScene(sceneDir() / "15_fog_linear.json");
  const Image glint = rasterize(scene);
  const DiffStats plane = compareImages(glint, renderWithFogDistance(scene, GL_EYE_PLANE_ABSOLUTE_NV), 3);
  const DiffStats radial = compareImages(glint, renderWithFogDistance(scene, GL_EYE_RADIAL_NV), 3);
  std::printf("[ fog      ] glint vs Mesa eye-plane |z|: %.4f%% over 3/255, mean %.4f/255, max %d/255\n",
              100.0 * plane.overFraction, plane.meanAbs, plane.maxAbs);
  std::printf("[ fog      ] glint vs Mesa radial:        %.4f%% over 3/255, mean %.4f/255, max %d/255\n",
              100.0 * radial.overFraction, radial.meanAbs, radial.maxAbs);
  EXPECT_LE(plane.overFraction, 0.01);
  EXPECT_LE(plane.meanAbs, 0.5);
  EXPECT_GT(radial.overFraction, 0.05);
}

}  // namespace
}  // namespace glint::mesa::test
