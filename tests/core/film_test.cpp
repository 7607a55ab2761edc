// The film and the one encoder: bytes against hand-computed values, and decode's exact round trip.
#include <glint/film.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace glint {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(Film, IsZeroFilledAndAddressesRowsTopFirst) {
  Film film(3, 2);
  ASSERT_EQ(film.rgba.size(), 24u);
  for (float v : film.rgba) EXPECT_EQ(v, 0.0f);
  film.pixel(2, 1)[3] = 7.0f;
  EXPECT_EQ(film.rgba[(1 * 3 + 2) * 4 + 3], 7.0f);
  const Film& view = film;
  EXPECT_EQ(view.pixel(1, 0), film.rgba.data() + 4);
}

// toUnorm8 is Mesa's round to nearest, ties to even: 0.5 * 255 = 127.5 lies halfway, and the even
// neighbour is 128.
TEST(FilmEncode, LinearHalfIs128) {
  EXPECT_EQ(Encoder{}.channel(0.5f), 128);
  EXPECT_EQ(Encoder{}.channel(0.0f), 0);
  EXPECT_EQ(Encoder{}.channel(1.0f), 255);
  EXPECT_EQ(Encoder{}.channel(0.2f), 51);  // 0.2 * 255 = 51
}

// IEC 61966-2-1: 1.055 * 0.5^(1/2.4) - 0.055 = 0.73536, times 255 = 187.52, so 188.
TEST(FilmEncode, SrgbHalfIs188) {
  const Encoder srgb{1.0f, Encoding::Srgb};
  EXPECT_EQ(srgb.channel(0.5f), 188);
  EXPECT_EQ(srgb.channel(0.0f), 0);
  EXPECT_EQ(srgb.channel(1.0f), 255);
  EXPECT_EQ(srgb.channel(0.002f), 7);  // the linear segment: 12.92 * 0.002 * 255 = 6.59
}

TEST(FilmEncode, ExposureTwoOnAQuarterIsAHalf) {
  EXPECT_EQ((Encoder{2.0f, Encoding::Linear}.channel(0.25f)), 128);
  EXPECT_EQ((Encoder{2.0f, Encoding::Srgb}.channel(0.25f)), 188);
}

TEST(FilmEncode, AlphaIsNeitherExposedNorTransferred) {
  const float px[4] = {0.25f, 0.5f, 0.125f, 0.25f};
  std::uint8_t out[4];
  Encoder{4.0f, Encoding::Srgb}.encodeRow(px, 1, out);
  EXPECT_EQ(out[0], 255);  // 1.0
  EXPECT_EQ(out[1], 255);  // 2.0 clamps
  EXPECT_EQ(out[2], 188);  // 0.5 through sRGB
  EXPECT_EQ(out[3], 64);   // 0.25 * 255 = 63.75
  EXPECT_EQ(Encoder::alpha(0.5f), 128);
}

TEST(FilmEncode, NanIsZeroAndOutOfRangeClamps) {
  for (Encoding e : {Encoding::Linear, Encoding::Srgb}) {
    const Encoder enc{1.0f, e};
    EXPECT_EQ(enc.channel(kNan), 0);
    EXPECT_EQ(enc.channel(-kNan), 0);
    EXPECT_EQ(enc.channel(kInf), 255);
    EXPECT_EQ(enc.channel(-kInf), 0);
    EXPECT_EQ(enc.channel(1.5f), 255);
    EXPECT_EQ(enc.channel(1e30f), 255);
    EXPECT_EQ(enc.channel(-0.5f), 0);
    EXPECT_EQ((Encoder{1e30f, e}.channel(1e30f)), 255);  // the product overflows to inf
    EXPECT_EQ((Encoder{0.0f, e}.channel(kInf)), 0);      // 0 * inf is NaN
  }
  EXPECT_EQ(Encoder::alpha(kNan), 0);
  EXPECT_EQ(Encoder::alpha(3.0f), 255);
}

// Exposure 1 gives the bytes the renderers' own toUnorm8 / linearToSrgb gave before the film.
TEST(FilmEncode, ExposureOneIsTheOldConversion) {
  const Encoder linear{1.0f, Encoding::Linear}, srgb{1.0f, Encoding::Srgb};
  for (int i = -2000; i <= 22000; ++i) {
    const float c = float(i) / 20000.0f;
    ASSERT_EQ(linear.channel(c), toUnorm8(c)) << c;
    ASSERT_EQ(srgb.channel(c), toUnorm8(linearToSrgb(c))) << c;
  }
}

