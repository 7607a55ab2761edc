// The software rasterizer. The pipeline, in the order a frame runs it:
//   vertex stage     eye/clip transform, normal matrix, per-vertex lighting (flat, Gouraud)
//   primitive stage  clip (§2.12), viewport, snap to 1/256 pixel, facing and culling (§3.5.1),
//                    edge and depth set-up, binning into 64x64 tiles, in chunks of triangles; with
//                    render.polygon_mode (§3.5.4) a polygon's edges become width-1 lines (§3.4.1,
//                    the diamond-exit rule) or its vertices size-1 points (§3.3)
//   tile stage       per tile, triangles in submission order: top-left fill rule, depth LESS,
//                    keeping the nearest triangle per pixel; then each visible pixel is shaded
//                    once (flat colour, perspective-correct Gouraud colour, or per-fragment Phong;
//                    then texturing §3.8, the colour sum §3.9 and fog §3.10) straight into the film (linear floats) or the image (bytes, through the Encoder);
//                    renderItems() stops after visibility and returns each pixel's source triangle;
//                    alpha (docs/scene-format.md#alpha): the scene is submitted in drawOrder
//                    (scene.h), mask triangles compute their fragments' alpha during visibility
//                    and write no depth where it is below the cutoff, blend triangles are left
//                    out of visibility and drawn after the resolve, in order, into a float copy
//                    of the tile (depth tested, not written), which is then written out
// Every stage's work items write disjoint outputs, so the image does not depend on the thread count.
#include <glint/raster.h>

#include <glint/error.h>
#include <glint/lighting.h>
#include <glint/outline.h>

#include "core/parallel.h"
#include "raster/clip.h"
#include "raster/shadow_maps.h"
#include "shading/fog.h"
#include "shading/frame.h"
#include "shading/lighting_batch.h"

#include <glint/texture.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <immintrin.h>
#include <limits>
#include <optional>
#include <utility>

namespace glint {

namespace {

constexpr int kTileSize = RasterRenderer::kTileSize;
constexpr int kCullCell = RasterRenderer::kCullCell;
constexpr int kCellsPerTile = kTileSize / kCullCell;
static_assert(kTileSize % kCullCell == 0 && kCullCell % 8 == 0);
constexpr int kSubPixelBits = 8;  // 8 bits of sub-pixel precision, as Mesa's rasterizers
constexpr std::int64_t kSubPixel = 1 << kSubPixelBits;
constexpr std::int64_t kHalfPixel = kSubPixel / 2;
// Pixels: 2^29 in sub-pixels, so edge coefficients (vertex differences) fit 31 bits and products
// stay below 2^61. Clipping keeps vertices within the viewport (at most 16384 pixels).
constexpr float kGuardBand = float(1 << 21);
constexpr std::uint32_t kNoTriangle = 0xFFFFFFFFu;
// Primitive-stage work items: runs of at least kChunkTriangles input triangles (across objects),
// at most kMaxChunks of them, each binning into its own per-tile lists. The tile stage walks the
// chunks in order, so triangles keep their submission order whatever the chunking.
constexpr std::size_t kChunkTriangles = 1024;
constexpr std::size_t kMaxChunks = 64;
constexpr int kChunkTagShift = 26;  // tag = chunk << 26 | index within the chunk
constexpr std::uint32_t kLocalMask = (1u << kChunkTagShift) - 1;
constexpr int kChunkVertices = 4096;
// The resolve prefetches the planes of the runs kResolvePrefetch rows down, when a frame has more
// than kPrefetchRecords records: one Gouraud sphere on one thread, 1024x1024, lost 4-5% to the
// prefetching at 16k and 65k triangles (12k and 50k records) and gained 3% at 262k (190k
// records) and 11% at 1M (750k records); the records and planes of 128k records take 27 MB.
constexpr int kResolvePrefetch = 2;
constexpr std::size_t kPrefetchRecords = std::size_t(1) << 17;
// Binning memory: every (triangle, tile) overlap is a 4-byte entry. Past this many in all (1 GiB),
// the render fails with an error instead of exhausting memory; each chunk gets its share, so the
// outcome does not depend on the thread count.
constexpr std::uint64_t kMaxBinEntries = std::uint64_t(1) << 28;

// Varying layouts. Flat and Gouraud: front colour RGBA in 0..3, back colour in 4..7 (two-sided),
// then, textured under separate specular, the secondary colours' RGB apart (front, then back;
// ObjectState::secondaryVar), then when textured (s, t) (texVar), then with fog the fog coordinate
// |z_eye| (fogVar). Phong: eye position in 0..2, eye normal in 3..5, with colour material the
// vertex colour, then (s, t) when textured (its fog coordinate is the interpolated position's |z|).
constexpr int kPhongPos = 0, kPhongNormal = 3;
constexpr int kPhongColor = 6;  // colour material: the vertex colour RGBA in 6..9, lit per fragment

// A vertex after the viewport transform and snapping: image space (y down), 1/256 px; window
// depth and 1/w. X is kUnsnapped for a vertex outside the guard band (or not finite).
struct Snapped {
  std::int64_t X, Y;
  float zw, invW;
};
constexpr std::int64_t kUnsnapped = std::numeric_limits<std::int64_t>::min();

// The frame's object set-up (front, back: one prepared material per mesh material, or the
// object's) and the vertex stage's buffers.
struct ObjectState : ObjectFrame {
  const std::uint16_t* vertexMaterial = nullptr;  // per vertex, when the mesh has its own materials
  int varyings = 0;
  int fogVar = -1;  // flat and Gouraud with fog: the fog coordinate's varying
  // Texturing (§3.8): per material (front's; GL binds one texture for both faces) its texture or
  // null; texVar the (s, t) varyings. splitSpecular: lit under separate specular, so the secondary
  // colour is added after texturing (§3.9), its RGB carried apart from secondaryVar (flat, Gouraud).
  std::vector<const Texture*> textures;
  // Per material: its emission texture (lit objects) and what it scales (emissionFactor), for
  // both faces as GL's one bound texture is.
  std::vector<const Texture*> emissionTextures;
  std::vector<glm::vec3> emissionScales;
  // Per material (front's, for both faces): its GGX material maps under Phong shading
  // (Material::metallicRoughnessTexture), where `on`; a face lit by GGX then takes its base colour,
  // metallic, roughness, ao and normal from them per fragment, and skips the texture stage.
  struct Maps : MaterialMaps {
    bool on = false;
  };
  std::vector<Maps> maps;
  int tangentVar = -1;  // Phong with a normal map: the eye-space tangent xyz and w
  std::vector<AlphaMode> alphaModes;  // per material (front's)
  std::vector<float> alphaCutoffs;
  bool textured = false, splitSpecular = false;
  int texVar = -1, secondaryVar = -1;
  // Vertex stage output.
  std::vector<glm::vec4> clip;
  std::vector<unsigned> outcodes;
  std::vector<Snapped> snapped;  // for the vertices inside the view volume (outcode 0)
  std::vector<float> var;  // varyings per vertex, `varyings` floats each
};

// A triangle after clipping and set-up, in image space (y down), its vertices ordered so that the
// doubled signed area is positive and inside means all E_i >= 0. Compact (160 bytes): what the
// visibility pass and the Gouraud resolve read fills its first two cache lines; the varyings'
// planes (as many as the object has) lie in the chunk's plane arena, a line's endpoints in its
// line store.
struct Tri {
  std::int64_t ec[3];                // E_i(X, Y) = ea*X + eb*Y + ec (X, Y in 1/256 px); fill-rule bias in ec
  std::int32_t ea[3], eb[3];         // vertex differences, within the guard band
  int minX, minY, maxX, maxY;        // covered pixel bounds
  // What covers pixels: the triangle's edge functions, or (polygon mode) one edge of a polygon as a
  // line, or one vertex as a point (the pixel minX, minY). Its planes interpolate along the line.
  enum Kind : std::uint8_t { kFill, kLine, kPoint };
  Kind kind = kFill;
  AlphaMode alpha = AlphaMode::Opaque;  // its material's alpha mode
  bool back = false;
  bool small = false;  // extents under kSmallExtent pixels: 32-bit edge evaluation is exact
  // Screen-space planes q(x, y) = c + dx*(x - xRef) + dy*(y - yRef): window depth, then 1/w and
  // each varying divided by w (perspective-correct interpolation, §3.5.1 eq. 3.9).
  struct Plane {
    float c, dx, dy;
    float at(float x, float y) const { return c + dx * x + dy * y; }
  };
  Plane z;
  float xRef, yRef;  // vertex 0 in pixels: the planes are relative to it
  Plane invW;
  std::uint16_t object;
  std::uint16_t material;  // index into the object's materials (its provoking vertex's)
  Plane* var = nullptr;    // the object's `varyings` planes
  // kLine: the endpoints in OpenGL window space (y up), 1/256 px; the pixels (OpenGL column and
  // row) whose diamonds hold the perturbed start and end points, or -1 (§3.4.1).
  struct Line {
    std::int64_t xa, ya, xb, yb;
    int startI, startJ, endI, endJ;
    bool xMajor;
  };
  const Line* line = nullptr;
  std::uint32_t source;       // the global input triangle it was clipped from (renderItems' id)
  std::uint32_t flatEncoded;  // flat shading: the provoking vertex's colour encoded for 8-bit output (RGBA8)
  float flat[4];              // and as it is
  float flatSecondary[3];     // and its secondary colour, when it is added after texturing
};
static_assert(sizeof(Tri) <= 160 && offsetof(Tri, var) <= 128, "the visibility and Gouraud fields in two cache lines");

// Storage for the triangles' varying planes: blocks that are kept from frame to frame and never
// move, so a triangle's `var` stays valid while its chunk grows; a triangle's planes are
// contiguous.
class PlaneArena {
 public:
  void clear() { block_ = used_ = 0; }
  __attribute__((always_inline)) Tri::Plane* take(int n) {
    if (n == 0) return nullptr;
    if (block_ < blocks_.size() && used_ + std::size_t(n) > kBlockPlanes) {  // the next block
      ++block_;
      used_ = 0;
    }
    if (block_ == blocks_.size()) [[unlikely]]
      blocks_.emplace_back(kBlockPlanes);
    Tri::Plane* p = blocks_[block_].data() + used_;
    used_ += std::size_t(n);
    return p;
  }

 private:
  static constexpr std::size_t kBlockPlanes = 1 << 13;  // 96 KiB: two for a chunk of 1,024 Gouraud triangles
  std::vector<std::vector<Tri::Plane>> blocks_;  // each of kBlockPlanes, never resized
  std::size_t block_ = 0, used_ = 0;
};

struct Chunk {
  std::size_t firstTriangle, endTriangle;  // global input triangle range
  std::uint64_t binEntries = 0, maxBinEntries = 0;
  std::vector<Tri> tris;
  PlaneArena planes;              // the tris' varying planes
  std::deque<Tri::Line> lines;    // the tris' lines (polygon mode)
  std::vector<std::vector<std::uint32_t>> bins;  // per tile: indices into tris, in order
};

inline std::int64_t floorDiv(std::int64_t a, std::int64_t b) {  // b > 0
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
inline std::int64_t ceilDiv(std::int64_t a, std::int64_t b) { return -floorDiv(-a, b); }  // b > 0

// The pixels [lo, hi] of row y (within [bx0, bx1]) a filled triangle covers, solved exactly from
// the integer edge functions (pixel x is inside edge i when ea*(256x + 128) + r >= 0,
// r = eb*Y + ec), the same pixels coverSmall's per-pixel test finds; false when none.
inline bool rowSpan(const Tri& t, int y, int bx0, int bx1, int& lo, int& hi) {
  const std::int64_t Y = std::int64_t(y) * kSubPixel + kHalfPixel;
  std::int64_t l = bx0, h = bx1;
  for (int e = 0; e < 3; ++e) {
    const std::int64_t a = t.ea[e], r = t.eb[e] * Y + t.ec[e];
    if (a > 0)
      l = std::max(l, ceilDiv(ceilDiv(-r, a) - kHalfPixel, kSubPixel));
    else if (a < 0)
      h = std::min(h, floorDiv(floorDiv(r, -a) - kHalfPixel, kSubPixel));
    else if (r < 0)
      h = l - 1;
  }
  lo = int(l);
  hi = int(h);
  return l <= h;
}

// Depth test (LESS) and visibility write for one triangle over a pixel rectangle of a tile.
// Large triangles: each row's covered span from rowSpan, then the span loop is branch-free and
// vectorizes.
__attribute__((target_clones("avx2", "default"))) void coverLarge(const Tri& t, int bx0, int bx1, int by0, int by1,
                                                                 int tileX0, int tileY0, float* depth,
                                                                 std::uint32_t* id, std::uint32_t tag) {
  const float zdx = t.z.dx, xOff = 0.5f - t.xRef;
  for (int y = by0; y <= by1; ++y) {
    int lo, hi;
    if (!rowSpan(t, y, bx0, bx1, lo, hi)) continue;
    const float zRow = t.z.c + t.z.dy * (float(y) + 0.5f - t.yRef);
    float* __restrict d = depth + std::size_t(y - tileY0) * kTileSize + std::size_t(lo - tileX0);
    std::uint32_t* __restrict ids = id + std::size_t(y - tileY0) * kTileSize + std::size_t(lo - tileX0);
    const int count = hi - lo + 1;
    const float xStart = float(lo);
    for (int i = 0; i < count; ++i) {
      const float z = zRow + zdx * ((xStart + float(i)) + xOff);
      const float old = d[i];
      const bool pass = z < old;
      d[i] = pass ? z : old;
      ids[i] = pass ? tag : ids[i];
    }
  }
}

// Small triangles (both extents under kSmallExtent pixels): edge coefficients are below 2^14 and
// every edge value inside the bounding box below 2^30, so the exact test runs in 32-bit integers
// over the whole box row, 8 pixels per AVX2 instruction.
constexpr std::int64_t kSmallExtent = 64;
__attribute__((target_clones("avx2", "default"))) void coverSmall(const Tri& t, int bx0, int bx1, int by0, int by1,
                                                                 int tileX0, int tileY0, float* depth,
                                                                 std::uint32_t* id, std::uint32_t tag) {
  const float zdx = t.z.dx, xOff = 0.5f - t.xRef;
  const std::int64_t X0 = std::int64_t(bx0) * kSubPixel + kHalfPixel;
  const std::int32_t s0 = std::int32_t(t.ea[0] * kSubPixel), s1 = std::int32_t(t.ea[1] * kSubPixel),
                     s2 = std::int32_t(t.ea[2] * kSubPixel);
  const int count = bx1 - bx0 + 1;
  const float xStart = float(bx0);
  for (int y = by0; y <= by1; ++y) {
    const std::int64_t Y = std::int64_t(y) * kSubPixel + kHalfPixel;
    const std::int32_t r0 = std::int32_t(t.ea[0] * X0 + t.eb[0] * Y + t.ec[0]);
    const std::int32_t r1 = std::int32_t(t.ea[1] * X0 + t.eb[1] * Y + t.ec[1]);
    const std::int32_t r2 = std::int32_t(t.ea[2] * X0 + t.eb[2] * Y + t.ec[2]);
    const float zRow = t.z.c + t.z.dy * (float(y) + 0.5f - t.yRef);
    float* __restrict d = depth + std::size_t(y - tileY0) * kTileSize + std::size_t(bx0 - tileX0);
    std::uint32_t* __restrict ids = id + std::size_t(y - tileY0) * kTileSize + std::size_t(bx0 - tileX0);
    for (int i = 0; i < count; ++i) {
      const std::int32_t e0 = r0 + i * s0, e1 = r1 + i * s1, e2 = r2 + i * s2;
      const float z = zRow + zdx * ((xStart + float(i)) + xOff);
      const float old = d[i];
      const bool pass = ((e0 | e1 | e2) >= 0) & (z < old);
      d[i] = pass ? z : old;
      ids[i] = pass ? tag : ids[i];
    }
  }
}

// The same two coverage loops on AVX-512 (F, VL, BW, DQ), 16 pixels per instruction with masked
// loads and stores, so a row of under 16 pixels is one step and there is no scalar remainder. The
// same integer edge values and the same IEEE operations per pixel as the loops above, so the same
// depth and visibility bits; used when the lanes' path (simdPath()) is AVX-512.
#define GLINT_RASTER_AVX512 __attribute__((target("avx512f,avx512vl,avx512bw,avx512dq")))
// GCC 12 warns that the intrinsics' own _mm512_undefined_* merge operands are uninitialized
// (GCC bug 105593, fixed in 13); they are never read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

GLINT_RASTER_AVX512 inline __mmask16 laneMask16(int n) {  // lanes 0 .. n - 1, n >= 0
  return n >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << n) - 1u);
}
GLINT_RASTER_AVX512 inline __m512 laneIndex16() { return _mm512_setr_ps(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15); }

// Depth LESS and the visibility write for pixels [i0, i0 + 16) of a row whose edge test is `inside`.
GLINT_RASTER_AVX512 inline void depthStep16(float* d, std::uint32_t* ids, __mmask16 inside, __m512 z, __m512i tag) {
  const __m512 old = _mm512_maskz_loadu_ps(inside, d);
  const __mmask16 pass = _mm512_mask_cmp_ps_mask(inside, z, old, _CMP_LT_OQ);
  _mm512_mask_storeu_ps(d, pass, z);
  _mm512_mask_storeu_epi32(ids, pass, tag);
}

// Boxes at most 8 pixels wide: two rows per step, lanes 0-7 row y and lanes 8-15 row y + 1.
GLINT_RASTER_AVX512 void coverNarrow16(const Tri& t, int bx0, int bx1, int by0, int by1, int tileX0, int tileY0, float* depth,
                                       std::uint32_t* id, std::uint32_t tag) {
  const std::int64_t X0 = std::int64_t(bx0) * kSubPixel + kHalfPixel;
  const __m512i laneX = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 1, 2, 3, 4, 5, 6, 7);
  const __mmask16 upper = 0xFF00;
  __m512i step[3];
  for (int k = 0; k < 3; ++k) {  // lane (i, row) holds E_k at pixel i of the row
    const __m512i across = _mm512_mullo_epi32(laneX, _mm512_set1_epi32(std::int32_t(t.ea[k] * kSubPixel)));
    step[k] = _mm512_mask_add_epi32(across, upper, across, _mm512_set1_epi32(std::int32_t(t.eb[k] * kSubPixel)));
  }
  const int count = bx1 - bx0 + 1;
  const __mmask16 row = laneMask16(count), both = __mmask16(row | (row << 8));
  const __m512 fx = _mm512_add_ps(_mm512_add_ps(_mm512_set1_ps(float(bx0)), _mm512_cvtepi32_ps(laneX)), _mm512_set1_ps(0.5f - t.xRef));
  const __m512 zdxFx = _mm512_mul_ps(_mm512_set1_ps(t.z.dx), fx);
  const __m512i tagV = _mm512_set1_epi32(int(tag));
  for (int y = by0; y <= by1; y += 2) {
    const std::int64_t Y = std::int64_t(y) * kSubPixel + kHalfPixel;
    __m512i all = _mm512_setzero_si512();
    for (int k = 0; k < 3; ++k)
      all = _mm512_or_si512(all, _mm512_add_epi32(_mm512_set1_epi32(std::int32_t(t.ea[k] * X0 + t.eb[k] * Y + t.ec[k])), step[k]));
    const __mmask16 inside = _mm512_mask_cmpge_epi32_mask(y < by1 ? both : row, all, _mm512_setzero_si512());
    if (!inside) continue;
    const float z0 = t.z.c + t.z.dy * (float(y) + 0.5f - t.yRef), z1 = t.z.c + t.z.dy * (float(y + 1) + 0.5f - t.yRef);
    const __m512 z = _mm512_add_ps(_mm512_mask_blend_ps(upper, _mm512_set1_ps(z0), _mm512_set1_ps(z1)), zdxFx);
    float* d = depth + std::size_t(y - tileY0) * kTileSize + std::size_t(bx0 - tileX0);
    std::uint32_t* ids = id + std::size_t(y - tileY0) * kTileSize + std::size_t(bx0 - tileX0);
    const __mmask8 in0 = __mmask8(inside), in1 = __mmask8(inside >> 8);
    const __m512 old = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_maskz_loadu_ps(in0, d)), _mm256_maskz_loadu_ps(in1, d + kTileSize), 1);
    const __mmask16 pass = _mm512_mask_cmp_ps_mask(inside, z, old, _CMP_LT_OQ);
    const __mmask8 p0 = __mmask8(pass), p1 = __mmask8(pass >> 8);
    _mm256_mask_storeu_ps(d, p0, _mm512_castps512_ps256(z));
    _mm256_mask_storeu_ps(d + kTileSize, p1, _mm512_extractf32x8_ps(z, 1));
    _mm256_mask_storeu_epi32(ids, p0, _mm512_castsi512_si256(tagV));
    _mm256_mask_storeu_epi32(ids + kTileSize, p1, _mm512_castsi512_si256(tagV));
  }
}

