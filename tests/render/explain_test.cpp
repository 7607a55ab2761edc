// glint explain (include/glint/explain.h): the pixel it reports is the rendered pixel, and its terms
// add up to the colour the pipeline computed, on every scene in scenes/ in every shading; the
// terms themselves against values computed by hand; the command line's text, JSON and errors.
#include "test_util.h"

#include <glint/error.h>
#include <glint/explain.h>
#include <glint/io.h>
#include <glint/raster.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;
using namespace glint;
using namespace glint::testing;

namespace {

std::array<std::uint8_t, 4> pixelOf(const Image& image, int x, int y) {
  const std::uint8_t* p = image.pixel(x, y);
  return {p[0], p[1], p[2], p[3]};
}

// The colour a vertex stage stores for a lit vertex: the clamped primary, and the clamped
// secondary apart when texturing comes between, else added (unclamped; the fragment clamps).
glm::vec4 storedColor(const LightingExplanation& e, bool split) {
  if (split) return e.clamped.primary;
  return glm::vec4(glm::vec3(e.clamped.primary) + glm::vec3(e.clamped.secondary), e.clamped.primary.a);
}

// The explanation's terms against the values the pipeline recorded (FragmentProbe).
void expectTermsMatch(const FragmentExplanation& f, const std::string& where) {
  const FragmentProbe& p = f.probe;
  if (!f.lit) return;
  if (f.shading == Shading::Phong) {
    ASSERT_TRUE(f.fragment) << where;
    // The per-fragment path computes x^y by polynomials (lighting_batch.h: relative error under
    // 1e-6); the terms use std::exp2/log2, so the two agree to a few units in the 6th digit.
    const glm::vec4 expected = p.splitSpecular ? f.fragment->clamped.primary : f.fragment->color;
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(expected[k], p.lit[k], 2e-5f) << where << " channel " << k;
    if (p.splitSpecular)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.fragment->clamped.secondary[k], p.litSecondary[k], 2e-5f) << where;
    return;
  }
  // Flat and Gouraud: the vertex stage lights 8 vertices at a time with the same polynomials for
  // x^y as the per-fragment path; the terms use std::exp2/log2: a few units in the 6th digit.
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(f.vertices[std::size_t(k)]) << where;
    const FragmentProbe::Vertex& v = p.vertices[std::size_t(k)];
    const glm::vec4 stored = storedColor(*f.vertices[std::size_t(k)], p.splitSpecular);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(stored[c], v.color[c], 2e-5f) << where << " vertex " << k << " channel " << c;
    if (p.splitSpecular)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.vertices[std::size_t(k)]->clamped.secondary[c], v.secondary[c], 2e-5f) << where;
  }
  if (f.shading == Shading::Flat) {
    EXPECT_EQ(p.lit, p.vertices[std::size_t(p.provoking)].color) << where;
  } else if (p.kind == FragmentProbe::kFill) {
    // The weights (solved in double from the clip coordinates) against the rasterizer's float planes.
    const glm::vec4 sum = p.weights.x * p.vertices[0].color + p.weights.y * p.vertices[1].color + p.weights.z * p.vertices[2].color;
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(sum[c], p.lit[c], 2e-3f) << where << " channel " << c;
    EXPECT_NEAR(p.weights.x + p.weights.y + p.weights.z, 1.0f, 1e-5f) << where;
  }
}

Scene smaller(Scene s) {
  const int w = std::max(16, s.image.width / 4), h = std::max(16, s.image.height / 4);
  const bool keepsAspect = std::abs(double(w) / h - double(s.image.width) / s.image.height) < 0.05;
  if (keepsAspect) {
    s.image.width = w;
    s.image.height = h;
    if (s.camera.fit) fitSceneCamera(s);
  }
  return s;
}

}  // namespace

