// render.normalize (OpenGL 2.1 §2.11.3) by hand: a screen-facing triangle whose vertex normals are
// all n0, lit by one directional light along the eye's +z with diffuse only, so every pixel's red
// channel is round(255 * min(1, kd * (n·L))) with n the eye normal as each mode defines it:
//   always:  N n0 / |N n0|        (GL_NORMALIZE)
//   rescale: f N n0, f = 1 / |row 3 of M^-1|   (GL_RESCALE_NORMAL)
//   off:     N n0                 (neither)
// with M the modelview's upper 3x3 and N = M^-T. The view here is a pure translation, so M is the
// object's scale. Flat, Gouraud and Phong agree, since the normal is the same at every vertex.
#include <glint/raster.h>
#include <glint/scene.h>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <memory>

namespace glint {
namespace {

// A 16x16 orthographic view of world x, y in [0, 16]; the triangle covers the centre pixel (8, 8)
// whatever the object's scale (its vertices are placed so that the scaled ones cover it).
Scene normalScene(NormalizeMode mode, Shading shading, glm::vec3 scale, glm::vec3 n0, float kd) {
  Scene s;
  s.image.width = s.image.height = 16;
  s.camera.projection = Projection::Orthographic;
  s.camera.left = 0;
  s.camera.right = 16;
  s.camera.bottom = 0;
  s.camera.top = 16;
  s.camera.near = 0.5f;
  s.camera.far = 10.0f;
  s.camera.eye = {0, 0, 1};
  s.camera.center = {0, 0, 0};
  s.lightModel.ambient = glm::vec4(0, 0, 0, 1);
  s.render.normalize = mode;
  s.render.shading = shading;
  Light l;
  l.position = {0, 0, 1, 0};
  l.diffuse = glm::vec4(1, 1, 1, 1);
  l.specular = glm::vec4(0, 0, 0, 1);
  s.lights.push_back(l);
  auto mesh = std::make_shared<Mesh>();
  // Counter-clockwise in window coordinates once scaled: (1, 1), (15, 1), (8, 15).
  for (glm::vec3 p : {glm::vec3(1, 1, 0), glm::vec3(15, 1, 0), glm::vec3(8, 15, 0)}) {
    mesh->positions.push_back(p / scale);
    mesh->normals.push_back(n0);  // as given: GL does not normalize input normals
  }
  mesh->indices = {0, 1, 2};
  Object o;
  o.mesh = mesh;
  o.worldFromObject = glm::scale(glm::mat4(1.0f), scale);
  o.material.ambient = glm::vec4(0, 0, 0, 1);
  o.material.diffuse = glm::vec4(kd, kd, kd, 1);
  o.material.specular = glm::vec4(0, 0, 0, 1);
  s.objects.push_back(o);
  return s;
}

int centre(const Scene& s) { return rasterize(s).pixel(8, 8)[0]; }

// The red channel's expected value: round(255 c), c = kd (n·L) clamped to [0, 1].
int expected(float c) { return int(std::lround(255.0 * std::clamp(double(c), 0.0, 1.0))); }

constexpr Shading kShadings[] = {Shading::Flat, Shading::Gouraud, Shading::Phong};

TEST(RasterNormalize, UniformScaleOffScalesTheDiffuseTermByTheInverseScale) {
  const glm::vec3 z(0, 0, 1);
  for (Shading sh : kShadings) {
    // Unscaled: kd = 0.4 in every mode.
    for (NormalizeMode m : {NormalizeMode::Always, NormalizeMode::Rescale, NormalizeMode::Off})
      EXPECT_NEAR(centre(normalScene(m, sh, glm::vec3(1), z, 0.4f)), expected(0.4f), 1) << int(sh);
    // glScale(0.5): N = 2 I, the normal has length 2, so "off" doubles the diffuse term (no clamp:
    // 0.8); glScale(2) halves it (0.2). "always" and "rescale" (exact for a uniform scale) keep 0.4.
    EXPECT_NEAR(centre(normalScene(NormalizeMode::Off, sh, glm::vec3(0.5f), z, 0.4f)), expected(0.8f), 1) << int(sh);
    EXPECT_NEAR(centre(normalScene(NormalizeMode::Off, sh, glm::vec3(2.0f), z, 0.4f)), expected(0.2f), 1) << int(sh);
    for (float k : {0.5f, 2.0f}) {
      EXPECT_NEAR(centre(normalScene(NormalizeMode::Always, sh, glm::vec3(k), z, 0.4f)), expected(0.4f), 1) << int(sh);
      EXPECT_NEAR(centre(normalScene(NormalizeMode::Rescale, sh, glm::vec3(k), z, 0.4f)), expected(0.4f), 1) << int(sh);
    }
    // Shrunk far enough, "off" saturates: 0.4 * 4 clamps to 1.
    EXPECT_EQ(centre(normalScene(NormalizeMode::Off, sh, glm::vec3(0.25f), z, 0.4f)), 255) << int(sh);
  }
}

TEST(RasterNormalize, RescaleDiffersFromNormalizeUnderANonUniformScale) {
  // M = diag(2, 1, 0.5), n0 = (1, 0, 1)/sqrt 2: N n0 = (0.5, 0, 2)/sqrt 2, of length 1.4577;
  // row 3 of M^-1 = (0, 0, 2), so f = 1/2.
  const glm::vec3 n0 = glm::normalize(glm::vec3(1, 0, 1));
  const glm::vec3 scale(2.0f, 1.0f, 0.5f);
  const float kd = 0.4f;
  const float always = kd * 2.0f / std::sqrt(4.25f);       // 0.388057: n.L = 2 / |(0.5, 0, 2)|
  const float rescale = kd * 0.5f * 2.0f / std::sqrt(2.0f);  // 0.282843: n.L = f * 2 / sqrt 2
  const float off = kd * 2.0f / std::sqrt(2.0f);             // 0.565685
  ASSERT_EQ(expected(always), 99);
  ASSERT_EQ(expected(rescale), 72);
  ASSERT_EQ(expected(off), 144);
  for (Shading sh : kShadings) {
    EXPECT_NEAR(centre(normalScene(NormalizeMode::Always, sh, scale, n0, kd)), 99, 1) << int(sh);
    EXPECT_NEAR(centre(normalScene(NormalizeMode::Rescale, sh, scale, n0, kd)), 72, 1) << int(sh);
    EXPECT_NEAR(centre(normalScene(NormalizeMode::Off, sh, scale, n0, kd)), 144, 1) << int(sh);
  }
}

TEST(RasterNormalize, RescaleEqualsNormalizeUnderRotationAndUniformScale) {
  // A rotated, uniformly scaled object with a tilted normal: f N n0 is unit length, as GL_NORMALIZE's.
  for (Shading sh : kShadings)
    for (float k : {0.3f, 1.7f}) {
      Scene a = normalScene(NormalizeMode::Always, sh, glm::vec3(k), glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f)), 0.7f);
      Scene r = a;
      r.render.normalize = NormalizeMode::Rescale;
      // Rotate about the view axis (the triangle stays screen-facing), about the centre pixel.
      const glm::mat4 spin = glm::translate(glm::mat4(1.0f), glm::vec3(8, 8, 0)) *
                             glm::rotate(glm::mat4(1.0f), glm::radians(25.0f), glm::vec3(0, 0, 1)) *
                             glm::translate(glm::mat4(1.0f), glm::vec3(-8, -8, 0));
      a.objects[0].worldFromObject = spin * a.objects[0].worldFromObject;
      r.objects[0].worldFromObject = a.objects[0].worldFromObject;
      const Image ia = rasterize(a), ir = rasterize(r);
      const Scene off = [&] {
        Scene o = a;
        o.render.normalize = NormalizeMode::Off;
        return o;
      }();
      EXPECT_NEAR(ia.pixel(8, 8)[0], ir.pixel(8, 8)[0], 1) << int(sh) << " scale " << k;
      EXPECT_GT(std::abs(int(ia.pixel(8, 8)[0]) - int(rasterize(off).pixel(8, 8)[0])), 40) << int(sh) << " scale " << k;
    }
}

