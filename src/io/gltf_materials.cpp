// The glTF materials: the metallic-roughness factors and KHR_materials_ior and _emissive_strength,
// checked, then mapped onto Material by materialFromPbr (gltf_mapping.cpp).
#include "io/gltf_reader.h"

#include "core/text.h"
#include "io/gltf_mapping.h"

namespace glint::detail {

float GltfReader::unit(double v, const std::string& where) const {
  finite(v, where);
  if (v < 0.0 || v > 1.0) fail(where, fmtNumber(v) + " is outside [0, 1]");
  return float(v);
}

Material GltfReader::material(int index) {
  if (index < 0)  // glTF's default material (spec 3.9.6): white, metallic 1, roughness 1
    return materialFromPbr(glm::vec4(1.0f), 1.0f, 1.0f, glm::vec3(0.0f), 1.5f);
  const std::size_t i = std::size_t(index);
  if (i >= g_.materials.size()) fail("", "material " + std::to_string(index) + " refers to no material");
  const tinygltf::Material& gm = g_.materials[i];
  const std::string where = gltfPath("materials", i);
  const auto& pbr = gm.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() != 4)
    fail(where + "/pbrMetallicRoughness/baseColorFactor", "expected 4 numbers, got " + std::to_string(pbr.baseColorFactor.size()));
  glm::vec4 base;
  for (int k = 0; k < 4; ++k)
    base[k] = unit(pbr.baseColorFactor[std::size_t(k)], where + "/pbrMetallicRoughness/baseColorFactor/" + std::to_string(k));
  const float metallic = unit(pbr.metallicFactor, where + "/pbrMetallicRoughness/metallicFactor");
  const float roughness = unit(pbr.roughnessFactor, where + "/pbrMetallicRoughness/roughnessFactor");
  glm::vec3 emissive(0.0f);
  if (!gm.emissiveFactor.empty()) {
    if (gm.emissiveFactor.size() != 3)
      fail(where + "/emissiveFactor", "expected 3 numbers, got " + std::to_string(gm.emissiveFactor.size()));
    for (int k = 0; k < 3; ++k) emissive[k] = unit(gm.emissiveFactor[std::size_t(k)], where + "/emissiveFactor/" + std::to_string(k));
  }
  float ior = 1.5f;  // glTF's default
  auto ext = gm.extensions.find("KHR_materials_ior");
  if (ext != gm.extensions.end() && ext->second.IsObject() && ext->second.Has("ior")) {
    const tinygltf::Value& v = ext->second.Get("ior");
    if (!v.IsNumber()) fail(where + "/extensions/KHR_materials_ior/ior", "expected a number");
    const double x = finite(v.GetNumberAsDouble(), where + "/extensions/KHR_materials_ior/ior");
    if (x != 0.0 && x < 1.0) fail(where + "/extensions/KHR_materials_ior/ior", fmtNumber(x) + " must be 0 or at least 1");
    ior = float(x);
  }
  ext = gm.extensions.find("KHR_materials_emissive_strength");
  if (ext != gm.extensions.end() && ext->second.IsObject() && ext->second.Has("emissiveStrength")) {
    const tinygltf::Value& v = ext->second.Get("emissiveStrength");
    const std::string p = where + "/extensions/KHR_materials_emissive_strength/emissiveStrength";
    if (!v.IsNumber()) fail(p, "expected a number");
    const double x = finite(v.GetNumberAsDouble(), p);
    if (x < 0.0) fail(p, fmtNumber(x) + " must not be negative");
    emissive *= float(x);
  }
  if (pbr.baseColorTexture.index >= 0 || pbr.metallicRoughnessTexture.index >= 0 || gm.emissiveTexture.index >= 0 ||
      gm.normalTexture.index >= 0 || gm.occlusionTexture.index >= 0)
    warnOnce("textures are ignored: materials use their factors only");
  return materialFromPbr(base, metallic, roughness, emissive, ior);
}

}  // namespace glint::detail
