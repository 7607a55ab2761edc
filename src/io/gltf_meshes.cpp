// The glTF meshes: accessors checked to lie within their buffer views and buffers, the triangle
// primitives of each mesh, and one glint mesh per glTF mesh the scene uses.
#include "io/gltf_reader.h"

#include <map>

#include <glint/shapes.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace glint::detail {

namespace {
constexpr std::size_t kMaxMaterials = 65535;  // Mesh::vertexMaterial is 16-bit
constexpr std::uint64_t kMaxVertices = 30'000'000;  // read from the scene's primitives, in all
constexpr std::size_t kMaxImplicitElements = std::size_t(1) << 24;  // an accessor without a buffer view
}  // namespace

// A buffer view, checked to lie within its buffer; `where` names the reference to it.
const tinygltf::BufferView& GltfReader::bufferView(int index, const std::string& where) const {
  if (index < 0 || std::size_t(index) >= g_.bufferViews.size())
    fail(where, "buffer view " + std::to_string(index) + " refers to no buffer view");
  const tinygltf::BufferView& bv = g_.bufferViews[std::size_t(index)];
  const std::string bp = gltfPath("bufferViews", std::size_t(index));
  if (bv.buffer < 0 || std::size_t(bv.buffer) >= g_.buffers.size())
    fail(bp + "/buffer", "buffer " + std::to_string(bv.buffer) + " refers to no buffer");
  const std::vector<unsigned char>& buf = g_.buffers[std::size_t(bv.buffer)].data;
  if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
    fail(bp, "bytes " + std::to_string(bv.byteOffset) + " to " + std::to_string(bv.byteOffset + bv.byteLength) +
                 " lie outside buffer " + std::to_string(bv.buffer) + " (" + std::to_string(buf.size()) + " bytes)");
  return bv;
}

// An accessor's bytes, checked to lie within its buffer view and buffer.
GltfReader::Data GltfReader::accessor(int index, const std::string& where, int type, std::initializer_list<int> componentTypes, const char* what) const {
  if (index < 0 || std::size_t(index) >= g_.accessors.size())
    fail(where, "accessor " + std::to_string(index) + " refers to no accessor (" + std::to_string(g_.accessors.size()) + " in the file)");
  const tinygltf::Accessor& a = g_.accessors[std::size_t(index)];
  const std::string ap = gltfPath("accessors", std::size_t(index));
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
  const tinygltf::BufferView& bv = bufferView(a.bufferView, ap + "/bufferView");
  const std::string bp = gltfPath("bufferViews", std::size_t(a.bufferView));
  if (bv.byteStride != 0) {
    if (bv.byteStride < elem) fail(bp + "/byteStride", std::to_string(bv.byteStride) + " is less than an element (" + std::to_string(elem) + " bytes)");
    d.stride = bv.byteStride;
  }
  // The last element must end within the view: offset + (count - 1) * stride + elem <= length.
  const std::size_t room = bv.byteLength;
  if (a.byteOffset > room || elem > room - a.byteOffset || (a.count - 1) > (room - a.byteOffset - elem) / d.stride)
    fail(ap, "its " + std::to_string(a.count) + " elements do not fit in buffer view " + std::to_string(a.bufferView) +
                 " (" + std::to_string(bv.byteLength) + " bytes)");
  d.bytes = g_.buffers[std::size_t(bv.buffer)].data.data() + bv.byteOffset + a.byteOffset;
  return d;
}

glm::vec3 GltfReader::vec3At(const Data& d, std::size_t i) {
  if (!d.bytes) return glm::vec3(0.0f);
  float v[3];
  std::memcpy(v, d.bytes + i * d.stride, sizeof v);
  return {v[0], v[1], v[2]};
}
std::uint32_t GltfReader::indexAt(const Data& d, std::size_t i) {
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

// A COLOR_0 element as linear RGBA (alpha 1 for VEC3); integers are normalized (c / 255, c / 65535).
glm::vec4 GltfReader::colorAt(const Data& d, std::size_t i, int components) {
  glm::vec4 c(0.0f, 0.0f, 0.0f, 1.0f);
  if (!d.bytes) {
    if (components == 4) c.a = 0.0f;
    return c;
  }
  const unsigned char* p = d.bytes + i * d.stride;
  for (int k = 0; k < components; ++k) {
    switch (d.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: c[k] = float(p[k]) / 255.0f; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p + 2 * k, 2);
        c[k] = float(v) / 65535.0f;
        break;
      }
      default: std::memcpy(&c[k], p + 4 * k, 4);
    }
  }
  return c;
}