TEST(RasterNormalize, InputNormalsAreUsedAsGiven) {
  // GL does not normalize the normal it is given: with "off" and no scale a normal of length 1/2
  // halves the diffuse term, while "always" renormalizes it after the transform.
  for (Shading sh : kShadings) {
    EXPECT_NEAR(centre(normalScene(NormalizeMode::Off, sh, glm::vec3(1), glm::vec3(0, 0, 0.5f), 0.4f)), expected(0.2f), 1);
    EXPECT_NEAR(centre(normalScene(NormalizeMode::Always, sh, glm::vec3(1), glm::vec3(0, 0, 0.5f), 0.4f)), expected(0.4f), 1);
  }
}

TEST(RasterNormalize, OffBrightensTheSpecularHighlightOfAShrunkObject) {
  // Blinn-Phong with the light and the infinite viewer both along +z: h = (0, 0, 1), n.h = |n|.
  // Under glScale(0.8) with "off", n.h = 1.25 and 1.25^8 = 5.96: the specular term saturates
  // where the normalized one gives ks = 0.15.
  for (Shading sh : kShadings) {
    Scene s = normalScene(NormalizeMode::Always, sh, glm::vec3(0.8f), glm::vec3(0, 0, 1), 0.0f);
    s.lights[0].specular = glm::vec4(1, 1, 1, 1);
    s.objects[0].material.specular = glm::vec4(0.15f, 0.15f, 0.15f, 1);
    s.objects[0].material.shininess = 8.0f;
    EXPECT_NEAR(centre(s), expected(0.15f), 1);
    s.render.normalize = NormalizeMode::Off;
    EXPECT_NEAR(centre(s), expected(0.15f * std::pow(1.25f, 8.0f)), 1);
  }
}

}  // namespace
}  // namespace glint
