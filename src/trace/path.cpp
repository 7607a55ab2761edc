// The `path` backend: Monte Carlo path tracing of the rendering equation (Kajiya 1986, "The
// Rendering Equation") with next-event estimation, multiple importance sampling (Veach 1997,
// "Robust Monte Carlo Methods for Light Transport Simulation", ch. 9: the power heuristic, beta = 2)
// and Russian roulette. docs/scene-format.md#path states the physical reading of the scene that
// this file implements.
#include <glint/error.h>
#include <glint/trace.h>

#include "accel/accel_scene.h"
#include "core/parallel.h"
#include "shading/bsdf.h"
#include "shading/frame.h"
#include "shading/optics.h"
#include "trace/camera_rays.h"
#include "trace/path.h"
#include "trace/path_lights.h"
#include "trace/pixel_loop.h"
#include "trace/sampling.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <set>
#include <string>
#include <vector>

namespace glint {

namespace {

constexpr std::uint64_t kPathPurpose = 0x5061746800000000ull;  // seeds of `path`, apart from `trace`'s
constexpr int kMaxCrossings = 256;  // culled surfaces a primary ray passes before it gives up
constexpr int kRouletteDepth = 3;   // Russian roulette from the third path vertex on
constexpr float kMaxSurvival = 0.95f;
constexpr float kShort = 1.0f - 1e-5f;  // shadow rays stop just short of their target
constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr float kInvPi = std::numbers::inv_pi_v<float>;

float maxOf(const glm::vec3& c) { return std::max(c.r, std::max(c.g, c.b)); }
bool finite(const glm::vec3& c) { return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b); }

// Veach's power heuristic with beta = 2 for the strategy of density a against one of density b.
float powerHeuristic(float a, float b) {
  const float a2 = a * a, b2 = b * b;
  return a2 > 0.0f ? a2 / (a2 + b2) : 0.0f;
}

struct Scratch {
  std::vector<glm::vec2> pixel, light, direction, choices;
  std::vector<int> perm;
};

// The random numbers one path vertex uses: which light and where on it, which lobe and which
// direction from it. A pixel's samples take their first vertex's from stratified sets (N-rooks,
// each set shuffled on its own: Shirley 1991; pbrt's "padding"), the later ones at random.
struct VertexSamples {
  float pick = 0.0f, lobe = 0.0f;
  glm::vec2 light{0.0f}, direction{0.0f};
  static VertexSamples random(trace::Rng& rng) {
    VertexSamples v;
    v.pick = rng.uniform();
    v.lobe = rng.uniform();
    v.light = {rng.uniform(), rng.uniform()};
    v.direction = {rng.uniform(), rng.uniform()};
    return v;
  }
};

// The lobes of a material and the probability of choosing each: proportional to the largest
// channel of its albedo.
struct Lobes {
  float diffuse = 0.0f, specular = 0.0f, reflective = 0.0f, transmissive = 0.0f;
  explicit Lobes(const PhysicalMaterial& m) {
    diffuse = maxOf(m.diffuse);
    specular = maxOf(m.specular);
    reflective = maxOf(m.reflective);
    transmissive = maxOf(m.transmissive);
    const float total = diffuse + specular + reflective + transmissive;
    if (total > 0.0f) {
      diffuse /= total;
      specular /= total;
      reflective /= total;
      transmissive /= total;
    }
  }
};

// A hit's local frame: the outgoing direction and both normals turned to its side.
struct LocalFrame {
  glm::vec3 wo, ng, ns;
};

// The non-delta part of the BSDF, f(wo, wi) = rho_d / pi + rho_s (n + 2) / (2 pi) cos^n(alpha),
// alpha between wi and the mirror direction of -wo (the normalized Phong lobe), for wi above both
// normals; and the density with which sampleLobe draws wi through its diffuse and Phong lobes.
struct Glossy {
  glm::vec3 f{0.0f};
  float pdf = 0.0f;
};
Glossy glossy(const PhysicalMaterial& m, const Lobes& lobes, const LocalFrame& s, const glm::vec3& wi) {
  Glossy g;
  const float cosTheta = glm::dot(s.ns, wi);
  if (!(cosTheta > 0.0f) || !(glm::dot(s.ng, wi) > 0.0f)) return g;
  const glm::vec3 mirror = 2.0f * glm::dot(s.ns, s.wo) * s.ns - s.wo;
  const float cosAlpha = glm::dot(mirror, wi);
  g.f = m.diffuse * kInvPi + m.specular * phongLobe(cosAlpha, m.shininess);
  g.pdf = lobes.diffuse * cosTheta * kInvPi + lobes.specular * phongLobePdf(cosAlpha, m.shininess);
  return g;
}

// N-rooks points in a random order: nRooks puts point i in row i, so sets meant to be
// independent of each other must not be paired by index as they come.
void shuffledRooks(int n, trace::Rng& rng, std::vector<glm::vec2>& out, std::vector<int>& perm) {
  trace::nRooks(n, rng, out, perm);
  for (int i = n - 1; i > 0; --i) std::swap(out[std::size_t(i)], out[rng.below(std::uint32_t(i + 1))]);
}

glm::vec3 inFrame(const glm::vec3& local, const glm::vec3& axis) {
  glm::vec3 t, b;
  trace::basis(axis, t, b);
  return local.x * t + local.y * b + local.z * axis;
}

}  // namespace

