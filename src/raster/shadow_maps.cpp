// Shadow maps: the light views, the depth passes and the biased, filtered lookup.
#include "raster/shadow_maps.h"

#include <glint/error.h>
#include <glint/raster.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <immintrin.h>
#include <limits>

namespace glint {

namespace {

// The scene as a depth pass draws it: every object unlit (no lighting cost; an alpha-tested
// material still tests its alpha), both faces (a closed caster's back faces cast too), no post
// pass and no shadows of its own.
Scene depthScene(const Scene& scene) {
  Scene s = scene;
  s.render.shadows = Shadows::None;
  s.render.outline.reset();
  s.render.cull = Cull::None;
  s.render.polygonMode = {};
  s.fog.reset();
  for (Object& o : s.objects) {
    o.lighting = false;
    o.shading = Shading::Flat;
  }
  return s;
}

// A light camera's near and far planes around the scene's bounding sphere, seen from `eye` along
// `dir`: far its far side, near its near side (or a thousandth of far when the eye is inside).
void clipPlanes(const BoundingSphere& b, const glm::vec3& eye, const glm::vec3& dir, float& near, float& far) {
  const float d = glm::dot(b.center - eye, dir);
  far = std::max(d + b.radius, 1e-3f) * 1.001f;
  near = std::max(d - b.radius, far * 1e-3f) * 0.999f;
}

ShadowView renderView(const Scene& depth, const Camera& camera, int size, const glm::mat4& worldFromEye, int threads, bool render) {
  ShadowView v;
  v.size = size;
  v.ortho = camera.projection == Projection::Orthographic;
  v.near = camera.near;
  v.far = camera.far;
  v.viewFromEye = camera.eyeFromWorld() * worldFromEye;
  v.axisEye = glm::normalize(glm::transpose(glm::mat3(v.viewFromEye)) * glm::vec3(0.0f, 0.0f, -1.0f));
  v.clipFromView = camera.clipFromEye(size, size);
  v.texel = v.ortho ? std::max(camera.right - camera.left, camera.top - camera.bottom) / float(size)
                    : 2.0f * std::tan(glm::radians(camera.fovy) * 0.5f) / float(size);
  if (!render) return v;
  View view;
  view.camera = camera;
  view.width = view.height = size;
  RasterOptions options;
  options.threads = threads;
  RasterRenderer r(depth, view, options);
  r.renderViewDepth(v.depth);
  return v;
}

// An up vector not parallel to `dir`.
glm::vec3 upFor(const glm::vec3& dir) {
  return std::fabs(dir.y) < 0.99f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
}

}  // namespace

ShadowMaps::ShadowMaps(const Scene& scene, const View& frameView, int threads, bool render) : settings_(scene.render.shadowMap) {
  const glm::mat4 eyeFromWorld = frameView.camera.eyeFromWorld();
  const glm::mat4 worldFromEye = glm::inverse(eyeFromWorld);
  const BoundingSphere bounds = sceneBoundingSphere(scene);
  const Scene depth = depthScene(scene);
  const int size = settings_.resolution;
  for (const Light& light : scene.lights) {
    if (!light.enabled) continue;
    LightShadow ls;
    if (!light.shadow || bounds.radius <= 0.0f) {
      lights_.push_back(std::move(ls));
      continue;
    }
    ls.on = any_ = true;
    ls.worldFromEye = glm::mat3(worldFromEye);
    const EyeLight e = resolveLight(light, eyeFromWorld);
    if (e.directional) {
      // Orthographic along the light, fitted to the part of the view frustum the scene fills:
      // the frustum's corners (its far plane pulled in to the scene's far side) in the light's
      // frame, their box cut down to the scene's; depth over the whole scene, so that casters
      // outside the view still cast into it.
      const glm::vec3 toLight = glm::normalize(glm::vec3(worldFromEye * glm::vec4(e.position, 0.0f)));
      Camera c;
      c.projection = Projection::Orthographic;
      c.center = bounds.center;
      c.eye = bounds.center + toLight * (2.0f * bounds.radius);
      c.up = upFor(toLight);
      const glm::mat4 lightFromWorld = c.eyeFromWorld();
      const Camera& fc = frameView.camera;
      const glm::vec3 forward = glm::normalize(fc.center - fc.eye);
      float fNear = 0.0f, fFar = 0.0f;
      clipPlanes(bounds, fc.eye, forward, fNear, fFar);
      fNear = std::max(fNear, fc.near);
      fFar = std::min(fFar, fc.far);
      glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
      const glm::mat4 eyeFromClip = glm::inverse(fc.clipFromEye(frameView.width, frameView.height));
      for (int k = 0; k < 8; ++k) {
        // Corners at NDC depth of the fitted near and far planes: through the eye-space depth.
        const float zEye = -((k & 4) ? fFar : fNear);
        const glm::vec4 clipOfDepth = fc.clipFromEye(frameView.width, frameView.height) * glm::vec4(0.0f, 0.0f, zEye, 1.0f);
        const float zNdc = clipOfDepth.z / clipOfDepth.w;
        glm::vec4 p = eyeFromClip * glm::vec4((k & 1) ? 1.0f : -1.0f, (k & 2) ? 1.0f : -1.0f, zNdc, 1.0f);
        p /= p.w;
        const glm::vec3 l = glm::vec3(lightFromWorld * (worldFromEye * p));
        lo = glm::min(lo, glm::vec2(l));
        hi = glm::max(hi, glm::vec2(l));
      }
      const glm::vec3 centre = glm::vec3(lightFromWorld * glm::vec4(bounds.center, 1.0f));
      lo = glm::max(lo, glm::vec2(centre) - bounds.radius);
      hi = glm::min(hi, glm::vec2(centre) + bounds.radius);
      if (!(lo.x < hi.x && lo.y < hi.y)) {  // the view sees none of the scene
        lo = glm::vec2(centre) - bounds.radius;
        hi = glm::vec2(centre) + bounds.radius;
      }
      c.left = lo.x;
      c.right = hi.x;
      c.bottom = lo.y;
      c.top = hi.y;
      c.near = bounds.radius * 0.999f;
      c.far = bounds.radius * 3.001f;
      ls.views.push_back(renderView(depth, c, size, worldFromEye, threads, render));
    } else {
      ls.positionEye = e.position;
      const glm::vec3 at = glm::vec3(worldFromEye * glm::vec4(e.position, 1.0f));
      const bool cube = !e.spot || light.spotCutoff > 80.0f;
      ls.cube = cube;
      std::vector<std::pair<glm::vec3, glm::vec3>> faces;  // direction, up
      if (cube)
        faces = {{{1, 0, 0}, {0, -1, 0}}, {{-1, 0, 0}, {0, -1, 0}}, {{0, 1, 0}, {0, 0, 1}},
                 {{0, -1, 0}, {0, 0, -1}}, {{0, 0, 1}, {0, -1, 0}}, {{0, 0, -1}, {0, -1, 0}}};
      else {
        const glm::vec3 dir = glm::normalize(glm::mat3(worldFromEye) * e.spotDirection);
        faces = {{dir, upFor(dir)}};
      }
      for (const auto& [dir, up] : faces) {
        Camera c;
        c.eye = at;
        c.center = at + dir;
        c.up = up;
        c.fovy = cube ? 90.0f : std::min(2.0f * light.spotCutoff + 2.0f, 170.0f);
        c.aspect = 1.0f;
        clipPlanes(bounds, at, dir, c.near, c.far);
        if (cube) {  // the face's corners reach sqrt(3) times further than its axis
          c.far = std::max(c.far, (glm::distance(at, bounds.center) + bounds.radius) * 1.001f);
          c.near = std::max(c.far * 1e-3f, 1e-6f);
        }
        ls.views.push_back(renderView(depth, c, size, worldFromEye, threads, render));
      }
    }
    lights_.push_back(std::move(ls));
  }
}

ShadowMaps::Footprint ShadowMaps::footprint(std::size_t i, const EyeLight& l, const glm::vec3& p, const glm::vec3& n) const {
  const LightShadow& ls = lights_[i];
  if (!ls.on) return {};
  const ShadowView* v = &ls.views[0];
  glm::vec3 toLight;
  if (l.directional) {
    toLight = l.position;
  } else {
    const glm::vec3 d = ls.positionEye - p;
    const float len = glm::length(d);
    if (!(len > 0.0f)) return {};
    toLight = d / len;
    if (ls.cube) {  // the face of the direction from the light: its largest world component
      const glm::vec3 w = ls.worldFromEye * -toLight;
      const glm::vec3 a = glm::abs(w);
      const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
      v = &ls.views[std::size_t(2 * axis + (w[axis] < 0.0f ? 1 : 0))];
    }
  }
  const glm::vec4 q = v->viewFromEye * glm::vec4(p, 1.0f);
  const float depth = -q.z;
  const glm::vec4 clip = v->clipFromView * q;
  if (!(clip.w > 0.0f)) return {};
  const float xn = clip.x / clip.w, yn = clip.y / clip.w;
  if (!(xn >= -1.0f && xn <= 1.0f && yn >= -1.0f && yn <= 1.0f) || !(depth <= v->far)) return {};
  // The bias (ShadowMapSettings): the texel's size at the point times the slope the kernel spans.
  // A plane with normal n seen along rays d = -L changes its view depth (measured along the
  // view's axis a) by at most texel x sin(n, a) / cos(n, L) per texel: tan(theta) for an
  // orthographic view, where a = -L. Capped at 20 (about 87 degrees).
  const float c = std::max(glm::dot(n, toLight), 0.05f);
  const float na = glm::dot(n, v->axisEye);
  const float tanTheta = std::min(std::sqrt(std::max(0.0f, 1.0f - na * na)) / c, 20.0f);
  const int r = settings_.pcf / 2;
  const float texel = v->ortho ? v->texel : v->texel * depth;
  const float lowered = depth - texel * (settings_.bias + settings_.slopeBias * (float(r) + 0.5f) * tanTheta);
  const int size = v->size;
  const int ix = std::clamp(int(std::floor((xn * 0.5f + 0.5f) * float(size))), 0, size - 1);
  const int iy = std::clamp(int(std::floor((0.5f - yn * 0.5f) * float(size))), 0, size - 1);
  return {v->depth.data(), size, ix, iy, lowered};
}

namespace {

// The texels of the (2r + 1)² kernel around (ix, iy), clamped to the map, not nearer than `lowered`.
int litTexels(const float* map, int size, int ix, int iy, float lowered, int r) {
  int lit = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int tx = std::clamp(ix + dx, 0, size - 1), ty = std::clamp(iy + dy, 0, size - 1);
      lit += lowered <= map[std::size_t(ty) * std::size_t(size) + std::size_t(tx)];
    }
  return lit;
}

}  // namespace

