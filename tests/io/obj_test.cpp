// The Wavefront OBJ loader: v, vn, f in every corner form, negative indices, fan triangulation in
// file order, face and averaged normals, MTL materials per face (usemtl), and errors that name the
// file and the line.
#include <glint/error.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include "test_util.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;
using glint::loadObj;
using glint::Mesh;
using glint::ObjNormals;

using glint::testing::freshDir;

// Writes `text` to model.obj in a fresh directory and returns its path.
fs::path writeObj(std::string_view text, const std::string& name = "model.obj") {
  fs::path path = freshDir() / name;
  std::ofstream out(path, std::ios::binary);
  out << text;
  return path;
}

Mesh load(std::string_view text, ObjNormals normals = ObjNormals::File) { return loadObj(writeObj(text), normals); }

// The error text, or a marker when nothing or something other than a glint::Error was thrown.
std::string errorOf(const fs::path& path, ObjNormals normals = ObjNormals::File) {
  try {
    loadObj(path, normals);
  } catch (const glint::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not a glint::Error: ") + e.what() + ">";
  }
  return "<no error>";
}

void expectVec(const glm::vec3& got, const glm::vec3& want, float eps = 0.0f) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], eps) << "component " << i;
}

std::vector<std::array<std::uint32_t, 3>> triples(const Mesh& m) {
  std::vector<std::array<std::uint32_t, 3>> t;
  for (std::size_t i = 0; i + 2 < m.indices.size(); i += 3) t.push_back({m.indices[i], m.indices[i + 1], m.indices[i + 2]});
  return t;
}

// The positions of each triangle's corners, in order.
std::vector<glm::vec3> cornerPositions(const Mesh& m) {
  std::vector<glm::vec3> p;
  for (std::uint32_t i : m.indices) p.push_back(m.positions[i]);
  return p;
}

// Checks that the mesh's triangles visit exactly these OBJ vertices (1-based, as in the file).
void expectCorners(const Mesh& m, const std::vector<glm::vec3>& objVertices, const std::vector<int>& oneBased) {
  std::vector<glm::vec3> got = cornerPositions(m);
  ASSERT_EQ(got.size(), oneBased.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    SCOPED_TRACE("corner " + std::to_string(i));
    expectVec(got[i], objVertices[std::size_t(oneBased[i] - 1)]);
  }
}

const std::vector<glm::vec3> kPentagon = {{0, 0, 0}, {2, 0, 0}, {3, 2, 0}, {1, 3, 0}, {-1, 2, 0}};
constexpr std::string_view kPentagonVertices = "v 0 0 0\nv 2 0 0\nv 3 2 0\nv 1 3 0\nv -1 2 0\n";

TEST(ObjParse, TriangleWithNormals) {
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
  ASSERT_EQ(m.triangleCount(), 1u);
  ASSERT_EQ(m.positions.size(), 3u);
  EXPECT_EQ(triples(m), (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}}));
  expectVec(m.positions[0], {0, 0, 0});
  expectVec(m.positions[1], {1, 0, 0});
  expectVec(m.positions[2], {0, 1, 0});
  for (const glm::vec3& n : m.normals) expectVec(n, {0, 0, 1});
}

TEST(ObjParse, PerCornerNormalsFromTheFile) {
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1 0 0\nvn 0 1 0\nvn 0 0 1\nf 1//3 2//1 3//2\n");
  ASSERT_EQ(m.triangleCount(), 1u);
  expectVec(m.normals[m.indices[0]], {0, 0, 1});
  expectVec(m.normals[m.indices[1]], {1, 0, 0});
  expectVec(m.normals[m.indices[2]], {0, 1, 0});
}

TEST(ObjParse, VertexTexcoordNormalForm) {
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0.6 0.8\nf 1/1/1 2/2/1 3/3/1\n");
  ASSERT_EQ(m.triangleCount(), 1u);
  for (const glm::vec3& n : m.normals) expectVec(n, {0, 0.6f, 0.8f});
  expectVec(m.positions[m.indices[1]], {1, 0, 0});
}

TEST(ObjParse, VertexTexcoordFormGetsFaceNormals) {
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n");
  ASSERT_EQ(m.triangleCount(), 1u);
  for (const glm::vec3& n : m.normals) expectVec(n, {0, 0, 1});
}

TEST(ObjParse, NegativeIndicesAreRelativeToTheVerticesSoFar) {
  // -1 is the last vertex defined before the face.
  Mesh m = load("v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf -3//-1 -2//-1 -1//-1\nv 5 5 5\n");
  ASSERT_EQ(m.triangleCount(), 1u);
  expectCorners(m, {{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {2, 3, 4});
  for (const glm::vec3& n : m.normals) expectVec(n, {0, 0, 1});
  // Relative and absolute indices can be mixed, and later faces see later vertices.
  Mesh m2 = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 -2 3\nv 1 1 0\nf 2 -1 3\n");
  expectCorners(m2, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}, {1, 2, 3, 2, 4, 3});
}

TEST(ObjParse, QuadIsFanTriangulatedInFileOrder) {
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n");
  ASSERT_EQ(m.triangleCount(), 2u);
  // Shared (vertex, normal) pairs become one vertex each, in order of first use.
  EXPECT_EQ(triples(m), (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}}));
  expectCorners(m, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {1, 2, 3, 1, 3, 4});
}

