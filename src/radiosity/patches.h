// Radiosity elements: the scene's surfaces cut into small planar pieces of constant radiosity
// (Goral, Torrance, Greenberg and Battaile 1984), each with its reflectance and emission.
#pragma once
#include "accel/accel_scene.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace glint::radiosity {

// One planar, convex element: a triangle (from meshing) or a quad (vertices in order, coplanar).
// Radiometry is per RGB channel: reflectance rho (Lambertian albedo), emission as radiance L_e, so
// the emitted exitance is E = pi L_e (a Lambertian emitter).
struct Element {
  std::array<glm::vec3, 4> vertices{};
  int vertexCount = 3;
  std::array<std::uint32_t, 4> vertexIndex{};  // into PatchMesh::positions (meshed elements only)
  double area = 0.0;
  glm::vec3 normal{0.0f, 0.0f, 1.0f};  // unit, the winding's (counter-clockwise front) side
  glm::vec3 centroid{0.0f};
  glm::dvec3 reflectance{0.0};
  glm::dvec3 emission{0.0};  // radiance
  std::uint32_t object = 0;  // the scene object it was cut from
  glm::dvec3 exitance() const { return emission * 3.14159265358979323846; }
};

// An element of the given vertices (3 or 4), its area, normal and centroid computed; the caller
// sets the radiometry and object.
Element makeElement(const std::vector<glm::vec3>& vertices);

struct PatchMesh {
  std::vector<glm::vec3> positions;  // world space; a vertex shared by neighbouring elements is stored once
  std::vector<Element> elements;
};

// Cuts every object's world-space triangles (AccelScene's copies of meshes; spheres tessellated
// with tessellate() under their transform) into elements no larger than patchSize: a triangle
// whose longest edge is l is split regularly into n^2 sub-triangles, n = ceil(l / patchSize).
// Vertices stay shared within an object: the mesh's own vertices, and the points that two
// triangles' splits put on a shared edge when both give the same point. Throws glint::Error when
// patchSize is not a positive finite number.
// quads: two triangles that make one planar convex quad (a rectangle cut along its diagonal, as
// OBJ quads and glint's planes and cubes are) are meshed together as a grid of ns x nt cells,
// each cut into two triangles along the same diagonal direction, ns = ⌈longer of two opposite
// edges / patchSize⌉ (so a rectangle's elements are at most patchSize along each side), instead of
// two lattices mirrored about the diagonal, whose seam Gouraud shading shows.
PatchMesh meshPatches(const accel::AccelScene& accel, double patchSize, bool quads = false);

// How many elements meshPatches would make, counted without making them (to refuse absurd sizes).
std::uint64_t countPatches(const accel::AccelScene& accel, double patchSize, bool quads = false);

}  // namespace glint::radiosity
