// Explain a pixel: the raster backend's probe of the pixel (RasterRenderer::probe) with the
// lighting equation's terms recomputed at each lit point by the scalar path (shadeTerms), the
// pixel rebuilt from the fragments' colours, and the asked backend's rendered pixel.
#include <glint/explain.h>

#include <glint/error.h>
#include <glint/film.h>
#include <glint/renderer.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cmath>
#include <cstdio>

namespace glint {

namespace {

// The scene object and the triangle within its mesh of a global input triangle index.
void locate(const Scene& scene, std::uint32_t item, int& object, std::size_t& triangle) {
  std::size_t first = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const std::size_t n = scene.objects[i].mesh ? scene.objects[i].mesh->triangleCount() : 0;
    if (item < first + n) {
      object = int(i);
      triangle = item - first;
      return;
    }
    first += n;
  }
  GLINT_CHECK(false);
}

std::array<std::uint8_t, 4> bytesOf(const std::uint8_t* p) { return {p[0], p[1], p[2], p[3]}; }

// The pixel from the fragments, as the tile stage writes it (rasterizer.cpp: resolve, blendPass).
std::array<std::uint8_t, 4> rebuild(const Scene& scene, const PixelExplanation& e) {
  const Encoder encoder = encoderFor(scene.image);
  glm::vec4 c = e.surface ? e.surface->probe.color : e.background;
  if (e.blended.empty()) return {encoder.channel(c.r), encoder.channel(c.g), encoder.channel(c.b), Encoder::alpha(c.a)};
  if (e.blendEncoded)
    for (int k = 0; k < 3; ++k) c[k] = linearToSrgb(encoder.exposure * c[k]);
  for (const FragmentExplanation& f : e.blended) {
    const glm::vec4& src = f.probe.color;
    const float a = std::clamp(src.a, 0.0f, 1.0f);
    for (int k = 0; k < 4; ++k) {
      const float s = e.blendEncoded && k < 3 ? linearToSrgb(encoder.exposure * src[k]) : src[k];
      c[k] = s * a + c[k] * (1.0f - a);
    }
  }
  const Encoder out = e.blendEncoded ? Encoder{} : encoder;  // encoded values are only rounded
  return {out.channel(c.r), out.channel(c.g), out.channel(c.b), Encoder::alpha(c.a)};
}

// Then the outline's colour over it (rasterizer.cpp: applyOutline after the frame).
std::array<std::uint8_t, 4> rebuildOutlined(const Scene& scene, const PixelExplanation& e) {
  std::array<std::uint8_t, 4> bytes = rebuild(scene, e);
  if (e.outline != OutlineEdge::None) outlinePixel(*scene.render.outline, bytes.data(), scene.image.encoding, scene.image.exposure);
  return bytes;
}

FragmentExplanation explainFragment(const Scene& scene, const LightingState& state, const FragmentProbe& p) {
  FragmentExplanation f;
  f.probe = p;
  locate(scene, p.item, f.object, f.triangle);
  f.shading = p.shading;
  f.lit = p.lighting;
  const Object& object = scene.objects[std::size_t(f.object)];
  if (object.useMeshMaterials && object.mesh && p.materialIndex < object.mesh->materialNames.size())
    f.materialName = object.mesh->materialNames[p.materialIndex];
  if (!p.lighting) return f;
  if (p.shading == Shading::Phong) {
    if (p.material) f.fragment = explainLighting(scene, state, *p.material, p.pEye, p.nEye, p.visibility);
  } else {
    for (int k = 0; k < 3; ++k) {
      const FragmentProbe::Vertex& v = p.vertices[std::size_t(k)];
      if (v.material) f.vertices[std::size_t(k)] = explainLighting(scene, state, *v.material, v.pEye, v.nEye, v.visibility);
    }
  }
  return f;
}

}  // namespace

