#include "accel/accel_scene.h"

#include <glint/error.h>
#include <glint/lighting.h>
#include <glint/shapes.h>

#include <embree3/rtcore.h>

#include <glm/gtc/matrix_inverse.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>

namespace glint::accel {

glm::vec3 offsetRayOrigin(const glm::vec3& p, const glm::vec3& n) {
  // Near the origin a fixed offset; elsewhere a step of `kIntScale * n` ulps, which scales with the
  // coordinate's own precision.
  constexpr float kOrigin = 1.0f / 32.0f, kFloatScale = 1.0f / 65536.0f, kIntScale = 256.0f;
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) {
    const int ulps = int(kIntScale * n[i]);
    const std::int32_t bits = std::bit_cast<std::int32_t>(p[i]);
    const float stepped = std::bit_cast<float>(bits + (p[i] < 0.0f ? -ulps : ulps));
    out[i] = std::fabs(p[i]) < kOrigin ? p[i] + kFloatScale * n[i] : stepped;
  }
  return out;
}

bool sphereRoots(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& center, double radius,
                 double& t0, double& t1) {
  // |f + t d|^2 = r^2 with f = o - c: a t^2 + 2 b t + c = 0. The discriminant is written as
  // a (r^2 - |f - (b/a) d|^2), which does not cancel for rays far from the sphere (Haines et al.,
  // "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems 2019, ch. 7).
  const glm::dvec3 f = origin - center;
  const double a = glm::dot(direction, direction);
  if (!(a > 0.0)) return false;
  const double b = glm::dot(f, direction);
  const glm::dvec3 l = f - (b / a) * direction;
  const double disc = a * (radius * radius - glm::dot(l, l));
  if (!(disc >= 0.0)) return false;
  const double c = glm::dot(f, f) - radius * radius;
  const double q = -b - std::copysign(std::sqrt(disc), b);
  t0 = q != 0.0 ? c / q : 0.0;
  t1 = q / a;
  if (t0 > t1) std::swap(t0, t1);
  return true;
}

double intersectSphere(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& center, double radius,
                       double tnear, double tfar) {
  double t0, t1;
  if (!sphereRoots(origin, direction, center, radius, t0, t1)) return -1.0;
  if (t0 > tnear && t0 < tfar) return t0;
  if (t1 > tnear && t1 < tfar) return t1;
  return -1.0;
}

