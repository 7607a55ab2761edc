// glTF 2.0 (.gltf and .glb), read by tinygltf: the default scene's triangle meshes with their node
// transforms, metallic-roughness materials mapped onto glMaterial, KHR_lights_punctual lights and
// cameras. The mappings (gltf_mapping.cpp) are documented in docs/scene-format.md#gltf.
//
// tinygltf parses the JSON, decodes data URIs and reads the .bin files (through the file callbacks
// below, which keep it inside the model's directory); glint checks everything it then reads:
// indices, accessor ranges inside their buffers, numbers, the node hierarchy.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/shapes.h>

#include "io/gltf_mapping.h"
#include "core/text.h"
#include "io/model_file.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>

namespace glint {

namespace {


constexpr double kMaxMagnitude = 1e18;        // as for OBJ: larger coordinates overflow cross products
constexpr std::size_t kMaxMaterials = 65535;  // Mesh::vertexMaterial is 16-bit
// tinygltf holds the whole JSON document, and a few hundred bytes per value in its own structures:
// bounding the values bounds its memory, whatever the file size.
constexpr std::size_t kMaxJsonValues = std::size_t(1) << 22;
constexpr std::size_t kMaxJsonDepth = 128;
constexpr std::uint64_t kMaxVertices = 30'000'000;  // read from the scene's primitives, in all
constexpr std::size_t kMaxImplicitElements = std::size_t(1) << 24;  // an accessor without a buffer view
constexpr float kPi = 3.14159265358979323846f;

// --- the file callbacks tinygltf reads through ----------------------------------------------------

struct FsContext {
  std::string baseDir;  // absolute, ending in '/'
  std::uintmax_t bytesRead = 0;  // the .bin and image files together
};

// Only files under the model's directory, reached by a relative URI: not tinygltf's fallback to the
// current directory, and nothing with a scheme (there is no network access).
bool fileExists(const std::string& path, void* user) {
  const auto* fs = static_cast<const FsContext*>(user);
  if (path.compare(0, fs->baseDir.size(), fs->baseDir) != 0) return false;
  if (path.find("://") != std::string::npos) return false;
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

std::string expandFilePath(const std::string& path, void*) { return path; }  // no shell expansion

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* fs = static_cast<FsContext*>(user);
  auto failWith = [&](const std::string& why) {
    if (err) *err += why;
    return false;
  };
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return failWith("cannot be read");
  if (size > detail::kMaxModelBytes)
    return failWith("the file is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(detail::kMaxModelBytes));
  if (size > detail::kMaxModelBytes - std::min(fs->bytesRead, detail::kMaxModelBytes))
    return failWith("the model's files together are more than the limit of " + std::to_string(detail::kMaxModelBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) return failWith("cannot be read");
  out->resize(std::size_t(size));
  in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size));
  if (std::uintmax_t(in.gcount()) != size) return failWith("read failed");
  fs->bytesRead += size;
  return true;
}

bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "glint writes no files while loading a model";
  return false;
}

// Images are not decoded: glint draws no textures.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

std::string firstLine(const std::string& text) {
  std::size_t b = text.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  std::size_t e = text.find_first_of("\r\n", b);
  std::string line = text.substr(b, e == std::string::npos ? std::string::npos : e - b);
  while (!line.empty() && (line.back() == ' ' || line.back() == '.')) line.pop_back();
  return line;
}

std::string idx(const char* array, std::size_t i) { return std::string("/") + array + "/" + std::to_string(i); }

// A pass over the JSON before tinygltf parses it, building nothing: a syntax error gets its line and
// column, and a document too big or too deep for tinygltf's memory and stack is refused.
class JsonScan : public nlohmann::json_sax<nlohmann::json> {
public:
  std::string error;
  std::size_t errorAt = 0;

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t&) override { return true; }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
    errorAt = position;
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line L, column C: <reason>"
    std::string what = e.what();
    if (what.rfind("[json.exception", 0) == 0 && what.find("] ") != std::string::npos) what = what.substr(what.find("] ") + 2);
    if (what.rfind("parse error", 0) == 0 && what.find(": ") != std::string::npos) what = what.substr(what.find(": ") + 2);
    error = what;
    return false;
  }

private:
  bool value() {
    if (++values_ <= kMaxJsonValues) return true;
    error = "the JSON has more than " + std::to_string(kMaxJsonValues) + " values, the limit for a glTF file";
    return false;
  }
  bool open() {
    if (++depth_ > kMaxJsonDepth) {
      error = "the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels";
      return false;
    }
    return value();
  }
  bool close() {
    --depth_;
    return true;
  }
  std::size_t values_ = 0, depth_ = 0;
};

