// The `trace` backend: Whitted ray tracing (Whitted 1980, "An Improved Illumination Model for
// Shaded Display") with OpenGL's lighting equation as the local model. docs/scene-format.md#trace
// states the semantics this file implements.
#include <glint/trace.h>

#include "accel/accel_scene.h"
#include "core/parallel.h"
#include "shading/frame.h"
#include "shading/optics.h"
#include "trace/camera_rays.h"
#include "trace/pixel_loop.h"
#include "trace/sampling.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace glint {

namespace {

constexpr std::uint64_t kTracePurpose = 0x5472616365000000ull;  // seeds of `trace`, apart from `path`'s
constexpr float kMinWeight = 1.0f / 512.0f;
constexpr int kMaxCrossings = 256;  // surfaces a shadow ray passes through before it counts as blocked
constexpr float kInfinity = std::numeric_limits<float>::infinity();

// A light where shadow rays go: world position (positional) or unit direction towards it.
struct ShadowLight {
  bool directional = true;
  glm::vec3 world{0.0f};
  float radius = 0.0f;
};

struct Scratch {
  std::vector<glm::vec3> visibility;
  std::vector<glm::vec2> samples, lightSamples;
  std::vector<int> perm;
  std::vector<std::uint32_t> crossed;
  RayCounts rays;
};

float maxOf(const glm::vec3& c) { return std::max(c.r, std::max(c.g, c.b)); }
glm::vec3 clamp01(const glm::vec3& c) { return glm::clamp(c, glm::vec3(0.0f), glm::vec3(1.0f)); }

}  // namespace

struct TraceRenderer::Impl {
  Scene scene;
  RenderOptions options;
  View view;
  Frame frame;
  trace::CameraRays camera;
  accel::AccelScene accel;
  glm::mat3 eyeFromWorld3{1.0f};
  std::vector<ShadowLight> lights;  // one per frame.lighting.lights
  bool anyTransmissive = false;
  mutable std::vector<Scratch> scratch;  // one per worker thread

  Impl(const Scene& s, const RenderOptions& o)
      : scene(s), options(o), view(sceneView(scene)), frame(makeFrame(scene, view)), camera(view), accel(scene) {
    eyeFromWorld3 = glm::mat3(camera.eyeFromWorld());
    const glm::mat4& worldFromEye = camera.worldFromEye();
    std::size_t k = 0;
    for (const Light& light : scene.lights) {
      if (!light.enabled) continue;
      const EyeLight& l = frame.lighting.lights[k++];
      ShadowLight sl;
      sl.directional = l.directional;
      sl.world = l.directional ? glm::normalize(glm::mat3(worldFromEye) * l.position)
                               : glm::vec3(worldFromEye * glm::vec4(l.position, 1.0f));
      sl.radius = light.radius;
      lights.push_back(sl);
    }
    for (const Object& o : scene.objects) {
      anyTransmissive = anyTransmissive || maxOf(o.material.transmissive) > 0.0f ||
                        (o.backMaterial && maxOf(o.backMaterial->transmissive) > 0.0f);
      if (o.useMeshMaterials && o.mesh)
        for (const Material& m : o.mesh->materials) anyTransmissive = anyTransmissive || maxOf(m.transmissive) > 0.0f;
    }
    scratch.resize(std::size_t(resolveThreadCount(options.threads)));
  }

  // The material a surface is lit with: the back material only for back faces under two-sided
  // lighting (as OpenGL chooses it), the mesh's own when the object uses them.
  const Material& material(std::uint32_t object, std::uint32_t slot, bool back) const {
    const Object& o = scene.objects[object];
    if (frame.objects[object].meshMaterials) return o.mesh->materials[slot];
    return back ? o.back() : o.material;
  }

  std::uint32_t slotOf(const accel::Hit& hit) const {
    const auto& shape = accel.shapes()[hit.object];
    return shape.isSphere || shape.mesh.materialSlot.empty() ? 0u : shape.mesh.materialSlot[hit.primitive];
  }

  // What reaches the end of a shadow ray: 0 behind an opaque surface, else the product of the
  // transmissive colours of the objects it passes through (each object once), unbent.
  glm::vec3 transmittance(accel::Ray ray, Scratch& s) const {
    ++s.rays.shadow;
    if (!anyTransmissive) return accel.occluded(ray) ? glm::vec3(0.0f) : glm::vec3(1.0f);
    glm::vec3 t(1.0f);
    s.crossed.clear();
    for (int k = 0; k < kMaxCrossings; ++k) {
      const accel::Hit hit = accel.intersect(ray);
      if (!hit.found()) return t;
      const glm::vec3 kt = material(hit.object, slotOf(hit), false).transmissive;
      if (maxOf(kt) <= 0.0f) return glm::vec3(0.0f);
      if (std::find(s.crossed.begin(), s.crossed.end(), hit.object) == s.crossed.end()) {
        t *= kt;
        s.crossed.push_back(hit.object);
      }
      const glm::vec3 p = ray.origin + hit.t * ray.direction;
      const glm::vec3 side = glm::dot(hit.geometricNormal, ray.direction) < 0.0f ? -hit.geometricNormal : hit.geometricNormal;
      ray.origin = accel::offsetRayOrigin(p, side);
      ray.tfar -= hit.t;
      if (!(ray.tfar > 0.0f)) return t;
    }
    return glm::vec3(0.0f);
  }

