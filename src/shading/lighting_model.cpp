// The OpenGL fixed-function lighting equation. References: OpenGL 2.1 specification §2.14.1
// (equations 2.1-2.5, Table 2.10), Mesa src/mesa/main/light.c (derived light values) and
// src/mesa/main/ffvertex_prog.c (the order in which Mesa evaluates the terms).
#include <glint/lighting.h>

#include <glint/error.h>

#include "shading/ggx.h"

#include <glm/gtc/constants.hpp>
#include <algorithm>
#include <cmath>

namespace glint {

EyeLight resolveLight(const Light& light, const glm::mat4& eyeFromWorld) {
  // §2.14.2: position and spot direction are transformed by the modelview in force when they are
  // specified. "eye" frame: identity modelview; "world": the viewing transform.
  glm::mat4 eyeFromLight = (light.frame == LightFrame::World ? eyeFromWorld : glm::mat4(1.0f)) * light.transform;
  glm::vec4 p = eyeFromLight * light.position;
  EyeLight e;
  e.directional = p.w == 0.0f;
  if (e.directional) {
    e.position = glm::normalize(glm::vec3(p));
    // Mesa's _h_inf_norm: the half vector of a directional light under the infinite viewer.
    e.halfInfinite = glm::normalize(e.position + glm::vec3(0.0f, 0.0f, 1.0f));
  } else {
    e.position = glm::vec3(p) / p.w;  // homogeneous position divided by w (Mesa light.c)
  }
  // §2.14.2: the spot direction is transformed by the upper-left 3x3 of the modelview.
  e.spotDirection = glm::normalize(glm::mat3(eyeFromLight) * light.spotDirection);
  e.spot = light.spotCutoff != 180.0f;
  e.spotExponent = light.spotExponent;
  // cos(90 degrees) is exactly 0, which the rounded pi/2 would miss; t >= cos(cutoff) must then
  // include the boundary (§2.14.1, eq. 2.3).
  e.cosCutoff = !e.spot ? -1.0f
                : light.spotCutoff == 90.0f ? 0.0f
                                            : float(std::cos(double(light.spotCutoff) * glm::pi<double>() / 180.0));
  e.attenuation = light.attenuation;
  e.attenuated = !e.directional && light.attenuation != glm::vec3(1.0f, 0.0f, 0.0f);
  e.ambient = light.ambient;
  e.diffuse = light.diffuse;
  e.specular = light.specular;
  e.intensity = light.intensity;
  e.range = e.directional ? 0.0f : light.range;
  return e;
}

LightingState makeLightingState(const Scene& scene, const glm::mat4& eyeFromWorld) {
  LightingState s;
  s.model = scene.lightModel;
  s.reflection = scene.render.reflection;
  for (const Light& l : scene.lights)
    if (l.enabled) s.lights.push_back(resolveLight(l, eyeFromWorld));
  return s;
}

ToonTerms toonTerms(const ToonMaterial& t) {
  ToonTerms r;
  for (std::size_t i = 0; i < kMaxToonBands; ++i) r.bands[i] = i < t.bands.size() ? t.bands[i] : 2.0f;
  r.bandCount = float(std::max<std::size_t>(1, t.bands.size()));
  r.specularThreshold = t.specularThreshold;
  r.twoColor = t.twoColor;
  r.threshold = t.threshold;
  r.colors[0] = t.colors[0];
  r.colors[1] = t.colors[1];
  return r;
}

PreparedMaterial prepareMaterial(const LightingState& state, const Material& m) {
  PreparedMaterial pm;
  pm.reflection = m.reflection.value_or(state.reflection);
  // Eq. 2.1, first two terms: e_m + a_m * a_cs.
  // With an emission texture the emission is added after texturing instead (emissionFactor).
  pm.sceneColor = (m.emissionTexture ? glm::vec3(0.0f) : glm::vec3(m.emission)) +
                  glm::vec3(m.ambient) * glm::vec3(state.model.ambient);
  pm.emission = m.emissionTexture ? glm::vec3(0.0f) : glm::vec3(m.emission);
  pm.alpha = m.diffuse.a;  // §2.14.1: the alpha of the result is the material's diffuse alpha
  pm.shininess = m.shininess;
  pm.products.reserve(state.lights.size());
  for (const EyeLight& l : state.lights)
    pm.products.push_back({glm::vec3(m.ambient) * glm::vec3(l.ambient), glm::vec3(m.diffuse) * glm::vec3(l.diffuse),
                           glm::vec3(m.specular) * glm::vec3(l.specular)});
  if (pm.reflection == Reflection::Toon) pm.toon = toonTerms(m.toon.value_or(ToonMaterial{}));
  if (pm.reflection == Reflection::Ggx) {
    // ggx_spec.md: the parameters are pbr (PbrMaterial's defaults when absent); GL's terms are unused.
    const PbrMaterial pbr = m.pbr.value_or(PbrMaterial{});
    pm.emissive = m.emissionTexture ? glm::vec3(0.0f) : pbr.emissive;
    pm.emission = pm.emissive;
    pm.ambient = glm::vec3(state.model.ambient);
    setGgxInputs({pbr.baseColor, pbr.metallic, pbr.roughness, pbr.ao}, pm);
    pm.radiance.reserve(state.lights.size());
    for (const EyeLight& l : state.lights) pm.radiance.push_back(glm::vec3(l.diffuse) * l.intensity);
  }
  return pm;
}

glm::vec3 emissionFactor(const Material& m, Reflection reflection) {
  return reflection == Reflection::Ggx ? m.pbr.value_or(PbrMaterial{}).emissive : glm::vec3(m.emission);
}

void setGgxBaseColor(const glm::vec4& c, PreparedMaterial& m) {
  m.baseColor = glm::vec3(c);
  m.alpha = c.a;
  // F0 = mix(0.04, C, m), written out as glm::mix and GLSL's mix evaluate it.
  m.f0 = glm::vec3(0.04f) * (1.0f - m.metallic) + m.baseColor * m.metallic;
  m.sceneColor = m.emissive + m.ambient * m.baseColor * m.ao;
}

void setGgxInputs(const GgxInputs& in, PreparedMaterial& m) {
  m.metallic = in.metallic;
  m.roughnessFactor = in.roughness;
  m.roughness = std::max(in.roughness, kGgxMinRoughness);
  const float a = m.roughness * m.roughness;
  m.a2 = a * a;
  m.k = (m.roughness + 1.0f) * (m.roughness + 1.0f) / 8.0f;
  m.ao = in.ao;
  setGgxBaseColor(in.baseColor, m);
}

GgxInputs mappedGgxInputs(const PreparedMaterial& m, const glm::vec4& baseColor, const glm::vec4& base, const glm::vec4& mr,
                          const glm::vec4& occlusion, float occlusionStrength) {
  GgxInputs in;
  in.baseColor = baseColor * base;
  in.metallic = m.metallic * mr.b;
  in.roughness = m.roughnessFactor * mr.g;
  in.ao = m.ao * (1.0f + occlusionStrength * (occlusion.r - 1.0f));
  return in;
}

glm::vec3 mappedNormal(const glm::vec3& n, const glm::vec3& t, float w, const glm::vec4& texel, float scale) {
  glm::vec3 b = (glm::vec3(texel) * 2.0f - 1.0f) * glm::vec3(scale, scale, 1.0f);
  const float bl = glm::length(b);
  if (!(bl > 0.0f)) return n;
  b = b / bl;
  glm::vec3 tt = t - n * glm::dot(n, t);
  const float tl = glm::length(tt);
  if (!(tl > 0.0f)) return n;
  tt = tt / tl;
  const glm::vec3 bt = glm::cross(n, tt) * w;
  const glm::vec3 r = tt * b.x + bt * b.y + n * b.z;
  const float rl = glm::length(r);
  return rl > 0.0f ? r / rl : n;
}

ColorMaterialTerms prepareColorMaterial(const LightingState& state, const Material& m, ColorMaterialMode mode) {
  const bool ambient = mode == ColorMaterialMode::Ambient || mode == ColorMaterialMode::AmbientAndDiffuse;
  const bool diffuse = mode == ColorMaterialMode::Diffuse || mode == ColorMaterialMode::AmbientAndDiffuse;
  Material base = m, unit;
  unit.ambient = unit.diffuse = unit.specular = unit.emission = glm::vec4(0.0f);
  const glm::vec4 one(1.0f);
  if (ambient) base.ambient = glm::vec4(0.0f), unit.ambient = one;
  if (diffuse) base.diffuse = glm::vec4(0.0f), unit.diffuse = one;
  if (mode == ColorMaterialMode::Specular) base.specular = glm::vec4(0.0f), unit.specular = one;
  if (mode == ColorMaterialMode::Emission) base.emission = glm::vec4(0.0f), unit.emission = one;
  ColorMaterialTerms t{prepareMaterial(state, base), prepareMaterial(state, unit)};
  t.unit.shininess = 0.0f;
  // §2.14.3: with the diffuse tracked, the colour's alpha is the diffuse alpha, the result's alpha.
  t.unit.alpha = diffuse ? 1.0f : 0.0f;
  if (t.base.reflection == Reflection::Ggx) {
    // Not linear in the base colour: the material as it is, its base colour replaced per colour.
    t.base = prepareMaterial(state, m);
    t.ggxTracksBaseColor = diffuse;
  }
  return t;
}

void applyColor(const ColorMaterialTerms& t, const glm::vec4& c, PreparedMaterial& out) {
  if (t.base.reflection == Reflection::Ggx) {
    out = t.base;
    if (t.ggxTracksBaseColor) setGgxBaseColor(c, out);
    return;
  }
  const glm::vec3 rgb(c);
  out.reflection = t.base.reflection;
  out.toon = t.base.toon;
  out.sceneColor = t.base.sceneColor + rgb * t.unit.sceneColor;
  out.emission = t.base.emission + rgb * t.unit.emission;
  out.alpha = t.base.alpha + c.a * t.unit.alpha;
  out.shininess = t.base.shininess;
  out.products.resize(t.base.products.size());
  for (std::size_t i = 0; i < out.products.size(); ++i) {
    const LightProducts &b = t.base.products[i], &u = t.unit.products[i];
    out.products[i] = {b.ambient + rgb * u.ambient, b.diffuse + rgb * u.diffuse, b.specular + rgb * u.specular};
  }
}

// x^y for x in [0, 1] and y in [0, 128] (specular and spot exponents): exp2(y log2 x) is within a
// few units in the 6th digit of std::pow here and several times faster. x^0 = 1, also for x = 0.
// x exceeds 1 only for n·h with a normal longer than 1 (render.normalize "off" or "rescale" under a
// shrinking scale): the exponent is capped at 2^126, as lighting_batch.cpp's exp2Clamped, so that
// the power stays finite and a zero specular colour times it stays 0 rather than NaN.
static inline float powUnit(float x, float y) {
  if (y == 0.0f) return 1.0f;
  if (!(x > 0.0f)) return 0.0f;
  return std::exp2(std::min(y * std::log2(x), 126.0f));
}

static glm::vec3 clamp01(const glm::vec3& c) { return glm::clamp(c, glm::vec3(0.0f), glm::vec3(1.0f)); }

glm::vec3 viewVector(const LightingState& state, const glm::vec3& pEye) {
  // §2.14.1: V is the unit vector to the eye, (0,0,1) for the infinite viewer.
  return state.model.localViewer ? glm::normalize(-pEye) : glm::vec3(0.0f, 0.0f, 1.0f);
}

// Cook-Torrance GGX over every light (/work/notes/ggx_spec.md): per light the expressions of
// ggx() (ggx.cpp) in the same order, except (1 - h.v)^5 as t2 * t2 * t, and values that do not
// depend on the light taken out of the loop (the same operations on the same operands).
// lighting_batch.cpp's shadeLanesGgx evaluates this statement by statement.
// `terms` (null, or one per light) receives each light's terms.
static LightSum shadeGgx(const LightingState& state, const PreparedMaterial& m, const glm::vec3& pEye,
                         const glm::vec3& n, const glm::vec3& v, std::span<const glm::vec3> visibility,
                         LightTerm* terms, LightSet set) {
  constexpr float kPi = glm::pi<float>();
  const bool separate = state.model.colorControl == ColorControl::SeparateSpecular;
  LightSum out;
  out.primary = m.sceneColor;  // emissive + ambient * C * ao
  out.alpha = m.alpha;         // the base colour's alpha
  const float nDotV = std::max(glm::dot(n, v), 0.0f);
  const float oneMinusK = 1.0f - m.k, oneMinusM = 1.0f - m.metallic;
  const glm::vec3 oneMinusF0 = glm::vec3(1.0f) - m.f0;
  // Smith-Schlick G1(x) = x / (x (1 - k) + k).
  const float g1V = nDotV / (nDotV * oneMinusK + m.k);
  const std::size_t count = set.size(state.lights.size());
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = set[k];
    const EyeLight& l = state.lights[i];
    glm::vec3 dirToLight;
    float att = 1.0f;
    if (l.directional) {
      dirToLight = l.position;
    } else {
      const glm::vec3 d = l.position - pEye;
      const float dist = glm::length(d);
      dirToLight = d / dist;
      att = 1.0f / (dist * dist);  // inverse square; GL's attenuation coefficients are not used
      if (l.range > 0.0f) att = att * rangeWindow(dist, l.range);
      if (!terms && att == 0.0f) continue;  // out of range: it would add +0 to non-negative sums
      if (terms) terms[i].distance = dist;
    }
    if (terms) {  // as the GL path: recorded wherever used or not
      terms[i].attenuation = att;
      terms[i].nDotL = glm::dot(n, dirToLight);
      const glm::vec3 sum = v + dirToLight;
      const glm::vec3 h = glm::dot(sum, sum) > 0.0f ? glm::normalize(sum) : n;
      terms[i].specularBase = std::max(glm::dot(n, h), 0.0f);
    }
    float spot = 1.0f;
    if (l.spot) {  // eq. 2.3, as the GL path
      const float t = glm::dot(-dirToLight, l.spotDirection);
      if (t < l.cosCutoff) {
        if (terms) terms[i].inCone = false, terms[i].spot = 0.0f;
        continue;
      }
      spot = powUnit(t, l.spotExponent);
    }
    const float nDotL = glm::dot(n, dirToLight);
    if (terms) terms[i].spot = spot;
    if (!(nDotL > 0.0f)) continue;
    glm::vec3 radiance = m.radiance[i] * att * spot;
    if (!visibility.empty()) radiance = radiance * visibility[i];  // a shadow scales the radiance
    if (terms && !visibility.empty()) terms[i].visibility = visibility[i];
    const glm::vec3 sum = v + dirToLight;
    const glm::vec3 h = glm::dot(sum, sum) > 0.0f ? glm::normalize(sum) : n;
    const float nDotH = std::max(glm::dot(n, h), 0.0f);
    const float hDotV = std::max(glm::dot(h, v), 0.0f);
    // Trowbridge-Reitz / GGX: D = a2 / (pi q^2), q = (n.h)^2 (a2 - 1) + 1 summed as ggx() sums it.
    const float nDotH2 = nDotH * nDotH;
    const float q = nDotH2 * m.a2 + (1.0f - nDotH2);
    const float dTerm = m.a2 / (kPi * q * q);
    const float g = g1V * (nDotL / (nDotL * oneMinusK + m.k));
    // Schlick 1994: F = F0 + (1 - F0) (1 - h.v)^5.
    const float t = 1.0f - hDotV, t2 = t * t, w = t2 * t2 * t;
    const glm::vec3 f = m.f0 + oneMinusF0 * w;
    const glm::vec3 specular = dTerm * g * f / (4.0f * nDotV * nDotL + kGgxEpsilon);
    const glm::vec3 diffuse = (glm::vec3(1.0f) - f) * oneMinusM * m.baseColor / kPi;
    if (terms) {
      LightTerm& r = terms[i];
      r.specularBase = nDotH;
      r.d = dTerm;
      r.g = g;
      r.f = f;
      r.radiance = radiance;
      r.diffuse = diffuse * radiance * nDotL;
      r.specular = specular * radiance * nDotL;
      if (separate) {
        r.primary = r.diffuse;
        r.secondary = r.specular;
      } else {
        r.primary = (diffuse + specular) * radiance * nDotL;
      }
    }
    if (separate) {
      out.primary += diffuse * radiance * nDotL;
      out.secondary += specular * radiance * nDotL;
    } else {
      out.primary += (diffuse + specular) * radiance * nDotL;
    }
  }
  return out;
}