TEST(ObjParse, PentagonIsFanTriangulatedInFileOrder) {
  Mesh m = load(std::string(kPentagonVertices) + "vn 0 0 1\nf 1//1 2//1 3//1 4//1 5//1\n");
  ASSERT_EQ(m.triangleCount(), 3u);
  EXPECT_EQ(triples(m), (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  expectCorners(m, kPentagon, {1, 2, 3, 1, 3, 4, 1, 4, 5});
  // Starting the polygon at another vertex changes the fan: (v3 v4 v5), (v3 v5 v1), (v3 v1 v2).
  Mesh m2 = load(std::string(kPentagonVertices) + "f 3 4 5 1 2\n");
  expectCorners(m2, kPentagon, {3, 4, 5, 3, 5, 1, 3, 1, 2});
}

TEST(ObjParse, FacesWithoutNormalsGetFaceNormals) {
  Mesh m = load(std::string(kPentagonVertices) + "f 1 2 3 4 5\n");
  ASSERT_EQ(m.triangleCount(), 3u);
  // Each triangle carries its own face normal, so no vertex is shared.
  EXPECT_EQ(triples(m), (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {3, 4, 5}, {6, 7, 8}}));
  expectCorners(m, kPentagon, {1, 2, 3, 1, 3, 4, 1, 4, 5});
  for (const glm::vec3& n : m.normals) expectVec(n, {0, 0, 1}, 1e-6f);
  // Clockwise in the file: the normal points the other way.
  Mesh cw = load("v 0 0 0\nv 0 1 0\nv 1 0 0\nf 1 2 3\n");
  for (const glm::vec3& n : cw.normals) expectVec(n, {0, 0, -1}, 1e-6f);
  // Not axis-aligned: the unit normal of the triangle.
  Mesh tilted = load("v 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
  const float k = 1.0f / std::sqrt(3.0f);
  for (const glm::vec3& n : tilted.normals) expectVec(n, {k, k, k}, 1e-6f);
}

TEST(ObjParse, FaceModeIgnoresTheFileNormals) {
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1 0 0\nf 1//1 2//1 3//1\n", ObjNormals::Face);
  for (const glm::vec3& n : m.normals) expectVec(n, {0, 0, 1}, 1e-6f);
}

TEST(ObjParse, MixedFacesWithAndWithoutNormals) {
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0.6 0.8 0\nf 1//1 2//1 3//1\nf 1 3 4\n");
  ASSERT_EQ(m.triangleCount(), 2u);
  for (int k = 0; k < 3; ++k) expectVec(m.normals[m.indices[std::size_t(k)]], {0.6f, 0.8f, 0});
  for (int k = 3; k < 6; ++k) expectVec(m.normals[m.indices[std::size_t(k)]], {1, 0, 0}, 1e-6f);  // (0,1,0)x(0,0,1)
}

// "averaged" is smoothNormals at a crease angle (default 60 degrees): angle-weighted unit face
// normals across smooth edges, the file's normals ignored.
Mesh loadAveraged(std::string_view text, float creaseAngle) {
  glint::ModelOptions o;
  o.normals = ObjNormals::Averaged;
  o.creaseAngle = creaseAngle;
  return loadObj(writeObj(text), o);
}

TEST(ObjParse, AveragedNormals) {
  // Two triangles meeting at a right angle along the edge v1-v2: face normals +z and +y.
  const char* text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 1 0 0\nf 1//1 2//1 3//1\nf 1 4 2\n";
  Mesh m = loadAveraged(text, 180.0f);
  ASSERT_EQ(m.triangleCount(), 2u);
  ASSERT_EQ(m.positions.size(), 4u);  // shared by position, file normals ignored
  EXPECT_EQ(triples(m), (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 3, 1}}));
  const float h = std::sqrt(0.5f);
  expectVec(m.normals[0], {0, h, h}, 1e-6f);  // on the shared edge: equal angles (90 and 45 degrees each side)
  expectVec(m.normals[1], {0, h, h}, 1e-6f);
  expectVec(m.normals[2], {0, 0, 1}, 1e-6f);  // only in the first triangle
  expectVec(m.normals[3], {0, 1, 0}, 1e-6f);  // only in the second
  // At the default crease angle (60 degrees) the right-angled edge stays sharp: face normals.
  Mesh sharp = load(text, ObjNormals::Averaged);
  ASSERT_EQ(sharp.triangleCount(), 2u);
  for (int k = 0; k < 3; ++k) expectVec(sharp.normals[sharp.indices[std::size_t(k)]], {0, 0, 1}, 1e-6f);
  for (int k = 3; k < 6; ++k) expectVec(sharp.normals[sharp.indices[std::size_t(k)]], {0, 1, 0}, 1e-6f);
}

TEST(ObjParse, AveragedNormalsAreAngleWeighted) {
  // They share the edge from the origin to (1, 0, 0), smooth at a 180 degree crease. At the origin
  // one faces +z with a 90 degree corner, the other +y with a 45 degree corner (edges to (1, 0, 1)
  // and (1, 0, 0)): the normal there weighs them 2 : 1 (area weighting would give 1 : 1).
  Mesh m = loadAveraged("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 1\nf 1 2 3\nf 1 4 2\n", 180.0f);
  const float a = 3.14159265f / 2, b = 3.14159265f / 4;
  glm::vec3 want = glm::normalize(a * glm::vec3(0, 0, 1) + b * glm::vec3(0, 1, 0));
  expectVec(m.normals[m.indices[0]], want, 1e-6f);
}

TEST(ObjParse, VertexWAndOtherStatements) {
  Mesh m = load(
      "# a comment\r\n"
      "o thing\r\n"
      "g group\r\n"
      "s 1\r\n"
      "v 0 0 0 2\r\n"
      "v\t2 0 0  2\r\n"
      "v 0 4 0 2\r\n"
      "\r\n"
      "   \r\n"
      "l 1 2\r\n"
      "f 1 2 3\r\n");
  ASSERT_EQ(m.triangleCount(), 1u);
  expectCorners(m, {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}}, {1, 2, 3});
}

TEST(ObjParse, ManyFacesShareVertices) {
  // An octahedron with per-vertex normals: 6 shared vertices, 8 triangles.
  Mesh m = loadObj(fs::path(GLINT_SOURCE_DIR) / "scenes" / "models" / "octahedron.obj", ObjNormals::File);
  EXPECT_EQ(m.triangleCount(), 8u);
  EXPECT_EQ(m.positions.size(), 6u);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    EXPECT_GT(glm::dot(glm::cross(b - a, c - a), a + b + c), 0.0f) << "triangle " << t / 3 << " is not counter-clockwise";
  }
  for (std::size_t i = 0; i < m.positions.size(); ++i) expectVec(m.normals[i], m.positions[i]);
  Mesh box = loadObj(fs::path(GLINT_SOURCE_DIR) / "scenes" / "models" / "open_box.obj", ObjNormals::File);
  EXPECT_EQ(box.triangleCount(), 10u);  // five quads
}

// --- errors ---------------------------------------------------------------------------------------

TEST(ObjErrors, BadVertexIndex) {
  fs::path p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\n# faces\nf 1 2 4\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 5: vertex index 4 refers to no vertex (3 defined so far)");
  p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: vertex index 0 refers to no vertex (3 defined so far)");
  p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: vertex index -4 refers to no vertex (3 defined so far)");
  // A face may not refer to a vertex defined after it.
  p = writeObj("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 3: vertex index 3 refers to no vertex (2 defined so far)");
}

TEST(ObjErrors, BadNormalAndTexcoordIndex) {
  fs::path p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 5: normal index 2 refers to no normal (1 defined so far)");
  p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: texture coordinate index 1 refers to no texture coordinate (0 defined so far)");
}

TEST(ObjErrors, MalformedIndex) {
  fs::path p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: \"x\" is not a valid vertex index");
  p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.5\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: \"3.5\" is not a valid vertex index");
  p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 5: \"\" is not a valid normal index");
}

TEST(ObjErrors, BadNumber) {
  fs::path p = writeObj("v 0 0 0\nv 1 zero 0\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 2: \"zero\" is not a number");
  p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1x\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: \"1x\" is not a number");
  p = writeObj("v 0 0 nan\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: \"nan\" is not a finite number");
  p = writeObj("v 0 0 inf\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: \"inf\" is not a finite number");
  p = writeObj("v 0 1e39 0\n");  // overflows a float
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: \"1e39\" is out of range (numbers in a model are at most 1e18 in magnitude)");
  p = writeObj("v 0 0 0\nv 1 0 0\nvn 0 -2e19 0\n");  // absurd: its square overflows a float
  EXPECT_EQ(errorOf(p), p.string() + ": line 3: \"-2e19\" is out of range (numbers in a model are at most 1e18 in magnitude)");
  p = writeObj("v 0 0 0\nvt 0.5 nan\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 2: \"nan\" is not a finite number");
}

TEST(ObjErrors, WrongCoordinateCounts) {
  fs::path p = writeObj("v 0 0\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: a vertex needs 3 coordinates (and an optional w, or a colour r g b)");
  p = writeObj("v 0 0 0 1 5\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: a vertex needs 3 coordinates (and an optional w, or a colour r g b)");
  p = writeObj("v 0 0 0 0\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: a vertex's w must not be 0");
  p = writeObj("vn 0 1\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: a normal needs 3 coordinates");
}

