// Texture sampling against values worked out by hand from OpenGL 2.1 §3.8.7-§3.8.9 and Table 3.22.
#include <glint/texture.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

namespace glint {
namespace {

// A w x h texture whose texel (i, j) has red 10 * i, green 10 * j, blue 200, alpha 255 - i - j.
std::shared_ptr<TextureImage> ramp(int w, int h) {
  auto image = std::make_shared<TextureImage>();
  TextureLevel l;
  l.width = w;
  l.height = h;
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      for (std::uint8_t v : {std::uint8_t(10 * i), std::uint8_t(10 * j), std::uint8_t(200), std::uint8_t(255 - i - j)})
        l.rgba.push_back(v);
  image->levels.push_back(std::move(l));
  buildMipmaps(*image);
  return image;
}

Texture textureOf(std::shared_ptr<const TextureImage> image, TextureFilter min, TextureFilter mag,
                  TextureWrap wrap = TextureWrap::Repeat) {
  Texture t;
  t.image = std::move(image);
  t.minFilter = min;
  t.magFilter = mag;
  t.wrapS = t.wrapT = wrap;
  return t;
}

void expectNear(const glm::vec4& got, const glm::vec4& want, float tol = 1e-6f) {
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(got[c], want[c], tol) << "channel " << c;
}

TEST(Texture, MipmapLevelsAreRoundedBoxMeans) {
  auto image = ramp(4, 2);
  ASSERT_EQ(image->levels.size(), 3u);  // 4x2, 2x1, 1x1
  EXPECT_EQ(image->levels[1].width, 2);
  EXPECT_EQ(image->levels[1].height, 1);
  EXPECT_EQ(image->levels[2].width, 1);
  EXPECT_EQ(image->levels[2].height, 1);
  // Level 1 texel 0: texels (0,0) (1,0) (0,1) (1,1): red (0+10+0+10+2)/4 = 5, green (0+0+10+10+2)/4 = 5,
  // alpha (255+254+254+253+2)/4 = 254 (1018/4 = 254.5 truncated).
  const auto& l1 = image->levels[1].rgba;
  EXPECT_EQ(l1[0], 5);
  EXPECT_EQ(l1[1], 5);
  EXPECT_EQ(l1[2], 200);
  EXPECT_EQ(l1[3], 254);
  // Texel 1: (2,0) (3,0) (2,1) (3,1): red (20+30+20+30+2)/4 = 25, alpha (253+252+252+251+2)/4 = 252.
  EXPECT_EQ(l1[4], 25);
  EXPECT_EQ(l1[7], 252);
  // Level 2 from a 2x1 level: its one row repeats, (5+25+5+25+2)/4 = 15.
  EXPECT_EQ(image->levels[2].rgba[0], 15);
}

TEST(Texture, OddSizesDropTheirLastColumn) {
  auto image = ramp(3, 1);
  ASSERT_EQ(image->levels.size(), 2u);  // 3x1, 1x1
  // Texels 0 and 1 only: red (0 + 10 + 0 + 10 + 2) / 4 = 5.
  EXPECT_EQ(image->levels[1].rgba[0], 5);
}

TEST(Texture, NearestPicksTheTexelUnderTheCoordinate) {
  Texture t = textureOf(ramp(4, 4), TextureFilter::Nearest, TextureFilter::Nearest);
  // s = 0.6 -> u = 2.4 -> i = 2; t = 0.1 -> v = 0.4 -> j = 0.
  expectNear(sampleTexture(t, 0.6f, 0.1f, 0.0f), glm::vec4(20, 0, 200, 253) / 255.0f);
}

TEST(Texture, BilinearWeightsTheFourNeighbours) {
  Texture t = textureOf(ramp(4, 4), TextureFilter::Linear, TextureFilter::Linear);
  // u = 0.3 * 4 = 1.2: i0 = floor(0.7) = 0, alpha = 0.7; v = 0.5 * 4 = 2: j0 = 1, beta = 0.5.
  // red = 0.3 * 0 + 0.7 * 10 = 7; green = 0.5 * 10 + 0.5 * 20 = 15; alpha = 255 - (0.7) - 1.5 = 252.8.
  expectNear(sampleTexture(t, 0.3f, 0.5f, -1.0f), glm::vec4(7, 15, 200, 252.8f) / 255.0f, 1e-5f);
}

TEST(Texture, WrapModes) {
  // s = -0.1 on a 4-wide texture: u = -0.4, texel -1.
  Texture repeat = textureOf(ramp(4, 1), TextureFilter::Nearest, TextureFilter::Nearest, TextureWrap::Repeat);
  EXPECT_NEAR(sampleTexture(repeat, -0.1f, 0.5f, 0.0f).r, 30 / 255.0f, 1e-6f);  // -1 -> 3
  Texture clamp = textureOf(ramp(4, 1), TextureFilter::Nearest, TextureFilter::Nearest, TextureWrap::ClampToEdge);
  EXPECT_NEAR(sampleTexture(clamp, -0.1f, 0.5f, 0.0f).r, 0.0f, 1e-6f);            // -1 -> 0
  EXPECT_NEAR(sampleTexture(clamp, 7.0f, 0.5f, 0.0f).r, 30 / 255.0f, 1e-6f);      // -> 3
  Texture mirror = textureOf(ramp(4, 1), TextureFilter::Nearest, TextureFilter::Nearest, TextureWrap::MirroredRepeat);
  EXPECT_NEAR(sampleTexture(mirror, -0.1f, 0.5f, 0.0f).r, 0.0f, 1e-6f);           // -1 -> 0
  EXPECT_NEAR(sampleTexture(mirror, 1.1f, 0.5f, 0.0f).r, 30 / 255.0f, 1e-6f);     // 4 -> 3
  EXPECT_NEAR(sampleTexture(mirror, 1.6f, 0.5f, 0.0f).r, 10 / 255.0f, 1e-6f);     // 6 -> 1
  EXPECT_NEAR(sampleTexture(mirror, 2.1f, 0.5f, 0.0f).r, 0.0f, 1e-6f);            // 8 -> 0
  // Bilinear at the edge under clamp: u = 0.2, i0 = -1 and i1 = 0 both clamp to 0.
  Texture clampLinear = textureOf(ramp(4, 1), TextureFilter::Linear, TextureFilter::Linear, TextureWrap::ClampToEdge);
  EXPECT_NEAR(sampleTexture(clampLinear, 0.05f, 0.5f, 0.0f).r, 0.0f, 1e-6f);
  // ... and under repeat it blends texel 3 in: alpha = 0.2 - 0.5 - (-1) = 0.7 on texel 0, 0.3 on texel 3.
  Texture repeatLinear = textureOf(ramp(4, 1), TextureFilter::Linear, TextureFilter::Linear, TextureWrap::Repeat);
  EXPECT_NEAR(sampleTexture(repeatLinear, 0.05f, 0.5f, 0.0f).r, 0.3f * 30 / 255.0f, 1e-6f);
}

TEST(Texture, LevelOfDetailFromDerivatives) {
  auto image = ramp(64, 32);
  // One pixel step covers 4 texels across: rho = 4, lambda = 2.
  EXPECT_FLOAT_EQ(textureLod(*image, 4.0f / 64, 0.0f, 0.0f, 1.0f / 32), 2.0f);
  // rho is the larger of the two lengths: dy moves (3, 4) texels -> 5.
  EXPECT_NEAR(textureLod(*image, 1.0f / 64, 0.0f, 3.0f / 64, 4.0f / 32), std::log2(5.0f), 1e-6f);
  EXPECT_EQ(textureLod(*image, 0, 0, 0, 0), -std::numeric_limits<float>::infinity());
}

TEST(Texture, MipmapSelection) {
  auto image = ramp(4, 4);  // levels 4x4, 2x2, 1x1: q = 2
  const glm::vec4 l1 = glm::vec4(image->levels[1].rgba[0], image->levels[1].rgba[1], image->levels[1].rgba[2],
                                 image->levels[1].rgba[3]) / 255.0f;
  const glm::vec4 l2 = glm::vec4(image->levels[2].rgba[0], image->levels[2].rgba[1], image->levels[2].rgba[2],
                                 image->levels[2].rgba[3]) / 255.0f;
  const glm::vec4 l0 = glm::vec4(0, 0, 200, 255) / 255.0f;  // texel (0, 0) of level 0
  const float s = 0.1f, t = 0.1f;                           // texel (0, 0) of every level
  Texture nn = textureOf(image, TextureFilter::NearestMipmapNearest, TextureFilter::Nearest);
  expectNear(sampleTexture(nn, s, t, 0.4f), l0);   // c = 0 (mag nearest): minification, lambda <= 1/2: level 0
  expectNear(sampleTexture(nn, s, t, 0.6f), l1);   // ceil(1.1) - 1 = 1
  expectNear(sampleTexture(nn, s, t, 1.4f), l1);   // ceil(1.9) - 1 = 1
  expectNear(sampleTexture(nn, s, t, 1.6f), l2);   // ceil(2.1) - 1 = 2
  expectNear(sampleTexture(nn, s, t, 9.0f), l2);   // beyond q + 1/2: q
  Texture nl = textureOf(image, TextureFilter::NearestMipmapLinear, TextureFilter::Nearest);
  expectNear(sampleTexture(nl, s, t, 1.25f), 0.75f * l1 + 0.25f * l2);
  expectNear(sampleTexture(nl, s, t, 2.5f), l2);
  expectNear(sampleTexture(nl, s, t, 0.5f), 0.5f * l0 + 0.5f * l1);
  // Mag LINEAR with min *_MIPMAP_NEAREST: c = 1/2, so lambda 0.4 is magnification (bilinear level 0).
  Texture ln = textureOf(image, TextureFilter::LinearMipmapNearest, TextureFilter::Linear, TextureWrap::ClampToEdge);
  expectNear(sampleTexture(ln, 0.125f, 0.125f, 0.4f), l0);  // at texel (0,0)'s centre
  // Magnification ignores the levels.
  Texture ll = textureOf(image, TextureFilter::LinearMipmapLinear, TextureFilter::Nearest);
  expectNear(sampleTexture(ll, s, t, -3.0f), l0);
}

TEST(Texture, EnvironmentModes) {
  const glm::vec4 f(0.5f, 0.25f, 1.0f, 0.8f), t(0.2f, 0.4f, 0.6f, 0.25f);
  expectNear(applyTextureEnv(TextureEnv::Modulate, f, t), glm::vec4(0.1f, 0.1f, 0.6f, 0.2f));
  expectNear(applyTextureEnv(TextureEnv::Replace, f, t), t);
  // Decal: rgb = f (1 - 0.25) + t 0.25, alpha f's.
  expectNear(applyTextureEnv(TextureEnv::Decal, f, t), glm::vec4(0.425f, 0.2875f, 0.9f, 0.8f));
}

}  // namespace
}  // namespace glint
