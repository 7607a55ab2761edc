// glTF → the lighting model: the two mappings documented in docs/scene-format.md#gltf.
#pragma once
#include <glint/scene.h>

#include <utility>

namespace glint::detail {

// Metallic-roughness → the nearest glMaterial; the PBR values are kept in Material::pbr.
Material materialFromPbr(glm::vec4 baseColor, float metallic, float roughness, glm::vec3 emissive, float ior);

// KHR_lights_punctual's cone (inner, outer, radians) → {GL_SPOT_CUTOFF (degrees), GL_SPOT_EXPONENT}.
std::pair<float, float> spotFromCone(float inner, float outer);

}  // namespace glint::detail
