// Scenes of the closed-form configurations (form-factors.md) for the radiosity tests.
#pragma once
#include "radiosity/form_factors.h"
#include "radiosity/patches.h"
#include "radiosity/solver.h"

#include <glint/scene.h>

#include <glm/glm.hpp>

#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

namespace glint::testing {

// A parallelogram p0, p0 + e1, p0 + e1 + e2, p0 + e2 as two triangles facing e1 × e2.
inline Object quadObject(glm::vec3 p0, glm::vec3 e1, glm::vec3 e2, const Material& material = {}) {
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {p0, p0 + e1, p0 + e1 + e2, p0 + e2};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  Object o;
  o.name = "quad";
  o.mesh = mesh;
  o.material = material;
  return o;
}

// The unit cube's six faces as quads facing inward, each of `material`: a closed enclosure.
inline Scene insideOfABox(const Material& material) {
  Scene s;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      glm::vec3 p0(0.0f), e1(0.0f), e2(0.0f), inward(0.0f);
      p0[axis] = float(side);
      e1[(axis + 1) % 3] = 1.0f;
      e2[(axis + 2) % 3] = 1.0f;
      inward[axis] = side == 0 ? 1.0f : -1.0f;
      if (glm::dot(glm::cross(e1, e2), inward) < 0.0f) std::swap(e1, e2);
      s.objects.push_back(quadObject(p0, e1, e2, material));
    }
  return s;
}

// The box's material in the enclosure tests: E/(1 - rho) per channel is known.
inline Material boxMaterial() {
  Material m;
  m.diffuse = {0.3f, 0.5f, 0.6f, 1.0f};
  m.emission = {0.5f, 1.0f, 2.0f, 1.0f};  // radiance; exitance π times
  return m;
}

// Solver options by name (no progress callback).
inline radiosity::SolverOptions stopAt(double tolerance, int maxIterations) {
  radiosity::SolverOptions o;
  o.tolerance = tolerance;
  o.maxIterations = maxIterations;
  return o;
}


// The regular k-gon inscribed in the circle of radius r around c in the plane z = c.z, its
// vertices counter-clockwise seen from +z.
inline std::vector<glm::dvec3> regularPolygon(glm::dvec3 c, double r, int k) {
  std::vector<glm::dvec3> v;
  for (int i = 0; i < k; ++i) {
    const double phi = 2.0 * std::numbers::pi * double(i) / double(k);
    v.push_back(c + r * glm::dvec3(std::cos(phi), std::sin(phi), 0.0));
  }
  return v;
}

// That polygon as a triangle fan around its centre, facing +z (up) or -z.
inline Object polygonObject(glm::dvec3 c, double r, int k, bool up) {
  const std::vector<glm::dvec3> v = regularPolygon(c, r, k);
  auto mesh = std::make_shared<Mesh>();
  mesh->positions.push_back(glm::vec3(c));
  for (const glm::dvec3& p : v) mesh->positions.push_back(glm::vec3(p));
  for (int i = 0; i < k; ++i) {
    const std::uint32_t a = std::uint32_t(1 + i), b = std::uint32_t(1 + (i + 1) % k);
    if (up) mesh->indices.insert(mesh->indices.end(), {0u, a, b});
    else mesh->indices.insert(mesh->indices.end(), {0u, b, a});
  }
  Object o;
  o.name = "polygon";
  o.mesh = mesh;
  return o;
}

// ---- The closed forms (form-factors.md) ----

// Differential area to a parallel a × b rectangle at height c, the point under a corner
// (Howell's catalogue, configuration B-3).
inline double cornerRectangle(double a, double b, double c) {
  const double x = a / c, y = b / c;
  return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
          y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
         (2 * std::numbers::pi);
}

// The parallel, opposed rectangles of form-factors.md.
inline double parallelRectangles(double a, double b, double c) {
  const double x = a / c, y = b / c;
  return 2 / (std::numbers::pi * x * y) *
         (std::log(std::sqrt((1 + x * x) * (1 + y * y) / (1 + x * x + y * y))) +
          x * std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y)) +
          y * std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) - x * std::atan(x) - y * std::atan(y));
}