LightingExplanation explainLighting(const Scene& scene, const LightingState& state, const PreparedMaterial& material,
                                    const glm::vec3& pEye, const glm::vec3& nEye, std::span<const glm::vec3> visibility) {
  LightingExplanation e;
  e.pEye = pEye;
  e.nEye = nEye;
  e.material = material;
  const bool ggx = material.reflection == Reflection::Ggx;
  e.vEye = viewVector(state, material, pEye);  // as shade()
  e.infiniteViewer = !ggx && !state.model.localViewer;
  e.emission = material.emission;
  e.sceneAmbient = ggx ? material.ambient * material.baseColor * material.ao : material.sceneColor - material.emission;
  for (std::size_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].enabled) e.lightIndex.push_back(int(i));
  GLINT_CHECK(e.lightIndex.size() == state.lights.size());
  e.lights.resize(state.lights.size());
  e.sum = shadeTerms(state, material, pEye, nEye, e.vEye, e.lights, visibility);
  e.shadowed = !visibility.empty();
  const auto clamp01 = [](const glm::vec3& c) { return glm::clamp(c, glm::vec3(0.0f), glm::vec3(1.0f)); };
  e.clamped.primary = glm::vec4(clamp01(e.sum.primary), std::clamp(e.sum.alpha, 0.0f, 1.0f));
  e.clamped.secondary = glm::vec4(clamp01(e.sum.secondary), 0.0f);
  e.color = combine(e.clamped);
  return e;
}

namespace {
void checkBackend(Backend backend) {
  if (backend != Backend::Raster && backend != Backend::Gl)
    throw Error("", "", std::string("--backend ") + nameOf(backend) +
                            ": explain follows the lighting equation of the raster and gl backends; the ray and "
                            "radiosity backends do not evaluate it per pixel");
}
void checkPixel(const Scene& scene, int x, int y) {
  const int w = scene.image.width, h = scene.image.height;
  if (x < 0 || x >= w) throw Error("", "", "X " + std::to_string(x) + " is outside the image (0.." + std::to_string(w - 1) + ")");
  if (y < 0 || y >= h) throw Error("", "", "Y " + std::to_string(y) + " is outside the image (0.." + std::to_string(h - 1) + ")");
}
const Scene& checked(const Scene& scene, Backend backend) {
  checkBackend(backend);
  return scene;
}
}  // namespace

PixelExplainer::PixelExplainer(const Scene& scene, Backend backend)
    : scene_(checked(scene, backend)), backend_(backend), raster_(scene) {
  if (backend == Backend::Gl) {
    const std::unique_ptr<Renderer> gl = makeRenderer(Backend::Gl, scene);
    image_ = renderImage(*gl);
  }
}

PixelExplanation PixelExplainer::explain(int x, int y) {
  checkPixel(scene_, x, y);
  PixelExplanation e;
  e.x = x;
  e.y = y;
  e.backend = backend_;
  e.encoding = scene_.image.encoding;
  e.exposure = scene_.image.exposure;
  const PixelProbe probe = raster_.probe(x, y);
  e.background = probe.background;
  e.blendEncoded = probe.blendEncoded;
  e.outline = probe.outline;
  e.outlineSurface = probe.outlineSurface;
  if (probe.surface) e.surface = explainFragment(scene_, raster_.lighting(), *probe.surface);
  for (const FragmentProbe& f : probe.blended) e.blended.push_back(explainFragment(scene_, raster_.lighting(), f));
  e.raster = probe.rgba8;
  e.fromFragments = rebuildOutlined(scene_, e);
  e.rgba8 = backend_ == Backend::Gl ? bytesOf(image_.pixel(x, y)) : e.raster;
  return e;
}

PixelExplanation explainPixel(const Scene& scene, int x, int y, Backend backend) {
  checkBackend(backend);
  checkPixel(scene, x, y);
  return PixelExplainer(scene, backend).explain(x, y);
}

// ---- teaching views ----

float termValue(TermView view, const LightTerm& t) {
  switch (view) {
    case TermView::NDotL: return t.nDotL;
    case TermView::NDotH: return t.specularBase;
    case TermView::Attenuation: return t.attenuation;
    case TermView::Spot: return t.spot;
  }
  return 0.0f;
}