namespace {

void embreeError(void*, RTCError code, const char* message) {
  // Build-time errors surface as exceptions from the constructor; runtime ones cannot happen with
  // valid handles. Either way, say what Embree said.
  (void)code;
  std::fprintf(stderr, "glint: embree: %s\n", message ? message : "unknown error");
}

struct SphereGeometry {
  const AccelScene::SphereShape* shape;
};

glm::dvec3 sphereNormalWorld(const AccelScene::SphereShape& s, const glm::dvec3& pObject) {
  return glm::normalize(s.normalFromObject * (pObject - s.center));
}

void sphereBounds(const RTCBoundsFunctionArguments* args) {
  const auto& s = *static_cast<const SphereGeometry*>(args->geometryUserPtr)->shape;
  const glm::dvec3 c = glm::dvec3(s.worldFromObject * glm::dvec4(s.center, 1.0));
  glm::dvec3 half;
  for (int i = 0; i < 3; ++i) {
    const glm::dvec3 row(s.worldFromObject[0][i], s.worldFromObject[1][i], s.worldFromObject[2][i]);
    half[i] = s.radius * glm::length(row);
  }
  // A relative pad so that float rounding of the box never cuts the surface.
  const glm::dvec3 pad = 1e-5 * (half + glm::abs(c)) + 1e-30;
  RTCBounds* b = args->bounds_o;
  b->lower_x = float(c.x - half.x - pad.x);
  b->lower_y = float(c.y - half.y - pad.y);
  b->lower_z = float(c.z - half.z - pad.z);
  b->upper_x = float(c.x + half.x + pad.x);
  b->upper_y = float(c.y + half.y + pad.y);
  b->upper_z = float(c.z + half.z + pad.z);
}

// The ray in the sphere's object space: the same t parametrises both (the direction is mapped
// without normalizing).
double sphereHit(const AccelScene::SphereShape& s, const glm::vec3& o, const glm::vec3& d, float tnear, float tfar,
                 glm::dvec3* nWorld) {
  const glm::dvec3 oObj = glm::dvec3(s.objectFromWorld * glm::dvec4(glm::dvec3(o), 1.0));
  const glm::dvec3 dObj = glm::dmat3(s.objectFromWorld) * glm::dvec3(d);
  const double t = intersectSphere(oObj, dObj, s.center, s.radius, double(tnear), double(tfar));
  if (t < 0.0) return -1.0;
  if (nWorld) *nWorld = sphereNormalWorld(s, oObj + t * dObj);
  return t;
}

void sphereIntersect(const RTCIntersectFunctionNArguments* args) {
  const auto& s = *static_cast<const SphereGeometry*>(args->geometryUserPtr)->shape;
  RTCRayHitN* rh = args->rayhit;
  RTCRayN* ray = RTCRayHitN_RayN(rh, args->N);
  RTCHitN* hit = RTCRayHitN_HitN(rh, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const glm::vec3 o(RTCRayN_org_x(ray, args->N, i), RTCRayN_org_y(ray, args->N, i), RTCRayN_org_z(ray, args->N, i));
    const glm::vec3 d(RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i), RTCRayN_dir_z(ray, args->N, i));
    glm::dvec3 n;
    const double t = sphereHit(s, o, d, RTCRayN_tnear(ray, args->N, i), RTCRayN_tfar(ray, args->N, i), &n);
    if (t < 0.0) continue;
    const float tf = float(t);
    if (!(tf < RTCRayN_tfar(ray, args->N, i))) continue;
    RTCRayN_tfar(ray, args->N, i) = tf;
    RTCHitN_Ng_x(hit, args->N, i) = float(n.x);
    RTCHitN_Ng_y(hit, args->N, i) = float(n.y);
    RTCHitN_Ng_z(hit, args->N, i) = float(n.z);
    RTCHitN_u(hit, args->N, i) = 0.0f;
    RTCHitN_v(hit, args->N, i) = 0.0f;
    RTCHitN_primID(hit, args->N, i) = args->primID;
    RTCHitN_geomID(hit, args->N, i) = args->geomID;
    RTCHitN_instID(hit, args->N, i, 0) = args->context->instID[0];
  }
}

void sphereOccluded(const RTCOccludedFunctionNArguments* args) {
  const auto& s = *static_cast<const SphereGeometry*>(args->geometryUserPtr)->shape;
  RTCRayN* ray = args->ray;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const glm::vec3 o(RTCRayN_org_x(ray, args->N, i), RTCRayN_org_y(ray, args->N, i), RTCRayN_org_z(ray, args->N, i));
    const glm::vec3 d(RTCRayN_dir_x(ray, args->N, i), RTCRayN_dir_y(ray, args->N, i), RTCRayN_dir_z(ray, args->N, i));
    if (sphereHit(s, o, d, RTCRayN_tnear(ray, args->N, i), RTCRayN_tfar(ray, args->N, i), nullptr) >= 0.0)
      RTCRayN_tfar(ray, args->N, i) = -std::numeric_limits<float>::infinity();
  }
}

bool invertible(const glm::dmat4& m) {
  const double det = glm::determinant(glm::dmat3(m));
  return std::isfinite(det) && std::fabs(det) > 1e-300;
}

AccelScene::TriangleMesh worldMesh(const Object& object, const Mesh& mesh) {
  AccelScene::TriangleMesh out;
  const glm::mat4& m = object.worldFromObject;
  const glm::mat3 nm = normalMatrix(m);
  out.positions.reserve(mesh.positions.size());
  for (const glm::vec3& p : mesh.positions) out.positions.push_back(glm::vec3(m * glm::vec4(p, 1.0f)));
  out.normals.reserve(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    // §2.11.3: normals by the inverse transpose, renormalized, as the rasterizer's vertex stage.
    const glm::vec3 n = i < mesh.normals.size() ? nm * mesh.normals[i] : glm::vec3(0.0f);
    const float len = glm::length(n);
    out.normals.push_back(len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0.0f));
  }
  out.indices = mesh.indices;
  out.materialSlot.resize(mesh.triangleCount(), 0);
  if (object.useMeshMaterials && mesh.hasMaterials())
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) out.materialSlot[t] = mesh.vertexMaterial[mesh.indices[3 * t]];
  return out;
}

}  // namespace