struct PathRenderer::Impl {
  Scene scene;
  RenderOptions options;
  trace::PathTuning tuning;
  View view;
  trace::CameraRays camera;
  accel::AccelScene accel;
  trace::PathMaterials materials;
  trace::PathLights lights;
  mutable std::vector<Scratch> scratch;  // one per worker thread

  Impl(const Scene& s, const RenderOptions& o, const trace::PathTuning& t)
      : scene(s),
        options(o),
        tuning(t),
        view(sceneView(scene)),
        camera(view),
        accel(scene),
        materials(readMaterials(scene)),
        lights(scene, accel, materials, worldLights(scene, camera.eyeFromWorld(), "path"), tuning.lightSelection) {
    scratch.resize(std::size_t(resolveThreadCount(options.threads)));
  }

  // Every object's materials read physically; one warning per material that had to change.
  static trace::PathMaterials readMaterials(const Scene& scene) {
    trace::PathMaterials pm;
    pm.twoSide = scene.lightModel.twoSide;
    std::vector<std::string> warnings;
    for (const Object& o : scene.objects) {
      const std::string object = "object '" + o.name + "'";
      std::vector<PhysicalMaterial> front, back;
      if (o.useMeshMaterials && o.mesh && o.mesh->hasMaterials()) {
        // Mesh materials light both sides (as the frame set-up has it).
        for (std::size_t i = 0; i < o.mesh->materials.size(); ++i) {
          const std::string name = i < o.mesh->materialNames.size() ? o.mesh->materialNames[i] : std::to_string(i);
          front.push_back(physicalMaterial(o.mesh->materials[i], "material '" + name + "' of " + object, &warnings));
        }
        back = front;
      } else {
        front.push_back(physicalMaterial(o.material, "material of " + object, &warnings));
        // The back material matters only where back faces are lit with it.
        back.push_back(o.backMaterial && scene.lightModel.twoSide
                           ? physicalMaterial(*o.backMaterial, "back material of " + object, &warnings)
                           : front[0]);
      }
      pm.front.push_back(std::move(front));
      pm.back.push_back(std::move(back));
    }
    std::set<std::string> said;
    for (const std::string& w : warnings)
      if (said.insert(w).second) printWarning("path: " + w);
    return pm;
  }

