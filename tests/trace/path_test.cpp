// The path tracer against closed forms: the furnace (E / (1 - rho)), point, directional and area
// lights on a Lambertian plane, emitters seen directly, the normalized Phong lobe's albedo, the
// estimator's strategies against each other, thread independence, energy conservation warnings.
#include <glint/io.h>
#include <glint/trace.h>

#include "shading/bsdf.h"
#include "trace/path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "test_util.h"

namespace glint {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

Scene sceneOf(const std::string& json) { return parseScene(json, "test.json", fs::path(GLINT_SOURCE_DIR) / "scenes"); }

Film render(const Scene& scene, const trace::PathTuning& tuning = {}, int threads = 2) {
  RenderOptions options;
  options.threads = threads;
  PathRenderer renderer(scene, options, tuning);
  Film film;
  renderer.render(film);
  return film;
}

// The mean of channel c over the film (or over a rectangle of it).
double mean(const Film& film, int c, int x0 = 0, int y0 = 0, int x1 = -1, int y1 = -1) {
  if (x1 < 0) x1 = film.width;
  if (y1 < 0) y1 = film.height;
  double sum = 0.0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) sum += film.pixel(x, y)[c];
  return sum / double((x1 - x0) * (y1 - y0));
}

// ---------------------------------------------------------------------------------------------
// The furnace: inside a closed sphere of albedo rho emitting E everywhere, the radiance is
// E (1 + rho + rho^2 + ...) = E / (1 - rho) in every direction.