static LightSum shadeGl(const LightingState& state, const PreparedMaterial& m, const glm::vec3& pEye,
                        const glm::vec3& nEye, const glm::vec3& v, std::span<const glm::vec3> visibility,
                        LightTerm* terms, LightSet set) {
  GLINT_CHECK(visibility.empty() || visibility.size() == state.lights.size());
  if (m.reflection == Reflection::Ggx) return shadeGgx(state, m, pEye, nEye, v, visibility, terms, set);
  const bool separate = state.model.colorControl == ColorControl::SeparateSpecular;
  // Mesa's _h_inf_norm applies when V is GL's infinite-viewer direction.
  const bool infiniteV = v == glm::vec3(0.0f, 0.0f, 1.0f);
  LightSum out;
  out.primary = m.sceneColor;
  out.alpha = m.alpha;  // §2.14.1: the alpha of the result is the material's diffuse alpha

  const std::size_t count = set.size(state.lights.size());
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = set[k];
    const EyeLight& l = state.lights[i];
    const LightProducts& prod = m.products[i];
    glm::vec3 dirToLight;  // L_i, unit
    float attSpot = 1.0f;
    if (l.directional) {
      dirToLight = l.position;
    } else {
      glm::vec3 d = l.position - pEye;
      float dist = glm::length(d);
      dirToLight = d / dist;
      // Eq. 2.2: att_i = 1 / (k0 + k1 d + k2 d^2), positional lights only.
      if (l.attenuated)
        attSpot = 1.0f / (l.attenuation.x + l.attenuation.y * dist + l.attenuation.z * dist * dist);
      if (l.range > 0.0f) attSpot = attSpot * rangeWindow(dist, l.range);  // Light::range
      if (!terms && attSpot == 0.0f) continue;  // out of range: it would add +0 to non-negative sums
      if (terms) terms[i].distance = dist;
    }
    if (terms) {
      // The geometry of the light at the point, recorded wherever the terms below use it or not
      // (the teaching views show it everywhere); the same operations as where they are used.
      terms[i].attenuation = attSpot;
      const float nl = glm::dot(nEye, dirToLight);
      float base;
      if (m.reflection != Reflection::Phong) {  // Blinn-Phong and toon
        const glm::vec3 h = (l.directional && infiniteV) ? l.halfInfinite : glm::normalize(dirToLight + v);
        base = glm::dot(nEye, h);
      } else {
        base = glm::dot(2.0f * nl * nEye - dirToLight, v);
      }
      terms[i].nDotL = nl;
      terms[i].specularBase = base > 0.0f ? base : 0.0f;
    }
    if (l.spot) {
      // Eq. 2.3: spot_i = (P_pli P_V . s_dli)^s_rli inside the cone, 0 outside; Mesa evaluates it
      // for directional lights too.
      float t = glm::dot(-dirToLight, l.spotDirection);
      if (t < l.cosCutoff) {  // att*spot = 0: no ambient, diffuse or specular
        if (terms) terms[i].inCone = false, terms[i].spot = 0.0f;
        continue;
      }
      const float spot = powUnit(t, l.spotExponent);
      if (terms) terms[i].spot = spot;
      attSpot *= spot;
    }
    // A shadowed light keeps its ambient term; 1 * x is exact, so visible lights are unchanged.
    const glm::vec3 vis = visibility.empty() ? glm::vec3(1.0f) : visibility[i];
    if (terms) terms[i].visibility = vis;
    glm::vec3 c = prod.ambient;
    float nDotL = glm::dot(nEye, dirToLight);
    if (terms) terms[i].ambient = prod.ambient;
    const bool toon = m.reflection == Reflection::Toon;
    if (toon && m.toon.twoColor) {  // Angel's two colours, on both sides of the terminator
      const glm::vec3 d = vis * (nDotL >= m.toon.threshold ? m.toon.colors[1] : m.toon.colors[0]);
      c += d;
      if (terms) terms[i].diffuse = d;
    }
    if (nDotL > 0.0f && (vis.r > 0.0f || vis.g > 0.0f || vis.b > 0.0f)) {  // f_i = 1 only when n.L > 0
      if (!toon) {
        c += vis * (nDotL * prod.diffuse);
      } else if (!m.toon.twoColor) {  // n.L quantised: the share of the thresholds at or below it
        const float q = ((float(nDotL >= m.toon.bands[0]) + float(nDotL >= m.toon.bands[1])) +
                         (float(nDotL >= m.toon.bands[2]) + float(nDotL >= m.toon.bands[3]))) / m.toon.bandCount;
        c += vis * (q * prod.diffuse);
        if (terms) terms[i].diffuse = vis * (q * prod.diffuse);
      }
      float base;
      if (m.reflection != Reflection::Phong) {  // Blinn-Phong and toon
        // Eq. 2.1: h_i = P_pli P_V + V normalized (Blinn 1977).
        glm::vec3 h = (l.directional && infiniteV) ? l.halfInfinite : glm::normalize(dirToLight + v);
        base = glm::dot(nEye, h);
      } else {
        // Phong 1975: r = 2(n.L)n - L, exponent applied to r.V.
        glm::vec3 r = 2.0f * nDotL * nEye - dirToLight;
        base = glm::dot(r, v);
      }
      base = base > 0.0f ? base : 0.0f;
      const float power = powUnit(base, m.shininess);
      // Toon: a hard step on the Blinn term.
      const float factor = !toon ? power : power >= m.toon.specularThreshold ? 1.0f : 0.0f;
      glm::vec3 spec = vis * (factor * prod.specular);
      if (terms) {
        LightTerm& r = terms[i];
        if (!toon) r.diffuse = vis * (nDotL * prod.diffuse);
        r.specularBase = base;
        r.specularPower = factor;
        r.specular = spec;
        if (separate) r.secondary = attSpot * spec;
      }
      if (separate)
        out.secondary += attSpot * spec;
      else
        c += spec;
    }
    if (terms) terms[i].primary = attSpot * c;
    out.primary += attSpot * c;
  }
  return out;
}

