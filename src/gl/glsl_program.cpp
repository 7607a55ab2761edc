// The shader programs of a scene. The vertex and fragment stages mirror the software rasterizer's
// pipeline (src/raster/rasterizer.cpp): the vertex stage transforms, renormalizes the normal and,
// for flat and Gouraud, lights the vertex; flat takes the provoking (last) vertex's colours through
// `flat` outputs; Gouraud interpolates them perspective-correctly; Phong interpolates the eye
// position and normal and lights each fragment. Two-sided lighting picks the back material and the
// negated normal with gl_FrontFacing; separate specular is summed per fragment (§3.9). Unlit
// objects get programs of their own (unlit_flat, unlit_gouraud) that pass a colour attribute through.
#include "gl/glsl_program.h"

#include "raster/shadow_maps.h"

#include <glint/error.h>
#include <glint/image.h>
#include <glint/lighting.h>

#include "shading/fog.h"
#include "shading/frame.h"
#include "shading/lighting_glsl.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cmath>
#include <map>
#include <tuple>

namespace glint::gl {

namespace {

using glsl::LightingShape;

struct Words {  // the keywords that differ between the dialects
  const char* in;
  const char* out;
  const char* fragIn;
  bool flat;
};
Words words(Dialect d) {
  if (d == Dialect::Essl100) return {"attribute", "varying", "varying", false};
  return {"in", "out", "in", true};
}

const char* fogModeName(FogMode m) {
  for (const auto& n : kFogModeNames)
    if (n.value == m) return n.name;
  return "";
}

// Fog (§3.10), after the colour sum and before the output encoding: the rasterizer's foggedSpan().
std::string fogStatement(const char* coordinate) {
  return std::string("  color.rgb = applyFog(fogFactor(") + coordinate + "), color.rgb);  // fog, §3.10\n";
}

// The reflection models of a program, as `glint shaders` names them.
std::string reflectionName(const LightingShape& shape) {
  std::vector<std::string> names;
  if (shape.blinnPhong) names.push_back("Blinn-Phong");
  if (shape.phong) names.push_back("Phong");
  if (shape.ggx) names.push_back("GGX (Cook-Torrance)");
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? i + 1 == names.size() ? " and " : ", " : "") + names[i];
  return s + (names.size() > 1 ? " reflection, per material" : " reflection");
}

std::string describe(const Scene& scene, const LightingShape& shape, Shading shading) {
  const bool gl = shape.blinnPhong || shape.phong;
  std::string s = std::string("// glint: ") +
                  (gl ? shape.ggx ? "OpenGL fixed-function lighting (OpenGL 2.1 §2.14.1) and GGX (Cook-Torrance, glTF metallic-roughness), "
                                  : "OpenGL fixed-function lighting (OpenGL 2.1 §2.14.1), "
                      : "GGX (Cook-Torrance, glTF metallic-roughness) lighting, ");
  s += shading == Shading::Phong ? "lit per fragment (Phong shading)" : shading == Shading::Flat
                                                                            ? "lit per vertex, flat (provoking vertex: the last)"
                                                                            : "lit per vertex (Gouraud shading)";
  s += ".\n// Generated from the scene's lighting state; the lighting code mirrors glint::shade()\n"
       "// (src/shading/lighting_model.cpp)" + std::string(shape.ggx ? " and glint::ggx() (src/shading/ggx.cpp)" : "") +
       ". Uniform values, in eye space: uniforms.json.\n";
  s += "// " + std::to_string(shape.lights.size()) + " light(s)" +
       (shape.clustered ? std::string(", clustered (a loop over the cluster's lights, render.gl.lighting)") : std::string()) + "; " + reflectionName(shape) + "; " +
       (!gl ? "local viewer (GGX's always)" : std::string(shape.localViewer ? "local" : "infinite") + " viewer" +
                                                  (shape.ggx && !shape.localViewer ? " (GGX: local)" : "")) + "; " + (scene.lightModel.twoSide ? "two-sided" : "one-sided") +
       "; " + (shape.separateSpecular ? "separate specular" : "single colour") + "; " +
       (scene.image.encoding == Encoding::Srgb ? "sRGB" : "linear") + " output" +
       (scene.fog ? std::string("; ") + fogModeName(scene.fog->mode) + " fog" : std::string()) + ".\n";
  // render.normalize other than the default "always" (GL_NORMALIZE), §2.11.3.
  if (scene.render.normalize == NormalizeMode::Rescale)
    s += "// Normals: GL_RESCALE_NORMAL (render.normalize \"rescale\"): normalFromObject carries the factor\n"
         "// f = 1 / sqrt(m31^2 + m32^2 + m33^2) of the modelview's inverse; the normal is not renormalized.\n";
  if (scene.render.normalize == NormalizeMode::Off)
    s += "// Normals: neither GL_NORMALIZE nor GL_RESCALE_NORMAL (render.normalize \"off\"): the normal matrix's\n"
         "// result is used as it is, so a scaled object's lighting scales with it.\n";
  return s;
}

// The texture matrix (glMatrixMode(GL_TEXTURE), §2.11.2) on each vertex's (s, t, 0, 1); glint's
// are affine, so q = 1 and no division is needed.
const char* const kTextureMatrixDeclaration =
    "uniform mat4 textureMatrix;     // the texture matrix (GL_TEXTURE), affine; per material run\n";
const char* const kTexcoordStatement = "  vTexcoord = (textureMatrix * vec4(texcoord, 0.0, 1.0)).xy;  // §2.11.2\n";

// One vertex attribute's declaration: a layout location, or in ES 1.00 the location to bind.
std::string attribute(Dialect d, int loc, const char* type, const char* name, const char* comment) {
  if (d == Dialect::Essl100)
    return std::string(words(d).in) + " " + type + " " + name + ";  // location " + std::to_string(loc) + " (glBindAttribLocation); " + comment + "\n";
  return "layout(location = " + std::to_string(loc) + ") in " + type + " " + name + ";  // " + comment + "\n";
}

std::string attributes(Dialect d, bool materialIndex, bool colorMaterial, bool textured, bool mapped = false) {
  std::string s;
  auto attr = [&](int loc, const char* type, const char* name, const char* comment) { s += attribute(d, loc, type, name, comment); };
  attr(kPositionLocation, "vec3", "position", "object space");
  attr(kNormalLocation, "vec3", "normal", "object space");
  if (materialIndex) attr(kMaterialIndexLocation, "float", "materialIndex", "index into frontMaterial[]");
  if (colorMaterial)
    attr(kColorLocation, "vec4", "color", "the current colour of colour material (objects without vertex colours: a constant)");
  if (textured) attr(kTexcoordLocation, "vec2", "texcoord", "(s, t) (meshes without texture coordinates: (0, 0))");
  if (mapped) attr(kTangentLocation, "vec4", "tangent", "object-space tangent, w the bitangent's sign (meshes without: (0, 0, 0, 1))");
  s += "\nuniform mat4 clipFromObject;    // projection * modelview\n"
       "uniform mat4 eyeFromObject;     // modelview\n"
       "uniform mat3 normalFromObject;  // inverse transpose of the modelview's upper 3x3 (§2.11.3)\n";
  if (textured) s += kTextureMatrixDeclaration;
  return s + "\n";
}

// The vertex stage's common part: rasterizer.cpp vertexStage().
std::string vertexPrologue(NormalizeMode normalize) {
  std::string s = "  vec3 pEye = (eyeFromObject * vec4(position, 1.0)).xyz;\n"
                  "  gl_Position = clipFromObject * vec4(position, 1.0);\n";
  if (normalize == NormalizeMode::Always)
    return s + "  // §2.11.3: normals by the inverse transpose, renormalized (GL_NORMALIZE).\n"
               "  vec3 n = normalFromObject * normal;\n"
               "  float len = length(n);\n"
               "  n = len > 0.0 ? n / len : vec3(0.0);\n";
  if (normalize == NormalizeMode::Rescale)
    return s + "  // §2.11.3: normals by the inverse transpose with GL_RESCALE_NORMAL's factor folded in, not renormalized.\n"
               "  vec3 n = normalFromObject * normal;\n";
  return s + "  // §2.11.3: normals by the inverse transpose, not renormalized (render.normalize \"off\").\n"
             "  vec3 n = normalFromObject * normal;\n";
}

// Whether any object of the scene has a mask material: then every program tests alpha against
// the uniform alphaCutoff, which the draw sets per material run (kNoAlphaTest for the others).
bool sceneHasMask(const Scene& scene) {
  for (const Object& o : scene.objects) {
    if (o.material.alphaMode == AlphaMode::Mask) return true;
    if (o.useMeshMaterials && o.mesh)
      for (const Material& m : o.mesh->materials)
        if (m.alphaMode == AlphaMode::Mask) return true;
  }
  return false;
}

std::string fragmentOutput(Dialect d, bool srgb, bool alphaTest) {
  // The colour buffer is RGBA8 and linear: the encoding is applied here, as the rasterizer does.
  const std::string target = d == Dialect::Essl100 ? "gl_FragColor" : "fragColor";
  const std::string test = alphaTest ? "  if (color.a < alphaCutoff) discard;  // GL_ALPHA_TEST, glAlphaFunc(GL_GEQUAL, cutoff) (§4.1.4)\n" : "";
  return test + (srgb ? "  " + target + " = vec4(linearToSrgb(color.rgb), color.a);\n" : "  " + target + " = color;\n");
}

// render.outline (gl/outline_pass.cpp): the surface an outline sees, written to colour attachment 1
// (RGBA32F) — the unit interpolated eye normal (zero for unlit objects) and the eye depth -z_eye —
// as the rasterizer's surfaceAt computes it.
const char* const kSurfaceDeclaration =
    "layout(location = 1) out vec4 surface;  // render.outline: unit eye normal, eye depth -z_eye\n"
    "vec4 surfaceOf(vec3 n, float zEye) {\n"
    "  float len = length(n);\n"
    "  return vec4(len > 0.0 ? n / len : vec3(0.0), -zEye);\n"
    "}\n";

std::string fragmentDeclaration(Dialect d, bool alphaTest) {
  return std::string(d == Dialect::Essl100 ? "" : "layout(location = 0) out vec4 fragColor;\n") +
         (alphaTest ? "uniform float alphaCutoff;  // mask materials: alpha_cutoff; others: -1 (never discards)\n" : "");
}

// Texturing (§3.8) and the colour sum after it (§3.9), for a fragment stage with vTexcoord.
std::string textureFunctions(Dialect d) {
  const std::string sample = d == Dialect::Essl100 ? "texture2D" : "texture";
  return "// Texturing (OpenGL 2.1 §3.8): the texel at the interpolated (s, t), filtered with the texture's\n"
         "// parameters and levels, combined with the fragment's primary colour by the texture environment\n"
         "// (Table 3.22, RGBA). textureEnv: 0 no texture, 1 GL_MODULATE, 2 GL_REPLACE, 3 GL_DECAL.\n"
         "uniform sampler2D tex;  // texture unit 0\n"
         "uniform float textureEnv;\n"
         "vec4 applyTexture(vec4 cf, vec2 st) {\n"
         "  vec4 ct = " + sample + "(tex, st);\n"
         "  if (textureEnv < 0.5) return cf;\n"
         "  if (textureEnv < 1.5) return cf * ct;  // modulate: Cf Ct, Af At\n"
         "  if (textureEnv < 2.5) return ct;       // replace: Ct, At\n"
         "  return vec4(cf.rgb * (1.0 - ct.a) + ct.rgb * ct.a, cf.a);  // decal: Cf (1 - At) + Ct At, Af\n"
         "}\n";
}
std::string combineTexturedFunction(Dialect d, bool mapped) {
  const std::string sample = d == Dialect::Essl100 ? "texture2D" : "texture";
  const std::string textured = mapped ? "  vec4 t = mappedFace ? c.primary : applyTexture(c.primary, st);  // a mapped GGX face: no texture stage\n"
                                      : "  vec4 t = applyTexture(c.primary, st);\n";
  return "// The colour sum after texturing (§3.9): the textured primary plus the secondary colour's RGB, clamped;\n"
         "// then a material's emission texture (glint: Material::emissionTexture, glTF's emissiveTexture): its\n"
         "// linear texel times the emission, added and clamped. emissionFactor is 0 for runs without one.\n"
         "uniform sampler2D emissionTex;  // texture unit 1\n"
         "uniform vec3 emissionFactor;\n"
         "vec4 combineTextured(LitColor c, vec2 st) {\n" + textured +
         "  vec3 rgb = clamp(t.rgb + c.secondary.rgb, 0.0, 1.0);\n"
         "  rgb = clamp(rgb + " + sample + "(emissionTex, st).rgb * emissionFactor, 0.0, 1.0);\n"
         "  return vec4(rgb, t.a);\n"
         "}\n";
}

// GGX material maps (glint::mappedGgxInputs and mappedNormal, src/shading/lighting_model.cpp):
// sampled once at the top of main (uniform control flow, for the derivatives), then a GGX face's
// material takes its inputs from them. `shade` is the lighting function they wrap.
std::string mapsFunctions(Dialect d, bool twoSide) {
  const std::string sample = d == Dialect::Essl100 ? "texture2D" : "texture";
  std::string s =
      "// GGX material maps (glint: Material::metallicRoughnessTexture, normalTexture, occlusionTexture; the\n"
      "// base colour map is tex). Per material run mapFlags says which it has (x base colour, y metallic-\n"
      "// roughness, z normal, w occlusion: 1 or 0), mapScales their normal scale (x) and occlusion strength (y).\n"
      "uniform sampler2D metallicRoughnessTex;  // texture unit 2\n"
      "uniform sampler2D normalTex;             // texture unit 3\n"
      "uniform sampler2D occlusionTex;          // texture unit 4\n"
      "uniform vec4 mapFlags;\n"
      "uniform vec2 mapScales;\n"
      "vec4 mapBase, mapMetallicRoughness, mapNormal, mapOcclusion;  // this fragment's texels (1 where none)\n"
      "bool mappedFace = false;  // lit by shadeMapped with the maps: no texture stage after\n"
      "void sampleMaps(vec2 st) {\n"
      "  vec4 b = " + sample + "(tex, st), mr = " + sample + "(metallicRoughnessTex, st);\n"
      "  vec4 nm = " + sample + "(normalTex, st), oc = " + sample + "(occlusionTex, st);\n"
      "  mapBase = mapFlags.x > 0.5 ? b : vec4(1.0);\n"
      "  mapMetallicRoughness = mapFlags.y > 0.5 ? mr : vec4(1.0);\n"
      "  mapNormal = nm;\n"
      "  mapOcclusion = mapFlags.w > 0.5 ? oc : vec4(1.0);\n"
      "}\n"
      "// A normal map's normal: b = normalize((2 texel - 1) (s, s, 1)) in the frame T (t made perpendicular\n"
      "// to n), B = w (n x T), n; n as it is where the frame is degenerate.\n"
      "vec3 mappedNormal(vec3 n, vec4 t, vec4 texel, float scale) {\n"
      "  vec3 b = (texel.rgb * 2.0 - 1.0) * vec3(scale, scale, 1.0);\n"
      "  float bl = length(b);\n"
      "  if (!(bl > 0.0)) return n;\n"
      "  b = b / bl;\n"
      "  vec3 tt = t.xyz - n * dot(n, t.xyz);\n"
      "  float tl = length(tt);\n"
      "  if (!(tl > 0.0)) return n;\n"
      "  tt = tt / tl;\n"
      "  vec3 bt = cross(n, tt) * (t.w < 0.0 ? -1.0 : 1.0);\n"
      "  vec3 r = tt * b.x + bt * b.y + n * b.z;\n"
      "  float rl = length(r);\n"
      "  return rl > 0.0 ? r / rl : n;\n"
      "}\n"
      "LitColor shadeMapped(Material m, vec3 pEye, vec3 nEye) {\n"
      "  if (m.pbr.w > 1.5 && dot(mapFlags, vec4(1.0)) > 0.5) {  // a GGX face: the maps are its inputs\n"
      "    mappedFace = true;\n"
      "    m.baseColor = m.baseColor * mapBase;\n"
      "    m.pbr.x = m.pbr.x * mapMetallicRoughness.b;  // metallic\n"
      "    m.pbr.y = m.pbr.y * mapMetallicRoughness.g;  // roughness\n"
      "    m.pbr.z = m.pbr.z * (1.0 + mapScales.y * (mapOcclusion.r - 1.0));  // ao\n"
      "    if (mapFlags.z > 0.5) {\n";
  if (twoSide)
    s += "      vec3 front = gl_FrontFacing ? nEye : -nEye;  // perturbed facing the front, then turned back\n"
         "      vec3 n = mappedNormal(front, vTangent, mapNormal, mapScales.x);\n"
         "      nEye = gl_FrontFacing ? n : -n;\n";
  else
    s += "      nEye = mappedNormal(nEye, vTangent, mapNormal, mapScales.x);\n";
  s += "    }\n"
       "  }\n"
       "  return shade(m, pEye, nEye);\n"
       "}\n";
  return s;
}

// GLSL ES 1.00 fragment shaders may index uniform arrays by constants only, and functions may not
// return structs holding arrays: shade() is called once per material index.
std::string materialSelector(const char* array, int materials, bool colorMaterial, const std::string& shade = "shade") {
  if (colorMaterial) {  // the material with the colour applied (colorArray: the unit terms)
    const std::string side = std::string(array).substr(0, std::string(array).find("Material"));
    const std::string unit = side + "ColorMaterial";
    std::string s = std::string("LitColor shade_") + array + "(float k, vec3 pEye, vec3 nEye, vec4 c) {\n  Material m;\n";
    for (int i = 0; i < materials; ++i) {
      const std::string k = std::to_string(i);
      const std::string body = "{ m = " + std::string(array) + "[" + k + "]; applyColor(m, " + unit + "[" + k + "], c); }";
      s += std::string(i == 0 ? "  " : "  else ") + (i + 1 < materials ? "if (k < " + k + ".5) " : "") + body + "\n";
    }
    s += "  return " + shade + "(m, pEye, nEye);\n}\n";
    return s;
  }
  std::string s = std::string("LitColor shade_") + array + "(float k, vec3 pEye, vec3 nEye) {\n";
  for (int i = 0; i + 1 < materials; ++i)
    s += "  if (k < " + std::to_string(i) + ".5) return " + shade + "(" + array + "[" + std::to_string(i) + "], pEye, nEye);\n";
  s += "  return " + shade + "(" + std::string(array) + "[" + std::to_string(materials - 1) + "], pEye, nEye);\n}\n";
  return s;
}

// A lit material as a GLSL expression context: without colour material, shade(ARRAY[K], ...)
// directly; with it, a local copy with the colour applied first (statements `prep`, name `var`).
struct MaterialUse {
  std::string prep, expr;
};
MaterialUse materialUse(const char* array, const std::string& k, bool colorMaterial, const std::string& color,
                        const std::string& var) {
  const std::string a(array);
  if (!colorMaterial) return {"", a + "[" + k + "]"};
  const std::string unit = a.substr(0, a.find("Material")) + "ColorMaterial";
  return {"  Material " + var + " = " + a + "[" + k + "];\n  applyColor(" + var + ", " + unit + "[" + k + "], " + color +
              ");  // colour material, §2.14.3\n",
          var};
}

ProgramText makeProgram(const Scene& scene, const LightingShape& shape, Dialect d, Shading shading, int materials,
                        bool colorMaterial, bool textured, bool mapped, bool surface) {
  ProgramText p;
  p.mapped = mapped = mapped && shading == Shading::Phong && textured;
  p.shading = shading;
  p.name = std::string(nameOf(shading)) + (colorMaterial ? "_color_material" : "") + (textured ? "_textured" : "") +
           (mapped ? "_mapped" : "");
  p.textured = textured;
  p.materials = materials;
  p.materialIndex = materials > 1;
  p.colorMaterial = colorMaterial;
  const bool cm = colorMaterial;
  const bool twoSide = scene.lightModel.twoSide;
  const bool separate = shape.separateSpecular;
  const bool srgb = scene.image.encoding == Encoding::Srgb;
  const bool blocks = glsl::hasUniformBlocks(d);
  p.modelRows = shape.modelRows();
  p.modelCode = shape.phong && !shape.blinnPhong ? glsl::modelCode(Reflection::Phong) : 0.0f;
  if (blocks) {
    // Clustered: the lights are in the light table, and a material holds its own colours (one products entry).
    p.lightsBlockSize = shape.clustered ? 0 : shape.lights.size() * glsl::lightStride();
    p.materialsBlockSize = glsl::materialBlockSize(materials, shape.clustered ? 1 : shape.lights.size(), twoSide, cm, shape.modelRows());
  }
  const Words w = words(d);
  std::string head = describe(scene, shape, shading);
  if (textured)
    head += "// Textured (OpenGL 2.1 §3.8): the primary colour combined with the texel by textureEnv, then\n"
            "// the secondary colour added (§3.9); each material run sets textureEnv and textureMatrix and binds\n"
            "// its texture.\n";
  const std::string lighting = glsl::lightingDeclarations(shape, d, materials, twoSide, cm) + "\n" + glsl::shadeFunction(shape);

  std::string& vs = p.vertex;
  std::string& fs = p.fragment;
  if (mapped)
    head += "// Mapped (glint's GGX material maps): a GGX face's base colour, metallic, roughness, ao and normal come\n"
            "// from its maps per fragment (shadeMapped), and its colour skips the texture stage.\n";
  vs = glsl::versionHeader(d, false) + head + "\n" + attributes(d, p.materialIndex, cm, textured, mapped);
  fs = glsl::versionHeader(d, true) + head + "\n";

  if (shading == Shading::Phong) {
    const char* flatInt = d == Dialect::Essl100 ? "" : "flat ";
    const bool renormalize = scene.render.normalize == NormalizeMode::Always;
    vs += std::string(w.out) + " vec3 vPosEye;     // eye space\n" + w.out + " vec3 vNormalEye;  // eye space" +
          (renormalize ? ", unit at the vertices\n" : ", as the normal matrix leaves it\n");
    if (p.materialIndex) vs += std::string(flatInt) + w.out + " float vMaterial;  // the provoking vertex's material\n";
    if (cm) vs += std::string(w.out) + " vec4 vColor;  // colour material: interpolated, applied per fragment\n";
    if (textured) vs += std::string(w.out) + " vec2 vTexcoord;  // perspective-correct\n";
    if (mapped) vs += std::string(w.out) + " vec4 vTangent;  // eye space (by the modelview), w as given\n";
    vs += "\nvoid main() {\n" + vertexPrologue(scene.render.normalize) + "  vPosEye = pEye;\n  vNormalEye = n;\n";
    if (mapped) vs += "  vTangent = vec4((eyeFromObject * vec4(tangent.xyz, 0.0)).xyz, tangent.w);\n";
    if (p.materialIndex) vs += "  vMaterial = materialIndex;\n";
    if (cm) vs += "  vColor = color;\n";
    if (textured) vs += kTexcoordStatement;
    vs += "}\n";

    if (shape.deferred && !textured && !mapped) {
      std::string& g = p.gbufferFragment;
      g = glsl::versionHeader(d, true) + "// glint: the G-buffer pass of render.gl.lighting \"deferred\" for " + p.name +
          " objects: what the\n// lighting pass (deferred.frag) needs to light the fragment as " + p.name + ".frag would.\n\n"
          "in vec3 vPosEye;\nin vec3 vNormalEye;\n";
      if (p.materialIndex) g += "flat in float vMaterial;\n";
      if (cm) g += "in vec4 vColor;\n";
      g += "layout(location = 0) out vec4 gPosition;  // xyz: eye position; w: window depth\n"
           "layout(location = 1) out vec4 gNormal;    // xyz: the interpolated normal as it is; w: 1 front face, 0 back\n"
           "layout(location = 2) out vec4 gColor;     // colour material's colour\n"
           "layout(location = 3) out vec4 gMaterial;  // x: the object's first texel in materialTable; y: material index; w: 1\n"
           "uniform float materialBase;\n\n"
           "void main() {\n"
           "  gPosition = vec4(vPosEye, gl_FragCoord.z);\n"
           "  gNormal = vec4(vNormalEye, gl_FrontFacing ? 1.0 : 0.0);\n";
      g += cm ? "  gColor = vColor;\n" : "  gColor = vec4(0.0);\n";
      g += std::string("  gMaterial = vec4(materialBase, ") + (p.materialIndex ? "vMaterial" : "0.0") + ", 0.0, 1.0);\n}\n";
    }
    fs += std::string(w.fragIn) + " vec3 vPosEye;\n" + w.fragIn + " vec3 vNormalEye;\n";
    if (p.materialIndex) fs += std::string(flatInt) + w.fragIn + " float vMaterial;\n";
    if (cm) fs += std::string(w.fragIn) + " vec4 vColor;\n";
    if (textured) fs += std::string(w.fragIn) + " vec2 vTexcoord;\n";
    if (mapped) fs += std::string(w.fragIn) + " vec4 vTangent;\n";
    fs += fragmentDeclaration(d, sceneHasMask(scene)) + (surface ? kSurfaceDeclaration : "") + "\n" + lighting + "\n" +
          (shape.clustered ? glsl::clusterSelectFunction(true) + "\n" : "") + glsl::combineFunction();
    if (textured) fs += "\n" + textureFunctions(d);
    if (mapped) fs += "\n" + mapsFunctions(d, twoSide);
    if (textured) fs += combineTexturedFunction(d, mapped);
    if (scene.fog) fs += "\n" + glsl::fogFunctions(*scene.fog);
    if (srgb) fs += "\n" + glsl::srgbFunction();
    const std::string shadeName = mapped ? "shadeMapped" : "shade";
    std::string shadeFront, shadeBack;
    std::string prep;  // colour material: the fragment's materials with its colour applied
    if (p.materialIndex && d == Dialect::Essl100) {
      fs += "\n" + materialSelector("frontMaterial", materials, cm, shadeName);
      if (twoSide) fs += materialSelector("backMaterial", materials, cm, shadeName);
      shadeFront = "shade_frontMaterial(vMaterial, vPosEye, ";  // colour material: the colour after the normal
      shadeBack = "shade_backMaterial(vMaterial, vPosEye, ";
    } else {
      const std::string k = p.materialIndex ? "int(vMaterial)" : "0";
      const MaterialUse f = materialUse("frontMaterial", k, cm, "vColor", "front");
      shadeFront = shadeName + "(" + f.expr + ", vPosEye, ";
      prep += f.prep;
      if (twoSide) {
        const MaterialUse b = materialUse("backMaterial", k, cm, "vColor", "back");
        shadeBack = shadeName + "(" + b.expr + ", vPosEye, ";
        prep += b.prep;
      }
    }
    const std::string tail = cm && p.materialIndex && d == Dialect::Essl100 ? ", vColor)" : ")";
    fs += "\nvoid main() {\n" + prep;
    if (shape.clustered) fs += "  lightList = fragmentLights(-vPosEye.z);  // this fragment's cluster\n";
    if (mapped) fs += "  sampleMaps(vTexcoord);\n";
    if (renormalize)
      fs += "  // Phong: light the fragment with the interpolated, renormalized normal.\n"
            "  vec3 n = vNormalEye;\n"
            "  float len = length(n);\n"
            "  n = len > 0.0 ? n / len : vec3(0.0);\n";
    else
      fs += "  // Phong: light the fragment with the interpolated normal as it is (render.normalize \"" +
            std::string(nameOf(scene.render.normalize)) + "\": no renormalization).\n"
            "  vec3 n = vNormalEye;\n";
    if (twoSide)
      // if/else, not ?: : WebGL (and GLSL ES 1.00 strictly read) allow no ternary on structs.
      fs += "  // Two-sided lighting: back faces take the back material and the negated normal.\n"
            "  LitColor lit;\n"
            "  if (gl_FrontFacing) lit = " + shadeFront + "n" + tail + ";\n"
            "  else lit = " + shadeBack + "-n" + tail + ";\n";
    else
      fs += "  LitColor lit = " + shadeFront + "n" + tail + ";\n";
    fs += textured ? "  vec4 color = combineTextured(lit, vTexcoord);  // textured, then the colour sum (§3.9)\n"
                   : "  vec4 color = combine(lit);\n";
    if (scene.fog) fs += fogStatement("abs(vPosEye.z)");  // the fog coordinate |z_eye|
    if (surface) fs += "  surface = surfaceOf(vNormalEye, vPosEye.z);\n";
    fs += fragmentOutput(d, srgb, sceneHasMask(scene)) + "}\n";
    return p;
  }

  // Flat and Gouraud: lit per vertex; the colours are interpolated (or taken from the provoking
  // vertex) and summed per fragment.
  const std::string q = shading == Shading::Flat ? "flat " : "";
  std::vector<std::string> outs = {"vFrontPrimary"};
  if (separate) outs.push_back("vFrontSecondary");
  if (twoSide) {
    outs.push_back("vBackPrimary");
    if (separate) outs.push_back("vBackSecondary");
  }
  vs += lighting + "\n" + (shape.clustered ? glsl::clusterSelectFunction(false) + "\n" : "");
  for (const std::string& o : outs) vs += q + w.out + " vec4 " + o + ";\n";
  // The fog coordinate is interpolated (never flat: every fragment gets its own), §3.10.
  if (scene.fog) vs += std::string(w.out) + " float vFogCoord;  // |z_eye|\n";
  // Texture coordinates are interpolated perspective-correctly, flat shading or not (§3.8).
  if (textured) vs += std::string(w.out) + " vec2 vTexcoord;\n";
  if (surface) vs += std::string(w.out) + " vec3 vSurfaceNormal;  // render.outline: interpolated, never flat\n" + w.out + " float vSurfaceZ;\n";
  vs += "\nvoid main() {\n" + vertexPrologue(scene.render.normalize);
  if (surface) vs += "  vSurfaceNormal = n;\n  vSurfaceZ = pEye.z;\n";
  if (scene.fog) vs += "  vFogCoord = abs(pEye.z);\n";
  if (textured) vs += kTexcoordStatement;
  if (shape.clustered) vs += "  lightList = vertexLights(gl_Position, -pEye.z);  // this vertex's cluster, or every light\n";
  const std::string k = p.materialIndex ? "int(materialIndex)" : "0";
  const MaterialUse fm = materialUse("frontMaterial", k, cm, "color", "frontM");
  vs += fm.prep + "  LitColor front = shade(" + fm.expr + ", pEye, n);\n  vFrontPrimary = front.primary;\n";
  if (separate) vs += "  vFrontSecondary = front.secondary;\n";
  if (twoSide) {
    const MaterialUse bm = materialUse("backMaterial", k, cm, "color", "backM");
    vs += bm.prep + "  LitColor back = shade(" + bm.expr + ", pEye, -n);  // two-sided: negated normal\n"
          "  vBackPrimary = back.primary;\n";
    if (separate) vs += "  vBackSecondary = back.secondary;\n";
  }
  vs += "}\n";

  for (const std::string& o : outs) fs += q + w.fragIn + " vec4 " + o + ";\n";
  if (scene.fog) fs += std::string(w.fragIn) + " float vFogCoord;\n";
  if (textured) fs += std::string(w.fragIn) + " vec2 vTexcoord;\n";
  if (surface) fs += std::string(w.fragIn) + " vec3 vSurfaceNormal;\n" + w.fragIn + " float vSurfaceZ;\n";
  fs += fragmentDeclaration(d, sceneHasMask(scene)) + (surface ? kSurfaceDeclaration : "") + "\n" + glsl::litColorDeclaration() +
        glsl::combineFunction();
  if (textured) fs += "\n" + textureFunctions(d) + combineTexturedFunction(d, false);
  if (scene.fog) fs += "\n" + glsl::fogFunctions(*scene.fog);
  if (srgb) fs += "\n" + glsl::srgbFunction();
  fs += "\nvoid main() {\n";
  const std::string frontSecondary = separate ? "vFrontSecondary" : "vec4(0.0)";
  const std::string backSecondary = separate ? "vBackSecondary" : "vec4(0.0)";
  if (twoSide)
    fs += "  // Two-sided lighting: the colours lit for the polygon's facing.\n"
          "  LitColor lit;\n"
          "  if (gl_FrontFacing) lit = LitColor(vFrontPrimary, " + frontSecondary + ");\n"
          "  else lit = LitColor(vBackPrimary, " + backSecondary + ");\n";
  else
    fs += "  LitColor lit = LitColor(vFrontPrimary, " + frontSecondary + ");\n";
  if (textured)
    fs += std::string("  vec4 color = combineTextured(lit, vTexcoord);  // textured") +
          (separate ? ", then the separate specular colour added (§3.9)" : " (single colour: the whole lit colour is primary)") + "\n";
  else
    fs += std::string("  vec4 color = combine(lit);") + (separate ? "  // separate specular: summed per fragment (§3.9)" : "") +
          "\n";
  if (scene.fog) fs += fogStatement("vFogCoord");
  if (surface) fs += "  surface = surfaceOf(vSurfaceNormal, vSurfaceZ);\n";
  fs += fragmentOutput(d, srgb, sceneHasMask(scene)) + "}\n";
  return p;
}

// An unlit object (lighting off, as glDisable(GL_LIGHTING)): the vertex colour as it is, the same
// on both sides, interpolated (Gouraud) or the provoking vertex's (flat) — the rasterizer's
// `!st.lit` vertex stage. The colours are not clamped before `exposure` scales them, so that a
// radiance over 1 can be exposed into range before the 8-bit colour buffer clamps it.
ProgramText makeUnlitProgram(const Scene& scene, Dialect d, Shading shading, bool textured, bool surface) {
  ProgramText p;
  p.shading = shading;
  p.lit = false;
  p.textured = textured;
  p.name = std::string("unlit_") + nameOf(shading) + (textured ? "_textured" : "");
  const bool srgb = scene.image.encoding == Encoding::Srgb;
  const Words w = words(d);
  const std::string q = shading == Shading::Flat ? "flat " : "";
  std::string head = "// glint: unlit (lighting off, as glDisable(GL_LIGHTING)): the vertex colours as they are, ";
  head += shading == Shading::Flat ? "flat (provoking vertex: the last).\n" : "interpolated (Gouraud shading).\n";
  head += "// Generated from the scene; uniform values: uniforms.json. ";
  head += srgb ? "sRGB output.\n" : "Linear output.\n";

  std::string& vs = p.vertex;
  std::string& fs = p.fragment;
  vs = glsl::versionHeader(d, false) + head + "\n" + attribute(d, kPositionLocation, "vec3", "position", "object space") +
       attribute(d, kColorLocation, "vec4", "color", "linear RGBA, unclamped (objects without vertex colours: a constant)") +
       (textured ? attribute(d, kTexcoordLocation, "vec2", "texcoord", "(s, t) (meshes without texture coordinates: (0, 0))") : "") +
       "\nuniform mat4 clipFromObject;  // projection * modelview\n" + (textured ? kTextureMatrixDeclaration : "") +
       (scene.fog || surface ? "uniform mat4 eyeFromObject;   // modelview (for the fog coordinate, the outline's depth)\n" : "") +
       "\n" + q + w.out + " vec4 vColor;\n" + (scene.fog ? std::string(w.out) + " float vFogCoord;  // |z_eye|\n" : std::string()) +
       (surface ? std::string(w.out) + " float vSurfaceZ;  // render.outline\n" : std::string()) +
       (textured ? std::string(w.out) + " vec2 vTexcoord;  // perspective-correct\n" : std::string()) +
       "\nvoid main() {\n"
       "  gl_Position = clipFromObject * vec4(position, 1.0);\n"
       "  vColor = color;  // no lighting: the same colour on both sides\n" +
       (textured ? kTexcoordStatement : "") +
       (scene.fog ? "  vFogCoord = abs((eyeFromObject * vec4(position, 1.0)).z);\n" : "") +
       (surface ? "  vSurfaceZ = (eyeFromObject * vec4(position, 1.0)).z;\n" : "") + "}\n";
  fs = glsl::versionHeader(d, true) + head + "\n" + q + w.fragIn + " vec4 vColor;\n" +
       (scene.fog ? std::string(w.fragIn) + " float vFogCoord;\n" : std::string()) +
       (textured ? std::string(w.fragIn) + " vec2 vTexcoord;\n" : std::string()) +
       (surface ? std::string(w.fragIn) + " float vSurfaceZ;\n" : std::string()) + fragmentDeclaration(d, sceneHasMask(scene)) +
       (surface ? kSurfaceDeclaration : "") + "\nuniform vec4 exposure;  // (e, e, e, 1): image.exposure when every object is unlit, else (1, 1, 1, 1)\n";
  if (textured) fs += "\n" + textureFunctions(d);
  if (scene.fog) fs += "\n" + glsl::fogFunctions(*scene.fog);
  if (srgb) fs += "\n" + glsl::srgbFunction();
  fs += "\nvoid main() {\n";
  // Textured: the colour as it is (unclamped, as the rasterizer keeps unlit colours) is the
  // primary colour the texture environment combines with; fog and exposure follow.
  const std::string base = textured ? "base" : "vColor";
  if (textured) fs += "  vec4 base = applyTexture(vColor, vTexcoord);  // texturing, §3.8\n";
  if (scene.fog)
    fs += "  // Fog on the unclamped colour (the rasterizer's), then exposed and clamped.\n"
          "  vec4 color = vec4(applyFog(fogFactor(vFogCoord), " + base + ".rgb), " + base + ".a);\n"
          "  color = clamp(color * exposure, 0.0, 1.0);\n";
  else
    fs += "  // Exposed first, then clamped as the 8-bit colour buffer (and glint's encoder) clamps.\n"
          "  vec4 color = clamp(" + base + " * exposure, 0.0, 1.0);\n";
  if (surface) fs += "  surface = vec4(0.0, 0.0, 0.0, -vSurfaceZ);  // unlit: no normal\n";
  fs += fragmentOutput(d, srgb, sceneHasMask(scene)) + "}\n";
  return p;
}

std::vector<float> matrixValue(const glm::mat4& m) {
  std::vector<float> v;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) v.push_back(m[c][r]);
  return v;
}
std::vector<float> matrixValue(const glm::mat3& m) {
  std::vector<float> v;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) v.push_back(m[c][r]);
  return v;
}

