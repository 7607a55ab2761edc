#include "shading/optics.h"

#include <algorithm>
#include <cmath>

namespace glint {

glm::vec3 reflect(const glm::vec3& d, const glm::vec3& n) { return d - 2.0f * glm::dot(d, n) * n; }

std::optional<glm::vec3> refract(const glm::vec3& d, const glm::vec3& n, float eta) {
  // t = eta d + (eta cos i - cos t) n, cos t = sqrt(1 - eta^2 (1 - cos^2 i)).
  const float cosI = -glm::dot(d, n);
  const float sin2T = eta * eta * std::max(0.0f, 1.0f - cosI * cosI);
  if (sin2T >= 1.0f) return std::nullopt;
  const float cosT = std::sqrt(1.0f - sin2T);
  return glm::normalize(eta * d + (eta * cosI - cosT) * n);
}

float fresnelDielectric(float cosI, float eta) {
  cosI = std::clamp(cosI, 0.0f, 1.0f);
  const float sin2T = eta * eta * (1.0f - cosI * cosI);
  if (sin2T >= 1.0f) return 1.0f;
  const float cosT = std::sqrt(1.0f - sin2T);
  // With n_i = eta n_t: r_s = (eta cos i - cos t) / (eta cos i + cos t),
  //                     r_p = (cos i - eta cos t) / (cos i + eta cos t).
  const float rs = (eta * cosI - cosT) / (eta * cosI + cosT);
  const float rp = (cosI - eta * cosT) / (cosI + eta * cosT);
  return 0.5f * (rs * rs + rp * rp);
}

}  // namespace glint