void scanJson(std::string_view json, const std::string& file, const char* what) {
  JsonScan scan;
  if (nlohmann::json::sax_parse(json.begin(), json.end(), &scan)) return;
  if (scan.error.empty()) scan.error = "cannot be parsed";
  if (scan.errorAt == 0) throw Error(file, "", "malformed glTF: " + scan.error);
  throw Error(file, std::string(what) + lineColumnText(json, scan.errorAt - 1),
              "invalid JSON: " + scan.error);
}

class GltfReader {
public:
  GltfReader(const tinygltf::Model& model, const std::string& file, const ModelOptions& options)
      : g_(model), file_(file), options_(options) {}

  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw Error(file_, where, message);
  }
  void warnOnce(const std::string& what) {
    if (warned_.insert(what).second) detail::warn(options_, file_, what);
  }

  ImportedModel read() {
    for (const std::string& ext : g_.extensionsRequired)
      if (ext != "KHR_lights_punctual" && ext != "KHR_materials_ior" && ext != "KHR_materials_emissive_strength")
        fail("/extensionsRequired", "requires the extension " + ext + ", which glint does not support");
    for (std::size_t i = 0; i < g_.materials.size(); ++i) out_.materialNames.push_back(materialName(i));
    if (!g_.animations.empty()) warnOnce("animations are ignored: the scene is drawn as the nodes are placed");
    if (!g_.skins.empty()) warnOnce("skins are ignored: skinned meshes are drawn as their node places them");

    std::vector<int> roots = sceneRoots();
    countTriangles(roots);
    // Depth first, parents before children, in the order the file lists them.
    std::vector<int> parentOf(g_.nodes.size(), -2);  // -2: not reached
    struct Item {
      int node;
      glm::mat4 parentWorld;
    };
    std::vector<Item> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, glm::mat4(1.0f)});
    for (int r : roots) {
      if (parentOf[std::size_t(r)] != -2) fail("/scenes", "node " + std::to_string(r) + " is listed twice as a root");
      parentOf[std::size_t(r)] = -1;
    }
    while (!stack.empty()) {
      Item item = stack.back();
      stack.pop_back();
      const std::size_t n = std::size_t(item.node);
      const tinygltf::Node& node = g_.nodes[n];
      const std::string where = idx("nodes", n);
      const glm::mat4 world = item.parentWorld * localMatrix(node, where);
      for (int k = 0; k < 4; ++k)
        for (int c = 0; c < 4; ++c)
          if (!std::isfinite(world[k][c])) fail(where, "the node's world transform overflows");
      visit(node, n, world);
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
        const int child = *it;
        if (child < 0 || std::size_t(child) >= g_.nodes.size())
          fail(where + "/children", "child " + std::to_string(child) + " refers to no node (" + std::to_string(g_.nodes.size()) + " in the file)");
        if (parentOf[std::size_t(child)] != -2)
          fail(where + "/children", "node " + std::to_string(child) +
                                        " is reached twice (the node hierarchy must be a set of disjoint trees)");
        parentOf[std::size_t(child)] = int(n);
        stack.push_back({child, world});
      }
    }
    return std::move(out_);
  }

