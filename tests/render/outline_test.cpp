// Outlines (render.outline, include/glint/outline.h) in the raster backend, against pixel sets and
// colours worked out by hand: a square's boundary ring at widths 1, 1.5 and 2, the nearer side of a
// depth jump, the nearer side of a 60-degree fold, Angel's |n.v| rim on a sphere against the exact
// sphere's, the rule's reasons on small surface buffers, the colour mixing in linear and sRGB
// values, explain's report, thread-count independence and the scene format's checks.
#include <glint/error.h>
#include <glint/explain.h>
#include <glint/io.h>
#include <glint/outline.h>
#include <glint/raster.h>
#include <glint/shapes.h>

#include "../outline_scenes.h"
#include "../test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <utility>

namespace {

using namespace glint;
using namespace glint::outline_test;

TEST(Outline, SilhouetteOfASquareIsItsBoundaryRing) {
  Scene s = orthoScene(32);
  s.objects.push_back(quad(-0.5f, -0.5f, 0.5f, 0.5f, 0.0f));
  // Width 1: the 4-neighbourhood; the square's pixels next to the background, 16 * 4 - 4 = 60.
  Image img = rasterize(s);
  EXPECT_EQ(redPixels(img), ring(8, 23, 1));
  EXPECT_EQ(redPixels(img).size(), 60u);
  // Width 1.5 adds the diagonals, which reach no background the axes do not: the same 60.
  s.render.outline->width = 1.5f;
  EXPECT_EQ(redPixels(rasterize(s)), ring(8, 23, 1));
  // Width 2 reaches two pixels along the axes (but not (2, 1): 5 > 4): 16^2 - 12^2 = 112.
  s.render.outline->width = 2.0f;
  img = rasterize(s);
  EXPECT_EQ(redPixels(img), ring(8, 23, 2));
  EXPECT_EQ(redPixels(img).size(), 112u);
  // Outside the ring the picture is the picture without the outline.
  Scene plain = s;
  plain.render.outline.reset();
  const Image without = rasterize(plain);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      if (!isRed(img, x, y))
        for (int k = 0; k < 4; ++k) ASSERT_EQ(img.pixel(x, y)[k], without.pixel(x, y)[k]) << x << "," << y;
}

TEST(Outline, DepthJumpMarksTheNearerSideOnly) {
  Scene s = orthoScene(32);
  s.objects.push_back(quad(-2.0f, -2.0f, 2.0f, 2.0f, -1.0f));  // eye depth 6, covering the image
  s.objects.push_back(quad(-0.5f, -0.5f, 0.5f, 0.5f, 1.0f));   // eye depth 4
  // 6 > 4 + 0.05 * 4: the front square's pixels next to the back quad are marked; the back
  // quad's pixels next to the front square see a nearer neighbour and are not. No background.
  EXPECT_EQ(redPixels(rasterize(s)), ring(8, 23, 1));
  // 6 < 4 + 0.6 * 4 = 6.4: no jump.
  s.render.outline->depthThreshold = 0.6f;
  EXPECT_TRUE(redPixels(rasterize(s)).empty());
}

TEST(Outline, CreaseMarksTheNearerFaceOfAFold) {
  // A fold along x = 0: the left half faces the eye (z = 0, normal +z), the right half turns 60
  // degrees away (z = -x tan 60, normal (sin 60, 0, cos 60)). Both cover their halves of the image.
  Scene s = foldScene();
  // Column 15 (left, depth 5) has column 16 (right, depth 5 + tan 60 / 32 = 5.054, within 5% of
  // 5) beside it, turned 60 > 45 degrees: a crease, on column 15 only; column 16's neighbour is
  // nearer.
  std::set<std::pair<int, int>> column;
  for (int y = 0; y < 32; ++y) column.insert({15, y});
  EXPECT_EQ(redPixels(rasterize(s)), column);
  // A 70-degree crease angle: 60 degrees is no crease.
  s.render.outline->creaseAngle = 70.0f;
  EXPECT_TRUE(redPixels(rasterize(s)).empty());
}

TEST(Outline, ObjectModeIsTheSphereRimWhereNDotVIsBelowTheThreshold) {
  // Orthographic, so v = (0, 0, 1) and |n.v| = n_z = sqrt(1 - r^2 / R^2) on the exact sphere:
  // below 0.5 where r > R sqrt(0.75). R = 0.8 is 25.6 pixels at 64 x 64 over [-1, 1].
  const Image img = rasterize(ballScene());
  const RimCheck c = checkRim(img);
  EXPECT_EQ(c.wrong, 0);
  EXPECT_GT(c.inside, 1300);  // pi (22.17 - 1)^2 = 1408 pixel centres
  EXPECT_GT(c.band, 180);     // pi (24.6^2 - 23.17^2) = 214
  // The background is never on the outline.
  EXPECT_FALSE(isRed(img, 0, 0));
}

TEST(Outline, ViewVectorPointsBackAlongThePixelsRay) {
  Camera c;
  c.fovy = 90.0f;  // tan 45 = 1
  const glm::mat4 p = c.clipFromEye(3, 3);
  const glm::vec3 centre = pixelViewVector(p, 3, 3, 1, 1);
  EXPECT_NEAR(centre.x, 0.0f, 1e-6f);
  EXPECT_NEAR(centre.y, 0.0f, 1e-6f);
  EXPECT_NEAR(centre.z, 1.0f, 1e-6f);
  // The top-left pixel's centre is at ndc (-2/3, 2/3): its ray runs along (-2/3, 2/3, -1), so v is
  // (2/3, -2/3, 1) / sqrt(17/9).
  const glm::vec3 corner = pixelViewVector(p, 3, 3, 0, 0);
  const float len = std::sqrt(17.0f / 9.0f);
  EXPECT_NEAR(corner.x, (2.0f / 3.0f) / len, 1e-6f);
  EXPECT_NEAR(corner.y, (-2.0f / 3.0f) / len, 1e-6f);
  EXPECT_NEAR(corner.z, 1.0f / len, 1e-6f);
  c.projection = Projection::Orthographic;
  const glm::vec3 ortho = pixelViewVector(c.clipFromEye(3, 3), 3, 3, 0, 0);
  EXPECT_NEAR(ortho.z, 1.0f, 1e-6f);
}

TEST(Outline, RuleNamesItsReasons) {
  SurfaceBuffer s;
  s.width = s.height = 3;
  s.pixels.assign(9, glm::vec4(0.0f, 0.0f, 1.0f, 10.0f));
  const glm::mat4 any(1.0f);
  Outline o;
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::None);
  EXPECT_EQ(outlineEdge(o, s, any, 0, 0), OutlineEdge::None);  // the image's edge is no edge
  // Farther by exactly 5% is no jump; by a little more it is.
  s.pixels[5].w = 10.5f;
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::None);
  s.pixels[5].w = 10.51f;
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::Depth);
  EXPECT_EQ(outlineEdge(o, s, any, 2, 1), OutlineEdge::None);  // the farther side
  // A neighbour turned 50 degrees and as far: a crease (on both sides, as neither is nearer).
  s.pixels[5] = glm::vec4(std::sin(glm::radians(50.0f)), 0.0f, std::cos(glm::radians(50.0f)), 10.0f);
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::Crease);
  EXPECT_EQ(outlineEdge(o, s, any, 2, 1), OutlineEdge::Crease);
  // Turned 40 degrees: none.
  s.pixels[5] = glm::vec4(std::sin(glm::radians(40.0f)), 0.0f, std::cos(glm::radians(40.0f)), 10.0f);
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::None);
  // A normal of zero (unlit) makes no crease.
  s.pixels[5] = glm::vec4(0.0f, 0.0f, 0.0f, 10.0f);
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::None);
  // The background beats the other reasons; an uncovered pixel is never on the outline.
  s.pixels[3].w = 20.0f;
  s.pixels[7].w = kNoSurface;
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::Background);
  EXPECT_EQ(outlineEdge(o, s, any, 1, 2), OutlineEdge::None);
  // Width 1 does not reach diagonals.
  s.pixels.assign(9, glm::vec4(0.0f, 0.0f, 1.0f, 10.0f));
  s.pixels[0].w = kNoSurface;
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::None);
  o.width = 1.5f;
  EXPECT_EQ(outlineEdge(o, s, any, 1, 1), OutlineEdge::Background);
}