TEST(ObjErrors, TooFewFaceVertices) {
  fs::path p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: a face needs at least 3 vertices");
  p = writeObj("v 0 0 0\nf\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 2: a face needs at least 3 vertices");
}

TEST(ObjErrors, NoFaces) {
  fs::path p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_EQ(errorOf(p), p.string() + ": contains no faces");
  p = writeObj("");
  EXPECT_EQ(errorOf(p), p.string() + ": contains no faces");
}

TEST(ObjErrors, MissingFileAndDirectory) {
  fs::path dir = freshDir();
  EXPECT_EQ(errorOf(dir / "missing.obj"), (dir / "missing.obj").string() + ": no such file");
  EXPECT_EQ(errorOf(dir), dir.string() + ": is a directory, not a model file");
}

}  // namespace

namespace {

TEST(ObjParse, LeadingPlusSignOnNumbers) {
  // Some exporters write "+1.0"; it is the same number. "+-1" stays an error.
  Mesh m = load("v +1 0 0\nv 0 +2.5 0\nv 0 0 1\nf 1 2 3\n");
  EXPECT_EQ(m.positions[0], glm::vec3(1, 0, 0));
  EXPECT_EQ(m.positions[1], glm::vec3(0, 2.5f, 0));
  std::string e = errorOf(writeObj("v +-1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n"));
  EXPECT_NE(e.find("line 1: \"+-1\" is not a number"), std::string::npos) << e;
}

}  // namespace

// --- MTL materials --------------------------------------------------------------------------------

namespace {

using glint::Material;
using glint::ModelOptions;
using glint::testing::writeFile;

// A 2 x 2 PNG: top row red, green; bottom row blue, white.
void writeQuadPng(const fs::path& path) {
  glint::Image img(2, 2);
  const std::uint8_t px[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 255}};
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) img.pixel(i % 2, i / 2)[c] = px[i][c];
  glint::writePng(path, img);
}

// A directory holding the given files; returns the path of the first.
fs::path writeFiles(std::initializer_list<std::pair<const char*, std::string_view>> files) {
  fs::path dir = freshDir();
  for (const auto& [name, text] : files) writeFile(dir / name, text);
  return dir / files.begin()->first;
}

Mesh loadWithWarnings(const fs::path& path, std::vector<std::string>& warnings, ObjNormals normals = ObjNormals::File) {
  ModelOptions o;
  o.normals = normals;
  o.warnings = &warnings;
  return loadObj(path, o);
}

void expectColor(const glm::vec4& got, const glm::vec4& want) {
  for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(got[i], want[i]) << "component " << i;
}

// Two quads side by side sharing the edge v2-v5, the left one red, the right one blue.
constexpr std::string_view kTwoQuads =
    "mtllib two.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
    "vn 0 0 1\n"
    "usemtl red\n"
    "f 1//1 2//1 3//1 4//1\n"
    "usemtl blue\n"
    "f 2//1 5//1 6//1 3//1\n";
constexpr std::string_view kTwoMtl = "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n";

// No vertex belongs to triangles of two materials, and each triangle's three vertices agree.
void expectNoVertexSharedAcrossMaterials(const Mesh& m) {
  ASSERT_TRUE(m.hasMaterials());
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const std::uint16_t mat = m.vertexMaterial[m.indices[t]];
    EXPECT_EQ(m.vertexMaterial[m.indices[t + 1]], mat) << "triangle " << t / 3;
    EXPECT_EQ(m.vertexMaterial[m.indices[t + 2]], mat) << "triangle " << t / 3;
  }
}

TEST(ObjMtl, EveryKeyMapsOntoGlMaterial) {
  fs::path p = writeFiles({{"m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl shiny\nf 1 2 3\n"},
                           {"m.mtl",
                            "# exported\n"
                            "newmtl shiny\n"
                            "  Ka 0.1 0.2 0.3\n"
                            "  Kd 0.4 0.5 0.6\n"
                            "  Ks 0.7 0.8 0.9\n"
                            "  Ke 0.05 0.06 0.07\n"
                            "  Ns 96.5\n"
                            "  d 0.75\n"
                            "  Ni 1.45\n"
                            "  illum 3\n"
                            "  map_Kd texture.png\n"
                            "  Tf 1 1 1\n"}});
  writeQuadPng(p.parent_path() / "texture.png");  // map_Kd: the image must exist (ObjMapKd below)
  Mesh m = loadObj(p, ObjNormals::File);
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materialNames, std::vector<std::string>{"shiny"});
  const Material& mat = m.materials[0];
  expectColor(mat.ambient, {0.1f, 0.2f, 0.3f, 1});
  expectColor(mat.diffuse, {0.4f, 0.5f, 0.6f, 0.75f});  // d is the diffuse alpha
  expectColor(mat.specular, {0.7f, 0.8f, 0.9f, 1});
  expectColor(mat.emission, {0.05f, 0.06f, 0.07f, 1});
  EXPECT_FLOAT_EQ(mat.shininess, 96.5f);  // the same Phong exponent, unchanged
  EXPECT_FLOAT_EQ(mat.ior, 1.45f);
  expectColor(glm::vec4(mat.reflective, 1), {0.7f, 0.8f, 0.9f, 1});  // illum 3: a mirror weighted by Ks
  expectColor(glm::vec4(mat.transmissive, 1), {0, 0, 0, 1});        // no refraction under illum 3
  EXPECT_FALSE(mat.pbr.has_value());
  EXPECT_EQ(m.vertexMaterial, (std::vector<std::uint16_t>{0, 0, 0}));
  ASSERT_TRUE(mat.texture.has_value());
  EXPECT_EQ(mat.texture->image->width(), 2);
}

TEST(ObjMtl, KeysNotGivenKeepOpenGLDefaults) {
  fs::path p = writeFiles({{"m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl plain\nf 1 2 3\n"},
                           {"m.mtl", "newmtl plain\nKs 1 1 1\n"}});
  const Material mat = loadObj(p, ObjNormals::File).materials.at(0);
  const Material gl;
  expectColor(mat.ambient, gl.ambient);
  expectColor(mat.diffuse, gl.diffuse);
  expectColor(mat.emission, gl.emission);
  expectColor(mat.specular, {1, 1, 1, 1});
  EXPECT_EQ(mat.shininess, 0.0f);
  EXPECT_EQ(mat.ior, 1.0f);
  EXPECT_EQ(mat.reflective, glm::vec3(0.0f));  // no illum: model 2, local lighting only
  EXPECT_EQ(mat.transmissive, glm::vec3(0.0f));
}

TEST(ObjMtl, OneNumberColourIsGrey) {
  // MTL: "Kd r" means g = b = r.
  fs::path p = writeFiles({{"m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl g\nf 1 2 3\n"},
                           {"m.mtl", "newmtl g\nKa 0.25\nKd 0.5\nKs 0.75\nKe 0.125\n"}});
  const Material mat = loadObj(p, ObjNormals::File).materials.at(0);
  expectColor(mat.ambient, {0.25f, 0.25f, 0.25f, 1});
  expectColor(mat.diffuse, {0.5f, 0.5f, 0.5f, 1});
  expectColor(mat.specular, {0.75f, 0.75f, 0.75f, 1});
  expectColor(mat.emission, {0.125f, 0.125f, 0.125f, 1});
}

