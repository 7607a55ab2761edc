#include "radiosity/refine.h"

#include "core/parallel.h"
#include "radiosity/direct_light.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

namespace glint::radiosity {

namespace {

double maxChannel(const glm::dvec3& v) { return std::max({v.r, v.g, v.b}); }

// Radiance at each vertex: the area-weighted mean over the elements with it as a corner.
std::vector<glm::dvec3> vertexRadiance(const PatchMesh& mesh, const std::vector<glm::dvec3>& b) {
  std::vector<glm::dvec3> sum(mesh.positions.size(), glm::dvec3(0.0));
  std::vector<double> w(mesh.positions.size(), 0.0);
  for (std::size_t i = 0; i < mesh.elements.size(); ++i) {
    const Element& e = mesh.elements[i];
    for (int k = 0; k < e.vertexCount; ++k) {
      sum[e.vertexIndex[std::size_t(k)]] += e.area * b[i];
      w[e.vertexIndex[std::size_t(k)]] += e.area;
    }
  }
  for (std::size_t v = 0; v < sum.size(); ++v)
    if (w[v] > 0.0) sum[v] /= w[v] * std::numbers::pi;
  return sum;
}

}  // namespace

Refined refineElements(const accel::AccelScene& accel, const PatchMesh& patches, const std::vector<glm::dvec3>& patchRadiosity,
                       const std::vector<WorldLight>& lights, const RefineOptions& options) {
  Refined out;
  out.mesh = patches;
  out.radiosity = patchRadiosity;
  if (!(options.threshold > 0.0) || options.levels <= 0) return out;
  const int threads = resolveThreadCount(options.threads);
  // The brightest reflected radiance: the scale the threshold is relative to.
  double brightest = 0.0, brightestAny = 0.0;
  for (std::size_t i = 0; i < patches.elements.size(); ++i) {
    const double l = maxChannel(patchRadiosity[i]) / std::numbers::pi;
    brightestAny = std::max(brightestAny, l);
    if (maxChannel(patches.elements[i].emission) == 0.0) brightest = std::max(brightest, l);
  }
  if (!(brightest > 0.0)) brightest = brightestAny;
  if (!(brightest > 0.0)) return out;
  const double limit = options.threshold * brightest;

  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
  for (int level = 0; level < options.levels; ++level) {
    const std::vector<glm::dvec3> vr = vertexRadiance(out.mesh, out.radiosity);
    std::vector<std::size_t> split;
    for (std::size_t i = 0; i < out.mesh.elements.size(); ++i) {
      const Element& e = out.mesh.elements[i];
      if (e.vertexCount != 3) continue;
      glm::dvec3 lo(INFINITY), hi(-INFINITY);
      for (int k = 0; k < 3; ++k) {
        lo = glm::min(lo, vr[e.vertexIndex[std::size_t(k)]]);
        hi = glm::max(hi, vr[e.vertexIndex[std::size_t(k)]]);
      }
      if (maxChannel(hi - lo) > limit) split.push_back(i);
    }
    if (split.empty()) break;
    if (options.status)
      options.status("radiosity: refinement " + std::to_string(level + 1) + ": splitting " + std::to_string(split.size()) + " of " +
                     std::to_string(out.mesh.elements.size()) + " elements");
    // The children, in the order of their parents; unsplit elements keep their place.
    PatchMesh next;
    next.positions = out.mesh.positions;
    std::vector<glm::dvec3> nextB;
    std::vector<char> isSplit(out.mesh.elements.size(), 0);
    for (std::size_t i : split) isSplit[i] = 1;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = midpoints.try_emplace({key.first, key.second}, 0u);
      if (inserted) {
        // From the lower index, so both neighbours compute the same point.
        const glm::dvec3 pa(next.positions[key.first]), pb(next.positions[key.second]);
        next.positions.push_back(glm::vec3(0.5 * (pa + pb)));
        it->second = std::uint32_t(next.positions.size() - 1);
      }
      return it->second;
    };
    std::vector<std::size_t> fresh;  // indices in next of the children
    for (std::size_t i = 0; i < out.mesh.elements.size(); ++i) {
      const Element& e = out.mesh.elements[i];
      if (!isSplit[i]) {
        next.elements.push_back(e);
        nextB.push_back(out.radiosity[i]);
        continue;
      }
      const std::uint32_t a = e.vertexIndex[0], b = e.vertexIndex[1], c = e.vertexIndex[2];
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      const std::uint32_t tris[4][3] = {{a, ab, ca}, {ab, b, bc}, {ca, bc, c}, {ab, bc, ca}};
      for (const auto& t : tris) {
        Element child = makeElement({next.positions[t[0]], next.positions[t[1]], next.positions[t[2]]});
        child.vertexIndex = {t[0], t[1], t[2], 0u};
        child.reflectance = e.reflectance;
        child.emission = e.emission;
        child.object = e.object;
        child.normal = e.normal;  // the parent's plane
        fresh.push_back(next.elements.size());
        next.elements.push_back(child);
        nextB.push_back(glm::dvec3(0.0));
      }
    }
    // Each child's radiosity: its own emission and direct light, and what it gathers from the patches.
    std::vector<Element> children;
    for (std::size_t k : fresh) children.push_back(next.elements[k]);
    const std::vector<glm::dvec3> direct = directIrradiance(accel, children, lights, options.lightSamples, threads);
    const std::size_t np = patches.elements.size();
    parallelFor(int(children.size()), threads, [&](int ci, int) {
      const Element& child = children[std::size_t(ci)];
      glm::dvec3 gathered = direct[std::size_t(ci)];
      // Seeds distinct from the patch matrix's: the child's index above every patch index.
      const std::uint32_t id = std::uint32_t(np + fresh[std::size_t(ci)]);
      for (std::size_t j = 0; j < np; ++j) {
        const double f = elementFormFactor(accel, child, patches.elements[j], id, std::uint32_t(j), options.formFactors);
        gathered += f * patchRadiosity[j];
      }
      nextB[fresh[std::size_t(ci)]] = child.exitance() + child.reflectance * gathered;
    });
    out.splits += split.size();
    out.mesh = std::move(next);
    out.radiosity = std::move(nextB);
  }
  return out;
}

}  // namespace glint::radiosity
