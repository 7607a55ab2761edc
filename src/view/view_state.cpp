#include "view/view_state.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace glint::view {

namespace {

bool fileFlat(const Scene& file) { return file.render.shading == Shading::Flat; }
bool filePerFragment(const Scene& file) { return file.render.shading == Shading::Phong; }

glm::vec3 rotated(const glm::vec3& v, float degrees, const glm::vec3& axis) {
  return glm::vec3(glm::rotate(glm::mat4(1.0f), glm::radians(degrees), axis) * glm::vec4(v, 0.0f));
}

// The unit direction from the target to the eye and the camera's unit up vector; false when the
// camera is degenerate (eye on the target, or up along the line of sight).
bool cameraFrame(const Camera& c, glm::vec3& dir, glm::vec3& up, glm::vec3& right) {
  const glm::vec3 offset = c.eye - c.center;
  if (glm::length(offset) == 0.0f || glm::length(c.up) == 0.0f) return false;
  dir = glm::normalize(offset);
  up = glm::normalize(c.up);
  const glm::vec3 r = glm::cross(up, dir);  // = cross(forward, up)
  if (glm::length(r) < 1e-6f) return false;
  right = glm::normalize(r);
  return true;
}

// Pitch limits keeping the eye within 89 degrees of either pole of the up axis.
void pitchLimits(const Scene& file, float& lo, float& hi) {
  glm::vec3 dir, up, right;
  lo = -89.0f;
  hi = 89.0f;
  if (!cameraFrame(file.camera, dir, up, right)) return;
  const float elevation = glm::degrees(std::asin(std::clamp(glm::dot(dir, up), -1.0f, 1.0f)));
  lo = -89.0f - elevation;
  hi = 89.0f - elevation;
}

}  // namespace

Shading effectiveShading(const ViewState& v, const Scene& file) {
  const bool flat = v.flat.value_or(fileFlat(file));
  const bool perFragment = v.perFragment.value_or(filePerFragment(file));
  return flat ? Shading::Flat : perFragment ? Shading::Phong : Shading::Gouraud;
}

Scene applyView(const Scene& file, const ViewState& v) {
  Scene s = file;
  for (int i = 0; i < kToggleLights && std::size_t(i) < s.lights.size(); ++i)
    if (v.lightEnabled[std::size_t(i)]) s.lights[std::size_t(i)].enabled = *v.lightEnabled[std::size_t(i)];
  if (v.flat || v.perFragment) {
    s.render.shading = effectiveShading(v, file);
    for (Object& o : s.objects) o.shading.reset();
  }
  if (v.reflection) s.render.reflection = *v.reflection;
  if (v.localViewer) s.lightModel.localViewer = *v.localViewer;
  if (v.twoSide) s.lightModel.twoSide = *v.twoSide;

  glm::vec3 dir, up, right;
  const bool frame = cameraFrame(file.camera, dir, up, right);
  // The objects' spin about the target (left exactly as loaded when there is none).
  if (frame && (v.spinYaw != 0.0f || v.spinPitch != 0.0f)) {
    const glm::vec3 c = file.camera.center;
    const glm::mat4 spin = glm::translate(glm::mat4(1.0f), c) * glm::rotate(glm::mat4(1.0f), glm::radians(v.spinYaw), up) *
                           glm::rotate(glm::mat4(1.0f), glm::radians(v.spinPitch), right) *
                           glm::translate(glm::mat4(1.0f), -c);
    for (Object& o : s.objects) o.worldFromObject = spin * o.worldFromObject;
  }
  // The camera's orbit and zoom.
  if (frame && (v.orbitYaw != 0.0f || v.orbitPitch != 0.0f)) {
    float lo, hi;
    pitchLimits(file, lo, hi);
    const float pitch = std::clamp(v.orbitPitch, lo, hi);
    glm::vec3 d = rotated(dir, v.orbitYaw, up);
    const glm::vec3 r = glm::normalize(glm::cross(up, d));
    d = rotated(d, -pitch, r);
    s.camera.eye = file.camera.center + d * glm::length(file.camera.eye - file.camera.center);
  }
  if (v.zoom != 1.0f) {
    Camera& c = s.camera;
    if (c.projection == Projection::Perspective) {
      c.eye = c.center + (c.eye - c.center) * v.zoom;
    } else {
      c.left *= v.zoom;
      c.right *= v.zoom;
      c.bottom *= v.zoom;
      c.top *= v.zoom;
    }
  }
  return s;
}

void toggleLight(ViewState& v, const Scene& file, int index) {
  if (index < 0 || index >= kToggleLights || std::size_t(index) >= file.lights.size()) return;
  auto& o = v.lightEnabled[std::size_t(index)];
  o = !o.value_or(file.lights[std::size_t(index)].enabled);
}

void toggleFlat(ViewState& v, const Scene& file) { v.flat = !v.flat.value_or(fileFlat(file)); }

