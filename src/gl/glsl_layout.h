// How the lighting data reaches a GLSL program: the dialect's version header, the std140 layout of
// the Light and Material structs, their declarations (uniform blocks, or plain uniform arrays in
// GLSL ES 1.00) and their uniform values. The equation that reads them is shading/lighting_glsl.h.
#pragma once
#include <glint/lighting.h>

#include "shading/lighting_glsl.h"

#include <cstddef>
#include <string>
#include <vector>

namespace glint::glsl {

enum class Dialect { Glsl330, Essl300, Essl100 };

// "#version 330 core" and the like, with the default precision statements of the ES dialects.
std::string versionHeader(Dialect dialect, bool fragment);
bool hasUniformBlocks(Dialect dialect);  // Essl100: plain uniform arrays instead

// One uniform (or uniform-block member) value, named as GL names it (lights[0].position).
// Matrices are column-major. `offset` is the std140 byte offset when `block` is not empty.
struct UniformValue {
  std::string name;
  std::string type;  // vec4, mat3, mat4
  std::vector<float> value;
  std::string block;
  std::size_t offset = 0;
};

// The std140 layout of the lighting data (every member is a vec4, so sizes are plain sums).
// modelRows: struct Material ends with the rows of ModelRows (LightingShape::modelRows()).
std::size_t lightStride();                          // bytes per Light
std::size_t materialStride(std::size_t lightCount, bool modelRows = false);  // bytes per Material
// colorMaterial: the block also holds frontColorMaterial[] (and backColorMaterial[]) after them.
std::size_t materialBlockSize(int materials, std::size_t lightCount, bool twoSide, bool colorMaterial = false,
                              bool modelRows = false);

// The rows struct Material gains in a program with a GGX material (or with both Blinn-Phong and
// Phong ones): GGX's values (issue 11 §4) and the material's reflection model.
struct ModelRows {
  glm::vec4 baseColor{1.0f};                  // PbrMaterial::baseColor (linear RGBA)
  glm::vec4 pbr{0.0f, 0.5f, 1.0f, 0.0f};      // metallic, roughness (>= kGgxMinRoughness), ao, modelCode()
  glm::vec4 emissive{0.0f};                   // rgb: PbrMaterial::emissive
  glm::vec4 ambient{0.0f};                    // rgb: light_model.ambient (GGX's constant ambient light)
};
// A material of reflection model `reflection` (PreparedMaterial::reflection): its PbrMaterial (or
// PbrMaterial{}) for GGX; the model code alone for the others.
ModelRows modelRows(const LightingState& state, const Material& material, Reflection reflection);
// The GL terms of a GGX material's struct Material: sceneColor (0, 0, 0, base alpha), shininess 0
// and per light products {0, d_l * intensity (the light's radiance), 0}.
PreparedMaterial ggxLightTerms(const LightingState& state, const ModelRows& rows);
// Colour material on a GGX material (issue 11 §4): modes diffuse and ambient_and_diffuse replace
// the base colour (rgb and alpha) by the current colour, the others have no effect. As for the GL
// terms, base + c * unit: `base` with the base colour zero when tracked, `unit` 1 there, else 0.
struct ColorModelRows {
  ModelRows base, unit;
};
ColorModelRows colorModelRows(const ModelRows& rows, bool ggx, ColorMaterialMode mode);

// Declarations every stage that lights needs: struct Light, LightProducts, Material, LitColor, the
// light uniforms (block `Lights` or array `lights`) and the material uniforms `frontMaterial[M]`
// (and `backMaterial[M]` when twoSide), in block `Materials` or as plain arrays.
// colorMaterial: also `frontColorMaterial[M]` (and `backColorMaterial[M]`), the unit terms of
// glint::ColorMaterialTerms after the base materials in frontMaterial[], and applyColor().
std::string lightingDeclarations(const LightingShape& shape, Dialect dialect, int materials, bool twoSide,
                                 bool colorMaterial = false);

// Uniform values: the scene's lights (EyeLight) and one object's prepared materials.
std::vector<UniformValue> lightUniforms(const LightingState& state, Dialect dialect);
// Material k of `front` lands in frontMaterial[k]; `back` (empty unless two-sided) in backMaterial[k].
// `materials` is the array size the shader declares (>= front.size()); block offsets follow it.
// frontRows/backRows (programs with LightingShape::modelRows()): each material's ModelRows.
std::vector<UniformValue> materialUniforms(const std::vector<PreparedMaterial>& front,
                                           const std::vector<PreparedMaterial>& back, int materials,
                                           std::size_t lightCount, Dialect dialect,
                                           const std::vector<ModelRows>* frontRows = nullptr,
                                           const std::vector<ModelRows>* backRows = nullptr);
// Colour material's unit terms: frontColorMaterial[k] and backColorMaterial[k] (block offsets after
// the base materials of materialUniforms).
std::vector<UniformValue> colorMaterialUniforms(const std::vector<PreparedMaterial>& front,
                                                const std::vector<PreparedMaterial>& back, int materials,
                                                std::size_t lightCount, bool twoSide, Dialect dialect,
                                                const std::vector<ModelRows>* frontRows = nullptr,
                                                const std::vector<ModelRows>* backRows = nullptr);

}  // namespace glint::glsl