struct AccelScene::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::unique_ptr<SphereGeometry>> spheres;
  ~Embree() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

AccelScene::AccelScene(const Scene& scene) : AccelScene(scene, nullptr) {}

AccelScene::AccelScene(const Scene& scene, const std::function<bool(std::size_t)>& include)
    : scene_(scene), embree_(std::make_unique<Embree>()) {
  embree_->device = rtcNewDevice(nullptr);
  if (!embree_->device)
    throw Error("", "", "Embree could not start (rtcNewDevice failed: " + std::to_string(int(rtcGetDeviceError(nullptr))) + ")",
                ErrorKind::Io);
  rtcSetDeviceErrorFunction(embree_->device, embreeError, nullptr);
  embree_->scene = rtcNewScene(embree_->device);
  // Robust traversal: watertight triangle tests, so rays do not slip between shared edges.
  rtcSetSceneFlags(embree_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(embree_->scene, RTC_BUILD_QUALITY_HIGH);

  glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  shapes_.resize(scene.objects.size());
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& object = scene.objects[i];
    Shape& shape = shapes_[i];
    if (include && !include(i)) continue;
    if (object.sphere) {
      SphereShape s;
      s.worldFromObject = glm::dmat4(object.worldFromObject);
      if (invertible(s.worldFromObject)) {
        s.objectFromWorld = glm::inverse(s.worldFromObject);
        s.normalFromObject = glm::transpose(glm::dmat3(s.objectFromWorld));
        s.center = glm::dvec3(object.sphere->center);
        s.radius = double(object.sphere->radius);
        shape.isSphere = true;
        shape.sphere = s;
        auto geometry = std::make_unique<SphereGeometry>(SphereGeometry{&shape.sphere});
        RTCGeometry g = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_USER);
        rtcSetGeometryUserPrimitiveCount(g, 1);
        rtcSetGeometryUserData(g, geometry.get());
        rtcSetGeometryBoundsFunction(g, sphereBounds, nullptr);
        rtcSetGeometryIntersectFunction(g, sphereIntersect);
        rtcSetGeometryOccludedFunction(g, sphereOccluded);
        rtcCommitGeometry(g);
        const unsigned id = rtcAttachGeometry(embree_->scene, g);
        rtcReleaseGeometry(g);
        if (objectOfGeometry_.size() <= id) objectOfGeometry_.resize(id + 1, kNoHit);
        objectOfGeometry_[id] = std::uint32_t(i);
        RTCBoundsFunctionArguments args{geometry.get(), 0, 0, nullptr};
        RTCBounds b;
        args.bounds_o = &b;
        sphereBounds(&args);
        lo = glm::min(lo, glm::vec3(b.lower_x, b.lower_y, b.lower_z));
        hi = glm::max(hi, glm::vec3(b.upper_x, b.upper_y, b.upper_z));
        embree_->spheres.push_back(std::move(geometry));
        continue;
      }
      // A singular transform flattens the sphere: intersect its tessellation as the rasterizer draws it.
    }
    if (!object.mesh || object.mesh->triangleCount() == 0) continue;
    shape.mesh = worldMesh(object, *object.mesh);
    const TriangleMesh& m = shape.mesh;
    RTCGeometry g = rtcNewGeometry(embree_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), m.positions.size()));
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), m.indices.size() / 3));
    if (!v || !idx) {
      rtcReleaseGeometry(g);
      throw Error("", "", "Embree could not allocate the triangles of object '" + object.name + "'", ErrorKind::Io);
    }
    for (std::size_t k = 0; k < m.positions.size(); ++k) {
      v[3 * k + 0] = m.positions[k].x;
      v[3 * k + 1] = m.positions[k].y;
      v[3 * k + 2] = m.positions[k].z;
      lo = glm::min(lo, m.positions[k]);
      hi = glm::max(hi, m.positions[k]);
    }
    std::copy(m.indices.begin(), m.indices.end(), idx);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(embree_->scene, g);
    rtcReleaseGeometry(g);
    if (objectOfGeometry_.size() <= id) objectOfGeometry_.resize(id + 1, kNoHit);
    objectOfGeometry_[id] = std::uint32_t(i);
  }
  rtcCommitScene(embree_->scene);
  const RTCError error = rtcGetDeviceError(embree_->device);
  if (error != RTC_ERROR_NONE)
    throw Error("", "", "Embree could not build the scene (error " + std::to_string(int(error)) + ")", ErrorKind::Io);
  if (lo.x <= hi.x) {
    boundsMin_ = lo;
    boundsMax_ = hi;
  }
}