glm::vec3 termColor(TermView view, const LightTerm& t) {
  if (view == TermView::Spot && !t.inCone) return glm::vec3(0.15f);
  const float v = termValue(view, t);
  if (v < 0.0f) return glm::vec3(0.0f, 0.0f, 0.25f + 0.75f * std::min(-v, 1.0f));
  const float u = std::min(v, 1.0f) * 3.0f;  // black -> red -> yellow -> white
  return glm::clamp(glm::vec3(u, u - 1.0f, u - 2.0f), glm::vec3(0.0f), glm::vec3(1.0f));
}

Image termImage(const Scene& scene, TermView view, int light) {
  if (light < 0 || std::size_t(light) >= scene.lights.size())
    throw Error("", "", "light " + std::to_string(light) + " does not exist (the scene has " + std::to_string(scene.lights.size()) +
                            (scene.lights.size() == 1 ? " light)" : " lights)"));
  if (!scene.lights[std::size_t(light)].enabled) throw Error("", "", "light " + std::to_string(light) + " is disabled");
  std::size_t index = 0;  // among the enabled lights
  for (int i = 0; i < light; ++i) index += scene.lights[std::size_t(i)].enabled;
  Scene phong = scene;
  phong.render.shading = Shading::Phong;
  for (Object& o : phong.objects) o.shading.reset();
  RasterRenderer raster(phong);
  std::vector<std::optional<LightTerm>> terms;
  raster.renderLightTerms(index, terms);
  std::vector<std::uint32_t> items;
  raster.renderItems(items);
  const Encoder encoder = encoderFor(scene.image);
  Image out(scene.image.width, scene.image.height);
  const glm::vec4& bg = scene.image.background;
  for (std::size_t i = 0; i < terms.size(); ++i) {
    std::uint8_t* p = &out.rgba[4 * i];
    if (terms[i]) {
      const glm::vec3 c = termColor(view, *terms[i]);
      for (int k = 0; k < 3; ++k) p[k] = toUnorm8(c[k]);
      p[3] = 255;
    } else if (items[i] != RasterRenderer::kNoItem) {
      p[0] = p[1] = p[2] = toUnorm8(0.5f);
      p[3] = 255;
    } else {
      p[0] = encoder.channel(bg.r), p[1] = encoder.channel(bg.g), p[2] = encoder.channel(bg.b), p[3] = Encoder::alpha(bg.a);
    }
  }
  return out;
}

