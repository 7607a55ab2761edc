// Light ranges (Light::range) and the raster backend's light culling (render.light_culling):
// the window by hand; the equation with a ranged light by hand, scalar and 8 lanes; tile lists
// worked out by hand for a light over a wall; and the image with culling equal to the image
// without, byte for byte, for 1, 64 and 1024 lights under flat, Gouraud and Phong shading and
// with the rest of the equation (spots, two-sided lighting, GGX, toon, separate specular,
// colour material, blending, shadow maps); the scene format's checks.
#include <glint/error.h>
#include <glint/explain.h>
#include <glint/io.h>
#include <glint/lighting.h>
#include <glint/raster.h>

#include "../../src/shading/lighting_batch.h"
#include "many_lights_scenes.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using namespace glint;
using namespace glint::testing;

TEST(RangeWindow, ValuesByHand) {
  EXPECT_EQ(rangeWindow(0.0f, 2.0f), 1.0f);
  // d/r = 1/2: 1 - 1/16 = 15/16, squared 225/256 (exact in binary).
  EXPECT_EQ(rangeWindow(1.0f, 2.0f), 225.0f / 256.0f);
  // d/r = 3/4: 1 - 81/256 = 175/256, squared.
  EXPECT_FLOAT_EQ(rangeWindow(1.5f, 2.0f), (175.0f / 256.0f) * (175.0f / 256.0f));
  EXPECT_EQ(rangeWindow(2.0f, 2.0f), 0.0f);  // exactly zero at the range
  EXPECT_EQ(rangeWindow(2.0001f, 2.0f), 0.0f);
  EXPECT_EQ(rangeWindow(1e30f, 2.0f), 0.0f);
  // Smooth: it falls monotonically from 1 to 0.
  float last = 1.0f;
  for (int i = 1; i <= 100; ++i) {
    const float w = rangeWindow(0.02f * float(i), 2.0f);
    EXPECT_LE(w, last);
    last = w;
  }
}

