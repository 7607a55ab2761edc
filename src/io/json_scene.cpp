// The scene format (docs/scene-format.md): strict JSON, every field optional with OpenGL's default,
// every error naming the file and the JSON path.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/shapes.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace glint {

namespace {

using json = nlohmann::json;

constexpr int kMaxImageSize = 16384;
constexpr std::size_t kMaxLights = 4096;
constexpr std::size_t kMaxObjects = 65535;
constexpr std::uint64_t kMaxTriangles = 10'000'000;  // whole scene (about 3 GB to render), checked before building meshes
constexpr std::uintmax_t kMaxSceneFileBytes = 64u << 20;

// Shortest text that reads back as the same value: a float the scene held as 0.05 prints "0.05".
std::string fmtNumber(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
std::string fmtNumber(float v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string joinNames(std::initializer_list<const char*> names) {
  std::string s;
  for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

const char* typeName(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

// JSON Pointer escaping (RFC 6901) of one key.
std::string escapeKey(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

class Parser {
public:
  Parser(std::string file, std::filesystem::path baseDir) : file_(std::move(file)), baseDir_(std::move(baseDir)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message) const {
    throw Error(file_, path.empty() ? "/" : path, message);
  }

  // --- primitive readers -------------------------------------------------------------------
  void requireObject(const json& j, const std::string& path) const {
    if (!j.is_object()) fail(path, std::string("expected an object, got ") + typeName(j));
  }
  void allowKeys(const json& j, const std::string& path, std::initializer_list<const char*> allowed) const {
    requireObject(j, path);
    for (auto it = j.begin(); it != j.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok = ok || it.key() == a;
      if (!ok)
        fail(path + "/" + escapeKey(it.key()),
             "unknown key \"" + it.key() + "\" (expected one of: " + joinNames(allowed) + ")");
    }
  }
  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, std::string("expected a number, got ") + typeName(j));
    double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be a finite number");
    return v;
  }
  float numberIn(const json& j, const std::string& path, double lo, double hi) const {
    double v = number(j, path);
    if (v < lo || v > hi) fail(path, fmtNumber(v) + " is outside [" + fmtNumber(lo) + ", " + fmtNumber(hi) + "]");
    return float(v);
  }
  float positive(const json& j, const std::string& path) const {
    double v = number(j, path);
    if (!(v > 0.0) || v > 1e30) fail(path, fmtNumber(v) + " must be greater than 0 (and at most 1e30)");
    return float(v);
  }
  float finiteFloat(const json& j, const std::string& path) const {
    double v = number(j, path);
    if (std::fabs(v) > 3.0e38) fail(path, fmtNumber(v) + " does not fit a 32-bit float");
    return float(v);
  }
  int integer(const json& j, const std::string& path, long lo, long hi) const {
    double v = number(j, path);
    if (v != std::floor(v)) fail(path, fmtNumber(v) + " must be an integer");
    if (v < double(lo) || v > double(hi))
      fail(path, fmtNumber(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return int(v);
  }
  bool boolean(const json& j, const std::string& path) const {
    if (!j.is_boolean()) fail(path, std::string("expected true or false, got ") + typeName(j));
    return j.get<bool>();
  }
  std::string string(const json& j, const std::string& path) const {
    if (!j.is_string()) fail(path, std::string("expected a string, got ") + typeName(j));
    return j.get<std::string>();
  }
  template <typename E>
  E choice(const json& j, const std::string& path, std::initializer_list<std::pair<const char*, E>> options) const {
    std::string s = string(j, path);
    std::string names;
    for (const auto& [name, value] : options) {
      if (s == name) return value;
      names += (names.empty() ? "" : ", ") + std::string("\"") + name + "\"";
    }
    fail(path, "\"" + s + "\" is not one of " + names);
  }
  std::vector<float> floats(const json& j, const std::string& path, std::size_t minLen, std::size_t maxLen) const {
    if (!j.is_array()) fail(path, std::string("expected an array of numbers, got ") + typeName(j));
    if (j.size() < minLen || j.size() > maxLen) {
      std::string want = minLen == maxLen ? std::to_string(minLen) : std::to_string(minLen) + " or " + std::to_string(maxLen);
      fail(path, "expected " + want + " numbers, got " + std::to_string(j.size()));
    }
    std::vector<float> out;
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(finiteFloat(j[i], path + "/" + std::to_string(i)));
    return out;
  }
  glm::vec3 vec3(const json& j, const std::string& path) const {
    auto v = floats(j, path, 3, 3);
    return {v[0], v[1], v[2]};
  }
  glm::vec4 vec4(const json& j, const std::string& path) const {
    auto v = floats(j, path, 4, 4);
    return {v[0], v[1], v[2], v[3]};
  }
  // [r,g,b] or [r,g,b,a]; OpenGL accepts any value for colours (they are clamped after lighting).
  glm::vec4 color(const json& j, const std::string& path) const {
    auto v = floats(j, path, 3, 4);
    return {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f};
  }

  // A list of ops composed as successive glTranslate/glRotate/glScale/glMultMatrix calls:
  // M = op0 * op1 * ... so the last op touches the vertices first.
  glm::mat4 transform(const json& j, const std::string& path) const {
    if (!j.is_array()) fail(path, std::string("expected an array of transform ops, got ") + typeName(j));
    glm::mat4 m(1.0f);
    for (std::size_t i = 0; i < j.size(); ++i) {
      const std::string p = path + "/" + std::to_string(i);
      const json& op = j[i];
      requireObject(op, p);
      if (op.size() != 1) fail(p, "a transform op has exactly one key: translate, rotate, scale or matrix");
      const std::string key = op.begin().key();
      const std::string vp = p + "/" + escapeKey(key);
      const json& v = op.begin().value();
      if (key == "translate") {
        m = glm::translate(m, vec3(v, vp));
      } else if (key == "rotate") {
        auto r = floats(v, vp, 4, 4);
        glm::vec3 axis(r[1], r[2], r[3]);
        if (glm::length(axis) == 0.0f) fail(vp, "the rotation axis must not be zero");
        m = glm::rotate(m, glm::radians(r[0]), axis);  // glRotate normalizes the axis (§2.11.2)
      } else if (key == "scale") {
        m = glm::scale(m, vec3(v, vp));
      } else if (key == "matrix") {
        auto f = floats(v, vp, 16, 16);
        m = m * glm::make_mat4(f.data());  // column-major, as glMultMatrixf
      } else {
        fail(vp, "unknown transform op \"" + key + "\" (expected one of: translate, rotate, scale, matrix)");
      }
    }
    if (!std::isfinite(glm::determinant(m))) fail(path, "the transform overflows");
    return m;
  }

  // --- sections -----------------------------------------------------------------------------
  void image(const json& j, const std::string& path, ImageSettings& im) const {
    allowKeys(j, path, {"width", "height", "background", "encoding"});
    if (j.contains("width")) im.width = integer(j["width"], path + "/width", 1, kMaxImageSize);
    if (j.contains("height")) im.height = integer(j["height"], path + "/height", 1, kMaxImageSize);
    if (j.contains("background")) im.background = color(j["background"], path + "/background");
    if (j.contains("encoding"))
      im.encoding = choice<Encoding>(j["encoding"], path + "/encoding", {{"linear", Encoding::Linear}, {"srgb", Encoding::Srgb}});
  }

  void camera(const json& j, const std::string& path, Camera& c) const {
    requireObject(j, path);
    if (j.contains("projection"))
      c.projection = choice<Projection>(j["projection"], path + "/projection",
                                        {{"perspective", Projection::Perspective}, {"orthographic", Projection::Orthographic}});
    if (c.projection == Projection::Perspective)
      allowKeys(j, path, {"eye", "center", "up", "projection", "fovy", "aspect", "near", "far"});
    else
      allowKeys(j, path, {"eye", "center", "up", "projection", "left", "right", "bottom", "top", "near", "far"});
    if (j.contains("eye")) c.eye = vec3(j["eye"], path + "/eye");
    if (j.contains("center")) c.center = vec3(j["center"], path + "/center");
    if (j.contains("up")) c.up = vec3(j["up"], path + "/up");
    glm::vec3 forward = c.center - c.eye;
    if (glm::length(forward) == 0.0f) fail(path + "/center", "the camera's center must differ from its eye");
    if (glm::length(glm::cross(forward, c.up)) <= 1e-6f * glm::length(forward) * glm::length(c.up))
      fail(path + "/up", "the up vector must not be zero or parallel to the viewing direction");
    if (c.projection == Projection::Perspective) {
      if (j.contains("fovy")) {
        c.fovy = finiteFloat(j["fovy"], path + "/fovy");
        if (!(c.fovy > 0.0f && c.fovy < 180.0f)) fail(path + "/fovy", fmtNumber(c.fovy) + " must be in (0, 180) degrees");
      }
      if (j.contains("aspect")) c.aspect = positive(j["aspect"], path + "/aspect");
      if (j.contains("near")) c.near = finiteFloat(j["near"], path + "/near");
      if (j.contains("far")) c.far = finiteFloat(j["far"], path + "/far");
      if (!(c.near > 0.0f)) fail(path + "/near", fmtNumber(c.near) + " must be greater than 0 for a perspective camera");
      if (!(c.far > c.near)) fail(path + "/far", fmtNumber(c.far) + " must be greater than near (" + fmtNumber(c.near) + ")");
    } else {
      if (j.contains("left")) c.left = finiteFloat(j["left"], path + "/left");
      if (j.contains("right")) c.right = finiteFloat(j["right"], path + "/right");
      if (j.contains("bottom")) c.bottom = finiteFloat(j["bottom"], path + "/bottom");
      if (j.contains("top")) c.top = finiteFloat(j["top"], path + "/top");
      if (j.contains("near")) c.near = finiteFloat(j["near"], path + "/near");
      if (j.contains("far")) c.far = finiteFloat(j["far"], path + "/far");
      if (c.left == c.right) fail(path + "/right", "left and right must differ (glOrtho)");
      if (c.bottom == c.top) fail(path + "/top", "bottom and top must differ (glOrtho)");
      if (c.near == c.far) fail(path + "/far", "near and far must differ (glOrtho)");
    }
  }

  void render(const json& j, const std::string& path, RenderSettings& r) const {
    allowKeys(j, path, {"shading", "reflection", "cull"});
    if (j.contains("shading")) r.shading = shading(j["shading"], path + "/shading");
    if (j.contains("reflection"))
      r.reflection = choice<Reflection>(j["reflection"], path + "/reflection",
                                        {{"blinn-phong", Reflection::BlinnPhong}, {"phong", Reflection::Phong}});
    if (j.contains("cull"))
      r.cull = choice<Cull>(j["cull"], path + "/cull", {{"none", Cull::None}, {"back", Cull::Back}, {"front", Cull::Front}});
  }

  Shading shading(const json& j, const std::string& path) const {
    return choice<Shading>(j, path, {{"flat", Shading::Flat}, {"gouraud", Shading::Gouraud}, {"phong", Shading::Phong}});
  }

  void lightModel(const json& j, const std::string& path, LightModel& m) const {
    allowKeys(j, path, {"ambient", "local_viewer", "two_side", "color_control"});
    if (j.contains("ambient")) m.ambient = color(j["ambient"], path + "/ambient");
    if (j.contains("local_viewer")) m.localViewer = boolean(j["local_viewer"], path + "/local_viewer");
    if (j.contains("two_side")) m.twoSide = boolean(j["two_side"], path + "/two_side");
    if (j.contains("color_control"))
      m.colorControl = choice<ColorControl>(j["color_control"], path + "/color_control",
                                            {{"single", ColorControl::Single}, {"separate_specular", ColorControl::SeparateSpecular}});
  }

  Material material(const json& j, const std::string& path) const {
    allowKeys(j, path, {"ambient", "diffuse", "specular", "emission", "shininess"});
    Material m;
    if (j.contains("ambient")) m.ambient = color(j["ambient"], path + "/ambient");
    if (j.contains("diffuse")) m.diffuse = color(j["diffuse"], path + "/diffuse");
    if (j.contains("specular")) m.specular = color(j["specular"], path + "/specular");
    if (j.contains("emission")) m.emission = color(j["emission"], path + "/emission");
    if (j.contains("shininess")) m.shininess = numberIn(j["shininess"], path + "/shininess", 0, 128);
    return m;
  }

  Light light(const json& j, const std::string& path) const {
    allowKeys(j, path, {"enabled", "position", "frame", "transform", "ambient", "diffuse", "specular", "spot_direction",
                        "spot_exponent", "spot_cutoff", "attenuation"});
    Light l;
    if (j.contains("enabled")) l.enabled = boolean(j["enabled"], path + "/enabled");
    if (j.contains("position")) l.position = vec4(j["position"], path + "/position");
    if (l.position.w == 0.0f && glm::vec3(l.position) == glm::vec3(0.0f))
      fail(path + "/position", "a directional light (w = 0) needs a non-zero direction");
    if (j.contains("frame"))
      l.frame = choice<LightFrame>(j["frame"], path + "/frame", {{"eye", LightFrame::Eye}, {"world", LightFrame::World}});
    if (j.contains("transform")) l.transform = transform(j["transform"], path + "/transform");
    if (j.contains("ambient")) l.ambient = color(j["ambient"], path + "/ambient");
    if (j.contains("diffuse")) l.diffuse = color(j["diffuse"], path + "/diffuse");
    if (j.contains("specular")) l.specular = color(j["specular"], path + "/specular");
    if (j.contains("spot_direction")) {
      l.spotDirection = vec3(j["spot_direction"], path + "/spot_direction");
      if (l.spotDirection == glm::vec3(0.0f)) fail(path + "/spot_direction", "the spot direction must not be zero");
    }
    if (j.contains("spot_exponent")) l.spotExponent = numberIn(j["spot_exponent"], path + "/spot_exponent", 0, 128);
    if (j.contains("spot_cutoff")) {
      // glLight: GL_INVALID_VALUE unless the cutoff is in [0, 90] or exactly 180.
      double c = number(j["spot_cutoff"], path + "/spot_cutoff");
      if (!((c >= 0.0 && c <= 90.0) || c == 180.0))
        fail(path + "/spot_cutoff", fmtNumber(c) + " is outside [0, 90] and is not 180");
      l.spotCutoff = float(c);
    }
    if (j.contains("attenuation")) {
      const std::string p = path + "/attenuation";
      auto a = floats(j["attenuation"], p, 3, 3);
      for (int i = 0; i < 3; ++i)
        if (a[std::size_t(i)] < 0.0f) fail(p + "/" + std::to_string(i), fmtNumber(a[std::size_t(i)]) + " is negative");
      if (a[0] == 0.0f && a[1] == 0.0f && a[2] == 0.0f) fail(p, "the attenuation factors must not all be zero");
      l.attenuation = {a[0], a[1], a[2]};
    }
    return l;
  }

  Material materialRef(const json& j, const std::string& path, const std::map<std::string, Material>& defined) const {
    if (j.is_string()) {
      auto it = defined.find(j.get<std::string>());
      if (it == defined.end()) fail(path, "material \"" + j.get<std::string>() + "\" is not defined in /materials");
      return it->second;
    }
    if (j.is_object()) return material(j, path);
    fail(path, std::string("expected a material name or an inline material object, got ") + typeName(j));
  }

  // Triangle count of a shape without building it, so absurd scenes fail before any allocation.
  std::uint64_t sphereTriangles(int subdivisions, SphereBase base) const {
    return std::uint64_t(base == SphereBase::Tetrahedron ? 4 : 20) << (2 * subdivisions);
  }

  // A procedural shape's "normals" and "crease_angle": `vertex` keeps the shape's own normals
  // (offered unless the shape has only face normals), `face` unshares the vertices into face
  // normals, `averaged` recomputes them with smoothNormals at the crease angle.
  enum class ShapeNormals { Vertex, Face, Averaged };
  struct NormalsSpec {
    ShapeNormals mode;
    float creaseAngle = kDefaultCreaseAngle;
  };
  NormalsSpec shapeNormals(const json& j, const std::string& path, bool vertexAllowed) const {
    NormalsSpec spec{vertexAllowed ? ShapeNormals::Vertex : ShapeNormals::Face};
    if (j.contains("normals"))
      spec.mode = vertexAllowed ? choice<ShapeNormals>(j["normals"], path + "/normals",
                                                       {{"vertex", ShapeNormals::Vertex}, {"face", ShapeNormals::Face}, {"averaged", ShapeNormals::Averaged}})
                                : choice<ShapeNormals>(j["normals"], path + "/normals", {{"face", ShapeNormals::Face}, {"averaged", ShapeNormals::Averaged}});
    if (j.contains("crease_angle")) {
      if (spec.mode != ShapeNormals::Averaged)
        fail(path + "/crease_angle", "applies only with \"normals\": \"averaged\"");
      spec.creaseAngle = numberIn(j["crease_angle"], path + "/crease_angle", 0, 180);
    }
    return spec;
  }
  static std::shared_ptr<const Mesh> withNormals(Mesh mesh, const NormalsSpec& spec) {
    if (spec.mode == ShapeNormals::Face) mesh = withFaceNormals(mesh);
    if (spec.mode == ShapeNormals::Averaged) mesh = smoothNormals(mesh, spec.creaseAngle);
    return std::make_shared<const Mesh>(std::move(mesh));
  }
  // radius, height, segments and open of a cylinder or a cone.
  struct RoundSpec {
    float radius = 1.0f, height = 2.0f;
    int segments = 32;
    bool open = false;
  };
  RoundSpec roundShape(const json& j, const std::string& path) const {
    allowKeys(j, path, {"type", "radius", "height", "segments", "open", "normals", "crease_angle"});
    RoundSpec r;
    if (j.contains("radius")) r.radius = positive(j["radius"], path + "/radius");
    if (j.contains("height")) r.height = positive(j["height"], path + "/height");
    if (j.contains("segments")) r.segments = integer(j["segments"], path + "/segments", 3, kMaxShapeSegments);
    if (j.contains("open")) r.open = boolean(j["open"], path + "/open");
    return r;
  }

  // Identical procedural shapes (the same JSON) are built once and shared by every object.
  std::shared_ptr<const Mesh> shape(const json& j, const std::string& path, std::uint64_t& triangleBudget) {
    const bool procedural = j.is_object() && j.contains("type") && j["type"].is_string() && j["type"] != "mesh";
    if (!procedural) return buildShape(j, path, triangleBudget);
    const std::string key = j.dump();
    auto it = shapeCache_.find(key);
    if (it != shapeCache_.end()) {
      spend(it->second->triangleCount() + it->second->droppedTriangles, path, triangleBudget);
      return it->second;
    }
    std::shared_ptr<const Mesh> mesh = buildShape(j, path, triangleBudget);
    shapeCache_.emplace(key, mesh);
    return mesh;
  }

  std::shared_ptr<const Mesh> buildShape(const json& j, const std::string& path, std::uint64_t& triangleBudget) {
    requireObject(j, path);
    if (!j.contains("type"))
      fail(path + "/type", "missing: the shape's type (sphere, plane, cube, cylinder, cone, torus, teapot or mesh)");
    const std::string type = string(j["type"], path + "/type");
    if (type == "sphere") {
      allowKeys(j, path, {"type", "radius", "subdivisions", "base", "normals", "crease_angle"});
      float radius = j.contains("radius") ? positive(j["radius"], path + "/radius") : 1.0f;
      int sub = j.contains("subdivisions") ? integer(j["subdivisions"], path + "/subdivisions", 0, kMaxSphereSubdivisions) : 4;
      SphereBase base = j.contains("base") ? choice<SphereBase>(j["base"], path + "/base",
                                                                 {{"tetrahedron", SphereBase::Tetrahedron}, {"icosahedron", SphereBase::Icosahedron}})
                                           : SphereBase::Tetrahedron;
      NormalsSpec normals = shapeNormals(j, path, true);
      spend(sphereTriangles(sub, base), path, triangleBudget);
      // Face normals straight from the subdivision (Angel's faceted sphere, vertex for vertex).
      if (normals.mode == ShapeNormals::Face) return std::make_shared<const Mesh>(makeSphere(radius, sub, base, SphereNormals::Face));
      return withNormals(makeSphere(radius, sub, base, SphereNormals::Vertex), normals);
    }
    if (type == "plane") {
      allowKeys(j, path, {"type", "size", "segments"});
      glm::vec2 size(2.0f);
      if (j.contains("size")) {
        auto s = floats(j["size"], path + "/size", 2, 2);
        for (int i = 0; i < 2; ++i)
          if (!(s[std::size_t(i)] > 0.0f)) fail(path + "/size/" + std::to_string(i), fmtNumber(s[std::size_t(i)]) + " must be greater than 0");
        size = {s[0], s[1]};
      }
      int segments = j.contains("segments") ? integer(j["segments"], path + "/segments", 1, 4096) : 1;
      spend(std::uint64_t(segments) * std::uint64_t(segments) * 2, path, triangleBudget);
      return std::make_shared<const Mesh>(makePlane(size, segments));
    }
    if (type == "torus") {
      allowKeys(j, path, {"type", "major_radius", "minor_radius", "wraps", "segments", "normals", "crease_angle"});
      float major = j.contains("major_radius") ? positive(j["major_radius"], path + "/major_radius") : 1.0f;
      float minor = j.contains("minor_radius") ? positive(j["minor_radius"], path + "/minor_radius") : 0.25f;
      int wraps = j.contains("wraps") ? integer(j["wraps"], path + "/wraps", 3, 65536) : 48;
      int segments = j.contains("segments") ? integer(j["segments"], path + "/segments", 3, 65536) : 24;
      NormalsSpec normals = shapeNormals(j, path, true);
      spend(std::uint64_t(wraps) * std::uint64_t(segments) * 2, path, triangleBudget);
      return withNormals(makeTorus(major, minor, wraps, segments), normals);
    }
    if (type == "cube") {
      allowKeys(j, path, {"type", "size", "normals", "crease_angle"});
      glm::vec3 size(2.0f);
      if (j.contains("size")) {
        const json& s = j["size"];
        if (s.is_array()) {
          size = vec3(s, path + "/size");
          for (int i = 0; i < 3; ++i)
            if (!(size[i] > 0.0f)) fail(path + "/size/" + std::to_string(i), fmtNumber(size[i]) + " must be greater than 0");
        } else if (s.is_number()) {
          size = glm::vec3(positive(s, path + "/size"));
        } else {
          fail(path + "/size", std::string("expected a number or [x, y, z], got ") + typeName(s));
        }
      }
      NormalsSpec normals = shapeNormals(j, path, false);
      spend(12, path, triangleBudget);
      // Built with face normals: "face" keeps the cube as it is.
      if (normals.mode == ShapeNormals::Face) return std::make_shared<const Mesh>(makeCube(size));
      return withNormals(makeCube(size), normals);
    }
    if (type == "cylinder" || type == "cone") {
      RoundSpec r = roundShape(j, path);
      NormalsSpec normals = shapeNormals(j, path, true);
      const bool cone = type == "cone";
      spend(std::uint64_t(r.segments) * ((cone ? 1u : 2u) + (r.open ? 0u : cone ? 1u : 2u)), path, triangleBudget);
      return withNormals(cone ? makeCone(r.radius, r.height, r.segments, r.open) : makeCylinder(r.radius, r.height, r.segments, r.open),
                         normals);
    }
    if (type == "teapot") {
      allowKeys(j, path, {"type", "level", "normals", "crease_angle"});
      int level = j.contains("level") ? integer(j["level"], path + "/level", 1, kMaxTeapotLevel) : 10;
      NormalsSpec normals = shapeNormals(j, path, true);
      spend(teapotTriangles(level), path, triangleBudget);
      return withNormals(makeTeapot(level), normals);
    }
    if (type == "mesh") {
      const ModelRef ref = modelRef(j, path);
      GLINT_CHECK(!ref.gltf);  // scene() expands a glTF file into objects before it gets here
      auto it = meshCache_.find(ref.key);
      if (it != meshCache_.end()) {
        spend(it->second->triangleCount(), path, triangleBudget);
        return it->second;
      }
      auto mesh = std::make_shared<const Mesh>(
          loadModel(ref, path, triangleBudget, [](const std::filesystem::path& f, const ModelOptions& o) { return loadObj(f, o); }));
      spend(mesh->triangleCount(), path, triangleBudget);
      meshCache_[ref.key] = mesh;
      if (report_) {
        ImportReport::File f;
        f.path = ref.full.string();
        f.entry = path + "/path";
        f.materials = mesh->materialNames;
        f.meshes.push_back(ref.full.filename().string());
        report_->files.push_back(std::move(f));
      }
      return mesh;
    }
    fail(path + "/type",
         "unknown shape type \"" + type + "\" (expected one of: sphere, plane, cube, cylinder, cone, torus, teapot, mesh)");
  }

  // --- model files: the `mesh` shape (docs/scene-format.md#mesh) ---------------------------------
  struct ModelRef {
    std::filesystem::path full;
    bool gltf = false;
    ModelOptions options;
    std::string key;  // for the caches: the file and how its normals are made
  };
  static bool isModelShape(const json& j) {
    return j.is_object() && j.contains("type") && j["type"].is_string() && j["type"].get<std::string>() == "mesh";
  }
  ModelRef modelRef(const json& j, const std::string& path) const {
    allowKeys(j, path, {"type", "path", "normals", "crease_angle"});
    if (!j.contains("path")) fail(path + "/path", "missing: the model file to load");
    std::filesystem::path rel = string(j["path"], path + "/path");
    ModelRef r;
    if (j.contains("normals"))
      r.options.normals = choice<ObjNormals>(j["normals"], path + "/normals",
                                             {{"file", ObjNormals::File}, {"face", ObjNormals::Face}, {"averaged", ObjNormals::Averaged}});
    if (j.contains("crease_angle")) {
      if (r.options.normals != ObjNormals::Averaged) fail(path + "/crease_angle", "applies only with \"normals\": \"averaged\"");
      r.options.creaseAngle = numberIn(j["crease_angle"], path + "/crease_angle", 0, 180);
    }
    r.full = rel.is_absolute() ? rel : baseDir_ / rel;
    std::string ext = r.full.extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    r.gltf = ext == ".gltf" || ext == ".glb";
    if (ext != ".obj" && !r.gltf) fail(path + "/path", "unsupported model format \"" + ext + "\" (supported: .obj, .gltf, .glb)");
    r.key = r.full.lexically_normal().string() + "\n" + std::to_string(int(r.options.normals)) + "\n" + fmtNumber(r.options.creaseAngle);
    return r;
  }

  // Runs a loader with the triangles left to the scene; its errors keep the model's own location and
  // name the scene entry that asked for it; its warnings are printed once per scene.
  template <typename Load>
  auto loadModel(const ModelRef& ref, const std::string& path, std::uint64_t budget, Load load)
      -> decltype(load(ref.full, ModelOptions())) {
    ModelOptions options = ref.options;
    options.maxTriangles = budget;
    std::vector<std::string> warnings;
    options.warnings = &warnings;
    try {
      auto result = load(ref.full, options);
      for (const std::string& w : warnings)
        if (warned_.insert(w).second) std::fprintf(stderr, "glint: warning: %s\n", w.c_str());
      return result;
    } catch (const Error& e) {
      throw Error(e.file(), e.where(), e.message() + " (loaded by " + file_ + " at " + path + "/path)", e.kind());
    }
  }

  // Whether an object lights its mesh with the mesh's own materials: yes unless it gives `material`.
  bool meshMaterials(const json& oj, const std::string& p, const Mesh& mesh) const {
    if (oj.contains("material") || !mesh.hasMaterials()) return false;
    if (oj.contains("back_material"))
      fail(p + "/back_material", "the model has its own materials, which light both sides; give \"material\" too to override them");
    return true;
  }

  // A glTF file's scene: an object for each node with a mesh (placed by the object's transform
  // times the node's), its lights, and its first camera when the scene file gives none.
  void addGltf(Scene& s, const Object& proto, const json& oj, const ModelRef& ref, const std::string& p, std::uint64_t& budget) {
    const std::string path = p + "/shape";
    std::shared_ptr<const ImportedModel> model;
    if (auto it = modelCache_.find(ref.key); it != modelCache_.end()) {
      model = it->second;
    } else {
      model = std::make_shared<const ImportedModel>(
          loadModel(ref, path, budget, [](const std::filesystem::path& f, const ModelOptions& o) { return loadGltf(f, o); }));
      modelCache_[ref.key] = model;
      if (report_) {
        ImportReport::File f;
        f.path = ref.full.string();
        f.entry = path + "/path";
        f.materials = model->materialNames;
        f.meshes = model->meshNames;
        for (const ImportedLight& l : model->lights) f.lights.push_back(l.name + " (" + l.type + ")");
        for (const ImportedCamera& c : model->cameras)
          f.cameras.push_back(c.name + (c.camera.projection == Projection::Perspective ? " (perspective)" : " (orthographic)"));
        report_->files.push_back(std::move(f));
      }
    }
    const glm::mat4& world = proto.worldFromObject;
    for (const ImportedObject& io : model->objects) {
      Object o = proto;
      o.name = proto.name + "/" + io.name;
      o.mesh = io.mesh;
      o.worldFromObject = world * io.modelFromObject;
      if (!std::isfinite(glm::determinant(o.worldFromObject)))
        fail(path + "/path", "node \"" + io.name + "\" of the model: the transform overflows");
      o.useMeshMaterials = meshMaterials(oj, p, *io.mesh);
      spend(io.mesh->triangleCount(), path, budget);
      if (s.objects.size() >= kMaxObjects)
        fail(path + "/path", "the model's nodes bring the scene over the limit of " + std::to_string(kMaxObjects) + " objects");
      s.objects.push_back(std::move(o));
    }
    for (const ImportedLight& l : model->lights) {
      Light gl = l.light;
      gl.transform = world * gl.transform;
      const bool aimed = gl.position.w == 0.0f || gl.spotCutoff != 180.0f;  // a direction that must survive the transform
      const glm::vec3 dir = glm::mat3(gl.transform) * (gl.position.w == 0.0f ? glm::vec3(gl.position) : gl.spotDirection);
      if ((aimed && !(glm::length(dir) > 0.0f)) || !std::isfinite(glm::determinant(gl.transform)))
        fail(path + "/path", "light \"" + l.name + "\" of the model has a degenerate transform");
      if (s.lights.size() >= kMaxLights)
        fail(path + "/path", "the model's lights bring the scene over the limit of " + std::to_string(kMaxLights) + " lights");
      s.lights.push_back(gl);
    }
    if (!model->cameras.empty() && !importedCamera_) {
      const ImportedCamera& ic = model->cameras.front();
      Camera c = ic.camera;
      c.eye = glm::vec3(world * glm::vec4(c.eye, 1.0f));
      c.center = glm::vec3(world * glm::vec4(c.center, 1.0f));
      c.up = glm::mat3(world) * c.up;
      const glm::vec3 forward = c.center - c.eye;
      if (!(glm::length(forward) > 0.0f) || glm::length(glm::cross(forward, c.up)) <= 1e-6f * glm::length(forward) * glm::length(c.up))
        fail(path + "/path", "camera \"" + ic.name + "\" of the model is degenerate under the object's transform");
      importedCamera_ = c;
      importedCameraFrom_ = "camera \"" + ic.name + "\" of " + ref.full.string();
    }
  }

  // Triangles a procedural shape will have; 0 for meshes and for fields that validation will reject.
  static std::uint64_t plannedTriangles(const json& object) {
    if (!object.is_object() || !object.contains("shape")) return 0;
    const json& sh = object["shape"];
    if (!sh.is_object() || !sh.contains("type") || !sh["type"].is_string()) return 0;
    auto intField = [&](const char* key, std::uint64_t fallback, std::uint64_t max) -> std::uint64_t {
      if (!sh.contains(key)) return fallback;
      const json& v = sh[key];
      if (!v.is_number()) return 0;
      double d = v.get<double>();
      return (d >= 0 && d <= double(max) && d == std::floor(d)) ? std::uint64_t(d) : 0;
    };
    const std::string type = sh["type"].get<std::string>();
    if (type == "sphere") {
      std::uint64_t base = sh.contains("base") && sh["base"] == "icosahedron" ? 20 : 4;
      return base << (2 * intField("subdivisions", 4, kMaxSphereSubdivisions));
    }
    if (type == "plane") {
      std::uint64_t n = intField("segments", 1, 4096);
      return 2 * n * n;
    }
    if (type == "torus") return 2 * intField("wraps", 48, 65536) * intField("segments", 24, 65536);
    if (type == "cube") return 12;
    if (type == "cylinder" || type == "cone") {
      const bool open = sh.contains("open") && sh["open"] == true;
      const std::uint64_t perSegment = type == "cone" ? (open ? 1 : 2) : (open ? 2 : 4);
      return perSegment * intField("segments", 32, kMaxShapeSegments);
    }
    if (type == "teapot") {
      std::uint64_t level = intField("level", 10, kMaxTeapotLevel);
      return 64 * level * level;
    }
    return 0;
  }

  void spend(std::uint64_t triangles, const std::string& path, std::uint64_t& budget) const {
    if (triangles > budget)
      fail(path, "the scene would exceed " + std::to_string(kMaxTriangles) + " triangles in all (this shape has " +
                     std::to_string(triangles) + ")");
    budget -= triangles;
  }

  Scene scene(const json& root) {
    allowKeys(root, "", {"image", "camera", "render", "light_model", "materials", "lights", "objects"});
    Scene s;
    if (root.contains("image")) image(root["image"], "/image", s.image);
    if (root.contains("camera")) camera(root["camera"], "/camera", s.camera);
    if (root.contains("render")) render(root["render"], "/render", s.render);
    if (root.contains("light_model")) lightModel(root["light_model"], "/light_model", s.lightModel);
    if (root.contains("materials")) {
      const json& m = root["materials"];
      requireObject(m, "/materials");
      for (auto it = m.begin(); it != m.end(); ++it) s.materials[it.key()] = material(it.value(), "/materials/" + escapeKey(it.key()));
    }
    if (root.contains("lights")) {
      const json& l = root["lights"];
      if (!l.is_array()) fail("/lights", std::string("expected an array of lights, got ") + typeName(l));
      if (l.size() > kMaxLights) fail("/lights", std::to_string(l.size()) + " lights is more than the limit of " + std::to_string(kMaxLights));
      for (std::size_t i = 0; i < l.size(); ++i) s.lights.push_back(light(l[i], "/lights/" + std::to_string(i)));
    }
    if (root.contains("objects")) {
      const json& o = root["objects"];
      if (!o.is_array()) fail("/objects", std::string("expected an array of objects, got ") + typeName(o));
      if (o.size() > kMaxObjects) fail("/objects", std::to_string(o.size()) + " objects is more than the limit of " + std::to_string(kMaxObjects));
      // The procedural shapes' triangles are counted before any is built, so an absurd scene
      // fails at once rather than after building its first shapes.
      std::uint64_t planned = 0;
      for (const json& oj : o) planned += plannedTriangles(oj);
      if (planned > kMaxTriangles)
        fail("/objects", "the scene's shapes need " + std::to_string(planned) + " triangles, more than the limit of " +
                             std::to_string(kMaxTriangles));
      std::uint64_t budget = kMaxTriangles;
      for (std::size_t i = 0; i < o.size(); ++i) {
        const std::string p = "/objects/" + std::to_string(i);
        const json& oj = o[i];
        allowKeys(oj, p, {"name", "shape", "material", "back_material", "shading", "transform"});
        Object obj;
        obj.name = oj.contains("name") ? string(oj["name"], p + "/name") : "object " + std::to_string(i);
        if (!oj.contains("shape")) fail(p + "/shape", "missing: every object needs a shape");
        if (oj.contains("material")) obj.material = materialRef(oj["material"], p + "/material", s.materials);
        if (oj.contains("back_material")) obj.backMaterial = materialRef(oj["back_material"], p + "/back_material", s.materials);
        if (oj.contains("shading")) obj.shading = shading(oj["shading"], p + "/shading");
        if (oj.contains("transform")) obj.worldFromObject = transform(oj["transform"], p + "/transform");
        if (isModelShape(oj["shape"])) {
          const ModelRef ref = modelRef(oj["shape"], p + "/shape");
          if (ref.gltf) {
            addGltf(s, obj, oj, ref, p, budget);
            continue;
          }
        }
        obj.mesh = shape(oj["shape"], p + "/shape", budget);
        obj.useMeshMaterials = meshMaterials(oj, p, *obj.mesh);
        s.objects.push_back(std::move(obj));
      }
    }
    if (!root.contains("camera") && importedCamera_) {
      s.camera = *importedCamera_;
      if (report_) report_->camera = importedCameraFrom_;
    }
    return s;
  }

private:
  std::string file_;
  std::filesystem::path baseDir_;
  std::map<std::string, std::shared_ptr<const Mesh>> meshCache_;
  std::map<std::string, std::shared_ptr<const Mesh>> shapeCache_;  // procedural shapes by their JSON
  std::map<std::string, std::shared_ptr<const ImportedModel>> modelCache_;
  std::set<std::string> warned_;
  std::optional<Camera> importedCamera_;
  std::string importedCameraFrom_;

public:
  ImportReport* report_ = nullptr;
};

// Line and column (1-based) of a byte offset.
std::pair<std::size_t, std::size_t> lineColumn(std::string_view text, std::size_t offset) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

// Parses with a callback that rejects duplicate keys (nlohmann keeps the last one silently),
// tracking the JSON path so the error can name it.
json parseStrict(std::string_view text, const std::string& file) {
  struct Frame {
    bool array;
    std::size_t index = 0;
    std::string key;
    std::set<std::string> keys;
  };
  std::vector<Frame> stack;
  auto pathOf = [&](const std::string& lastKey) {
    std::string p;
    for (std::size_t i = 0; i + 1 < stack.size(); ++i)
      p += "/" + (stack[i].array ? std::to_string(stack[i].index) : escapeKey(stack[i].key));
    return p + "/" + escapeKey(lastKey);
  };
  auto elementDone = [&]() {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start: stack.emplace_back().array = false; break;
      case json::parse_event_t::array_start: stack.emplace_back().array = true; break;
      case json::parse_event_t::key: {
        std::string key = parsed.get<std::string>();
        if (!stack.back().keys.insert(key).second) throw Error(file, pathOf(key), "duplicate key \"" + key + "\"");
        stack.back().key = key;
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        elementDone();
        break;
      case json::parse_event_t::value: elementDone(); break;
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), cb);
  } catch (const json::out_of_range& e) {
    // A number too large for a double (e.g. 1e400): name the value's place in the document.
    std::string p;
    for (const Frame& f : stack) p += "/" + (f.array ? std::to_string(f.index) : escapeKey(f.key));
    std::string what = e.what();
    std::size_t at = what.find("number overflow");
    throw Error(file, p.empty() ? "/" : p, at == std::string::npos ? what : what.substr(at));
  } catch (const json::parse_error& e) {
    auto [line, col] = lineColumn(text, e.byte == 0 ? 0 : e.byte - 1);
    std::string what = e.what();
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line L, column C: <reason>"
    std::size_t colon = what.find(": ", what.find("parse error"));
    std::string reason = colon == std::string::npos ? what : what.substr(colon + 2);
    throw Error(file, "line " + std::to_string(line) + ", column " + std::to_string(col), "invalid JSON: " + reason);
  }
}

}  // namespace

Scene parseScene(std::string_view text, const std::string& file, const std::filesystem::path& baseDir,
                 ImportReport* report) {
  json root = parseStrict(text, file);
  Parser parser(file, baseDir);
  parser.report_ = report;
  return parser.scene(root);
}

Scene parseScene(std::string_view text, const std::string& file, const std::filesystem::path& baseDir) {
  return parseScene(text, file, baseDir, nullptr);
}

Scene loadScene(const std::filesystem::path& path) { return loadScene(path, nullptr); }

Scene loadScene(const std::filesystem::path& path, ImportReport* report) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(name, "", "no such file", ErrorKind::Scene);
  if (std::filesystem::is_directory(path, ec)) throw Error(name, "", "is a directory, not a scene file", ErrorKind::Scene);
  auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxSceneFileBytes)
    throw Error(name, "", "the scene file is " + std::to_string(size) + " bytes, more than the limit of " +
                              std::to_string(kMaxSceneFileBytes), ErrorKind::Scene);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(name, "", "cannot be read", ErrorKind::Scene);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw Error(name, "", "read failed", ErrorKind::Scene);
  std::filesystem::path dir = path.parent_path();
  return parseScene(ss.str(), name, dir.empty() ? std::filesystem::path(".") : dir, report);
}

Scene defaultScene() { return parseScene(defaultSceneJson(), "<default scene>", "."); }

}  // namespace glint
