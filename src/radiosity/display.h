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
// the area-weighted mean of the elements that touch it: those with it as a corner and those with
// it on an edge. An element with T-vertices is drawn as a fan around its centroid through its
// corners and T-vertices in order, the centre's radiance the mean of its corners' (the linear
// interpolant's value there), so both sides of every edge interpolate the same vertex values.
// T-vertices are found geometrically among the vertices of the same object whose mean element
// normal is within 60° of the element's (so a crease's other side is never mixed in).
RadiositySolution displaySolution(const PatchMesh& mesh, const std::vector<glm::dvec3>& radiosity);

}  // namespace glint::radiosity
