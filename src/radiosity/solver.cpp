#include "radiosity/solver.h"

#include <glint/error.h>

#include <cmath>

namespace glint::radiosity {

namespace {

double channelSum(const glm::dvec3& v) { return v.r + v.g + v.b; }

double emittedPower(const std::vector<Element>& elements) {
  double p = 0.0;
  for (const Element& e : elements) p += e.area * channelSum(e.exitance());
  return p;
}

void check(const std::vector<Element>& elements, const FormFactorMatrix& f, const SolverOptions& options) {
  if (f.size != elements.size() || f.values.size() != f.size * f.size)
    throw Error("", "", "radiosity: the form factor matrix does not match the elements");
  if (!(options.tolerance > 0.0)) throw Error("", "", "radiosity: the tolerance must be positive");
}

}  // namespace

Solution solveGaussSeidel(const std::vector<Element>& elements, const FormFactorMatrix& f, const SolverOptions& options) {
  check(elements, f, options);
  const std::size_t n = elements.size();
  Solution s;
  s.radiosity.resize(n);
  for (std::size_t i = 0; i < n; ++i) s.radiosity[i] = elements[i].exitance();
  const double emitted = emittedPower(elements);
  if (!(emitted > 0.0)) {  // nothing emits: B = 0 is the solution
    s.converged = true;
    return s;
  }
  while (s.iterations < options.maxIterations) {
    double changed = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      glm::dvec3 gathered(0.0);
      for (std::size_t j = 0; j < n; ++j) gathered += f(i, j) * s.radiosity[j];
      const glm::dvec3 b = elements[i].exitance() + elements[i].reflectance * gathered;
      changed += elements[i].area * channelSum(glm::abs(b - s.radiosity[i]));
      s.radiosity[i] = b;
    }
    ++s.iterations;
    s.remainingFraction = changed / emitted;
    if (options.progress) options.progress(s.iterations, s.remainingFraction);
    if (s.remainingFraction < options.tolerance) {
      s.converged = true;
      break;
    }
  }
  return s;
}

Solution solveProgressive(const std::vector<Element>& elements, const FormFactorMatrix& f, const SolverOptions& options) {
  check(elements, f, options);
  const std::size_t n = elements.size();
  Solution s;
  s.radiosity.resize(n);
  std::vector<glm::dvec3> unshot(n);
  double unshotPower = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s.radiosity[i] = unshot[i] = elements[i].exitance();
    unshotPower += elements[i].area * channelSum(unshot[i]);
  }
  const double emitted = emittedPower(elements);
  if (!(emitted > 0.0)) {
    s.converged = true;
    return s;
  }
  while (true) {
    s.remainingFraction = unshotPower / emitted;
    if (s.remainingFraction < options.tolerance) {
      s.converged = true;
      break;
    }
    if (s.iterations >= options.maxIterations) break;
    // The shooter: the most unshot power (ties to the lowest index, so the order is fixed).
    std::size_t shooter = 0;
    double most = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double power = elements[i].area * channelSum(unshot[i]);
      if (power > most) most = power, shooter = i;
    }
    const glm::dvec3 shot = unshot[shooter];
    unshot[shooter] = glm::dvec3(0.0);
    const double ai = elements[shooter].area;
    for (std::size_t j = 0; j < n; ++j) {
      if (!(elements[j].area > 0.0)) continue;
      const double fji = ai * f(shooter, j) / elements[j].area;  // reciprocity
      const glm::dvec3 received = elements[j].reflectance * fji * shot;
      unshot[j] += received;
      s.radiosity[j] += received;
    }
    ++s.iterations;
    // Summed afresh, not updated incrementally, so rounding never drifts the stopping test.
    unshotPower = 0.0;
    for (std::size_t i = 0; i < n; ++i) unshotPower += elements[i].area * channelSum(unshot[i]);
    if (options.progress) options.progress(s.iterations, unshotPower / emitted);
  }
  // The ambient correction for what is left unshot.
  double area = 0.0;
  glm::dvec3 unshotSum(0.0), rhoSum(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    area += elements[i].area;
    unshotSum += elements[i].area * unshot[i];
    rhoSum += elements[i].area * elements[i].reflectance;
  }
  if (area > 0.0) {
    const glm::dvec3 rhoMean = rhoSum / area;
    s.ambient = (unshotSum / area) / glm::max(glm::dvec3(1.0) - rhoMean, glm::dvec3(1e-6));
  }
  return s;
}

}  // namespace glint::radiosity
