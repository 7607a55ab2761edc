#include <glint/shapes.h>

#include <glint/error.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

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

// Texture coordinates given per triangle corner: a vertex takes those of the first corner that
// uses it, and a corner that needs others (across a seam, at a pole) gets a copy of its vertex,
// appended after all the others, so that the shape's own vertices keep their numbers.
class CornerTexcoords {
public:
  explicit CornerTexcoords(Mesh& mesh) : mesh_(mesh), assigned_(mesh.positions.size(), false) {
    mesh_.texcoords.resize(mesh.positions.size());  // those of vertices no set() reaches are kept
  }
  // Corner c (an index into mesh.indices) has texture coordinates st.
  void set(std::size_t c, glm::vec2 st) {
    const std::uint32_t v = mesh_.indices[c];
    if (!assigned_[v]) {
      assigned_[v] = true;
      mesh_.texcoords[v] = st;
      return;
    }
    if (mesh_.texcoords[v] == st) return;
    std::uint32_t& copy = copies_[{v, st.x, st.y}];
    if (copy == 0) {  // vertex 0 is never a copy
      copy = std::uint32_t(mesh_.positions.size());
      mesh_.positions.push_back(mesh_.positions[v]);
      mesh_.normals.push_back(mesh_.normals[v]);
      mesh_.texcoords.push_back(st);
    }
    mesh_.indices[c] = copy;
  }

private:
  Mesh& mesh_;
  std::vector<bool> assigned_;
  std::map<std::tuple<std::uint32_t, float, float>, std::uint32_t> copies_;
};

// s of a direction around the y axis: the angle from +x towards -z (counter-clockwise seen from
// +y) over 2 pi, in [0, 1]; the seam s = 0 = 1 is the half-plane z = 0, x > 0.
double longitudeS(double x, double z) {
  double s = std::atan2(-z, x) / 6.283185307179586 + 0.0;
  return s < 0.0 ? s + 1.0 : s;
}

// Corners across the seam (s values more than 1/2 apart): the small ones gain 1, so s runs on
// continuously through the triangle (up to 1.5 where the seam cuts through one).
void unwrapSeam(double (&s)[3], const bool (&pole)[3]) {
  double lo = 2.0, hi = -1.0;
  for (int k = 0; k < 3; ++k)
    if (!pole[k]) lo = std::min(lo, s[k]), hi = std::max(hi, s[k]);
  if (hi - lo > 0.5)
    for (int k = 0; k < 3; ++k)
      if (!pole[k] && s[k] < 0.5) s[k] += 1.0;
  // A corner on a pole, where every s meets, takes the mean of the others.
  double sum = 0.0;
  int others = 0;
  for (int k = 0; k < 3; ++k)
    if (!pole[k]) sum += s[k], ++others;
  for (int k = 0; k < 3; ++k)
    if (pole[k]) s[k] = others ? sum / others : 0.5;
}

// A planar cap or cube face's (s, t) = (0.5 + a / size_a, 0.5 + b / size_b) for signed offsets a, b.
glm::vec2 planar(double a, double sizeA, double b, double sizeB) { return glm::vec2(float(0.5 + a / sizeA), float(0.5 + b / sizeB)); }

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
  Mesh m = builder.take();
  // Texture coordinates from the direction of each vertex: s = longitudeS, t = 1/2 + latitude / pi,
  // then per triangle across the seam and at the poles.
  std::vector<glm::dvec2> natural(m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    const glm::dvec3 p(m.positions[v]);
    natural[v] = {p.x == 0.0 && p.z == 0.0 ? -1.0 : longitudeS(p.x, p.z),  // -1: a pole
                  0.5 + std::atan2(p.y, std::sqrt(p.x * p.x + p.z * p.z)) / 3.141592653589793};
  }
  CornerTexcoords st(m);
  for (std::size_t c = 0; c + 2 < m.indices.size(); c += 3) {
    double s[3];
    bool pole[3];
    for (int k = 0; k < 3; ++k) {
      s[k] = natural[m.indices[c + std::size_t(k)]].x;
      pole[k] = s[k] < 0.0;
    }
    unwrapSeam(s, pole);
    for (int k = 0; k < 3; ++k) st.set(c + std::size_t(k), glm::vec2(float(s[k]), float(natural[m.indices[c + std::size_t(k)]].y)));
  }
  return m;
}