std::string furnace(double rho, int samples, const std::string& extra = "") {
  return R"({"image": {"width": 16, "height": 16},
    "camera": {"eye": [0, 0, 0], "center": [0, 0, -1], "fovy": 90, "near": 0.1, "far": 100},
    "render": {"backend": "path", "path": {"samples": )" +
         std::to_string(samples) + R"(, "max_depth": 1024}},
    "light_model": {"two_side": true},
    "objects": [{"name": "furnace", "shape": {"type": "sphere", "radius": 10, "subdivisions": 1},
                 "material": {"diffuse": [)" +
         std::to_string(rho) + "," + std::to_string(rho) + "," + std::to_string(rho) +
         R"(], "emission": [0.5, 0.5, 0.5])" + extra + "}}]}";
}

double rmsError(const Film& film, double truth) {
  double sum = 0.0;
  for (int y = 0; y < film.height; ++y)
    for (int x = 0; x < film.width; ++x)
      for (int c = 0; c < 3; ++c) sum += (film.pixel(x, y)[c] - truth) * (film.pixel(x, y)[c] - truth);
  return std::sqrt(sum / double(3 * film.width * film.height));
}

TEST(PathFurnace, SeesEmissionOverOneMinusAlbedo) {
  for (double rho : {0.5, 0.8}) {
    SCOPED_TRACE("rho " + std::to_string(rho));
    const double truth = 0.5 / (1.0 - rho);
    const Film film = render(sceneOf(furnace(rho, 256)));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean(film, c), truth, 0.01 * truth);
    EXPECT_EQ(film.pixel(3, 5)[3], 1.0f);  // every primary ray hits
  }
}

TEST(PathFurnace, ErrorShrinksAsOneOverSquareRootOfSamples) {
  const double truth = 0.5 / (1.0 - 0.8);
  const double coarse = rmsError(render(sceneOf(furnace(0.8, 16))), truth);
  const double fine = rmsError(render(sceneOf(furnace(0.8, 256))), truth);
  EXPECT_GT(coarse, 0.0);
  // 16 times the samples: a quarter of the error.
  EXPECT_GE(coarse / fine, 3.0) << coarse << " " << fine;
  EXPECT_LE(coarse / fine, 5.3) << coarse << " " << fine;
}

TEST(PathFurnace, MixtureOfDiffuseAndMirrorKeepsTheAlbedo) {
  // Diffuse 0.4 and a mirror of 0.4 reflect 0.8 of what arrives from any direction.
  const double truth = 0.5 / (1.0 - 0.8);
  const Film film = render(sceneOf(furnace(0.4, 128, R"(, "reflective": [0.4, 0.4, 0.4])")));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean(film, c), truth, 0.015 * truth);
}

// ---------------------------------------------------------------------------------------------
// A Lambertian plane (y = 0, albedo 0.5) seen straight down from (0, 5, 0) through a narrow
// camera (9 x 9 pixels, fovy 10 degrees), so a pixel's footprint is small. Eye x is world x.

constexpr double kRho = 0.5;
constexpr int kPlanePixels = 9;
constexpr double kPlaneFovy = 10.0;

std::string plane(const std::string& lights, int samples = 16, const std::string& material = "") {
  return R"({"image": {"width": 9, "height": 9},
    "camera": {"eye": [0, 5, 0], "center": [0, 0, 0], "up": [0, 0, -1], "fovy": 10, "near": 0.1, "far": 100},
    "render": {"backend": "path", "path": {"samples": )" +
         std::to_string(samples) + R"(}},
    "lights": [)" + lights + R"(],
    "objects": [{"name": "floor", "shape": {"type": "plane", "size": [40, 40]}, "transform": [{"rotate": [-90, 1, 0, 0]}],
                 "material": )" +
         (material.empty() ? std::string(R"({"diffuse": [0.5, 0.5, 0.5]})") : material) + "}]}";
}

// Where the centre of pixel (i, 4) meets the plane.
glm::dvec3 planePoint(int i) {
  const double ndcX = 2.0 * (i + 0.5) / kPlanePixels - 1.0;
  return {5.0 * ndcX * std::tan(kPlaneFovy * kPi / 360.0), 0.0, 0.0};
}

TEST(PathPointLight, LambertianPlaneFollowsTheInverseSquareLaw) {
  const glm::dvec3 light(1.0, 2.0, 0.5);
  const double intensity = 3.0;
  const Film film = render(sceneOf(plane(R"({"frame": "world", "position": [1, 2, 0.5, 1], "intensity": 3,
                                              "attenuation": [1, 0.5, 0.5]})")));
  for (int i : {4, 8, 0}) {
    SCOPED_TRACE("pixel " + std::to_string(i));
    const glm::dvec3 p = planePoint(i);
    const double d2 = glm::dot(light - p, light - p);
    const double cosTheta = (light.y - p.y) / std::sqrt(d2);
    // L = (rho / pi) E, E = I cos(theta) / d^2; GL's attenuation does not apply.
    const double expected = kRho / kPi * intensity * cosTheta / d2;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(film.pixel(i, 4)[c], expected, 0.01 * expected);
  }
}

TEST(PathPointLight, SphericalLightOfTheSameIntensityGivesTheSameIrradiance) {
  // A uniform sphere wholly above a surface lights it as a point at its centre (E = I cos / d^2).
  const Film point = render(sceneOf(plane(R"({"frame": "world", "position": [1, 2, 0.5, 1], "intensity": 3})")));
  const Film sphere = render(sceneOf(plane(R"({"frame": "world", "position": [1, 2, 0.5, 1], "intensity": 3,
                                                "radius": 0.4})", 256)));
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean(sphere, c), mean(point, c), 0.01 * mean(point, c));
}

TEST(PathSpotLight, ConeAndExponentAsOpenGL) {
  // Straight down from (0, 2, 0): pixel 4 is on the axis (factor 1), pixel 8 at angle a with
  // cos(a)^exponent; a cutoff below a leaves it dark.
  const std::string spot = R"({"frame": "world", "position": [0, 2, 0, 1], "spot_direction": [0, -1, 0],
                               "spot_exponent": 8, "intensity": 3, "spot_cutoff": )";
  const Film wide = render(sceneOf(plane(spot + "30}")));
  const glm::dvec3 p = planePoint(8);
  const double d2 = 4.0 + p.x * p.x, cosA = 2.0 / std::sqrt(d2);
  const double expected = kRho / kPi * 3.0 * std::pow(cosA, 8.0) * cosA / d2;
  EXPECT_NEAR(wide.pixel(8, 4)[1], expected, 0.01 * expected);
  EXPECT_NEAR(wide.pixel(4, 4)[1], kRho / kPi * 3.0 / 4.0, 0.01 * kRho / kPi * 3.0 / 4.0);
  const double angle = std::atan(p.x / 2.0) * 180.0 / kPi;  // about 11 degrees
  const Film narrow = render(sceneOf(plane(spot + std::to_string(angle * 0.5) + "}")));
  EXPECT_EQ(narrow.pixel(8, 4)[1], 0.0f);
  EXPECT_GT(narrow.pixel(4, 4)[1], 0.0f);
}

TEST(PathDirectionalLight, LambertianPlaneGetsRhoECosOverPi) {
  const Film film = render(sceneOf(plane(R"({"frame": "world", "position": [1, 2, 0.5, 0], "diffuse": [1, 0.5, 0.25],
                                              "intensity": 2})")));
  const double cosTheta = 2.0 / std::sqrt(5.25);
  const double e[3] = {2.0, 1.0, 0.5};
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 9; ++x)
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(film.pixel(x, y)[c], kRho * e[c] * cosTheta / kPi, 1e-4 * e[c]);
}

TEST(PathEnergy, OverReflectingMaterialIsScaledWithOneWarning) {
  // Diffuse 0.8 + specular 0.5 = 1.3 in red: both scaled by 1 / 1.3.
  const std::string material = R"({"diffuse": [0.8, 0.4, 0.2], "specular": [0.5, 0.5, 0.5], "shininess": 10})";
  ::testing::internal::CaptureStderr();
  const Scene scene = sceneOf(plane(R"({"frame": "world", "position": [0, 1, 0, 0], "intensity": 2})", 4, material));
  RenderOptions options;
  options.threads = 2;
  PathRenderer renderer(scene, options);
  Film film;
  renderer.render(film);
  renderer.render(film);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err,
            "glint: warning: path: material of object 'floor' reflects more than it receives (diffuse + specular = 1.3 in "
            "red); scaled by 0.769\n");
  // Straight down under a light straight above: wo = wi = n, so cos(alpha) = 1:
  // L = E (rho_d / pi + rho_s (n + 2) / (2 pi)) / 1.3.
  const double s = 1.0 / 1.3, e = 2.0;
  const double rhoD[3] = {0.8, 0.4, 0.2};
  for (int c = 0; c < 3; ++c) {
    const double expected = e * s * (rhoD[c] / kPi + 0.5 * 12.0 / (2.0 * kPi));
    EXPECT_NEAR(film.pixel(4, 4)[c], expected, 0.01 * expected);
  }
}

// ---------------------------------------------------------------------------------------------
// Area emitters.

TEST(PathEmitter, QuadSeenDirectlyShowsItsEmissionOnItsFrontOnly) {
  const std::string json = R"({"image": {"width": 8, "height": 8, "background": [0, 0, 0, 0]},
    "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "fovy": 10},
    "render": {"backend": "path", "path": {"samples": 8}},
    "objects": [{"shape": {"type": "plane", "size": [4, 4]}, "transform": [{"rotate": [ANGLE, 0, 1, 0]}],
                 "material": {"diffuse": [0, 0, 0], "emission": [3, 2, 1]}}]})";
  std::string front = json, back = json;
  front.replace(front.find("ANGLE"), 5, "0");
  back.replace(back.find("ANGLE"), 5, "180");
  const Film seen = render(sceneOf(front)), behind = render(sceneOf(back));
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_FLOAT_EQ(seen.pixel(x, y)[0], 3.0f);
      EXPECT_FLOAT_EQ(seen.pixel(x, y)[1], 2.0f);
      EXPECT_FLOAT_EQ(seen.pixel(x, y)[2], 1.0f);
      EXPECT_EQ(seen.pixel(x, y)[3], 1.0f);
      EXPECT_EQ(behind.pixel(x, y)[0], 0.0f);  // one-sided: the back emits nothing
      EXPECT_EQ(behind.pixel(x, y)[3], 1.0f);
    }
}

