#include "shading/world_lights.h"

#include <glint/error.h>
#include <glint/lighting.h>

#include <cmath>
#include <cstdio>

namespace glint {

float spotFactor(const WorldLight& light, const glm::vec3& toLight) {
  if (!light.spot) return 1.0f;
  const float cosAngle = glm::dot(-toLight, light.spotDirection);
  if (!(cosAngle >= light.cosCutoff)) return 0.0f;
  if (light.spotExponent == 0.0f) return 1.0f;  // x^0 = 1, also for x = 0 (as GL)
  return cosAngle > 0.0f ? std::pow(cosAngle, light.spotExponent) : 0.0f;
}

std::vector<WorldLight> worldLights(const Scene& scene, const glm::mat4& eyeFromWorld, const char* backend) {
  const LightingState lighting = makeLightingState(scene, eyeFromWorld);
  const glm::mat4 worldFromEye = glm::inverse(eyeFromWorld);
  const glm::mat3 worldFromEye3(worldFromEye);
  std::vector<WorldLight> out;
  std::size_t k = 0;
  for (std::size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& light = scene.lights[i];
    if (!light.enabled) continue;
    const EyeLight& l = lighting.lights[k++];
    WorldLight w;
    w.directional = l.directional;
    w.position = l.directional ? glm::normalize(worldFromEye3 * l.position) : glm::vec3(worldFromEye * glm::vec4(l.position, 1.0f));
    w.spot = l.spot;
    w.spotDirection = glm::normalize(worldFromEye3 * l.spotDirection);
    w.cosCutoff = l.cosCutoff;
    w.spotExponent = l.spotExponent;
    const glm::vec3 diffuse(light.diffuse);
    if (diffuse.r < 0.0f || diffuse.g < 0.0f || diffuse.b < 0.0f)
      printWarning(std::string(backend) + ": light " + std::to_string(i) + " has a negative diffuse colour; its negative channels are taken as 0");
    w.intensity = glm::max(diffuse, glm::vec3(0.0f)) * light.intensity;
    w.radius = light.radius;
    out.push_back(w);
  }
  return out;
}

}  // namespace glint
