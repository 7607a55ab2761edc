#include <glint/shapes.h>

#include <glint/error.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <unordered_map>

namespace glint {

namespace {

// Exact-bit key for welding vertices that the subdivision computed identically.
struct PosKey {
  std::uint32_t x, y, z;
  bool operator==(const PosKey&) const = default;
};
struct PosKeyHash {
  std::size_t operator()(const PosKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= (h >> 29) ^ (std::uint64_t(k.y) * 0xBF58476D1CE4E5B9ull);
    h ^= (h >> 31) ^ (std::uint64_t(k.z) * 0x94D049BB133111EBull);
    return std::size_t(h ^ (h >> 32));
  }
};
PosKey keyOf(const glm::vec3& p) {
  glm::vec3 q = p + glm::vec3(0.0f);  // folds -0 into +0
  PosKey k;
  std::memcpy(&k.x, &q.x, 4);
  std::memcpy(&k.y, &q.y, 4);
  std::memcpy(&k.z, &q.z, 4);
  return k;
}

// Builds a mesh from a triangle soup, welding identical positions (vertex normals = f(position)).
class MeshBuilder {
public:
  explicit MeshBuilder(bool weld) : weld_(weld) {}
  void add(const glm::vec3& p, const glm::vec3& n) {
    if (weld_) {
      auto [it, inserted] = index_.try_emplace(keyOf(p), std::uint32_t(mesh_.positions.size()));
      if (inserted) {
        mesh_.positions.push_back(p);
        mesh_.normals.push_back(n);
      }
      mesh_.indices.push_back(it->second);
    } else {
      mesh_.indices.push_back(std::uint32_t(mesh_.positions.size()));
      mesh_.positions.push_back(p);
      mesh_.normals.push_back(n);
    }
  }
  Mesh take() { return std::move(mesh_); }

private:
  bool weld_;
  Mesh mesh_;
  std::unordered_map<PosKey, std::uint32_t, PosKeyHash> index_;
};

}  // namespace

glm::vec3 faceNormal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  glm::vec3 n = glm::cross(b - a, c - a);
  float len = glm::length(n);
  return len > 0.0f ? n / len : glm::vec3(0.0f);
}

