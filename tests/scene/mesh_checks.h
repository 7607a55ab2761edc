// Geometric facts about a triangle mesh, computed independently of the code that built it.
#pragma once
#include <glint/scene.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

namespace glint::testing {

inline void expectVec3(const glm::vec3& v, float x, float y, float z, float tol = 1e-5f) {
  EXPECT_NEAR(v.x, x, tol);
  EXPECT_NEAR(v.y, y, tol);
  EXPECT_NEAR(v.z, z, tol);
}
// EXPECT_VEC3(v, x, y, z[, tol]) names the expression on failure.
#define EXPECT_VEC3(v, ...)       \
  do {                            \
    SCOPED_TRACE(#v);             \
    expectVec3((v), __VA_ARGS__); \
  } while (0)

// Corner k of triangle tri: its position and its normal.
inline glm::vec3 corner(const Mesh& m, std::size_t tri, int k) { return m.positions[m.indices[3 * tri + std::size_t(k)]]; }
inline glm::vec3 cornerNormal(const Mesh& m, std::size_t tri, int k) { return m.normals[m.indices[3 * tri + std::size_t(k)]]; }

// Signed volume by the divergence theorem: V = (1/6) sum over triangles (a, b, c) of a . (b x c).
// Positive for a closed mesh whose triangles run counter-clockwise seen from outside.
inline double signedVolume(const Mesh& m) {
  double v = 0.0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
    v += glm::dot(a, glm::cross(b, c));
  }
  return v / 6.0;
}

inline double surfaceArea(const Mesh& m) {
  double area = 0.0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    glm::dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
    area += 0.5 * glm::length(glm::cross(b - a, c - a));
  }
  return area;
}

using PointKey = std::array<float, 3>;
inline PointKey pointKey(const glm::vec3& p) { return {p.x + 0.0f, p.y + 0.0f, p.z + 0.0f}; }  // -0 -> +0

// Directed edges by position (vertices split for their normals still share positions): how many
// triangles traverse each.
inline std::map<std::pair<PointKey, PointKey>, int> directedEdges(const Mesh& m) {
  std::map<std::pair<PointKey, PointKey>, int> edges;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k)
      ++edges[{pointKey(m.positions[m.indices[t + std::size_t(k)]]), pointKey(m.positions[m.indices[t + std::size_t((k + 1) % 3)]])}];
  return edges;
}

// "" when every edge is traversed exactly once in each direction (closed and consistently
// oriented); otherwise a description of the first offending edge.
inline std::string closedProblem(const Mesh& m) {
  auto edges = directedEdges(m);
  for (const auto& [e, count] : edges) {
    auto name = [&] {
      return "(" + std::to_string(e.first[0]) + "," + std::to_string(e.first[1]) + "," + std::to_string(e.first[2]) + ")->(" +
             std::to_string(e.second[0]) + "," + std::to_string(e.second[1]) + "," + std::to_string(e.second[2]) + ")";
    };
    if (count != 1) return "edge " + name() + " is traversed " + std::to_string(count) + " times";
    auto rev = edges.find({e.second, e.first});
    if (rev == edges.end()) return "edge " + name() + " has no opposite (open)";
  }
  return "";
}

// The number of directed edges (by position) with no opposite: the boundary of an open mesh.
inline std::size_t openEdges(const Mesh& m) {
  auto edges = directedEdges(m);
  std::size_t open = 0;
  for (const auto& [e, count] : edges)
    if (edges.find({e.second, e.first}) == edges.end()) open += std::size_t(count);
  return open;
}

}  // namespace glint::testing
