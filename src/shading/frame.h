// One frame's set-up, shared by every backend that draws the scene's triangles (the rasterizer,
// the gl backend and its exported shaders): the view's matrices, the lights in eye space, and
// per object its matrices, shading mode and materials prepared against the lights.
#pragma once
#include <glint/lighting.h>
#include <glint/scene.h>

#include <vector>

namespace glint {

struct ObjectFrame {
  const Object* object = nullptr;
  const Mesh* mesh = nullptr;  // may be null or empty
  Shading shading = Shading::Gouraud;  // an unlit object's is Flat or Gouraud
  bool lit = true;                     // Object::lighting
  glm::mat4 eyeFromObject{1.0f}, clipFromObject{1.0f};
  // The normal matrix (§2.11.3), with GL_RESCALE_NORMAL's factor folded in for render.normalize
  // "rescale"; renormalize: GL_NORMALIZE ("always"), the transformed normal made unit length.
  glm::mat3 normalFromObject{1.0f};
  bool renormalize = true;
  // Lit with the mesh's own materials (one per Mesh::materials, chosen per vertex by
  // vertexMaterial) or with the object's (one material, front and back).
  bool meshMaterials = false;
  std::vector<PreparedMaterial> front, back;  // mesh materials light both sides: back == front
  // Colour material (colorMaterialOf): per material of front and back, the terms whose
  // base + c * unit is the material lit with current colour c (a face the colour does not track
  // has a zero unit). The colour per vertex is `colors` (the mesh's) when not null, else `color`.
  bool colorMaterial = false;
  std::vector<ColorMaterialTerms> frontTerms, backTerms;
  const glm::vec4* colors = nullptr;
  glm::vec4 color{1.0f};
  glm::vec4 colorAt(std::size_t vertex) const { return colors ? colors[vertex] : color; }
};

struct Frame {
  View view;
  glm::mat4 eyeFromWorld{1.0f}, clipFromEye{1.0f};
  LightingState lighting;
  std::vector<ObjectFrame> objects;  // one per scene.objects, in order
};

// The scene seen from `view`; the scene must outlive the frame (objects point into it).
Frame makeFrame(const Scene& scene, const View& view);

}  // namespace glint
