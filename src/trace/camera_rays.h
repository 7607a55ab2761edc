// The rasterizer's camera as rays: the ray through a point of the image meets exactly the points
// gluPerspective or glOrtho projects there, and its t range is the part GL does not clip (between
// the near and far planes), so traced images line up with rasterized ones.
#pragma once
#include "accel/accel_scene.h"

#include <glint/scene.h>

namespace glint::trace {

class CameraRays {
public:
  explicit CameraRays(const View& view);
  // The world-space ray through image point (x, y): pixels from the top-left corner, the centre of
  // pixel (i, j) at (i + 0.5, j + 0.5), as the PNG stores rows.
  accel::Ray ray(float x, float y) const;
  const glm::mat4& eyeFromWorld() const { return eyeFromWorld_; }
  const glm::mat4& worldFromEye() const { return worldFromEye_; }

private:
  View view_;
  glm::mat4 eyeFromWorld_, worldFromEye_;
  float tanHalfY_ = 1.0f, aspect_ = 1.0f;
};

}  // namespace glint::trace
