// Google Benchmark for the stages of a frame: the lighting equation per vertex and per fragment,
// clipping, sphere generation, and whole frames of the benchmark scenes.
// Run: build/bench/glint_bench [--benchmark_filter=...]  (from the repository root, for the scenes)
#include <glint/io.h>
#include <glint/lighting.h>
#include <glint/raster.h>
#include <glint/shapes.h>

#include "raster/clip.h"
#include "shading/lighting_batch.h"

#include <immintrin.h>
#include <random>

#include <benchmark/benchmark.h>

#include <filesystem>

namespace glint {
namespace {

LightingState lightsForBench(int count, bool spot) {
  Scene s;
  for (int i = 0; i < count; ++i) {
    Light l;
    l.position = {float(i) - 3.0f, 2.0f, 4.0f, 1.0f};
    l.attenuation = {1.0f, 0.05f, 0.01f};
    if (spot) {
      l.spotCutoff = 60.0f;
      l.spotExponent = 8.0f;
      l.spotDirection = {0.0f, -0.3f, -1.0f};
    }
    s.lights.push_back(l);
  }
  s.lightModel.localViewer = true;
  return makeLightingState(s, glm::mat4(1.0f));
}

void BM_ShadeVertex(benchmark::State& state) {
  LightingState ls = lightsForBench(int(state.range(0)), state.range(1) != 0);
  Material m;
  m.specular = {0.8f, 0.8f, 0.8f, 1.0f};
  m.shininess = 40.0f;
  PreparedMaterial pm = prepareMaterial(ls, m);
  glm::vec3 p(0.1f, 0.2f, -3.0f), n = glm::normalize(glm::vec3(0.2f, 0.3f, 1.0f));
  for (auto _ : state) {
    LitColor c = shade(ls, pm, p, n);
    benchmark::DoNotOptimize(c);
    p.x += 1e-6f;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ShadeVertex)->Args({1, 0})->Args({3, 0})->Args({8, 0})->Args({8, 1});

// The lanes alone (shadeBatch, per-fragment lighting) on bench/scenes/torus.json's lights and
// material (two positional lights and a directional one, Blinn-Phong, shininess 50, infinite
// viewer): 64 batches of points on the torus's side facing the eye, lit again and again. Arg: the
// SimdPath. "flops" counts, per fragment, the adds, multiplies, divisions and square roots (a
// fused multiply-add as 2) of that configuration as lighting_batch.cpp writes it: 91 per
// positional light, 65 for the directional one, 3 for the colour sum, 250 in all
// (docs/PERFORMANCE.md spells the count out).
// The torus's lights and material, and n points on its side facing the eye (and their normals)
// handed to put(i, p, n) in order, the same points for every benchmark.
struct TorusLighting {
  LightingState lights;
  PreparedMaterial material;
};
TorusLighting torusLighting() {
  const Scene scene = loadScene(std::filesystem::path(GLINT_SOURCE_DIR) / "bench/scenes/torus.json");
  const LightingState ls = makeLightingState(scene, scene.camera.eyeFromWorld());
  return {ls, prepareMaterial(ls, scene.objects[0].material)};
}
template <class Put>
void torusPoints(int count, Put put) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < count; ++i) {
    const glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), 1.2f));
    put(i, glm::vec3(0.0f, 0.0f, -4.2f) + 1.4f * n, n);
  }
}
template <int N>
void putLane(SurfaceLanes<N>& b, int j, const glm::vec3& p, const glm::vec3& n) {
  b.px[j] = p.x, b.py[j] = p.y, b.pz[j] = p.z, b.nx[j] = n.x, b.ny[j] = n.y, b.nz[j] = n.z;
}