// A float as the double of its shortest decimal text, so that the JSON prints 0.1 for 0.1f
// (not 0.10000000149011612) and reads back to the same float.
double shortest(float f) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf - 1, f);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

// JSON with one key per line but arrays of numbers on one line, so matrices and colours read as rows.
void dumpJson(const nlohmann::ordered_json& j, std::string& out, int indent) {
  const std::string pad(std::size_t(indent) * 2, ' '), inner(std::size_t(indent + 1) * 2, ' ');
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    std::size_t i = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++i) {
      out += inner + nlohmann::ordered_json(it.key()).dump() + ": ";
      dumpJson(it.value(), out, indent + 1);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += pad + "}";
  } else if (j.is_array()) {
    const bool flat = std::all_of(j.begin(), j.end(), [](const auto& e) { return e.is_primitive(); });
    if (flat || j.empty()) {
      out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + j[i].dump();
      out += "]";
      return;
    }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += inner;
      dumpJson(j[i], out, indent + 1);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += pad + "]";
  } else {
    out += j.dump();
  }
}

}  // namespace

const char* dialectName(Dialect d) {
  switch (d) {
    case Dialect::Glsl330: return "330";
    case Dialect::Essl300: return "300es";
    case Dialect::Essl100: return "100";
  }
  return "";
}

