// The lighting equation of lighting_model.cpp as GLSL text, specialised per light the way Mesa's
// fixed-function emulation (src/mesa/main/ffvertex_prog.c) specialises it: the structure of the
// lighting state (directional or positional, spot or not, attenuated or not, local viewer,
// reflection model, separate specular) becomes straight-line code; the values (EyeLight,
// PreparedMaterial) become uniforms. Each emitted statement mirrors one statement of glint::shade().
#pragma once
#include <glint/lighting.h>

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
std::size_t lightStride();                          // bytes per Light
std::size_t materialStride(std::size_t lightCount);  // bytes per Material

// What the generated shade() is specialised on: the shape of a LightingState, not its values.
struct LightingShape {
  struct LightShape {
    bool directional, spot, attenuated;
  };
  std::vector<LightShape> lights;
  bool localViewer = false;
  bool separateSpecular = false;
  Reflection reflection = Reflection::BlinnPhong;
};
LightingShape shapeOf(const LightingState& state);

// Declarations every stage that lights needs: struct Light, LightProducts, Material, LitColor, the
// light uniforms (block `Lights` or array `lights`) and the material uniforms `frontMaterial[M]`
// (and `backMaterial[M]` when twoSide), in block `Materials` or as plain arrays.
std::string lightingDeclarations(const LightingShape& shape, Dialect dialect, int materials, bool twoSide);
// struct LitColor and combine(): needed by fragment shaders that only sum interpolated colours.
std::string litColorDeclaration();
std::string combineFunction();
// powUnit() and shade(Material m, vec3 pEye, vec3 nEye), mirroring lighting_model.cpp.
std::string shadeFunction(const LightingShape& shape);
// linearToSrgb() of src/core/image.cpp, for Encoding::Srgb.
std::string srgbFunction();

// Uniform values: the scene's lights (EyeLight) and one object's prepared materials.
std::vector<UniformValue> lightUniforms(const LightingState& state, Dialect dialect);
// Material k of `front` lands in frontMaterial[k]; `back` (empty unless two-sided) in backMaterial[k].
// `materials` is the array size the shader declares (>= front.size()); block offsets follow it.
std::vector<UniformValue> materialUniforms(const std::vector<PreparedMaterial>& front,
                                           const std::vector<PreparedMaterial>& back, int materials,
                                           std::size_t lightCount, Dialect dialect);
std::size_t materialBlockSize(int materials, std::size_t lightCount, bool twoSide);

}  // namespace glint::glsl
