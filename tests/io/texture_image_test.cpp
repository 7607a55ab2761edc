// Texture images from files and memory (loadTextureImage, decodeTextureImage): RGBA8 with row 0
// at the picture's bottom, grey and RGB gaining alpha, mipmaps, and the errors naming the file.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/texture.h>

#include <gtest/gtest.h>

#include "io/strip_file.h"  // encodePng
#include "test_util.h"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_image_write.h>  // grey and RGB PNGs; the implementation is glint's (png.cpp)
#pragma GCC diagnostic pop

namespace glint {
namespace {

using testing::freshDir;
using testing::writeFile;

// A 2 x 2 picture as it is viewed: top row red, green; bottom row blue, white (alpha 128).
Image quad() {
  Image img(2, 2);
  const std::uint8_t px[4][4] = {{255, 0, 0, 255}, {0, 255, 0, 255}, {0, 0, 255, 255}, {255, 255, 255, 128}};
  for (int i = 0; i < 4; ++i)
    for (int c = 0; c < 4; ++c) img.pixel(i % 2, i / 2)[c] = px[i][c];
  return img;
}

std::array<int, 4> texel(const TextureLevel& l, int i, int j) {
  const std::uint8_t* p = &l.rgba[(std::size_t(j) * std::size_t(l.width) + std::size_t(i)) * 4];
  return {p[0], p[1], p[2], p[3]};
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io) << e.text();
    return e.text();
  }
  return "<no error>";
}

TEST(TextureImage, RowZeroIsThePicturesBottom) {
  const std::filesystem::path path = freshDir() / "quad.png";
  writePng(path, quad());
  const auto image = loadTextureImage(path);
  ASSERT_TRUE(image);
  EXPECT_EQ(image->name, path.string());
  ASSERT_EQ(image->width(), 2);
  ASSERT_EQ(image->height(), 2);
  const TextureLevel& l = image->levels[0];
  ASSERT_EQ(l.rgba.size(), 16u);
  // Texel (i, j): column i, row j from t = 0: row 0 is the picture's bottom (blue, white).
  EXPECT_EQ(texel(l, 0, 0), (std::array<int, 4>{0, 0, 255, 255}));
  EXPECT_EQ(texel(l, 1, 0), (std::array<int, 4>{255, 255, 255, 128}));
  EXPECT_EQ(texel(l, 0, 1), (std::array<int, 4>{255, 0, 0, 255}));
  EXPECT_EQ(texel(l, 1, 1), (std::array<int, 4>{0, 255, 0, 255}));
  // Mipmaps down to 1 x 1 (the levels themselves are buildMipmaps's, tested with it).
  ASSERT_EQ(image->levels.size(), 2u);
  EXPECT_EQ(image->levels[1].width, 1);
  EXPECT_EQ(image->levels[1].height, 1);
}

TEST(TextureImage, DecodesFromMemoryWithTheGivenName) {
  const std::vector<unsigned char> png = encodePng(quad(), "quad.png");
  const auto image = decodeTextureImage(png.data(), png.size(), "model.glb#images/3");
  EXPECT_EQ(image->name, "model.glb#images/3");
  EXPECT_EQ(texel(image->levels[0], 1, 1), (std::array<int, 4>{0, 255, 0, 255}));
  // A 3 x 1 picture: 2 levels (3 x 1, then 1 x 1).
  Image wide(3, 1);
  const auto w = decodeTextureImage(encodePng(wide, "w.png").data(), encodePng(wide, "w.png").size(), "w");
  ASSERT_EQ(w->levels.size(), 2u);
  EXPECT_EQ(w->levels[0].width, 3);
}

void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  out->insert(out->end(), static_cast<unsigned char*>(data), static_cast<unsigned char*>(data) + size);
}

TEST(TextureImage, GreyAndRgbGainOpaqueAlpha) {
  // Grey 1 x 2 (top 10, bottom 200): texel (0, 0) is the bottom, (200, 200, 200, 255).
  const unsigned char grey[2] = {10, 200};
  std::vector<unsigned char> png;
  ASSERT_TRUE(stbi_write_png_to_func(appendBytes, &png, 1, 2, 1, grey, 1));
  auto g = decodeTextureImage(png.data(), png.size(), "grey");
  EXPECT_EQ(texel(g->levels[0], 0, 0), (std::array<int, 4>{200, 200, 200, 255}));
  EXPECT_EQ(texel(g->levels[0], 0, 1), (std::array<int, 4>{10, 10, 10, 255}));
  // RGB 1 x 1, and the same as a BMP: stb_image reads more than PNG.
  const unsigned char rgb[3] = {1, 2, 3};
  png.clear();
  ASSERT_TRUE(stbi_write_png_to_func(appendBytes, &png, 1, 1, 3, rgb, 3));
  EXPECT_EQ(texel(decodeTextureImage(png.data(), png.size(), "rgb")->levels[0], 0, 0), (std::array<int, 4>{1, 2, 3, 255}));
  std::vector<unsigned char> bmp;
  ASSERT_TRUE(stbi_write_bmp_to_func(appendBytes, &bmp, 1, 1, 3, rgb));
  EXPECT_EQ(texel(decodeTextureImage(bmp.data(), bmp.size(), "rgb.bmp")->levels[0], 0, 0), (std::array<int, 4>{1, 2, 3, 255}));
}

TEST(TextureImage, ErrorsNameTheFile) {
  const std::filesystem::path dir = freshDir();
  // Missing, empty, not an image.
  EXPECT_EQ(errorOf([&] { loadTextureImage(dir / "none.png"); }).find((dir / "none.png").string() + ": no such file"), 0u);
  writeFile(dir / "empty.png", "");
  EXPECT_EQ(errorOf([&] { loadTextureImage(dir / "empty.png"); }), (dir / "empty.png").string() + ": the texture image is empty");
  writeFile(dir / "text.png", "not an image at all");
  const std::string bad = errorOf([&] { loadTextureImage(dir / "text.png"); });
  EXPECT_EQ(bad.find((dir / "text.png").string() + ": cannot decode the texture image: "), 0u) << bad;
  EXPECT_GT(bad.size(), (dir / "text.png").string().size() + 40) << "stb_image's reason follows";
  EXPECT_EQ(errorOf([&] { decodeTextureImage(nullptr, 0, "m.gltf#images/1"); }), "m.gltf#images/1: the texture image is empty");
  // Wider than kMaxTextureSize = 16384: refused from the header; 16384 itself is fine.
  const std::vector<unsigned char> big = encodePng(Image(16385, 1), "big.png");
  EXPECT_EQ(errorOf([&] { decodeTextureImage(big.data(), big.size(), "big.png"); }),
            "big.png: the texture image is 16385x1, larger than the limit of 16384 per side");
  const std::vector<unsigned char> tall = encodePng(Image(1, 16385), "tall.png");
  EXPECT_EQ(errorOf([&] { decodeTextureImage(tall.data(), tall.size(), "tall.png"); }),
            "tall.png: the texture image is 1x16385, larger than the limit of 16384 per side");
  const std::vector<unsigned char> edge = encodePng(Image(16384, 1), "edge.png");
  EXPECT_EQ(decodeTextureImage(edge.data(), edge.size(), "edge.png")->width(), 16384);
}

}  // namespace
}  // namespace glint