// sRGB encoding and decoding by IEC 61966-2-1, written out here.
double srgb(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }
double linear(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }

TEST(Outline, ColourMixesByItsAlpha) {
  Outline o;
  o.color = glm::vec4(1.0f, 0.0f, 0.0f, 0.5f);
  float film[4] = {0.0f, 0.0f, 1.0f, 1.0f};
  outlinePixel(o, film);
  EXPECT_FLOAT_EQ(film[0], 0.5f);
  EXPECT_FLOAT_EQ(film[2], 0.5f);
  EXPECT_FLOAT_EQ(film[3], 0.75f);  // 0.5 * 0.5 + 1 * 0.5
  // Bytes, linear: (200 / 255) * 0.5 + 0.5 = 0.892 -> 227.5 rounds to 228 (or 227); 100 / 255 * 0.5 -> 50.
  std::uint8_t px[4] = {200, 100, 0, 255};
  outlinePixel(o, px, Encoding::Linear, 1.0f);
  EXPECT_NEAR(px[0], 0.5 * 255.0 + 0.5 * 200.0, 0.51);
  EXPECT_NEAR(px[1], 50.0, 0.51);
  EXPECT_EQ(px[3], 191);  // 0.25 + 0.5 = 0.75 -> 191.25
  // sRGB: the byte decoded, mixed in linear values, encoded again.
  std::uint8_t s[4] = {188, 188, 188, 255};
  outlinePixel(o, s, Encoding::Srgb, 1.0f);
  const double l = linear(188.0 / 255.0);
  EXPECT_NEAR(s[0], 255.0 * srgb(0.5 + 0.5 * l), 0.51);
  EXPECT_NEAR(s[1], 255.0 * srgb(0.5 * l), 0.51);
  // An exposure scales the colour as the encoder scales the frame's values: 0.8 * 0.5 + 0.5 * l.
  std::uint8_t e[4] = {188, 188, 188, 255};
  outlinePixel(o, e, Encoding::Srgb, 0.8f);
  EXPECT_NEAR(e[0], 255.0 * srgb(0.4 + 0.5 * l), 0.51);
}

