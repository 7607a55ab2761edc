// Procedural shapes.
#pragma once
#include <glint/scene.h>

namespace glint {

enum class SphereNormals { Vertex, Face };

constexpr int kMaxSphereSubdivisions = 10;

// The classic recursive subdivision of a tetrahedron (or icosahedron) onto the unit sphere,
// scaled by radius. Vertex normals are the true sphere normals; face normals the triangle's.
Mesh makeSphere(float radius, int subdivisions, SphereBase base, SphereNormals normals);

// The triangles of an exact sphere for the backends that draw triangles: makeSphere at the
// sphere's subdivision and base, moved to its centre, with its normals (Vertex: the true sphere
// normals; Face: the subdivision's face normals; Averaged: smoothNormals at the crease angle).
// The one function every triangle backend's sphere comes from.
Mesh tessellate(const Sphere& sphere);
std::uint64_t sphereTriangles(int subdivisions, SphereBase base);  // before any is built

// A grid of size.x by size.y in the x-y plane, centred at the origin, facing +z, with
// segments x segments cells of two triangles each (vertices for Gouraud spotlights to light).
Mesh makePlane(glm::vec2 size, int segments);

// A torus around the z axis: `wraps` segments around the major circle, `segments` around the tube,
// two triangles per cell, analytic normals.
Mesh makeTorus(float majorRadius, float minorRadius, int wraps, int segments);

constexpr int kMaxShapeSegments = 65536;  // cylinder and cone segments around the axis
constexpr int kMaxTeapotLevel = 256;      // 32 * 2 * 256^2 = 4,194,304 triangles, as a sphere at 10

// An axis-aligned box centred at the origin with edge lengths `size`: 6 faces of 4 unshared
// vertices carrying the face normal, 12 triangles, counter-clockwise seen from outside.
Mesh makeCube(glm::vec3 size);

// A cylinder around the y axis from y = -height/2 to +height/2: `segments` quads around the side
// (2 triangles each) with the analytic normal (cos phi, 0, sin phi), and unless `open` two caps
// (fans of `segments` triangles) with the face normals -y and +y. 4 * segments triangles closed,
// 2 * segments open.
Mesh makeCylinder(float radius, float height, int segments, bool open);

// A cone around the y axis, apex at y = +height/2, base of `radius` at y = -height/2: `segments`
// side triangles with the analytic normal (h cos phi, r, h sin phi) / sqrt(h^2 + r^2) (the apex
// vertex is split per triangle, its normal taken at the triangle's middle angle), and unless
// `open` a base fan of `segments` triangles with the face normal -y.
Mesh makeCone(float radius, float height, int segments, bool open);

// The Utah teapot (Newell 1975) from its 32 bicubic Bezier patches, each tessellated into
// level x level quads, normals from the cross product of the patch's u and v derivatives (at the
// collapsed poles, their limit direction). Rotated -90 degrees about x so that +y is up; it keeps
// the data's units: x in [-3, 3.434], y (up) in [0, 3.15], z in [-2, 2]. The quads at the
// lid-knob and bottom poles have one zero-area triangle each: those 8 * level triangles (at level
// 1 also the 4 of the spout tip's two patches, whose corners are collinear) are dropped and
// counted in droppedTriangles, so triangleCount() + droppedTriangles = 64 * level^2.
// Vertices come patch by patch in the published order, each patch's (level + 1)^2 grid v-major
// (u = column / level, v = row / level) less the one unused vertex at the end of a pole row.
Mesh makeTeapot(int level);
std::uint64_t teapotTriangles(int level);  // 64 * level^2, the count before dropping

// Unit face normal of a triangle (counter-clockwise), zero for a degenerate one.
glm::vec3 faceNormal(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);

// Per-vertex tangents for normal maps (Mesh::tangents) from the positions, normals and texture
// coordinates: each triangle's dP/ds and dP/dt (Lengyel 2001, from its edges and their (s, t)
// differences), summed at its three vertices weighted by the triangle's area in (s, t) as the
// unnormalized solution weights them; then per vertex T = normalize(sum_s - N (N . sum_s)) (Gram-
// Schmidt against the vertex normal) and w = +1 where (N x T) . sum_t >= 0, else -1. A vertex
// whose sum is zero or parallel to N (no texture variation) gets any unit tangent perpendicular to
// N, w = +1. Triangles are not split at mirrored seams: a vertex shared across one averages its
// sides (MikkTSpace splits there; glTF files that need it ship TANGENT). Needs texcoords; throws
// nothing, leaves `tangents` empty without them.
void generateTangents(Mesh& mesh);

// Replaces the normals by area-weighted averages of the adjacent face normals at shared positions.
void averageNormals(Mesh& mesh);
// Unshares vertices so that each triangle carries its own face normal.
Mesh withFaceNormals(const Mesh& mesh);

// Smooth normals with creases: each corner gets the average of the unit face normals of the
// triangles around its position that are reached across smooth edges, weighted by each
// triangle's corner angle there (Thurmer & Wuthrich 1998, "Computing vertex normals from
// polygonal facets"). An edge is sharp when its two triangles' normals differ by more than
// `creaseAngleDegrees` (in [0, 180]), when more than two triangles share it, or when they
// traverse it the same way (inconsistent winding). The corners joined across smooth edges share
// one vertex (per material) and the others are split, so a cube with a 30 degree crease keeps its
// face normals and a sphere is smooth. Zero-area triangles are dropped and added to
// droppedTriangles; a corner whose average (nearly) cancels takes its triangle's face normal.
// Materials (vertexMaterial) are kept; vertices are numbered in the order the triangles use them.
Mesh smoothNormals(const Mesh& mesh, float creaseAngleDegrees);

}  // namespace glint