void togglePerFragment(ViewState& v, const Scene& file) {
  const bool flat = v.flat.value_or(fileFlat(file));
  const bool perFragment = v.perFragment.value_or(filePerFragment(file));
  // From flat shading 'p' goes to per-fragment Phong; between the smooth modes it toggles.
  v.perFragment = flat ? true : !perFragment;
  v.flat = false;
}

void toggleReflection(ViewState& v, const Scene& file) {
  const Reflection now = v.reflection.value_or(file.render.reflection);
  v.reflection = now == Reflection::BlinnPhong ? Reflection::Phong : Reflection::BlinnPhong;
}

void toggleLocalViewer(ViewState& v, const Scene& file) { v.localViewer = !v.localViewer.value_or(file.lightModel.localViewer); }

void toggleTwoSide(ViewState& v, const Scene& file) { v.twoSide = !v.twoSide.value_or(file.lightModel.twoSide); }

void reset(ViewState& v) { v = ViewState{}; }

void orbit(ViewState& v, const ViewState& start, const Scene& file, double dx, double dy) {
  float lo, hi;
  pitchLimits(file, lo, hi);
  v.orbitYaw = std::remainder(start.orbitYaw - float(dx) * kDegreesPerPixel, 360.0f);
  v.orbitPitch = std::clamp(start.orbitPitch + float(dy) * kDegreesPerPixel, lo, hi);
}

void zoom(ViewState& v, double notches) {
  v.zoom = std::clamp(v.zoom * float(std::pow(double(kZoomPerNotch), notches)), 0.05f, 20.0f);
}

void cycleNormals(ViewState& v) {
  // off -> vertex -> face -> both -> off
  const int state = (v.vertexNormals ? 1 : 0) + (v.faceNormals ? 2 : 0);
  const int next = state == 0 ? 1 : state == 1 ? 2 : state == 2 ? 3 : 0;
  v.vertexNormals = next & 1;
  v.faceNormals = next & 2;
}

void cycleTerm(ViewState& v) {
  if (!v.term) v.term = TermView::NDotL;
  else if (*v.term == TermView::NDotL) v.term = TermView::NDotH;
  else if (*v.term == TermView::NDotH) v.term = TermView::Attenuation;
  else if (*v.term == TermView::Attenuation) v.term = TermView::Spot;
  else v.term.reset();
}

TeachingLines teachingLines(const Scene& scene, bool vertexNormals, bool faceNormals, bool edges, float length) {
  TeachingLines out;
  for (const Object& o : scene.objects) {
    if (!o.mesh) continue;
    const Mesh& m = *o.mesh;
    const glm::mat4& M = o.worldFromObject;
    const glm::mat3 N = glm::transpose(glm::inverse(glm::mat3(M)));
    auto world = [&](std::uint32_t i) { return glm::vec3(M * glm::vec4(m.positions[i], 1.0f)); };
    if (vertexNormals && m.normals.size() == m.positions.size())
      for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3 n = N * m.normals[i];
        const float len = glm::length(n);
        if (!(len > 0.0f)) continue;
        const glm::vec3 p = world(std::uint32_t(i));
        out.vertexNormals.push_back(p);
        out.vertexNormals.push_back(p + n / len * length);
      }
    for (std::size_t t = 0; t < m.triangleCount() && (faceNormals || edges); ++t) {
      const glm::vec3 a = world(m.indices[3 * t]), b = world(m.indices[3 * t + 1]), c = world(m.indices[3 * t + 2]);
      if (faceNormals) {
        const glm::vec3 n = glm::cross(b - a, c - a);
        const float len = glm::length(n);
        if (len > 0.0f) {
          const glm::vec3 centre = (a + b + c) / 3.0f;
          out.faceNormals.push_back(centre);
          out.faceNormals.push_back(centre + n / len * length);
        }
      }
      if (edges) out.edges.insert(out.edges.end(), {a, b, b, c, c, a});
    }
  }
  return out;
}

float normalLength(const Scene& scene) {
  const float r = sceneBoundingSphere(scene).radius;
  return r > 0.0f ? 0.04f * r : 1.0f;
}

namespace {
glm::mat4 eyeFromLight(const Scene& s, const Light& l) {
  return (l.frame == LightFrame::World ? s.camera.eyeFromWorld() : glm::mat4(1.0f)) * l.transform;
}
float discRadius(const PictureRect& r) { return 0.4f * std::min(r.w, r.h); }
}  // namespace

std::optional<glm::vec2> lightMarker(const Scene& drawn, std::size_t index, const PictureRect& r) {
  const Light& l = drawn.lights.at(index);
  const glm::vec4 eye = eyeFromLight(drawn, l) * l.position;
  if (eye.w == 0.0f) {
    const glm::vec3 d = glm::vec3(eye);
    if (!(glm::length(d) > 0.0f)) return std::nullopt;
    const glm::vec3 u = glm::normalize(d);
    const float rad = discRadius(r);
    return glm::vec2(r.x + r.w * 0.5f + u.x * rad, r.y + r.h * 0.5f - u.y * rad);
  }
  const glm::vec4 c = drawn.camera.clipFromEye(drawn.image.width, drawn.image.height) * eye;
  if (!(c.w > 1e-6f * std::fabs(eye.w))) return std::nullopt;
  return glm::vec2(r.x + (c.x / c.w * 0.5f + 0.5f) * r.w, r.y + (0.5f - c.y / c.w * 0.5f) * r.h);
}