TEST(Outline, BlendedSurfacesDrawNone) {
  Scene s = orthoScene(32);
  s.objects.push_back(glassQuad());
  EXPECT_TRUE(redPixels(rasterize(s)).empty());
}

TEST(Outline, ExplainNamesTheReasonAndThePixel) {
  Scene s = orthoScene(32);
  s.objects.push_back(quad(-0.5f, -0.5f, 0.5f, 0.5f, 0.0f));
  const Image img = rasterize(s);
  PixelExplainer explainer(s);
  const PixelExplanation edge = explainer.explain(8, 12);
  EXPECT_EQ(edge.outline, OutlineEdge::Background);
  EXPECT_FLOAT_EQ(edge.outlineSurface.w, 5.0f);
  EXPECT_EQ(edge.rgba8, (std::array<std::uint8_t, 4>{255, 0, 0, 255}));
  EXPECT_EQ(edge.fromFragments, edge.rgba8);
  EXPECT_NE(explanationText(s, edge).find("outline (background): a neighbour shows the background"), std::string::npos)
      << explanationText(s, edge);
  const PixelExplanation inside = explainer.explain(16, 16);
  EXPECT_EQ(inside.outline, OutlineEdge::None);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(inside.rgba8[std::size_t(k)], img.pixel(16, 16)[k]);
  EXPECT_NE(explanationJson(s, edge).find("\"edge\": \"background\""), std::string::npos);
  // Width 2 reaches the background from column 9, across a tile edge too (pixel 63 of a 70-wide
  // image next to the next tile is covered by the same rule: checked by the scene suite).
  s.render.outline->width = 2.0f;
  PixelExplainer wide(s);
  EXPECT_EQ(wide.explain(9, 12).outline, OutlineEdge::Background);
  EXPECT_EQ(wide.explain(10, 12).outline, OutlineEdge::None);
}