GLINT_RASTER_AVX512 void coverSmall16(const Tri& t, int bx0, int bx1, int by0, int by1, int tileX0, int tileY0, float* depth,
                                      std::uint32_t* id, std::uint32_t tag) {
  if (bx1 - bx0 < 8) return coverNarrow16(t, bx0, bx1, by0, by1, tileX0, tileY0, depth, id, tag);
  const float xOff = 0.5f - t.xRef;
  const std::int64_t X0 = std::int64_t(bx0) * kSubPixel + kHalfPixel;
  const std::int32_t s0 = std::int32_t(t.ea[0] * kSubPixel), s1 = std::int32_t(t.ea[1] * kSubPixel),
                     s2 = std::int32_t(t.ea[2] * kSubPixel);
  const int count = bx1 - bx0 + 1;
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  const __m512i step0 = _mm512_mullo_epi32(lane, _mm512_set1_epi32(s0)), step1 = _mm512_mullo_epi32(lane, _mm512_set1_epi32(s1)),
                step2 = _mm512_mullo_epi32(lane, _mm512_set1_epi32(s2));
  const __m512 zdx = _mm512_set1_ps(t.z.dx), off = _mm512_set1_ps(xOff), laneF = laneIndex16();
  const __m512i tagV = _mm512_set1_epi32(int(tag));
  for (int y = by0; y <= by1; ++y) {
    const std::int64_t Y = std::int64_t(y) * kSubPixel + kHalfPixel;
    const std::int32_t r0 = std::int32_t(t.ea[0] * X0 + t.eb[0] * Y + t.ec[0]);
    const std::int32_t r1 = std::int32_t(t.ea[1] * X0 + t.eb[1] * Y + t.ec[1]);
    const std::int32_t r2 = std::int32_t(t.ea[2] * X0 + t.eb[2] * Y + t.ec[2]);
    const __m512 zRow = _mm512_set1_ps(t.z.c + t.z.dy * (float(y) + 0.5f - t.yRef));
    float* d = depth + std::size_t(y - tileY0) * kTileSize + std::size_t(bx0 - tileX0);
    std::uint32_t* ids = id + std::size_t(y - tileY0) * kTileSize + std::size_t(bx0 - tileX0);
    for (int i = 0; i < count; i += 16) {
      // e_k = r_k + i*s_k as the scalar loop's 32-bit values (all below 2^30 in magnitude)
      const __m512i e0 = _mm512_add_epi32(_mm512_set1_epi32(r0 + i * s0), step0);
      const __m512i e1 = _mm512_add_epi32(_mm512_set1_epi32(r1 + i * s1), step1);
      const __m512i e2 = _mm512_add_epi32(_mm512_set1_epi32(r2 + i * s2), step2);
      const __m512i all = _mm512_or_si512(_mm512_or_si512(e0, e1), e2);
      const __mmask16 inside = _mm512_mask_cmpge_epi32_mask(laneMask16(count - i), all, _mm512_setzero_si512());
      if (!inside) continue;
      const __m512 fx = _mm512_add_ps(_mm512_add_ps(_mm512_set1_ps(float(bx0 + i)), laneF), off);
      depthStep16(d + i, ids + i, inside, _mm512_add_ps(zRow, _mm512_mul_ps(zdx, fx)), tagV);
    }
  }
}

GLINT_RASTER_AVX512 void coverLarge16(const Tri& t, int bx0, int bx1, int by0, int by1, int tileX0, int tileY0, float* depth,
                                      std::uint32_t* id, std::uint32_t tag) {
  const __m512 zdx = _mm512_set1_ps(t.z.dx), off = _mm512_set1_ps(0.5f - t.xRef), laneF = laneIndex16();
  const __m512i tagV = _mm512_set1_epi32(int(tag));
  for (int y = by0; y <= by1; ++y) {
    int lo, hi;
    if (!rowSpan(t, y, bx0, bx1, lo, hi)) continue;
    const __m512 zRow = _mm512_set1_ps(t.z.c + t.z.dy * (float(y) + 0.5f - t.yRef));
    float* d = depth + std::size_t(y - tileY0) * kTileSize + std::size_t(lo - tileX0);
    std::uint32_t* ids = id + std::size_t(y - tileY0) * kTileSize + std::size_t(lo - tileX0);
    const int count = hi - lo + 1;
    for (int i = 0; i < count; i += 16) {
      const __m512 fx = _mm512_add_ps(_mm512_add_ps(_mm512_set1_ps(float(lo + i)), laneF), off);
      depthStep16(d + i, ids + i, laneMask16(count - i), _mm512_add_ps(zRow, _mm512_mul_ps(zdx, fx)), tagV);
    }
  }
}

// Where the runs of a visibility row start (bit i: pixel i shows another triangle than pixel i - 1;
// bit 0 always), over its first n (1 .. kTileSize) pixels.
static_assert(kTileSize == 64);
inline std::uint64_t runStarts(const std::uint32_t* ids, int n) {
  std::uint64_t starts = 1;
  for (int i = 1; i < n; ++i) starts |= std::uint64_t(ids[i] != ids[i - 1]) << i;
  return starts;
}
GLINT_RASTER_AVX512 std::uint64_t runStarts16(const std::uint32_t* ids, int n) {
  std::uint64_t starts = 1;
  __m512i previous = _mm512_set1_epi32(int(ids[0]));
  for (int i = 0; i < n; i += 16) {
    const __m512i row = _mm512_loadu_si512(ids + i);  // the row holds kTileSize ids
    const __m512i before = _mm512_alignr_epi32(row, previous, 15);  // ids[i - 1 .. i + 14]
    starts |= std::uint64_t(_mm512_mask_cmpneq_epi32_mask(laneMask16(n - i), row, before)) << i;
    previous = row;
  }
  return starts;
}
// The run starts a cell edge adds under light culling.
// Whether this frame's coverage, spans, fills and run search take the AVX-512 loops: when the
// lanes' path is AVX-512, so that --simd avx2-fma keeps the other loops (and the same bytes).
inline bool avx512Spans() { return simdPath() == SimdPath::Avx512; }

constexpr std::uint64_t kCellStarts = [] {
  std::uint64_t m = 0;
  for (int i = 0; i < kTileSize; i += kCullCell) m |= std::uint64_t(1) << i;
  return m;
}();

// gouraudSpanLinear8 (below) on AVX-512: 16 pixels per step, the tail by a masked store; per pixel the
// same IEEE operations in the same order (no fused multiply-add), so the same bytes.
// toUnorm8's clamp is max(c, 0) then min(., 1): MAXPS returns its second operand for NaN and for
// two zeros, so NaN and -0 become +0 as !(c > 0) makes them.
GLINT_RASTER_AVX512 inline __m512i unorm8x16(__m512 c) {
  const __m512 clamped = _mm512_min_ps(_mm512_max_ps(c, _mm512_setzero_ps()), _mm512_set1_ps(1.0f));
  const __m512 f = _mm512_add_ps(_mm512_mul_ps(clamped, _mm512_set1_ps(255.0f / 256.0f)), _mm512_set1_ps(32768.0f));
  return _mm512_and_si512(_mm512_castps_si512(f), _mm512_set1_epi32(0xFF));
}

GLINT_RASTER_AVX512 void gouraudSpanLinear8x16(const Tri::Plane& invW, const Tri::Plane* colour, int x, int n, float xOff, float fy,
                                               float exposure, std::uint8_t* dst) {
  const __m512 laneF = laneIndex16(), off = _mm512_set1_ps(xOff);
  const __m512 wc = _mm512_set1_ps(invW.c), wdx = _mm512_set1_ps(invW.dx), wdyFy = _mm512_set1_ps(invW.dy * fy);
  __m512 cc[4], cdx[4], cdyFy[4];
  for (int k = 0; k < 4; ++k) {
    cc[k] = _mm512_set1_ps(colour[k].c);
    cdx[k] = _mm512_set1_ps(colour[k].dx);
    cdyFy[k] = _mm512_set1_ps(colour[k].dy * fy);
  }
  const __m512 scale = _mm512_set1_ps(exposure);
  for (int i = 0; i < n; i += 16) {
    const __m512 fx = _mm512_add_ps(_mm512_add_ps(_mm512_set1_ps(float(x + i)), laneF), off);
    const __m512 w = _mm512_div_ps(_mm512_set1_ps(1.0f), _mm512_add_ps(_mm512_add_ps(wc, _mm512_mul_ps(wdx, fx)), wdyFy));
    __m512i v = _mm512_setzero_si512();
    for (int k = 0; k < 4; ++k) {
      const __m512 c = _mm512_mul_ps(_mm512_add_ps(_mm512_add_ps(cc[k], _mm512_mul_ps(cdx[k], fx)), cdyFy[k]), w);
      const __m512i b = unorm8x16(k < 3 ? _mm512_mul_ps(scale, c) : c);
      v = _mm512_or_si512(v, _mm512_slli_epi32(b, 8 * k));
    }
    _mm512_mask_storeu_epi32(dst + 4 * std::size_t(i), laneMask16(n - i), v);
  }
}
// n copies of the 32-bit pixel v from dst on, 16 per store.
GLINT_RASTER_AVX512 void fillWords16(std::uint8_t* dst, int n, std::uint32_t v) {
  const __m512i words = _mm512_set1_epi32(int(v));
  for (int i = 0; i < n; i += 16) _mm512_mask_storeu_epi32(dst + 4 * std::size_t(i), laneMask16(n - i), words);
}

// Eight triangles' edge set-up at once, for set-up on AVX-512 (Impl::setupSnapped's integer steps
// lane by lane, with no branch: tiny triangles of dense meshes make those branches unpredictable).
// In: the snapped vertices. Out: which lanes survive (area, culling, empty pixel bounds, the
// sub-pixel rejection), their facing, whether vertices 1 and 2 swap to make the area positive,
// the small flag, the pixel bounds and the edge functions with the fill rule's bias: the same
// integers as the scalar steps.
struct EdgeBatch {
  alignas(64) std::int64_t X[3][8], Y[3][8];
  alignas(64) std::int64_t ea[3][8], eb[3][8], ec[3][8];
  alignas(64) std::int64_t minX[8], minY[8], maxX[8], maxY[8];
  std::uint8_t keep, back, swap, small;
  // planeSetup8: in, the vertices' window depth and 1/w and their varyings' indices into the
  // object's varyings (vertex * varyings); out, the planes (z, 1/w, then the varyings') and the
  // reference point.
  alignas(64) float zw[3][8], invW[3][8];
  alignas(64) std::int64_t varIndex[3][8];
  alignas(64) float xRef[8], yRef[8];
  alignas(64) float c[kMaxVaryings + 2][8], dx[kMaxVaryings + 2][8], dy[kMaxVaryings + 2][8];
};
GLINT_RASTER_AVX512 void edgeSetup8(EdgeBatch& b, int n, int width, int height, Cull cull) {
  const __m512i zero = _mm512_setzero_si512(), one = _mm512_set1_epi64(1), half = _mm512_set1_epi64(kHalfPixel);
  const __m512i x0 = _mm512_load_si512(b.X[0]), x1 = _mm512_load_si512(b.X[1]), x2 = _mm512_load_si512(b.X[2]);
  const __m512i y0 = _mm512_load_si512(b.Y[0]), y1 = _mm512_load_si512(b.Y[1]), y2 = _mm512_load_si512(b.Y[2]);
  const __m512i area = _mm512_sub_epi64(_mm512_mullo_epi64(_mm512_sub_epi64(x1, x0), _mm512_sub_epi64(y2, y0)),
                                        _mm512_mullo_epi64(_mm512_sub_epi64(x2, x0), _mm512_sub_epi64(y1, y0)));
  __mmask8 keep = _mm512_cmpneq_epi64_mask(area, zero) & __mmask8((1u << n) - 1u);
  const __mmask8 back = _mm512_cmpgt_epi64_mask(area, zero), swap = _mm512_cmplt_epi64_mask(area, zero);
  if (cull == Cull::Back) keep &= __mmask8(~back);
  if (cull == Cull::Front) keep &= back;
  // Pixel bounds: pixel p covers centre 256p + 128; floor division by 256 is an arithmetic shift.
  const __m512i minXf = _mm512_min_epi64(x0, _mm512_min_epi64(x1, x2)), maxXf = _mm512_max_epi64(x0, _mm512_max_epi64(x1, x2));
  const __m512i minYf = _mm512_min_epi64(y0, _mm512_min_epi64(y1, y2)), maxYf = _mm512_max_epi64(y0, _mm512_max_epi64(y1, y2));
  const __m512i pminX = _mm512_max_epi64(zero, _mm512_sub_epi64(zero, _mm512_srai_epi64(_mm512_sub_epi64(half, minXf), 8)));
  const __m512i pminY = _mm512_max_epi64(zero, _mm512_sub_epi64(zero, _mm512_srai_epi64(_mm512_sub_epi64(half, minYf), 8)));
  const __m512i pmaxX = _mm512_min_epi64(_mm512_set1_epi64(width - 1), _mm512_srai_epi64(_mm512_sub_epi64(maxXf, half), 8));
  const __m512i pmaxY = _mm512_min_epi64(_mm512_set1_epi64(height - 1), _mm512_srai_epi64(_mm512_sub_epi64(maxYf, half), 8));
  keep &= _mm512_cmple_epi64_mask(pminX, pmaxX) & _mm512_cmple_epi64_mask(pminY, pmaxY);
  // The vertices in set-up order (1 and 2 swapped where the area is negative); edge i runs from
  // vertex i+1 to vertex i+2.
  const __m512i vx[3] = {x0, _mm512_mask_blend_epi64(swap, x1, x2), _mm512_mask_blend_epi64(swap, x2, x1)};
  const __m512i vy[3] = {y0, _mm512_mask_blend_epi64(swap, y1, y2), _mm512_mask_blend_epi64(swap, y2, y1)};
  __m512i ea[3], eb[3], ec[3];
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, c = (i + 2) % 3;
    const __m512i dx = _mm512_sub_epi64(vx[c], vx[a]), dy = _mm512_sub_epi64(vy[c], vy[a]);
    ea[i] = _mm512_sub_epi64(zero, dy);
    eb[i] = dx;
    const __mmask8 owns = _mm512_cmplt_epi64_mask(dy, zero) |
                          (_mm512_cmpeq_epi64_mask(dy, zero) & _mm512_cmplt_epi64_mask(dx, zero));
    const __m512i e = _mm512_sub_epi64(zero, _mm512_add_epi64(_mm512_mullo_epi64(ea[i], vx[a]), _mm512_mullo_epi64(eb[i], vy[a])));
    ec[i] = _mm512_mask_sub_epi64(e, __mmask8(~owns), e, one);
    _mm512_store_si512(b.ea[i], ea[i]);
    _mm512_store_si512(b.eb[i], eb[i]);
    _mm512_store_si512(b.ec[i], ec[i]);
  }
  const __m512i smallExtent = _mm512_set1_epi64(kSmallExtent * kSubPixel);
  b.small = _mm512_cmplt_epi64_mask(_mm512_sub_epi64(maxXf, minXf), smallExtent) &
            _mm512_cmplt_epi64_mask(_mm512_sub_epi64(maxYf, minYf), smallExtent);
  // Sub-pixel rejection: bounds of at most 2x2 centres covering none of them.
  const __m512i two = _mm512_set1_epi64(2);
  const __mmask8 tiny = _mm512_cmplt_epi64_mask(_mm512_sub_epi64(pmaxX, pminX), two) &
                        _mm512_cmplt_epi64_mask(_mm512_sub_epi64(pmaxY, pminY), two);
  if (keep & tiny) {
    const __m512i cx = _mm512_add_epi64(_mm512_slli_epi64(pminX, 8), half), cy = _mm512_add_epi64(_mm512_slli_epi64(pminY, 8), half);
    __mmask8 in00 = 0xFF, in10 = 0xFF, in01 = 0xFF, in11 = 0xFF;
    for (int i = 0; i < 3; ++i) {
      const __m512i e00 = _mm512_add_epi64(_mm512_add_epi64(_mm512_mullo_epi64(ea[i], cx), _mm512_mullo_epi64(eb[i], cy)), ec[i]);
      const __m512i e10 = _mm512_add_epi64(e00, _mm512_slli_epi64(ea[i], 8));
      const __m512i e01 = _mm512_add_epi64(e00, _mm512_slli_epi64(eb[i], 8));
      const __m512i e11 = _mm512_add_epi64(e10, _mm512_slli_epi64(eb[i], 8));
      in00 &= _mm512_cmpge_epi64_mask(e00, zero);
      in10 &= _mm512_cmpge_epi64_mask(e10, zero);
      in01 &= _mm512_cmpge_epi64_mask(e01, zero);
      in11 &= _mm512_cmpge_epi64_mask(e11, zero);
    }
    const __mmask8 wide2 = _mm512_cmplt_epi64_mask(pminX, pmaxX), tall2 = _mm512_cmplt_epi64_mask(pminY, pmaxY);
    const __mmask8 covers = in00 | (in10 & wide2) | (in01 & tall2) | (in11 & wide2 & tall2);
    keep &= __mmask8(~tiny) | covers;
  }
  _mm512_store_si512(b.minX, pminX);
  _mm512_store_si512(b.minY, pminY);
  _mm512_store_si512(b.maxX, pmaxX);
  _mm512_store_si512(b.maxY, pmaxY);
  b.keep = keep;
  b.back = back;
  b.swap = swap;
}

// Vertices 1 and 2 swapped in the lanes where the area was negative (set-up order).
GLINT_RASTER_AVX512 inline void setupOrder8(__m512d v[3], __mmask8 swap) {
  const __m512d v1 = v[1];
  v[1] = _mm512_mask_blend_pd(swap, v1, v[2]);
  v[2] = _mm512_mask_blend_pd(swap, v[2], v1);
}
struct PlaneFrame8 {
  __m512d x1, y1, x2, y2, invDet;
};
GLINT_RASTER_AVX512 inline void storePlane8(EdgeBatch& b, int p, const __m512d q[3], const PlaneFrame8& f) {
  const __m512d d1 = _mm512_sub_pd(q[1], q[0]), d2 = _mm512_sub_pd(q[2], q[0]);
  _mm256_store_ps(b.c[p], _mm512_cvtpd_ps(q[0]));
  _mm256_store_ps(b.dx[p], _mm512_cvtpd_ps(_mm512_mul_pd(_mm512_sub_pd(_mm512_mul_pd(d1, f.y2), _mm512_mul_pd(d2, f.y1)), f.invDet)));
  _mm256_store_ps(b.dy[p], _mm512_cvtpd_ps(_mm512_mul_pd(_mm512_sub_pd(_mm512_mul_pd(f.x1, d2), _mm512_mul_pd(f.x2, d1)), f.invDet)));
}
// The kept lanes' planes, as Impl::finishSetup solves them (the same double operations in the
// same order, lane by lane; its division by 256 is this exact multiplication by 1/256): around
// vertex 0 in set-up order, z and 1/w, then each varying divided by w.
GLINT_RASTER_AVX512 void planeSetup8(EdgeBatch& b, const float* var, int varyings) {
  const __mmask8 keep = b.keep, swap = b.swap;
  const __m512d sub = _mm512_set1_pd(1.0 / double(kSubPixel));
  __m512d X[3], Y[3], zw[3], invW[3];
  for (int k = 0; k < 3; ++k) {
    X[k] = _mm512_mul_pd(_mm512_cvtepi64_pd(_mm512_load_si512(b.X[k])), sub);
    Y[k] = _mm512_mul_pd(_mm512_cvtepi64_pd(_mm512_load_si512(b.Y[k])), sub);
    zw[k] = _mm512_cvtps_pd(_mm256_load_ps(b.zw[k]));
    invW[k] = _mm512_cvtps_pd(_mm256_load_ps(b.invW[k]));
  }
  const __m512d invWIn[3] = {invW[0], invW[1], invW[2]};  // input order, for the varyings
  setupOrder8(X, swap);
  setupOrder8(Y, swap);
  setupOrder8(zw, swap);
  setupOrder8(invW, swap);
  const __m512d x0 = X[0], y0 = Y[0];
  PlaneFrame8 f;
  f.x1 = _mm512_sub_pd(X[1], x0), f.y1 = _mm512_sub_pd(Y[1], y0);
  f.x2 = _mm512_sub_pd(X[2], x0), f.y2 = _mm512_sub_pd(Y[2], y0);
  f.invDet = _mm512_div_pd(_mm512_set1_pd(1.0), _mm512_sub_pd(_mm512_mul_pd(f.x1, f.y2), _mm512_mul_pd(f.x2, f.y1)));
  _mm256_store_ps(b.xRef, _mm512_cvtpd_ps(x0));
  _mm256_store_ps(b.yRef, _mm512_cvtpd_ps(y0));
  storePlane8(b, 0, zw, f);
  storePlane8(b, 1, invW, f);
  // The varyings four at a time: each kept lane's four as one load, then transposed (two
  // varyings' eight lanes per permutation).
  const __m512i first = _mm512_setr_epi32(0, 4, 8, 12, 16, 20, 24, 28, 1, 5, 9, 13, 17, 21, 25, 29);
  const __m512i second = _mm512_add_epi32(first, _mm512_set1_epi32(2));
  for (int v = 0; v < varyings; v += 4) {
    const __mmask8 four = __mmask8((1u << std::min(4, varyings - v)) - 1u);
    __m256 values[3][4];
    for (int k = 0; k < 3; ++k) {
      __m128 lane[8];
      for (int j = 0; j < 8; ++j)
        lane[j] = (keep >> j) & 1u ? _mm_maskz_loadu_ps(four, var + b.varIndex[k][j] + v) : _mm_setzero_ps();
      // (the lane's position an immediate, as clang requires)
      const __m512 lo = _mm512_insertf32x4(
          _mm512_insertf32x4(_mm512_insertf32x4(_mm512_castps128_ps512(lane[0]), lane[1], 1), lane[2], 2), lane[3], 3);
      const __m512 hi = _mm512_insertf32x4(
          _mm512_insertf32x4(_mm512_insertf32x4(_mm512_castps128_ps512(lane[4]), lane[5], 1), lane[6], 2), lane[7], 3);
      const __m512 a = _mm512_permutex2var_ps(lo, first, hi), c = _mm512_permutex2var_ps(lo, second, hi);
      values[k][0] = _mm512_castps512_ps256(a);
      values[k][1] = _mm512_extractf32x8_ps(a, 1);
      values[k][2] = _mm512_castps512_ps256(c);
      values[k][3] = _mm512_extractf32x8_ps(c, 1);
    }
    for (int u = v; u < std::min(varyings, v + 4); ++u) {
      __m512d q[3];
      for (int k = 0; k < 3; ++k) q[k] = _mm512_mul_pd(_mm512_cvtps_pd(values[k][u - v]), invWIn[k]);
      setupOrder8(q, swap);
      storePlane8(b, 2 + u, q, f);
    }
  }
}