// Every scene, every shading: at the centre, at covered pixels spread over the image and at a
// background pixel, the reported pixel equals the frame rendered apart, the pixel rebuilt from the
// fragments' colours equals it too, and the terms add up to the lighting stage's colour.
TEST(Explain, EveryScenePixelIsTheRenderedPixel) {
  const std::vector<fs::path> files = glint::testing::sceneFiles(fs::path(GLINT_SOURCE_DIR) / "scenes");
  ASSERT_GE(files.size(), 20u);
  int checked = 0, blendedSeen = 0, texturedSeen = 0, mappedSeen = 0;
  for (const fs::path& file : files) {
    const Scene base = smaller(loadScene(file));
    for (Shading shading : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      Scene s = base;
      s.render.shading = shading;
      for (Object& o : s.objects) o.shading.reset();
      const Image frame = rasterize(s);
      std::vector<std::uint32_t> items;
      RasterRenderer(s).renderItems(items);
      std::vector<std::pair<int, int>> pixels{{s.image.width / 2, s.image.height / 2}};
      std::vector<std::size_t> covered;
      for (std::size_t i = 0; i < items.size(); ++i)
        if (items[i] != RasterRenderer::kNoItem) covered.push_back(i);
      for (int k = 1; k <= 6 && !covered.empty(); ++k) {
        const std::size_t i = covered[(covered.size() * std::size_t(k)) / 7];
        pixels.push_back({int(i % std::size_t(s.image.width)), int(i / std::size_t(s.image.width))});
      }
      if (const auto bg = std::find(items.begin(), items.end(), RasterRenderer::kNoItem); bg != items.end()) {
        const std::size_t i = std::size_t(bg - items.begin());
        pixels.push_back({int(i % std::size_t(s.image.width)), int(i / std::size_t(s.image.width))});
      }
      PixelExplainer explainer(s);
      for (auto [x, y] : pixels) {
        const std::string where = file.filename().string() + " " + nameOf(shading) + " (" + std::to_string(x) + ", " +
                                  std::to_string(y) + ")";
        const PixelExplanation e = explainer.explain(x, y);
        EXPECT_EQ(e.rgba8, pixelOf(frame, x, y)) << where;
        EXPECT_EQ(e.fromFragments, pixelOf(frame, x, y)) << where;
        const std::uint32_t item = items[std::size_t(y) * std::size_t(s.image.width) + std::size_t(x)];
        if (item != RasterRenderer::kNoItem && e.blended.empty()) {
          ASSERT_TRUE(e.surface) << where;
          EXPECT_EQ(e.surface->probe.item, item) << where;
        }
        if (e.surface) {
          expectTermsMatch(*e.surface, where);
          texturedSeen += e.surface->probe.textured;
          mappedSeen += e.surface->probe.mapped;
        }
        for (const FragmentExplanation& f : e.blended) expectTermsMatch(f, where + " blended");
        blendedSeen += !e.blended.empty();
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 400);
  // The scenes exercise each stage the explanation reports.
  EXPECT_GT(blendedSeen, 0);
  EXPECT_GT(texturedSeen, 0);
  EXPECT_GT(mappedSeen, 0);
}

// Phong lanes are filled from successive runs of pixels (small triangles, several materials, the
// cells of light culling, colour material, shadow maps): every pixel of the frame, not only a
// sample, equals the pixel rebuilt from its fragments, each lit alone as explain lights it.
TEST(Explain, EveryPhongPixelIsItsFragmentLitAlone) {
  int checked = 0;
  for (const char* file : {"teapots.json", "color_material.json", "shadows.json", "many_lights.json", "two_sided.json", "materials.json"}) {
    Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / file);
    const int w = 40, h = std::max(8, int(std::lround(40.0 * s.image.height / s.image.width)));
    s.image.width = w, s.image.height = h;
    if (s.camera.fit) fitSceneCamera(s);
    s.render.shading = Shading::Phong;
    for (Object& o : s.objects) o.shading.reset();
    const Image frame = rasterize(s);
    PixelExplainer explainer(s);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const PixelExplanation e = explainer.explain(x, y);
        ASSERT_EQ(e.fromFragments, pixelOf(frame, x, y)) << file << " (" << x << ", " << y << ")";
        checked += e.surface.has_value();
      }
  }
  EXPECT_GT(checked, 2000);
}

