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

// The vertex of the point with integer weights wa, wb (both > 0) of mesh vertices va, vb: the
// same vertex for every patch that puts a point there, computed from the lower-index end.
std::uint32_t edgePoint(ObjectVertices& vertices, std::uint32_t va, std::uint32_t wa, const glm::vec3& pa3, std::uint32_t vb,
                        std::uint32_t wb, const glm::vec3& pb3) {
  glm::dvec3 pa(pa3), pb(pb3);
  if (va > vb) std::swap(va, vb), std::swap(wa, wb), std::swap(pa, pb);
  const std::uint32_t g = std::gcd(wa, wb);
  const glm::vec3 pe(pa + (double(wb) / double(wa + wb)) * (pb - pa));
  return vertices.find({va, wa / g, vb, wb / g}, pe);
}

const Material& materialOf(const Object& object, std::uint32_t slot) {
  if (object.useMeshMaterials && object.mesh && object.mesh->hasMaterials() && slot < object.mesh->materials.size())
    return object.mesh->materials[slot];
  return object.material;
}

// How many cells of at most patchSize cover a length (at least one; capped so counts stay finite).
int cellsAlong(double length, double patchSize) { return std::max(1, int(std::min(1e6, std::ceil(length / patchSize)))); }

// A triangle's split count n: its longest edge in cells.
int splits(const std::array<glm::vec3, 3>& p, double patchSize) {
  const double longest = std::max({glm::distance(glm::dvec3(p[0]), glm::dvec3(p[1])), glm::distance(glm::dvec3(p[1]), glm::dvec3(p[2])),
                                   glm::distance(glm::dvec3(p[2]), glm::dvec3(p[0]))});
  return cellsAlong(longest, patchSize);
}

// A quad q0 q1 q2 q3's grid, ns x nt: the longer of each pair of opposite edges in cells.
std::array<int, 2> quadCells(const std::array<glm::vec3, 4>& q, double patchSize) {
  const auto dist = [&](int a, int b) { return glm::distance(glm::dvec3(q[std::size_t(a)]), glm::dvec3(q[std::size_t(b)])); };
  return {cellsAlong(std::max(dist(0, 1), dist(3, 2)), patchSize), cellsAlong(std::max(dist(1, 2), dist(0, 3)), patchSize)};
}

// The element of mesh vertices a, b, c (wound as given), with the material's radiometry.
void emitElement(const ObjectVertices& vertices, std::uint32_t a, std::uint32_t b, std::uint32_t c, const Material& material,
                 std::uint32_t object, std::vector<Element>& out) {
  Element e = makeElement({vertices.positions[a], vertices.positions[b], vertices.positions[c]});
  e.vertexIndex = {a, b, c, 0u};
  e.reflectance = glm::dvec3(glm::vec3(material.diffuse));
  e.emission = glm::dvec3(glm::vec3(material.emission));
  e.object = object;
  out.push_back(e);
}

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
        id = edgePoint(vertices, vid[std::size_t(a)], w[std::size_t(a)], p[std::size_t(a)], vid[std::size_t(b)], w[std::size_t(b)],
                       p[std::size_t(b)]);
      } else {
        id = vertices.add(glm::vec3(pd));
      }
      index[std::size_t(i * row + j)] = id;
    }
  const auto emit = [&](int i0, int j0, int i1, int j1, int i2, int j2) {
    emitElement(vertices, index[std::size_t(i0 * row + j0)], index[std::size_t(i1 * row + j1)], index[std::size_t(i2 * row + j2)],
                material, object, out);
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

// A planar convex quad q0 q1 q2 q3 (counter-clockwise, mesh vertices vid) cut into an ns x nt grid of
// cells, ns = ⌈max(|q0q1|, |q3q2|) / patchSize⌉ and nt likewise across, each cell two triangles
// with the diagonal in the same direction: rectangles are meshed as grids, not as two lattices
// mirrored about their diagonal (whose seam Gouraud shading shows). Points on the quad's edges are
// shared through the same keys as triangles' edge points.
void meshQuad(const std::array<std::uint32_t, 4>& vid, const std::array<glm::vec3, 4>& q, const Material& material,
              std::uint32_t object, double patchSize, ObjectVertices& vertices, std::vector<Element>& out) {
  const auto [ns, nt] = quadCells(q, patchSize);
  const int row = ns + 1;
  std::vector<std::uint32_t> index(std::size_t(row * (nt + 1)), 0u);
  for (int j = 0; j <= nt; ++j)
    for (int i = 0; i <= ns; ++i) {
      std::uint32_t id;
      const bool s0 = i == 0, s1 = i == ns, t0 = j == 0, t1 = j == nt;
      if ((s0 || s1) && (t0 || t1)) {
        const int k = t0 ? (s0 ? 0 : 1) : (s1 ? 2 : 3);
        id = vertices.find({vid[std::size_t(k)], 1u, kInterior, 0u}, q[std::size_t(k)]);
      } else if (t0) {
        id = edgePoint(vertices, vid[0], std::uint32_t(ns - i), q[0], vid[1], std::uint32_t(i), q[1]);
      } else if (t1) {
        id = edgePoint(vertices, vid[3], std::uint32_t(ns - i), q[3], vid[2], std::uint32_t(i), q[2]);
      } else if (s0) {
        id = edgePoint(vertices, vid[0], std::uint32_t(nt - j), q[0], vid[3], std::uint32_t(j), q[3]);
      } else if (s1) {
        id = edgePoint(vertices, vid[1], std::uint32_t(nt - j), q[1], vid[2], std::uint32_t(j), q[2]);
      } else {
        const double s = double(i) / ns, t = double(j) / nt;
        const glm::dvec3 p = (1 - s) * (1 - t) * glm::dvec3(q[0]) + s * (1 - t) * glm::dvec3(q[1]) + s * t * glm::dvec3(q[2]) +
                             (1 - s) * t * glm::dvec3(q[3]);
        id = vertices.add(glm::vec3(p));
      }
      index[std::size_t(j * row + i)] = id;
    }
  const auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) { emitElement(vertices, a, b, c, material, object, out); };
  for (int j = 0; j < nt; ++j)
    for (int i = 0; i < ns; ++i) {
      const std::uint32_t a = index[std::size_t(j * row + i)], b = index[std::size_t(j * row + i + 1)],
                          c = index[std::size_t((j + 1) * row + i + 1)], d = index[std::size_t((j + 1) * row + i)];
      emit(a, b, c);
      emit(a, c, d);
    }
}