  // The first hit along a primary ray that culling keeps (render.cull acts on primary rays only,
  // as in the Whitted tracer).
  accel::Hit primaryHit(accel::Ray ray) const {
    const Cull cull = scene.render.cull;
    for (int k = 0; k < kMaxCrossings; ++k) {
      const accel::Hit hit = accel.intersect(ray);
      if (!hit.found() || cull == Cull::None) return hit;
      const bool front = glm::dot(hit.geometricNormal, ray.direction) < 0.0f;
      if ((cull == Cull::Back && front) || (cull == Cull::Front && !front)) return hit;
      ray.tnear = std::nextafter(hit.t, kInfinity);
    }
    return {};
  }

  // The weight of an area light that a ray found after a scattering of density `pdfBsdf` from
  // `from` (0: the camera or a delta lobe, which light sampling cannot reproduce).
  float hitWeight(std::uint32_t emitter, float pdfBsdf, const glm::vec3& from, const glm::vec3& x) const {
    if (pdfBsdf <= 0.0f) return 1.0f;
    switch (tuning.strategy) {
      case trace::PathStrategy::LightsOnly: return 0.0f;
      case trace::PathStrategy::BsdfOnly: return 1.0f;
      case trace::PathStrategy::Mis: break;
    }
    if (emitter == trace::PathLights::kNone) return 1.0f;
    return powerHeuristic(pdfBsdf, lights.probability(emitter) * lights.pdf(emitter, from, x));
  }

  // Next-event estimation at a surface point: one light, chosen by power, one shadow ray.
  glm::vec3 nextEvent(const PhysicalMaterial& m, const Lobes& lobes, const LocalFrame& s, const glm::vec3& p,
                      const VertexSamples& vs) const {
    float chosen = 0.0f;
    const std::uint32_t i = lights.pick(vs.pick, chosen);
    const glm::vec2& u = vs.light;
    if (!lights.isDelta(i) && tuning.strategy == trace::PathStrategy::BsdfOnly) return glm::vec3(0.0f);
    const trace::LightSample ls = lights.sample(i, p, u);
    if (!(ls.pdf > 0.0f) || !(chosen > 0.0f)) return glm::vec3(0.0f);
    const Glossy g = glossy(m, lobes, s, ls.direction);
    if (!(maxOf(g.f) > 0.0f)) return glm::vec3(0.0f);
    accel::Ray shadow;
    shadow.origin = accel::offsetRayOrigin(p, s.ng);
    if (ls.directional) {
      shadow.direction = ls.direction;
      shadow.tfar = kInfinity;
    } else {
      shadow.direction = ls.target - shadow.origin;
      shadow.tfar = kShort;
    }
    if (accel.occluded(shadow)) return glm::vec3(0.0f);
    const glm::vec3 arriving = g.f * ls.value * glm::dot(s.ns, ls.direction);
    if (ls.delta) return arriving / chosen;
    const float pdfLight = chosen * ls.pdf;
    const float w = tuning.strategy == trace::PathStrategy::Mis ? powerHeuristic(pdfLight, g.pdf) : 1.0f;
    return arriving * (w / pdfLight);
  }

