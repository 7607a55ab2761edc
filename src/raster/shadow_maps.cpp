// Shadow maps: the light views, the depth passes and the biased, filtered lookup.
#include "raster/shadow_maps.h"

#include <glint/error.h>
#include <glint/raster.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace glint {

namespace {

// The scene as a depth pass draws it: every object unlit (no lighting cost; an alpha-tested
// material still tests its alpha), both faces (a closed caster's back faces cast too), no post
// pass and no shadows of its own.
Scene depthScene(const Scene& scene) {
  Scene s = scene;
  s.render.shadows = Shadows::None;
  s.render.outline.reset();
  s.render.cull = Cull::None;
  s.render.polygonMode = {};
  s.fog.reset();
  for (Object& o : s.objects) {
    o.lighting = false;
    o.shading = Shading::Flat;
  }
  return s;
}

// A light camera's near and far planes around the scene's bounding sphere, seen from `eye` along
// `dir`: far its far side, near its near side (or a thousandth of far when the eye is inside).
void clipPlanes(const BoundingSphere& b, const glm::vec3& eye, const glm::vec3& dir, float& near, float& far) {
  const float d = glm::dot(b.center - eye, dir);
  far = std::max(d + b.radius, 1e-3f) * 1.001f;
  near = std::max(d - b.radius, far * 1e-3f) * 0.999f;
}

ShadowView renderView(const Scene& depth, const Camera& camera, int size, const glm::mat4& worldFromEye, int threads, bool render) {
  ShadowView v;
  v.size = size;
  v.ortho = camera.projection == Projection::Orthographic;
  v.near = camera.near;
  v.far = camera.far;
  v.viewFromEye = camera.eyeFromWorld() * worldFromEye;
  v.axisEye = glm::normalize(glm::transpose(glm::mat3(v.viewFromEye)) * glm::vec3(0.0f, 0.0f, -1.0f));
  v.clipFromView = camera.clipFromEye(size, size);
  v.texel = v.ortho ? std::max(camera.right - camera.left, camera.top - camera.bottom) / float(size)
                    : 2.0f * std::tan(glm::radians(camera.fovy) * 0.5f) / float(size);
  if (!render) return v;
  View view;
  view.camera = camera;
  view.width = view.height = size;
  RasterOptions options;
  options.threads = threads;
  RasterRenderer r(depth, view, options);
  r.renderViewDepth(v.depth);
  return v;
}

// An up vector not parallel to `dir`.
glm::vec3 upFor(const glm::vec3& dir) {
  return std::fabs(dir.y) < 0.99f ? glm::vec3(0.0f, 1.0f, 0.0f) : glm::vec3(1.0f, 0.0f, 0.0f);
}

}  // namespace

ShadowMaps::ShadowMaps(const Scene& scene, const View& frameView, int threads, bool render) : settings_(scene.render.shadowMap) {
  const glm::mat4 eyeFromWorld = frameView.camera.eyeFromWorld();
  const glm::mat4 worldFromEye = glm::inverse(eyeFromWorld);
  const BoundingSphere bounds = sceneBoundingSphere(scene);
  const Scene depth = depthScene(scene);
  const int size = settings_.resolution;
  for (const Light& light : scene.lights) {
    if (!light.enabled) continue;
    LightShadow ls;
    if (!light.shadow || bounds.radius <= 0.0f) {
      lights_.push_back(std::move(ls));
      continue;
    }
    ls.on = any_ = true;
    ls.worldFromEye = glm::mat3(worldFromEye);
    const EyeLight e = resolveLight(light, eyeFromWorld);
    if (e.directional) {
      // Orthographic along the light, fitted to the part of the view frustum the scene fills:
      // the frustum's corners (its far plane pulled in to the scene's far side) in the light's
      // frame, their box cut down to the scene's; depth over the whole scene, so that casters
      // outside the view still cast into it.
      const glm::vec3 toLight = glm::normalize(glm::vec3(worldFromEye * glm::vec4(e.position, 0.0f)));
      Camera c;
      c.projection = Projection::Orthographic;
      c.center = bounds.center;
      c.eye = bounds.center + toLight * (2.0f * bounds.radius);
      c.up = upFor(toLight);
      const glm::mat4 lightFromWorld = c.eyeFromWorld();
      const Camera& fc = frameView.camera;
      const glm::vec3 forward = glm::normalize(fc.center - fc.eye);
      float fNear = 0.0f, fFar = 0.0f;
      clipPlanes(bounds, fc.eye, forward, fNear, fFar);
      fNear = std::max(fNear, fc.near);
      fFar = std::min(fFar, fc.far);
      glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
      const glm::mat4 eyeFromClip = glm::inverse(fc.clipFromEye(frameView.width, frameView.height));
      for (int k = 0; k < 8; ++k) {
        // Corners at NDC depth of the fitted near and far planes: through the eye-space depth.
        const float zEye = -((k & 4) ? fFar : fNear);
        const glm::vec4 clipOfDepth = fc.clipFromEye(frameView.width, frameView.height) * glm::vec4(0.0f, 0.0f, zEye, 1.0f);
        const float zNdc = clipOfDepth.z / clipOfDepth.w;
        glm::vec4 p = eyeFromClip * glm::vec4((k & 1) ? 1.0f : -1.0f, (k & 2) ? 1.0f : -1.0f, zNdc, 1.0f);
        p /= p.w;
        const glm::vec3 l = glm::vec3(lightFromWorld * (worldFromEye * p));
        lo = glm::min(lo, glm::vec2(l));
        hi = glm::max(hi, glm::vec2(l));
      }
      const glm::vec3 centre = glm::vec3(lightFromWorld * glm::vec4(bounds.center, 1.0f));
      lo = glm::max(lo, glm::vec2(centre) - bounds.radius);
      hi = glm::min(hi, glm::vec2(centre) + bounds.radius);
      if (!(lo.x < hi.x && lo.y < hi.y)) {  // the view sees none of the scene
        lo = glm::vec2(centre) - bounds.radius;
        hi = glm::vec2(centre) + bounds.radius;
      }
      c.left = lo.x;
      c.right = hi.x;
      c.bottom = lo.y;
      c.top = hi.y;
      c.near = bounds.radius * 0.999f;
      c.far = bounds.radius * 3.001f;
      ls.views.push_back(renderView(depth, c, size, worldFromEye, threads, render));
    } else {
      ls.positionEye = e.position;
      const glm::vec3 at = glm::vec3(worldFromEye * glm::vec4(e.position, 1.0f));
      const bool cube = !e.spot || light.spotCutoff > 80.0f;
      ls.cube = cube;
      std::vector<std::pair<glm::vec3, glm::vec3>> faces;  // direction, up
      if (cube)
        faces = {{{1, 0, 0}, {0, -1, 0}}, {{-1, 0, 0}, {0, -1, 0}}, {{0, 1, 0}, {0, 0, 1}},
                 {{0, -1, 0}, {0, 0, -1}}, {{0, 0, 1}, {0, -1, 0}}, {{0, 0, -1}, {0, -1, 0}}};
      else {
        const glm::vec3 dir = glm::normalize(glm::mat3(worldFromEye) * e.spotDirection);
        faces = {{dir, upFor(dir)}};
      }
      for (const auto& [dir, up] : faces) {
        Camera c;
        c.eye = at;
        c.center = at + dir;
        c.up = up;
        c.fovy = cube ? 90.0f : std::min(2.0f * light.spotCutoff + 2.0f, 170.0f);
        c.aspect = 1.0f;
        clipPlanes(bounds, at, dir, c.near, c.far);
        if (cube) {  // the face's corners reach sqrt(3) times further than its axis
          c.far = std::max(c.far, (glm::distance(at, bounds.center) + bounds.radius) * 1.001f);
          c.near = std::max(c.far * 1e-3f, 1e-6f);
        }
        ls.views.push_back(renderView(depth, c, size, worldFromEye, threads, render));
      }
    }
    lights_.push_back(std::move(ls));
  }
}

