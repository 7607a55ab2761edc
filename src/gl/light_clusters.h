// Clustered lighting (render.gl.lighting "clustered" and "deferred"): the view frustum cut into a
// grid of clusters — screen tiles of kClusterTileSize pixels by kClusterSlices slices of eye depth,
// exponential between the camera's near and far planes (linear for an orthographic camera) — and
// per cluster the list of lights whose range sphere reaches the cluster's eye-space box. The
// generated shade() loops over its point's list (glsl::clusterLightDeclarations).
#pragma once
#include <glint/lighting.h>
#include <glint/scene.h>

#include <cstdint>
#include <vector>

namespace glint::gl {

// 32 px tiles: at 1024 x 1024 a 32 x 32 grid, small enough that a light of a few dozen pixels'
// reach sits in a handful of tiles, large enough that the CPU pass stays a few milliseconds.
// 16 slices: exponential slices keep clusters roughly cubic in eye space from near to far.
constexpr int kClusterTileSize = 32;
constexpr int kClusterSlices = 16;

struct ClusterGrid {
  int width = 1, height = 1;  // the viewport
  int tileSize = kClusterTileSize;
  int tilesX = 1, tilesY = 1, slices = kClusterSlices;
  float near = 0.1f, far = 100.0f;
  bool linear = false;  // orthographic (or near <= 0): slices linear in eye depth
  float scale = 1.0f;   // slices per unit of log(z / near) (linear: per unit of z - near)
  glm::mat4 clipFromEye{1.0f};

  int clusterCount() const { return tilesX * tilesY * slices; }
  int index(int tx, int ty, int slice) const { return (slice * tilesY + ty) * tilesX + tx; }
  // The slice of eye depth z (-z_eye), as the shader's clusterSlice computes it.
  int slice(float z) const;
  // The eye-space box of cluster (tx, ty, slice): the tile's pixels widened by half a pixel, its
  // depths by a thousandth (the first slice from the eye, the last to past far), so that a point
  // the shader assigns to the cluster lies inside it despite float rounding.
  struct Box {
    glm::vec3 min, max;
  };
  Box box(int tx, int ty, int slice) const;
};
ClusterGrid clusterGrid(const Camera& camera, int width, int height);

// The lists: cells holds (first, count) into indices per cluster, in ClusterGrid::index order,
// then one more pair, every light (vertices outside the grid, and light_culling false). Each list
// is ascending, so that a culled sum adds the same non-zero terms in the same order as the whole.
struct ClusterLists {
  std::vector<std::uint32_t> cells;
  std::vector<std::uint32_t> indices;
  std::size_t maxPerCluster = 0;
};
// A light is in a cluster when it is directional, has no range, or its sphere (range widened by a
// thousandth plus the rounding of eye coordinates) meets the cluster's box. `culling` false
// (render.light_culling): every cluster lists every light, the brute-force reference.
ClusterLists buildClusterLists(const ClusterGrid& grid, const std::vector<EyeLight>& lights, bool culling);
// Whether a light's widened sphere meets a box (the test buildClusterLists applies).
bool lightReaches(const EyeLight& light, const ClusterGrid::Box& box);

}  // namespace glint::gl
