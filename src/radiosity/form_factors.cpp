#include "radiosity/form_factors.h"

#include "core/parallel.h"
#include "trace/sampling.h"

#include <glint/error.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numbers>

namespace glint::radiosity {

double pointToPolygonFormFactor(const glm::dvec3& p, const glm::dvec3& n, const std::vector<glm::dvec3>& polygon) {
  // Lambert 1760: each edge subtends the angle γ_i at p; its contribution is γ_i times the cosine
  // between n and the normal of the plane through p and the edge.
  double sum = 0.0;
  const std::size_t k = polygon.size();
  for (std::size_t e = 0; e < k; ++e) {
    const glm::dvec3 a = glm::normalize(polygon[e] - p), b = glm::normalize(polygon[(e + 1) % k] - p);
    const glm::dvec3 c = glm::cross(a, b);
    const double len = glm::length(c);
    if (!(len > 0.0)) continue;  // an edge seen end-on subtends no angle
    // atan2 of sine and cosine: accurate for the tiny angles that acos loses.
    const double gamma = std::atan2(len, glm::dot(a, b));
    sum += gamma * glm::dot(n, c) / len;
  }
  return std::fabs(sum) / (2.0 * std::numbers::pi);
}

glm::vec3 sampleElement(const Element& e, glm::vec2 u) {
  glm::vec3 a = e.vertices[0], b = e.vertices[1], c = e.vertices[2];
  if (e.vertexCount == 4) {
    const double a1 = 0.5 * glm::length(glm::cross(glm::dvec3(b - a), glm::dvec3(c - a)));
    const double share = e.area > 0.0 ? std::clamp(a1 / e.area, 0.0, 1.0) : 1.0;
    if (double(u.x) < share) {
      u.x = float(double(u.x) / share);
    } else {
      u.x = float((double(u.x) - share) / (1.0 - share));
      b = e.vertices[2];
      c = e.vertices[3];
    }
    u.x = std::min(u.x, 0x1.fffffep-1f);
  }
  // Uniform on a triangle (Shirley 1992 / pbrt's square-root map): b0 = 1 - √u, b1 = v √u.
  const float s = std::sqrt(u.x);
  const float w1 = (1.0f - u.y) * s, w2 = u.y * s;
  return a + w1 * (b - a) + w2 * (c - a);
}

namespace {

constexpr float kSegmentEpsilon = 1e-4f;

// The part of element j on the positive side of the plane through p with normal n
// (Sutherland and Hodgman 1974, one clipping plane).
std::vector<glm::dvec3> clipToHemisphere(const glm::dvec3& p, const glm::dvec3& n, const Element& j) {
  std::vector<glm::dvec3> out;
  for (int k = 0; k < j.vertexCount; ++k) {
    const glm::dvec3 a(j.vertices[std::size_t(k)]), b(j.vertices[std::size_t((k + 1) % j.vertexCount)]);
    const double da = glm::dot(n, a - p), db = glm::dot(n, b - p);
    if (da >= 0.0) out.push_back(a);
    if ((da < 0.0) != (db < 0.0)) out.push_back(a + (da / (da - db)) * (b - a));
  }
  return out;
}

bool isExactSphere(const accel::AccelScene& accel, std::uint32_t object) {
  return object < accel.shapes().size() && accel.shapes()[object].isSphere;
}

// The estimate from x to j by `rule`, drawing from rng, shared by both entry points.
double pointEstimate(const accel::AccelScene& accel, const glm::vec3& x, const glm::vec3& n, std::uint32_t receiverObject,
                     const Element& j, int samples, PointRule rule, trace::Rng& rng, std::vector<glm::vec2>& points,
                     std::vector<int>& perm) {
  trace::nRooks(samples, rng, points, perm);
  const glm::vec3 origin = accel::offsetRayOrigin(x, n);
  double sum = 0.0, visible = 0.0;
  for (const glm::vec2& u : points) {
    const glm::vec3 y = sampleElement(j, u);
    const glm::dvec3 d = glm::dvec3(y) - glm::dvec3(x);
    const double r2 = glm::dot(d, d);
    if (!(r2 > 0.0)) continue;
    const double r = std::sqrt(r2);
    const double cosX = glm::dot(glm::dvec3(n), d) / r, cosY = -glm::dot(glm::dvec3(j.normal), d) / r;
    if (cosX <= 0.0 || cosY <= 0.0) continue;  // behind either surface: no exchange
    const double weight = cosX * cosY / (std::numbers::pi * r2);
    sum += weight;
    if (segmentUnblocked(accel, origin, accel::offsetRayOrigin(y, j.normal), receiverObject, j.object)) visible += weight;
  }
  if (rule == PointRule::RayCast) return visible * j.area / double(samples);
  // x behind j sees none of it; otherwise the part of j in front of x, exactly.
  if (glm::dot(glm::dvec3(j.normal), glm::dvec3(x) - glm::dvec3(j.centroid)) <= 0.0) return 0.0;
  const std::vector<glm::dvec3> front = clipToHemisphere(glm::dvec3(x), glm::dvec3(n), j);
  if (front.size() < 3) return 0.0;
  const double unoccluded = pointToPolygonFormFactor(glm::dvec3(x), glm::dvec3(n), front);
  if (sum > 0.0) return unoccluded * (visible / sum);
  // Every sample fell behind x's plane, on the part of j that the clipping removed: the visible
  // share of the sliver in front from one ray to its vertex mean.
  glm::dvec3 mean(0.0);
  for (const glm::dvec3& v : front) mean += v;
  mean /= double(front.size());
  return segmentUnblocked(accel, origin, accel::offsetRayOrigin(glm::vec3(mean), j.normal), receiverObject, j.object) ? unoccluded
                                                                                                             : 0.0;
}

int receiverGrid(int samples) { return std::max(1, int(std::lround(std::sqrt(double(samples))))); }

void checkSamples(int samples) {
  if (samples < 1) throw Error("", "", "form factor sample counts must be at least 1, not " + std::to_string(samples));
}

}  // namespace

// Whether the segment from `from` to `to` is free. The segment loses a relative 1e-4 at each end:
// the offsets are a few ulps, below the rounding of t near either end, where the segment grazes
// the planes of the elements beside either point. An element of a sphere lies on its tessellation,
// inside the exact sphere that Embree intersects; a sphere is convex and cannot hide its own
// front-facing points, so hits on the spheres the two elements belong to are passed through.
bool segmentUnblocked(const accel::AccelScene& accel, const glm::vec3& from, const glm::vec3& to, std::uint32_t fromObject,
               std::uint32_t toObject) {
  accel::Ray ray;
  ray.origin = from;
  ray.direction = to - from;
  ray.tnear = kSegmentEpsilon;
  ray.tfar = 1.0f - kSegmentEpsilon;
  const bool fromSphere = isExactSphere(accel, fromObject), toSphere = isExactSphere(accel, toObject);
  if (!fromSphere && !toSphere) return !accel.occluded(ray);
  for (int crossing = 0; crossing < 8; ++crossing) {  // at most two per sphere passed through
    const accel::Hit hit = accel.intersect(ray);
    if (!hit.found()) return true;
    if (!((fromSphere && hit.object == fromObject) || (toSphere && hit.object == toObject))) return false;
    ray.tnear = std::nextafter(hit.t, 2.0f);
  }
  return false;
}

double unoccludedFormFactor(const glm::vec3& x, const glm::vec3& n, const Element& j) {
  if (glm::dot(glm::dvec3(j.normal), glm::dvec3(x) - glm::dvec3(j.centroid)) <= 0.0) return 0.0;
  const std::vector<glm::dvec3> front = clipToHemisphere(glm::dvec3(x), glm::dvec3(n), j);
  if (front.size() < 3) return 0.0;
  return pointToPolygonFormFactor(glm::dvec3(x), glm::dvec3(n), front);
}

double pointToElementFormFactor(const accel::AccelScene& accel, const glm::vec3& x, const glm::vec3& n, const Element& j,
                                int samples, std::uint64_t seed, PointRule rule, std::uint32_t receiverObject) {
  checkSamples(samples);
  trace::Rng rng(seed);
  std::vector<glm::vec2> points;
  std::vector<int> perm;
  return pointEstimate(accel, x, n, receiverObject, j, samples, rule, rng, points, perm);
}

double elementFormFactor(const accel::AccelScene& accel, const Element& ei, const Element& ej, std::uint32_t i,
                         std::uint32_t j, const FormFactorOptions& options) {
  checkSamples(options.receiverSamples);
  checkSamples(options.sourceSamples);
  if (i == j) return 0.0;  // planar elements do not see themselves
  trace::Rng rng(trace::mix64((std::uint64_t(i) << 32) | j));
  std::vector<glm::vec2> points;
  std::vector<int> perm;
  // The receiver points on a jittered m x m grid (Cook 1986): stratified in both dimensions, which
  // N-rooks is not, and the outer integrand varies across both (towards an edge shared with j).
  const int m = receiverGrid(options.receiverSamples);
  std::vector<glm::vec2> receivers;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) {
      const float u = std::fmin((float(a) + rng.uniform()) / float(m), 0x1.fffffep-1f);
      const float v = std::fmin((float(b) + rng.uniform()) / float(m), 0x1.fffffep-1f);
      receivers.push_back({u, v});
    }
  double sum = 0.0;
  for (const glm::vec2& u : receivers)
    sum += pointEstimate(accel, sampleElement(ei, u), ei.normal, ei.object, ej, options.sourceSamples, options.rule, rng,
                        points, perm);
  return sum / double(receivers.size());
}

