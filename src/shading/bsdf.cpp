#include "shading/bsdf.h"

#include "core/text.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace glint {

namespace {

constexpr const char* kChannel[3] = {"red", "green", "blue"};
constexpr float kInvTwoPi = 0.5f * std::numbers::inv_pi_v<float>;

float maxOf(const glm::vec3& c) { return std::max(c.r, std::max(c.g, c.b)); }

// x^n for x in (0, 1], n >= 0 (x^0 = 1).
float powUnit(float x, float n) { return n == 0.0f ? 1.0f : std::exp2(n * std::log2(x)); }

// Negative channels become 0, once noted.
glm::vec3 nonNegative(const glm::vec3& c, const char* term, const std::string& what, std::vector<std::string>* warnings) {
  if (c.r >= 0.0f && c.g >= 0.0f && c.b >= 0.0f) return c;
  if (warnings) {
    std::string channels;
    for (int i = 0; i < 3; ++i)
      if (c[i] < 0.0f) channels += std::string(channels.empty() ? "" : ", ") + kChannel[i];
    warnings->push_back(what + " has a negative " + term + " (" + channels + "); taken as 0");
  }
  return glm::max(c, glm::vec3(0.0f));
}

}  // namespace

bool PhysicalMaterial::hasNonDelta() const { return maxOf(diffuse) > 0.0f || maxOf(specular) > 0.0f; }

PhysicalMaterial physicalMaterial(const Material& m, const std::string& what, std::vector<std::string>* warnings) {
  PhysicalMaterial p;
  p.diffuse = nonNegative(glm::vec3(m.diffuse), "diffuse", what, warnings);
  p.specular = nonNegative(glm::vec3(m.specular), "specular", what, warnings);
  p.emission = nonNegative(glm::vec3(m.emission), "emission", what, warnings);
  p.shininess = m.shininess;
  p.reflective = m.reflective;  // the reader keeps these in [0, 1]
  p.transmissive = m.transmissive;
  p.ior = m.ior;
  // Energy conservation: what a surface reflects and transmits is at most what it receives.
  const glm::vec3 sum = p.diffuse + p.specular + p.reflective + p.transmissive;
  const float most = maxOf(sum);
  if (most > 1.0f) {
    const float scale = 1.0f / most;
    p.diffuse *= scale;
    p.specular *= scale;
    p.reflective *= scale;
    p.transmissive *= scale;
    if (warnings) {
      std::string terms;
      const std::pair<const char*, float> parts[] = {{"diffuse", maxOf(p.diffuse)},
                                                     {"specular", maxOf(p.specular)},
                                                     {"reflective", maxOf(p.reflective)},
                                                     {"transmissive", maxOf(p.transmissive)}};
      for (const auto& [name, value] : parts)
        if (value > 0.0f) terms += std::string(terms.empty() ? "" : " + ") + name;
      const int channel = sum.r == most ? 0 : sum.g == most ? 1 : 2;
      warnings->push_back(what + " reflects more than it receives (" + terms + " = " + fmtShort(most) + " in " +
                          kChannel[channel] + "); scaled by " + fmtShort(scale));
    }
  }
  return p;
}

float phongLobe(float cosAlpha, float n) {
  if (!(cosAlpha > 0.0f)) return 0.0f;
  return (n + 2.0f) * kInvTwoPi * powUnit(std::min(cosAlpha, 1.0f), n);
}

float phongLobePdf(float cosAlpha, float n) {
  if (!(cosAlpha > 0.0f)) return 0.0f;
  return (n + 1.0f) * kInvTwoPi * powUnit(std::min(cosAlpha, 1.0f), n);
}

glm::vec3 samplePhongLobe(const glm::vec2& u, float n) {
  // Inverting the cdf of cos(alpha) under (n + 1) cos^n(alpha) sin(alpha): 1 - cos^(n+1). With
  // 1 - u.x in (0, 1], cos(alpha) stays in (0, 1].
  const float cosAlpha = std::pow(1.0f - u.x, 1.0f / (n + 1.0f));
  const float sinAlpha = std::sqrt(std::max(0.0f, 1.0f - cosAlpha * cosAlpha));
  const float phi = 2.0f * std::numbers::pi_v<float> * u.y;
  return {sinAlpha * std::cos(phi), sinAlpha * std::sin(phi), cosAlpha};
}

}  // namespace glint
