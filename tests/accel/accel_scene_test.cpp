// The Embree scene: exact spheres (grazing rays, rays leaving the surface, non-uniform scale,
// far-away rays) and triangle copies, against hand-computed geometry.
#include "accel/accel_scene.h"

#include <glint/io.h>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace glint {
namespace {

using accel::AccelScene;
using accel::Ray;

Scene sphereScene(const glm::mat4& worldFromObject, float radius = 1.0f) {
  Scene s;
  Object o;
  o.name = "ball";
  Sphere sphere;
  sphere.radius = radius;
  o.sphere = sphere;
  o.worldFromObject = worldFromObject;
  s.objects.push_back(o);
  return s;
}

Ray ray(glm::vec3 o, glm::vec3 d) {
  Ray r;
  r.origin = o;
  r.direction = d;
  return r;
}

TEST(AccelSphere, HitsTheExactSurfaceNotATessellation) {
  Scene s = sphereScene(glm::mat4(1.0f));
  AccelScene a(s);
  // Straight on: t = 5 - 1; a tessellation at any subdivision would give a larger t off the vertices.
  const accel::Hit h = a.intersect(ray({0.3f, 0.2f, 5.0f}, {0, 0, -1}));
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.t, 5.0f - std::sqrt(1.0f - 0.09f - 0.04f), 2e-6f);
  const accel::SurfacePoint sp = a.surface(ray({0.3f, 0.2f, 5.0f}, {0, 0, -1}), h);
  EXPECT_NEAR(glm::length(sp.position), 1.0f, 1e-6f);
  EXPECT_NEAR(glm::dot(sp.geometricNormal, glm::normalize(sp.position)), 1.0f, 1e-6f);
  EXPECT_TRUE(sp.frontFacing);
}

TEST(AccelSphere, GrazingRays) {
  Scene s = sphereScene(glm::mat4(1.0f), 2.0f);
  AccelScene a(s);
  // Rays parallel to z at distance 2(1 - 1e-5) hit, at 2(1 + 1e-5) miss.
  const accel::Hit in = a.intersect(ray({2.0f * (1.0f - 1e-5f), 0.0f, 10.0f}, {0, 0, -1}));
  ASSERT_TRUE(in.found());
  EXPECT_NEAR(in.t, 10.0f, 0.02f);  // the chord is short: t = 10 - 2 sqrt(2e-5) ~ 9.991
  EXPECT_FALSE(a.intersect(ray({2.0f * (1.0f + 1e-5f), 0.0f, 10.0f}, {0, 0, -1})).found());
}

TEST(AccelSphere, RaysLeavingTheSurfaceDoNotHitItAgain) {
  Scene s = sphereScene(glm::mat4(1.0f));
  AccelScene a(s);
  for (int i = 0; i < 200; ++i) {
    const float th = 0.03f * float(i), ph = 0.7f * float(i);
    const glm::vec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
    const Ray incoming = ray(5.0f * n, -n);
    const accel::Hit h = a.intersect(incoming);
    ASSERT_TRUE(h.found());
    const accel::SurfacePoint sp = a.surface(incoming, h);
    // Outwards, even at grazing angles: no self-hit.
    glm::vec3 t = glm::normalize(glm::cross(n, glm::vec3(0.3f, 0.5f, 0.7f)));
    const glm::vec3 out = accel::offsetRayOrigin(sp.position, sp.geometricNormal);
    EXPECT_FALSE(a.intersect(ray(out, glm::normalize(t + 1e-3f * n))).found()) << i;
    EXPECT_FALSE(a.occluded(ray(out, n))) << i;
    // Inwards: the far side, at the chord length 2 cos(angle to the normal).
    const glm::vec3 in = accel::offsetRayOrigin(sp.position, -sp.geometricNormal);
    const glm::vec3 d = glm::normalize(-n + 0.5f * t);
    const accel::Hit far = a.intersect(ray(in, d));
    ASSERT_TRUE(far.found()) << i;
    const double exact = accel::intersectSphere(glm::dvec3(in), glm::dvec3(d), {0, 0, 0}, 1.0, 1e-3, 10.0);
    EXPECT_NEAR(far.t, exact, 1e-6) << i;
    EXPECT_NEAR(far.t, 2.0f * glm::dot(-n, d), 1e-4f) << i;  // less the offset (~256 ulps)
  }
}

