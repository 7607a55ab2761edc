// Scenes of the closed-form configurations (form-factors.md) for the radiosity tests.
#pragma once
#include "radiosity/form_factors.h"
#include "radiosity/patches.h"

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
