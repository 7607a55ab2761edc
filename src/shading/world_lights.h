// The scene's enabled lights in world space, read physically (docs/scene-format.md#path): the
// one resolution of the lighting state's eye-space lights that the path tracer and radiosity use.
#pragma once
#include <glint/scene.h>

#include <glm/glm.hpp>

#include <vector>

namespace glint {

struct WorldLight {
  bool directional = false;
  glm::vec3 position{0.0f};  // positional: the point; directional: the unit direction towards the light
  glm::vec3 intensity{0.0f};  // radiant intensity (positional) or irradiance (directional): diffuse.rgb x intensity
  bool spot = false;
  glm::vec3 spotDirection{0.0f, 0.0f, -1.0f};  // unit, where the spot points
  float cosCutoff = -1.0f, spotExponent = 0.0f;
  float radius = 0.0f;  // > 0: a spherical emitter
};

// OpenGL's spot factor (OpenGL 2.1 §2.14.1, eq. 2.3) for unit L from the lit point towards the light.
float spotFactor(const WorldLight& light, const glm::vec3& toLight);

// The enabled lights, resolved as the Whitted tracer resolves them: through the eye-space
// lighting state of a camera with eyeFromWorld, back to world space. `backend` names the
// warning printed for a negative diffuse colour (its negative channels are taken as 0).
std::vector<WorldLight> worldLights(const Scene& scene, const glm::mat4& eyeFromWorld, const char* backend);

}  // namespace glint