LightCountView lightCountImage(const Scene& scene) {
  Scene phong = scene;
  phong.render.shading = Shading::Phong;
  phong.render.lightCulling = true;
  for (Object& o : phong.objects) o.shading.reset();
  RasterRenderer raster(phong);
  Image frame(scene.image.width, scene.image.height);
  raster.render(frame);  // the lists are made while a frame shades
  std::vector<std::uint32_t> items;
  raster.renderItems(items);
  const int w = scene.image.width, h = scene.image.height, cell = RasterRenderer::kCullCell;
  const int cellsX = (w + cell - 1) / cell;
  std::uint32_t enabled = 0;
  for (const Light& l : scene.lights) enabled += l.enabled ? 1u : 0u;
  std::vector<std::uint32_t> counts = raster.lightListCounts();
  if (counts.empty()) counts.assign(std::size_t(cellsX) * std::size_t((h + cell - 1) / cell), enabled);  // nothing culled
  LightCountView v;
  std::vector<bool> covered(counts.size(), false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (items[std::size_t(y) * std::size_t(w) + std::size_t(x)] != RasterRenderer::kNoItem)
        covered[std::size_t(y / cell) * std::size_t(cellsX) + std::size_t(x / cell)] = true;
  std::size_t n = 0;
  for (std::size_t c = 0; c < counts.size(); ++c)
    if (covered[c]) v.most = std::max(v.most, counts[c]), v.mean += counts[c], ++n;
  if (n) v.mean /= double(n);
  const Encoder encoder = encoderFor(scene.image);
  const glm::vec4& bg = scene.image.background;
  v.image = Image(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      std::uint8_t* p = &v.image.rgba[4 * i];
      if (items[i] == RasterRenderer::kNoItem) {
        p[0] = encoder.channel(bg.r), p[1] = encoder.channel(bg.g), p[2] = encoder.channel(bg.b), p[3] = Encoder::alpha(bg.a);
        continue;
      }
      const std::uint32_t k = counts[std::size_t(y / cell) * std::size_t(cellsX) + std::size_t(x / cell)];
      LightTerm t;
      t.attenuation = v.most ? float(k) / float(v.most) : 0.0f;
      const glm::vec3 c = termColor(TermView::Attenuation, t);
      for (int j = 0; j < 3; ++j) p[j] = toUnorm8(c[j]);
      p[3] = 255;
    }
  return v;
}

// ---- text ----

namespace {

std::string fmt(const char* format, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, args...);
  return buf;
}
std::string v3(const glm::vec3& v) { return fmt("(%.4f, %.4f, %.4f)", double(v.x), double(v.y), double(v.z)); }
std::string v4(const glm::vec4& v) { return fmt("(%.4f, %.4f, %.4f, %.4f)", double(v.x), double(v.y), double(v.z), double(v.w)); }
std::string b4(const std::array<std::uint8_t, 4>& b) { return fmt("%d %d %d %d", b[0], b[1], b[2], b[3]); }

const char* lightKind(const Light& l) {
  if (l.position.w == 0.0f) return l.spotCutoff != 180.0f ? "directional spot" : "directional";
  return l.spotCutoff != 180.0f ? "spot" : "point";
}

void lightingText(std::string& out, const Scene& scene, const LightingExplanation& e, const std::string& indent) {
  const bool ggx = e.material.reflection == Reflection::Ggx;
  const bool separate = scene.lightModel.colorControl == ColorControl::SeparateSpecular;
  out += indent + "P_eye " + v3(e.pEye) + "  n " + v3(e.nEye) + "  V " + v3(e.vEye) +
         (ggx ? " (GGX: normalize(-P))" : e.infiniteViewer ? " (infinite viewer)" : " (local viewer)") + "\n";
  if (ggx) {
    const PreparedMaterial& m = e.material;
    out += indent + fmt("GGX: base colour (%.4f, %.4f, %.4f), metallic %.4f, roughness %.4f, ao %.4f\n", double(m.baseColor.r),
                        double(m.baseColor.g), double(m.baseColor.b), double(m.metallic), double(m.roughness), double(m.ao));
  } else {
    out += indent + fmt("reflection %s, shininess %g\n", nameOf(e.material.reflection), double(e.material.shininess));
  }
  out += indent + (ggx ? "emissive                 " : "emission e_m             ") + v3(e.emission) + "\n";
  out += indent + (ggx ? "ambient x C x ao         " : "global ambient a_m a_cs  ") + v3(e.sceneAmbient) + "\n";
  int outOfRange = 0;  // lights whose range ends before the point: listed together
  for (std::size_t i = 0; i < e.lights.size(); ++i) {
    const LightTerm& t = e.lights[i];
    const Light& l = scene.lights[std::size_t(e.lightIndex[i])];
    const bool ranged = l.range > 0.0f && l.position.w != 0.0f;
    if (ranged && rangeWindow(t.distance, l.range) == 0.0f) {
      ++outOfRange;
      continue;
    }
    std::string head = indent + fmt("light %d (%s", e.lightIndex[i], lightKind(l));
    if (l.position.w != 0.0f) head += fmt(", d %.4f", double(t.distance));
    if (ranged) head += fmt(", range %.4f, window %.4f", double(l.range), double(rangeWindow(t.distance, l.range)));
    head += fmt("): att %.4f  spot %.4f", double(t.attenuation), double(t.spot));
    if (e.shadowed && l.shadow)
      head += t.visibility.x >= 1.0f   ? "  shadow map: lit"
              : t.visibility.x <= 0.0f ? "  shadow map: in shadow (only its ambient term)"
                                       : fmt("  shadow map: %.4f lit (diffuse and specular scaled)", double(t.visibility.x));
    out += head + "\n";
    const std::string in = indent + "    ";
    if (!t.inCone) {
      out += in + "outside the spot cone: adds nothing\n";
      continue;
    }
    if (ggx) {
      if (!(t.nDotL > 0.0f)) {
        out += in + fmt("n.L %.4f <= 0: adds nothing\n", double(t.nDotL));
        continue;
      }
      out += in + fmt("n.L %.4f  n.h %.4f  D %.4f  G %.4f  F (%.4f, %.4f, %.4f)\n", double(t.nDotL), double(t.specularBase),
                      double(t.d), double(t.g), double(t.f.r), double(t.f.g), double(t.f.b));
      out += in + "radiance                 " + v3(t.radiance) + "\n";
      out += in + "diffuse lobe x L x n.L   " + v3(t.diffuse) + "\n";
      out += in + "specular lobe x L x n.L  " + v3(t.specular) + "\n";
    } else {
      out += in + "ambient a_m a_cl         " + v3(t.ambient) + "\n";
      if (t.nDotL > 0.0f) {
        if (e.material.reflection == Reflection::Toon) {
          out += in + fmt(e.material.toon.twoColor ? "diffuse: n.L %.4f, two colours  " : "diffuse: n.L %.4f in bands   ", double(t.nDotL)) +
                 v3(t.diffuse) + "\n";
          out += in + fmt("specular step: n.h %.4f^%g %s %.4f -> %g x s  ", double(t.specularBase), double(e.material.shininess),
                          t.specularPower > 0.0f ? ">=" : "<", double(e.material.toon.specularThreshold), double(t.specularPower)) +
                 v3(t.specular) + "\n";
        } else {
          out += in + fmt("diffuse n.L %.4f x d    ", double(t.nDotL)) + v3(t.diffuse) + "\n";
          out += in + fmt("specular %s %.4f^%g = %.4f x s  ", e.material.reflection == Reflection::Phong ? "r.v" : "n.h",
                          double(t.specularBase), double(e.material.shininess), double(t.specularPower)) +
                 v3(t.specular) + "\n";
        }
      } else {
        out += in + fmt("n.L %.4f <= 0: no diffuse or specular\n", double(t.nDotL));
      }
    }
    out += in + (separate ? "adds to primary          " : "adds att spot (a + d + s) ") + v3(t.primary) + "\n";
    if (separate) out += in + "adds to secondary        " + v3(t.secondary) + "\n";
  }
  if (outOfRange > 0)
    out += indent + fmt("%d light%s out of range (d >= range, window 0): add nothing\n", outOfRange, outOfRange == 1 ? "" : "s");
  out += indent + "sum                      " + v3(e.sum.primary) + fmt("  alpha %.4f", double(e.sum.alpha)) + "\n";
  if (separate) out += indent + "secondary sum            " + v3(e.sum.secondary) + "\n";
  out += indent + "clamped                  " + v4(e.clamped.primary) + "\n";
  if (separate) out += indent + "secondary clamped        " + v3(glm::vec3(e.clamped.secondary)) + "\n";
}

void fragmentText(std::string& out, const Scene& scene, const FragmentExplanation& f, const char* role) {
  const FragmentProbe& p = f.probe;
  const Object& o = scene.objects[std::size_t(f.object)];
  static const char* kKinds[] = {"triangle", "line (polygon mode)", "point (polygon mode)"};
  out += fmt("%s: object %d \"%s\", %s %zu, %s face", role, f.object, o.name.c_str(), kKinds[p.kind], f.triangle,
             p.back ? "back" : "front");
  out += fmt("\n  %s shading", nameOf(f.shading));
  if (!f.lit) out += ", unlit";
  if (!f.materialName.empty()) out += ", material \"" + f.materialName + "\"";
  if (f.lit) out += p.backMaterial ? ", back material" : ", front material";
  out += fmt(", depth %.6f\n", double(p.depth));
  if (f.shading == Shading::Phong && f.fragment) {
    if (p.mapped) {
      out += "  material maps: base " + v4(p.mapTexels[0]) + ", metallic-roughness " + v4(p.mapTexels[1]) + ", normal " +
             v4(p.mapTexels[2]) + ", occlusion " + v4(p.mapTexels[3]) + "\n";
    }
    lightingText(out, scene, *f.fragment, "  ");
    out += "  lit colour (the per-fragment path's)  " + v4(p.lit) + "\n";
  } else {
    out += "  P_eye " + v3(p.pEye) + "  n " + v3(p.nEye) + " (interpolated, for reference)\n";
    for (int k = 0; k < 3; ++k) {
      const FragmentProbe::Vertex& v = p.vertices[std::size_t(k)];
      const bool provoking = k == p.provoking;
      if (f.shading == Shading::Flat && !provoking) continue;
      out += fmt("  vertex %d of 3 (mesh vertex %u)%s", k + 1, v.index, provoking ? ", the provoking vertex" : "");
      if (f.shading != Shading::Flat) out += fmt(", weight %.4f", double(p.weights[k]));
      out += ", colour " + v4(v.color) + "\n";
      if (f.vertices[std::size_t(k)]) lightingText(out, scene, *f.vertices[std::size_t(k)], "    ");
    }
    if (f.shading == Shading::Flat)
      out += "  flat: the provoking vertex's colour  " + v4(p.lit) + "\n";
    else
      out += "  interpolated (perspective-correct)    " + v4(p.lit) + "\n";
  }
  if (p.splitSpecular) out += "  secondary colour, added after texturing  " + v3(p.litSecondary) + "\n";
  if (p.textured)
    out += fmt("  texture: (s, t) (%.4f, %.4f), lod %.3f, texel ", double(p.texcoord.x), double(p.texcoord.y), double(p.lod)) +
           v4(p.texel) + ", " + nameOf(p.env) + " -> " + v4(p.afterTexture) + "\n";
  if (p.emissionTextured) out += "  emission texture: texel " + v4(p.emissionTexel) + "\n";
  if (p.fogged) out += fmt("  fog: coordinate %.4f, factor %.4f\n", double(p.fogCoordinate), double(p.fogFactor));
  out += "  fragment colour " + v4(p.color) + "\n";
}

}  // namespace

