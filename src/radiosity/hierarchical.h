// Hierarchical radiosity (Hanrahan, Salzman and Aupperle 1991, "A Rapid Hierarchical Radiosity
// Algorithm"): each input patch is the root of a quadtree of triangles, and light is exchanged
// over links between nodes at whatever level the transported power calls for, so the number of
// links grows about linearly with the number of leaves instead of quadratically.
#pragma once
#include "accel/accel_scene.h"
#include "radiosity/patches.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <functional>
#include <vector>

namespace glint::radiosity {

struct HierarchicalOptions {
  // BF refinement, with the form factor's variation as the error estimate F̂ (Lischinski, Smits
  // and Greenberg 1994 bound a link's error by F_max - F_min; HSA's F magnitude overestimates it,
  // and its errors add up over the links of a leaf). Let f(x) be Lambert's exact unoccluded form
  // factor from point x of receiver p to source q, evaluated at the centroids of p's four
  // quarters, and g(y) the same from q's four points to p. A link is split while
  //   max(range f, range g · A_q / A_p) · max_c(ρ_p,c B_q,c) > epsilon · E_max,
  // B_q the source's current exitance, ρ_p the receiver's reflectance (so the product bounds the
  // error of the radiosity the link adds to p) and E_max the largest emitted exitance (any
  // channel) in the scene. The receiver is split when its term is the larger (or on a tie), else
  // the source; the other where one cannot be split. Links with mean f = 0 are dropped.
  double epsilon = 1e-3;
  // A node is split only while its children keep at least this area (0: no limit but maxDepth).
  double minArea = 0.0;
  int maxDepth = 6;  // quadtree levels below each input patch (at most 15)
  // Per link: k = m² receiver points (a jittered m x m grid, m = round(samples^¼)), each with
  // samples / k stratified source points (LambertTimesVisibility), seeded from the two node ids.
  int formFactorSamples = 16;
  // Stop when one iteration changed the leaves' power, Σ A |ΔB| over channels, by less than
  // tolerance times the emitted power Σ A E.
  double tolerance = 1e-4;
  int maxIterations = 100;
  int threads = 0;  // 0: all; the result does not depend on it
  // Called after each iteration with the iterations so far and the change over the emitted power.
  std::function<void(int iterations, double remainingFraction)> progress;
};

struct HierarchicalSolution {
  // The leaves as triangles: vertexIndex into leaves.positions, which begins with the input
  // patches' positions; midpoints are shared between the triangles of one object that split the
  // same edge, so a caller finds T-vertices through shared indices. ρ, emission and object are
  // the input patch's.
  PatchMesh leaves;
  std::vector<glm::dvec3> radiosity;  // B per leaf (exitance)
  std::vector<std::uint32_t> leafPatch;  // per leaf: the input patch it was cut from
  std::size_t links = 0, elements = 0;  // links at the end, tree nodes (roots included)
  int iterations = 0;
  double remainingFraction = 0.0;  // the last iteration's change over the emitted power
  bool converged = false;
};

// Solves the radiosity equation over the patches (triangles from meshPatches). Jacobi iterations
// of gather, push-pull and re-refinement with the new radiosities. Deterministic: node ids come
// from each node's place in its tree, and the result is the same for any thread count. Throws
// glint::Error for a patch that is not a triangle or options out of range.
HierarchicalSolution solveHierarchical(const accel::AccelScene& accel, const PatchMesh& patches,
                                       const HierarchicalOptions& options);

}  // namespace glint::radiosity
