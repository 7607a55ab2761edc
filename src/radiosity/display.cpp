#include "radiosity/display.h"

#include <glint/error.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace glint::radiosity {

namespace {

constexpr double kCosCrease = 0.5;  // 60°

// Vertices of one object hashed in cubic cells at every power-of-two scale, so that an edge of
// any length finds the vertices near it in at most 2 x 2 x 2 cells of its own scale.
class VertexGrid {
public:
  VertexGrid(const std::vector<glm::vec3>& positions, double finest, int levels) : positions_(positions), finest_(finest), levels_(levels) {}

  void insert(std::uint32_t object, std::uint32_t v) {
    for (int level = 0; level < levels_; ++level) cells_[key(object, level, cellOf(positions_[v], level))].push_back(v);
  }

  // Every vertex in the cells that the segment a-b's bounding box touches, at the finest level
  // whose cells are at least as large as the segment.
  template <class Fn>
  void near(std::uint32_t object, const glm::vec3& a, const glm::vec3& b, Fn&& fn) const {
    const double len = glm::length(glm::dvec3(b) - glm::dvec3(a));
    int level = 0;
    while (level + 1 < levels_ && finest_ * std::ldexp(1.0, level) < len) ++level;
    const glm::ivec3 lo = cellOf(glm::min(a, b), level), hi = cellOf(glm::max(a, b), level);
    for (int x = lo.x; x <= hi.x; ++x)
      for (int y = lo.y; y <= hi.y; ++y)
        for (int z = lo.z; z <= hi.z; ++z) {
          const auto it = cells_.find(key(object, level, {x, y, z}));
          if (it == cells_.end()) continue;
          for (std::uint32_t v : it->second) fn(v);
        }
  }

private:
  glm::ivec3 cellOf(const glm::vec3& p, int level) const {
    const double size = finest_ * std::ldexp(1.0, level);
    return glm::ivec3(int(std::floor(double(p.x) / size)), int(std::floor(double(p.y) / size)), int(std::floor(double(p.z) / size)));
  }
  static std::uint64_t key(std::uint32_t object, int level, const glm::ivec3& c) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (std::uint64_t x : {std::uint64_t(object), std::uint64_t(level), std::uint64_t(std::uint32_t(c.x)), std::uint64_t(std::uint32_t(c.y)),
                            std::uint64_t(std::uint32_t(c.z))}) {
      h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
      h *= 0xbf58476d1ce4e5b9ull;
    }
    return h;  // a collision only puts another cell's vertices into the candidates; the test below decides
  }
  const std::vector<glm::vec3>& positions_;
  double finest_;
  int levels_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

}  // namespace

