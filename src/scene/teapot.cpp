// The Utah teapot: Newell's 32 bicubic Bezier patches (1975), tessellated with exact normals.
#include <glint/shapes.h>

#include <glint/error.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace glint {

namespace {

// Newell's teapot data as published (one-based control point indices, row-major 4x4 per patch;
// z up), copied from the project's reference copy, shared/reference/utah-teapot.txt. Patches 1-4
// rim, 5-12 body, 13-16 handle, 17-20 spout, 21-28 lid, 29-32 bottom (Crow's addition). Points
// 205, 206, 216 and 223 are unused.
constexpr std::uint16_t kPatches[32][16] = {
    {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16},
    {4, 17, 18, 19, 8, 20, 21, 22, 12, 23, 24, 25, 16, 26, 27, 28},
    {19, 29, 30, 31, 22, 32, 33, 34, 25, 35, 36, 37, 28, 38, 39, 40},
    {31, 41, 42, 1, 34, 43, 44, 5, 37, 45, 46, 9, 40, 47, 48, 13},
    {13, 14, 15, 16, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60},
    {16, 26, 27, 28, 52, 61, 62, 63, 56, 64, 65, 66, 60, 67, 68, 69},
    {28, 38, 39, 40, 63, 70, 71, 72, 66, 73, 74, 75, 69, 76, 77, 78},
    {40, 47, 48, 13, 72, 79, 80, 49, 75, 81, 82, 53, 78, 83, 84, 57},
    {57, 58, 59, 60, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96},
    {60, 67, 68, 69, 88, 97, 98, 99, 92, 100, 101, 102, 96, 103, 104, 105},
    {69, 76, 77, 78, 99, 106, 107, 108, 102, 109, 110, 111, 105, 112, 113, 114},
    {78, 83, 84, 57, 108, 115, 116, 85, 111, 117, 118, 89, 114, 119, 120, 93},
    {121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135, 136},
    {124, 137, 138, 121, 128, 139, 140, 125, 132, 141, 142, 129, 136, 143, 144, 133},
    {133, 134, 135, 136, 145, 146, 147, 148, 149, 150, 151, 152, 69, 153, 154, 155},
    {136, 143, 144, 133, 148, 156, 157, 145, 152, 158, 159, 149, 155, 160, 161, 69},
    {162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176, 177},
    {165, 178, 179, 162, 169, 180, 181, 166, 173, 182, 183, 170, 177, 184, 185, 174},
    {174, 175, 176, 177, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196, 197},
    {177, 184, 185, 174, 189, 198, 199, 186, 193, 200, 201, 190, 197, 202, 203, 194},
    {204, 204, 204, 204, 207, 208, 209, 210, 211, 211, 211, 211, 212, 213, 214, 215},
    {204, 204, 204, 204, 210, 217, 218, 219, 211, 211, 211, 211, 215, 220, 221, 222},
    {204, 204, 204, 204, 219, 224, 225, 226, 211, 211, 211, 211, 222, 227, 228, 229},
    {204, 204, 204, 204, 226, 230, 231, 207, 211, 211, 211, 211, 229, 232, 233, 212},
    {212, 213, 214, 215, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244, 245},
    {215, 220, 221, 222, 237, 246, 247, 248, 241, 249, 250, 251, 245, 252, 253, 254},
    {222, 227, 228, 229, 248, 255, 256, 257, 251, 258, 259, 260, 254, 261, 262, 263},
    {229, 232, 233, 212, 257, 264, 265, 234, 260, 266, 267, 238, 263, 268, 269, 242},
    {270, 270, 270, 270, 279, 280, 281, 282, 275, 276, 277, 278, 271, 272, 273, 274},
    {270, 270, 270, 270, 282, 289, 290, 291, 278, 286, 287, 288, 274, 283, 284, 285},
    {270, 270, 270, 270, 291, 298, 299, 300, 288, 295, 296, 297, 285, 292, 293, 294},
    {270, 270, 270, 270, 300, 305, 306, 279, 297, 303, 304, 275, 294, 301, 302, 271},
};

constexpr double kVertices[306][3] = {
    {1.4, 0.0, 2.4}, {1.4, -0.784, 2.4}, {0.784, -1.4, 2.4}, {0.0, -1.4, 2.4}, {1.3375, 0.0, 2.53125},
    {1.3375, -0.749, 2.53125}, {0.749, -1.3375, 2.53125}, {0.0, -1.3375, 2.53125}, {1.4375, 0.0, 2.53125},
    {1.4375, -0.805, 2.53125}, {0.805, -1.4375, 2.53125}, {0.0, -1.4375, 2.53125}, {1.5, 0.0, 2.4},
    {1.5, -0.84, 2.4}, {0.84, -1.5, 2.4}, {0.0, -1.5, 2.4}, {-0.784, -1.4, 2.4}, {-1.4, -0.784, 2.4},
    {-1.4, 0.0, 2.4}, {-0.749, -1.3375, 2.53125}, {-1.3375, -0.749, 2.53125}, {-1.3375, 0.0, 2.53125},
    {-0.805, -1.4375, 2.53125}, {-1.4375, -0.805, 2.53125}, {-1.4375, 0.0, 2.53125}, {-0.84, -1.5, 2.4},
    {-1.5, -0.84, 2.4}, {-1.5, 0.0, 2.4}, {-1.4, 0.784, 2.4}, {-0.784, 1.4, 2.4}, {0.0, 1.4, 2.4},
    {-1.3375, 0.749, 2.53125}, {-0.749, 1.3375, 2.53125}, {0.0, 1.3375, 2.53125}, {-1.4375, 0.805, 2.53125},
    {-0.805, 1.4375, 2.53125}, {0.0, 1.4375, 2.53125}, {-1.5, 0.84, 2.4}, {-0.84, 1.5, 2.4}, {0.0, 1.5, 2.4},
    {0.784, 1.4, 2.4}, {1.4, 0.784, 2.4}, {0.749, 1.3375, 2.53125}, {1.3375, 0.749, 2.53125},
    {0.805, 1.4375, 2.53125}, {1.4375, 0.805, 2.53125}, {0.84, 1.5, 2.4}, {1.5, 0.84, 2.4}, {1.75, 0.0, 1.875},
    {1.75, -0.98, 1.875}, {0.98, -1.75, 1.875}, {0.0, -1.75, 1.875}, {2.0, 0.0, 1.35}, {2.0, -1.12, 1.35},
    {1.12, -2.0, 1.35}, {0.0, -2.0, 1.35}, {2.0, 0.0, 0.9}, {2.0, -1.12, 0.9}, {1.12, -2.0, 0.9},
    {0.0, -2.0, 0.9}, {-0.98, -1.75, 1.875}, {-1.75, -0.98, 1.875}, {-1.75, 0.0, 1.875}, {-1.12, -2.0, 1.35},
    {-2.0, -1.12, 1.35}, {-2.0, 0.0, 1.35}, {-1.12, -2.0, 0.9}, {-2.0, -1.12, 0.9}, {-2.0, 0.0, 0.9},
    {-1.75, 0.98, 1.875}, {-0.98, 1.75, 1.875}, {0.0, 1.75, 1.875}, {-2.0, 1.12, 1.35}, {-1.12, 2.0, 1.35},
    {0.0, 2.0, 1.35}, {-2.0, 1.12, 0.9}, {-1.12, 2.0, 0.9}, {0.0, 2.0, 0.9}, {0.98, 1.75, 1.875},
    {1.75, 0.98, 1.875}, {1.12, 2.0, 1.35}, {2.0, 1.12, 1.35}, {1.12, 2.0, 0.9}, {2.0, 1.12, 0.9},
    {2.0, 0.0, 0.45}, {2.0, -1.12, 0.45}, {1.12, -2.0, 0.45}, {0.0, -2.0, 0.45}, {1.5, 0.0, 0.225},
    {1.5, -0.84, 0.225}, {0.84, -1.5, 0.225}, {0.0, -1.5, 0.225}, {1.5, 0.0, 0.15}, {1.5, -0.84, 0.15},
    {0.84, -1.5, 0.15}, {0.0, -1.5, 0.15}, {-1.12, -2.0, 0.45}, {-2.0, -1.12, 0.45}, {-2.0, 0.0, 0.45},
    {-0.84, -1.5, 0.225}, {-1.5, -0.84, 0.225}, {-1.5, 0.0, 0.225}, {-0.84, -1.5, 0.15}, {-1.5, -0.84, 0.15},
    {-1.5, 0.0, 0.15}, {-2.0, 1.12, 0.45}, {-1.12, 2.0, 0.45}, {0.0, 2.0, 0.45}, {-1.5, 0.84, 0.225},
    {-0.84, 1.5, 0.225}, {0.0, 1.5, 0.225}, {-1.5, 0.84, 0.15}, {-0.84, 1.5, 0.15}, {0.0, 1.5, 0.15},
    {1.12, 2.0, 0.45}, {2.0, 1.12, 0.45}, {0.84, 1.5, 0.225}, {1.5, 0.84, 0.225}, {0.84, 1.5, 0.15},
    {1.5, 0.84, 0.15}, {-1.6, 0.0, 2.025}, {-1.6, -0.3, 2.025}, {-1.5, -0.3, 2.25}, {-1.5, 0.0, 2.25},
    {-2.3, 0.0, 2.025}, {-2.3, -0.3, 2.025}, {-2.5, -0.3, 2.25}, {-2.5, 0.0, 2.25}, {-2.7, 0.0, 2.025},
    {-2.7, -0.3, 2.025}, {-3.0, -0.3, 2.25}, {-3.0, 0.0, 2.25}, {-2.7, 0.0, 1.8}, {-2.7, -0.3, 1.8},
    {-3.0, -0.3, 1.8}, {-3.0, 0.0, 1.8}, {-1.5, 0.3, 2.25}, {-1.6, 0.3, 2.025}, {-2.5, 0.3, 2.25},
    {-2.3, 0.3, 2.025}, {-3.0, 0.3, 2.25}, {-2.7, 0.3, 2.025}, {-3.0, 0.3, 1.8}, {-2.7, 0.3, 1.8},
    {-2.7, 0.0, 1.575}, {-2.7, -0.3, 1.575}, {-3.0, -0.3, 1.35}, {-3.0, 0.0, 1.35}, {-2.5, 0.0, 1.125},
    {-2.5, -0.3, 1.125}, {-2.65, -0.3, 0.9375}, {-2.65, 0.0, 0.9375}, {-2.0, -0.3, 0.9}, {-1.9, -0.3, 0.6},
    {-1.9, 0.0, 0.6}, {-3.0, 0.3, 1.35}, {-2.7, 0.3, 1.575}, {-2.65, 0.3, 0.9375}, {-2.5, 0.3, 1.125},
    {-1.9, 0.3, 0.6}, {-2.0, 0.3, 0.9}, {1.7, 0.0, 1.425}, {1.7, -0.66, 1.425}, {1.7, -0.66, 0.6},
    {1.7, 0.0, 0.6}, {2.6, 0.0, 1.425}, {2.6, -0.66, 1.425}, {3.1, -0.66, 0.825}, {3.1, 0.0, 0.825},
    {2.3, 0.0, 2.1}, {2.3, -0.25, 2.1}, {2.4, -0.25, 2.025}, {2.4, 0.0, 2.025}, {2.7, 0.0, 2.4},
    {2.7, -0.25, 2.4}, {3.3, -0.25, 2.4}, {3.3, 0.0, 2.4}, {1.7, 0.66, 0.6}, {1.7, 0.66, 1.425},
    {3.1, 0.66, 0.825}, {2.6, 0.66, 1.425}, {2.4, 0.25, 2.025}, {2.3, 0.25, 2.1}, {3.3, 0.25, 2.4},
    {2.7, 0.25, 2.4}, {2.8, 0.0, 2.475}, {2.8, -0.25, 2.475}, {3.525, -0.25, 2.49375}, {3.525, 0.0, 2.49375},
    {2.9, 0.0, 2.475}, {2.9, -0.15, 2.475}, {3.45, -0.15, 2.5125}, {3.45, 0.0, 2.5125}, {2.8, 0.0, 2.4},
    {2.8, -0.15, 2.4}, {3.2, -0.15, 2.4}, {3.2, 0.0, 2.4}, {3.525, 0.25, 2.49375}, {2.8, 0.25, 2.475},
    {3.45, 0.15, 2.5125}, {2.9, 0.15, 2.475}, {3.2, 0.15, 2.4}, {2.8, 0.15, 2.4}, {0.0, 0.0, 3.15},
    {0.0, -0.002, 3.15}, {0.002, 0.0, 3.15}, {0.8, 0.0, 3.15}, {0.8, -0.45, 3.15}, {0.45, -0.8, 3.15},
    {0.0, -0.8, 3.15}, {0.0, 0.0, 2.85}, {0.2, 0.0, 2.7}, {0.2, -0.112, 2.7}, {0.112, -0.2, 2.7},
    {0.0, -0.2, 2.7}, {-0.002, 0.0, 3.15}, {-0.45, -0.8, 3.15}, {-0.8, -0.45, 3.15}, {-0.8, 0.0, 3.15},
    {-0.112, -0.2, 2.7}, {-0.2, -0.112, 2.7}, {-0.2, 0.0, 2.7}, {0.0, 0.002, 3.15}, {-0.8, 0.45, 3.15},
    {-0.45, 0.8, 3.15}, {0.0, 0.8, 3.15}, {-0.2, 0.112, 2.7}, {-0.112, 0.2, 2.7}, {0.0, 0.2, 2.7},
    {0.45, 0.8, 3.15}, {0.8, 0.45, 3.15}, {0.112, 0.2, 2.7}, {0.2, 0.112, 2.7}, {0.4, 0.0, 2.55},
    {0.4, -0.224, 2.55}, {0.224, -0.4, 2.55}, {0.0, -0.4, 2.55}, {1.3, 0.0, 2.55}, {1.3, -0.728, 2.55},
    {0.728, -1.3, 2.55}, {0.0, -1.3, 2.55}, {1.3, 0.0, 2.4}, {1.3, -0.728, 2.4}, {0.728, -1.3, 2.4},
    {0.0, -1.3, 2.4}, {-0.224, -0.4, 2.55}, {-0.4, -0.224, 2.55}, {-0.4, 0.0, 2.55}, {-0.728, -1.3, 2.55},
    {-1.3, -0.728, 2.55}, {-1.3, 0.0, 2.55}, {-0.728, -1.3, 2.4}, {-1.3, -0.728, 2.4}, {-1.3, 0.0, 2.4},
    {-0.4, 0.224, 2.55}, {-0.224, 0.4, 2.55}, {0.0, 0.4, 2.55}, {-1.3, 0.728, 2.55}, {-0.728, 1.3, 2.55},
    {0.0, 1.3, 2.55}, {-1.3, 0.728, 2.4}, {-0.728, 1.3, 2.4}, {0.0, 1.3, 2.4}, {0.224, 0.4, 2.55},
    {0.4, 0.224, 2.55}, {0.728, 1.3, 2.55}, {1.3, 0.728, 2.55}, {0.728, 1.3, 2.4}, {1.3, 0.728, 2.4},
    {0.0, 0.0, 0.0}, {1.5, 0.0, 0.15}, {1.5, 0.84, 0.15}, {0.84, 1.5, 0.15}, {0.0, 1.5, 0.15},
    {1.5, 0.0, 0.075}, {1.5, 0.84, 0.075}, {0.84, 1.5, 0.075}, {0.0, 1.5, 0.075}, {1.425, 0.0, 0.0},
    {1.425, 0.798, 0.0}, {0.798, 1.425, 0.0}, {0.0, 1.425, 0.0}, {-0.84, 1.5, 0.15}, {-1.5, 0.84, 0.15},
    {-1.5, 0.0, 0.15}, {-0.84, 1.5, 0.075}, {-1.5, 0.84, 0.075}, {-1.5, 0.0, 0.075}, {-0.798, 1.425, 0.0},
    {-1.425, 0.798, 0.0}, {-1.425, 0.0, 0.0}, {-1.5, -0.84, 0.15}, {-0.84, -1.5, 0.15}, {0.0, -1.5, 0.15},
    {-1.5, -0.84, 0.075}, {-0.84, -1.5, 0.075}, {0.0, -1.5, 0.075}, {-1.425, -0.798, 0.0},
    {-0.798, -1.425, 0.0}, {0.0, -1.425, 0.0}, {0.84, -1.5, 0.15}, {1.5, -0.84, 0.15}, {0.84, -1.5, 0.075},
    {1.5, -0.84, 0.075}, {0.798, -1.425, 0.0}, {1.425, -0.798, 0.0},
};

using D3 = glm::dvec3;

// Cubic Bernstein basis and its derivative at t; exactly (1,0,0,0) at t = 0 and (0,0,0,1) at t = 1,
// so a patch reproduces its corner control points bit for bit.
struct Basis {
  double b[4], d[4];
};
Basis bernstein(double t) {
  const double s = 1.0 - t;
  return {{s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t},
          {-3.0 * s * s, 3.0 * s * s - 6.0 * t * s, 6.0 * t * s - 3.0 * t * t, 3.0 * t * t}};
}

struct Patch {
  D3 p[4][4];  // p[row][column]: the row index goes with v, the column index with u
  // Whether a boundary row (v = 0, v = 1) or column (u = 0, u = 1) collapses to one point (a pole).
  bool rowPole[2], colPole[2];
};

Patch patch(int index) {
  Patch pt;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double* v = kVertices[kPatches[index][4 * i + j] - 1];
      pt.p[i][j] = D3(v[0], v[1], v[2]);
    }
  for (int e = 0; e < 2; ++e) {
    int k = 3 * e;
    pt.rowPole[e] = pt.p[k][0] == pt.p[k][1] && pt.p[k][0] == pt.p[k][2] && pt.p[k][0] == pt.p[k][3];
    pt.colPole[e] = pt.p[0][k] == pt.p[1][k] && pt.p[0][k] == pt.p[2][k] && pt.p[0][k] == pt.p[3][k];
  }
  return pt;
}

