// Shadow maps (render.shadows "map") in the raster backend against Embree's shadow rays (the
// Whitted tracer's hard shadows) on the same triangles: the pixels each darkens agree but for a
// sliver along the shadow edges, for a spot, a point (cube map) and a directional light; no stray
// dark pixel on lit surfaces (acne) on a floor and on a self-shadowing torus with the default bias;
// PCF's fractions; explain's report; thread-count independence; the scene format's checks.
#include <glint/error.h>
#include <glint/explain.h>
#include <glint/io.h>
#include <glint/raster.h>
#include <glint/trace.h>

#include "../test_util.h"
#include "raster/shadow_maps.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace glint;

// A floor, a sphere over it and a torus standing on it, lit by one light (`light`, JSON) that
// casts shadows; Phong shading, 2048^2 hard (1 x 1) maps.
Scene shadowScene(const std::string& light, int pcf = 1) {
  const std::string json = R"({
    "image": {"width": 240, "height": 180, "background": [0, 0, 0]},
    "camera": {"eye": [0, 4, 6], "center": [0, 0.3, 0], "fovy": 45},
    "render": {"shading": "phong", "shadows": "map", "shadow_map": {"pcf": )" + std::to_string(pcf) + R"(}},
    "light_model": {"ambient": [0.05, 0.05, 0.05]},
    "lights": [)" + light + R"(],
    "materials": {"grey": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.7, 0.7, 0.7], "specular": [0.3, 0.3, 0.3], "shininess": 20}},
    "objects": [
      {"name": "floor", "material": "grey", "shape": {"type": "plane", "size": [8, 8], "segments": 4}, "transform": [{"rotate": [-90, 1, 0, 0]}]},
      {"name": "ball", "material": "grey", "shape": {"type": "sphere", "center": [-0.8, 1.2, 0], "radius": 0.6, "subdivisions": 4}},
      {"name": "ring", "material": "grey", "shape": {"type": "torus", "major_radius": 0.7, "minor_radius": 0.25, "wraps": 48, "segments": 24},
       "transform": [{"translate": [1.1, 0.95, 0]}, {"rotate": [70, 1, 0, 0]}]}
    ]})";
  Scene s = parseScene(json, "shadows.json", ".");
  for (Object& o : s.objects) o.sphere.reset();  // both backends on the same triangles
  return s;
}

const char* const kSpot = R"({"position": [-2, 5, 2, 1], "frame": "world", "spot_direction": [0.35, -0.9, -0.3], "spot_cutoff": 45,
                              "diffuse": [1, 1, 1], "specular": [1, 1, 1], "shadow": true})";
const char* const kPoint = R"({"position": [0.5, 3.5, 1, 1], "frame": "world", "diffuse": [1, 1, 1], "specular": [1, 1, 1], "shadow": true})";
const char* const kSun = R"({"position": [-1, 2, 1, 0], "frame": "world", "diffuse": [1, 1, 1], "specular": [1, 1, 1], "shadow": true})";

// Per pixel, whether the shadows changed it (any channel by more than `by`/255).
std::vector<bool> darkened(const Image& shadowed, const Image& plain, int by = 2) {
  std::vector<bool> out(std::size_t(plain.width) * std::size_t(plain.height));
  for (int y = 0; y < plain.height; ++y)
    for (int x = 0; x < plain.width; ++x) {
      bool d = false;
      for (int k = 0; k < 3; ++k) d = d || std::abs(int(shadowed.pixel(x, y)[k]) - int(plain.pixel(x, y)[k])) > by;
      out[std::size_t(y) * std::size_t(plain.width) + std::size_t(x)] = d;
    }
  return out;
}

struct MaskDiff {
  int shadowPixels = 0;  // darkened by the shadow rays
  int differ = 0;        // darkened by one and not the other
  int strayDark = 0;     // darkened by the map, farther than 2 pixels from any the rays darken (acne)
  int missed = 0;        // darkened by the rays, farther than 2 pixels from any the map darkens
};

MaskDiff compareShadows(const Scene& s);
void PrintTo(const MaskDiff& d, std::ostream* os) {
  *os << d.shadowPixels << " shadowed, " << d.differ << " differ, " << d.strayDark << " stray, " << d.missed << " missed";
}

