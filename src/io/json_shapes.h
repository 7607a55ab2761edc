// The procedural shapes of the scene format (docs/scene-format.md#shapes): read and checked into a
// ShapeSpec, counted, then built. Model files (`"type": "mesh"`) are json_models.h's.
#pragma once
#include <glint/scene.h>

#include "io/json_reader.h"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace glint::json_io {

struct ShapeSpec {
  enum class Type { Sphere, Plane, Cube, Cylinder, Cone, Torus, Teapot };
  Type type = Type::Sphere;
  Sphere sphere;                   // sphere (its normals: `normals` below)
  glm::vec2 planeSize{2.0f};       // plane
  glm::vec3 cubeSize{2.0f};        // cube
  float radius = 1.0f, height = 2.0f;  // cylinder, cone
  bool open = false;                   // cylinder, cone
  float majorRadius = 1.0f, minorRadius = 0.25f;  // torus
  int wraps = 48;                  // torus
  int segments = 1;                // plane (per side), cylinder and cone (around), torus (around the tube)
  int level = 10;                  // teapot
  ShapeNormals normals = ShapeNormals::Vertex;
  float creaseAngle = kDefaultCreaseAngle;
  // The same text for the same shape: identical shapes are built once and shared.
  std::string key() const;
};

// Whether j is an object naming a procedural type (not "mesh"); anything else goes to the model
// reader or is reported by readShape.
bool isProceduralShape(const json& j);

// Reads and checks one shape object (every key and value), building nothing.
ShapeSpec readShape(const JsonReader& in, const json& j, const std::string& path);

// The triangles the shape is built with, before zero-area ones are dropped: the one count that
// scene budgets use, known before anything is built.
std::uint64_t shapeTriangles(const ShapeSpec& spec);

struct BuiltShape {
  std::optional<Sphere> sphere;  // the exact sphere, for a sphere
  std::shared_ptr<const Mesh> mesh;
};
BuiltShape buildShape(const ShapeSpec& spec);

}  // namespace glint::json_io
