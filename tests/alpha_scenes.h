// Scenes for the alpha tests of the rasterizer (tests/raster) and the gl backend (tests/gl): unlit
// quads whose colours are exact, seen head-on, and a pixel check in 1/255.
#pragma once
#include <glint/image.h>
#include <glint/scene.h>

#include <gtest/gtest.h>

#include <memory>

namespace glint::testing {

// An unlit object (its colour is its diffuse, or its mesh's vertex colours, exactly) over
// [-s, s]^2 at depth z (nearer the camera for larger z), texture coordinates (0, 0) to (1, 1).
inline Object alphaQuad(float z, const glm::vec4& color, AlphaMode mode, float s = 1.0f) {
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-s, -s, z}, {s, -s, z}, {s, s, z}, {-s, s, z}};
  mesh->normals.assign(4, glm::vec3(0, 0, 1));
  mesh->texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  Object o;
  o.mesh = mesh;
  o.lighting = false;
  o.material.diffuse = color;
  o.material.alphaMode = mode;
  return o;
}

// An orthographic camera that fits [-1, 1]^2 to a size x size image; background black, alpha 1.
inline Scene alphaBaseScene(int size) {
  Scene s;
  s.image.width = s.image.height = size;
  s.image.background = {0, 0, 0, 1};
  s.camera.projection = Projection::Orthographic;
  s.camera.eye = {0, 0, 2};
  return s;
}

// Pixel (x, y) within 1/255 of `want` (RGBA in [0, 1]) in every channel.
inline void expectPixel(const Image& im, int x, int y, const glm::vec4& want, const char* what) {
  const std::uint8_t* p = im.pixel(x, y);
  for (int c = 0; c < 4; ++c)
    EXPECT_NEAR(int(p[c]), want[c] * 255.0f, 1.0f) << what << " pixel " << x << "," << y << " channel " << c;
}

}  // namespace glint::testing