MaskDiff compareShadows(const Scene& s) {
  Scene raysOff = s, mapsOff = s;
  raysOff.render.trace.shadows = false;
  mapsOff.render.shadows = Shadows::None;
  TraceRenderer traced(s, glint::testing::withThreads(2)), tracedPlain(raysOff, glint::testing::withThreads(2));
  RasterRenderer mapped(s, glint::testing::withThreads(2)), plain(mapsOff, glint::testing::withThreads(2));
  const Image t = renderImage(traced), tp = renderImage(tracedPlain);
  const std::vector<bool> rays = darkened(t, tp);
  // The shadow terminator: where the light grazes a tessellated surface (n.L < 0.15 with the
  // interpolated normal) the shadow rays hit the surface's own neighbouring facets, a known
  // artefact of ray tracing polygon meshes with smooth normals; the map's bias does not
  // reproduce it, and the map in turn shadows a few of them that the rays (offset from the surface)
  // escape. Those pixels count for neither side: the surfaces held to no acne are those facing
  // the light.
  std::vector<std::optional<LightTerm>> terms;
  plain.renderLightTerms(0, terms);
  std::vector<bool> grazing(terms.size());
  for (std::size_t i = 0; i < terms.size(); ++i) grazing[i] = terms[i] && terms[i]->nDotL < 0.15f;
  const std::vector<bool> map = darkened(renderImage(mapped), renderImage(plain));
  const int w = s.image.width, h = s.image.height;
  auto near = [&](const std::vector<bool>& m, int x, int y) {
    for (int dy = -2; dy <= 2; ++dy)
      for (int dx = -2; dx <= 2; ++dx) {
        const int qx = x + dx, qy = y + dy;
        if (qx >= 0 && qy >= 0 && qx < w && qy < h && m[std::size_t(qy) * std::size_t(w) + std::size_t(qx)]) return true;
      }
    return false;
  };
  MaskDiff d;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
      if (getenv("GLINT_DEBUG_SHADOWS") && ((map[i] && !near(rays, x, y)) || (!grazing[i] && rays[i] && !near(map, x, y))))
        std::printf("%s %d %d: %d vs %d%s\n", map[i] ? "stray" : "missed", x, y, t.pixel(x, y)[0], tp.pixel(x, y)[0], grazing[i] ? " (grazing)" : "");
      if (grazing[i]) continue;
      d.strayDark += map[i] && !near(rays, x, y);
      d.shadowPixels += rays[i];
      d.differ += rays[i] != map[i];
      d.missed += rays[i] && !near(map, x, y);
    }
  std::printf("[ shadows  ] %d pixels shadowed by the rays, %d differ, %d stray dark, %d missed\n", d.shadowPixels, d.differ,
              d.strayDark, d.missed);
  return d;
}

// The light's shadows against the rays': at least `minShadowed` of the pixels shadowed (the
// comparison is not empty), at most 0.5% differing, none stray or missed.
void expectAgreesWithRays(const char* light, int minShadowed) {
  const MaskDiff d = compareShadows(shadowScene(light));
  const int pixels = 240 * 180;
  EXPECT_GT(d.shadowPixels, minShadowed) << "the scene has shadows to compare";
  EXPECT_LE(d.differ, pixels / 200) << "at most 0.5% of the pixels";
  EXPECT_EQ(d.strayDark, 0);
  EXPECT_EQ(d.missed, 0);
}

TEST(ShadowMap, SpotLightAgreesWithShadowRays) { expectAgreesWithRays(kSpot, 240 * 180 / 20); }
TEST(ShadowMap, PointLightCubeMapAgreesWithShadowRays) { expectAgreesWithRays(kPoint, 240 * 180 / 20); }
TEST(ShadowMap, DirectionalLightAgreesWithShadowRays) { expectAgreesWithRays(kSun, 240 * 180 / 40); }