float textureEnvValue(TextureEnv env) {
  switch (env) {
    case TextureEnv::Modulate: return 1.0f;
    case TextureEnv::Replace: return 2.0f;
    case TextureEnv::Decal: return 3.0f;
  }
  return kTextureEnvOff;
}

namespace {

// Material `material` of an object as it is drawn: its mesh's when lit with them, else its own.
const Material& drawnMaterial(const Object& object, std::size_t material) {
  const bool mesh = object.useMeshMaterials && object.mesh && object.mesh->hasMaterials();
  return mesh && material < object.mesh->materials.size() ? object.mesh->materials[material] : object.material;
}

}  // namespace

const Texture* materialTexture(const Object& object, std::size_t material) {
  const Material& m = drawnMaterial(object, material);
  return m.texture && m.texture->image && !m.texture->image->levels.empty() ? &*m.texture : nullptr;
}

const Texture* materialEmissionTexture(const Object& object, std::size_t material) {
  if (!object.lighting) return nullptr;
  const Material& m = drawnMaterial(object, material);
  return m.emissionTexture && m.emissionTexture->image && !m.emissionTexture->image->levels.empty() ? &*m.emissionTexture
                                                                                                     : nullptr;
}

glm::vec3 materialEmissionFactor(const Scene& scene, const Object& object, std::size_t material) {
  if (!materialEmissionTexture(object, material)) return glm::vec3(0.0f);
  const Material& m = drawnMaterial(object, material);
  return emissionFactor(m, m.reflection.value_or(scene.render.reflection));
}

