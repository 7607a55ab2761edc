// The glTF materials: the metallic-roughness factors and KHR_materials_ior, _emissive_strength,
// _transmission and _unlit, checked, then mapped onto Material by materialFromPbr (gltf_mapping.cpp). Textures
// are named (the image's file, or FILE#images/N for an embedded image); the base colour texture is
// also read and decoded, with its sampler, as Material::texture (GL_MODULATE), the others are not.
#include "io/gltf_reader.h"

#include "core/text.h"
#include "io/gltf_mapping.h"

#include <cmath>
#include <filesystem>
#include <tuple>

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
  if (index < 0) {  // glTF's default material (spec 3.9.6): white, metallic 1, roughness 1
    PbrMaterial pbr;
    pbr.metallic = pbr.roughness = 1.0f;
    Material m = materialFromPbr(pbr, 1.5f, 0.0f);
    if (!options_.legacyMaterials) m.reflection = Reflection::Ggx;
    return m;
  }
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
  if (transmissionTexture) warnOnce("transmission textures are not drawn (those materials use their transmissionFactor)");
  Material m = materialFromPbr(pbr, ior, transmission);
  if (!options_.legacyMaterials) m.reflection = Reflection::Ggx;
  if (gm.extensions.count("KHR_materials_unlit")) {
    // KHR_materials_unlit: the base colour whatever the lights. In GL's terms a material that only
    // emits it (nothing reflected), which a base colour texture modulates like any lit colour.
    m.ambient = m.specular = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    m.diffuse = glm::vec4(0.0f, 0.0f, 0.0f, pbr.baseColor.a);
    m.emission = glm::vec4(glm::vec3(pbr.baseColor), 1.0f);
    m.shininess = 0.0f;
    m.reflection = Reflection::BlinnPhong;  // nothing reflected: the model does not matter
  }
  if (!pbr.baseColorTexture.empty()) m.texture = baseColorTexture(index);
  if (m.texture && !options_.legacyMaterials) {
    // The GGX mapping lights in linear light (an unlit material too: its scene is written sRGB):
    // the base colour texels (sRGB-encoded, glTF 2.0 §3.9.2) are decoded once, as GL decodes an
    // SRGB8_ALPHA8 texture; the Blinn-Phong mapping keeps them as the fixed-function texture stage
    // reads them.
    auto& linear = linearImages_[m.texture->image.get()];
    if (!linear) linear = linearizedImage(*m.texture->image);
    m.texture->image = linear;
  }
  if (!pbr.emissiveTexture.empty()) {
    // Emissive texels are sRGB-encoded colours (glTF 2.0 §3.9.5), added: decoded to linear once.
    m.emissionTexture = textureOf(gm.emissiveTexture);
    auto& linear = linearImages_[m.emissionTexture->image.get()];
    if (!linear) linear = linearizedImage(*m.emissionTexture->image);
    m.emissionTexture->image = linear;
    // One set of texture coordinates per primitive (the base colour texture's, else the emissive's).
    if (!pbr.baseColorTexture.empty()) {
      const UvTransform a = uvTransform(mr.baseColorTexture, where + "/pbrMetallicRoughness/baseColorTexture");
      const UvTransform b = uvTransform(gm.emissiveTexture, where + "/emissiveTexture");
      if (a != b)
        warnOnce("an emissive texture reads other texture coordinates than its material's base colour texture "
                 "(another TEXCOORD set or KHR_texture_transform): it is sampled at the base colour texture's");
    }
  }
  // The metallic-roughness, normal and occlusion maps: linear data (glTF 2.0 §3.9.3 to 3.9.5), kept
  // as stored; per-fragment inputs of GGX under Phong shading (Material::metallicRoughnessTexture).
  const std::array<TextureSlot, 5> slots = textureSlots(gm);  // base colour, emissive, then the three maps
  struct Map {
    const TextureSlot& slot;
    const TextureRef& ref;  // empty: none, or left out with a warning (texture())
    std::optional<Texture> Material::*texture;
  };
  const tinygltf::TextureInfo* first = !pbr.baseColorTexture.empty() ? &slots[0].info : !pbr.emissiveTexture.empty() ? &slots[1].info : nullptr;
  for (const Map& map : {Map{slots[2], pbr.metallicRoughnessTexture, &Material::metallicRoughnessTexture},
                         Map{slots[3], pbr.normalTexture, &Material::normalTexture},
                         Map{slots[4], pbr.occlusionTexture, &Material::occlusionTexture}}) {
    if (map.ref.empty()) continue;
    m.*map.texture = textureOf(map.slot.info);
    if (!first) {
      first = &map.slot.info;
      continue;
    }
    if (uvTransform(*first, where) != uvTransform(map.slot.info, where + map.slot.path))
      warnOnce("a material's textures read different texture coordinates (another TEXCOORD set or KHR_texture_transform): "
               "all are sampled at its first texture's (base colour, emissive, metallic-roughness, normal, occlusion)");
  }
  // glTF 2.0 §3.9.4 (alpha coverage): OPAQUE ignores alpha, so the diffuse alpha is 1 and a base
  // colour image with any alpha below 255 is drawn from a copy with alpha 255; MASK is the alpha
  // test at alphaCutoff; BLEND is alpha blending.
  if (gm.alphaMode == "MASK") {
    m.alphaMode = AlphaMode::Mask;
    m.alphaCutoff = unit(gm.alphaCutoff, where + "/alphaCutoff");
  } else if (gm.alphaMode == "BLEND") {
    m.alphaMode = AlphaMode::Blend;
  } else if (gm.alphaMode == "OPAQUE" || gm.alphaMode.empty()) {
    m.diffuse.a = 1.0f;
    if (m.pbr) m.pbr->baseColor.a = 1.0f;  // GGX's alpha is the base colour's
    if (m.texture && m.texture->image) m.texture->image = opaqueImage(m.texture->image);
  } else {
    fail(where + "/alphaMode", "\"" + gm.alphaMode + "\" is not OPAQUE, MASK or BLEND");
  }
  return m;
}

