#include "radiosity/patches.h"

#include <glint/error.h>
#include <glint/shapes.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>

namespace glint::radiosity {

Element makeElement(const std::vector<glm::vec3>& vertices) {
  Element e;
  e.vertexCount = int(vertices.size());
  glm::dvec3 c(0.0), areaVector(0.0);
  for (int k = 0; k < e.vertexCount; ++k) {
    e.vertices[std::size_t(k)] = vertices[std::size_t(k)];
    c += glm::dvec3(vertices[std::size_t(k)]);
  }
  // The vector area of a planar polygon, fanned from its first vertex: half the sum of cross products.
  const glm::dvec3 p0(vertices[0]);
  for (int k = 1; k + 1 < e.vertexCount; ++k)
    areaVector += 0.5 * glm::cross(glm::dvec3(vertices[std::size_t(k)]) - p0, glm::dvec3(vertices[std::size_t(k + 1)]) - p0);
  e.area = glm::length(areaVector);
  if (e.area > 0.0) e.normal = glm::vec3(areaVector / e.area);
  e.centroid = glm::vec3(c / double(e.vertexCount));  // the vertex mean; equal to the area centroid for triangles and parallelograms
  return e;
}

namespace {

// A lattice point of a triangle split n times, identified independently of the triangle: a mesh
// vertex (one vertex, weight 1), a point on an edge (two vertices, reduced integer weights, lower
// index first) or an interior point (unique to its triangle: kInterior).
using PointKey = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t>;
constexpr std::uint32_t kInterior = 0xFFFFFFFFu;

struct ObjectVertices {
  std::map<PointKey, std::uint32_t> table;  // per object: objects never share vertices
  std::vector<glm::vec3>& positions;
  std::uint32_t add(const glm::vec3& p) {
    positions.push_back(p);
    return std::uint32_t(positions.size() - 1);
  }
  std::uint32_t find(const PointKey& key, const glm::vec3& p) {
    const auto [it, inserted] = table.try_emplace(key, 0u);
    if (inserted) it->second = add(p);
    return it->second;
  }
};

const Material& materialOf(const Object& object, std::uint32_t slot) {
  if (object.useMeshMaterials && object.mesh && object.mesh->hasMaterials() && slot < object.mesh->materials.size())
    return object.mesh->materials[slot];
  return object.material;
}

int splits(const std::array<glm::vec3, 3>& p, double patchSize);

void meshTriangle(const std::array<std::uint32_t, 3>& vid, const std::array<glm::vec3, 3>& p, const Material& material,
                  std::uint32_t object, double patchSize, ObjectVertices& vertices, std::vector<Element>& out) {
  const int n = splits(p, patchSize);
  // Lattice point (i, j): barycentric weights ((n-i-j)/n, i/n, j/n) of p0, p1, p2.
  const int row = n + 1;
  std::vector<std::uint32_t> index(std::size_t(row * row), 0u);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const std::array<std::uint32_t, 3> w{std::uint32_t(n - i - j), std::uint32_t(i), std::uint32_t(j)};
      const glm::dvec3 pd = (double(w[0]) * glm::dvec3(p[0]) + double(w[1]) * glm::dvec3(p[1]) + double(w[2]) * glm::dvec3(p[2])) / double(n);
      int nonzero = 0;
      for (std::uint32_t x : w) nonzero += x != 0;
      std::uint32_t id;
      if (nonzero == 1) {
        const int k = w[0] ? 0 : (w[1] ? 1 : 2);
        id = vertices.find({vid[std::size_t(k)], 1u, kInterior, 0u}, p[std::size_t(k)]);
      } else if (nonzero == 2) {
        const int a = w[0] ? 0 : 1, b = w[2] ? 2 : 1;
        std::uint32_t va = vid[std::size_t(a)], vb = vid[std::size_t(b)], wa = w[std::size_t(a)], wb = w[std::size_t(b)];
        glm::dvec3 pa(p[std::size_t(a)]), pb(p[std::size_t(b)]);
        if (va > vb) std::swap(va, vb), std::swap(wa, wb), std::swap(pa, pb);
        const std::uint32_t g = std::gcd(wa, wb);
        // Computed from the edge's lower-index end, so both triangles of the edge would agree.
        const glm::vec3 pe(pa + (double(wb) / double(wa + wb)) * (pb - pa));
        id = vertices.find({va, wa / g, vb, wb / g}, pe);
      } else {
        id = vertices.add(glm::vec3(pd));
      }
      index[std::size_t(i * row + j)] = id;
    }
  const auto emit = [&](int i0, int j0, int i1, int j1, int i2, int j2) {
    const std::uint32_t a = index[std::size_t(i0 * row + j0)], b = index[std::size_t(i1 * row + j1)],
                        c = index[std::size_t(i2 * row + j2)];
    Element e = makeElement({vertices.positions[a], vertices.positions[b], vertices.positions[c]});
    e.vertexIndex = {a, b, c, 0u};
    e.reflectance = glm::dvec3(glm::vec3(material.diffuse));
    e.emission = glm::dvec3(glm::vec3(material.emission));
    e.object = object;
    out.push_back(e);
  };
  // Each lattice cell: an upright sub-triangle, and (but in the last row) an inverted one, wound
  // as the parent triangle.
  for (int i = 0; i < n; ++i)
    for (int j = 0; i + j < n; ++j) {
      emit(i, j, i + 1, j, i, j + 1);
      if (i + j + 1 < n) emit(i + 1, j, i + 1, j + 1, i, j + 1);
    }
}

}  // namespace

