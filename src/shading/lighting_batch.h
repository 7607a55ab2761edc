// The lighting equation of lighting_model.cpp for sixteen surface points at once (SIMD lanes), for
// per-fragment (Phong) and per-vertex lighting. Each lane computes what shade() + combine() compute
// for its point, in the same order of operations; x^y is exp2(y log2 x) as there, with log2 and
// exp2 evaluated by polynomials (relative error below 1e-6, tests/shading/lighting_batch_test.cpp
// holds every lane against shade() and x^y against std::pow).
#pragma once
#include <glint/lighting.h>

#include <optional>
#include <string_view>

namespace glint {

constexpr int kBatch = 16;

// Surface points in eye space, structure of arrays; normals unit length (zero allowed) and
// already flipped for back faces under two-sided lighting. Unused lanes may hold anything finite.
// `lanes`: how many are in use, from lane 0; paths narrower than the batch (SSE2, AVX2) skip the
// groups of 4 or 8 past them, whose outputs are then left as they were.
// SurfaceLanes<kBatch> is the batch; SurfaceBatch2, two batches' lanes, is shadeBatchLinear8x2's.
template <int N>
struct SurfaceLanes {
  alignas(64) float px[N], py[N], pz[N];
  alignas(64) float nx[N], ny[N], nz[N];
  int lanes = N;
};
using SurfaceBatch = SurfaceLanes<kBatch>;
using SurfaceBatch2 = SurfaceLanes<2 * kBatch>;

// Surface points before their perspective division, as the raster's Phong fragment queue keeps
// them: per lane the interpolated planes of 1/w and of the eye position and eye normal times 1/w
// (§3.5.1 eq. 3.9), in rows that hold the lanes asked for. Lane j's point is position * w and its
// normal normal * w, w = 1 / (1/w) (each rounded once), then with `renormalize` (render.normalize
// "always") divided by its length (glm::length; a zero normal stays zero), negated for a back
// face: perspectiveDivide() gives the points, the x2 lighting divides them where it lights them.
struct PerspectiveLanes {
  const float* invW = nullptr;
  const float* p[3] = {};
  const float* n[3] = {};
  bool negate = false, renormalize = false;
  int lanes = 2 * kBatch;  // as SurfaceLanes::lanes
};
// Lanes lane0 .. lane0 + kBatch - 1 (or 2 kBatch - 1) of `in` as points, into out's lanes from 0
// (the same bits on every instruction set). out.lanes is left as it was.
void perspectiveDivide(const PerspectiveLanes& in, int lane0, SurfaceBatch& out);
void perspectiveDivide(const PerspectiveLanes& in, int lane0, SurfaceBatch2& out);

// combine(shade(...)) per lane: RGBA in [0, 1].
template <int N>
struct ColorLanes {
  alignas(64) float r[N], g[N], b[N], a[N];
};
using ColorBatch = ColorLanes<kBatch>;

// With `secondary`, the colour sum is left to the caller (texturing comes between, §3.9): `out`
// gets clamp01(primary) and its alpha, *secondary clamp01(secondary) (alpha 0).
// `lights`: the lights evaluated (LightSet's rule, lighting.h). `visibility` (null: every light
// visible): one batch per LightingState::lights, each lane's RGB visibility of that light (a
// shadow map's lit fraction), as shade()'s `visibility` lane by lane.
void shadeBatch(const LightingState& state, const PreparedMaterial& material, const SurfaceBatch& in, ColorBatch& out,
                ColorBatch* secondary = nullptr, LightSet lights = {}, const ColorBatch* visibility = nullptr);
// shadeBatch (the colour sum, no `secondary`) encoded for 8-bit linear output: lane j's RGBA word
// as encodeLinear8 (image.h) makes it of shadeBatch's colours, the bytes of shadeBatch followed by
// Encoder's Encoding::Linear. The colours are encoded where they are computed, not stored first.
void shadeBatchLinear8(const LightingState& state, const PreparedMaterial& material, const SurfaceBatch& in, float exposure,
                       std::uint32_t* words, LightSet lights = {}, const ColorBatch* visibility = nullptr);
// shadeBatchLinear8 on 2 * kBatch lanes (no shadow visibility): lane j's word is the one
// shadeBatchLinear8 gives it in its half. On the AVX-512 path the two halves are lit in one
// pass, their operations interleaved (lighting_batch.cpp's P2), so each waits less on the latency
// of its own; on the others, one half after the other.
void shadeBatchLinear8x2(const LightingState& state, const PreparedMaterial& material, const SurfaceBatch2& in,
                         float exposure, std::uint32_t* words, LightSet lights = {});
// The same on 2 kBatch lanes before their perspective division: the words shadeBatchLinear8x2
// gives perspectiveDivide()'s points. On AVX-512 the division is done in the lighting's registers.
void shadeBatchLinear8x2(const LightingState& state, const PreparedMaterial& material, const PerspectiveLanes& in,
                         float exposure, std::uint32_t* words, LightSet lights = {});
// Colour material: lane j lit with the material applyColor(terms, colors[j]) gives (the same
// operations, per lane).
void shadeBatch(const LightingState& state, const ColorMaterialTerms& terms, const SurfaceBatch& in,
                const ColorBatch& colors, ColorBatch& out, ColorBatch* secondary = nullptr, LightSet lights = {},
                const ColorBatch* visibility = nullptr);

// The instruction sets the lanes run on, chosen once per process: the best the CPU has, unless
// set (glint render/bench --simd, the tests). SSE2 (four groups of 4 lanes) and AVX2 (two of 8)
// compute every lane with the same IEEE operations, so they give the same bits. AVX2 with FMA (two
// groups of 8) and AVX-512 (16 lanes in one register) fuse the multiply-adds (the dot products,
// x^y's polynomials, the sums of light terms) and divide once where the scalar equation divides
// three times, which moves the last bits: within the bounds that
// tests/shading/lighting_batch_test.cpp derives, and 1/255 on every image (tests/render). The two
// fused paths run the same operations, so they give the same bits. Whatever the path, the bytes do
// not depend on the thread count.
enum class SimdPath { Sse2, Avx2, Avx2Fma, Avx512 };
inline constexpr SimdPath kSimdPaths[] = {SimdPath::Sse2, SimdPath::Avx2, SimdPath::Avx2Fma, SimdPath::Avx512};
bool simdSupported(SimdPath path);
SimdPath bestSimd();
SimdPath simdPath();                 // the path in use
void setSimdPath(SimdPath path);     // throws glint::Error naming --simd if the CPU lacks it
const char* simdName(SimdPath path);  // "sse2", "avx2", "avx2-fma", "avx512"
std::optional<SimdPath> parseSimd(std::string_view name);

// Pins the lanes' instruction set for a scope (a test, a benchmark) and restores it after.
class ScopedSimd {
public:
  explicit ScopedSimd(SimdPath path) : saved_(simdPath()) { setSimdPath(path); }
  ~ScopedSimd() { setSimdPath(saved_); }
  ScopedSimd(const ScopedSimd&) = delete;
  ScopedSimd& operator=(const ScopedSimd&) = delete;

private:
  SimdPath saved_;
};

namespace detail {
// shadeBatch on a given path (tests hold the paths to each other and to shade()).
void shadeBatchOn(SimdPath path, const LightingState& state, const PreparedMaterial& material, const SurfaceBatch& in,
                  ColorBatch& out, ColorBatch* secondary = nullptr, LightSet lights = {},
                  const ColorBatch* visibility = nullptr);
// powUnit(x[j], y) for kBatch values, as the lanes compute x^y (tests bound it against std::pow).
void powBatch(SimdPath path, const float* x, float y, float* out);
}  // namespace detail

}  // namespace glint