TEST(ObjMtl, TransparencyFromDOrTr) {
  fs::path p = writeFiles({{"m.obj",
                            "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 2 2 0\nv 3 3 0\nv 4 3 0\n"
                            "usemtl tr\nf 1 2 3\nusemtl d_then_tr\nf 2 4 3\nusemtl tr_then_d\nf 4 5 6\nusemtl opaque\nf 5 7 8\n"},
                           {"m.mtl",
                            "newmtl tr\nTr 0.25\n"                   // Tr = 1 - d
                            "newmtl d_then_tr\nd 0.4\nTr 0.9\n"      // d wins
                            "newmtl tr_then_d\nTr 0.9\nd 0.4\n"      // d wins in either order
                            "newmtl opaque\nKd 1 1 1\n"}});
  Mesh m = loadObj(p, ObjNormals::File);
  ASSERT_EQ(m.materials.size(), 4u);
  EXPECT_FLOAT_EQ(m.materials[0].diffuse.a, 0.75f);
  EXPECT_FLOAT_EQ(m.materials[1].diffuse.a, 0.4f);
  EXPECT_FLOAT_EQ(m.materials[2].diffuse.a, 0.4f);
  EXPECT_FLOAT_EQ(m.materials[3].diffuse.a, 1.0f);
  // Only the diffuse alpha carries it (OpenGL's lit alpha is the diffuse alpha).
  EXPECT_FLOAT_EQ(m.materials[0].ambient.a, 1.0f);
  EXPECT_FLOAT_EQ(m.materials[0].specular.a, 1.0f);
}

TEST(ObjMtl, ShininessAbove128IsClampedWithOneWarningPerFile) {
  fs::path p = writeFiles({{"m.obj",
                            "mtllib a.mtl b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 2 0\nv 3 2 0\nvn 0 0 1\n"
                            "usemtl a1\nf 1//1 2//1 3//1\nusemtl a2\nf 2//1 4//1 3//1\nusemtl b1\nf 4//1 5//1 6//1\n"},
                           {"a.mtl", "newmtl a1\nNs 200\nnewmtl a2\nNs 1000\nnewmtl a3\nNs 129\n"},
                           {"b.mtl", "newmtl b1\nKs 1 1 1\nNs 128.5\n"}});
  std::vector<std::string> warnings;
  Mesh m = loadWithWarnings(p, warnings);
  ASSERT_EQ(m.materials.size(), 3u);
  for (const Material& mat : m.materials) EXPECT_EQ(mat.shininess, 128.0f);
  const std::string a = (p.parent_path() / "a.mtl").string(), b = (p.parent_path() / "b.mtl").string();
  EXPECT_EQ(warnings, (std::vector<std::string>{
                          a + ": line 2: Ns 200 is above OpenGL's limit of 128; clamped to 128 (and 2 more Ns in this file)",
                          b + ": line 3: Ns 128.5 is above OpenGL's limit of 128; clamped to 128"}));
  // Without a sink: one line on stderr per file.
  ::testing::internal::CaptureStderr();
  loadObj(p, ObjNormals::File);
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "glint: warning: " + warnings[0] + "\nglint: warning: " + warnings[1] + "\n");
  // Exactly 128 is fine.
  p = writeFiles({{"m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nusemtl a\nf 1//1 2//1 3//1\n"}, {"m.mtl", "newmtl a\nNs 128\n"}});
  warnings.clear();
  EXPECT_EQ(loadWithWarnings(p, warnings).materials.at(0).shininess, 128.0f);
  EXPECT_TRUE(warnings.empty());
}

TEST(ObjMtl, UsemtlGivesPerFaceMaterialsWithoutSharedVertices) {
  fs::path p = writeFiles({{"q.obj", kTwoQuads}, {"two.mtl", kTwoMtl}});
  Mesh m = loadObj(p, ObjNormals::File);
  ASSERT_EQ(m.triangleCount(), 4u);
  EXPECT_EQ(m.materialNames, (std::vector<std::string>{"red", "blue"}));
  expectColor(m.materials[0].diffuse, {1, 0, 0, 1});
  expectColor(m.materials[1].diffuse, {0, 0, 1, 1});
  expectNoVertexSharedAcrossMaterials(m);
  // The shared edge v2-v3 is duplicated: 4 + 4 vertices, not 6.
  EXPECT_EQ(m.positions.size(), 8u);
  EXPECT_EQ(m.vertexMaterial, (std::vector<std::uint16_t>{0, 0, 0, 0, 1, 1, 1, 1}));
  // Within one material, vertices are still shared, and the faces stay in file order.
  EXPECT_EQ(triples(m), (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}}));
  expectVec(m.positions[4], {1, 0, 0});
}

TEST(ObjMtl, MaterialsInOrderOfFirstUseAndTheDefaultForFacesBeforeUsemtl) {
  fs::path p = writeFiles({{"m.obj",
                            "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                            "f 1 2 3\n"  // before any usemtl: OpenGL's default material
                            "usemtl b\nf 2 4 3\ng other\nusemtl a\nf 1 2 4\nusemtl b\nf 1 4 3\n"},
                           {"m.mtl", "newmtl a\nKd 1 0 0\nnewmtl b\nKd 0 1 0\nnewmtl unused\nKd 0 0 1\n"}});
  Mesh m = loadObj(p, ObjNormals::Face);
  EXPECT_EQ(m.materialNames, (std::vector<std::string>{"(default)", "b", "a"}));
  expectColor(m.materials[0].diffuse, Material().diffuse);
  std::vector<std::uint16_t> perTriangle;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) perTriangle.push_back(m.vertexMaterial[m.indices[t]]);
  EXPECT_EQ(perTriangle, (std::vector<std::uint16_t>{0, 1, 2, 1}));
  expectNoVertexSharedAcrossMaterials(m);
}

TEST(ObjMtl, AveragedNormalsAreSmoothAcrossMaterials) {
  // A roof: two quads meeting at 30 degrees at the ridge, each its own material.
  fs::path p = writeFiles({{"r.obj",
                            "mtllib two.mtl\nv 0 0 0\nv 0 0 1\nv 1 0.2679492 0\nv 1 0.2679492 1\nv 2 0 0\nv 2 0 1\n"
                            "usemtl red\nf 1 2 4 3\nusemtl blue\nf 3 4 6 5\n"},
                           {"two.mtl", kTwoMtl}});
  Mesh m = loadObj(p, ObjNormals::Averaged);
  expectNoVertexSharedAcrossMaterials(m);
  // The ridge vertices appear once per material, with the same smoothed normal (straight up).
  int ridge = 0;
  for (std::size_t i = 0; i < m.positions.size(); ++i)
    if (m.positions[i].x == 1.0f) {
      ++ridge;
      expectVec(m.normals[i], {0, 1, 0}, 1e-5f);
    }
  EXPECT_EQ(ridge, 4);
}

