#include "radiosity/direct_light.h"

#include "core/parallel.h"
#include "radiosity/form_factors.h"
#include "trace/sampling.h"

#include <algorithm>
#include <cmath>

namespace glint::radiosity {

namespace {

constexpr std::uint64_t kDirectPurpose = 0x5241444c49474854ull;  // "RADLIGHT"

// What one light delivers to the point x (unit front normal n) of an element of `object`.
glm::dvec3 irradianceAt(const accel::AccelScene& accel, const WorldLight& light, const glm::vec3& x, const glm::vec3& n,
                        std::uint32_t object, const glm::vec2& u) {
  const glm::vec3 origin = accel::offsetRayOrigin(x, n);
  if (light.directional) {
    const glm::vec3 l = light.position;
    const float cosine = glm::dot(n, l);
    if (!(cosine > 0.0f)) return glm::dvec3(0.0);
    // Beyond the scene's bounds: the ray escapes once it is past them.
    const glm::vec3 extent = accel.boundsMax() - accel.boundsMin();
    const float reach = 2.0f * (glm::length(extent) + glm::length(x - accel.boundsMin())) + 1.0f;
    if (!segmentUnblocked(accel, origin, origin + reach * l, object, accel::kNoHit)) return glm::dvec3(0.0);
    return glm::dvec3(light.intensity) * double(cosine);
  }
  const glm::vec3 toLight = light.position - x;
  const float d2 = glm::dot(toLight, toLight);
  if (!(d2 > 0.0f)) return glm::dvec3(0.0);
  const glm::vec3 l = toLight / std::sqrt(d2);
  const float cosine = glm::dot(n, l);
  if (!(cosine > 0.0f)) return glm::dvec3(0.0);
  const float spot = spotFactor(light, l);
  if (!(spot > 0.0f)) return glm::dvec3(0.0);
  glm::vec3 target = light.position;
  if (light.radius > 0.0f && d2 > light.radius * light.radius) {
    // A point of the sphere's visible cap: uniform in the cone it subtends.
    const float sin2 = light.radius * light.radius / d2;
    const glm::vec3 local = trace::sampleCone(u, std::sqrt(std::max(0.0f, 1.0f - sin2)));
    glm::vec3 t, b;
    trace::basis(l, t, b);
    const glm::vec3 dir = glm::normalize(local.x * t + local.y * b + local.z * l);
    // The near intersection with the sphere along dir.
    const float tc = glm::dot(toLight, dir);
    const float h2 = std::max(0.0f, light.radius * light.radius - (d2 - tc * tc));
    target = x + (tc - std::sqrt(h2)) * dir;
  }
  if (!segmentUnblocked(accel, origin, target, object, accel::kNoHit)) return glm::dvec3(0.0);
  return glm::dvec3(light.intensity) * double(spot * cosine / d2);
}

}  // namespace

std::vector<glm::dvec3> directIrradiance(const accel::AccelScene& accel, const std::vector<Element>& elements,
                                         const std::vector<WorldLight>& lights, int samples, int threads) {
  std::vector<glm::dvec3> out(elements.size(), glm::dvec3(0.0));
  if (lights.empty()) return out;
  samples = std::max(1, samples);
  parallelFor(int(elements.size()), resolveThreadCount(threads), [&](int index, int) {
    const Element& e = elements[std::size_t(index)];
    if (!(e.area > 0.0)) return;
    trace::Rng rng(trace::mix64(std::uint64_t(index) ^ kDirectPurpose));
    std::vector<glm::vec2> points, lightPoints;
    std::vector<int> perm;
    trace::nRooks(samples, rng, points, perm);
    glm::dvec3 sum(0.0);
    for (const WorldLight& light : lights) {
      trace::nRooks(samples, rng, lightPoints, perm);
      for (int s = 0; s < samples; ++s)
        sum += irradianceAt(accel, light, sampleElement(e, points[std::size_t(s)]), e.normal, e.object,
                            lightPoints[std::size_t(s)]);
    }
    out[std::size_t(index)] = sum / double(samples);
  });
  return out;
}

}  // namespace glint::radiosity