// Sixteen vertices' geometry at once, for the vertex stage on AVX-512: the operations of
// Impl::vertexStage, eyeNormal, outcode() and Impl::snap lane by lane, in the same order (glm's
// mat4 * vec4 is (m0 x + m1 y) + (m2 z + m3 w); mat3 * vec3 is (m0 x + m1 y) + m2 z), so the same
// bits. Writes the clip coordinates, outcodes and (for outcode 0) snapped vertices of vertices
// v .. v + 15, and the eye-space positions and normals into `in`.
struct VertexFrame16 {
  const float* eye;     // eyeFromObject, column-major
  const float* clip;    // clipFromObject
  const float* normal;  // normalFromObject (3x3)
  bool renormalize;
  float sx = 0, sy = 0, tx = 0, ty = 0;  // the viewport transform (Impl::viewport)
};
GLINT_RASTER_AVX512 inline __m512 transformRow16(const float* m, int stride, int row, __m512 x, __m512 y, __m512 z, bool affine) {
  const __m512 a = _mm512_add_ps(_mm512_mul_ps(_mm512_set1_ps(m[row]), x), _mm512_mul_ps(_mm512_set1_ps(m[stride + row]), y));
  const __m512 c = _mm512_mul_ps(_mm512_set1_ps(m[2 * stride + row]), z);
  return affine ? _mm512_add_ps(a, _mm512_add_ps(c, _mm512_set1_ps(m[3 * stride + row]))) : _mm512_add_ps(a, c);
}
GLINT_RASTER_AVX512 void vertexGeometry16(const VertexFrame16& f, const glm::vec3* positions, const glm::vec3* normals,
                                          glm::vec4* clipOut, unsigned* codes, Snapped* snapped, SurfaceBatch& in) {
  static_assert(sizeof(glm::vec3) == 12 && sizeof(glm::vec4) == 16 && kBatch == 16);
  const __m512i stride3 = _mm512_mullo_epi32(_mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15), _mm512_set1_epi32(3));
  const float* p = &positions[0].x;
  const float* q = &normals[0].x;
  const __m512 px = _mm512_i32gather_ps(stride3, p, 4), py = _mm512_i32gather_ps(stride3, p + 1, 4), pz = _mm512_i32gather_ps(stride3, p + 2, 4);
  const __m512 nx = _mm512_i32gather_ps(stride3, q, 4), ny = _mm512_i32gather_ps(stride3, q + 1, 4), nz = _mm512_i32gather_ps(stride3, q + 2, 4);
  // w = 1: m3 * w is m3.
  _mm512_store_ps(in.px, transformRow16(f.eye, 4, 0, px, py, pz, true));
  _mm512_store_ps(in.py, transformRow16(f.eye, 4, 1, px, py, pz, true));
  _mm512_store_ps(in.pz, transformRow16(f.eye, 4, 2, px, py, pz, true));
  const __m512 cx = transformRow16(f.clip, 4, 0, px, py, pz, true), cy = transformRow16(f.clip, 4, 1, px, py, pz, true);
  const __m512 cz = transformRow16(f.clip, 4, 2, px, py, pz, true), cw = transformRow16(f.clip, 4, 3, px, py, pz, true);
  __m512 ex = transformRow16(f.normal, 3, 0, nx, ny, nz, false), ey = transformRow16(f.normal, 3, 1, nx, ny, nz, false);
  __m512 ez = transformRow16(f.normal, 3, 2, nx, ny, nz, false);
  if (f.renormalize) {
    const __m512 len = _mm512_sqrt_ps(_mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(ex, ex), _mm512_mul_ps(ey, ey)), _mm512_mul_ps(ez, ez)));
    const __mmask16 positive = _mm512_cmp_ps_mask(len, _mm512_setzero_ps(), _CMP_GT_OQ);
    ex = _mm512_maskz_div_ps(positive, ex, len);
    ey = _mm512_maskz_div_ps(positive, ey, len);
    ez = _mm512_maskz_div_ps(positive, ez, len);
  }
  _mm512_store_ps(in.nx, ex);
  _mm512_store_ps(in.ny, ey);
  _mm512_store_ps(in.nz, ez);
  // Outcodes: bit i when !(distance to plane i >= 0) (NaN outside).
  const __m512 zero = _mm512_setzero_ps();
  const __m512 dist[6] = {_mm512_add_ps(cw, cx), _mm512_sub_ps(cw, cx), _mm512_add_ps(cw, cy),
                          _mm512_sub_ps(cw, cy), _mm512_add_ps(cw, cz), _mm512_sub_ps(cw, cz)};
  __m512i code = _mm512_setzero_si512();
  for (int i = 0; i < 6; ++i)
    code = _mm512_mask_or_epi32(code, __mmask16(~_mm512_cmp_ps_mask(dist[i], zero, _CMP_GE_OQ)), code, _mm512_set1_epi32(1 << i));
  _mm512_storeu_si512(codes, code);
  const __mmask16 inside = _mm512_cmpeq_epi32_mask(code, _mm512_setzero_si512());
  // Clip coordinates, four vertices per register.
  {
    const __m512 xy0 = _mm512_unpacklo_ps(cx, cy), xy1 = _mm512_unpackhi_ps(cx, cy);
    const __m512 zw0 = _mm512_unpacklo_ps(cz, cw), zw1 = _mm512_unpackhi_ps(cz, cw);
    const __m512 v0 = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(xy0), _mm512_castps_pd(zw0)));  // vertices 0, 4, 8, 12
    const __m512 v1 = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(xy0), _mm512_castps_pd(zw0)));  // 1, 5, 9, 13
    const __m512 v2 = _mm512_castpd_ps(_mm512_unpacklo_pd(_mm512_castps_pd(xy1), _mm512_castps_pd(zw1)));  // 2, 6, 10, 14
    const __m512 v3 = _mm512_castpd_ps(_mm512_unpackhi_pd(_mm512_castps_pd(xy1), _mm512_castps_pd(zw1)));  // 3, 7, 11, 15
    const __m512 a = _mm512_shuffle_f32x4(v0, v1, 0x44), b = _mm512_shuffle_f32x4(v2, v3, 0x44);  // 0 4 1 5, 2 6 3 7
    const __m512 c = _mm512_shuffle_f32x4(v0, v1, 0xEE), d = _mm512_shuffle_f32x4(v2, v3, 0xEE);  // 8 12 9 13, 10 14 11 15
    float* out = &clipOut[0].x;
    _mm512_storeu_ps(out, _mm512_shuffle_f32x4(a, b, 0x88));       // 0 1 2 3
    _mm512_storeu_ps(out + 16, _mm512_shuffle_f32x4(a, b, 0xDD));  // 4 5 6 7
    _mm512_storeu_ps(out + 32, _mm512_shuffle_f32x4(c, d, 0x88));  // 8 9 10 11
    _mm512_storeu_ps(out + 48, _mm512_shuffle_f32x4(c, d, 0xDD));  // 12 13 14 15
  }
  if (!inside) return;
  // Snapping (Impl::snap) where the outcode is 0.
  const __m512 iw = _mm512_div_ps(_mm512_set1_ps(1.0f), cw);
  const __m512 xw = _mm512_add_ps(_mm512_mul_ps(_mm512_mul_ps(cx, iw), _mm512_set1_ps(f.sx)), _mm512_set1_ps(f.tx));
  const __m512 yw = _mm512_add_ps(_mm512_mul_ps(_mm512_mul_ps(cy, iw), _mm512_set1_ps(f.sy)), _mm512_set1_ps(f.ty));
  const __m512 zw = _mm512_add_ps(_mm512_mul_ps(_mm512_mul_ps(cz, iw), _mm512_set1_ps(0.5f)), _mm512_set1_ps(0.5f));
  const __m512 band = _mm512_set1_ps(kGuardBand);
  const __mmask16 within = _mm512_cmp_ps_mask(_mm512_abs_ps(xw), band, _CMP_LE_OQ) & _mm512_cmp_ps_mask(_mm512_abs_ps(yw), band, _CMP_LE_OQ);
  const __m512d sub = _mm512_set1_pd(double(kSubPixel));
  alignas(64) std::int64_t X[16], Y[16];
  alignas(64) float Z[16], W[16];
  _mm512_store_si512(X, _mm512_cvtpd_epi64(_mm512_mul_pd(_mm512_cvtps_pd(_mm512_castps512_ps256(xw)), sub)));
  _mm512_store_si512(X + 8, _mm512_cvtpd_epi64(_mm512_mul_pd(_mm512_cvtps_pd(_mm512_extractf32x8_ps(xw, 1)), sub)));
  _mm512_store_si512(Y, _mm512_cvtpd_epi64(_mm512_mul_pd(_mm512_cvtps_pd(_mm512_castps512_ps256(yw)), sub)));
  _mm512_store_si512(Y + 8, _mm512_cvtpd_epi64(_mm512_mul_pd(_mm512_cvtps_pd(_mm512_extractf32x8_ps(yw, 1)), sub)));
  _mm512_store_ps(Z, zw);
  _mm512_store_ps(W, iw);
  for (unsigned m = inside; m != 0; m &= m - 1) {
    const int j = __builtin_ctz(m);
    snapped[j] = (within >> j) & 1u ? Snapped{X[j], Y[j], Z[j], W[j]} : Snapped{kUnsnapped, 0, 0.0f, 0.0f};
  }
}

#pragma GCC diagnostic pop

// Width-1 lines by the diamond-exit rule (OpenGL 2.1 §3.4.1), exactly, in OpenGL window space
// (y up) on the snapped 1/256-pixel endpoints. Fragment f (centre c) has the open diamond
// R_f = {p : |p.x - c.x| + |p.y - c.y| < 1/2}; the segment from pa to pb produces the fragments
// whose diamonds it meets, except the one holding pb, both endpoints first perturbed by -(e, e^2)
// for an infinitesimal e. For an x-major segment (|slope| <= 1) the distance |p.x - c.x| +
// |p.y - c.y| along the line is smallest at p.x = c.x, so the segment meets R_f when
//   - c.x lies within the perturbed x range, [min(xa, xb), max(xa, xb)), and the line passes
//     within 1/2 of c there: one row per such column, or
//   - the perturbed start (or end) point lies in R_f.
// So the fragments are those interior pixels plus pa's diamond's, less pb's diamond's. Ties: the
// perturbed line's y at a column is y + slope*e - e^2, so a line through a row boundary takes the
// upper row when the slope is positive and the lower otherwise; y-major lines (x - e + O(e^2))
// always take the left column. A point on a diamond's boundary is inside after the perturbation
// exactly when it lies right of the centre (|u - e| + |v - e^2| = 1/2 - sign(u) e + ...).

// The fragment of the line at major coordinate m (column for x-major, row for y-major; OpenGL
// pixel indices): its minor index, or false when m is outside the line's interior range.
inline bool lineInterior(const Tri::Line& l, std::int64_t m, std::int64_t& minor) {
  const std::int64_t c = m * kSubPixel + kHalfPixel;
  const std::int64_t a0 = l.xMajor ? l.xa : l.ya, b0 = l.xMajor ? l.xb : l.yb;  // major axis
  const std::int64_t a1 = l.xMajor ? l.ya : l.xa, b1 = l.xMajor ? l.yb : l.xb;  // minor axis
  if (!(std::min(a0, b0) <= c && c < std::max(a0, b0))) return false;
  std::int64_t d0 = b0 - a0, d1 = b1 - a1;
  std::int64_t num = a1 * d0 + (c - a0) * d1, den = d0;  // the minor coordinate at c is num / den
  if (den < 0) {
    num = -num;
    den = -den;
  }
  const std::int64_t span = den * kSubPixel;
  minor = floorDiv(num, span);
  if (num == minor * span) {  // exactly on a pixel boundary: the perturbation decides
    const bool positiveSlope = (d0 > 0) == (d1 > 0) && d1 != 0;
    if (!(l.xMajor && positiveSlope)) minor -= 1;
  }
  return true;
}

// The pixel (OpenGL indices) whose diamond holds the perturbed point (x, y) (1/256 px), if any.
inline bool diamondOf(std::int64_t x, std::int64_t y, int& i, int& j) {
  const std::int64_t i0 = floorDiv(x, kSubPixel), j0 = floorDiv(y, kSubPixel);
  for (std::int64_t ci = i0 - 1; ci <= i0 + 1; ++ci)
    for (std::int64_t cj = j0 - 1; cj <= j0 + 1; ++cj) {
      const std::int64_t u = x - (ci * kSubPixel + kHalfPixel), v = y - (cj * kSubPixel + kHalfPixel);
      const std::int64_t d = (u < 0 ? -u : u) + (v < 0 ? -v : v);
      if (d < kHalfPixel || (d == kHalfPixel && u > 0)) {
        i = int(ci);
        j = int(cj);
        return true;
      }
    }
  return false;
}

void fillSpan(float* dst, int n, const float* rgba) {
  for (int i = 0; i < n; ++i) std::memcpy(dst + 4 * i, rgba, 4 * sizeof(float));
}

// Perspective-correct Gouraud colours for n pixels of one row: put(i, rgba) for pixel i. Inlined
// into each span below, so both vectorize.
template <class Put>
inline __attribute__((always_inline)) void gouraudPixels(const Tri::Plane& invW, const Tri::Plane* colour, int x, int n,
                                                         float xOff, float fy, Put put) {
  const float wc = invW.c, wdx = invW.dx, wdy = invW.dy;
  float cc[4], cdx[4], cdy[4];
  for (int k = 0; k < 4; ++k) {
    cc[k] = colour[k].c;
    cdx[k] = colour[k].dx;
    cdy[k] = colour[k].dy;
  }
  const float xStart = float(x);
  for (int i = 0; i < n; ++i) {
    const float fx = (xStart + float(i)) + xOff;
    const float w = 1.0f / ((wc + wdx * fx) + wdy * fy);
    float c[4];
    for (int k = 0; k < 4; ++k) c[k] = ((cc[k] + cdx[k] * fx) + cdy[k] * fy) * w;
    put(i, c);
  }
}

// The linear colours, for the film.
__attribute__((target_clones("avx2", "default"))) void gouraudSpan(const Tri::Plane& invW, const Tri::Plane* colour,
                                                                  int x, int n, float xOff, float fy, float* dst) {
  gouraudPixels(invW, colour, x, n, xOff, fy, [dst](int i, const float* c) {
    for (int k = 0; k < 4; ++k) dst[4 * i + k] = c[k];
  });
}

// The same colours encoded for 8-bit output, linear encoding: Encoder::channel() and alpha()
// written out (rgb times exposure, alpha times 1, toUnorm8) so that the loop vectorizes.
__attribute__((target_clones("avx2", "default"))) void gouraudSpanLinear8(const Tri::Plane& invW, const Tri::Plane* colour,
                                                                         int x, int n, float xOff, float fy, float exposure,
                                                                         std::uint8_t* dst) {
  const float scale[4] = {exposure, exposure, exposure, 1.0f};
  gouraudPixels(invW, colour, x, n, xOff, fy, [dst, &scale](int i, const float* c) {
    std::uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= std::uint32_t(toUnorm8(scale[k] * c[k])) << (8 * k);
    std::memcpy(dst + 4 * i, &v, 4);
  });
}

// A batch of lit colours encoded for 8-bit output, linear encoding, one RGBA word per lane: the
// bytes Encoder::channel() and alpha() give, written out so that the loop vectorizes (16 lanes in
// one register on x86-64-v4, AVX-512; the same IEEE operations on every clone, so the same bytes).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void encodeLanesLinear8(const ColorBatch& c, float exposure,
                                                                         std::uint32_t* out) {
  encodeLinear8<kBatch>(c.r, c.g, c.b, c.a, exposure, out);
}

// Where the tile stage writes: the film's linear floats, or the image's bytes encoded by the
// scene's Encoder (the one encoding; the 8-bit path encodes as it goes instead of keeping floats).
struct FilmWriter {
  using Pixel = float;
  static constexpr bool kEncodes = false;  // linear values out (films, and tiles that blend)
  struct Prepared {
    float rgba[4];
  };
  static Prepared prepare(const float* rgba) { return {{rgba[0], rgba[1], rgba[2], rgba[3]}}; }
  static void fill(float* dst, int n, const Prepared& p) { fillSpan(dst, n, p.rgba); }
  static void fillFlat(float* dst, int n, const Tri& t) { fillSpan(dst, n, t.flat); }
  static void gouraud(const Tri::Plane& invW, const Tri::Plane* colour, int x, int n, float xOff, float fy, float* dst) {
    gouraudSpan(invW, colour, x, n, xOff, fy, dst);
  }
  static void putRow(float* dst, const float* rgba, int n) { std::memcpy(dst, rgba, sizeof(float) * 4 * std::size_t(n)); }
  static void put(float* dst, float r, float g, float b, float a) {
    dst[0] = r;
    dst[1] = g;
    dst[2] = b;
    dst[3] = a;
  }
  // Lanes 0 .. count - 1 of c, lane j to dst[j].
  static void putLanes(float* const* dst, const ColorBatch& c, int count) {
    for (int j = 0; j < count; ++j) put(dst[j], c.r[j], c.g[j], c.b[j], c.a[j]);
  }
};

struct ImageWriter {
  using Pixel = std::uint8_t;
  static constexpr bool kEncodes = true;  // the image's encoding out
  Encoder encoder;
  bool wide = false;  // the Gouraud spans and the fills on AVX-512 (avx512Spans())
  using Prepared = std::uint32_t;  // the encoded pixel
  Prepared prepare(const float* rgba) const {
    std::uint8_t px[4];
    put(px, rgba[0], rgba[1], rgba[2], rgba[3]);
    std::uint32_t v;
    std::memcpy(&v, px, 4);
    return v;
  }
  void fill(std::uint8_t* dst, int n, Prepared v) const {
    if (wide) return fillWords16(dst, n, v);
    for (int i = 0; i < n; ++i) std::memcpy(dst + 4 * i, &v, 4);
  }
  void fillFlat(std::uint8_t* dst, int n, const Tri& t) const { fill(dst, n, t.flatEncoded); }
  void gouraud(const Tri::Plane& invW, const Tri::Plane* colour, int x, int n, float xOff, float fy, std::uint8_t* dst) const {
    if (encoder.encoding == Encoding::Linear) {
      (wide ? gouraudSpanLinear8x16 : gouraudSpanLinear8)(invW, colour, x, n, xOff, fy, encoder.exposure, dst);
      return;
    }
    float rgba[4 * kTileSize];
    gouraudSpan(invW, colour, x, n, xOff, fy, rgba);
    encoder.encodeRow(rgba, n, dst);
  }
  void putRow(std::uint8_t* dst, const float* rgba, int n) const { encoder.encodeRow(rgba, n, dst); }
  // Values already encoded (a blend tile under sRGB output): only rounded to 8 bits.
  static void putEncodedRow(std::uint8_t* dst, const float* rgba, int n) { Encoder{}.encodeRow(rgba, n, dst); }
  void put(std::uint8_t* dst, float r, float g, float b, float a) const {
    dst[0] = encoder.channel(r);
    dst[1] = encoder.channel(g);
    dst[2] = encoder.channel(b);
    dst[3] = Encoder::alpha(a);
  }
  void putLanes(std::uint8_t* const* dst, const ColorBatch& c, int count) const {
    if (encoder.encoding != Encoding::Linear) {
      for (int j = 0; j < count; ++j) put(dst[j], c.r[j], c.g[j], c.b[j], c.a[j]);
      return;
    }
    std::uint32_t v[kBatch];
    encodeLanesLinear8(c, encoder.exposure, v);
    for (int j = 0; j < count; ++j) std::memcpy(dst[j], &v[j], 4);
  }
};

// Phong's fragments before their perspective division: at each pixel the planes of 1/w, the eye
// position, the eye normal and, under colour material, the vertex colour. The fragment queue of
// resolve() keeps its pixels so, up to a full batch (kBatch lanes, or two batches when it lights
// them in pairs) plus the run that overflows it, and divides, renormalizes and lights them a full
// batch at a time: per batch, not per run.
struct PhongQueue {
  static constexpr int kLanes = 3 * kBatch;  // a run's kBatch lanes start at any count below 2 kBatch (lit in pairs)
  static constexpr int kInvW = 0, kPos = 1, kNormal = 4, kColor = 7, kRows = 11;
  alignas(64) float v[kRows][kLanes];
};

// The planes at `lanes` (1..kBatch) pixels of a row from x on, into lanes at .. at + kBatch - 1 of
// q (those past `lanes` repeat the last pixel); the colour's only with `colors`. Written with GCC's
// vector types, so each clone evaluates a plane in whole registers (one on AVX-512) and stores it
// at once; per lane the operations of Tri::Plane::at. (The plain loops, which GCC vectorized in
// quarter registers with shuffles between, cost 40 cycles a run, 8% of the torus' Phong frame.)
typedef float Lanes16 __attribute__((vector_size(4 * kBatch)));
typedef std::int32_t Ints16 __attribute__((vector_size(4 * kBatch)));
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void phongPlanes(const Tri& t, int x, int lanes, float xOff,
                                                                  float fy, bool colors, PhongQueue& q, int at) {
  static_assert(kBatch == 16, "Lanes16 is one batch");
  const Ints16 j = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  const Ints16 last = j - j + (lanes - 1);
  const Lanes16 fx = __builtin_convertvector(x + (j < last ? j : last), Lanes16) + xOff;
  static_assert(PhongQueue::kPos == 1 && kPhongPos == 0 && PhongQueue::kColor == 7 && kPhongColor == 6,
                "row k + 1 is varying k");
  const int rows = colors ? PhongQueue::kRows : PhongQueue::kColor;
  for (int k = 0; k < rows; ++k) {
    const Tri::Plane& plane = k == PhongQueue::kInvW ? t.invW : t.var[k - 1];
    const Lanes16 v = (plane.c + plane.dx * fx) + plane.dy * fy;  // Plane::at, lane by lane
    std::memcpy(q.v[k] + at, &v, sizeof v);
  }
}