TEST(ObjMtl, SeveralLibrariesAndOneMtllibListingTwo) {
  fs::path p = writeFiles({{"m.obj",
                            "mtllib a.mtl b.mtl\nmtllib c.mtl\nmtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                            "usemtl fromB\nf 1 2 3\nusemtl fromC\nf 2 4 3\nusemtl fromA\nf 1 2 4\n"},
                           {"a.mtl", "newmtl fromA\nKd 1 0 0\n"},
                           {"b.mtl", "newmtl fromB\nKd 0 1 0\n"},
                           {"c.mtl", "newmtl fromC\nKd 0 0 1\n"}});
  Mesh m = loadObj(p, ObjNormals::File);
  EXPECT_EQ(m.materialNames, (std::vector<std::string>{"fromB", "fromC", "fromA"}));
  expectColor(m.materials[0].diffuse, {0, 1, 0, 1});
  expectColor(m.materials[1].diffuse, {0, 0, 1, 1});
  expectColor(m.materials[2].diffuse, {1, 0, 0, 1});
}

TEST(ObjMtl, NoUsemtlMeansNoMeshMaterials) {
  fs::path p = writeFiles({{"m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}, {"m.mtl", "newmtl a\nKd 1 0 0\n"}});
  Mesh m = loadObj(p, ObjNormals::File);
  EXPECT_FALSE(m.hasMaterials());
  EXPECT_TRUE(m.materials.empty());
  EXPECT_TRUE(m.vertexMaterial.empty());
}

TEST(ObjMtl, LibraryInASubdirectoryAndCrlf) {
  fs::path dir = freshDir();
  fs::create_directories(dir / "mtl");
  writeFile(dir / "m.obj", "mtllib mtl/m.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nusemtl a\r\nf 1 2 3\r\n");
  writeFile(dir / "mtl" / "m.mtl", "newmtl a\r\nKd 0.5 0.25 1\r\n");
  expectColor(loadObj(dir / "m.obj", ObjNormals::File).materials.at(0).diffuse, {0.5f, 0.25f, 1, 1});
}

// --- MTL and reference errors ----------------------------------------------------------------------

TEST(ObjMtlErrors, MissingLibrary) {
  fs::path p = writeFiles({{"m.obj", "v 0 0 0\nmtllib nope.mtl\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"}});
  EXPECT_EQ(errorOf(p), p.string() + ": line 2: material library \"nope.mtl\": no such file (tried " +
                            (p.parent_path() / "nope.mtl").string() + ")");
  p = writeFiles({{"m.obj", "mtllib\nf 1 2 3\n"}});
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: mtllib needs a file name");
  fs::create_directories(p.parent_path() / "lib.mtl");
  writeFile(p, "mtllib lib.mtl\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: material library \"lib.mtl\" is not a file (" +
                            (p.parent_path() / "lib.mtl").string() + ")");
}

TEST(ObjMtlErrors, UndefinedMaterial) {
  fs::path p = writeFiles({{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n"}});
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: material \"red\" is not defined (no mtllib before this line)");
  p = writeFiles({{"m.obj", "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl Red\nf 1 2 3\n"}, {"a.mtl", "newmtl red\n"}});
  EXPECT_EQ(errorOf(p), p.string() + ": line 5: material \"Red\" is not defined in " + (p.parent_path() / "a.mtl").string());
  // A material is usable only after the mtllib that defines it.
  p = writeFiles({{"m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nmtllib a.mtl\nf 1 2 3\n"}, {"a.mtl", "newmtl red\n"}});
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: material \"red\" is not defined (no mtllib before this line)");
  p = writeFiles({{"m.obj", "usemtl\n"}});
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: usemtl needs one material name (without spaces)");
  p = writeFiles({{"m.obj", "usemtl my red\n"}});
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: usemtl needs one material name (without spaces)");
  p = writeFiles({{"m.obj", "usemtlred\n"}});
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: \"usemtlred\": usemtl needs a space before its argument");
}

TEST(ObjMtlErrors, BadMtlValuesNameTheMtlFileAndLine) {
  const std::string obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  struct Case {
    const char* mtl;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"newmtl a\nKd 1 nan 0\n", "line 2: \"nan\" is not a finite number"},
      {"newmtl a\nKd 1 0 inf\n", "line 2: \"inf\" is not a finite number"},
      {"newmtl a\nKs 1 x 0\n", "line 2: \"x\" is not a number"},
      {"newmtl a\n\nKa 1e300 0 0\n", "line 3: \"1e300\" is out of range (numbers in a model are at most 1e18 in magnitude)"},
      {"newmtl a\nKd 1 0\n", "line 2: Kd needs 1 or 3 numbers (r [g b]), got 2"},
      {"newmtl a\nKe\n", "line 2: Ke needs 1 or 3 numbers (r [g b]), got 0"},
      {"newmtl a\nKd spectral red.rfl\n", "line 2: Kd spectral is not supported (give r g b)"},
      {"newmtl a\nKa xyz 1 1 1\n", "line 2: Ka xyz is not supported (give r g b)"},
      {"newmtl a\nNs -1\n", "line 2: Ns -1 must not be negative"},
      {"newmtl a\nNs 10 20\n", "line 2: Ns needs 1 number, got 2"},
      {"newmtl a\nd 1.5\n", "line 2: d 1.5 is outside [0, 1]"},
      {"newmtl a\nTr -0.5\n", "line 2: Tr -0.5 is outside [0, 1]"},
      {"newmtl a\nd -halo 0.5\n", "line 2: d needs 1 number, got 2"},
      {"newmtl a\nNi -1.5\n", "line 2: Ni -1.5 must not be negative"},
      {"newmtl a\nillum 2.5\n", "line 2: illum 2.5 is not an integer in [0, 10]"},
      {"newmtl a\nillum 11\n", "line 2: illum 11 is not an integer in [0, 10]"},
      {"# no material yet\nKd 1 0 0\n", "line 2: Kd before any newmtl"},
      {"newmtl\n", "line 1: newmtl needs a material name"},
      {"newmtl a\nnewmtl b\nnewmtl a\n", "line 3: material \"a\" is already defined ("},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.mtl);
    fs::path p = writeFiles({{"m.obj", obj}, {"m.mtl", c.mtl}});
    const std::string mtl = (p.parent_path() / "m.mtl").string();
    std::string e = errorOf(p);
    EXPECT_EQ(e.rfind(mtl + ": " + c.message, 0), 0u) << e;
  }
  // A duplicate across libraries names the first definition.
  fs::path p = writeFiles({{"m.obj", "mtllib a.mtl b.mtl\nf 1 2 3\n"}, {"a.mtl", "newmtl x\n"}, {"b.mtl", "\nnewmtl x\n"}});
  EXPECT_EQ(errorOf(p), (p.parent_path() / "b.mtl").string() + ": line 2: material \"x\" is already defined (" +
                            (p.parent_path() / "a.mtl").string() + " line 1)");
}

TEST(ObjMtlErrors, NulByteInMtl) {
  const std::string mtl("newmtl a\nKd 1 0 0\0\n", 19);
  fs::path p = writeFiles({{"m.obj", "mtllib m.mtl\nf 1 2 3\n"}, {"m.mtl", mtl}});
  EXPECT_EQ(errorOf(p), (p.parent_path() / "m.mtl").string() + ": line 2: contains a NUL byte");
}

// --- other limits and checks -------------------------------------------------------------------------

TEST(ObjErrors, NulByteAndOtherStatements) {
  fs::path p = writeObj(std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3") + '\0' + " 4\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: contains a NUL byte");
  p = writeObj("v 0 0 0\nv 1 0 0\nvw 0 0 0.5\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 3: \"vw\" (skin weights) is not supported");
  p = writeObj("v 0 0 0\nv 1 0 0\nl 1 3\n");  // lines are not drawn, but their indices are checked
  EXPECT_EQ(errorOf(p), p.string() + ": line 3: vertex index 3 refers to no vertex (2 defined so far)");
  p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0 0 0\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: a texture coordinate needs 1 to 3 numbers");
  p = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/ 2/1 3/1\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 5: \"\" is not a valid texture coordinate index");
}

TEST(ObjParse, BareCarriageReturnsEndLines) {
  // As tinyobjloader reads them: "\r" alone ends a line too.
  Mesh m = load("v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r");
  EXPECT_EQ(m.triangleCount(), 1u);
  fs::path p = writeObj("v 0 0 0\rv 1 0 0\r\rf 1 2 3\r");
  EXPECT_EQ(errorOf(p), p.string() + ": line 4: vertex index 3 refers to no vertex (2 defined so far)");
}

TEST(ObjParse, ZeroAreaTrianglesAreDroppedAndCounted) {
  // A quad with a repeated corner: (1 2 2) has zero area, (1 2 3) does not; and a collinear triangle.
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 0 0\nf 1 2 2 3\nf 1 2 4\n");
  EXPECT_EQ(m.triangleCount(), 1u);
  EXPECT_EQ(m.droppedTriangles, 2u);
  expectCorners(m, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {1, 2, 3});
  fs::path p = writeObj("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n");
  EXPECT_EQ(errorOf(p), p.string() + ": all of its 2 triangles have zero area");
}

TEST(ObjErrors, TooManyTrianglesFailBeforeBuilding) {
  ModelOptions o;
  o.maxTriangles = 3;
  fs::path p = writeObj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 1 0\nf 1 2 3 4\nf 1 3 4 5\n");
  try {
    loadObj(p, o);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": line 7: the model has more than 3 triangles, the limit for it here");
  }
  o.maxTriangles = 4;
  EXPECT_EQ(loadObj(p, o).triangleCount(), 4u);
}

TEST(ObjErrors, FileSizeLimitBeforeReading) {
  fs::path p = writeObj("v 0 0 0\n");
  fs::resize_file(p, (std::uintmax_t(1) << 30) + 1);  // sparse: nothing is written
  EXPECT_EQ(errorOf(p), p.string() + ": the file is 1073741825 bytes, more than the limit of 1073741824");
  fs::path mtl = p.parent_path() / "big.mtl";
  writeFile(mtl, "");
  fs::resize_file(mtl, (std::uintmax_t(1) << 30) + 1);
  writeFile(p, "mtllib big.mtl\n");
  EXPECT_EQ(errorOf(p), mtl.string() + ": the file is 1073741825 bytes, more than the limit of 1073741824");
  fs::remove(p);
  fs::remove(mtl);
}

// --- in a scene: the object's material overrides the file's -------------------------------------

TEST(ObjScene, FileMaterialsUnlessTheObjectGivesOne) {
  fs::path dir = writeFiles({{"q.obj", kTwoQuads}, {"two.mtl", kTwoMtl}}).parent_path();
  glint::Scene s = glint::parseScene(R"({"materials": {"gold": {"diffuse": [1, 0.8, 0]}}, "objects": [
      {"shape": {"type": "mesh", "path": "q.obj"}},
      {"shape": {"type": "mesh", "path": "q.obj"}, "material": "gold"},
      {"shape": {"type": "mesh", "path": "q.obj"}, "material": {"diffuse": [0, 1, 0]}, "back_material": "gold"},
      {"shape": {"type": "sphere", "subdivisions": 0}}]})",
                                     "s.json", dir);
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_TRUE(s.objects[0].useMeshMaterials);
  EXPECT_FALSE(s.objects[1].useMeshMaterials);
  expectColor(s.objects[1].material.diffuse, {1, 0.8f, 0, 1});
  EXPECT_FALSE(s.objects[2].useMeshMaterials);
  EXPECT_FALSE(s.objects[3].useMeshMaterials);  // no materials of its own
  EXPECT_EQ(s.objects[0].mesh, s.objects[1].mesh);  // loaded once
  EXPECT_TRUE(s.objects[1].mesh->hasMaterials());  // kept, just not used
  // A back material alone would be ignored (the file's materials light both sides): an error.
  try {
    glint::parseScene(R"({"objects": [{"shape": {"type": "mesh", "path": "q.obj"}, "back_material": {}}]})", "s.json", dir);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(std::string(e.what()), "s.json: /objects/0/back_material: the model has its own materials, which light both "
                                     "sides; give \"material\" too to override them");
  }
}

