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
    // Shadow maps (the gl backend with render.shadows "map"): the light's first view in the
    // shadow uniforms (shadowLookup), -1 for none; a cube's six views follow it.
    int shadowView = -1;
    bool shadowCube = false;
    bool ranged = false;  // Light::range > 0: att_i times rangeWindow(dist, halfInfinite.w)
  };
  std::vector<LightShape> lights;
  // render.gl.lighting "clustered" or "deferred": shade() is one loop over the lights of the point's
  // cluster (the global ivec2 lightList, set by main), each light's rows read from the light table
  // (clusterLightDeclarations), not straight-line code per light; `lights` only says which shadow
  // views exist. struct Material's products[] then has one entry: the material's own a_m, d_m, s_m,
  // multiplied by each light's colours in the loop.
  bool clustered = false;
  bool deferred = false;  // render.gl.lighting "deferred": Phong programs also get a G-buffer stage
  // Shadow maps: how many views the shadow uniforms hold, and the lookup's settings.
  int shadowViews = 0;
  ShadowMapSettings shadowMap;
  bool localViewer = false;
  bool separateSpecular = false;
  Reflection reflection = Reflection::BlinnPhong;  // the state's (render.reflection)
  // The reflection models of the program's materials (PreparedMaterial::reflection, per material):
  // shade() evaluates each model used, picked per material by Material.pbr.w when there are several.
  bool blinnPhong = true, phong = false, ggx = false, toon = false;
  // Whether struct Material carries the rows baseColor, pbr, emissive, ambient (GGX's or toon's
  // values and the model selector): with a GGX or toon material, or with both Blinn-Phong and
  // Phong ones.
  bool modelRows() const { return ggx || toon || (blinnPhong && phong); }
  int modelCount() const { return int(blinnPhong) + int(phong) + int(ggx) + int(toon); }
  void useOnly(Reflection r) {
    blinnPhong = r == Reflection::BlinnPhong, phong = r == Reflection::Phong, ggx = r == Reflection::Ggx, toon = r == Reflection::Toon;
  }
  void use(Reflection r) {
    blinnPhong = blinnPhong || r == Reflection::BlinnPhong, phong = phong || r == Reflection::Phong, ggx = ggx || r == Reflection::Ggx;
    toon = toon || r == Reflection::Toon;
  }
};
// The state's shape, its materials all of the state's reflection model.
LightingShape shapeOf(const LightingState& state);
// Material.pbr.w: the reflection model of a material where a program holds several.
float modelCode(Reflection r);  // Blinn-Phong 0, Phong 1, GGX 2, toon 3

// struct LitColor and combine(): needed by fragment shaders that only sum interpolated colours.
std::string litColorDeclaration();
std::string combineFunction();
// powUnit() and shade(Material m, vec3 pEye, vec3 nEye), mirroring lighting_model.cpp for the GL
// models and the GGX equation of issue 11 §4 (ggx() of src/shading/ggx.cpp per light). It reads
// lights[i] and struct Material as glsl::lightingDeclarations() (src/gl/glsl_layout.h) declares them.
std::string shadeFunction(const LightingShape& shape);
// Clustered lighting: struct Light as the light table holds it (kClusterLightRows texels per light),
// the table and cluster samplers, the grid uniforms, lightList and fetchLight(); then, per stage,
// the function that picks the cluster: fragmentLights(zEye) from gl_FragCoord, vertexLights(clip,
// zEye) from the clip position (every light for a vertex outside the grid).
constexpr int kClusterLightRows = 8;
std::string clusterLightDeclarations();
std::string clusterSelectFunction(bool fragment);
// The rows of one light in the table (EyeLight): position, halfInfinite (w range), spotDirection
// (w exponent), attenuation (w cos cutoff), ambient (w 1: spot), diffuse (w 1: attenuated),
// specular (w: first shadow view, -1 none), radiance d_l * intensity (w 1: cube shadow).
void appendClusterLight(std::vector<float>& table, const EyeLight& light, const LightingShape::LightShape& shape);
// linearToSrgb() of src/core/image.cpp, for Encoding::Srgb.
std::string srgbFunction();

}  // namespace glint::glsl