// The vertex colour of lanes 0 .. kBatch - 1 of q, perspective-correct (w rounded as
// PerspectiveLanes' is).
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void phongColors(const PhongQueue& q, ColorBatch& colors) {
  float w[kBatch];
  for (int j = 0; j < kBatch; ++j) w[j] = 1.0f / q.v[PhongQueue::kInvW][j];
  float* dst[4] = {colors.r, colors.g, colors.b, colors.a};
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < kBatch; ++j) dst[k][j] = q.v[PhongQueue::kColor + k][j] * w[j];
}
// q's rows as the lighting's PerspectiveLanes: the division by w, the renormalization (for
// render.normalize "always"; "rescale" and "off" use the interpolated normal as it is, as a
// per-fragment shader without normalize() does) and a back face's negation are the lighting's.
inline PerspectiveLanes perspectiveLanes(const PhongQueue& q, bool negate, bool renormalize) {
  PerspectiveLanes in;
  in.invW = q.v[PhongQueue::kInvW];
  for (int k = 0; k < 3; ++k) in.p[k] = q.v[PhongQueue::kPos + k], in.n[k] = q.v[PhongQueue::kNormal + k];
  in.negate = negate, in.renormalize = renormalize;
  return in;
}
// Lanes 0 .. kBatch - 1 of q made Phong's inputs, and with `colors` (colour material) the
// perspective-correct vertex colour into *colors.
void phongFinish(const PhongQueue& q, bool negate, bool renormalize, SurfaceBatch& in, ColorBatch* colors) {
  perspectiveDivide(perspectiveLanes(q, negate, renormalize), 0, in);
  if (colors) phongColors(q, *colors);
}
// Phong's inputs for `lanes` (1..kBatch) pixels of a row from x on (unused lanes repeat the last),
// and with `colors` (colour material) the interpolated vertex colours.
void phongInputs(const Tri& t, int x, int lanes, float xOff, float fy, bool negate, bool renormalize, SurfaceBatch& in,
                 ColorBatch* colors = nullptr) {
  PhongQueue q;
  phongPlanes(t, x, lanes, xOff, fy, colors != nullptr, q, 0);
  phongFinish(q, negate, renormalize, in, colors);
}

}  // namespace

struct RasterRenderer::Impl {
  std::vector<std::uint32_t> sourceOf;  // alpha scenes (drawOrder): each submitted triangle's input index
  Scene scene;
  View view;
  Frame frame;
  Encoder encoder;
  int threads;
  int width, height, tilesX, tilesY;
  const LightingState& lighting;
  std::vector<ObjectState> objects;
  std::vector<std::size_t> objectFirstTriangle;  // global index of each object's first triangle
  std::vector<Chunk> chunks;
  struct VertexItem {
    int object;
    std::size_t begin, end;
  };
  std::vector<VertexItem> vertexItems;
  struct Scratch {
    std::vector<float> depth;
    std::vector<std::uint32_t> id;
    std::vector<std::uint32_t> blend;  // the tile's blend primitives' tags, in order
    std::vector<float> color;          // a tile with blend primitives: its colours, RGBA per pixel
    // Light culling: the tile's lights, and each of its cells' (kCullCell pixels square, row by
    // row) as cellLights[cellBegin[c], cellBegin[c + 1]); a tile with blend primitives uses its
    // own list everywhere (cellsOn false).
    std::vector<std::uint32_t> lights, cellLights;
    std::uint32_t cellBegin[kCellsPerTile * kCellsPerTile + 1] = {};
    bool cellsOn = false;
  };
  std::vector<Scratch> scratch;

