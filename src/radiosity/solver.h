// Solving the radiosity equation B_i = E_i + ρ_i Σ_j F_ij B_j (Goral et al. 1984) per RGB channel,
// B and E exitances (W/m², radiance times π).
#pragma once
#include "radiosity/form_factors.h"
#include "radiosity/patches.h"

#include <glm/glm.hpp>

#include <functional>
#include <vector>

namespace glint::radiosity {

struct SolverOptions {
  // Stop when the power still to be distributed (progressive: the unshot power Σ A_i ΔB_i;
  // Gauss-Seidel: the power a sweep changed, Σ A_i |ΔB_i|), summed over channels, falls below
  // tolerance times the emitted power Σ A_i E_i.
  double tolerance = 1e-4;
  int maxIterations = 100000;  // sweeps (Gauss-Seidel) or shots (progressive)
  // Called after each sweep or shot with the iterations so far and the stopping quantity over the
  // emitted power (for progress lines); may be empty.
  std::function<void(int iterations, double remainingFraction)> progress;
};

struct Solution {
  std::vector<glm::dvec3> radiosity;  // B per element (exitance)
  int iterations = 0;
  double remainingFraction = 0.0;  // the stopping quantity over the emitted power, when it stopped
  bool converged = false;
  // Progressive only: the ambient term of Cohen et al. 1988 for the power not yet shot, the
  // unshot exitance spread over the area and multiplied out by the mean interreflection
  // 1 / (1 - ρ_mean). Showing B_i + ρ_i ambient approximates the converged picture before it
  // converges; it is 0 once nothing is left to shoot.
  glm::dvec3 ambient{0.0};
};

// Gauss-Seidel gathering: each sweep updates B_i in place from the latest B_j (Cohen and Greenberg
// 1985, "The Hemi-Cube"; converges since ρ < 1 makes the system diagonally dominant).
Solution solveGaussSeidel(const std::vector<Element>& elements, const FormFactorMatrix& f, const SolverOptions& options);

// Progressive refinement (Cohen, Chen, Wallace and Greenberg 1988, "A Progressive Refinement
// Approach to Fast Radiosity Image Generation"): repeatedly shoot the unshot radiosity ΔB_i of the
// element with the most unshot power A_i ΔB_i, every j receiving ρ_j F_ji ΔB_i with F_ji from
// reciprocity, F_ji = A_i F_ij / A_j.
Solution solveProgressive(const std::vector<Element>& elements, const FormFactorMatrix& f, const SolverOptions& options);

}  // namespace glint::radiosity
