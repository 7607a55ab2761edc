// The glTF 2.0 loader: meshes (indexed or not, with or without normals) placed by the node
// hierarchy, metallic-roughness materials mapped by the documented formulas with their PBR
// description and texture references, KHR_lights_punctual, cameras, .glb, buffers by relative URI,
// and errors naming the file and the JSON path.
#include <glint/error.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "io/strip_file.h"  // encodePng: images for the documents
#include "test_util.h"

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using glint::ImportedModel;
using glint::Material;
using glint::Mesh;
using glint::ModelOptions;
using glint::ObjNormals;
using glint::testing::freshDir;
using glint::testing::writeFile;
using json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

std::string base64(const std::vector<unsigned char>& data) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 3) {
    std::uint32_t v = std::uint32_t(data[i]) << 16;
    if (i + 1 < data.size()) v |= std::uint32_t(data[i + 1]) << 8;
    if (i + 2 < data.size()) v |= data[i + 2];
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < data.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < data.size() ? k[v & 63] : '=';
  }
  return out;
}

// Builds a glTF document with one buffer: accessors append their data to it.
struct Gltf {
  json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<unsigned char> bin;

  int view(const void* data, std::size_t bytes, std::size_t stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
    if (stride) v["byteStride"] = stride;
    const auto* p = static_cast<const unsigned char*>(data);
    bin.insert(bin.end(), p, p + bytes);
    doc["bufferViews"].push_back(v);
    return int(doc["bufferViews"].size()) - 1;
  }
  int accessor(int view, int componentType, std::size_t count, const char* type) {
    doc["accessors"].push_back({{"bufferView", view}, {"componentType", componentType}, {"count", count}, {"type", type}});
    return int(doc["accessors"].size()) - 1;
  }
  int vec3s(const std::vector<glm::vec3>& v) { return accessor(view(v.data(), v.size() * 12), 5126, v.size(), "VEC3"); }
  int indices16(const std::vector<std::uint16_t>& v) { return accessor(view(v.data(), v.size() * 2), 5123, v.size(), "SCALAR"); }
  int indices32(const std::vector<std::uint32_t>& v) { return accessor(view(v.data(), v.size() * 4), 5125, v.size(), "SCALAR"); }

  // A mesh of one primitive; returns its index.
  int mesh(int positions, int normals = -1, int indices = -1, int material = -1, const char* name = nullptr) {
    json prim = {{"attributes", {{"POSITION", positions}}}};
    if (normals >= 0) prim["attributes"]["NORMAL"] = normals;
    if (indices >= 0) prim["indices"] = indices;
    if (material >= 0) prim["material"] = material;
    json m = {{"primitives", json::array({prim})}};
    if (name) m["name"] = name;
    doc["meshes"].push_back(m);
    return int(doc["meshes"].size()) - 1;
  }
  int node(json n) {
    doc["nodes"].push_back(std::move(n));
    return int(doc["nodes"].size()) - 1;
  }
  void scene(std::vector<int> roots) { doc["scenes"] = json::array({{{"nodes", roots}}}); }

  // The document with its buffer as a data URI.
  std::string text() const {
    json d = doc;
    if (!bin.empty())
      d["buffers"] = json::array({{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    return d.dump();
  }
  fs::path write(const fs::path& dir, const std::string& name = "model.gltf") const {
    writeFile(dir / name, text());
    return dir / name;
  }
  // A .glb: 12-byte header, the JSON chunk (space padded) and the BIN chunk (zero padded).
  std::vector<unsigned char> glb() const {
    json d = doc;
    d["buffers"] = json::array({{{"byteLength", bin.size()}}});
    std::string js = d.dump();
    while (js.size() % 4) js += ' ';
    std::vector<unsigned char> b = bin;
    while (b.size() % 4) b.push_back(0);
    std::vector<unsigned char> out = {'g', 'l', 'T', 'F'};
    auto u32 = [&](std::uint32_t v) {
      for (int i = 0; i < 4; ++i) out.push_back((v >> (8 * i)) & 0xff);
    };
    u32(2);
    u32(std::uint32_t(12 + 8 + js.size() + 8 + b.size()));
    u32(std::uint32_t(js.size()));
    u32(0x4E4F534A);  // JSON
    out.insert(out.end(), js.begin(), js.end());
    u32(std::uint32_t(b.size()));
    u32(0x004E4942);  // BIN
    out.insert(out.end(), b.begin(), b.end());
    return out;
  }
};

const std::vector<glm::vec3> kTriangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

ImportedModel load(const fs::path& p, ObjNormals normals = ObjNormals::File, std::vector<std::string>* warnings = nullptr) {
  ModelOptions o;
  o.normals = normals;
  std::vector<std::string> sink;
  o.warnings = warnings ? warnings : &sink;
  return glint::loadGltf(p, o);
}

// The Blinn-Phong mapping (--legacy-materials): base colour texels as the file stores them, what
// the texture-loading tests below check; GGX decodes them (GltfTexture.GgxDecodesTheBaseColourFromSrgb).
ImportedModel loadLegacy(const fs::path& p) {
  ModelOptions o;
  std::vector<std::string> sink;
  o.warnings = &sink;
  o.legacyMaterials = true;
  return glint::loadGltf(p, o);
}

std::string errorOf(const fs::path& p) {
  try {
    load(p);
  } catch (const glint::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not a glint::Error: ") + e.what() + ">";
  }
  return "<no error>";
}

void expectVec(const glm::vec3& got, const glm::vec3& want, float eps = 1e-6f) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], eps) << "component " << i;
}
void expectVec4(const glm::vec4& got, const glm::vec4& want, float eps = 1e-6f) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], eps) << "component " << i;
}
glm::vec3 apply(const glm::mat4& m, const glm::vec3& p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

// --- meshes ----------------------------------------------------------------------------------------

TEST(GltfMesh, SingleTriangleWithoutIndicesOrNormals) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.scene({g.node({{"mesh", 0}})});
  ImportedModel m = load(g.write(freshDir()));
  ASSERT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.objects[0].name, "node 0");
  EXPECT_EQ(m.objects[0].meshName, "mesh 0");
  EXPECT_EQ(m.objects[0].modelFromObject, glm::mat4(1.0f));
  const Mesh& mesh = *m.objects[0].mesh;
  ASSERT_EQ(mesh.triangleCount(), 1u);
  for (int k = 0; k < 3; ++k) expectVec(mesh.positions[mesh.indices[std::size_t(k)]], kTriangle[std::size_t(k)]);
  for (const glm::vec3& n : mesh.normals) expectVec(n, {0, 0, 1});  // missing normals: the face normal
  EXPECT_FALSE(mesh.hasMaterials());
  EXPECT_TRUE(m.lights.empty());
  EXPECT_TRUE(m.cameras.empty());
}

TEST(GltfMesh, IndexedWithNormalsSharesVertices) {
  Gltf g;
  const std::vector<glm::vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<glm::vec3> normals = {{0, 0, 1}, {0, 0.6f, 0.8f}, {0, 0, 1}, {0.6f, 0, 0.8f}};
  g.mesh(g.vec3s(quad), g.vec3s(normals), g.indices16({0, 1, 2, 0, 2, 3}), -1, "quad");
  g.node({{"mesh", 0}, {"name", "floor"}});
  ImportedModel m = load(g.write(freshDir()));  // no scenes: the root nodes
  ASSERT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.objects[0].name, "floor");
  EXPECT_EQ(m.objects[0].meshName, "quad");
  const Mesh& mesh = *m.objects[0].mesh;
  EXPECT_EQ(mesh.positions.size(), 4u);
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
  for (std::size_t i = 0; i < 4; ++i) expectVec(mesh.normals[i], normals[i]);
  // Face normals and smoothed normals when asked for.
  const auto facesPtr = load(g.write(freshDir()), ObjNormals::Face).objects[0].mesh;
  const Mesh& faces = *facesPtr;
  EXPECT_EQ(faces.positions.size(), 6u);
  for (const glm::vec3& n : faces.normals) expectVec(n, {0, 0, 1});
  const auto smoothPtr = load(g.write(freshDir()), ObjNormals::Averaged).objects[0].mesh;
  const Mesh& smooth = *smoothPtr;
  EXPECT_EQ(smooth.positions.size(), 4u);
  for (const glm::vec3& n : smooth.normals) expectVec(n, {0, 0, 1});
}

// COLOR_0 (glTF 2.0 §3.7.2.1): float VEC3 and normalized unsigned byte VEC4, each vertex's colour
// times its primitive's baseColorFactor, and the mesh marked for colour material ambient_and_diffuse.
TEST(GltfMesh, VertexColoursColor0) {
  Gltf g;
  const std::vector<glm::vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<glm::vec3> normals(4, glm::vec3(0, 0, 1));
  const std::vector<glm::vec3> floatColors = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.5f, 0.5f, 0.5f}};
  g.mesh(g.vec3s(quad), g.vec3s(normals), g.indices16({0, 1, 2, 0, 2, 3}));
  g.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = g.vec3s(floatColors);
  g.node({{"mesh", 0}});
  ImportedModel m = load(g.write(freshDir()));
  const Mesh& mesh = *m.objects[0].mesh;
  ASSERT_TRUE(mesh.hasColors());
  for (std::size_t i = 0; i < 4; ++i) expectVec4(mesh.colors[i], glm::vec4(floatColors[i], 1.0f));
  ASSERT_TRUE(mesh.colorMaterial.has_value());
  EXPECT_EQ(mesh.colorMaterial->mode, glint::ColorMaterialMode::AmbientAndDiffuse);
  EXPECT_EQ(mesh.colorMaterial->face, glint::Face::FrontAndBack);

  // Normalized unsigned bytes, VEC4, under a material whose base colour multiplies them; face
  // normals (one vertex per corner) keep each corner's colour.
  Gltf b;
  const std::vector<std::uint8_t> bytes = {255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 51, 102, 153, 204};
  const int view = b.view(bytes.data(), bytes.size());
  b.mesh(b.vec3s(quad), b.vec3s(normals), b.indices16({0, 1, 2, 0, 2, 3}), 0);
  b.doc["accessors"].push_back({{"bufferView", view}, {"componentType", 5121}, {"normalized", true}, {"count", 4}, {"type", "VEC4"}});
  b.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = int(b.doc["accessors"].size()) - 1;
  b.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", {0.5, 1.0, 1.0, 0.5}}, {"metallicFactor", 0.0}}}}});
  b.node({{"mesh", 0}});
  for (ObjNormals normals : {ObjNormals::File, ObjNormals::Face}) {
    ImportedModel mb = load(b.write(freshDir()), normals);
    const Mesh& mbm = *mb.objects[0].mesh;
    ASSERT_TRUE(mbm.hasColors());
    for (std::size_t t = 0; t < mbm.indices.size(); ++t) {
      const std::uint32_t v = mbm.indices[t];
      const glm::vec3 p = mbm.positions[v];
      std::size_t src = 0;
      while (quad[src] != p) ++src;
      const glm::vec4 c(bytes[4 * src] / 255.0f, bytes[4 * src + 1] / 255.0f, bytes[4 * src + 2] / 255.0f, bytes[4 * src + 3] / 255.0f);
      expectVec4(mbm.colors[v], c * glm::vec4(0.5f, 1.0f, 1.0f, 0.5f));
    }
  }
  // A mesh without COLOR_0 has no colours and no colour material.
  Gltf plain;
  plain.mesh(plain.vec3s(kTriangle));
  plain.node({{"mesh", 0}});
  const auto none = load(plain.write(freshDir())).objects[0].mesh;
  EXPECT_TRUE(none->colors.empty());
  EXPECT_FALSE(none->colorMaterial.has_value());
}