MaterialMaps objectMaterialMaps(const Object& object, std::size_t material) {
  if (!object.lighting) return {};
  return materialMaps(drawnMaterial(object, material));
}

bool objectTextured(const Object& object) {
  const bool mesh = object.useMeshMaterials && object.mesh && object.mesh->hasMaterials();
  const std::size_t n = mesh ? object.mesh->materials.size() : 1;
  for (std::size_t k = 0; k < n; ++k)
    if (materialTexture(object, k) || materialEmissionTexture(object, k)) return true;
  return false;
}

namespace {

// The scene materials an object's prepared materials come from (ObjectFrame::front and back).
std::vector<const Material*> sourceMaterials(const ObjectFrame& o, bool back) {
  std::vector<const Material*> out;
  if (o.meshMaterials) {
    for (const Material& m : o.mesh->materials) out.push_back(&m);
  } else {
    out.push_back(back ? &o.object->back() : &o.object->material);
  }
  return out;
}

}  // namespace

namespace {

// Whether an object is drawn with a mapped program: lit with Phong shading and some material
// (front's maps) both mapped and lit by GGX on a face.
bool objectMapped(const ObjectFrame& o) {
  if (!o.lit || o.shading != Shading::Phong) return false;
  for (std::size_t k = 0; k < o.front.size(); ++k) {
    const bool ggx = o.front[k].reflection == Reflection::Ggx || (k < o.back.size() && o.back[k].reflection == Reflection::Ggx);
    if (ggx && objectMaterialMaps(*o.object, k).any()) return true;
  }
  return false;
}

}  // namespace

