// Shader programs for a scene: the vertex and fragment shaders of each shading mode its objects
// use (the lighting equation from src/shading/lighting_glsl.cpp, its uniforms from
// gl/glsl_layout.cpp), and every uniform value they need, in eye space, exactly as the gl backend
// and `glint shaders` hand them to OpenGL.
#pragma once
#include <glint/scene.h>
#include <glint/texture.h>

#include "gl/glsl_layout.h"

#include <string>
#include <vector>

namespace glint {
class ShadowMaps;  // raster/shadow_maps.h
}

namespace glint::gl {

using glsl::Dialect;
using glsl::UniformValue;

// Vertex attribute locations (layout(location) in GLSL 3.30 / ES 3.00, glBindAttribLocation in ES 1.00).
constexpr int kPositionLocation = 0;       // vec3, object space
constexpr int kNormalLocation = 1;         // vec3, object space
constexpr int kMaterialIndexLocation = 2;  // float, index into frontMaterial[] (mesh materials only)
constexpr int kColorLocation = 3;          // vec4, linear RGBA, unclamped (unlit and colour-material programs)
constexpr int kTexcoordLocation = 4;       // vec2, (s, t) (textured programs; meshes without texcoords: (0, 0))
constexpr int kTangentLocation = 5;        // vec4, object-space tangent and w (mapped programs; without: (0, 0, 0, 1))
// The texture unit textured programs sample (uniform sampler2D tex).
constexpr int kTextureUnit = 0;
constexpr int kEmissionTextureUnit = 1;  // Material::emissionTexture (sampler emissionTex)
// Mapped programs (GGX material maps under Phong shading, Material::metallicRoughnessTexture):
// the metallic-roughness, normal and occlusion maps; the base colour map is `tex` on kTextureUnit.
constexpr int kMetallicRoughnessTextureUnit = 2;  // sampler metallicRoughnessTex
constexpr int kNormalTextureUnit = 3;             // sampler normalTex
constexpr int kOcclusionTextureUnit = 4;          // sampler occlusionTex
constexpr int kShadowTextureUnit = 5;             // sampler2DArray shadowMaps (render.shadows "map")
// uniform float textureEnv: what a textured program does with its texel, per material run.
constexpr float kTextureEnvOff = 0.0f;  // no texture (GL_TEXTURE_2D disabled)
float textureEnvValue(TextureEnv env);
// uniform float alphaCutoff (scenes with a mask material): the value for a material without the alpha test.
constexpr float kNoAlphaTest = -1.0f;  // modulate 1, replace 2, decal 3
// Uniform block bindings (glUniformBlockBinding).
constexpr int kLightsBinding = 0;
constexpr int kMaterialsBinding = 1;

struct ProgramText {
  Shading shading = Shading::Gouraud;
  bool lit = true;              // false: an unlit program (vertex colours as they are; no blocks)
  std::string name;             // "flat", "gouraud", "phong", "unlit_flat", "unlit_gouraud":
                                // the file names NAME.vert, NAME.frag
  int materials = 1;            // size of frontMaterial[] (and backMaterial[])
  bool materialIndex = false;   // reads the materialIndex attribute (materials > 1)
  bool colorMaterial = false;   // lit with colour material: reads the color attribute
  bool textured = false;        // reads the texcoord attribute, samples `tex` per `textureEnv` (§3.8, §3.9)
  // Phong with GGX material maps: reads the tangent attribute and samples the maps per the
  // uniforms mapFlags and mapScales (per material run); a GGX face takes its inputs from them.
  bool mapped = false;
  std::string vertex, fragment;
  // render.gl.lighting "deferred", Phong programs without textures: the fragment stage of the
  // G-buffer pass (with `vertex`), writing what the lighting pass reads (SceneShaders::deferred*).
  std::string gbufferFragment;
  bool modelRows = false;  // struct Material has the model rows (LightingShape::modelRows())
  float modelCode = 0.0f;  // without them: its one reflection model (glsl::modelCode)
  std::size_t lightsBlockSize = 0;     // std140 bytes of block Lights (0: no block)
  std::size_t materialsBlockSize = 0;  // std140 bytes of block Materials (0: no block)
};

struct ObjectUniforms {
  std::size_t program = 0;     // index into SceneShaders::programs
  bool meshMaterials = false;  // lit with its mesh's own materials, chosen per vertex by materialIndex
  // Unlit and colour-material objects: whether the colour attribute reads Mesh::colors (one per
  // position); if not it is a constant, `color` (unlit: the material's diffuse; colour material:
  // the object's colour), as glVertexAttrib4fv sets it.
  bool meshColors = false;
  glm::vec4 color{0.0f};
  // Lit: clipFromObject, eyeFromObject, normalFromObject, materials; unlit: clipFromObject, exposure.
  std::vector<UniformValue> uniforms;
};

struct SceneShaders {
  Dialect dialect = Dialect::Glsl330;
  std::vector<ProgramText> programs;
  std::vector<UniformValue> lights;     // shared by every program (forward)
  // Clustered: the light table (glsl::appendClusterLight, kClusterLightRows RGBA texels per light)
  // and the lights it came from, in eye space, for the cluster lists.
  bool clustered = false;
  std::vector<float> lightTable;
  std::vector<EyeLight> eyeLights;
  // Deferred: the lighting pass, one full-screen triangle (empty without a deferred program).
  std::string deferredVertex, deferredFragment;
  std::vector<ObjectUniforms> objects;  // one per scene.objects, in order
  // The image.exposure already applied in the framebuffer: when every object is unlit (radiosity's
  // display) the unlit programs scale by it, so that radiances over 1 are exposed before the 8-bit
  // framebuffer clamps them, and the clear colour is exposed too; otherwise 1 (exposure is applied
  // to the decoded frame, as for lit objects).
  float framebufferExposure = 1.0f;
};

// Throws glint::Error (ErrorKind::Scene) for flat shading in GLSL ES 1.00, which has no flat
// interpolation qualifier. `surface` (GLSL 3.30, the gl backend with render.outline): every
// fragment shader also writes the surface an outline sees to colour attachment 1 (surfaceOf).
// `shadows` (the gl backend with render.shadows "map"): the lights' shadow-map views, which the
// lighting then looks up (glsl::LightingShape::shadowView; the uniforms SceneDraw sets).
// `clustered` (the gl backend with render.gl.lighting "clustered" or "deferred"): the lit programs
// loop over their point's cluster (glsl::LightingShape::clustered); the lights go to lightTable, not
// to a uniform block, and the materials hold their own colours (SceneDraw uploads the table and
// the cluster lists, gl/light_clusters.h).
// `lighting` deferred: also the G-buffer fragment stages (ProgramText::gbufferFragment) and the
// full-screen lighting pass (SceneShaders::deferredVertex, deferredFragment).
SceneShaders generateSceneShaders(const Scene& scene, Dialect dialect, bool surface = false, const ShadowMaps* shadows = nullptr,
                                  GlLighting lighting = GlLighting::Forward);

// The deferred G-buffer (GLSL names and colour attachments): eye position and window depth,
// the interpolated normal as it is and whether the face is the front, colour material's colour,
// and (the object's first texel in the material table, its material index, 0, 1 where covered).
constexpr int kGbufferTargets = 4;
constexpr int kGbufferTextureUnit = 9;      // units 9 to 12: the four targets
constexpr int kMaterialTableTextureUnit = 13;  // samplerBuffer materialTable


// The texture (or none) of an object's material `material`: Mesh::materials[material] when the
// object is lit with its mesh's materials, else the object's material (texture state is not per face).
const Texture* materialTexture(const Object& object, std::size_t material);
// Material `material`'s emission texture (lit objects) and what it scales (emissionFactor), or
// null and 0.
const Texture* materialEmissionTexture(const Object& object, std::size_t material);
glm::vec3 materialEmissionFactor(const Scene& scene, const Object& object, std::size_t material);
// Whether any material the object is drawn with has a texture (or, under `maps`, a material map).
bool objectTextured(const Object& object);
// The GGX material maps of an object's material `material` (materialMaps), all null for an unlit
// object; a mapped program (Phong shading) reads them.
MaterialMaps objectMaterialMaps(const Object& object, std::size_t material);

const char* dialectName(Dialect dialect);  // "330", "300es", "100"

// The uniform values as JSON (see docs/glsl.md): GL state, attributes, programs and their
// blocks, the light uniforms and each object's matrices and materials.
// `parts` (alpha scenes): `scene` is the file's scene in drawOrder and parts says where each of
// its objects came from; every object then gets "source_object", "triangle_order" (when not all
// of its mesh in file order) and "alpha" {"mode", "cutoffs" per material}.
std::string uniformsJson(const SceneShaders& shaders, const Scene& scene, const std::vector<DrawPart>* parts = nullptr);

}  // namespace glint::gl