Light dragLight(const Scene& drawn, std::size_t index, const PictureRect& r, glm::vec2 pointer) {
  Light l = drawn.lights.at(index);
  if (!lightMarker(drawn, index, r)) return l;
  const glm::mat4 toEye = eyeFromLight(drawn, l);
  const glm::vec4 eye = toEye * l.position;
  glm::vec4 eyeNew;
  if (eye.w == 0.0f) {
    const float rad = discRadius(r);
    glm::vec2 q((pointer.x - (r.x + r.w * 0.5f)) / rad, -(pointer.y - (r.y + r.h * 0.5f)) / rad);
    const float len = glm::length(q);
    if (len > 1.0f) q /= len;
    const float z = std::sqrt(std::max(0.0f, 1.0f - glm::dot(q, q)));
    eyeNew = glm::vec4(q.x, q.y, eye.z < 0.0f ? -z : z, 0.0f);
  } else {
    // The eye-space point at the light's clip w (its depth) under the pointer.
    const glm::mat4 clipFromEye = drawn.camera.clipFromEye(drawn.image.width, drawn.image.height);
    const glm::vec4 c = clipFromEye * (eye / eye.w);
    const float nx = (pointer.x - r.x) / r.w * 2.0f - 1.0f, ny = 1.0f - (pointer.y - r.y) / r.h * 2.0f;
    const glm::vec4 e = glm::inverse(clipFromEye) * glm::vec4(nx * c.w, ny * c.w, c.z, c.w);
    eyeNew = glm::vec4(glm::vec3(e) / e.w, 1.0f);
  }
  glm::vec4 p = glm::inverse(toEye) * eyeNew;
  if (eye.w != 0.0f && p.w != 0.0f) p = p / p.w * l.position.w;  // the file's w kept
  if (eye.w == 0.0f) {
    const float len = glm::length(glm::vec3(p)), was = glm::length(glm::vec3(l.position));
    if (len > 0.0f) p = glm::vec4(glm::vec3(p) / len * was, 0.0f);  // the file's length kept
  }
  l.position = p;
  return l;
}

std::string describe(const ViewState& v, const Scene& file) {
  const Scene s = applyView(file, v);
  const bool perObject = !v.flat && !v.perFragment &&
                         std::any_of(s.objects.begin(), s.objects.end(), [](const Object& o) { return o.shading.has_value(); });
  const Shading sh = s.render.shading;
  std::string text = nameOf(sh);
  if (perObject) text += " (objects may differ)";
  text += s.render.reflection == Reflection::Phong ? ", phong reflection" : std::string(", ") + nameOf(s.render.reflection);
  text += s.lightModel.localViewer ? ", local viewer" : ", infinite viewer";
  text += s.lightModel.twoSide ? ", two-sided" : ", one-sided";
  if (!s.lights.empty()) {
    text += ", lights";
    for (std::size_t i = 0; i < s.lights.size() && i < std::size_t(kToggleLights); ++i)
      text += std::string(" ") + (s.lights[i].enabled ? "" : "-") + std::to_string(i + 1);
    if (s.lights.size() > std::size_t(kToggleLights)) text += " +" + std::to_string(s.lights.size() - kToggleLights);
  }
  if (v.wireframe) text += ", wireframe";
  if (v.vertexNormals) text += ", vertex normals";
  if (v.faceNormals) text += ", face normals";
  if (v.wireOverlay) text += ", wireframe overlay";
  if (v.term) text += std::string(", ") + kTermViewNames[int(*v.term)].name + " of light " + std::to_string(v.termLight + 1);
  if (v.animate) text += ", animating";
  return text;
}

const char* helpText() {
  return "mouse drag   orbit the camera\n"
         "click        explain the pixel (its lighting terms)\n"
         "scroll       zoom\n"
         "1-8          toggle light 1-8\n"
         "f            flat / smooth shading\n"
         "p            per-fragment Phong / Gouraud\n"
         "b            Blinn-Phong / Phong reflection\n"
         "l            local / infinite viewer\n"
         "t            two-sided / one-sided lighting\n"
         "w            wireframe\n"
         "n            normals: vertex, face, both, none\n"
         "o            wireframe over the shaded picture\n"
         "v            false colour: n.L, n.h, attenuation, spot\n"
         "a            animate rotation\n"
         "arrow keys   spin the objects\n"
         "r            reset to the scene file\n"
         "s            screenshot to PNG\n"
         "h            this help\n"
         "Tab          hide / show the tutor panel\n"
         "Ctrl+S       save the panel's edits to the file\n"
         "Ctrl+Z, Y    undo, redo a panel edit\n"
         "g            export the GL calls (SCENE.gl.c)\n"
         "q, Esc       quit";
}

}  // namespace glint::view