std::uint64_t sphereTriangles(int subdivisions, SphereBase base) {
  return std::uint64_t(base == SphereBase::Tetrahedron ? 4 : 20) << (2 * subdivisions);
}

Mesh tessellate(const Sphere& s) {
  // Face normals come straight from the subdivision (Angel's faceted sphere, vertex for vertex).
  Mesh m = makeSphere(s.radius, s.subdivisions, s.base,
                      s.normals == ShapeNormals::Face ? SphereNormals::Face : SphereNormals::Vertex);
  if (s.normals == ShapeNormals::Averaged) m = smoothNormals(m, s.creaseAngle);
  if (s.center != glm::vec3(0.0f))  // skipped at the origin, which would turn -0 into +0
    for (glm::vec3& p : m.positions) p += s.center;
  return m;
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
      m.texcoords.push_back({u, v});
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
  // s = i / wraps around the major circle, t = j / segments around the tube; the last row and
  // column of cells reach s = 1 and t = 1 on copies of the first ones.
  CornerTexcoords st(m);
  std::size_t c = 0;
  for (int i = 0; i < wraps; ++i)
    for (int j = 0; j < segments; ++j) {
      const float s0 = float(i) / float(wraps), s1 = float(i + 1) / float(wraps);
      const float t0 = float(j) / float(segments), t1 = float(j + 1) / float(segments);
      for (glm::vec2 uv : {glm::vec2(s0, t0), glm::vec2(s1, t0), glm::vec2(s1, t1), glm::vec2(s0, t0), glm::vec2(s1, t1),
                           glm::vec2(s0, t1)})
        st.set(c++, uv);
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
  out.materials = mesh.materials;
  out.materialNames = mesh.materialNames;
  out.droppedTriangles = mesh.droppedTriangles;
  const bool materials = mesh.hasMaterials();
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
      if (materials) out.vertexMaterial.push_back(mesh.vertexMaterial[mesh.indices[t + std::size_t(k)]]);
      if (mesh.hasColors()) out.colors.push_back(mesh.colors[mesh.indices[t + std::size_t(k)]]);
      if (mesh.hasTexcoords()) out.texcoords.push_back(mesh.texcoords[mesh.indices[t + std::size_t(k)]]);
    }
  }
  out.colorMaterial = mesh.colorMaterial;
  return out;
}

Mesh makeCube(glm::vec3 size) {
  GLINT_CHECK(size.x > 0.0f && size.y > 0.0f && size.z > 0.0f);
  Mesh m;
  const glm::vec3 h = 0.5f * size;
  // Face of normal s*e_a: tangents u = e_(a+1), v = e_(a+2) (u x v = e_a), swapped when s < 0, so
  // the corners -u-v, +u-v, +u+v, -u+v run counter-clockwise seen from outside.
  for (int a = 0; a < 3; ++a)
    for (float s : {1.0f, -1.0f}) {
      glm::vec3 n(0.0f), u(0.0f), v(0.0f);
      n[a] = s;
      u[(a + 1) % 3] = 1.0f;
      v[(a + 2) % 3] = 1.0f;
      if (s < 0.0f) std::swap(u, v);
      const std::uint32_t base = std::uint32_t(m.positions.size());
      for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
        const glm::vec3 p = h * (n + c.x * u + c.y * v);
        m.positions.push_back(p);
        m.normals.push_back(n);
        // Each face shows the image upright and unmirrored seen from outside: the sides with +y
        // up, the top with -z up, the bottom with +z up (docs/scene-format.md#texture-coordinates).
        const glm::dvec3 q(p), d(size);
        glm::vec2 st;
        if (a == 0) st = planar(-s * q.z, d.z, q.y, d.y);       // +x: s along -z; -x: along +z
        else if (a == 2) st = planar(s * q.x, d.x, q.y, d.y);   // +z: s along +x; -z: along -x
        else st = planar(q.x, d.x, -s * q.z, d.z);              // +y: t along -z; -y: along +z
        m.texcoords.push_back(st);
      }
      m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
  return m;
}