TEST(ObjScene, ModelErrorsNameTheSceneEntry) {
  fs::path dir = writeFiles({{"q.obj", "mtllib two.mtl\nv 0 0 0\nusemtl green\n"}, {"two.mtl", kTwoMtl}}).parent_path();
  try {
    glint::parseScene(R"({"objects": [{"shape": {"type": "mesh", "path": "q.obj"}}]})", "s.json", dir);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "q.obj").string() + ": line 3: material \"green\" is not defined in " +
                                         (dir / "two.mtl").string() + " (loaded by s.json at /objects/0/shape/path)");
  }
}

TEST(ObjScene, CreaseAngle) {
  fs::path dir = writeFiles({{"q.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\n"}}).parent_path();
  auto normalAt0 = [&](const char* shape) {
    glint::Scene s = glint::parseScene(std::string(R"({"objects": [{"shape": )") + shape + "}]}", "s.json", dir);
    return s.objects.at(0).mesh->normals.at(0);
  };
  const float h = std::sqrt(0.5f);
  expectVec(normalAt0(R"({"type": "mesh", "path": "q.obj", "normals": "averaged", "crease_angle": 120})"), {0, h, h}, 1e-6f);
  expectVec(normalAt0(R"({"type": "mesh", "path": "q.obj", "normals": "averaged"})"), {0, 0, 1}, 1e-6f);  // 60: sharp
  try {
    glint::parseScene(R"({"objects": [{"shape": {"type": "mesh", "path": "q.obj", "crease_angle": 30}}]})", "s.json", dir);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(std::string(e.what()), "s.json: /objects/0/shape/crease_angle: applies only with \"normals\": \"averaged\"");
  }
}

}  // namespace

namespace {

// An OBJ without vn is drawn faceted: one warning naming the file and the fix, unless the scene asks
// for normals itself ("face" or "averaged").
TEST(ObjNormalsWarning, NoVnWarnsOnceWithTheFix) {
  const fs::path path = writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "flat.obj");
  std::vector<std::string> warnings;
  glint::ModelOptions options;
  options.warnings = &warnings;
  glint::loadObj(path, options);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], path.string() +
                             ": has no vertex normals (vn): it is drawn faceted; give its mesh shape \"normals\": "
                             "\"averaged\" to shade it smooth (or \"face\" to keep it faceted without this warning)");
  for (ObjNormals asked : {ObjNormals::Face, ObjNormals::Averaged}) {
    warnings.clear();
    options.normals = asked;
    glint::loadObj(path, options);
    EXPECT_TRUE(warnings.empty()) << int(asked);
  }
  // With vn, nothing to say.
  warnings.clear();
  options.normals = ObjNormals::File;
  glint::loadObj(writeObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n", "smooth.obj"), options);
  EXPECT_TRUE(warnings.empty());
}

