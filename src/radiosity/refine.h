// Adaptive subdivision of elements where the solution changes quickly (Cohen, Greenberg, Immel
// and Brock 1986, "An Efficient Radiosity Approach for Realistic Image Synthesis"): the patches'
// solution stands, and the elements that are split gather from it at their own resolution.
#pragma once
#include "accel/accel_scene.h"
#include "radiosity/form_factors.h"
#include "radiosity/patches.h"
#include "shading/world_lights.h"

#include <glm/glm.hpp>

#include <functional>
#include <string>
#include <vector>

namespace glint::radiosity {

struct RefineOptions {
  double threshold = 0.0;  // split when the radiance across an element varies by more than threshold x the brightest reflected radiance
  int levels = 3;          // at most this many splits of a patch
  FormFactorOptions formFactors;  // element-to-patch form factors
  int lightSamples = 16;   // direct light per new element
  int threads = 0;
  std::function<void(const std::string&)> status;
};

// The elements after refinement and their radiosities. `patches` are the patches with their own
// emission only (not the direct light the solver was given as emission), `patchRadiosity` their
// solution (exitance B, the reflected direct light included). A child is a parent triangle
// cut in four at its edge midpoints (shared between neighbours through one midpoint per edge),
// whose B = π L_e + ρ (Irr_direct + Σ_j F_cj B_j) over the patches j, its direct irradiance its
// own (so shadow edges sharpen as elements shrink).
struct Refined {
  PatchMesh mesh;
  std::vector<glm::dvec3> radiosity;
  std::size_t splits = 0;
};
Refined refineElements(const accel::AccelScene& accel, const PatchMesh& patches, const std::vector<glm::dvec3>& patchRadiosity,
                       const std::vector<WorldLight>& lights, const RefineOptions& options);

}  // namespace glint::radiosity