  std::function<void(double)> progress;
  std::atomic<int> tilesDone{0};
  bool probed = false;  // probe() ran the geometry stages
  // render.outline: each tile's visible surface (eye depth and normal) captured during the frame,
  // then the outline rule applied over the finished frame.
  SurfaceBuffer surface;
  bool capturing = false;
  bool wide = false;  // this frame's coverage, spans, fills and run search on AVX-512 (avx512Spans())
  bool prefetchPlanes = false;  // the resolve prefetches the runs' planes (this frame's records exceed kPrefetchRecords)
  // render.shadows "map": the lights' shadow maps, rendered once (the scene and view are fixed).
  std::unique_ptr<ShadowMaps> shadows;
  // Light culling (render.light_culling with some light's range set): each tile's fragments and
  // each block of vertices are lit only by the lights whose range reaches the region they lie in
  // (lightsReaching); the lights left out have a window of exactly zero there, so the image is
  // the same as with every light. tileLights is the list in force on this thread: the tile's
  // while shadeTile resolves it, every light elsewhere (the alpha test, explain's probe).
  // A tile's pixel rectangle [x0, x1) x [y0, y1).
  struct TileRect {
    int x0, y0, x1, y1;
  };
  bool culling = false;
  glm::dmat4 eyeFromClip{1.0};
  std::vector<std::uint32_t> lightListCounts;  // RasterRenderer::lightListCounts
  static inline thread_local LightSet tileLights{};
  struct ScopedLights {
    LightSet saved;
    explicit ScopedLights(LightSet set) : saved(tileLights) { tileLights = set; }
    ~ScopedLights() { tileLights = saved; }
    ScopedLights(const ScopedLights&) = delete;
    ScopedLights& operator=(const ScopedLights&) = delete;
  };
  // A region of eye space that holds every point a list is used for: a box and (tiles) the
  // tile's four side planes, n . p + w >= 0 inside.
  struct CullRegion {
    bool empty = false;  // no point: only the lights without a range
    glm::vec3 lo, hi;
    glm::vec4 planes[4];
    int planeCount = 0;
  };
  // The enabled lights, ascending, that can reach a point of `region`: every light without a
  // range, and each one with a range whose sphere meets the box and lies on the inner side of each
  // plane. The sphere is widened by a margin far above the rounding of the points' coordinates
  // (1e-4 of the distances involved), so that no light with a non-zero window is left out.
  void lightsReaching(const CullRegion& region, LightSet candidates, std::vector<std::uint32_t>& out, bool append = false) const {
    if (!append) out.clear();
    const std::size_t count = candidates.size(lighting.lights.size());
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = candidates[k];
      const EyeLight& l = lighting.lights[i];
      if (!(l.range > 0.0f)) {
        out.push_back(std::uint32_t(i));
        continue;
      }
      if (region.empty) continue;
      const glm::vec3 c = l.position;
      const float margin = 1e-4f * (glm::length(c) + l.range + glm::length(region.hi - region.lo)) + 1e-6f;
      const float r = l.range + margin;
      const glm::vec3 nearest = glm::clamp(c, region.lo, region.hi);
      const glm::vec3 d = c - nearest;
      if (glm::dot(d, d) > r * r) continue;
      bool inside = true;
      for (int k = 0; k < region.planeCount && inside; ++k)
        inside = glm::dot(glm::vec3(region.planes[k]), c) + region.planes[k].w >= -r;
      if (inside) out.push_back(std::uint32_t(i));
    }
  }
  // The region of a tile's visible fragments: the part of the tile's frustum between the
  // nearest and farthest depths its visibility pass kept (widened by 4e-6 of the depth range, a
  // few times the rounding of the depth planes), from the near plane when it has blend
  // primitives (they lie in front of the opaque depth) and to the far plane where it shows the
  // background under them. Eye points from window coordinates through inverse(clipFromEye).
  // `r`: the pixels (a tile, or a cell of the tile `tile`), whose visibility is in `s`.
  CullRegion tileRegion(const TileRect& r, const TileRect& tile, const Scratch& s) const {
    float dmin = 1.0f, dmax = 0.0f;
    bool background = false;
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) {
        const std::size_t k = std::size_t(y - tile.y0) * kTileSize + std::size_t(x - tile.x0);
        if (s.id[k] == kNoTriangle) {
          background = true;
          continue;
        }
        dmin = std::min(dmin, s.depth[k]);
        dmax = std::max(dmax, s.depth[k]);
      }
    if (!s.blend.empty()) {
      dmin = 0.0f;
      if (background) dmax = 1.0f;
    }
    CullRegion region;
    if (dmin > dmax) {  // nothing is shaded here
      region.empty = true;
      return region;
    }
    const double zlo = 2.0 * std::max(0.0, double(dmin) - 4e-6) - 1.0, zhi = 2.0 * std::min(1.0, double(dmax) + 4e-6) - 1.0;
    const double xl = 2.0 * r.x0 / width - 1.0, xr = 2.0 * r.x1 / width - 1.0;
    const double yt = 1.0 - 2.0 * r.y0 / height, yb = 1.0 - 2.0 * r.y1 / height;  // image rows run top-down
    auto eyeAt = [&](double x, double y, double z) {
      const glm::dvec4 p = eyeFromClip * glm::dvec4(x, y, z, 1.0);
      return glm::dvec3(p) / p.w;
    };
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi = -lo;
    for (double x : {xl, xr})
      for (double y : {yb, yt})
        for (double z : {zlo, zhi}) {
          const glm::dvec3 p = eyeAt(x, y, z);
          lo = glm::min(lo, p);
          hi = glm::max(hi, p);
        }
    region.lo = glm::vec3(lo);
    region.hi = glm::vec3(hi);
    // The side planes, through the tile's edges from the near to the far plane, facing inwards.
    const glm::dvec3 centre = eyeAt(0.5 * (xl + xr), 0.5 * (yb + yt), 0.0);
    const double edges[4][4] = {{xl, yb, xl, yt}, {xr, yb, xr, yt}, {xl, yb, xr, yb}, {xl, yt, xr, yt}};
    for (const auto& e : edges) {
      const glm::dvec3 a = eyeAt(e[0], e[1], -1.0), b = eyeAt(e[2], e[3], -1.0), c = eyeAt(e[0], e[1], 1.0);
      glm::dvec3 n = glm::cross(b - a, c - a);
      const double len = glm::length(n);
      if (!(len > 0.0)) continue;
      n /= len;
      if (glm::dot(n, centre - a) < 0.0) n = -n;
      region.planes[region.planeCount++] = glm::vec4(glm::vec3(n), float(-glm::dot(n, a)));
    }
    return region;
  }
  const std::vector<glm::vec3>& visibilityAt(const glm::vec3& p, const glm::vec3& n) const {
    thread_local std::vector<glm::vec3> v;
    shadows->visibilities(lighting, p, n, v);
    return v;
  }

  Impl(const Scene& s, const View& v, const RasterOptions& options)
      : scene(sceneHasAlpha(s) ? sceneInDrawOrder(s, v.camera.eyeFromWorld(), &sourceOf) : s), view(v), frame(makeFrame(scene, view)), encoder(encoderFor(scene.image)), lighting(frame.lighting),
        progress(options.progress) {
    threads = resolveThreadCount(options.threads ? options.threads : scene.render.raster.threads);
    width = view.width;
    height = view.height;
    GLINT_CHECK(width > 0 && height > 0);
    tilesX = (width + kTileSize - 1) / kTileSize;
    tilesY = (height + kTileSize - 1) / kTileSize;
    const bool twoSide = scene.lightModel.twoSide;

    std::size_t totalTriangles = 0;
    objects.resize(frame.objects.size());
    for (std::size_t i = 0; i < frame.objects.size(); ++i) {
      ObjectState& st = objects[i];
      static_cast<ObjectFrame&>(st) = std::move(frame.objects[i]);
      if (st.meshMaterials) st.vertexMaterial = st.mesh->vertexMaterial.data();
      st.varyings = st.shading == Shading::Phong ? (st.colorMaterial ? 10 : 6) : (twoSide ? 8 : 4);
      if (st.mesh) {
        for (std::size_t m = 0; m < st.front.size(); ++m) {
          const Material& mat = st.meshMaterials ? st.mesh->materials[m] : st.object->material;
          st.textures.push_back(mat.texture ? &*mat.texture : nullptr);
          st.alphaModes.push_back(mat.alphaMode);
          st.alphaCutoffs.push_back(mat.alphaCutoff);
          st.textured = st.textured || mat.texture;
          const bool emission = st.lit && mat.emissionTexture;
          st.emissionTextures.push_back(emission ? &*mat.emissionTexture : nullptr);
          st.emissionScales.push_back(emission ? emissionFactor(mat, st.front[m].reflection) : glm::vec3(0.0f));
          st.textured = st.textured || emission;
          ObjectState::Maps maps;
          static_cast<MaterialMaps&>(maps) = materialMaps(mat);
          const bool ggx = st.front[m].reflection == Reflection::Ggx || st.back[m].reflection == Reflection::Ggx;
          maps.on = st.lit && st.shading == Shading::Phong && ggx && maps.any();
          st.textured = st.textured || maps.on;
          if (maps.on && maps.normal && st.mesh->hasTangents()) st.tangentVar = 0;  // placed below
          st.maps.push_back(maps);
        }
      }
      if (st.textured) {
        st.splitSpecular = st.lit && scene.lightModel.colorControl == ColorControl::SeparateSpecular;
        if (st.splitSpecular && st.shading != Shading::Phong) {
          st.secondaryVar = st.varyings;
          st.varyings += twoSide ? 6 : 3;
        }
        st.texVar = st.varyings;
        st.varyings += 2;
        if (st.tangentVar >= 0) {
          st.tangentVar = st.varyings;
          st.varyings += 4;
        }
      }
      if (scene.fog && st.shading != Shading::Phong) st.fogVar = st.varyings++;
      GLINT_CHECK(st.varyings <= kMaxVaryings);
      std::size_t nv = st.mesh ? st.mesh->positions.size() : 0;
      st.clip.resize(nv);
      st.outcodes.resize(nv);
      st.snapped.resize(nv);
      st.var.resize(nv * std::size_t(st.varyings));
      for (std::size_t b = 0; b < nv; b += kChunkVertices)
        vertexItems.push_back({int(i), b, std::min(nv, b + kChunkVertices)});
      objectFirstTriangle.push_back(totalTriangles);
      totalTriangles += st.mesh ? st.mesh->triangleCount() : 0;
    }
    frame.objects.clear();
    const std::size_t chunkSize = std::max(kChunkTriangles, (totalTriangles + kMaxChunks - 1) / kMaxChunks);
    GLINT_CHECK(chunkSize * 7 <= kLocalMask);  // a clipped triangle fans into at most 7
    for (std::size_t b = 0; b < totalTriangles; b += chunkSize) {
      Chunk c;
      c.firstTriangle = b;
      c.endTriangle = std::min(totalTriangles, b + chunkSize);
      c.bins.resize(std::size_t(tilesX) * std::size_t(tilesY));
      chunks.push_back(std::move(c));
    }
    for (Chunk& c : chunks) c.maxBinEntries = kMaxBinEntries / chunks.size();
    GLINT_CHECK(objects.size() < 65536);
    GLINT_CHECK(totalTriangles < RasterRenderer::kNoItem);  // every source index fits Tri::source
    scratch.resize(std::size_t(threads));
    if (scene.render.shadows == Shadows::Map) {
      shadows = std::make_unique<ShadowMaps>(scene, view, threads);
      if (!shadows->any()) shadows.reset();
    }
    if (scene.render.lightCulling)
      for (const EyeLight& l : lighting.lights) culling = culling || l.range > 0.0f;
    eyeFromClip = glm::inverse(glm::dmat4(frame.clipFromEye));
    if (culling)
      lightListCounts.assign(std::size_t((width + kCullCell - 1) / kCullCell) * std::size_t((height + kCullCell - 1) / kCullCell), 0);
  }

  // §2.11.3: a normal by the inverse transpose (rescaled, render.normalize "rescale"), then
  // renormalized unless render.normalize is "off" or "rescale" (GL_NORMALIZE).
  static glm::vec3 eyeNormal(const ObjectState& st, const glm::vec3& nObject) {
    glm::vec3 n = st.normalFromObject * nObject;
    if (st.renormalize) {
      const float len = glm::length(n);
      n = len > 0.0f ? n / len : glm::vec3(0.0f);
    }
    return n;
  }

  // Material m of a face (front or back) as lit with current colour c: the prepared one, or under
  // colour material (§2.14.3) the colour replacing the tracked properties, in `scratch`.
  static const PreparedMaterial& litMaterial(const ObjectState& st, std::size_t m, bool back, const glm::vec4& c,
                                             PreparedMaterial& scratch) {
    if (!st.colorMaterial) return (back ? st.back : st.front)[m];
    applyColor((back ? st.backTerms : st.frontTerms)[m], c, scratch);
    return scratch;
  }

  // Whether triangle t's face takes GGX's inputs from its material maps (mappedSpan).
  static bool mappedFace(const Tri& t, const ObjectState& st, bool useBack) {
    return st.maps[t.material].on && (useBack ? st.back : st.front)[t.material].reflection == Reflection::Ggx;
  }

  void vertexStage(const VertexItem& item) {
    ObjectState& st = objects[std::size_t(item.object)];
    const Mesh& mesh = *st.mesh;
    const int nvar = st.varyings;
    const bool twoSide = scene.lightModel.twoSide;
    PendingVertices pending;
    // Light culling: the block's eye-space box (the positions computed as below), and its lights.
    thread_local std::vector<std::uint32_t> blockLights;
    std::optional<ScopedLights> scoped;
    if (culling && st.lit && st.shading != Shading::Phong) {
      CullRegion region;
      region.lo = glm::vec3(std::numeric_limits<float>::infinity());
      region.hi = -region.lo;
      for (std::size_t v = item.begin; v < item.end; ++v) {
        const glm::vec3 pEye(st.eyeFromObject * glm::vec4(mesh.positions[v], 1.0f));
        region.lo = glm::min(region.lo, pEye);
        region.hi = glm::max(region.hi, pEye);
      }
      lightsReaching(region, LightSet{}, blockLights);
      scoped.emplace(LightSet::only(blockLights));
    }
    // On AVX-512, lit Gouraud or flat vertices with no per-vertex extras go 16 at a time
    // (vertexGeometry16) straight into a lighting batch.
    const bool blocks = wide && st.lit && st.shading != Shading::Phong && st.fogVar < 0 && st.texVar < 0 &&
                        st.tangentVar < 0 && !st.colorMaterial;
    VertexFrame16 frame16{&st.eyeFromObject[0][0], &st.clipFromObject[0][0], &st.normalFromObject[0][0], st.renormalize};
    viewport(frame16.sx, frame16.sy, frame16.tx, frame16.ty);
    for (std::size_t v = item.begin; v < item.end; ++v) {
      if (blocks && pending.count == 0 && v + kBatch <= item.end) {
        const std::size_t m = st.vertexMaterial ? st.vertexMaterial[v] : 0;
        bool one = true;
        if (st.vertexMaterial)
          for (std::size_t k = 1; k < std::size_t(kBatch); ++k) one &= st.vertexMaterial[v + k] == m;
        if (one) {
          vertexGeometry16(frame16, &mesh.positions[v], &mesh.normals[v], &st.clip[v], &st.outcodes[v], &st.snapped[v], pending.in);
          pending.count = kBatch;
          pending.material = m;
          for (int j = 0; j < kBatch; ++j) pending.vertex[j] = v + std::size_t(j);
          flushLit(st, pending);
          v += kBatch - 1;
          continue;
        }
      }
      const glm::vec4 pObj(mesh.positions[v], 1.0f);
      const glm::vec4 pEye4 = st.eyeFromObject * pObj;
      const glm::vec3 pEye(pEye4);
      const glm::vec4 clip = st.clipFromObject * pObj;
      st.clip[v] = clip;
      st.outcodes[v] = outcode(clip);
      if (st.outcodes[v] == 0 && !snap(clip, st.snapped[v])) st.snapped[v].X = kUnsnapped;
      const glm::vec3 n = eyeNormal(st, mesh.normals[v]);
      float* out = &st.var[v * std::size_t(nvar)];
      if (st.fogVar >= 0) out[st.fogVar] = fogCoordinate(pEye);  // per vertex, interpolated (§3.10)
      if (st.texVar >= 0) {  // a mesh without texture coordinates: GL's current (0, 0)
        const glm::vec2 tc = mesh.hasTexcoords() ? mesh.texcoords[v] : glm::vec2(0.0f);
        const Texture* tex = st.textures[st.vertexMaterial ? st.vertexMaterial[v] : 0];
        const glm::vec4 m = tex ? tex->matrix * glm::vec4(tc, 0.0f, 1.0f) : glm::vec4(tc, 0.0f, 1.0f);  // affine: q = 1
        out[st.texVar] = m.x;
        out[st.texVar + 1] = m.y;
      }
      if (st.tangentVar >= 0) {  // the tangent as a direction: by the modelview's upper 3x3
        const glm::vec4& tan = mesh.tangents[v];
        const glm::vec3 te = glm::mat3(st.eyeFromObject) * glm::vec3(tan);
        out[st.tangentVar] = te.x;
        out[st.tangentVar + 1] = te.y;
        out[st.tangentVar + 2] = te.z;
        out[st.tangentVar + 3] = tan.w;
      }
      if (st.shading == Shading::Phong) {
        out[kPhongPos + 0] = pEye.x;
        out[kPhongPos + 1] = pEye.y;
        out[kPhongPos + 2] = pEye.z;
        out[kPhongNormal + 0] = n.x;
        out[kPhongNormal + 1] = n.y;
        out[kPhongNormal + 2] = n.z;
        if (st.colorMaterial) {
          const glm::vec4 c = st.colorAt(v);
          for (int k = 0; k < 4; ++k) out[kPhongColor + k] = c[k];
        }
        continue;
      }
      if (!st.lit) {
        // Unlit: the vertex's colour as it is, on both sides.
        const glm::vec4 c = mesh.colors.size() == mesh.positions.size() ? mesh.colors[v] : st.object->material.diffuse;
        for (int side = 0; side < (twoSide ? 2 : 1); ++side) std::memcpy(out + 4 * side, &c[0], 4 * sizeof(float));
        continue;
      }
      // Lit: kBatch vertices at a time, in runs of one material (flushLit).
      const std::size_t m = st.vertexMaterial ? st.vertexMaterial[v] : 0;
      if (pending.count > 0 && (pending.material != m || pending.count == kBatch)) flushLit(st, pending);
      const int j = pending.count++;
      pending.material = m;
      pending.vertex[j] = v;
      pending.in.px[j] = pEye.x, pending.in.py[j] = pEye.y, pending.in.pz[j] = pEye.z;
      pending.in.nx[j] = n.x, pending.in.ny[j] = n.y, pending.in.nz[j] = n.z;
      if (st.colorMaterial) {
        const glm::vec4 c = st.colorAt(v);
        pending.colors.r[j] = c.r, pending.colors.g[j] = c.g, pending.colors.b[j] = c.b, pending.colors.a[j] = c.a;
      }
    }
    if (pending.count > 0) flushLit(st, pending);
  }

  // Lanes count .. kBatch - 1 of a gathered batch (vertices or fragments) made lane 0's again:
  // finite inputs for lanes whose results are never stored.
  static void repeatLaneZero(SurfaceBatch& in, ColorBatch& colors, int count) {
    for (int j = count; j < kBatch; ++j) {
      in.px[j] = in.px[0], in.py[j] = in.py[0], in.pz[j] = in.pz[0];
      in.nx[j] = in.nx[0], in.ny[j] = in.ny[0], in.nz[j] = in.nz[0];
      colors.r[j] = colors.r[0], colors.g[j] = colors.g[0], colors.b[j] = colors.b[0], colors.a[j] = colors.a[0];
    }
  }

  // Shadow maps for a batch: each of the first `lanes` lanes' visibility of every light (the
  // values visibilityAt gives at its point and normal), one batch per light of
  // LightingState::lights, as shadeBatch takes it; the unused lanes get lane 0's (their results
  // are never stored). ShadowMaps::visibilityLanes looks a light up for all lanes at once.
  const ColorBatch* laneVisibility(const SurfaceBatch& in, int lanes) const {
    thread_local std::vector<ColorBatch> vis;
    vis.resize(lighting.lights.size());
    GLINT_CHECK(shadows->lightCount() == vis.size());
    for (std::size_t i = 0; i < vis.size(); ++i) {
      ColorBatch& v = vis[i];
      shadows->visibilityLanes(i, lighting.lights[i], in, lanes, v.r);
      std::copy(v.r, v.r + kBatch, v.g);
      std::copy(v.r, v.r + kBatch, v.b);
    }
    return vis.data();
  }

  // Up to kBatch lit vertices of one material waiting for the lighting (vertexStage).
  struct PendingVertices {
    int count = 0;
    std::size_t material = 0;
    std::size_t vertex[kBatch];
    SurfaceBatch in;
    ColorBatch colors;
  };
  // The lighting of the pending vertices, front (and back, with the normals negated, under
  // two-sided lighting) through shadeBatch with the block's lights and, with shadow maps, each
  // vertex's visibility (looked up where the lighting is evaluated: at the vertex). Stored as
  // the fragment stage reads it: the two colours apart (texturing comes between), or their
  // unclamped sum, each clamped, which the fragment clamps (§3.9 colour sum).
  void flushLit(ObjectState& st, PendingVertices& p) const {
    const int lanes = p.count;
    p.count = 0;
    repeatLaneZero(p.in, p.colors, lanes);
    const int nvar = st.varyings;
    const bool twoSide = scene.lightModel.twoSide;
    for (int side = 0; side < (twoSide ? 2 : 1); ++side) {
      const bool back = side == 1;
      SurfaceBatch in = p.in;
      in.lanes = lanes;
      if (back)
        for (int j = 0; j < kBatch; ++j) in.nx[j] = -in.nx[j], in.ny[j] = -in.ny[j], in.nz[j] = -in.nz[j];
      const ColorBatch* vis = shadows ? laneVisibility(in, lanes) : nullptr;  // looked up at the vertex
      ColorBatch primary, secondary;
      if (st.colorMaterial)
        shadeBatch(lighting, (back ? st.backTerms : st.frontTerms)[p.material], in, p.colors, primary, &secondary, tileLights, vis);
      else
        shadeBatch(lighting, (back ? st.back : st.front)[p.material], in, primary, &secondary, tileLights, vis);
      for (int j = 0; j < lanes; ++j) {
        float* out = &st.var[p.vertex[j] * std::size_t(nvar)];
        float* dst = out + 4 * side;
        if (st.secondaryVar >= 0) {  // apart: texturing comes before the colour sum
          float* sec = out + st.secondaryVar + 3 * side;
          dst[0] = primary.r[j], dst[1] = primary.g[j], dst[2] = primary.b[j], dst[3] = primary.a[j];
          sec[0] = secondary.r[j], sec[1] = secondary.g[j], sec[2] = secondary.b[j];
        } else {
          dst[0] = primary.r[j] + secondary.r[j];
          dst[1] = primary.g[j] + secondary.g[j];
          dst[2] = primary.b[j] + secondary.b[j];
          dst[3] = primary.a[j];
        }
      }
    }
  }

  // Viewport transform and snapping of one clipped triangle; appends its set-up to the chunk.
  void setupTriangle(Chunk& chunk, const ObjectState& st, std::size_t source, const ClipVertex* v0, const ClipVertex* v1,
                     const ClipVertex* v2, const float* flatFront, const float* flatBack, std::uint16_t material) {
    Snapped s[3];
    if (!snap(v0->pos, s[0]) || !snap(v1->pos, s[1]) || !snap(v2->pos, s[2])) return;
    setupSnapped(chunk, st, source, s[0], s[1], s[2], v0->var, v1->var, v2->var, flatFront, flatBack, material);
  }

  // A triangle from its snapped vertices and their varyings.
  void setupSnapped(Chunk& chunk, const ObjectState& st, std::size_t source, const Snapped& s0, const Snapped& s1,
                    const Snapped& s2, const float* var0, const float* var1, const float* var2, const float* flatFront,
                    const float* flatBack, std::uint16_t material) {
    const float* vars[3] = {var0, var1, var2};
    const std::int64_t X[3] = {s0.X, s1.X, s2.X}, Y[3] = {s0.Y, s1.Y, s2.Y};
    // Doubled signed area in image space (y down). OpenGL's window space has y up, so a
    // counter-clockwise (front-facing, §3.5.1) triangle has a negative area here.
    std::int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    if (area == 0) return;
    const bool back = area > 0;
    const Cull cull = scene.render.cull;
    if ((cull == Cull::Back && back) || (cull == Cull::Front && !back)) return;
    int order[3] = {0, 1, 2};
    if (area < 0) {  // make the area positive: inside is then E_i >= 0 for all edges
      std::swap(order[1], order[2]);
      area = -area;
    }
    std::int64_t minXf = std::min({X[0], X[1], X[2]}), maxXf = std::max({X[0], X[1], X[2]});
    std::int64_t minYf = std::min({Y[0], Y[1], Y[2]}), maxYf = std::max({Y[0], Y[1], Y[2]});
    // Pixel centres sit at half-integers: pixel p covers centre p*256 + 128.
    std::int64_t pminX = std::max<std::int64_t>(0, -floorDiv(-(minXf - kHalfPixel), kSubPixel));
    std::int64_t pmaxX = std::min<std::int64_t>(width - 1, floorDiv(maxXf - kHalfPixel, kSubPixel));
    std::int64_t pminY = std::max<std::int64_t>(0, -floorDiv(-(minYf - kHalfPixel), kSubPixel));
    std::int64_t pmaxY = std::min<std::int64_t>(height - 1, floorDiv(maxYf - kHalfPixel, kSubPixel));
    if (pminX > pmaxX || pminY > pmaxY) return;

    Tri t;
    for (int i = 0; i < 3; ++i) {
      // Edge i runs from vertex i+1 to i+2 (opposite vertex i), so E_i is vertex i's barycentric weight.
      int a = order[(i + 1) % 3], b = order[(i + 2) % 3];
      std::int64_t dx = X[b] - X[a], dy = Y[b] - Y[a];
      t.ea[i] = std::int32_t(-dy);
      t.eb[i] = std::int32_t(dx);
      // Fill rule, as Mesa's rasterizers apply it to OpenGL window coordinates (measured by
      // tests/mesa/fill_rule_test.cpp): a pixel centre exactly on an edge belongs to the triangle
      // when the edge is a left edge or a horizontal edge with the interior at larger GL y (below
      // it in window space, above it in this image space). For a positive-area triangle in image
      // space a left edge goes up (dy < 0); that horizontal edge runs leftwards (dx < 0).
      const bool owns = dy < 0 || (dy == 0 && dx < 0);
      t.ec[i] = -(t.ea[i] * X[a] + t.eb[i] * Y[a]) - (owns ? 0 : 1);
    }
    t.small = maxXf - minXf < kSmallExtent * kSubPixel && maxYf - minYf < kSmallExtent * kSubPixel;
    // A sub-pixel triangle (bounds of at most 2x2 pixel centres) that covers none of them is
    // dropped here, before its planes: tiny triangles of dense meshes often cover no centre.
    if (pmaxX - pminX < 2 && pmaxY - pminY < 2) {
      bool covers = false;
      for (std::int64_t py = pminY; py <= pmaxY; ++py)
        for (std::int64_t px = pminX; px <= pmaxX; ++px) {
          const std::int64_t cx = px * kSubPixel + kHalfPixel, cy = py * kSubPixel + kHalfPixel;
          bool in = true;
          for (int e = 0; e < 3; ++e) in &= t.ea[e] * cx + t.eb[e] * cy + t.ec[e] >= 0;
          covers |= in;
        }
      if (!covers) return;
    }
    t.minX = int(pminX);
    t.maxX = int(pmaxX);
    t.minY = int(pminY);
    t.maxY = int(pmaxY);
    const Snapped* sv[3] = {&s0, &s1, &s2};
    finishSetup(chunk, st, source, t, order, sv, vars, back, flatFront, flatBack, material);
  }

  // The rest of a triangle's set-up once its edges and bounds are known (`order`: the vertices in
  // set-up order): its planes, then binning.
  void finishSetup(Chunk& chunk, const ObjectState& st, std::size_t source, Tri& t, const int order[3],
                   const Snapped* const sv[3], const float* const vars[3], bool back, const float* flatFront,
                   const float* flatBack, std::uint16_t material) {
    const std::int64_t X[3] = {sv[0]->X, sv[1]->X, sv[2]->X}, Y[3] = {sv[0]->Y, sv[1]->Y, sv[2]->Y};
    const float zw[3] = {sv[0]->zw, sv[1]->zw, sv[2]->zw}, invW[3] = {sv[0]->invW, sv[1]->invW, sv[2]->invW};
    {
      // Planes through the snapped vertices, solved in double around vertex 0.
      const int i0 = order[0], i1 = order[1], i2 = order[2];
      const double x0 = double(X[i0]) / kSubPixel, y0 = double(Y[i0]) / kSubPixel;
      const double x1 = double(X[i1]) / kSubPixel - x0, y1 = double(Y[i1]) / kSubPixel - y0;
      const double x2 = double(X[i2]) / kSubPixel - x0, y2 = double(Y[i2]) / kSubPixel - y0;
      const double invDet = 1.0 / (x1 * y2 - x2 * y1);
      auto plane = [&](double q0, double q1, double q2) {
        double d1 = q1 - q0, d2 = q2 - q0;
        return Tri::Plane{float(q0), float((d1 * y2 - d2 * y1) * invDet), float((x1 * d2 - x2 * d1) * invDet)};
      };
      t.xRef = float(x0);
      t.yRef = float(y0);
      t.z = plane(zw[i0], zw[i1], zw[i2]);
      t.invW = plane(invW[i0], invW[i1], invW[i2]);
      t.var = chunk.planes.take(st.varyings);
      for (int k = 0; k < st.varyings; ++k)
        t.var[k] = plane(double(vars[i0][k]) * invW[i0], double(vars[i1][k]) * invW[i1], double(vars[i2][k]) * invW[i2]);
    }
    binSetUp(chunk, st, source, t, back, flatFront, flatBack, material);
  }

  // A set-up triangle's remaining fields, then binning.
  void binSetUp(Chunk& chunk, const ObjectState& st, std::size_t source, Tri& t, bool back, const float* flatFront,
                const float* flatBack, std::uint16_t material) {
    t.back = back;
    t.object = std::uint16_t(&st - objects.data());
    t.material = material;
    t.source = std::uint32_t(source);
    if (st.shading == Shading::Flat) setFlat(t, st, back, flatFront, flatBack);
    bin(chunk, t);
  }

  // Up to eight unclipped triangles of one object waiting for their edge set-up on AVX-512
  // (edgeSetup8), in submission order.
  struct SetupBatch {
    EdgeBatch e;
    int n = 0;
    const ObjectState* st = nullptr;
    std::size_t source[8];
    std::uint32_t provoking[8];  // vertex 2 of each triangle
  };
  void addToBatch(Chunk& chunk, SetupBatch& b, const ObjectState& st, std::size_t source, std::uint32_t i0, std::uint32_t i1,
                  std::uint32_t i2) {
    if (b.st != &st) {
      flushBatch(chunk, b);
      b.st = &st;
    }
    const int j = b.n++;
    const std::uint32_t idx[3] = {i0, i1, i2};
    for (int k = 0; k < 3; ++k) {
      const Snapped& sv = st.snapped[idx[k]];
      b.e.X[k][j] = sv.X;
      b.e.Y[k][j] = sv.Y;
      b.e.zw[k][j] = sv.zw;
      b.e.invW[k][j] = sv.invW;
      b.e.varIndex[k][j] = std::int64_t(idx[k]) * st.varyings;
    }
    b.source[j] = source;
    b.provoking[j] = i2;
    if (b.n == 8) flushBatch(chunk, b);
  }
  void flushBatch(Chunk& chunk, SetupBatch& b) {
    if (b.n == 0) return;
    edgeSetup8(b.e, b.n, width, height, scene.render.cull);
    b.n = 0;
    if (b.e.keep == 0) return;
    const ObjectState& st = *b.st;
    planeSetup8(b.e, st.var.data(), st.varyings);
    for (unsigned m = b.e.keep; m != 0; m &= m - 1) {
      const int j = __builtin_ctz(m);
      Tri t;
      for (int i = 0; i < 3; ++i) {
        t.ea[i] = std::int32_t(b.e.ea[i][j]);
        t.eb[i] = std::int32_t(b.e.eb[i][j]);
        t.ec[i] = b.e.ec[i][j];
      }
      t.small = (b.e.small >> j) & 1u;
      t.minX = int(b.e.minX[j]);
      t.maxX = int(b.e.maxX[j]);
      t.minY = int(b.e.minY[j]);
      t.maxY = int(b.e.maxY[j]);
      t.xRef = b.e.xRef[j];
      t.yRef = b.e.yRef[j];
      t.z = Tri::Plane{b.e.c[0][j], b.e.dx[0][j], b.e.dy[0][j]};
      t.invW = Tri::Plane{b.e.c[1][j], b.e.dx[1][j], b.e.dy[1][j]};
      t.var = chunk.planes.take(st.varyings);
      for (int k = 0; k < st.varyings; ++k) t.var[k] = Tri::Plane{b.e.c[2 + k][j], b.e.dx[2 + k][j], b.e.dy[2 + k][j]};
      const Provoking pv = provoking(st, b.provoking[j]);
      binSetUp(chunk, st, b.source[j], t, (b.e.back >> j) & 1u, pv.flatFront, pv.flatBack, pv.material);
    }
  }

  // The record a visibility tag names (chunk << kChunkTagShift | index within the chunk).
  const Tri& record(std::uint32_t tag) const { return chunks[tag >> kChunkTagShift].tris[tag & kLocalMask]; }

  // A triangle's provoking vertex (the last of each independent triangle, §2.14.7): its colours
  // for flat shading, front and back (the varyings start at flatFront), and its material.
  struct Provoking {
    const float* flatFront;
    const float* flatBack;
    std::uint16_t material;
  };
  Provoking provoking(const ObjectState& st, std::uint32_t i2) const {
    const float* front = &st.var[std::size_t(i2) * std::size_t(st.varyings)];
    return {front, scene.lightModel.twoSide && st.shading != Shading::Phong ? front + 4 : front,
            std::uint16_t(st.vertexMaterial ? st.vertexMaterial[i2] : 0)};
  }

  // Flat shading: the provoking vertex's colour for the primitive's facing (its varyings start at
  // flatFront; flatBack is its back colour).
  void setFlat(Tri& t, const ObjectState& st, bool back, const float* flatFront, const float* flatBack) const {
    const bool useBack = back && scene.lightModel.twoSide;
    const float* c = useBack ? flatBack : flatFront;
    std::memcpy(t.flat, c, sizeof t.flat);
    t.flatEncoded = ImageWriter{encoder}.prepare(c);
    if (st.secondaryVar >= 0) std::memcpy(t.flatSecondary, flatFront + st.secondaryVar + (useBack ? 3 : 0), sizeof t.flatSecondary);
  }

  // Appends a set-up primitive to the chunk and to the lists of the tiles its pixel bounds touch.
  void bin(Chunk& chunk, const Tri& t) const {
    const std::uint32_t local = std::uint32_t(chunk.tris.size());
    chunk.tris.push_back(t);
    chunk.tris.back().alpha = objects[t.object].alphaModes[t.material];
    const int tx0 = t.minX / kTileSize, tx1 = t.maxX / kTileSize;
    const int ty0 = t.minY / kTileSize, ty1 = t.maxY / kTileSize;
    chunk.binEntries += std::uint64_t(tx1 - tx0 + 1) * std::uint64_t(ty1 - ty0 + 1);
    if (chunk.binEntries > chunk.maxBinEntries)
      throw Error("", "", "the scene's triangles overlap the image's " + std::to_string(kTileSize) + "x" + std::to_string(kTileSize) +
                              " tiles more than " + std::to_string(kMaxBinEntries) +
                              " times in all (1 GiB of binning memory): use fewer or smaller triangles or a smaller image",
                  ErrorKind::Io);
    for (int ty_ = ty0; ty_ <= ty1; ++ty_)
      for (int tx_ = tx0; tx_ <= tx1; ++tx_) chunk.bins[std::size_t(ty_) * std::size_t(tilesX) + std::size_t(tx_)].push_back(local);
  }

  // A vertex snapped (the vertex stage's, clipping's and polygon mode's); false outside the guard
  // band. Clipping keeps window coordinates within the viewport; only non-finite input (or a w of
  // ~0 that clipping could not resolve) leaves them outside, and a triangle with such a vertex is
  // dropped: it would overflow the integer edge functions.
  // The viewport transform (window x = x_ndc * sx + tx, image y down): snap's and vertexGeometry16's.
  void viewport(float& sx, float& sy, float& tx, float& ty) const {
    sx = float(width) * 0.5f, sy = -float(height) * 0.5f;
    tx = float(width) * 0.5f, ty = float(height) * 0.5f;
  }
  bool snap(const glm::vec4& p, Snapped& out) const {
    float sx, sy, tx, ty;
    viewport(sx, sy, tx, ty);
    const float iw = 1.0f / p.w;
    const float xw = p.x * iw * sx + tx, yw = p.y * iw * sy + ty;
    if (!(std::fabs(xw) <= kGuardBand && std::fabs(yw) <= kGuardBand)) return false;
    out.X = std::llrint(double(xw) * double(kSubPixel));
    out.Y = std::llrint(double(yw) * double(kSubPixel));
    out.zw = p.z * iw * 0.5f + 0.5f;
    out.invW = iw;
    return true;
  }

  // A clipped polygon under render.polygon_mode: facing from its whole signed area (§3.5.1), then
  // culling, then the mode of its facing: filled (its fan, as without polygon mode), its edges as
  // lines, or its vertices as points. Glint's meshes are triangles, so every triangle edge is an
  // edge: a quad split in two shows its diagonal, as GL_TRIANGLES does. `flags` (clipPolygonFlags,
  // null: none clipped): edges along a clip plane and vertices made by clipping are not drawn, as
  // Mesa's clipper (and NVIDIA's, which it follows) treats the view volume's planes, although
  // §2.14.8 flags such edges as boundary edges: a clipped triangle shows no line along the
  // viewport's sides or the near plane. Where a side plane cut an edge, its piece is drawn as the
  // whole edge shows on screen (a guard band, as Mesa's): the endpoint made on the viewport's
  // side neither adds its pixel (a start) nor removes it (an end).
  void setupPolygon(Chunk& chunk, const ObjectState& st, std::size_t source, const ClipVertex* v, int n,
                    const unsigned char* flags, const float* flatFront, const float* flatBack, std::uint16_t material) {
    Snapped sv[kMaxClipVertices];
    for (int k = 0; k < n; ++k)
      if (!snap(v[k].pos, sv[k])) return;
    __int128 area = 0;  // doubled, image space (y down): counter-clockwise in GL is negative here
    for (int k = 1; k + 1 < n; ++k)
      area += __int128(sv[k].X - sv[0].X) * (sv[k + 1].Y - sv[0].Y) - __int128(sv[k + 1].X - sv[0].X) * (sv[k].Y - sv[0].Y);
    // A polygon of no area is back-facing (front needs a > 0, §3.5.1): filled it covers nothing
    // (setupTriangle drops it), but its edges and vertices are drawn, as in GL.
    const bool back = area >= 0;
    const Cull cull = scene.render.cull;
    if ((cull == Cull::Back && back) || (cull == Cull::Front && !back)) return;
    const PolygonMode mode = back ? scene.render.polygonMode.back : scene.render.polygonMode.front;
    if (mode == PolygonMode::Fill) {
      for (int k = 1; k + 1 < n; ++k) setupTriangle(chunk, st, source, &v[0], &v[k], &v[k + 1], flatFront, flatBack, material);
      return;
    }
    Tri t;
    t.back = back;
    t.object = std::uint16_t(&st - objects.data());
    t.material = material;
    t.source = std::uint32_t(source);
    t.small = false;
    if (st.shading == Shading::Flat) setFlat(t, st, back, flatFront, flatBack);  // for each of its lines or points
    if (mode == PolygonMode::Point) {
      for (int k = 0; k < n; ++k)
        if (!flags || (flags[k] & kVertexOriginal)) setupPoint(chunk, st, t, v[k], sv[k]);
      return;
    }
    for (int k = 0; k < n; ++k) {
      const int next = (k + 1) % n;
      if (!flags) {
        setupLine(chunk, st, t, v[k], sv[k], v[next], sv[next], true, true);
      } else if (flags[k] & kEdgeOriginal) {
        setupLine(chunk, st, t, v[k], sv[k], v[next], sv[next], !(flags[k] & kVertexOnSide), !(flags[next] & kVertexOnSide));
      }
    }
  }

  // A point of size 1 (§3.3): the fragment whose pixel holds (x_w, y_w), floor(x_w), floor(y_w)
  // in window space; every attribute is the vertex's.
  void setupPoint(Chunk& chunk, const ObjectState& st, Tri t, const ClipVertex& v, const Snapped& s) const {
    const std::int64_t i = floorDiv(s.X, kSubPixel);
    const std::int64_t j = floorDiv(std::int64_t(height) * kSubPixel - s.Y, kSubPixel);  // OpenGL row (y up)
    if (i < 0 || i >= width || j < 0 || j >= height) return;
    t.kind = Tri::kPoint;
    t.minX = t.maxX = int(i);
    t.minY = t.maxY = height - 1 - int(j);
    t.xRef = float(i) + 0.5f;
    t.yRef = float(t.minY) + 0.5f;
    t.z = {s.zw, 0.0f, 0.0f};
    t.invW = {s.invW, 0.0f, 0.0f};
    t.var = chunk.planes.take(st.varyings);
    for (int k = 0; k < st.varyings; ++k) t.var[k] = {v.var[k] * s.invW, 0.0f, 0.0f};
    bin(chunk, t);
  }

  // A line of width 1 from a to b: its pixels by the diamond-exit rule (lineInterior, diamondOf),
  // its attributes at each fragment centre p_r by t = (p_r - p_a).(p_b - p_a) / |p_b - p_a|^2
  // (§3.4.1 eq. 3.6): depth linearly in t, the varyings perspective-correct (eq. 3.7), which is
  // linear in t for v/w and 1/w, so the triangle's planes serve.
  // startRule, endRule: whether a's diamond adds its pixel and b's removes its own.
  void setupLine(Chunk& chunk, const ObjectState& st, Tri t, const ClipVertex& va, const Snapped& a, const ClipVertex& vb,
                 const Snapped& b, bool startRule, bool endRule) const {
    const std::int64_t glH = std::int64_t(height) * kSubPixel;
    Tri::Line l;
    l.xa = a.X;
    l.ya = glH - a.Y;
    l.xb = b.X;
    l.yb = glH - b.Y;
    const std::int64_t dX = l.xb - l.xa, dY = l.yb - l.ya;
    if (dX == 0 && dY == 0) return;  // both ends in one diamond or none: no fragment
    l.xMajor = (dX < 0 ? -dX : dX) >= (dY < 0 ? -dY : dY);  // slope in [-1, 1]
    if (!startRule || !diamondOf(l.xa, l.ya, l.startI, l.startJ)) l.startI = l.startJ = -1;  // none
    if (!endRule || !diamondOf(l.xb, l.yb, l.endI, l.endJ)) l.endI = l.endJ = -1;  // (-1, -1) is never drawn
    // Pixel bounds (image space): the endpoints' pixels and one more each way.
    const std::int64_t i0 = floorDiv(std::min(l.xa, l.xb), kSubPixel) - 1, i1 = floorDiv(std::max(l.xa, l.xb), kSubPixel) + 1;
    const std::int64_t j0 = floorDiv(std::min(l.ya, l.yb), kSubPixel) - 1, j1 = floorDiv(std::max(l.ya, l.yb), kSubPixel) + 1;
    t.kind = Tri::kLine;
    t.minX = int(std::max<std::int64_t>(0, i0));
    t.maxX = int(std::min<std::int64_t>(width - 1, i1));
    t.minY = int(std::max<std::int64_t>(0, height - 1 - j1));
    t.maxY = int(std::min<std::int64_t>(height - 1, height - 1 - j0));
    if (t.minX > t.maxX || t.minY > t.maxY) return;
    t.line = &chunk.lines.emplace_back(l);
    // The planes from the endpoint first in (X, Y) order, so that an edge two triangles share gets
    // the same depth at each pixel from both (then the first drawn keeps it, as in Mesa).
    const bool swapped = std::pair(b.X, b.Y) < std::pair(a.X, a.Y);
    const Snapped& p = swapped ? b : a;
    const Snapped& q = swapped ? a : b;
    const ClipVertex& vp = swapped ? vb : va;
    const ClipVertex& vq = swapped ? va : vb;
    const double xp = double(p.X) / kSubPixel, yp = double(p.Y) / kSubPixel;
    const double ddx = double(q.X - p.X) / kSubPixel, ddy = double(q.Y - p.Y) / kSubPixel;
    const double len2 = ddx * ddx + ddy * ddy;
    auto plane = [&](double qp, double qq) {
      const double d = (qq - qp) / len2;
      return Tri::Plane{float(qp), float(d * ddx), float(d * ddy)};
    };
    t.xRef = float(xp);
    t.yRef = float(yp);
    t.z = plane(p.zw, q.zw);
    t.invW = plane(p.invW, q.invW);
    t.var = chunk.planes.take(st.varyings);
    for (int k = 0; k < st.varyings; ++k) t.var[k] = plane(double(vp.var[k]) * p.invW, double(vq.var[k]) * q.invW);
    bin(chunk, t);
  }

  // Depth test (LESS) and visibility write for a line's or a point's pixels within a rectangle.
  void coverLineOrPoint(const Tri& t, int bx0, int bx1, int by0, int by1, int tileX0, int tileY0, float* depth,
                        std::uint32_t* id, std::uint32_t tag) const {
    lineFragments(t, bx0, bx1, by0, by1, [&](int x, int y) {
      const float z = t.z.at(float(x) + 0.5f - t.xRef, float(y) + 0.5f - t.yRef);
      const std::size_t k = std::size_t(y - tileY0) * kTileSize + std::size_t(x - tileX0);
      if (z < depth[k]) {
        depth[k] = z;
        id[k] = tag;
      }
    });
  }

  // f(x, y) for each fragment of a line or point within the rectangle (image pixels).
  template <class F>
  void lineFragments(const Tri& t, int bx0, int bx1, int by0, int by1, F f) const {
    auto plot = [&](int x, int y) {
      if (x < bx0 || x > bx1 || y < by0 || y > by1) return;
      f(x, y);
    };
    if (t.kind == Tri::kPoint) {
      plot(t.minX, t.minY);
      return;
    }
    const Tri::Line& l = *t.line;
    auto fragment = [&](std::int64_t i, std::int64_t j) {  // OpenGL indices
      if (i == l.endI && j == l.endJ) return;            // the end point's diamond: not drawn
      plot(int(i), height - 1 - int(j));
    };
    std::int64_t minor;
    if (l.xMajor) {
      for (int x = bx0; x <= bx1; ++x)
        if (lineInterior(l, x, minor)) fragment(x, minor);
    } else {
      for (int y = by0; y <= by1; ++y)
        if (lineInterior(l, height - 1 - y, minor)) fragment(minor, height - 1 - y);
    }
    if (l.startI >= 0) fragment(l.startI, l.startJ);
  }

  void primitiveStage(Chunk& chunk) {
    chunk.tris.clear();
    chunk.planes.clear();
    chunk.lines.clear();
    chunk.binEntries = 0;
    for (auto& b : chunk.bins) b.clear();
    // The object holding the chunk's first triangle, then the following ones in order.
    std::size_t obj = std::size_t(std::upper_bound(objectFirstTriangle.begin(), objectFirstTriangle.end(), chunk.firstTriangle) -
                                  objectFirstTriangle.begin()) - 1;
    // On AVX-512 the unclipped triangles' edges are set up eight at a time; any other triangle
    // first flushes the batch, so the chunk keeps the submission order.
    SetupBatch batch{};  // zeroed: the lanes past a short batch's end hold finite values
    for (std::size_t g = chunk.firstTriangle; g < chunk.endTriangle; ++g) {
      while (obj + 1 < objects.size() && g >= objectFirstTriangle[obj + 1]) ++obj;
      const ObjectState& st = objects[obj];
      const Mesh& mesh = *st.mesh;
      const int nvar = st.varyings;
      const std::size_t t = g - objectFirstTriangle[obj];
      const std::uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1], i2 = mesh.indices[3 * t + 2];
      const unsigned c0 = st.outcodes[i0], c1 = st.outcodes[i1], c2 = st.outcodes[i2];
      if (c0 & c1 & c2) continue;  // wholly outside one plane
      const bool polygonMode = !scene.render.polygonMode.fill();
      if ((c0 | c1 | c2) == 0 && !polygonMode) {  // inside: the vertex stage snapped its vertices
        const Snapped &s0 = st.snapped[i0], &s1 = st.snapped[i1], &s2 = st.snapped[i2];
        if (s0.X == kUnsnapped || s1.X == kUnsnapped || s2.X == kUnsnapped) continue;
        if (wide) {
          addToBatch(chunk, batch, st, g, i0, i1, i2);  // the batch finds the provoking vertex's data itself
        } else {
          const Provoking pv = provoking(st, i2);
          setupSnapped(chunk, st, g, s0, s1, s2, &st.var[std::size_t(i0) * std::size_t(nvar)],
                       &st.var[std::size_t(i1) * std::size_t(nvar)], &st.var[std::size_t(i2) * std::size_t(nvar)], pv.flatFront,
                       pv.flatBack, pv.material);
        }
        continue;
      }
      flushBatch(chunk, batch);
      const Provoking pv = provoking(st, i2);
      const float *flatFront = pv.flatFront, *flatBack = pv.flatBack;
      const std::uint16_t material = pv.material;
      ClipVertex in[3];
      const std::uint32_t idx[3] = {i0, i1, i2};
      for (int k = 0; k < 3; ++k) {
        in[k].pos = st.clip[idx[k]];
        std::memcpy(in[k].var, &st.var[std::size_t(idx[k]) * std::size_t(nvar)], sizeof(float) * std::size_t(nvar));
      }
      if ((c0 | c1 | c2) == 0) {
        if (polygonMode) {
          setupPolygon(chunk, st, g, in, 3, nullptr, flatFront, flatBack, material);
          continue;
        }
        setupTriangle(chunk, st, g, &in[0], &in[1], &in[2], flatFront, flatBack, material);
        continue;
      }
      ClipVertex poly[kMaxClipVertices];
      if (polygonMode) {
        unsigned char flags[kMaxClipVertices];
        const int n = clipPolygonFlags(in, nvar, c0 | c1 | c2, poly, flags);
        if (n >= 3) setupPolygon(chunk, st, g, poly, n, flags, flatFront, flatBack, material);
        continue;
      }
      int n = clipPolygon(in, nvar, c0 | c1 | c2, poly);
      for (int k = 1; k + 1 < n; ++k)
        setupTriangle(chunk, st, g, &poly[0], &poly[k], &poly[k + 1], flatFront, flatBack, material);
    }
    flushBatch(chunk, batch);
  }

  // Phong: each fragment lit with its interpolated position and normal (renormalized unless
  // render.normalize says otherwise), kBatch at a time (lighting_batch.h; a span's last batch has
  // unused lanes).
  // Colour material: the fragment's interpolated colour replaces the tracked properties.
  // secondary (not null): the primary colours go to dst and the secondary RGB to secondary, 3
  // floats per pixel, for texturing to come between (§3.9).
  template <class Writer>
  void phongSpan(const Writer& w, const Tri& t, const ObjectState& st, bool useBack, int x, int n, float xOff, float fy,
                 typename Writer::Pixel* dst, float* secondary = nullptr) const {
    SurfaceBatch in;
    ColorBatch c, vertexColor, sec;
    ColorBatch* secOut = secondary ? &sec : nullptr;
    const PreparedMaterial& material = useBack ? st.back[t.material] : st.front[t.material];
    for (int i0 = 0; i0 < n; i0 += kBatch) {
      const int lanes = std::min(kBatch, n - i0);
      phongInputs(t, x + i0, lanes, xOff, fy, useBack, st.renormalize, in, st.colorMaterial ? &vertexColor : nullptr);
      in.lanes = lanes;
      const ColorBatch* vis = shadows ? laneVisibility(in, lanes) : nullptr;  // each lane's, from the maps
      if (st.colorMaterial) {
        shadeBatch(lighting, useBack ? st.backTerms[t.material] : st.frontTerms[t.material], in, vertexColor, c, secOut,
                   tileLights, vis);
      } else {
        shadeBatch(lighting, material, in, c, secOut, tileLights, vis);
      }
      for (int j = 0; j < lanes; ++j, dst += 4) w.put(dst, c.r[j], c.g[j], c.b[j], c.a[j]);
      if (secondary)
        for (int j = 0; j < lanes; ++j, secondary += 3) {
          secondary[0] = sec.r[j];
          secondary[1] = sec.g[j];
          secondary[2] = sec.b[j];
        }
    }
  }

  // Phong fragments gathered across runs of pixels for the lanes: a small triangle's run leaves
  // most of its last batch empty, so resolve() fills the lanes from successive runs while the
  // material and the light list stay the same, and lights them kBatch at a time. A lane's colour does
  // not depend on the other lanes, so the bytes are those of lighting each run alone.
  template <class Writer>
  struct PendingFragments {
    PhongQueue q{};  // lanes 0 .. count - 1 (zeroed: the lanes moved down are always initialized)
    struct Run {       // where lanes go: `lanes` pixels of a row from dst on, in queue order
      typename Writer::Pixel* dst;
      int lanes;
    };
    Run runs[PhongQueue::kLanes];
    int count = 0, runCount = 0;
    bool pairs = false;  // lit 2 kBatch at a time without colour material (pairLanes)
    bool negate = false, renormalize = false;    // the lanes' face and render.normalize
    const PreparedMaterial* material = nullptr;  // or, under colour material, terms
    const ColorMaterialTerms* terms = nullptr;
    LightSet lights;
  };
  static bool sameLights(const LightSet& a, const LightSet& b) {
    if (a.all || b.all) return a.all == b.all;
    return a.indices.size() == b.indices.size() &&
           (a.indices.data() == b.indices.data() || std::equal(a.indices.begin(), a.indices.end(), b.indices.begin()));
  }

  template <class Writer>
  void flushFragments(const Writer& w, PendingFragments<Writer>& p) const {
    if (!p.count) return;
    const int lanes = p.count > kBatch ? 2 * kBatch : kBatch;
    for (auto& row : p.q.v)  // the unused lanes repeat lane 0
      for (int j = p.count; j < lanes; ++j) row[j] = row[0];
    litQueued(w, p, p.count);
    p.count = p.runCount = 0;
  }
  // Whether the Phong queue lights its lanes in pairs of batches (shadeBatchLinear8x2, which
  // interleaves the two on AVX-512): the AVX-512 path, 8-bit linear output, no shadow maps.
  template <class Writer>
  bool pairLanes(const Writer& w) const {
    if constexpr (Writer::kEncodes)
      return simdPath() == SimdPath::Avx512 && !shadows && w.encoder.encoding == Encoding::Linear;
    else
      return false;
  }
  // Lanes 0 .. count - 1 of p's queue lit and written (more than kBatch: in a pair).
  template <class Writer>
  void litQueued(const Writer& w, PendingFragments<Writer>& p, int count) const {
    if constexpr (Writer::kEncodes) {
      if (count > kBatch) {
        PerspectiveLanes in = perspectiveLanes(p.q, p.negate, p.renormalize);
        in.lanes = count;
        std::uint32_t v[2 * kBatch];
        shadeBatchLinear8x2(lighting, *p.material, in, w.encoder.exposure, v, p.lights);
        for (int r = 0, j = 0; j < count; j += p.runs[r++].lanes)  // a run's words at once
          std::memcpy(p.runs[r].dst, &v[j], 4 * std::size_t(std::min(p.runs[r].lanes, count - j)));
        return;
      }
    }
    SurfaceBatch in;
    ColorBatch colors;
    phongFinish(p.q, p.negate, p.renormalize, in, p.terms ? &colors : nullptr);
    in.lanes = count;
    typename Writer::Pixel* dst[kBatch];  // count <= kBatch here: pairs only for the encoded writer
    for (int r = 0, j = 0; j < count; ++r)
      for (int i = 0; i < p.runs[r].lanes && j < count; ++i) dst[j++] = p.runs[r].dst + 4 * std::size_t(i);
    litFragments(w, in, colors, dst, count, p.material, p.terms, p.lights);
  }

  // `count` fragments lit (unused lanes hold lane 0's point) and written to dst[j].
  template <class Writer>
  void litFragments(const Writer& w, const SurfaceBatch& in, const ColorBatch& colors, typename Writer::Pixel* const* dst,
                    int count, const PreparedMaterial* material, const ColorMaterialTerms* terms, LightSet lights) const {
    const ColorBatch* vis = shadows ? laneVisibility(in, count) : nullptr;
    if constexpr (Writer::kEncodes) {
      if (!terms && w.encoder.encoding == Encoding::Linear) {  // lit and encoded in the same registers
        std::uint32_t v[kBatch];
        shadeBatchLinear8(lighting, *material, in, w.encoder.exposure, v, lights, vis);
        for (int j = 0; j < count; ++j) std::memcpy(dst[j], &v[j], 4);
        return;
      }
    }
    ColorBatch c;
    if (terms)
      shadeBatch(lighting, *terms, in, colors, c, nullptr, lights, vis);
    else
      shadeBatch(lighting, *material, in, c, nullptr, lights, vis);
    w.putLanes(dst, c, count);
  }

  // phongSpan's fragments (without `secondary`) queued on p, lit as its lanes fill. Not inlined:
  // inside resolve() its registers pushed the run loop's own onto the stack, which cost the
  // Gouraud and flat frames 3-10%.
  template <class Writer>
  __attribute__((noinline)) void queuePhong(const Writer& w, PendingFragments<Writer>& p, const Tri& t, const ObjectState& st,
                                            bool useBack, int x, int n, float xOff, float fy, typename Writer::Pixel* dst) const {
    const PreparedMaterial* material = st.colorMaterial ? nullptr : &(useBack ? st.back : st.front)[t.material];
    const ColorMaterialTerms* terms = st.colorMaterial ? &(useBack ? st.backTerms : st.frontTerms)[t.material] : nullptr;
    if (p.count && (p.material != material || p.terms != terms || p.negate != useBack || p.renormalize != st.renormalize ||
                    !sameLights(p.lights, tileLights)))
      flushFragments(w, p);
    p.material = material, p.terms = terms, p.lights = tileLights;
    p.negate = useBack, p.renormalize = st.renormalize;
    const int rows = terms ? PhongQueue::kRows : PhongQueue::kColor;
    const int full = p.pairs && !terms ? 2 * kBatch : kBatch;  // the lanes lit at once
    for (int i0 = 0; i0 < n; i0 += kBatch) {
      const int lanes = std::min(kBatch, n - i0);
      phongPlanes(t, x + i0, lanes, xOff, fy, terms != nullptr, p.q, p.count);
      p.runs[p.runCount++] = {dst + 4 * std::size_t(i0), lanes};
      p.count += lanes;
      if (p.count < full) continue;
      litQueued(w, p, full);
      p.count -= full;
      p.runCount = 0;
      if (!p.count) continue;
      for (int k = 0; k < rows; ++k) std::memcpy(p.q.v[k], p.q.v[k] + full, sizeof(float) * kBatch);  // the overflow down
      // The overflow is the end of the run just queued.
      p.runs[p.runCount++] = {dst + 4 * std::size_t(i0 + lanes - p.count), p.count};
    }
  }

  // The level of detail's quad for image row y: the plane coordinate of its GL row pair's lower
  // row (GL window rows count from the bottom).
  float quadRow(const Tri& t, int y) const {
    const int qj = (height - 1 - y) & ~1;
    return float(height - 1 - qj) + 0.5f - t.yRef;
  }
  // The derivatives of (s, t) for the quad whose lower-left pixel is column qx (even) on the quad
  // row qfy, as GL implementations (Mesa's llvmpipe, GPUs) compute them: the differences of (s, t)
  // between the quad's pixel centres in GL window space, from its lower-left pixel to its right and
  // upper neighbours (the planes extend beyond the primitive, as a GPU's helper pixels do).
  struct QuadDerivatives {
    float dsdx, dtdx, dsdy, dtdy;
  };
  static QuadDerivatives quadDerivatives(const Tri& t, const ObjectState& st, int qx, float xOff, float qfy) {
    const Tri::Plane& ps = t.var[st.texVar];
    const Tri::Plane& pt = t.var[st.texVar + 1];
    const float qfx = float(qx) + xOff;
    auto st2 = [&](float px, float py, float& so, float& to) {
      const float iw = 1.0f / t.invW.at(px, py);
      so = ps.at(px, py) * iw;
      to = pt.at(px, py) * iw;
    };
    float s0, t0, s1, t1, s2, t2;
    st2(qfx, qfy, s0, t0);
    st2(qfx + 1.0f, qfy, s1, t1);
    st2(qfx, qfy - 1.0f, s2, t2);  // GL row qj + 1 is the image row above
    return {s1 - s0, t1 - t0, s2 - s0, t2 - t0};
  }

  // Phong shading of a GGX face with material maps (ObjectState::Maps) over n pixels of a row:
  // per fragment the maps sampled at its (s, t) with their quad's level of detail, the inputs
  // (mappedGgxInputs) and normal (mappedNormal, the front-facing normal perturbed, then negated
  // for a back face) lit by shade(); out as phongSpan's: clamped primary RGBA, and with
  // `secondary` the clamped secondary RGB apart.
  // `probe` (n == 1): the fragment's inputs recorded there.
  void mappedSpan(const Tri& t, const ObjectState& st, const ObjectState::Maps& maps, bool useBack, int x, int y, int n,
                  float xOff, float fy, float* rgba, float* secondary, FragmentProbe* probe = nullptr) const {
    // The face's material, copied once per span (its light vectors keep their storage across
    // spans); per fragment only the values the maps change are set (setGgxInputs). Under colour
    // material a GGX face's colour replaces its base colour or nothing (applyColor).
    thread_local PreparedMaterial fragment;
    const ColorMaterialTerms* terms = st.colorMaterial ? &(useBack ? st.backTerms : st.frontTerms)[t.material] : nullptr;
    const PreparedMaterial& material = terms ? terms->base : useBack ? st.back[t.material] : st.front[t.material];
    fragment = material;
    const bool tracksColor = terms && terms->ggxTracksBaseColor;
    const Tri::Plane& ps = t.var[st.texVar];
    const Tri::Plane& pt = t.var[st.texVar + 1];
    const float qfy = quadRow(t, y);
    // A normal map is read only with tangents to frame it.
    const Texture* const normalMap = st.tangentVar >= 0 ? maps.normal : nullptr;
    const Texture* const textures[4] = {maps.base, maps.metallicRoughness, normalMap, maps.occlusion};
    float lambda[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    int lodQuad = -1;
    SurfaceBatch in;
    ColorBatch vertexColor;
    for (int i0 = 0; i0 < n; i0 += kBatch) {
      const int lanes = std::min(kBatch, n - i0);
      phongInputs(t, x + i0, lanes, xOff, fy, useBack, st.renormalize, in, st.colorMaterial ? &vertexColor : nullptr);
      for (int j = 0; j < lanes; ++j) {
        const int px = x + i0 + j;
        const float fx = float(px) + xOff, wv = 1.0f / t.invW.at(fx, fy);
        const float s = ps.at(fx, fy) * wv, tt = pt.at(fx, fy) * wv;
        if ((px & ~1) != lodQuad) {
          lodQuad = px & ~1;
          const QuadDerivatives d = quadDerivatives(t, st, lodQuad, xOff, qfy);
          for (int k = 0; k < 4; ++k)
            if (textures[k]) lambda[k] = textureLod(*textures[k]->image, d.dsdx, d.dtdx, d.dsdy, d.dtdy);
        }
        glm::vec4 texel[4];
        for (int k = 0; k < 4; ++k) texel[k] = textures[k] ? sampleTexture(*textures[k], s, tt, lambda[k]) : glm::vec4(1.0f);
        const glm::vec4 baseColor = tracksColor ? glm::vec4(vertexColor.r[j], vertexColor.g[j], vertexColor.b[j], vertexColor.a[j])
                                                : glm::vec4(material.baseColor, material.alpha);
        setGgxInputs(mappedGgxInputs(material, baseColor, texel[0], texel[1], texel[3], maps.occlusionStrength), fragment);
        glm::vec3 nEye(in.nx[j], in.ny[j], in.nz[j]);
        if (normalMap) {
          const Tri::Plane* tp = &t.var[st.tangentVar];
          const glm::vec3 tangent(tp[0].at(fx, fy) * wv, tp[1].at(fx, fy) * wv, tp[2].at(fx, fy) * wv);
          const float w = tp[3].at(fx, fy) * wv < 0.0f ? -1.0f : 1.0f;
          const glm::vec3 front = useBack ? -nEye : nEye;
          const glm::vec3 mappedN = mappedNormal(front, tangent, w, texel[2], maps.normalScale);
          nEye = useBack ? -mappedN : mappedN;
        }
        const glm::vec3 pFrag(in.px[j], in.py[j], in.pz[j]);
        const LitColor c = shade(lighting, fragment, pFrag, nEye,
                                 shadows ? std::span<const glm::vec3>(visibilityAt(pFrag, nEye)) : std::span<const glm::vec3>(),
                                 tileLights);
        if (probe) {
          probe->pEye = glm::vec3(in.px[j], in.py[j], in.pz[j]);
          probe->nEye = nEye;
          probe->material = fragment;
          probe->mapped = true;
          for (int k = 0; k < 4; ++k) probe->mapTexels[std::size_t(k)] = texel[k];
          probe->mapInputs = mappedGgxInputs(material, baseColor, texel[0], texel[1], texel[3], maps.occlusionStrength);
        }
        float* dst = rgba + 4 * (i0 + j);
        if (secondary) {
          for (int k = 0; k < 4; ++k) dst[k] = c.primary[k];
          for (int k = 0; k < 3; ++k) secondary[3 * (i0 + j) + k] = c.secondary[k];
        } else {
          const glm::vec4 sum = combine(c);
          for (int k = 0; k < 4; ++k) dst[k] = sum[k];
        }
      }
    }
  }

  // Texturing (§3.8) and fog (§3.10) over n pixels of a row, in GL's order: the fragment colours
  // as the plain paths compute them, clamped (lit objects; unlit colours stay unclamped, as without
  // texturing and fog), the texture environment on the primary colour with the texel at the
  // fragment's perspective-correct (s, t) and its quad's level of detail, the
  // secondary colour added and the sum clamped (§3.9), then the fog factor from each fragment's
  // perspective-correct fog coordinate.
  // `probe` (n == 1): each stage's output recorded there.
  template <class Writer>
  void compositeSpan(const Writer& w, const Tri& t, const ObjectState& st, int x, int y, int n, float xOff, float fy,
                     typename Writer::Pixel* dst, FragmentProbe* probe = nullptr) const {
    const bool useBack = t.back && scene.lightModel.twoSide;
    float rgba[4 * kTileSize], secondary[3 * kTileSize];
    const bool split = st.splitSpecular;
    bool mapped = false;
    if (st.shading == Shading::Flat) {
      fillSpan(rgba, n, t.flat);
      if (split)
        for (int i = 0; i < n; ++i) std::memcpy(secondary + 3 * i, t.flatSecondary, sizeof t.flatSecondary);
    } else if (st.shading == Shading::Gouraud) {
      gouraudSpan(t.invW, &t.var[useBack ? 4 : 0], x, n, xOff, fy, rgba);
      if (split) {
        const Tri::Plane* sp = &t.var[st.secondaryVar + (useBack ? 3 : 0)];
        for (int i = 0; i < n; ++i) {
          const float fx = float(x + i) + xOff, iw = 1.0f / t.invW.at(fx, fy);
          for (int k = 0; k < 3; ++k) secondary[3 * i + k] = sp[k].at(fx, fy) * iw;
        }
      }
    } else if (mappedFace(t, st, useBack)) {
      mappedSpan(t, st, st.maps[t.material], useBack, x, y, n, xOff, fy, rgba, split ? secondary : nullptr, probe);
      mapped = true;
    } else {
      phongSpan(FilmWriter{}, t, st, useBack, x, n, xOff, fy, rgba, split ? secondary : nullptr);
    }
    if (probe) {
      probe->lit = glm::vec4(rgba[0], rgba[1], rgba[2], rgba[3]);
      probe->splitSpecular = split;
      if (split) probe->litSecondary = glm::vec3(secondary[0], secondary[1], secondary[2]);
    }
    // Mapped: the base colour map was an input of the lighting; no texture stage follows.
    const Texture* texture = st.textured && !mapped ? st.textures[t.material] : nullptr;
    const Texture* emission = st.textured ? st.emissionTextures[t.material] : nullptr;
    const glm::vec3 emissionScale = emission ? st.emissionScales[t.material] : glm::vec3(0.0f);
    const Fog* fog = scene.fog ? &*scene.fog : nullptr;
    const Tri::Plane* fogCoord = !fog ? nullptr : st.fogVar >= 0 ? &t.var[st.fogVar] : &t.var[kPhongPos + 2];
    const float qfy = quadRow(t, y);
    int lodQuad = -1;
    float lambda = 0.0f, emissionLambda = 0.0f;
    for (int i = 0; i < n; ++i) {
      float* c = rgba + 4 * i;
      if (st.lit)
        for (int k = 0; k < 4; ++k) c[k] = std::clamp(c[k], 0.0f, 1.0f);
      const float fx = float(x + i) + xOff;
      const float invW = t.invW.at(fx, fy), wv = 1.0f / invW;
      if (texture || emission) {
        const Tri::Plane& ps = t.var[st.texVar];
        const Tri::Plane& pt = t.var[st.texVar + 1];
        const float s = ps.at(fx, fy) * wv, tt = pt.at(fx, fy) * wv;
        // The level of detail per 2x2 quad, as GL implementations (Mesa's llvmpipe, GPUs) compute
        // it: the derivatives are the differences of (s, t) between the quad's pixel centres in
        // GL window space (rows from the bottom), from its lower-left pixel to its right and upper
        // neighbours (the planes extend beyond the primitive, as a GPU's helper pixels do).
        const int qx = (x + i) & ~1;
        if (qx != lodQuad) {  // both pixels of a quad's row share it
          lodQuad = qx;
          const QuadDerivatives d = quadDerivatives(t, st, qx, xOff, qfy);
          if (texture) lambda = textureLod(*texture->image, d.dsdx, d.dtdx, d.dsdy, d.dtdy);
          if (emission) emissionLambda = textureLod(*emission->image, d.dsdx, d.dtdx, d.dsdy, d.dtdy);
        }
        if (texture) {
          const glm::vec4 texel = sampleTexture(*texture, s, tt, lambda);
          const glm::vec4 out = applyTextureEnv(texture->env, glm::vec4(c[0], c[1], c[2], c[3]), texel);
          for (int k = 0; k < 4; ++k) c[k] = out[k];
          if (probe) {
            probe->textured = true;
            probe->texcoord = glm::vec2(s, tt);
            probe->lod = lambda;
            probe->texel = texel;
            probe->env = texture->env;
            probe->afterTexture = out;
          }
        }
        if (split)
          for (int k = 0; k < 3; ++k) c[k] = std::clamp(c[k] + secondary[3 * i + k], 0.0f, 1.0f);
        if (emission) {  // Material::emissionTexture: texel x emission, added after the colour sum
          const glm::vec4 e = sampleTexture(*emission, s, tt, emissionLambda);
          if (probe) {
            probe->emissionTextured = true;
            probe->texcoord = glm::vec2(s, tt);
            probe->emissionTexel = e;
          }
          for (int k = 0; k < 3; ++k) c[k] = std::clamp(c[k] + e[k] * emissionScale[k], 0.0f, 1.0f);
        }
      } else if (split) {
        for (int k = 0; k < 3; ++k) c[k] = std::clamp(c[k] + secondary[3 * i + k], 0.0f, 1.0f);
      }
      if (fog) {
        const float coordinate = std::fabs(fogCoord->at(fx, fy) / invW), f = fogFactor(*fog, coordinate);
        applyFog(*fog, f, c);
        if (probe) probe->fogged = true, probe->fogCoordinate = coordinate, probe->fogFactor = f;
      }
      if (probe) probe->color = glm::vec4(c[0], c[1], c[2], c[3]);
      w.put(dst + 4 * i, c[0], c[1], c[2], c[3]);
    }
  }

  TileRect tileRect(int tile) const {
    const int x0 = (tile % tilesX) * kTileSize, y0 = (tile / tilesX) * kTileSize;
    return {x0, y0, std::min(width, x0 + kTileSize), std::min(height, y0 + kTileSize)};
  }

  // Visibility of one tile into s.depth and s.id: the nearest triangle's chunk tag per pixel,
  // depth test LESS, in submission order.
  static constexpr std::size_t kVisibilityPrefetch = 16;
  void visibility(int tile, const TileRect& r, Scratch& s) const {
    std::fill(s.depth.begin(), s.depth.end(), 1.0f);
    std::fill(s.id.begin(), s.id.end(), kNoTriangle);
    s.blend.clear();
    for (std::size_t ci = 0; ci < chunks.size(); ++ci) {
      const Chunk& chunk = chunks[ci];
      const std::vector<std::uint32_t>& bin = chunk.bins[std::size_t(tile)];
      for (std::size_t b = 0; b < bin.size(); ++b) {
        // Dense meshes' records are far apart in memory: fetch those a few entries on early.
        if (b + kVisibilityPrefetch < bin.size()) {
          const char* ahead = reinterpret_cast<const char*>(&chunk.tris[bin[b + kVisibilityPrefetch]]);
          __builtin_prefetch(ahead);
          __builtin_prefetch(ahead + 64);
          __builtin_prefetch(ahead + 127);
        }
        const std::uint32_t local = bin[b];
        const Tri& t = chunk.tris[local];
        const int bx0 = std::max(t.minX, r.x0), bx1 = std::min(t.maxX, r.x1 - 1);
        const int by0 = std::max(t.minY, r.y0), by1 = std::min(t.maxY, r.y1 - 1);
        const std::uint32_t tag = (std::uint32_t(ci) << kChunkTagShift) | local;
        if (t.alpha != AlphaMode::Opaque) [[unlikely]] {
          if (t.alpha == AlphaMode::Blend)
            s.blend.push_back(tag);
          else
            coverMasked(t, bx0, bx1, by0, by1, r, s, tag);
          continue;
        }
        if (t.kind != Tri::kFill) {
          coverLineOrPoint(t, bx0, bx1, by0, by1, r.x0, r.y0, s.depth.data(), s.id.data(), tag);
          continue;
        }
        if (wide)
          (t.small ? coverSmall16 : coverLarge16)(t, bx0, bx1, by0, by1, r.x0, r.y0, s.depth.data(), s.id.data(), tag);
        else
          (t.small ? coverSmall : coverLarge)(t, bx0, bx1, by0, by1, r.x0, r.y0, s.depth.data(), s.id.data(), tag);
      }
    }
  }

  // The alpha test (GL_GEQUAL cutoff) of a mask primitive's fragments: each fragment's colour is
  // computed as the resolve would (compositeSpan: its alpha is the lit alpha combined by the texture
  // environment, fog keeping it); a fragment below the cutoff writes neither depth nor visibility.
  __attribute__((noinline)) void coverMasked(const Tri& t, int bx0, int bx1, int by0, int by1, const TileRect& r, Scratch& s, std::uint32_t tag) const {
    const ObjectState& st = objects[t.object];
    const float cutoff = st.alphaCutoffs[t.material];
    const float xOff = 0.5f - t.xRef;
    float rgba[4 * kTileSize];
    auto test = [&](int x, int y, float z, float alpha) {
      const std::size_t k = std::size_t(y - r.y0) * kTileSize + std::size_t(x - r.x0);
      if (alpha >= cutoff && z < s.depth[k]) {
        s.depth[k] = z;
        s.id[k] = tag;
      }
    };
    if (t.kind != Tri::kFill) {
      lineFragments(t, bx0, bx1, by0, by1, [&](int x, int y) {
        const float fy = float(y) + 0.5f - t.yRef;
        compositeSpan(FilmWriter{}, t, st, x, y, 1, xOff, fy, rgba);
        test(x, y, t.z.at(float(x) + xOff, fy), rgba[3]);
      });
      return;
    }
    for (int y = by0; y <= by1; ++y) {
      int lo, hi;
      if (!rowSpan(t, y, bx0, bx1, lo, hi)) continue;
      const float fy = float(y) + 0.5f - t.yRef;
      const float zRow = t.z.c + t.z.dy * fy;
      compositeSpan(FilmWriter{}, t, st, lo, y, hi - lo + 1, xOff, fy, rgba);
      for (int x = lo; x <= hi; ++x) test(x, y, zRow + t.z.dx * (float(x) + xOff), rgba[4 * (x - lo) + 3]);
    }
  }

  // The blend primitives of a tile, in order, over its resolved float colours (s.color): each
  // fragment depth-tested (LESS, no write) against the tile's depth, shaded as compositeSpan does
  // and blended as glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA) on all four channels.
  // `encoded`: s.color holds the framebuffer's encoded values (sRGB output), and each fragment is
  // encoded before it is blended, as GL blends what its shaders wrote.
  void blendPass(const TileRect& r, Scratch& s, bool encoded) const {
    float rgba[4 * kTileSize];
    auto blend = [&](int x, int y, float z, const float* src) {
      const std::size_t k = std::size_t(y - r.y0) * kTileSize + std::size_t(x - r.x0);
      if (!(z < s.depth[k])) return;
      float* d = &s.color[4 * k];
      const float a = std::clamp(src[3], 0.0f, 1.0f);
      if (encoded) {
        for (int c = 0; c < 3; ++c) d[c] = linearToSrgb(encoder.exposure * src[c]) * a + d[c] * (1.0f - a);
        d[3] = src[3] * a + d[3] * (1.0f - a);
        return;
      }
      for (int c = 0; c < 4; ++c) d[c] = src[c] * a + d[c] * (1.0f - a);
    };
    for (std::uint32_t tag : s.blend) {
      const Tri& t = record(tag);
      const ObjectState& st = objects[t.object];
      const int bx0 = std::max(t.minX, r.x0), bx1 = std::min(t.maxX, r.x1 - 1);
      const int by0 = std::max(t.minY, r.y0), by1 = std::min(t.maxY, r.y1 - 1);
      const float xOff = 0.5f - t.xRef;
      if (t.kind != Tri::kFill) {
        lineFragments(t, bx0, bx1, by0, by1, [&](int x, int y) {
          const float fy = float(y) + 0.5f - t.yRef;
          compositeSpan(FilmWriter{}, t, st, x, y, 1, xOff, fy, rgba);
          blend(x, y, t.z.at(float(x) + xOff, fy), rgba);
        });
        continue;
      }
      for (int y = by0; y <= by1; ++y) {
        int lo, hi;
        if (!rowSpan(t, y, bx0, bx1, lo, hi)) continue;
        const float fy = float(y) + 0.5f - t.yRef;
        const float zRow = t.z.c + t.z.dy * fy;
        compositeSpan(FilmWriter{}, t, st, lo, y, hi - lo + 1, xOff, fy, rgba);
        for (int x = lo; x <= hi; ++x) blend(x, y, zRow + t.z.dx * (float(x) + xOff), &rgba[4 * (x - lo)]);
      }
    }
  }

  // One tile: visibility, then each visible pixel shaded once into `rows(y)`, the destination row
  // for image row y, starting at the tile's first column. A tile with blend primitives resolves
  // into s.color instead, blends them there and then writes each row through `w`.
  template <class Writer, class Rows>
  void shadeTile(int tile, Scratch& s, const Writer& w, Rows rows) {
    const TileRect r = tileRect(tile);
    visibility(tile, r, s);
    if (capturing) captureSurface(r, s);
    std::optional<ScopedLights> scoped;
    if (culling) cullLights(r, s), scoped.emplace(LightSet::only(s.lights));
    if (s.blend.empty()) {
      resolve(r, s, w, rows);
      return;
    }
    s.color.resize(4 * kTileSize * kTileSize);
    resolve(r, s, FilmWriter{}, [&](int y) { return &s.color[4 * std::size_t(y - r.y0) * kTileSize]; });
    // sRGB output: GL's framebuffer holds encoded values, and blending mixes those (GL_FRAMEBUFFER_SRGB
    // off): the resolved colours are encoded, blended in that space and written as they are.
    const bool encoded = Writer::kEncodes && encoder.encoding == Encoding::Srgb;
    if (encoded)
      for (int y = r.y0; y < r.y1; ++y)
        for (int x = r.x0; x < r.x1; ++x) {
          float* c = &s.color[4 * (std::size_t(y - r.y0) * kTileSize + std::size_t(x - r.x0))];
          for (int k = 0; k < 3; ++k) c[k] = linearToSrgb(encoder.exposure * c[k]);
        }
    blendPass(r, s, encoded);
    for (int y = r.y0; y < r.y1; ++y) {
      const float* row = &s.color[4 * std::size_t(y - r.y0) * kTileSize];
      if constexpr (Writer::kEncodes)
        if (encoded) {
          w.putEncodedRow(rows(y), row, r.x1 - r.x0);
          continue;
        }
      w.putRow(rows(y), row, r.x1 - r.x0);
    }
  }

  // Light culling for a tile: its list from every light, then each cell's from the tile's
  // (a tile with blend primitives keeps the tile's for all its fragments); the counts recorded.
  void cullLights(const TileRect& r, Scratch& s) {
    lightsReaching(tileRegion(r, r, s), LightSet{}, s.lights);
    s.cellsOn = s.blend.empty();
    s.cellLights.clear();
    const int cellsX = (width + kCullCell - 1) / kCullCell;
    for (int cy = 0; cy < kCellsPerTile; ++cy)
      for (int cx = 0; cx < kCellsPerTile; ++cx) {
        const int c = cy * kCellsPerTile + cx;
        s.cellBegin[c] = std::uint32_t(s.cellLights.size());
        const TileRect cell{r.x0 + cx * kCullCell, r.y0 + cy * kCullCell, std::min(r.x1, r.x0 + (cx + 1) * kCullCell),
                            std::min(r.y1, r.y0 + (cy + 1) * kCullCell)};
        if (cell.x0 >= cell.x1 || cell.y0 >= cell.y1) continue;
        if (s.cellsOn) lightsReaching(tileRegion(cell, r, s), LightSet::only(s.lights), s.cellLights, true);
        const std::size_t n = s.cellsOn ? s.cellLights.size() - s.cellBegin[c] : s.lights.size();
        lightListCounts[std::size_t(cell.y0 / kCullCell) * std::size_t(cellsX) + std::size_t(cell.x0 / kCullCell)] = std::uint32_t(n);
      }
    s.cellBegin[kCellsPerTile * kCellsPerTile] = std::uint32_t(s.cellLights.size());
  }

  // Resolve: shade each visible pixel once, in runs of pixels that show the same triangle (and,
  // under light culling, lie in one cell).
  template <class Writer, class Rows>
  void resolve(const TileRect& r, const Scratch& s, const Writer& w, Rows rows) const {
    const int x0 = r.x0, y0 = r.y0, x1 = r.x1, y1 = r.y1;
    const glm::vec4& bg = scene.image.background;
    const float bgColor[4] = {bg.r, bg.g, bg.b, bg.a};
    const auto background = w.prepare(bgColor);
    const bool twoSide = scene.lightModel.twoSide;
    PendingFragments<Writer> pending;
    pending.pairs = pairLanes(w);
    // Under light culling a run also ends at each cell's edge (a background run too: the same fill).
    const std::uint64_t cellStarts = culling && s.cellsOn ? kCellStarts : 0;
    // The runs' planes lie in the chunks' arenas, far from cache on a dense mesh (a tile's
    // triangles come from every chunk): each row prefetches those of the runs kResolvePrefetch
    // rows down (the two lines of a Gouraud face's four planes), when the frame's records exceed
    // the cache. Each row's run starts are found there, once.
    std::uint64_t rowStarts[kTileSize];
    auto startRow = [&](int y) {
      if (y >= y1) return;
      const std::uint32_t* idRow = &s.id[std::size_t(y - y0) * kTileSize];
      const std::uint64_t starts = wide ? runStarts16(idRow, x1 - x0) : runStarts(idRow, x1 - x0);
      rowStarts[y - y0] = starts;
      if (!prefetchPlanes) return;
      for (std::uint64_t m = starts | 1u; m != 0; m &= m - 1) {
        const std::uint32_t tag = idRow[std::countr_zero(m)];
        if (tag == kNoTriangle) continue;
        const Tri& t = record(tag);
        if (!t.var) continue;
        const char* planes = reinterpret_cast<const char*>(t.var + ((t.back && twoSide) ? 4 : 0));
        __builtin_prefetch(planes);
        __builtin_prefetch(planes + 4 * sizeof(Tri::Plane) - 1);
      }
    };
    for (int y = y0; y < y0 + kResolvePrefetch; ++y) startRow(y);
    for (int y = y0; y < y1; ++y) {
      startRow(y + kResolvePrefetch);
      const std::uint32_t* idRow = &s.id[std::size_t(y - y0) * kTileSize];
      typename Writer::Pixel* rowOut = rows(y);
      const std::uint64_t starts = rowStarts[y - y0] | cellStarts;
      for (int x = x0; x < x1;) {
        const std::uint32_t tag = idRow[x - x0];
        const std::uint64_t later = starts & ~((std::uint64_t(2) << (x - x0)) - 1);  // the run starts after x
        const int end = later ? std::min(x1, x0 + std::countr_zero(later)) : x1;  // a cell's edge may lie past x1
        std::optional<ScopedLights> cellScope;
        if (culling && s.cellsOn && tag != kNoTriangle) {
          const int c = ((y - y0) / kCullCell) * kCellsPerTile + (x - x0) / kCullCell;
          cellScope.emplace(LightSet::only(std::span<const std::uint32_t>(s.cellLights).subspan(s.cellBegin[c], s.cellBegin[c + 1] - s.cellBegin[c])));
        }
        const int n = end - x;
        typename Writer::Pixel* dst = rowOut + std::size_t(x - x0) * 4;
        if (tag == kNoTriangle) {
          w.fill(dst, n, background);
        } else {
          const Tri& t = record(tag);
          const ObjectState& st = objects[t.object];
          const float fy = float(y) + 0.5f - t.yRef, xOff = 0.5f - t.xRef;
          if (scene.fog || st.textured) {
            compositeSpan(w, t, st, x, y, n, xOff, fy, dst);
          } else if (st.shading == Shading::Flat) {
            w.fillFlat(dst, n, t);
          } else if (st.shading == Shading::Gouraud) {
            w.gouraud(t.invW, &t.var[(t.back && twoSide) ? 4 : 0], x, n, xOff, fy, dst);
          } else {
            queuePhong(w, pending, t, st, t.back && twoSide, x, n, xOff, fy, dst);
          }
        }
        x = end;
      }
    }
    flushFragments(w, pending);
  }

  // The vertex and primitive stages: every chunk's triangles set up and binned (and the frame's
  // spans on AVX-512 when the lanes' path is AVX-512).
  void geometryStages() {
    wide = avx512Spans();
    parallelFor(int(vertexItems.size()), threads, [&](int i, int) { vertexStage(vertexItems[std::size_t(i)]); });
    parallelFor(int(chunks.size()), threads, [&](int i, int) { primitiveStage(chunks[std::size_t(i)]); });
    std::size_t records = 0;
    for (const Chunk& c : chunks) records += c.tris.size();
    prefetchPlanes = records > kPrefetchRecords;
  }

  Scratch& scratchFor(int thread) {
    Scratch& s = scratch[std::size_t(thread)];
    if (s.depth.empty()) {
      s.depth.resize(kTileSize * kTileSize);
      s.id.resize(kTileSize * kTileSize);
    }
    return s;
  }

  // Runs the stages; each tile is written through `w` into `rows`.
  template <class Writer, class Rows>
  void run(const Writer& w, Rows rows) {
    geometryStages();
    tilesDone = 0;
    parallelFor(tilesX * tilesY, threads, [&](int tile, int thread) {
      Scratch& s = scratchFor(thread);
      const int x0 = (tile % tilesX) * kTileSize;
      shadeTile(tile, s, w, [&](int y) { return rows(x0, y); });
      if (progress) progress(double(tilesDone.fetch_add(1) + 1) / double(tilesX * tilesY));
    });
  }

  // The frame, capturing the visible surface when the scene has an outline.
  template <class Writer, class Rows>
  void frameWithSurface(const Writer& w, Rows rows) {
    capturing = scene.render.outline.has_value();
    if (capturing) {
      surface.width = width;
      surface.height = height;
      surface.pixels.resize(std::size_t(width) * std::size_t(height));
    }
    run(w, rows);
    capturing = false;
  }

  void render(Film& out) {
    if (out.width != width || out.height != height || out.rgba.size() != std::size_t(width) * std::size_t(height) * 4)
      out = Film(width, height);
    frameWithSurface(FilmWriter{}, [&](int x, int y) { return out.pixel(x, y); });
    if (scene.render.outline) applyOutline(*scene.render.outline, surface, frame.clipFromEye, out, threads);
  }

  void render(Image& out) {
    if (out.width != width || out.height != height || out.rgba.size() != std::size_t(width) * std::size_t(height) * 4)
      out = Image(width, height);
    frameWithSurface(ImageWriter{encoder, avx512Spans()}, [&](int x, int y) { return out.pixel(x, y); });
    if (scene.render.outline)
      applyOutline(*scene.render.outline, surface, frame.clipFromEye, out, encoder.encoding, encoder.exposure, threads);
  }

  // The surface an outline sees at pixel (x, y) of triangle t (SurfaceBuffer): the perspective-
  // correct weights of the input triangle's vertices at the pixel centre (solved in double from
  // their clip coordinates, as probeFragment does), interpolating the vertices' eye normals (as
  // the vertex stage transforms them; zero for unlit objects) and eye positions.
  glm::vec4 surfaceAt(const Tri& t, int x, int y) const {
    const ObjectState& st = objects[t.object];
    const Mesh& mesh = *st.mesh;
    const std::size_t local = t.source - objectFirstTriangle[t.object];
    const bool normals = st.lit && mesh.normals.size() == mesh.positions.size();
    const double xn = (double(x) + 0.5) / double(width) * 2.0 - 1.0, yn = 1.0 - (double(y) + 0.5) / double(height) * 2.0;
    glm::dmat3 a;
    std::uint32_t index[3];
    for (int k = 0; k < 3; ++k) {
      index[k] = mesh.indices[3 * local + std::size_t(k)];
      const glm::vec4& c = st.clip[index[k]];
      a[k] = glm::dvec3(double(c.x) - xn * double(c.w), double(c.y) - yn * double(c.w), 1.0);
    }
    if (!(std::fabs(glm::determinant(a)) > 0.0)) return glm::vec4(0.0f, 0.0f, 0.0f, kNoSurface);
    const glm::dvec3 b = glm::inverse(a) * glm::dvec3(0.0, 0.0, 1.0);
    glm::dvec3 p(0.0), n(0.0);
    for (int k = 0; k < 3; ++k) {
      p += b[k] * glm::dvec3(st.eyeFromObject * glm::vec4(mesh.positions[index[k]], 1.0f));
      if (normals) n += b[k] * glm::dvec3(eyeNormal(st, mesh.normals[index[k]]));
    }
    const double len = glm::length(n);
    const glm::vec3 unit = len > 0.0 ? glm::vec3(n / len) : glm::vec3(0.0f);
    return glm::vec4(unit, float(-p.z));
  }

  glm::vec4 surfaceOf(const Scratch& s, const TileRect& r, int x, int y) const {
    const std::uint32_t tag = s.id[std::size_t(y - r.y0) * kTileSize + std::size_t(x - r.x0)];
    return tag == kNoTriangle ? glm::vec4(0.0f, 0.0f, 0.0f, kNoSurface) : surfaceAt(record(tag), x, y);
  }

  void captureSurface(const TileRect& r, const Scratch& s) {
    for (int y = r.y0; y < r.y1; ++y)
      for (int x = r.x0; x < r.x1; ++x) surface.pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)] = surfaceOf(s, r, x, y);
  }

  // probe(): the outline rule at (x, y), from the surface of the pixels within its width (their
  // tiles' visibility run again), in a window of the image clipped to its edges.
  void probeOutline(int x, int y, PixelProbe& out) {
    const Outline& o = *scene.render.outline;
    const int rad = o.mode == OutlineMode::Image ? int(std::floor(o.width)) : 0;
    const int wx0 = std::max(0, x - rad), wy0 = std::max(0, y - rad);
    const int wx1 = std::min(width - 1, x + rad), wy1 = std::min(height - 1, y + rad);
    SurfaceBuffer window;
    window.width = wx1 - wx0 + 1;
    window.height = wy1 - wy0 + 1;
    window.pixels.resize(std::size_t(window.width) * std::size_t(window.height));
    Scratch s;
    s.depth.resize(kTileSize * kTileSize);
    s.id.resize(kTileSize * kTileSize);
    for (int ty = wy0 / kTileSize; ty <= wy1 / kTileSize; ++ty)
      for (int tx = wx0 / kTileSize; tx <= wx1 / kTileSize; ++tx) {
        const TileRect r = tileRect(ty * tilesX + tx);
        visibility(ty * tilesX + tx, r, s);
        for (int py = std::max(r.y0, wy0); py < std::min(r.y1, wy1 + 1); ++py)
          for (int px = std::max(r.x0, wx0); px < std::min(r.x1, wx1 + 1); ++px)
            window.pixels[std::size_t(py - wy0) * std::size_t(window.width) + std::size_t(px - wx0)] = surfaceOf(s, r, px, py);
      }
    const glm::vec4 here = window.at(x - wx0, y - wy0);
    out.outlineSurface = here;
    if (o.mode == OutlineMode::Object) {
      // outlineEdge's object rule with the full image's view vector.
      const glm::vec3 n(here);
      if (covered(here) && n != glm::vec3(0.0f) &&
          std::fabs(glm::dot(n, pixelViewVector(frame.clipFromEye, width, height, x, y))) < o.threshold)
        out.outline = OutlineEdge::Grazing;
    } else {
      out.outline = outlineEdge(o, window, frame.clipFromEye, x - wx0, y - wy0);
    }
    if (out.outline == OutlineEdge::None) return;
    outlinePixel(o, &out.linear[0]);
    outlinePixel(o, out.rgba8.data(), encoder.encoding, encoder.exposure);
  }

  // A Phong object's fragment at pixel (x, y) as phongSpan lights it: its position, normal and the
  // material (colour material applied; none for an unlit object). Material maps are not applied.
  void phongFragment(const Tri& t, int x, int y, glm::vec3& pEye, glm::vec3& nEye, std::optional<PreparedMaterial>& material) const {
    const ObjectState& st = objects[t.object];
    const bool useBack = t.back && scene.lightModel.twoSide;
    const float fy = float(y) + 0.5f - t.yRef, xOff = 0.5f - t.xRef;
    SurfaceBatch in;
    ColorBatch c{};
    phongInputs(t, x, 1, xOff, fy, useBack, st.renormalize, in, st.colorMaterial ? &c : nullptr);
    pEye = glm::vec3(in.px[0], in.py[0], in.pz[0]);
    nEye = glm::vec3(in.nx[0], in.ny[0], in.nz[0]);
    if (!st.lit) return;
    PreparedMaterial colored;
    material = litMaterial(st, t.material, useBack, glm::vec4(c.r[0], c.g[0], c.b[0], c.a[0]), colored);
  }

  // renderLightTerms: the terms at each pixel's visible fragment (Phong objects only: the frame is
  // the scene with every object Phong).
  void lightTerms(std::size_t light, std::vector<std::optional<LightTerm>>& out) {
    GLINT_CHECK(light < lighting.lights.size());
    out.assign(std::size_t(width) * std::size_t(height), std::nullopt);
    forEachVisible([&](int x, int y, const Tri& t) {
      const ObjectState& st = objects[t.object];
      if (!st.lit || st.shading != Shading::Phong) return;
      glm::vec3 p, n;
      std::optional<PreparedMaterial> material;
      if (mappedFace(t, st, t.back && scene.lightModel.twoSide)) {
        const FragmentProbe f = probeFragment(t, x, y);  // the mapped normal and inputs
        p = f.pEye;
        n = f.nEye;
        material = f.material;
      } else {
        phongFragment(t, x, y, p, n, material);
      }
      const glm::vec3 v = viewVector(lighting, *material, p);
      thread_local std::vector<LightTerm> terms;
      terms.resize(lighting.lights.size());
      shadeTerms(lighting, *material, p, n, v, terms, shadows ? std::span<const glm::vec3>(visibilityAt(p, n)) : std::span<const glm::vec3>());
      out[std::size_t(y) * std::size_t(width) + std::size_t(x)] = terms[light];
    });
  }

  // One fragment of triangle t at pixel (x, y), shaded as the resolve shades it, with each stage's
  // values recorded.
  FragmentProbe probeFragment(const Tri& t, int x, int y) const {
    const ObjectState& st = objects[t.object];
    FragmentProbe p;
    p.item = sourceOf.empty() ? t.source : sourceOf[t.source];
    p.object = t.object;
    p.materialIndex = t.material;
    p.shading = st.shading;
    p.lighting = st.lit;
    p.back = t.back;
    const bool useBack = t.back && scene.lightModel.twoSide;
    p.backMaterial = useBack;
    p.kind = FragmentProbe::Kind(t.kind);
    const float fy = float(y) + 0.5f - t.yRef, xOff = 0.5f - t.xRef;
    p.depth = t.z.at(float(x) + xOff, fy);
    float rgba[4];
    compositeSpan(FilmWriter{}, t, st, x, y, 1, xOff, fy, rgba, &p);
    // The input triangle's vertices as the vertex stage left them.
    const Mesh& mesh = *st.mesh;
    const std::size_t local = t.source - objectFirstTriangle[t.object];
    const std::size_t nvar = std::size_t(st.varyings);
    glm::dvec3 rows[3];
    for (int k = 0; k < 3; ++k) {
      FragmentProbe::Vertex& v = p.vertices[std::size_t(k)];
      v.index = mesh.indices[3 * local + std::size_t(k)];
      v.pEye = glm::vec3(st.eyeFromObject * glm::vec4(mesh.positions[v.index], 1.0f));
      const glm::vec3 n = eyeNormal(st, mesh.normals[v.index]);
      v.nEye = useBack ? -n : n;
      if (st.lit) {
        PreparedMaterial colored;
        v.material = litMaterial(st, st.vertexMaterial ? st.vertexMaterial[v.index] : 0, useBack, st.colorAt(v.index), colored);
      }
      if (st.shading != Shading::Phong) {
        const float* out = &st.var[std::size_t(v.index) * nvar];
        v.color = glm::vec4(out[useBack ? 4 : 0], out[useBack ? 5 : 1], out[useBack ? 6 : 2], out[useBack ? 7 : 3]);
        if (st.secondaryVar >= 0) {
          const float* sec = out + st.secondaryVar + (useBack ? 3 : 0);
          v.secondary = glm::vec3(sec[0], sec[1], sec[2]);
        }
      }
      const glm::vec4& c = st.clip[v.index];
      rows[k] = glm::dvec3(c.x, c.y, c.w);
    }
    // Perspective-correct weights b (sum 1) with sum b_k clip_k projecting to the pixel centre:
    // sum b_k (x_k - xn w_k) = 0, sum b_k (y_k - yn w_k) = 0.
    const double xn = (double(x) + 0.5) / double(width) * 2.0 - 1.0, yn = 1.0 - (double(y) + 0.5) / double(height) * 2.0;
    glm::dmat3 a;  // columns: the vertices; rows: the two conditions and the sum
    for (int k = 0; k < 3; ++k) a[k] = glm::dvec3(rows[k].x - xn * rows[k].z, rows[k].y - yn * rows[k].z, 1.0);
    if (std::fabs(glm::determinant(a)) > 0.0) p.weights = glm::vec3(glm::inverse(a) * glm::dvec3(0.0, 0.0, 1.0));
    if (shadows && st.lit)
      for (FragmentProbe::Vertex& v : p.vertices) v.visibility = visibilityAt(v.pEye, v.nEye);
    if (st.shading == Shading::Phong) {
      if (!p.mapped) phongFragment(t, x, y, p.pEye, p.nEye, p.material);
      if (shadows && st.lit) p.visibility = visibilityAt(p.pEye, p.nEye);
    } else {
      const glm::vec3 w = p.weights;
      p.pEye = w.x * p.vertices[0].pEye + w.y * p.vertices[1].pEye + w.z * p.vertices[2].pEye;
      const glm::vec3 n = w.x * p.vertices[0].nEye + w.y * p.vertices[1].nEye + w.z * p.vertices[2].nEye;
      p.nEye = glm::length(n) > 0.0f ? glm::normalize(n) : n;
    }
    return p;
  }

  PixelProbe probe(int x, int y) {
    GLINT_CHECK(x >= 0 && x < width && y >= 0 && y < height);
    PixelProbe out;
    out.x = x;
    out.y = y;
    out.background = scene.image.background;
    if (!probed) geometryStages();  // the same every time: once for every probe
    probed = true;
    Scratch s;
    s.depth.resize(kTileSize * kTileSize);
    s.id.resize(kTileSize * kTileSize);
    const int tile = (y / kTileSize) * tilesX + x / kTileSize;
    const TileRect r = tileRect(tile);
    visibility(tile, r, s);
    const std::size_t k = std::size_t(y - r.y0) * kTileSize + std::size_t(x - r.x0);
    if (const std::uint32_t tag = s.id[k]; tag != kNoTriangle)
      out.surface = probeFragment(record(tag), x, y);
    for (std::uint32_t tag : s.blend) {  // in order, those covering the pixel and passing LESS
      const Tri& t = record(tag);
      bool covers = false;
      if (t.kind == Tri::kFill) {
        int lo, hi;
        covers = x >= t.minX && x <= t.maxX && y >= t.minY && y <= t.maxY && rowSpan(t, y, x, x, lo, hi);
      } else {
        lineFragments(t, x, x, y, y, [&](int, int) { covers = true; });
      }
      if (covers && t.z.at(float(x) + 0.5f - t.xRef, float(y) + 0.5f - t.yRef) < s.depth[k]) out.blended.push_back(probeFragment(t, x, y));
    }
    out.blendEncoded = !s.blend.empty() && encoder.encoding == Encoding::Srgb;
    // The pixel as the two render() calls write it: the tile rendered as a frame renders it.
    std::vector<std::uint8_t> bytes(std::size_t(kTileSize) * kTileSize * 4);
    std::vector<float> floats(bytes.size());
    shadeTile(tile, s, ImageWriter{encoder}, [&](int row) { return &bytes[std::size_t(row - r.y0) * kTileSize * 4]; });
    shadeTile(tile, s, FilmWriter{}, [&](int row) { return &floats[std::size_t(row - r.y0) * kTileSize * 4]; });
    for (int c = 0; c < 4; ++c) {
      out.rgba8[std::size_t(c)] = bytes[4 * k + std::size_t(c)];
      out.linear[c] = floats[4 * k + std::size_t(c)];
    }
    if (scene.render.outline) probeOutline(x, y, out);
    return out;
  }

  // The stages up to visibility, then f(x, y, triangle, scratch) for every pixel a triangle is
  // visible at (from the worker threads, each tile's pixels by one).
  template <class F>
  void forEachVisible(F f) {
    geometryStages();
    parallelFor(tilesX * tilesY, threads, [&](int tile, int thread) {
      Scratch& s = scratchFor(thread);
      const TileRect r = tileRect(tile);
      visibility(tile, r, s);
      for (int y = r.y0; y < r.y1; ++y) {
        const std::uint32_t* idRow = &s.id[std::size_t(y - r.y0) * kTileSize];
        for (int x = r.x0; x < r.x1; ++x)
          if (const std::uint32_t tag = idRow[x - r.x0]; tag != kNoTriangle) f(x, y, record(tag));
      }
    });
  }

  void renderViewDepth(std::vector<float>& out) {
    out.assign(std::size_t(width) * std::size_t(height), std::numeric_limits<float>::infinity());
    const bool ortho = view.camera.projection == Projection::Orthographic;
    const float n = view.camera.near, f = view.camera.far;
    forEachVisible([&](int x, int y, const Tri& t) {
      const float px = float(x) + 0.5f - t.xRef, py = float(y) + 0.5f - t.yRef;
      // Window z = (z_ndc + 1) / 2 is linear in z_eye under glOrtho: -z_eye = n + z (f - n).
      out[std::size_t(y) * std::size_t(width) + std::size_t(x)] = ortho ? n + t.z.at(px, py) * (f - n) : 1.0f / t.invW.at(px, py);
    });
  }

  // Each pixel's visible triangle's source index.
  void renderItems(std::vector<std::uint32_t>& items) {
    items.assign(std::size_t(width) * std::size_t(height), RasterRenderer::kNoItem);
    forEachVisible([&](int x, int y, const Tri& t) {
      items[std::size_t(y) * std::size_t(width) + std::size_t(x)] = sourceOf.empty() ? t.source : sourceOf[t.source];
    });
  }
};

