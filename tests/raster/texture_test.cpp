// The rasterizer's fixed-function texturing (OpenGL 2.1 §3.8, §3.9) against values worked out by
// hand: texels shown exactly, the environment and the colour sum, level selection on a checker,
// and perspective-correct coordinates on a receding floor (intersected here in double).
#include <glint/raster.h>
#include <glint/scene.h>
#include <glint/texture.h>

#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

namespace glint {
namespace {

std::shared_ptr<const TextureImage> makeImage(int w, int h, const std::function<glm::u8vec4(int, int)>& texel) {
  auto image = std::make_shared<TextureImage>();
  TextureLevel l;
  l.width = w;
  l.height = h;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const glm::u8vec4 c = texel(i, j);
      l.rgba.insert(l.rgba.end(), {c.r, c.g, c.b, c.a});
    }
  image->levels.push_back(std::move(l));
  buildMipmaps(*image);
  return image;
}

// A quad over [-1, 1]^2 at z = 0, texture coordinates (0, 0) at the bottom left to (1, 1) at the
// top right, seen head-on by an orthographic camera that fits it to the image exactly.
Scene quadScene(int size, const Texture& texture, Shading shading = Shading::Gouraud) {
  Scene s;
  s.image.width = s.image.height = size;
  s.camera.projection = Projection::Orthographic;
  s.camera.eye = {0, 0, 2};
  s.render.shading = shading;
  s.lightModel.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  Light l;
  l.position = {0, 0, 1, 0};  // n·L = 1, n·h = 1
  s.lights.push_back(l);
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  mesh->normals.assign(4, glm::vec3(0, 0, 1));
  mesh->texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  Object o;
  o.name = "quad";
  o.mesh = mesh;
  o.material.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  o.material.diffuse = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  o.material.texture = texture;
  s.objects.push_back(o);
  return s;
}

Texture textureOf(std::shared_ptr<const TextureImage> image, TextureEnv env, TextureFilter min, TextureFilter mag) {
  Texture t;
  t.image = std::move(image);
  t.env = env;
  t.minFilter = min;
  t.magFilter = mag;
  return t;
}

const glm::u8vec4 kTexels[4] = {{255, 0, 0, 255}, {0, 255, 0, 128}, {0, 0, 255, 64}, {40, 80, 120, 0}};

TEST(RasterTexture, ReplaceShowsEachTexelExactly) {
  // 2x2 texels over 4x4 pixels: texel (i, j) covers the pixels x in {2i, 2i+1}, rows from the top
  // 3 - 2j - {0, 1} (t = 0 is the bottom).
  auto image = makeImage(2, 2, [](int i, int j) { return kTexels[j * 2 + i]; });
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
    const Image out = rasterize(quadScene(4, textureOf(image, TextureEnv::Replace, TextureFilter::Nearest, TextureFilter::Nearest), shading));
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const glm::u8vec4 want = kTexels[((3 - y) / 2) * 2 + x / 2];
        const std::uint8_t* p = out.pixel(x, y);
        for (int c = 0; c < 4; ++c)
          EXPECT_EQ(int(p[c]), int(want[c])) << nameOf(shading) << " pixel " << x << "," << y << " channel " << c;
      }
  }
}

TEST(RasterTexture, ModulateAndDecalCombineWithTheLitColour) {
  // The lit colour is the diffuse term alone: (0.5, 0.25, 1.0), alpha 1.
  auto image = makeImage(2, 2, [](int i, int j) { return kTexels[j * 2 + i]; });
  const Image mod = rasterize(quadScene(4, textureOf(image, TextureEnv::Modulate, TextureFilter::Nearest, TextureFilter::Nearest)));
  // Top-left pixel shows texel (0, 1) = (0, 0, 255, 64): (0, 0, 1.0 * 1.0, 64/255) -> (0, 0, 255, 64).
  const std::uint8_t* p = mod.pixel(0, 0);
  EXPECT_EQ(int(p[0]), 0);
  EXPECT_EQ(int(p[2]), 255);
  EXPECT_EQ(int(p[3]), 64);
  // Bottom-left shows texel (0, 0) = red: (0.5, 0, 0, 1) -> 127.5 rounds to 128.
  p = mod.pixel(0, 3);
  EXPECT_EQ(int(p[0]), 128);
  EXPECT_EQ(int(p[1]), 0);
  EXPECT_EQ(int(p[3]), 255);
  // Decal, bottom-right texel (1, 0) = (0, 255, 0, 128): rgb = Cf (1 - 128/255) + Ct 128/255, alpha Cf's.
  const Image decal = rasterize(quadScene(4, textureOf(image, TextureEnv::Decal, TextureFilter::Nearest, TextureFilter::Nearest)));
  p = decal.pixel(3, 3);
  const float a = 128.0f / 255.0f;
  EXPECT_NEAR(p[0], std::lround(255 * (0.5f * (1 - a))), 1);
  EXPECT_NEAR(p[1], std::lround(255 * (0.25f * (1 - a) + a)), 1);
  EXPECT_NEAR(p[2], std::lround(255 * (1.0f * (1 - a))), 1);
  EXPECT_EQ(int(p[3]), 255);
}