TEST(ShadowMap, NoAcneOnALitFloorOrTorus) {
  // The light straight above: nothing shadows the floor but the two objects, and the torus lying
  // flat shadows only its own inner rim. Every pixel the map darkens must be one the rays darken
  // (or touch one), with the default bias, at a low resolution too.
  for (int resolution : {512, 2048}) {
    Scene s = shadowScene(R"({"position": [0.2, 6, 0.1, 1], "frame": "world", "diffuse": [1, 1, 1], "shadow": true})");
    s.render.shadowMap.resolution = resolution;
    s.objects[2].worldFromObject = glm::mat4(1.0f);  // the torus lying flat at the origin
    s.objects[2].worldFromObject[3] = glm::vec4(1.1f, 0.25f, 0.0f, 1.0f);
    s.objects[2].worldFromObject = s.objects[2].worldFromObject * glm::mat4(glm::mat3(1, 0, 0, 0, 0, 1, 0, -1, 0));
    const MaskDiff d = compareShadows(s);
    EXPECT_EQ(d.strayDark, 0) << resolution;
  }
}

TEST(ShadowMap, WideKernelUnderAnOffAxisSpotHasNoAcne) {
  // scenes/shadows.json's spot points 26 degrees off the floor's normal: the floor's depth along
  // the light's axis changes across the 5 x 5 kernel though n.L is near 1 below the light. The
  // bias follows the axis (sin(n, a) / n.L), so no floor pixel darkens.
  for (int pcf : {1, 5}) {
    Scene s = loadScene(GLINT_SOURCE_DIR "/scenes/shadows.json");
    for (Object& o : s.objects) o.sphere.reset();
    s.render.shadowMap.pcf = pcf;
    const MaskDiff d = compareShadows(s);
    EXPECT_EQ(d.strayDark, 0) << "pcf " << pcf;
    EXPECT_EQ(d.missed, 0) << "pcf " << pcf;
  }
}

TEST(ShadowMap, PcfGivesFractions) {
  // 3 x 3 PCF: the shadow's edge shows intermediate values; the umbra is the 1 x 1 map's shadow.
  Scene hard = shadowScene(kSpot, 1), soft = shadowScene(kSpot, 3);
  const Image a = rasterize(hard), b = rasterize(soft);
  Scene none = hard;
  none.render.shadows = Shadows::None;
  const Image lit = rasterize(none);
  int partial = 0;
  for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
    const int la = a.rgba[i], lb = b.rgba[i], ll = lit.rgba[i];
    if (lb != la && lb != ll) ++partial;
  }
  EXPECT_GT(partial, 50);
}

TEST(ShadowMap, ExplainReportsTheVisibility) {
  const Scene s = shadowScene(kSpot);
  Scene none = s;
  none.render.shadows = Shadows::None;
  const Image shadowed = rasterize(s), lit = rasterize(none);
  // A floor pixel in the ball's shadow: darker with the map; explain says so and its terms sum.
  PixelExplainer explainer(s);
  int checked = 0;
  for (int y = 90; y < 180 && checked < 5; y += 3)
    for (int x = 0; x < 240 && checked < 5; x += 3) {
      if (shadowed.pixel(x, y)[0] + 10 >= lit.pixel(x, y)[0]) continue;
      const PixelExplanation e = explainer.explain(x, y);
      ASSERT_TRUE(e.surface && e.surface->fragment);
      EXPECT_TRUE(e.surface->fragment->shadowed);
      EXPECT_EQ(e.surface->fragment->lights[0].visibility.x, 0.0f) << x << "," << y;
      for (int k = 0; k < 4; ++k) EXPECT_EQ(e.rgba8[std::size_t(k)], shadowed.pixel(x, y)[k]);
      EXPECT_NE(explanationText(s, e).find("shadow map: in shadow"), std::string::npos);
      ++checked;
    }
  EXPECT_EQ(checked, 5);
}

TEST(ShadowMap, GouraudLooksTheMapUpPerVertex) {
  // Flat and Gouraud light the vertices, so the map is read there: the floor's 25 vertices.
  Scene s = shadowScene(kSpot);
  s.render.shading = Shading::Gouraud;
  Scene none = s;
  none.render.shadows = Shadows::None;
  EXPECT_NE(rasterize(s).rgba, rasterize(none).rgba);  // the objects' vertices in their shadows
}

// Lane j's point and normal.
glm::vec3 pointOf(const SurfaceBatch& in, int j) { return {in.px[j], in.py[j], in.pz[j]}; }
glm::vec3 normalOf(const SurfaceBatch& in, int j) { return {in.nx[j], in.ny[j], in.nz[j]}; }

