#include "trace/path_lights.h"

#include "trace/sampling.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace glint::trace {

namespace {

constexpr double kPi = std::numbers::pi;

float sum(const glm::vec3& c) { return c.r + c.g + c.b; }

// Whether the 3x3 part of m is a rotation times a uniform scale (then the sphere stays a sphere).
bool isSimilarity(const glm::dmat3& m, double& scale) {
  const glm::dmat3 g = glm::transpose(m) * m;
  const double s2 = (g[0][0] + g[1][1] + g[2][2]) / 3.0;
  if (!(s2 > 0.0) || !std::isfinite(s2)) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (std::fabs(g[i][j] - (i == j ? s2 : 0.0)) > 1e-9 * s2) return false;
  scale = std::sqrt(s2);
  return true;
}

// The cone of directions from p towards a sphere (centre c, radius r) p is outside of: its axis,
// cos of its half angle and 1 - that cosine (computed without cancellation for small cones).
struct Cone {
  glm::dvec3 axis;
  double distance, cosMax, oneMinusCos;
};
Cone coneTowards(const glm::dvec3& p, const glm::dvec3& c, double r) {
  Cone k;
  const glm::dvec3 toCenter = c - p;
  k.distance = glm::length(toCenter);
  k.axis = toCenter / k.distance;
  const double sin2 = std::min(1.0, (r / k.distance) * (r / k.distance));
  k.cosMax = std::sqrt(1.0 - sin2);
  k.oneMinusCos = sin2 / (1.0 + k.cosMax);
  return k;
}

}  // namespace

PathLights::PathLights(const Scene& scene, const accel::AccelScene& accel, const PathMaterials& materials,
                       const std::vector<WorldLight>& lights, LightSelection selection) {
  std::vector<double> power;
  ofPrimitive_.resize(scene.objects.size());
  const auto& shapes = accel.shapes();
  for (std::uint32_t o = 0; o < shapes.size(); ++o) {
    const accel::AccelScene::Shape& shape = shapes[o];
    if (shape.isSphere) {
      const glm::vec3 front = materials.emission(o, 0, true), back = materials.emission(o, 0, false);
      if (sum(front) + sum(back) <= 0.0f) continue;
      Emitter e;
      e.kind = Kind::Sphere;
      e.object = o;
      e.front = front;
      e.back = back;
      e.shape = &shape.sphere;
      const glm::dmat3 m(shape.sphere.worldFromObject);
      e.absDet = std::fabs(glm::determinant(m));
      double scale = 1.0;
      e.similarity = isSimilarity(m, scale);
      e.center = glm::dvec3(shape.sphere.worldFromObject * glm::dvec4(shape.sphere.center, 1.0));
      e.radius = scale * shape.sphere.radius;
      ofPrimitive_[o].assign(1, std::uint32_t(emitters_.size()));
      // The area of the transformed sphere, near enough for choosing lights: 4 pi r^2 |det|^(2/3).
      const double area = 4.0 * kPi * shape.sphere.radius * shape.sphere.radius * std::cbrt(e.absDet * e.absDet);
      power.push_back(kPi * area * double(sum(front) + sum(back)));
      emitters_.push_back(e);
      continue;
    }
    const accel::AccelScene::TriangleMesh& mesh = shape.mesh;
    const std::size_t triangles = mesh.indices.size() / 3;
    for (std::uint32_t t = 0; t < triangles; ++t) {
      const std::uint32_t slot = mesh.materialSlot[t];
      const glm::vec3 front = materials.emission(o, slot, true), back = materials.emission(o, slot, false);
      if (sum(front) + sum(back) <= 0.0f) continue;
      Emitter e;
      e.kind = Kind::Triangle;
      e.object = o;
      e.a = mesh.positions[mesh.indices[3 * t]];
      e.b = mesh.positions[mesh.indices[3 * t + 1]];
      e.c = mesh.positions[mesh.indices[3 * t + 2]];
      const glm::vec3 n = glm::cross(e.b - e.a, e.c - e.a);
      const float len = glm::length(n);
      if (!(len > 0.0f) || !std::isfinite(len)) continue;
      e.normal = n / len;
      e.area = 0.5f * len;
      e.front = front;
      e.back = back;
      if (ofPrimitive_[o].empty()) ofPrimitive_[o].assign(triangles, kNone);
      ofPrimitive_[o][t] = std::uint32_t(emitters_.size());
      power.push_back(kPi * double(e.area) * double(sum(front) + sum(back)));
      emitters_.push_back(e);
    }
  }
  const glm::vec3 extent = accel.boundsMax() - accel.boundsMin();
  const double sceneRadius = 0.5 * double(glm::length(extent));
  for (const WorldLight& l : lights) {
    if (sum(l.intensity) <= 0.0f) continue;
    Emitter e;
    e.light = l;
    if (l.directional) {
      e.kind = Kind::Directional;
      // Irradiance E over the scene's cross-section.
      power.push_back(kPi * sceneRadius * sceneRadius * double(sum(l.intensity)));
    } else {
      e.kind = l.radius > 0.0f ? Kind::SphereLight : Kind::Point;
      e.center = glm::dvec3(l.position);
      e.radius = double(l.radius);
      e.similarity = true;
      // 4 pi I, a spot's share of the sphere for its cone (its exponent is not weighed).
      const double share = l.spot ? std::max(1e-3, 0.5 * (1.0 - double(l.cosCutoff))) : 1.0;
      power.push_back(4.0 * kPi * share * double(sum(l.intensity)));
      if (e.kind == Kind::SphereLight) sphereLights_.push_back(std::uint32_t(emitters_.size()));
    }
    emitters_.push_back(e);
  }
  // Choosing by power puts the samples where the light is; uniform choice is kept to compare.
  double total = 0.0;
  for (double& w : power) {
    if (selection == LightSelection::Uniform || !std::isfinite(w)) w = 1.0;
    total += w;
  }
  double running = 0.0;
  for (double w : power) {
    probability_.push_back(float(w / total));
    running += w;
    cdf_.push_back(float(running / total));
  }
  if (!cdf_.empty()) cdf_.back() = 1.0f;
}