RasterRenderer::RasterRenderer(const Scene& scene, const RasterOptions& options)
    : impl_(std::make_unique<Impl>(scene, sceneView(scene), options)) {}
RasterRenderer::RasterRenderer(const Scene& scene, const View& view, const RasterOptions& options)
    : impl_(std::make_unique<Impl>(scene, view, options)) {}
RasterRenderer::~RasterRenderer() = default;
void RasterRenderer::render(Film& film) { impl_->render(film); }
void RasterRenderer::render(Image& out) { impl_->render(out); }
void RasterRenderer::renderItems(std::vector<std::uint32_t>& items) { impl_->renderItems(items); }
void RasterRenderer::renderViewDepth(std::vector<float>& depth) { impl_->renderViewDepth(depth); }
PixelProbe RasterRenderer::probe(int x, int y) { return impl_->probe(x, y); }
void RasterRenderer::renderLightTerms(std::size_t light, std::vector<std::optional<LightTerm>>& out) { impl_->lightTerms(light, out); }
const LightingState& RasterRenderer::lighting() const { return impl_->lighting; }
const std::vector<std::uint32_t>& RasterRenderer::lightListCounts() const { return impl_->lightListCounts; }
std::string RasterRenderer::description() const { return "backend=raster threads=" + std::to_string(impl_->threads); }

Image rasterize(const Scene& scene, const RasterOptions& options) {
  RasterRenderer r(scene, options);
  return renderImage(r);
}

}  // namespace glint
