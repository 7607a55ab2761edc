// The scene: plain data with OpenGL's meaning and defaults. Knows nothing of any backend.
#pragma once
#include <glm/glm.hpp>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace glint {

enum class Shading { Flat, Gouraud, Phong };
enum class Reflection { BlinnPhong, Phong };
enum class Cull { None, Back, Front };
enum class ColorControl { Single, SeparateSpecular };
enum class Encoding { Linear, Srgb };
enum class ExrPixels { Half, Float };
enum class Projection { Perspective, Orthographic };
enum class LightFrame { Eye, World };

// glMaterial state (OpenGL 2.1 Table 6.8 defaults).
struct Material {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  glm::vec4 diffuse{0.8f, 0.8f, 0.8f, 1.0f};
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 emission{0.0f, 0.0f, 0.0f, 1.0f};
  float shininess = 0.0f;  // [0, 128]

  // Not part of the fixed-function lighting state; kept for the ray tracer and PBR backends.
  float ior = 1.0f;   // index of refraction (MTL Ni, glTF KHR_materials_ior)
  int illum = 2;      // MTL illumination model (3 mirror, 4/6/7 refraction)
  struct Pbr {        // glTF 2.0 metallic-roughness, when the material came from glTF
    glm::vec4 baseColor{1.0f};
    float metallic = 1.0f;
    float roughness = 1.0f;
  };
  std::optional<Pbr> pbr;
};

// glLight state. Position and spot direction are given in `frame`, then `transform` (the
// modelview ops in force within that frame when glLight was called) maps them to eye space.
struct Light {
  bool enabled = true;
  glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};  // w = 0: directional
  LightFrame frame = LightFrame::Eye;
  glm::mat4 transform{1.0f};
  glm::vec4 ambient{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 diffuse{1.0f, 1.0f, 1.0f, 1.0f};   // glint: white for every light
  glm::vec4 specular{1.0f, 1.0f, 1.0f, 1.0f};
  glm::vec3 spotDirection{0.0f, 0.0f, -1.0f};
  float spotExponent = 0.0f;  // [0, 128]
  float spotCutoff = 180.0f;  // [0, 90] or 180
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // constant, linear, quadratic; each >= 0
};

// glLightModel state.
struct LightModel {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  bool localViewer = false;
  bool twoSide = false;
  ColorControl colorControl = ColorControl::Single;
};

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 5.0f};
  glm::vec3 center{0.0f, 0.0f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  Projection projection = Projection::Perspective;
  float fovy = 45.0f;               // degrees
  std::optional<float> aspect;      // default width / height
  float left = -1.0f, right = 1.0f, bottom = -1.0f, top = 1.0f;  // orthographic
  float near = 0.1f, far = 100.0f;

  // gluLookAt.
  glm::mat4 eyeFromWorld() const;
  // gluPerspective or glOrtho for an image of the given size.
  glm::mat4 clipFromEye(int width, int height) const;
};

// Triangles as an indexed list: 3 indices per triangle, counter-clockwise front faces.
// normals[i] belongs to positions[i].
//
// A mesh may carry its own materials (OBJ usemtl, glTF primitives): `materials` lists them and
// `vertexMaterial[i]` says which one vertex i uses. Loaders never share a vertex between two
// materials, so all three vertices of a triangle agree. Both empty: the object's material.
struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> indices;
  std::vector<Material> materials;
  std::vector<std::string> materialNames;
  std::vector<std::uint16_t> vertexMaterial;
  std::size_t droppedTriangles = 0;  // zero-area triangles removed while loading or building
  std::size_t triangleCount() const { return indices.size() / 3; }
  bool hasMaterials() const { return !materials.empty() && vertexMaterial.size() == positions.size(); }
};

struct Object {
  std::string name;                       // for messages and `glint info`
  std::shared_ptr<const Mesh> mesh;
  Material material;                      // front (and back unless backMaterial is set)
  std::optional<Material> backMaterial;
  bool useMeshMaterials = false;          // light with the mesh's own materials (front and back)
  std::optional<Shading> shading;         // overrides RenderSettings::shading
  glm::mat4 worldFromObject{1.0f};
  const Material& back() const { return backMaterial ? *backMaterial : material; }
};

struct ImageSettings {
  int width = 512;
  int height = 512;
  glm::vec4 background{0.0f, 0.0f, 0.0f, 1.0f};
  Encoding encoding = Encoding::Linear;  // the transfer function of 8-bit outputs (PNG)
  float exposure = 1.0f;                 // linear multiplier applied at output, before encoding
  ExrPixels exr = ExrPixels::Half;       // pixel type of .exr outputs (linear, exposure applied)
};

struct RenderSettings {
  Shading shading = Shading::Gouraud;
  Reflection reflection = Reflection::BlinnPhong;
  Cull cull = Cull::None;
};

struct Scene {
  ImageSettings image;
  Camera camera;
  RenderSettings render;
  LightModel lightModel;
  std::map<std::string, Material> materials;
  std::vector<Light> lights;
  std::vector<Object> objects;

  std::size_t triangleCount() const;
};

}  // namespace glint