std::uint32_t PathLights::pick(float u, float& probability) const {
  const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);
  const std::uint32_t i = std::min(std::uint32_t(it - cdf_.begin()), count() - 1);
  probability = probability_[i];
  return i;
}

std::uint32_t PathLights::emitterOf(std::uint32_t object, std::uint32_t primitive) const {
  const std::vector<std::uint32_t>& v = ofPrimitive_[object];
  if (v.empty()) return kNone;
  return v.size() == 1 ? v[0] : v[primitive];
}

glm::vec3 PathLights::sphereLightRadiance(const Emitter& e, const glm::vec3& direction) {
  // A uniform sphere of radiance L has intensity L pi r^2 in every direction, so L = I / (pi r^2)
  // gives the point light's intensity; the spot factor of the direction it is seen along keeps
  // the spot's distribution.
  return e.light.intensity * (spotFactor(e.light, direction) / float(kPi * e.radius * e.radius));
}

bool PathLights::coneFrom(const Emitter& e, const glm::vec3& p) const {
  if (!e.similarity) return false;
  const glm::dvec3 f = glm::dvec3(p) - e.center;
  return glm::dot(f, f) > e.radius * e.radius * (1.0 + 1e-6);
}

LightSample PathLights::sample(std::uint32_t i, const glm::vec3& p, const glm::vec2& u) const {
  const Emitter& e = emitters_[i];
  LightSample s;
  // A point x with unit normal n on an area emitter chosen with area density pdfA: to solid angle
  // by d^2 / |cos theta_x| (the emitter's side seen from p decides which radiance arrives).
  auto fromArea = [&](const glm::vec3& x, const glm::vec3& n, double pdfA) {
    const glm::vec3 toX = x - p;
    const float d2 = glm::dot(toX, toX);
    if (!(d2 > 0.0f)) return;
    s.direction = toX / std::sqrt(d2);
    const float cosX = -glm::dot(n, s.direction);
    if (cosX == 0.0f) return;
    s.value = cosX > 0.0f ? e.front : e.back;
    if (sum(s.value) <= 0.0f) return;
    s.target = accel::offsetRayOrigin(x, cosX > 0.0f ? n : -n);
    s.pdf = float(pdfA * double(d2) / double(std::fabs(cosX)));
  };
  switch (e.kind) {
    case Kind::Triangle: {
      // Uniform on the triangle (Turk 1990, "Generating Random Points in Triangles").
      const float r = std::sqrt(u.x);
      const glm::vec3 x = (1.0f - r) * e.a + (r * (1.0f - u.y)) * e.b + (r * u.y) * e.c;
      fromArea(x, e.normal, 1.0 / double(e.area));
      break;
    }
    case Kind::Sphere:
    case Kind::SphereLight: {
      if (coneFrom(e, p)) {
        // Uniform in the solid angle the sphere subtends (Shirley and Wang 1996, "Monte Carlo
        // Techniques for Direct Lighting Calculations"): every direction meets its near side.
        const Cone k = coneTowards(glm::dvec3(p), e.center, e.radius);
        glm::vec3 t, b;
        const glm::vec3 w(k.axis);
        basis(w, t, b);
        const glm::vec3 local = sampleCone(u, float(k.cosMax));
        s.direction = glm::normalize(local.x * t + local.y * b + local.z * w);
        double hit = accel::intersectSphere(glm::dvec3(p), glm::dvec3(s.direction), e.center, e.radius, 0.0, 1e300);
        // At the rim rounding may miss: the tangent distance.
        if (!(hit > 0.0)) hit = std::sqrt(std::max(0.0, k.distance * k.distance - e.radius * e.radius));
        const glm::dvec3 x = glm::dvec3(p) + hit * glm::dvec3(s.direction);
        const glm::vec3 n(glm::normalize(x - e.center));
        s.pdf = float(1.0 / (2.0 * kPi * k.oneMinusCos));
        if (e.kind == Kind::SphereLight) {
          s.value = sphereLightRadiance(e, s.direction);
          s.target = glm::vec3(x);
        } else {
          s.value = e.front;  // seen from outside
          s.target = accel::offsetRayOrigin(glm::vec3(x), n);
        }
        if (sum(s.value) <= 0.0f || !std::isfinite(s.pdf)) s.pdf = 0.0f;
        break;
      }
      if (e.kind == Kind::SphereLight) break;  // from inside: it emits outwards only
      // Uniform on the object-space sphere, mapped by the transform: the world area element is
      // |det M| |M^-T n| times the object one (Nanson's formula), so the world density is the
      // object density divided by that.
      const accel::AccelScene::SphereShape& sh = *e.shape;
      const glm::dvec3 nObj(sampleSphere(u));
      const glm::dvec3 x = glm::dvec3(sh.worldFromObject * glm::dvec4(sh.center + sh.radius * nObj, 1.0));
      const glm::dvec3 nScaled = sh.normalFromObject * nObj;
      const double jacobian = e.absDet * glm::length(nScaled);
      fromArea(glm::vec3(x), glm::vec3(glm::normalize(nScaled)), 1.0 / (4.0 * kPi * sh.radius * sh.radius * jacobian));
      break;
    }
    case Kind::Point: {
      const glm::vec3 toLight = e.light.position - p;
      const float d2 = glm::dot(toLight, toLight);
      if (!(d2 > 0.0f)) break;
      s.direction = toLight / std::sqrt(d2);
      s.target = e.light.position;
      // The inverse-square law: E = I / d^2 on a surface facing the light.
      s.value = e.light.intensity * (spotFactor(e.light, s.direction) / d2);
      s.delta = true;
      s.pdf = 1.0f;
      break;
    }
    case Kind::Directional:
      s.direction = e.light.position;
      s.value = e.light.intensity * spotFactor(e.light, s.direction);
      s.delta = s.directional = true;
      s.pdf = 1.0f;
      break;
  }
  return s;
}