ShadowMaps::Footprint ShadowMaps::footprint(std::size_t i, const EyeLight& l, const glm::vec3& p, const glm::vec3& n) const {
  const LightShadow& ls = lights_[i];
  if (!ls.on) return {};
  const ShadowView* v = &ls.views[0];
  glm::vec3 toLight;
  if (l.directional) {
    toLight = l.position;
  } else {
    const glm::vec3 d = ls.positionEye - p;
    const float len = glm::length(d);
    if (!(len > 0.0f)) return {};
    toLight = d / len;
    if (ls.cube) {  // the face of the direction from the light: its largest world component
      const glm::vec3 w = ls.worldFromEye * -toLight;
      const glm::vec3 a = glm::abs(w);
      const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
      v = &ls.views[std::size_t(2 * axis + (w[axis] < 0.0f ? 1 : 0))];
    }
  }
  const glm::vec4 q = v->viewFromEye * glm::vec4(p, 1.0f);
  const float depth = -q.z;
  const glm::vec4 clip = v->clipFromView * q;
  if (!(clip.w > 0.0f)) return {};
  const float xn = clip.x / clip.w, yn = clip.y / clip.w;
  if (!(xn >= -1.0f && xn <= 1.0f && yn >= -1.0f && yn <= 1.0f) || !(depth <= v->far)) return {};
  // The bias (ShadowMapSettings): the texel's size at the point times the slope the kernel spans.
  // A plane with normal n seen along rays d = -L changes its view depth (measured along the
  // view's axis a) by at most texel x sin(n, a) / cos(n, L) per texel: tan(theta) for an
  // orthographic view, where a = -L. Capped at 20 (about 87 degrees).
  const float c = std::max(glm::dot(n, toLight), 0.05f);
  const float na = glm::dot(n, v->axisEye);
  const float tanTheta = std::min(std::sqrt(std::max(0.0f, 1.0f - na * na)) / c, 20.0f);
  const int r = settings_.pcf / 2;
  const float texel = v->ortho ? v->texel : v->texel * depth;
  const float lowered = depth - texel * (settings_.bias + settings_.slopeBias * (float(r) + 0.5f) * tanTheta);
  const int size = v->size;
  const int ix = std::clamp(int(std::floor((xn * 0.5f + 0.5f) * float(size))), 0, size - 1);
  const int iy = std::clamp(int(std::floor((0.5f - yn * 0.5f) * float(size))), 0, size - 1);
  return {v->depth.data(), size, ix, iy, lowered};
}

float ShadowMaps::visibility(const Footprint& f) const {
  if (!f.depth) return 1.0f;
  const int r = settings_.pcf / 2;
  int lit = 0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int tx = std::clamp(f.ix + dx, 0, f.size - 1), ty = std::clamp(f.iy + dy, 0, f.size - 1);
      lit += f.lowered <= f.depth[std::size_t(ty) * std::size_t(f.size) + std::size_t(tx)];
    }
  return float(lit) / float((2 * r + 1) * (2 * r + 1));
}

void ShadowMaps::visibilities(const LightingState& state, const glm::vec3& p, const glm::vec3& n, std::vector<glm::vec3>& out) const {
  GLINT_CHECK(state.lights.size() == lights_.size());
  out.resize(lights_.size());
  for (std::size_t i = 0; i < lights_.size(); ++i) out[i] = glm::vec3(visibility(i, state.lights[i], p, n));
}

}  // namespace glint