namespace {

// The world-space triangles of object o (a sphere's tessellation under its transform).
void objectTriangles(const accel::AccelScene& accel, std::size_t o, std::vector<glm::vec3>& positions, std::vector<std::uint32_t>& indices,
                     std::vector<std::uint32_t>& slots) {
  const accel::AccelScene::Shape& shape = accel.shapes()[o];
  const Object& object = accel.scene().objects[o];
  positions.clear();
  if (shape.isSphere) {
    // The exact sphere has no triangles of its own: its tessellation, in world space.
    const Mesh sphere = tessellate(*object.sphere);
    for (const glm::vec3& p : sphere.positions) positions.push_back(glm::vec3(object.worldFromObject * glm::vec4(p, 1.0f)));
    indices = sphere.indices;
    slots.assign(sphere.triangleCount(), 0u);
  } else {
    positions = shape.mesh.positions;
    indices = shape.mesh.indices;
    slots = shape.mesh.materialSlot;
  }
}

int splits(const std::array<glm::vec3, 3>& p, double patchSize) {
  const double longest = std::max({glm::distance(glm::dvec3(p[0]), glm::dvec3(p[1])), glm::distance(glm::dvec3(p[1]), glm::dvec3(p[2])),
                                   glm::distance(glm::dvec3(p[2]), glm::dvec3(p[0]))});
  return std::max(1, int(std::min(1e6, std::ceil(longest / patchSize))));
}

void checkPatchSize(double patchSize) {
  if (!(patchSize > 0.0) || !std::isfinite(patchSize))
    throw Error("", "", "radiosity patch size must be a positive number, not " + std::to_string(patchSize));
}

}  // namespace

std::uint64_t countPatches(const accel::AccelScene& accel, double patchSize) {
  checkPatchSize(patchSize);
  std::uint64_t count = 0;
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices, slots;
  for (std::size_t o = 0; o < accel.shapes().size(); ++o) {
    objectTriangles(accel, o, positions, indices, slots);
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
      const std::array<glm::vec3, 3> p{positions[indices[t]], positions[indices[t + 1]], positions[indices[t + 2]]};
      const glm::dvec3 cr = glm::cross(glm::dvec3(p[1]) - glm::dvec3(p[0]), glm::dvec3(p[2]) - glm::dvec3(p[0]));
      if (!(glm::length(cr) > 0.0)) continue;
      const std::uint64_t n = std::uint64_t(splits(p, patchSize));
      count += n * n;
    }
  }
  return count;
}

PatchMesh meshPatches(const accel::AccelScene& accel, double patchSize) {
  checkPatchSize(patchSize);
  PatchMesh out;
  const Scene& scene = accel.scene();
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices, slots;
  for (std::size_t o = 0; o < accel.shapes().size(); ++o) {
    const Object& object = scene.objects[o];
    objectTriangles(accel, o, positions, indices, slots);
    ObjectVertices vertices{{}, out.positions};
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
      const std::array<std::uint32_t, 3> vid{indices[t], indices[t + 1], indices[t + 2]};
      const std::array<glm::vec3, 3> p{positions[vid[0]], positions[vid[1]], positions[vid[2]]};
      const glm::dvec3 cr = glm::cross(glm::dvec3(p[1]) - glm::dvec3(p[0]), glm::dvec3(p[2]) - glm::dvec3(p[0]));
      if (!(glm::length(cr) > 0.0)) continue;  // degenerate: no area, no normal
      meshTriangle(vid, p, materialOf(object, slots[t / 3]), std::uint32_t(o), patchSize, vertices, out.elements);
    }
  }
  return out;
}

}  // namespace glint::radiosity
