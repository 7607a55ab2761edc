// Cook-Torrance with GGX for one light (ggx.h).
#include "shading/ggx.h"

#include <algorithm>
#include <cmath>

namespace glint {

namespace {
constexpr float kPi = 3.14159265358979323846f;
}

GgxTerms ggx(const GgxSurface& s, const glm::vec3& n, const glm::vec3& v, const glm::vec3& l, const glm::vec3& incoming) {
  GgxTerms t;
  t.nDotL = glm::dot(n, l);
  if (!(t.nDotL > 0.0f)) return t;  // the light behind the surface
  // As the tutorials' max(dot(N, V), 0): seen from behind (interpolated normals at silhouettes),
  // G = 0 removes the specular lobe and the diffuse term remains.
  t.nDotV = std::max(glm::dot(n, v), 0.0f);
  const glm::vec3 sum = v + l;
  const glm::vec3 h = glm::dot(sum, sum) > 0.0f ? glm::normalize(sum) : n;
  t.nDotH = std::max(glm::dot(n, h), 0.0f);
  t.hDotV = std::max(glm::dot(h, v), 0.0f);
  const float r = std::max(s.roughness, kGgxMinRoughness);
  const float alpha = r * r, alpha2 = alpha * alpha;
  // q = (n.h)^2 (alpha^2 - 1) + 1, summed as (n.h)^2 alpha^2 + (1 - (n.h)^2): the same value, without
  // the cancellation that costs the tutorials' form its precision when alpha^2 is small (at n.h = 1
  // it is alpha^2 exactly).
  const float nDotH2 = t.nDotH * t.nDotH;
  const float q = nDotH2 * alpha2 + (1.0f - nDotH2);
  t.d = alpha2 / (kPi * q * q);
  const float k = (r + 1.0f) * (r + 1.0f) / 8.0f;
  auto g1 = [k](float x) { return x / (x * (1.0f - k) + k); };
  t.g = g1(t.nDotV) * g1(t.nDotL);
  const glm::vec3 f0 = glm::mix(glm::vec3(0.04f), s.baseColor, s.metallic);
  const float c = 1.0f - t.hDotV, c2 = c * c, w = c2 * c2 * c;  // (1 - h.v)^5
  t.f = f0 + (glm::vec3(1.0f) - f0) * w;
  t.specular = t.d * t.g * t.f / (4.0f * t.nDotV * t.nDotL + kGgxEpsilon);
  t.diffuse = (glm::vec3(1.0f) - t.f) * (1.0f - s.metallic) * s.baseColor / kPi;
  t.radiance = (t.diffuse + t.specular) * incoming * t.nDotL;
  return t;
}

}  // namespace glint