namespace {

// A scene whose one light is white in all three colours: its prepared materials' products[0] are
// the materials' own a_m, d_m, s_m (x * 1 is exact), which the clustered shade() multiplies by each
// light's colours; everything else prepared (scene colour, shininess, GGX and toon rows, colour
// material's base and unit terms) does not depend on the lights.
Scene withWhiteLight(const Scene& scene) {
  Scene s = scene;
  Light white;
  white.ambient = white.diffuse = white.specular = glm::vec4(1.0f);
  s.lights = {white};
  return s;
}

}  // namespace

namespace {

// render.gl.lighting "deferred": the lighting pass over the G-buffer, one full-screen triangle. Per
// pixel it reads what the G-buffer stage wrote, the object's material from the material table (its
// Materials block as texels, after a header: material count, colour material, model rows, model
// code), and then does what the Phong fragment stage does after interpolation: colour material,
// the renormalized normal, two-sided lighting, shade() over the pixel's cluster, the colour sum,
// fog, the surface for outlines, the encoding. The depth it writes is the G-buffer's.
void makeDeferredProgram(const Scene& scene, const LightingShape& shape, bool surface, SceneShaders& out) {
  const Dialect d = Dialect::Glsl330;
  const bool twoSide = scene.lightModel.twoSide;
  const bool srgb = scene.image.encoding == Encoding::Srgb;
  const bool rows = shape.modelRows();
  out.deferredVertex = glsl::versionHeader(d, false) +
                       "// glint: render.gl.lighting \"deferred\", the lighting pass: one triangle covering the viewport.\n"
                       "void main() {\n"
                       "  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);\n"
                       "  gl_Position = vec4(p, 0.0, 1.0);\n"
                       "}\n";
  std::string& fs = out.deferredFragment;
  fs = glsl::versionHeader(d, true) + describe(scene, shape, Shading::Phong) +
       "// Deferred: the lighting pass over the G-buffer (the Phong objects without textures drew it).\n\n";
  fs += "uniform sampler2D gPosition;  // xyz: eye position; w: window depth\n"
        "uniform sampler2D gNormal;    // xyz: interpolated normal; w: 1 front face\n"
        "uniform sampler2D gColor;     // colour material's colour\n"
        "uniform sampler2D gMaterial;  // x: the object's first texel in materialTable; y: material index; w: 1 where covered\n"
        "uniform samplerBuffer materialTable;  // per object: (materials, colour material, model rows, model code), then its Materials block\n";
  fs += fragmentDeclaration(d, false) + (surface ? kSurfaceDeclaration : "") + "\n" +
        glsl::lightingDeclarations(shape, d, 1, twoSide, true) + "\n" + glsl::shadeFunction(shape) + "\n" +
        glsl::clusterSelectFunction(true) + "\n" + glsl::combineFunction();
  if (scene.fog) fs += "\n" + glsl::fogFunctions(*scene.fog);
  if (srgb) fs += "\n" + glsl::srgbFunction();
  // A struct Material from the table: its rows in declaration order; a program without model rows
  // has one reflection model (the header's code) and no GGX or toon values.
  fs += "\nMaterial readMaterial(int at, bool withRows, float code, bool unit) {\n"
        "  Material m;\n"
        "  m.sceneColor = texelFetch(materialTable, at);\n"
        "  m.shininess = texelFetch(materialTable, at + 1);\n"
        "  m.products[0].ambient = texelFetch(materialTable, at + 2);\n"
        "  m.products[0].diffuse = texelFetch(materialTable, at + 3);\n"
        "  m.products[0].specular = texelFetch(materialTable, at + 4);\n";
  if (rows)
    fs += "  if (withRows) {\n"
          "    m.baseColor = texelFetch(materialTable, at + 5);\n"
          "    m.pbr = texelFetch(materialTable, at + 6);\n"
          "    m.emissive = texelFetch(materialTable, at + 7);\n"
          "    m.ambient = texelFetch(materialTable, at + 8);\n"
          "  } else {\n"
          "    m.baseColor = unit ? vec4(0.0) : vec4(1.0);\n"
          "    m.pbr = unit ? vec4(0.0) : vec4(0.0, 0.5, 1.0, code);\n"
          "    m.emissive = vec4(0.0);\n"
          "    m.ambient = vec4(0.0);\n"
          "  }\n";
  fs += "  return m;\n}\n";
  fs += "\nvoid main() {\n"
        "  ivec2 px = ivec2(gl_FragCoord.xy);\n"
        "  vec4 gm = texelFetch(gMaterial, px, 0);\n"
        "  if (gm.w < 0.5) discard;  // no deferred surface here\n"
        "  vec4 gp = texelFetch(gPosition, px, 0), gn = texelFetch(gNormal, px, 0), gc = texelFetch(gColor, px, 0);\n"
        "  int base = int(gm.x), k = int(gm.y);\n"
        "  vec4 head = texelFetch(materialTable, base);\n"
        "  int count = int(head.x);\n"
        "  bool withRows = head.z > 0.5;\n"
        "  int stride = withRows ? 9 : 5;\n";
  fs += twoSide ? "  bool front = gn.w > 0.5;  // two-sided: back faces take the back material and the negated normal\n"
                  "  int side = front ? 0 : count;\n"
                  "  int sides = 2;\n"
                : "  bool front = true;\n  int side = 0;\n  int sides = 1;\n";
  fs += "  Material m = readMaterial(base + 1 + (side + k) * stride, withRows, head.w, false);\n"
        "  if (head.y > 0.5) applyColor(m, readMaterial(base + 1 + (count * sides + side + k) * stride, withRows, 0.0, true), gc);  // §2.14.3\n"
        "  lightList = fragmentLights(-gp.z);  // this pixel's cluster\n";
  if (scene.render.normalize == NormalizeMode::Always)
    fs += "  vec3 n = gn.xyz;\n  float len = length(n);\n  n = len > 0.0 ? n / len : vec3(0.0);\n";
  else
    fs += "  vec3 n = gn.xyz;\n";
  fs += "  LitColor lit = shade(m, gp.xyz, front ? n : -n);\n"
        "  vec4 color = combine(lit);\n";
  if (scene.fog) fs += fogStatement("abs(gp.z)");
  if (surface) fs += "  surface = surfaceOf(gn.xyz, gp.z);\n";
  fs += "  gl_FragDepth = gp.w;  // the surface's own depth, for the objects drawn forward after\n";
  fs += fragmentOutput(d, srgb, false) + "}\n";
}

}  // namespace