TEST(GltfMesh, Color0Errors) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = g.vec3s({{1, 0, 0}, {0, 1, 0}});
  g.node({{"mesh", 0}});
  EXPECT_NE(errorOf(g.write(freshDir())).find("/meshes/0/primitives/0/attributes/COLOR_0: 2 colours for 3 positions"), std::string::npos);
  Gltf h;
  h.mesh(h.vec3s(kTriangle));
  h.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = h.vec3s({{1, 0, 0}, {0, 2, 0}, {0, 0, 1}});
  h.node({{"mesh", 0}});
  EXPECT_NE(errorOf(h.write(freshDir())).find("COLOR_0: element 1 is not a colour in [0, 1]"), std::string::npos);
  Gltf k;
  k.mesh(k.vec3s(kTriangle));
  k.doc["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = k.indices16({1, 2, 3});
  k.node({{"mesh", 0}});
  EXPECT_NE(errorOf(k.write(freshDir())).find("COLOR_0 (VEC3 or VEC4"), std::string::npos) << errorOf(k.write(freshDir()));
}

TEST(GltfMesh, InterleavedStrideAnd32BitIndicesStripsAndFans) {
  Gltf g;
  // Position and normal interleaved in one view: 24 bytes per vertex.
  std::vector<float> data = {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1, 1, 1, 0, 0, 0, 1};
  int v = g.view(data.data(), data.size() * 4, 24);
  g.doc["accessors"].push_back({{"bufferView", v}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
  g.doc["accessors"].push_back({{"bufferView", v}, {"byteOffset", 12}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}});
  json strip = {{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", g.indices32({0, 1, 2, 3})}, {"mode", 5}};
  json fan = {{"attributes", {{"POSITION", 0}, {"NORMAL", 1}}}, {"indices", g.indices32({0, 1, 3, 2})}, {"mode", 6}};
  g.doc["meshes"].push_back({{"primitives", json::array({strip, fan})}});
  g.node({{"mesh", 0}});
  const auto meshPtr = load(g.write(freshDir())).objects.at(0).mesh;
  const Mesh& mesh = *meshPtr;
  // Strip (0 1 2 3): (0 1 2), (1 3 2), the odd one's order swapped so both are counter-clockwise.
  // Fan (0 1 3 2): (1 3 0), (3 2 0). The fan's vertices follow the strip's four.
  ASSERT_EQ(mesh.triangleCount(), 4u);
  EXPECT_EQ(mesh.indices, (std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 5, 7, 4, 7, 6, 4}));
  for (std::size_t t = 0; t < 4; ++t) {
    glm::vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]], c = mesh.positions[mesh.indices[3 * t + 2]];
    EXPECT_GT(glm::cross(b - a, c - a).z, 0.0f) << "triangle " << t;
  }
  for (const glm::vec3& n : mesh.normals) expectVec(n, {0, 0, 1});
}

TEST(GltfMesh, NodeHierarchyPlacesMeshes) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  const float s = float(std::sqrt(0.5));
  // root: translate (1, 2, 3), rotate 90 degrees about z; child: translate (1, 0, 0), scale 2;
  // grandchild: a matrix translating by (0, 0, 5).
  int grandchild = g.node({{"name", "grandchild"}, {"mesh", 0},
                           {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1}}});
  int child = g.node({{"name", "child"}, {"mesh", 0}, {"translation", {1, 0, 0}}, {"scale", {2, 2, 2}}, {"children", {grandchild}}});
  int root = g.node({{"name", "root"}, {"translation", {1, 2, 3}}, {"rotation", {0, 0, s, s}}, {"children", {child}}});
  g.node({{"name", "not in the scene"}, {"mesh", 0}});
  g.scene({root});
  ImportedModel m = load(g.write(freshDir()));
  ASSERT_EQ(m.objects.size(), 2u);
  EXPECT_EQ(m.objects[0].name, "child");
  EXPECT_EQ(m.objects[1].name, "grandchild");
  EXPECT_EQ(m.objects[0].mesh, m.objects[1].mesh);  // one glTF mesh, one glint mesh
  EXPECT_EQ(m.meshNames, std::vector<std::string>{"mesh 0"});
  // By hand: child p -> scale 2 -> + (1, 0, 0) -> rotate 90 about z ((x, y) -> (-y, x)) -> + (1, 2, 3).
  // (1, 0, 0): (2, 0, 0), (3, 0, 0), (0, 3, 0), (1, 5, 3). (0, 1, 0): (0, 2, 0), (1, 2, 0), (-2, 1, 0), (-1, 3, 3).
  expectVec(apply(m.objects[0].modelFromObject, {0, 0, 0}), {1, 3, 3}, 1e-5f);
  expectVec(apply(m.objects[0].modelFromObject, {1, 0, 0}), {1, 5, 3}, 1e-5f);
  expectVec(apply(m.objects[0].modelFromObject, {0, 1, 0}), {-1, 3, 3}, 1e-5f);
  // Grandchild: + (0, 0, 5) first, then the child's and root's transforms: z scaled by 2 -> +10.
  expectVec(apply(m.objects[1].modelFromObject, {1, 0, 0}), {1, 5, 13}, 1e-5f);
  expectVec(apply(m.objects[1].modelFromObject, {0, 0, 1}), {1, 3, 15}, 1e-5f);
}

TEST(GltfMesh, DefaultSceneIsTheOneDrawn) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"name", "a"}, {"mesh", 0}});
  g.node({{"name", "b"}, {"mesh", 0}});
  g.doc["scenes"] = json::array({{{"nodes", {0}}}, {{"nodes", {1}}}});
  g.doc["scene"] = 1;
  ImportedModel m = load(g.write(freshDir()));
  ASSERT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.objects[0].name, "b");
  g.doc.erase("scene");  // none named: the first
  m = load(g.write(freshDir()));
  ASSERT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.objects[0].name, "a");
}

TEST(GltfMesh, ZeroAreaTrianglesDroppedAndPointsSkipped) {
  Gltf g;
  int pos = g.vec3s({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}});
  json tris = {{"attributes", {{"POSITION", pos}}}, {"indices", g.indices16({0, 1, 2, 0, 1, 3})}};
  json points = {{"attributes", {{"POSITION", pos}}}, {"mode", 0}};
  g.doc["meshes"].push_back({{"primitives", json::array({tris, points})}});
  g.node({{"mesh", 0}});
  std::vector<std::string> warnings;
  const auto meshPtr = load(g.write(freshDir()), ObjNormals::File, &warnings).objects.at(0).mesh;
  const Mesh& mesh = *meshPtr;
  EXPECT_EQ(mesh.triangleCount(), 1u);
  EXPECT_EQ(mesh.droppedTriangles, 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("points and lines are not drawn"), std::string::npos) << warnings[0];
}

TEST(GltfMesh, BinaryGlb) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle), -1, g.indices16({0, 1, 2}));
  g.node({{"mesh", 0}, {"translation", {0, 0, -2}}});
  fs::path p = freshDir() / "model.glb";
  std::vector<unsigned char> bytes = g.glb();
  writeFile(p, std::string(bytes.begin(), bytes.end()));
  ImportedModel m = load(p);
  ASSERT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.objects[0].mesh->triangleCount(), 1u);
  expectVec(apply(m.objects[0].modelFromObject, {1, 0, 0}), {1, 0, -2});
}

TEST(GltfMesh, BufferByUriRelativeToTheGltfFile) {
  fs::path dir = freshDir();
  fs::create_directories(dir / "models" / "bin");
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  json d = g.doc;
  d["buffers"] = json::array({{{"byteLength", g.bin.size()}, {"uri", "bin/tri%20data.bin"}}});
  writeFile(dir / "models" / "m.gltf", d.dump());
  writeFile(dir / "models" / "bin" / "tri data.bin", std::string(g.bin.begin(), g.bin.end()));
  // Loaded through a scene one directory up: the URI still resolves against the .gltf's directory.
  glint::Scene s = glint::parseScene(R"({"objects": [{"shape": {"type": "mesh", "path": "models/m.gltf"}}]})", "s.json", dir);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].mesh->triangleCount(), 1u);
  // A missing buffer file, and one outside reach: a URI with a scheme is not fetched.
  d["buffers"][0]["uri"] = "bin/missing.bin";
  writeFile(dir / "models" / "m.gltf", d.dump());
  std::string e = errorOf(dir / "models" / "m.gltf");
  EXPECT_EQ(e.rfind((dir / "models" / "m.gltf").string() + ": malformed glTF: File not found : bin/missing.bin", 0), 0u) << e;
  // A buffer file over the size limit is refused before it is read (a sparse file: nothing is written).
  d["buffers"][0]["uri"] = "bin/big.bin";
  writeFile(dir / "models" / "m.gltf", d.dump());
  writeFile(dir / "models" / "bin" / "big.bin", "");
  fs::resize_file(dir / "models" / "bin" / "big.bin", (std::uintmax_t(1) << 30) + 1);
  e = errorOf(dir / "models" / "m.gltf");
  EXPECT_NE(e.find("the file is 1073741825 bytes, more than the limit of 1073741824"), std::string::npos) << e;
  fs::remove(dir / "models" / "bin" / "big.bin");
  d["buffers"][0]["uri"] = "https://example.com/tri.bin";
  writeFile(dir / "models" / "m.gltf", d.dump());
  e = errorOf(dir / "models" / "m.gltf");
  EXPECT_EQ(e.rfind((dir / "models" / "m.gltf").string() + ": malformed glTF: File not found : https://example.com/tri.bin", 0), 0u) << e;
}

// --- materials ---------------------------------------------------------------------------------------

TEST(GltfMaterial, MetallicRoughnessMapping) {
  Gltf g;
  g.doc["materials"] = json::array(
      {{{"name", "painted"},
        {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.4, 0.2, 0.5}}, {"metallicFactor", 0.25}, {"roughnessFactor", 0.5}}},
        {"emissiveFactor", {0.1, 0.2, 0.3}}},
       {{"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.6}}},
        {"extensions", {{"KHR_materials_ior", {{"ior", 1.33}}}, {"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}}}},
        {"emissiveFactor", {0.5, 0.25, 0}}}});
  g.mesh(g.vec3s(kTriangle), -1, -1, 0);
  g.mesh(g.vec3s(kTriangle), -1, -1, 1);
  g.node({{"mesh", 0}});
  g.node({{"mesh", 1}});
  ImportedModel m = load(g.write(freshDir()));
  EXPECT_EQ(m.materialNames, (std::vector<std::string>{"painted", "material 1"}));
  ASSERT_EQ(m.objects.size(), 2u);
  const Mesh& a = *m.objects[0].mesh;
  ASSERT_TRUE(a.hasMaterials());
  EXPECT_EQ(a.materialNames, std::vector<std::string>{"painted"});
  const Material& p = a.materials[0];
  // By hand (docs/scene-format.md#gltf): base (0.8, 0.4, 0.2, 0.5), metallic 0.25, roughness 0.5.
  expectVec4(p.ambient, {0.8f, 0.4f, 0.2f, 1});                // base colour
  expectVec4(p.diffuse, {0.6f, 0.3f, 0.15f, 1.0f});            // base * (1 - metallic); alpha 1: OPAQUE (the default) ignores alpha
  EXPECT_EQ(p.alphaMode, glint::AlphaMode::Opaque);
  expectVec4(p.specular, {0.23f, 0.13f, 0.08f, 1});            // 0.04 * 0.75 + base * 0.25
  expectVec4(p.emission, {0.1f, 0.2f, 0.3f, 1});
  EXPECT_NEAR(p.shininess, 30.0f, 1e-4f);                      // alpha = 0.25: 2 / 0.0625 - 2
  EXPECT_FLOAT_EQ(p.ior, 1.5f);                                // glTF's default
  ASSERT_TRUE(p.pbr.has_value());
  expectVec4(p.pbr->baseColor, {0.8f, 0.4f, 0.2f, 1.0f});  // OPAQUE: GGX's alpha (the base colour's) is 1 too
  EXPECT_FLOAT_EQ(p.pbr->metallic, 0.25f);
  EXPECT_FLOAT_EQ(p.pbr->roughness, 0.5f);
  const Material& d = m.objects[1].mesh->materials.at(0);
  expectVec4(d.diffuse, {1, 1, 1, 1});                         // a dielectric: all of the base colour
  expectVec4(d.specular, {0.04f, 0.04f, 0.04f, 1});
  EXPECT_NEAR(d.shininess, 2.0 / std::pow(0.36, 2) - 2.0, 1e-3);  // alpha = 0.36: 13.43
  EXPECT_FLOAT_EQ(d.ior, 1.33f);
  expectVec4(d.emission, {2, 1, 0, 1});                        // times the emissive strength
}

// glTF materials are drawn with GGX (issue 11 §4) unless ModelOptions::legacyMaterials keeps the
// Blinn-Phong mapping; unlit materials reflect nothing under either.
TEST(GltfMaterial, DrawnWithGgxUnlessLegacy) {
  Gltf g;
  g.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.4, 0.2, 0.5}}, {"roughnessFactor", 0.3}}},
                                     {"alphaMode", "BLEND"}},
                                    {{"extensions", {{"KHR_materials_unlit", json::object()}}}}});
  g.doc["extensionsUsed"] = {"KHR_materials_unlit"};
  g.mesh(g.vec3s(kTriangle), -1, -1, 0);
  g.mesh(g.vec3s(kTriangle), -1, -1, 1);
  g.node({{"mesh", 0}});
  g.node({{"mesh", 1}});
  const fs::path file = g.write(freshDir());
  ImportedModel m = load(file);
  ASSERT_EQ(m.objects.size(), 2u);
  const Material& lit = m.objects[0].mesh->materials.at(0);
  EXPECT_EQ(lit.reflection, glint::Reflection::Ggx);
  expectVec4(lit.pbr->baseColor, {0.8f, 0.4f, 0.2f, 0.5f});  // BLEND keeps the base alpha
  EXPECT_FLOAT_EQ(lit.pbr->roughness, 0.3f);
  EXPECT_EQ(m.objects[1].mesh->materials.at(0).reflection, glint::Reflection::BlinnPhong);  // unlit

  ModelOptions legacy;
  std::vector<std::string> sink;
  legacy.warnings = &sink;
  legacy.legacyMaterials = true;
  ImportedModel old = glint::loadGltf(file, legacy);
  EXPECT_FALSE(old.objects[0].mesh->materials.at(0).reflection.has_value());  // the scene's model applies
  expectVec4(old.objects[0].mesh->materials.at(0).diffuse, lit.diffuse);  // the same GL terms either way
}

