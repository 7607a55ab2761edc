// Outlines (render.outline, docs/scene-format.md#outline): the rule that decides which pixels of a
// frame are drawn in the outline colour, from the visible surface's eye depth and normal per pixel.
// The raster backend applies it on the CPU; the gl backend's post pass is the same rule in GLSL
// (src/gl/outline_pass.cpp), so that both mark the same pixels.
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/scene.h>

#include <cstdint>
#include <vector>

namespace glint {

// Per pixel (row-major, row 0 the top), the visible opaque or alpha-tested surface: its unit
// interpolated eye-space normal (zero when it has none: unlit objects) and its eye depth -z_eye
// in w (> 0 for a perspective camera); w = kNoSurface where the pixel shows the background (or
// only blended surfaces).
constexpr float kNoSurface = -1e30f;
inline bool covered(const glm::vec4& surface) { return surface.w > 0.5f * kNoSurface; }
struct SurfaceBuffer {
  int width = 0, height = 0;
  std::vector<glm::vec4> pixels;
  const glm::vec4& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// Why a pixel is on the outline (the first reason found, in this order), or None.
enum class OutlineEdge : std::uint8_t { None, Background, Depth, Crease, Grazing };
const char* nameOf(OutlineEdge edge);  // "none", "background", "depth", "crease", "grazing"

// The view vector at pixel (x, y) (row 0 the top) of an image width x height seen through
// clipFromEye: the unit direction from the pixel's ray towards the viewer (perspective: towards
// the eye; orthographic: (0, 0, 1)). Computed in double.
glm::vec3 pixelViewVector(const glm::mat4& clipFromEye, int width, int height, int x, int y);

// The rule at one pixel. Image mode: each neighbour q within `width` (dx^2 + dy^2 <= width^2,
// inside the image) of a covered pixel p is tested: q uncovered (Background); q's depth over
// p's plus depthThreshold times |p's| (Depth); both normals non-zero, n_p.n_q < cos(creaseAngle)
// and q not nearer than p (Crease). Object mode: a covered pixel with |n.v| < threshold (Grazing),
// v = pixelViewVector. An uncovered pixel is never on the outline.
OutlineEdge outlineEdge(const Outline& outline, const SurfaceBuffer& surface, const glm::mat4& clipFromEye, int x, int y);

// One pixel on the outline: mix(pixel, colour, colour.a) in linear values; for 8-bit values as
// applyOutline below does.
void outlinePixel(const Outline& outline, float* rgba);
void outlinePixel(const Outline& outline, std::uint8_t* rgba, Encoding encoding, float exposure);

// The outline over a finished frame: every marked pixel becomes mix(pixel, colour, colour.a), in
// linear values for a film; for an image in the 8-bit values decoded by the image's encoding
// (linear or sRGB), the colour times `exposure` (the encoder's), encoded again and rounded. Does
// not depend on the thread count.
void applyOutline(const Outline& outline, const SurfaceBuffer& surface, const glm::mat4& clipFromEye, Film& film, int threads = 0);
void applyOutline(const Outline& outline, const SurfaceBuffer& surface, const glm::mat4& clipFromEye, Image& image,
                  Encoding encoding, float exposure, int threads = 0);

}  // namespace glint
