// The radiosity pipeline (docs/scene-format.md#radiosity): mesh the surfaces into patches, add
// the delta lights' direct light, compute form factors (ray or hemicube), solve (progressive,
// Gauss-Seidel or hierarchical), refine where the solution changes quickly, and average the
// element radiosities to vertices for display.
#include <glint/radiosity.h>

#include <glint/error.h>

#include "accel/accel_scene.h"
#include "core/parallel.h"
#include "core/text.h"
#include "radiosity/direct_light.h"
#include "radiosity/display.h"
#include "radiosity/form_factors.h"
#include "radiosity/hemicube.h"
#include "radiosity/hierarchical.h"
#include "radiosity/patches.h"
#include "radiosity/refine.h"
#include "radiosity/solver.h"
#include "shading/world_lights.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <mutex>
#include <numbers>

namespace glint {

namespace {

using Clock = std::chrono::steady_clock;

// Dense solvers hold n² doubles: past this many elements the matrix needs more than 8 GiB.
constexpr std::size_t kMaxDenseElements = 32768;
constexpr std::size_t kMaxElements = std::size_t(1) << 24;
// The hierarchical solver links every pair of patches before it refines: k² links to start with.
constexpr std::size_t kMaxHierarchicalPatches = 8192;

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

std::string percent(double fraction) { return fmtShort(100.0 * fraction) + "%"; }

radiosity::FormFactorOptions formFactorOptions(const RadiositySettings& r) {
  radiosity::FormFactorOptions o;
  // samples rays per element pair: a square grid of receiver points times points on the source.
  const int receivers = std::max(1, int(std::lround(std::sqrt(double(r.samples)))));
  o.receiverSamples = receivers;
  o.sourceSamples = std::max(1, r.samples / receivers);
  o.rule = radiosity::PointRule::LambertTimesVisibility;
  o.reciprocal = true;
  return o;
}

// Prints progress lines at most once a second (forced lines always); callable from workers.
struct Throttle {
  explicit Throttle(const RenderOptions& o) : options(o) {}
  const RenderOptions& options;
  Clock::time_point last = Clock::now();
  std::mutex mutex;
  void operator()(const std::string& line, bool force = false) {
    if (!options.status) return;
    std::lock_guard<std::mutex> lock(mutex);
    if (!force && seconds(last) < 1.0) return;
    last = Clock::now();
    options.status(line);
  }
  // A progress callback for a stage that reports the share done.
  std::function<void(double)> stage(const std::string& name) {
    if (!options.status) return {};
    return [this, name](double f) { (*this)("radiosity: " + name + " " + std::to_string(int(100.0 * f)) + "%"); };
  }
};

}  // namespace

RadiositySolution solveRadiosity(const Scene& scene, const RenderOptions& options) {
  const RadiositySettings& settings = scene.render.radiosity;
  const int threads = resolveThreadCount(options.threads ? options.threads : scene.render.raster.threads);
  Throttle say(options);
  const Clock::time_point start = Clock::now();
  const accel::AccelScene accel(scene);

  double patchSize = settings.patchSize;
  if (!(patchSize > 0.0)) {
    const glm::vec3 extent = accel.boundsMax() - accel.boundsMin();
    patchSize = double(std::max({extent.x, extent.y, extent.z})) / 16.0;
    if (!(patchSize > 0.0)) patchSize = 1.0;
  }
  const std::uint64_t count = radiosity::countPatches(accel, patchSize, true);
  const bool dense = settings.solver != RadiositySolver::Hierarchical;
  if (count == 0) throw Error("", "render/radiosity", "the scene has no surfaces to solve radiosity on");
  if (count > kMaxElements)
    throw Error("", "render/radiosity/patch_size", fmtShort(patchSize) + " cuts the scene into " + std::to_string(count) +
                                                       " patches, more than " + std::to_string(kMaxElements) + ": use a larger patch_size");
  if (!dense && count > kMaxHierarchicalPatches)
    throw Error("", "render/radiosity/patch_size",
                fmtShort(patchSize) + " gives " + std::to_string(count) + " patches (every triangle is at least one; this scene has " +
                    std::to_string(scene.triangleCount()) + "); the hierarchical solver links every pair of patches first, so it takes at most " +
                    std::to_string(kMaxHierarchicalPatches) + ": use a larger patch_size or coarser models");
  if (dense && count > kMaxDenseElements)
    throw Error("", "render/radiosity/patch_size",
                fmtShort(patchSize) + " cuts the scene into " + std::to_string(count) + " patches; the " + nameOf(settings.solver) +
                    " solver's dense form-factor matrix holds at most " + std::to_string(kMaxDenseElements) + " (n² values): use a larger patch_size" +
                    (count <= kMaxHierarchicalPatches ? " or \"solver\": \"hierarchical\"" : std::string(" or coarser models (every triangle is at least one patch)")));
  radiosity::PatchMesh patches = radiosity::meshPatches(accel, patchSize, true);

  // Delta lights: their direct light, reflected, is emitted exitance the solver bounces on.
  const std::vector<WorldLight> lights = worldLights(scene, scene.camera.eyeFromWorld(), "radiosity");
  const std::vector<glm::dvec3> direct = radiosity::directIrradiance(accel, patches.elements, lights, settings.lightSamples, threads);
  radiosity::PatchMesh lit = patches;
  for (std::size_t i = 0; i < lit.elements.size(); ++i)
    lit.elements[i].emission += lit.elements[i].reflectance * direct[i] / std::numbers::pi;
  say("radiosity: " + std::to_string(patches.elements.size()) + " patches (patch size " + fmtShort(patchSize) + "), " +
          std::to_string(lights.size()) + " delta lights",
      true);

  RadiositySolution out;
  radiosity::PatchMesh finalMesh;
  std::vector<glm::dvec3> finalB;
  std::string method;
  if (settings.solver == RadiositySolver::Hierarchical) {
    radiosity::HierarchicalOptions ho;
    ho.epsilon = settings.epsilon;
    ho.maxDepth = settings.maxDepth;
    ho.formFactorSamples = settings.samples;
    ho.tolerance = settings.tolerance;
    ho.maxIterations = std::min(settings.maxIterations, 10000);
    ho.threads = threads;
    ho.progress = [&](int iterations, double remaining) {
      say("radiosity: hierarchical iteration " + std::to_string(iterations) + ", the power changed by " + percent(remaining) +
          " of the emitted");
    };
    radiosity::HierarchicalSolution h = radiosity::solveHierarchical(accel, lit, ho);
    // The leaves inherit their patch's direct light; each takes its own instead (sharper shadows
    // of delta lights), its change reflected once but not bounced further.
    if (!lights.empty()) {
      const std::vector<glm::dvec3> leafDirect = radiosity::directIrradiance(accel, h.leaves.elements, lights, settings.lightSamples, threads);
      for (std::size_t k = 0; k < h.leaves.elements.size(); ++k) {
        radiosity::Element& e = h.leaves.elements[k];
        const std::uint32_t patch = h.leafPatch[k];
        h.radiosity[k] = glm::max(glm::dvec3(0.0), h.radiosity[k] + e.reflectance * (leafDirect[k] - direct[patch]));
        e.emission = patches.elements[patch].emission;
      }
    }
    out.iterations = h.iterations;
    out.remainingFraction = h.remainingFraction;
    out.converged = h.converged;
    say("radiosity: hierarchical: " + std::to_string(h.leaves.elements.size()) + " leaves, " + std::to_string(h.links) + " links", true);
    if (settings.formFactors == FormFactorMethod::Hemicube)
      say("radiosity: the hierarchical solver estimates its links by rays; form_factors \"hemicube\" is for the dense solvers", true);
    method = "hierarchical, ray form factors";
    finalMesh = std::move(h.leaves);
    finalB = std::move(h.radiosity);
  } else {
    const Clock::time_point ffStart = Clock::now();
    radiosity::FormFactorMatrix f;
    if (settings.formFactors == FormFactorMethod::Hemicube) {
      radiosity::HemicubeOptions hc;
      hc.resolution = settings.hemicubeResolution;
      f = radiosity::computeHemicubeFormFactors(accel, lit, hc, threads, say.stage("hemicube form factors"));
    } else {
      f = radiosity::computeFormFactors(accel, lit.elements, formFactorOptions(settings), threads, say.stage("form factors"));
    }
    say("radiosity: form factors (" + std::string(nameOf(settings.formFactors)) + ") in " + fmtShort(seconds(ffStart)) + " s", true);
    radiosity::SolverOptions so;
    so.tolerance = settings.tolerance;
    so.maxIterations = settings.maxIterations;
    const char* what = settings.solver == RadiositySolver::Progressive ? "shot" : "sweep";
    so.progress = [&](int iterations, double remaining) {
      say("radiosity: " + std::string(what) + " " + std::to_string(iterations) + ", unshot " + percent(remaining) + " of the emitted power");
    };
    radiosity::Solution s = settings.solver == RadiositySolver::Progressive ? radiosity::solveProgressive(lit.elements, f, so)
                                                                             : radiosity::solveGaussSeidel(lit.elements, f, so);
    out.iterations = s.iterations;
    out.remainingFraction = s.remainingFraction;
    out.converged = s.converged;
    if (!s.converged) {
      // Stopped early: the ambient term stands in for the light not yet shot (zero for Gauss-Seidel).
      for (std::size_t i = 0; i < s.radiosity.size(); ++i) s.radiosity[i] += lit.elements[i].reflectance * s.ambient;
    }
    method = std::string(nameOf(settings.solver)) + ", " + nameOf(settings.formFactors) + " form factors";
    radiosity::RefineOptions ro;
    ro.threshold = settings.refine;
    ro.levels = settings.refineLevels;
    ro.formFactors = formFactorOptions(settings);
    ro.lightSamples = settings.lightSamples;
    ro.threads = threads;
    ro.status = [&](const std::string& line) { say(line, true); };
    radiosity::Refined r = radiosity::refineElements(accel, patches, s.radiosity, lights, ro);
    finalMesh = std::move(r.mesh);
    finalB = std::move(r.radiosity);
  }
  out = [&] {
    RadiositySolution d = radiosity::displaySolution(finalMesh, finalB);
    d.iterations = out.iterations;
    d.remainingFraction = out.remainingFraction;
    d.converged = out.converged;
    return d;
  }();
  out.method = method + ", " + std::to_string(out.elements) + " elements";
  say("radiosity: " + out.method + ", " + std::to_string(out.iterations) + " iterations, " + percent(out.remainingFraction) +
          " of the emitted power left" + (out.converged ? "" : " (not converged: max_iterations)") + ", " + fmtShort(seconds(start)) + " s",
      true);
  return out;
}

}  // namespace glint
