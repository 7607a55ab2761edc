// The Wavefront OBJ loader: v, vn, f in every corner form, negative indices, fan triangulation in
// file order, face and averaged normals, and errors that name the file and the line.
#include <glint/error.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include "test_util.h"

#include <array>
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

TEST(ObjParse, AveragedNormals) {
  // Two triangles meeting at a right angle along the edge v1-v2: face normals +z and +y.
  const char* text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 1 0 0\nf 1//1 2//1 3//1\nf 1 4 2\n";
  Mesh m = load(text, ObjNormals::Averaged);
  ASSERT_EQ(m.triangleCount(), 2u);
  ASSERT_EQ(m.positions.size(), 4u);  // shared by position, file normals ignored
  EXPECT_EQ(triples(m), (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}, {0, 3, 1}}));
  const float h = std::sqrt(0.5f);
  expectVec(m.normals[0], {0, h, h}, 1e-6f);  // shared: the (equal-area) average
  expectVec(m.normals[1], {0, h, h}, 1e-6f);
  expectVec(m.normals[2], {0, 0, 1}, 1e-6f);  // only in the first triangle
  expectVec(m.normals[3], {0, 1, 0}, 1e-6f);  // only in the second
}

TEST(ObjParse, AveragedNormalsAreAreaWeighted) {
  // A big triangle facing +z and a small one facing +y share the vertex at the origin.
  Mesh m = load("v 0 0 0\nv 3 0 0\nv 0 3 0\nv 0 0 1\nv 1 0 0\nf 1 2 3\nf 1 4 5\n", ObjNormals::Averaged);
  // Weights: twice the areas, 9 (+z) and 1 (+y).
  glm::vec3 want = glm::normalize(glm::vec3(0, 1, 9));
  expectVec(m.normals[m.indices[0]], want, 1e-6f);
}

TEST(ObjParse, VertexWAndOtherStatements) {
  Mesh m = load(
      "# a comment\r\n"
      "mtllib thing.mtl\r\n"
      "o thing\r\n"
      "g group\r\n"
      "s 1\r\n"
      "usemtl red\r\n"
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
  p = writeObj("v 0 1e39 0\n");  // overflows a float
  std::string e = errorOf(p);
  EXPECT_EQ(e.rfind(p.string() + ": line 1: \"1e39\" is not", 0), 0u) << e;
}

TEST(ObjErrors, WrongCoordinateCounts) {
  fs::path p = writeObj("v 0 0\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: a vertex needs 3 coordinates (and an optional w)");
  p = writeObj("v 0 0 0 1 5\n");
  EXPECT_EQ(errorOf(p), p.string() + ": line 1: a vertex needs 3 coordinates (and an optional w)");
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