// A disc of radius r and radiance L facing down at height h over the Lambertian plane: on its
// axis E = pi L sin^2(alpha), sin^2(alpha) = r^2 / (r^2 + h^2), so L_out = rho L sin^2(alpha).
Scene discOverPlane(double radius, double height) {
  Scene scene = sceneOf(R"({"image": {"width": 5, "height": 5},
    "camera": {"eye": [0, 0.5, 0], "center": [0, 0, 0], "up": [0, 0, -1], "fovy": 2, "near": 0.01, "far": 100},
    "render": {"backend": "path", "path": {"samples": 512}},
    "objects": [{"name": "floor", "shape": {"type": "plane", "size": [40, 40]}, "transform": [{"rotate": [-90, 1, 0, 0]}],
                 "material": {"diffuse": [0.5, 0.5, 0.5]}}]})");
  auto disc = std::make_shared<Mesh>();
  constexpr int kSides = 256;
  disc->positions.push_back({0.0f, float(height), 0.0f});
  for (int k = 0; k < kSides; ++k) {
    const double a = 2.0 * kPi * k / kSides;
    disc->positions.push_back({float(radius * std::cos(a)), float(height), float(radius * std::sin(a))});
  }
  for (int k = 0; k < kSides; ++k) {
    // Counter-clockwise seen from below: the front faces down.
    disc->indices.insert(disc->indices.end(), {0u, std::uint32_t(1 + k), std::uint32_t(1 + (k + 1) % kSides)});
  }
  disc->normals.assign(disc->positions.size(), glm::vec3(0.0f, -1.0f, 0.0f));
  Object o;
  o.name = "disc";
  o.mesh = disc;
  o.material.diffuse = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  o.material.emission = glm::vec4(2.0f, 2.0f, 2.0f, 1.0f);
  scene.objects.push_back(o);
  return scene;
}