// sum_i wv[i] sum_j wu[j] p[i][j]: the row curves first, then the column through them.
D3 combine(const Patch& pt, const double* wu, const double* wv) {
  D3 s(0.0);
  for (int i = 0; i < 4; ++i) {
    D3 row(0.0);
    for (int j = 0; j < 4; ++j) row += wu[j] * pt.p[i][j];
    s += wv[i] * row;
  }
  return s;
}

struct SurfacePoint {
  D3 position, normal;
};

// The point k / level along the cubic through c[0..3], evaluated from whichever end comes first in
// coordinate order: two patches that share a boundary curve, even one traversed the other way
// (the body's bottom edge and the bottom's rim) and held as separate but equal points, then compute
// it with the same operations and get the same bits, so the seam has no cracks.
D3 boundaryPoint(const D3 (&c)[4], int k, int level) {
  auto less = [](const D3& a, const D3& b) {
    return a.x != b.x ? a.x < b.x : a.y != b.y ? a.y < b.y : a.z < b.z;
  };
  const bool flip = less(c[3], c[0]);
  const Basis b = bernstein(double(flip ? level - k : k) / level);
  D3 p(0.0);
  for (int i = 0; i < 4; ++i) p += b.b[i] * c[flip ? 3 - i : i];
  return p;
}