AccelScene::~AccelScene() = default;

void* AccelScene::embreeScene() const { return embree_->scene; }

Hit AccelScene::intersect(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = ray.origin.x;
  rh.ray.org_y = ray.origin.y;
  rh.ray.org_z = ray.origin.z;
  rh.ray.dir_x = ray.direction.x;
  rh.ray.dir_y = ray.direction.y;
  rh.ray.dir_z = ray.direction.z;
  rh.ray.tnear = ray.tnear;
  rh.ray.tfar = ray.tfar;
  rh.ray.time = 0.0f;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(embree_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return Hit{};
  return finishHit(rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v,
                   glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
}

Hit AccelScene::finishHit(unsigned geometry, unsigned primitive, float t, float u, float v, glm::vec3 ng) const {
  Hit hit;
  hit.object = objectOfGeometry_[geometry];
  hit.primitive = primitive;
  hit.t = t;
  hit.u = u;
  hit.v = v;
  const Shape& shape = shapes_[hit.object];
  if (!shape.isSphere) {
    // The winding normal (p1 - p0) x (p2 - p0): counter-clockwise is the front, as in GL (Embree's
    // own Ng follows another sign convention).
    const TriangleMesh& m = shape.mesh;
    const glm::vec3& p0 = m.positions[m.indices[3 * hit.primitive]];
    ng = glm::cross(m.positions[m.indices[3 * hit.primitive + 1]] - p0, m.positions[m.indices[3 * hit.primitive + 2]] - p0);
  }
  const float len = glm::length(ng);
  hit.geometricNormal = len > 0.0f && std::isfinite(len) ? ng / len : glm::vec3(0.0f, 0.0f, 1.0f);
  return hit;
}

bool AccelScene::occluded(const Ray& ray) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay r;
  r.org_x = ray.origin.x;
  r.org_y = ray.origin.y;
  r.org_z = ray.origin.z;
  r.dir_x = ray.direction.x;
  r.dir_y = ray.direction.y;
  r.dir_z = ray.direction.z;
  r.tnear = ray.tnear;
  r.tfar = ray.tfar;
  r.time = 0.0f;
  r.mask = 0xFFFFFFFFu;
  r.id = 0;
  r.flags = 0;
  rtcOccluded1(embree_->scene, &context, &r);
  return r.tfar < 0.0f;
}

void AccelScene::intersect8(const Ray* rays, int count, Hit* hits) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  alignas(32) int valid[kPacket];
  alignas(32) RTCRayHit8 rh;
  for (int i = 0; i < kPacket; ++i) {
    const Ray& r = rays[std::min(i, count - 1)];
    valid[i] = i < count ? -1 : 0;
    rh.ray.org_x[i] = r.origin.x;
    rh.ray.org_y[i] = r.origin.y;
    rh.ray.org_z[i] = r.origin.z;
    rh.ray.dir_x[i] = r.direction.x;
    rh.ray.dir_y[i] = r.direction.y;
    rh.ray.dir_z[i] = r.direction.z;
    rh.ray.tnear[i] = r.tnear;
    rh.ray.tfar[i] = r.tfar;
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = unsigned(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect8(valid, embree_->scene, &context, &rh);
  for (int i = 0; i < count; ++i) {
    hits[i] = Hit{};
    if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
    hits[i] = finishHit(rh.hit.geomID[i], rh.hit.primID[i], rh.ray.tfar[i], rh.hit.u[i], rh.hit.v[i],
                        glm::vec3(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]));
  }
}

void AccelScene::occluded8(const Ray* rays, const bool* active, int count, bool* blocked) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  alignas(32) int valid[kPacket];
  alignas(32) RTCRay8 r8;
  bool any = false;
  for (int i = 0; i < kPacket; ++i) {
    const Ray& r = rays[std::min(i, count - 1)];
    valid[i] = i < count && active[i] ? -1 : 0;
    any = any || valid[i] != 0;
    r8.org_x[i] = r.origin.x;
    r8.org_y[i] = r.origin.y;
    r8.org_z[i] = r.origin.z;
    r8.dir_x[i] = r.direction.x;
    r8.dir_y[i] = r.direction.y;
    r8.dir_z[i] = r.direction.z;
    r8.tnear[i] = r.tnear;
    r8.tfar[i] = r.tfar;
    r8.time[i] = 0.0f;
    r8.mask[i] = 0xFFFFFFFFu;
    r8.id[i] = unsigned(i);
    r8.flags[i] = 0;
  }
  if (any) rtcOccluded8(valid, embree_->scene, &context, &r8);
  for (int i = 0; i < count; ++i) blocked[i] = valid[i] != 0 && r8.tfar[i] < 0.0f;
}

