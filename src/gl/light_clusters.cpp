// The cluster grid and its light lists, built on the CPU whenever SceneDraw builds (the camera,
// the lights or the image size changed).
#include "gl/light_clusters.h"

#include <algorithm>
#include <cmath>

namespace glint::gl {

ClusterGrid clusterGrid(const Camera& camera, int width, int height) {
  ClusterGrid g;
  g.width = std::max(width, 1);
  g.height = std::max(height, 1);
  g.tilesX = (g.width + g.tileSize - 1) / g.tileSize;
  g.tilesY = (g.height + g.tileSize - 1) / g.tileSize;
  g.near = camera.near;
  g.far = camera.far;
  g.linear = camera.projection == Projection::Orthographic || !(camera.near > 0.0f) || !(camera.far > camera.near);
  if (g.linear)
    g.scale = camera.far > camera.near ? float(g.slices) / (camera.far - camera.near) : 0.0f;
  else
    g.scale = float(g.slices) / std::log(camera.far / camera.near);
  g.clipFromEye = camera.clipFromEye(width, height);
  return g;
}

int ClusterGrid::slice(float z) const {
  const float s = linear ? (z - near) * scale : (z > near ? std::log(z / near) * scale : 0.0f);
  return std::clamp(int(std::floor(s)), 0, slices - 1);
}

ClusterGrid::Box ClusterGrid::box(int tx, int ty, int s) const {
  // Depths: the slice's bounds, widened (float log and division in the shader round differently).
  auto depthAt = [&](int k) {
    return linear ? near + float(k) / scale : near * std::exp(float(k) / scale);
  };
  float z0 = s == 0 ? (linear ? near - 0.01f * (far - near) : 0.0f) : depthAt(s);
  float z1 = s == slices - 1 ? far + 0.01f * std::abs(far) + 0.01f * (far - near) : depthAt(s + 1);
  if (s != 0) z0 -= 1e-3f * std::abs(z0) + (linear ? 1e-3f / scale : 0.0f);
  if (s != slices - 1) z1 += 1e-3f * std::abs(z1) + (linear ? 1e-3f / scale : 0.0f);
  // The tile in window coordinates, widened by half a pixel, to NDC.
  const float x0 = float(tx * tileSize) - 0.5f, x1 = float((tx + 1) * tileSize) + 0.5f;
  const float y0 = float(ty * tileSize) - 0.5f, y1 = float((ty + 1) * tileSize) + 0.5f;
  const float nx[2] = {2.0f * x0 / float(width) - 1.0f, 2.0f * x1 / float(width) - 1.0f};
  const float ny[2] = {2.0f * y0 / float(height) - 1.0f, 2.0f * y1 / float(height) - 1.0f};
  // The eye point at NDC (x, y) and eye depth z: clip = P p with P's gluPerspective or glOrtho form
  // (P[1][0] = P[0][3] = P[1][3] = 0), so x = (ndc.x w - P[2][0] z_eye - P[3][0]) / P[0][0].
  const glm::mat4& P = clipFromEye;
  Box b{glm::vec3(INFINITY), glm::vec3(-INFINITY)};
  for (float z : {z0, z1}) {
    const float ze = -z, w = P[2][3] * ze + P[3][3];
    for (float x : nx)
      for (float y : ny) {
        const glm::vec3 p((x * w - P[2][0] * ze - P[3][0]) / P[0][0], (y * w - P[2][1] * ze - P[3][1]) / P[1][1], ze);
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
      }
  }
  return b;
}

namespace {

bool unbounded(const EyeLight& l) { return l.directional || !(l.range > 0.0f); }

// The range, widened: a thousandth for the shader's rounding of d / range, and the rounding of
// eye coordinates of the light's and the point's magnitude.
float widenedRange(const EyeLight& l) {
  return l.range * 1.001f + 1e-5f * (glm::length(l.position) + l.range);
}

}  // namespace

bool lightReaches(const EyeLight& l, const ClusterGrid::Box& box) {
  if (unbounded(l)) return true;
  const float r = widenedRange(l);
  const glm::vec3 q = glm::clamp(l.position, box.min, box.max) - l.position;
  return glm::dot(q, q) <= r * r;
}

ClusterLists buildClusterLists(const ClusterGrid& g, const std::vector<EyeLight>& lights, bool culling) {
  ClusterLists out;
  const int n = g.clusterCount();
  out.cells.assign(std::size_t(n + 1) * 2, 0);
  // Every light, at the end of indices: the last cell, and every cell without culling.
  std::vector<std::uint32_t> all(lights.size());
  for (std::size_t i = 0; i < lights.size(); ++i) all[i] = std::uint32_t(i);
  if (!culling) {
    out.indices = all;
    for (int c = 0; c <= n; ++c) out.cells[2 * std::size_t(c) + 1] = std::uint32_t(all.size());
    out.maxPerCluster = all.size();
    return out;
  }
  std::vector<ClusterGrid::Box> boxes(static_cast<std::size_t>(n));
  // Per slice, the x extent of each column of tiles and the y extent of each row: a light is
  // tested only against the tiles whose column and row its widened sphere's box overlaps.
  std::vector<glm::vec2> columns(std::size_t(g.slices * g.tilesX)), rows(std::size_t(g.slices * g.tilesY));
  std::vector<glm::vec2> depths(std::size_t(g.slices));
  for (int s = 0; s < g.slices; ++s) {
    for (int tx = 0; tx < g.tilesX; ++tx) columns[std::size_t(s * g.tilesX + tx)] = glm::vec2(INFINITY, -INFINITY);
    for (int ty = 0; ty < g.tilesY; ++ty) rows[std::size_t(s * g.tilesY + ty)] = glm::vec2(INFINITY, -INFINITY);
    depths[std::size_t(s)] = glm::vec2(INFINITY, -INFINITY);
    for (int ty = 0; ty < g.tilesY; ++ty)
      for (int tx = 0; tx < g.tilesX; ++tx) {
        const ClusterGrid::Box b = g.box(tx, ty, s);
        boxes[std::size_t(g.index(tx, ty, s))] = b;
        glm::vec2& c = columns[std::size_t(s * g.tilesX + tx)];
        c = glm::vec2(std::min(c.x, b.min.x), std::max(c.y, b.max.x));
        glm::vec2& r = rows[std::size_t(s * g.tilesY + ty)];
        r = glm::vec2(std::min(r.x, b.min.y), std::max(r.y, b.max.y));
        glm::vec2& d = depths[std::size_t(s)];
        d = glm::vec2(std::min(d.x, b.min.z), std::max(d.y, b.max.z));
      }
  }
  std::vector<std::vector<std::uint32_t>> lists(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const EyeLight& l = lights[i];
    const bool everywhere = unbounded(l);
    const float r = everywhere ? 0.0f : widenedRange(l);
    const glm::vec3 c = l.position;
    for (int s = 0; s < g.slices; ++s) {
      const glm::vec2 d = depths[std::size_t(s)];
      if (!everywhere && (c.z + r < d.x || c.z - r > d.y)) continue;
      for (int ty = 0; ty < g.tilesY; ++ty) {
        const glm::vec2 ry = rows[std::size_t(s * g.tilesY + ty)];
        if (!everywhere && (c.y + r < ry.x || c.y - r > ry.y)) continue;
        for (int tx = 0; tx < g.tilesX; ++tx) {
          const glm::vec2 cx = columns[std::size_t(s * g.tilesX + tx)];
          if (!everywhere && (c.x + r < cx.x || c.x - r > cx.y)) continue;
          const int k = g.index(tx, ty, s);
          if (everywhere || lightReaches(l, boxes[std::size_t(k)])) lists[std::size_t(k)].push_back(std::uint32_t(i));
        }
      }
    }
  }
  for (int k = 0; k < n; ++k) {
    const std::vector<std::uint32_t>& list = lists[std::size_t(k)];
    out.cells[2 * std::size_t(k)] = std::uint32_t(out.indices.size());
    out.cells[2 * std::size_t(k) + 1] = std::uint32_t(list.size());
    out.indices.insert(out.indices.end(), list.begin(), list.end());
    out.maxPerCluster = std::max(out.maxPerCluster, list.size());
  }
  out.cells[2 * std::size_t(n)] = std::uint32_t(out.indices.size());
  out.cells[2 * std::size_t(n) + 1] = std::uint32_t(all.size());
  out.indices.insert(out.indices.end(), all.begin(), all.end());
  return out;
}

}  // namespace glint::gl