// Position and unit normal S_u x S_v at (u, v). Newell's patches are all oriented so that this
// points out of the teapot. Where a boundary collapses to a pole S_u (or S_v) vanishes there:
// with row 0 collapsed S_u(u, v) = v S_uv(u, 0) + O(v^2), so the normal's limit is S_uv x S_v
// (the signs below follow from v - 1 < 0 and u - 1 < 0 at the other boundaries).
SurfacePoint evaluate(const Patch& pt, int j, int i, int level) {
  const double u = double(j) / level, v = double(i) / level;  // exact at both ends, 0 and 1
  const Basis bu = bernstein(u), bv = bernstein(v);
  SurfacePoint sp;
  sp.position = combine(pt, bu.b, bv.b);
  if (i == 0 || i == level) {
    const D3 c[4] = {pt.p[i ? 3 : 0][0], pt.p[i ? 3 : 0][1], pt.p[i ? 3 : 0][2], pt.p[i ? 3 : 0][3]};
    sp.position = boundaryPoint(c, j, level);
  } else if (j == 0 || j == level) {
    const D3 c[4] = {pt.p[0][j ? 3 : 0], pt.p[1][j ? 3 : 0], pt.p[2][j ? 3 : 0], pt.p[3][j ? 3 : 0]};
    sp.position = boundaryPoint(c, i, level);
  }
  const D3 su = combine(pt, bu.d, bv.b), sv = combine(pt, bu.b, bv.d), suv = combine(pt, bu.d, bv.d);
  D3 n = glm::cross(su, sv);
  // On a pole the position is the pole's point exactly (the weights' sum need not round to 1), so
  // the pole's vertices coincide and the triangles with two of them have zero area.
  if (v == 0.0 && pt.rowPole[0]) {
    n = glm::cross(suv, sv);
    sp.position = pt.p[0][0];
  } else if (v == 1.0 && pt.rowPole[1]) {
    n = -glm::cross(suv, sv);
    sp.position = pt.p[3][0];
  } else if (u == 0.0 && pt.colPole[0]) {
    n = glm::cross(su, suv);
    sp.position = pt.p[0][0];
  } else if (u == 1.0 && pt.colPole[1]) {
    n = -glm::cross(su, suv);
    sp.position = pt.p[0][3];
  }
  double len = glm::length(n);
  // Any other vanishing derivative (none in Newell's data): the normal a little way inside.
  for (double step : {1e-6, 1e-4, 1e-2}) {
    if (len > 1e-12) break;
    const Basis nu = bernstein(u + step * (0.5 - u)), nv = bernstein(v + step * (0.5 - v));
    n = glm::cross(combine(pt, nu.d, nv.b), combine(pt, nu.b, nv.d));
    len = glm::length(n);
  }
  GLINT_CHECK(len > 0.0);
  sp.normal = n / len;
  return sp;
}