std::string explanationText(const Scene& scene, const PixelExplanation& e) {
  std::string out = fmt("pixel (%d, %d), backend %s: rgba8 %s\n", e.x, e.y, nameOf(e.backend), b4(e.rgba8).c_str());
  if (e.surface)
    fragmentText(out, scene, *e.surface, "surface");
  else
    out += "background " + v4(e.background) + "\n";
  for (const FragmentExplanation& f : e.blended) fragmentText(out, scene, f, "blended over it");
  if (!e.blended.empty())
    out += std::string("blending: source alpha, one minus source alpha, in ") + (e.blendEncoded ? "sRGB-encoded" : "linear") + " values\n";
  if (scene.render.outline) {
    const Outline& o = *scene.render.outline;
    const glm::vec4& s = e.outlineSurface;
    const std::string seen = covered(s) ? fmt("the surface there: normal %s, eye depth %.4f", v3(glm::vec3(s)).c_str(), double(s.w))
                                        : std::string("no surface there");
    static const char* const why[] = {"", "a neighbour shows the background", "a neighbour is farther by more than depth_threshold",
                                      "a neighbour's normal turns by more than crease_angle", "|n.v| is below threshold"};
    if (e.outline == OutlineEdge::None)
      out += "outline (" + std::string(o.mode == OutlineMode::Image ? "image" : "object") + "): not on it; " + seen + "\n";
    else
      out += std::string("outline (") + nameOf(e.outline) + "): " + why[int(e.outline)] + "; " + seen + "; mixed with " +
             v4(o.color) + "\n";
  }
  out += fmt("encoded: %s, exposure %g -> %s", e.encoding == Encoding::Srgb ? "sRGB" : "linear", double(e.exposure),
             b4(e.fromFragments).c_str());
  if (e.backend != Backend::Raster) out += std::string("\n") + nameOf(e.backend) + " backend's pixel " + b4(e.rgba8) + ", raster " + b4(e.raster);
  out += "\n";
  return out;
}