TEST(GltfMaterial, AlphaModes) {
  // glTF 2.0 §3.9.4: MASK is the alpha test at alphaCutoff (default 0.5), BLEND keeps the base alpha.
  Gltf g;
  const json base = {{"baseColorFactor", {1, 1, 1, 0.3}}, {"metallicFactor", 0.0}};
  g.doc["materials"] = json::array({{{"pbrMetallicRoughness", base}, {"alphaMode", "MASK"}, {"alphaCutoff", 0.25}},
                                    {{"pbrMetallicRoughness", base}, {"alphaMode", "MASK"}},
                                    {{"pbrMetallicRoughness", base}, {"alphaMode", "BLEND"}}});
  for (int k = 0; k < 3; ++k) {
    g.mesh(g.vec3s(kTriangle), -1, -1, k);
    g.node({{"mesh", k}});
  }
  ImportedModel m = load(g.write(freshDir()));
  ASSERT_EQ(m.objects.size(), 3u);
  const Material& a = m.objects[0].mesh->materials.at(0);
  EXPECT_EQ(a.alphaMode, glint::AlphaMode::Mask);
  EXPECT_FLOAT_EQ(a.alphaCutoff, 0.25f);
  EXPECT_FLOAT_EQ(a.diffuse.a, 0.3f);
  EXPECT_FLOAT_EQ(m.objects[1].mesh->materials.at(0).alphaCutoff, 0.5f);
  const Material& c = m.objects[2].mesh->materials.at(0);
  EXPECT_EQ(c.alphaMode, glint::AlphaMode::Blend);
  EXPECT_FLOAT_EQ(c.diffuse.a, 0.3f);
}

TEST(GltfMaterial, OpaqueDrawsAnOpaqueCopyOfTheBaseColourImage) {
  fs::path dir = freshDir();
  glint::Image png(2, 1);
  const std::uint8_t texels[8] = {10, 20, 30, 255, 40, 50, 60, 40};
  std::copy(texels, texels + 8, png.rgba.begin());
  glint::writePng(dir / "t.png", png);
  Gltf g;
  g.doc["images"] = json::array({{{"uri", "t.png"}}});
  g.doc["textures"] = json::array({{{"source", 0}}});
  const json pbr = {{"baseColorTexture", {{"index", 0}}}, {"baseColorFactor", {1, 1, 1, 0.5}}};
  g.doc["materials"] = json::array({{{"pbrMetallicRoughness", pbr}},
                                    {{"pbrMetallicRoughness", pbr}, {"alphaMode", "OPAQUE"}},
                                    {{"pbrMetallicRoughness", pbr}, {"alphaMode", "BLEND"}}});
  for (int k = 0; k < 3; ++k) {
    g.mesh(g.vec3s(kTriangle), -1, -1, k);
    g.node({{"mesh", k}});
  }
  ImportedModel m = loadLegacy(g.write(dir));
  ASSERT_EQ(m.objects.size(), 3u);
  const Material& a = m.objects[0].mesh->materials.at(0);
  const Material& b = m.objects[1].mesh->materials.at(0);
  const Material& c = m.objects[2].mesh->materials.at(0);
  ASSERT_TRUE(a.texture && b.texture && c.texture);
  EXPECT_FLOAT_EQ(a.diffuse.a, 1.0f);
  EXPECT_FLOAT_EQ(c.diffuse.a, 0.5f);
  EXPECT_EQ(a.texture->image, b.texture->image);  // one copy per image
  EXPECT_NE(a.texture->image, c.texture->image);
  for (const glint::TextureLevel& l : a.texture->image->levels)
    for (std::size_t k = 3; k < l.rgba.size(); k += 4) EXPECT_EQ(l.rgba[k], 255);
  EXPECT_EQ(a.texture->image->levels[0].rgba[4], 40);  // the colours kept
  EXPECT_EQ(c.texture->image->levels[0].rgba[7], 40);  // BLEND: the image as it is
}

TEST(GltfMaterial, ShininessClampsAtTheEnds) {
  auto shininess = [](double roughness) {
    Gltf g;
    g.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"roughnessFactor", roughness}}}}});
    g.mesh(g.vec3s(kTriangle), -1, -1, 0);
    g.node({{"mesh", 0}});
    return load(g.write(freshDir())).objects.at(0).mesh->materials.at(0).shininess;
  };
  EXPECT_EQ(shininess(0.0), 128.0f);   // a mirror: as sharp as OpenGL allows
  EXPECT_EQ(shininess(0.3), 128.0f);   // 2 / 0.09^2 - 2 = 244.9, clamped
  EXPECT_EQ(shininess(1.0), 0.0f);     // 2 / 1 - 2
  EXPECT_NEAR(shininess(0.7), 2.0 / std::pow(0.49, 2) - 2.0, 1e-4);
}