// A TEXCOORD_n element (glTF 2.0 §3.7.2.1): float, or normalized unsigned byte or short (c / 255,
// c / 65535), as glTF's (u, v).
glm::vec2 GltfReader::texcoordAt(const Data& d, std::size_t i) {
  glm::vec2 uv(0.0f);
  if (!d.bytes) return uv;
  const unsigned char* p = d.bytes + i * d.stride;
  for (int k = 0; k < 2; ++k) {
    switch (d.componentType) {
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: uv[k] = float(p[k]) / 255.0f; break;
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t v;
        std::memcpy(&v, p + 2 * k, 2);
        uv[k] = float(v) / 65535.0f;
        break;
      }
      default: std::memcpy(&uv[k], p + 4 * k, 4);
    }
  }
  return uv;
}

// The drawable primitives of a mesh, checked; points and lines are skipped.
std::vector<GltfReader::Primitive> GltfReader::primitives(std::size_t m) {
  std::vector<Primitive> out;
  const tinygltf::Mesh& mesh = g_.meshes[m];
  for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
    const tinygltf::Primitive& gp = mesh.primitives[p];
    Primitive prim;
    prim.where = gltfPath("meshes", m) + "/primitives/" + std::to_string(p);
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
    // A per-vertex attribute: its accessor, one element per position (`noun` names them).
    auto perVertex = [&](const char* name, int index, int type, std::initializer_list<int> components, const char* what,
                         const char* noun) {
      const std::string where = prim.where + "/attributes/" + name;
      Data d = accessor(index, where, type, components, what);
      if (d.count != prim.positions.count)
        fail(where, std::to_string(d.count) + " " + noun + " for " + std::to_string(prim.positions.count) + " positions");
      return d;
    };
    if (auto nrm = gp.attributes.find("NORMAL"); nrm != gp.attributes.end()) {
      prim.normals = perVertex("NORMAL", nrm->second, TINYGLTF_TYPE_VEC3, {TINYGLTF_COMPONENT_TYPE_FLOAT}, "NORMAL (VEC3 of FLOAT)", "normals");
      prim.hasNormals = true;
    }
    // TANGENT (glTF 2.0 §3.7.2.1): VEC4 of float, xyz unit, w +-1; used with the file's normals.
    if (auto tan = gp.attributes.find("TANGENT"); tan != gp.attributes.end() && prim.hasNormals) {
      prim.tangents = perVertex("TANGENT", tan->second, TINYGLTF_TYPE_VEC4, {TINYGLTF_COMPONENT_TYPE_FLOAT}, "TANGENT (VEC4 of FLOAT)", "tangents");
      prim.hasTangents = true;
    }
    // COLOR_0 (glTF 2.0 §3.7.2.1): VEC3 or VEC4 of float, or of normalized unsigned byte or short.
    if (auto col = gp.attributes.find("COLOR_0"); col != gp.attributes.end()) {
      int type = TINYGLTF_TYPE_VEC4;
      if (col->second >= 0 && std::size_t(col->second) < g_.accessors.size() &&
          g_.accessors[std::size_t(col->second)].type == TINYGLTF_TYPE_VEC3)
        type = TINYGLTF_TYPE_VEC3;
      prim.colors = perVertex("COLOR_0", col->second, type,
                              {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                              "COLOR_0 (VEC3 or VEC4 of float, or of normalized unsigned byte or short)", "colours");
      prim.colorComponents = type == TINYGLTF_TYPE_VEC3 ? 3 : 4;
      prim.hasColors = true;
    }
    // The texture coordinates the material's first texture (textureSlots) reads: TEXCOORD_0 unless
    // its texCoord (or KHR_texture_transform's) names another set; with the transform applied later.
    if (gp.material >= 0 && std::size_t(gp.material) < g_.materials.size()) {
      const std::string mp = gltfPath("materials", std::size_t(gp.material));
      for (const TextureSlot& slot : textureSlots(g_.materials[std::size_t(gp.material)]))
        if (slot.info.index >= 0) {
          prim.uv = uvTransform(slot.info, mp + slot.path);
          break;
        }
    }
    const std::string set = "TEXCOORD_" + std::to_string(prim.uv.texCoord);
    if (auto tc = gp.attributes.find(set); tc != gp.attributes.end()) {
      const std::string tp = prim.where + "/attributes/" + set;
      prim.texcoords = accessor(tc->second, tp, TINYGLTF_TYPE_VEC2,
                                {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
                                "TEXCOORD (VEC2 of float, or of normalized unsigned byte or short)");
      if (prim.texcoords.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !g_.accessors[std::size_t(tc->second)].normalized)
        fail(gltfPath("accessors", std::size_t(tc->second)) + "/normalized",
             "integer texture coordinates must be normalized (KHR_mesh_quantization is not supported)");
      if (prim.texcoords.count != prim.positions.count)
        fail(tp, std::to_string(prim.texcoords.count) + " texture coordinates for " + std::to_string(prim.positions.count) + " positions");
      prim.hasTexcoords = true;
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

// All triangles and vertices the scene will draw, before any is built, counted per node that
// draws a mesh (each instance is drawn, and rasterized, on its own): a huge model fails without
// allocating, also when one large mesh is used by many nodes.
void GltfReader::countTriangles(const std::vector<int>& roots) {
  std::map<int, std::pair<std::uint64_t, std::uint64_t>> perMesh;  // mesh -> (triangles, vertices)
  std::uint64_t total = 0, vertices = 0;
  std::vector<int> todo = roots;
  std::vector<bool> seen(g_.nodes.size(), false);
  while (!todo.empty()) {
    int n = todo.back();
    todo.pop_back();
    if (n < 0 || std::size_t(n) >= g_.nodes.size() || seen[std::size_t(n)]) continue;  // reported later
    seen[std::size_t(n)] = true;
    const tinygltf::Node& node = g_.nodes[std::size_t(n)];
    if (node.mesh >= 0 && std::size_t(node.mesh) < g_.meshes.size()) {
      auto [it, fresh] = perMesh.try_emplace(node.mesh);
      if (fresh)
        for (const Primitive& p : primitives(std::size_t(node.mesh))) {
          it->second.first += p.triangles();
          it->second.second += p.positions.count;
        }
      total += it->second.first;
      vertices += it->second.second;
    }
    todo.insert(todo.end(), node.children.begin(), node.children.end());
  }
  if (vertices > kMaxVertices)
    fail("", "the model's nodes draw " + std::to_string(vertices) + " vertices, more than the limit of " +
                 std::to_string(kMaxVertices));
  if (total > options_.maxTriangles)
    fail("", "the model has " + std::to_string(total) + " triangles, more than the limit of " +
                 std::to_string(options_.maxTriangles) + " for it here");
}

std::shared_ptr<const Mesh> GltfReader::meshOf(std::size_t m) {
  auto it = meshes_.find(m);
  if (it != meshes_.end()) return it->second;
  std::shared_ptr<const Mesh> built = buildMesh(m);
  meshes_[m] = built;
  if (built) out_.meshNames.push_back(name(g_.meshes[m].name, "mesh", m));
  return built;
}

std::shared_ptr<const Mesh> GltfReader::buildMesh(std::size_t m) {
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
  // COLOR_0 in any primitive: every vertex gets a colour, COLOR_0 (white without) times its
  // material's baseColorFactor, drawn as colour material ambient_and_diffuse (docs/scene-format.md#gltf).
  bool anyColors = false;
  for (const Primitive& p : prims) anyColors = anyColors || p.hasColors;
  // TEXCOORD in any primitive: every vertex gets (s, t) = (u', 1 - v') after its material's
  // KHR_texture_transform ((0, 0) without), so that t = 0 is the image's bottom row.
  bool anyTexcoords = false;
  for (const Primitive& p : prims) anyTexcoords = anyTexcoords || p.hasTexcoords;
  // TANGENT kept only when every primitive has it and shares the file's normals (vertices made
  // anew with other normals get theirs from generateTangents when a normal map needs them).
  bool allTangents = !prims.empty();
  for (const Primitive& p : prims) allTangents = allTangents && p.hasTangents && mode == ObjNormals::File;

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
    std::vector<glm::vec4> col;
    if (anyColors) {
      glm::vec4 base(1.0f);
      if (matIndex >= 0) {
        const std::vector<double>& f = g_.materials[std::size_t(matIndex)].pbrMetallicRoughness.baseColorFactor;
        if (f.size() == 4) base = glm::vec4(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
      }
      col.assign(nv, base);
      if (prim.hasColors)
        for (std::size_t i = 0; i < nv; ++i) {
          const glm::vec4 c = colorAt(prim.colors, i, prim.colorComponents);
          for (int k = 0; k < 4; ++k)
            if (!(c[k] >= 0.0f && c[k] <= 1.0f))
              fail(prim.where + "/attributes/COLOR_0", "element " + std::to_string(i) + " is not a colour in [0, 1]");
          col[i] = c * base;
        }
    }
    std::vector<glm::vec2> tex;
    if (anyTexcoords) {
      tex.assign(nv, glm::vec2(0.0f));
      if (prim.hasTexcoords)
        for (std::size_t i = 0; i < nv; ++i) {
          const glm::vec2 uv = texcoordAt(prim.texcoords, i);
          for (int k = 0; k < 2; ++k)
            if (!std::isfinite(uv[k]) || std::fabs(uv[k]) > kMaxMagnitude)
              fail(prim.where + "/attributes/TEXCOORD_" + std::to_string(prim.uv.texCoord),
                   "element " + std::to_string(i) + " is not a finite number within 1e18");
          const glm::vec2 t = prim.uv.apply(uv);
          tex[i] = glm::vec2(t.x, 1.0f - t.y);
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
      out.colors.insert(out.colors.end(), col.begin(), col.end());
      out.texcoords.insert(out.texcoords.end(), tex.begin(), tex.end());
      if (allTangents)
        for (std::size_t i = 0; i < nv; ++i) {
          const glm::vec4 t = colorAt(prim.tangents, i, 4);  // FLOAT: as stored
          const glm::vec3 xyz(t);
          if (!(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z) && std::isfinite(t.w)) || glm::length(xyz) == 0.0f)
            fail(prim.where + "/attributes/TANGENT", "element " + std::to_string(i) + " is not a finite non-zero vector");
          out.tangents.push_back(glm::vec4(glm::normalize(xyz), t.w < 0.0f ? -1.0f : 1.0f));
        }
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
          if (anyColors) out.colors.push_back(col[v]);
          if (anyTexcoords) out.texcoords.push_back(tex[v]);
          vertexMaterial.push_back(slot);
        }
      }
    }
  }
  if (out.indices.empty()) {
    if (out.droppedTriangles > 0) warnOnce(gltfPath("meshes", m) + ": all of its triangles have zero area");
    return nullptr;
  }
  for (std::size_t t = 0; t < out.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      glm::vec3& n = out.normals[out.indices[t + std::size_t(k)]];
      if (n == glm::vec3(0.0f))
        n = faceNormal(out.positions[out.indices[t]], out.positions[out.indices[t + 1]], out.positions[out.indices[t + 2]]);
    }
  if (!out.materials.empty()) out.vertexMaterial = std::move(vertexMaterial);
  if (anyColors) out.colorMaterial = ColorMaterial{ColorMaterialMode::AmbientAndDiffuse, Face::FrontAndBack};
  if (options_.normals == ObjNormals::Averaged) out = smoothNormals(out, options_.creaseAngle);
  return mesh;
}

}  // namespace glint::detail