SceneShaders generateSceneShaders(const Scene& scene, Dialect dialect, bool surface, const ShadowMaps* shadows, GlLighting mode) {
  const bool clustered = mode != GlLighting::Forward;
  SceneShaders out;
  out.dialect = dialect;
  out.clustered = clustered;
  // The rasterizer's set-up (shading/frame.h): the same matrices and prepared materials.
  const Scene white = clustered ? withWhiteLight(scene) : Scene{};
  const Frame frame = makeFrame(clustered ? white : scene, sceneView(scene));
  const LightingState sceneLighting = clustered ? makeLightingState(scene, frame.eyeFromWorld) : LightingState{};
  // The materials are prepared against `lighting`; the lights themselves are sceneLighting's.
  const LightingState& lighting = frame.lighting;
  const LightingState& lights = clustered ? sceneLighting : lighting;
  LightingShape shape = glsl::shapeOf(lights);
  shape.clustered = clustered;
  shape.deferred = mode == GlLighting::Deferred;
  if (shadows) {
    GLINT_CHECK(shadows->lightCount() == shape.lights.size());
    int view = 0;
    for (std::size_t i = 0; i < shape.lights.size(); ++i) {
      const LightShadow& ls = shadows->light(i);
      if (!ls.on) continue;
      shape.lights[i].shadowView = view;
      shape.lights[i].shadowCube = ls.cube;
      view += int(ls.views.size());
    }
    shape.shadowViews = view;
    shape.shadowMap = shadows->settings();
  }
  const bool twoSide = scene.lightModel.twoSide;
  if (clustered) {
    for (std::size_t i = 0; i < lights.lights.size(); ++i) glsl::appendClusterLight(out.lightTable, lights.lights[i], shape.lights[i]);
    out.eyeLights = lights.lights;
  } else {
    out.lights = glsl::lightUniforms(lighting, dialect);
  }

  // Lit programs per shading and colour material: the largest material count among their objects.
  // (shading, colour material, textured, mapped)
  using LitKey = std::tuple<Shading, bool, bool, bool>;
  using UnlitKey = std::pair<Shading, bool>;
  std::map<LitKey, int> materialsPerShading;
  std::map<LitKey, LightingShape> programShapes;  // the lighting shape with the models of its objects' materials
  std::map<UnlitKey, bool> unlitShadings;  // the shadings of unlit objects (flat, Gouraud), textured or not
  bool litFlat = false, unlitFlat = false;
  auto textured = [&](const ObjectFrame& o) { return objectTextured(*o.object) || objectMapped(o); };
  for (const ObjectFrame& o : frame.objects) {
    if (!o.lit) {
      unlitShadings[{o.shading, textured(o)}] = true;
      unlitFlat = unlitFlat || o.shading == Shading::Flat;
      continue;
    }
    const LitKey key{o.shading, o.colorMaterial, textured(o), objectMapped(o)};
    int& m = materialsPerShading[key];
    m = std::max(m, int(o.front.size()));
    litFlat = litFlat || o.shading == Shading::Flat;
    // The program shades each material with its own reflection model (PreparedMaterial::reflection).
    auto [it, fresh] = programShapes.try_emplace(key, shape);
    if (fresh) it->second.blinnPhong = it->second.phong = it->second.ggx = false;
    for (const PreparedMaterial& pm : o.front) it->second.use(pm.reflection);
    if (twoSide)
      for (const PreparedMaterial& pm : o.back) it->second.use(pm.reflection);
  }
  if (dialect == Dialect::Essl100 && (litFlat || unlitFlat))
    throw Error("", "", "GLSL ES 1.00 has no flat interpolation: flat shading needs --glsl 330 or 300es (or --shading gouraud|phong)");

  std::map<LitKey, std::size_t> programIndex;
  std::vector<LightingShape> shapeOfProgram;  // per lit program (they come first)
  std::map<UnlitKey, std::size_t> unlitProgramIndex;
  for (bool mp : {false, true})
    for (bool tex : {false, true})
      for (bool cm : {false, true})
        for (Shading s : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
          const LitKey key{s, cm, tex, mp};
          auto it = materialsPerShading.find(key);
          if (it == materialsPerShading.end()) continue;
          programIndex[key] = out.programs.size();
          shapeOfProgram.push_back(programShapes.at(key));
          out.programs.push_back(makeProgram(scene, shapeOfProgram.back(), dialect, s, it->second, cm, tex, mp, surface));
        }
  for (bool tex : {false, true})
    for (Shading s : {Shading::Flat, Shading::Gouraud}) {
      if (!unlitShadings.count({s, tex})) continue;
      unlitProgramIndex[{s, tex}] = out.programs.size();
      out.programs.push_back(makeUnlitProgram(scene, dialect, s, tex, surface));
    }
  // Deferred: one lighting pass for every G-buffer program, with each reflection model they use.
  if (shape.deferred) {
    LightingShape deferredShape = shape;
    deferredShape.blinnPhong = deferredShape.phong = deferredShape.ggx = deferredShape.toon = false;
    bool any = false;
    for (std::size_t i = 0; i < shapeOfProgram.size(); ++i) {
      if (out.programs[i].gbufferFragment.empty()) continue;
      const LightingShape& ps = shapeOfProgram[i];
      deferredShape.blinnPhong |= ps.blinnPhong, deferredShape.phong |= ps.phong, deferredShape.ggx |= ps.ggx, deferredShape.toon |= ps.toon;
      any = true;
    }
    if (any) makeDeferredProgram(scene, deferredShape, surface, out);
  }
  // Without a lit program nothing reads the lights: none are listed (no block to fill).
  if (materialsPerShading.empty() && !unlitShadings.empty()) out.lights.clear();
  const bool allUnlit = !frame.objects.empty() && unlitShadings.size() > 0 && materialsPerShading.empty();
  out.framebufferExposure = allUnlit && scene.image.exposure > 0.0f ? scene.image.exposure : 1.0f;
  const float e = out.framebufferExposure;

  for (const ObjectFrame& o : frame.objects) {
    ObjectUniforms u;
    if (!o.lit) {
      u.program = unlitProgramIndex.at({o.shading, textured(o)});
      u.meshColors = o.mesh && !o.mesh->colors.empty() && o.mesh->colors.size() == o.mesh->positions.size();
      u.color = o.object->material.diffuse;  // the rasterizer's colour for a mesh without (matching) colours
      u.uniforms.push_back({"clipFromObject", "mat4", matrixValue(o.clipFromObject), "", 0});
      if (scene.fog || surface) u.uniforms.push_back({"eyeFromObject", "mat4", matrixValue(o.eyeFromObject), "", 0});
      u.uniforms.push_back({"exposure", "vec4", {e, e, e, 1.0f}, "", 0});
      out.objects.push_back(std::move(u));
      continue;
    }
    u.program = programIndex.at({o.shading, o.colorMaterial, textured(o), objectMapped(o)});
    u.meshMaterials = o.meshMaterials;
    if (o.colorMaterial) {
      u.meshColors = o.colors != nullptr;
      u.color = o.color;
    }
    u.uniforms.push_back({"clipFromObject", "mat4", matrixValue(o.clipFromObject), "", 0});
    u.uniforms.push_back({"eyeFromObject", "mat4", matrixValue(o.eyeFromObject), "", 0});
    u.uniforms.push_back({"normalFromObject", "mat3", matrixValue(o.normalFromObject), "", 0});
    const int materials = out.programs[u.program].materials;
    const std::vector<PreparedMaterial> none;
    const std::size_t n = lighting.lights.size();
    // Programs with model rows: each material's reflection model and GGX values; a GGX material's
    // GL terms become the lights' radiances (glsl::ggxLightTerms).
    const bool rows = shapeOfProgram[u.program].modelRows();
    const std::vector<const Material*> frontSource = sourceMaterials(o, false), backSource = sourceMaterials(o, true);
    auto modelRowsOf = [&](const std::vector<const Material*>& source, std::size_t k, Reflection r) {
      return glsl::modelRows(lighting, k < source.size() ? *source[k] : Material{}, r);
    };
    if (o.colorMaterial) {  // base terms where the materials go, unit terms after them
      const ColorMaterial cmat = colorMaterialOf(*o.object, scene.lightModel);
      PreparedMaterial zero;  // a GGX material's unit GL terms: the colour changes none of them
      zero.sceneColor = glm::vec3(0.0f);
      zero.alpha = zero.shininess = 0.0f;
      zero.products.assign(n, {glm::vec3(0.0f), glm::vec3(0.0f), glm::vec3(0.0f)});
      std::vector<PreparedMaterial> frontBase, backBase, frontUnit, backUnit;
      std::vector<glsl::ModelRows> frontBaseRows, backBaseRows, frontUnitRows, backUnitRows;
      auto terms = [&](const std::vector<ColorMaterialTerms>& list, const std::vector<const Material*>& source, bool back,
                       std::vector<PreparedMaterial>& base, std::vector<PreparedMaterial>& unit,
                       std::vector<glsl::ModelRows>& baseRows, std::vector<glsl::ModelRows>& unitRows) {
        const ColorMaterialMode mode = (back ? cmat.face != Face::Front : cmat.face != Face::Back) ? cmat.mode : ColorMaterialMode::None;
        for (std::size_t k = 0; k < list.size(); ++k) {
          const ColorMaterialTerms& t = list[k];
          const bool ggx = t.base.reflection == Reflection::Ggx;
          const glsl::ColorModelRows r = glsl::colorModelRows(modelRowsOf(source, k, t.base.reflection), ggx, mode);
          base.push_back(ggx ? glsl::ggxLightTerms(lighting, r.base) : t.base);
          unit.push_back(ggx ? zero : t.unit);
          baseRows.push_back(r.base);
          unitRows.push_back(r.unit);
        }
      };
      terms(o.frontTerms, frontSource, false, frontBase, frontUnit, frontBaseRows, frontUnitRows);
      terms(o.backTerms, backSource, true, backBase, backUnit, backBaseRows, backUnitRows);
      for (UniformValue& v : glsl::materialUniforms(frontBase, twoSide ? backBase : none, materials, n, dialect,
                                                    rows ? &frontBaseRows : nullptr, rows && twoSide ? &backBaseRows : nullptr))
        u.uniforms.push_back(std::move(v));
      for (UniformValue& v : glsl::colorMaterialUniforms(frontUnit, backUnit, materials, n, twoSide, dialect,
                                                         rows ? &frontUnitRows : nullptr, rows ? &backUnitRows : nullptr))
        u.uniforms.push_back(std::move(v));
    } else {
      std::vector<PreparedMaterial> front = o.front, back = o.back;
      std::vector<glsl::ModelRows> frontRows, backRows;
      auto prepare = [&](std::vector<PreparedMaterial>& list, const std::vector<const Material*>& source,
                         std::vector<glsl::ModelRows>& out) {
        for (std::size_t k = 0; k < list.size(); ++k) {
          out.push_back(modelRowsOf(source, k, list[k].reflection));
          if (list[k].reflection == Reflection::Ggx) list[k] = glsl::ggxLightTerms(lighting, out.back());
        }
      };
      prepare(front, frontSource, frontRows);
      prepare(back, backSource, backRows);
      for (UniformValue& v : glsl::materialUniforms(front, twoSide ? back : none, materials, n, dialect,
                                                    rows ? &frontRows : nullptr, rows && twoSide ? &backRows : nullptr))
        u.uniforms.push_back(std::move(v));
    }
    out.objects.push_back(std::move(u));
  }
  return out;
}