  // Shadow rays from surface point p (geometric normal ng) to light i: the visible fraction.
  glm::vec3 visibility(std::size_t i, const glm::vec3& p, const glm::vec3& ng, trace::Rng& rng, Scratch& s) const {
    const ShadowLight& l = lights[i];
    auto from = [&](const glm::vec3& towards) {
      return accel::offsetRayOrigin(p, glm::dot(ng, towards) >= 0.0f ? ng : -ng);
    };
    accel::Ray ray;
    if (l.directional) {
      ray.origin = from(l.world);
      ray.direction = l.world;
      ray.tfar = kInfinity;
      return transmittance(ray, s);
    }
    constexpr float kShort = 1.0f - 1e-5f;  // stop just short of the light
    if (l.radius <= 0.0f) {
      ray.origin = from(l.world - p);
      ray.direction = l.world - ray.origin;
      ray.tfar = kShort;
      return transmittance(ray, s);
    }
    // A spherical light: stratified points on the part of the sphere facing p (uniform in the
    // solid angle it subtends), or on all of it when p is inside.
    const int n = scene.render.trace.lightSamples;
    trace::nRooks(n, rng, s.lightSamples, s.perm);
    const glm::vec3 origin = from(l.world - p);
    const glm::vec3 toCenter = l.world - origin;
    const float d = glm::length(toCenter);
    glm::vec3 sum(0.0f);
    if (d > l.radius) {
      const glm::vec3 w = toCenter / d;
      glm::vec3 t, b;
      trace::basis(w, t, b);
      const float sinMax2 = (l.radius / d) * (l.radius / d);
      const float cosMax = std::sqrt(std::max(0.0f, 1.0f - sinMax2));
      for (const glm::vec2& u : s.lightSamples) {
        const glm::vec3 local = trace::sampleCone(u, cosMax);
        ray.origin = origin;
        ray.direction = local.x * t + local.y * b + local.z * w;
        const double hit = accel::intersectSphere(glm::dvec3(origin), glm::dvec3(ray.direction), glm::dvec3(l.world),
                                                  double(l.radius), 0.0, 1e300);
        // At the rim rounding may miss: the tangent distance.
        ray.tfar = kShort * (hit > 0.0 ? float(hit) : std::sqrt(std::max(0.0f, d * d - l.radius * l.radius)));
        sum += transmittance(ray, s);
      }
    } else {
      for (const glm::vec2& u : s.lightSamples) {
        ray.origin = origin;
        ray.direction = l.world + l.radius * trace::sampleSphere(u) - origin;
        ray.tfar = kShort;
        sum += transmittance(ray, s);
      }
    }
    return sum / float(n);
  }

  // The first hit along a primary ray that culling keeps (render.cull acts on primary rays only).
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