FormFactorMatrix computeFormFactors(const accel::AccelScene& accel, const std::vector<Element>& elements,
                                    const FormFactorOptions& options, int threads, const std::function<void(double)>& progress) {
  checkSamples(options.receiverSamples);
  checkSamples(options.sourceSamples);
  FormFactorMatrix f;
  f.size = elements.size();
  f.values.assign(f.size * f.size, 0.0);
  // Every entry draws from its own (i, j) generator, so which thread computes a row does not matter.
  std::atomic<std::size_t> done{0};
  parallelFor(int(f.size), resolveThreadCount(threads), [&](int row, int) {
    const std::size_t i = std::size_t(row);
    for (std::size_t j = 0; j < f.size; ++j)
      f.values[i * f.size + j] =
          elementFormFactor(accel, elements[i], elements[j], std::uint32_t(i), std::uint32_t(j), options);
    if (progress) progress(double(done.fetch_add(1) + 1) / double(f.size));
  });
  if (options.reciprocal) makeReciprocal(f, elements);
  return f;
}

void makeReciprocal(FormFactorMatrix& f, const std::vector<Element>& elements) {
  for (std::size_t i = 0; i < f.size; ++i)
    for (std::size_t j = i + 1; j < f.size; ++j) {
      const double ai = elements[i].area, aj = elements[j].area;
      if (!(ai > 0.0) || !(aj > 0.0)) continue;
      // Reciprocity, A_i F_ij = A_j F_ji: both estimates of the one exchange, averaged.
      const double exchange = 0.5 * (ai * f.values[i * f.size + j] + aj * f.values[j * f.size + i]);
      f.values[i * f.size + j] = exchange / ai;
      f.values[j * f.size + i] = exchange / aj;
    }
}

}  // namespace glint::radiosity