std::string uniformsJson(const SceneShaders& shaders, const Scene& scene, const std::vector<DrawPart>* parts) {
  using json = nlohmann::ordered_json;
  json j;
  j["generator"] = "glint shaders";
  j["glsl"] = dialectName(shaders.dialect);
  const bool srgb = scene.image.encoding == Encoding::Srgb;
  j["image"] = {{"width", scene.image.width}, {"height", scene.image.height}, {"encoding", srgb ? "srgb" : "linear"}};
  const glm::vec4& bg = scene.image.background;
  // The shaders encode their output; the clear colour is encoded here the same way.
  // With every object unlit the framebuffer holds the exposed frame: its clear colour is exposed.
  const float exposed = shaders.framebufferExposure;
  auto enc = [&](float c) {
    if (exposed != 1.0f) c *= exposed;
    return srgb ? linearToSrgb(c) : c;
  };
  json state;
  state["viewport"] = {0, 0, scene.image.width, scene.image.height};
  state["clear_color"] = {shortest(enc(bg.r)), shortest(enc(bg.g)), shortest(enc(bg.b)), shortest(bg.a)};
  state["clear_depth"] = 1.0;
  state["depth_func"] = "GL_LESS";
  state["cull_face"] = scene.render.cull == Cull::None ? "none" : scene.render.cull == Cull::Back ? "GL_BACK" : "GL_FRONT";
  state["front_face"] = "GL_CCW";
  // glPolygonMode per face, only when not GL_FILL (a core profile takes one mode for both faces:
  // the gl backend draws different ones as two passes, each culling the other face).
  if (!scene.render.polygonMode.fill())
    state["polygon_mode"] = {{"front", nameOf(scene.render.polygonMode.front)}, {"back", nameOf(scene.render.polygonMode.back)}};
  state["provoking_vertex"] = "GL_LAST_VERTEX_CONVENTION";
  if (parts)
    state["alpha"] = "objects are listed in drawing order (docs/scene-format.md#alpha); alpha.mode blend: GL_BLEND with "
                     "glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA) and glDepthMask(GL_FALSE), else neither; uniform "
                     "alphaCutoff per material run: alpha.cutoffs[material]";
  state["color_buffer"] = "GL_RGBA8 (linear; the shaders apply the scene's encoding)";
  j["state"] = state;
  json attributes;
  attributes["position"] = {{"location", kPositionLocation}, {"type", "vec3"}};
  attributes["normal"] = {{"location", kNormalLocation}, {"type", "vec3"}};
  if (std::any_of(shaders.programs.begin(), shaders.programs.end(), [](const ProgramText& p) { return p.materialIndex; }))
    attributes["materialIndex"] = {{"location", kMaterialIndexLocation}, {"type", "float"},
                                   {"when", "programs with materials > 1; objects without mesh_materials: 0"}};
  if (std::any_of(shaders.programs.begin(), shaders.programs.end(), [](const ProgramText& p) { return !p.lit || p.colorMaterial; }))
    attributes["color"] = {{"location", kColorLocation}, {"type", "vec4"},
                           {"when", "unlit and colour-material programs; objects without mesh_colors: the constant \"color\" (glVertexAttrib4fv)"}};
  if (std::any_of(shaders.programs.begin(), shaders.programs.end(), [](const ProgramText& p) { return p.textured; }))
    attributes["texcoord"] = {{"location", kTexcoordLocation}, {"type", "vec2"},
                              {"when", "textured programs; meshes without texture coordinates: (0, 0) (glVertexAttrib2f)"}};
  if (std::any_of(shaders.programs.begin(), shaders.programs.end(), [](const ProgramText& p) { return p.mapped; }))
    attributes["tangent"] = {{"location", kTangentLocation}, {"type", "vec4"},
                             {"when", "mapped programs; meshes without tangents: (0, 0, 0, 1) (glVertexAttrib4f)"}};
  j["attributes"] = attributes;

  auto uniformList = [](const std::vector<UniformValue>& list) {
    json a = json::array();
    for (const UniformValue& u : list) {
      json e;
      e["name"] = u.name;
      e["type"] = u.type;
      json value = json::array();
      for (float f : u.value) value.push_back(shortest(f));
      e["value"] = value;
      if (!u.block.empty()) {
        e["block"] = u.block;
        e["offset"] = u.offset;
      }
      a.push_back(e);
    }
    return a;
  };
  json programs = json::array();
  for (const ProgramText& p : shaders.programs) {
    json e;
    e["name"] = p.name;
    e["vertex"] = p.name + ".vert";
    e["fragment"] = p.name + ".frag";
    e["materials"] = p.materials;
    json blocks = json::array();
    if (p.lightsBlockSize) blocks.push_back({{"name", "Lights"}, {"binding", kLightsBinding}, {"size", p.lightsBlockSize}});
    if (p.materialsBlockSize)
      blocks.push_back({{"name", "Materials"}, {"binding", kMaterialsBinding}, {"size", p.materialsBlockSize}});
    e["blocks"] = blocks;
    programs.push_back(e);
  }
  j["programs"] = programs;
  j["uniforms"] = uniformList(shaders.lights);
  json objects = json::array();
  for (std::size_t i = 0; i < shaders.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    const ObjectUniforms& u = shaders.objects[i];
    json e;
    e["name"] = o.name;
    e["program"] = shaders.programs[u.program].name;
    e["vertices"] = o.mesh ? o.mesh->positions.size() : 0;
    e["triangles"] = o.mesh ? o.mesh->triangleCount() : 0;
    e["mesh_materials"] = u.meshMaterials;
    if (!shaders.programs[u.program].lit || shaders.programs[u.program].colorMaterial) {
      e["mesh_colors"] = u.meshColors;
      if (!u.meshColors) e["color"] = {shortest(u.color.r), shortest(u.color.g), shortest(u.color.b), shortest(u.color.a)};
    }
    e["uniforms"] = uniformList(u.uniforms);
    if (parts && i < parts->size()) {
      const DrawPart& part = (*parts)[i];
      e["source_object"] = part.object;
      if (!part.allTriangles) e["triangle_order"] = part.triangles;
      json alpha;
      alpha["mode"] = part.blend ? "blend" : "opaque_or_mask";
      json cutoffs = json::array();
      const bool mesh = o.useMeshMaterials && o.mesh && o.mesh->hasMaterials();
      for (std::size_t k = 0; k < (mesh ? o.mesh->materials.size() : 1); ++k) {
        const Material& m = mesh ? o.mesh->materials[k] : o.material;
        cutoffs.push_back(shortest(m.alphaMode == AlphaMode::Mask ? m.alphaCutoff : kNoAlphaTest));
      }
      alpha["cutoffs"] = cutoffs;
      e["alpha"] = alpha;
    }
    // Textured programs: sampler tex on unit 0 and textureEnv, set per material run (the triangles
    // whose last, provoking vertex has that material, or all of them): the texture each material binds.
    if (shaders.programs[u.program].textured) {
      json textures = json::array();
      const bool mesh = o.useMeshMaterials && o.mesh && o.mesh->hasMaterials();
      const std::size_t n = mesh ? o.mesh->materials.size() : 1;
      for (std::size_t k = 0; k < n; ++k) {
        const Texture* t = materialTexture(o, k);
        json te;
        te["material"] = k;
        // An emission texture (Material::emissionTexture): sampler emissionTex on unit 1 and the
        // uniform emissionFactor (0, 0, 0 without one), set per run as the texture is.
        json factor = json::array();
        const glm::vec3 emission = materialEmissionFactor(scene, o, k);
        for (int c = 0; c < 3; ++c) factor.push_back(shortest(emission[c]));
        te["emissionFactor"] = factor;
        // A texture's image and sampling state.
        auto sampled = [](const Texture& t) {
          json x;
          x["image"] = t.image->name;
          x["size"] = {t.image->levels[0].width, t.image->levels[0].height};
          x["levels"] = t.image->levels.size();
          x["min_filter"] = nameOf(t.minFilter);
          x["mag_filter"] = nameOf(t.magFilter);
          x["wrap_s"] = nameOf(t.wrapS);
          x["wrap_t"] = nameOf(t.wrapT);
          return x;
        };
        if (const Texture* e = materialEmissionTexture(o, k)) te["emission"] = sampled(*e);
        // Mapped programs: the material's maps (sampler metallicRoughnessTex on unit 2, normalTex on 3,
        // occlusionTex on 4) and the uniforms mapFlags and mapScales, per run.
        if (shaders.programs[u.program].mapped) {
          const MaterialMaps maps = objectMaterialMaps(o, k);
          json mj;
          mj["mapFlags"] = {maps.base ? 1 : 0, maps.metallicRoughness ? 1 : 0, maps.normal ? 1 : 0, maps.occlusion ? 1 : 0};
          mj["mapScales"] = {shortest(maps.normalScale), shortest(maps.occlusionStrength)};
          for (auto [key, map] : {std::pair{"metallic_roughness", maps.metallicRoughness}, std::pair{"normal", maps.normal},
                                  std::pair{"occlusion", maps.occlusion}}) {
            if (map) mj[key] = sampled(*map);
          }
          te["maps"] = mj;
        }
        if (!t) {
          te["textureEnv"] = kTextureEnvOff;
          textures.push_back(te);
          continue;
        }
        const TextureLevel& l0 = t->image->levels[0];
        te["image"] = t->image->name;
        te["size"] = {l0.width, l0.height};
        te["levels"] = t->image->levels.size();
        te["textureEnv"] = textureEnvValue(t->env);
        te["env"] = nameOf(t->env);
        te["min_filter"] = nameOf(t->minFilter);
        te["mag_filter"] = nameOf(t->magFilter);
        te["wrap_s"] = nameOf(t->wrapS);
        te["wrap_t"] = nameOf(t->wrapT);
        json matrix = json::array();  // textureMatrix, column-major
        for (float f : matrixValue(t->matrix)) matrix.push_back(shortest(f));
        te["textureMatrix"] = matrix;
        textures.push_back(te);
      }
      e["textures"] = textures;
    }
    objects.push_back(e);
  }
  j["objects"] = objects;
  std::string text;
  dumpJson(j, text, 0);
  return text + "\n";
}

}  // namespace glint::gl