// A unit white light one unit in front of a surface facing it: n.L = 1, no specular (shininess
// 0 gives power 1, specular zero here), no ambient: the colour is d_m * window.
TEST(RangeWindow, ScalesEveryTermOfTheLight) {
  LightingState state;
  state.model.ambient = glm::vec4(0.0f);
  EyeLight l;
  l.directional = false;
  l.position = glm::vec3(0.0f, 0.0f, 1.0f);
  l.ambient = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  l.range = 2.0f;
  state.lights.push_back(l);
  Material m;
  m.ambient = glm::vec4(0.2f, 0.2f, 0.2f, 1.0f);
  m.diffuse = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  m.specular = glm::vec4(0.0f);
  m.emission = glm::vec4(0.0f);
  const PreparedMaterial pm = prepareMaterial(state, m);
  const glm::vec3 p(0.0f, 0.0f, -1.0f), n(0.0f, 0.0f, 1.0f);  // one unit from the light
  state.lights[0].position = glm::vec3(0.0f);
  const LitColor c = shade(state, pm, p, n);
  const float w = 225.0f / 256.0f;
  // (a_m a_l + d_m n.L) * window.
  EXPECT_FLOAT_EQ(c.primary.r, w * (0.1f + 0.5f));
  EXPECT_FLOAT_EQ(c.primary.g, w * (0.1f + 0.25f));
  EXPECT_FLOAT_EQ(c.primary.b, w * (0.1f + 1.0f));  // 0.967, under the clamp
  // At and past the range nothing of the light is left, not even its ambient term.
  state.lights[0].range = 1.0f;
  EXPECT_EQ(combine(shade(state, pm, p, n)), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  // GGX: the radiance is windowed the same way (here: nothing at the range).
  Material g = m;
  g.reflection = Reflection::Ggx;
  EXPECT_EQ(combine(shade(state, prepareMaterial(state, g), p, n)), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  state.lights[0].range = 0.0f;  // unbounded: the plain equation
  const LitColor plain = shade(state, pm, p, n);
  EXPECT_FLOAT_EQ(plain.primary.r, 0.6f);
}

// The 8 lanes agree with the scalar equation across the window, and a LightSet that leaves out
// only lights whose window is zero gives the same bits as every light, in lanes and in scalar.
TEST(RangeWindow, LanesAndSubsetsAgreeWithTheScalarEquation) {
  LightingState state;
  for (int i = 0; i < 6; ++i) {
    EyeLight l;
    l.directional = false;
    l.position = glm::vec3(0.3f * float(i) - 0.8f, 0.2f, 0.9f - 0.1f * float(i));
    l.range = 0.4f + 0.25f * float(i);
    l.attenuated = i % 2 == 1;
    l.attenuation = glm::vec3(1.0f, 0.3f, 0.1f);
    l.spot = i == 4;
    l.spotDirection = glm::normalize(glm::vec3(0.1f, -0.2f, -1.0f));
    l.cosCutoff = 0.5f;
    l.spotExponent = 3.0f;
    state.lights.push_back(l);
  }
  for (int i = 0; i < 2; ++i) {  // two that reach no lane
    EyeLight l;
    l.directional = false;
    l.position = glm::vec3(float(i), 0.0f, 5.0f);
    l.range = 1.0f;
    state.lights.push_back(l);
  }
  Material m;
  m.specular = glm::vec4(0.6f, 0.6f, 0.6f, 1.0f);
  m.shininess = 12.0f;
  for (Reflection r : {Reflection::BlinnPhong, Reflection::Phong, Reflection::Ggx}) {
    m.reflection = r;
    const PreparedMaterial pm = prepareMaterial(state, m);
    SurfaceBatch in;
    for (int j = 0; j < kBatch; ++j) {
      in.px[j] = -0.9f + 0.25f * float(j), in.py[j] = 0.1f * float(j % 3), in.pz[j] = -0.05f * float(j);
      const glm::vec3 n = glm::normalize(glm::vec3(0.1f * float(j) - 0.3f, 0.2f, 1.0f));
      in.nx[j] = n.x, in.ny[j] = n.y, in.nz[j] = n.z;
    }
    ColorBatch all, subset;
    shadeBatch(state, pm, in, all);
    // The batch with only the lights that reach some lane (the last two reach none).
    std::vector<std::uint32_t> reachBatch;
    for (std::uint32_t i = 0; i < state.lights.size(); ++i)
      for (int j = 0; j < kBatch; ++j)
        if (glm::length(state.lights[i].position - glm::vec3(in.px[j], in.py[j], in.pz[j])) < state.lights[i].range) {
          reachBatch.push_back(i);
          break;
        }
    EXPECT_LT(reachBatch.size(), state.lights.size());
    shadeBatch(state, pm, in, subset, nullptr, LightSet::only(reachBatch));
    for (int j = 0; j < kBatch; ++j) {
      EXPECT_EQ(subset.r[j], all.r[j]) << j;
      EXPECT_EQ(subset.g[j], all.g[j]) << j;
      EXPECT_EQ(subset.b[j], all.b[j]) << j;
    }
    for (int j = 0; j < kBatch; ++j) {
      const glm::vec3 p(in.px[j], in.py[j], in.pz[j]), n(in.nx[j], in.ny[j], in.nz[j]);
      const glm::vec4 c = combine(shade(state, pm, p, n));
      // The lanes' pow is a polynomial (lighting_batch.h: relative error below 1e-6).
      EXPECT_NEAR(all.r[j], c.r, 4e-6f) << j;
      EXPECT_NEAR(all.g[j], c.g, 4e-6f) << j;
      EXPECT_NEAR(all.b[j], c.b, 4e-6f) << j;
      // Per lane, the lights that reach it.
      std::vector<std::uint32_t> reach;
      for (std::uint32_t i = 0; i < state.lights.size(); ++i)
        if (glm::length(state.lights[i].position - p) < state.lights[i].range) reach.push_back(i);
      EXPECT_LT(reach.size(), state.lights.size()) << "every light reaches lane " << j << ": the subset tests nothing";
      const glm::vec4 culled = combine(shade(state, pm, p, n, {}, LightSet::only(reach)));
      EXPECT_EQ(culled, c) << j;
    }
  }
}

// A light that reaches no point of the batch leaves the batch's colours as they are.
TEST(RangeWindow, AnEmptySetLeavesTheSceneColour) {
  LightingState state;
  EyeLight l;
  l.directional = false;
  l.range = 0.5f;
  l.position = glm::vec3(0.0f, 0.0f, 5.0f);
  state.lights.push_back(l);
  Material m;
  const PreparedMaterial pm = prepareMaterial(state, m);
  const glm::vec3 p(0.0f), n(0.0f, 0.0f, 1.0f);
  const std::vector<std::uint32_t> none;
  EXPECT_EQ(combine(shade(state, pm, p, n, {}, LightSet::only(none))), combine(shade(state, pm, p, n)));
  EXPECT_EQ(glm::vec3(combine(shade(state, pm, p, n))), glm::clamp(pm.sceneColor, 0.0f, 1.0f));
}

struct Culled {
  Image culled, plain;
  std::vector<std::uint32_t> counts;
};
Culled renderBoth(const std::string& json, int threads = 2) {
  Scene s = parseScene(json, "many.json", ".");
  EXPECT_TRUE(s.render.lightCulling);
  RasterOptions o;
  o.threads = threads;
  Culled c;
  RasterRenderer culled(s, o);
  c.culled = Image(s.image.width, s.image.height);
  culled.render(c.culled);
  c.counts = culled.lightListCounts();
  s.render.lightCulling = false;
  RasterRenderer plain(s, o);
  c.plain = Image(s.image.width, s.image.height);
  plain.render(c.plain);
  EXPECT_TRUE(plain.lightListCounts().empty());
  return c;
}

int differingPixels(const Image& a, const Image& b) {
  int n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int k = 0; k < 4; ++k)
        if (a.pixel(x, y)[k] != b.pixel(x, y)[k]) {
          ++n;
          break;
        }
  return n;
}

// The image with culling is the image without, byte for byte; at 1024 lights no tile's list
// holds more than a small share of them (the culling did cut).
TEST(LightCulling, SameBytesForOne64And1024LightsInEveryShading) {
  for (int n : {1, 64, 1024})
    for (const char* shading : {"flat", "gouraud", "phong"}) {
      const Culled c = renderBoth(manyLights(n, shading));
      EXPECT_EQ(differingPixels(c.culled, c.plain), 0) << n << " lights, " << shading;
      ASSERT_EQ(c.counts.size(), 16u * 12u);
      std::uint32_t most = 0;
      for (std::uint32_t k : c.counts) most = std::max(most, k);
      EXPECT_GE(most, 1u);  // the directional light is in every list
      // At 1024 lights the cells list under an eighth of them on average and none more than
      // 40% (measured: 13,445 over 192 cells, 70 on average, at most 283, where a cell at the
      // top of a sphere also sees the floor far behind it, so its depth bounds hold many).
      if (n == 1024) {
        std::uint32_t total = 0;
        for (std::uint32_t k : c.counts) total += k;
        EXPECT_LT(total, 192u * 1024u / 8u) << shading;
        EXPECT_LT(most, 1024u * 2u / 5u) << shading;
      }
    }
}

TEST(LightCulling, SameBytesWithTheRestOfTheEquation) {
  const std::string ggx = R"({"reflection": "ggx", "pbr": {"base_color": [0.8, 0.6, 0.4, 1], "metallic": 0.3, "roughness": 0.4}})";
  const std::string toon = R"({"reflection": "toon", "diffuse": [0.7, 0.5, 0.3, 1], "specular": [1, 1, 1, 1], "shininess": 30})";
  std::string twoSided = manyLights(64, "phong");
  const std::string model = R"("light_model": {"ambient": [0.05, 0.05, 0.05]})";
  twoSided.replace(twoSided.find(model), model.size(),
                   R"("light_model": {"ambient": [0.05, 0.05, 0.05], "two_side": true, "local_viewer": true, "color_control": "separate_specular"})");
  std::string shadowed = manyLights(64, "phong", R"(, "shadows": "map", "shadow_map": {"resolution": 256})");
  for (std::size_t at = shadowed.find("\"spot_cutoff\""); at != std::string::npos; at = shadowed.find("\"spot_cutoff\"", at + 40))
    shadowed.insert(at, "\"shadow\": true, ");  // the spot lights cast shadows
  struct Case {
    const char* name;
    std::string json;
  };
  const std::vector<Case> cases = {
      {"two-sided, separate specular, local viewer (Phong)", twoSided},
      {"GGX (Phong)", manyLights(64, "phong", "", false, ggx)},
      {"toon (Phong)", manyLights(64, "phong", "", false, toon)},
      {"GGX (Gouraud)", manyLights(64, "gouraud", "", false, ggx)},
      {"blended sphere (Phong)", manyLights(64, "phong", "", true)},
      {"blended sphere (Gouraud)", manyLights(64, "gouraud", "", true)},
      {"shadow maps (Phong)", shadowed},
      {"shadow maps (Gouraud)", [&] {
         std::string g = shadowed;
         g.replace(g.find("\"phong\""), 7, "\"gouraud\"");
         return g;
       }()},
  };
  for (const Case& c : cases) {
    const Culled r = renderBoth(c.json);
    EXPECT_EQ(differingPixels(r.culled, r.plain), 0) << c.name;
  }
}

TEST(LightCulling, SameBytesForAnyThreadCount) {
  const std::string json = manyLights(256, "phong");
  const Culled one = renderBoth(json, 1), three = renderBoth(json, 3);
  EXPECT_EQ(differingPixels(one.culled, three.culled), 0);
  EXPECT_EQ(one.counts, three.counts);
}

// An eye-frame light 1.5 in front of the eye, range 0.6, before a wall at z = -2 that fills a
// 90-degree view of 256 x 256: the sphere meets the wall in a circle of radius sqrt(0.36 - 0.25)
// = 0.33 about the centre, 21 pixels (the wall's half-width 2 is 128 pixels). A 16-pixel cell
// (i, j) shows the wall patch x in [(i/8 - 1) 2, ((i + 1)/8 - 1) 2] (y likewise), and it lists the
// light exactly when the patch comes within 0.6 of it: sqrt(dx^2 + dy^2 + 0.5^2) < 0.6, with dx,
// dy the distances from 0 to the patch's intervals (no cell is within 2e-3 of the boundary, so
// the conservative margins cannot tip one). The pixels it does not reach are black.
TEST(LightCulling, CellListsByHandForALightBeforeAWall) {
  const std::string json = R"({"image": {"width": 256, "height": 256},
    "camera": {"eye": [0, 0, 0], "center": [0, 0, -1], "fovy": 90},
    "render": {"shading": "phong"},
    "light_model": {"ambient": [0, 0, 0]},
    "lights": [{"position": [0, 0, -1.5, 1], "range": 0.6}],
    "objects": [{"name": "wall", "shape": {"type": "plane", "size": [8, 8], "segments": 2}, "transform": [{"translate": [0, 0, -2]}]}]})";
  const Culled c = renderBoth(json);
  ASSERT_EQ(c.counts.size(), 256u);
  auto gap = [](int i) {  // distance from 0 to the cell's interval of the wall
    const double lo = (i / 8.0 - 1.0) * 2.0, hi = ((i + 1) / 8.0 - 1.0) * 2.0;
    return lo > 0.0 ? lo : hi < 0.0 ? -hi : 0.0;
  };
  int listed = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      const double d = std::sqrt(gap(i) * gap(i) + gap(j) * gap(j) + 0.25);
      ASSERT_GT(std::fabs(d - 0.6), 2e-3) << i << ", " << j;
      EXPECT_EQ(c.counts[std::size_t(j * 16 + i)], d < 0.6 ? 1u : 0u) << i << ", " << j << ": " << d;
      listed += d < 0.6 ? 1 : 0;
    }
  EXPECT_EQ(listed, 12);  // the central 2 x 2 and the 8 cells beside them, not the 4 diagonal ones
  EXPECT_EQ(differingPixels(c.culled, c.plain), 0);
  // Lit inside the circle (radius 21 px about the centre), black outside it.
  int lit = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const double dx = x + 0.5 - 128.0, dy = y + 0.5 - 128.0, r = std::sqrt(dx * dx + dy * dy);
      const bool any = c.culled.pixel(x, y)[0] > 0;
      lit += any ? 1 : 0;
      if (r > 22.0) {
        EXPECT_FALSE(any) << x << ", " << y;
      }
      if (r < 19.0) {
        EXPECT_TRUE(any) << x << ", " << y;
      }
    }
  EXPECT_GT(lit, 1000);
}

