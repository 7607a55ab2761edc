// The OpenGL fixed-function lighting equation (OpenGL 2.1 spec §2.14.1, eq. 2.1-2.5), as pure
// functions. Every backend evaluates light here, so backends can be held against each other.
#pragma once
#include <glint/scene.h>
#include <glm/glm.hpp>
#include <cstdint>
#include <span>
#include <vector>

namespace glint {

// A light resolved to eye space, with the derived values Mesa caches (_CosCutoff, unit vectors).
struct EyeLight {
  bool directional = true;       // position.w == 0
  glm::vec3 position{0, 0, 1};   // eye space point (positional) or unit direction to the light
  glm::vec3 halfInfinite{0, 0, 1};  // normalize(direction + (0,0,1)) for directional lights
  bool spot = false;             // cutoff != 180
  glm::vec3 spotDirection{0, 0, -1};  // eye space, unit
  float spotExponent = 0.0f;
  float cosCutoff = -1.0f;
  bool attenuated = false;       // positional with attenuation != (1,0,0)
  glm::vec3 attenuation{1, 0, 0};
  glm::vec4 ambient{0, 0, 0, 1}, diffuse{1, 1, 1, 1}, specular{1, 1, 1, 1};
  float intensity = 1.0f;  // Light::intensity: GGX's radiance is diffuse * intensity (/ d^2 if positional)
  float range = 0.0f;      // Light::range (positional lights): > 0 multiplies att_i by rangeWindow
};

// Light::range's window: max(1 - (d / range)^4, 0)^2, 1 at the light, falling smoothly (zero
// slope at both ends) to exactly 0 at d = range and beyond, so a light culled where d >= range
// would have added exactly zero. Every backend evaluates it in this order of operations.
inline float rangeWindow(float d, float range) {
  const float x = d / range, x2 = x * x, t = 1.0f - x2 * x2;
  return t > 0.0f ? t * t : 0.0f;
}

// The lights a shading call evaluates: all of LightingState::lights, or (light culling) only
// those in `indices`, ascending. The lights left out must be ones whose window is zero at the
// points shaded; then both give the same sums, bit for bit (the sums add the same non-zero
// terms in the same order).
struct LightSet {
  std::span<const std::uint32_t> indices;
  bool all = true;
  static LightSet only(std::span<const std::uint32_t> list) { return {list, false}; }
  std::size_t size(std::size_t lightCount) const { return all ? lightCount : indices.size(); }
  std::size_t operator[](std::size_t k) const { return all ? k : indices[k]; }
};

// Transforms a scene light into eye space given the viewing transform (eyeFromWorld).
EyeLight resolveLight(const Light& light, const glm::mat4& eyeFromWorld);

// Everything the equation needs besides the surface point: enabled lights in eye space,
// the light model and the reflection model.
struct LightingState {
  std::vector<EyeLight> lights;
  LightModel model;
  Reflection reflection = Reflection::BlinnPhong;
};

LightingState makeLightingState(const Scene& scene, const glm::mat4& eyeFromWorld);

// Result of the equation: with single colour, `primary` holds the whole clamped colour and
// `secondary` is zero; with separate specular, `primary` is the clamped ambient+diffuse+emission
// and `secondary` the clamped specular sum (OpenGL 2.1 §2.14.1, "separate specular color").
struct LitColor {
  glm::vec4 primary{0.0f};
  glm::vec4 secondary{0.0f};
};

// Material products a_m*a_l, d_m*d_l, s_m*s_l for one light (Mesa's STATE_LIGHTPROD).
struct LightProducts {
  glm::vec3 ambient, diffuse, specular;
};

// ToonMaterial as the equation and the GLSL read it (toonTerms): the band thresholds padded with 2
// (above any n.L), their count, the specular step's threshold, and for two colours the threshold
// and the colours below and at or above it.
struct ToonTerms {
  float bands[kMaxToonBands] = {2.0f, 2.0f, 2.0f, 2.0f};
  float bandCount = 1.0f;
  float specularThreshold = 0.5f;
  bool twoColor = false;
  float threshold = 0.5f;
  glm::vec3 colors[2] = {glm::vec3(0.0f), glm::vec3(1.0f)};
};
ToonTerms toonTerms(const ToonMaterial& toon);

// A material prepared against a lighting state: e_m + a_m*a_global and the per-light products.
// Under Reflection::Ggx (/work/notes/ggx_spec.md) shininess and products are not used (products is
// still filled, one per light): sceneColor is the constant term emissive + ambient * C * ao, alpha
// the base colour's alpha, and the fields below hold the values the GGX sum needs, derived once.
struct PreparedMaterial {
  Reflection reflection = Reflection::BlinnPhong;  // the material's, else the state's
  glm::vec3 sceneColor;  // emission + ambient * global ambient (Mesa's STATE_LIGHTMODEL_SCENECOLOR)
  glm::vec3 emission{0.0f};  // its emission part: e_m (GGX: pbr.emissive), zero with an emission texture
  float alpha;           // diffuse alpha
  float shininess;
  std::vector<LightProducts> products;  // one per LightingState::lights

