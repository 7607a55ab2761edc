#include <glint/scene.h>

#include <glm/gtc/matrix_transform.hpp>

namespace glint {

// gluLookAt (GLU 1.3 §4.1): the same matrix as glm::lookAtRH.
glm::mat4 Camera::eyeFromWorld() const { return glm::lookAtRH(eye, center, up); }

// gluPerspective (GLU 1.3 §4.1) and glOrtho (OpenGL 2.1 §2.11.1, eq. 2.7).
glm::mat4 Camera::clipFromEye(int width, int height) const {
  if (projection == Projection::Orthographic) return glm::orthoRH_NO(left, right, bottom, top, near, far);
  float a = aspect ? *aspect : float(width) / float(height);
  return glm::perspectiveRH_NO(glm::radians(fovy), a, near, far);
}

std::size_t Scene::triangleCount() const {
  std::size_t n = 0;
  for (const auto& o : objects) n += o.mesh ? o.mesh->triangleCount() : 0;
  return n;
}

bool upIsUsable(const Camera& c) {
  const glm::dvec3 forward = glm::dvec3(c.center) - glm::dvec3(c.eye), up(c.up);
  const double f = glm::length(forward), u = glm::length(up);
  return f > 0.0 && glm::length(glm::cross(forward, up)) > 1e-6 * f * u;
}

View sceneView(const Scene& scene) { return {scene.camera, scene.image.width, scene.image.height}; }

template <class E, std::size_t N>
static const char* nameIn(const NamedValue<E> (&names)[N], E value) {
  for (const NamedValue<E>& n : names)
    if (n.value == value) return n.name;
  return "?";
}
const char* nameOf(Shading shading) { return nameIn(kShadingNames, shading); }
const char* nameOf(Reflection reflection) { return nameIn(kReflectionNames, reflection); }
const char* nameOf(Backend backend) { return nameIn(kBackendNames, backend); }
const char* nameOf(PolygonMode mode) { return nameIn(kPolygonModeNames, mode); }
const char* nameOf(FormFactorMethod method) { return nameIn(kFormFactorNames, method); }
const char* nameOf(RadiositySolver solver) { return nameIn(kRadiositySolverNames, solver); }
const char* nameOf(NormalizeMode mode) { return nameIn(kNormalizeNames, mode); }
const char* nameOf(ColorMaterialMode mode) { return nameIn(kColorMaterialNames, mode); }
const char* nameOf(Face face) { return nameIn(kFaceNames, face); }
const char* nameOf(TextureEnv env) { return nameIn(kTextureEnvNames, env); }
const char* nameOf(TextureFilter filter) { return nameIn(kTextureFilterNames, filter); }
const char* nameOf(TextureWrap wrap) { return nameIn(kTextureWrapNames, wrap); }
const char* nameOf(AlphaMode mode) { return nameIn(kAlphaModeNames, mode); }

ColorMaterial colorMaterialOf(const Object& object, const LightModel& model) {
  if (object.colorMaterial) return *object.colorMaterial;
  if (object.mesh && object.mesh->colorMaterial) return *object.mesh->colorMaterial;
  return model.colorMaterial;
}

}  // namespace glint
