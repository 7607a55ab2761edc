// The outline rule (include/glint/outline.h). src/gl/outline_pass.cpp states the same rule in GLSL;
// a change here is a change there.
#include <glint/outline.h>

#include <glint/error.h>

#include "core/parallel.h"

#include <algorithm>
#include <cmath>

namespace glint {

const char* nameOf(OutlineEdge edge) {
  switch (edge) {
    case OutlineEdge::None: return "none";
    case OutlineEdge::Background: return "background";
    case OutlineEdge::Depth: return "depth";
    case OutlineEdge::Crease: return "crease";
    case OutlineEdge::Grazing: return "grazing";
  }
  return "none";
}

namespace {

// The pixel's ray: its centre unprojected at the near (z_ndc = -1) and far (z_ndc = 1) planes.
glm::vec3 viewVector(const glm::dmat4& eyeFromClip, int width, int height, int x, int y) {
  const double xn = (double(x) + 0.5) / double(width) * 2.0 - 1.0, yn = 1.0 - (double(y) + 0.5) / double(height) * 2.0;
  const glm::dvec4 a = eyeFromClip * glm::dvec4(xn, yn, -1.0, 1.0), b = eyeFromClip * glm::dvec4(xn, yn, 1.0, 1.0);
  const glm::dvec3 d = glm::dvec3(a) / a.w - glm::dvec3(b) / b.w;  // far to near: towards the viewer
  const double len = glm::length(d);
  return len > 0.0 ? glm::vec3(d / len) : glm::vec3(0.0f, 0.0f, 1.0f);
}

OutlineEdge edgeAt(const Outline& o, const SurfaceBuffer& s, const glm::dmat4& eyeFromClip, int x, int y) {
  const glm::vec4 p = s.at(x, y);
  if (!covered(p)) return OutlineEdge::None;
  const glm::vec3 np(p);
  if (o.mode == OutlineMode::Object) {
    if (np == glm::vec3(0.0f)) return OutlineEdge::None;
    const glm::vec3 v = viewVector(eyeFromClip, s.width, s.height, x, y);
    return std::fabs(glm::dot(np, v)) < o.threshold ? OutlineEdge::Grazing : OutlineEdge::None;
  }
  const int r = int(std::floor(o.width));
  const float w2 = o.width * o.width;
  const float farther = p.w + o.depthThreshold * std::fabs(p.w);
  const float cosCrease = float(std::cos(double(o.creaseAngle) * 3.14159265358979323846 / 180.0));
  bool depth = false, crease = false;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      if ((dx == 0 && dy == 0) || float(dx * dx + dy * dy) > w2) continue;
      const int qx = x + dx, qy = y + dy;
      if (qx < 0 || qy < 0 || qx >= s.width || qy >= s.height) continue;
      const glm::vec4 q = s.at(qx, qy);
      if (!covered(q)) return OutlineEdge::Background;
      if (q.w > farther) depth = true;
      const glm::vec3 nq(q);
      if (np != glm::vec3(0.0f) && nq != glm::vec3(0.0f) && glm::dot(np, nq) < cosCrease && q.w >= p.w) crease = true;
    }
  return depth ? OutlineEdge::Depth : crease ? OutlineEdge::Crease : OutlineEdge::None;
}

template <class F>
void forEachOutlined(const Outline& o, const SurfaceBuffer& s, const glm::mat4& clipFromEye, int threads, F f) {
  const glm::dmat4 eyeFromClip = glm::inverse(glm::dmat4(clipFromEye));
  parallelFor(s.height, resolveThreadCount(threads), [&](int y, int) {
    for (int x = 0; x < s.width; ++x)
      if (edgeAt(o, s, eyeFromClip, x, y) != OutlineEdge::None) f(x, y);
  });
}

// decode()'s values of the 256 bytes for an encoding.
std::vector<float> decodedBytes(Encoding encoding) {
  Image all(256, 1);
  for (int v = 0; v < 256; ++v)
    for (int k = 0; k < 4; ++k) all.rgba[std::size_t(4 * v + k)] = std::uint8_t(v);
  const Film f = decode(all, encoding);
  std::vector<float> out(256);
  for (int v = 0; v < 256; ++v) out[std::size_t(v)] = f.rgba[std::size_t(4 * v)];
  return out;
}

}  // namespace

glm::vec3 pixelViewVector(const glm::mat4& clipFromEye, int width, int height, int x, int y) {
  return viewVector(glm::inverse(glm::dmat4(clipFromEye)), width, height, x, y);
}

OutlineEdge outlineEdge(const Outline& o, const SurfaceBuffer& s, const glm::mat4& clipFromEye, int x, int y) {
  return edgeAt(o, s, glm::inverse(glm::dmat4(clipFromEye)), x, y);
}

void outlinePixel(const Outline& o, float* c) {
  const float a = o.color.a;
  for (int k = 0; k < 4; ++k) c[k] = o.color[k] * a + c[k] * (1.0f - a);
}

void outlinePixel(const Outline& o, std::uint8_t* c, Encoding encoding, float exposure) {
  static const std::vector<float> linearBytes = decodedBytes(Encoding::Linear), srgbBytes = decodedBytes(Encoding::Srgb);
  const std::vector<float>& rgb = encoding == Encoding::Srgb ? srgbBytes : linearBytes;
  const Encoder encoder{1.0f, encoding};
  const float a = o.color.a;
  for (int k = 0; k < 3; ++k) c[k] = encoder.channel(o.color[k] * exposure * a + rgb[c[k]] * (1.0f - a));
  c[3] = Encoder::alpha(o.color.a * a + linearBytes[c[3]] * (1.0f - a));
}

void applyOutline(const Outline& o, const SurfaceBuffer& s, const glm::mat4& clipFromEye, Film& film, int threads) {
  GLINT_CHECK(film.width == s.width && film.height == s.height && s.pixels.size() == std::size_t(s.width) * std::size_t(s.height));
  forEachOutlined(o, s, clipFromEye, threads, [&](int x, int y) { outlinePixel(o, film.pixel(x, y)); });
}

void applyOutline(const Outline& o, const SurfaceBuffer& s, const glm::mat4& clipFromEye, Image& image, Encoding encoding,
                  float exposure, int threads) {
  GLINT_CHECK(image.width == s.width && image.height == s.height && s.pixels.size() == std::size_t(s.width) * std::size_t(s.height));
  forEachOutlined(o, s, clipFromEye, threads, [&](int x, int y) { outlinePixel(o, image.pixel(x, y), encoding, exposure); });
}

}  // namespace glint