namespace {

// cos and sin of 2*pi*i/segments for i in [0, segments), computed once so the ring closes exactly.
std::vector<glm::dvec2> unitCircle(int segments) {
  std::vector<glm::dvec2> ring(static_cast<std::size_t>(segments));
  const double twoPi = 6.283185307179586;
  for (int i = 0; i < segments; ++i) {
    double phi = twoPi * i / segments;
    ring[std::size_t(i)] = {std::cos(phi), std::sin(phi)};
  }
  return ring;
}

// A fan cap at height y with face normal (0, ny, 0), ny = +-1; counter-clockwise seen from ny.
void addCap(Mesh& m, const std::vector<glm::dvec2>& ring, float radius, float y, float ny) {
  const std::uint32_t centre = std::uint32_t(m.positions.size());
  const glm::vec3 n(0.0f, ny, 0.0f);
  // Planar texture coordinates, as the cube's top (ny > 0) and bottom faces: s along +x, t along
  // -z on the top and +z on the bottom.
  m.positions.push_back({0.0f, y, 0.0f});
  m.normals.push_back(n);
  m.texcoords.push_back({0.5f, 0.5f});
  for (const glm::dvec2& cs : ring) {
    m.positions.push_back({float(radius * cs.x), y, float(radius * cs.y)});
    m.normals.push_back(n);
    m.texcoords.push_back(planar(cs.x, 2.0, -ny * cs.y, 2.0));
  }
  const std::uint32_t segments = std::uint32_t(ring.size());
  for (std::uint32_t i = 0; i < segments; ++i) {
    std::uint32_t a = centre + 1 + i, b = centre + 1 + (i + 1) % segments;
    // (c, p_i, p_i+1) has normal along -y: cross(p_i, p_i+1).y = sin(phi_i - phi_i+1) < 0.
    if (ny < 0.0f) m.indices.insert(m.indices.end(), {centre, a, b});
    else m.indices.insert(m.indices.end(), {centre, b, a});
  }
}

}  // namespace

Mesh makeCylinder(float radius, float height, int segments, bool open) {
  GLINT_CHECK(radius > 0.0f && height > 0.0f && segments >= 3 && segments <= kMaxShapeSegments);
  Mesh m;
  const auto ring = unitCircle(segments);
  const float y0 = -0.5f * height, y1 = 0.5f * height;
  // Side: vertex 2i on the bottom ring, 2i+1 on the top, both with the radial normal.
  for (const glm::dvec2& cs : ring) {
    glm::vec3 n(float(cs.x), 0.0f, float(cs.y));
    m.positions.push_back({float(radius * cs.x), y0, float(radius * cs.y)});
    m.normals.push_back(n);
    m.positions.push_back({float(radius * cs.x), y1, float(radius * cs.y)});
    m.normals.push_back(n);
    m.texcoords.resize(m.positions.size());  // set below
  }
  const std::uint32_t s = std::uint32_t(segments);
  for (std::uint32_t i = 0; i < s; ++i) {
    std::uint32_t b0 = 2 * i, t0 = b0 + 1, b1 = 2 * ((i + 1) % s), t1 = b1 + 1;
    // cross(t0 - b0, t1 - b0) = h * (dz, 0, -dx): radial, outward, for phi increasing.
    m.indices.insert(m.indices.end(), {b0, t0, t1, b0, t1, b1});
  }
  if (!open) {
    addCap(m, ring, radius, y0, -1.0f);
    addCap(m, ring, radius, y1, 1.0f);
  }
  // The side: s = longitudeS (1 - i / segments at vertex column i; the last quad ends on a copy of
  // column 0 at s = 0), t = 0 at the bottom and 1 at the top.
  CornerTexcoords st(m);
  for (std::uint32_t i = 0; i < s; ++i) {
    const float sa = float(s - i) / float(s), sb = float(s - i - 1) / float(s);
    const glm::vec2 b0(sa, 0.0f), t0(sa, 1.0f), b1(sb, 0.0f), t1(sb, 1.0f);
    std::size_t c = 6 * std::size_t(i);
    for (glm::vec2 uv : {b0, t0, t1, b0, t1, b1}) st.set(c++, uv);
  }
  return m;
}

