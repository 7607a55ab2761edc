#include "io/json_models.h"

#include <glint/error.h>

#include "core/text.h"

#include <cmath>
#include <cstdio>

namespace glint::json_io {

bool isModelShape(const json& j) {
  return j.is_object() && j.contains("type") && j["type"].is_string() && j["type"].get<std::string>() == "mesh";
}

glm::mat4 yUpFromZUp() {
  glm::mat4 m(0.0f);  // columns: the images of x, y, z and the origin
  m[0] = {1, 0, 0, 0};
  m[1] = {0, 0, -1, 0};
  m[2] = {0, 1, 0, 0};
  m[3] = {0, 0, 0, 1};
  return m;
}

void spend(const JsonReader& in, std::uint64_t triangles, const std::string& path, std::uint64_t& budget) {
  if (triangles > budget)
    in.fail(path, "the scene would exceed " + std::to_string(kMaxTriangles) + " triangles in all (this shape has " +
                      std::to_string(triangles) + ")");
  budget -= triangles;
}

bool useMeshMaterials(const JsonReader& in, const json& oj, const std::string& p, const Mesh& mesh) {
  if (oj.contains("material") || !mesh.hasMaterials()) return false;
  if (oj.contains("back_material"))
    in.fail(p + "/back_material", "the model has its own materials, which light both sides; give \"material\" too to override them");
  return true;
}

ModelRef ModelImporter::read(const json& j, const std::string& path) const {
  in_.allowKeys(j, path, {"type", "path", "normals", "crease_angle", "confine_uris", "up_axis"});
  if (!j.contains("path")) in_.fail(path + "/path", "missing: the model file to load");
  std::filesystem::path rel = in_.string(j["path"], path + "/path");
  ModelRef r;
  if (j.contains("normals"))
    r.options.normals = in_.choice<ObjNormals>(j["normals"], path + "/normals",
                                           {{"file", ObjNormals::File}, {"face", ObjNormals::Face}, {"averaged", ObjNormals::Averaged}});
  if (j.contains("crease_angle")) {
    if (r.options.normals != ObjNormals::Averaged) in_.fail(path + "/crease_angle", "applies only with \"normals\": \"averaged\"");
    r.options.creaseAngle = in_.numberIn(j["crease_angle"], path + "/crease_angle", 0, 180);
  }
  if (j.contains("up_axis")) r.zUp = in_.choice<bool>(j["up_axis"], path + "/up_axis", {{"y", false}, {"z", true}});
  if (j.contains("confine_uris")) r.options.confineUris = in_.boolean(j["confine_uris"], path + "/confine_uris");
  r.options.legacyMaterials = legacyMaterials_;
  r.full = rel.is_absolute() ? rel : baseDir_ / rel;
  std::string ext = r.full.extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  r.gltf = ext == ".gltf" || ext == ".glb";
  if (ext != ".obj" && !r.gltf) in_.fail(path + "/path", "unsupported model format \"" + ext + "\" (supported: .obj, .gltf, .glb)");
  r.key = r.full.lexically_normal().string() + "\n" + std::to_string(int(r.options.normals)) + "\n" + fmtNumber(r.options.creaseAngle) +
          (r.options.confineUris ? "" : "\nanywhere") + (r.options.legacyMaterials ? "\nlegacy" : "");
  return r;
}

// Runs a loader with the triangles left to the scene; its errors keep the model's own location and
// name the scene entry that asked for it; its warnings are printed once per scene.
template <typename Load>
auto ModelImporter::load(const ModelRef& ref, const std::string& path, std::uint64_t budget, Load load)
    -> decltype(load(ref.full, ModelOptions())) {
  ModelOptions options = ref.options;
  options.maxTriangles = budget;
  std::vector<std::string> warnings;
  options.warnings = &warnings;
  try {
    auto result = load(ref.full, options);
    for (const std::string& w : warnings)
      if (warned_.insert(w).second) printWarning(w);
    return result;
  } catch (const Error& e) {
    throw Error(e.file(), e.where(), e.message() + " (loaded by " + in_.file() + " at " + path + "/path)", e.kind());
  }
}

ImportReport::File* ModelImporter::reportFile(const ModelRef& ref, const std::string& path) {
  if (!report_) return nullptr;
  ImportReport::File& f = report_->files.emplace_back();
  f.path = ref.full.string();
  f.entry = path + "/path";
  return &f;
}

std::shared_ptr<const Mesh> ModelImporter::loadObj(const ModelRef& ref, const std::string& path, std::uint64_t budget) {
  GLINT_CHECK(!ref.gltf);
  if (auto it = meshes_.find(ref.key); it != meshes_.end()) return it->second;
  auto mesh = std::make_shared<const Mesh>(
      load(ref, path, budget, [](const std::filesystem::path& f, const ModelOptions& o) { return glint::loadObj(f, o); }));
  meshes_[ref.key] = mesh;
  if (ImportReport::File* f = reportFile(ref, path)) {
    f->materials = mesh->materialNames;
    f->meshes.push_back(ref.full.filename().string());
  }
  return mesh;
}

void ModelImporter::addGltf(Scene& s, const Object& proto, bool overrideMaterials, const ModelRef& ref, const std::string& path,
                            std::uint64_t& budget) {
  std::shared_ptr<const ImportedModel> model;
  if (auto it = models_.find(ref.key); it != models_.end()) {
    model = it->second;
  } else {
    model = std::make_shared<const ImportedModel>(
        load(ref, path, budget, [](const std::filesystem::path& f, const ModelOptions& o) { return glint::loadGltf(f, o); }));
    models_[ref.key] = model;
    if (ImportReport::File* f = reportFile(ref, path)) {
      f->materials = model->materialNames;
      f->meshes = model->meshNames;
      f->extensionsHonoured = model->extensionsHonoured;
      f->extensionsIgnored = model->extensionsIgnored;
      for (const ImportedLight& l : model->lights) f->lights.push_back(l.name + " (" + l.type + ")");
      for (const ImportedCamera& c : model->cameras)
        f->cameras.push_back(c.name + (c.camera.projection == Projection::Perspective ? " (perspective)" : " (orthographic)"));
    }
  }
  const glm::mat4& world = proto.worldFromObject;
  for (const ImportedObject& io : model->objects) {
    Object o = proto;
    o.name = proto.name + "/" + io.name;
    o.mesh = io.mesh;
    o.worldFromObject = world * io.modelFromObject;
    if (!std::isfinite(glm::determinant(o.worldFromObject)))
      in_.fail(path + "/path", "node \"" + io.name + "\" of the model: the transform overflows");
    o.useMeshMaterials = !overrideMaterials && io.mesh->hasMaterials();
    spend(in_, io.mesh->triangleCount(), path, budget);
    if (s.objects.size() >= kMaxObjects)
      in_.fail(path + "/path", "the model's nodes bring the scene over the limit of " + std::to_string(kMaxObjects) + " objects");
    s.objects.push_back(std::move(o));
  }
  for (const ImportedLight& l : model->lights) {
    Light gl = l.light;
    gl.transform = world * gl.transform;
    const bool aimed = gl.position.w == 0.0f || gl.spotCutoff != 180.0f;  // a direction that must survive the transform
    const glm::vec3 dir = glm::mat3(gl.transform) * (gl.position.w == 0.0f ? glm::vec3(gl.position) : gl.spotDirection);
    if ((aimed && !(glm::length(dir) > 0.0f)) || !std::isfinite(glm::determinant(gl.transform)))
      in_.fail(path + "/path", "light \"" + l.name + "\" of the model has a degenerate transform");
    if (s.lights.size() >= kMaxLights)
      in_.fail(path + "/path", "the model's lights bring the scene over the limit of " + std::to_string(kMaxLights) + " lights");
    s.lights.push_back(gl);
  }
  if (!model->cameras.empty() && !camera_) {
    const ImportedCamera& ic = model->cameras.front();
    Camera c = ic.camera;
    c.eye = glm::vec3(world * glm::vec4(c.eye, 1.0f));
    c.center = glm::vec3(world * glm::vec4(c.center, 1.0f));
    c.up = glm::mat3(world) * c.up;
    if (!upIsUsable(c))
      in_.fail(path + "/path", "camera \"" + ic.name + "\" of the model is degenerate under the object's transform");
    camera_ = c;
    cameraFrom_ = "camera \"" + ic.name + "\" of " + ref.full.string();
  }
}

}  // namespace glint::json_io
