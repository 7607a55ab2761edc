// Google Benchmark for radiosity on the Cornell box (scenes/cornell-box.json, millimetres): the
// hierarchical solver (Hanrahan, Salzman and Aupperle 1991) at growing leaf counts, against the
// dense matrix (computeFormFactors, then Gauss-Seidel or progressive shooting) at ~250, ~1k and
// ~4k elements. Both estimate each form factor from 16 ray samples (4 receiver x 4 source points).
// The dense matrix needs n² doubles and n² estimates: 10k elements would be 800 MB and 100M
// estimates, 100k elements 80 GB; it is not run there. The hierarchical solver's links grow about
// linearly with its leaves instead.
// Run: build/bench/glint_bench --benchmark_filter=Radiosity
#include <glint/io.h>
#include <glint/radiosity.h>

#include "accel/accel_scene.h"
#include "radiosity/form_factors.h"
#include "radiosity/hierarchical.h"
#include "radiosity/patches.h"
#include "radiosity/solver.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

namespace glint {
namespace {

Scene cornellBox() {
  return loadScene(std::filesystem::path(GLINT_SOURCE_DIR) / "scenes" / "cornell-box.json");
}

// Patches of at most `patchSize` mm, refined to epsilon = 10^(-range(1) / 2), at most 6 levels.
void BM_RadiosityHierarchical(benchmark::State& state) {
  const Scene scene = cornellBox();
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, double(state.range(0)));
  radiosity::HierarchicalOptions options;
  options.epsilon = std::pow(10.0, -double(state.range(1)) / 2.0);
  options.maxDepth = 6;
  radiosity::HierarchicalSolution s;
  for (auto _ : state) {
    s = radiosity::solveHierarchical(accel, patches, options);
    benchmark::DoNotOptimize(s.radiosity.data());
  }
  state.counters["roots"] = double(patches.elements.size());
  state.counters["leaves"] = double(s.leaves.elements.size());
  state.counters["nodes"] = double(s.elements);
  state.counters["links"] = double(s.links);
  state.counters["iterations"] = double(s.iterations);
}
BENCHMARK(BM_RadiosityHierarchical)
    ->Args({200, 4})
    ->Args({200, 5})
    ->Args({200, 6})
    ->Args({200, 7})
    ->Args({200, 8})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

radiosity::FormFactorOptions denseOptions() {
  radiosity::FormFactorOptions o;
  o.receiverSamples = 4;
  o.sourceSamples = 4;
  return o;
}

// The dense matrix of patches of at most `range(0)` mm, then `solve`; elements as a counter.
template <class Solve>
void denseBench(benchmark::State& state, Solve solve) {
  const Scene scene = cornellBox();
  const accel::AccelScene accel(scene);
  const radiosity::PatchMesh patches = radiosity::meshPatches(accel, double(state.range(0)));
  radiosity::Solution s;
  for (auto _ : state) {
    const radiosity::FormFactorMatrix f = radiosity::computeFormFactors(accel, patches.elements, denseOptions(), 0);
    radiosity::SolverOptions so;
    so.tolerance = 1e-4;
    so.maxIterations = 100000;
    s = solve(patches.elements, f, so);
    benchmark::DoNotOptimize(s.radiosity.data());
  }
  state.counters["elements"] = double(patches.elements.size());
  state.counters["iterations"] = double(s.iterations);
}

void BM_RadiosityGaussSeidel(benchmark::State& state) { denseBench(state, radiosity::solveGaussSeidel); }
void BM_RadiosityProgressive(benchmark::State& state) { denseBench(state, radiosity::solveProgressive); }
// Patch sizes (mm) giving 242, about 1k and about 4k elements (140 mm: 488, 70 mm: 1938).
BENCHMARK(BM_RadiosityGaussSeidel)->Arg(200)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_RadiosityProgressive)->Arg(200)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// The radiosity backend as `glint radiosity` runs it (meshing with grids, form factors, solving to
// tolerance 1e-3, the display mesh), for the growth curve in docs/PERFORMANCE.md: range(0) the
// solver (0 progressive, 1 Gauss-Seidel, 2 hierarchical), range(1) the patch size (mm), range(2)
// for hierarchical 10 x -log10(epsilon) (its leaves grow as epsilon falls), range(3) its depth
// limit; solver 3 is hierarchical too, reported apart: epsilon fixed, the depth limit growing.
void BM_RadiositySolve(benchmark::State& state) {
  Scene scene = cornellBox();
  RadiositySettings& r = scene.render.radiosity;
  r.solver = state.range(0) == 0 ? RadiositySolver::Progressive : state.range(0) == 1 ? RadiositySolver::GaussSeidel : RadiositySolver::Hierarchical;
  r.maxDepth = int(state.range(3));
  r.patchSize = float(state.range(1));
  r.tolerance = 1e-3f;
  r.epsilon = float(std::pow(10.0, -double(state.range(2)) / 10.0));
  RadiositySolution s;
  for (auto _ : state) {
    s = solveRadiosity(scene);
    benchmark::DoNotOptimize(s.radiance.data());
  }
  state.counters["elements"] = double(s.elements);
  state.counters["iterations"] = double(s.iterations);
}
BENCHMARK(BM_RadiositySolve)
    // progressive and Gauss-Seidel: ~1k, ~3k, ~10k elements (the dense matrix: 100k would need 80 GB)
    ->Args({0, 70, 0, 0})->Args({0, 40, 0, 0})->Args({0, 23, 0, 0})
    ->Args({1, 70, 0, 0})->Args({1, 40, 0, 0})->Args({1, 23, 0, 0})
    // hierarchical from 150 mm patches, epsilon falling, at most 6 levels: ~400 to ~100k leaves
    ->Args({2, 150, 26, 6})->Args({2, 150, 28, 6})->Args({2, 150, 32, 6})->Args({2, 150, 36, 6})->Args({2, 150, 40, 6})
    ->Args({2, 150, 44, 6})->Args({2, 150, 46, 6})
    // hierarchical, epsilon 2e-4 (10^-3.7), the depth limit 3 to 8: ~5k to ~120k leaves
    ->Args({3, 150, 37, 3})->Args({3, 150, 37, 4})->Args({3, 150, 37, 5})->Args({3, 150, 37, 6})->Args({3, 150, 37, 7})
    ->Args({3, 150, 37, 8})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace
}  // namespace glint