  // One path from the camera ray `ray` (unit direction): its radiance and whether it hit a surface.
  glm::vec4 radiance(accel::Ray ray, const VertexSamples& first, trace::Rng& rng) const {
    const int maxDepth = scene.render.path.maxDepth;
    const glm::vec4& background = scene.image.background;
    glm::vec3 sum(0.0f), beta(1.0f);
    float alpha = background.a;
    float pdfBsdf = 0.0f;     // the density of the last scattering (0: camera or delta lobe)
    glm::vec3 from = ray.origin;  // where it happened
    // depth counts path vertices after the camera: the one this ray is about to find.
    for (int depth = 1;; ++depth) {
      const accel::Hit hit = depth == 1 ? primaryHit(ray) : accel.intersect(ray);
      lights.forEachSphereLight(ray.origin, ray.direction, ray.tnear, hit.found() ? hit.t : ray.tfar,
                                [&](std::uint32_t i, const glm::vec3& le, const glm::vec3& x) {
                                  sum += beta * le * hitWeight(i, pdfBsdf, from, x);
                                });
      if (!hit.found()) {
        // A constant environment: the background colour is the radiance from every direction.
        sum += beta * glm::vec3(background);
        break;
      }
      if (depth == 1) alpha = 1.0f;
      const accel::SurfacePoint sp = accel.surface(ray, hit);
      const glm::vec3 le = materials.emission(sp.object, sp.materialSlot, sp.frontFacing);
      if (maxOf(le) > 0.0f)
        sum += beta * le * hitWeight(lights.emitterOf(sp.object, sp.primitive), pdfBsdf, from, sp.position);
      if (depth >= maxDepth) break;

      const PhysicalMaterial& m = materials.at(sp.object, sp.materialSlot, sp.frontFacing);
      const Lobes lobes(m);
      const float total = lobes.diffuse + lobes.specular + lobes.reflective + lobes.transmissive;
      if (!(total > 0.0f)) break;
      // The surface reflects on both sides: normals turned to the side the ray came from.
      LocalFrame s;
      s.wo = -ray.direction;
      s.ng = sp.frontFacing ? sp.geometricNormal : -sp.geometricNormal;
      s.ns = sp.frontFacing ? sp.shadingNormal : -sp.shadingNormal;
      if (!(glm::dot(s.ns, s.wo) > 0.0f)) s.ns = s.ng;
      const VertexSamples vs = depth == 1 ? first : VertexSamples::random(rng);
      if (m.hasNonDelta() && lights.count() > 0) sum += beta * nextEvent(m, lobes, s, sp.position, vs);

      // Choose a lobe, then a direction from it.
      const float u = vs.lobe;
      const glm::vec2& v = vs.direction;
      accel::Ray next;
      next.tfar = kInfinity;
      if (u < lobes.diffuse + lobes.specular) {
        const glm::vec3 mirror = 2.0f * glm::dot(s.ns, s.wo) * s.ns - s.wo;
        const glm::vec3 wi = u < lobes.diffuse ? inFrame(trace::sampleCosineHemisphere(v), s.ns)
                                               : inFrame(samplePhongLobe(v, m.shininess), mirror);
        const Glossy g = glossy(m, lobes, s, wi);
        if (!(g.pdf > 0.0f)) break;  // below the surface
        beta *= g.f * (glm::dot(s.ns, wi) / g.pdf);
        pdfBsdf = g.pdf;
        next.direction = wi;
        next.origin = accel::offsetRayOrigin(sp.position, s.ng);
      } else {
        // The delta lobes, as the Whitted tracer has them: a mirror, and a dielectric whose
        // Fresnel reflectance (fresnelDielectric) chooses between reflection and refraction.
        const glm::vec3 d = ray.direction;
        const bool mirrorLobe = u < lobes.diffuse + lobes.specular + lobes.reflective;
        bool refracting = false;
        if (mirrorLobe) {
          beta *= m.reflective / lobes.reflective;
        } else {
          const float eta = sp.frontFacing ? 1.0f / m.ior : m.ior;
          std::optional<glm::vec3> refracted = refract(d, s.ns, eta);
          if (refracted && !(glm::dot(*refracted, s.ng) < 0.0f)) refracted = refract(d, s.ng, eta);
          const float fresnel = refracted ? fresnelDielectric(-glm::dot(d, s.ns), eta) : 1.0f;
          beta *= m.transmissive / lobes.transmissive;
          if (refracted && rng.uniform() >= fresnel) {
            refracting = true;
            next.direction = *refracted;
            next.origin = accel::offsetRayOrigin(sp.position, -s.ng);
          }
        }
        if (!refracting) {
          next.direction = reflect(d, s.ns);
          if (!(glm::dot(next.direction, s.ng) > 0.0f)) next.direction = reflect(d, s.ng);
          next.origin = accel::offsetRayOrigin(sp.position, s.ng);
        }
        next.direction = glm::normalize(next.direction);
        pdfBsdf = 0.0f;
      }
      from = sp.position;
      // Russian roulette: survival by the throughput's largest channel, the survivors reweighted.
      if (depth >= kRouletteDepth) {
        const float survive = std::min(kMaxSurvival, maxOf(beta));
        if (!(rng.uniform() < survive)) break;
        beta /= survive;
      }
      ray = next;
    }
    return glm::vec4(sum, alpha);
  }