TEST(GltfMaterial, PrimitivesBecomePerVertexMaterials) {
  Gltf g;
  g.doc["materials"] = json::array({{{"name", "red"}, {"pbrMetallicRoughness", {{"baseColorFactor", {1, 0, 0, 1}}, {"metallicFactor", 0}}}},
                                    {{"name", "blue"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0, 0, 1, 1}}, {"metallicFactor", 0}}}}});
  int pos = g.vec3s(kTriangle), pos2 = g.vec3s({{1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  json p0 = {{"attributes", {{"POSITION", pos}}}, {"material", 1}};
  json p1 = {{"attributes", {{"POSITION", pos2}}}, {"material", 0}};
  json p2 = {{"attributes", {{"POSITION", pos}}}};  // no material: glTF's default material
  g.doc["meshes"].push_back({{"primitives", json::array({p0, p1, p2, p0})}});
  g.node({{"mesh", 0}});
  const auto meshPtr = load(g.write(freshDir())).objects.at(0).mesh;
  const Mesh& mesh = *meshPtr;
  ASSERT_EQ(mesh.triangleCount(), 4u);
  EXPECT_EQ(mesh.materialNames, (std::vector<std::string>{"blue", "red", "(glTF default)"}));
  expectVec4(mesh.materials[0].diffuse, {0, 0, 1, 1});
  expectVec4(mesh.materials[2].diffuse, {0, 0, 0, 1});  // white metal: no diffuse
  expectVec4(mesh.materials[2].specular, {1, 1, 1, 1});
  std::vector<std::uint16_t> perTriangle;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const std::uint16_t mat = mesh.vertexMaterial[mesh.indices[t]];
    EXPECT_EQ(mesh.vertexMaterial[mesh.indices[t + 1]], mat);
    EXPECT_EQ(mesh.vertexMaterial[mesh.indices[t + 2]], mat);
    perTriangle.push_back(mat);
  }
  EXPECT_EQ(perTriangle, (std::vector<std::uint16_t>{0, 1, 2, 0}));
}

// The document's mesh drawn with `material` (material 0).
void withMaterial(Gltf& g, json material) {
  g.doc["materials"] = json::array({std::move(material)});
  g.doc["meshes"][0]["primitives"][0]["material"] = 0;
}

TEST(GltfMaterial, PbrDescriptionNamesEachTexture) {
  fs::path dir = freshDir();
  fs::create_directories(dir / "models");
  fs::create_directories(dir / "textures");
  // Every image is read and decoded (the base colour one: GltfTexture below).
  glint::writePng(dir / "textures" / "base color.png", glint::Image(1, 1));
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  std::vector<unsigned char> png;
  {
    std::ifstream in(dir / "textures" / "base color.png", std::ios::binary);
    png.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const int pngView = g.view(png.data(), png.size());
  g.doc["images"] = json::array({{{"uri", "../textures/base%20color.png"}},
                                 {{"bufferView", pngView}, {"mimeType", "image/png"}},
                                 {{"uri", "data:image/png;base64," + base64(png)}}});
  g.doc["textures"] = json::array({{{"source", 0}}, {{"source", 1}}, {{"source", 2}}});
  withMaterial(g, {{"pbrMetallicRoughness",
                    {{"baseColorFactor", {0.8, 0.4, 0.2, 1}}, {"metallicFactor", 0.5}, {"roughnessFactor", 0.25},
                     {"baseColorTexture", {{"index", 0}, {"texCoord", 1}}},
                     {"metallicRoughnessTexture", {{"index", 1}}}}},
                   {"normalTexture", {{"index", 2}, {"texCoord", 2}, {"scale", 0.5}}},
                   {"occlusionTexture", {{"index", 0}, {"strength", 0.25}}},
                   {"emissiveTexture", {{"index", 0}, {"texCoord", 3}}},
                   {"emissiveFactor", {0.1, 0.2, 0.3}}});
  const fs::path p = g.write(dir / "models", "m.gltf");
  std::vector<std::string> warnings;
  ModelOptions options;  // the base colour image lies outside models/, which it may here
  options.confineUris = false;
  options.warnings = &warnings;
  ImportedModel m = glint::loadGltf(p, options);
  const Material& mat = m.objects.at(0).mesh->materials.at(0);
  ASSERT_TRUE(mat.pbr.has_value());
  const glint::PbrMaterial& pbr = *mat.pbr;
  expectVec4(pbr.baseColor, {0.8f, 0.4f, 0.2f, 1});
  EXPECT_FLOAT_EQ(pbr.metallic, 0.5f);
  EXPECT_FLOAT_EQ(pbr.roughness, 0.25f);
  expectVec(pbr.emissive, {0.1f, 0.2f, 0.3f});
  EXPECT_FLOAT_EQ(pbr.normalScale, 0.5f);
  EXPECT_FLOAT_EQ(pbr.occlusionStrength, 0.25f);
  // A URI image: its file, decoded and resolved against the model's directory.
  const std::string file = (dir / "textures" / "base color.png").lexically_normal().string();
  EXPECT_EQ(pbr.baseColorTexture.source, file);
  EXPECT_EQ(pbr.baseColorTexture.texCoord, 1);
  EXPECT_EQ(pbr.occlusionTexture.source, file);
  EXPECT_EQ(pbr.occlusionTexture.texCoord, 0);
  // An image in a buffer view or a data URI: the model file and the image's index.
  EXPECT_EQ(pbr.metallicRoughnessTexture.source, p.string() + "#images/1");
  EXPECT_EQ(pbr.metallicRoughnessTexture.texCoord, 0);
  EXPECT_EQ(pbr.emissiveTexture.source, file);
  EXPECT_EQ(pbr.emissiveTexture.texCoord, 3);
  EXPECT_EQ(pbr.normalTexture.source, p.string() + "#images/2");
  EXPECT_EQ(pbr.normalTexture.texCoord, 2);
  // The GL terms come from the factors alone.
  expectVec4(mat.diffuse, {0.4f, 0.2f, 0.1f, 1});
  expectVec4(mat.emission, {0.1f, 0.2f, 0.3f, 1});
  ASSERT_EQ(warnings.size(), 2u);
  // The emissive texture reads TEXCOORD_3, the base colour texture TEXCOORD_1: one set is drawn.
  EXPECT_NE(warnings[0].find("an emissive texture reads other texture coordinates than its material's base colour texture"),
            std::string::npos)
      << warnings[0];
  // So do the maps (TEXCOORD_0 and 2).
  EXPECT_NE(warnings[1].find("a material's textures read different texture coordinates"), std::string::npos) << warnings[1];
  // The maps decoded as they are (linear data), each with its image.
  ASSERT_TRUE(mat.metallicRoughnessTexture.has_value());
  EXPECT_EQ(mat.metallicRoughnessTexture->image->name, p.string() + "#images/1");
  ASSERT_TRUE(mat.normalTexture.has_value());
  EXPECT_EQ(mat.normalTexture->image->name, p.string() + "#images/2");
  ASSERT_TRUE(mat.occlusionTexture.has_value());
  EXPECT_EQ(mat.occlusionTexture->image->name, file);
  ASSERT_TRUE(mat.texture.has_value());
  EXPECT_EQ(mat.texture->image->name, file + " (linear)");  // GGX: sRGB-decoded
  ASSERT_TRUE(mat.emissionTexture.has_value());
  EXPECT_EQ(mat.emissionTexture->image->name, file + " (linear)");
}

// glTF 2.0 §3.9.5: the emissive texture holds sRGB-encoded colours multiplied by emissiveFactor:
// glint decodes it to linear once (its mipmaps averaged in linear), and the factor stays the
// material's emission (GL) and emissive (GGX) that the texture scales.
TEST(GltfMaterial, EmissiveTextureIsDecodedToLinear) {
  fs::path dir = freshDir();
  glint::Image png(4, 1);
  const std::uint8_t texels[16] = {0, 0, 0, 255, 128, 128, 128, 255, 188, 10, 255, 255, 255, 255, 255, 255};
  std::copy(texels, texels + 16, png.rgba.begin());
  glint::writePng(dir / "glow.png", png);
  Gltf g;
  g.doc["images"] = json::array({{{"uri", "glow.png"}}});
  g.doc["textures"] = json::array({{{"source", 0}}});
  g.mesh(g.vec3s(kTriangle), -1, -1, 0);
  g.node({{"mesh", 0}});
  g.doc["materials"] = json::array({{{"emissiveTexture", {{"index", 0}}}, {"emissiveFactor", {1, 1, 1}}}});
  std::vector<std::string> warnings;
  const Material m = load(g.write(dir), ObjNormals::File, &warnings).objects.at(0).mesh->materials.at(0);
  EXPECT_TRUE(warnings.empty()) << warnings.at(0);
  ASSERT_TRUE(m.emissionTexture.has_value());
  EXPECT_FALSE(m.texture.has_value());
  const glint::TextureLevel& l0 = m.emissionTexture->image->levels.at(0);
  // sRGB 0, 128, 188, 10, 255 -> linear 0, 0.215861, 0.502886, 0.003035, 1 -> bytes 0, 55, 128, 1, 255.
  EXPECT_EQ(std::vector<std::uint8_t>(l0.rgba.begin(), l0.rgba.end()),
            (std::vector<std::uint8_t>{0, 0, 0, 255, 55, 55, 55, 255, 128, 1, 255, 255, 255, 255, 255, 255}));
  ASSERT_EQ(m.emissionTexture->image->levels.size(), 3u);  // 4x1, 2x1, 1x1 from the linear texels
  // Level 1: (0 + 55 + 2) / 4 ... as buildMipmaps averages a 1-high level: texels (0, 55) and (128, 255).
  EXPECT_EQ(int(m.emissionTexture->image->levels[1].rgba[0]), (0 + 55 + 0 + 55 + 2) / 4);
  expectVec4(m.emission, {1, 1, 1, 1});
  expectVec(m.pbr->emissive, {1, 1, 1});
}

TEST(GltfMaterial, WithoutTexturesThePbrDescriptionHasItsDefaults) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  withMaterial(g, {{"pbrMetallicRoughness", {{"metallicFactor", 0}}}});
  std::vector<std::string> warnings;
  const Material mat = load(g.write(freshDir()), ObjNormals::File, &warnings).objects.at(0).mesh->materials.at(0);
  ASSERT_TRUE(mat.pbr.has_value());
  EXPECT_FLOAT_EQ(mat.pbr->normalScale, 1.0f);
  EXPECT_FLOAT_EQ(mat.pbr->occlusionStrength, 1.0f);
  for (const glint::TextureRef* t : {&mat.pbr->baseColorTexture, &mat.pbr->metallicRoughnessTexture, &mat.pbr->normalTexture,
                                     &mat.pbr->occlusionTexture, &mat.pbr->emissiveTexture})
    EXPECT_TRUE(t->empty()) << t->source;
  expectVec(mat.transmissive, {0, 0, 0});
  EXPECT_TRUE(warnings.empty());
}

TEST(GltfMaterial, TextureWithoutAFileIsLeftOut) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  g.doc["images"] = json::array({{{"uri", "https://example.com/wood.png"}}});
  g.doc["textures"] = json::array({{{"source", 0}}, json::object()});  // the second: no image (an extension's)
  withMaterial(g, {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}, {"normalTexture", {{"index", 1}}}});
  std::vector<std::string> warnings;
  const Material mat = load(g.write(freshDir()), ObjNormals::File, &warnings).objects.at(0).mesh->materials.at(0);
  EXPECT_TRUE(mat.pbr->baseColorTexture.empty());
  EXPECT_TRUE(mat.pbr->normalTexture.empty());
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("/images/0/uri: \"https://example.com/wood.png\" is not a file glint reads"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("/textures/1: the texture names no image glint reads"), std::string::npos) << warnings[1];
  EXPECT_FALSE(mat.texture.has_value());
  EXPECT_FALSE(mat.normalTexture.has_value());
}

TEST(GltfMaterial, TransmissionTintedByTheBaseColour) {
  auto material = [](json extensions) {
    Gltf g;
    g.mesh(g.vec3s(kTriangle));
    g.node({{"mesh", 0}});
    json m = {{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.4, 0.2, 1}}, {"metallicFactor", 0.25}, {"roughnessFactor", 0.5}}}};
    if (!extensions.is_null()) {
      m["extensions"] = extensions;
      g.doc["extensionsRequired"] = {"KHR_materials_transmission"};  // supported
      g.doc["extensionsUsed"] = {"KHR_materials_transmission"};
    }
    withMaterial(g, m);
    return load(g.write(freshDir())).objects.at(0).mesh->materials.at(0);
  };
  const Material glass = material({{"KHR_materials_transmission", {{"transmissionFactor", 0.5}}}});
  expectVec(glass.transmissive, {0.4f, 0.2f, 0.1f});  // KHR_materials_transmission: factor * base colour
  expectVec(material({{"KHR_materials_transmission", json::object()}}).transmissive, {0, 0, 0});  // factor 0 by default
  // The GL terms are those of the same material without transmission.
  const Material opaque = material(nullptr);
  expectVec(opaque.transmissive, {0, 0, 0});
  expectVec4(glass.ambient, opaque.ambient);
  expectVec4(glass.diffuse, opaque.diffuse);
  expectVec4(glass.specular, opaque.specular);
  expectVec4(glass.emission, opaque.emission);
  EXPECT_EQ(glass.shininess, opaque.shininess);
  EXPECT_EQ(glass.ior, opaque.ior);
}

// --- lights and cameras ----------------------------------------------------------------------------

TEST(GltfLights, EachPunctualType) {
  Gltf g;
  const double inner = 0.2, outer = 0.4;
  g.doc["extensionsUsed"] = {"KHR_lights_punctual"};
  g.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
      {{{"name", "bulb"}, {"type", "point"}, {"color", {1, 0.5, 0.25}}, {"intensity", 4}},
       {{"name", "sun"}, {"type", "directional"}, {"intensity", 2}},
       {{"name", "torch"}, {"type", "spot"}, {"spot", {{"innerConeAngle", inner}, {"outerConeAngle", outer}}}},
       {{"type", "spot"}, {"spot", {{"innerConeAngle", 0.5}, {"outerConeAngle", 0.5}}}, {"range", 10}}});
  auto lightNode = [&](int light, json extra) {
    extra["extensions"]["KHR_lights_punctual"]["light"] = light;
    return g.node(extra);
  };
  const float s = float(std::sqrt(0.5));
  lightNode(0, {{"translation", {0, 3, 0}}});
  lightNode(1, {{"rotation", {-s, 0, 0, s}}});  // -90 degrees about x: -z turns to -y, shining down
  lightNode(2, {{"translation", {1, 2, 3}}, {"rotation", {-s, 0, 0, s}}});
  lightNode(3, json::object());
  std::vector<std::string> warnings;
  ImportedModel m = load(g.write(freshDir()), ObjNormals::File, &warnings);
  ASSERT_EQ(m.lights.size(), 4u);

  const glint::Light& bulb = m.lights[0].light;
  EXPECT_EQ(m.lights[0].name, "bulb");
  EXPECT_EQ(m.lights[0].type, "point");
  EXPECT_EQ(bulb.frame, glint::LightFrame::World);
  expectVec4(bulb.position, {0, 0, 0, 1});
  expectVec(apply(bulb.transform, glm::vec3(bulb.position)), {0, 3, 0});
  expectVec4(bulb.diffuse, {4, 2, 1, 1});  // colour * intensity
  expectVec4(bulb.specular, {4, 2, 1, 1});
  expectVec4(bulb.ambient, {0, 0, 0, 1});
  expectVec(bulb.attenuation, {0, 0, 1});  // inverse square
  EXPECT_EQ(bulb.spotCutoff, 180.0f);

  const glint::Light& sun = m.lights[1].light;
  EXPECT_EQ(sun.position.w, 0.0f);
  expectVec(glm::mat3(sun.transform) * glm::vec3(sun.position), {0, 1, 0});  // towards the light: up
  expectVec4(sun.diffuse, {2, 2, 2, 1});
  expectVec(sun.attenuation, {1, 0, 0});

  const glint::Light& torch = m.lights[2].light;
  expectVec(apply(torch.transform, glm::vec3(torch.position)), {1, 2, 3});
  expectVec(glm::mat3(torch.transform) * torch.spotDirection, {0, -1, 0});
  EXPECT_NEAR(torch.spotCutoff, outer * 180.0 / kPi, 1e-4);  // 22.918 degrees
  // The exponent, by the documented formula: at the middle angle the GL falloff cos^e equals
  // glTF's ((cos - cos outer) / (cos inner - cos outer))^2.
  const double cm = std::cos((inner + outer) / 2), t = (cm - std::cos(outer)) / (std::cos(inner) - std::cos(outer));
  EXPECT_NEAR(torch.spotExponent, std::log(t * t) / std::log(cm), 1e-3);
  EXPECT_NEAR(torch.spotExponent, 23.78, 0.01);
  EXPECT_NEAR(std::pow(cm, double(torch.spotExponent)), t * t, 1e-4);

  const glint::Light& hard = m.lights[3].light;  // inner = outer: a hard edge
  EXPECT_EQ(m.lights[3].name, "light 3");
  EXPECT_EQ(hard.spotExponent, 0.0f);
  EXPECT_NEAR(hard.spotCutoff, 0.5 * 180.0 / kPi, 1e-4);
  // The range, and that a file of lights alone draws nothing (its lights are still imported).
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("range is ignored"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("no meshes: only its 4 light(s) and 0 camera(s) are imported, nothing is drawn from it"),
            std::string::npos)
      << warnings[1];
}

