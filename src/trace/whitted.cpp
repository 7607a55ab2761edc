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
#include <span>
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
  std::vector<accel::Ray> lightRays;
  std::vector<glm::vec3> laneVisibility[8];   // per pixel of a span, per light
  std::vector<glm::vec2> lanePositions[8];    // per pixel of a span, its sample positions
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
  // Shadow rays ask the opaque objects first (one occlusion query, 8 at a time in packets), then
  // walk through the transmissive ones only if nothing opaque is in the way.
  std::unique_ptr<accel::AccelScene> opaque, clear;
  glm::mat3 eyeFromWorld3{1.0f};
  std::vector<ShadowLight> lights;  // one per frame.lighting.lights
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
    bool anyTransmissive = false;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) anyTransmissive = anyTransmissive || transmissive(i);
    scratch.resize(std::size_t(resolveThreadCount(options.threads)));
    if (anyTransmissive) {
      opaque = std::make_unique<accel::AccelScene>(scene, [this](std::size_t i) { return !transmissive(i); });
      clear = std::make_unique<accel::AccelScene>(scene, [this](std::size_t i) { return transmissive(i); });
    }
  }

  // Whether any material of object i lets light through.
  bool transmissive(std::size_t i) const {
    const Object& o = scene.objects[i];
    bool any = maxOf(o.material.transmissive) > 0.0f || (o.backMaterial && maxOf(o.backMaterial->transmissive) > 0.0f);
    if (o.useMeshMaterials && o.mesh)
      for (const Material& m : o.mesh->materials) any = any || maxOf(m.transmissive) > 0.0f;
    return any;
  }

  // The scene shadow rays are blocked by outright.
  const accel::AccelScene& occluders() const { return opaque ? *opaque : accel; }

  // The material a surface is lit with: the back material only for back faces under two-sided
  // lighting (as OpenGL chooses it), the mesh's own when the object uses them.
  const Material& material(std::uint32_t object, std::uint32_t slot, bool back) const {
    const Object& o = scene.objects[object];
    if (frame.objects[object].meshMaterials) return o.mesh->materials[slot];
    return back ? o.back() : o.material;
  }

  static std::uint32_t slotOf(const accel::AccelScene& a, const accel::Hit& hit) {
    const auto& shape = a.shapes()[hit.object];
    return shape.isSphere || shape.mesh.materialSlot.empty() ? 0u : shape.mesh.materialSlot[hit.primitive];
  }

  // What reaches the end of a shadow ray: 0 behind an opaque surface, else the product of the
  // transmissive colours of the objects it passes through (each object once), unbent.
  glm::vec3 transmittance(accel::Ray ray, Scratch& s) const {
    ++s.rays.shadow;
    if (occluders().occluded(ray)) return glm::vec3(0.0f);
    return clear ? throughClear(ray, s) : glm::vec3(1.0f);
  }

  // Along a ray no opaque surface blocks: the product of the transmissive colours of the
  // transmissive objects it crosses, each object once.
  glm::vec3 throughClear(accel::Ray ray, Scratch& s) const {
    glm::vec3 t(1.0f);
    s.crossed.clear();
    for (int k = 0; k < kMaxCrossings; ++k) {
      const accel::Hit hit = clear->intersect(ray);
      if (!hit.found()) return t;
      const glm::vec3 kt = material(hit.object, slotOf(*clear, hit), false).transmissive;
      if (maxOf(kt) <= 0.0f) return glm::vec3(0.0f);  // an opaque material of a mesh that has clear ones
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

  // The hard shadow ray from surface point p (geometric normal ng) to light i, a point or
  // directional light: from p moved off the surface towards the light, stopping just short of it.
  accel::Ray hardShadowRay(const glm::vec3& p, const glm::vec3& ng, std::size_t i) const {
    const ShadowLight& l = lights[i];
    const glm::vec3 towards = l.directional ? l.world : l.world - p;
    accel::Ray ray;
    ray.origin = accel::offsetRayOrigin(p, glm::dot(ng, towards) >= 0.0f ? ng : -ng);
    ray.direction = l.directional ? l.world : l.world - ray.origin;
    ray.tfar = l.directional ? kInfinity : 1.0f - 1e-5f;
    return ray;
  }

  // Shadow rays from surface point p (geometric normal ng) to light i: the visible fraction.
  glm::vec3 visibility(std::size_t i, const glm::vec3& p, const glm::vec3& ng, trace::Rng& rng, Scratch& s) const {
    const ShadowLight& l = lights[i];
    if (l.directional || l.radius <= 0.0f) return transmittance(hardShadowRay(p, ng, i), s);
    constexpr float kShort = 1.0f - 1e-5f;  // stop just short of the light
    // A spherical light: stratified points on the part of the sphere facing p (uniform in the
    // solid angle it subtends), or on all of it when p is inside.
    const int n = scene.render.trace.lightSamples;
    trace::nRooks(n, rng, s.lightSamples, s.perm);
    const glm::vec3 origin = accel::offsetRayOrigin(p, glm::dot(ng, l.world - p) >= 0.0f ? ng : -ng);
    const glm::vec3 toCenter = l.world - origin;
    const float d = glm::length(toCenter);
    // The sample rays first, then their transmittance: 8 at a time through packets where no
    // occluder is transmissive (occlusion is then all that matters).
    s.lightRays.resize(std::size_t(n));
    if (d > l.radius) {
      const glm::vec3 w = toCenter / d;
      glm::vec3 t, b;
      trace::basis(w, t, b);
      const float sinMax2 = (l.radius / d) * (l.radius / d);
      const float cosMax = std::sqrt(std::max(0.0f, 1.0f - sinMax2));
      for (int k = 0; k < n; ++k) {
        const glm::vec3 local = trace::sampleCone(s.lightSamples[std::size_t(k)], cosMax);
        accel::Ray& r = s.lightRays[std::size_t(k)];
        r.origin = origin;
        r.direction = local.x * t + local.y * b + local.z * w;
        const double hit = accel::intersectSphere(glm::dvec3(origin), glm::dvec3(r.direction), glm::dvec3(l.world),
                                                  double(l.radius), 0.0, 1e300);
        // At the rim rounding may miss: the tangent distance.
        r.tfar = kShort * (hit > 0.0 ? float(hit) : std::sqrt(std::max(0.0f, d * d - l.radius * l.radius)));
      }
    } else {
      for (int k = 0; k < n; ++k) {
        accel::Ray& r = s.lightRays[std::size_t(k)];
        r.origin = origin;
        r.direction = l.world + l.radius * trace::sampleSphere(s.lightSamples[std::size_t(k)]) - origin;
        r.tfar = kShort;
      }
    }
    glm::vec3 sum(0.0f);
    constexpr int kP = accel::AccelScene::kPacket;
    const bool all[kP] = {true, true, true, true, true, true, true, true};
    bool blocked[kP];
    for (int k = 0; k < n; k += kP) {
      const int count = std::min(kP, n - k);
      occluders().occluded8(&s.lightRays[std::size_t(k)], all, count, blocked);
      for (int i = 0; i < count; ++i)
        if (!blocked[i]) sum += clear ? throughClear(s.lightRays[std::size_t(k + i)], s) : glm::vec3(1.0f);
    }
    s.rays.shadow += std::uint64_t(n);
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

  // A hit prepared for the lighting equation: the surface, the side lit, and the eye-space point,
  // normal and view vector.
  struct Local {
    accel::SurfacePoint sp;
    bool back = false;  // lit as a back face (two-sided lighting)
    std::uint32_t slot = 0;
    glm::vec3 pEye, nEye, vEye;
  };

  Local local(const accel::Ray& ray, const accel::Hit& hit, bool primary) const {
    Local l;
    l.sp = accel.surface(ray, hit);
    const ObjectFrame& of = frame.objects[l.sp.object];
    l.back = !l.sp.frontFacing && scene.lightModel.twoSide;
    l.slot = of.meshMaterials ? l.sp.materialSlot : 0u;
    const glm::vec3 n = l.back ? -l.sp.shadingNormal : l.sp.shadingNormal;
    l.pEye = glm::vec3(camera.eyeFromWorld() * glm::vec4(l.sp.position, 1.0f));
    l.nEye = glm::normalize(eyeFromWorld3 * n);
    // GGX sees along normalize(-pEye) as the raster path does (ggx_spec.md), whatever the viewer model.
    const PreparedMaterial& pm = l.back ? of.back[l.slot] : of.front[l.slot];
    l.vEye = !primary ? -glm::normalize(eyeFromWorld3 * ray.direction) : viewVector(frame.lighting, pm, l.pEye);
    return l;
  }

  // A light whose diffuse and specular terms are zero at the point anyway needs no shadow ray.
  bool needsShadowRay(const Local& p, std::size_t i) const {
    const EyeLight& l = frame.lighting.lights[i];
    const glm::vec3 toLight = l.directional ? l.position : glm::normalize(l.position - p.pEye);
    if (!(glm::dot(p.nEye, toLight) > 0.0f)) return false;
    return !(l.spot && glm::dot(-toLight, l.spotDirection) < l.cosCutoff);
  }

  // Light arriving along `ray` (rgb) and, for primary rays, the pixel's alpha.
  glm::vec4 radiance(const accel::Ray& ray, int depth, float weight, trace::Rng& rng, Scratch& s) const {
    if (depth > scene.render.trace.maxDepth) return glm::vec4(0.0f);
    const bool primary = depth == 0;
    ++(primary ? s.rays.primary : s.rays.secondary);
    const accel::Hit hit = primary ? primaryHit(ray) : accel.intersect(ray);
    if (!hit.found()) return scene.image.background;
    const Local l = local(ray, hit, primary);
    s.visibility.assign(lights.size(), glm::vec3(1.0f));
    if (scene.render.trace.shadows)
      for (std::size_t i = 0; i < lights.size(); ++i)
        if (needsShadowRay(l, i)) s.visibility[i] = visibility(i, l.sp.position, l.sp.geometricNormal, rng, s);
    return shadeHit(ray, l, s.visibility, depth, weight, rng, s);
  }

  // Eq. 2.1 at the hit, each light scaled by what its shadow rays saw, then mirror and glass.
  glm::vec4 shadeHit(const accel::Ray& ray, const Local& l, std::span<const glm::vec3> vis, int depth, float weight,
                     trace::Rng& rng, Scratch& s) const {
    const accel::SurfacePoint& sp = l.sp;
    const ObjectFrame& of = frame.objects[sp.object];
    const std::uint32_t slot = l.slot;
    const bool back = l.back;
    const PreparedMaterial& pm = back ? of.back[slot] : of.front[slot];
    const LightSum sum = shadeUnclamped(frame.lighting, pm, l.pEye, l.nEye, l.vEye, vis);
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

  // Pixels x0 .. x0 + count - 1 of row y (count <= 8) into out (4 floats each): the camera rays of
  // each sample as one packet, and the hard shadow rays of their hits as one packet per light.
  // Every pixel draws from its own generator in the same order as alone, so the film does not
  // depend on how pixels are grouped or on the thread count.
  void span(int x0, int y, int count, int thread, float* out) const {
    constexpr int kP = accel::AccelScene::kPacket;
    Scratch& s = scratch[std::size_t(thread)];
    const int n = scene.render.trace.samples;
    trace::Rng rng[kP] = {trace::pixelRng(x0, y, kTracePurpose), trace::pixelRng(x0 + 1, y, kTracePurpose),
                          trace::pixelRng(x0 + 2, y, kTracePurpose), trace::pixelRng(x0 + 3, y, kTracePurpose),
                          trace::pixelRng(x0 + 4, y, kTracePurpose), trace::pixelRng(x0 + 5, y, kTracePurpose),
                          trace::pixelRng(x0 + 6, y, kTracePurpose), trace::pixelRng(x0 + 7, y, kTracePurpose)};
    if (n > 1)
      for (int i = 0; i < count; ++i) {
        trace::nRooks(n, rng[i], s.samples, s.perm);
        s.lanePositions[std::size_t(i)] = s.samples;
      }
    glm::vec4 sum[kP] = {};
    accel::Ray rays[kP], shadow[kP];
    accel::Hit hits[kP];
    Local locals[kP];
    bool active[kP], blocked[kP];
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < count; ++i) {
        const glm::vec2 u = n == 1 ? glm::vec2(0.5f) : s.lanePositions[std::size_t(i)][std::size_t(k)];
        rays[i] = camera.ray(float(x0 + i) + u.x, float(y) + u.y);
      }
      s.rays.primary += std::uint64_t(count);
      accel.intersect8(rays, count, hits);
      for (int i = 0; i < count; ++i) {
        if (hits[i].found() && scene.render.cull != Cull::None) {
          const bool front = glm::dot(hits[i].geometricNormal, rays[i].direction) < 0.0f;
          if (!((scene.render.cull == Cull::Back && front) || (scene.render.cull == Cull::Front && !front)))
            hits[i] = primaryHit(rays[i]);
        }
        if (hits[i].found()) locals[i] = local(rays[i], hits[i], true);
        s.laneVisibility[std::size_t(i)].assign(lights.size(), glm::vec3(1.0f));
      }
      if (scene.render.trace.shadows)
        for (std::size_t j = 0; j < lights.size(); ++j) {
          const bool hard = lights[j].radius <= 0.0f;
          for (int i = 0; i < count; ++i) {
            active[i] = hits[i].found() && needsShadowRay(locals[i], j);
            if (!active[i]) continue;
            if (hard) {
              shadow[i] = hardShadowRay(locals[i].sp.position, locals[i].sp.geometricNormal, j);
            } else {
              s.laneVisibility[std::size_t(i)][j] =
                  visibility(j, locals[i].sp.position, locals[i].sp.geometricNormal, rng[i], s);
              active[i] = false;
            }
          }
          if (!hard) continue;
          occluders().occluded8(shadow, active, count, blocked);
          for (int i = 0; i < count; ++i) {
            if (!active[i]) continue;
            ++s.rays.shadow;
            s.laneVisibility[std::size_t(i)][j] = blocked[i] ? glm::vec3(0.0f) : clear ? throughClear(shadow[i], s) : glm::vec3(1.0f);
          }
        }
      for (int i = 0; i < count; ++i)
        sum[i] += hits[i].found() ? shadeHit(rays[i], locals[i], s.laneVisibility[std::size_t(i)], 0, 1.0f, rng[i], s)
                                  : scene.image.background;
    }
    for (int i = 0; i < count; ++i) {
      const glm::vec4 c = n == 1 ? sum[i] : sum[i] / float(n);
      out[4 * i + 0] = c.r;
      out[4 * i + 1] = c.g;
      out[4 * i + 2] = c.b;
      out[4 * i + 3] = c.a;
    }
  }
};

TraceRenderer::TraceRenderer(const Scene& scene, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {}
TraceRenderer::~TraceRenderer() = default;

void TraceRenderer::renderRows(Film& film, int y0, int y1) {
  const Impl& impl = *impl_;
  for (Scratch& s : impl.scratch) s.rays = {};
  trace::renderSpans(film, impl.view.width, y0, y1, impl.options,
                     [&impl](int x, int y, int count, int thread, float* rgba) { impl.span(x, y, count, thread, rgba); });
}

void TraceRenderer::renderRows(Image& image, int y0, int y1) {
  Film film;
  renderRows(film, y0, y1);
  image = encode(film, encoderFor(impl_->scene.image));
}

void TraceRenderer::render(Film& film) { renderRows(film, 0, impl_->view.height); }

void TraceRenderer::render(Image& image) { renderRows(image, 0, impl_->view.height); }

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