  // Returns how many of the pixel's samples were dropped as non-finite.
  int pixel(int x, int y, int thread, float* out) const {
    Scratch& s = scratch[std::size_t(thread)];
    trace::Rng rng = trace::pixelRng(x, y, kPathPurpose + tuning.seed);
    const int n = scene.render.path.samples;
    trace::nRooks(n, rng, s.pixel, s.perm);
    shuffledRooks(n, rng, s.light, s.perm);
    shuffledRooks(n, rng, s.direction, s.perm);
    shuffledRooks(n, rng, s.choices, s.perm);
    glm::dvec4 total(0.0);
    int kept = 0;
    for (int k = 0; k < n; ++k) {
      const std::size_t i = std::size_t(k);
      const glm::vec2 u = s.pixel[i];
      VertexSamples first;
      first.pick = s.choices[i].x;
      first.lobe = s.choices[i].y;
      first.light = s.light[i];
      first.direction = s.direction[i];
      accel::Ray ray = camera.ray(float(x) + u.x, float(y) + u.y);
      // Unit directions from here on; t scales with them, so GL's near and far clipping stays.
      const float len = glm::length(ray.direction);
      ray.direction /= len;
      ray.tnear *= len;
      ray.tfar *= len;
      const glm::vec4 l = radiance(ray, first, rng);
      if (!finite(glm::vec3(l)) || !std::isfinite(l.a)) continue;
      total += glm::dvec4(l);
      ++kept;
    }
    const glm::vec4 mean = kept > 0 ? glm::vec4(total / double(kept)) : glm::vec4(0.0f);
    out[0] = mean.r;
    out[1] = mean.g;
    out[2] = mean.b;
    out[3] = mean.a;
    return n - kept;
  }
};

PathRenderer::PathRenderer(const Scene& scene, const RenderOptions& options)
    : PathRenderer(scene, options, trace::PathTuning{}) {}
PathRenderer::PathRenderer(const Scene& scene, const RenderOptions& options, const trace::PathTuning& tuning)
    : impl_(std::make_unique<Impl>(scene, options, tuning)) {}
PathRenderer::~PathRenderer() = default;

void PathRenderer::renderRows(Film& film, int y0, int y1) {
  const Impl& impl = *impl_;
  std::atomic<std::uint64_t> dropped{0};
  trace::renderTiles(film, impl.view.width, y0, y1, impl.options, [&impl, &dropped](int x, int y, int thread, float* rgba) {
    if (const int n = impl.pixel(x, y, thread, rgba)) dropped.fetch_add(std::uint64_t(n), std::memory_order_relaxed);
  });
  if (const std::uint64_t n = dropped.load())
    printWarning("path: " + std::to_string(n) + " samples came out non-finite (NaN or infinite) and were dropped");
}

void PathRenderer::renderRows(Image& image, int y0, int y1) {
  Film film;
  renderRows(film, y0, y1);
  image = encode(film, encoderFor(impl_->scene.image));
}

void PathRenderer::render(Film& film) { renderRows(film, 0, impl_->view.height); }

void PathRenderer::render(Image& image) { renderRows(image, 0, impl_->view.height); }

std::string PathRenderer::description() const {
  return "backend=path threads=" + std::to_string(resolveThreadCount(impl_->options.threads)) +
         " samples=" + std::to_string(impl_->scene.render.path.samples);
}

}  // namespace glint
