// The glTF materials: the metallic-roughness factors and KHR_materials_ior, _emissive_strength and
// _transmission, checked, then mapped onto Material by materialFromPbr (gltf_mapping.cpp). Textures
// are named (the image's file, or FILE#images/N for an embedded image), never read.
#include "io/gltf_reader.h"

#include "core/text.h"
#include "io/gltf_mapping.h"

#include <filesystem>

namespace glint::detail {

float GltfReader::unit(double v, const std::string& where) const {
  finite(v, where);
  if (v < 0.0 || v > 1.0) fail(where, fmtNumber(v) + " is outside [0, 1]");
  return float(v);
}

// The number `key` of a material extension, checked finite (`where` is its path); none when absent.
std::optional<double> GltfReader::extensionNumber(const tinygltf::Material& gm, const char* extension, const char* key,
                                                  const std::string& where) const {
  auto ext = gm.extensions.find(extension);
  if (ext == gm.extensions.end() || !ext->second.IsObject() || !ext->second.Has(key)) return std::nullopt;
  const tinygltf::Value& v = ext->second.Get(key);
  if (!v.IsNumber()) fail(where, "expected a number");
  return finite(v.GetNumberAsDouble(), where);
}

Material GltfReader::material(int index) {
  if (index < 0)  // glTF's default material (spec 3.9.6): white, metallic 1, roughness 1 (PbrMaterial's defaults)
    return materialFromPbr(PbrMaterial{}, 1.5f, 0.0f);
  const std::size_t i = std::size_t(index);
  if (i >= g_.materials.size()) fail("", "material " + std::to_string(index) + " refers to no material");
  const tinygltf::Material& gm = g_.materials[i];
  const std::string where = gltfPath("materials", i);
  const auto& mr = gm.pbrMetallicRoughness;
  PbrMaterial pbr;
  if (mr.baseColorFactor.size() != 4)
    fail(where + "/pbrMetallicRoughness/baseColorFactor", "expected 4 numbers, got " + std::to_string(mr.baseColorFactor.size()));
  for (int k = 0; k < 4; ++k)
    pbr.baseColor[k] = unit(mr.baseColorFactor[std::size_t(k)], where + "/pbrMetallicRoughness/baseColorFactor/" + std::to_string(k));
  pbr.metallic = unit(mr.metallicFactor, where + "/pbrMetallicRoughness/metallicFactor");
  pbr.roughness = unit(mr.roughnessFactor, where + "/pbrMetallicRoughness/roughnessFactor");
  if (!gm.emissiveFactor.empty()) {
    if (gm.emissiveFactor.size() != 3)
      fail(where + "/emissiveFactor", "expected 3 numbers, got " + std::to_string(gm.emissiveFactor.size()));
    for (int k = 0; k < 3; ++k) pbr.emissive[k] = unit(gm.emissiveFactor[std::size_t(k)], where + "/emissiveFactor/" + std::to_string(k));
  }
  float ior = 1.5f;  // glTF's default
  const std::string iorPath = where + "/extensions/KHR_materials_ior/ior";
  if (auto x = extensionNumber(gm, "KHR_materials_ior", "ior", iorPath)) {
    if (*x != 0.0 && *x < 1.0) fail(iorPath, fmtNumber(*x) + " must be 0 or at least 1");
    ior = float(*x);
  }
  const std::string strengthPath = where + "/extensions/KHR_materials_emissive_strength/emissiveStrength";
  if (auto x = extensionNumber(gm, "KHR_materials_emissive_strength", "emissiveStrength", strengthPath)) {
    if (*x < 0.0) fail(strengthPath, fmtNumber(*x) + " must not be negative");
    pbr.emissive *= float(*x);
  }
  float transmission = 0.0f;  // KHR_materials_transmission's default
  const std::string transmissionPath = where + "/extensions/KHR_materials_transmission/transmissionFactor";
  if (auto x = extensionNumber(gm, "KHR_materials_transmission", "transmissionFactor", transmissionPath))
    transmission = unit(*x, transmissionPath);

  // glTF 2.0 spec, material.normalTextureInfo and .occlusionTextureInfo: scale is any number, strength in [0, 1].
  pbr.normalScale = float(finite(gm.normalTexture.scale, where + "/normalTexture/scale"));
  pbr.occlusionStrength = unit(gm.occlusionTexture.strength, where + "/occlusionTexture/strength");
  pbr.baseColorTexture = texture(mr.baseColorTexture.index, mr.baseColorTexture.texCoord, where + "/pbrMetallicRoughness/baseColorTexture");
  pbr.metallicRoughnessTexture = texture(mr.metallicRoughnessTexture.index, mr.metallicRoughnessTexture.texCoord,
                                         where + "/pbrMetallicRoughness/metallicRoughnessTexture");
  pbr.normalTexture = texture(gm.normalTexture.index, gm.normalTexture.texCoord, where + "/normalTexture");
  pbr.occlusionTexture = texture(gm.occlusionTexture.index, gm.occlusionTexture.texCoord, where + "/occlusionTexture");
  pbr.emissiveTexture = texture(gm.emissiveTexture.index, gm.emissiveTexture.texCoord, where + "/emissiveTexture");
  auto tx = gm.extensions.find("KHR_materials_transmission");
  const bool transmissionTexture = tx != gm.extensions.end() && tx->second.IsObject() && tx->second.Has("transmissionTexture");
  if (mr.baseColorTexture.index >= 0 || mr.metallicRoughnessTexture.index >= 0 || gm.emissiveTexture.index >= 0 ||
      gm.normalTexture.index >= 0 || gm.occlusionTexture.index >= 0 || transmissionTexture)
    warnOnce("textures are not drawn yet: materials use their factors");
  return materialFromPbr(pbr, ior, transmission);
}

// A textureInfo (`where`): its texture's image and the TEXCOORD set it is read with.
TextureRef GltfReader::texture(int index, int texCoord, const std::string& where) {
  if (index == -1) return {};  // tinygltf's "none"
  if (index < 0 || std::size_t(index) >= g_.textures.size())
    fail(where + "/index", "texture " + std::to_string(index) + " refers to no texture (" + std::to_string(g_.textures.size()) +
                               " in the file)");
  if (texCoord < 0) fail(where + "/texCoord", std::to_string(texCoord) + " must not be negative");
  const tinygltf::Texture& t = g_.textures[std::size_t(index)];
  const std::string tp = gltfPath("textures", std::size_t(index));
  if (t.source == -1) {  // allowed: an extension may name the image instead
    warnOnce(tp + ": the texture names no image glint reads; it is left out");
    return {};
  }
  if (t.source < 0 || std::size_t(t.source) >= g_.images.size())
    fail(tp + "/source", "image " + std::to_string(t.source) + " refers to no image (" + std::to_string(g_.images.size()) +
                             " in the file)");
  TextureRef ref;
  ref.source = imageSource(std::size_t(t.source));
  if (!ref.source.empty()) ref.texCoord = texCoord;
  return ref;
}

// An image file is resolved as tinygltf resolves a buffer's URI: decoded, against the model's
// directory. An image in a buffer view or a data URI is FILE#images/N.
std::string GltfReader::imageSource(std::size_t i) {
  const tinygltf::Image& image = g_.images[i];
  const std::string where = gltfPath("images", i);
  if (image.uri.empty()) {  // tinygltf keeps the URI of a file only
    if (image.bufferView >= 0) bufferView(image.bufferView, where + "/bufferView");
    return file_ + "#images/" + std::to_string(i);
  }
  const std::filesystem::path path = decodeUri(image.uri);
  if (path.string().find("://") != std::string::npos) {  // as for buffers: no network, nothing outside the model's reach
    warnOnce(where + "/uri: \"" + image.uri + "\" is not a file glint reads; the texture is left out");
    return "";
  }
  // relative_path: tinygltf appends the URI to the directory, a leading '/' included.
  return (std::filesystem::path(file_).parent_path() / path.relative_path()).lexically_normal().string();
}

}  // namespace glint::detail
