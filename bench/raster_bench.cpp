// Google Benchmark for the stages of a frame: the lighting equation per vertex and per fragment,
// clipping, sphere generation, and whole frames of the benchmark scenes.
// Run: build/bench/glint_bench [--benchmark_filter=...]  (from the repository root, for the scenes)
#include <glint/io.h>
#include <glint/lighting.h>
#include <glint/raster.h>
#include <glint/shapes.h>

#include "raster/clip.h"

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