// Pairs of triangles that are one planar convex quad: each triangle with the neighbour across its
// longest edge, when that edge is the neighbour's longest too (a rectangle's diagonal), the two
// are coplanar, share the material slot and make a convex quad. pair[t]: the partner or -1, and the
// quad's corners in winding order.
struct QuadPairs {
  std::vector<long> partner;
  std::vector<std::array<std::uint32_t, 4>> corners;  // for the lower triangle of each pair
};
QuadPairs pairQuads(const std::vector<glm::vec3>& positions, const std::vector<std::uint32_t>& indices, const std::vector<std::uint32_t>& slots) {
  const std::size_t nt = indices.size() / 3;
  QuadPairs out;
  out.partner.assign(nt, -1);
  out.corners.resize(nt);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::size_t>> edges;
  const auto longest = [&](std::size_t t) {  // the index k of the edge (k, k+1) that is longest
    int best = 0;
    double len = -1.0;
    for (int k = 0; k < 3; ++k) {
      const double l = glm::distance(glm::dvec3(positions[indices[3 * t + std::size_t(k)]]), glm::dvec3(positions[indices[3 * t + std::size_t((k + 1) % 3)]]));
      if (l > len) len = l, best = k;
    }
    return best;
  };
  std::vector<int> longestEdge(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    longestEdge[t] = longest(t);
    const std::uint32_t a = indices[3 * t + std::size_t(longestEdge[t])], b = indices[3 * t + std::size_t((longestEdge[t] + 1) % 3)];
    edges[std::minmax(a, b)].push_back(t);
  }
  const auto normal = [&](std::size_t t) {
    const glm::dvec3 p0(positions[indices[3 * t]]), p1(positions[indices[3 * t + 1]]), p2(positions[indices[3 * t + 2]]);
    return glm::normalize(glm::cross(p1 - p0, p2 - p0));
  };
  for (const auto& [edge, tris] : edges) {
    if (tris.size() != 2) continue;
    const std::size_t t = tris[0], u = tris[1];
    if (out.partner[t] >= 0 || out.partner[u] >= 0 || slots[t] != slots[u]) continue;
    const glm::dvec3 nt_ = normal(t), nu = normal(u);
    if (!(glm::dot(nt_, nu) > 1.0 - 1e-9)) continue;
    // t = (c, a, b) with its longest edge a -> b; u must run b -> a: u = (b, a, d).
    const int kt = longestEdge[t], ku = longestEdge[u];
    const std::uint32_t a = indices[3 * t + std::size_t(kt)], b = indices[3 * t + std::size_t((kt + 1) % 3)],
                        c = indices[3 * t + std::size_t((kt + 2) % 3)];
    if (indices[3 * u + std::size_t(ku)] != b || indices[3 * u + std::size_t((ku + 1) % 3)] != a) continue;
    const std::uint32_t d = indices[3 * u + std::size_t((ku + 2) % 3)];
    const std::array<std::uint32_t, 4> quad{c, a, d, b};
    bool convex = true;
    for (int k = 0; k < 4 && convex; ++k) {
      const glm::dvec3 p0(positions[quad[std::size_t(k)]]), p1(positions[quad[std::size_t((k + 1) % 4)]]),
          p2(positions[quad[std::size_t((k + 2) % 4)]]);
      convex = glm::dot(glm::cross(p1 - p0, p2 - p1), nt_) > 0.0;
    }
    if (!convex) continue;
    out.partner[t] = long(u);
    out.partner[u] = long(t);
    out.corners[std::min(t, u)] = quad;
  }
  return out;
}

