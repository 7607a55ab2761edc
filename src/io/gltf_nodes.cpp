// The glTF scene: the default scene's node trees walked depth first, each node's transform, and the
// cameras and KHR_lights_punctual lights on the nodes (docs/scene-format.md#gltf).
#include "io/gltf_reader.h"

#include "core/text.h"
#include "io/gltf_mapping.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

namespace glint::detail {

namespace {
constexpr float kPi = 3.14159265358979323846f;
}  // namespace

ImportedModel GltfReader::read() {
  // extensionsRequired and extensionsUsed were checked before tinygltf read the file (gltf.cpp).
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
    const std::string where = gltfPath("nodes", n);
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
  // Without scenes every node is a root or some node's child: one never reached is in a cycle.
  if (g_.scenes.empty())
    for (std::size_t n = 0; n < g_.nodes.size(); ++n)
      if (parentOf[n] == -2)
        fail(gltfPath("nodes", n) + "/children", "node " + std::to_string(n) +
                                                     " is in a cycle of children (the node hierarchy must be a set of disjoint trees)");
  // Like an OBJ without faces: a model that brings nothing (no mesh drawn, no light, no camera) is
  // a mistake, not an empty object. A file of lights or cameras alone is a lighting rig or a camera
  // imported on purpose, so it loads, but with a warning: the same file exported by mistake without
  // its meshes (a Blender export of metaballs keeps the camera and the lamp) would else draw
  // nothing in silence.
  const std::string nothing = g_.meshes.empty() ? "contains no meshes" : "no node of its scene holds a mesh";
  if (out_.objects.empty() && out_.lights.empty() && out_.cameras.empty())
    fail("", g_.meshes.empty() ? nothing : nothing + " (nothing to draw)");
  if (out_.objects.empty())
    warnOnce(nothing + ": only its " + std::to_string(out_.lights.size()) + " light(s) and " +
             std::to_string(out_.cameras.size()) + " camera(s) are imported, nothing is drawn from it");
  return std::move(out_);
}

std::vector<int> GltfReader::sceneRoots() const {
  int scene = g_.defaultScene;
  if (scene >= 0 && std::size_t(scene) >= g_.scenes.size())
    fail("/scene", "scene " + std::to_string(scene) + " refers to no scene (" + std::to_string(g_.scenes.size()) + " in the file)");
  if (scene < 0 && !g_.scenes.empty()) scene = 0;
  std::vector<int> roots;
  if (scene >= 0) {
    roots = g_.scenes[std::size_t(scene)].nodes;
    for (int r : roots)
      if (r < 0 || std::size_t(r) >= g_.nodes.size())
        fail(gltfPath("scenes", std::size_t(scene)) + "/nodes",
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

double GltfReader::finite(double v, const std::string& where) const {
  if (!std::isfinite(v) || std::fabs(v) > kMaxMagnitude)
    fail(where, fmtNumber(v) + " is out of range (numbers in a model are at most 1e18 in magnitude)");
  return v;
}

glm::mat4 GltfReader::localMatrix(const tinygltf::Node& node, const std::string& where) const {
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

void GltfReader::visit(const tinygltf::Node& node, std::size_t n, const glm::mat4& world) {
  const std::string where = gltfPath("nodes", n);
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

// --- cameras and lights -------------------------------------------------------------------------

ImportedCamera GltfReader::camera(std::size_t i, const glm::mat4& world) const {
  const tinygltf::Camera& c = g_.cameras[i];
  const std::string where = gltfPath("cameras", i);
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

ImportedLight GltfReader::light(std::size_t i, const glm::mat4& world) {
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
      auto [cutoff, exponent] = spotFromCone(float(inner), float(outer));
      gl.spotDirection = glm::vec3(0.0f, 0.0f, -1.0f);
      gl.spotCutoff = std::min(cutoff, 90.0f);
      gl.spotExponent = exponent;
    }
  } else {
    fail(where + "/type", "\"" + l.type + "\" is not one of \"point\", \"spot\", \"directional\"");
  }
  return {name(l.name, "light", i), l.type, gl};
}

}  // namespace glint::detail
