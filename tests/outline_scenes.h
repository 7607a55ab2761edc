// Scenes for the outline tests of both backends (tests/render/outline_test.cpp,
// tests/gl/outline_gl_test.cpp), whose outlined pixels are known by hand.
#pragma once
#include <glint/image.h>
#include <glint/outline.h>
#include <glint/scene.h>
#include <glint/shapes.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <utility>

namespace glint::outline_test {

constexpr std::uint8_t kRed[4] = {255, 0, 0, 255};

// An orthographic camera looking down -z from z = 5 onto [-1, 1]^2, an image size x size, grey
// background, one white directional light from the eye.
inline Scene orthoScene(int size) {
  Scene s;
  s.image.width = s.image.height = size;
  s.image.background = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  s.camera.eye = glm::vec3(0.0f, 0.0f, 5.0f);
  s.camera.projection = Projection::Orthographic;
  s.camera.near = 0.1f;
  s.camera.far = 100.0f;
  s.lights.push_back(Light{});
  Outline o;
  o.color = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
  s.render.outline = o;
  return s;
}

// A quad with corners (x0, y0) and (x1, y1) in the plane z, facing +z; unlit green unless lit.
inline Object quad(float x0, float y0, float x1, float y1, float z, bool lit = false) {
  auto m = std::make_shared<Mesh>();
  m->positions = {{x0, y0, z}, {x1, y0, z}, {x1, y1, z}, {x0, y1, z}};
  m->normals.assign(4, glm::vec3(0.0f, 0.0f, 1.0f));
  m->indices = {0, 1, 2, 0, 2, 3};
  Object o;
  o.name = "quad";
  o.mesh = m;
  o.lighting = lit;
  o.material.diffuse = glm::vec4(0.0f, 1.0f, 0.0f, 1.0f);
  return o;
}

// The square of `quad` as a blended surface (alpha 0.5), which an outline does not see.
inline Object glassQuad() {
  Object glass = quad(-0.5f, -0.5f, 0.5f, 0.5f, 0.0f);
  glass.material.alphaMode = AlphaMode::Blend;
  glass.material.diffuse.a = 0.5f;
  return glass;
}

inline bool isRed(const Image& img, int x, int y) {
  const std::uint8_t* p = img.pixel(x, y);
  return p[0] == kRed[0] && p[1] == kRed[1] && p[2] == kRed[2] && p[3] == kRed[3];
}

inline std::set<std::pair<int, int>> redPixels(const Image& img) {
  std::set<std::pair<int, int>> out;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (isRed(img, x, y)) out.insert({x, y});
  return out;
}

// The square [-0.5, 0.5]^2 at 32 x 32 covers pixel columns and rows 8..23 (centres at
// -1 + (i + 0.5) / 16: i = 8 gives -0.46875, i = 23 gives 0.46875).
inline std::set<std::pair<int, int>> ring(int lo, int hi, int thickness) {
  std::set<std::pair<int, int>> out;
  for (int y = lo; y <= hi; ++y)
    for (int x = lo; x <= hi; ++x)
      if (std::min({x - lo, hi - x, y - lo, hi - y}) < thickness) out.insert({x, y});
  return out;
}

// A fold along x = 0: the left half faces the eye (z = 0, normal +z), the right half turns 60
// degrees away (z = -x tan 60, normal (sin 60, 0, cos 60)). Both cover their halves of the image.
inline Scene foldScene() {
  Scene s = orthoScene(32);
  const float t = std::tan(glm::radians(60.0f));
  auto m = std::make_shared<Mesh>();
  const glm::vec3 nl(0.0f, 0.0f, 1.0f), nr(std::sin(glm::radians(60.0f)), 0.0f, std::cos(glm::radians(60.0f)));
  m->positions = {{-1.5f, -1.5f, 0.0f}, {0.0f, -1.5f, 0.0f}, {0.0f, 1.5f, 0.0f}, {-1.5f, 1.5f, 0.0f},
                  {0.0f, -1.5f, 0.0f},  {1.5f, -1.5f, -1.5f * t}, {1.5f, 1.5f, -1.5f * t}, {0.0f, 1.5f, 0.0f}};
  m->normals = {nl, nl, nl, nl, nr, nr, nr, nr};
  m->indices = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
  Object fold;
  fold.name = "fold";
  fold.mesh = m;
  s.objects.push_back(fold);
  return s;
}

// A sphere of radius 0.8 (25.6 pixels at 64 x 64), outlined in object mode at |n.v| < 0.5.
inline Scene ballScene() {
  Scene s = orthoScene(64);
  s.render.outline->mode = OutlineMode::Object;
  s.render.outline->threshold = 0.5f;
  Sphere sphere;
  sphere.radius = 0.8f;
  sphere.subdivisions = 5;
  Object o;
  o.name = "ball";
  o.mesh = std::make_shared<Mesh>(tessellate(sphere));
  s.objects.push_back(o);
  return s;
}

// ballScene's image against the exact sphere: pixel centres more than a pixel inside the rim
// (r < R sqrt(0.75) - 1) must be unmarked, those more than a pixel outside it and a pixel inside
// the silhouette marked. `wrong` counts the others.
struct RimCheck {
  int inside = 0, band = 0, wrong = 0;
};
inline RimCheck checkRim(const Image& img) {
  const double R = 25.6, rim = R * std::sqrt(0.75);
  RimCheck c;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const double r = std::hypot(x + 0.5 - 32.0, y + 0.5 - 32.0);
      if (r < rim - 1.0) {
        ++c.inside;
        c.wrong += isRed(img, x, y);
      } else if (r > rim + 1.0 && r < R - 1.0) {
        ++c.band;
        c.wrong += !isRed(img, x, y);
      } else if (r > R + 1.0) {
        c.wrong += isRed(img, x, y);  // the background
      }
    }
  return c;
}

}  // namespace glint::outline_test
