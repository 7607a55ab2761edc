// Procedural shapes.
#pragma once
#include <glint/scene.h>

namespace glint {

enum class SphereBase { Tetrahedron, Icosahedron };
enum class SphereNormals { Vertex, Face };

constexpr int kMaxSphereSubdivisions = 10;

// The classic recursive subdivision of a tetrahedron (or icosahedron) onto the unit sphere,
// scaled by radius. Vertex normals are the true sphere normals; face normals the triangle's.
Mesh makeSphere(float radius, int subdivisions, SphereBase base, SphereNormals normals);

// A grid of size.x by size.y in the x-y plane, centred at the origin, facing +z, with
// segments x segments cells of two triangles each (vertices for Gouraud spotlights to light).
Mesh makePlane(glm::vec2 size, int segments);

// A torus around the z axis: `wraps` segments around the major circle, `segments` around the tube,
// two triangles per cell, analytic normals.
Mesh makeTorus(float majorRadius, float minorRadius, int wraps, int segments);

// Unit face normal of a triangle (counter-clockwise), zero for a degenerate one.
glm::vec3 faceNormal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// Replaces the normals by area-weighted averages of the adjacent face normals at shared positions.
void averageNormals(Mesh& mesh);
// Unshares vertices so that each triangle carries its own face normal.
Mesh withFaceNormals(const Mesh& mesh);

}  // namespace glint