float PathLights::pdf(std::uint32_t i, const glm::vec3& p, const glm::vec3& x) const {
  const Emitter& e = emitters_[i];
  switch (e.kind) {
    case Kind::Triangle: {
      const glm::vec3 toX = x - p;
      const float d2 = glm::dot(toX, toX);
      const float cosX = std::fabs(glm::dot(e.normal, toX)) / std::sqrt(d2);
      return cosX > 0.0f ? d2 / (cosX * e.area) : 0.0f;
    }
    case Kind::Sphere:
    case Kind::SphereLight: {
      if (coneFrom(e, p)) return float(1.0 / (2.0 * kPi * coneTowards(glm::dvec3(p), e.center, e.radius).oneMinusCos));
      if (e.kind == Kind::SphereLight) return 0.0f;
      const accel::AccelScene::SphereShape& sh = *e.shape;
      const glm::dvec3 pObj = glm::dvec3(sh.objectFromWorld * glm::dvec4(glm::dvec3(x), 1.0));
      const glm::dvec3 nObj = glm::normalize(pObj - sh.center);
      const glm::dvec3 nScaled = sh.normalFromObject * nObj;
      const double jacobian = e.absDet * glm::length(nScaled);
      const glm::dvec3 toX = glm::dvec3(x) - glm::dvec3(p);
      const double d2 = glm::dot(toX, toX);
      const double cosX = std::fabs(glm::dot(glm::normalize(nScaled), toX)) / std::sqrt(d2);
      return cosX > 0.0 ? float(d2 / (cosX * 4.0 * kPi * sh.radius * sh.radius * jacobian)) : 0.0f;
    }
    case Kind::Point:
    case Kind::Directional: return 0.0f;
  }
  return 0.0f;
}

}  // namespace glint::trace