namespace {

// A 2 x 2 quad facing the eye at z = -3 (world = eye: the camera at the origin looking down -z),
// filling the middle of a 64 x 64 image; one light given by `light` (JSON).
Scene quadScene(const std::string& light, const std::string& shading, const std::string& extra = "") {
  const std::string json = R"({
    "image": {"width": 64, "height": 64},
    "camera": {"eye": [0, 0, 0], "center": [0, 0, -1], "up": [0, 1, 0], "fovy": 60},
    "render": {"shading": ")" + shading + R"("},
    "light_model": {"ambient": [0.1, 0.2, 0.3]},
    "materials": {"m": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.6, 0.4, 0.2], "specular": [0.5, 0.5, 0.5],
                        "emission": [0.05, 0, 0], "shininess": 8}},
    "lights": [)" + light + R"(],
    "objects": [{"name": "quad", "material": "m", "shape": {"type": "plane", "size": [2, 2]},
                 "transform": [{"translate": [0, 0, -3]}]}])" + extra + R"(
  })";
  return parseScene(json, "quad.json", fs::path(GLINT_SOURCE_DIR));
}

}  // namespace

// Hand-computed terms at the centre pixel (P = (0, 0, -3) up to the pixel's half-pixel offset, so
// the values are taken at the reported P): a directional light at 60 degrees from the normal.
// n = (0, 0, 1); L = (sin 60, 0, cos 60); infinite viewer: h = normalize(L + (0, 0, 1)).
TEST(Explain, DirectionalLightTermsByHand) {
  const Scene s = quadScene(R"({"position": [0.8660254, 0, 0.5, 0], "ambient": [0.2, 0.2, 0.2], "diffuse": [1, 1, 1], "specular": [1, 1, 1]})",
                            "phong");
  const PixelExplanation e = explainPixel(s, 32, 32);
  ASSERT_TRUE(e.surface && e.surface->fragment);
  const LightingExplanation& l = *e.surface->fragment;
  EXPECT_NEAR(l.nEye.z, 1.0f, 1e-6f);
  ASSERT_EQ(l.lights.size(), 1u);
  const LightTerm& t = l.lights[0];
  EXPECT_FLOAT_EQ(t.attenuation, 1.0f);
  EXPECT_FLOAT_EQ(t.spot, 1.0f);
  EXPECT_NEAR(t.nDotL, 0.5f, 1e-6f);
  // h = normalize(sin 60, 0, 1 + cos 60): n.h = 1.5 / sqrt(0.75 + 2.25) = cos 30.
  const double nh = 1.5 / std::sqrt(3.0);
  EXPECT_NEAR(t.specularBase, nh, 1e-6);
  EXPECT_NEAR(t.specularPower, std::pow(nh, 8.0), 1e-6);
  for (int c = 0; c < 3; ++c) {
    const double d = std::array{0.6, 0.4, 0.2}[std::size_t(c)];
    EXPECT_NEAR(t.ambient[c], 0.5 * 0.2, 1e-6);
    EXPECT_NEAR(t.diffuse[c], 0.5 * d, 1e-6);
    EXPECT_NEAR(t.specular[c], std::pow(nh, 8.0) * 0.5, 1e-6);
  }
  EXPECT_NEAR(l.emission.r, 0.05f, 1e-7f);
  // a_m a_cs = 0.5 (0.1, 0.2, 0.3).
  EXPECT_NEAR(l.sceneAmbient.r, 0.05f, 1e-6f);
  EXPECT_NEAR(l.sceneAmbient.g, 0.10f, 1e-6f);
  EXPECT_NEAR(l.sceneAmbient.b, 0.15f, 1e-6f);
  // The sum: e + a a_cs + a a_l + (n.L) d + (n.h)^8 s, and its 8-bit value.
  const double spec = std::pow(nh, 8.0) * 0.5;
  const double sum[3] = {0.05 + 0.05 + 0.1 + 0.3 + spec, 0.10 + 0.1 + 0.2 + spec, 0.15 + 0.1 + 0.1 + spec};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(l.sum.primary[c], sum[c], 1e-6);
    EXPECT_EQ(int(e.rgba8[std::size_t(c)]), int(std::lround(std::min(sum[c], 1.0) * 255.0))) << c;
  }
}