Mesh makeSphere(float radius, int subdivisions, SphereBase base, SphereNormals normals) {
  GLINT_CHECK(subdivisions >= 0 && subdivisions <= kMaxSphereSubdivisions);
  using V = glm::vec3;
  std::vector<std::array<V, 3>> roots;
  if (base == SphereBase::Tetrahedron) {
    // Angel, Interactive Computer Graphics, "recursive subdivision of a tetrahedron".
    const V v0(0.0f, 0.0f, 1.0f), v1(0.0f, 0.942809f, -0.333333f), v2(-0.816497f, -0.471405f, -0.333333f),
        v3(0.816497f, -0.471405f, -0.333333f);
    roots = {{v0, v1, v2}, {v3, v2, v1}, {v0, v3, v1}, {v0, v2, v3}};
  } else {
    // The regular icosahedron: vertices (0, ±1, ±φ) and their cyclic permutations, normalized.
    const float t = 1.6180339887498949f;
    std::array<V, 12> v = {V(-1, t, 0), V(1, t, 0),  V(-1, -t, 0), V(1, -t, 0), V(0, -1, t),  V(0, 1, t),
                           V(0, -1, -t), V(0, 1, -t), V(t, 0, -1),  V(t, 0, 1),  V(-t, 0, -1), V(-t, 0, 1)};
    for (auto& p : v) p = glm::normalize(p);
    const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                          {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                          {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (const auto& tri : f) roots.push_back({v[tri[0]], v[tri[1]], v[tri[2]]});
  }

  const bool faceN = normals == SphereNormals::Face;
  MeshBuilder builder(!faceN);
  auto unit = [](const V& p) { return glm::normalize(p); };
  // divide(a,b,c): midpoints pushed onto the sphere, four children; at depth 0 emit (a,b,c).
  // The child order is Angel's: (a,m_ab,m_ac), (c,m_ac,m_bc), (b,m_bc,m_ab), (m_ab,m_bc,m_ac),
  // which keeps every triangle counter-clockwise seen from outside.
  std::function<void(const V&, const V&, const V&, int)> divide = [&](const V& a, const V& b, const V& c, int depth) {
    if (depth == 0) {
      if (faceN) {
        V n = faceNormal(a, b, c);
        builder.add(a * radius, n);
        builder.add(b * radius, n);
        builder.add(c * radius, n);
      } else {
        builder.add(a * radius, a);
        builder.add(b * radius, b);
        builder.add(c * radius, c);
      }
      return;
    }
    V mab = unit(a + b), mac = unit(a + c), mbc = unit(b + c);
    divide(a, mab, mac, depth - 1);
    divide(c, mac, mbc, depth - 1);
    divide(b, mbc, mab, depth - 1);
    divide(mab, mbc, mac, depth - 1);
  };
  for (const auto& r : roots) divide(r[0], r[1], r[2], subdivisions);
  return builder.take();
}

Mesh makePlane(glm::vec2 size, int segments) {
  GLINT_CHECK(segments >= 1);
  Mesh m;
  const int n = segments + 1;
  m.positions.reserve(std::size_t(n) * std::size_t(n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      float u = float(i) / float(segments), v = float(j) / float(segments);
      m.positions.push_back({(u - 0.5f) * size.x, (v - 0.5f) * size.y, 0.0f});
      m.normals.push_back({0.0f, 0.0f, 1.0f});
    }
  m.indices.reserve(std::size_t(segments) * std::size_t(segments) * 6);
  for (int j = 0; j < segments; ++j)
    for (int i = 0; i < segments; ++i) {
      std::uint32_t a = std::uint32_t(j * n + i), b = a + 1, c = a + std::uint32_t(n), d = c + 1;
      m.indices.insert(m.indices.end(), {a, b, d, a, d, c});  // counter-clockwise seen from +z
    }
  return m;
}

Mesh makeTorus(float majorRadius, float minorRadius, int wraps, int segments) {
  GLINT_CHECK(wraps >= 3 && segments >= 3);
  Mesh m;
  const double twoPi = 6.283185307179586;
  for (int i = 0; i < wraps; ++i) {
    double u = twoPi * i / wraps;
    for (int j = 0; j < segments; ++j) {
      double v = twoPi * j / segments;
      glm::dvec3 n(std::cos(u) * std::cos(v), std::sin(u) * std::cos(v), std::sin(v));
      glm::dvec3 centre(std::cos(u) * majorRadius, std::sin(u) * majorRadius, 0.0);
      m.positions.push_back(glm::vec3(centre + double(minorRadius) * n));
      m.normals.push_back(glm::vec3(n));
    }
  }
  for (int i = 0; i < wraps; ++i)
    for (int j = 0; j < segments; ++j) {
      auto at = [&](int a, int b) { return std::uint32_t((a % wraps) * segments + (b % segments)); };
      std::uint32_t p00 = at(i, j), p10 = at(i + 1, j), p01 = at(i, j + 1), p11 = at(i + 1, j + 1);
      m.indices.insert(m.indices.end(), {p00, p10, p11, p00, p11, p01});  // outward, counter-clockwise
    }
  return m;
}

void averageNormals(Mesh& mesh) {
  std::unordered_map<PosKey, glm::vec3, PosKeyHash> sum;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::vec3& a = mesh.positions[mesh.indices[t]];
    const glm::vec3& b = mesh.positions[mesh.indices[t + 1]];
    const glm::vec3& c = mesh.positions[mesh.indices[t + 2]];
    glm::vec3 n = glm::cross(b - a, c - a);  // length = 2 * area: area weighting
    for (int k = 0; k < 3; ++k) sum[keyOf(mesh.positions[mesh.indices[t + k]])] += n;
  }
  mesh.normals.resize(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    auto it = sum.find(keyOf(mesh.positions[i]));
    glm::vec3 n = it == sum.end() ? glm::vec3(0.0f) : it->second;
    float len = glm::length(n);
    mesh.normals[i] = len > 0.0f ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
  }
}

Mesh withFaceNormals(const Mesh& mesh) {
  Mesh out;
  out.positions.reserve(mesh.indices.size());
  out.normals.reserve(mesh.indices.size());
  out.indices.reserve(mesh.indices.size());
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    glm::vec3 p[3] = {mesh.positions[mesh.indices[t]], mesh.positions[mesh.indices[t + 1]],
                      mesh.positions[mesh.indices[t + 2]]};
    glm::vec3 n = faceNormal(p[0], p[1], p[2]);
    for (int k = 0; k < 3; ++k) {
      out.indices.push_back(std::uint32_t(out.positions.size()));
      out.positions.push_back(p[k]);
      out.normals.push_back(n);
    }
  }
  return out;
}

}  // namespace glint