// ShadowMaps::visibilityLanes, the raster's batches' lookups, against the one-point lookup lane by
// lane, bit for bit: a spot, a point light's cube (lanes falling in different faces of one batch)
// and a directional light; 1 x 1, 3 x 3 and 5 x 5 kernels; points on the scene's surfaces and off
// them (in shadow, lit, outside the maps, at a map's side, at the light, behind it), normals
// towards the light and away; every lane count; every instruction set the machine has (the
// count's gathers on AVX-512 and AVX2, in pairs when a batch's kernels lie inside the map).
TEST(ShadowMap, LanesAreTheOnePointLookupLaneByLane) {
  int checked = 0, fractions = 0, outside = 0, edge = 0;
  for (const char* light : {kSpot, kPoint, kSun})
    for (int pcf : {1, 3, 5}) {
      Scene s = shadowScene(light, pcf);
      s.render.shadowMap.resolution = 256;
      const View view = sceneView(s);
      const glm::mat4 eyeFromWorld = view.camera.eyeFromWorld();
      const ShadowMaps maps(s, view, 2);
      const LightingState state = makeLightingState(s, eyeFromWorld);
      ASSERT_EQ(maps.lightCount(), 1u);
      const EyeLight& l = state.lights[0];
      std::mt19937 rng(7u + unsigned(pcf));
      std::uniform_real_distribution<float> u(-1.0f, 1.0f);
      const glm::vec3 lightAt = glm::vec3(glm::inverse(eyeFromWorld) * glm::vec4(s.lights[0].position));
      for (int batch = 0; batch < 200; ++batch) {
        SurfaceBatch in;
        for (int j = 0; j < kBatch; ++j) {
          // Mostly points near the floor, the ball and the ring (world y in [0, 2]), some far out.
          glm::vec3 w(3.0f * u(rng), 1.0f + u(rng), 3.0f * u(rng));
          if (batch % 10 == 9) w *= 6.0f;
          if (batch == 0 && j == 0 && s.lights[0].position.w != 0.0f) w = lightAt;  // no direction to the light
          const glm::vec3 p = glm::vec3(eyeFromWorld * glm::vec4(w, 1.0f));
          glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng) + 1.2f, u(rng)));
          if (j % 5 == 4) n = -n;
          n = glm::mat3(eyeFromWorld) * n;
          in.px[j] = p.x, in.py[j] = p.y, in.pz[j] = p.z;
          in.nx[j] = n.x, in.ny[j] = n.y, in.nz[j] = n.z;
        }
        const int lanes = 1 + batch % kBatch;
        std::vector<float> want(kBatch);
        for (int j = 0; j < kBatch; ++j) {
          const int k = j < lanes ? j : 0;
          want[std::size_t(j)] = maps.visibility(0, l, pointOf(in, k), normalOf(in, k));
        }
        for (SimdPath path : kSimdPaths) {
          if (!simdSupported(path)) continue;
          ScopedSimd simd(path);
          alignas(64) float got[kBatch];
          maps.visibilityLanes(0, l, in, lanes, got);
          for (int j = 0; j < kBatch; ++j) {
            ASSERT_EQ(std::bit_cast<std::uint32_t>(got[j]), std::bit_cast<std::uint32_t>(want[std::size_t(j)]))
                << simdName(path) << ", pcf " << pcf << ", batch " << batch << ", lane " << j << " of " << lanes << ": "
                << got[j] << " against " << want[std::size_t(j)];
            ++checked;
          }
        }
        for (int j = 0; j < lanes; ++j) {
          fractions += want[std::size_t(j)] > 0.0f && want[std::size_t(j)] < 1.0f;
          const ShadowMaps::Footprint f = maps.footprint(0, l, pointOf(in, j), normalOf(in, j));
          outside += f.depth == nullptr;
          edge += f.depth && pcf > 1 && (f.ix < pcf / 2 || f.ix > f.size - 1 - pcf / 2);  // a kernel cut by the map's side
        }
      }
    }
  // The points reach every case: inside and outside the maps, between lit and shadowed, kernels
  // cut by a map's side (the clamped texels).
  EXPECT_GT(checked, 9 * 200 * kBatch);
  EXPECT_GT(fractions, 100);
  EXPECT_GT(outside, 100);
  EXPECT_GT(edge, 0);
}