TEST(AccelSphere, NonUniformScaleIsAnEllipsoid) {
  // Semi-axes a = 2, b = 1, c = 0.5 (scale), moved to (1, 2, 3).
  const glm::mat4 m = glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)), glm::vec3(2.0f, 1.0f, 0.5f));
  Scene s = sphereScene(m);
  AccelScene a(s);
  const accel::Hit hx = a.intersect(ray({10, 2, 3}, {-1, 0, 0}));
  ASSERT_TRUE(hx.found());
  EXPECT_NEAR(hx.t, 10.0f - 3.0f, 1e-5f);
  const accel::Hit hz = a.intersect(ray({1, 2, 10}, {0, 0, -1}));
  ASSERT_TRUE(hz.found());
  EXPECT_NEAR(hz.t, 10.0f - 3.5f, 1e-5f);
  // Off-axis: the point (x, y, z) - centre = (2 cos, 1 sin, 0) ... take x' = 1 (in units of a):
  // on x^2/4 + y^2 + z^2/0.25 = 1 with y = 0.5: z = 0.5 sqrt(1 - 0.25 - 0.25) = 0.353553.
  const Ray r = ray({2, 2.5f, 10}, {0, 0, -1});
  const accel::Hit h = a.intersect(r);
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.t, 10.0f - (3.0f + 0.5f * std::sqrt(0.5f)), 1e-5f);
  // The normal is the gradient (x/a^2, y/b^2, z/c^2), normalized.
  const accel::SurfacePoint sp = a.surface(r, h);
  const glm::vec3 g = glm::normalize(glm::vec3(1.0f / 4.0f, 0.5f, 0.5f * std::sqrt(0.5f) / 0.25f));
  EXPECT_NEAR(glm::dot(sp.geometricNormal, g), 1.0f, 1e-6f);
  EXPECT_NEAR(sp.position.z, 3.0f + 0.5f * std::sqrt(0.5f), 1e-5f);
}

TEST(AccelSphere, FarAwayRaysKeepTheirPrecision) {
  // A unit sphere seen from 1e5 units: the cancellation-free quadratic keeps the hit on the surface.
  Scene s = sphereScene(glm::mat4(1.0f));
  AccelScene a(s);
  const Ray r = ray({0.6f, 0.0f, 1e5f}, {0, 0, -1});
  const accel::Hit h = a.intersect(r);
  ASSERT_TRUE(h.found());
  const accel::SurfacePoint sp = a.surface(r, h);
  EXPECT_NEAR(sp.position.z, 0.8f, 1e-6f);
  EXPECT_NEAR(accel::intersectSphere({0.6, 0, 1e8}, {0, 0, -1}, {0, 0, 0}, 1.0, 0.0, 1e300), 1e8 - 0.8, 1e-7 * 1e8 * 1e-6);
}

TEST(AccelSphere, RootsOutsideTheRayIntervalAreNotHits) {
  EXPECT_LT(accel::intersectSphere({0, 0, 5}, {0, 0, -1}, {0, 0, 0}, 1.0, 0.0, 3.9), 0.0);  // before tfar: none
  EXPECT_NEAR(accel::intersectSphere({0, 0, 5}, {0, 0, -1}, {0, 0, 0}, 1.0, 4.5, 10.0), 6.0, 1e-12);  // the far root
  EXPECT_NEAR(accel::intersectSphere({0, 0, 0}, {0, 0, 2}, {0, 0, 0}, 1.0, 0.0, 10.0), 0.5, 1e-12);  // t in units of d
  EXPECT_LT(accel::intersectSphere({0, 0, 5}, {0, 0, 1}, {0, 0, 0}, 1.0, 0.0, 10.0), 0.0);  // behind
}

TEST(AccelMesh, TrianglesAreInWorldSpaceWithTheirWindingNormal) {
  Scene s;
  Object o;
  o.name = "quad";
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  mesh->normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  o.mesh = mesh;
  // Rotated to face +x and moved to x = 3.
  o.worldFromObject = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(3, 0, 0)), glm::radians(90.0f), glm::vec3(0, 1, 0));
  s.objects.push_back(o);
  AccelScene a(s);
  const Ray r = ray({10, 0.5f, 0.25f}, {-1, 0, 0});
  const accel::Hit h = a.intersect(r);
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.t, 7.0f, 1e-5f);
  EXPECT_NEAR(h.geometricNormal.x, 1.0f, 1e-6f);  // counter-clockwise seen from +x: the front
  const accel::SurfacePoint sp = a.surface(r, h);
  EXPECT_TRUE(sp.frontFacing);
  EXPECT_NEAR(sp.shadingNormal.x, 1.0f, 1e-6f);
  EXPECT_NEAR(sp.position.y, 0.5f, 1e-6f);
  EXPECT_NEAR(sp.position.z, 0.25f, 1e-6f);
  // From behind: the back.
  const Ray back = ray({-10, 0.5f, 0.25f}, {1, 0, 0});
  EXPECT_FALSE(a.surface(back, a.intersect(back)).frontFacing);
  // Shadow rays stop at tfar.
  Ray shortRay = ray({10, 0, 0}, {-1, 0, 0});
  shortRay.tfar = 6.9f;
  EXPECT_FALSE(a.occluded(shortRay));
  shortRay.tfar = 7.1f;
  EXPECT_TRUE(a.occluded(shortRay));
}

}  // namespace
}  // namespace glint