TEST(GltfCameras, PerspectiveAndOrthographic) {
  Gltf g;
  g.doc["cameras"] = json::array(
      {{{"name", "main"}, {"type", "perspective"}, {"perspective", {{"yfov", 0.8}, {"znear", 0.5}, {"zfar", 200}, {"aspectRatio", 1.5}}}},
       {{"type", "orthographic"}, {"orthographic", {{"xmag", 2}, {"ymag", 1.5}, {"znear", 0.1}, {"zfar", 50}}}},
       {{"type", "perspective"}, {"perspective", {{"yfov", 1.0}, {"znear", 0.25}}}}});
  const float s = float(std::sqrt(0.5));
  g.node({{"camera", 0}, {"translation", {0, 1, 10}}});
  g.node({{"camera", 1}, {"translation", {0, 5, 0}}, {"rotation", {-s, 0, 0, s}}});  // looking down
  g.node({{"camera", 2}});
  ImportedModel m = load(g.write(freshDir()));
  ASSERT_EQ(m.cameras.size(), 3u);
  EXPECT_EQ(m.cameras[0].name, "main");
  const glint::Camera& c = m.cameras[0].camera;
  EXPECT_EQ(c.projection, glint::Projection::Perspective);
  expectVec(c.eye, {0, 1, 10});
  expectVec(c.center, {0, 1, 9});
  expectVec(c.up, {0, 1, 0});
  EXPECT_NEAR(c.fovy, 0.8 * 180.0 / kPi, 1e-4);
  EXPECT_FLOAT_EQ(c.near, 0.5f);
  EXPECT_FLOAT_EQ(c.far, 200.0f);
  ASSERT_TRUE(c.aspect.has_value());
  EXPECT_FLOAT_EQ(*c.aspect, 1.5f);
  const glint::Camera& o = m.cameras[1].camera;
  EXPECT_EQ(o.projection, glint::Projection::Orthographic);
  expectVec(o.eye, {0, 5, 0});
  expectVec(o.center, {0, 4, 0});
  expectVec(o.up, {0, 0, -1});
  EXPECT_EQ(o.left, -2.0f);
  EXPECT_EQ(o.right, 2.0f);
  EXPECT_EQ(o.bottom, -1.5f);
  EXPECT_EQ(o.top, 1.5f);
  EXPECT_FLOAT_EQ(o.near, 0.1f);
  EXPECT_EQ(o.far, 50.0f);
  const glint::Camera& inf = m.cameras[2].camera;
  EXPECT_FLOAT_EQ(inf.far, 250.0f);  // no zfar (infinite): 1000 * znear
  EXPECT_FALSE(inf.aspect.has_value());  // the image's
}

// --- in a scene --------------------------------------------------------------------------------------

// A model with a material, two nodes using its mesh, a point light and a camera.
fs::path sceneModel(const fs::path& dir) {
  Gltf g;
  g.doc["materials"] = json::array({{{"name", "steel"}, {"pbrMetallicRoughness", {{"metallicFactor", 1}, {"roughnessFactor", 0.5}}}}});
  g.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"name", "lamp"}, {"type", "point"}}});
  g.doc["cameras"] = json::array({{{"name", "view"}, {"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"znear", 1}}}}});
  g.mesh(g.vec3s(kTriangle), -1, -1, 0, "tri");
  g.node({{"name", "left"}, {"mesh", 0}, {"translation", {-1, 0, 0}}});
  g.node({{"name", "right"}, {"mesh", 0}, {"translation", {1, 0, 0}}});
  g.node({{"name", "lamp node"}, {"translation", {0, 2, 0}}, {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
  g.node({{"name", "camera node"}, {"camera", 0}, {"translation", {0, 0, 4}}});
  g.scene({0, 1, 2, 3});
  return g.write(dir, "robot.gltf");
}

TEST(GltfScene, ExpandsIntoObjectsLightsAndTheCamera) {
  fs::path dir = freshDir();
  sceneModel(dir);
  glint::ImportReport report;
  glint::Scene s = glint::parseScene(R"({"lights": [{"position": [0, 0, 1, 0]}], "objects": [
      {"name": "robot", "shape": {"type": "mesh", "path": "robot.gltf"}, "transform": [{"translate": [0, 0, -10]}, {"scale": [2, 2, 2]}]},
      {"name": "gold robot", "shape": {"type": "mesh", "path": "robot.gltf"}, "material": {"diffuse": [1, 0.8, 0]}}]})",
                                     "s.json", dir, &report);
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(s.objects[0].name, "robot/left");
  EXPECT_EQ(s.objects[1].name, "robot/right");
  EXPECT_EQ(s.objects[2].name, "gold robot/left");
  EXPECT_TRUE(s.objects[0].useMeshMaterials);
  EXPECT_FALSE(s.objects[2].useMeshMaterials);  // the object's material overrides the file's
  expectVec4(s.objects[2].material.diffuse, {1, 0.8f, 0, 1});
  // The object's transform, then the node's: (1, 0, 0) -> (0, 0, 0) (left) -> (0, 0, 0) * 2 - 10 z.
  expectVec(apply(s.objects[0].worldFromObject, {1, 0, 0}), {0, 0, -10});
  expectVec(apply(s.objects[1].worldFromObject, {1, 0, 0}), {4, 0, -10});
  EXPECT_EQ(s.objects[0].mesh, s.objects[2].mesh);  // loaded once
  // The scene's light, then the model's (once per object that loads it).
  ASSERT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[1].frame, glint::LightFrame::World);
  expectVec(apply(s.lights[1].transform, glm::vec3(s.lights[1].position)), {0, 4, -10});
  expectVec(apply(s.lights[2].transform, glm::vec3(s.lights[2].position)), {0, 2, 0});
  // No camera in the scene file: the first object's model camera, placed by its transform.
  expectVec(s.camera.eye, {0, 0, -2});
  expectVec(s.camera.center, {0, 0, -4});
  EXPECT_NEAR(s.camera.fovy, 0.5 * 180.0 / kPi, 1e-4);
  EXPECT_FLOAT_EQ(s.camera.near, 1.0f);
  // What was imported, for glint info.
  ASSERT_EQ(report.files.size(), 1u);
  EXPECT_EQ(report.files[0].path, (dir / "robot.gltf").string());
  EXPECT_EQ(report.files[0].entry, "/objects/0/shape/path");
  EXPECT_EQ(report.files[0].materials, std::vector<std::string>{"steel"});
  EXPECT_EQ(report.files[0].meshes, std::vector<std::string>{"tri"});
  EXPECT_EQ(report.files[0].lights, std::vector<std::string>{"lamp (point)"});
  EXPECT_EQ(report.files[0].cameras, std::vector<std::string>{"view (perspective)"});
  EXPECT_EQ(report.camera, "camera \"view\" of " + (dir / "robot.gltf").string());
  // A camera in the scene file wins.
  glint::Scene own = glint::parseScene(R"({"camera": {"eye": [0, 0, 9]}, "objects": [{"shape": {"type": "mesh", "path": "robot.gltf"}}]})",
                                       "s.json", dir);
  expectVec(own.camera.eye, {0, 0, 9});
}

// In a scene: "gltf": {"materials": ...} and SceneLoadOptions pick the mapping; a scene with GGX is
// written sRGB-encoded unless image.encoding says otherwise.
TEST(GltfScene, GgxMaterialsAndTheirEncoding) {
  const fs::path dir = freshDir();
  sceneModel(dir);
  const std::string objects = R"("objects": [{"shape": {"type": "mesh", "path": "robot.gltf"}}])";
  const glint::Scene ggx = glint::parseScene("{" + objects + "}", "s.json", dir);
  ASSERT_FALSE(ggx.objects.empty());
  EXPECT_EQ(ggx.objects[0].mesh->materials.at(0).reflection, glint::Reflection::Ggx);
  EXPECT_EQ(ggx.image.encoding, glint::Encoding::Srgb);
  const glint::Scene linear = glint::parseScene(R"({"image": {"encoding": "linear"}, )" + objects + "}", "s.json", dir);
  EXPECT_EQ(linear.image.encoding, glint::Encoding::Linear);
  const glint::Scene legacy = glint::parseScene(R"({"gltf": {"materials": "blinn-phong"}, )" + objects + "}", "s.json", dir);
  EXPECT_FALSE(legacy.objects[0].mesh->materials.at(0).reflection.has_value());
  EXPECT_EQ(legacy.image.encoding, glint::Encoding::Linear);
  glint::SceneLoadOptions options;
  options.legacyMaterials = true;  // --legacy-materials wins over the file's "ggx"
  const glint::Scene flag = glint::parseScene(R"({"gltf": {"materials": "ggx"}, )" + objects + "}", "s.json", dir, nullptr, {}, options);
  EXPECT_FALSE(flag.objects[0].mesh->materials.at(0).reflection.has_value());
  try {
    glint::parseScene(R"({"gltf": {"materials": "pbr"}})", "s.json", dir);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_NE(std::string(e.what()).find("s.json: /gltf/materials"), std::string::npos) << e.what();
  }
}

TEST(GltfScene, UnsupportedExtensionAndErrorsNameTheEntry) {
  fs::path dir = freshDir();
  writeFile(dir / "bad.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [{\"mesh\": 3}]}");
  try {
    glint::parseScene(R"({"objects": [{"shape": {"type": "mesh", "path": "bad.gltf"}}]})", "s.json", dir);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "bad.gltf").string() +
                                         ": /nodes/0/mesh: mesh 3 refers to no mesh (0 in the file) (loaded by s.json at /objects/0/shape/path)");
  }
  try {
    glint::parseScene(R"({"objects": [{"shape": {"type": "mesh", "path": "bunny.ply"}}]})", "s.json", dir);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(std::string(e.what()), "s.json: /objects/0/shape/path: unsupported model format \".ply\" (supported: .obj, .gltf, .glb)");
  }
}

// --- errors ------------------------------------------------------------------------------------------

TEST(GltfErrors, MalformedFiles) {
  fs::path dir = freshDir();
  writeFile(dir / "a.gltf", "{\"asset\": {\"version\": \"2.0\"},\n  \"nodes\": [}");
  std::string e = errorOf(dir / "a.gltf");
  EXPECT_EQ(e.rfind((dir / "a.gltf").string() + ": line 2, column 13: invalid JSON: syntax error", 0), 0u) << e;
  writeFile(dir / "a.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"x\": 1e400}");
  e = errorOf(dir / "a.gltf");
  EXPECT_EQ(e.rfind((dir / "a.gltf").string() + ": line 1, column ", 0), 0u) << e;
  EXPECT_NE(e.find("invalid JSON: number overflow"), std::string::npos) << e;
  // Too deep or too big for tinygltf's stack and memory, refused before it parses.
  writeFile(dir / "deep.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"extras\": " + std::string(200, '[') + std::string(200, ']') + "}");
  EXPECT_EQ(errorOf(dir / "deep.gltf"), (dir / "deep.gltf").string() + ": malformed glTF: the JSON nests deeper than 128 levels");
  std::string many = "{\"asset\": {\"version\": \"2.0\"}, \"extras\": [0";
  for (int i = 0; i < (1 << 22); ++i) many += ",0";
  writeFile(dir / "big.gltf", many + "]}");
  EXPECT_EQ(errorOf(dir / "big.gltf"),
            (dir / "big.gltf").string() + ": malformed glTF: the JSON has more than 4194304 values, the limit for a glTF file");
  writeFile(dir / "b.gltf", "{\"meshes\": []}");
  e = errorOf(dir / "b.gltf");
  EXPECT_EQ(e.rfind((dir / "b.gltf").string() + ": malformed glTF", 0), 0u) << e;
  writeFile(dir / "c.glb", "glTF\x02\0\0\0garbage");
  e = errorOf(dir / "c.glb");
  EXPECT_EQ(e.rfind((dir / "c.glb").string() + ": malformed glTF", 0), 0u) << e;
  EXPECT_EQ(errorOf(dir / "none.gltf"), (dir / "none.gltf").string() + ": no such file");
  EXPECT_EQ(errorOf(dir), dir.string() + ": is a directory, not a model file");
}