// The perpendicular rectangles sharing an edge of form-factors.md.
inline double perpendicularRectangles(double l, double w1, double w2) {
  const double w = w1 / l, h = w2 / l, s = h * h + w * w;
  const double logTerm = std::log((1 + w * w) * (1 + h * h) / (1 + s) *
                                  std::pow(w * w * (1 + s) / ((1 + w * w) * s), w * w) *
                                  std::pow(h * h * (1 + s) / ((1 + h * h) * s), h * h));
  return (w * std::atan(1 / w) + h * std::atan(1 / h) - std::sqrt(s) * std::atan(1 / std::sqrt(s)) + 0.25 * logTerm) /
         (std::numbers::pi * w);
}

inline double coaxialDiscs(double r1, double r2, double h) {
  const double R1 = r1 / h, R2 = r2 / h, x = 1 + (1 + R2 * R2) / (R1 * R1);
  return 0.5 * (x - std::sqrt(x * x - 4 * (R2 / R1) * (R2 / R1)));
}

// ---- The closed-form configurations as two-object scenes: object 0 is surface 1 ----

struct Pair {
  Scene scene;
  double exact = 0.0;
  const char* name = "";
  std::vector<glm::dvec3> surface2;  // object 1 as one polygon (for Lambert's formula)
};

inline Pair parallelPair(double a, double b, double c) {
  Pair p;
  p.scene.objects.push_back(quadObject({0, 0, 0}, {a, 0, 0}, {0, b, 0}));            // facing +z
  p.scene.objects.push_back(quadObject({0, 0, float(c)}, {0, b, 0}, {a, 0, 0}));     // facing -z
  p.exact = parallelRectangles(a, b, c);
  p.surface2 = {{0, 0, c}, {0, b, c}, {a, b, c}, {a, 0, c}};
  return p;
}

inline Pair perpendicularPair(double l, double w1, double w2) {
  Pair p;
  p.scene.objects.push_back(quadObject({0, 0, 0}, {l, 0, 0}, {0, w1, 0}));   // z = 0, facing +z
  p.scene.objects.push_back(quadObject({0, 0, 0}, {0, 0, w2}, {l, 0, 0}));   // y = 0, facing +y
  p.exact = perpendicularRectangles(l, w1, w2);
  p.surface2 = {{0, 0, 0}, {0, 0, w2}, {l, 0, w2}, {l, 0, 0}};
  return p;
}

inline Pair discPair() {
  Pair p;
  p.scene.objects.push_back(polygonObject({0, 0, 0}, 1.0, 64, true));
  p.scene.objects.push_back(polygonObject({0, 0, 1}, 0.5, 64, false));
  // The discs' closed form: the 64-gons' area deficit (0.16%) is far inside the tolerance.
  p.exact = coaxialDiscs(1, 0.5, 1);
  p.surface2 = regularPolygon({0, 0, 1}, 0.5, 64);
  return p;
}

// The area-weighted form factor from object I's elements to object J's: (1/A_I) Σ_i A_i Σ_j F_ij.
inline double surfaceFormFactor(const accel::AccelScene& accel, const std::vector<radiosity::Element>& elements,
                                std::uint32_t objectI, std::uint32_t objectJ, const radiosity::FormFactorOptions& options) {
  double sum = 0.0, area = 0.0;
  for (std::size_t i = 0; i < elements.size(); ++i) {
    if (elements[i].object != objectI) continue;
    area += elements[i].area;
    for (std::size_t j = 0; j < elements.size(); ++j)
      if (elements[j].object == objectJ)
        sum += elements[i].area * radiosity::elementFormFactor(accel, elements[i], elements[j], std::uint32_t(i),
                                                               std::uint32_t(j), options);
  }
  return sum / area;
}

}  // namespace glint::testing
