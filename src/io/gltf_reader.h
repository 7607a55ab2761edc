// What the glTF importer's files share: the reader that turns a model tinygltf has parsed into
// glint's objects, checking everything it reads. gltf.cpp loads the file and runs it;
// gltf_nodes.cpp walks the scene (transforms, cameras, lights), gltf_materials.cpp reads the
// materials and their textures, gltf_meshes.cpp the accessors and primitives.
#pragma once
#include <glint/error.h>
#include <glint/io.h>
#include <glint/scene.h>
#include <glint/texture.h>

#include "io/model_file.h"

#include <tiny_gltf.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace glint::detail {

constexpr double kMaxMagnitude = 1e18;  // as for OBJ: larger coordinates overflow cross products

// A JSON path into the document: "/array/i".
inline std::string gltfPath(const char* array, std::size_t i) { return std::string("/") + array + "/" + std::to_string(i); }

// A URI's percent-escapes decoded as tinygltf decodes them before it opens the file.
std::string decodeUri(const std::string& uri);
// Whether `p` (normalized, links resolved) lies inside the directory `dir` (confine_uris).
bool isInsideDirectory(const std::filesystem::path& p, const std::filesystem::path& dir);

class GltfReader {
public:
  GltfReader(const tinygltf::Model& model, const std::string& file, const ModelOptions& options)
      : g_(model), file_(file), options_(options) {}

  ImportedModel read();

private:
  [[noreturn]] void fail(const std::string& where, const std::string& message) const { throw Error(file_, where, message); }
  void warnOnce(const std::string& what) {
    if (warned_.insert(what).second) warn(options_, file_, what);
  }
  std::string name(const std::string& given, const char* kind, std::size_t i) const {
    return given.empty() ? std::string(kind) + " " + std::to_string(i) : given;
  }
  std::string materialName(std::size_t i) const { return name(g_.materials[i].name, "material", i); }
  double finite(double v, const std::string& where) const;  // within kMaxMagnitude
  float unit(double v, const std::string& where) const;     // finite and in [0, 1]

  // gltf_nodes.cpp: the scene's node trees, cameras and lights.
  std::vector<int> sceneRoots() const;
  glm::mat4 localMatrix(const tinygltf::Node& node, const std::string& where) const;
  void visit(const tinygltf::Node& node, std::size_t n, const glm::mat4& world);
  ImportedCamera camera(std::size_t i, const glm::mat4& world) const;
  ImportedLight light(std::size_t i, const glm::mat4& world);

  // gltf_materials.cpp: materials, their textures named; the base colour texture read and decoded
  // as Material::texture.
  Material material(int index);
  // KHR_texture_transform of a textureInfo: uv' = offset + R(-rotation) (scale * uv), and the
  // TEXCOORD set it reads (its texCoord override, else the textureInfo's).
  struct UvTransform {
    glm::vec2 offset{0.0f}, scale{1.0f};
    float rotation = 0.0f;
    int texCoord = 0;
    glm::vec2 apply(glm::vec2 uv) const;
    bool operator==(const UvTransform&) const = default;
  };
  UvTransform uvTransform(const tinygltf::TextureInfo& info, const std::string& where) const;
  // A normalTextureInfo or occlusionTextureInfo as the plain textureInfo it extends.
  template <class Info>
  static tinygltf::TextureInfo plainInfo(const Info& in) {
    tinygltf::TextureInfo t;
    t.index = in.index;
    t.texCoord = in.texCoord;
    t.extensions = in.extensions;
    return t;
  }
  // A material's five textures as textureInfos with their paths under the material, in the order
  // that picks a primitive's one set of texture coordinates (the first present): base colour,
  // emissive, metallic-roughness, normal, occlusion.
  struct TextureSlot {
    tinygltf::TextureInfo info;
    const char* path;
  };
  static std::array<TextureSlot, 5> textureSlots(const tinygltf::Material& gm) {
    return {{{gm.pbrMetallicRoughness.baseColorTexture, "/pbrMetallicRoughness/baseColorTexture"},
             {gm.emissiveTexture, "/emissiveTexture"},
             {gm.pbrMetallicRoughness.metallicRoughnessTexture, "/pbrMetallicRoughness/metallicRoughnessTexture"},
             {plainInfo(gm.normalTexture), "/normalTexture"},
             {plainInfo(gm.occlusionTexture), "/occlusionTexture"}}};
  }
  // The base colour texture of material `index` (< 0: the default material, none), or none.
  std::optional<Texture> baseColorTexture(int index);
  // A textureInfo's texture: its image decoded, its sampler's filters and wraps.
  std::optional<Texture> textureOf(const tinygltf::TextureInfo& info);
  std::shared_ptr<const TextureImage> opaqueImage(const std::shared_ptr<const TextureImage>& image);
  std::shared_ptr<const TextureImage> textureImage(std::size_t image);
  std::optional<double> extensionNumber(const tinygltf::Material& gm, const char* extension, const char* key,
                                        const std::string& where) const;
  TextureRef texture(int index, int texCoord, const std::string& where);
  std::string imageSource(std::size_t image);

  // gltf_meshes.cpp: accessors, primitives and the meshes built from them.
  struct Data {
    const unsigned char* bytes = nullptr;  // null: all zeros (an accessor without a bufferView)
    std::size_t stride = 0, count = 0;
    int componentType = 0;
  };
  struct Primitive {
    std::string where;
    int mode;
    int material;
    Data positions, normals, indices, colors, texcoords, tangents;
    bool hasNormals = false, hasIndices = false, hasColors = false, hasTexcoords = false, hasTangents = false;
    UvTransform uv;  // of its material's base colour texture (identity without)
    int colorComponents = 4;  // COLOR_0: VEC3 or VEC4
    std::size_t corners() const { return hasIndices ? indices.count : positions.count; }
    std::uint64_t triangles() const {
      const std::size_t n = corners();
      return mode == TINYGLTF_MODE_TRIANGLES ? n / 3 : (n >= 3 ? n - 2 : 0);
    }
  };
  const tinygltf::BufferView& bufferView(int index, const std::string& where) const;
  Data accessor(int index, const std::string& where, int type, std::initializer_list<int> componentTypes, const char* what) const;
  static glm::vec3 vec3At(const Data& d, std::size_t i);
  static std::uint32_t indexAt(const Data& d, std::size_t i);
  static glm::vec4 colorAt(const Data& d, std::size_t i, int components);
  static glm::vec2 texcoordAt(const Data& d, std::size_t i);
  std::vector<Primitive> primitives(std::size_t m);
  void countTriangles(const std::vector<int>& roots);
  std::shared_ptr<const Mesh> meshOf(std::size_t m);
  std::shared_ptr<const Mesh> buildMesh(std::size_t m);

  const tinygltf::Model& g_;
  const std::string& file_;
  const ModelOptions& options_;
  ImportedModel out_;
  std::map<std::size_t, std::shared_ptr<const Mesh>> meshes_;
  std::map<std::size_t, std::shared_ptr<const TextureImage>> images_;  // decoded base colour images
  std::map<const TextureImage*, std::shared_ptr<const TextureImage>> opaqueImages_;  // OPAQUE's copies (alpha 255)
  std::map<const TextureImage*, std::shared_ptr<const TextureImage>> linearImages_;  // emissive textures, linear
  std::set<std::string> warned_;
};

}  // namespace glint::detail