// Each broken reference or value: the file and the JSON path of the problem.
TEST(GltfErrors, BadReferencesAndValues) {
  struct Case {
    const char* what;
    std::function<void(Gltf&)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"index out of range", [](Gltf& g) { g.doc["meshes"][0]["primitives"][0]["indices"] = g.indices16({0, 1, 5}); },
       "/meshes/0/primitives/0/indices: index 5 (element 2) refers to no vertex (3 in the primitive)"},
      {"accessor past its view", [](Gltf& g) { g.doc["accessors"][0]["count"] = 4; },
       "/accessors/0: its 4 elements do not fit in buffer view 0 (36 bytes)"},
      {"view past its buffer", [](Gltf& g) { g.doc["bufferViews"][0]["byteLength"] = 400; },
       "/bufferViews/0: bytes 0 to 400 lie outside buffer 0 (36 bytes)"},
      {"missing POSITION", [](Gltf& g) { g.doc["meshes"][0]["primitives"][0]["attributes"] = {{"NORMAL", 0}}; },
       "/meshes/0/primitives/0/attributes: missing: POSITION"},
      {"POSITION not float", [](Gltf& g) { g.doc["accessors"][0]["componentType"] = 5123; },
       "/accessors/0: the accessor for POSITION (VEC3 of FLOAT) has the wrong type or component type"},
      {"sparse", [](Gltf& g) {
         g.doc["accessors"][0]["sparse"] = {{"count", 1}, {"indices", {{"bufferView", 0}, {"componentType", 5125}}}, {"values", {{"bufferView", 0}}}};
       }, "/accessors/0/sparse: sparse accessors are not supported"},
      {"bad node mesh", [](Gltf& g) { g.doc["nodes"][0]["mesh"] = 7; }, "/nodes/0/mesh: mesh 7 refers to no mesh (1 in the file)"},
      {"cycle", [](Gltf& g) { g.doc["nodes"][0]["children"] = {0}; },
       "/nodes/0/children: node 0 is reached twice (the node hierarchy must be a set of disjoint trees)"},
      {"bad child", [](Gltf& g) { g.doc["nodes"][0]["children"] = {9}; }, "/nodes/0/children: child 9 refers to no node (1 in the file)"},
      {"zero quaternion", [](Gltf& g) { g.doc["nodes"][0]["rotation"] = {0, 0, 0, 0}; }, "/nodes/0/rotation: the rotation quaternion must not be zero"},
      {"absurd translation", [](Gltf& g) { g.doc["nodes"][0]["translation"] = {0, 1e30, 0}; },
       "/nodes/0/translation/1: 1e+30 is out of range (numbers in a model are at most 1e18 in magnitude)"},
      {"bad default scene", [](Gltf& g) { g.doc["scene"] = 2; }, "/scene: scene 2 refers to no scene (1 in the file)"},
      {"base colour out of range", [](Gltf& g) {
         g.doc["materials"] = json::array({{{"pbrMetallicRoughness", {{"baseColorFactor", {1, 2, 0, 1}}}}}});
         g.doc["meshes"][0]["primitives"][0]["material"] = 0;
       }, "/materials/0/pbrMetallicRoughness/baseColorFactor/1: 2 is outside [0, 1]"},
      {"texture index", [](Gltf& g) { withMaterial(g, {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 3}}}}}}); },
       "/materials/0/pbrMetallicRoughness/baseColorTexture/index: texture 3 refers to no texture (0 in the file)"},
      {"texCoord", [](Gltf& g) {
         g.doc["images"] = json::array({{{"uri", "n.png"}}});
         g.doc["textures"] = json::array({{{"source", 0}}});
         withMaterial(g, {{"normalTexture", {{"index", 0}, {"texCoord", -1}}}});
       }, "/materials/0/normalTexture/texCoord: -1 must not be negative"},
      {"texture source", [](Gltf& g) {
         g.doc["textures"] = json::array({{{"source", 4}}});
         withMaterial(g, {{"emissiveTexture", {{"index", 0}}}});
       }, "/textures/0/source: image 4 refers to no image (0 in the file)"},
      {"image view past its buffer", [](Gltf& g) {
         g.doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 400}});
         g.doc["images"] = json::array({{{"bufferView", 1}, {"mimeType", "image/png"}}});
         g.doc["textures"] = json::array({{{"source", 0}}});
         withMaterial(g, {{"occlusionTexture", {{"index", 0}}}});
       }, "/bufferViews/1: bytes 0 to 400 lie outside buffer 0 (36 bytes)"},
      {"occlusion strength", [](Gltf& g) { withMaterial(g, {{"occlusionTexture", {{"index", -1}, {"strength", 1.5}}}}); },
       "/materials/0/occlusionTexture/strength: 1.5 is outside [0, 1]"},
      {"normal scale", [](Gltf& g) { withMaterial(g, {{"normalTexture", {{"index", -1}, {"scale", 1e30}}}}); },
       "/materials/0/normalTexture/scale: 1e+30 is out of range (numbers in a model are at most 1e18 in magnitude)"},
      {"transmission factor", [](Gltf& g) {
         withMaterial(g, {{"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 2}}}}}});
       }, "/materials/0/extensions/KHR_materials_transmission/transmissionFactor: 2 is outside [0, 1]"},
      {"bad material", [](Gltf& g) { g.doc["meshes"][0]["primitives"][0]["material"] = 3; },
       "/meshes/0/primitives/0/material: material 3 refers to no material (0 in the file)"},
      {"required extension", [](Gltf& g) { g.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"}; },
       "/extensionsRequired: requires the extension KHR_draco_mesh_compression, which glint does not support (its meshes "
       "are Draco-compressed: export or convert the file without mesh compression)"},
      {"bad light", [](Gltf& g) {
         g.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"type", "area"}}});
         g.doc["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 0;
       }, "/extensions/KHR_lights_punctual/lights/0/type: \"area\" is not one of \"point\", \"spot\", \"directional\""},
      {"light index", [](Gltf& g) { g.doc["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 2; },
       "/nodes/0/extensions/KHR_lights_punctual/light: light 2 refers to no light (0 in the file)"},
      {"spot cone", [](Gltf& g) {
         g.doc["extensions"]["KHR_lights_punctual"]["lights"] =
             json::array({{{"type", "spot"}, {"spot", {{"innerConeAngle", 0.6}, {"outerConeAngle", 0.5}}}}});
         g.doc["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 0;
       }, "/extensions/KHR_lights_punctual/lights/0/spot/innerConeAngle: 0.6 must be in [0, outerConeAngle (0.5)]"},
      {"negative intensity", [](Gltf& g) {
         g.doc["extensions"]["KHR_lights_punctual"]["lights"] = json::array({{{"type", "point"}, {"intensity", -1}}});
         g.doc["nodes"][0]["extensions"]["KHR_lights_punctual"]["light"] = 0;
       }, "/extensions/KHR_lights_punctual/lights/0/intensity: -1 must not be negative"},
      {"camera zfar", [](Gltf& g) {
         g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 1}, {"znear", 2}, {"zfar", 1}}}}});
         g.doc["nodes"][0]["camera"] = 0;
       }, "/cameras/0/perspective/zfar: 1 must be greater than znear (2)"},
      {"camera yfov", [](Gltf& g) {
         g.doc["cameras"] = json::array({{{"type", "perspective"}, {"perspective", {{"yfov", 4}, {"znear", 1}}}}});
         g.doc["nodes"][0]["camera"] = 0;
       }, "/cameras/0/perspective/yfov: 4 must be in (0, pi) radians"},
      {"ortho xmag", [](Gltf& g) {
         g.doc["cameras"] = json::array({{{"type", "orthographic"}, {"orthographic", {{"xmag", 0}, {"ymag", 1}, {"znear", 0}, {"zfar", 1}}}}});
         g.doc["nodes"][0]["camera"] = 0;
       }, "/cameras/0/orthographic/xmag: must not be zero"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    Gltf g;
    g.mesh(g.vec3s(kTriangle));
    g.scene({g.node({{"mesh", 0}})});
    c.edit(g);
    fs::path p = g.write(freshDir());
    EXPECT_EQ(errorOf(p), p.string() + ": " + c.message);
  }
}

TEST(GltfErrors, NonFinitePositionInTheBuffer) {
  Gltf g;
  g.mesh(g.vec3s({{0, 0, 0}, {1, std::nanf(""), 0}, {0, 1, 0}}));
  g.node({{"mesh", 0}});
  fs::path p = g.write(freshDir());
  EXPECT_EQ(errorOf(p), p.string() + ": /meshes/0/primitives/0/attributes/POSITION: element 1 is not a finite number within 1e18");
  Gltf h;
  h.mesh(h.vec3s(kTriangle), h.vec3s({{0, 0, 1}, {0, 0, INFINITY}, {0, 0, 1}}));
  h.node({{"mesh", 0}});
  p = h.write(freshDir());
  EXPECT_EQ(errorOf(p), p.string() + ": /meshes/0/primitives/0/attributes/NORMAL: element 1 is not a finite number within 1e18");
}

TEST(GltfErrors, TooManyTrianglesFailBeforeBuilding) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  fs::path p = g.write(freshDir());
  ModelOptions o;
  o.maxTriangles = 0;
  try {
    glint::loadGltf(p, o);
    ADD_FAILURE() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(std::string(e.what()), p.string() + ": the model has 1 triangles, more than the limit of 0 for it here");
  }
}

}  // namespace

namespace {

// Hardening: buffer URIs stay inside the model's directory tree (after ".." and symbolic links)
// unless the scene's mesh shape gives "confine_uris": false.
TEST(GltfHardening, UrisStayInsideTheModelsDirectory) {
  fs::path dir = freshDir();
  fs::create_directories(dir / "models");
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  writeFile(dir / "outside.bin", std::string(g.bin.begin(), g.bin.end()));
  fs::create_symlink(dir / "outside.bin", dir / "models" / "link.bin");
  json d = g.doc;
  d["buffers"] = json::array({{{"byteLength", g.bin.size()}, {"uri", "../outside.bin"}}});
  writeFile(dir / "models" / "up.gltf", d.dump());
  d["buffers"][0]["uri"] = "link.bin";
  writeFile(dir / "models" / "link.gltf", d.dump());
  for (const char* name : {"up.gltf", "link.gltf"}) {
    const std::string e = errorOf(dir / "models" / name);
    EXPECT_EQ(e, (dir / "models" / name).string() + ": the URI \"" + (name[0] == 'u' ? "../outside.bin" : "link.bin") +
                     "\" leads outside the model's directory (give the mesh shape \"confine_uris\": false to allow it)");
    glint::Scene s = glint::parseScene(std::string(R"({"objects": [{"shape": {"type": "mesh", "path": "models/)") + name +
                                           R"(", "confine_uris": false}}]})",
                                       "s.json", dir);
    ASSERT_EQ(s.objects.size(), 1u) << name;
    EXPECT_EQ(s.objects[0].mesh->triangleCount(), 1u);
  }
  // Inside the tree, through "..", is fine.
  fs::create_directories(dir / "models" / "sub");
  writeFile(dir / "models" / "in.bin", std::string(g.bin.begin(), g.bin.end()));
  d["buffers"][0]["uri"] = "../in.bin";
  writeFile(dir / "models" / "sub" / "in.gltf", d.dump());
  EXPECT_EQ(errorOf(dir / "models" / "sub" / "in.gltf").rfind("the URI", 0), std::string::npos);
}

// Hardening class 6: the vertex limit counts every node that draws a mesh: one accessor of
// 16,777,216 zero vertices (no buffer view, 940 bytes of file) drawn by 8 nodes is refused before
// anything is built (it took 5.1 GB).
TEST(GltfHardening, VertexLimitCountsEveryInstance) {
  fs::path dir = freshDir();
  Gltf g;
  g.doc["accessors"].push_back({{"componentType", 5126}, {"count", 16777216}, {"type", "VEC3"}});
  g.mesh(0);
  std::vector<int> roots;
  for (int i = 0; i < 8; ++i) roots.push_back(g.node({{"mesh", 0}}));
  g.scene(roots);
  const fs::path p = g.write(dir);
  EXPECT_EQ(errorOf(p), p.string() + ": the model's nodes draw 134217728 vertices, more than the limit of 30000000");
}