// "up_axis": "z" turns a z-up model y-up before the object's transform: (x, y, z) -> (x, z, -y).
TEST(ObjUpAxis, ZUpIsMinusNinetyDegreesAboutX) {
  const fs::path path = writeObj("v 1 2 3\nv 2 2 3\nv 1 3 3\nvn 0 0 1\nf 1//1 2//1 3//1\n", "zup.obj");
  const fs::path dir = path.parent_path();
  const auto sceneWith = [](const std::string& shapeExtra, const std::string& transform) {
    return R"({"objects": [{"shape": {"type": "mesh", "path": "zup.obj")" + shapeExtra + "}" + transform + "}]}";
  };
  const auto world = [&](const glint::Scene& s, glm::vec3 p) { return glm::vec3(s.objects.at(0).worldFromObject * glm::vec4(p, 1.0f)); };
  const glint::Scene yUp = glint::parseScene(sceneWith("", ""), "s.json", dir);
  expectVec(world(yUp, {1, 2, 3}), {1, 2, 3});
  const glint::Scene zUp = glint::parseScene(sceneWith(R"(, "up_axis": "z")", ""), "s.json", dir);
  expectVec(world(zUp, {1, 2, 3}), {1, 3, -2});
  // The normal +z (up in the file) becomes +y.
  const glm::vec3 n = glm::transpose(glm::inverse(glm::mat3(zUp.objects[0].worldFromObject))) * glm::vec3(0, 0, 1);
  expectVec(n, {0, 1, 0});
  // The object's own transform comes after: translate (10, 0, 0) moves the turned vertex.
  const glint::Scene moved =
      glint::parseScene(sceneWith(R"(, "up_axis": "z")", R"(, "transform": [{"translate": [10, 0, 0]}])"), "s.json", dir);
  expectVec(world(moved, {1, 2, 3}), {11, 3, -2});
  try {
    glint::parseScene(sceneWith(R"(, "up_axis": "x")", ""), "s.json", dir);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("s.json: /objects/0/shape/up_axis: ", 0), 0u) << e.what();
  }
}

}  // namespace

