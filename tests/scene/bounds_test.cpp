// World-space bounds and camera "fit": the eye distance, near/far and the orthographic box against
// values worked out by hand, and the fitted sphere's silhouette inside the image.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/scene.h>

#include <gtest/gtest.h>

#include <glm/gtc/constants.hpp>

#include <cmath>
#include <string>

namespace glint {
namespace {

Scene parse(const std::string& text) { return parseScene(text, "scene.json", "."); }

std::string errorOf(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

void expectVec(glm::vec3 got, glm::vec3 want, float tol) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

// A sphere of radius 2 at (1, 2, 3) seen through fovy 60 in a 400x200 image: the vertical half-angle
// (30 degrees) is the smaller (the horizontal is atan(2 tan 30) = 49.1), so d = 2 / sin(0.95 * 30)
// = 2 / sin(28.5) = 4.191477; near = d - 1.05 * 2 = 2.091477, far = d + 2.1 = 6.291477.
constexpr const char* kWideSphere = R"({
  "image": {"width": 400, "height": 200},
  "camera": {"eye": [1, 2, 40], "center": [1, 2, 30], "fovy": 60, "fit": true},
  "objects": [{"shape": {"type": "sphere", "center": [1, 2, 3], "radius": 2}}]})";

TEST(Bounds, ExactSphereBoxIsTheSphereNotItsTessellation) {
  const Scene s = parse(kWideSphere);
  const Bounds b = sceneBounds(s);
  expectVec(b.lo, {-1, 0, 1}, 1e-6f);
  expectVec(b.hi, {3, 4, 5}, 1e-6f);
  const BoundingSphere bs = sceneBoundingSphere(s);
  expectVec(bs.center, {1, 2, 3}, 1e-6f);
  EXPECT_NEAR(bs.radius, 2.0f, 1e-5f);
}

TEST(Bounds, ScaledSphereAndTransformedBox) {
  // A unit sphere stretched 3x along y and moved by (0, 0, 5): box y in [-3, 3]; radius 3.
  const Scene s = parse(R"({"objects": [
      {"shape": {"type": "sphere"}, "transform": [{"translate": [0, 0, 5]}, {"scale": [1, 3, 1]}]}]})");
  const Bounds b = sceneBounds(s);
  expectVec(b.lo, {-1, -3, 4}, 1e-5f);
  expectVec(b.hi, {1, 3, 6}, 1e-5f);
  EXPECT_NEAR(sceneBoundingSphere(s).radius, 3.0f, 1e-4f);
  // A 2x4x4 box rotated 90 degrees about z (x -> y) and moved by (10, 0, 0): 4 wide, 2 tall.
  const Scene t = parse(R"({"objects": [
      {"shape": {"type": "cube", "size": [2, 4, 4]}, "transform": [{"translate": [10, 0, 0]}, {"rotate": [90, 0, 0, 1]}]}]})");
  const Bounds c = objectBounds(t.objects[0]);
  expectVec(c.lo, {8, -1, -2}, 1e-5f);
  expectVec(c.hi, {12, 1, 2}, 1e-5f);
  EXPECT_NEAR(sceneBoundingSphere(t).radius, 3.0f, 1e-5f);  // half-diagonal sqrt(1 + 4 + 4)
}

TEST(CameraFit, PerspectiveUsesTheSmallerHalfAngle) {
  const Camera c = parse(kWideSphere).camera;
  const float d = 2.0f / std::sin(0.95f * glm::radians(30.0f));
  EXPECT_NEAR(d, 4.191477f, 1e-5f);
  expectVec(c.eye, {1, 2, 3 + 4.191477f}, 1e-4f);
  expectVec(c.center, {1, 2, 3}, 1e-6f);
  EXPECT_NEAR(c.near, 2.091477f, 1e-4f);
  EXPECT_NEAR(c.far, 6.291477f, 1e-4f);
  EXPECT_EQ(c.fovy, 60.0f);
  EXPECT_FALSE(c.aspect.has_value());

  // Tall (200x400): the horizontal half-angle atan(0.5 tan 30) = 16.1021 degrees is the smaller:
  // d = 2 / sin(0.95 * 16.1021) = 7.580849.
  std::string tall = kWideSphere;
  tall.replace(tall.find("400"), 3, "200");
  tall.replace(tall.find("\"height\": 200"), 13, "\"height\": 400");
  const Camera t = parse(tall).camera;
  EXPECT_NEAR(glm::length(t.eye - t.center), 7.580849f, 1e-4f);
  expectVec(glm::normalize(t.center - t.eye), {0, 0, -1}, 1e-6f);  // the direction is kept
}