// The world-space triangles of object o (a sphere's tessellation under its transform), their
// vertices welded: one vertex per position and material slot, since loaders and the Embree copies
// may give each triangle vertices of its own, and elements of neighbouring triangles can only
// share what the triangles share.
void objectTriangles(const accel::AccelScene& accel, std::size_t o, std::vector<glm::vec3>& positions, std::vector<std::uint32_t>& indices,
                     std::vector<std::uint32_t>& slots) {
  const accel::AccelScene::Shape& shape = accel.shapes()[o];
  const Object& object = accel.scene().objects[o];
  std::vector<glm::vec3> raw;
  if (shape.isSphere) {
    // The exact sphere has no triangles of its own: its tessellation, in world space.
    const Mesh sphere = tessellate(*object.sphere);
    for (const glm::vec3& p : sphere.positions) raw.push_back(glm::vec3(object.worldFromObject * glm::vec4(p, 1.0f)));
    indices = sphere.indices;
    slots.assign(sphere.triangleCount(), 0u);
  } else {
    raw = shape.mesh.positions;
    indices = shape.mesh.indices;
    slots = shape.mesh.materialSlot;
  }
  positions.clear();
  std::map<std::tuple<float, float, float, std::uint32_t>, std::uint32_t> weld;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const glm::vec3 p = raw[indices[k]];
    // -0 and +0 are one position.
    const auto key = std::make_tuple(p.x + 0.0f, p.y + 0.0f, p.z + 0.0f, slots[k / 3]);
    const auto [it, inserted] = weld.try_emplace(key, std::uint32_t(positions.size()));
    if (inserted) positions.push_back(p);
    indices[k] = it->second;
  }
}


void checkPatchSize(double patchSize) {
  if (!(patchSize > 0.0) || !std::isfinite(patchSize))
    throw Error("", "", "radiosity patch size must be a positive number, not " + std::to_string(patchSize));
}

}  // namespace

std::uint64_t countPatches(const accel::AccelScene& accel, double patchSize, bool quads) {
  checkPatchSize(patchSize);
  std::uint64_t count = 0;
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices, slots;
  for (std::size_t o = 0; o < accel.shapes().size(); ++o) {
    objectTriangles(accel, o, positions, indices, slots);
    const QuadPairs pairs = quads ? pairQuads(positions, indices, slots) : QuadPairs{std::vector<long>(indices.size() / 3, -1), {}};
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
      const long partner = pairs.partner[t / 3];
      if (partner >= 0) {
        if (std::size_t(partner) < t / 3) continue;
        const auto& c = pairs.corners[t / 3];
        const auto [ns, nt] = quadCells({positions[c[0]], positions[c[1]], positions[c[2]], positions[c[3]]}, patchSize);
        count += 2 * std::uint64_t(ns) * std::uint64_t(nt);
        continue;
      }
      const std::array<glm::vec3, 3> p{positions[indices[t]], positions[indices[t + 1]], positions[indices[t + 2]]};
      const glm::dvec3 cr = glm::cross(glm::dvec3(p[1]) - glm::dvec3(p[0]), glm::dvec3(p[2]) - glm::dvec3(p[0]));
      if (!(glm::length(cr) > 0.0)) continue;
      const std::uint64_t n = std::uint64_t(splits(p, patchSize));
      count += n * n;
    }
  }
  return count;
}

PatchMesh meshPatches(const accel::AccelScene& accel, double patchSize, bool quads) {
  checkPatchSize(patchSize);
  PatchMesh out;
  const Scene& scene = accel.scene();
  std::vector<glm::vec3> positions;
  std::vector<std::uint32_t> indices, slots;
  for (std::size_t o = 0; o < accel.shapes().size(); ++o) {
    const Object& object = scene.objects[o];
    objectTriangles(accel, o, positions, indices, slots);
    ObjectVertices vertices{{}, out.positions};
    const QuadPairs pairs = quads ? pairQuads(positions, indices, slots) : QuadPairs{std::vector<long>(indices.size() / 3, -1), {}};
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
      const long partner = pairs.partner[t / 3];
      if (partner >= 0) {
        if (std::size_t(partner) < t / 3) continue;  // meshed with its partner
        const auto& c = pairs.corners[t / 3];
        meshQuad(c, {positions[c[0]], positions[c[1]], positions[c[2]], positions[c[3]]}, materialOf(object, slots[t / 3]),
                 std::uint32_t(o), patchSize, vertices, out.elements);
        continue;
      }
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