namespace {

// OBJ vertex colours (`v x y z r g b`, as tinyobjloader reads them): kept per vertex; a file
// without them has none (tinyobjloader's white fill is not taken for colours); a vertex without
// one in a file that has them is white, GL's current colour.
TEST(ObjParse, VertexColours) {
  Mesh m = load("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  ASSERT_TRUE(m.hasColors());
  ASSERT_EQ(m.positions.size(), m.colors.size());
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    const glm::vec3 p = m.positions[i];
    const glm::vec4 want = p == glm::vec3(0, 0, 0)   ? glm::vec4(1, 0, 0, 1)
                           : p == glm::vec3(1, 0, 0) ? glm::vec4(0, 1, 0, 1)
                           : p == glm::vec3(0, 1, 0) ? glm::vec4(0, 0, 0.5f, 1)
                                                     : glm::vec4(1.0f);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(m.colors[i][k], want[k]) << "vertex " << i;
  }
  EXPECT_FALSE(m.colorMaterial.has_value());  // an OBJ says nothing of what its colours mean
  Mesh plain = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(plain.colors.empty());
  // Averaged normals weld by position but keep a vertex per colour.
  Mesh smooth = load("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 0 0 0 1\nf 1 2 3\nf 2 4 3\n", ObjNormals::Averaged);
  ASSERT_TRUE(smooth.hasColors());
  for (std::size_t i = 0; i < smooth.positions.size(); ++i) {
    if (smooth.positions[i] == glm::vec3(1, 0, 0)) {
      EXPECT_EQ(smooth.colors[i], glm::vec4(0, 1, 0, 1));
    }
  }
}

TEST(ObjParse, VertexColourErrors) {
  EXPECT_NE(errorOf(writeObj("v 0 0 0 1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).find("model.obj: line 1: a vertex needs 3 coordinates"),
            std::string::npos);
  EXPECT_NE(errorOf(writeObj("v 0 0 0 1 2 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")).find("line 1: a vertex colour's r, g and b must lie in [0, 1]"),
            std::string::npos);
}

}  // namespace

// --- Texture coordinates and map_Kd ---------------------------------------------------------------

namespace {

using glint::TextureWrap;

glm::vec2 cornerTexcoord(const Mesh& m, std::size_t tri, int k) { return m.texcoords[m.indices[3 * tri + std::size_t(k)]]; }

TEST(ObjTexcoords, VtAsItIsAndVerticesDifferingOnlyInVtStayApart) {
  // The second triangle uses vertex 3 with vt 4 (the first with vt 3) and vertex 2 with vt 2, as the
  // first does: 2/2/1 is shared, 3/4/1 is not. Vertices: 1/1/1, 2/2/1, 3/3/1, 4/4/1, 3/4/1 = 5.
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.25 0.75\nvn 0 0 1\n"
                "f 1/1/1 2/2/1 3/3/1\nf 2/2/1 4/4/1 3/4/1\n");
  ASSERT_TRUE(m.hasTexcoords());
  EXPECT_EQ(m.positions.size(), 5u);
  EXPECT_EQ(cornerTexcoord(m, 0, 1), glm::vec2(1, 0));
  EXPECT_EQ(cornerTexcoord(m, 0, 2), glm::vec2(0, 1));
  EXPECT_EQ(m.indices[1], m.indices[3]);
  EXPECT_EQ(cornerTexcoord(m, 1, 1), glm::vec2(0.25f, 0.75f));
  EXPECT_EQ(cornerTexcoord(m, 1, 2), glm::vec2(0.25f, 0.75f));
  EXPECT_NE(m.indices[2], m.indices[5]);
  EXPECT_EQ(m.positions[m.indices[2]], m.positions[m.indices[5]]);
  // vt u alone: v = 0. Face normals (no vn) keep each corner's vt.
  Mesh u = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5\nvt 0.5 1 0\nf 1/1 2/2 3/1\n");
  EXPECT_EQ(cornerTexcoord(u, 0, 0), glm::vec2(0.5f, 0.0f));
  EXPECT_EQ(cornerTexcoord(u, 0, 1), glm::vec2(0.5f, 1.0f));
  // No vt anywhere: no texture coordinates.
  EXPECT_TRUE(load("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 1 1\nf 1 2 3\n").texcoords.empty());
}

TEST(ObjTexcoords, FacesWithoutVtTakeZeroZero) {
  // Face 1 with vt, face 2 without: its corners are other vertices (2//1 is not 2/2/1), at (0, 0).
  Mesh m = load("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.5 0.5\nvt 1 0.5\nvt 0.5 1\nvn 0 0 1\n"
                "f 1/1/1 2/2/1 3/3/1\nf 2//1 4//1 3//1\n");
  ASSERT_TRUE(m.hasTexcoords());
  EXPECT_EQ(m.positions.size(), 6u);
  EXPECT_EQ(cornerTexcoord(m, 0, 0), glm::vec2(0.5f, 0.5f));
  for (int k = 0; k < 3; ++k) EXPECT_EQ(cornerTexcoord(m, 1, k), glm::vec2(0.0f, 0.0f)) << k;
  // Averaged normals weld by position but keep a vertex per texture coordinate: vertex 2 at (1, 0.5)
  // and (0, 0), vertex 3 at (0.5, 1) and (0, 0).
  const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.5 0.5\nvt 1 0.5\nvt 0.5 1\n"
                           "f 1/1 2/2 3/3\nf 2 4 3\n";
  Mesh smooth = load(text, ObjNormals::Averaged);
  EXPECT_EQ(smooth.positions.size(), 6u);
  EXPECT_EQ(cornerTexcoord(smooth, 1, 0), glm::vec2(0.0f, 0.0f));
  EXPECT_EQ(cornerTexcoord(smooth, 0, 1), glm::vec2(1.0f, 0.5f));
}

constexpr std::string_view kTexturedQuads =
    "mtllib mtl/m.mtl\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
    "usemtl a\nf 1/1 2/2 3/3 4/4\n"
    "usemtl b\nf 2/1 5/2 6/3 3/4\n"
    "usemtl c\nf 1/1 5/2 6/3\n";

TEST(ObjMapKd, LoadsTheImageRelativeToTheMtlFileOncePerModel) {
  // The MTL in mtl/, its images in mtl/tex/: a and b name the same file (one image), c another
  // with -clamp on, -o and -s; options glint does not read (-bm, -foo) are skipped with one warning.
  const fs::path dir = freshDir();
  const fs::path p = dir / "m.obj";
  fs::create_directories(dir / "mtl" / "tex");
  glint::testing::writeFile(p, kTexturedQuads);
  glint::testing::writeFile(dir / "mtl" / "m.mtl",
                            "newmtl a\nKd 1 1 1\nmap_Kd tex/quad.png\n"
                            "newmtl b\nmap_Kd -bm 0.5 tex/../tex/quad.png\n"
                            "newmtl c\nmap_Kd -clamp on -o 0.5 0.25 -s 2 -foo 3 tex/other.png\n");
  writeQuadPng(dir / "mtl" / "tex" / "quad.png");
  writeQuadPng(dir / "mtl" / "tex" / "other.png");
  std::vector<std::string> warnings;
  Mesh m = loadWithWarnings(p, warnings);
  ASSERT_EQ(m.materials.size(), 3u);
  for (const Material& mat : m.materials) {
    ASSERT_TRUE(mat.texture.has_value());
    ASSERT_TRUE(mat.texture->image);
    EXPECT_EQ(mat.texture->env, glint::TextureEnv::Modulate);
  }
  const auto& a = *m.materials[0].texture;
  const auto& b = *m.materials[1].texture;
  const auto& c = *m.materials[2].texture;
  EXPECT_EQ(a.image, b.image);  // one load of mtl/tex/quad.png
  EXPECT_NE(a.image, c.image);
  EXPECT_EQ(a.image->name, (dir / "mtl" / "tex" / "quad.png").lexically_normal().string());
  EXPECT_EQ(a.wrapS, TextureWrap::Repeat);
  EXPECT_EQ(a.wrapT, TextureWrap::Repeat);
  EXPECT_EQ(c.wrapS, TextureWrap::ClampToEdge);
  EXPECT_EQ(c.wrapT, TextureWrap::ClampToEdge);
  // -s 2 (v keeps 1) and -o 0.5 0.25: (s, t) -> (2 s + 0.5, t + 0.25); a and b keep the identity.
  EXPECT_EQ(a.matrix, glm::mat4(1.0f));
  const glm::vec4 st = c.matrix * glm::vec4(0.25f, 0.5f, 0.0f, 1.0f);
  EXPECT_EQ(st, glm::vec4(1.0f, 0.75f, 0.0f, 1.0f));
  // Row 0 is the picture's bottom: blue, white.
  const glint::TextureLevel& l = a.image->levels.at(0);
  ASSERT_EQ(l.rgba.size(), 16u);
  EXPECT_EQ((std::array<int, 4>{l.rgba[0], l.rgba[1], l.rgba[2], l.rgba[3]}), (std::array<int, 4>{0, 0, 255, 255}));
  EXPECT_EQ((std::array<int, 4>{l.rgba[12], l.rgba[13], l.rgba[14], l.rgba[15]}), (std::array<int, 4>{0, 255, 0, 255}));
  ASSERT_EQ(warnings.size(), 2u);  // this one, and the OBJ's "has no vertex normals"
  EXPECT_EQ(warnings[0], (dir / "mtl" / "m.mtl").string() +
                             ": line 5: map_Kd options -bm, -foo are not supported; ignored (glint reads -clamp, -o and -s)");
  // The quads' corners keep their vt.
  ASSERT_TRUE(m.hasTexcoords());
  EXPECT_EQ(cornerTexcoord(m, 2, 1), glm::vec2(1, 0));
}

TEST(ObjMapKd, ErrorsNameTheMtlFileLineAndImage) {
  const fs::path p = writeObj("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  const fs::path dir = p.parent_path();
  glint::testing::writeFile(dir / "m.mtl", "newmtl a\nKd 1 0 0\nmap_Kd missing.png\n");
  std::string e = errorOf(p);
  EXPECT_EQ(e.find((dir / "m.mtl").string() + ": line 3: map_Kd \"missing.png\" (" + (dir / "missing.png").string() + "): no such file"),
            0u)
      << e;
  glint::testing::writeFile(dir / "bad.png", "this is no image");
  glint::testing::writeFile(dir / "m.mtl", "newmtl a\nmap_Kd  bad.png \n");
  e = errorOf(p);
  EXPECT_EQ(e.find((dir / "m.mtl").string() + ": line 2: map_Kd \"bad.png\" (" + (dir / "bad.png").string() +
                   "): cannot decode the texture image: "),
            0u)
      << e;
  glint::testing::writeFile(dir / "m.mtl", "newmtl a\nmap_Kd -clamp on\n");
  EXPECT_NE(errorOf(p).find("m.mtl: line 2: map_Kd needs an image file"), std::string::npos) << errorOf(p);
  glint::testing::writeFile(dir / "m.mtl", "newmtl a\nmap_Kd -clamp yes x.png\n");
  EXPECT_NE(errorOf(p).find("m.mtl: line 2: map_Kd -clamp needs on or off, got \"yes\""), std::string::npos) << errorOf(p);
  glint::testing::writeFile(dir / "m.mtl", "newmtl a\nmap_Kd -s x.png\n");
  EXPECT_NE(errorOf(p).find("m.mtl: line 2: map_Kd -s needs 1 to 3 numbers (u [v [w]])"), std::string::npos) << errorOf(p);
  glint::testing::writeFile(dir / "m.mtl", "newmtl a\nmap_Kd -o 1e9 x.png\n");
  EXPECT_NE(errorOf(p).find("m.mtl: line 2: map_Kd -o 1e9 is outside [-1e6, 1e6]"), std::string::npos) << errorOf(p);
  glint::testing::writeFile(dir / "m.mtl", "map_Kd x.png\nnewmtl a\n");
  EXPECT_NE(errorOf(p).find("m.mtl: line 1: map_Kd before any newmtl"), std::string::npos) << errorOf(p);
  // A material no face uses is not loaded: its missing image is no error.
  glint::testing::writeFile(dir / "m.mtl", "newmtl a\nnewmtl unused\nmap_Kd missing.png\n");
  EXPECT_EQ(errorOf(p), "<no error>");
}

}  // namespace