// ---- JSON ----

namespace {

using Json = nlohmann::ordered_json;

// A float as the shortest decimal that reads back as it (0.02, not 0.019999999552965164).
double jf(float v) {
  if (!std::isfinite(v)) return double(v);  // written as null
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
}
Json j3(const glm::vec3& v) { return Json::array({jf(v.x), jf(v.y), jf(v.z)}); }
Json j4(const glm::vec4& v) { return Json::array({jf(v.x), jf(v.y), jf(v.z), jf(v.w)}); }
Json jb(const std::array<std::uint8_t, 4>& b) { return Json::array({b[0], b[1], b[2], b[3]}); }

Json lightingJson(const Scene& scene, const LightingExplanation& e) {
  const bool ggx = e.material.reflection == Reflection::Ggx;
  Json j;
  j["position_eye"] = j3(e.pEye);
  j["normal_eye"] = j3(e.nEye);
  j["view"] = j3(e.vEye);
  j["infinite_viewer"] = e.infiniteViewer;
  j["reflection"] = nameOf(e.material.reflection);
  if (ggx) {
    j["base_color"] = j4(glm::vec4(e.material.baseColor, e.material.alpha));
    j["metallic"] = jf(e.material.metallic);
    j["roughness"] = jf(e.material.roughness);
    j["ao"] = jf(e.material.ao);
  } else {
    j["shininess"] = jf(e.material.shininess);
  }
  j["emission"] = j3(e.emission);
  j["global_ambient"] = j3(e.sceneAmbient);
  Json lights = Json::array();
  for (std::size_t i = 0; i < e.lights.size(); ++i) {
    const LightTerm& t = e.lights[i];
    const Light& l = scene.lights[std::size_t(e.lightIndex[i])];
    Json lj;
    lj["light"] = e.lightIndex[i];
    lj["type"] = lightKind(l);
    lj["in_cone"] = t.inCone;
    if (e.shadowed && l.shadow) lj["visibility"] = jf(t.visibility.x);
    if (l.position.w != 0.0f) lj["distance"] = jf(t.distance);
    if (l.range > 0.0f && l.position.w != 0.0f) {
      lj["range"] = jf(l.range);
      lj["window"] = jf(rangeWindow(t.distance, l.range));
    }
    lj["attenuation"] = jf(t.attenuation);
    lj["spot"] = jf(t.spot);
    lj["n_dot_l"] = jf(t.nDotL);
    lj[e.material.reflection == Reflection::Phong ? "r_dot_v" : "n_dot_h"] = jf(t.specularBase);
    if (ggx) {
      lj["d"] = jf(t.d);
      lj["g"] = jf(t.g);
      lj["f"] = j3(t.f);
      lj["radiance"] = j3(t.radiance);
    } else {
      lj["specular_power"] = jf(t.specularPower);
      lj["ambient"] = j3(t.ambient);
    }
    lj["diffuse"] = j3(t.diffuse);
    lj["specular"] = j3(t.specular);
    lj["primary"] = j3(t.primary);
    lj["secondary"] = j3(t.secondary);
    lights.push_back(std::move(lj));
  }
  j["lights"] = std::move(lights);
  j["sum"] = {{"primary", j3(e.sum.primary)}, {"secondary", j3(e.sum.secondary)}, {"alpha", jf(e.sum.alpha)}};
  j["clamped"] = {{"primary", j4(e.clamped.primary)}, {"secondary", j3(glm::vec3(e.clamped.secondary))}};
  j["color"] = j4(e.color);
  return j;
}

Json fragmentJson(const Scene& scene, const FragmentExplanation& f) {
  const FragmentProbe& p = f.probe;
  static const char* kKinds[] = {"triangle", "line", "point"};
  Json j;
  j["object"] = f.object;
  j["object_name"] = scene.objects[std::size_t(f.object)].name;
  j["triangle"] = f.triangle;
  j["primitive"] = kKinds[p.kind];
  j["face"] = p.back ? "back" : "front";
  j["shading"] = nameOf(f.shading);
  j["lit"] = f.lit;
  if (f.lit) j["material_side"] = p.backMaterial ? "back" : "front";
  if (!f.materialName.empty()) j["material"] = f.materialName;
  j["depth"] = jf(p.depth);
  j["position_eye"] = j3(p.pEye);
  j["normal_eye"] = j3(p.nEye);
  j["weights"] = j3(p.weights);
  if (f.fragment) j["lighting"] = lightingJson(scene, *f.fragment);
  if (f.shading != Shading::Phong) {
    Json vs = Json::array();
    for (int k = 0; k < 3; ++k) {
      const FragmentProbe::Vertex& v = p.vertices[std::size_t(k)];
      Json vj;
      vj["index"] = v.index;
      vj["weight"] = jf(p.weights[k]);
      vj["color"] = j4(v.color);
      if (p.splitSpecular) vj["secondary"] = j3(v.secondary);
      if (f.vertices[std::size_t(k)]) vj["lighting"] = lightingJson(scene, *f.vertices[std::size_t(k)]);
      vs.push_back(std::move(vj));
    }
    j["vertices"] = std::move(vs);
    j["provoking"] = p.provoking;
  }
  if (p.mapped)
    j["maps"] = {{"base_color", j4(p.mapTexels[0])},
                 {"metallic_roughness", j4(p.mapTexels[1])},
                 {"normal", j4(p.mapTexels[2])},
                 {"occlusion", j4(p.mapTexels[3])},
                 {"inputs",
                  {{"base_color", j4(p.mapInputs.baseColor)},
                   {"metallic", jf(p.mapInputs.metallic)},
                   {"roughness", jf(p.mapInputs.roughness)},
                   {"ao", jf(p.mapInputs.ao)}}}};
  j["lit_color"] = j4(p.lit);
  if (p.splitSpecular) j["secondary"] = j3(p.litSecondary);
  if (p.textured)
    j["texture"] = {{"texcoord", {jf(p.texcoord.x), jf(p.texcoord.y)}},
                    {"lod", jf(p.lod)},
                    {"texel", j4(p.texel)},
                    {"env", nameOf(p.env)},
                    {"color", j4(p.afterTexture)}};
  if (p.emissionTextured) j["emission_texture"] = {{"texel", j4(p.emissionTexel)}};
  if (p.fogged) j["fog"] = {{"coordinate", jf(p.fogCoordinate)}, {"factor", jf(p.fogFactor)}};
  j["color"] = j4(p.color);
  return j;
}

}  // namespace