  // Light arriving along `ray` (rgb) and, for primary rays, the pixel's alpha.
  glm::vec4 radiance(const accel::Ray& ray, int depth, float weight, trace::Rng& rng, Scratch& s) const {
    if (depth > scene.render.trace.maxDepth) return glm::vec4(0.0f);
    const bool primary = depth == 0;
    ++(primary ? s.rays.primary : s.rays.secondary);
    const accel::Hit hit = primary ? primaryHit(ray) : accel.intersect(ray);
    if (!hit.found()) return scene.image.background;
    const accel::SurfacePoint sp = accel.surface(ray, hit);
    const ObjectFrame& of = frame.objects[sp.object];
    const bool back = !sp.frontFacing && scene.lightModel.twoSide;
    const std::uint32_t slot = of.meshMaterials ? sp.materialSlot : 0u;
    const PreparedMaterial& pm = back ? of.back[slot] : of.front[slot];

    // The local colour: eq. 2.1 at the hit, each light scaled by what its shadow rays see.
    const glm::vec3 n = back ? -sp.shadingNormal : sp.shadingNormal;
    const glm::vec3 pEye = glm::vec3(camera.eyeFromWorld() * glm::vec4(sp.position, 1.0f));
    const glm::vec3 nEye = glm::normalize(eyeFromWorld3 * n);
    const glm::vec3 vEye = primary ? viewVector(frame.lighting, pEye) : -glm::normalize(eyeFromWorld3 * ray.direction);
    s.visibility.assign(lights.size(), glm::vec3(1.0f));
    if (scene.render.trace.shadows) {
      for (std::size_t i = 0; i < lights.size(); ++i) {
        // A light whose diffuse and specular terms are zero anyway needs no shadow ray.
        const EyeLight& l = frame.lighting.lights[i];
        const glm::vec3 toLight = l.directional ? l.position : glm::normalize(l.position - pEye);
        if (!(glm::dot(nEye, toLight) > 0.0f)) continue;
        if (l.spot && glm::dot(-toLight, l.spotDirection) < l.cosCutoff) continue;
        s.visibility[i] = visibility(i, sp.position, sp.geometricNormal, rng, s);
      }
    }
    const LightSum sum = shadeUnclamped(frame.lighting, pm, pEye, nEye, vEye, s.visibility);
    // OpenGL clamps each colour, then their sum (§2.14.1 and §3.9).
    glm::vec3 colour = clamp01(clamp01(sum.primary) + clamp01(sum.secondary));
    const float alpha = std::clamp(sum.alpha, 0.0f, 1.0f);

    // Mirror and glass: the optics of the material lit here.
    const Material& m = material(sp.object, slot, back);
    const glm::vec3 kr = m.reflective, kt = m.transmissive;
    if (maxOf(kr) <= 0.0f && maxOf(kt) <= 0.0f) return glm::vec4(colour, alpha);
    const glm::vec3 d = glm::normalize(ray.direction);
    // Inside or outside from the geometric normal; both normals turned to face the incoming ray.
    const bool entering = sp.frontFacing;
    const glm::vec3 ng = entering ? sp.geometricNormal : -sp.geometricNormal;
    glm::vec3 ns = entering ? sp.shadingNormal : -sp.shadingNormal;
    if (!(glm::dot(ns, d) < 0.0f)) ns = ng;
    float fresnel = 0.0f;
    std::optional<glm::vec3> refracted;
    if (maxOf(kt) > 0.0f) {
      const float eta = entering ? 1.0f / m.ior : m.ior;
      refracted = refract(d, ns, eta);
      if (refracted && !(glm::dot(*refracted, ng) < 0.0f)) refracted = refract(d, ng, eta);
      fresnel = refracted ? fresnelDielectric(-glm::dot(d, ns), eta) : 1.0f;
    }
    const glm::vec3 reflectWeight = kr + kt * fresnel, refractWeight = kt * (1.0f - fresnel);
    if (weight * maxOf(reflectWeight) >= kMinWeight) {
      accel::Ray r;
      r.direction = reflect(d, ns);
      if (!(glm::dot(r.direction, ng) > 0.0f)) r.direction = reflect(d, ng);
      r.origin = accel::offsetRayOrigin(sp.position, ng);
      r.tfar = kInfinity;
      colour += reflectWeight * glm::vec3(radiance(r, depth + 1, weight * maxOf(reflectWeight), rng, s));
    }
    if (refracted && weight * maxOf(refractWeight) >= kMinWeight) {
      accel::Ray r;
      r.direction = *refracted;
      r.origin = accel::offsetRayOrigin(sp.position, -ng);
      r.tfar = kInfinity;
      colour += refractWeight * glm::vec3(radiance(r, depth + 1, weight * maxOf(refractWeight), rng, s));
    }
    return glm::vec4(colour, alpha);
  }

  void pixel(int x, int y, int thread, float* out) const {
    Scratch& s = scratch[std::size_t(thread)];
    trace::Rng rng = trace::pixelRng(x, y, kTracePurpose);
    const int n = scene.render.trace.samples;
    glm::vec4 sum(0.0f);
    if (n == 1) {
      sum = radiance(camera.ray(float(x) + 0.5f, float(y) + 0.5f), 0, 1.0f, rng, s);
    } else {
      trace::nRooks(n, rng, s.samples, s.perm);
      const std::vector<glm::vec2> positions = s.samples;  // the light samples reuse the scratch
      for (const glm::vec2& u : positions) sum += radiance(camera.ray(float(x) + u.x, float(y) + u.y), 0, 1.0f, rng, s);
      sum /= float(n);
    }
    out[0] = sum.r;
    out[1] = sum.g;
    out[2] = sum.b;
    out[3] = sum.a;
  }
};

TraceRenderer::TraceRenderer(const Scene& scene, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
TraceRenderer::~TraceRenderer() = default;

void TraceRenderer::renderRows(Film& film, int y0, int y1) {
  const Impl& impl = *impl_;
  for (Scratch& s : impl.scratch) s.rays = {};
  trace::renderTiles(film, impl.view.width, y0, y1, impl.options,
                     [&impl](int x, int y, int thread, float* rgba) { impl.pixel(x, y, thread, rgba); });
}

void TraceRenderer::render(Film& film) { renderRows(film, 0, impl_->view.height); }

void TraceRenderer::render(Image& image) {
  Film film;
  render(film);
  image = encode(film, encoderFor(impl_->scene.image));
}

RayCounts TraceRenderer::rayCounts() const {
  RayCounts sum;
  for (const Scratch& s : impl_->scratch) {
    sum.primary += s.rays.primary;
    sum.shadow += s.rays.shadow;
    sum.secondary += s.rays.secondary;
  }
  return sum;
}

std::string TraceRenderer::description() const {
  return "backend=trace threads=" + std::to_string(resolveThreadCount(impl_->options.threads)) +
         " samples=" + std::to_string(impl_->scene.render.trace.samples);
}

}  // namespace glint
