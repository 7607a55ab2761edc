// Fog (OpenGL 2.1 §3.10), the one definition the backends share: the rasterizer calls these, the
// gl backend emits fogGlsl(), which mirrors them statement by statement.
#pragma once
#include <glint/scene.h>

#include <glm/glm.hpp>

#include <cmath>
#include <string>

namespace glint {

// The fog coordinate of an eye-space point: the distance to the eye plane, |z_eye|. It is Mesa's
// default for legacy GL (GL_EYE_PLANE_ABSOLUTE_NV of NV_fog_distance), which glint is held to in
// tests/mesa; OpenGL 2.1 §3.10 allows it as an approximation of the Euclidean distance.
inline float fogCoordinate(const glm::vec3& pEye) { return std::fabs(pEye.z); }

// The fog factor f of §3.10 (eq. 3.24-3.26) for fog coordinate c, clamped to [0, 1].
inline float fogFactor(const Fog& fog, float c) {
  float f = 1.0f;
  switch (fog.mode) {
    case FogMode::Linear: f = (fog.end - c) / (fog.end - fog.start); break;
    case FogMode::Exp: f = std::exp(-(fog.density * c)); break;
    case FogMode::Exp2: {
      const float dc = fog.density * c;
      f = std::exp(-(dc * dc));
      break;
    }
  }
  return f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);  // NaN cannot arise: c and the parameters are finite
}

// C = f * C_r + (1 - f) * C_f on red, green and blue; alpha is unchanged (§3.10).
inline void applyFog(const Fog& fog, float f, float* rgba) {
  for (int k = 0; k < 3; ++k) rgba[k] = f * rgba[k] + (1.0f - f) * fog.color[k];
}

namespace glsl {
// GLSL text: the fog parameters as constants and `float fogFactor(float c)` and
// `vec3 applyFog(float f, vec3 c)`, the same in every dialect glint emits.
std::string fogFunctions(const Fog& fog);
}  // namespace glsl

}  // namespace glint
