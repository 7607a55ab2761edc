// World-space bounds of a scene and the camera that fits them ("fit": true, glint render --fit).
#include <glint/error.h>
#include <glint/scene.h>

#include <algorithm>
#include <cmath>

namespace glint {

namespace {

// The largest singular value of the linear part of m: sqrt of the largest eigenvalue of AᵀA, by
// power iteration from A's longest column (in double; ample for a 3x3 whose stretches differ).
double largestStretch(const glm::mat4& m) {
  const glm::dmat3 a(m);
  const glm::dmat3 ata = glm::transpose(a) * a;
  int longest = 0;
  for (int j = 1; j < 3; ++j)
    if (glm::length(a[j]) > glm::length(a[longest])) longest = j;
  glm::dvec3 v(0.0);
  v[longest] = 1.0;
  double lambda = glm::dot(a[longest], a[longest]);
  for (int i = 0; i < 64 && lambda > 0.0; ++i) {
    const glm::dvec3 w = ata * v;
    const double n = glm::length(w);
    if (!(n > 0.0)) break;
    v = w / n;
    lambda = std::max(lambda, glm::dot(v, ata * v));
  }
  return std::sqrt(lambda);
}

}  // namespace

Bounds objectBounds(const Object& object) {
  Bounds b;
  const glm::mat4& m = object.worldFromObject;
  if (object.sphere) {
    // The box of the ellipsoid M(c + r u), |u| = 1: along axis i, r times the length of M's row i.
    const glm::vec3 c = glm::vec3(m * glm::vec4(object.sphere->center, 1.0f));
    glm::vec3 half;
    for (int i = 0; i < 3; ++i) half[i] = object.sphere->radius * glm::length(glm::vec3(m[0][i], m[1][i], m[2][i]));
    b.add(c - half);
    b.add(c + half);
    return b;
  }
  if (!object.mesh) return b;
  for (std::uint32_t i : object.mesh->indices) b.add(glm::vec3(m * glm::vec4(object.mesh->positions[i], 1.0f)));
  return b;
}

Bounds sceneBounds(const Scene& scene) {
  Bounds b;
  for (const Object& o : scene.objects) b.add(objectBounds(o));
  return b;
}

BoundingSphere sceneBoundingSphere(const Scene& scene) {
  const Bounds box = sceneBounds(scene);
  if (box.empty()) return {};
  const glm::dvec3 c = 0.5 * (glm::dvec3(box.lo) + glm::dvec3(box.hi));
  double r2 = 0.0, rSphere = 0.0;
  for (const Object& o : scene.objects) {
    const glm::mat4& m = o.worldFromObject;
    if (o.sphere) {
      const glm::dvec3 p(m * glm::vec4(o.sphere->center, 1.0f));
      rSphere = std::max(rSphere, glm::length(p - c) + double(o.sphere->radius) * largestStretch(m));
    } else if (o.mesh) {
      for (std::uint32_t i : o.mesh->indices) {
        const glm::dvec3 d = glm::dvec3(m * glm::vec4(o.mesh->positions[i], 1.0f)) - c;
        r2 = std::max(r2, glm::dot(d, d));
      }
    }
  }
  return {glm::vec3(c), float(std::max(std::sqrt(r2), rSphere))};
}

Camera fitCamera(const Camera& camera, const BoundingSphere& sphere, int width, int height) {
  const float r = sphere.radius;
  if (!(r > 0.0f) || !std::isfinite(r)) throw Error("", "/camera/fit", "the scene has no triangles to fit the camera to");
  Camera c = camera;
  const glm::vec3 dir = glm::normalize(camera.center - camera.eye);
  constexpr float kDepthPad = 1.05f;  // near and far leave 5% of the radius around the sphere
  if (c.projection == Projection::Perspective) {
    const double halfV = glm::radians(double(c.fovy)) / 2.0;
    const double a = c.aspect ? double(*c.aspect) : double(width) / double(height);
    const double halfH = std::atan(a * std::tan(halfV));
    const double d = double(r) / std::sin(double(kFitMargin) * std::min(halfV, halfH));
    c.eye = sphere.center - float(d) * dir;
    c.near = std::max(float(d) - kDepthPad * r, r / 1000.0f);
    c.far = float(d) + kDepthPad * r;
  } else {
    const float d = 2.0f * r;
    c.eye = sphere.center - d * dir;
    c.near = d - kDepthPad * r;
    c.far = d + kDepthPad * r;
    const float halfW = (camera.right - camera.left) / 2.0f, halfH = (camera.top - camera.bottom) / 2.0f;
    const float s = (r / kFitMargin) / std::min(std::fabs(halfW), std::fabs(halfH));
    c.left = -halfW * s;
    c.right = halfW * s;
    c.bottom = -halfH * s;
    c.top = halfH * s;
  }
  c.center = sphere.center;
  c.fit = true;
  return c;
}

void fitSceneCamera(Scene& scene) {
  scene.camera = fitCamera(scene.camera, sceneBoundingSphere(scene), scene.image.width, scene.image.height);
}

}  // namespace glint