TEST(PathEmitter, PlaneUnderAnEmissiveDiscGetsTheDiscsIrradiance) {
  const double r = 1.0, h = 1.0;
  const Scene scene = discOverPlane(r, h);
  ASSERT_GT(glm::dot(glm::cross(scene.objects[1].mesh->positions[1] - scene.objects[1].mesh->positions[0],
                                scene.objects[1].mesh->positions[2] - scene.objects[1].mesh->positions[0]),
                     glm::vec3(0, -1, 0)),
            0.0f);
  const double expected = kRho * 2.0 * r * r / (r * r + h * h);
  const Film film = render(scene);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(mean(film, c), expected, 0.01 * expected);
}

// ---------------------------------------------------------------------------------------------
// The estimator's strategies: light sampling alone, BSDF sampling alone and their MIS
// combination estimate the same integral.

TEST(PathMis, StrategiesAgreeOnGlossySurfacesUnderAreaLights) {
  // A glossy floor under an emissive quad, an emissive ellipsoid (area sampling through a
  // non-uniform scale), an emissive sphere (cone sampling) and a spherical light.
  const std::string json = R"({"image": {"width": 12, "height": 12},
    "camera": {"eye": [0, 4, 4], "center": [0, 0, 0], "fovy": 50},
    "render": {"backend": "path", "path": {"samples": SAMPLES, "max_depth": 3}},
    "lights": [{"frame": "world", "position": [-1.5, 1.2, 0.5, 1], "radius": 0.5, "intensity": 0.6}],
    "objects": [
      {"name": "floor", "shape": {"type": "plane", "size": [8, 8]}, "transform": [{"rotate": [-90, 1, 0, 0]}],
       "material": {"diffuse": [0.3, 0.3, 0.3], "specular": [0.5, 0.4, 0.3], "shininess": 12}},
      {"name": "panel", "shape": {"type": "plane", "size": [1.5, 1.5]},
       "transform": [{"translate": [0, 2, -1]}, {"rotate": [60, 1, 0, 0]}],
       "material": {"diffuse": [0, 0, 0], "emission": [2, 2, 2]}},
      {"name": "ellipsoid", "shape": {"type": "sphere", "subdivisions": 1},
       "transform": [{"translate": [1.5, 1, 0]}, {"rotate": [30, 0, 0, 1]}, {"scale": [0.8, 0.3, 0.5]}],
       "material": {"diffuse": [0, 0, 0], "emission": [1, 0.5, 0.25]}},
      {"name": "ball", "shape": {"type": "sphere", "subdivisions": 1, "radius": 0.4},
       "transform": [{"translate": [0, 0.8, 1.4]}],
       "material": {"diffuse": [0, 0, 0], "emission": [0.2, 0.5, 1]}}]})";
  auto withSamples = [&](int n) {
    std::string s = json;
    s.replace(s.find("SAMPLES"), 7, std::to_string(n));
    return sceneOf(s);
  };
  const Film mis = render(withSamples(256));
  const Film lightsOnly = render(withSamples(256), {trace::PathStrategy::LightsOnly, trace::LightSelection::Power});
  const Film bsdfOnly = render(withSamples(1024), {trace::PathStrategy::BsdfOnly, trace::LightSelection::Power});
  const Film uniform = render(withSamples(256), {trace::PathStrategy::Mis, trace::LightSelection::Uniform});
  for (int c = 0; c < 3; ++c) {
    SCOPED_TRACE("channel " + std::to_string(c));
    const double m = mean(mis, c);
    EXPECT_GT(m, 0.01);
    EXPECT_NEAR(mean(lightsOnly, c), m, 0.02 * m);
    EXPECT_NEAR(mean(bsdfOnly, c), m, 0.03 * m);
    EXPECT_NEAR(mean(uniform, c), m, 0.02 * m);
  }
}

