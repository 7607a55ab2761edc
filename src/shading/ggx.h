// Cook-Torrance with GGX, the metallic-roughness model of glTF 2.0 (Appendix B) and of the
// real-time PBR tutorials, for one light (../shared/reference/reflectance-models.md has the
// formulas and a check value). The building block of `reflection: "ggx"` (issue 11 §4); the
// backends' per-vertex, per-fragment and GLSL forms evaluate the same expressions in this order.
#pragma once
#include <glm/glm.hpp>

namespace glint {

struct GgxSurface {
  glm::vec3 baseColor{1.0f};  // linear RGB
  float metallic = 0.0f;      // [0, 1]
  float roughness = 0.5f;     // [0, 1], perceptual: alpha = roughness^2
};

// The terms at one point, for tests and `explain`-style tools.
struct GgxTerms {
  float nDotL = 0, nDotV = 0, nDotH = 0, hDotV = 0;
  float d = 0;       // GGX / Trowbridge-Reitz: alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2)
  float g = 0;       // Smith with Schlick-GGX for direct light: G1(n.v) G1(n.l), k = (r + 1)^2 / 8
  glm::vec3 f{0.0f};  // Schlick: F0 + (1 - F0)(1 - h.v)^5, F0 = mix(0.04, baseColor, metallic)
  glm::vec3 diffuse{0.0f}, specular{0.0f};  // (1 - F)(1 - m) C / pi and D G F / (4 (n.v)(n.l) + eps)
  glm::vec3 radiance{0.0f};  // (diffuse + specular) * incoming * n.l
};

// The denominator's epsilon (as the tutorials' 0.0001): keeps D G F / (4 (n.v)(n.l)) finite at
// grazing angles.
constexpr float kGgxEpsilon = 1e-4f;
// Perceptual roughness below this is raised to it (Filament's MIN_PERCEPTUAL_ROUGHNESS): at 0, D
// is a delta and the formula gives 0 / 0 at n.h = 1.
constexpr float kGgxMinRoughness = 0.045f;

// Unit n, v (towards the eye) and l (towards the light); `incoming` is the light's radiance at the
// point (colour x intensity, over d^2 for point and spot lights). Back-facing n.l or n.v gives zero.
GgxTerms ggx(const GgxSurface& s, const glm::vec3& n, const glm::vec3& v, const glm::vec3& l, const glm::vec3& incoming);

}  // namespace glint