float ShadowMaps::visibility(const Footprint& f) const {
  if (!f.depth) return 1.0f;
  const int r = settings_.pcf / 2;
  return float(litTexels(f.depth, f.size, f.ix, f.iy, f.lowered, r)) / float((2 * r + 1) * (2 * r + 1));
}

namespace {

typedef float Lanes16 __attribute__((vector_size(4 * kBatch)));
typedef std::int32_t Ints16 __attribute__((vector_size(4 * kBatch)));

// The lanes' kernels: the texel each lane's point falls in and its lowered depth, and the count of
// the kernel's texels not nearer than that (visibility()'s `lit`).
struct Kernels {
  alignas(64) std::int32_t ix[kBatch], iy[kBatch];
  alignas(64) float lowered[kBatch];
  alignas(64) std::int32_t lit[kBatch];
  alignas(64) std::int32_t used[kBatch];  // -1: the lane's count is used; 0: it is not (any texel will do)
};

// visibility()'s count, lane after lane.
void countLit(Kernels& k, const float* map, int size, int r) {
  for (int j = 0; j < kBatch; ++j) k.lit[j] = litTexels(map, size, k.ix[j], k.iy[j], k.lowered[j], r);
}

// The same count on AVX-512, the 16 lanes' texels of each kernel offset in one gather (the ordered
// <= of the scalar compare: false for NaN; the lanes' path, simdPath(), picks the count). Indices
// ty size + tx stay below 2^26 (resolution <= 8192). When every used lane's kernel lies inside the
// map's columns (the usual case), a row's texels go two at a time where they pair up: one 8-byte
// gather per 8 lanes, split into the pairs' first and second texels, the same loads as one at a
// time with half as many gathered elements.
// GCC 12 warns that the intrinsics' own _mm512_undefined_* merge operands are uninitialized (GCC
// bug 105593, fixed in 13); they are never read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
__attribute__((target("avx512f"))) void countLitAvx512(Kernels& k, const float* map, int size, int r) {
  const __m512i ix = _mm512_load_si512(k.ix), iy = _mm512_load_si512(k.iy);
  const __m512 lowered = _mm512_load_ps(k.lowered);
  const __m512i zero = _mm512_setzero_si512(), last = _mm512_set1_epi32(size - 1), one = _mm512_set1_epi32(1);
  const __m512i width = _mm512_set1_epi32(size);
  __m512i lit = zero;
  const __mmask16 unused = _mm512_cmpeq_epi32_mask(_mm512_load_si512(k.used), zero);
  const __mmask16 inside = _mm512_cmpge_epi32_mask(ix, _mm512_set1_epi32(r)) & _mm512_cmple_epi32_mask(ix, _mm512_set1_epi32(size - 1 - r));
  if (r > 0 && __mmask16(inside | unused) == 0xFFFF) {
    // The unused lanes load nothing: their ix need not leave room for the kernel.
    const __mmask16 used = __mmask16(~unused);
    const __m512d none = _mm512_setzero_pd();
    const __m512i firsts = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
    const __m512i seconds = _mm512_add_epi32(firsts, one);
    for (int dy = -r; dy <= r; ++dy) {
      const __m512i ty = _mm512_min_epi32(_mm512_max_epi32(_mm512_add_epi32(iy, _mm512_set1_epi32(dy)), zero), last);
      const __m512i start = _mm512_add_epi32(_mm512_mullo_epi32(ty, width), _mm512_sub_epi32(ix, _mm512_set1_epi32(r)));
      int dx = 0;  // from the kernel's left column
      for (; dx + 1 < 2 * r + 1; dx += 2) {
        const __m512i at = _mm512_add_epi32(start, _mm512_set1_epi32(dx));
        const __m512 lo = _mm512_castpd_ps(_mm512_mask_i32gather_pd(none, __mmask8(used), _mm512_castsi512_si256(at), map, 4));
        const __m512 hi = _mm512_castpd_ps(_mm512_mask_i32gather_pd(none, __mmask8(used >> 8), _mm512_extracti64x4_epi64(at, 1), map, 4));
        lit = _mm512_mask_add_epi32(lit, _mm512_cmp_ps_mask(lowered, _mm512_permutex2var_ps(lo, firsts, hi), _CMP_LE_OQ), lit, one);
        lit = _mm512_mask_add_epi32(lit, _mm512_cmp_ps_mask(lowered, _mm512_permutex2var_ps(lo, seconds, hi), _CMP_LE_OQ), lit, one);
      }
      if (dx < 2 * r + 1) {  // the row's last texel, alone
        const __m512 depth = _mm512_mask_i32gather_ps(_mm512_castpd_ps(none), used, _mm512_add_epi32(start, _mm512_set1_epi32(dx)), map, 4);
        lit = _mm512_mask_add_epi32(lit, _mm512_cmp_ps_mask(lowered, depth, _CMP_LE_OQ), lit, one);
      }
    }
    _mm512_store_si512(k.lit, lit);
    return;
  }
  for (int dy = -r; dy <= r; ++dy) {
    const __m512i ty = _mm512_min_epi32(_mm512_max_epi32(_mm512_add_epi32(iy, _mm512_set1_epi32(dy)), zero), last);
    const __m512i row = _mm512_mullo_epi32(ty, width);
    for (int dx = -r; dx <= r; ++dx) {
      const __m512i tx = _mm512_min_epi32(_mm512_max_epi32(_mm512_add_epi32(ix, _mm512_set1_epi32(dx)), zero), last);
      const __m512 depth = _mm512_i32gather_ps(_mm512_add_epi32(row, tx), map, 4);
      lit = _mm512_mask_add_epi32(lit, _mm512_cmp_ps_mask(lowered, depth, _CMP_LE_OQ), lit, one);
    }
  }
  _mm512_store_si512(k.lit, lit);
}

// On AVX2, the same in two halves of 8 lanes (the pairs: 4 lanes to an 8-byte gather).
__attribute__((target("avx2"))) void countLitAvx2(Kernels& k, const float* map, int size, int r) {
  const __m256i zero = _mm256_setzero_si256(), last = _mm256_set1_epi32(size - 1);
  const __m256i width = _mm256_set1_epi32(size);
  for (int half = 0; half < kBatch; half += 8) {
    const __m256i ix = _mm256_load_si256(reinterpret_cast<const __m256i*>(k.ix + half));
    const __m256i iy = _mm256_load_si256(reinterpret_cast<const __m256i*>(k.iy + half));
    const __m256 lowered = _mm256_load_ps(k.lowered + half);
    const __m256i used = _mm256_load_si256(reinterpret_cast<const __m256i*>(k.used + half));
    const __m256i outside =
        _mm256_or_si256(_mm256_cmpgt_epi32(_mm256_set1_epi32(r), ix), _mm256_cmpgt_epi32(ix, _mm256_set1_epi32(size - 1 - r)));
    __m256i lit = zero;
    if (r > 0 && _mm256_testz_si256(outside, used)) {  // no used lane's kernel crosses a side
      // The pairs' gathers load the used lanes only (the mask's sign bits, one per 8-byte pair).
      const __m256d usedLo = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(used)));
      const __m256d usedHi = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(used, 1)));
      const __m256d none = _mm256_setzero_pd();
      const double* pairs = reinterpret_cast<const double*>(map);  // the gather's base address (scale 4: texels)
      for (int dy = -r; dy <= r; ++dy) {
        const __m256i ty = _mm256_min_epi32(_mm256_max_epi32(_mm256_add_epi32(iy, _mm256_set1_epi32(dy)), zero), last);
        const __m256i start = _mm256_add_epi32(_mm256_mullo_epi32(ty, width), _mm256_sub_epi32(ix, _mm256_set1_epi32(r)));
        int dx = 0;  // from the kernel's left column
        for (; dx + 1 < 2 * r + 1; dx += 2) {
          const __m256i at = _mm256_add_epi32(start, _mm256_set1_epi32(dx));
          const __m256 lo = _mm256_castpd_ps(_mm256_mask_i32gather_pd(none, pairs, _mm256_castsi256_si128(at), usedLo, 4));
          const __m256 hi = _mm256_castpd_ps(_mm256_mask_i32gather_pd(none, pairs, _mm256_extracti128_si256(at, 1), usedHi, 4));
          // lo: lanes 0-3's pairs, hi: lanes 4-7's; the shuffle takes each 128-bit half's firsts
          // (seconds), the permute puts lanes 0-3 before lanes 4-7.
          const __m256 firsts = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(lo, hi, 0x88)), 0xD8));
          const __m256 seconds = _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(_mm256_shuffle_ps(lo, hi, 0xDD)), 0xD8));
          lit = _mm256_sub_epi32(lit, _mm256_castps_si256(_mm256_cmp_ps(lowered, firsts, _CMP_LE_OQ)));
          lit = _mm256_sub_epi32(lit, _mm256_castps_si256(_mm256_cmp_ps(lowered, seconds, _CMP_LE_OQ)));
        }
        if (dx < 2 * r + 1) {  // the row's last texel, alone
          const __m256 depth = _mm256_mask_i32gather_ps(_mm256_castpd_ps(none), map, _mm256_add_epi32(start, _mm256_set1_epi32(dx)),
                                                        _mm256_castsi256_ps(used), 4);
          lit = _mm256_sub_epi32(lit, _mm256_castps_si256(_mm256_cmp_ps(lowered, depth, _CMP_LE_OQ)));
        }
      }
      _mm256_store_si256(reinterpret_cast<__m256i*>(k.lit + half), lit);
      continue;
    }
    for (int dy = -r; dy <= r; ++dy) {
      const __m256i ty = _mm256_min_epi32(_mm256_max_epi32(_mm256_add_epi32(iy, _mm256_set1_epi32(dy)), zero), last);
      const __m256i row = _mm256_mullo_epi32(ty, width);
      for (int dx = -r; dx <= r; ++dx) {
        const __m256i tx = _mm256_min_epi32(_mm256_max_epi32(_mm256_add_epi32(ix, _mm256_set1_epi32(dx)), zero), last);
        const __m256 depth = _mm256_i32gather_ps(map, _mm256_add_epi32(row, tx), 4);
        lit = _mm256_sub_epi32(lit, _mm256_castps_si256(_mm256_cmp_ps(lowered, depth, _CMP_LE_OQ)));  // true is -1
      }
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(k.lit + half), lit);
  }
}
#pragma GCC diagnostic pop