TEST(Outline, ExplainAgreesWithTheFrameAcrossTiles) {
  // A square spanning the 64-pixel tile boundary at width 3: every pixel explained equals the frame.
  Scene s = orthoScene(100);
  s.render.outline->width = 3.0f;
  s.objects.push_back(quad(-0.4f, -0.4f, 0.4f, 0.4f, 0.0f));
  const Image img = rasterize(s);
  PixelExplainer explainer(s);
  int marked = 0;
  for (int y = 55; y < 75; ++y)
    for (int x = 0; x < 100; x += 3) {
      const PixelExplanation e = explainer.explain(x, y);
      for (int k = 0; k < 4; ++k) ASSERT_EQ(e.rgba8[std::size_t(k)], img.pixel(x, y)[k]) << x << "," << y;
      marked += e.outline != OutlineEdge::None;
    }
  EXPECT_GT(marked, 0);
}

TEST(Outline, SameBytesForAnyThreadCount) {
  const Scene s = loadScene(GLINT_SOURCE_DIR "/scenes/toon_outline.json");
  RasterRenderer one(s, glint::testing::withThreads(1)), two(s, glint::testing::withThreads(2)), five(s, glint::testing::withThreads(5));
  const Image a = renderImage(one), b = renderImage(two), c = renderImage(five);
  EXPECT_EQ(a.rgba, b.rgba);
  EXPECT_EQ(a.rgba, c.rgba);
  EXPECT_EQ(renderFilm(one).rgba, renderFilm(five).rgba);
  // And the film is the image's values: encoding the film gives the image (no blending here).
  EXPECT_EQ(encode(renderFilm(two), encoderFor(s.image)).rgba, a.rgba);
}

std::string errorOf(const std::string& outline) {
  try {
    parseScene(R"({"render": {"outline": )" + outline + "}}", "o.json", ".");
  } catch (const Error& e) {
    return e.text();
  }
  return "";
}

TEST(Outline, SceneFormatChecksItsFields) {
  EXPECT_EQ(errorOf(R"({"mode": "image", "width": 2, "color": [0, 0, 0], "depth_threshold": 0.1, "crease_angle": 30})"), "");
  EXPECT_EQ(errorOf(R"({"mode": "object", "threshold": 0.2, "color": [1, 1, 1, 0.5]})"), "");
  EXPECT_NE(errorOf(R"({"mode": "object", "width": 2})").find("o.json: /render/outline/width: applies to mode \"image\""),
            std::string::npos)
      << errorOf(R"({"mode": "object", "width": 2})");
  EXPECT_NE(errorOf(R"({"threshold": 0.2})").find("/render/outline/threshold: applies to mode \"object\""), std::string::npos);
  EXPECT_NE(errorOf(R"({"width": 0.5})").find("/render/outline/width"), std::string::npos);
  EXPECT_NE(errorOf(R"({"width": 17})").find("/render/outline/width"), std::string::npos);
  EXPECT_NE(errorOf(R"({"color": [2, 0, 0]})").find("/render/outline/color/0"), std::string::npos);
  EXPECT_NE(errorOf(R"({"depth_threshold": 0})").find("/render/outline/depth_threshold"), std::string::npos);
  EXPECT_NE(errorOf(R"({"crease_angle": 200})").find("/render/outline/crease_angle"), std::string::npos);
  EXPECT_NE(errorOf(R"({"mode": "sobel"})").find("/render/outline/mode"), std::string::npos);
  EXPECT_NE(errorOf(R"({"colour": [0, 0, 0]})").find("/render/outline"), std::string::npos);
  EXPECT_NE(errorOf(R"({"width": NaN})"), "");
  EXPECT_NE(errorOf(R"(3)").find("/render/outline"), std::string::npos);
}

}  // namespace
