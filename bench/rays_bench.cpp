// Rays per second of the `trace` backend on a ~100k-triangle scene (bench/scenes/rays.json: camera
// rays plus one shadow ray per light and hit), against the ceiling: the same kinds of rays through
// bare Embree calls on the same Embree scene, one ray at a time (rtcIntersect1, rtcOccluded1) and
// as 8-wide packets (rtcIntersect8, rtcOccluded8).
// Run: build/bench/glint_bench --benchmark_filter=Rays  (from the repository root, for the scene)
#include <glint/io.h>
#include <glint/trace.h>

#include "accel/accel_scene.h"
#include "core/parallel.h"
#include "trace/camera_rays.h"

#include <embree3/rtcore.h>

#include <benchmark/benchmark.h>

#include <atomic>
#include <filesystem>

namespace glint {
namespace {

const Scene& raysScene() {
  static const Scene scene = [] {
    Scene s = loadScene(std::filesystem::path(GLINT_SOURCE_DIR) / "bench" / "scenes" / "rays.json");
    s.render.trace.samples = 1;
    return s;
  }();
  return scene;
}

int benchThreads(const benchmark::State& state) { return int(state.range(0)); }

RenderOptions benchOptions(const benchmark::State& state) {
  RenderOptions o;
  o.threads = benchThreads(state);
  return o;
}

void BM_RaysTrace(benchmark::State& state) {
  TraceRenderer renderer(raysScene(), benchOptions(state));
  Film film;
  std::uint64_t rays = 0;
  for (auto _ : state) {
    renderer.render(film);
    rays += renderer.rayCounts().total();
  }
  state.SetItemsProcessed(std::int64_t(rays));
  state.counters["rays_per_frame"] = double(renderer.rayCounts().total());
}
BENCHMARK(BM_RaysTrace)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// World-space positions of the scene's lights (all positional in rays.json).
std::vector<glm::vec3> lightPositions(const Scene& s) {
  std::vector<glm::vec3> out;
  for (const Light& l : s.lights) out.push_back(glm::vec3(l.position));
  return out;
}

// The bare loop: for each pixel a camera ray; at a hit, one occlusion ray to every light.
void BM_RaysEmbree1(benchmark::State& state) {
  const Scene& s = raysScene();
  accel::AccelScene accel(s);
  const trace::CameraRays camera(sceneView(s));
  const std::vector<glm::vec3> lights = lightPositions(s);
  auto* scene = static_cast<RTCScene>(accel.embreeScene());
  const int w = s.image.width, h = s.image.height, threads = benchThreads(state);
  std::uint64_t rays = 0;
  for (auto _ : state) {
    std::atomic<std::uint64_t> frameRays{0};
    parallelFor(h, threads, [&](int y, int) {
      std::uint64_t n = 0;
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      for (int x = 0; x < w; ++x) {
        const accel::Ray r = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
        RTCRayHit rh{};
        rh.ray = {r.origin.x, r.origin.y, r.origin.z, r.tnear, r.direction.x, r.direction.y, r.direction.z, 0.0f, r.tfar,
                  0xFFFFFFFFu, 0, 0};
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &ctx, &rh);
        ++n;
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
        const glm::vec3 p = r.origin + rh.ray.tfar * r.direction;
        const glm::vec3 ng = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
        for (const glm::vec3& l : lights) {
          const glm::vec3 o = accel::offsetRayOrigin(p, glm::dot(ng, l - p) > 0.0f ? ng : -ng);
          const glm::vec3 d = l - o;
          RTCRay sr{o.x, o.y, o.z, 0.0f, d.x, d.y, d.z, 0.0f, 1.0f - 1e-5f, 0xFFFFFFFFu, 0, 0};
          rtcOccluded1(scene, &ctx, &sr);
          benchmark::DoNotOptimize(sr.tfar);
          ++n;
        }
      }
      frameRays += n;
    });
    rays += frameRays;
  }
  state.SetItemsProcessed(std::int64_t(rays));
}
BENCHMARK(BM_RaysEmbree1)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same rays as 8-wide packets: 8 neighbouring pixels of a row, then their shadow rays per light.
void BM_RaysEmbree8(benchmark::State& state) {
  const Scene& s = raysScene();
  accel::AccelScene accel(s);
  const trace::CameraRays camera(sceneView(s));
  const std::vector<glm::vec3> lights = lightPositions(s);
  auto* scene = static_cast<RTCScene>(accel.embreeScene());
  const int w = s.image.width, h = s.image.height, threads = benchThreads(state);
  std::uint64_t rays = 0;
  for (auto _ : state) {
    std::atomic<std::uint64_t> frameRays{0};
    parallelFor(h, threads, [&](int y, int) {
      std::uint64_t n = 0;
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      alignas(32) int valid[8];
      alignas(32) RTCRayHit8 rh;
      alignas(32) RTCRay8 sr;
      for (int x0 = 0; x0 < w; x0 += 8) {
        glm::vec3 org[8], dir[8];
        for (int i = 0; i < 8; ++i) {
          valid[i] = x0 + i < w ? -1 : 0;
          const accel::Ray r = camera.ray(float(std::min(x0 + i, w - 1)) + 0.5f, float(y) + 0.5f);
          org[i] = r.origin;
          dir[i] = r.direction;
          rh.ray.org_x[i] = r.origin.x;
          rh.ray.org_y[i] = r.origin.y;
          rh.ray.org_z[i] = r.origin.z;
          rh.ray.dir_x[i] = r.direction.x;
          rh.ray.dir_y[i] = r.direction.y;
          rh.ray.dir_z[i] = r.direction.z;
          rh.ray.tnear[i] = r.tnear;
          rh.ray.tfar[i] = r.tfar;
          rh.ray.time[i] = 0.0f;
          rh.ray.mask[i] = 0xFFFFFFFFu;
          rh.ray.id[i] = 0;
          rh.ray.flags[i] = 0;
          rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
          n += valid[i] ? 1 : 0;
        }
        rtcIntersect8(valid, scene, &ctx, &rh);
        for (const glm::vec3& l : lights) {
          int svalid[8];
          for (int i = 0; i < 8; ++i) {
            svalid[i] = valid[i] && rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID ? -1 : 0;
            if (!svalid[i]) continue;
            const glm::vec3 p = org[i] + rh.ray.tfar[i] * dir[i];
            const glm::vec3 ng = glm::normalize(glm::vec3(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]));
            const glm::vec3 o = accel::offsetRayOrigin(p, glm::dot(ng, l - p) > 0.0f ? ng : -ng);
            const glm::vec3 d = l - o;
            sr.org_x[i] = o.x;
            sr.org_y[i] = o.y;
            sr.org_z[i] = o.z;
            sr.dir_x[i] = d.x;
            sr.dir_y[i] = d.y;
            sr.dir_z[i] = d.z;
            sr.tnear[i] = 0.0f;
            sr.tfar[i] = 1.0f - 1e-5f;
            sr.time[i] = 0.0f;
            sr.mask[i] = 0xFFFFFFFFu;
            sr.id[i] = 0;
            sr.flags[i] = 0;
            ++n;
          }
          rtcOccluded8(svalid, scene, &ctx, &sr);
          benchmark::DoNotOptimize(sr.tfar[0]);
        }
      }
      frameRays += n;
    });
    rays += frameRays;
  }
  state.SetItemsProcessed(std::int64_t(rays));
}
BENCHMARK(BM_RaysEmbree8)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace glint