Mesh makeCone(float radius, float height, int segments, bool open) {
  GLINT_CHECK(radius > 0.0f && height > 0.0f && segments >= 3 && segments <= kMaxShapeSegments);
  Mesh m;
  const auto ring = unitCircle(segments);
  const double r = radius, h = height, len = std::sqrt(h * h + r * r);
  const float y0 = -0.5f * height, y1 = 0.5f * height;
  // The surface (r (1 - t) cos phi, y0 + h t, r (1 - t) sin phi) has d/dt x d/dphi along
  // (h cos phi, r, h sin phi): the normal is the same along each generator, apex included.
  auto sideNormal = [&](double c, double sn) { return glm::vec3(glm::dvec3(h * c, r, h * sn) / len); };
  for (const glm::dvec2& cs : ring) {
    m.positions.push_back({float(r * cs.x), y0, float(r * cs.y)});
    m.normals.push_back(sideNormal(cs.x, cs.y));
    m.texcoords.emplace_back();  // set below
  }
  const double twoPi = 6.283185307179586;
  const std::uint32_t s = std::uint32_t(segments);
  for (std::uint32_t i = 0; i < s; ++i) {
    // The apex is split: each side triangle's apex carries the normal at its middle angle.
    double mid = twoPi * (double(i) + 0.5) / segments;
    std::uint32_t apex = std::uint32_t(m.positions.size());
    m.positions.push_back({0.0f, y1, 0.0f});
    m.normals.push_back(sideNormal(std::cos(mid), std::sin(mid)));
    m.texcoords.emplace_back();  // set below
    // cross(apex - b0, b1 - b0) = r dphi (h cos phi, r, h sin phi) to first order: outward.
    m.indices.insert(m.indices.end(), {i, apex, (i + 1) % s});
  }
  if (!open) addCap(m, ring, radius, y0, -1.0f);
  // The side: s = longitudeS as on the cylinder, t = 0 on the base ring, 1 at the apex (whose copy
  // per triangle takes the middle s).
  CornerTexcoords st(m);
  for (std::uint32_t i = 0; i < s; ++i) {
    const float sa = float(s - i) / float(s), sb = float(s - i - 1) / float(s);
    const float mid = float((double(s - i) - 0.5) / double(s));
    std::size_t c = 3 * std::size_t(i);
    for (glm::vec2 uv : {glm::vec2(sa, 0.0f), glm::vec2(mid, 1.0f), glm::vec2(sb, 0.0f)}) st.set(c++, uv);
  }
  return m;
}

