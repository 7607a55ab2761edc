#include "trace/camera_rays.h"

#include <cmath>

namespace glint::trace {

CameraRays::CameraRays(const View& view)
    : view_(view), eyeFromWorld_(view.camera.eyeFromWorld()), worldFromEye_(glm::inverse(eyeFromWorld_)) {
  const Camera& c = view.camera;
  tanHalfY_ = std::tan(glm::radians(c.fovy) * 0.5f);
  aspect_ = c.aspect ? *c.aspect : float(view.width) / float(view.height);
}

accel::Ray CameraRays::ray(float x, float y) const {
  const Camera& c = view_.camera;
  // Window coordinates have y up; normalized device coordinates span [-1, 1] (OpenGL 2.1 §2.11.1).
  const float ndcX = 2.0f * x / float(view_.width) - 1.0f;
  const float ndcY = 1.0f - 2.0f * y / float(view_.height);
  glm::vec3 originEye, dirEye;
  float tnear, tfar;
  if (c.projection == Projection::Orthographic) {
    // glOrtho: x_eye spans [left, right]; the visible depths are -near..-far. The ray starts on the
    // near plane, so t counts from there.
    originEye = {c.left + 0.5f * (ndcX + 1.0f) * (c.right - c.left), c.bottom + 0.5f * (ndcY + 1.0f) * (c.top - c.bottom),
                 -c.near};
    dirEye = {0.0f, 0.0f, -1.0f};
    tnear = 0.0f;
    tfar = c.far - c.near;
  } else {
    // gluPerspective: the point at depth z_eye = -1 seen at (ndcX, ndcY); with dir.z = -1, t is
    // the depth itself, so GL's near and far clipping is t in [near, far].
    originEye = glm::vec3(0.0f);
    dirEye = {ndcX * tanHalfY_ * aspect_, ndcY * tanHalfY_, -1.0f};
    tnear = c.near;
    tfar = c.far;
  }
  accel::Ray r;
  r.origin = glm::vec3(worldFromEye_ * glm::vec4(originEye, 1.0f));
  r.direction = glm::mat3(worldFromEye_) * dirEye;
  r.tnear = tnear;
  r.tfar = tfar;
  return r;
}

}  // namespace glint::trace