void BM_ShadeBatch(benchmark::State& state) {
  const SimdPath path = SimdPath(state.range(0));
  if (!simdSupported(path)) {
    state.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  const TorusLighting torus = torusLighting();
  std::vector<SurfaceBatch> in(64);
  torusPoints(64 * kBatch, [&](int i, const glm::vec3& p, const glm::vec3& n) { putLane(in[std::size_t(i / kBatch)], i % kBatch, p, n); });
  ColorBatch out;
  for (auto _ : state)
    for (const SurfaceBatch& b : in) {
      detail::shadeBatchOn(path, torus.lights, torus.material, b, out);
      benchmark::DoNotOptimize(out);
    }
  const double fragments = double(state.iterations()) * double(in.size()) * kBatch;
  state.SetItemsProcessed(std::int64_t(fragments));
  state.counters["flops"] = benchmark::Counter(250.0 * fragments, benchmark::Counter::kIsRate);
  state.SetLabel(simdName(path));
}
BENCHMARK(BM_ShadeBatch)->DenseRange(0, 3);

// BM_ShadeBatch's 64 batches as 32 pairs through shadeBatchLinear8x2, as the raster backend lights
// Phong's fragments on AVX-512 (the two batches' operations interleaved; on the other paths one
// after the other), the encoding to 8-bit words included. Same FLOP count per fragment (the
// encoding's few operations are not counted).
void BM_ShadeBatchPairs(benchmark::State& state) {
  const SimdPath path = SimdPath(state.range(0));
  if (!simdSupported(path)) {
    state.SkipWithError("this CPU lacks the instruction set");
    return;
  }
  const ScopedSimd pinned(path);  // shadeBatchLinear8x2 dispatches on simdPath()
  const TorusLighting torus = torusLighting();
  std::vector<SurfaceBatch2> in(32);
  torusPoints(64 * kBatch,
              [&](int i, const glm::vec3& p, const glm::vec3& n) { putLane(in[std::size_t(i / (2 * kBatch))], i % (2 * kBatch), p, n); });
  std::uint32_t words[2 * kBatch];
  for (auto _ : state)
    for (const SurfaceBatch2& b : in) {
      shadeBatchLinear8x2(torus.lights, torus.material, b, 1.0f, words);
      benchmark::DoNotOptimize(words);
    }
  const double fragments = double(state.iterations()) * double(in.size()) * 2 * kBatch;
  state.SetItemsProcessed(std::int64_t(fragments));
  state.counters["flops"] = benchmark::Counter(250.0 * fragments, benchmark::Counter::kIsRate);
  state.SetLabel(simdName(path));
}
BENCHMARK(BM_ShadeBatchPairs)->DenseRange(0, 3);

// The machine's peak for the FLOP fraction: AVX2 fused multiply-adds on 8 lanes, 12 independent
// chains (more than the FMA units' latency times their count), 2 FLOPs per lane per FMA, one thread.
__attribute__((target("avx2,fma"))) void BM_FmaPeakAvx2(benchmark::State& state) {
  if (!simdSupported(SimdPath::Avx2Fma)) {
    state.SkipWithError("no FMA");
    return;
  }
  constexpr int kChains = 12;
  __m256 acc[kChains];
  for (int i = 0; i < kChains; ++i) acc[i] = _mm256_set1_ps(float(i));
  const __m256 a = _mm256_set1_ps(0.999999f), b = _mm256_set1_ps(1e-7f);
  constexpr int kSteps = 1024;
  for (auto _ : state) {
    for (int k = 0; k < kSteps; ++k)
      for (int i = 0; i < kChains; ++i) acc[i] = _mm256_fmadd_ps(acc[i], a, b);
    benchmark::DoNotOptimize(acc);
  }
  state.counters["flops"] = benchmark::Counter(double(state.iterations()) * kSteps * kChains * 8 * 2, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FmaPeakAvx2);

void BM_ClipTriangleNearPlane(benchmark::State& state) {
  ClipVertex in[3];
  in[0].pos = {0.0f, 0.0f, -2.0f, 1.0f};   // in front of the near plane (z < -w)
  in[1].pos = {0.5f, 0.0f, 0.5f, 1.0f};
  in[2].pos = {0.0f, 0.5f, 0.2f, 1.0f};
  for (auto& v : in)
    for (float& f : v.var) f = 0.5f;
  ClipVertex out[kMaxClipVertices];
  for (auto _ : state) {
    int n = clipPolygon(in, 4, outcode(in[0].pos) | outcode(in[1].pos) | outcode(in[2].pos), out);
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ClipTriangleNearPlane);

void BM_MakeSphere(benchmark::State& state) {
  for (auto _ : state) {
    Mesh m = makeSphere(1.0f, int(state.range(0)), SphereBase::Tetrahedron, SphereNormals::Vertex);
    benchmark::DoNotOptimize(m.positions.data());
  }
}
BENCHMARK(BM_MakeSphere)->Arg(3)->Arg(5)->Unit(benchmark::kMillisecond);

// Whole frames (vertex, primitive and tile stages) of bench/scenes/*.json, at their 1024x1024.
void BM_Frame(benchmark::State& state, const char* file, Shading shading) {
  std::filesystem::path path = std::filesystem::path(GLINT_SOURCE_DIR) / "bench" / "scenes" / file;
  Scene scene = loadScene(path);
  scene.render.shading = shading;
  for (auto& o : scene.objects) o.shading.reset();
  RasterOptions options;
  options.threads = int(state.range(0));
  RasterRenderer renderer(scene, options);
  Image image;
  renderer.render(image);
  for (auto _ : state) {
    renderer.render(image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(scene.triangleCount()));
}
BENCHMARK_CAPTURE(BM_Frame, torus_gouraud, "torus.json", Shading::Gouraud)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, torus_phong, "torus.json", Shading::Phong)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, spheres_gouraud, "spheres.json", Shading::Gouraud)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, spheres_phong, "spheres.json", Shading::Phong)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Frame, spheres_flat, "spheres.json", Shading::Flat)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace glint