// The same wall with the light's range 1e-4 over its distance to the wall: the sphere reaches
// the wall at the centre pixel's corner (a circle of radius 0.01, under a pixel), where the
// four central cells meet. All four must list it; a test that shrinks the sphere by 1% of its
// radius lists it in none (checked by hand; the depth bounds widened for rounding hold 3e-4).
TEST(LightCulling, ALightThatJustReachesTheWallIsListed) {
  const std::string json = R"({"image": {"width": 256, "height": 256},
    "camera": {"eye": [0, 0, 0], "center": [0, 0, -1], "fovy": 90},
    "render": {"shading": "phong"},
    "lights": [{"position": [0, 0, -1.5, 1], "range": 0.5001}],
    "objects": [{"name": "wall", "shape": {"type": "plane", "size": [8, 8], "segments": 2}, "transform": [{"translate": [0, 0, -2]}]}]})";
  const Culled c = renderBoth(json);
  ASSERT_EQ(c.counts.size(), 256u);
  for (int j : {7, 8})
    for (int i : {7, 8}) EXPECT_EQ(c.counts[std::size_t(j * 16 + i)], 1u) << i << ", " << j;
  EXPECT_EQ(differingPixels(c.culled, c.plain), 0);
}

// glint explain at the wall's centre: light 0 (about 0.502 from the fragment, within its range)
// shows its range and window, the light whose range ends 0.3 short of the wall is summed up as out
// of range, and the pixel is the frame's.
TEST(LightRange, ExplainShowsTheWindowAndSumsUpTheLightsOutOfRange) {
  const std::string json = R"({"image": {"width": 64, "height": 64},
    "camera": {"eye": [0, 0, 0], "center": [0, 0, -1], "fovy": 90},
    "render": {"shading": "phong"},
    "lights": [{"position": [0, 0, -1.5, 1], "range": 0.6}, {"position": [1, 1, -1.5, 1], "range": 0.3},
               {"position": [0.1, 0, -1.7, 1], "range": 2, "attenuation": [1, 0.5, 0]}],
    "objects": [{"name": "wall", "shape": {"type": "plane", "size": [8, 8], "segments": 2}, "transform": [{"translate": [0, 0, -2]}]}]})";
  const Scene s = parseScene(json, "wall.json", ".");
  const PixelExplanation e = explainPixel(s, 32, 32);
  const std::string text = explanationText(s, e);
  // The fragment at pixel (32, 32) is at (1/32, -1/32, -2): d = sqrt(2/1024 + 1/4).
  const double d = std::sqrt(2.0 / 1024.0 + 0.25), x = d / 0.6, w = (1 - x * x * x * x) * (1 - x * x * x * x);
  char expect[96];
  std::snprintf(expect, sizeof expect, "light 0 (point, d %.4f, range 0.6000, window %.4f)", d, w);
  EXPECT_NE(text.find(expect), std::string::npos) << text;
  EXPECT_NE(text.find("1 light out of range (d >= range, window 0): add nothing"), std::string::npos) << text;
  EXPECT_EQ(text.find("light 1 ("), std::string::npos) << text;
  const std::string j = explanationJson(s, e);
  EXPECT_NE(j.find("\"window\""), std::string::npos);
  EXPECT_NE(j.find("\"range\""), std::string::npos);
  Image frame = rasterize(s);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(e.rgba8[std::size_t(k)], frame.pixel(32, 32)[k]) << k;
}

