// Model files in a scene (docs/scene-format.md#mesh): a `"type": "mesh"` shape's reference, the
// loading of OBJ and glTF files (each file and normals mode loaded once per scene, its warnings
// printed once), and the merging of a glTF file's nodes, lights and camera into the scene.
#pragma once
#include <glint/io.h>
#include <glint/scene.h>

#include "io/json_reader.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

namespace glint::json_io {

struct ModelRef {
  std::filesystem::path full;
  bool gltf = false;
  ModelOptions options;
  // "up_axis": "z": the file is z-up; the object's transform gets yUpFromZUp first.
  bool zUp = false;
  std::string key;  // for the caches: the file and how its normals are made
};

bool isModelShape(const json& j);

// A z-up model turned y-up: the rotation of -90 degrees about x, (x, y, z) -> (x, z, -y), exactly.
glm::mat4 yUpFromZUp();

class ModelImporter {
public:
  ModelImporter(const JsonReader& in, std::filesystem::path baseDir, ImportReport* report)
      : in_(in), baseDir_(std::move(baseDir)), report_(report) {}

  // The scene's "gltf": {"materials"} (or --legacy-materials), for every model read after it.
  void setLegacyMaterials(bool legacy) { legacyMaterials_ = legacy; }
  // Reads and checks a mesh shape's keys (path, normals, crease_angle) and the file's format.
  ModelRef read(const json& j, const std::string& path) const;

  // An OBJ file's mesh, with at most `budget` triangles.
  std::shared_ptr<const Mesh> loadObj(const ModelRef& ref, const std::string& path, std::uint64_t budget);

  // A glTF file's objects (one per node with a mesh, placed by proto's transform times the
  // node's, named "proto/node"), its lights, and its first camera when the scene gives none.
  // `overrideMaterials`: the object gives "material", which replaces the model's own materials.
  void addGltf(Scene& scene, const Object& proto, bool overrideMaterials, const ModelRef& ref, const std::string& path,
               std::uint64_t& budget);

  // The camera of the first glTF file that has one, and where it came from.
  const std::optional<Camera>& camera() const { return camera_; }
  const std::string& cameraSource() const { return cameraFrom_; }

private:
  template <typename Load>
  auto load(const ModelRef& ref, const std::string& path, std::uint64_t budget, Load load)
      -> decltype(load(ref.full, ModelOptions()));
  // A new entry of the import report for `ref` (null without a report).
  ImportReport::File* reportFile(const ModelRef& ref, const std::string& path);

  const JsonReader& in_;
  bool legacyMaterials_ = false;
  std::filesystem::path baseDir_;
  ImportReport* report_;
  std::map<std::string, std::shared_ptr<const Mesh>> meshes_;
  std::map<std::string, std::shared_ptr<const ImportedModel>> models_;
  std::set<std::string> warned_;
  std::optional<Camera> camera_;
  std::string cameraFrom_;
};

// Whether an object lights its mesh with the mesh's own materials: yes unless it gives `material`.
// Fails when it gives back_material without material for such a mesh.
bool useMeshMaterials(const JsonReader& in, const json& object, const std::string& path, const Mesh& mesh);

// The limits every scene shares (docs/scene-format.md#limits).
constexpr std::size_t kMaxLights = 4096;
constexpr std::size_t kMaxObjects = 65535;
constexpr std::uint64_t kMaxTriangles = 10'000'000;  // whole scene (about 3 GB to render), checked before building
// Takes `triangles` from the scene's budget, or fails at `path` naming the limit.
void spend(const JsonReader& in, std::uint64_t triangles, const std::string& path, std::uint64_t& budget);

}  // namespace glint::json_io