private:
  std::string name(const std::string& given, const char* kind, std::size_t i) const {
    return given.empty() ? std::string(kind) + " " + std::to_string(i) : given;
  }
  std::string materialName(std::size_t i) const { return name(g_.materials[i].name, "material", i); }

  std::vector<int> sceneRoots() const {
    int scene = g_.defaultScene;
    if (scene >= 0 && std::size_t(scene) >= g_.scenes.size())
      fail("/scene", "scene " + std::to_string(scene) + " refers to no scene (" + std::to_string(g_.scenes.size()) + " in the file)");
    if (scene < 0 && !g_.scenes.empty()) scene = 0;
    std::vector<int> roots;
    if (scene >= 0) {
      roots = g_.scenes[std::size_t(scene)].nodes;
      for (int r : roots)
        if (r < 0 || std::size_t(r) >= g_.nodes.size())
          fail(idx("scenes", std::size_t(scene)) + "/nodes",
               "node " + std::to_string(r) + " refers to no node (" + std::to_string(g_.nodes.size()) + " in the file)");
    } else {
      // No scenes: every node that is no other node's child.
      std::vector<bool> child(g_.nodes.size(), false);
      for (const auto& n : g_.nodes)
        for (int c : n.children)
          if (c >= 0 && std::size_t(c) < child.size()) child[std::size_t(c)] = true;
      for (std::size_t i = 0; i < g_.nodes.size(); ++i)
        if (!child[i]) roots.push_back(int(i));
    }
    return roots;
  }

  double finite(double v, const std::string& where) const {
    if (!std::isfinite(v) || std::fabs(v) > kMaxMagnitude)
      fail(where, fmtNumber(v) + " is out of range (numbers in a model are at most 1e18 in magnitude)");
    return v;
  }

  glm::mat4 localMatrix(const tinygltf::Node& node, const std::string& where) const {
    auto check = [&](const std::vector<double>& v, const char* key, std::size_t n) {
      if (!v.empty() && v.size() != n)
        fail(where + "/" + key, std::string("expected ") + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
      for (std::size_t i = 0; i < v.size(); ++i) finite(v[i], where + "/" + key + "/" + std::to_string(i));
    };
    check(node.matrix, "matrix", 16);
    check(node.translation, "translation", 3);
    check(node.rotation, "rotation", 4);
    check(node.scale, "scale", 3);
    if (!node.matrix.empty()) {  // (tinygltf reads no translation, rotation or scale beside a matrix)
      float m[16];
      for (int i = 0; i < 16; ++i) m[i] = float(node.matrix[std::size_t(i)]);
      return glm::make_mat4(m);  // column-major, as glTF stores it
    }
    glm::mat4 t(1.0f), r(1.0f), s(1.0f);
    if (!node.translation.empty())
      t = glm::translate(glm::mat4(1.0f), glm::vec3(node.translation[0], node.translation[1], node.translation[2]));
    if (!node.rotation.empty()) {
      glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // glTF: x, y, z, w
      const double len = glm::length(q);
      if (!(len > 0.0)) fail(where + "/rotation", "the rotation quaternion must not be zero");
      r = glm::mat4_cast(glm::quat(q / len));
    }
    if (!node.scale.empty()) s = glm::scale(glm::mat4(1.0f), glm::vec3(node.scale[0], node.scale[1], node.scale[2]));
    return t * r * s;  // glTF: T * R * S
  }

  void visit(const tinygltf::Node& node, std::size_t n, const glm::mat4& world) {
    const std::string where = idx("nodes", n);
    const std::string nodeName = name(node.name, "node", n);
    if (node.mesh >= 0) {
      if (std::size_t(node.mesh) >= g_.meshes.size())
        fail(where + "/mesh", "mesh " + std::to_string(node.mesh) + " refers to no mesh (" + std::to_string(g_.meshes.size()) + " in the file)");
      std::shared_ptr<const Mesh> mesh = meshOf(std::size_t(node.mesh));
      if (mesh) {
        if (glm::determinant(glm::mat3(world)) == 0.0f)
          warnOnce(where + ": the node's transform is singular (a zero scale); its mesh is not drawn");
        else
          out_.objects.push_back({nodeName, mesh, name(g_.meshes[std::size_t(node.mesh)].name, "mesh", std::size_t(node.mesh)), world});
      }
    }
    if (node.camera >= 0) {
      if (std::size_t(node.camera) >= g_.cameras.size())
        fail(where + "/camera", "camera " + std::to_string(node.camera) + " refers to no camera (" + std::to_string(g_.cameras.size()) + " in the file)");
      out_.cameras.push_back(camera(std::size_t(node.camera), world));
    }
    auto ext = node.extensions.find("KHR_lights_punctual");
    if (ext != node.extensions.end()) {
      const std::string lp = where + "/extensions/KHR_lights_punctual/light";
      if (!ext->second.IsObject() || !ext->second.Has("light") || !ext->second.Get("light").IsNumber())
        fail(lp, "missing: the index of the light");
      const tinygltf::Value& v = ext->second.Get("light");
      const double li = v.GetNumberAsDouble();
      if (li != std::floor(li) || li < 0 || li >= double(g_.lights.size()))
        fail(lp, "light " + fmtNumber(li) + " refers to no light (" + std::to_string(g_.lights.size()) + " in the file)");
      out_.lights.push_back(light(std::size_t(li), world));
    }
  }

  // --- cameras and lights -----------------------------------------------------------------------

  ImportedCamera camera(std::size_t i, const glm::mat4& world) const {
    const tinygltf::Camera& c = g_.cameras[i];
    const std::string where = idx("cameras", i);
    Camera cam;
    if (c.type == "perspective") {
      const auto& p = c.perspective;
      const double yfov = finite(p.yfov, where + "/perspective/yfov");
      if (!(yfov > 0.0 && yfov < double(kPi))) fail(where + "/perspective/yfov", fmtNumber(yfov) + " must be in (0, pi) radians");
      const double znear = finite(p.znear, where + "/perspective/znear");
      if (!(znear > 0.0)) fail(where + "/perspective/znear", fmtNumber(znear) + " must be greater than 0");
      const double zfar = finite(p.zfar, where + "/perspective/zfar");
      if (zfar != 0.0 && !(zfar > znear))
        fail(where + "/perspective/zfar", fmtNumber(zfar) + " must be greater than znear (" + fmtNumber(znear) + ")");
      const double aspect = finite(p.aspectRatio, where + "/perspective/aspectRatio");
      if (aspect < 0.0) fail(where + "/perspective/aspectRatio", fmtNumber(aspect) + " must be greater than 0");
      cam.projection = Projection::Perspective;
      cam.fovy = float(yfov * 180.0 / double(kPi));
      cam.near = float(znear);
      cam.far = zfar == 0.0 ? float(znear) * 1000.0f : float(zfar);  // no zfar: infinite in glTF
      if (aspect > 0.0) cam.aspect = float(aspect);
    } else if (c.type == "orthographic") {
      const auto& o = c.orthographic;
      const double xmag = finite(o.xmag, where + "/orthographic/xmag"), ymag = finite(o.ymag, where + "/orthographic/ymag");
      if (xmag == 0.0) fail(where + "/orthographic/xmag", "must not be zero");
      if (ymag == 0.0) fail(where + "/orthographic/ymag", "must not be zero");
      const double znear = finite(o.znear, where + "/orthographic/znear"), zfar = finite(o.zfar, where + "/orthographic/zfar");
      if (znear < 0.0) fail(where + "/orthographic/znear", fmtNumber(znear) + " must not be negative");
      if (!(zfar > znear)) fail(where + "/orthographic/zfar", fmtNumber(zfar) + " must be greater than znear (" + fmtNumber(znear) + ")");
      cam.projection = Projection::Orthographic;
      cam.left = -float(xmag);
      cam.right = float(xmag);
      cam.bottom = -float(ymag);
      cam.top = float(ymag);
      cam.near = float(znear);
      cam.far = float(zfar);
    } else {
      fail(where + "/type", "\"" + c.type + "\" is not one of \"perspective\", \"orthographic\"");
    }
    // A glTF camera looks down its node's -z with +y up.
    cam.eye = glm::vec3(world * glm::vec4(0, 0, 0, 1));
    const glm::vec3 forward(world * glm::vec4(0, 0, -1, 0));
    cam.up = glm::vec3(world * glm::vec4(0, 1, 0, 0));
    if (!(glm::length(forward) > 0.0f) || glm::length(glm::cross(forward, cam.up)) <= 1e-6f * glm::length(forward) * glm::length(cam.up))
      fail(where, "the camera's node transform is degenerate (no viewing direction or up)");
    cam.center = cam.eye + glm::normalize(forward);
    return {name(c.name, "camera", i), cam};
  }

  ImportedLight light(std::size_t i, const glm::mat4& world) {
    const tinygltf::Light& l = g_.lights[i];
    const std::string where = "/extensions/KHR_lights_punctual/lights/" + std::to_string(i);
    glm::vec3 color(1.0f);
    if (!l.color.empty()) {
      if (l.color.size() != 3) fail(where + "/color", "expected 3 numbers, got " + std::to_string(l.color.size()));
      for (int k = 0; k < 3; ++k) {
        const double c = finite(l.color[std::size_t(k)], where + "/color/" + std::to_string(k));
        if (c < 0.0) fail(where + "/color/" + std::to_string(k), fmtNumber(c) + " must not be negative");
        color[k] = float(c);
      }
    }
    const double intensity = finite(l.intensity, where + "/intensity");
    if (intensity < 0.0) fail(where + "/intensity", fmtNumber(intensity) + " must not be negative");
    if (l.range != 0.0) {
      const double range = finite(l.range, where + "/range");
      if (!(range > 0.0)) fail(where + "/range", fmtNumber(range) + " must be greater than 0");
      warnOnce("a light's range is ignored: OpenGL's attenuation has no cut-off, the light reaches beyond it");
    }
    Light gl;
    gl.frame = LightFrame::World;
    gl.transform = world;  // glint composes the object's transform in front of it
    gl.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    gl.diffuse = gl.specular = glm::vec4(color * float(intensity), 1.0f);
    if (l.type == "directional") {
      gl.position = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);  // the light shines down its -z: towards it is +z
    } else if (l.type == "point" || l.type == "spot") {
      gl.position = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
      gl.attenuation = glm::vec3(0.0f, 0.0f, 1.0f);  // glTF: inverse square
      if (l.type == "spot") {
        const double inner = finite(l.spot.innerConeAngle, where + "/spot/innerConeAngle");
        const double outer = finite(l.spot.outerConeAngle, where + "/spot/outerConeAngle");
        if (!(outer > 0.0 && outer <= double(kPi) / 2.0))
          fail(where + "/spot/outerConeAngle", fmtNumber(outer) + " must be in (0, pi/2] radians");
        if (inner < 0.0 || inner > outer)
          fail(where + "/spot/innerConeAngle", fmtNumber(inner) + " must be in [0, outerConeAngle (" + fmtNumber(outer) + ")]");
        auto [cutoff, exponent] = detail::spotFromCone(float(inner), float(outer));
        gl.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
        gl.spotCutoff = std::min(cutoff, 90.0f);
        gl.spotExponent = exponent;
      }
    } else {
      fail(where + "/type", "\"" + l.type + "\" is not one of \"point\", \"spot\", \"directional\"");
    }
    return {name(l.name, "light", i), l.type, gl};
  }

  // --- materials ---------------------------------------------------------------------------------

  Material material(int index) {
    if (index < 0)  // glTF's default material (spec 3.9.6): white, metallic 1, roughness 1
      return detail::materialFromPbr(glm::vec4(1.0f), 1.0f, 1.0f, glm::vec3(0.0f), 1.5f);
    const std::size_t i = std::size_t(index);
    if (i >= g_.materials.size()) fail("", "material " + std::to_string(index) + " refers to no material");
    const tinygltf::Material& gm = g_.materials[i];
    const std::string where = idx("materials", i);
    const auto& pbr = gm.pbrMetallicRoughness;
    auto unit = [&](double v, const std::string& p) {
      finite(v, p);
      if (v < 0.0 || v > 1.0) fail(p, fmtNumber(v) + " is outside [0, 1]");
      return float(v);
    };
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
    return detail::materialFromPbr(base, metallic, roughness, emissive, ior);
  }

  // --- meshes ------------------------------------------------------------------------------------

  struct Data {
    const unsigned char* bytes = nullptr;  // null: all zeros (an accessor without a bufferView)
    std::size_t stride = 0, count = 0;
    int componentType = 0;
  };

  // An accessor's bytes, checked to lie within its buffer view and buffer.
  Data accessor(int index, const std::string& where, int type, std::initializer_list<int> componentTypes, const char* what) const {
    if (index < 0 || std::size_t(index) >= g_.accessors.size())
      fail(where, "accessor " + std::to_string(index) + " refers to no accessor (" + std::to_string(g_.accessors.size()) + " in the file)");
    const tinygltf::Accessor& a = g_.accessors[std::size_t(index)];
    const std::string ap = idx("accessors", std::size_t(index));
    if (a.sparse.isSparse) fail(ap + "/sparse", "sparse accessors are not supported");
    if (a.type != type || std::find(componentTypes.begin(), componentTypes.end(), a.componentType) == componentTypes.end())
      fail(ap, std::string("the accessor for ") + what + " has the wrong type or component type");
    if (a.count == 0) fail(ap + "/count", "must be at least 1");
    const std::size_t elem = std::size_t(tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType)) *
                                         tinygltf::GetNumComponentsInType(std::uint32_t(a.type)));
    Data d;
    d.count = a.count;
    d.componentType = a.componentType;
    d.stride = elem;
    if (a.bufferView < 0) {  // all zeros
      if (a.count > kMaxImplicitElements)
        fail(ap + "/count", std::to_string(a.count) + " elements without a buffer view is more than the limit of " +
                                std::to_string(kMaxImplicitElements));
      return d;
    }
    if (std::size_t(a.bufferView) >= g_.bufferViews.size())
      fail(ap + "/bufferView", "buffer view " + std::to_string(a.bufferView) + " refers to no buffer view");
    const tinygltf::BufferView& bv = g_.bufferViews[std::size_t(a.bufferView)];
    const std::string bp = idx("bufferViews", std::size_t(a.bufferView));
    if (bv.buffer < 0 || std::size_t(bv.buffer) >= g_.buffers.size())
      fail(bp + "/buffer", "buffer " + std::to_string(bv.buffer) + " refers to no buffer");
    const std::vector<unsigned char>& buf = g_.buffers[std::size_t(bv.buffer)].data;
    if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
      fail(bp, "bytes " + std::to_string(bv.byteOffset) + " to " + std::to_string(bv.byteOffset + bv.byteLength) +
                   " lie outside buffer " + std::to_string(bv.buffer) + " (" + std::to_string(buf.size()) + " bytes)");
    if (bv.byteStride != 0) {
      if (bv.byteStride < elem) fail(bp + "/byteStride", std::to_string(bv.byteStride) + " is less than an element (" + std::to_string(elem) + " bytes)");
      d.stride = bv.byteStride;
    }
    // The last element must end within the view: offset + (count - 1) * stride + elem <= length.
    const std::size_t room = bv.byteLength;
    if (a.byteOffset > room || elem > room - a.byteOffset || (a.count - 1) > (room - a.byteOffset - elem) / d.stride)
      fail(ap, "its " + std::to_string(a.count) + " elements do not fit in buffer view " + std::to_string(a.bufferView) +
                   " (" + std::to_string(bv.byteLength) + " bytes)");
    d.bytes = buf.data() + bv.byteOffset + a.byteOffset;
    return d;
  }

  static glm::vec3 vec3At(const Data& d, std::size_t i) {
    if (!d.bytes) return glm::vec3(0.0f);
    float v[3];
    std::memcpy(v, d.bytes + i * d.stride, sizeof v);
    return {v[0], v[1], v[2]};
  }
  static std::uint32_t indexAt(const Data& d, std::size_t i) {
    if (!d.bytes) return 0;
    const unsigned char* p = d.bytes + i * d.stride;
    switch (d.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p, 2);
        return v;
      }
      default: {
        std::uint32_t v;
        std::memcpy(&v, p, 4);
        return v;
      }
    }
  }

  struct Primitive {
    std::string where;
    int mode;
    int material;
    Data positions, normals, indices;
    bool hasNormals = false, hasIndices = false;
    std::size_t corners() const { return hasIndices ? indices.count : positions.count; }
    std::uint64_t triangles() const {
      const std::size_t n = corners();
      return mode == TINYGLTF_MODE_TRIANGLES ? n / 3 : (n >= 3 ? n - 2 : 0);
    }
  };

  // The drawable primitives of a mesh, checked; points and lines are skipped.
  std::vector<Primitive> primitives(std::size_t m) {
    std::vector<Primitive> out;
    const tinygltf::Mesh& mesh = g_.meshes[m];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& gp = mesh.primitives[p];
      Primitive prim;
      prim.where = idx("meshes", m) + "/primitives/" + std::to_string(p);
      prim.mode = gp.mode < 0 ? TINYGLTF_MODE_TRIANGLES : gp.mode;
      prim.material = gp.material;
      if (prim.mode >= TINYGLTF_MODE_POINTS && prim.mode <= TINYGLTF_MODE_LINE_STRIP) {
        warnOnce("points and lines are not drawn (only triangle primitives are)");
        continue;
      }
      if (prim.mode > TINYGLTF_MODE_TRIANGLE_FAN) fail(prim.where + "/mode", std::to_string(prim.mode) + " is not a primitive mode");
      auto pos = gp.attributes.find("POSITION");
      if (pos == gp.attributes.end()) fail(prim.where + "/attributes", "missing: POSITION");
      prim.positions = accessor(pos->second, prim.where + "/attributes/POSITION", TINYGLTF_TYPE_VEC3,
                                {TINYGLTF_COMPONENT_TYPE_FLOAT}, "POSITION (VEC3 of FLOAT)");
      auto nrm = gp.attributes.find("NORMAL");
      if (nrm != gp.attributes.end()) {
        prim.normals = accessor(nrm->second, prim.where + "/attributes/NORMAL", TINYGLTF_TYPE_VEC3,
                                {TINYGLTF_COMPONENT_TYPE_FLOAT}, "NORMAL (VEC3 of FLOAT)");
        if (prim.normals.count != prim.positions.count)
          fail(prim.where + "/attributes/NORMAL", std::to_string(prim.normals.count) + " normals for " +
                                                      std::to_string(prim.positions.count) + " positions");
        prim.hasNormals = true;
      }
      if (gp.indices >= 0) {
        prim.indices = accessor(gp.indices, prim.where + "/indices", TINYGLTF_TYPE_SCALAR,
                                {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                 TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
                                "indices (SCALAR of unsigned byte, short or int)");
        prim.hasIndices = true;
      }
      if (!gp.targets.empty()) warnOnce("morph targets are ignored: meshes are drawn in their base shape");
      out.push_back(prim);
    }
    return out;
  }

  // All triangles the scene will build, before any is: a huge model fails without allocating.
  void countTriangles(const std::vector<int>& roots) {
    std::set<int> meshes;
    std::vector<int> todo = roots;
    std::vector<bool> seen(g_.nodes.size(), false);
    while (!todo.empty()) {
      int n = todo.back();
      todo.pop_back();
      if (n < 0 || std::size_t(n) >= g_.nodes.size() || seen[std::size_t(n)]) continue;  // reported later
      seen[std::size_t(n)] = true;
      const tinygltf::Node& node = g_.nodes[std::size_t(n)];
      if (node.mesh >= 0 && std::size_t(node.mesh) < g_.meshes.size()) meshes.insert(node.mesh);
      todo.insert(todo.end(), node.children.begin(), node.children.end());
    }
    std::uint64_t total = 0, vertices = 0;
    for (int m : meshes)
      for (const Primitive& p : primitives(std::size_t(m))) {
        total += p.triangles();
        vertices += p.positions.count;
      }
    if (vertices > kMaxVertices)
      fail("", "the model's primitives have " + std::to_string(vertices) + " vertices, more than the limit of " +
                   std::to_string(kMaxVertices));
    if (total > options_.maxTriangles)
      fail("", "the model has " + std::to_string(total) + " triangles, more than the limit of " +
                   std::to_string(options_.maxTriangles) + " for it here");
  }

  std::shared_ptr<const Mesh> meshOf(std::size_t m) {
    auto it = meshes_.find(m);
    if (it != meshes_.end()) return it->second;
    std::shared_ptr<const Mesh> built = buildMesh(m);
    meshes_[m] = built;
    if (built) out_.meshNames.push_back(name(g_.meshes[m].name, "mesh", m));
    return built;
  }

  std::shared_ptr<const Mesh> buildMesh(std::size_t m) {
    const std::vector<Primitive> prims = primitives(m);
    // Averaged: face normals first, then smoothNormals welds and smooths them.
    const ObjNormals mode = options_.normals == ObjNormals::Averaged ? ObjNormals::Face : options_.normals;
    auto mesh = std::make_shared<Mesh>();
    Mesh& out = *mesh;
    // A mesh whose primitives name no material takes the object's; otherwise each primitive its own
    // (those without one glTF's default material).
    bool anyMaterial = false;
    for (const Primitive& p : prims) anyMaterial = anyMaterial || p.material >= 0;
    std::map<int, std::uint16_t> slots;
    std::vector<std::uint16_t> vertexMaterial;

    for (const Primitive& prim : prims) {
      const int matIndex = prim.material;
      if (matIndex >= 0 && std::size_t(matIndex) >= g_.materials.size())
        fail(prim.where + "/material", "material " + std::to_string(matIndex) + " refers to no material (" +
                                           std::to_string(g_.materials.size()) + " in the file)");
      std::uint16_t slot = 0;
      if (anyMaterial) {
        auto [s, inserted] = slots.try_emplace(matIndex, std::uint16_t(out.materials.size()));
        if (inserted) {
          if (out.materials.size() >= kMaxMaterials) fail(prim.where, "the mesh uses more than 65535 materials");
          out.materials.push_back(material(matIndex));
          out.materialNames.push_back(matIndex < 0 ? "(glTF default)" : materialName(std::size_t(matIndex)));
        }
        slot = s->second;
      }
      // Positions and normals, checked.
      const std::size_t nv = prim.positions.count;
      std::vector<glm::vec3> pos(nv), nrm;
      for (std::size_t i = 0; i < nv; ++i) {
        pos[i] = vec3At(prim.positions, i);
        for (int k = 0; k < 3; ++k)
          if (!std::isfinite(pos[i][k]) || std::fabs(pos[i][k]) > kMaxMagnitude)
            fail(prim.where + "/attributes/POSITION", "element " + std::to_string(i) + " is not a finite number within 1e18");
      }
      if (prim.hasNormals) {
        nrm.resize(nv);
        for (std::size_t i = 0; i < nv; ++i) {
          nrm[i] = vec3At(prim.normals, i);
          for (int k = 0; k < 3; ++k)
            if (!std::isfinite(nrm[i][k]) || std::fabs(nrm[i][k]) > kMaxMagnitude)
              fail(prim.where + "/attributes/NORMAL", "element " + std::to_string(i) + " is not a finite number within 1e18");
        }
      }
      // The corners, in order, as vertex numbers of this primitive.
      const std::size_t nc = prim.corners();
      std::vector<std::uint32_t> corner(nc);
      for (std::size_t i = 0; i < nc; ++i) {
        corner[i] = prim.hasIndices ? indexAt(prim.indices, i) : std::uint32_t(i);
        if (corner[i] >= nv)
          fail(prim.where + "/indices", "index " + std::to_string(corner[i]) + " (element " + std::to_string(i) +
                                            ") refers to no vertex (" + std::to_string(nv) + " in the primitive)");
      }
      // Triangles (glTF 2.0 spec 3.7.2.1: strips alternate their winding, fans pivot on the first vertex).
      const std::size_t base = out.positions.size();
      const bool shareVertices = mode == ObjNormals::File && prim.hasNormals;
      if (shareVertices) {
        out.positions.insert(out.positions.end(), pos.begin(), pos.end());
        out.normals.insert(out.normals.end(), nrm.begin(), nrm.end());
        vertexMaterial.resize(out.positions.size(), slot);
      }
      const std::uint64_t nt = prim.triangles();
      for (std::uint64_t t = 0; t < nt; ++t) {
        std::uint32_t a, b, c;
        if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
          a = corner[3 * t], b = corner[3 * t + 1], c = corner[3 * t + 2];
        } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
          a = corner[t];
          b = corner[t + 1 + t % 2];
          c = corner[t + 2 - t % 2];
        } else {
          a = corner[t + 1], b = corner[t + 2], c = corner[0];
        }
        if (glm::cross(pos[b] - pos[a], pos[c] - pos[a]) == glm::vec3(0.0f)) {
          ++out.droppedTriangles;
          continue;
        }
        if (shareVertices) {
          for (std::uint32_t v : {a, b, c}) out.indices.push_back(std::uint32_t(base + v));
        } else {
          const glm::vec3 n = faceNormal(pos[a], pos[b], pos[c]);
          for (std::uint32_t v : {a, b, c}) {
            out.indices.push_back(std::uint32_t(out.positions.size()));
            out.positions.push_back(pos[v]);
            out.normals.push_back(n);
            vertexMaterial.push_back(slot);
          }
        }
      }
    }
    if (out.indices.empty()) {
      if (out.droppedTriangles > 0) warnOnce(idx("meshes", m) + ": all of its triangles have zero area");
      return nullptr;
    }
    for (std::size_t t = 0; t < out.indices.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        glm::vec3& n = out.normals[out.indices[t + std::size_t(k)]];
        if (n == glm::vec3(0.0f))
          n = faceNormal(out.positions[out.indices[t]], out.positions[out.indices[t + 1]], out.positions[out.indices[t + 2]]);
      }
    if (!out.materials.empty()) out.vertexMaterial = std::move(vertexMaterial);
    if (options_.normals == ObjNormals::Averaged) out = smoothNormals(out, options_.creaseAngle);
    return mesh;
  }

  const tinygltf::Model& g_;
  const std::string& file_;
  const ModelOptions& options_;
  ImportedModel out_;
  std::map<std::size_t, std::shared_ptr<const Mesh>> meshes_;
  std::set<std::string> warned_;
};

}  // namespace

