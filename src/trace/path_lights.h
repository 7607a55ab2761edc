// What emits light for the path tracer, and how next-event estimation samples it: emissive
// triangles (uniform by area), emissive spheres (by the cone they subtend, or by area through the
// object transform), spherical lights (a light with a radius: a uniform sphere of the light's
// intensity) and the delta lights (point, spot, directional). docs/scene-format.md#path.
#pragma once
#include "accel/accel_scene.h"
#include "shading/bsdf.h"
#include "shading/world_lights.h"

#include <glint/scene.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <limits>
#include <vector>

namespace glint::trace {

// The path tracer's materials of every object, one per material slot (Mesh::materials under
// useMeshMaterials, else one), for the front side and for the back.
struct PathMaterials {
  std::vector<std::vector<PhysicalMaterial>> front, back;  // [object][slot]
  bool twoSide = false;

  // What scatters light at a side: the back material for back faces under two-sided lighting,
  // else the front one (as OpenGL chooses it).
  const PhysicalMaterial& at(std::uint32_t object, std::uint32_t slot, bool frontFacing) const {
    return (!frontFacing && twoSide ? back : front)[object][slot];
  }
  // The radiance a side emits: the front material's on the front; on the back the back
  // material's under two-sided lighting, else none.
  glm::vec3 emission(std::uint32_t object, std::uint32_t slot, bool frontFacing) const {
    if (frontFacing) return front[object][slot].emission;
    return twoSide ? back[object][slot].emission : glm::vec3(0.0f);
  }
};

// The scene's lights in world space (shading/world_lights.h).
using glint::WorldLight;
using glint::spotFactor;

enum class LightSelection { Power, Uniform };

// One next-event sample: the direction to the light and what arrives along it.
struct LightSample {
  glm::vec3 direction{0.0f};  // unit, from the shading point towards the light
  glm::vec3 target{0.0f};     // where the shadow ray ends (positional and area samples)
  // Area lights: the emitted radiance Le arriving along `direction`; delta lights: the irradiance
  // on a surface facing the light (I spot / d^2, or E).
  glm::vec3 value{0.0f};
  float pdf = 0.0f;  // solid-angle density of `direction` (area lights); 0: nothing arrives
  bool delta = false, directional = false;
};

class PathLights {
public:
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  PathLights(const Scene& scene, const accel::AccelScene& accel, const PathMaterials& materials,
             const std::vector<WorldLight>& lights, LightSelection selection);

  std::uint32_t count() const { return std::uint32_t(emitters_.size()); }
  // One emitter for u in [0, 1), with its probability.
  std::uint32_t pick(float u, float& probability) const;
  float probability(std::uint32_t i) const { return probability_[i]; }
  bool isDelta(std::uint32_t i) const { return emitters_[i].kind >= Kind::Point; }

  // A direction from p towards emitter i for the random numbers u.
  LightSample sample(std::uint32_t i, const glm::vec3& p, const glm::vec2& u) const;
  // The solid-angle density with which sample(i, p, .) gives the direction to point x of the
  // emitter (a surface emitter hit by a ray from p).
  float pdf(std::uint32_t i, const glm::vec3& p, const glm::vec3& x) const;
  // The emitter of a scene object's primitive, or kNone.
  std::uint32_t emitterOf(std::uint32_t object, std::uint32_t primitive) const;

  // Spherical lights are not scene geometry: they block nothing and reflect nothing, they only
  // add their radiance to the rays that enter them. For each one the ray from `origin` (unit
  // `direction`) enters within (tnear, tfar): fn(emitter index, radiance along the ray, the point
  // where it enters).
  template <class Fn>
  void forEachSphereLight(const glm::vec3& origin, const glm::vec3& direction, float tnear, float tfar, Fn&& fn) const {
    for (std::uint32_t i : sphereLights_) {
      const Emitter& e = emitters_[i];
      const glm::dvec3 f = glm::dvec3(origin) - e.center;
      if (glm::dot(f, f) <= e.radius * e.radius) continue;  // inside: its surface emits outwards only
      const double t = accel::intersectSphere(glm::dvec3(origin), glm::dvec3(direction), e.center, e.radius,
                                              double(tnear), double(tfar));
      if (t > 0.0) fn(i, sphereLightRadiance(e, direction), origin + float(t) * direction);
    }
  }

private:
  enum class Kind : std::uint8_t { Triangle, Sphere, SphereLight, Point, Directional };
  struct Emitter {
    Kind kind = Kind::Point;
    std::uint32_t object = 0;
    // Triangles: the corners, the unit winding normal, the area.
    glm::vec3 a{0.0f}, b{0.0f}, c{0.0f}, normal{0.0f};
    float area = 0.0f;
    glm::vec3 front{0.0f}, back{0.0f};  // emitted radiance of each side (triangles, spheres)
    // Spheres: the world sphere (when the transform is a similarity; spherical lights always).
    bool similarity = false;
    glm::dvec3 center{0.0};
    double radius = 0.0;
    double absDet = 1.0;  // |det| of the object transform's 3x3
    const accel::AccelScene::SphereShape* shape = nullptr;
    WorldLight light;  // spherical, point and directional lights
  };

  static glm::vec3 sphereLightRadiance(const Emitter& e, const glm::vec3& direction);
  bool coneFrom(const Emitter& e, const glm::vec3& p) const;

  std::vector<Emitter> emitters_;
  std::vector<float> probability_, cdf_;
  std::vector<std::vector<std::uint32_t>> ofPrimitive_;  // [object][primitive] (spheres: [object][0])
  std::vector<std::uint32_t> sphereLights_;
};

}  // namespace glint::trace