TEST(RasterTexture, SeparateSpecularIsAddedAfterTexturing) {
  // A black texture under modulate: single colour control blacks out the highlight with the rest;
  // separate specular adds it after the texture: s_m * s_l * (n·h)^e = 0.5 -> 128.
  auto black = makeImage(2, 2, [](int, int) { return glm::u8vec4(0, 0, 0, 255); });
  for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong})
    for (bool separate : {false, true}) {
      Scene s = quadScene(4, textureOf(black, TextureEnv::Modulate, TextureFilter::Nearest, TextureFilter::Nearest), shading);
      s.objects[0].material.specular = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
      s.objects[0].material.shininess = 10.0f;
      s.lightModel.colorControl = separate ? ColorControl::SeparateSpecular : ColorControl::Single;
      const Image out = rasterize(s);
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x)
          for (int c = 0; c < 3; ++c)
            EXPECT_EQ(int(out.pixel(x, y)[c]), separate ? 128 : 0) << nameOf(shading) << " separate " << separate;
    }
}

TEST(RasterTexture, MipmapsAverageAMinifiedChecker) {
  // A 64x64 checker of single texels over 8x8 pixels: rho = 8, lambda = 3. Every mipmap level below
  // 0 is (0 + 255 + 0 + 255 + 2) / 4 = 128 everywhere; without mipmaps the pixels show black or white.
  auto checker = makeImage(64, 64, [](int i, int j) {
    const std::uint8_t v = (i + j) % 2 ? 255 : 0;
    return glm::u8vec4(v, v, v, 255);
  });
  Scene s = quadScene(8, textureOf(checker, TextureEnv::Replace, TextureFilter::LinearMipmapLinear, TextureFilter::Linear));
  Image out = rasterize(s);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) EXPECT_EQ(int(out.pixel(x, y)[0]), 128) << x << "," << y;
  s.objects[0].material.texture->minFilter = TextureFilter::Nearest;
  out = rasterize(s);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const int v = out.pixel(x, y)[0];
      EXPECT_TRUE(v == 0 || v == 255) << x << "," << y << ": " << v;
    }
}

TEST(RasterTexture, CoordinatesArePerspectiveCorrect) {
  // A floor y = -1 from z = -1 to z = -9 (t = 0 to 1) seen from the origin along -z, fovy 90: the
  // texture's green is its row j of 256, so the pixel at the centre column of row y shows
  // floor(t * 256) where the pixel's ray meets the floor, t = (-z - 1) / 8.
  auto ramp = makeImage(4, 256, [](int, int j) { return glm::u8vec4(0, j, 0, 255); });
  Scene s;
  const int size = 64;
  s.image.width = s.image.height = size;
  s.camera.eye = {0, 0, 0};
  s.camera.center = {0, 0, -1};
  s.camera.fovy = 90.0f;
  s.camera.near = 0.5f;
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = {{-4, -1, -1}, {4, -1, -1}, {4, -1, -9}, {-4, -1, -9}};
  mesh->normals.assign(4, glm::vec3(0, 1, 0));
  mesh->texcoords = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  mesh->indices = {0, 1, 2, 0, 2, 3};
  Object o;
  o.mesh = mesh;
  o.lighting = false;
  o.material.diffuse = glm::vec4(1.0f);
  o.material.texture = textureOf(ramp, TextureEnv::Replace, TextureFilter::Nearest, TextureFilter::Nearest);
  s.objects.push_back(o);
  const Image out = rasterize(s);
  int checked = 0;
  for (int y = size / 2 + 1; y < size; ++y) {
    // Pixel centre y + 1/2 in the image (rows down): the ray's slope below the axis.
    const double down = (double(y) + 0.5 - size / 2.0) / (size / 2.0);  // tan(45°) = 1
    const double z = -1.0 / down;                                       // where y = -1
    if (z < -9.0 || z > -1.0) continue;
    const double t = (-z - 1.0) / 8.0;
    const int want = int(std::floor(t * 256.0));
    EXPECT_NEAR(int(out.pixel(size / 2, y)[1]), want, 1) << "row " << y << " t " << t;
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(RasterTexture, ImageDoesNotDependOnTheThreadCount) {
  auto checker = makeImage(64, 64, [](int i, int j) {
    const std::uint8_t v = ((i / 4) + (j / 4)) % 2 ? 230 : 20;
    return glm::u8vec4(v, 255 - v, 128, 255);
  });
  Scene s = quadScene(200, textureOf(checker, TextureEnv::Modulate, TextureFilter::LinearMipmapLinear, TextureFilter::Linear));
  s.objects[0].worldFromObject = glm::mat4(glm::vec4(0.7f, 0.3f, 0, 0), glm::vec4(-0.2f, 0.5f, 0.4f, 0), glm::vec4(0, 0, 1, 0),
                                           glm::vec4(0, 0, 0, 1));
  const Image one = rasterize(s, testing::withThreads(1));
  const Image two = rasterize(s, testing::withThreads(2));
  const Image five = rasterize(s, testing::withThreads(5));
  EXPECT_EQ(one.rgba, two.rgba);
  EXPECT_EQ(one.rgba, five.rgba);
}

}  // namespace
}  // namespace glint