std::string explanationJson(const Scene& scene, const PixelExplanation& e) {
  Json j;
  j["x"] = e.x;
  j["y"] = e.y;
  j["backend"] = nameOf(e.backend);
  j["rgba8"] = jb(e.rgba8);
  j["raster_rgba8"] = jb(e.raster);
  j["from_fragments_rgba8"] = jb(e.fromFragments);
  j["encoding"] = e.encoding == Encoding::Srgb ? "srgb" : "linear";
  j["exposure"] = jf(e.exposure);
  j["background"] = j4(e.background);
  j["surface"] = e.surface ? fragmentJson(scene, *e.surface) : Json(nullptr);
  Json blended = Json::array();
  for (const FragmentExplanation& f : e.blended) blended.push_back(fragmentJson(scene, f));
  j["blended"] = std::move(blended);
  if (!e.blended.empty()) j["blend_space"] = e.blendEncoded ? "srgb" : "linear";
  if (scene.render.outline) {
    Json o;
    o["edge"] = nameOf(e.outline);
    o["normal"] = covered(e.outlineSurface) ? j3(glm::vec3(e.outlineSurface)) : Json(nullptr);
    o["eye_depth"] = covered(e.outlineSurface) ? Json(jf(e.outlineSurface.w)) : Json(nullptr);
    j["outline"] = std::move(o);
  }
  return j.dump(2) + "\n";
}

}  // namespace glint