// The light-count view of the wall (12 cells list the light: white; the rest none: black) and
// `glint render --term light_count`, which writes the same bytes and prints the most and mean.
TEST(LightCulling, LightCountViewByHand) {
  const std::string json = R"({"image": {"width": 256, "height": 256},
    "camera": {"eye": [0, 0, 0], "center": [0, 0, -1], "fovy": 90},
    "render": {"shading": "gouraud"},
    "lights": [{"position": [0, 0, -1.5, 1], "range": 0.6}],
    "objects": [{"name": "wall", "shape": {"type": "plane", "size": [8, 8], "segments": 2}, "transform": [{"translate": [0, 0, -2]}]}]})";
  const LightCountView v = lightCountImage(parseScene(json, "wall.json", "."));
  EXPECT_EQ(v.most, 1u);
  EXPECT_DOUBLE_EQ(v.mean, 12.0 / 256.0);
  auto at = [&](int x, int y) { return glm::ivec3(v.image.pixel(x, y)[0], v.image.pixel(x, y)[1], v.image.pixel(x, y)[2]); };
  EXPECT_EQ(at(128, 128), glm::ivec3(255));  // cell (8, 8)
  EXPECT_EQ(at(100, 120), glm::ivec3(255));  // cell (6, 7), beside the centre
  EXPECT_EQ(at(100, 100), glm::ivec3(0));    // cell (6, 6), diagonal: its patch is 0.61 away
  EXPECT_EQ(at(5, 5), glm::ivec3(0));

  const std::filesystem::path dir = freshDir();
  {
    std::ofstream f(dir / "wall.json");
    f << json;
  }
  const CommandResult r = runShell(std::string(GLINT_BINARY) + " render -q " + shellQuote((dir / "wall.json").string()) +
                                       " --term light_count -o " + shellQuote((dir / "n.png").string()),
                                   dir / "o", dir / "e");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(readPng(dir / "n.png").rgba, v.image.rgba);
  EXPECT_NE(r.out.find("light_count: 1 lights at most in a 16-pixel cell (white), 0.0 on average"), std::string::npos) << r.out;
}