RadiositySolution displaySolution(const PatchMesh& mesh, const std::vector<glm::dvec3>& radiosity) {
  if (radiosity.size() != mesh.elements.size()) throw Error("", "", "radiosity: one radiosity per element is needed");
  const std::size_t nv = mesh.positions.size(), ne = mesh.elements.size();
  // The elements with each vertex as a corner; the finest and longest element edges.
  std::vector<std::vector<std::uint32_t>> corners(nv);
  std::vector<std::uint32_t> vertexObject(nv, 0xFFFFFFFFu);
  double shortest = INFINITY, longest = 0.0;
  for (std::size_t i = 0; i < ne; ++i) {
    const Element& e = mesh.elements[i];
    for (int k = 0; k < e.vertexCount; ++k) {
      const std::uint32_t v = e.vertexIndex[std::size_t(k)];
      corners[v].push_back(std::uint32_t(i));
      vertexObject[v] = e.object;
      const double len = glm::length(glm::dvec3(e.vertices[std::size_t((k + 1) % e.vertexCount)]) - glm::dvec3(e.vertices[std::size_t(k)]));
      if (len > 0.0) shortest = std::min(shortest, len), longest = std::max(longest, len);
    }
  }
  RadiositySolution out;
  out.elements = std::uint32_t(ne);
  if (ne == 0) return out;
  const auto alike = [&](std::uint32_t a, std::uint32_t b) {
    return glm::dot(glm::dvec3(mesh.elements[a].normal), glm::dvec3(mesh.elements[b].normal)) >= kCosCrease;
  };
  // Cells finer than the shortest edge would only cost memory; a sliver's edge does not need them.
  const double finest = std::max(shortest, longest * std::ldexp(1.0, -20));
  int levels = 1;
  while (finest * std::ldexp(1.0, levels - 1) < longest) ++levels;
  VertexGrid grid(mesh.positions, finest, levels);
  for (std::uint32_t v = 0; v < nv; ++v)
    if (vertexObject[v] != 0xFFFFFFFFu) grid.insert(vertexObject[v], v);

  // T-vertices per element edge, in order along the edge: a vertex of the same object on the
  // edge, corner of an element on the same side of any crease.
  std::vector<std::vector<std::uint32_t>> edgePoints(ne * 4);
  std::vector<std::vector<std::uint32_t>> touches = corners;  // corners, then the elements with v on an edge
  std::vector<std::pair<double, std::uint32_t>> found;
  for (std::size_t i = 0; i < ne; ++i) {
    const Element& e = mesh.elements[i];
    for (int k = 0; k < e.vertexCount; ++k) {
      const std::uint32_t v0 = e.vertexIndex[std::size_t(k)], v1 = e.vertexIndex[std::size_t((k + 1) % e.vertexCount)];
      const glm::dvec3 a(mesh.positions[v0]), c(mesh.positions[v1]);
      const glm::dvec3 d = c - a;
      const double len2 = glm::dot(d, d);
      if (!(len2 > 0.0)) continue;
      found.clear();
      grid.near(e.object, mesh.positions[v0], mesh.positions[v1], [&](std::uint32_t v) {
        if (v == v0 || v == v1) return;
        const glm::dvec3 p(mesh.positions[v]);
        const double t = glm::dot(p - a, d) / len2;
        if (!(t > 1e-6 && t < 1.0 - 1e-6)) return;
        const glm::dvec3 off = p - (a + t * d);
        if (!(glm::dot(off, off) <= 1e-10 * len2)) return;  // within 1e-5 of the edge's length
        if (std::none_of(corners[v].begin(), corners[v].end(), [&](std::uint32_t f) { return alike(f, std::uint32_t(i)); })) return;
        found.emplace_back(t, v);
      });
      std::sort(found.begin(), found.end());
      found.erase(std::unique(found.begin(), found.end(), [](const auto& x, const auto& y) { return x.second == y.second; }),
                  found.end());
      auto& points = edgePoints[i * 4 + std::size_t(k)];
      for (const auto& [t, v] : found) {
        points.push_back(v);
        touches[v].push_back(std::uint32_t(i));
      }
    }
  }

  // A vertex where a crease meets gets one display vertex per side: its touching elements grouped
  // by normal (each joins the first group whose first element is within 60°), each group's
  // radiance the area-weighted mean of its elements' B/π.
  struct Group {
    std::uint32_t seed, vertex;
  };
  std::vector<std::vector<Group>> groups(nv);
  for (std::uint32_t v = 0; v < nv; ++v) {
    std::vector<glm::dvec3> sums;
    std::vector<double> weights;
    for (std::uint32_t i : touches[v]) {
      std::size_t g = 0;
      while (g < groups[v].size() && !alike(groups[v][g].seed, i)) ++g;
      if (g == groups[v].size()) {
        groups[v].push_back({i, std::uint32_t(out.positions.size())});
        out.positions.push_back(mesh.positions[v]);
        sums.emplace_back(0.0);
        weights.push_back(0.0);
      }
      sums[g] += mesh.elements[i].area * radiosity[i] / std::numbers::pi;
      weights[g] += mesh.elements[i].area;
    }
    for (std::size_t g = 0; g < groups[v].size(); ++g) out.radiance.push_back(glm::vec3(weights[g] > 0.0 ? sums[g] / weights[g] : glm::dvec3(0.0)));
  }
  const auto displayVertex = [&](std::uint32_t v, std::uint32_t element) {
    for (const Group& g : groups[v])
      if (alike(g.seed, element)) return g.vertex;
    return groups[v].front().vertex;  // unreachable: the element touches v, so some group is alike
  };

  for (std::size_t i = 0; i < ne; ++i) {
    const Element& e = mesh.elements[i];
    const std::uint32_t el = std::uint32_t(i);
    std::vector<std::uint32_t> ring;
    for (int k = 0; k < e.vertexCount; ++k) {
      ring.push_back(displayVertex(e.vertexIndex[std::size_t(k)], el));
      for (std::uint32_t v : edgePoints[i * 4 + std::size_t(k)]) ring.push_back(displayVertex(v, el));
    }
    if (int(ring.size()) == e.vertexCount && e.vertexCount == 3) {
      out.indices.insert(out.indices.end(), ring.begin(), ring.end());
      out.element.push_back(el);
      continue;
    }
    // A fan around the centroid (convex element: every fan triangle keeps the element's winding),
    // the centre's radiance the mean of the corners'.
    glm::dvec3 centre(0.0), value(0.0);
    for (int k = 0; k < e.vertexCount; ++k) {
      centre += glm::dvec3(mesh.positions[e.vertexIndex[std::size_t(k)]]);
      value += glm::dvec3(out.radiance[displayVertex(e.vertexIndex[std::size_t(k)], el)]);
    }
    const std::uint32_t c = std::uint32_t(out.positions.size());
    out.positions.push_back(glm::vec3(centre / double(e.vertexCount)));
    out.radiance.push_back(glm::vec3(value / double(e.vertexCount)));
    for (std::size_t k = 0; k < ring.size(); ++k) {
      out.indices.insert(out.indices.end(), {c, ring[k], ring[(k + 1) % ring.size()]});
      out.element.push_back(el);
    }
  }
  return out;
}

}  // namespace glint::radiosity
