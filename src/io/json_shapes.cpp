#include "io/json_shapes.h"

#include <glint/shapes.h>

#include "core/text.h"

namespace glint::json_io {

namespace {

constexpr int kMaxPlaneSegments = 4096;
constexpr int kMaxTorusSegments = 65536;
constexpr float kMaxShapeSize = 1e18f;  // as for model coordinates: squares stay within a float

// A size or radius: > 0 and at most kMaxShapeSize.
float size(const JsonReader& in, const json& j, const std::string& path) {
  const float v = in.positive(j, path);
  if (v > kMaxShapeSize) in.fail(path, fmtNumber(v) + " is out of range (shape sizes are at most 1e18)");
  return v;
}
void checkSize(const JsonReader& in, float v, const std::string& path) {
  if (!(v > 0.0f)) in.fail(path, fmtNumber(v) + " must be greater than 0");
  if (v > kMaxShapeSize) in.fail(path, fmtNumber(v) + " is out of range (shape sizes are at most 1e18)");
}

// A shape's "normals" and "crease_angle": `vertex` keeps the shape's own normals (offered unless
// the shape has only face normals), `face` unshares the vertices into face normals, `averaged`
// recomputes them with smoothNormals at the crease angle.
void readNormals(const JsonReader& in, const json& j, const std::string& path, bool vertexAllowed, ShapeSpec& s) {
  s.normals = vertexAllowed ? ShapeNormals::Vertex : ShapeNormals::Face;
  if (j.contains("normals")) {
    if (vertexAllowed)
      s.normals = in.choice<ShapeNormals>(
          j["normals"], path + "/normals",
          {{"vertex", ShapeNormals::Vertex}, {"face", ShapeNormals::Face}, {"averaged", ShapeNormals::Averaged}});
    else
      s.normals = in.choice<ShapeNormals>(j["normals"], path + "/normals",
                                          {{"face", ShapeNormals::Face}, {"averaged", ShapeNormals::Averaged}});
  }
  if (j.contains("crease_angle")) {
    if (s.normals != ShapeNormals::Averaged) in.fail(path + "/crease_angle", "applies only with \"normals\": \"averaged\"");
    s.creaseAngle = in.numberIn(j["crease_angle"], path + "/crease_angle", 0, 180);
  }
}

std::shared_ptr<const Mesh> withNormals(Mesh mesh, const ShapeSpec& s) {
  if (s.normals == ShapeNormals::Face) mesh = withFaceNormals(mesh);
  if (s.normals == ShapeNormals::Averaged) mesh = smoothNormals(mesh, s.creaseAngle);
  return std::make_shared<const Mesh>(std::move(mesh));
}

}  // namespace

bool isProceduralShape(const json& j) {
  return j.is_object() && j.contains("type") && j["type"].is_string() && j["type"] != "mesh";
}

ShapeSpec readShape(const JsonReader& in, const json& j, const std::string& path) {
  in.requireObject(j, path);
  if (!j.contains("type"))
    in.fail(path + "/type", "missing: the shape's type (sphere, plane, cube, cylinder, cone, torus, teapot or mesh)");
  const std::string type = in.string(j["type"], path + "/type");
  ShapeSpec s;
  if (type == "sphere") {
    s.type = ShapeSpec::Type::Sphere;
    in.allowKeys(j, path, {"type", "center", "radius", "subdivisions", "base", "normals", "crease_angle"});
    Sphere& sp = s.sphere;
    if (j.contains("center")) sp.center = in.vec3(j["center"], path + "/center");
    if (j.contains("radius")) sp.radius = size(in, j["radius"], path + "/radius");
    if (j.contains("subdivisions"))
      sp.subdivisions = in.integer(j["subdivisions"], path + "/subdivisions", 0, kMaxSphereSubdivisions);
    if (j.contains("base"))
      sp.base = in.choice<SphereBase>(j["base"], path + "/base",
                                      {{"tetrahedron", SphereBase::Tetrahedron}, {"icosahedron", SphereBase::Icosahedron}});
    readNormals(in, j, path, true, s);
    sp.normals = s.normals;
    sp.creaseAngle = s.creaseAngle;
    return s;
  }
  if (type == "plane") {
    s.type = ShapeSpec::Type::Plane;
    in.allowKeys(j, path, {"type", "size", "segments"});
    if (j.contains("size")) {
      auto v = in.floats(j["size"], path + "/size", 2, 2);
      for (int i = 0; i < 2; ++i) checkSize(in, v[std::size_t(i)], path + "/size/" + std::to_string(i));
      s.planeSize = {v[0], v[1]};
    }
    s.segments = j.contains("segments") ? in.integer(j["segments"], path + "/segments", 1, kMaxPlaneSegments) : 1;
    s.normals = ShapeNormals::Vertex;
    return s;
  }
  if (type == "torus") {
    s.type = ShapeSpec::Type::Torus;
    in.allowKeys(j, path, {"type", "major_radius", "minor_radius", "wraps", "segments", "normals", "crease_angle"});
    if (j.contains("major_radius")) s.majorRadius = size(in, j["major_radius"], path + "/major_radius");
    if (j.contains("minor_radius")) s.minorRadius = size(in, j["minor_radius"], path + "/minor_radius");
    if (j.contains("wraps")) s.wraps = in.integer(j["wraps"], path + "/wraps", 3, kMaxTorusSegments);
    s.segments = j.contains("segments") ? in.integer(j["segments"], path + "/segments", 3, kMaxTorusSegments) : 24;
    readNormals(in, j, path, true, s);
    return s;
  }
  if (type == "cube") {
    s.type = ShapeSpec::Type::Cube;
    in.allowKeys(j, path, {"type", "size", "normals", "crease_angle"});
    if (j.contains("size")) {
      const json& v = j["size"];
      if (v.is_array()) {
        s.cubeSize = in.vec3(v, path + "/size");
        for (int i = 0; i < 3; ++i) checkSize(in, s.cubeSize[i], path + "/size/" + std::to_string(i));
      } else if (v.is_number()) {
        s.cubeSize = glm::vec3(size(in, v, path + "/size"));
      } else {
        in.fail(path + "/size", std::string("expected a number or [x, y, z], got ") + typeName(v));
      }
    }
    readNormals(in, j, path, false, s);
    return s;
  }
  if (type == "cylinder" || type == "cone") {
    s.type = type == "cone" ? ShapeSpec::Type::Cone : ShapeSpec::Type::Cylinder;
    in.allowKeys(j, path, {"type", "radius", "height", "segments", "open", "normals", "crease_angle"});
    if (j.contains("radius")) s.radius = size(in, j["radius"], path + "/radius");
    if (j.contains("height")) s.height = size(in, j["height"], path + "/height");
    s.segments = j.contains("segments") ? in.integer(j["segments"], path + "/segments", 3, kMaxShapeSegments) : 32;
    if (j.contains("open")) s.open = in.boolean(j["open"], path + "/open");
    readNormals(in, j, path, true, s);
    return s;
  }
  if (type == "teapot") {
    s.type = ShapeSpec::Type::Teapot;
    in.allowKeys(j, path, {"type", "level", "normals", "crease_angle"});
    if (j.contains("level")) s.level = in.integer(j["level"], path + "/level", 1, kMaxTeapotLevel);
    readNormals(in, j, path, true, s);
    return s;
  }
  in.fail(path + "/type",
          "unknown shape type \"" + type + "\" (expected one of: sphere, plane, cube, cylinder, cone, torus, teapot, mesh)");
}

std::uint64_t shapeTriangles(const ShapeSpec& s) {
  using T = ShapeSpec::Type;
  const std::uint64_t segments = std::uint64_t(s.segments);
  switch (s.type) {
    case T::Sphere: return sphereTriangles(s.sphere.subdivisions, s.sphere.base);
    case T::Plane: return 2 * segments * segments;
    case T::Cube: return 12;
    case T::Cylinder: return segments * (s.open ? 2 : 4);  // the side's quads, then two cap fans
    case T::Cone: return segments * (s.open ? 1 : 2);      // the side, then the base fan
    case T::Torus: return 2 * std::uint64_t(s.wraps) * segments;
    case T::Teapot: return teapotTriangles(s.level);
  }
  return 0;
}

std::string ShapeSpec::key() const {
  // Every field that the build reads, exactly (floats as their shortest round-trip text).
  std::string k = std::to_string(int(type));
  auto add = [&](float v) { k += ' ' + fmtNumber(v); };
  auto addInt = [&](long v) { k += ' ' + std::to_string(v); };
  for (float v : {sphere.center.x, sphere.center.y, sphere.center.z, sphere.radius}) add(v);
  addInt(sphere.subdivisions);
  addInt(int(sphere.base));
  for (float v : {planeSize.x, planeSize.y, cubeSize.x, cubeSize.y, cubeSize.z, radius, height, majorRadius, minorRadius,
                  creaseAngle})
    add(v);
  for (long v : {long(open), long(wraps), long(segments), long(level), long(normals)}) addInt(v);
  return k;
}

BuiltShape buildShape(const ShapeSpec& s) {
  using T = ShapeSpec::Type;
  BuiltShape b;
  switch (s.type) {
    case T::Sphere:
      b.sphere = s.sphere;
      b.mesh = std::make_shared<const Mesh>(tessellate(s.sphere));
      break;
    case T::Plane: b.mesh = std::make_shared<const Mesh>(makePlane(s.planeSize, s.segments)); break;
    case T::Cube:
      // Built with face normals: "face" keeps the cube as it is.
      b.mesh = s.normals == ShapeNormals::Face ? std::make_shared<const Mesh>(makeCube(s.cubeSize))
                                               : withNormals(makeCube(s.cubeSize), s);
      break;
    case T::Cylinder: b.mesh = withNormals(makeCylinder(s.radius, s.height, s.segments, s.open), s); break;
    case T::Cone: b.mesh = withNormals(makeCone(s.radius, s.height, s.segments, s.open), s); break;
    case T::Torus: b.mesh = withNormals(makeTorus(s.majorRadius, s.minorRadius, s.wraps, s.segments), s); break;
    case T::Teapot: b.mesh = withNormals(makeTeapot(s.level), s); break;
  }
  return b;
}

}  // namespace glint::json_io
