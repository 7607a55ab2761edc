// The lighting equation of lighting_model.cpp for eight surface points at once (SIMD lanes), for
// per-fragment (Phong) shading. Each lane computes what shade() + combine() compute for its point,
// in the same order of operations; x^y is exp2(y log2 x) as there, with log2 and exp2 evaluated
// by polynomials (relative error below 1e-6, tests/shading/lighting_batch_test.cpp holds every
// lane against shade()).
#pragma once
#include <glint/lighting.h>

namespace glint {

constexpr int kBatch = 8;

// Surface points in eye space, structure of arrays; normals unit length (zero allowed) and
// already flipped for back faces under two-sided lighting. Unused lanes may hold anything finite.
struct SurfaceBatch {
  alignas(32) float px[kBatch], py[kBatch], pz[kBatch];
  alignas(32) float nx[kBatch], ny[kBatch], nz[kBatch];
};

// combine(shade(...)) per lane: RGBA in [0, 1].
struct ColorBatch {
  alignas(32) float r[kBatch], g[kBatch], b[kBatch], a[kBatch];
};

// With `secondary`, the colour sum is left to the caller (texturing comes between, §3.9): `out`
// gets clamp01(primary) and its alpha, *secondary clamp01(secondary) (alpha 0).
// `lights`: the lights evaluated (LightSet's rule, lighting.h). `visibility` (null: every light
// visible): one batch per LightingState::lights, each lane's RGB visibility of that light (a
// shadow map's lit fraction), as shade()'s `visibility` lane by lane.
void shadeBatch(const LightingState& state, const PreparedMaterial& material, const SurfaceBatch& in, ColorBatch& out,
                ColorBatch* secondary = nullptr, LightSet lights = {}, const ColorBatch* visibility = nullptr);
// Colour material: lane j lit with the material applyColor(terms, colors[j]) gives (the same
// operations, per lane).
void shadeBatch(const LightingState& state, const ColorMaterialTerms& terms, const SurfaceBatch& in,
                const ColorBatch& colors, ColorBatch& out, ColorBatch* secondary = nullptr, LightSet lights = {},
                const ColorBatch* visibility = nullptr);

namespace detail {
// The two paths shadeBatch chooses between (AVX2: 8 lanes; SSE2: two halves of 4), exposed so
// that the tests can hold them to the same bits.
void shadeBatchAvx2(const LightingState& state, const PreparedMaterial& material, const SurfaceBatch& in,
                    ColorBatch& out, LightSet lights = {});
void shadeBatchSse2(const LightingState& state, const PreparedMaterial& material, const SurfaceBatch& in,
                    ColorBatch& out, LightSet lights = {});
bool haveAvx2();
}  // namespace detail

}  // namespace glint