// -90 degrees about x: (x, y, z) -> (x, z, -y), so the data's +z becomes +y.
glm::vec3 yUp(const D3& p) { return glm::vec3(float(p.x), float(p.z), float(-p.y)); }

}  // namespace

std::uint64_t teapotTriangles(int level) { return 64u * std::uint64_t(level) * std::uint64_t(level); }

Mesh makeTeapot(int level) {
  GLINT_CHECK(level >= 1 && level <= kMaxTeapotLevel);
  const std::size_t n = std::size_t(level) + 1;
  Mesh m;
  m.positions.reserve(32 * n * n);
  m.normals.reserve(32 * n * n);
  m.indices.reserve(teapotTriangles(level) * 3);
  std::vector<glm::vec3> pos(n * n), nrm(n * n);
  m.texcoords.reserve(32 * n * n);
  std::vector<std::uint32_t> index(n * n);
  std::vector<std::array<std::uint32_t, 3>> kept;
  constexpr std::uint32_t kUnused = ~std::uint32_t(0);
  for (int p = 0; p < 32; ++p) {
    const Patch pt = patch(p);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) {
        SurfacePoint sp = evaluate(pt, int(j), int(i), level);
        pos[i * n + j] = yUp(sp.position);
        nrm[i * n + j] = yUp(sp.normal);
        index[i * n + j] = kUnused;
      }
    // Two triangles per cell, counter-clockwise in (u, v), hence around S_u x S_v: outward. A
    // triangle with two corners on a pole has zero area and is dropped.
    kept.clear();
    auto triangle = [&](std::size_t a, std::size_t b, std::size_t c) {
      if (faceNormal(pos[a], pos[b], pos[c]) == glm::vec3(0.0f)) {
        ++m.droppedTriangles;
        return;
      }
      kept.push_back({std::uint32_t(a), std::uint32_t(b), std::uint32_t(c)});
      index[a] = index[b] = index[c] = 0;
    };
    for (std::size_t i = 0; i < n - 1; ++i)
      for (std::size_t j = 0; j < n - 1; ++j) {
        std::size_t k = i * n + j;
        triangle(k, k + 1, k + n + 1);
        triangle(k, k + n + 1, k + n);
      }
    // Vertices patch by patch in grid order (v major), leaving out the ones no kept triangle uses
    // (the last vertex of a pole row).
    for (std::size_t k = 0; k < n * n; ++k)
      if (index[k] != kUnused) {
        index[k] = std::uint32_t(m.positions.size());
        m.positions.push_back(pos[k]);
        m.normals.push_back(nrm[k]);
        // The patch's own parameters: (u, v) = (column, row) / level, exact at 0 and 1.
        m.texcoords.push_back({float(double(k % n) / level), float(double(k / n) / level)});
      }
    for (const auto& t : kept) m.indices.insert(m.indices.end(), {index[t[0]], index[t[1]], index[t[2]]});
  }
  return m;
}

}  // namespace glint