// A point light with attenuation at a known distance and a spot light whose cone misses the pixel.
TEST(Explain, AttenuationAndSpotConeByHand) {
  const Scene s = quadScene(R"({"position": [0, 0, 1, 1], "attenuation": [1, 0.5, 0.25], "diffuse": [1, 1, 1], "specular": [0, 0, 0]},
       {"position": [0, 0, 0, 1], "spot_direction": [0, 1, 0], "spot_cutoff": 30, "diffuse": [1, 1, 1]})",
                            "gouraud");
  const PixelExplanation e = explainPixel(s, 32, 32);
  ASSERT_TRUE(e.surface);
  const FragmentProbe& p = e.surface->probe;
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(e.surface->vertices[std::size_t(k)]);
    const LightingExplanation& l = *e.surface->vertices[std::size_t(k)];
    const LightTerm& point = l.lights[0];
    // The vertex's distance from (0, 0, 1) by hand, then att = 1 / (1 + d/2 + d^2/4).
    const glm::dvec3 d = glm::dvec3(0, 0, 1) - glm::dvec3(p.vertices[std::size_t(k)].pEye);
    const double dist = glm::length(d);
    EXPECT_NEAR(point.distance, dist, 1e-5);
    EXPECT_NEAR(point.attenuation, 1.0 / (1.0 + 0.5 * dist + 0.25 * dist * dist), 1e-6);
    EXPECT_NEAR(point.nDotL, d.z / dist, 1e-6);  // n = (0, 0, 1)
    // The spot points up (+y) from the eye; the quad's corners lie below, beside or ahead of it,
    // all more than 30 degrees off its axis.
    EXPECT_FALSE(l.lights[1].inCone);
    EXPECT_EQ(l.lights[1].primary, glm::vec3(0.0f));
  }
  // Gouraud: the weights put the interpolated position on the pixel's ray through its centre.
  const glm::vec3 pe = p.pEye;
  const double tanHalf = std::tan(30.0 * 3.14159265358979323846 / 180.0);
  const double xn = (32.5 / 64.0) * 2.0 - 1.0, yn = 1.0 - (32.5 / 64.0) * 2.0;
  EXPECT_NEAR(pe.x / -pe.z, xn * tanHalf, 1e-5);
  EXPECT_NEAR(pe.y / -pe.z, yn * tanHalf, 1e-5);
  EXPECT_NEAR(pe.z, -3.0f, 1e-5f);
}

// Fog and a background pixel: the stages after lighting.
TEST(Explain, FogAndBackground) {
  const Scene s = quadScene(R"({"position": [0, 0, 1, 0]})", "phong",
                            R"(, "fog": {"mode": "linear", "start": 1, "end": 5, "color": [0, 0, 1]})");
  const PixelExplanation e = explainPixel(s, 32, 32);
  ASSERT_TRUE(e.surface);
  EXPECT_TRUE(e.surface->probe.fogged);
  EXPECT_NEAR(e.surface->probe.fogCoordinate, 3.0f, 1e-4f);
  EXPECT_NEAR(e.surface->probe.fogFactor, (5.0f - 3.0f) / (5.0f - 1.0f), 1e-4f);  // linear: (end - z) / (end - start)
  const PixelExplanation corner = explainPixel(s, 0, 0);
  EXPECT_FALSE(corner.surface);
  EXPECT_EQ(corner.rgba8, (std::array<std::uint8_t, 4>{0, 0, 0, 255}));
}

