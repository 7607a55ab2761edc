// Form factors: the fraction of the energy leaving a diffuse surface that arrives at another,
// F_ij = (1/A_i) ∫_Ai ∫_Aj cos θ_i cos θ_j / (π r²) V dA_j dA_i (Goral et al. 1984), exactly from a
// point to a polygon and by ray casting between elements.
#pragma once
#include "accel/accel_scene.h"
#include "radiosity/patches.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace glint::radiosity {

// The exact form factor from a differential area at p with unit normal n to a polygon (vertices in
// order, the whole polygon in front of p, nothing in between): Lambert's contour integral,
// F = (1/2π) |Σ_i γ_i n · (a_i × a_{i+1}) / |a_i × a_{i+1}||, a_i the unit directions to the vertices.
double pointToPolygonFormFactor(const glm::dvec3& p, const glm::dvec3& n, const std::vector<glm::dvec3>& polygon);

// How the form factor from a point on element i to element j is estimated.
enum class PointRule {
  // Wallace et al. 1989: the mean of cos θ_x cos θ_y A_j / (π r²) V over points y on j. Unbiased,
  // but its variance has no bound where r → 0 (elements sharing an edge at an angle).
  RayCast,
  // Lambert's exact unoccluded value (j clipped to the point's hemisphere) times the visible share
  // of the same samples' cos θ_x cos θ_y / r² weights: exact when j is fully visible or fully hidden,
  // bounded everywhere, so edges shared at an angle cost no variance.
  LambertTimesVisibility,
};

struct FormFactorOptions {
  int receiverSamples = 64;  // points on element i, rounded to a square m² (a jittered m x m grid)
  int sourceSamples = 16;    // stratified points on element j per point on i
  PointRule rule = PointRule::LambertTimesVisibility;
  // computeFormFactors only: replace A_i F_ij and A_j F_ji by their mean, so the matrix obeys
  // reciprocity exactly (and progressive shooting, which relies on it, solves the same system as
  // gathering).
  bool reciprocal = true;
};

// Whether the segment from `from` to `to` (origins already moved off their surfaces) is free,
// its ends shortened by a relative 1e-4. Hits on the exact spheres of fromObject and toObject are
// passed through: an element of a sphere lies on its tessellation, inside the exact sphere, and a
// convex sphere cannot hide its own front-facing points. kNoHit: the end is on no object.
bool segmentUnblocked(const accel::AccelScene& accel, const glm::vec3& from, const glm::vec3& to, std::uint32_t fromObject,
                      std::uint32_t toObject);

// Lambert's exact unoccluded form factor from a point x with unit normal n to the part of element j
// in front of x's plane; 0 when x is on or behind j's plane. Cheap (no rays): the estimate that
// hierarchical refinement judges links by.
double unoccludedFormFactor(const glm::vec3& x, const glm::vec3& n, const Element& j);

// A point of element e from a point u of the unit square: uniform in area (a triangle by the square
// root map, a quad as its two triangles, each given the share of u.x its area has).
glm::vec3 sampleElement(const Element& e, glm::vec2 u);

// The ray-traced form factor from a point x with unit normal n to element j (Wallace, Elmquist and
// Haines 1989, "A Ray Tracing Algorithm for Progressive Radiosity"): `samples` stratified points y
// on j, each adding cos θ_x cos θ_y A_j / (π r² samples) when the segment x–y is unblocked in
// `accel` (origins moved off both surfaces with offsetRayOrigin). The points come from a generator of `seed`.
// receiverObject: the scene object x lies on, if any (its exact sphere does not hide x's hemisphere).
double pointToElementFormFactor(const accel::AccelScene& accel, const glm::vec3& x, const glm::vec3& n, const Element& j,
                                int samples, std::uint64_t seed, PointRule rule = PointRule::RayCast,
                                std::uint32_t receiverObject = accel::kNoHit);

// F_ij: the point estimate averaged over stratified points on element i (a jittered grid, through
// sampleElement). Deterministic: the samples come from a generator seeded by (i, j) alone.
double elementFormFactor(const accel::AccelScene& accel, const Element& ei, const Element& ej, std::uint32_t i,
                         std::uint32_t j, const FormFactorOptions& options);

// The dense matrix F (row i: F_ij for every j; F_ii = 0 since elements are planar), rows computed in
// parallel on `threads` threads (0: all), then made reciprocal if asked; the result does not depend
// on the thread count.
struct FormFactorMatrix {
  std::size_t size = 0;
  std::vector<double> values;  // row-major, size x size
  double operator()(std::size_t i, std::size_t j) const { return values[i * size + j]; }
};
// progress: called from worker threads with the share of rows done; may be empty.
FormFactorMatrix computeFormFactors(const accel::AccelScene& accel, const std::vector<Element>& elements,
                                    const FormFactorOptions& options, int threads,
                                    const std::function<void(double)>& progress = {});

// Replaces A_i F_ij and A_j F_ji by their mean for every pair of elements with positive areas, so
// that the matrix obeys reciprocity exactly (the `reciprocal` option of both estimators).
void makeReciprocal(FormFactorMatrix& f, const std::vector<Element>& elements);

}  // namespace glint::radiosity