glm::vec3 viewVector(const LightingState& state, const PreparedMaterial& m, const glm::vec3& pEye) {
  return m.reflection == Reflection::Ggx ? glm::normalize(-pEye) : viewVector(state, pEye);
}

LightSum shadeUnclamped(const LightingState& state, const PreparedMaterial& m, const glm::vec3& pEye,
                        const glm::vec3& nEye, const glm::vec3& v, std::span<const glm::vec3> visibility, LightSet lights) {
  return shadeGl(state, m, pEye, nEye, v, visibility, nullptr, lights);
}

LightSum shadeTerms(const LightingState& state, const PreparedMaterial& m, const glm::vec3& pEye, const glm::vec3& nEye,
                    const glm::vec3& v, std::span<LightTerm> terms, std::span<const glm::vec3> visibility) {
  GLINT_CHECK(terms.size() == state.lights.size());
  for (LightTerm& t : terms) t = LightTerm{};
  if (!visibility.empty())
    for (std::size_t i = 0; i < terms.size(); ++i) terms[i].visibility = visibility[i];
  return shadeGl(state, m, pEye, nEye, v, visibility, terms.data(), LightSet{});
}

LitColor shade(const LightingState& state, const PreparedMaterial& m, const glm::vec3& pEye, const glm::vec3& nEye,
               std::span<const glm::vec3> visibility, LightSet lights) {
  const glm::vec3 v = viewVector(state, m, pEye);
  const LightSum sum = shadeUnclamped(state, m, pEye, nEye, v, visibility, lights);
  LitColor out;
  out.primary = glm::vec4(clamp01(sum.primary), glm::clamp(sum.alpha, 0.0f, 1.0f));
  out.secondary = glm::vec4(clamp01(sum.secondary), 0.0f);
  return out;
}

LitColor shade(const LightingState& state, const Material& material, const glm::vec3& pEye, const glm::vec3& nEye) {
  return shade(state, prepareMaterial(state, material), pEye, nEye);
}

glm::vec4 combine(const LitColor& c) {
  // §3.9 colour sum: only RGB of the secondary colour is added.
  return glm::vec4(clamp01(glm::vec3(c.primary) + glm::vec3(c.secondary)), c.primary.a);
}

glm::mat3 normalMatrix(const glm::mat4& eyeFromObject) { return glm::transpose(glm::inverse(glm::mat3(eyeFromObject))); }

}  // namespace glint