  // GGX only (reflection == Ggx).
  glm::vec3 baseColor{1.0f};  // C = pbr.baseColor.rgb
  float metallic = 0.0f;      // m
  float roughness = 0.5f;     // r = max(pbr.roughness, kGgxMinRoughness)
  float roughnessFactor = 0.5f;  // pbr.roughness as given (the material maps scale it)
  float a2 = 0.0625f;         // (r*r)^2
  float k = 0.28125f;         // (r + 1)^2 / 8, Schlick-GGX for direct light
  glm::vec3 f0{0.04f};        // mix(0.04, C, m) = 0.04 (1 - m) + C m
  // pbr.emissive, pbr.ao and light_model.ambient.rgb, kept so that colour material can re-derive
  // sceneColor = emissive + ambient * C * ao from a new base colour.
  glm::vec3 emissive{0.0f}, ambient{0.0f};
  float ao = 1.0f;
  std::vector<glm::vec3> radiance;  // per light: l.diffuse.rgb * l.intensity

  ToonTerms toon;  // Toon only (reflection == Toon)
};

PreparedMaterial prepareMaterial(const LightingState& state, const Material& material);
// What a material's emission texture scales (Material::emissionTexture), for the material lit with
// `reflection` (PreparedMaterial::reflection): pbr.emissive under GGX, else emission.rgb.
glm::vec3 emissionFactor(const Material& material, Reflection reflection);

// Colour material (OpenGL 2.1 §2.14.3) as two prepared materials: every prepared value is linear in
// each material property, so the material whose tracked property is the colour c prepares to
// base + c * unit, where `base` is the material with the tracked property zero and `unit` the
// prepared value of that property at 1 with everything else zero (alpha: base 0 and unit 1 when
// the diffuse is tracked, else the material's and 0). Exact: 0 + c * x and x * 1 round to c * x.
// GGX (reflection Ggx) is not linear in its base colour: `base` is the material prepared as it is,
// and when the mode tracks the diffuse (diffuse, ambient_and_diffuse) applyColor re-derives the
// base colour's values from c (rgb and alpha replace pbr.baseColor); the other modes leave a GGX
// material as it is. `unit` is unused under GGX.
struct ColorMaterialTerms {
  PreparedMaterial base, unit;
  bool ggxTracksBaseColor = false;  // GGX: c replaces the base colour
};
ColorMaterialTerms prepareColorMaterial(const LightingState& state, const Material& material, ColorMaterialMode mode);
// base + c * unit into `out` (whose storage is reused): the material lit with current colour c.
void applyColor(const ColorMaterialTerms& terms, const glm::vec4& c, PreparedMaterial& out);
// GGX: `m`'s base colour set to c (rgb and alpha) with the values derived from it (baseColor, alpha,
// f0, sceneColor), as prepareMaterial derives them.
void setGgxBaseColor(const glm::vec4& c, PreparedMaterial& m);

// GGX's per-fragment inputs from the material maps (Material::metallicRoughnessTexture and the
// others): `m` (prepared, GGX) with its base colour, metallic, roughness factor and ao replaced
// and every value derived from them (roughness, a2, k, f0, sceneColor) re-derived as
// prepareMaterial derives them. `m`'s light vectors are left alone (no allocation).
struct GgxInputs {
  glm::vec4 baseColor{1.0f};
  float metallic = 0.0f, roughness = 0.5f, ao = 1.0f;  // roughness: the factor, before the minimum
};
void setGgxInputs(const GgxInputs& in, PreparedMaterial& m);
// The inputs a GGX material `m` (as prepared) with base colour `baseColor` (m's, or colour
// material's) has at a fragment whose texels are `base` (the base colour map's, linear), `mr`
// (metallic-roughness: B metal, G roughness) and `occlusion` (R), each (1, 1, 1, 1) for a map the
// material lacks: C = baseColor x base (RGBA); metallic x mr.b; roughnessFactor x mr.g;
// ao x (1 + occlusionStrength (occlusion.r - 1)).
GgxInputs mappedGgxInputs(const PreparedMaterial& m, const glm::vec4& baseColor, const glm::vec4& base, const glm::vec4& mr,
                          const glm::vec4& occlusion, float occlusionStrength);
// A normal map's normal (glTF 2.0 §3.9.3): b = normalize((2 texel.rgb - 1) (scale, scale, 1)) in
// the frame T = normalize(t - n (n . t)), B = w (n x T), N = n: normalize(T b.x + B b.y + n b.z).
// n is the interpolated normal facing the front, t the interpolated eye-space tangent. Returns n
// as it is where the frame is degenerate (t parallel to n or zero, b zero).
glm::vec3 mappedNormal(const glm::vec3& n, const glm::vec3& t, float w, const glm::vec4& texel, float scale);

// The unclamped sums of eq. 2.1 at one surface point, before any clamping: `primary` is
// emission + scene ambient + each light's att*spot*(ambient + diffuse [+ specular]); `secondary`
// each light's att*spot*specular when the colour control is separate specular, else zero.
struct LightSum {
  glm::vec3 primary{0.0f};
  glm::vec3 secondary{0.0f};
  float alpha = 1.0f;  // the material's diffuse alpha, unclamped
};

// The core of the lighting equation, for every backend: pEye the eye-space point, nEye the unit
// normal facing the viewer's side (flipped for back faces under two-sided lighting), vEye the
// unit vector from the point towards the viewer along which it is seen (any direction: -pEye
// normalized, GL's (0,0,1), or back along a reflected ray), and `visibility` one RGB factor in [0, 1]
// per state.lights (empty: every light fully visible) scaling that light's diffuse and specular
// terms: a blocked light (0) leaves only its ambient term, as a shadow does. Spot cones and
// attenuation act on all three terms, as in eq. 2.1.
// `lights`: the lights evaluated (LightSet's rule); visibility is still indexed by light.
LightSum shadeUnclamped(const LightingState& state, const PreparedMaterial& material, const glm::vec3& pEye,
                        const glm::vec3& nEye, const glm::vec3& vEye, std::span<const glm::vec3> visibility = {},
                        LightSet lights = {});

// One light's part of the sums at a point, as shadeUnclamped adds it (`glint explain`). The
// geometry (distance, attenuation, n.L, the specular base) is recorded for every light; the terms
// that do not apply keep their defaults: a light outside its spot cone has `inCone` false and adds
// nothing; where n.L <= 0 only the ambient term is added (GGX: nothing).
struct LightTerm {
  bool inCone = true;          // spot_i > 0 (eq. 2.3); always true for a light that is no spot
  float distance = 0.0f;       // positional lights: |P_pli - P|
  float attenuation = 1.0f;    // att_i (eq. 2.2); GGX: 1 / d^2 for positional lights
  float spot = 1.0f;           // spot_i
  float nDotL = 0.0f;          // n . L_i, before any clamping
  float specularBase = 0.0f;   // max(n . h_i, 0) (Blinn-Phong, GGX) or max(r . v, 0) (Phong)
  float specularPower = 0.0f;  // base^shininess, the factor of s_m * s_cli (0 where unused: n.L <= 0)
  // Blinn-Phong and Phong: a_m a_cli, (n.L) d_m d_cli and power s_m s_cli, each scaled by the
  // light's visibility, before att_i spot_i. GGX: ambient zero; diffuse and specular the two lobes
  // times radiance times n.L.
  glm::vec3 ambient{0.0f}, diffuse{0.0f}, specular{0.0f};
  glm::vec3 primary{0.0f}, secondary{0.0f};  // what the light added to each sum
  // GGX only: D, G, F at the point and the light's radiance there (colour x intensity x att x spot).
  float d = 0.0f, g = 0.0f;
  glm::vec3 f{0.0f}, radiance{0.0f};
  glm::vec3 visibility{1.0f};  // the light's visibility as given (a shadow map's lit fraction)
};

// shadeUnclamped, with each light's terms written to terms[i] (terms.size() == state.lights.size()).
// The sums are the same floats shadeUnclamped returns.
LightSum shadeTerms(const LightingState& state, const PreparedMaterial& material, const glm::vec3& pEye,
                    const glm::vec3& nEye, const glm::vec3& vEye, std::span<LightTerm> terms,
                    std::span<const glm::vec3> visibility = {});

// OpenGL's V (§2.14.1): the unit vector from pEye to the eye under a local viewer, (0, 0, 1) under
// the infinite one.
glm::vec3 viewVector(const LightingState& state, const glm::vec3& pEye);
// The V a material is lit with at pEye by shade(): viewVector's, or normalize(-pEye) for GGX,
// which sees along the true view direction whatever the viewer model (ggx_spec.md).
glm::vec3 viewVector(const LightingState& state, const PreparedMaterial& material, const glm::vec3& pEye);

// Lights a surface point as OpenGL does (the raster and gl paths): shadeUnclamped with
// viewVector (GGX: normalize(-pEye), ggx_spec.md) and the lights' visibility (empty: every light
// visible; a shadow map's lit fraction per light), each colour clamped to [0, 1].
LitColor shade(const LightingState& state, const PreparedMaterial& material, const glm::vec3& pEye,
               const glm::vec3& nEye, std::span<const glm::vec3> visibility = {}, LightSet lights = {});

// Convenience for tests: prepares the material on every call.
LitColor shade(const LightingState& state, const Material& material, const glm::vec3& pEye,
               const glm::vec3& nEye);

// The colour that reaches the framebuffer: primary + secondary, clamped to [0,1].
glm::vec4 combine(const LitColor& c);

// The normal matrix: inverse transpose of the upper 3x3 of the modelview (§2.11.3).
glm::mat3 normalMatrix(const glm::mat4& eyeFromObject);

}  // namespace glint