// The spot light's scene with a 256² map and a pcf x pcf kernel, its maps and its lighting, for
// the tests below that write the map's texels themselves.
struct SpotMaps {
  explicit SpotMaps(int pcf)
      : scene(spotScene(pcf)), view(sceneView(scene)), eyeFromWorld(view.camera.eyeFromWorld()), maps(scene, view, 2),
        state(makeLightingState(scene, eyeFromWorld)) {}
  static Scene spotScene(int pcf) {
    Scene s = shadowScene(kSpot, pcf);
    s.render.shadowMap.resolution = 256;
    return s;
  }
  const EyeLight& light() const { return state.lights[0]; }
  ShadowView& map() { return const_cast<LightShadow&>(maps.light(0)).views[0]; }
  // The one-point lookup and visibilityLanes on every path give 1 in every lane of `in`.
  void expectEveryLaneLit(const SurfaceBatch& in, const std::string& what) const {
    for (int j = 0; j < kBatch; ++j) ASSERT_EQ(maps.visibility(0, light(), pointOf(in, j), normalOf(in, j)), 1.0f) << what << ", lane " << j;
    for (SimdPath path : kSimdPaths) {
      if (!simdSupported(path)) continue;
      ScopedSimd simd(path);
      alignas(64) float got[kBatch];
      maps.visibilityLanes(0, light(), in, kBatch, got);
      for (int j = 0; j < kBatch; ++j) EXPECT_EQ(got[j], 1.0f) << simdName(path) << ", " << what << ", lane " << j;
    }
  }
  Scene scene;
  View view;
  glm::mat4 eyeFromWorld;
  ShadowMaps maps;
  LightingState state;
};

// A texel exactly at a point's lowered depth sees the light (visibility()'s <=): with the kernels
// of 16 points on the floor set to their points' lowered depths, every path gives 1 in every lane.
TEST(ShadowMap, LanesCountATexelAtTheLoweredDepthAsLit) {
  for (int pcf : {1, 3, 5}) {
    SpotMaps spot(pcf);
    SurfaceBatch in;
    for (int j = 0; j < kBatch; ++j) {  // a 4 x 4 grid on the floor, half a unit (about 12 texels) apart
      const glm::vec3 p = glm::vec3(spot.eyeFromWorld * glm::vec4(-0.75f + 0.5f * float(j % 4), 0.0f, -0.75f + 0.5f * float(j / 4), 1.0f));
      const glm::vec3 n = glm::mat3(spot.eyeFromWorld) * glm::vec3(0.0f, 1.0f, 0.0f);
      in.px[j] = p.x, in.py[j] = p.y, in.pz[j] = p.z;
      in.nx[j] = n.x, in.ny[j] = n.y, in.nz[j] = n.z;
    }
    ShadowView& v = spot.map();
    const int r = pcf / 2;
    for (int j = 0; j < kBatch; ++j) {
      const ShadowMaps::Footprint f = spot.maps.footprint(0, spot.light(), pointOf(in, j), normalOf(in, j));
      ASSERT_NE(f.depth, nullptr) << "lane " << j << " falls outside the map";
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) v.depth[std::size_t(f.iy + dy) * std::size_t(v.size) + std::size_t(f.ix + dx)] = f.lowered;
    }
    spot.expectEveryLaneLit(in, "pcf " + std::to_string(pcf));
  }
}

