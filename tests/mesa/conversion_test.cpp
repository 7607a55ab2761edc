// Float-to-8-bit conversion of colours against Mesa (llvmpipe): the framebuffer value for a
// fragment colour c, and for the clear colour. OpenGL 2.1 §2.14.9 asks only for rounding to
// nearest; Mesa rounds ties to even, computing it as the low 8 bits of the float
// c * (255/256) + 2^15 (u_math.h float_to_ubyte, gallivm lp_build_clamped_float_to_unsigned_norm).
// glint promises "rounded to nearest (as Mesa's unorm conversion)" (image.h), so the values must
// be identical, exact ties included (e.g. 0.3f * 255 and 0.7f * 255 round to exactly x.5 in float).
#include "mesa_gl.h"

#include <glint/raster.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace glint::mesa::test {
namespace {

std::vector<float> conversionValues() {
  std::vector<float> v;
  for (int k = 0; k < 255; ++k) {  // (k + 1/2) / 255 and its float neighbours
    const float c = float((k + 0.5) / 255.0);
    v.insert(v.end(), {std::nextafter(c, 0.0f), c, std::nextafter(c, 1.0f)});
  }
  for (int i = 0; i <= 2000; ++i) v.push_back(float(i) / 2000.0f);
  return v;
}

// One-pixel-wide triangles in a row, each with one emission value (no lights, no ambient).
// Returns the number of colours whose 8-bit value differs from Mesa's.
int fragmentMismatches(Shading shading, bool report) {
  const std::vector<float> values = conversionValues();
  constexpr int kWidth = 256;
  int mismatches = 0;
  for (std::size_t base = 0; base < values.size(); base += kWidth) {
    Scene s;
    s.image.width = kWidth;
    s.image.height = 1;
    s.camera.projection = Projection::Orthographic;
    s.camera.left = 0.0f;
    s.camera.right = float(kWidth);
    s.camera.bottom = 0.0f;
    s.camera.top = 1.0f;
    s.camera.near = 1.0f;
    s.camera.far = 10.0f;
    s.lightModel.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
    s.render.shading = shading;
    const std::size_t count = std::min<std::size_t>(kWidth, values.size() - base);
    for (std::size_t j = 0; j < count; ++j) {
      auto m = std::make_shared<Mesh>();
      const float x = float(j);
      m->positions = {{x + 0.1f, 0.1f, 0.0f}, {x + 0.9f, 0.1f, 0.0f}, {x + 0.5f, 0.9f, 0.0f}};
      m->normals.assign(3, {0.0f, 0.0f, 1.0f});
      m->indices = {0, 1, 2};
      Object o;
      o.mesh = m;
      const float c = values[base + j];
      o.material.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
      o.material.diffuse = {0.0f, 0.0f, 0.0f, c};  // alpha comes from the diffuse alpha
      o.material.emission = {c, c, c, 1.0f};
      s.objects.push_back(o);
    }
    const Image mesa = renderWithMesa(s), glint = rasterize(s);
    for (std::size_t j = 0; j < count; ++j) {
      const std::uint8_t* pm = mesa.pixel(int(j), 0);
      const std::uint8_t* pg = glint.pixel(int(j), 0);
      if (pm[0] != pg[0] || pm[3] != pg[3]) {
        if (++mismatches <= 5 && report)
          ADD_FAILURE() << "colour " << values[base + j] << " (x255 = " << double(values[base + j]) * 255.0
                        << "): Mesa writes " << int(pm[0]) << " (alpha " << int(pm[3]) << "), glint " << int(pg[0])
                        << " (alpha " << int(pg[3]) << ")";
      }
    }
  }
  std::printf("[ convert  ] %s: %d of %zu colours differ from Mesa\n", shading == Shading::Flat ? "flat" : "gouraud",
              mismatches, values.size());
  return mismatches;
}

// Flat shading writes the provoking vertex's colour as it is: this isolates the conversion.
TEST(MesaConversion, FragmentColoursRoundAsMesa) { EXPECT_EQ(fragmentMismatches(Shading::Flat, true), 0); }

// Gouraud with three equal vertex colours: llvmpipe's plane equation (a0 + dadx*x + dady*y with
// zero gradients) keeps the value exactly, so interpolation must not move it either.
TEST(MesaConversion, ConstantGouraudColoursRoundAsMesa) { EXPECT_EQ(fragmentMismatches(Shading::Gouraud, true), 0); }

TEST(MesaConversion, ClearColourRoundsAsMesa) {
  int mismatches = 0;
  for (float c : {0.3f, 0.7f, 0.5f, 0.1f, 0.9f, 0.25f, 0.75f, 0.123f, 1.0f, 0.0f}) {
    Scene s;
    s.image.width = s.image.height = 2;
    s.image.background = {c, c, c, c};
    const Image mesa = renderWithMesa(s), glint = rasterize(s);
    if (mesa.rgba != glint.rgba) {
      ++mismatches;
      ADD_FAILURE() << "clear colour " << c << ": Mesa " << int(mesa.rgba[0]) << ", glint " << int(glint.rgba[0]);
    }
  }
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace glint::mesa::test
