// glTF → the lighting model (docs/scene-format.md#gltf).
#include "io/gltf_mapping.h"

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace glint::detail {

Material materialFromPbr(const PbrMaterial& pbr, float ior, float transmission) {
  Material m;
  const glm::vec3 base(pbr.baseColor);
  // What a surface reflects of uniform surrounding light: its diffuse albedo (dielectric) or F0 (metal).
  m.ambient = glm::vec4(base, 1.0f);
  m.diffuse = glm::vec4(base * (1.0f - pbr.metallic), pbr.baseColor.a);
  // Fresnel at normal incidence: 0.04 for dielectrics, the base colour for metals (glTF 2.0 spec, Appendix B).
  m.specular = glm::vec4(glm::mix(glm::vec3(0.04f), base, pbr.metallic), 1.0f);
  m.emission = glm::vec4(pbr.emissive, 1.0f);
  // Blinn-Phong exponent with the same highlight width as a Beckmann lobe of slope alpha:
  // s = 2 / alpha^2 - 2 (Walter et al. 2007, "Microfacet Models for Refraction", eq. 30), alpha = roughness^2.
  const double alpha = double(pbr.roughness) * double(pbr.roughness);
  m.shininess = alpha <= 0.0 ? 128.0f : float(std::clamp(2.0 / (alpha * alpha) - 2.0, 0.0, 128.0));
  m.ior = ior;
  // Transmitted light is tinted by the base colour (KHR_materials_transmission, "Tinting").
  m.transmissive = transmission * base;
  m.pbr = pbr;
  return m;
}

// The exponent makes cos(theta)^e equal glTF's recommended falloff
// ((cos theta - cos outer) / (cos inner - cos outer))^2 (KHR_lights_punctual, "Inner and Outer Cone
// Angles") at the angle midway between the two cones.
std::pair<float, float> spotFromCone(float inner, float outer) {
  const float cutoff = glm::degrees(outer);
  const double ci = std::cos(double(inner)), co = std::cos(double(outer));
  if (ci - co <= 1e-9) return {cutoff, 0.0f};  // a hard edge
  const double cm = std::cos(0.5 * (double(inner) + double(outer)));
  const double t = (cm - co) / (ci - co);
  const double e = std::log(t * t) / std::log(cm);
  return {cutoff, float(std::clamp(e, 0.0, 128.0))};
}

}  // namespace glint::detail