ImportedModel loadGltf(const std::filesystem::path& path, const ModelOptions& options) {
  const std::string name = path.string();
  std::string data = detail::readModelFile(path, name);
  FsContext fs;
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
  fs.baseDir = dir.string();
  if (fs.baseDir.empty() || fs.baseDir.back() != '/') fs.baseDir += '/';

  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &writeWholeFile, &fs});
  loader.SetImageLoader(&skipImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  const bool binary = data.size() >= 4 && std::memcmp(data.data(), "glTF", 4) == 0;
  const std::size_t size = data.size();
  if (!binary) {
    scanJson(data, name, "");
  } else if (size >= 20) {  // header, then the JSON chunk's length and type; tinygltf checks the rest
    std::uint32_t jsonLength;
    std::memcpy(&jsonLength, data.data() + 12, 4);
    if (std::uint64_t(jsonLength) + 20 <= size) scanJson(std::string_view(data).substr(20, jsonLength), name, "the JSON chunk, ");
  }
  data.append(16, '\0');  // slack: tinygltf's GLB reader may look a few bytes past a short chunk
  try {
    if (binary)
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(data.data()),
                                       unsigned(size), fs.baseDir);
    else
      ok = loader.LoadASCIIFromString(&model, &err, &warn, data.data(), unsigned(size), fs.baseDir);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {  // e.g. std::out_of_range from a GLB buffer of length 0
    throw Error(name, "", std::string("malformed glTF: ") + e.what());
  }
  if (!ok) {
    std::string why = firstLine(err);
    throw Error(name, "", "malformed glTF" + (why.empty() ? std::string() : ": " + why));
  }
  GltfReader reader(model, name, options);
  return reader.read();
}

}  // namespace glint
