// GLSL text of the OpenGL lighting equation, one formula per statement, each mirroring the
// statement of glint::shade() (lighting_model.cpp) with the same variable names; the comment on
// each emitted line names that statement. Tests (tests/gl/lighting_glsl_test.cpp) run the emitted
// shade() on the GL through transform feedback and hold it against the C++ for every
// specialisation. Change a formula in lighting_model.cpp, change it here.
#include "shading/lighting_glsl.h"

#include "shading/fog.h"
#include "shading/ggx.h"

#include <charconv>

#include <string>

namespace glint::glsl {

namespace {

std::string num(std::size_t v) { return std::to_string(v); }
std::string literal(float f);

}  // namespace

LightingShape shapeOf(const LightingState& state) {
  LightingShape s;
  for (const EyeLight& l : state.lights) {
    s.lights.push_back({l.directional, l.spot, l.attenuated});
    s.lights.back().ranged = l.range > 0.0f;
  }
  s.localViewer = state.model.localViewer;
  s.separateSpecular = state.model.colorControl == ColorControl::SeparateSpecular;
  s.reflection = state.reflection;
  s.useOnly(state.reflection);
  return s;
}

float modelCode(Reflection r) {
  return r == Reflection::Toon ? 3.0f : r == Reflection::Ggx ? 2.0f : r == Reflection::Phong ? 1.0f : 0.0f;
}

std::string litColorDeclaration() {
  return "// glint::LitColor: the primary colour and, with separate specular, the secondary (specular) colour.\n"
         "struct LitColor {\n  vec4 primary;\n  vec4 secondary;\n};\n";
}

std::string combineFunction() {
  // combine(): §3.9 colour sum, only RGB of the secondary colour is added.
  return "// glint::combine(): the colour sum of §3.9, clamped.\n"
         "vec4 combine(LitColor c) {\n"
         "  return vec4(clamp(c.primary.rgb + c.secondary.rgb, 0.0, 1.0), c.primary.a);\n"
         "}\n";
}

std::string srgbFunction() {
  // linearToSrgb() in src/core/image.cpp, IEC 61966-2-1.
  return "// glint::linearToSrgb() (src/core/image.cpp): IEC 61966-2-1 sRGB encoding.\n"
         "float linearToSrgb(float c) {\n"
         "  c = c < 0.0 ? 0.0 : (c > 1.0 ? 1.0 : c);\n"
         "  return c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;\n"
         "}\n"
         "vec3 linearToSrgb(vec3 c) {\n"
         "  return vec3(linearToSrgb(c.r), linearToSrgb(c.g), linearToSrgb(c.b));\n"
         "}\n";
}

namespace {

// The OpenGL equation as function `name`: Blinn-Phong, Phong, or both picked by m.pbr.w; with
// `toon`, toon shading on the Blinn-Phong terms (ToonMaterial; its values in the model rows:
// baseColor the band thresholds, pbr.x their count, pbr.y the specular threshold, pbr.z the
// two-colour threshold, emissive the colour below it (w 1: two colours), ambient the one above).
// A shadowing light's visibility at the fragment (ShadowMaps::visibility).
std::string shadowStatement(const LightingShape::LightShape& l) {
  if (l.directional || !l.shadowCube) return "float vis = shadowLookup(" + std::to_string(l.shadowView) + ", pEye, nEye, dirToLight);  // shadow map\n";
  return "float vis = shadowLookup(" + std::to_string(l.shadowView) + " + cubeFace(-dirToLight), pEye, nEye, dirToLight);  // cube shadow map\n";
}

// glint::ShadowMaps::visibility (src/raster/shadow_maps.cpp) in GLSL: a change there is a change here.
std::string shadowFunctions(const LightingShape& shape) {
  const ShadowMapSettings& m = shape.shadowMap;
  const int r = m.pcf / 2;
  return "// Shadow maps (render.shadows \"map\"; glint::ShadowMaps::visibility): per view, the light camera's\n"
         "// eye space from the frame's, its projection, (texel size, orthographic, far, size) and its axis.\n"
         "uniform highp sampler2DArray shadowMaps;  // the views' depths (-z of the light camera), one layer each\n"
         "uniform mat4 shadowViewFromEye[" + std::to_string(shape.shadowViews) + "];\n"
         "uniform mat4 shadowClipFromView[" + std::to_string(shape.shadowViews) + "];\n"
         "uniform vec4 shadowInfo[" + std::to_string(shape.shadowViews) + "];\n"
         "uniform vec4 shadowAxis[" + std::to_string(shape.shadowViews) + "];  // xyz: the view's direction in eye space\n"
         "uniform mat3 shadowWorldFromEye;\n"
         "// The cube face of a direction from the light: its largest world component, + then -.\n"
         "int cubeFace(vec3 dirEye) {\n"
         "  vec3 w = shadowWorldFromEye * dirEye;\n"
         "  vec3 a = abs(w);\n"
         "  int axis = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);\n"
         "  return 2 * axis + (w[axis] < 0.0 ? 1 : 0);\n"
         "}\n"
         "float shadowLookup(int view, vec3 pEye, vec3 nEye, vec3 toLight) {\n"
         "  vec4 q = shadowViewFromEye[view] * vec4(pEye, 1.0);\n"
         "  float depth = -q.z;\n"
         "  vec4 clip = shadowClipFromView[view] * q;\n"
         "  if (!(clip.w > 0.0)) return 1.0;\n"
         "  vec2 ndc = clip.xy / clip.w;\n"
         "  vec4 info = shadowInfo[view];\n"
         "  if (!(ndc.x >= -1.0 && ndc.x <= 1.0 && ndc.y >= -1.0 && ndc.y <= 1.0) || !(depth <= info.z)) return 1.0;\n"
         "  float c = max(dot(nEye, toLight), 0.05);\n"
         "  float na = dot(nEye, shadowAxis[view].xyz);\n"
         "  float slope = min(sqrt(max(0.0, 1.0 - na * na)) / c, 20.0);\n"
         "  float texel = info.y > 0.5 ? info.x : info.x * depth;\n"
         "  float lowered = depth - texel * (" + literal(m.bias) + " + " + literal(m.slopeBias) + " * " + literal(float(r) + 0.5f) +
         " * slope);\n"
         "  int size = int(info.w);\n"
         "  int ix = clamp(int(floor((ndc.x * 0.5 + 0.5) * info.w)), 0, size - 1);\n"
         "  int iy = clamp(int(floor((ndc.y * 0.5 + 0.5) * info.w)), 0, size - 1);  // texture rows from the bottom\n"
         "  float lit = 0.0;\n"
         "  for (int dy = -" + std::to_string(r) + "; dy <= " + std::to_string(r) + "; ++dy)\n"
         "    for (int dx = -" + std::to_string(r) + "; dx <= " + std::to_string(r) + "; ++dx) {\n"
         "      ivec2 t = clamp(ivec2(ix + dx, iy + dy), ivec2(0), ivec2(size - 1));\n"
         "      lit += lowered <= texelFetch(shadowMaps, ivec3(t, view), 0).r ? 1.0 : 0.0;\n"
         "    }\n"
         "  return lit / " + literal(float((2 * r + 1) * (2 * r + 1))) + ";\n"
         "}\n";
}

std::string glShadeFunction(const LightingShape& shape, const std::string& name, bool toon = false) {
  const bool separate = shape.separateSpecular;
  const bool both = !toon && shape.blinnPhong && shape.phong;
  const bool blinn = toon || (shape.blinnPhong && !shape.phong);
  std::string s;
  s += toon ? "// glint::shade() (src/shading/lighting_model.cpp) for toon materials: the OpenGL 2.1 lighting\n"
              "// equation with n.L quantised (or two colours) and a hard specular step, unrolled per light.\n"
            : "// glint::shade() (src/shading/lighting_model.cpp): the OpenGL 2.1 lighting equation (§2.14.1,\n"
              "// eq. 2.1-2.3) at eye-space point pEye with unit normal nEye, unrolled per light.\n";
  s += "LitColor " + name + "(Material m, vec3 pEye, vec3 nEye) {\n";
  // shade(): const glm::vec3 v = localViewer ? normalize(-pEye) : (0,0,1);
  s += shape.localViewer ? "  vec3 v = normalize(-pEye);  // local viewer: unit vector to the eye\n"
                         : "  vec3 v = vec3(0.0, 0.0, 1.0);  // infinite viewer\n";
  // shade(): glm::vec3 primary = m.sceneColor; glm::vec3 secondary(0.0f);
  s += "  vec3 primary = m.sceneColor.rgb;  // e_m + a_m * a_global\n";
  if (separate) s += "  vec3 secondary = vec3(0.0);\n";
  for (std::size_t i = 0; i < shape.lights.size(); ++i) {
    const LightingShape::LightShape& l = shape.lights[i];
    const std::string L = "lights[" + num(i) + "]";
    const std::string P = "m.products[" + num(i) + "]";
    std::string kind = l.directional ? "directional" : "positional";
    if (l.attenuated) kind += ", attenuated";
    if (l.ranged) kind += ", ranged";
    if (l.spot) kind += ", spot";
    s += "  {  // light " + num(i) + ": " + kind + "\n";
    std::string in = "    ";
    const bool hasAttSpot = l.attenuated || l.spot || l.ranged;
    if (l.directional) {
      // shade(): if (l.directional) dirToLight = l.position;
      s += in + "vec3 dirToLight = " + L + ".position.xyz;  // L_i, unit\n";
    } else {
      // shade(): glm::vec3 d = l.position - pEye; float dist = glm::length(d); dirToLight = d / dist;
      s += in + "vec3 d = " + L + ".position.xyz - pEye;\n";
      s += in + "float dist = length(d);\n";
      s += in + "vec3 dirToLight = d / dist;  // L_i, unit\n";
    }
    if (hasAttSpot) {
      // shade(): float attSpot = 1.0f; if (l.attenuated) attSpot = 1.0f / (k.x + k.y * dist + k.z * dist * dist);
      if (l.attenuated)
        s += in + "float attSpot = 1.0 / (" + L + ".attenuation.x + " + L + ".attenuation.y * dist + " + L +
             ".attenuation.z * dist * dist);  // eq. 2.2\n";
      else
        s += in + "float attSpot = 1.0;\n";
      if (l.ranged) s += in + "attSpot = attSpot * rangeWindow(dist, " + L + ".halfInfinite.w);  // Light::range\n";
    }
    if (l.spot) {
      // shade(): if (t < cosCutoff) continue; attSpot *= powUnit(t, spotExponent);
      s += in + "float t = dot(-dirToLight, " + L + ".spotDirection.xyz);  // eq. 2.3\n";
      s += in + "if (!(t < " + L + ".attenuation.w)) {  // inside the cone; outside, att*spot = 0\n";
      in = "      ";
      s += in + "attSpot *= powUnit(t, " + L + ".spotDirection.w);\n";
    }
    // shade(): glm::vec3 c = prod.ambient; float nDotL = glm::dot(nEye, dirToLight); if (nDotL > 0.0f) {
    s += in + "vec3 c = " + P + ".ambient.rgb;\n";
    s += in + "float nDotL = dot(nEye, dirToLight);\n";
    const bool shadowed = l.shadowView >= 0;
    const std::string vis = shadowed ? "vis * " : "";
    if (shadowed) s += in + shadowStatement(l);
    if (toon)  // shade(): if (toon && m.toon.twoColor) c += vis * (nDotL >= threshold ? colors[1] : colors[0]);
      s += in + "if (m.emissive.w > 0.5) c += " + vis + "(nDotL >= m.pbr.z ? m.ambient.rgb : m.emissive.rgb);  // two colours\n";
    s += in + "if (nDotL > 0.0) {  // f_i = 1 only when n.L > 0\n";
    const std::string in2 = in + "  ";
    if (toon) {
      // shade(): q = ((n.L >= t0) + (n.L >= t1)) + ((n.L >= t2) + (n.L >= t3)) / count; c += q * prod.diffuse;
      s += in2 + "if (!(m.emissive.w > 0.5)) {  // bands: n.L quantised\n";
      s += in2 + "  float q = ((step(m.baseColor.x, nDotL) + step(m.baseColor.y, nDotL)) + (step(m.baseColor.z, nDotL) + "
                 "step(m.baseColor.w, nDotL))) / m.pbr.x;\n";
      s += in2 + "  c += " + vis + "(q * " + P + ".diffuse.rgb);\n";
      s += in2 + "}\n";
    } else {
      // shade(): c += nDotL * prod.diffuse;
      s += in2 + "c += " + vis + "(nDotL * " + P + ".diffuse.rgb);\n";
    }
    // shade(): h = (l.directional && !localViewer) ? l.halfInfinite : normalize(dirToLight + v); base = dot(nEye, h);
    // or, Phong: glm::vec3 r = 2.0f * nDotL * nEye - dirToLight; base = glm::dot(r, v);
    const std::string halfBase = l.directional && !shape.localViewer
                                     ? "dot(nEye, " + L + ".halfInfinite.xyz);  // h_i of a directional light, infinite viewer\n"
                                     : "dot(nEye, normalize(dirToLight + v));  // h_i = L_i + V normalized (Blinn 1977)\n";
    if (both) {  // the material's model: Material.pbr.w 1 Phong, 0 Blinn-Phong
      s += in2 + "float base;\n";
      s += in2 + "if (m.pbr.w > 0.5) {\n";
      s += in2 + "  vec3 r = 2.0 * nDotL * nEye - dirToLight;  // Phong 1975: mirror direction\n";
      s += in2 + "  base = dot(r, v);\n";
      s += in2 + "} else {\n";
      s += in2 + "  base = " + halfBase;
      s += in2 + "}\n";
    } else if (blinn) {
      s += in2 + "float base = " + halfBase;
    } else {
      s += in2 + "vec3 r = 2.0 * nDotL * nEye - dirToLight;  // Phong 1975: mirror direction\n";
      s += in2 + "float base = dot(r, v);\n";
    }
    // shade(): base = base > 0.0f ? base : 0.0f; glm::vec3 spec = powUnit(base, m.shininess) * prod.specular;
    s += in2 + "base = base > 0.0 ? base : 0.0;\n";
    if (toon)  // shade(): factor = powUnit(base, shininess) >= specularThreshold ? 1 : 0
      s += in2 + "vec3 spec = (powUnit(base, m.shininess.x) >= m.pbr.y ? 1.0 : 0.0) * " + P + ".specular.rgb;  // a hard step\n";
    else
      s += in2 + "vec3 spec = powUnit(base, m.shininess.x) * " + P + ".specular.rgb;\n";
    if (shadowed) s += in2 + "spec = vis * spec;  // a shadow keeps only the ambient term\n";
    // shade(): if (separate) secondary += attSpot * spec; else c += spec;  (attSpot = 1 is left out)
    if (separate)
      s += in2 + (hasAttSpot ? "secondary += attSpot * spec;\n" : "secondary += spec;\n");
    else
      s += in2 + "c += spec;\n";
    s += in + "}\n";
    // shade(): primary += attSpot * c;
    s += in + (hasAttSpot ? "primary += attSpot * c;\n" : "primary += c;\n");
    if (l.spot) s += "    }\n";
    s += "  }\n";
  }
  // shade(): out.primary = (clamp01(primary), clamp(m.alpha, 0, 1)); out.secondary = (clamp01(secondary), 0);
  s += "  return LitColor(vec4(clamp(primary, 0.0, 1.0), clamp(m.sceneColor.a, 0.0, 1.0)),\n";
  s += separate ? "                  vec4(clamp(secondary, 0.0, 1.0), 0.0));\n"
                : "                  vec4(0.0));\n";
  s += "}\n";
  return s;
}

// One light's GGX lobe once n.L > 0 (radiance, dirToLight, v, a2, k, F0, C and metallic in scope),
// added to primary (and secondary): shadeGgx() of lighting_model.cpp, for the forward programs'
// per-light code and the clustered loop alike.
static std::string ggxLobe(const std::string& in, bool separate) {
  const std::string pi = literal(3.14159265358979323846f);
  std::string s;
  s += in + "float nDotV = max(dot(nEye, v), 0.0);\n";
  s += in + "vec3 sum = v + dirToLight;\n";
  s += in + "vec3 h = dot(sum, sum) > 0.0 ? normalize(sum) : nEye;\n";
  s += in + "float nDotH = max(dot(nEye, h), 0.0);\n";
  s += in + "float hDotV = max(dot(h, v), 0.0);\n";
  s += in + "float nDotH2 = nDotH * nDotH;\n";
  s += in + "float q = nDotH2 * a2 + (1.0 - nDotH2);  // (n.h)^2 (a2 - 1) + 1 without the cancellation\n";
  s += in + "float D = a2 / (" + pi + " * q * q);  // GGX / Trowbridge-Reitz\n";
  s += in + "float G = nDotV / (nDotV * (1.0 - k) + k) * (nDotL / (nDotL * (1.0 - k) + k));  // Smith: G1(n.v) G1(n.l)\n";
  s += in + "float t1 = 1.0 - hDotV;\n";
  s += in + "float t2 = t1 * t1;\n";
  s += in + "float w = t2 * t2 * t1;  // (1 - h.v)^5\n";
  s += in + "vec3 F = F0 + (vec3(1.0) - F0) * w;  // Schlick 1994\n";
  s += in + "vec3 specular = D * G * F / (4.0 * nDotV * nDotL + " + literal(kGgxEpsilon) + ");\n";
  s += in + "vec3 diffuse = (vec3(1.0) - F) * (1.0 - metallic) * C / " + pi + ";\n";
  if (separate) {
    s += in + "primary += diffuse * radiance * nDotL;\n";
    s += in + "secondary += specular * radiance * nDotL;\n";
  } else {
    s += in + "primary += (diffuse + specular) * radiance * nDotL;\n";
  }
  return s;
}

// Cook-Torrance with GGX (issue 11 §4): ggx() of src/shading/ggx.cpp per light, statement by
// statement, with GL's spot factor and 1/d^2 for positional lights.
std::string ggxShadeFunction(const LightingShape& shape, const std::string& name) {
  const bool separate = shape.separateSpecular;
  std::string s;
  s += "// glint GGX (glint::ggx() in src/shading/ggx.cpp per light): Cook-Torrance with the GGX\n"
       "// distribution (Walter et al. 2007), Smith-Schlick G with k = (r + 1)^2 / 8 and Schlick's Fresnel\n"
       "// (glTF 2.0 Appendix B), lit by each light's radiance d_l * intensity (products[i].diffuse), over d^2\n"
       "// for positional lights, times GL's spot factor (eq. 2.3).\n"
       "LitColor " + name + "(Material m, vec3 pEye, vec3 nEye) {\n";
  s += "  vec3 v = normalize(-pEye);  // GGX: always the unit vector to the eye\n";
  s += "  vec3 C = m.baseColor.rgb;\n";
  s += "  float metallic = m.pbr.x;\n";
  s += "  float r = max(m.pbr.y, " + literal(kGgxMinRoughness) + ");  // kGgxMinRoughness\n";
  s += "  float a = r * r;\n  float a2 = a * a;\n";
  s += "  float k = (r + 1.0) * (r + 1.0) / 8.0;  // Schlick-GGX for direct light\n";
  s += "  vec3 F0 = mix(vec3(0.04), C, metallic);\n";
  s += "  vec3 primary = m.emissive.rgb + m.ambient.rgb * C * m.pbr.z;  // emissive + a_global * C * ao\n";
  if (separate) s += "  vec3 secondary = vec3(0.0);\n";
  for (std::size_t i = 0; i < shape.lights.size(); ++i) {
    const LightingShape::LightShape& l = shape.lights[i];
    const std::string L = "lights[" + num(i) + "]";
    const std::string P = "m.products[" + num(i) + "]";
    std::string kind = l.directional ? "directional" : "positional";
    if (l.spot) kind += ", spot";
    s += "  {  // light " + num(i) + ": " + kind + "\n";
    std::string in = "    ";
    if (l.directional) {
      s += in + "vec3 dirToLight = " + L + ".position.xyz;  // L, unit\n";
      s += in + "vec3 radiance = " + P + ".diffuse.rgb;  // d_l * intensity\n";
    } else {
      s += in + "vec3 d = " + L + ".position.xyz - pEye;\n";
      s += in + "float dist = length(d);\n";
      s += in + "vec3 dirToLight = d / dist;  // L, unit\n";
      if (l.ranged)
        s += in + "vec3 radiance = " + P + ".diffuse.rgb * ((1.0 / (dist * dist)) * rangeWindow(dist, " + L +
             ".halfInfinite.w));  // d_l * intensity / d^2, windowed by Light::range\n";
      else
        s += in + "vec3 radiance = " + P + ".diffuse.rgb * (1.0 / (dist * dist));  // d_l * intensity / d^2\n";
    }
    if (l.spot) {
      s += in + "float t = dot(-dirToLight, " + L + ".spotDirection.xyz);  // eq. 2.3\n";
      s += in + "if (!(t < " + L + ".attenuation.w)) {  // inside the cone; outside, spot = 0\n";
      in = "      ";
      s += in + "radiance = radiance * powUnit(t, " + L + ".spotDirection.w);\n";
    }
    s += in + "float nDotL = dot(nEye, dirToLight);\n";
    if (l.shadowView >= 0) s += in + shadowStatement(l) + in + "radiance = radiance * vis;  // a shadow scales the radiance\n";
    s += in + "if (nDotL > 0.0) {\n";
    const std::string in2 = in + "  ";
    s += ggxLobe(in2, separate);
    s += in + "}\n";
    if (l.spot) s += "    }\n";
    s += "  }\n";
  }
  s += "  return LitColor(vec4(clamp(primary, 0.0, 1.0), clamp(m.baseColor.a, 0.0, 1.0)),\n";
  s += separate ? "                  vec4(clamp(secondary, 0.0, 1.0), 0.0));\n" : "                  vec4(0.0));\n";
  s += "}\n";
  return s;
}

}  // namespace

// Clustered lighting: the light table (one RGBA32F texel row per EyeLight row, kClusterLightRows per
// light) and the cluster lists in texture buffers (UBOs hold 64 KiB on llvmpipe: not 4096 lights).
std::string clusterLightDeclarations() {
  return "// A light in eye space as the light table holds it: glint::EyeLight (glsl::appendClusterLight).\n"
         "struct Light {\n"
         "  vec4 position;       // xyz: eye-space point (w 1) or unit direction to the light (w 0)\n"
         "  vec4 halfInfinite;   // xyz: normalize(direction + (0,0,1)); w: range (0: unbounded)\n"
         "  vec4 spotDirection;  // xyz: unit eye-space spot direction; w: spot exponent\n"
         "  vec4 attenuation;    // xyz: constant, linear, quadratic factors; w: cos(spot cutoff)\n"
         "  vec4 ambient;        // rgb: a_l; w: 1 for a spot light\n"
         "  vec4 diffuse;        // rgb: d_l; w: 1 when attenuated\n"
         "  vec4 specular;       // rgb: s_l; w: its first shadow-map view, -1 for none\n"
         "  vec4 radiance;       // rgb: d_l * intensity (GGX); w: 1 for a cube shadow\n"
         "};\n"
         "// render.gl.lighting clustered/deferred: the lights and, per cluster of the view's grid, the lights\n"
         "// whose range reaches it (src/gl/light_clusters.h).\n"
         "uniform samplerBuffer lightTable;     // " + std::to_string(kClusterLightRows) + " RGBA32F texels per light\n"
         "uniform usamplerBuffer clusterCells;  // RG32UI per cluster: (first, count) into clusterLists; last: every light\n"
         "uniform usamplerBuffer clusterLists;  // R32UI light indices, ascending per cluster\n"
         "uniform ivec4 clusterGrid;   // tiles across, tiles up, depth slices, tile size in pixels\n"
         "uniform vec4 clusterDepth;   // near, slices per unit of log(z / near) (linear: per unit of z - near), far, 1 linear\n"
         "uniform vec2 clusterScreen;  // the viewport's width and height\n"
         "ivec2 lightList;  // the lights shade() evaluates: (first, count) in clusterLists, set by main\n"
         "Light fetchLight(int i) {\n"
         "  int t = " + std::to_string(kClusterLightRows) + " * i;\n"
         "  return Light(texelFetch(lightTable, t), texelFetch(lightTable, t + 1), texelFetch(lightTable, t + 2),\n"
         "               texelFetch(lightTable, t + 3), texelFetch(lightTable, t + 4), texelFetch(lightTable, t + 5),\n"
         "               texelFetch(lightTable, t + 6), texelFetch(lightTable, t + 7));\n"
         "}\n"
         "ivec2 clusterList(int cluster) {\n"
         "  return ivec2(texelFetch(clusterCells, cluster).rg);\n"
         "}\n"
         "ivec2 everyLight() {\n"
         "  return clusterList(clusterGrid.x * clusterGrid.y * clusterGrid.z);\n"
         "}\n"
         "// The depth slice of eye depth z (-z_eye), as glint::gl::ClusterGrid::slice computes it.\n"
         "int clusterSlice(float z) {\n"
         "  float s = clusterDepth.w > 0.5 ? (z - clusterDepth.x) * clusterDepth.y\n"
         "                                 : (z > clusterDepth.x ? log(z / clusterDepth.x) * clusterDepth.y : 0.0);\n"
         "  return clamp(int(floor(s)), 0, clusterGrid.z - 1);\n"
         "}\n"
         "int clusterOf(vec2 window, float z) {\n"
         "  ivec2 t = clamp(ivec2(floor(window / float(clusterGrid.w))), ivec2(0), clusterGrid.xy - 1);\n"
         "  return (clusterSlice(z) * clusterGrid.y + t.y) * clusterGrid.x + t.x;\n"
         "}\n";
}

std::string clusterSelectFunction(bool fragment) {
  if (fragment)
    return "// A fragment's cluster: its pixel's tile and its eye depth's slice.\n"
           "ivec2 fragmentLights(float zEye) {\n"
           "  return clusterList(clusterOf(gl_FragCoord.xy, zEye));\n"
           "}\n";
  return "// A vertex's cluster when it lies in the view's frustum; outside it (its colour still reaches\n"
         "// pixels through interpolation) every light, so that culling stays exact.\n"
         "ivec2 vertexLights(vec4 clip, float zEye) {\n"
         "  if (!(clip.w > 0.0) || !(zEye >= clusterDepth.x && zEye <= clusterDepth.z)) return everyLight();\n"
         "  vec2 ndc = clip.xy / clip.w;\n"
         "  if (!(abs(ndc.x) <= 1.0 && abs(ndc.y) <= 1.0)) return everyLight();\n"
         "  return clusterList(clusterOf((ndc * 0.5 + 0.5) * clusterScreen, zEye));\n"
         "}\n";
}

void appendClusterLight(std::vector<float>& table, const EyeLight& l, const LightingShape::LightShape& shape) {
  const glm::vec4 rows[kClusterLightRows] = {
      glm::vec4(l.position, l.directional ? 0.0f : 1.0f),
      glm::vec4(l.halfInfinite, l.range),
      glm::vec4(l.spotDirection, l.spotExponent),
      glm::vec4(l.attenuation, l.cosCutoff),
      glm::vec4(glm::vec3(l.ambient), l.spot ? 1.0f : 0.0f),
      glm::vec4(glm::vec3(l.diffuse), l.attenuated ? 1.0f : 0.0f),
      glm::vec4(glm::vec3(l.specular), float(shape.shadowView)),
      glm::vec4(glm::vec3(l.diffuse) * l.intensity, shape.shadowCube ? 1.0f : 0.0f),
  };
  for (const glm::vec4& r : rows) table.insert(table.end(), {r.x, r.y, r.z, r.w});
}

namespace {

// The loop head of the clustered shade functions: each light of lightList, its rows, L_i and the
// distance, as the unrolled code computes them for a light of that kind.
std::string clusterLoopHead() {
  return "  for (int li = 0; li < lightList.y; ++li) {  // li: GGX names its Schlick factor k\n"
         "    Light l = fetchLight(int(texelFetch(clusterLists, lightList.x + li).r));\n"
         "    vec3 dirToLight;  // L_i, unit\n"
         "    float dist = 0.0;\n"
         "    if (l.position.w == 0.0) {\n"
         "      dirToLight = l.position.xyz;\n"
         "    } else {\n"
         "      vec3 d = l.position.xyz - pEye;\n"
         "      dist = length(d);\n"
         "      dirToLight = d / dist;\n"
         "    }\n";
}

std::string clusterShadowStatement() {
  return "    float vis = l.specular.w < 0.0 ? 1.0 : shadowLookup(int(l.specular.w) + (l.radiance.w > 0.5 ? cubeFace(-dirToLight) : 0), "
         "pEye, nEye, dirToLight);  // shadow map\n";
}

// glShadeFunction as one loop over lightList: the light's kind read from its rows, each statement
// the unrolled one's (an absent attenuation, range or spot leaves attSpot 1, and 1 * x is exact).
std::string glClusteredShadeFunction(const LightingShape& shape, const std::string& name, bool toon = false) {
  const bool separate = shape.separateSpecular;
  const bool both = !toon && shape.blinnPhong && shape.phong;
  const bool blinn = toon || (shape.blinnPhong && !shape.phong);
  const bool shadows = shape.shadowViews > 0;
  const std::string vis = shadows ? "vis * " : "";
  std::string s;
  s += toon ? "// glint::shade() for toon materials, looping over the cluster's lights (lightList).\n"
            : "// glint::shade() (src/shading/lighting_model.cpp): the OpenGL 2.1 lighting equation (§2.14.1,\n"
              "// eq. 2.1-2.3) at eye-space point pEye with unit normal nEye, looping over the cluster's lights.\n";
  s += "LitColor " + name + "(Material m, vec3 pEye, vec3 nEye) {\n";
  s += shape.localViewer ? "  vec3 v = normalize(-pEye);  // local viewer: unit vector to the eye\n"
                         : "  vec3 v = vec3(0.0, 0.0, 1.0);  // infinite viewer\n";
  s += "  vec3 primary = m.sceneColor.rgb;  // e_m + a_m * a_global\n";
  if (separate) s += "  vec3 secondary = vec3(0.0);\n";
  s += clusterLoopHead();
  s += "    float attSpot = 1.0;\n"
       "    if (l.diffuse.w > 0.5) attSpot = 1.0 / (l.attenuation.x + l.attenuation.y * dist + l.attenuation.z * dist * dist);  // eq. 2.2\n"
       "    if (l.halfInfinite.w > 0.0) attSpot = attSpot * rangeWindow(dist, l.halfInfinite.w);  // Light::range\n"
       "    if (l.ambient.w > 0.5) {  // a spot light, eq. 2.3\n"
       "      float t = dot(-dirToLight, l.spotDirection.xyz);\n"
       "      if (t < l.attenuation.w) continue;  // outside the cone, att*spot = 0\n"
       "      attSpot *= powUnit(t, l.spotDirection.w);\n"
       "    }\n";
  // The products a_m * a_l, d_m * d_l, s_m * s_l (Mesa's STATE_LIGHTPROD), here per light.
  s += "    vec3 c = m.products[0].ambient.rgb * l.ambient.rgb;  // a_m * a_l\n";
  s += "    float nDotL = dot(nEye, dirToLight);\n";
  if (shadows) s += clusterShadowStatement();
  if (toon)
    s += "    if (m.emissive.w > 0.5) c += " + vis + "(nDotL >= m.pbr.z ? m.ambient.rgb : m.emissive.rgb);  // two colours\n";
  s += "    if (nDotL > 0.0) {  // f_i = 1 only when n.L > 0\n";
  const std::string in2 = "      ";
  if (toon) {
    s += in2 + "if (!(m.emissive.w > 0.5)) {  // bands: n.L quantised\n";
    s += in2 + "  float q = ((step(m.baseColor.x, nDotL) + step(m.baseColor.y, nDotL)) + (step(m.baseColor.z, nDotL) + "
               "step(m.baseColor.w, nDotL))) / m.pbr.x;\n";
    s += in2 + "  c += " + vis + "(q * (m.products[0].diffuse.rgb * l.diffuse.rgb));\n";
    s += in2 + "}\n";
  } else {
    s += in2 + "c += " + vis + "(nDotL * (m.products[0].diffuse.rgb * l.diffuse.rgb));\n";
  }
  const std::string halfBase =
      shape.localViewer ? "dot(nEye, normalize(dirToLight + v));  // h_i = L_i + V normalized (Blinn 1977)\n"
                        : "l.position.w == 0.0 ? dot(nEye, l.halfInfinite.xyz) : dot(nEye, normalize(dirToLight + v));  // h_i (Blinn 1977)\n";
  if (both) {
    s += in2 + "float base;\n";
    s += in2 + "if (m.pbr.w > 0.5) {\n";
    s += in2 + "  vec3 r = 2.0 * nDotL * nEye - dirToLight;  // Phong 1975: mirror direction\n";
    s += in2 + "  base = dot(r, v);\n";
    s += in2 + "} else {\n";
    s += in2 + "  base = " + halfBase;
    s += in2 + "}\n";
  } else if (blinn) {
    s += in2 + "float base = " + halfBase;
  } else {
    s += in2 + "vec3 r = 2.0 * nDotL * nEye - dirToLight;  // Phong 1975: mirror direction\n";
    s += in2 + "float base = dot(r, v);\n";
  }
  s += in2 + "base = base > 0.0 ? base : 0.0;\n";
  if (toon)
    s += in2 + "vec3 spec = (powUnit(base, m.shininess.x) >= m.pbr.y ? 1.0 : 0.0) * (m.products[0].specular.rgb * l.specular.rgb);  // a hard step\n";
  else
    s += in2 + "vec3 spec = powUnit(base, m.shininess.x) * (m.products[0].specular.rgb * l.specular.rgb);\n";
  if (shadows) s += in2 + "spec = vis * spec;  // a shadow keeps only the ambient term\n";
  s += in2 + (separate ? "secondary += attSpot * spec;\n" : "c += spec;\n");
  s += "    }\n";
  s += "    primary += attSpot * c;\n";
  s += "  }\n";
  s += "  return LitColor(vec4(clamp(primary, 0.0, 1.0), clamp(m.sceneColor.a, 0.0, 1.0)),\n";
  s += separate ? "                  vec4(clamp(secondary, 0.0, 1.0), 0.0));\n" : "                  vec4(0.0));\n";
  s += "}\n";
  return s;
}

// ggxShadeFunction as one loop over lightList.
std::string ggxClusteredShadeFunction(const LightingShape& shape, const std::string& name) {
  const bool separate = shape.separateSpecular;
  std::string s;
  s += "// glint GGX (glint::ggx() in src/shading/ggx.cpp per light), looping over the cluster's lights.\n"
       "LitColor " + name + "(Material m, vec3 pEye, vec3 nEye) {\n";
  s += "  vec3 v = normalize(-pEye);  // GGX: always the unit vector to the eye\n";
  s += "  vec3 C = m.baseColor.rgb;\n";
  s += "  float metallic = m.pbr.x;\n";
  s += "  float r = max(m.pbr.y, " + literal(kGgxMinRoughness) + ");  // kGgxMinRoughness\n";
  s += "  float a = r * r;\n  float a2 = a * a;\n";
  s += "  float k = (r + 1.0) * (r + 1.0) / 8.0;  // Schlick-GGX for direct light\n";
  s += "  vec3 F0 = mix(vec3(0.04), C, metallic);\n";
  s += "  vec3 primary = m.emissive.rgb + m.ambient.rgb * C * m.pbr.z;  // emissive + a_global * C * ao\n";
  if (separate) s += "  vec3 secondary = vec3(0.0);\n";
  s += clusterLoopHead();
  s += "    vec3 radiance;\n"
       "    if (l.position.w == 0.0) radiance = l.radiance.rgb;  // d_l * intensity\n"
       "    else if (l.halfInfinite.w > 0.0) radiance = l.radiance.rgb * ((1.0 / (dist * dist)) * rangeWindow(dist, l.halfInfinite.w));\n"
       "    else radiance = l.radiance.rgb * (1.0 / (dist * dist));  // d_l * intensity / d^2\n"
       "    if (l.ambient.w > 0.5) {  // a spot light, eq. 2.3\n"
       "      float t = dot(-dirToLight, l.spotDirection.xyz);\n"
       "      if (t < l.attenuation.w) continue;  // outside the cone, spot = 0\n"
       "      radiance = radiance * powUnit(t, l.spotDirection.w);\n"
       "    }\n"
       "    float nDotL = dot(nEye, dirToLight);\n";
  if (shape.shadowViews > 0) s += clusterShadowStatement() + "    radiance = radiance * vis;  // a shadow scales the radiance\n";
  s += "    if (nDotL > 0.0) {\n";
  const std::string in2 = "      ";
  s += ggxLobe(in2, separate);
  s += "    }\n  }\n";
  s += "  return LitColor(vec4(clamp(primary, 0.0, 1.0), clamp(m.baseColor.a, 0.0, 1.0)),\n";
  s += separate ? "                  vec4(clamp(secondary, 0.0, 1.0), 0.0));\n" : "                  vec4(0.0));\n";
  s += "}\n";
  return s;
}

}  // namespace

std::string shadeFunction(const LightingShape& shape) {
  std::string s;
  if (shape.shadowViews > 0) s += shadowFunctions(shape) + "\n";
  // powUnit() in lighting_model.cpp: x^y = exp2(y log2 x) for x in [0,1], x^0 = 1 also for x = 0.
  s += "// glint::powUnit(): x^y for x in [0, 1], y in [0, 128]; x^0 = 1 also for x = 0.\n"
       "float powUnit(float x, float y) {\n"
       "  if (y == 0.0) return 1.0;\n"
       "  if (!(x > 0.0)) return 0.0;\n"
       "  return exp2(y * log2(x));\n"
       "}\n\n";
  bool ranged = shape.clustered;
  for (const LightingShape::LightShape& l : shape.lights) ranged = ranged || l.ranged;
  if (ranged)  // rangeWindow() of lighting.h
    s += "// glint::rangeWindow(): max(1 - (d / range)^4, 0)^2, Light::range's window.\n"
         "float rangeWindow(float d, float range) {\n"
         "  float x = d / range;\n"
         "  float x2 = x * x;\n"
         "  float t = 1.0 - x2 * x2;\n"
         "  return t > 0.0 ? t * t : 0.0;\n"
         "}\n\n";
  const bool gl = shape.blinnPhong || shape.phong;
  auto glShade = [&](const std::string& name, bool toon) {
    return shape.clustered ? glClusteredShadeFunction(shape, name, toon) : glShadeFunction(shape, name, toon);
  };
  auto ggxShade = [&](const std::string& name) {
    return shape.clustered ? ggxClusteredShadeFunction(shape, name) : ggxShadeFunction(shape, name);
  };
  if (int(gl) + int(shape.ggx) + int(shape.toon) == 1) {
    if (gl) return s + glShade("shade", false);
    if (shape.ggx) return s + ggxShade("shade");
    return s + glShade("shade", true);
  }
  if (gl) s += glShade("shadeGl", false) + "\n";
  if (shape.ggx) s += ggxShade("shadeGgx") + "\n";
  if (shape.toon) s += glShade("shadeToon", true) + "\n";
  s += "// Each material with its own reflection model: Material.pbr.w 3 toon, 2 GGX, else the OpenGL equation.\n"
       "LitColor shade(Material m, vec3 pEye, vec3 nEye) {\n";
  if (shape.toon) s += std::string("  ") + (gl || shape.ggx ? "if (m.pbr.w > 2.5) " : "") + "return shadeToon(m, pEye, nEye);\n";
  if (shape.ggx) s += std::string("  ") + (gl ? "if (m.pbr.w > 1.5) " : "") + "return shadeGgx(m, pEye, nEye);\n";
  if (gl) s += "  return shadeGl(m, pEye, nEye);\n";
  s += "}\n";
  return s;
}

namespace {

// A float as a GLSL float literal that reads back to the same float (shortest round trip).
std::string literal(float f) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, f);
  std::string t(buf, r.ptr);
  if (t.find_first_of(".e") == std::string::npos) t += ".0";
  return t;
}

}  // namespace