Mesh smoothNormals(const Mesh& mesh, float creaseAngleDegrees) {
  GLINT_CHECK(creaseAngleDegrees >= 0.0f && creaseAngleDegrees <= 180.0f);
  constexpr std::uint32_t kNone = ~std::uint32_t(0);
  GLINT_CHECK(mesh.indices.size() < std::size_t(kNone));
  const bool materials = mesh.hasMaterials();
  const bool colors = mesh.hasColors();
  const bool texcoords = mesh.hasTexcoords();

  // Positions welded by exact bits: pid[v] for each input vertex.
  std::vector<std::uint32_t> pid(mesh.positions.size());
  std::size_t positions = 0;
  {
    std::vector<std::pair<PosKey, std::uint32_t>> sorted(mesh.positions.size());
    for (std::size_t v = 0; v < sorted.size(); ++v) sorted[v] = {keyOf(mesh.positions[v]), std::uint32_t(v)};
    std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) {
      return std::tie(a.first.x, a.first.y, a.first.z, a.second) < std::tie(b.first.x, b.first.y, b.first.z, b.second);
    });
    for (std::size_t i = 0; i < sorted.size(); ++i) {
      if (i > 0 && !(sorted[i].first == sorted[i - 1].first)) ++positions;
      pid[sorted[i].second] = std::uint32_t(positions);
    }
    if (!sorted.empty()) ++positions;
  }

  // Kept triangles (first index in mesh.indices) and their unit normals; zero-area ones are dropped.
  std::vector<std::uint32_t> tri;
  std::vector<glm::dvec3> faceN;  // double: the crease test resolves angles far below a degree
  tri.reserve(mesh.triangleCount());
  faceN.reserve(mesh.triangleCount());
  std::size_t dropped = 0;
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    glm::dvec3 a(mesh.positions[mesh.indices[t]]), b(mesh.positions[mesh.indices[t + 1]]), c(mesh.positions[mesh.indices[t + 2]]);
    glm::dvec3 n = glm::cross(b - a, c - a);
    double len = glm::length(n);
    if (!(len > 0.0) || !std::isfinite(len)) {
      ++dropped;
      continue;
    }
    tri.push_back(std::uint32_t(t));
    faceN.push_back(n / len);
  }
  // Corner c = 3 * kept triangle + k; its triangle's edges run prev(c) -> c -> next(c).
  const std::size_t corners = 3 * tri.size();
  auto vertexOf = [&](std::size_t c) { return mesh.indices[tri[c / 3] + c % 3]; };
  auto next = [](std::size_t c) { return c - c % 3 + (c % 3 + 1) % 3; };
  auto prev = [](std::size_t c) { return c - c % 3 + (c % 3 + 2) % 3; };

  // The corners at each position (its fan), in corner order.
  std::vector<std::uint32_t> fanStart(positions + 1, 0), fan(corners);
  for (std::size_t c = 0; c < corners; ++c) ++fanStart[pid[vertexOf(c)] + 1];
  for (std::size_t p = 0; p < positions; ++p) fanStart[p + 1] += fanStart[p];
  {
    std::vector<std::uint32_t> fill(fanStart.begin(), fanStart.end() - 1);
    for (std::size_t c = 0; c < corners; ++c) fan[fill[pid[vertexOf(c)]]++] = std::uint32_t(c);
  }

  // Each fan on its own. Its corners are joined across the smooth edges around the position: the
  // edge to a neighbouring position q is smooth when exactly one triangle runs it outwards (p -> q)
  // and one inwards (q -> p) and their normals are within the crease angle. The joined sets are the
  // smoothing groups; each gets one angle-weighted normal and one vertex per material.
  const double cosCrease = std::cos(double(creaseAngleDegrees) * 3.14159265358979323846 / 180.0);
  std::vector<std::uint32_t> cornerVertex(corners);
  std::vector<glm::vec3> vertexNormal;
  std::vector<std::uint32_t> vertexSource;  // the input vertex each new vertex copies
  vertexNormal.reserve(mesh.positions.size());
  vertexSource.reserve(mesh.positions.size());
  struct Use {
    std::uint32_t neighbour, inward, local;  // inward: the triangle runs neighbour -> this position
    bool operator<(const Use& o) const { return std::tie(neighbour, inward, local) < std::tie(o.neighbour, o.inward, o.local); }
  };
  std::vector<Use> uses;
  std::vector<std::uint32_t> parent, rootVertex;
  std::vector<glm::dvec3> sum;
  std::vector<double> weight;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> others;  // (group, vertex) after a group's first
  auto newVertex = [&](std::uint32_t source, const glm::vec3& n) {
    vertexNormal.push_back(n);
    vertexSource.push_back(source);
    return std::uint32_t(vertexNormal.size() - 1);
  };
  for (std::size_t p = 0; p < positions; ++p) {
    const std::uint32_t* at = fan.data() + fanStart[p];
    const std::uint32_t k = fanStart[p + 1] - fanStart[p];
    uses.clear();
    for (std::uint32_t a = 0; a < k; ++a) {
      uses.push_back({pid[vertexOf(next(at[a]))], 0, a});
      uses.push_back({pid[vertexOf(prev(at[a]))], 1, a});
    }
    std::sort(uses.begin(), uses.end());
    parent.resize(k);
    for (std::uint32_t a = 0; a < k; ++a) parent[a] = a;
    auto find = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    for (std::size_t i = 0; i < uses.size();) {
      std::size_t j = i + 1;
      while (j < uses.size() && uses[j].neighbour == uses[i].neighbour) ++j;
      // Anything but one outward and one inward use is sharp: an open edge (one triangle), a
      // non-manifold one (three or more) or two triangles wound inconsistently (both one way).
      // Sharp only when the angle is above the crease: faces exactly at it (a 90 degree hinge at a
      // 90 degree crease) are smooth, so the rounding of cos(90 degrees) = 6e-17 is allowed for.
      if (j - i == 2 && uses[i].inward == 0 && uses[i + 1].inward == 1) {
        std::uint32_t a = uses[i].local, b = uses[i + 1].local;
        if (glm::dot(faceN[at[a] / 3], faceN[at[b] / 3]) >= cosCrease - 1e-12) {
          std::uint32_t ra = find(a), rb = find(b);
          if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);  // the root stays the first corner
        }
      }
      i = j;
    }
    // Angle-weighted sums per group (Thurmer & Wuthrich 1998), in corner order: deterministic.
    sum.assign(k, glm::dvec3(0.0));
    weight.assign(k, 0.0);
    for (std::uint32_t a = 0; a < k; ++a) {
      const std::size_t c = at[a];
      const glm::dvec3 o(mesh.positions[vertexOf(c)]);
      const glm::dvec3 e1 = glm::dvec3(mesh.positions[vertexOf(next(c))]) - o, e2 = glm::dvec3(mesh.positions[vertexOf(prev(c))]) - o;
      const double angle = std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));  // stable for any angle
      const std::uint32_t r = find(a);
      sum[r] += angle * faceN[c / 3];
      weight[r] += angle;
    }
    rootVertex.assign(k, kNone);
    others.clear();
    for (std::uint32_t a = 0; a < k; ++a) {
      const std::size_t c = at[a];
      const std::uint32_t v = vertexOf(c), r = find(a);
      const double len = glm::length(sum[r]);
      if (!(len > 1e-6 * weight[r])) {  // normals that cancel (triangles back to back): the face's own
        cornerVertex[c] = newVertex(v, glm::vec3(faceN[c / 3]));
        continue;
      }
      const glm::vec3 n(sum[r] / len);
      if (rootVertex[r] == kNone) rootVertex[r] = newVertex(v, n);
      std::uint32_t& chosen = cornerVertex[c] = rootVertex[r];
      // One vertex per material, colour and texture coordinates within the group (they differ
      // where the file's vertices at this position do, and along a shape's texture seams).
      auto same = [&](std::uint32_t a, std::uint32_t b) {
        return (!materials || mesh.vertexMaterial[a] == mesh.vertexMaterial[b]) && (!colors || mesh.colors[a] == mesh.colors[b]) &&
               (!texcoords || mesh.texcoords[a] == mesh.texcoords[b]);
      };
      if (!same(vertexSource[chosen], v)) {
        std::uint32_t found = kNone;
        for (const auto& [group, vertex] : others)
          if (group == r && same(vertexSource[vertex], v)) found = vertex;
        if (found == kNone) {
          found = newVertex(v, n);
          others.push_back({r, found});
        }
        chosen = found;
      }
    }
  }

  // The new vertices numbered in the order the triangles first use them.
  Mesh out;
  out.materials = mesh.materials;
  out.materialNames = mesh.materialNames;
  out.droppedTriangles = mesh.droppedTriangles + dropped;
  out.positions.reserve(vertexNormal.size());
  out.normals.reserve(vertexNormal.size());
  out.indices.reserve(corners);
  std::vector<std::uint32_t> renumber(vertexNormal.size(), kNone);
  for (std::size_t c = 0; c < corners; ++c) {
    std::uint32_t& id = renumber[cornerVertex[c]];
    if (id == kNone) {
      id = std::uint32_t(out.positions.size());
      const std::uint32_t v = vertexSource[cornerVertex[c]];
      out.positions.push_back(mesh.positions[v]);
      out.normals.push_back(vertexNormal[cornerVertex[c]]);
      if (materials) out.vertexMaterial.push_back(mesh.vertexMaterial[v]);
      if (colors) out.colors.push_back(mesh.colors[v]);
      if (texcoords) out.texcoords.push_back(mesh.texcoords[v]);
    }
    out.indices.push_back(id);
  }
  out.colorMaterial = mesh.colorMaterial;
  return out;
}

}  // namespace glint