// ---------------------------------------------------------------------------------------------
// The normalized Phong lobe.

TEST(PathPhongLobe, AlbedoAtNormalIncidenceIsOne) {
  for (float n : {0.0f, 1.0f, 10.0f, 100.0f}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    // Independent of the sampler: the hemisphere integral of f cos(theta) by the midpoint rule in
    // (cos theta, phi); at normal incidence alpha = theta.
    constexpr int kSteps = 200000;
    double integral = 0.0;
    for (int i = 0; i < kSteps; ++i) {
      const double z = (i + 0.5) / kSteps;
      integral += double(phongLobe(float(z), n)) * z * 2.0 * kPi / kSteps;
    }
    EXPECT_NEAR(integral, 1.0, 0.01);
    // Through the sampler: f cos / pdf averaged over its samples, and the mean cos(alpha) of its
    // samples against the density's, (n + 1) / (n + 2).
    std::mt19937 gen(7);
    std::uniform_real_distribution<float> uni(0.0f, 1.0f);
    constexpr int kSamples = 200000;
    double albedo = 0.0, meanCos = 0.0;
    for (int i = 0; i < kSamples; ++i) {
      const glm::vec3 w = samplePhongLobe({uni(gen), uni(gen)}, n);
      ASSERT_NEAR(glm::length(w), 1.0f, 1e-5f);
      meanCos += w.z / kSamples;
      if (w.z > 0.0f) albedo += double(phongLobe(w.z, n)) * w.z / double(phongLobePdf(w.z, n)) / kSamples;
    }
    EXPECT_NEAR(albedo, 1.0, 0.01);
    EXPECT_NEAR(meanCos, (n + 1.0) / (n + 2.0), 0.005);
  }
}