std::string fogFunctions(const Fog& fog) {
  // Mirrors fogFactor() and applyFog() in src/shading/fog.h.
  std::string s = "// glint::fogFactor() (src/shading/fog.h): OpenGL 2.1 §3.10, fog coordinate c = |z_eye|.\n";
  s += "const vec3 fogColor = vec3(" + literal(fog.color.r) + ", " + literal(fog.color.g) + ", " + literal(fog.color.b) + ");\n";
  s += "float fogFactor(float c) {\n";
  switch (fog.mode) {
    case FogMode::Linear:
      s += "  float f = (" + literal(fog.end) + " - c) / (" + literal(fog.end) + " - " + literal(fog.start) +
           ");  // linear: (end - c) / (end - start)\n";
      break;
    case FogMode::Exp: s += "  float f = exp(-(" + literal(fog.density) + " * c));  // exp: e^(-density c)\n"; break;
    case FogMode::Exp2:
      s += "  float dc = " + literal(fog.density) + " * c;\n  float f = exp(-(dc * dc));  // exp2: e^(-(density c)^2)\n";
      break;
  }
  s += "  return clamp(f, 0.0, 1.0);\n}\n";
  s += "// glint::applyFog(): rgb = f C + (1 - f) C_fog; alpha unchanged.\n"
       "vec3 applyFog(float f, vec3 c) {\n  return f * c + (1.0 - f) * fogColor;\n}\n";
  return s;
}

}  // namespace glint::glsl