// footprint() and visibility() of every lane at once: each operation is the scalar code's, lane
// by lane, in the same order (glm's dot is (x x' + y y') + z z', its mat4 x vec4 (m0 x + m1 y) +
// (m2 z + m3 w), its mat3 x vec3 m0 x + m1 y + m2 z left to right; std::max(a, b) is a < b ? b : a
// and std::min(a, b) is b < a ? b : a), so every lane's value is the scalar one's. A lane whose
// scalar lookup returns early (no length to the light, behind or outside the view, past its far
// plane) gets 1, as there. The views of a cube are taken one at a time, over the lanes that fall
// in each. The floor of the texel coordinates is a truncation: they are not negative there.
// `path` picks the count: gathers on AVX-512 and AVX2, lane by lane on SSE2.
__attribute__((target_clones("arch=x86-64-v4", "avx2", "default"))) void lookupLanes(
    const LightShadow& ls, const EyeLight& l, const ShadowMapSettings& s, const SurfaceBatch& in, int lanes, SimdPath path,
    float* out) {
  Lanes16 px, py, pz, nx, ny, nz;
  __builtin_memcpy(&px, in.px, sizeof px);
  __builtin_memcpy(&py, in.py, sizeof py);
  __builtin_memcpy(&pz, in.pz, sizeof pz);
  __builtin_memcpy(&nx, in.nx, sizeof nx);
  __builtin_memcpy(&ny, in.ny, sizeof ny);
  __builtin_memcpy(&nz, in.nz, sizeof nz);
  const Lanes16 zero = px - px, one = zero + 1.0f;
  const Ints16 j = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  Ints16 live = j < lanes;
  Lanes16 lx, ly, lz;
  Ints16 face = j - j;
  if (l.directional) {
    lx = zero + l.position.x;
    ly = zero + l.position.y;
    lz = zero + l.position.z;
  } else {
    const Lanes16 dx = ls.positionEye.x - px, dy = ls.positionEye.y - py, dz = ls.positionEye.z - pz;
    const Lanes16 sq = (dx * dx + dy * dy) + dz * dz;
    Lanes16 len;
    for (int k = 0; k < kBatch; ++k) len[k] = __builtin_sqrtf(sq[k]);
    live &= len > 0.0f;
    len = live ? len : one;
    lx = dx / len;
    ly = dy / len;
    lz = dz / len;
    if (ls.cube) {
      const glm::mat3& m = ls.worldFromEye;
      const Lanes16 vx = -lx, vy = -ly, vz = -lz;
      const Lanes16 wx = m[0][0] * vx + m[1][0] * vy + m[2][0] * vz;
      const Lanes16 wy = m[0][1] * vx + m[1][1] * vy + m[2][1] * vz;
      const Lanes16 wz = m[0][2] * vx + m[1][2] * vy + m[2][2] * vz;
      Lanes16 ax, ay, az;
      for (int k = 0; k < kBatch; ++k) {
        ax[k] = __builtin_fabsf(wx[k]);
        ay[k] = __builtin_fabsf(wy[k]);
        az[k] = __builtin_fabsf(wz[k]);
      }
      const Ints16 isX = (ax >= ay) & (ax >= az), isY = ~isX & (ay >= az);
      const Lanes16 wAxis = isX ? wx : isY ? wy : wz;
      face = (isX ? j - j : isY ? j - j + 2 : j - j + 4) + (wAxis < 0.0f ? j - j + 1 : j - j);
    }
  }
  const int r = s.pcf / 2;
  const float kernelBias = s.slopeBias * (float(r) + 0.5f);
  const float texels = float((2 * r + 1) * (2 * r + 1));
  Lanes16 result = one;
  const int views = ls.cube ? 6 : 1;
  for (int f = 0; f < views; ++f) {
    const Ints16 inView = live & (face == f);
    bool anyLane = false;
    for (int k = 0; k < kBatch; ++k) anyLane |= inView[k] != 0;
    if (!anyLane) continue;
    const ShadowView& v = ls.views[std::size_t(f)];
    const glm::mat4& m = v.viewFromEye;
    const glm::mat4& c = v.clipFromView;
    Lanes16 qv[4];
    for (int i = 0; i < 4; ++i) qv[i] = (m[0][i] * px + m[1][i] * py) + (m[2][i] * pz + m[3][i] * 1.0f);
    const Lanes16 depth = -qv[2];
    Lanes16 clip[4];
    for (int i = 0; i < 4; ++i) clip[i] = (c[0][i] * qv[0] + c[1][i] * qv[1]) + (c[2][i] * qv[2] + c[3][i] * qv[3]);
    Ints16 ok = inView & (clip[3] > 0.0f);
    const Lanes16 w = ok ? clip[3] : one;
    const Lanes16 xn = clip[0] / w, yn = clip[1] / w;
    ok &= (xn >= -1.0f) & (xn <= 1.0f) & (yn >= -1.0f) & (yn <= 1.0f) & (depth <= v.far);
    const Lanes16 dotNL = (nx * lx + ny * ly) + nz * lz;
    const Lanes16 cosine = dotNL < 0.05f ? zero + 0.05f : dotNL;
    const Lanes16 na = (nx * v.axisEye.x + ny * v.axisEye.y) + nz * v.axisEye.z;
    const Lanes16 sinSq = 1.0f - na * na;
    const Lanes16 clamped = 0.0f < sinSq ? sinSq : zero;
    Lanes16 sine;
    for (int k = 0; k < kBatch; ++k) sine[k] = __builtin_sqrtf(clamped[k]);
    const Lanes16 ratio = sine / cosine;
    const Lanes16 tanTheta = 20.0f < ratio ? zero + 20.0f : ratio;
    const Lanes16 texel = v.ortho ? zero + v.texel : v.texel * depth;
    const Lanes16 lowered = depth - texel * (s.bias + kernelBias * tanTheta);
    const int size = v.size;
    const Lanes16 fx = ok ? (xn * 0.5f + 0.5f) * float(size) : zero, fy = ok ? (0.5f - yn * 0.5f) * float(size) : zero;
    Ints16 ix = __builtin_convertvector(fx, Ints16), iy = __builtin_convertvector(fy, Ints16);
    ix = ix < size - 1 ? ix : j - j + (size - 1);
    iy = iy < size - 1 ? iy : j - j + (size - 1);
    Kernels kernels;
    __builtin_memcpy(kernels.ix, &ix, sizeof ix);
    __builtin_memcpy(kernels.iy, &iy, sizeof iy);
    __builtin_memcpy(kernels.lowered, &lowered, sizeof lowered);
    __builtin_memcpy(kernels.used, &ok, sizeof ok);
    if (path == SimdPath::Avx512)
      countLitAvx512(kernels, v.depth.data(), size, r);
    else if (path != SimdPath::Sse2)
      countLitAvx2(kernels, v.depth.data(), size, r);
    else
      countLit(kernels, v.depth.data(), size, r);
    Ints16 lit;
    __builtin_memcpy(&lit, kernels.lit, sizeof lit);
    const Lanes16 seen = __builtin_convertvector(lit, Lanes16) / texels;
    result = ok ? seen : result;
  }
  for (int k = 0; k < kBatch; ++k) out[k] = result[k < lanes ? k : 0];
}

}  // namespace

void ShadowMaps::visibilityLanes(std::size_t light, const EyeLight& l, const SurfaceBatch& in, int lanes, float* out) const {
  const LightShadow& ls = lights_[light];
  if (!ls.on) {
    for (int k = 0; k < kBatch; ++k) out[k] = 1.0f;
    return;
  }
  lookupLanes(ls, l, settings_, in, lanes, simdPath(), out);
}

void ShadowMaps::visibilities(const LightingState& state, const glm::vec3& p, const glm::vec3& n, std::vector<glm::vec3>& out) const {
  GLINT_CHECK(state.lights.size() == lights_.size());
  out.resize(lights_.size());
  for (std::size_t i = 0; i < lights_.size(); ++i) out[i] = glm::vec3(visibility(i, state.lights[i], p, n));
}

}  // namespace glint