namespace glint {

namespace {

// A unit vector perpendicular to unit n (any, chosen from n alone).
glm::vec3 perpendicularTo(const glm::vec3& n) {
  const glm::vec3 a = std::fabs(n.x) < 0.9f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
  const glm::vec3 t = glm::cross(n, a);
  const float len = glm::length(t);
  return len > 0.0f ? t / len : glm::vec3(1.0f, 0.0f, 0.0f);
}

}  // namespace

void generateTangents(Mesh& mesh) {
  mesh.tangents.clear();
  if (!mesh.hasTexcoords() || mesh.normals.size() != mesh.positions.size()) return;
  const std::size_t n = mesh.positions.size();
  std::vector<glm::dvec3> sumS(n, glm::dvec3(0.0)), sumT(n, glm::dvec3(0.0));
  for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
    const std::uint32_t v[3] = {mesh.indices[i], mesh.indices[i + 1], mesh.indices[i + 2]};
    const glm::dvec3 p0(mesh.positions[v[0]]), e1 = glm::dvec3(mesh.positions[v[1]]) - p0,
        e2 = glm::dvec3(mesh.positions[v[2]]) - p0;
    const glm::dvec2 t0(mesh.texcoords[v[0]]), d1 = glm::dvec2(mesh.texcoords[v[1]]) - t0,
        d2 = glm::dvec2(mesh.texcoords[v[2]]) - t0;
    // e1 = d1.s dP/ds + d1.t dP/dt, e2 likewise: solved, times the determinant's sign and
    // magnitude (the triangle's doubled (s, t) area), which weights it.
    const double det = d1.x * d2.y - d2.x * d1.y;
    if (det == 0.0) continue;
    const double sign = det > 0.0 ? 1.0 : -1.0;
    const glm::dvec3 ds = (e1 * d2.y - e2 * d1.y) * sign, dt = (e2 * d1.x - e1 * d2.x) * sign;
    for (std::uint32_t k : v) {
      sumS[k] += ds;
      sumT[k] += dt;
    }
  }
  mesh.tangents.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const glm::dvec3 nn(mesh.normals[k]);
    const glm::dvec3 t = sumS[k] - nn * glm::dot(nn, sumS[k]);
    const double len = glm::length(t);
    if (!(len > 1e-12 * (glm::length(sumS[k]) + 1e-30))) {
      mesh.tangents[k] = glm::vec4(perpendicularTo(mesh.normals[k]), 1.0f);
      continue;
    }
    const glm::dvec3 tu = t / len;
    const float w = glm::dot(glm::cross(nn, tu), sumT[k]) >= 0.0 ? 1.0f : -1.0f;
    mesh.tangents[k] = glm::vec4(glm::vec3(tu), w);
  }
}

}  // namespace glint
