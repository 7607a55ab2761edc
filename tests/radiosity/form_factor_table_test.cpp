// The table of docs/radiosity-form-factors.md: the ray-cast matrix (computeFormFactors) and the
// hemicube matrix (computeHemicubeFormFactors) of the same elements, each surface's form factor
// against the closed form, and the time of the whole matrix. Disabled (it takes minutes); run with
//   ./build/tests/glint_tests --gtest_filter='FormFactorTable*' --gtest_also_run_disabled_tests
#include "radiosity/form_factors.h"
#include "radiosity/hemicube.h"
#include "radiosity/radiosity_scenes.h"

#include "accel/accel_scene.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace glint {
namespace {

// (1/A_I) Σ_{i on I} A_i Σ_{j on J} F_ij from a matrix.
double surfaceFromMatrix(const radiosity::FormFactorMatrix& f, const std::vector<radiosity::Element>& elements,
                         std::uint32_t objectI, std::uint32_t objectJ) {
  double sum = 0.0, area = 0.0;
  for (std::size_t i = 0; i < f.size; ++i) {
    if (elements[i].object != objectI) continue;
    area += elements[i].area;
    for (std::size_t j = 0; j < f.size; ++j)
      if (elements[j].object == objectJ) sum += elements[i].area * f(i, j);
  }
  return sum / area;
}

// The unit squares at 1 with a 1 x 2 blocker in the plane z = 0.5 over x < 0.5: a segment between
// the squares crosses that plane at its midpoint, inside [0, 1]², so it is blocked when the
// midpoint has x < 0.5; by the symmetry x -> 1 - x, exactly half of the exchange. The blocker
// faces down, so the hemicube of the lower square sees its front, that of the upper one its back.
testing::Pair halfBlocked() {
  testing::Pair p = testing::parallelPair(1, 1, 1);
  p.scene.objects.push_back(testing::quadObject({-0.5f, -0.5f, 0.5f}, {0, 2, 0}, {1, 0, 0}));
  p.exact *= 0.5;
  p.surface2.clear();  // not wholly visible: no centroid rule
  return p;
}

TEST(FormFactorTable, DISABLED_RayVersusHemicube) {
  const struct {
    testing::Pair pair;
    double patchSize;
    const char* name;
  } cases[] = {{testing::parallelPair(1, 1, 1), 0.25, "parallel 1x1 at 1"},
               {testing::parallelPair(2, 1, 0.5), 0.25, "parallel 2x1 at 0.5"},
               {testing::perpendicularPair(1, 1, 1), 0.25, "perpendicular 1,1,1"},
               {testing::discPair(), 0.5, "discs 1, 0.5 at 1"},
               {halfBlocked(), 0.25, "1x1 at 1, half blocked"}};
  struct Method {
    std::string name;
    std::function<radiosity::FormFactorMatrix(const accel::AccelScene&, const radiosity::PatchMesh&)> run;
  };
  std::vector<Method> methods;
  for (const auto& [receivers, sources] : {std::pair{16, 4}, std::pair{64, 16}, std::pair{256, 16}})
    methods.push_back({"ray " + std::to_string(receivers) + "x" + std::to_string(sources) + (receivers == 64 ? " (default)" : ""),
                       [receivers, sources](const accel::AccelScene& accel, const radiosity::PatchMesh& mesh) {
                         radiosity::FormFactorOptions options;
                         options.receiverSamples = receivers;
                         options.sourceSamples = sources;
                         return radiosity::computeFormFactors(accel, mesh.elements, options, 0);
                       }});
  for (int n : {32, 64, 128, 256})
    methods.push_back({"hemicube " + std::to_string(n), [n](const accel::AccelScene& accel, const radiosity::PatchMesh& mesh) {
                         return radiosity::computeHemicubeFormFactors(accel, mesh, {n, true}, 0);
                       }});
  std::printf("| method |");
  for (const auto& c : cases) {
    const accel::AccelScene accel(c.pair.scene);
    std::printf(" %s (%zu elements): error, time |", c.name, radiosity::meshPatches(accel, c.patchSize).elements.size());
  }
  std::printf("\n");
  // The limit of the hemicube on these elements: the exact point form factor from each centroid
  // (Lambert), area-weighted, made reciprocal as the matrices are: the mean of
  // F_12 and A_2 F_21 / A_1 so estimated.
  std::printf("| centroid rule (reciprocal) |");
  for (const auto& c : cases) {
    if (c.pair.surface2.empty()) {
      std::printf(" n/a |");
      continue;
    }
    const accel::AccelScene accel(c.pair.scene);
    const radiosity::PatchMesh mesh = radiosity::meshPatches(accel, c.patchSize);
    std::vector<glm::dvec3> surface1;  // object 0's polygon, from its mesh (a quad or the fan's rim)
    const Mesh& m0 = *c.pair.scene.objects[0].mesh;
    for (std::size_t v = m0.positions.size() == 4 ? 0 : 1; v < m0.positions.size(); ++v) surface1.push_back(glm::dvec3(m0.positions[v]));
    double f12 = 0.0, a1 = 0.0, f21 = 0.0, a2 = 0.0;
    for (const radiosity::Element& e : mesh.elements) {
      const glm::dvec3 p(e.centroid), n(e.normal);
      if (e.object == 0) {
        f12 += e.area * radiosity::pointToPolygonFormFactor(p, n, c.pair.surface2);
        a1 += e.area;
      } else {
        f21 += e.area * radiosity::pointToPolygonFormFactor(p, n, surface1);
        a2 += e.area;
      }
    }
    std::printf(" %+.3f%% |", 100 * (0.5 * (f12 + f21) / a1 / c.pair.exact - 1));
  }
  std::printf("\n");
  for (const Method& m : methods) {
    std::printf("| %s |", m.name.c_str());
    for (const auto& c : cases) {
      const accel::AccelScene accel(c.pair.scene);
      const radiosity::PatchMesh mesh = radiosity::meshPatches(accel, c.patchSize);
      const auto start = std::chrono::steady_clock::now();
      const radiosity::FormFactorMatrix f = m.run(accel, mesh);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double f12 = surfaceFromMatrix(f, mesh.elements, 0, 1);
      std::printf(" %+.3f%%, %.2f s |", 100 * (f12 / c.pair.exact - 1), seconds);
      std::fflush(stdout);
    }
    std::printf("\n");
  }
}

}  // namespace
}  // namespace glint
