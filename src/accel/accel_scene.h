// Ray queries over a glint scene through Embree 3: one Embree scene per glint scene, triangle meshes
// as world-space copies, spheres as exact user geometry (the object's transform applied to the
// analytic sphere, non-uniform scale included). Shared by the ray tracers and radiosity.
#pragma once
#include <glint/scene.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace glint::accel {

// A ray o + t d for t in (tnear, tfar). d need not be unit length; t is in units of d.
struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};
  float tnear = 0.0f;
  float tfar = 1e30f;
};

constexpr std::uint32_t kNoHit = 0xFFFFFFFFu;

// The closest hit: which scene object, which triangle (0 for a sphere), the barycentrics of the
// triangle's second and third vertices (Embree's u, v), and the unit geometric normal in world
// space (the triangle's winding normal; a sphere's outward normal).
struct Hit {
  std::uint32_t object = kNoHit;
  std::uint32_t primitive = 0;
  float t = 0.0f;
  float u = 0.0f, v = 0.0f;
  glm::vec3 geometricNormal{0.0f};
  bool found() const { return object != kNoHit; }
};

// What integrators need at a hit: the world point, unit normals (geometric and shading, both on
// the side the winding or the sphere's outside gives, not flipped towards the ray), whether the
// ray arrived at the front side, and the material slot (Mesh::materials index, 0 for objects
// lit with their own material).
struct SurfacePoint {
  glm::vec3 position{0.0f};
  glm::vec3 geometricNormal{0.0f, 0.0f, 1.0f};
  glm::vec3 shadingNormal{0.0f, 0.0f, 1.0f};
  bool frontFacing = true;
  std::uint32_t object = kNoHit;
  std::uint32_t primitive = 0;
  std::uint32_t materialSlot = 0;
};

// Moves a point off a surface along its geometric normal n (towards the side `n` points to) far
// enough that a ray leaving it does not hit that surface again, and no farther: a few float ulps
// of the coordinates (Wächter and Binder, "A Fast and Robust Method for Avoiding Self-Intersection",
// Ray Tracing Gems 2019, ch. 6).
glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& n);

// The analytic intersection of a ray with a sphere (centre c, radius r): the smallest root in
// (tnear, tfar), or a negative value when there is none. Computed in double with the
// cancellation-free form of the quadratic, so grazing rays and rays far from the sphere keep
// their precision.
double intersectSphere(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& center, double radius,
                       double tnear, double tfar);
// Both roots (t0 <= t1) of the same quadratic; false when the ray misses.
bool sphereRoots(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& center, double radius,
                 double& t0, double& t1);

class AccelScene {
public:
  // Builds the Embree scene of every object of `scene` with geometry (the scene must outlive it).
  // Throws glint::Error (ErrorKind::Io) when Embree cannot start.
  explicit AccelScene(const Scene& scene);
  // Only the objects for which include(object index) is true (the others have no geometry here:
  // shapes() holds an empty mesh for them), e.g. the opaque occluders of shadow rays.
  AccelScene(const Scene& scene, const std::function<bool(std::size_t)>& include);
  ~AccelScene();
  AccelScene(const AccelScene&) = delete;
  AccelScene& operator=(const AccelScene&) = delete;

  Hit intersect(const Ray& ray) const;
  bool occluded(const Ray& ray) const;
  // Up to 8 rays at once through Embree's 8-wide packet calls (faster for coherent rays such as a
  // row of camera rays); lanes at or past `count` and lanes with active[i] false are not traced.
  // The hits are those intersect() gives, lane by lane.
  static constexpr int kPacket = 8;
  void intersect8(const Ray* rays, int count, Hit* hits) const;
  void occluded8(const Ray* rays, const bool* active, int count, bool* blocked) const;
  SurfacePoint surface(const Ray& ray, const Hit& hit) const;

  // Per-object data for light sampling and radiosity: world-space triangles of mesh objects.
  struct TriangleMesh {
    std::vector<glm::vec3> positions;  // world space, per vertex
    std::vector<glm::vec3> normals;    // world space, unit, per vertex (zero where the mesh had none)
    std::vector<std::uint32_t> indices;
    std::vector<std::uint32_t> materialSlot;  // per triangle
  };
  // Exact spheres: the object's transform and its inverse.
  struct SphereShape {
    glm::dmat4 worldFromObject{1.0}, objectFromWorld{1.0};
    glm::dmat3 normalFromObject{1.0};  // inverse transpose of the 3x3 part
    glm::dvec3 center{0.0};
    double radius = 1.0;
  };
  struct Shape {
    bool isSphere = false;
    TriangleMesh mesh;   // mesh objects (and spheres whose transform is singular: tessellated)
    SphereShape sphere;  // sphere objects
  };
  const std::vector<Shape>& shapes() const { return shapes_; }  // one per scene object
  const Scene& scene() const { return scene_; }

  // The world-space bounds of everything (empty scene: a unit box at the origin).
  glm::vec3 boundsMin() const { return boundsMin_; }
  glm::vec3 boundsMax() const { return boundsMax_; }

  // Embree's handles, for the benchmark that measures bare Embree against the integrators.
  void* embreeScene() const;

private:
  Hit finishHit(unsigned geometry, unsigned primitive, float t, float u, float v, glm::vec3 ng) const;
  const Scene& scene_;
  std::vector<Shape> shapes_;
  std::vector<std::uint32_t> objectOfGeometry_;  // Embree geometry ID -> scene object
  glm::vec3 boundsMin_{-1.0f}, boundsMax_{1.0f};
  struct Embree;
  std::unique_ptr<Embree> embree_;
};

}  // namespace glint::accel
