// Shadow maps (render.shadows "map", docs/scene-format.md#shadow-maps): a depth pass from each
// enabled light with `shadow`, rendered by the rasterizer from the light's view, and the lookup
// that tells the lighting how much of each light a point sees.
#pragma once
#include <glint/lighting.h>
#include <glint/scene.h>

#include "shading/lighting_batch.h"

#include <vector>

namespace glint {

// One depth image from a light: the view (in the frame's eye space) and its linear depths.
struct ShadowView {
  glm::mat4 viewFromEye{1.0f};   // the light camera's eye space from the frame's
  glm::mat4 clipFromView{1.0f};  // its projection
  glm::vec3 axisEye{0.0f, 0.0f, -1.0f};  // the view's direction (into the scene) in the frame's eye space
  bool ortho = false;
  float near = 0.1f, far = 100.0f;
  // A texel's size in scene units: ortho, the larger of the window's extents over the resolution;
  // perspective, at view depth 1 (multiply by the depth).
  float texel = 0.0f;
  int size = 0;
  std::vector<float> depth;  // size x size, row 0 the top: -z_view of the nearest surface, +inf none
};

struct LightShadow {
  bool on = false;
  bool cube = false;              // six 90-degree faces: +x, -x, +y, -y, +z, -z of the world
  glm::mat3 worldFromEye{1.0f};   // cube: to pick the face of a direction
  glm::vec3 positionEye{0.0f};    // positional lights
  std::vector<ShadowView> views;  // one (spot, directional) or six (cube)
};

class ShadowMaps {
public:
  // Renders the maps of `scene` (whose render.shadows is "map") for the frame seen from `view`,
  // one per enabled light in LightingState order (makeLightingState: the scene's order).
  // `render` false: the views only (their depth left empty), for a backend that renders them.
  ShadowMaps(const Scene& scene, const View& view, int threads, bool render = true);
  const ShadowMapSettings& settings() const { return settings_; }

  bool any() const { return any_; }
  std::size_t lightCount() const { return lights_.size(); }
  const LightShadow& light(std::size_t i) const { return lights_[i]; }

  // The fraction of light i that the eye-space point p with unit normal n (facing the side being
  // lit) sees: 1 for a light without a map or outside its map, else the share of the pcf x pcf
  // texels around p's whose depth is not nearer than p's lowered by the bias.
  float visibility(std::size_t light, const EyeLight& l, const glm::vec3& p, const glm::vec3& n) const {
    return visibility(footprint(light, l, p, n));
  }
  // visibility() in two halves: where p's kernel lies, then the share of its texels that see the
  // light.
  struct Footprint {
    const float* depth = nullptr;  // the map; null: visibility 1 (no map, or outside it)
    int size = 0, ix = 0, iy = 0;  // its size, the texel p falls in
    float lowered = 0.0f;          // p's depth lowered by the bias
  };
  Footprint footprint(std::size_t light, const EyeLight& l, const glm::vec3& p, const glm::vec3& n) const;
  float visibility(const Footprint& f) const;
  // visibility(light, l, p, n) for lanes [0, lanes) of a batch (lane j's point p and normal n),
  // into out[j], the same bits; the lanes from `lanes` on get lane 0's. All lanes at once: the
  // footprints in vector registers, the kernels' texels gathered 16 lanes at a time on AVX-512 and
  // 8 on AVX2 (simdPath()), two texels to a gather where no kernel crosses the map's side.
  void visibilityLanes(std::size_t light, const EyeLight& l, const SurfaceBatch& in, int lanes, float* out) const;
  // Every light's, as shade() takes them (RGB equal).
  void visibilities(const LightingState& state, const glm::vec3& p, const glm::vec3& n, std::vector<glm::vec3>& out) const;

private:
  ShadowMapSettings settings_;
  std::vector<LightShadow> lights_;
  bool any_ = false;
};

}  // namespace glint