// A node hierarchy that is a cycle, in a file without scenes, is an error (not an empty model).
TEST(GltfHardening, CycleWithoutScenesIsAnError) {
  fs::path dir = freshDir();
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}, {"children", {1}}});
  g.node({{"children", {0}}});
  const fs::path p = g.write(dir);
  EXPECT_EQ(errorOf(p), p.string() + ": /nodes/0/children: node 0 is in a cycle of children (the node hierarchy must be a set of disjoint trees)");
}

}  // namespace

namespace {

// A file that brings nothing is an error naming it, like an OBJ without faces: no meshes at all, or
// meshes that no node of the scene holds (and no light or camera either).
TEST(GltfErrors, NoNodeWithAMesh) {
  const fs::path dir = freshDir();
  Gltf empty;
  empty.scene({empty.node({{"name", "lonely"}})});
  const fs::path a = empty.write(dir, "empty.gltf");
  EXPECT_EQ(errorOf(a), a.string() + ": contains no meshes");

  Gltf unused;
  unused.mesh(unused.vec3s(kTriangle));
  unused.scene({unused.node({{"name", "empty"}})});
  const fs::path b = unused.write(dir, "unused.gltf");
  EXPECT_EQ(errorOf(b), b.string() + ": no node of its scene holds a mesh (nothing to draw)");
}

}  // namespace

// --- Texture coordinates and the base colour texture ----------------------------------------------

namespace {

using glint::TextureFilter;
using glint::TextureWrap;

// A 2 x 2 PNG as it is viewed: top row red, green; bottom row blue, white.
std::vector<unsigned char> quadPng() {
  glint::Image img(2, 2);
  const std::uint8_t px[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 255}};
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) img.pixel(i % 2, i / 2)[c] = px[i][c];
  return glint::encodePng(img, "quad.png");
}

std::array<int, 4> texel0(const glint::TextureImage& image, int i, int j) {
  const glint::TextureLevel& l = image.levels.at(0);
  const std::uint8_t* p = &l.rgba[(std::size_t(j) * std::size_t(l.width) + std::size_t(i)) * 4];
  return {p[0], p[1], p[2], p[3]};
}

// One triangle whose primitive has `attributes` added (name -> accessor) and material 0.
Gltf texturedTriangle(const std::vector<std::pair<std::string, int>>& extra = {}) {
  Gltf g;
  const int pos = g.vec3s(kTriangle);
  g.mesh(pos);
  for (const auto& [name, acc] : extra) g.doc["meshes"][0]["primitives"][0]["attributes"][name] = acc;
  g.node({{"mesh", 0}});
  return g;
}
int uvs(Gltf& g, const std::vector<glm::vec2>& v) { return g.accessor(g.view(v.data(), v.size() * 8), 5126, v.size(), "VEC2"); }

// Images in the document: the quad as a data URI.
void withQuadImage(Gltf& g) {
  g.doc["images"] = json::array({{{"uri", "data:image/png;base64," + base64(quadPng())}}});
  g.doc["textures"] = json::array({{{"source", 0}}});
}

const Mesh& meshOf(const ImportedModel& m) { return *m.objects.at(0).mesh; }

TEST(GltfTexcoords, Texcoord0IsUAndOneMinusV) {
  // glTF's v runs down the image, glint's t up: (u, v) -> (u, 1 - v).
  Gltf g;
  const int pos = g.vec3s(kTriangle);
  const int tc = uvs(g, {{0, 0}, {1, 0}, {0.25f, 0.5f}});
  g.mesh(pos);
  g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = tc;
  g.node({{"mesh", 0}});
  const ImportedModel m = load(g.write(freshDir()));
  const Mesh& mesh = meshOf(m);
  ASSERT_TRUE(mesh.hasTexcoords());
  EXPECT_EQ(mesh.texcoords[mesh.indices[0]], glm::vec2(0, 1));
  EXPECT_EQ(mesh.texcoords[mesh.indices[1]], glm::vec2(1, 1));
  EXPECT_EQ(mesh.texcoords[mesh.indices[2]], glm::vec2(0.25f, 0.5f));
  // Without TEXCOORD_0: none.
  Gltf plain;
  plain.mesh(plain.vec3s(kTriangle));
  plain.node({{"mesh", 0}});
  EXPECT_TRUE(meshOf(load(plain.write(freshDir(), "plain.gltf"))).texcoords.empty());
}

TEST(GltfTexcoords, NormalizedUnsignedByteAndShort) {
  // Unsigned byte (255, 0), (51, 102), (0, 255): (1, 0), (0.2, 0.4), (0, 1) -> t = 1 - v.
  Gltf g;
  const int pos = g.vec3s(kTriangle);
  const std::uint8_t b[6] = {255, 0, 51, 102, 0, 255};
  const int tb = g.accessor(g.view(b, 6), 5121, 3, "VEC2");
  g.doc["accessors"][tb]["normalized"] = true;
  g.mesh(pos);
  g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = tb;
  g.node({{"mesh", 0}});
  const fs::path dir = freshDir();
  Mesh m = meshOf(load(g.write(dir)));
  EXPECT_EQ(m.texcoords[m.indices[0]], glm::vec2(1.0f, 1.0f));
  EXPECT_NEAR(m.texcoords[m.indices[1]].x, 0.2f, 1e-7f);
  EXPECT_NEAR(m.texcoords[m.indices[1]].y, 0.6f, 1e-7f);
  EXPECT_EQ(m.texcoords[m.indices[2]], glm::vec2(0.0f, 0.0f));
  // Unsigned short (65535, 32768): u = 1, v = 32768 / 65535 = 0.5000076, t = 0.4999924.
  const std::uint16_t h[6] = {65535, 32768, 0, 0, 0, 0};
  const int th = g.accessor(g.view(h, 12), 5123, 3, "VEC2");
  g.doc["accessors"][th]["normalized"] = true;
  g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = th;
  m = meshOf(load(g.write(dir, "short.gltf")));
  EXPECT_EQ(m.texcoords[m.indices[0]].x, 1.0f);
  EXPECT_NEAR(m.texcoords[m.indices[0]].y, 1.0 - 32768.0 / 65535.0, 1e-7);
  // Integers that are not normalized are refused, naming the accessor.
  g.doc["accessors"][th]["normalized"] = false;
  EXPECT_EQ(errorOf(g.write(dir, "raw.gltf")), (dir / "raw.gltf").string() + ": /accessors/" + std::to_string(th) +
                                                   "/normalized: integer texture coordinates must be normalized "
                                                   "(KHR_mesh_quantization is not supported)");
  // A count that differs from POSITION's.
  g.doc["accessors"][th]["normalized"] = true;
  g.doc["accessors"][th]["count"] = 2;
  EXPECT_NE(errorOf(g.write(dir, "count.gltf")).find("/meshes/0/primitives/0/attributes/TEXCOORD_0: 2 texture coordinates for 3 positions"),
            std::string::npos);
}

TEST(GltfTexcoords, KhrTextureTransformOfTheBaseColourTexture) {
  // The README's example: offset (0, 1), rotation pi/2, scale (0.5, 0.5) (the lower left quadrant,
  // turned): u' = cos r su + sin r sv + 0 = 0.5 v, v' = -sin r su + cos r sv + 1 = 1 - 0.5 u, so
  // (0, 0) -> (0, 1), (1, 0) -> (0, 0.5), (0, 1) -> (0.5, 1); and t = 1 - v': (0, 0), (0, 0.5), (0.5, 0).
  Gltf g;
  const int pos = g.vec3s(kTriangle);
  const int tc0 = uvs(g, {{9, 9}, {9, 9}, {9, 9}});  // not the set the texture reads
  const int tc1 = uvs(g, {{0, 0}, {1, 0}, {0, 1}});
  g.mesh(pos);
  g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = tc0;
  g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = tc1;
  g.node({{"mesh", 0}});
  withQuadImage(g);
  json transform = {{"offset", {0, 1}}, {"rotation", kPi / 2}, {"scale", {0.5, 0.5}}, {"texCoord", 1}};
  withMaterial(g, {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"extensions", {{"KHR_texture_transform", transform}}}}}}}});
  g.doc["extensionsRequired"] = {"KHR_texture_transform"};  // supported
  const fs::path dir = freshDir();
  Mesh m = meshOf(load(g.write(dir)));
  auto near = [](glm::vec2 got, glm::vec2 want) {
    EXPECT_NEAR(got.x, want.x, 1e-6f);
    EXPECT_NEAR(got.y, want.y, 1e-6f);
  };
  near(m.texcoords[m.indices[0]], {0.0f, 0.0f});
  near(m.texcoords[m.indices[1]], {0.0f, 0.5f});
  near(m.texcoords[m.indices[2]], {0.5f, 0.0f});
  // Offset (0.5, 0.25), rotation pi/2, scale (2, 3) on TEXCOORD_1 again, via the textureInfo's own
  // texCoord: (1, 0) -> S (2, 0) -> R (0, -2) -> (0.5, -1.75), t = 2.75; (0, 1) -> S (0, 3) -> R (3, 0)
  // -> (3.5, 0.25), t = 0.75.
  transform = {{"offset", {0.5, 0.25}}, {"rotation", kPi / 2}, {"scale", {2, 3}}};
  g.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {
      {"index", 0}, {"texCoord", 1}, {"extensions", {{"KHR_texture_transform", transform}}}};
  m = meshOf(load(g.write(dir, "b.gltf")));
  near(m.texcoords[m.indices[0]], {0.5f, 0.75f});
  near(m.texcoords[m.indices[1]], {0.5f, 2.75f});
  near(m.texcoords[m.indices[2]], {3.5f, 0.75f});
  // Without the extension, TEXCOORD_0 as it is: (9, 9) -> (9, -8).
  g.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
  m = meshOf(load(g.write(dir, "c.gltf")));
  EXPECT_EQ(m.texcoords[m.indices[0]], glm::vec2(9.0f, -8.0f));
  // A bad value names its path.
  g.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {
      {"index", 0}, {"extensions", {{"KHR_texture_transform", {{"scale", {1}}}}}}};
  EXPECT_NE(errorOf(g.write(dir, "d.gltf"))
                .find("/materials/0/pbrMetallicRoughness/baseColorTexture/extensions/KHR_texture_transform/scale: expected 2 numbers"),
            std::string::npos);
}

// GGX (the default) lights in linear light: the base colour texels are decoded from sRGB once
// (alpha kept), as GL decodes an SRGB8_ALPHA8 texture; the Blinn-Phong mapping keeps them.
TEST(GltfTexture, GgxDecodesTheBaseColourFromSrgb) {
  fs::path dir = freshDir();
  glint::Image png(2, 1);
  const std::uint8_t texels[8] = {128, 188, 0, 255, 255, 128, 64, 200};
  std::copy(texels, texels + 8, png.rgba.begin());
  glint::writePng(dir / "base.png", png);
  Gltf g = texturedTriangle();
  g.doc["images"] = json::array({{{"uri", "base.png"}}});
  g.doc["textures"] = json::array({{{"source", 0}}});
  withMaterial(g, {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}, {"alphaMode", "BLEND"}});
  const fs::path file = g.write(dir);
  const Material ggx = meshOf(load(file)).materials.at(0);
  ASSERT_TRUE(ggx.texture.has_value());
  EXPECT_EQ(ggx.texture->image->name, (dir / "base.png").string() + " (linear)");
  // sRGB 128, 188, 0, 255, 64 -> linear 0.215861, 0.502886, 0, 1, 0.051269 -> 55, 128, 0, 255, 13.
  EXPECT_EQ(texel0(*ggx.texture->image, 0, 0), (std::array<int, 4>{55, 128, 0, 255}));
  EXPECT_EQ(texel0(*ggx.texture->image, 1, 0), (std::array<int, 4>{255, 55, 13, 200}));
  const Material legacy = meshOf(loadLegacy(file)).materials.at(0);
  EXPECT_EQ(texel0(*legacy.texture->image, 0, 0), (std::array<int, 4>{128, 188, 0, 255}));
  EXPECT_EQ(texel0(*legacy.texture->image, 1, 0), (std::array<int, 4>{255, 128, 64, 200}));
}