// A kernel that crosses a map's left or right side reads the side's texels again (clamped), never
// the row beside: with every texel lit but the far side's column, 16 points whose texels lie on
// one side (at every height) see all of the light, on every path and for 3 x 3 and 5 x 5 kernels.
TEST(ShadowMap, LanesClampKernelsAtTheMapsSides) {
  for (int pcf : {3, 5})
    for (bool left : {true, false}) {
      SpotMaps spot(pcf);
      ShadowView& v = spot.map();
      const int size = v.size, side = left ? 0 : size - 1;
      // Lit everywhere but the other side's column, which the row before (or after) ends (begins) with.
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x)
          v.depth[std::size_t(y) * std::size_t(size) + std::size_t(x)] = x == size - 1 - side ? 0.0f : std::numeric_limits<float>::infinity();
      const glm::mat4 eyeFromClip = glm::inverse(v.clipFromView * v.viewFromEye);
      SurfaceBatch in;
      for (int j = 0; j < kBatch; ++j) {  // the centres of texels (side, 8 + 15 j), halfway into the view's depth
        const float xn = (float(side) + 0.5f) / float(size) * 2.0f - 1.0f, yn = 1.0f - (8.5f + 15.0f * float(j)) / float(size) * 2.0f;
        const glm::vec4 q = eyeFromClip * glm::vec4(xn, yn, 0.5f, 1.0f);
        const glm::vec3 p = glm::vec3(q) / q.w, n = glm::normalize(glm::vec3(spot.light().position) - p);
        in.px[j] = p.x, in.py[j] = p.y, in.pz[j] = p.z;
        in.nx[j] = n.x, in.ny[j] = n.y, in.nz[j] = n.z;
      }
      for (int j = 0; j < kBatch; ++j) {
        const ShadowMaps::Footprint f = spot.maps.footprint(0, spot.light(), pointOf(in, j), normalOf(in, j));
        ASSERT_NE(f.depth, nullptr) << "lane " << j;
        ASSERT_EQ(f.ix, side) << "lane " << j;
      }
      spot.expectEveryLaneLit(in, "pcf " + std::to_string(pcf) + (left ? ", left side" : ", right side"));
    }
}

TEST(ShadowMap, SameBytesForAnyThreadCount) {
  const Scene s = shadowScene(kPoint, 3);
  RasterRenderer one(s, glint::testing::withThreads(1)), three(s, glint::testing::withThreads(3));
  EXPECT_EQ(renderImage(one).rgba, renderImage(three).rgba);
}

std::string errorOf(const std::string& render) {
  try {
    parseScene(R"({"render": )" + render + "}", "s.json", ".");
  } catch (const Error& e) {
    return e.text();
  }
  return "";
}

TEST(ShadowMap, SceneFormatChecksItsFields) {
  EXPECT_EQ(errorOf(R"({"shadows": "map", "shadow_map": {"resolution": 1024, "bias": 2, "slope_bias": 1, "pcf": 5}})"), "");
  EXPECT_NE(errorOf(R"({"shadows": "soft"})").find("/render/shadows"), std::string::npos);
  EXPECT_NE(errorOf(R"({"shadow_map": {"pcf": 2}})").find("/render/shadow_map/pcf: 2 must be 1, 3 or 5"), std::string::npos)
      << errorOf(R"({"shadow_map": {"pcf": 2}})");
  EXPECT_NE(errorOf(R"({"shadow_map": {"resolution": 8}})").find("/render/shadow_map/resolution"), std::string::npos);
  EXPECT_NE(errorOf(R"({"shadow_map": {"resolution": 100000}})").find("/render/shadow_map/resolution"), std::string::npos);
  EXPECT_NE(errorOf(R"({"shadow_map": {"bias": -1}})").find("/render/shadow_map/bias"), std::string::npos);
  EXPECT_NE(errorOf(R"({"shadow_map": {"size": 4}})").find("/render/shadow_map"), std::string::npos);
  // Memory: five point lights' cubes at 4096^2 are 30 views of 16M texels (1920 MiB): refused.
  std::string five;
  for (int i = 0; i < 5; ++i) five += std::string(i ? ", " : "") + R"({"position": [0, 1, 0, 1], "shadow": true})";
  try {
    parseScene(R"({"render": {"shadows": "map", "shadow_map": {"resolution": 4096}}, "lights": [)" + five + "]}", "s.json", ".");
    ADD_FAILURE() << "30 views of 4096^2";
  } catch (const Error& e) {
    EXPECT_NE(e.text().find("s.json: /render/shadow_map/resolution: 30 shadow-map views of 4096 x 4096 texels are 1920 MiB"),
              std::string::npos)
        << e.text();
  }
  EXPECT_NO_THROW(parseScene(R"({"render": {"shadows": "map", "shadow_map": {"resolution": 2048}}, "lights": [)" + five + "]}", "s.json", "."));
  try {
    parseScene(R"({"lights": [{"shadow": 1}]})", "s.json", ".");
    ADD_FAILURE() << "a number for shadow";
  } catch (const Error& e) {
    EXPECT_NE(e.text().find("/lights/0/shadow"), std::string::npos) << e.text();
  }
}

}  // namespace