TEST(FilmEncode, EncodeKeepsLayoutAndUsesTheImageSettings) {
  Film film(2, 2);
  const float values[4][4] = {
      {0.5f, 0.0f, 1.0f, 1.0f}, {0.25f, 0.125f, 2.0f, 0.5f}, {0.0f, 0.1f, 0.2f, 0.0f}, {kNan, 0.4f, -1.0f, 0.2f}};
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) film.pixel(i % 2, i / 2)[k] = values[i][k];
  ImageSettings settings;
  settings.exposure = 2.0f;
  settings.encoding = Encoding::Linear;
  const Encoder enc = encoderFor(settings);
  EXPECT_EQ(enc.exposure, 2.0f);
  EXPECT_EQ(enc.encoding, Encoding::Linear);
  const Image img = encode(film, enc);
  ASSERT_EQ(img.width, 2);
  ASSERT_EQ(img.height, 2);
  const std::vector<std::uint8_t> want = {
      255, 0, 255, 255,   // (0,0) top left
      128, 64, 255, 128,  // (1,0): 0.5, 0.25 -> 63.75, clamped, alpha 0.5
      0, 51, 102, 0,      // (0,1): 0.2 and 0.4 times 255
      0, 204, 0, 51};     // (1,1): NaN, 0.8 * 255, negative, alpha 0.2
  EXPECT_EQ(img.rgba, want);
}

// Every byte value of every channel, both encodings: decode then encode at exposure 1 is the identity.
TEST(FilmDecode, RoundTripsEveryByte) {
  for (Encoding e : {Encoding::Linear, Encoding::Srgb}) {
    Image img(256, 1);
    for (int v = 0; v < 256; ++v) {
      std::uint8_t* p = img.pixel(v, 0);
      p[0] = std::uint8_t(v);
      p[1] = std::uint8_t(255 - v);
      p[2] = std::uint8_t((v * 7) & 255);
      p[3] = std::uint8_t((v * 13 + 5) & 255);
    }
    const Film film = decode(img, e);
    ASSERT_EQ(film.width, 256);
    ASSERT_EQ(film.height, 1);
    EXPECT_EQ(encode(film, Encoder{1.0f, e}).rgba, img.rgba) << (e == Encoding::Srgb ? "srgb" : "linear");
  }
}

TEST(FilmDecode, GivesTheNaturalLinearValues) {
  Image img(3, 1);
  const std::uint8_t bytes[12] = {0, 0, 0, 0, 255, 255, 255, 255, 188, 51, 128, 51};
  std::copy(bytes, bytes + 12, img.rgba.begin());
  const Film linear = decode(img, Encoding::Linear);
  const Film srgb = decode(img, Encoding::Srgb);
  for (const Film* f : {&linear, &srgb}) {
    for (int k = 0; k < 4; ++k) EXPECT_EQ(f->pixel(0, 0)[k], 0.0f);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(f->pixel(1, 0)[k], 1.0f);
    EXPECT_NEAR(f->pixel(2, 0)[3], 0.2f, 1e-6f);  // alpha is linear in both
  }
  EXPECT_NEAR(linear.pixel(2, 0)[0], 188.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(linear.pixel(2, 0)[2], 128.0f / 255.0f, 1e-6f);
  EXPECT_NEAR(srgb.pixel(2, 0)[0], 0.5029f, 1e-4f);  // ((188/255 + 0.055) / 1.055)^2.4
  EXPECT_NEAR(srgb.pixel(2, 0)[1], 0.0331f, 1e-4f);  // 51/255 = 0.2 -> 0.03310
  // Strictly increasing, so distinct bytes stay distinct in the film.
  Image ramp(256, 1);
  for (int v = 0; v < 256; ++v) ramp.pixel(v, 0)[0] = std::uint8_t(v);
  const Film r = decode(ramp, Encoding::Srgb);
  for (int v = 1; v < 256; ++v) EXPECT_LT(r.pixel(v - 1, 0)[0], r.pixel(v, 0)[0]) << v;
}

}  // namespace
}  // namespace glint