TEST(Explain, RejectsPixelsOutsideTheImageAndRayBackends) {
  const Scene s = quadScene(R"({"position": [0, 0, 1, 0]})", "phong");
  EXPECT_THROW(explainPixel(s, 64, 0), Error);
  EXPECT_THROW(explainPixel(s, 0, -1), Error);
  try {
    explainPixel(s, 0, 0, Backend::Trace);
    FAIL();
  } catch (const Error& err) {
    EXPECT_NE(err.message().find("--backend trace"), std::string::npos) << err.message();
  }
}

// The command: text names the object and the terms; --json's rgba8 is the PNG's pixel; errors are
// one line with a non-zero exit.
TEST(ExplainCli, JsonPixelEqualsTheRenderedPng) {
  const fs::path dir = freshDir();
  const std::string glint = GLINT_BINARY;
  const std::string scene = (fs::path(GLINT_SOURCE_DIR) / "scenes" / "spotlights.json").string();
  ASSERT_EQ(runShell(glint + " render -q " + shellQuote(scene) + " --width 160 --height 120 -o " + shellQuote((dir / "a.png").string()),
                     dir / "o", dir / "e")
                .code,
            0);
  const Image png = readPng(dir / "a.png");
  for (auto [x, y] : {std::pair{80, 60}, std::pair{20, 100}, std::pair{150, 10}}) {
    const CommandResult r = runShell(glint + " explain " + shellQuote(scene) + " " + std::to_string(x) + " " + std::to_string(y) +
                                         " --width 160 --height 120 --json",
                                     dir / "o", dir / "e");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["rgba8"].size(), 4u);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(j["rgba8"][std::size_t(c)].get<int>(), int(png.pixel(x, y)[c])) << x << "," << y;
  }
  const CommandResult text = runShell(glint + " explain " + shellQuote(scene) + " 80 60 --width 160 --height 120", dir / "o", dir / "e");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("pixel (80, 60)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("light 0"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("encoded:"), std::string::npos) << text.out;

  const CommandResult outside = runShell(glint + " explain " + shellQuote(scene) + " 160 0 --width 160 --height 120", dir / "o", dir / "e");
  EXPECT_EQ(outside.code, 2);
  EXPECT_NE(outside.err.find("X 160 is outside the image (0..159)"), std::string::npos) << outside.err;
  EXPECT_NE(outside.err.find("spotlights.json"), std::string::npos) << outside.err;
  EXPECT_EQ(std::count(outside.err.begin(), outside.err.end(), '\n'), 1);
  const CommandResult missing = runShell(glint + " explain " + shellQuote((dir / "none.json").string()) + " 1 1", dir / "o", dir / "e");
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.err.find("none.json"), std::string::npos) << missing.err;
}

// The teaching views' false colours at the hand-computed quad: n.L = cos 60 = 0.5 along the ramp
// (3 x 0.5 = 1.5: red full, green half), n.h = cos 30, attenuation and spot 1 (white), and the
// background as it is.
TEST(TermImage, FalseColoursByHand) {
  const Scene s = quadScene(R"({"position": [0.8660254, 0, 0.5, 0]})", "gouraud");
  auto at = [&](TermView v, int x, int y) { return pixelOf(termImage(s, v, 0), x, y); };
  EXPECT_EQ(at(TermView::NDotL, 32, 32), (std::array<std::uint8_t, 4>{255, 128, 0, 255}));
  const float nh = float(1.5 / std::sqrt(3.0));
  EXPECT_EQ(at(TermView::NDotH, 32, 32), (std::array<std::uint8_t, 4>{255, 255, toUnorm8(3.0f * nh - 2.0f), 255}));
  EXPECT_EQ(at(TermView::Attenuation, 32, 32), (std::array<std::uint8_t, 4>{255, 255, 255, 255}));
  EXPECT_EQ(at(TermView::Spot, 32, 32), (std::array<std::uint8_t, 4>{255, 255, 255, 255}));
  EXPECT_EQ(at(TermView::NDotL, 0, 0), (std::array<std::uint8_t, 4>{0, 0, 0, 255}));
  // A light from behind the quad: n.L = -0.5 in blue; a spot missing it: dark grey.
  const Scene behind = quadScene(R"({"position": [0.8660254, 0, -0.5, 0]},
      {"position": [0, 0, 0, 1], "spot_direction": [0, 1, 0], "spot_cutoff": 30})", "phong");
  EXPECT_EQ(pixelOf(termImage(behind, TermView::NDotL, 0), 32, 32), (std::array<std::uint8_t, 4>{0, 0, toUnorm8(0.25f + 0.75f * 0.5f), 255}));
  EXPECT_EQ(pixelOf(termImage(behind, TermView::Spot, 1), 32, 32), (std::array<std::uint8_t, 4>{38, 38, 38, 255}));
  EXPECT_THROW(termImage(s, TermView::NDotL, 1), Error);
}