TEST(GltfTexture, BaseColourTextureWithItsSampler) {
  Gltf g = texturedTriangle();
  withQuadImage(g);
  withMaterial(g, {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  const fs::path dir = freshDir();
  // No sampler: LINEAR_MIPMAP_LINEAR, LINEAR, REPEAT; env modulate.
  Material mat = meshOf(loadLegacy(g.write(dir))).materials.at(0);
  ASSERT_TRUE(mat.texture.has_value());
  EXPECT_EQ(mat.texture->env, glint::TextureEnv::Modulate);
  EXPECT_EQ(mat.texture->minFilter, TextureFilter::LinearMipmapLinear);
  EXPECT_EQ(mat.texture->magFilter, TextureFilter::Linear);
  EXPECT_EQ(mat.texture->wrapS, TextureWrap::Repeat);
  EXPECT_EQ(mat.texture->wrapT, TextureWrap::Repeat);
  // The data URI's image: named FILE#images/0, row 0 the picture's bottom (blue, white).
  EXPECT_EQ(mat.texture->image->name, (dir / "model.gltf").string() + "#images/0");
  EXPECT_EQ(texel0(*mat.texture->image, 0, 0), (std::array<int, 4>{0, 0, 255, 255}));
  EXPECT_EQ(texel0(*mat.texture->image, 1, 1), (std::array<int, 4>{0, 255, 0, 255}));
  // A sampler with every field: NEAREST, NEAREST_MIPMAP_NEAREST, CLAMP_TO_EDGE, MIRRORED_REPEAT.
  g.doc["samplers"] = json::array({{{"magFilter", 9728}, {"minFilter", 9984}, {"wrapS", 33071}, {"wrapT", 33648}}});
  g.doc["textures"][0]["sampler"] = 0;
  mat = meshOf(loadLegacy(g.write(dir, "s.gltf"))).materials.at(0);
  EXPECT_EQ(mat.texture->magFilter, TextureFilter::Nearest);
  EXPECT_EQ(mat.texture->minFilter, TextureFilter::NearestMipmapNearest);
  EXPECT_EQ(mat.texture->wrapS, TextureWrap::ClampToEdge);
  EXPECT_EQ(mat.texture->wrapT, TextureWrap::MirroredRepeat);
  const std::pair<int, TextureFilter> mins[] = {{9729, TextureFilter::Linear},
                                                {9985, TextureFilter::LinearMipmapNearest},
                                                {9986, TextureFilter::NearestMipmapLinear},
                                                {9987, TextureFilter::LinearMipmapLinear}};
  for (const auto& [gl, filter] : mins) {
    g.doc["samplers"][0] = {{"minFilter", gl}, {"magFilter", 9729}};
    mat = meshOf(loadLegacy(g.write(dir, "f.gltf"))).materials.at(0);
    EXPECT_EQ(mat.texture->minFilter, filter) << gl;
    EXPECT_EQ(mat.texture->magFilter, TextureFilter::Linear);
    EXPECT_EQ(mat.texture->wrapS, TextureWrap::Repeat);  // glTF's default wraps
  }
  // Values GL does not have for the field name it.
  g.doc["samplers"][0] = {{"magFilter", 9984}};
  EXPECT_EQ(errorOf(g.write(dir, "e.gltf")), (dir / "e.gltf").string() + ": /samplers/0/magFilter: 9984 is not 9728 (NEAREST) or 9729 (LINEAR)");
  g.doc["samplers"][0] = {{"wrapT", 10}};
  EXPECT_EQ(errorOf(g.write(dir, "e.gltf")),
            (dir / "e.gltf").string() + ": /samplers/0/wrapT: 10 is not 10497 (REPEAT), 33071 (CLAMP_TO_EDGE) or 33648 (MIRRORED_REPEAT)");
  g.doc["textures"][0]["sampler"] = 3;
  EXPECT_EQ(errorOf(g.write(dir, "e.gltf")), (dir / "e.gltf").string() + ": /textures/0/sampler: sampler 3 refers to no sampler (1 in the file)");
}

TEST(GltfTexture, ImagesFromAGlbBufferViewAndFilesDecodedOncePerImage) {
  // Image 0 in the .glb's buffer, image 1 a file beside it; materials 0 and 1 both use image 0
  // (through two textures), material 2 image 1.
  const fs::path dir = freshDir();
  const std::vector<unsigned char> quad = quadPng();
  writeFile(dir / "quad.png", std::string(quad.begin(), quad.end()));
  Gltf g;
  const int pos = g.vec3s(kTriangle);
  const std::vector<unsigned char> png = quadPng();
  const int view = g.view(png.data(), png.size());
  json prims = json::array();
  for (int mat = 0; mat < 3; ++mat) prims.push_back({{"attributes", {{"POSITION", pos}}}, {"material", mat}});
  g.doc["meshes"] = json::array({{{"primitives", prims}}});
  g.node({{"mesh", 0}});
  g.doc["images"] = json::array({{{"bufferView", view}, {"mimeType", "image/png"}}, {{"uri", "quad.png"}}});
  g.doc["textures"] = json::array({{{"source", 0}}, {{"source", 0}}, {{"source", 1}}});
  for (int t = 0; t < 3; ++t) g.doc["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", t}}}}}});
  const std::vector<unsigned char> glb = g.glb();
  writeFile(dir / "m.glb", std::string(glb.begin(), glb.end()));
  const ImportedModel m = loadLegacy(dir / "m.glb");
  const Mesh& mesh = meshOf(m);
  ASSERT_EQ(mesh.materials.size(), 3u);
  const auto& a = mesh.materials[0].texture->image;
  EXPECT_EQ(a, mesh.materials[1].texture->image);
  EXPECT_EQ(a->name, (dir / "m.glb").string() + "#images/0");
  EXPECT_EQ(texel0(*a, 1, 0), (std::array<int, 4>{255, 255, 255, 255}));
  const auto& file = mesh.materials[2].texture->image;
  EXPECT_EQ(file->name, (dir / "quad.png").string());
  EXPECT_EQ(texel0(*file, 0, 1), (std::array<int, 4>{255, 0, 0, 255}));
}

TEST(GltfTexture, ImageFileErrorsAndConfinement) {
  const fs::path dir = freshDir();
  fs::create_directories(dir / "models");
  const std::vector<unsigned char> quad = quadPng();
  writeFile(dir / "quad.png", std::string(quad.begin(), quad.end()));
  Gltf g = texturedTriangle();
  g.doc["images"] = json::array({{{"uri", "../quad.png"}}});
  g.doc["textures"] = json::array({{{"source", 0}}});
  withMaterial(g, {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}});
  const fs::path p = g.write(dir / "models", "up.gltf");
  EXPECT_EQ(errorOf(p), p.string() + ": /images/0/uri: the URI \"../quad.png\" leads outside the model's directory "
                                     "(give the mesh shape \"confine_uris\": false to allow it)");
  ModelOptions open;
  std::vector<std::string> sink;
  open.warnings = &sink;
  open.confineUris = false;
  open.legacyMaterials = true;  // the file's texels, not GGX's decoded copy
  const ImportedModel m = glint::loadGltf(p, open);
  EXPECT_EQ(meshOf(m).materials.at(0).texture->image->name, (dir / "quad.png").string());
  // A missing file, and one that is no image, name the glTF file, the URI and the path tried.
  g.doc["images"][0]["uri"] = "missing.png";
  const fs::path q = g.write(dir / "models", "missing.gltf");
  EXPECT_EQ(errorOf(q).find(q.string() + ": /images/0/uri: \"missing.png\" (" + (dir / "models" / "missing.png").string() + "): no such file"),
            0u)
      << errorOf(q);
  writeFile(dir / "models" / "bad.png", "no image");
  g.doc["images"][0]["uri"] = "bad.png";
  const fs::path r = g.write(dir / "models", "bad.gltf");
  EXPECT_EQ(errorOf(r).find(r.string() + ": /images/0/uri: \"bad.png\" (" + (dir / "models" / "bad.png").string() +
                            "): cannot decode the texture image: "),
            0u)
      << errorOf(r);
  // An embedded image that is no image: named FILE#images/0.
  g.doc["images"][0] = {{"uri", "data:image/png;base64," + base64({1, 2, 3, 4})}};
  const fs::path e = g.write(dir / "models", "embedded.gltf");
  EXPECT_EQ(errorOf(e).find(e.string() + "#images/0: cannot decode the texture image: "), 0u) << errorOf(e);
}


// --- extensions ----------------------------------------------------------------------------------

TEST(GltfExtensions, RequiredDracoIsNamedBeforeItsBuffersFailToLoad) {
  // A Draco primitive's accessors have no bufferView of their own: read plainly, the file is broken.
  for (bool binary : {false, true}) {
    Gltf g;
    g.mesh(g.vec3s(kTriangle));
    g.node({{"mesh", 0}});
    g.doc["accessors"][0].erase("bufferView");
    g.doc["accessors"][0]["bufferView"] = 9;
    g.doc["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    g.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"};
    const fs::path dir = freshDir();
    fs::path p = dir / "draco.gltf";
    if (binary) {
      p = dir / "draco.glb";
      const std::vector<unsigned char> b = g.glb();
      writeFile(p, std::string(b.begin(), b.end()));
    } else {
      g.write(dir, "draco.gltf");
    }
    const std::string e = errorOf(p);
    EXPECT_EQ(e.find(p.string() + ": /extensionsRequired: requires the extension KHR_draco_mesh_compression, which glint "
                                  "does not support (its meshes are Draco-compressed"),
              0u)
        << e;
  }
  // Several are listed together.
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  g.doc["extensionsRequired"] = {"KHR_lights_punctual", "EXT_meshopt_compression", "KHR_materials_volume"};
  const fs::path p = g.write(freshDir());
  EXPECT_NE(errorOf(p).find("requires the extensions EXT_meshopt_compression, KHR_materials_volume, which glint does not support"),
            std::string::npos)
      << errorOf(p);
}

TEST(GltfExtensions, UsedButIgnoredGivesOneWarningEach) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  g.doc["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_texture_transform", "KHR_materials_unlit", "KHR_materials_clearcoat",
                             "EXT_lights_image_based"};
  std::vector<std::string> warnings;
  const fs::path p = g.write(freshDir());
  const ImportedModel m = load(p, ObjNormals::File, &warnings);
  EXPECT_EQ(m.extensionsHonoured, (std::vector<std::string>{"KHR_texture_transform", "KHR_materials_unlit"}));
  EXPECT_EQ(m.extensionsIgnored, (std::vector<std::string>{"KHR_materials_clearcoat", "EXT_lights_image_based"}));
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], p.string() + ": uses the extension KHR_materials_clearcoat, which glint ignores (it is drawn without it)");
  EXPECT_EQ(warnings[1], p.string() + ": uses the extension EXT_lights_image_based, which glint ignores (it is drawn without it)");
}

TEST(GltfExtensions, UnlitMaterialEmitsItsBaseColourAndReflectsNothing) {
  Gltf g;
  g.mesh(g.vec3s(kTriangle));
  g.node({{"mesh", 0}});
  withMaterial(g, {{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.4, 0.2, 0.5}}}},
                   {"alphaMode", "BLEND"},
                   {"extensions", {{"KHR_materials_unlit", json::object()}}}});
  g.doc["extensionsUsed"] = {"KHR_materials_unlit"};
  g.doc["extensionsRequired"] = {"KHR_materials_unlit"};
  std::vector<std::string> warnings;
  const Material m = load(g.write(freshDir()), ObjNormals::File, &warnings).objects.at(0).mesh->materials.at(0);
  EXPECT_TRUE(warnings.empty());
  expectVec4(m.emission, {0.8f, 0.4f, 0.2f, 1.0f});
  expectVec4(m.diffuse, {0.0f, 0.0f, 0.0f, 0.5f});  // the lit alpha stays the base colour's (BLEND)
  expectVec4(m.ambient, {0.0f, 0.0f, 0.0f, 1.0f});
  expectVec4(m.specular, {0.0f, 0.0f, 0.0f, 1.0f});
  // OPAQUE (the default) ignores alpha, unlit or not.
  g.doc["materials"][0].erase("alphaMode");
  expectVec4(load(g.write(freshDir())).objects.at(0).mesh->materials.at(0).diffuse, {0.0f, 0.0f, 0.0f, 1.0f});
}

}  // namespace
