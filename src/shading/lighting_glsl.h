// The lighting equation of lighting_model.cpp as GLSL text, specialised per light the way Mesa's
// fixed-function emulation (src/mesa/main/ffvertex_prog.c) specialises it: the structure of the
// lighting state (directional or positional, spot or not, attenuated or not, local viewer,
// reflection model, separate specular) becomes straight-line code; the values (EyeLight,
// PreparedMaterial) become uniforms, declared by src/gl/glsl_layout.h. Each emitted statement
// mirrors one statement of glint::shade(). The text is the same in every GLSL dialect glint emits.
#pragma once
#include <glint/lighting.h>

#include <string>
#include <vector>

namespace glint::glsl {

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

// struct LitColor and combine(): needed by fragment shaders that only sum interpolated colours.
std::string litColorDeclaration();
std::string combineFunction();
// powUnit() and shade(Material m, vec3 pEye, vec3 nEye), mirroring lighting_model.cpp. It reads
// lights[i] and struct Material as glsl::lightingDeclarations() (src/gl/glsl_layout.h) declares them.
std::string shadeFunction(const LightingShape& shape);
// linearToSrgb() of src/core/image.cpp, for Encoding::Srgb.
std::string srgbFunction();

}  // namespace glint::glsl