TEST(PathPhongLobe, AlbedoAwayFromNormalIncidenceIsLess) {
  // The lobe around the mirror direction of a 60 degree incidence loses what falls below the
  // horizon; it never gains (Lafortune and Willems 1994).
  const glm::vec3 mirror(std::sin(glm::radians(60.0f)), 0.0f, std::cos(glm::radians(60.0f)));
  for (float n : {1.0f, 10.0f, 100.0f}) {
    constexpr int kSteps = 1000;
    double integral = 0.0;
    for (int i = 0; i < kSteps; ++i)
      for (int j = 0; j < kSteps; ++j) {
        const double z = (i + 0.5) / kSteps, phi = 2.0 * kPi * (j + 0.5) / kSteps, r = std::sqrt(1.0 - z * z);
        const glm::vec3 w(float(r * std::cos(phi)), float(r * std::sin(phi)), float(z));
        integral += double(phongLobe(glm::dot(w, mirror), n)) * z * 2.0 * kPi / (double(kSteps) * kSteps);
      }
    EXPECT_LT(integral, 1.0) << n;
    EXPECT_GT(integral, 0.3) << n;
  }
}

// ---------------------------------------------------------------------------------------------
// The Cornell box.

Scene cornell(int size, int samples) {
  Scene scene = loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / "cornell-box.json");
  scene.image.width = scene.image.height = size;
  scene.render.path.samples = samples;
  return scene;
}

TEST(PathCornellBox, SameBytesForAnyThreadCount) {
  const Scene scene = cornell(64, 16);
  const Film one = render(scene, {}, 1), two = render(scene, {}, 2);
  ASSERT_EQ(one.rgba.size(), two.rgba.size());
  EXPECT_EQ(std::memcmp(one.rgba.data(), two.rgba.data(), one.rgba.size() * sizeof(float)), 0);
  RenderOptions options;
  options.threads = 1;
  PathRenderer a(scene, options);
  options.threads = 2;
  PathRenderer b(scene, options);
  Image ia, ib;
  a.render(ia);
  b.render(ib);
  EXPECT_TRUE(ia.rgba == ib.rgba);
  EXPECT_EQ(b.description(), "backend=path threads=2 samples=16");
  // Rows rendered apart equal the frame's.
  Film rows;
  b.renderRows(rows, 20, 30);
  EXPECT_EQ(std::memcmp(rows.rgba.data(), two.pixel(0, 20), rows.rgba.size() * sizeof(float)), 0);
}

TEST(PathCornellBox, LooksLikeTheCornellBox) {
  const Film film = render(cornell(64, 16));
  // The red wall on the left, the green one on the right (the camera looks along +z, so +x is left).
  EXPECT_GT(mean(film, 0, 1, 24, 6, 40), 2.0 * mean(film, 1, 1, 24, 6, 40));
  EXPECT_GT(mean(film, 1, 58, 24, 63, 40), 1.5 * mean(film, 0, 58, 24, 63, 40));
  // The light quad, seen directly (rows 7.95 to 10.2, columns 26.4 to 37.6): its emission and the
  // little its own albedo of 0.78 reflects from below.
  const float* light = film.pixel(32, 9);
  const float le[3] = {17.0f, 12.0f, 4.0f};
  for (int c = 0; c < 3; ++c) {
    EXPECT_GE(light[c], le[c]);
    EXPECT_LT(light[c], le[c] * 1.05f);
  }
  // Outside the open front of the box: the background.
  EXPECT_EQ(film.pixel(32, 0)[0], 0.0f);
  EXPECT_EQ(film.pixel(32, 0)[3], 1.0f);
  // The ceiling is lit only indirectly, and is darker than the floor.
  const double ceiling = mean(film, 0, 8, 3, 24, 6), floor = mean(film, 0, 8, 56, 24, 61);
  EXPECT_GT(ceiling, 0.0);
  EXPECT_LT(ceiling, floor);
}

TEST(PathCli, RendersWithBackendPath) {
  const fs::path dir = glint::testing::freshDir();
  glint::testing::writeFile(dir / "s.json", plane(R"({"frame": "world", "position": [0, 1, 0, 0]})", 4));
  const auto r = glint::testing::runShell(std::string(GLINT_BINARY) + " render " + (dir / "s.json").string() +
                                              " --backend path -o " + (dir / "out.png").string(),
                                          dir / "out.txt", dir / "err.txt");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(readPng(dir / "out.png").width, 9);
}

}  // namespace
}  // namespace glint
