// The scene format's procedural shapes: cube, cylinder, cone, teapot and the normals options
// (defaults, what they build, and every error with its JSON path and message).
#include <glint/error.h>
#include <glint/io.h>
#include <glint/shapes.h>

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <string>
#include <string_view>

namespace glint {
namespace {

Scene parse(std::string_view text) { return parseScene(text, "scene.json", "."); }

// A scene with one object of the given shape (a JSON object's text).
std::string withShape(const std::string& shape) { return R"({"objects": [{"shape": )" + shape + "}]}"; }
// The mesh of the scene's only object (a copy: the scene does not outlive the call).
Mesh meshOf(const Scene& s) { return *s.objects.at(0).mesh; }

std::string errorOf(std::string_view text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// The error names the file and the JSON path, then the message.
::testing::AssertionResult Rejects(const std::string& shape, const std::string& pathAndMessage) {
  std::string e = errorOf(withShape(shape));
  std::string want = "scene.json: " + pathAndMessage;
  if (e == want) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "error was \"" << e << "\", expected \"" << want << "\"";
}

// --- what each shape builds -----------------------------------------------------------------

TEST(ShapeJson, CubeDefaultsToSizeTwo) {
  // 12 triangles on 24 vertices spanning [-1, 1]^3.
  const Mesh m = meshOf(parse(withShape(R"({"type": "cube"})")));
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_EQ(m.positions.size(), 24u);
  for (const glm::vec3& p : m.positions) EXPECT_EQ(glm::abs(p), glm::vec3(1.0f));
}

TEST(ShapeJson, CubeSizeIsANumberOrThreeNumbers) {
  const Mesh a = meshOf(parse(withShape(R"({"type": "cube", "size": 0.5})")));
  for (const glm::vec3& p : a.positions) EXPECT_EQ(glm::abs(p), glm::vec3(0.25f));
  const Mesh b = meshOf(parse(withShape(R"({"type": "cube", "size": [1, 2, 4]})")));
  for (const glm::vec3& p : b.positions) EXPECT_EQ(glm::abs(p), glm::vec3(0.5f, 1.0f, 2.0f));
}

TEST(ShapeJson, CylinderAndConeDefaultsAndOpen) {
  // Defaults radius 1, height 2, 32 segments: cylinder 4 * 32 = 128 triangles (64 open), cone
  // 2 * 32 = 64 (32 open). Both span y in [-1, 1].
  EXPECT_EQ(meshOf(parse(withShape(R"({"type": "cylinder"})"))).triangleCount(), 128u);
  EXPECT_EQ(meshOf(parse(withShape(R"({"type": "cylinder", "open": true})"))).triangleCount(), 64u);
  EXPECT_EQ(meshOf(parse(withShape(R"({"type": "cone"})"))).triangleCount(), 64u);
  EXPECT_EQ(meshOf(parse(withShape(R"({"type": "cone", "open": true, "segments": 5})"))).triangleCount(), 5u);
  const Mesh c = meshOf(parse(withShape(R"({"type": "cylinder", "radius": 0.5, "height": 3, "segments": 6})")));
  EXPECT_EQ(c.triangleCount(), 24u);
  for (const glm::vec3& p : c.positions) {
    EXPECT_FLOAT_EQ(std::fabs(p.y), 1.5f);
    EXPECT_LE(std::hypot(p.x, p.z), 0.5f + 1e-6f);
  }
}

TEST(ShapeJson, TeapotDefaultsToLevelTen) {
  // 64 * 10^2 = 6400 triangles, of which the 8 * 10 on the poles have zero area and are dropped.
  const Mesh m = meshOf(parse(withShape(R"({"type": "teapot"})")));
  EXPECT_EQ(m.triangleCount(), 6320u);
  EXPECT_EQ(m.droppedTriangles, 80u);
  const Mesh three = meshOf(parse(withShape(R"({"type": "teapot", "level": 3})")));
  EXPECT_EQ(three.triangleCount() + three.droppedTriangles, 576u);
}

TEST(ShapeJson, NormalsModes) {
  // face: every triangle its own vertices (3 per triangle); averaged: shared by position, normal
  // and texture coordinates. A cylinder of 8 segments: 32 triangles; built with 8 * 2 + 2 * 9 = 34
  // vertices + 2 copies at the texture seam = 36; face 96; averaged at the default 60 deg
  // (neighbouring sides 45 deg apart, caps at 90): the same 36. At crease 30 every side edge is
  // sharp too: 8 * 4 side corners + 18 cap = 50 (the seam's copies are among the side corners).
  auto vertices = [](const std::string& extra) {
    return meshOf(parse(withShape(R"({"type": "cylinder", "segments": 8)" + extra + "}"))).positions.size();
  };
  EXPECT_EQ(vertices(""), 36u);
  EXPECT_EQ(vertices(R"(, "normals": "vertex")"), 36u);
  EXPECT_EQ(vertices(R"(, "normals": "face")"), 96u);
  EXPECT_EQ(vertices(R"(, "normals": "averaged")"), 36u);
  EXPECT_EQ(vertices(R"(, "normals": "averaged", "crease_angle": 30)"), 50u);
  // A cube is built with face normals: "face" is its default, "averaged" at 120 deg rounds it: one
  // normal at each of the 8 corners, but a corner's three faces keep
  // their own texture coordinates where they differ: by the faces' rules (texcoords_test.cpp) two
  // of them agree at the four corners (+,+,-), (+,-,-), (-,+,-), (-,-,-) (e.g. -x and -y both (0, 0)
  // at (-1,-1,-1)), so 4 * 3 + 4 * 2 = 20 vertices
  // (smooth_normals_test.cpp).
  EXPECT_EQ(meshOf(parse(withShape(R"({"type": "cube", "normals": "face"})"))).positions.size(), 24u);
  const Mesh round = meshOf(parse(withShape(R"({"type": "cube", "normals": "averaged", "crease_angle": 120})")));
  EXPECT_EQ(round.positions.size(), 20u);
  for (std::size_t i = 0; i < round.positions.size(); ++i)
    EXPECT_NEAR(glm::dot(round.normals[i], glm::normalize(round.positions[i])), 1.0f, 1e-6f) << i;
  // Sphere and torus take "averaged" too; the icosphere n = 2 welds to 10 * 16 + 2 = 162 positions,
  // and keeps the same vertices as "vertex" normals (the texture seam's copies included).
  const Mesh ico = meshOf(parse(withShape(R"({"type": "sphere", "base": "icosahedron", "subdivisions": 2, "normals": "averaged"})")));
  std::set<std::array<float, 3>> icoPositions;
  for (const glm::vec3& p : ico.positions) icoPositions.insert({p.x, p.y, p.z});
  EXPECT_EQ(icoPositions.size(), 162u);
  EXPECT_EQ(ico.positions.size(), makeSphere(1.0f, 2, SphereBase::Icosahedron, SphereNormals::Vertex).positions.size());
  // A torus of 12 x 8 (neighbouring faces 30 and 45 deg apart) stays one vertex per position and
  // texture coordinate: 12 * 8 + the seams' 9 + 12 copies.
  EXPECT_EQ(meshOf(parse(withShape(R"({"type": "torus", "wraps": 12, "segments": 8, "normals": "averaged"})"))).positions.size(),
            117u);
  // The teapot: averaged keeps the triangles and the dropped count.
  const Mesh t = meshOf(parse(withShape(R"({"type": "teapot", "level": 4, "normals": "averaged", "crease_angle": 45})")));
  EXPECT_EQ(t.triangleCount() + t.droppedTriangles, 1024u);
  EXPECT_EQ(t.droppedTriangles, 32u);
}

// --- errors -----------------------------------------------------------------------------------

TEST(ShapeJsonErrors, UnknownTypeListsTheShapes) {
  EXPECT_TRUE(Rejects(R"({"type": "dodecahedron"})",
                      "/objects/0/shape/type: unknown shape type \"dodecahedron\" (expected one of: sphere, plane, cube, "
                      "cylinder, cone, torus, teapot, mesh)"));
  EXPECT_TRUE(Rejects(R"({})", "/objects/0/shape/type: missing: the shape's type (sphere, plane, cube, cylinder, cone, torus, "
                               "teapot or mesh)"));
}

TEST(ShapeJsonErrors, Cube) {
  EXPECT_TRUE(Rejects(R"({"type": "cube", "size": 0})", "/objects/0/shape/size: 0 must be greater than 0 (and at most 1e30)"));
  EXPECT_TRUE(Rejects(R"({"type": "cube", "size": -2})", "/objects/0/shape/size: -2 must be greater than 0 (and at most 1e30)"));
  EXPECT_TRUE(Rejects(R"({"type": "cube", "size": [1, -1, 1]})", "/objects/0/shape/size/1: -1 must be greater than 0"));
  EXPECT_TRUE(Rejects(R"({"type": "cube", "size": [1, 2]})", "/objects/0/shape/size: expected 3 numbers, got 2"));
  EXPECT_TRUE(Rejects(R"({"type": "cube", "size": [1, "2", 3]})", "/objects/0/shape/size/1: expected a number, got a string"));
  EXPECT_TRUE(Rejects(R"({"type": "cube", "size": "big"})", "/objects/0/shape/size: expected a number or [x, y, z], got a string"));
  EXPECT_TRUE(Rejects(R"({"type": "cube", "size": [1, 1e39, 1]})", "/objects/0/shape/size/1: 1e+39 does not fit a 32-bit float"));
  EXPECT_TRUE(Rejects(R"({"type": "cube", "normals": "vertex"})",
                      "/objects/0/shape/normals: \"vertex\" is not one of \"face\", \"averaged\""));
  EXPECT_TRUE(Rejects(R"({"type": "cube", "radius": 1})",
                      "/objects/0/shape/radius: unknown key \"radius\" (expected one of: type, size, normals, crease_angle)"));
}

TEST(ShapeJsonErrors, CylinderAndCone) {
  for (std::string type : {"cylinder", "cone"}) {
    SCOPED_TRACE(type);
    auto shape = [&](const std::string& fields) { return R"({"type": ")" + type + "\", " + fields + "}"; };
    EXPECT_TRUE(Rejects(shape(R"("radius": 0)"), "/objects/0/shape/radius: 0 must be greater than 0 (and at most 1e30)"));
    EXPECT_TRUE(Rejects(shape(R"("radius": "1")"), "/objects/0/shape/radius: expected a number, got a string"));
    EXPECT_TRUE(Rejects(shape(R"("height": -1)"), "/objects/0/shape/height: -1 must be greater than 0 (and at most 1e30)"));
    EXPECT_TRUE(Rejects(shape(R"("segments": 2)"), "/objects/0/shape/segments: 2 is outside [3, 65536]"));
    EXPECT_TRUE(Rejects(shape(R"("segments": 65537)"), "/objects/0/shape/segments: 65537 is outside [3, 65536]"));
    EXPECT_TRUE(Rejects(shape(R"("segments": 12.5)"), "/objects/0/shape/segments: 12.5 must be an integer"));
    EXPECT_TRUE(Rejects(shape(R"("open": 1)"), "/objects/0/shape/open: expected true or false, got a number"));
    EXPECT_TRUE(Rejects(shape(R"("normals": "smooth")"),
                        "/objects/0/shape/normals: \"smooth\" is not one of \"vertex\", \"face\", \"averaged\""));
    EXPECT_TRUE(Rejects(shape(R"("stacks": 4)"), "/objects/0/shape/stacks: unknown key \"stacks\" (expected one of: type, radius, "
                                                 "height, segments, open, normals, crease_angle)"));
  }
}

TEST(ShapeJsonErrors, Teapot) {
  EXPECT_TRUE(Rejects(R"({"type": "teapot", "level": 0})", "/objects/0/shape/level: 0 is outside [1, 256]"));
  EXPECT_TRUE(Rejects(R"({"type": "teapot", "level": 257})", "/objects/0/shape/level: 257 is outside [1, 256]"));
  EXPECT_TRUE(Rejects(R"({"type": "teapot", "level": 2.5})", "/objects/0/shape/level: 2.5 must be an integer"));
  EXPECT_TRUE(Rejects(R"({"type": "teapot", "level": true})", "/objects/0/shape/level: expected a number, got a boolean"));
  EXPECT_TRUE(Rejects(R"({"type": "teapot", "size": 1})",
                      "/objects/0/shape/size: unknown key \"size\" (expected one of: type, level, normals, crease_angle)"));
}

TEST(ShapeJsonErrors, Normals) {
  EXPECT_TRUE(Rejects(R"({"type": "sphere", "normals": "smooth"})",
                      "/objects/0/shape/normals: \"smooth\" is not one of \"vertex\", \"face\", \"averaged\""));
  EXPECT_TRUE(Rejects(R"({"type": "torus", "normals": 1})", "/objects/0/shape/normals: expected a string, got a number"));
  // crease_angle only means something for averaged normals.
  for (std::string shape : {R"({"type": "teapot", "crease_angle": 30})", R"({"type": "sphere", "normals": "face", "crease_angle": 30})",
                            R"({"type": "cube", "crease_angle": 30})", R"({"type": "torus", "normals": "vertex", "crease_angle": 30})"}) {
    SCOPED_TRACE(shape);
    EXPECT_TRUE(Rejects(shape, "/objects/0/shape/crease_angle: applies only with \"normals\": \"averaged\""));
  }
  EXPECT_TRUE(Rejects(R"({"type": "cone", "normals": "averaged", "crease_angle": 181})",
                      "/objects/0/shape/crease_angle: 181 is outside [0, 180]"));
  EXPECT_TRUE(Rejects(R"({"type": "cone", "normals": "averaged", "crease_angle": -1})",
                      "/objects/0/shape/crease_angle: -1 is outside [0, 180]"));
  EXPECT_TRUE(Rejects(R"({"type": "cone", "normals": "averaged", "crease_angle": "sharp"})",
                      "/objects/0/shape/crease_angle: expected a number, got a string"));
  EXPECT_TRUE(Rejects(R"({"type": "plane", "normals": "averaged"})",
                      "/objects/0/shape/normals: unknown key \"normals\" (expected one of: type, size, segments)"));
}

TEST(ShapeJsonErrors, TriangleBudgetCountsTheNewShapesBeforeBuilding) {
  // Two teapots at level 256 are 2 * 4,194,304 = 8,388,608 triangles, under the 10,000,000 limit; a
  // third makes 12,582,912, refused before anything is built.
  std::string big = R"({"shape": {"type": "teapot", "level": 256}})";
  EXPECT_EQ(errorOf(R"({"objects": [)" + big + "," + big + "," + big + "]}"),
            "scene.json: /objects: the scene's shapes need 12582912 triangles, more than the limit of 10000000");
  // 39 closed cylinders of 65536 segments: 39 * 4 * 65536 = 10,223,616; 77 closed cones:
  // 77 * 2 * 65536 = 10,092,544.
  std::string objects;
  for (int i = 0; i < 39; ++i) objects += std::string(i ? "," : "") + R"({"shape": {"type": "cylinder", "segments": 65536}})";
  EXPECT_EQ(errorOf(R"({"objects": [)" + objects + "]}"),
            "scene.json: /objects: the scene's shapes need 10223616 triangles, more than the limit of 10000000");
  std::string cones;
  for (int i = 0; i < 77; ++i) cones += std::string(i ? "," : "") + R"({"shape": {"type": "cone", "segments": 65536}})";
  EXPECT_EQ(errorOf(R"({"objects": [)" + cones + "]}"),
            "scene.json: /objects: the scene's shapes need 10092544 triangles, more than the limit of 10000000");
}

}  // namespace
}  // namespace glint