// The false colours are the terms `explain` reports at the same pixels under Phong shading, on
// scenes with spots, attenuation, GGX and material maps.
TEST(TermImage, AgreesWithExplain) {
  for (const char* file : {"spotlights.json", "ggx.json", "material_maps.json", "two_sided.json"}) {
    Scene s = smaller(loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / file));
    s.render.shading = Shading::Phong;
    for (Object& o : s.objects) o.shading.reset();
    PixelExplainer explainer(s);
    for (int light = 0; light < int(s.lights.size()); ++light) {
      if (!s.lights[std::size_t(light)].enabled) continue;
      int index = 0;
      for (int i = 0; i < light; ++i) index += s.lights[std::size_t(i)].enabled;
      for (TermView view : {TermView::NDotL, TermView::NDotH, TermView::Attenuation, TermView::Spot}) {
        const Image image = termImage(s, view, light);
        int compared = 0;
        for (int y = 1; y < s.image.height; y += s.image.height / 5)
          for (int x = 1; x < s.image.width; x += s.image.width / 5) {
            const PixelExplanation e = explainer.explain(x, y);
            if (!e.surface || !e.surface->fragment || !e.blended.empty()) continue;
            const glm::vec3 c = termColor(view, e.surface->fragment->lights[std::size_t(index)]);
            const std::uint8_t* p = image.pixel(x, y);
            for (int k = 0; k < 3; ++k) EXPECT_EQ(int(p[k]), int(toUnorm8(c[k]))) << file << " light " << light << " (" << x << ", " << y << ")";
            ++compared;
          }
        EXPECT_GT(compared, 3) << file;
      }
    }
  }
}

TEST(ExplainCli, TermWritesTheFalseColourImage) {
  const fs::path dir = freshDir();
  const std::string glint = GLINT_BINARY;
  const std::string scene = (fs::path(GLINT_SOURCE_DIR) / "scenes" / "spotlights.json").string();
  const CommandResult r = runShell(glint + " render -q " + shellQuote(scene) + " --width 80 --height 60 --term n_dot_l --term-light 1 -o " +
                                       shellQuote((dir / "t.png").string()),
                                   dir / "o", dir / "e");
  ASSERT_EQ(r.code, 0) << r.err;
  Scene s = loadScene(scene);
  s.image.width = 80;
  s.image.height = 60;
  EXPECT_EQ(readPng(dir / "t.png").rgba, termImage(s, TermView::NDotL, 1).rgba);
  const CommandResult exr = runShell(glint + " render -q " + shellQuote(scene) + " --term spot -o " + shellQuote((dir / "t.exr").string()),
                                     dir / "o", dir / "e");
  EXPECT_EQ(exr.code, 2);
  EXPECT_NE(exr.err.find("--term"), std::string::npos) << exr.err;
  EXPECT_FALSE(fs::exists(dir / "t.exr"));
  const CommandResult light = runShell(glint + " render -q " + shellQuote(scene) + " --term spot --term-light 7 -o " +
                                           shellQuote((dir / "u.png").string()),
                                       dir / "o", dir / "e");
  EXPECT_EQ(light.code, 2);
  EXPECT_NE(light.err.find("light 7 does not exist"), std::string::npos) << light.err;
  EXPECT_FALSE(fs::exists(dir / "u.png"));
}