namespace {

// glTF 2.0 §5.26 (sampler): the GL enums of magFilter, minFilter, wrapS and wrapT.
std::optional<TextureFilter> filterOf(int gl) {
  switch (gl) {
    case 9728: return TextureFilter::Nearest;
    case 9729: return TextureFilter::Linear;
    case 9984: return TextureFilter::NearestMipmapNearest;
    case 9985: return TextureFilter::LinearMipmapNearest;
    case 9986: return TextureFilter::NearestMipmapLinear;
    case 9987: return TextureFilter::LinearMipmapLinear;
    default: return std::nullopt;
  }
}
std::optional<TextureWrap> wrapOf(int gl) {
  switch (gl) {
    case 10497: return TextureWrap::Repeat;
    case 33071: return TextureWrap::ClampToEdge;
    case 33648: return TextureWrap::MirroredRepeat;
    default: return std::nullopt;
  }
}

}  // namespace

// KHR_texture_transform (its README): matrix = T * R * S applied to (u, v, 1), where the rotation
// turns the UVs counter-clockwise in the image (v down): u' = cos r u + sin r v, v' = -sin r u + cos r v.
glm::vec2 GltfReader::UvTransform::apply(glm::vec2 uv) const {
  const double c = std::cos(double(rotation)), s = std::sin(double(rotation));
  const double u = double(scale.x) * uv.x, v = double(scale.y) * uv.y;
  return glm::vec2(float(offset.x + c * u + s * v), float(offset.y - s * u + c * v));
}

GltfReader::UvTransform GltfReader::uvTransform(const tinygltf::TextureInfo& info, const std::string& where) const {
  UvTransform t;
  t.texCoord = info.texCoord;
  auto ext = info.extensions.find("KHR_texture_transform");
  if (ext == info.extensions.end()) return t;
  const std::string ep = where + "/extensions/KHR_texture_transform";
  if (!ext->second.IsObject()) fail(ep, "expected an object");
  const tinygltf::Value& v = ext->second;
  auto pair = [&](const char* key, glm::vec2 fallback) {
    if (!v.Has(key)) return fallback;
    const tinygltf::Value& a = v.Get(key);
    const std::string kp = ep + "/" + key;
    if (!a.IsArray() || a.ArrayLen() != 2) fail(kp, "expected 2 numbers");
    glm::vec2 out;
    for (int k = 0; k < 2; ++k) {
      if (!a.Get(k).IsNumber()) fail(kp + "/" + std::to_string(k), "expected a number");
      out[k] = float(finite(a.Get(k).GetNumberAsDouble(), kp + "/" + std::to_string(k)));
    }
    return out;
  };
  t.offset = pair("offset", t.offset);
  t.scale = pair("scale", t.scale);
  if (v.Has("rotation")) {
    if (!v.Get("rotation").IsNumber()) fail(ep + "/rotation", "expected a number");
    t.rotation = float(finite(v.Get("rotation").GetNumberAsDouble(), ep + "/rotation"));
  }
  if (v.Has("texCoord")) {
    const tinygltf::Value& tc = v.Get("texCoord");
    if (!tc.IsInt() || tc.GetNumberAsInt() < 0) fail(ep + "/texCoord", "expected an integer >= 0");
    t.texCoord = tc.GetNumberAsInt();
  }
  return t;
}

// The base colour texture of a material whose baseColorTexture names a readable image (texture()
// has checked the references): the image decoded, the sampler's filters and wraps.
std::optional<Texture> GltfReader::baseColorTexture(int index) {
  if (index < 0) return std::nullopt;
  return textureOf(g_.materials[std::size_t(index)].pbrMetallicRoughness.baseColorTexture);
}

