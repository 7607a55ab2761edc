// From element radiosities to a drawable solution: radiance averaged to shared vertices, and
// T-vertices (a neighbour's vertex on an element's edge) fanned in, so Gouraud shading shows
// neither cracks nor Mach-band seams where elements of different sizes meet.
#pragma once
#include "radiosity/patches.h"

#include <glint/radiosity.h>

#include <glm/glm.hpp>

#include <vector>

namespace glint::radiosity {

// B per element is exitance (W/m²); the solution's vertex values are radiance B/π. A vertex takes
// the area-weighted mean of the elements that touch it (with it as a corner or on an edge) on the
// same side of a crease: where elements whose normals differ by more than 60° meet (a cube's
// edge), each side gets a display vertex of its own, so a face is never darkened by the face
// beneath it. An element with T-vertices is drawn as a fan around its centroid through its
// corners and T-vertices in order, the centre's radiance the mean of its corners' (the linear
// interpolant's value there), so both sides of every edge interpolate the same vertex values.
// T-vertices are found geometrically among the vertices of the same object that are corners of an
// element on the element's side of any crease.
RadiositySolution displaySolution(const PatchMesh& mesh, const std::vector<glm::dvec3>& radiosity);

}  // namespace glint::radiosity