TEST(CameraFit, FittedSphereSilhouetteIsInsideTheImage) {
  const Scene s = parse(kWideSphere);
  const glm::mat4 clipFromWorld = s.camera.clipFromEye(400, 200) * s.camera.eyeFromWorld();
  // The silhouette's angular radius is 0.95 * 30 degrees: its top at NDC y = tan(28.5) / tan(30).
  const float want = std::tan(0.95f * glm::radians(30.0f)) / std::tan(glm::radians(30.0f));
  EXPECT_NEAR(want, 0.940427f, 1e-5f);
  float maxY = 0.0f, maxX = 0.0f;
  for (int i = 0; i <= 180; ++i)
    for (int j = 0; j < 360; ++j) {
      const float th = glm::radians(float(i)), ph = glm::radians(float(j));
      const glm::vec3 p = glm::vec3(1, 2, 3) + 2.0f * glm::vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      const glm::vec4 clip = clipFromWorld * glm::vec4(p, 1.0f);
      ASSERT_GT(clip.w, 0.0f);
      ASSERT_LE(std::fabs(clip.z / clip.w), 1.0f);  // between near and far
      maxX = std::max(maxX, std::fabs(clip.x / clip.w));
      maxY = std::max(maxY, std::fabs(clip.y / clip.w));
    }
  EXPECT_NEAR(maxY, want, 2e-3f);
  EXPECT_LT(maxX, 0.5f);  // the wide image leaves room at the sides
}

TEST(CameraFit, OrthographicSetsTheBoxFromTheSphere) {
  // The 2x4x4 box: r = 3. The box keeps its 2:1 ratio, its smaller half-extent r / 0.95 = 3.157895;
  // the eye at 2r = 6 from the centre, near = 6 - 3.15, far = 6 + 3.15.
  const Scene s = parse(R"({
    "camera": {"eye": [0, 0, 0], "center": [0, 0, -1], "projection": "orthographic",
               "left": -2, "right": 2, "bottom": -1, "top": 1, "fit": true},
    "objects": [{"shape": {"type": "cube", "size": [2, 4, 4]}, "transform": [{"translate": [0, 0, -20]}]}]})");
  const Camera& c = s.camera;
  expectVec(c.eye, {0, 0, -14}, 1e-4f);
  expectVec(c.center, {0, 0, -20}, 1e-6f);
  EXPECT_NEAR(c.left, -6.315789f, 1e-4f);
  EXPECT_NEAR(c.right, 6.315789f, 1e-4f);
  EXPECT_NEAR(c.bottom, -3.157895f, 1e-4f);
  EXPECT_NEAR(c.top, 3.157895f, 1e-4f);
  EXPECT_NEAR(c.near, 2.85f, 1e-4f);
  EXPECT_NEAR(c.far, 9.15f, 1e-4f);
}

TEST(CameraFit, Errors) {
  EXPECT_EQ(errorOf(R"({"camera": {"fit": true}})"),
            "scene.json: /camera/fit: the scene has no triangles to fit the camera to");
  EXPECT_EQ(errorOf(R"({"camera": {"fit": true, "near": 1}, "objects": [{"shape": {"type": "sphere"}}]})"),
            "scene.json: /camera/near: \"fit\": true sets near from the scene's bounds; remove one of them");
  EXPECT_EQ(errorOf(R"({"camera": {"fit": 1}, "objects": [{"shape": {"type": "sphere"}}]})").find("scene.json: /camera/fit: "), 0u);
}

}  // namespace
}  // namespace glint
