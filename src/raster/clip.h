// Clipping in homogeneous clip space against the six planes -w <= x, y, z <= w (OpenGL 2.1 §2.12).
#pragma once
#include <glm/glm.hpp>

namespace glint {

// Flat and Gouraud: two-sided primary colours (8), textured with separate specular two-sided
// secondary colours (6), texture coordinates (2), the fog coordinate; Phong: position, normal,
// colour, texture coordinates (12).
constexpr int kMaxVaryings = 17;
// A triangle clipped by 6 planes has at most 3 + 6 vertices.
constexpr int kMaxClipVertices = 9;

struct ClipVertex {
  glm::vec4 pos;            // clip coordinates
  float var[kMaxVaryings];  // attributes, interpolated linearly in clip space (§2.12)
};

// Bit i set when the vertex is outside plane i.
unsigned outcode(const glm::vec4& p);

// Sutherland-Hodgman against all planes in `planes` (outcode bits). Returns the vertex count of the
// clipped convex polygon (0 when nothing is left); the polygon keeps the input's winding.
int clipPolygon(const ClipVertex in[3], int varyings, unsigned planes, ClipVertex out[kMaxClipVertices]);

// The same polygon (the same vertices, bit for bit), with per output vertex k the flags of
// polygon mode: kEdgeOriginal when the edge from vertex k to k + 1 is (a piece of) an input edge,
// not one along a clip plane; kVertexOriginal when vertex k is an input vertex; kVertexOnSide when
// clipping made it on one of the four side planes (x = +-w, y = +-w), not the near or far one.
constexpr unsigned char kEdgeOriginal = 1, kVertexOriginal = 2, kVertexOnSide = 4;
int clipPolygonFlags(const ClipVertex in[3], int varyings, unsigned planes, ClipVertex out[kMaxClipVertices],
                     unsigned char flags[kMaxClipVertices]);

}  // namespace glint
