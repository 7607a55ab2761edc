// The GLSL side of the lighting data: dialect headers, std140 layout, uniform declarations and
// values. The emitted Light and Material structs must match EyeLight and PreparedMaterial
// (include/glint/lighting.h) and what shadeFunction() reads from them.
#include "gl/glsl_layout.h"

#include "shading/ggx.h"

#include <algorithm>

#include <string>
#include <utility>

namespace glint::glsl {

namespace {

// The GLSL structs are rows of vec4s; these tables are the one description of each row, used for
// the declaration, the uniform values and the std140 offsets alike.
struct LightRow {
  const char* name;
  const char* comment;
  glm::vec4 (*value)(const EyeLight&);
};
const LightRow kLightRows[] = {
    {"position", "xyz: eye-space point (w 1) or unit direction to the light (w 0)",
     [](const EyeLight& l) { return glm::vec4(l.position, l.directional ? 0.0f : 1.0f); }},
    {"halfInfinite", "xyz: normalize(direction + (0,0,1)), Mesa's _h_inf_norm; w: range (0: unbounded)",
     [](const EyeLight& l) { return glm::vec4(l.halfInfinite, l.range); }},
    {"spotDirection", "xyz: unit eye-space spot direction; w: spot exponent",
     [](const EyeLight& l) { return glm::vec4(l.spotDirection, l.spotExponent); }},
    {"attenuation", "xyz: constant, linear, quadratic factors; w: cos(spot cutoff)",
     [](const EyeLight& l) { return glm::vec4(l.attenuation, l.cosCutoff); }},
};
constexpr std::size_t kLightRowCount = sizeof kLightRows / sizeof kLightRows[0];
constexpr std::size_t kVec4 = 16;
constexpr std::size_t kMaterialHeadRows = 2;   // sceneColor, shininess
constexpr std::size_t kProductRows = 3;        // ambient, diffuse, specular
constexpr std::size_t kModelRows = 4;          // baseColor, pbr, emissive, ambient

std::string num(std::size_t v) { return std::to_string(v); }

void add(std::vector<UniformValue>& out, std::string name, const glm::vec4& v, const std::string& block,
         std::size_t offset) {
  out.push_back({std::move(name), "vec4", {v.x, v.y, v.z, v.w}, block, offset});
}

}  // namespace

std::string versionHeader(Dialect dialect, bool fragment) {
  switch (dialect) {
    case Dialect::Glsl330: return "#version 330 core\n";
    case Dialect::Essl300: return "#version 300 es\nprecision highp float;\nprecision highp int;\n";
    case Dialect::Essl100:
      // GLSL ES 1.00 fragment shaders have no default float precision; highp is optional there.
      return fragment ? "#version 100\n#ifdef GL_FRAGMENT_PRECISION_HIGH\nprecision highp float;\n#else\n"
                        "precision mediump float;\n#endif\n"
                      : "#version 100\nprecision highp float;\n";
  }
  return "";
}

bool hasUniformBlocks(Dialect dialect) { return dialect != Dialect::Essl100; }

std::size_t lightStride() { return kLightRowCount * kVec4; }
std::size_t materialStride(std::size_t lightCount, bool modelRows) {
  return (kMaterialHeadRows + kProductRows * lightCount + (modelRows ? kModelRows : 0)) * kVec4;
}
std::size_t materialBlockSize(int materials, std::size_t lightCount, bool twoSide, bool colorMaterial, bool modelRows) {
  return std::size_t(materials) * materialStride(lightCount, modelRows) * (twoSide ? 2 : 1) * (colorMaterial ? 2 : 1);
}

ModelRows modelRows(const LightingState& state, const Material& material, Reflection reflection) {
  ModelRows r;
  r.pbr.w = modelCode(reflection);
  if (reflection == Reflection::Toon) {  // glShadeFunction's toon rows (lighting_glsl.cpp)
    const ToonTerms t = toonTerms(material.toon.value_or(ToonMaterial{}));
    r.baseColor = glm::vec4(t.bands[0], t.bands[1], t.bands[2], t.bands[3]);
    r.pbr = glm::vec4(t.bandCount, t.specularThreshold, t.threshold, modelCode(reflection));
    r.emissive = glm::vec4(t.colors[0], t.twoColor ? 1.0f : 0.0f);
    r.ambient = glm::vec4(t.colors[1], 0.0f);
    return r;
  }
  if (reflection != Reflection::Ggx) return r;
  const PbrMaterial pbr = material.pbr.value_or(PbrMaterial{});
  r.baseColor = pbr.baseColor;
  r.pbr = glm::vec4(pbr.metallic, pbr.roughness, pbr.ao, modelCode(reflection));  // the shader raises r to kGgxMinRoughness
  // With an emission texture the emissive is added after texturing instead (emissionFactor).
  r.emissive = glm::vec4(material.emissionTexture ? glm::vec3(0.0f) : pbr.emissive, 0.0f);
  r.ambient = glm::vec4(glm::vec3(state.model.ambient), 0.0f);
  return r;
}

PreparedMaterial ggxLightTerms(const LightingState& state, const ModelRows& rows) {
  PreparedMaterial pm;
  pm.reflection = Reflection::Ggx;
  pm.sceneColor = glm::vec3(0.0f);
  pm.alpha = rows.baseColor.a;
  pm.shininess = 0.0f;
  for (const EyeLight& l : state.lights)
    pm.products.push_back({glm::vec3(0.0f), glm::vec3(l.diffuse) * l.intensity, glm::vec3(0.0f)});
  return pm;
}

ColorModelRows colorModelRows(const ModelRows& rows, bool ggx, ColorMaterialMode mode) {
  ColorModelRows c{rows, ModelRows{}};
  c.unit.baseColor = glm::vec4(0.0f);
  c.unit.pbr = glm::vec4(0.0f);
  const bool replaces = mode == ColorMaterialMode::Diffuse || mode == ColorMaterialMode::AmbientAndDiffuse;
  if (ggx && replaces) {
    c.base.baseColor = glm::vec4(0.0f);
    c.unit.baseColor = glm::vec4(1.0f);
  }
  return c;
}

std::string lightingDeclarations(const LightingShape& shape, Dialect dialect, int materials, bool twoSide,
                                 bool colorMaterial) {
  // Clustered: one products entry, the material's own colours (LightingShape::clustered).
  const std::size_t n = shape.clustered ? 1 : shape.lights.size();
  const bool blocks = hasUniformBlocks(dialect);
  std::string s;
  if (shape.clustered) {
    s += clusterLightDeclarations() +
         "\n// The material's colours a_m, d_m, s_m (glint::LightProducts of a white light): the loop multiplies them\n"
         "// by each light's a_l, d_l, s_l.\n"
         "struct LightProducts {\n"
         "  vec4 ambient;   // rgb: a_m\n"
         "  vec4 diffuse;   // rgb: d_m\n"
         "  vec4 specular;  // rgb: s_m\n"
         "};\n";
  } else if (n > 0) {
    s += "// A light in eye space: glint::EyeLight (src/shading/lighting.h).\nstruct Light {\n";
    for (const LightRow& r : kLightRows) {
      const std::string name = std::string(r.name) + ";";
      s += "  vec4 " + name + std::string(16 - name.size(), ' ') + "// " + r.comment + "\n";
    }
    s += "};\n";
    s += blocks ? "layout(std140) uniform Lights {\n  Light lights[" + num(n) + "];\n};\n"
                : "uniform Light lights[" + num(n) + "];\n";
    s += "\n// Mesa's STATE_LIGHTPROD: material times light colours, per light (glint::LightProducts).\n"
         "struct LightProducts {\n"
         "  vec4 ambient;   // rgb: a_m * a_l\n"
         "  vec4 diffuse;   // rgb: d_m * d_l\n"
         "  vec4 specular;  // rgb: s_m * s_l\n"
         "};\n";
  }
  s += "// A material prepared against the lights: glint::PreparedMaterial.\nstruct Material {\n"
       "  vec4 sceneColor;  // rgb: e_m + a_m * a_global (Mesa's STATE_LIGHTMODEL_SCENECOLOR); a: diffuse alpha\n"
       "  vec4 shininess;   // x: specular exponent\n";
  if (n > 0) s += "  LightProducts products[" + num(n) + "];\n";
  if (shape.modelRows())
    s += "  // The material's reflection model and GGX's values (glTF metallic-roughness); a GGX material's products[i]\n"
         "  // are (0, d_l * intensity, 0): the light's radiance. Toon: the band thresholds, their count, the\n"
         "  // specular step's threshold, the two colours' threshold and colours.\n"
         "  vec4 baseColor;   // GGX: linear base colour, rgb and alpha; toon: the n.L thresholds (2: unused)\n"
         "  vec4 pbr;         // x: metallic (toon: thresholds); y: roughness (toon: specular step); z: ao (toon: two-colour\n"
         "                    // threshold); w: reflection (0 Blinn-Phong, 1 Phong, 2 GGX, 3 toon)\n"
         "  vec4 emissive;    // rgb: GGX emissive radiance; toon: the colour below the threshold (w 1: two colours)\n"
         "  vec4 ambient;     // rgb: the light model's ambient (GGX: times base colour and ao); toon: the colour above\n";
  s += "};\n";
  const std::string m = num(std::size_t(materials));
  std::vector<std::string> arrays = {"frontMaterial"};
  if (twoSide) arrays.push_back("backMaterial");
  if (colorMaterial) {
    arrays.push_back("frontColorMaterial");
    if (twoSide) arrays.push_back("backColorMaterial");
  }
  if (colorMaterial)
    s += "// Colour material (§2.14.3): the material lit with current colour c is base + c * unit\n"
         "// (glint::applyColor), base in frontMaterial[], unit in frontColorMaterial[].\n";
  if (blocks) {
    s += "layout(std140) uniform Materials {\n";
    for (const std::string& a : arrays) s += "  Material " + a + "[" + m + "];\n";
    s += "};\n";
  } else {
    for (const std::string& a : arrays) s += "uniform Material " + a + "[" + m + "];\n";
  }
  if (colorMaterial) {
    s += "\n// glint::applyColor(): the base material plus c times the unit terms.\n"
         "void applyColor(inout Material m, Material u, vec4 c) {\n"
         "  m.sceneColor = m.sceneColor + c * u.sceneColor;  // rgb: scene colour; a: diffuse alpha\n";
    for (std::size_t i = 0; i < n; ++i)
      for (const char* t : {"ambient", "diffuse", "specular"}) {
        const std::string f = "m.products[" + num(i) + "]." + t;
        s += "  " + f + " = " + f + " + vec4(c.rgb, 0.0) * u.products[" + num(i) + "]." + t + ";\n";
      }
    if (shape.modelRows())
      s += "  m.baseColor = m.baseColor + c * u.baseColor;  // GGX: diffuse modes replace the base colour\n";
    s += "}\n";
  }
  s += "\n" + litColorDeclaration();
  return s;
}

std::vector<UniformValue> lightUniforms(const LightingState& state, Dialect dialect) {
  std::vector<UniformValue> out;
  const std::string block = hasUniformBlocks(dialect) ? "Lights" : "";
  for (std::size_t i = 0; i < state.lights.size(); ++i)
    for (std::size_t r = 0; r < kLightRowCount; ++r)
      add(out, "lights[" + num(i) + "]." + kLightRows[r].name, kLightRows[r].value(state.lights[i]), block,
          i * lightStride() + r * kVec4);
  return out;
}

std::vector<UniformValue> materialUniforms(const std::vector<PreparedMaterial>& front,
                                           const std::vector<PreparedMaterial>& back, int materials,
                                           std::size_t lightCount, Dialect dialect,
                                           const std::vector<ModelRows>* frontRows,
                                           const std::vector<ModelRows>* backRows) {
  std::vector<UniformValue> out;
  const std::string block = hasUniformBlocks(dialect) ? "Materials" : "";
  const bool withRows = frontRows != nullptr;
  const std::size_t stride = materialStride(lightCount, withRows);
  auto emit = [&](const std::vector<PreparedMaterial>& list, const char* array, std::size_t base,
                  const std::vector<ModelRows>* rows) {
    for (std::size_t k = 0; k < list.size(); ++k) {
      const PreparedMaterial& pm = list[k];
      const std::string prefix = std::string(array) + "[" + num(k) + "].";
      const std::size_t at = base + k * stride;
      add(out, prefix + "sceneColor", glm::vec4(pm.sceneColor, pm.alpha), block, at);
      add(out, prefix + "shininess", glm::vec4(pm.shininess, 0.0f, 0.0f, 0.0f), block, at + kVec4);
      for (std::size_t i = 0; i < lightCount; ++i) {
        const std::string p = prefix + "products[" + num(i) + "].";
        const std::size_t pat = at + (kMaterialHeadRows + kProductRows * i) * kVec4;
        add(out, p + "ambient", glm::vec4(pm.products[i].ambient, 0.0f), block, pat);
        add(out, p + "diffuse", glm::vec4(pm.products[i].diffuse, 0.0f), block, pat + kVec4);
        add(out, p + "specular", glm::vec4(pm.products[i].specular, 0.0f), block, pat + 2 * kVec4);
      }
      if (withRows) {
        const ModelRows r = rows && k < rows->size() ? (*rows)[k] : ModelRows{};
        const std::size_t rat = at + (kMaterialHeadRows + kProductRows * lightCount) * kVec4;
        add(out, prefix + "baseColor", r.baseColor, block, rat);
        add(out, prefix + "pbr", r.pbr, block, rat + kVec4);
        add(out, prefix + "emissive", r.emissive, block, rat + 2 * kVec4);
        add(out, prefix + "ambient", r.ambient, block, rat + 3 * kVec4);
      }
    }
  };
  emit(front, "frontMaterial", 0, frontRows);
  emit(back, "backMaterial", std::size_t(materials) * stride, backRows);
  return out;
}

std::vector<UniformValue> colorMaterialUniforms(const std::vector<PreparedMaterial>& front,
                                                const std::vector<PreparedMaterial>& back, int materials,
                                                std::size_t lightCount, bool twoSide, Dialect dialect,
                                                const std::vector<ModelRows>* frontRows,
                                                const std::vector<ModelRows>* backRows) {
  // The unit terms are laid out as materials are, after the front (and back) base arrays.
  std::vector<UniformValue> out = materialUniforms(front, twoSide ? back : std::vector<PreparedMaterial>{}, materials,
                                                   lightCount, dialect, frontRows, twoSide ? backRows : nullptr);
  const std::size_t shift = std::size_t(materials) * materialStride(lightCount, frontRows != nullptr) * (twoSide ? 2 : 1);
  for (UniformValue& v : out) {
    v.offset += shift;
    if (v.name.rfind("frontMaterial", 0) == 0) v.name = "frontColorMaterial" + v.name.substr(13);
    else if (v.name.rfind("backMaterial", 0) == 0) v.name = "backColorMaterial" + v.name.substr(12);
  }
  return out;
}

}  // namespace glint::glsl
