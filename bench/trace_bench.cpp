// Google Benchmark for the ray backends: the path tracer's samples per second on the Cornell box
// at 512x512, and how many samples per pixel it takes until the noise of a 64x64 crop is below 2%
// (RMS), for both ways of choosing the light of next-event estimation.
// Run: build/bench/glint_bench --benchmark_filter=Path  (docs/PERFORMANCE.md#path-tracer)
#include <glint/io.h>
#include <glint/trace.h>

#include "trace/path.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>

namespace glint {
namespace {

Scene cornellBox() {
  return loadScene(std::filesystem::path(GLINT_SOURCE_DIR) / "scenes" / "cornell-box.json");
}

// The Cornell box with a second, smaller light: its GL point light switched on as a sphere of
// radius 15 mm with about a sixteenth of the quad's power (4 pi I against pi A L, summed over
// r, g, b), so that choosing lights by power and uniformly differ.
Scene cornellBoxTwoLights() {
  Scene scene = cornellBox();
  scene.lights.at(0).radius = 15.0f;
  scene.lights.at(0).position = {120.0f, 450.0f, 150.0f, 1.0f};
  scene.lights.at(0).intensity = 5000.0f;
  return scene;
}

// Samples per second: 512x512 at state.range(0) samples per pixel on state.range(1) threads.
void BM_PathCornellBox(benchmark::State& state) {
  Scene scene = cornellBox();
  scene.render.path.samples = int(state.range(0));
  RenderOptions options;
  options.threads = int(state.range(1));
  PathRenderer renderer(scene, options);
  Film film;
  for (auto _ : state) {
    renderer.render(film);
    benchmark::DoNotOptimize(film.rgba.data());
  }
  const double samples = double(scene.image.width) * scene.image.height * scene.render.path.samples;
  state.SetItemsProcessed(std::int64_t(double(state.iterations()) * samples));
  state.counters["spp"] = double(scene.render.path.samples);
}
BENCHMARK(BM_PathCornellBox)->Args({4, 1})->Args({4, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

// The 64x64 crop at the centre of the 512x512 frame, rendered alone: the same rays through a
// 64x64 image whose field of view is the crop's (the frame's projection is symmetric, so its
// centre crop is a symmetric frustum too).
constexpr int kFrame = 512, kCrop = 64;

Scene centreCrop(Scene scene) {
  const double halfTan = std::tan(double(scene.camera.fovy) * 3.14159265358979323846 / 360.0) * kCrop / kFrame;
  scene.camera.fovy = float(2.0 * std::atan(halfTan) * 180.0 / 3.14159265358979323846);
  scene.image.width = scene.image.height = kCrop;
  return scene;
}

Film renderCrop(const Scene& crop, int samples, trace::PathTuning tuning, std::uint64_t seed, double* seconds = nullptr) {
  Scene s = crop;
  s.render.path.samples = samples;
  tuning.seed = seed;
  const auto start = std::chrono::steady_clock::now();
  PathRenderer renderer(s, {}, tuning);
  Film film;
  renderer.render(film);
  if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return film;
}

// The RMS difference of the rgb values of two films, relative to the mean of `b`.
double relativeRms(const Film& a, const Film& b) {
  double sq = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < a.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = double(a.rgba[i]) - double(b.rgba[i]);
    sq += d * d;
    sum += b.rgba[i];
  }
  const double n = double(a.rgba.size()) * 0.75;
  return std::sqrt(sq / n) / (sum / n);
}

// Time to a noise level on the 64x64 centre crop, at samples per pixel 4, 8, ... 2048:
// - vs_ref_N: the RMS difference from an independent 1024-spp reference (relative to its mean);
//   it cannot fall below the reference's own noise.
// - noise_N: the render's own noise, from two independent renders A and B: RMS(A - B) / sqrt(2)
//   (the estimator is unbiased, so this is its RMS error).
// - spp_to_2pct: the first N whose noise is below 2%, and crop_seconds the time of that render.
// state.range(0): 0 the Cornell box, 1 with a second light; state.range(1): 0 lights chosen by
// power, 1 uniformly.
void BM_PathTimeToNoise(benchmark::State& state) {
  const Scene crop = centreCrop(state.range(0) == 0 ? cornellBox() : cornellBoxTwoLights());
  trace::PathTuning tuning;
  tuning.lightSelection = state.range(1) == 0 ? trace::LightSelection::Power : trace::LightSelection::Uniform;
  for (auto _ : state) {
    const Film reference = renderCrop(crop, 1024, tuning, 1000);
    double reached = 0.0, seconds = 0.0;
    for (int spp = 4; spp <= 2048; spp *= 2) {
      double elapsed = 0.0;
      const Film a = renderCrop(crop, spp, tuning, 1, &elapsed);
      const Film b = renderCrop(crop, spp, tuning, 2);
      const double noise = relativeRms(a, b) / std::sqrt(2.0);
      state.counters["vs_ref_" + std::to_string(spp)] = relativeRms(a, reference);
      state.counters["noise_" + std::to_string(spp)] = noise;
      if (noise < 0.02 && reached == 0.0) {
        reached = spp;
        seconds = elapsed;
      }
    }
    state.counters["spp_to_2pct"] = reached;
    state.counters["crop_seconds"] = seconds;
  }
}
BENCHMARK(BM_PathTimeToNoise)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace
}  // namespace glint