SurfacePoint AccelScene::surface(const Ray& ray, const Hit& hit) const {
  SurfacePoint sp;
  sp.object = hit.object;
  sp.primitive = hit.primitive;
  const Shape& shape = shapes_[hit.object];
  if (shape.isSphere) {
    // Recompute the point and normal in double from the object-space hit, on the exact surface.
    const SphereShape& s = shape.sphere;
    const glm::dvec3 oObj = glm::dvec3(s.objectFromWorld * glm::dvec4(glm::dvec3(ray.origin), 1.0));
    const glm::dvec3 dObj = glm::dmat3(s.objectFromWorld) * glm::dvec3(ray.direction);
    // hit.t is a float: solve again in double and take the root it rounded from.
    double t = double(hit.t), t0, t1;
    if (sphereRoots(oObj, dObj, s.center, s.radius, t0, t1)) t = std::fabs(t0 - t) <= std::fabs(t1 - t) ? t0 : t1;
    glm::dvec3 pObj = oObj + t * dObj;
    // Project onto the sphere so the point is on the surface to double precision.
    const glm::dvec3 r = pObj - s.center;
    const double len = glm::length(r);
    if (len > 0.0) pObj = s.center + r * (s.radius / len);
    sp.position = glm::vec3(glm::dvec3(s.worldFromObject * glm::dvec4(pObj, 1.0)));
    sp.geometricNormal = glm::vec3(sphereNormalWorld(s, pObj));
    sp.shadingNormal = sp.geometricNormal;
  } else {
    const TriangleMesh& m = shape.mesh;
    const std::uint32_t i0 = m.indices[3 * hit.primitive], i1 = m.indices[3 * hit.primitive + 1],
                        i2 = m.indices[3 * hit.primitive + 2];
    const float w = 1.0f - hit.u - hit.v;
    sp.position = w * m.positions[i0] + hit.u * m.positions[i1] + hit.v * m.positions[i2];
    sp.geometricNormal = hit.geometricNormal;
    const glm::vec3 n = w * m.normals[i0] + hit.u * m.normals[i1] + hit.v * m.normals[i2];
    const float nl = glm::length(n);
    sp.shadingNormal = nl > 0.0f && std::isfinite(nl) ? n / nl : sp.geometricNormal;
    sp.materialSlot = m.materialSlot[hit.primitive];
  }
  sp.frontFacing = glm::dot(sp.geometricNormal, ray.direction) < 0.0f;
  return sp;
}

}  // namespace glint::accel
