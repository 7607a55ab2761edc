// glTF → the lighting model: the two mappings documented in docs/scene-format.md#gltf.
#pragma once
#include <glint/scene.h>

#include <utility>

namespace glint::detail {

// Metallic-roughness → the nearest glMaterial, with the optics (ior, KHR_materials_transmission's
// factor); the PBR description is kept in Material::pbr.
Material materialFromPbr(const PbrMaterial& pbr, float ior, float transmission);

// KHR_lights_punctual's cone (inner, outer, radians) → {GL_SPOT_CUTOFF (degrees), GL_SPOT_EXPONENT}.
std::pair<float, float> spotFromCone(float inner, float outer);

}  // namespace glint::detail