TEST(LightRange, SceneFormat) {
  const std::string head = R"({"objects": [], "lights": [)";
  auto with = [&](const std::string& light) { return head + light + "]}"; };
  EXPECT_EQ(parseScene(with(R"({"position": [0, 0, 1, 1], "range": 2.5})"), "s.json", ".").lights[0].range, 2.5f);
  EXPECT_EQ(parseScene(with(R"({"position": [0, 0, 1, 1]})"), "s.json", ".").lights[0].range, 0.0f);
  auto error = [&](const std::string& json) {
    try {
      parseScene(json, "s.json", ".");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(with(R"({"position": [0, 0, 1, 1], "range": 0})")).find("s.json: /lights/0/range"), std::string::npos);
  EXPECT_NE(error(with(R"({"position": [0, 0, 1, 1], "range": -1})")).find("/lights/0/range"), std::string::npos);
  EXPECT_NE(error(with(R"({"position": [0, 0, 1, 1], "range": "far"})")).find("/lights/0/range"), std::string::npos);
  const std::string directional = error(with(R"({"position": [0, 0, 1, 0], "range": 3})"));
  EXPECT_NE(directional.find("/lights/0/range"), std::string::npos) << directional;
  EXPECT_NE(directional.find("directional"), std::string::npos) << directional;
  EXPECT_FALSE(parseScene(R"({"objects": [], "render": {"light_culling": false}})", "s.json", ".").render.lightCulling);
  EXPECT_NE(error(R"({"objects": [], "render": {"light_culling": 1}})").find("/render/light_culling"), std::string::npos);
  EXPECT_EQ(parseScene(R"({"objects": [], "render": {"gl": {"lighting": "deferred"}}})", "s.json", ".").render.gl.lighting,
            GlLighting::Deferred);
  EXPECT_NE(error(R"({"objects": [], "render": {"gl": {"lighting": "tiled"}}})").find("/render/gl/lighting"), std::string::npos);
}

}  // namespace