std::optional<Texture> GltfReader::textureOf(const tinygltf::TextureInfo& info) {
  if (info.index < 0) return std::nullopt;
  const tinygltf::Texture& gt = g_.textures[std::size_t(info.index)];
  Texture t;  // glint's defaults: LINEAR_MIPMAP_LINEAR, LINEAR, REPEAT (glTF leaves filters to the viewer)
  if (gt.sampler >= 0) {
    if (std::size_t(gt.sampler) >= g_.samplers.size())
      fail(gltfPath("textures", std::size_t(info.index)) + "/sampler",
           "sampler " + std::to_string(gt.sampler) + " refers to no sampler (" + std::to_string(g_.samplers.size()) + " in the file)");
    const tinygltf::Sampler& s = g_.samplers[std::size_t(gt.sampler)];
    const std::string sp = gltfPath("samplers", std::size_t(gt.sampler));
    if (s.magFilter != -1) {
      auto f = filterOf(s.magFilter);
      if (!f || (*f != TextureFilter::Nearest && *f != TextureFilter::Linear))
        fail(sp + "/magFilter", std::to_string(s.magFilter) + " is not 9728 (NEAREST) or 9729 (LINEAR)");
      t.magFilter = *f;
    }
    if (s.minFilter != -1) {
      auto f = filterOf(s.minFilter);
      if (!f) fail(sp + "/minFilter", std::to_string(s.minFilter) + " is not a minification filter (9728, 9729, 9984 to 9987)");
      t.minFilter = *f;
    }
    for (auto [gl, wrap, key] : {std::tuple{s.wrapS, &t.wrapS, "/wrapS"}, std::tuple{s.wrapT, &t.wrapT, "/wrapT"}}) {
      auto w = wrapOf(gl);
      if (!w) fail(sp + key, std::to_string(gl) + " is not 10497 (REPEAT), 33071 (CLAMP_TO_EDGE) or 33648 (MIRRORED_REPEAT)");
      *wrap = *w;
    }
  }
  t.image = textureImage(std::size_t(g_.textures[std::size_t(info.index)].source));
  return t;
}

// The image with every alpha set to 255 (its mipmaps too), once per image; the image itself when
// it is opaque already.
std::shared_ptr<const TextureImage> GltfReader::opaqueImage(const std::shared_ptr<const TextureImage>& image) {
  auto [it, inserted] = opaqueImages_.try_emplace(image.get());
  if (!inserted) return it->second;
  bool translucent = false;
  for (const TextureLevel& l : image->levels)
    for (std::size_t k = 3; k < l.rgba.size() && !translucent; k += 4) translucent = l.rgba[k] != 255;
  if (!translucent) return it->second = image;
  auto copy = std::make_shared<TextureImage>(*image);
  for (TextureLevel& l : copy->levels)
    for (std::size_t k = 3; k < l.rgba.size(); k += 4) l.rgba[k] = 255;
  return it->second = copy;
}

// An image decoded once per model: from its buffer view (.glb), its data URI (kept as it was by
// the image callback in gltf.cpp) or its file, which must lie inside the model's directory unless
// confine_uris is off.
std::shared_ptr<const TextureImage> GltfReader::textureImage(std::size_t i) {
  auto [it, inserted] = images_.try_emplace(i);
  if (!inserted) return it->second;
  const tinygltf::Image& image = g_.images[i];
  const std::string where = gltfPath("images", i);
  const std::string name = file_ + "#images/" + std::to_string(i);
  if (image.bufferView >= 0) {
    const tinygltf::BufferView& bv = bufferView(image.bufferView, where + "/bufferView");
    it->second = decodeTextureImage(g_.buffers[std::size_t(bv.buffer)].data.data() + bv.byteOffset, bv.byteLength, name);
  } else if (image.as_is) {
    it->second = decodeTextureImage(image.image.data(), image.image.size(), name);
  } else if (!image.uri.empty()) {
    const std::filesystem::path dir = std::filesystem::path(file_).parent_path();
    const std::filesystem::path path = (dir / std::filesystem::path(decodeUri(image.uri)).relative_path()).lexically_normal();
    if (options_.confineUris) {
      std::error_code ec;
      const std::filesystem::path real = std::filesystem::weakly_canonical(path, ec);
      const std::filesystem::path base = std::filesystem::weakly_canonical(std::filesystem::absolute(dir.empty() ? std::filesystem::path(".") : dir, ec), ec);
      if (ec || !isInsideDirectory(real, base))
        fail(where + "/uri", "the URI \"" + image.uri +
                                 "\" leads outside the model's directory (give the mesh shape \"confine_uris\": false to allow it)");
    }
    try {
      it->second = loadTextureImage(path);
    } catch (const Error& e) {
      images_.erase(it);
      throw Error(file_, where + "/uri", "\"" + image.uri + "\" (" + path.string() + "): " + e.message(), e.kind());
    }
  } else {
    fail(where, "the image has no data");
  }
  return it->second;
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
