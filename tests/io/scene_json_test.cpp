// The scene format (docs/scene-format.md): OpenGL's defaults for every omitted field, the transform
// op order, and every validation error with the file, the JSON path and the message.
#include <glint/error.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include "test_util.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace {

namespace fs = std::filesystem;
using glint::Error;
using glint::parseScene;
using glint::Scene;

// Parses `text` as "scene.json" and returns the error text (what()), or a marker when nothing or
// something other than a glint::Error was thrown.
std::string errorOf(std::string_view text, const fs::path& baseDir = ".") {
  try {
    parseScene(text, "scene.json", baseDir);
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not a glint::Error: ") + e.what() + ">";
  }
  return "<no error>";
}

::testing::AssertionResult Contains(const std::string& haystack, const std::string& needle) {
  if (haystack.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << haystack << "\" does not contain \"" << needle << "\"";
}

// The scene must be rejected with exactly "scene.json: <path>: <message...>" at the start.
::testing::AssertionResult Rejects(std::string_view text, const std::string& pathAndMessage) {
  std::string e = errorOf(text);
  std::string want = "scene.json: " + pathAndMessage;
  if (e.rfind(want, 0) == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "error was \"" << e << "\", expected it to start with \"" << want << "\"";
}

Scene parse(std::string_view text, const fs::path& baseDir = ".") { return parseScene(text, "scene.json", baseDir); }

void expectVec(const glm::vec4& got, const glm::vec4& want, float eps = 0.0f) {
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(got[i], want[i], eps) << "component " << i;
}
void expectVec(const glm::vec3& got, const glm::vec3& want, float eps = 0.0f) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], eps) << "component " << i;
}

using glint::testing::freshDir;

using glint::testing::writeFile;

// --- defaults ---------------------------------------------------------------------------------

TEST(SceneJsonDefaults, EmptySceneHasOpenGlDefaults) {
  Scene s = parse("{}");
  EXPECT_EQ(s.image.width, 512);
  EXPECT_EQ(s.image.height, 512);
  expectVec(s.image.background, {0, 0, 0, 1});
  EXPECT_EQ(s.image.encoding, glint::Encoding::Linear);

  expectVec(s.camera.eye, {0, 0, 5});
  expectVec(s.camera.center, {0, 0, 0});
  expectVec(s.camera.up, {0, 1, 0});
  EXPECT_EQ(s.camera.projection, glint::Projection::Perspective);
  EXPECT_EQ(s.camera.fovy, 45.0f);
  EXPECT_FALSE(s.camera.aspect.has_value());  // width / height
  EXPECT_EQ(s.camera.near, 0.1f);
  EXPECT_EQ(s.camera.far, 100.0f);

  EXPECT_EQ(s.render.shading, glint::Shading::Gouraud);
  EXPECT_EQ(s.render.reflection, glint::Reflection::BlinnPhong);
  EXPECT_EQ(s.render.cull, glint::Cull::None);
  EXPECT_EQ(s.render.normalize, glint::NormalizeMode::Always);  // glint's behaviour before the key existed
  EXPECT_EQ(s.render.polygonMode.front, glint::PolygonMode::Fill);
  EXPECT_EQ(s.render.polygonMode.back, glint::PolygonMode::Fill);

  expectVec(s.lightModel.ambient, {0.2f, 0.2f, 0.2f, 1});
  EXPECT_FALSE(s.lightModel.localViewer);
  EXPECT_FALSE(s.lightModel.twoSide);
  EXPECT_EQ(s.lightModel.colorControl, glint::ColorControl::Single);

  EXPECT_TRUE(s.materials.empty());
  EXPECT_TRUE(s.lights.empty());  // as in OpenGL, no light is on unless asked for
  EXPECT_TRUE(s.objects.empty());
}

TEST(SceneJsonDefaults, EmptySectionsHaveOpenGlDefaults) {
  Scene s = parse(R"({"image": {}, "camera": {}, "render": {}, "light_model": {}, "materials": {}, "lights": [], "objects": []})");
  EXPECT_EQ(s.image.width, 512);
  expectVec(s.camera.eye, {0, 0, 5});
  EXPECT_EQ(s.render.shading, glint::Shading::Gouraud);
  expectVec(s.lightModel.ambient, {0.2f, 0.2f, 0.2f, 1});
}

TEST(SceneJsonDefaults, LightDefaultsAreGlLightZeroForEveryLight) {
  Scene s = parse(R"({"lights": [{}, {}, {}]})");
  ASSERT_EQ(s.lights.size(), 3u);
  for (const glint::Light& l : s.lights) {
    EXPECT_TRUE(l.enabled);
    expectVec(l.position, {0, 0, 1, 0});
    EXPECT_EQ(l.frame, glint::LightFrame::Eye);
    EXPECT_EQ(l.transform, glm::mat4(1.0f));
    expectVec(l.ambient, {0, 0, 0, 1});
    expectVec(l.diffuse, {1, 1, 1, 1});   // white for every light, not just light 0
    expectVec(l.specular, {1, 1, 1, 1});
    expectVec(l.spotDirection, {0, 0, -1});
    EXPECT_EQ(l.spotExponent, 0.0f);
    EXPECT_EQ(l.spotCutoff, 180.0f);
    expectVec(l.attenuation, {1, 0, 0});
  }
}

TEST(SceneJsonDefaults, MaterialDefaults) {
  Scene s = parse(R"({"materials": {"m": {}}, "objects": [{"shape": {"type": "sphere"}}]})");
  for (const glint::Material* m : {&s.materials.at("m"), &s.objects.at(0).material}) {
    expectVec(m->ambient, {0.2f, 0.2f, 0.2f, 1});
    expectVec(m->diffuse, {0.8f, 0.8f, 0.8f, 1});
    expectVec(m->specular, {0, 0, 0, 1});
    expectVec(m->emission, {0, 0, 0, 1});
    EXPECT_EQ(m->shininess, 0.0f);
  }
}

TEST(SceneJsonDefaults, ObjectAndShapeDefaults) {
  Scene s = parse(R"({"objects": [{"shape": {"type": "sphere"}}, {"shape": {"type": "plane"}}]})");
  ASSERT_EQ(s.objects.size(), 2u);
  const glint::Object& sphere = s.objects[0];
  EXPECT_EQ(sphere.name, "object 0");
  EXPECT_EQ(s.objects[1].name, "object 1");
  EXPECT_FALSE(sphere.backMaterial.has_value());
  EXPECT_EQ(&sphere.back(), &sphere.material);  // the back uses the front material
  EXPECT_FALSE(sphere.shading.has_value());     // follows render.shading
  EXPECT_EQ(sphere.worldFromObject, glm::mat4(1.0f));
  // Radius 1, 4 subdivisions of the tetrahedron: 4 * 4^4 triangles, all on the unit sphere.
  EXPECT_EQ(sphere.mesh->triangleCount(), 1024u);
  for (const glm::vec3& p : sphere.mesh->positions) EXPECT_NEAR(glm::length(p), 1.0f, 1e-5f);
  // Plane: 2 x 2, one segment (two triangles), facing +z.
  const glint::Mesh& plane = *s.objects[1].mesh;
  EXPECT_EQ(plane.triangleCount(), 2u);
  for (const glm::vec3& p : plane.positions) {
    EXPECT_EQ(std::abs(p.x), 1.0f);
    EXPECT_EQ(std::abs(p.y), 1.0f);
    EXPECT_EQ(p.z, 0.0f);
  }
  for (const glm::vec3& n : plane.normals) expectVec(n, {0, 0, 1});
}

TEST(SceneJsonDefaults, ColorAlphaDefaultsToOne) {
  Scene s = parse(R"({"materials": {"m": {"diffuse": [0.1, 0.2, 0.3], "specular": [0.4, 0.5, 0.6, 0.25]}}})");
  expectVec(s.materials.at("m").diffuse, {0.1f, 0.2f, 0.3f, 1.0f});
  expectVec(s.materials.at("m").specular, {0.4f, 0.5f, 0.6f, 0.25f});
}

TEST(SceneJsonDefaults, EmbeddedDefaultSceneParses) {
  Scene s = glint::defaultScene();
  EXPECT_EQ(s.image.width, 960);
  EXPECT_EQ(s.image.height, 540);
  EXPECT_GE(s.objects.size(), 3u);
  EXPECT_GE(s.lights.size(), 2u);
}

// --- every field read ---------------------------------------------------------------------------

TEST(SceneJsonFields, EveryFieldIsRead) {
  Scene s = parse(R"json({
    "image": {"width": 320, "height": 200, "background": [0.1, 0.2, 0.3, 0.5], "encoding": "srgb"},
    "camera": {"eye": [1, 2, 3], "center": [0, 1, 0], "up": [0, 0, 1], "projection": "perspective",
               "fovy": 60, "aspect": 2, "near": 0.5, "far": 50},
    "render": {"shading": "phong", "reflection": "phong", "cull": "front", "normalize": "rescale"},
    "light_model": {"ambient": [0.3, 0.3, 0.3], "local_viewer": true, "two_side": true,
                    "color_control": "separate_specular"},
    "materials": {"gold": {"ambient": [0.25, 0.2, 0.07], "diffuse": [0.75, 0.6, 0.23], "specular": [0.63, 0.56, 0.37],
                           "emission": [0.01, 0.02, 0.03], "shininess": 51.2}},
    "lights": [{"enabled": false, "position": [1, 2, 3, 1], "frame": "world", "transform": [{"translate": [0, 1, 0]}],
                "ambient": [0.1, 0.1, 0.1], "diffuse": [0.9, 0.8, 0.7], "specular": [0.6, 0.5, 0.4],
                "spot_direction": [0, -1, 0], "spot_exponent": 12, "spot_cutoff": 30, "attenuation": [0.5, 0.25, 0.125]}],
    "objects": [{"name": "ball", "shape": {"type": "sphere", "radius": 2, "subdivisions": 1, "base": "icosahedron",
                                           "normals": "face"},
                 "material": "gold", "back_material": {"diffuse": [1, 0, 0]}, "shading": "flat"}]
  })json");
  EXPECT_EQ(s.image.width, 320);
  EXPECT_EQ(s.image.height, 200);
  expectVec(s.image.background, {0.1f, 0.2f, 0.3f, 0.5f});
  EXPECT_EQ(s.image.encoding, glint::Encoding::Srgb);
  expectVec(s.camera.eye, {1, 2, 3});
  expectVec(s.camera.center, {0, 1, 0});
  expectVec(s.camera.up, {0, 0, 1});
  EXPECT_EQ(s.camera.fovy, 60.0f);
  ASSERT_TRUE(s.camera.aspect.has_value());
  EXPECT_EQ(*s.camera.aspect, 2.0f);
  EXPECT_EQ(s.camera.near, 0.5f);
  EXPECT_EQ(s.camera.far, 50.0f);
  EXPECT_EQ(s.render.shading, glint::Shading::Phong);
  EXPECT_EQ(s.render.normalize, glint::NormalizeMode::Rescale);
  EXPECT_EQ(s.render.reflection, glint::Reflection::Phong);
  EXPECT_EQ(s.render.cull, glint::Cull::Front);
  expectVec(s.lightModel.ambient, {0.3f, 0.3f, 0.3f, 1});
  EXPECT_TRUE(s.lightModel.localViewer);
  EXPECT_TRUE(s.lightModel.twoSide);
  EXPECT_EQ(s.lightModel.colorControl, glint::ColorControl::SeparateSpecular);

  const glint::Material& gold = s.materials.at("gold");
  expectVec(gold.emission, {0.01f, 0.02f, 0.03f, 1});
  EXPECT_EQ(gold.shininess, 51.2f);

  ASSERT_EQ(s.lights.size(), 1u);
  const glint::Light& l = s.lights[0];
  EXPECT_FALSE(l.enabled);
  expectVec(l.position, {1, 2, 3, 1});
  EXPECT_EQ(l.frame, glint::LightFrame::World);
  expectVec(l.transform * glm::vec4(0, 0, 0, 1), {0, 1, 0, 1});
  expectVec(l.ambient, {0.1f, 0.1f, 0.1f, 1});
  expectVec(l.diffuse, {0.9f, 0.8f, 0.7f, 1});
  expectVec(l.specular, {0.6f, 0.5f, 0.4f, 1});
  expectVec(l.spotDirection, {0, -1, 0});
  EXPECT_EQ(l.spotExponent, 12.0f);
  EXPECT_EQ(l.spotCutoff, 30.0f);
  expectVec(l.attenuation, {0.5f, 0.25f, 0.125f});

  ASSERT_EQ(s.objects.size(), 1u);
  const glint::Object& o = s.objects[0];
  EXPECT_EQ(o.name, "ball");
  expectVec(o.material.diffuse, gold.diffuse);
  ASSERT_TRUE(o.backMaterial.has_value());
  expectVec(o.backMaterial->diffuse, {1, 0, 0, 1});
  expectVec(o.backMaterial->ambient, {0.2f, 0.2f, 0.2f, 1});  // inline materials default like any other
  ASSERT_TRUE(o.shading.has_value());
  EXPECT_EQ(*o.shading, glint::Shading::Flat);
  EXPECT_EQ(o.mesh->triangleCount(), 80u);  // icosahedron, one subdivision
  for (const glm::vec3& p : o.mesh->positions) EXPECT_NEAR(glm::length(p), 2.0f, 1e-5f);
}

TEST(SceneJsonFields, RenderNormalize) {
  EXPECT_EQ(parse(R"({"render": {}})").render.normalize, glint::NormalizeMode::Always);
  EXPECT_EQ(parse(R"({"render": {"normalize": "always"}})").render.normalize, glint::NormalizeMode::Always);
  EXPECT_EQ(parse(R"({"render": {"normalize": "rescale"}})").render.normalize, glint::NormalizeMode::Rescale);
  EXPECT_EQ(parse(R"({"render": {"normalize": "off"}})").render.normalize, glint::NormalizeMode::Off);
  EXPECT_TRUE(Rejects(R"({"render": {"normalize": "on"}})",
                      "/render/normalize: \"on\" is not one of \"always\", \"rescale\", \"off\""));
  EXPECT_TRUE(Rejects(R"({"render": {"normalize": "Always"}})", "/render/normalize: \"Always\" is not one of"));
  EXPECT_TRUE(Rejects(R"({"render": {"normalize": true}})", "/render/normalize: expected a string, got a boolean"));
  EXPECT_TRUE(Rejects(R"({"render": {"normalise": "off"}})", "/render/normalise: unknown key \"normalise\""));
  // One line, naming the file and the key.
  const std::string e = errorOf(R"({"render": {"normalize": 1}})");
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_TRUE(Contains(e, "scene.json")) << e;
  EXPECT_TRUE(Contains(e, "/render/normalize")) << e;
}

TEST(SceneJsonFields, ColorMaterial) {
  using glint::ColorMaterialMode;
  using glint::Face;
  // Defaults: disabled scene-wide, nothing on the object, GL's current colour white.
  const Scene d = parse(R"({"objects": [{"shape": {"type": "plane"}}]})");
  EXPECT_EQ(d.lightModel.colorMaterial.mode, ColorMaterialMode::None);
  EXPECT_EQ(d.lightModel.colorMaterial.face, Face::FrontAndBack);
  EXPECT_FALSE(d.objects[0].colorMaterial.has_value());
  expectVec(d.objects[0].color, glm::vec4(1.0f));
  EXPECT_FALSE(glint::colorMaterialOf(d.objects[0], d.lightModel).enabled());
  // Every mode by name, scene-wide; an object's own (string or object form) overrides it.
  for (const auto& n : glint::kColorMaterialNames) {
    const Scene s = parse(std::string(R"({"light_model": {"color_material": ")") + n.name + "\"}}");
    EXPECT_EQ(s.lightModel.colorMaterial.mode, n.value) << n.name;
  }
  const Scene s = parse(R"({"light_model": {"color_material": "ambient_and_diffuse"},
    "objects": [{"shape": {"type": "plane"}},
                {"shape": {"type": "plane"}, "color_material": "none"},
                {"shape": {"type": "plane"}, "color_material": {"mode": "specular", "face": "back"}, "color": [0.1, 0.2, 0.3]},
                {"shape": {"type": "plane"}, "color_material": {"mode": "emission"}, "color": [0.1, 0.2, 0.3, 0.4]}]})");
  EXPECT_EQ(glint::colorMaterialOf(s.objects[0], s.lightModel).mode, ColorMaterialMode::AmbientAndDiffuse);
  EXPECT_EQ(glint::colorMaterialOf(s.objects[1], s.lightModel).mode, ColorMaterialMode::None);
  EXPECT_EQ(s.objects[2].colorMaterial->mode, ColorMaterialMode::Specular);
  EXPECT_EQ(s.objects[2].colorMaterial->face, Face::Back);
  expectVec(s.objects[2].color, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
  EXPECT_EQ(s.objects[3].colorMaterial->mode, ColorMaterialMode::Emission);
  EXPECT_EQ(s.objects[3].colorMaterial->face, Face::FrontAndBack);
  expectVec(s.objects[3].color, glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
  // Errors: one line, the file and the JSON path.
  EXPECT_TRUE(Rejects(R"({"light_model": {"color_material": "diffuse_and_ambient"}})",
                      "/light_model/color_material: \"diffuse_and_ambient\" is not one of \"none\", \"ambient\", \"diffuse\", "
                      "\"ambient_and_diffuse\", \"specular\", \"emission\""));
  EXPECT_TRUE(Rejects(R"({"light_model": {"color_material": true}})", "/light_model/color_material: expected a mode name or an object"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "color_material": {"face": "back"}}]})",
                      "/objects/0/color_material/mode: missing"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "color_material": {"mode": "diffuse", "face": "both"}}]})",
                      "/objects/0/color_material/face: \"both\" is not one of \"front\", \"back\", \"front_and_back\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "color_material": {"mode": "diffuse", "side": "back"}}]})",
                      "/objects/0/color_material/side: unknown key"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "color": [1, 0]}]})", "/objects/0/color:"));
  const std::string e = errorOf(R"({"objects": [{"shape": {"type": "plane"}, "color_material": "red"}]})");
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_TRUE(Contains(e, "scene.json: /objects/0/color_material")) << e;
}

TEST(SceneJsonFields, OrthographicCamera) {
  Scene s = parse(R"({"camera": {"projection": "orthographic", "left": -6, "right": 6, "bottom": -4.5, "top": 4.5,
                                 "near": -10, "far": 10}})");
  EXPECT_EQ(s.camera.projection, glint::Projection::Orthographic);
  EXPECT_EQ(s.camera.left, -6.0f);
  EXPECT_EQ(s.camera.right, 6.0f);
  EXPECT_EQ(s.camera.bottom, -4.5f);
  EXPECT_EQ(s.camera.top, 4.5f);
  EXPECT_EQ(s.camera.near, -10.0f);  // negative near is legal for glOrtho
  EXPECT_EQ(s.camera.far, 10.0f);
}

TEST(SceneJsonFields, EightAndMoreLights) {
  std::string lights;
  for (int i = 0; i < 12; ++i) lights += std::string(i ? ", " : "") + "{\"position\": [" + std::to_string(i) + ", 1, 1, 1]}";
  Scene s = parse("{\"lights\": [" + lights + "]}");
  ASSERT_EQ(s.lights.size(), 12u);
  EXPECT_EQ(s.lights[11].position.x, 11.0f);
}

TEST(SceneJsonFields, SphereSubdivisionCounts) {
  EXPECT_EQ(parse(R"({"objects": [{"shape": {"type": "sphere", "subdivisions": 0}}]})").objects[0].mesh->triangleCount(), 4u);
  EXPECT_EQ(parse(R"({"objects": [{"shape": {"type": "sphere", "subdivisions": 3}}]})").objects[0].mesh->triangleCount(), 256u);
  EXPECT_EQ(parse(R"({"objects": [{"shape": {"type": "sphere", "subdivisions": 0, "base": "icosahedron"}}]})")
                .objects[0].mesh->triangleCount(), 20u);
  Scene plane = parse(R"({"objects": [{"shape": {"type": "plane", "size": [4, 2], "segments": 3}}]})");
  EXPECT_EQ(plane.objects[0].mesh->triangleCount(), 18u);
  EXPECT_EQ(plane.objects[0].mesh->positions.size(), 16u);
}

TEST(SceneJsonFields, Torus) {
  // Defaults: 48 wraps x 24 segments, two triangles per cell.
  EXPECT_EQ(parse(R"({"objects": [{"shape": {"type": "torus"}}]})").objects[0].mesh->triangleCount(), 2304u);
  Scene s = parse(R"({"objects": [{"shape": {"type": "torus", "major_radius": 2, "minor_radius": 0.5, "wraps": 3, "segments": 4}}]})");
  EXPECT_EQ(s.objects[0].mesh->triangleCount(), 24u);
  for (const glm::vec3& p : s.objects[0].mesh->positions) {
    float ring = std::sqrt(p.x * p.x + p.y * p.y);  // around the z axis
    EXPECT_NEAR(std::hypot(ring - 2.0f, p.z), 0.5f, 1e-5f);
  }
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "torus", "wraps": 2}}]})", "/objects/0/shape/wraps: 2 is outside [3, 65536]"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "torus", "segments": 65537}}]})", "/objects/0/shape/segments: 65537 is outside [3, 65536]"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "torus", "minor_radius": 0}}]})", "/objects/0/shape/minor_radius: 0 must be greater than 0"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "torus", "radius": 1}}]})", "/objects/0/shape/radius: unknown key \"radius\""));
  // Over the scene's triangle budget: refused before it is built (65536 * 65536 * 2 = 8589934592).
  std::string e = errorOf(R"({"objects": [{"shape": {"type": "torus", "wraps": 65536, "segments": 65536}}]})");
  EXPECT_TRUE(Contains(e, "scene.json: /objects: the scene's shapes need 8589934592 triangles, more than the limit of ")) << e;
}

TEST(SceneJsonFields, TriangleBudgetCountsEveryShapeBeforeBuildingAny) {
  // Three tetrahedron spheres at subdivision 10: 3 * 4 * 4^10 = 12582912 triangles, over the
  // 10,000,000 budget together though each alone fits. The check runs before any is built.
  std::string e = errorOf(R"({"objects": [{"shape": {"type": "sphere", "subdivisions": 10}},
                                          {"shape": {"type": "sphere", "subdivisions": 10}},
                                          {"shape": {"type": "sphere", "subdivisions": 10}}]})");
  EXPECT_TRUE(Contains(e, "scene.json: /objects: the scene's shapes need 12582912 triangles, more than the limit of 10000000")) << e;
}

TEST(SceneJsonFields, SphereFaceNormalsAreTheTrianglesNormals) {
  Scene s = parse(R"({"objects": [{"shape": {"type": "sphere", "subdivisions": 1, "normals": "face"}}]})");
  const glint::Mesh& m = *s.objects[0].mesh;
  ASSERT_EQ(m.triangleCount(), 16u);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    glm::vec3 a = m.positions[m.indices[t]], b = m.positions[m.indices[t + 1]], c = m.positions[m.indices[t + 2]];
    glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    EXPECT_GT(glm::dot(n, (a + b + c) / 3.0f), 0.0f) << "triangle " << t / 3 << " is not counter-clockwise from outside";
    for (int k = 0; k < 3; ++k) expectVec(m.normals[m.indices[t + std::size_t(k)]], n, 1e-5f);
  }
}

TEST(SceneJsonFields, MaterialNamedByPathEscapedKey) {
  // Material names are free text; in a JSON path "/" is written "~1" and "~" is "~0" (RFC 6901).
  EXPECT_TRUE(Rejects(R"({"materials": {"a/b~c": {"shine": 1}}})", "/materials/a~1b~0c/shine: unknown key \"shine\""));
  Scene s = parse(R"({"materials": {"a/b": {"shininess": 3}}, "objects": [{"shape": {"type": "plane"}, "material": "a/b"}]})");
  EXPECT_EQ(s.objects[0].material.shininess, 3.0f);
}

// --- transforms ---------------------------------------------------------------------------------

glm::mat4 objectTransform(const std::string& ops) {
  return parse("{\"objects\": [{\"shape\": {\"type\": \"plane\"}, \"transform\": " + ops + "}]}").objects.at(0).worldFromObject;
}

TEST(SceneJsonTransform, LastOpTouchesTheVerticesFirst) {
  // As glTranslate(1,0,0); glScale(2,2,2): the point is scaled, then translated.
  glm::mat4 m = objectTransform(R"([{"translate": [1, 0, 0]}, {"scale": [2, 2, 2]}])");
  expectVec(m * glm::vec4(1, 0, 0, 1), {3, 0, 0, 1}, 1e-6f);
  // The other order: translated, then scaled.
  glm::mat4 m2 = objectTransform(R"([{"scale": [2, 2, 2]}, {"translate": [1, 0, 0]}])");
  expectVec(m2 * glm::vec4(1, 0, 0, 1), {4, 0, 0, 1}, 1e-6f);
  // glRotate(90, z); glTranslate(1,0,0): the origin goes to (1,0,0), then rotates to (0,1,0).
  glm::mat4 m3 = objectTransform(R"([{"rotate": [90, 0, 0, 1]}, {"translate": [1, 0, 0]}])");
  expectVec(m3 * glm::vec4(0, 0, 0, 1), {0, 1, 0, 1}, 1e-6f);
  glm::mat4 m4 = objectTransform(R"([{"translate": [1, 0, 0]}, {"rotate": [90, 0, 0, 1]}])");
  expectVec(m4 * glm::vec4(1, 0, 0, 1), {1, 1, 0, 1}, 1e-6f);
}

TEST(SceneJsonTransform, RotateIsInDegreesAboutANormalizedAxis) {
  expectVec(objectTransform(R"([{"rotate": [90, 0, 0, 5]}])") * glm::vec4(1, 0, 0, 1), {0, 1, 0, 1}, 1e-6f);
  expectVec(objectTransform(R"([{"rotate": [180, 0, 0.25, 0]}])") * glm::vec4(1, 0, 0, 1), {-1, 0, 0, 1}, 1e-6f);
  // 120 degrees about (1,1,1) (any length) cycles the axes: x -> y -> z.
  expectVec(objectTransform(R"([{"rotate": [120, 3, 3, 3]}])") * glm::vec4(1, 0, 0, 1), {0, 1, 0, 1}, 1e-6f);
  // A rotation keeps lengths: the axis was normalized.
  glm::mat4 r = objectTransform(R"([{"rotate": [37, 1, 2, 3]}])");
  EXPECT_NEAR(glm::length(glm::vec3(r * glm::vec4(1, 0, 0, 0))), 1.0f, 1e-6f);
}

TEST(SceneJsonTransform, ScaleAndColumnMajorMatrix) {
  expectVec(objectTransform(R"([{"scale": [2, 3, 4]}])") * glm::vec4(1, 1, 1, 1), {2, 3, 4, 1});
  // Column-major like glMultMatrixf: elements 12..14 are the translation.
  const std::string translate567 = R"({"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1]})";
  expectVec(objectTransform("[" + translate567 + "]") * glm::vec4(0, 0, 0, 1), {5, 6, 7, 1});
  expectVec(objectTransform("[" + translate567 + R"(, {"scale": [2, 2, 2]}])") * glm::vec4(1, 0, 0, 1), {7, 6, 7, 1});
  EXPECT_EQ(objectTransform("[]"), glm::mat4(1.0f));
}

TEST(SceneJsonTransform, LightTransformIsStoredForItsFrame) {
  Scene s = parse(R"({"lights": [{"frame": "world", "position": [0, 0, 0, 1],
                                  "transform": [{"translate": [0, 4, 0]}, {"rotate": [90, 1, 0, 0]}]}]})");
  const glint::Light& l = s.lights.at(0);
  EXPECT_EQ(l.frame, glint::LightFrame::World);
  expectVec(l.transform * glm::vec4(0, 0, 0, 1), {0, 4, 0, 1}, 1e-6f);
  expectVec(l.transform * glm::vec4(0, 0, -1, 0), {0, 1, 0, 0}, 1e-6f);
}

TEST(SceneJsonTransform, Errors) {
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": [{"skew": [1, 2, 3]}]}]})",
                      "/objects/0/transform/0/skew: unknown transform op \"skew\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": [{"translate": [1, 2, 3], "scale": [1, 1, 1]}]}]})",
                      "/objects/0/transform/0: a transform op has exactly one key"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": [{}]}]})",
                      "/objects/0/transform/0: a transform op has exactly one key"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": [{"rotate": [90, 0, 0, 0]}]}]})",
                      "/objects/0/transform/0/rotate: the rotation axis must not be zero"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": [{"rotate": [90, 0, 1]}]}]})",
                      "/objects/0/transform/0/rotate: expected 4 numbers, got 3"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": [{"translate": [1, 2]}]}]})",
                      "/objects/0/transform/0/translate: expected 3 numbers, got 2"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": [{"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0]}]}]})",
                      "/objects/0/transform/0/matrix: expected 16 numbers, got 15"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": {"translate": [1, 2, 3]}}]})",
                      "/objects/0/transform: expected an array of transform ops, got an object"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "transform": [{"scale": [1e30, 1e30, 1e30]}, {"scale": [1e30, 1e30, 1e30]}]}]})",
                      "/objects/0/transform: the transform overflows"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"transform": [{"turn": [1, 0, 0]}]}]})",
                      "/lights/0/transform/0/turn: unknown transform op \"turn\""));
}

// --- unknown and duplicate keys ---------------------------------------------------------------

TEST(SceneJsonKeys, UnknownKeyAtTopLevel) {
  std::string e = errorOf(R"({"imagee": {}})");
  EXPECT_TRUE(Contains(e, "scene.json: /imagee: unknown key \"imagee\" (expected one of: image, camera, render, "
                          "light_model, fog, materials, lights, objects, gltf)"));
}

TEST(SceneJsonKeys, UnknownKeyNested) {
  EXPECT_TRUE(Rejects(R"({"image": {"widht": 10}})", "/image/widht: unknown key \"widht\" (expected one of: width, height, background, encoding, exposure, exr)"));
  EXPECT_TRUE(Rejects(R"({"render": {"shade": "flat"}})", "/render/shade: unknown key \"shade\""));
  EXPECT_TRUE(Rejects(R"({"light_model": {"twoside": true}})", "/light_model/twoside: unknown key \"twoside\""));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"shinyness": 3}}})", "/materials/m/shinyness: unknown key \"shinyness\""));
  EXPECT_TRUE(Rejects(R"({"lights": [{}, {"spot_cuttoff": 30}]})", "/lights/1/spot_cuttoff: unknown key \"spot_cuttoff\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "matrial": "m"}]})", "/objects/0/matrial: unknown key \"matrial\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "radus": 2}}]})", "/objects/0/shape/radus: unknown key \"radus\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "segments": 2}}]})", "/objects/0/shape/segments: unknown key \"segments\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane", "radius": 2}}]})", "/objects/0/shape/radius: unknown key \"radius\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "material": {"diffuse": [1, 1, 1], "glow": 1}}]})",
                      "/objects/0/material/glow: unknown key \"glow\""));
  // Camera keys depend on the projection: fovy means nothing to an orthographic camera.
  EXPECT_TRUE(Rejects(R"({"camera": {"projection": "orthographic", "fovy": 30}})", "/camera/fovy: unknown key \"fovy\""));
  EXPECT_TRUE(Rejects(R"({"camera": {"left": -1}})", "/camera/left: unknown key \"left\""));
}

TEST(SceneJsonKeys, DuplicateKey) {
  EXPECT_TRUE(Rejects(R"({"image": {"width": 10}, "image": {"width": 20}})", "/image: duplicate key \"image\""));
  EXPECT_TRUE(Rejects(R"({"image": {"width": 10, "width": 20}})", "/image/width: duplicate key \"width\""));
  EXPECT_TRUE(Rejects(R"({"lights": [{}, {"position": [0, 0, 1, 0], "position": [1, 0, 0, 0]}]})",
                      "/lights/1/position: duplicate key \"position\""));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {}, "m": {}}})", "/materials/m: duplicate key \"m\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}}, {"shape": {"type": "plane", "type": "sphere"}}]})",
                      "/objects/1/shape/type: duplicate key \"type\""));
  // The same key in different objects is fine.
  EXPECT_NO_THROW(parse(R"({"lights": [{"position": [0, 0, 1, 0]}, {"position": [1, 0, 0, 0]}]})"));
}

// --- types and lengths --------------------------------------------------------------------------

// render.polygon_mode: one mode for both faces, or each face apart (an omitted face keeps fill).
TEST(SceneJson, PolygonMode) {
  using glint::PolygonMode;
  auto modes = [](std::string_view text) { return parse(text).render.polygonMode; };
  EXPECT_EQ(modes(R"({"render": {"polygon_mode": "line"}})"), (glint::PolygonModes{PolygonMode::Line, PolygonMode::Line}));
  EXPECT_EQ(modes(R"({"render": {"polygon_mode": "point"}})"), (glint::PolygonModes{PolygonMode::Point, PolygonMode::Point}));
  EXPECT_EQ(modes(R"({"render": {"polygon_mode": "fill"}})"), glint::PolygonModes{});
  EXPECT_EQ(modes(R"({"render": {"polygon_mode": {"front": "line", "back": "point"}}})"),
            (glint::PolygonModes{PolygonMode::Line, PolygonMode::Point}));
  EXPECT_EQ(modes(R"({"render": {"polygon_mode": {"back": "line"}}})"), (glint::PolygonModes{PolygonMode::Fill, PolygonMode::Line}));
  EXPECT_EQ(modes(R"({"render": {"polygon_mode": {}}})"), glint::PolygonModes{});
  EXPECT_TRUE(Rejects(R"({"render": {"polygon_mode": "wire"}})",
                      "/render/polygon_mode: \"wire\" is not one of \"fill\", \"line\", \"point\""));
  EXPECT_TRUE(Rejects(R"({"render": {"polygon_mode": {"front": "lines"}}})",
                      "/render/polygon_mode/front: \"lines\" is not one of \"fill\", \"line\", \"point\""));
  EXPECT_TRUE(Rejects(R"({"render": {"polygon_mode": {"front": "line", "side": "back"}}})",
                      "/render/polygon_mode/side: unknown key \"side\""));
  EXPECT_TRUE(Rejects(R"({"render": {"polygon_mode": 1}})",
                      "/render/polygon_mode: expected a string (\"fill\", \"line\" or \"point\") or an object with front and back, got a number"));
  EXPECT_TRUE(Rejects(R"({"render": {"polygon_mode": {"back": true}}})", "/render/polygon_mode/back: expected a string, got a boolean"));
  // The message is one line.
  EXPECT_EQ(errorOf(R"({"render": {"polygon_mode": "wire"}})").find('\n'), std::string::npos);
}

TEST(SceneJsonTypes, WrongTypes) {
  EXPECT_TRUE(Rejects("[]", "/: expected an object, got an array"));
  EXPECT_TRUE(Rejects(R"({"image": []})", "/image: expected an object, got an array"));
  EXPECT_TRUE(Rejects(R"({"image": {"width": "512"}})", "/image/width: expected a number, got a string"));
  EXPECT_TRUE(Rejects(R"({"image": {"height": true}})", "/image/height: expected a number, got a boolean"));
  EXPECT_TRUE(Rejects(R"({"image": {"background": "black"}})", "/image/background: expected an array of numbers, got a string"));
  EXPECT_TRUE(Rejects(R"({"image": {"encoding": "gamma"}})", "/image/encoding: \"gamma\" is not one of \"linear\", \"srgb\""));
  EXPECT_TRUE(Rejects(R"({"camera": {"projection": "fisheye"}})", "/camera/projection: \"fisheye\" is not one of \"perspective\", \"orthographic\""));
  EXPECT_TRUE(Rejects(R"({"camera": {"fovy": null}})", "/camera/fovy: expected a number, got null"));
  EXPECT_TRUE(Rejects(R"({"render": {"shading": "smooth"}})", "/render/shading: \"smooth\" is not one of \"flat\", \"gouraud\", \"phong\""));
  EXPECT_TRUE(Rejects(R"({"render": {"reflection": "cook-torrance"}})", "/render/reflection: \"cook-torrance\" is not one of \"blinn-phong\", \"phong\", \"ggx\""));
  EXPECT_TRUE(Rejects(R"({"render": {"cull": true}})", "/render/cull: expected a string, got a boolean"));
  EXPECT_TRUE(Rejects(R"({"light_model": {"local_viewer": 1}})", "/light_model/local_viewer: expected true or false, got a number"));
  EXPECT_TRUE(Rejects(R"({"light_model": {"two_side": "yes"}})", "/light_model/two_side: expected true or false, got a string"));
  EXPECT_TRUE(Rejects(R"({"light_model": {"color_control": "separate"}})", "/light_model/color_control: \"separate\" is not one of \"single\", \"separate_specular\""));
  EXPECT_TRUE(Rejects(R"({"materials": []})", "/materials: expected an object, got an array"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": [1, 2, 3]}})", "/materials/m: expected an object, got an array"));
  EXPECT_TRUE(Rejects(R"({"lights": {}})", "/lights: expected an array of lights, got an object"));
  EXPECT_TRUE(Rejects(R"({"lights": [[0, 0, 1, 0]]})", "/lights/0: expected an object, got an array"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"frame": "object"}]})", "/lights/0/frame: \"object\" is not one of \"eye\", \"world\""));
  EXPECT_TRUE(Rejects(R"({"lights": [{"enabled": "no"}]})", "/lights/0/enabled: expected true or false, got a string"));
  EXPECT_TRUE(Rejects(R"({"objects": {}})", "/objects: expected an array of objects, got an object"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": "sphere"}]})", "/objects/0/shape: expected an object, got a string"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": 3}}]})", "/objects/0/shape/type: expected a string, got a number"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "base": "cube"}}]})",
                      "/objects/0/shape/base: \"cube\" is not one of \"tetrahedron\", \"icosahedron\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "normals": "smooth"}}]})",
                      "/objects/0/shape/normals: \"smooth\" is not one of \"vertex\", \"face\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "material": 7}]})",
                      "/objects/0/material: expected a material name or an inline material object, got a number"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "shading": "wire"}]})",
                      "/objects/0/shading: \"wire\" is not one of \"flat\", \"gouraud\", \"phong\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "name": 1}]})", "/objects/0/name: expected a string, got a number"));
}

TEST(SceneJsonTypes, WrongArrayLengths) {
  EXPECT_TRUE(Rejects(R"({"camera": {"eye": [0, 5]}})", "/camera/eye: expected 3 numbers, got 2"));
  EXPECT_TRUE(Rejects(R"({"camera": {"up": [0, 1, 0, 0]}})", "/camera/up: expected 3 numbers, got 4"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"position": [0, 0, 1]}]})", "/lights/0/position: expected 4 numbers, got 3"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"spot_direction": [0, -1]}]})", "/lights/0/spot_direction: expected 3 numbers, got 2"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"attenuation": [1, 0]}]})", "/lights/0/attenuation: expected 3 numbers, got 2"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane", "size": [1, 2, 3]}}]})", "/objects/0/shape/size: expected 2 numbers, got 3"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"position": [0, "a", 1, 0]}]})", "/lights/0/position/1: expected a number, got a string"));
}

TEST(SceneJsonTypes, ColorsTakeThreeOrFourComponents) {
  EXPECT_NO_THROW(parse(R"({"light_model": {"ambient": [0.1, 0.2, 0.3]}})"));
  EXPECT_NO_THROW(parse(R"({"light_model": {"ambient": [0.1, 0.2, 0.3, 0.4]}})"));
  EXPECT_TRUE(Rejects(R"({"light_model": {"ambient": [0.1, 0.2]}})", "/light_model/ambient: expected 3 or 4 numbers, got 2"));
  EXPECT_TRUE(Rejects(R"({"image": {"background": [0, 0, 0, 1, 0]}})", "/image/background: expected 3 or 4 numbers, got 5"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"diffuse": []}}})", "/materials/m/diffuse: expected 3 or 4 numbers, got 0"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"specular": [1, 1, "1"]}]})", "/lights/0/specular/2: expected a number, got a string"));
  // OpenGL accepts any colour value (it clamps after lighting): negative and over-one colours are fine.
  Scene s = parse(R"({"lights": [{"diffuse": [2, -0.5, 1]}]})");
  expectVec(s.lights[0].diffuse, {2, -0.5f, 1, 1});
}

// --- non-finite and out-of-float-range numbers ------------------------------------------------

TEST(SceneJsonNumbers, ValueTooLargeForFloat) {
  EXPECT_TRUE(Rejects(R"({"image": {"background": [1e39, 0, 0]}})", "/image/background/0: 1e+39 does not fit a 32-bit float"));
  EXPECT_TRUE(Rejects(R"({"camera": {"eye": [0, 0, -1e300]}})", "/camera/eye/2: -1e+300 does not fit a 32-bit float"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"position": [0, 0, 1, 3.5e38]}]})", "/lights/0/position/3: 3.5e+38 does not fit a 32-bit float"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"shininess": 1e39}}})", "/materials/m/shininess: 1e+39 is outside [0, 128]"));
}

// JSON cannot spell NaN or Infinity; 1e400 is valid JSON syntax that overflows a double to infinity.
// It must be a scene error naming the file (and where it is), not some other exception.
TEST(SceneJsonNumbers, OverflowToInfinityIsASceneError) {
  for (const char* text : {R"({"image": {"background": [1e400, 0, 0]}})", R"({"image": {"width": 1e400}})",
                           R"({"lights": [{"position": [0, 0, -1e400, 0]}]})"}) {
    std::string e = errorOf(text);
    EXPECT_TRUE(Contains(e, "scene.json: ")) << text;
    EXPECT_TRUE(Contains(e, "1e400")) << text;
    EXPECT_EQ(e.find("<not a glint::Error"), std::string::npos) << text;
  }
}

TEST(SceneJsonNumbers, NanAndInfinityLiteralsAreSyntaxErrors) {
  EXPECT_TRUE(Contains(errorOf(R"({"image": {"width": NaN}})"), "scene.json: line 1, column "));
  EXPECT_TRUE(Contains(errorOf(R"({"image": {"width": Infinity}})"), "scene.json: line 1, column "));
}

// Numbers in messages are shown as the user wrote them, not as their nearest float printed to
// ten digits ("0.1", not "0.1000000015").
TEST(SceneJsonNumbers, MessagesShowNumbersAsWritten) {
  EXPECT_TRUE(Rejects(R"({"camera": {"far": 0.05}})", "/camera/far: 0.05 must be greater than near (0.1)"));
  EXPECT_TRUE(Rejects(R"({"camera": {"near": 0.3, "far": 0.2}})", "/camera/far: 0.2 must be greater than near (0.3)"));
  EXPECT_TRUE(Rejects(R"({"camera": {"fovy": 180.1}})", "/camera/fovy: 180.1 must be in (0, 180) degrees"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"attenuation": [1, -0.1, 0]}]})", "/lights/0/attenuation/1: -0.1 is negative"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane", "size": [-0.3, 1]}}]})",
                      "/objects/0/shape/size/0: -0.3 must be greater than 0"));
}

// --- ranges -------------------------------------------------------------------------------------

TEST(SceneJsonRanges, SpotCutoff) {
  std::string e = errorOf(R"({"lights": [{"spot_cutoff": 95}]})");
  EXPECT_EQ(e, "scene.json: /lights/0/spot_cutoff: 95 is outside [0, 90] and is not 180");
  try {
    parse(R"({"lights": [{"spot_cutoff": 95}]})");
    FAIL() << "no error";
  } catch (const Error& err) {
    EXPECT_EQ(err.file(), "scene.json");
    EXPECT_EQ(err.where(), "/lights/0/spot_cutoff");
    EXPECT_EQ(err.message(), "95 is outside [0, 90] and is not 180");
    EXPECT_EQ(err.kind(), glint::ErrorKind::Scene);
  }
  EXPECT_TRUE(Rejects(R"({"lights": [{}, {"spot_cutoff": -1}]})", "/lights/1/spot_cutoff: -1 is outside [0, 90] and is not 180"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"spot_cutoff": 90.5}]})", "/lights/0/spot_cutoff: 90.5 is outside [0, 90] and is not 180"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"spot_cutoff": 179.9}]})", "/lights/0/spot_cutoff: 179.9 is outside [0, 90] and is not 180"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"spot_cutoff": 181}]})", "/lights/0/spot_cutoff: 181 is outside [0, 90] and is not 180"));
  EXPECT_EQ(parse(R"({"lights": [{"spot_cutoff": 180}]})").lights[0].spotCutoff, 180.0f);
  EXPECT_EQ(parse(R"({"lights": [{"spot_cutoff": 90}]})").lights[0].spotCutoff, 90.0f);
  EXPECT_EQ(parse(R"({"lights": [{"spot_cutoff": 0}]})").lights[0].spotCutoff, 0.0f);
}

TEST(SceneJsonRanges, SpotExponentAndShininess) {
  EXPECT_TRUE(Rejects(R"({"lights": [{"spot_exponent": 128.5}]})", "/lights/0/spot_exponent: 128.5 is outside [0, 128]"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"spot_exponent": -1}]})", "/lights/0/spot_exponent: -1 is outside [0, 128]"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"shininess": 129}}})", "/materials/m/shininess: 129 is outside [0, 128]"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"shininess": -0.5}}})", "/materials/m/shininess: -0.5 is outside [0, 128]"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "material": {"shininess": 200}}]})",
                      "/objects/0/material/shininess: 200 is outside [0, 128]"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "back_material": {"shininess": 200}}]})",
                      "/objects/0/back_material/shininess: 200 is outside [0, 128]"));
  EXPECT_EQ(parse(R"({"lights": [{"spot_exponent": 128}]})").lights[0].spotExponent, 128.0f);
  EXPECT_EQ(parse(R"({"materials": {"m": {"shininess": 128}}})").materials.at("m").shininess, 128.0f);
  EXPECT_EQ(parse(R"({"materials": {"m": {"shininess": 0}}})").materials.at("m").shininess, 0.0f);
}

TEST(SceneJsonRanges, Attenuation) {
  EXPECT_TRUE(Rejects(R"({"lights": [{"attenuation": [1, -0.5, 0]}]})", "/lights/0/attenuation/1: -0.5 is negative"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"attenuation": [-1, 0, 0]}]})", "/lights/0/attenuation/0: -1 is negative"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"attenuation": [1, 0, -2]}]})", "/lights/0/attenuation/2: -2 is negative"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"attenuation": [0, 0, 0]}]})", "/lights/0/attenuation: the attenuation factors must not all be zero"));
  expectVec(parse(R"({"lights": [{"attenuation": [0, 0, 1]}]})").lights[0].attenuation, {0, 0, 1});
}

TEST(SceneJsonRanges, LightDirections) {
  EXPECT_TRUE(Rejects(R"({"lights": [{"position": [0, 0, 0, 0]}]})", "/lights/0/position: a directional light (w = 0) needs a non-zero direction"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"spot_direction": [0, 0, 0]}]})", "/lights/0/spot_direction: the spot direction must not be zero"));
  EXPECT_NO_THROW(parse(R"({"lights": [{"position": [0, 0, 0, 1]}]})"));  // a point light at the origin is fine
}

TEST(SceneJsonRanges, ImageSize) {
  EXPECT_TRUE(Rejects(R"({"image": {"width": 0}})", "/image/width: 0 is outside [1, 16384]"));
  EXPECT_TRUE(Rejects(R"({"image": {"width": 16385}})", "/image/width: 16385 is outside [1, 16384]"));
  EXPECT_TRUE(Rejects(R"({"image": {"height": 0}})", "/image/height: 0 is outside [1, 16384]"));
  EXPECT_TRUE(Rejects(R"({"image": {"height": -4}})", "/image/height: -4 is outside [1, 16384]"));
  EXPECT_TRUE(Rejects(R"({"image": {"height": 16385}})", "/image/height: 16385 is outside [1, 16384]"));
  EXPECT_TRUE(Rejects(R"({"image": {"width": 100.5}})", "/image/width: 100.5 must be an integer"));
  Scene s = parse(R"({"image": {"width": 16384, "height": 1}})");
  EXPECT_EQ(s.image.width, 16384);
  EXPECT_EQ(s.image.height, 1);
  EXPECT_EQ(parse(R"({"image": {"width": 64.0}})").image.width, 64);  // an integral value written as a float
}

TEST(SceneJsonRanges, ShapeSizes) {
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "subdivisions": 11}}]})",
                      "/objects/0/shape/subdivisions: 11 is outside [0, 10]"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "subdivisions": -1}}]})",
                      "/objects/0/shape/subdivisions: -1 is outside [0, 10]"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "subdivisions": 2.5}}]})",
                      "/objects/0/shape/subdivisions: 2.5 must be an integer"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "radius": 0}}]})", "/objects/0/shape/radius: 0 must be greater than 0"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "radius": -1}}]})", "/objects/0/shape/radius: -1 must be greater than 0"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane", "size": [1, 0]}}]})", "/objects/0/shape/size/1: 0 must be greater than 0"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane", "segments": 0}}]})", "/objects/0/shape/segments: 0 is outside [1, 4096]"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane", "segments": 4097}}]})", "/objects/0/shape/segments: 4097 is outside [1, 4096]"));
}

// --- camera -------------------------------------------------------------------------------------

TEST(SceneJsonCamera, PerspectiveNearAndFar) {
  EXPECT_TRUE(Rejects(R"({"camera": {"near": 0}})", "/camera/near: 0 must be greater than 0 for a perspective camera"));
  EXPECT_TRUE(Rejects(R"({"camera": {"near": -1, "far": 10}})", "/camera/near: -1 must be greater than 0 for a perspective camera"));
  EXPECT_TRUE(Rejects(R"({"camera": {"near": 2, "far": 2}})", "/camera/far: 2 must be greater than near (2)"));
  EXPECT_TRUE(Rejects(R"({"camera": {"near": 2, "far": 1}})", "/camera/far: 1 must be greater than near (2)"));
  EXPECT_NO_THROW(parse(R"({"camera": {"near": 0.001, "far": 0.002}})"));
}

TEST(SceneJsonCamera, PerspectiveFovyAndAspect) {
  EXPECT_TRUE(Rejects(R"({"camera": {"fovy": 0}})", "/camera/fovy: 0 must be in (0, 180) degrees"));
  EXPECT_TRUE(Rejects(R"({"camera": {"fovy": 180}})", "/camera/fovy: 180 must be in (0, 180) degrees"));
  EXPECT_TRUE(Rejects(R"({"camera": {"aspect": 0}})", "/camera/aspect: 0 must be greater than 0"));
  EXPECT_TRUE(Rejects(R"({"camera": {"aspect": -2}})", "/camera/aspect: -2 must be greater than 0"));
  EXPECT_EQ(parse(R"({"camera": {"fovy": 179}})").camera.fovy, 179.0f);
}

TEST(SceneJsonCamera, OrthographicPlanes) {
  EXPECT_TRUE(Rejects(R"({"camera": {"projection": "orthographic", "near": 1, "far": 1}})", "/camera/far: near and far must differ (glOrtho)"));
  EXPECT_TRUE(Rejects(R"({"camera": {"projection": "orthographic", "left": 2, "right": 2}})", "/camera/right: left and right must differ (glOrtho)"));
  EXPECT_TRUE(Rejects(R"({"camera": {"projection": "orthographic", "bottom": -3, "top": -3}})", "/camera/top: bottom and top must differ (glOrtho)"));
  // As glOrtho: negative near, far before near and mirrored planes are all legal.
  EXPECT_NO_THROW(parse(R"({"camera": {"projection": "orthographic", "near": -5, "far": -10}})"));
  EXPECT_NO_THROW(parse(R"({"camera": {"projection": "orthographic", "left": 1, "right": -1, "near": 0, "far": 1}})"));
}

TEST(SceneJsonCamera, EyeCenterUp) {
  EXPECT_TRUE(Rejects(R"({"camera": {"eye": [1, 2, 3], "center": [1, 2, 3]}})", "/camera/center: the camera's center must differ from its eye"));
  EXPECT_TRUE(Rejects(R"({"camera": {"eye": [0, 0, 0]}})", "/camera/center: the camera's center must differ from its eye"));
  EXPECT_TRUE(Rejects(R"({"camera": {"eye": [0, 5, 0]}})", "/camera/up: the up vector must not be zero or parallel to the viewing direction"));
  EXPECT_TRUE(Rejects(R"({"camera": {"up": [0, 0, 0]}})", "/camera/up: the up vector must not be zero or parallel to the viewing direction"));
  EXPECT_NO_THROW(parse(R"({"camera": {"eye": [0, 5, 0], "up": [0, 0, -1]}})"));
}

// --- materials and objects ------------------------------------------------------------------------

TEST(SceneJsonObjects, UndefinedMaterialName) {
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "material": "gold"}]})",
                      "/objects/0/material: material \"gold\" is not defined in /materials"));
  EXPECT_TRUE(Rejects(R"({"materials": {"gold": {}}, "objects": [{"shape": {"type": "plane"}, "material": "gold", "back_material": "silver"}]})",
                      "/objects/0/back_material: material \"silver\" is not defined in /materials"));
  // Material names are case sensitive.
  EXPECT_TRUE(Rejects(R"({"materials": {"gold": {}}, "objects": [{"shape": {"type": "plane"}, "material": "Gold"}]})",
                      "/objects/0/material: material \"Gold\" is not defined in /materials"));
}

TEST(SceneJsonObjects, MaterialsMayFollowObjectsInTheFile) {
  Scene s = parse(R"({"objects": [{"shape": {"type": "plane"}, "material": "m"}], "materials": {"m": {"diffuse": [0, 1, 0]}}})");
  expectVec(s.objects[0].material.diffuse, {0, 1, 0, 1});
}

TEST(SceneJsonObjects, ShapeErrors) {
  EXPECT_TRUE(Rejects(R"({"objects": [{}]})", "/objects/0/shape: missing: every object needs a shape"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {}}]})", "/objects/0/shape/type: missing: the shape's type"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "dodecahedron"}}]})", "/objects/0/shape/type: unknown shape type \"dodecahedron\""));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "mesh"}}]})", "/objects/0/shape/path: missing: the model file to load"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "mesh", "path": "bunny.stl"}}]})",
                      "/objects/0/shape/path: unsupported model format \".stl\" (supported: .obj, .gltf, .glb)"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "mesh", "path": "m.obj", "normals": "smooth"}}]})",
                      "/objects/0/shape/normals: \"smooth\" is not one of \"file\", \"face\", \"averaged\""));
}

TEST(SceneJsonObjects, ShadingOverride) {
  Scene s = parse(R"({"render": {"shading": "flat"}, "objects": [{"shape": {"type": "plane"}, "shading": "phong"}, {"shape": {"type": "plane"}}]})");
  ASSERT_TRUE(s.objects[0].shading.has_value());
  EXPECT_EQ(*s.objects[0].shading, glint::Shading::Phong);
  EXPECT_FALSE(s.objects[1].shading.has_value());
  EXPECT_EQ(s.render.shading, glint::Shading::Flat);
}

// --- meshes ---------------------------------------------------------------------------------------

constexpr std::string_view kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST(SceneJsonMesh, PathIsRelativeToTheSceneFile) {
  fs::path dir = freshDir();
  fs::create_directories(dir / "models");
  writeFile(dir / "models" / "tri.obj", kTriangleObj);
  writeFile(dir / "scene.json", R"({"objects": [{"shape": {"type": "mesh", "path": "models/tri.obj"}}]})");
  // loadScene resolves against the scene's directory, whatever the current directory is.
  Scene s = glint::loadScene(dir / "scene.json");
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].mesh->triangleCount(), 1u);
  // parseScene resolves against the base directory it is given.
  Scene s2 = parse(R"({"objects": [{"shape": {"type": "mesh", "path": "tri.obj", "normals": "face"}}]})", dir / "models");
  EXPECT_EQ(s2.objects[0].mesh->triangleCount(), 1u);
  expectVec(s2.objects[0].mesh->normals[0], {0, 0, 1});
}

TEST(SceneJsonMesh, MissingMeshNamesThePathTried) {
  fs::path dir = freshDir();
  std::string e = errorOf(R"({"objects": [{"shape": {"type": "mesh", "path": "models/missing.obj"}}]})", dir);
  EXPECT_TRUE(Contains(e, (dir / "models" / "missing.obj").string() + ": no such file")) << e;
  EXPECT_TRUE(Contains(e, "scene.json")) << e;
  EXPECT_TRUE(Contains(e, "/objects/0/shape/path")) << e;
}

TEST(SceneJsonMesh, MeshThatIsADirectory) {
  fs::path dir = freshDir();
  fs::create_directories(dir / "dir.obj");
  std::string e = errorOf(R"({"objects": [{"shape": {"type": "mesh", "path": "dir.obj"}}]})", dir);
  EXPECT_TRUE(Contains(e, (dir / "dir.obj").string() + ": is a directory")) << e;
}

TEST(SceneJsonMesh, ObjErrorsKeepTheirLineAndNameTheSceneEntry) {
  fs::path dir = freshDir();
  writeFile(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  std::string e = errorOf(R"({"objects": [{"shape": {"type": "plane"}}, {"shape": {"type": "mesh", "path": "bad.obj"}}]})", dir);
  EXPECT_TRUE(Contains(e, (dir / "bad.obj").string() + ": line 3: vertex index 9 refers to no vertex (2 defined so far)")) << e;
  EXPECT_TRUE(Contains(e, "(loaded by scene.json at /objects/1/shape/path)")) << e;
}

TEST(SceneJsonMesh, TheSameFileIsLoadedOncePerNormalsMode) {
  fs::path dir = freshDir();
  writeFile(dir / "tri.obj", kTriangleObj);
  Scene s = parse(R"({"objects": [{"shape": {"type": "mesh", "path": "tri.obj"}}, {"shape": {"type": "mesh", "path": "./tri.obj"}},
                                  {"shape": {"type": "mesh", "path": "tri.obj", "normals": "averaged"}}]})", dir);
  EXPECT_EQ(s.objects[0].mesh.get(), s.objects[1].mesh.get());
  EXPECT_NE(s.objects[0].mesh.get(), s.objects[2].mesh.get());
}

// --- JSON syntax --------------------------------------------------------------------------------

TEST(SceneJsonSyntax, ErrorsGiveLineAndColumn) {
  // The stray comma is on line 2, column 13.
  std::string e = errorOf("{\n  \"image\": {,}\n}");
  EXPECT_TRUE(Contains(e, "scene.json: line 2, column 13: invalid JSON: ")) << e;
  // A missing comma between members: the column is where the offending token ends (the key
  // "camera" on line 3 spans columns 3 to 10).
  e = errorOf("{\n  \"image\": {}\n  \"camera\": {}\n}");
  EXPECT_TRUE(Contains(e, "scene.json: line 3, column 10: invalid JSON: ")) << e;
  // A trailing comma in an array: the "]" on line 1, column 28.
  e = errorOf(R"({"lights": [{"enabled": 1},]})");
  EXPECT_TRUE(Contains(e, "scene.json: line 1, column 28: invalid JSON: ")) << e;
  // Truncated file.
  e = errorOf("{\"image\": {\"width\": 10}");
  EXPECT_TRUE(Contains(e, "scene.json: line 1, column ")) << e;
  EXPECT_TRUE(Contains(e, "invalid JSON")) << e;
  // Empty file and comments (JSON has none).
  EXPECT_TRUE(Contains(errorOf(""), "scene.json: line 1, column 1: invalid JSON: ")) << errorOf("");
  EXPECT_TRUE(Contains(errorOf("{\n// comment\n}"), "scene.json: line 2, column 1: invalid JSON: ")) << errorOf("{\n// comment\n}");
}

TEST(SceneJsonSyntax, ErrorIsOneLine) {
  std::string e = errorOf("{\n\n  \"image\": {\"width\": 10\n\n\n");
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  EXPECT_TRUE(Contains(e, "scene.json: line ")) << e;
}

TEST(SceneJsonFile, MissingSceneFile) {
  fs::path dir = freshDir();
  try {
    glint::loadScene(dir / "nope.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "nope.json").string() + ": no such file");
    EXPECT_EQ(e.kind(), glint::ErrorKind::Scene);
  }
}

TEST(SceneJsonFile, ErrorsNameTheFileAsGiven) {
  fs::path dir = freshDir();
  writeFile(dir / "s.json", R"({"lights": [{"spot_cutoff": 95}]})");
  try {
    glint::loadScene(dir / "s.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "s.json").string() + ": /lights/0/spot_cutoff: 95 is outside [0, 90] and is not 180");
  }
}

// Every example scene that ships in scenes/ must be valid.
TEST(SceneJsonFile, ExampleScenesParse) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(GLINT_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    EXPECT_NO_THROW({
      Scene s = glint::loadScene(entry.path());
      EXPECT_FALSE(s.objects.empty()) << entry.path();
    }) << entry.path();
  }
  EXPECT_GE(count, 2);
}

TEST(SceneJsonFile, MaterialsDemoIsTheClassicOne) {
  Scene s = glint::loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / "materials.json");
  ASSERT_EQ(s.objects.size(), 12u);
  ASSERT_EQ(s.lights.size(), 1u);
  expectVec(s.lights[0].position, {0, 3, 2, 0});
  expectVec(s.lights[0].ambient, {0, 0, 0, 1});
  expectVec(s.lights[0].diffuse, {1, 1, 1, 1});
  expectVec(s.lights[0].specular, {1, 1, 1, 1});
  expectVec(s.lightModel.ambient, {0.4f, 0.4f, 0.4f, 1});
  EXPECT_FALSE(s.lightModel.localViewer);
  EXPECT_EQ(s.camera.projection, glint::Projection::Orthographic);
  const glm::vec4 rowAmbient[3] = {{0, 0, 0, 1}, {0.7f, 0.7f, 0.7f, 1}, {0.8f, 0.8f, 0.2f, 1}};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) {
      const glint::Object& o = s.objects[std::size_t(r * 4 + c)];
      SCOPED_TRACE(o.name);
      expectVec(o.material.ambient, rowAmbient[r]);
      expectVec(o.material.diffuse, {0.1f, 0.5f, 0.8f, 1});
      expectVec(o.material.specular, c == 1 || c == 2 ? glm::vec4(1, 1, 1, 1) : glm::vec4(0, 0, 0, 1));
      EXPECT_EQ(o.material.shininess, c == 1 ? 5.0f : c == 2 ? 100.0f : 0.0f);
      expectVec(o.material.emission, c == 3 ? glm::vec4(0.3f, 0.2f, 0.2f, 1) : glm::vec4(0, 0, 0, 1));
      // Row r is above row r + 1, column c left of column c + 1.
      glm::vec4 centre = o.worldFromObject * glm::vec4(0, 0, 0, 1);
      EXPECT_FLOAT_EQ(centre.x, -3.75f + 2.5f * float(c));
      EXPECT_FLOAT_EQ(centre.y, 3.0f - 3.0f * float(r));
    }
}

}  // namespace

namespace {

// Every ```json example in docs/scene-format.md is a complete, valid scene (mesh paths resolve
// against scenes/, where the example models live).
TEST(SceneJsonDocs, EveryJsonExampleParses) {
  std::ifstream in(fs::path(GLINT_SOURCE_DIR) / "docs" / "scene-format.md");
  ASSERT_TRUE(in.good());
  std::string line, block;
  bool inJson = false;
  int examples = 0, lineNo = 0, start = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!inJson && line == "```json") {
      inJson = true;
      block.clear();
      start = lineNo;
    } else if (inJson && line == "```") {
      inJson = false;
      ++examples;
      EXPECT_NO_THROW(parseScene(block, "docs/scene-format.md:" + std::to_string(start), fs::path(GLINT_SOURCE_DIR) / "scenes"))
          << "the example at line " << start << ": " << errorOf(block, fs::path(GLINT_SOURCE_DIR) / "scenes");
    } else if (inJson) {
      block += line + "\n";
    }
  }
  EXPECT_FALSE(inJson) << "unterminated example";
  EXPECT_GE(examples, 20);
}

}  // namespace

namespace {

TEST(SceneJsonObjects, IdenticalProceduralShapesShareOneMesh) {
  glint::Scene s = glint::parseScene(R"({"objects": [
      {"shape": {"type": "sphere", "subdivisions": 3}},
      {"shape": {"type": "sphere", "subdivisions": 3}},
      {"shape": {"type": "sphere", "subdivisions": 2}}]})", "scene.json", ".");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].mesh.get(), s.objects[1].mesh.get());
  EXPECT_NE(s.objects[0].mesh.get(), s.objects[2].mesh.get());
  // Shared meshes still count against the triangle budget once per object: 4 * 4^3 * 2 + 4 * 4^2.
  EXPECT_EQ(s.triangleCount(), 512u + 64u);
}

}  // namespace

// --- the model every backend shares (architecture issue) -----------------------------------------

namespace {

TEST(SceneJsonModel, SpheresStaySpheresBesideTheirTriangles) {
  Scene s = parse(R"({"objects": [
      {"shape": {"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "subdivisions": 2, "base": "icosahedron"}},
      {"shape": {"type": "sphere"}},
      {"shape": {"type": "cube"}}]})");
  ASSERT_EQ(s.objects.size(), 3u);
  ASSERT_TRUE(s.objects[0].sphere.has_value());
  const glint::Sphere& sp = *s.objects[0].sphere;
  expectVec(sp.center, glm::vec3(1, 2, 3));
  EXPECT_EQ(sp.radius, 0.5f);
  EXPECT_EQ(sp.subdivisions, 2);
  EXPECT_EQ(sp.base, glint::SphereBase::Icosahedron);
  // Its triangles are the tessellation around the centre: 20 * 4^2 of them, every vertex at the radius.
  const glint::Mesh& m = *s.objects[0].mesh;
  EXPECT_EQ(m.triangleCount(), 320u);
  for (const glm::vec3& p : m.positions) EXPECT_NEAR(glm::length(p - glm::vec3(1, 2, 3)), 0.5f, 1e-6f);
  ASSERT_TRUE(s.objects[1].sphere.has_value());  // the defaults: the unit sphere at the origin
  expectVec(s.objects[1].sphere->center, glm::vec3(0));
  EXPECT_EQ(s.objects[1].sphere->radius, 1.0f);
  EXPECT_EQ(s.objects[1].sphere->subdivisions, 4);
  EXPECT_FALSE(s.objects[2].sphere.has_value());  // other shapes are meshes only
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "sphere", "center": [1, 2]}}]})",
                      "/objects/0/shape/center: expected 3 numbers, got 2"));
}

TEST(SceneJsonModel, MaterialOptics) {
  Scene s = parse(R"({"materials": {
      "glass": {"reflective": [0.1, 0.1, 0.1], "transmissive": [0.9, 0.8, 0.7], "ior": 1.5},
      "plain": {}}})");
  const glint::Material& g = s.materials.at("glass");
  expectVec(g.reflective, glm::vec3(0.1f));
  expectVec(g.transmissive, glm::vec3(0.9f, 0.8f, 0.7f));
  EXPECT_EQ(g.ior, 1.5f);
  const glint::Material& p = s.materials.at("plain");  // no optics: local lighting only
  expectVec(p.reflective, glm::vec3(0));
  expectVec(p.transmissive, glm::vec3(0));
  EXPECT_EQ(p.ior, 1.0f);
  EXPECT_FALSE(p.pbr.has_value());
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"reflective": [0, 1.5, 0]}}})", "/materials/m/reflective/1: 1.5 is outside [0, 1]"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"transmissive": [0.5, 0.5]}}})", "/materials/m/transmissive: expected 3 numbers, got 2"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"ior": 0.5}}})", "/materials/m/ior: 0.5 is outside [1, 10]"));
}

TEST(SceneJsonModel, PhysicallyBasedDescription) {
  Scene s = parse(R"({"materials": {"gold": {"pbr": {"base_color": [1, 0.8, 0.3], "metallic": 1, "roughness": 0.25,
                                                      "emissive": [0, 0, 2]}}}})");
  const glint::Material& m = s.materials.at("gold");
  ASSERT_TRUE(m.pbr.has_value());
  expectVec(m.pbr->baseColor, glm::vec4(1, 0.8f, 0.3f, 1));
  EXPECT_EQ(m.pbr->metallic, 1.0f);
  EXPECT_EQ(m.pbr->roughness, 0.25f);
  expectVec(m.pbr->emissive, glm::vec3(0, 0, 2));
  expectVec(m.diffuse, glm::vec4(0.8f, 0.8f, 0.8f, 1));  // the GL terms stay glMaterial's defaults
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"pbr": {"roughness": 2}}}})", "/materials/m/pbr/roughness: 2 is outside [0, 1]"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"pbr": {"base_color": [0, -1, 0]}}}})", "/materials/m/pbr/base_color/1: -1 is outside [0, 1]"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"pbr": {"sheen": 1}}}})", "/materials/m/pbr/sheen: unknown key \"sheen\""));
}

TEST(SceneJsonModel, AreaLights) {
  Scene s = parse(R"({"lights": [{"position": [0, 4, 0, 1], "radius": 0.25}, {"position": [0, 4, 0, 1]}]})");
  EXPECT_EQ(s.lights[0].radius, 0.25f);
  EXPECT_EQ(s.lights[1].radius, 0.0f);  // a point light
  EXPECT_TRUE(Rejects(R"({"lights": [{"position": [0, 0, 1, 0], "radius": 1}]})",
                      "/lights/0/radius: a directional light (w = 0) has no size"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"radius": -1}]})", "/lights/0/radius: -1 is outside [0, 1e+30]"));
}

TEST(SceneJsonModel, EmissiveObjectsAreLightSources) {
  Scene s = parse(R"({"objects": [{"shape": {"type": "plane"}, "material": {"emission": [4, 4, 4]}},
                                  {"shape": {"type": "plane"}}]})");
  EXPECT_TRUE(s.objects[0].material.emits());
  EXPECT_FALSE(s.objects[1].material.emits());
}

TEST(SceneJsonModel, ImageExposureAndExrPixels) {
  Scene s = parse(R"({"image": {"exposure": 2.5, "exr": "float"}})");
  EXPECT_EQ(s.image.exposure, 2.5f);
  EXPECT_EQ(s.image.exr, glint::ExrPixels::Float);
  Scene d = parse("{}");
  EXPECT_EQ(d.image.exposure, 1.0f);
  EXPECT_EQ(d.image.exr, glint::ExrPixels::Half);
  EXPECT_TRUE(Rejects(R"({"image": {"exposure": 0}})", "/image/exposure: 0 must be greater than 0"));
  EXPECT_TRUE(Rejects(R"({"image": {"exr": "double"}})", "/image/exr: \"double\" is not one of \"half\", \"float\""));
}

TEST(SceneJsonModel, BackendAndItsSettings) {
  Scene s = parse(R"({"render": {"backend": "gl", "raster": {"threads": 3}, "gl": {"display": "mesa"}}})");
  EXPECT_EQ(s.render.backend, glint::Backend::Gl);
  EXPECT_EQ(s.render.raster.threads, 3);
  EXPECT_EQ(s.render.gl.display, glint::GlDisplay::Mesa);
  Scene d = parse("{}");
  EXPECT_EQ(d.render.backend, glint::Backend::Raster);
  EXPECT_EQ(d.render.raster.threads, 0);
  EXPECT_EQ(d.render.gl.display, glint::GlDisplay::Best);
  EXPECT_TRUE(Rejects(R"({"render": {"backend": "raytrace"}})",
                      "/render/backend: \"raytrace\" is not one of \"raster\", \"gl\", \"trace\", \"path\""));
  EXPECT_TRUE(Rejects(R"({"render": {"raster": {"tiles": 4}}})", "/render/raster/tiles: unknown key \"tiles\" (expected one of: threads)"));
  EXPECT_TRUE(Rejects(R"({"render": {"gl": {"display": "gpu"}}})", "/render/gl/display: \"gpu\" is not one of \"best\", \"mesa\""));
  EXPECT_TRUE(Rejects(R"({"render": {"gl": []}})", "/render/gl: expected an object, got an array"));
  EXPECT_TRUE(Rejects(R"({"render": {"raster": {"threads": 2000}}})", "/render/raster/threads: 2000 is outside [0, 1024]"));
}

TEST(SceneJsonModel, TraceAndPathSettings) {
  Scene s = parse(R"({"render": {"backend": "trace", "trace": {"samples": 9, "max_depth": 2, "light_samples": 4, "shadows": false},
                                 "path": {"samples": 256, "max_depth": 8}},
                      "lights": [{"position": [0, 1, 0, 1], "intensity": 40, "radius": 0.5}]})");
  EXPECT_EQ(s.render.backend, glint::Backend::Trace);
  EXPECT_EQ(s.render.trace.samples, 9);
  EXPECT_EQ(s.render.trace.maxDepth, 2);
  EXPECT_EQ(s.render.trace.lightSamples, 4);
  EXPECT_FALSE(s.render.trace.shadows);
  EXPECT_EQ(s.render.path.samples, 256);
  EXPECT_EQ(s.render.path.maxDepth, 8);
  EXPECT_EQ(s.lights[0].intensity, 40.0f);
  EXPECT_EQ(parse(R"({"render": {"backend": "path"}})").render.backend, glint::Backend::Path);
  Scene d = parse("{}");
  EXPECT_EQ(d.render.trace.samples, 1);
  EXPECT_EQ(d.render.trace.maxDepth, 5);
  EXPECT_EQ(d.render.trace.lightSamples, 16);
  EXPECT_TRUE(d.render.trace.shadows);
  EXPECT_EQ(d.render.path.samples, 64);
  EXPECT_EQ(d.render.path.maxDepth, 32);
  EXPECT_TRUE(Rejects(R"({"render": {"trace": {"samples": 0}}})", "/render/trace/samples: 0 is outside [1, 65536]"));
  EXPECT_TRUE(Rejects(R"({"render": {"trace": {"max_depth": -1}}})", "/render/trace/max_depth: -1 is outside [0, 64]"));
  EXPECT_TRUE(Rejects(R"({"render": {"trace": {"bounces": 3}}})", "/render/trace/bounces: unknown key \"bounces\""));
  EXPECT_TRUE(Rejects(R"({"render": {"path": {"samples": 1.5}}})", "/render/path/samples:"));
  EXPECT_TRUE(Rejects(R"({"lights": [{"intensity": -1}]})", "/lights/0/intensity: -1 is outside"));
}

TEST(SceneJsonModel, EqualShapesWrittenDifferentlyShareOneMesh) {
  // The same shape with and without its default values: one build.
  Scene s = parse(R"({"objects": [{"shape": {"type": "torus"}}, {"shape": {"type": "torus", "wraps": 48, "segments": 24}},
                                  {"shape": {"type": "torus", "wraps": 12}}]})");
  EXPECT_EQ(s.objects[0].mesh.get(), s.objects[1].mesh.get());
  EXPECT_NE(s.objects[0].mesh.get(), s.objects[2].mesh.get());
}

}  // namespace

// --- fog (glFog, OpenGL 2.1 §3.10) -----------------------------------------------------------

TEST(SceneJsonFog, AbsentIsDisabledEmptyHasGlDefaults) {
  EXPECT_FALSE(parse("{}").fog.has_value());
  const Scene s = parse(R"({"fog": {}})");
  ASSERT_TRUE(s.fog.has_value());
  EXPECT_EQ(s.fog->mode, glint::FogMode::Exp);
  EXPECT_EQ(s.fog->start, 0.0f);
  EXPECT_EQ(s.fog->end, 1.0f);
  EXPECT_EQ(s.fog->density, 1.0f);
  expectVec(s.fog->color, glm::vec4(0.0f));
}

TEST(SceneJsonFog, EveryFieldIsRead) {
  const Scene s = parse(R"({"fog": {"mode": "linear", "start": 2, "end": 9.5, "density": 0.25, "color": [0.1, 0.2, 0.3, 0.4]}})");
  ASSERT_TRUE(s.fog.has_value());
  EXPECT_EQ(s.fog->mode, glint::FogMode::Linear);
  EXPECT_EQ(s.fog->start, 2.0f);
  EXPECT_EQ(s.fog->end, 9.5f);
  EXPECT_EQ(s.fog->density, 0.25f);
  expectVec(s.fog->color, glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
  EXPECT_EQ(parse(R"({"fog": {"mode": "exp2"}})").fog->mode, glint::FogMode::Exp2);
}

TEST(SceneJsonFog, Errors) {
  EXPECT_TRUE(Rejects(R"({"fog": {"mode": "exp3"}})", "/fog/mode:"));
  EXPECT_TRUE(Rejects(R"({"fog": {"densty": 1}})", "/fog"));
  EXPECT_TRUE(Rejects(R"({"fog": {"density": -0.5}})", "/fog/density: -0.5 must be at least 0"));
  EXPECT_TRUE(Rejects(R"({"fog": {"color": [0, 1.5, 0]}})", "/fog/color: component 1 is 1.5"));
  EXPECT_TRUE(Rejects(R"({"fog": {"mode": "linear", "start": 3, "end": 3}})", "/fog/end: linear fog needs end different from start"));
  EXPECT_TRUE(Rejects(R"({"fog": [1]})", "/fog"));
  EXPECT_EQ(errorOf(R"({"fog": {"start": 3, "end": 3}})"), "<no error>");  // exp ignores start and end
}

namespace {

// --- load progress ------------------------------------------------------------------------------

TEST(SceneJsonProgress, EachObjectIsAnnouncedBeforeItLoadsWithItsFileOrName) {
  const fs::path dir = freshDir();
  writeFile(dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  writeFile(dir / "scene.json", R"({"objects": [
    {"name": "ball", "shape": {"type": "sphere"}},
    {"shape": {"type": "mesh", "path": "tri.obj", "normals": "face"}},
    {"name": "box", "shape": {"type": "cube"}}]})");
  std::vector<std::string> calls;
  const glint::Scene s = glint::loadScene(dir / "scene.json", nullptr, [&](std::size_t i, std::size_t n, const std::string& what) {
    calls.push_back(std::to_string(i) + "/" + std::to_string(n) + " " + what);
  });
  EXPECT_EQ(calls, (std::vector<std::string>{"0/3 ball", "1/3 tri.obj", "2/3 box"}));
  EXPECT_EQ(s.objects.size(), 3u);
  // No callback is fine, and gives the same scene.
  EXPECT_EQ(glint::loadScene(dir / "scene.json", nullptr, {}).objects.size(), 3u);
}

}  // namespace

namespace {

// --- material.texture ----------------------------------------------------------------------------

// A 4x2 PNG whose top row is red and bottom row blue.
void writeTexture(const fs::path& path) {
  glint::Image im(4, 2);
  for (int x = 0; x < 4; ++x) {
    std::uint8_t* top = im.pixel(x, 0);
    std::uint8_t* bottom = im.pixel(x, 1);
    top[0] = 255, top[1] = 0, top[2] = 0, top[3] = 255;
    bottom[0] = 0, bottom[1] = 0, bottom[2] = 255, bottom[3] = 255;
  }
  glint::writePng(path, im);
}

TEST(SceneJsonTexture, ReadsThePathAndEveryGlState) {
  const fs::path dir = freshDir();
  fs::create_directories(dir / "tex");
  writeTexture(dir / "tex" / "rb.png");
  const Scene s = parse(R"({"materials": {
      "a": {"texture": "tex/rb.png"},
      "b": {"texture": {"path": "tex/rb.png", "env": "decal", "filter": "nearest_mipmap_linear", "mag_filter": "nearest",
                        "wrap": ["clamp_to_edge", "mirrored_repeat"], "transform": [{"scale": [4, 2, 1]}]}}}})",
                        dir);
  const glint::Material& a = s.materials.at("a");
  ASSERT_TRUE(a.texture.has_value());
  const glint::Texture& ta = *a.texture;
  EXPECT_EQ(ta.env, glint::TextureEnv::Modulate);
  EXPECT_EQ(ta.minFilter, glint::TextureFilter::LinearMipmapLinear);
  EXPECT_EQ(ta.magFilter, glint::TextureFilter::Linear);
  EXPECT_EQ(ta.wrapS, glint::TextureWrap::Repeat);
  EXPECT_EQ(ta.wrapT, glint::TextureWrap::Repeat);
  EXPECT_EQ(ta.matrix, glm::mat4(1.0f));
  ASSERT_EQ(ta.image->width(), 4);
  ASSERT_EQ(ta.image->height(), 2);
  EXPECT_EQ(ta.image->levels.size(), 3u);  // 4x2, 2x1, 1x1
  // Row 0 is the picture's bottom (blue), row 1 its top (red).
  EXPECT_EQ(int(ta.image->levels[0].rgba[2]), 255);
  EXPECT_EQ(int(ta.image->levels[0].rgba[4 * 4 + 0]), 255);
  const glint::Texture& tb = *s.materials.at("b").texture;
  EXPECT_EQ(tb.env, glint::TextureEnv::Decal);
  EXPECT_EQ(tb.minFilter, glint::TextureFilter::NearestMipmapLinear);
  EXPECT_EQ(tb.magFilter, glint::TextureFilter::Nearest);
  EXPECT_EQ(tb.wrapS, glint::TextureWrap::ClampToEdge);
  EXPECT_EQ(tb.wrapT, glint::TextureWrap::MirroredRepeat);
  EXPECT_EQ(tb.matrix * glm::vec4(1, 1, 0, 1), glm::vec4(4, 2, 0, 1));
  EXPECT_EQ(ta.image, tb.image);  // read once
}

TEST(SceneJsonTexture, BadTexturesNameTheField) {
  const fs::path dir = freshDir();
  writeTexture(dir / "rb.png");
  writeFile(dir / "broken.png", "not an image");
  auto rejects = [&](std::string_view text, const std::string& want) {
    std::string e;
    try {
      parse(text, dir);
      e = "<no error>";
    } catch (const Error& err) {
      e = err.what();
    }
    EXPECT_TRUE(Contains(e, "scene.json: " + want)) << e;
  };
  rejects(R"({"materials": {"m": {"texture": "missing.png"}}})", "/materials/m/texture: ");
  rejects(R"({"materials": {"m": {"texture": {"path": "missing.png"}}}})", "/materials/m/texture/path: ");
  rejects(R"({"materials": {"m": {"texture": "broken.png"}}})", "/materials/m/texture: cannot decode");
  rejects(R"({"materials": {"m": {"texture": {"env": "add"}}}})", "/materials/m/texture/path: missing");
  rejects(R"({"materials": {"m": {"texture": {"path": "rb.png", "env": "add"}}}})",
          "/materials/m/texture/env: \"add\" is not one of \"modulate\", \"replace\", \"decal\"");
  rejects(R"({"materials": {"m": {"texture": {"path": "rb.png", "mag_filter": "linear_mipmap_linear"}}}})",
          "/materials/m/texture/mag_filter: \"linear_mipmap_linear\" is a minification filter");
  rejects(R"({"materials": {"m": {"texture": {"path": "rb.png", "wrap": ["repeat"]}}}})",
          "/materials/m/texture/wrap: expected one wrap mode or two");
  rejects(R"({"materials": {"m": {"texture": {"path": "rb.png", "wrap": "clamp"}}}})", "/materials/m/texture/wrap: \"clamp\"");
  rejects(R"({"materials": {"m": {"texture": {"path": "rb.png", "filtre": "nearest"}}}})", "/materials/m/texture");
  rejects(R"({"materials": {"m": {"texture": 3}}})", "/materials/m/texture: expected an image file's name");
  rejects(R"({"materials": {"m": {"texture": ""}}})", "/materials/m/texture: the texture's image file name is empty");
  rejects(R"({"objects": [{"shape": {"type": "sphere"}, "back_material": {"texture": "rb.png"}}]})",
          "/objects/0/back_material: a back material cannot have a texture");
}

TEST(SceneJson, AlphaModesAndSortTransparent) {
  const Scene s = parse(R"({"render": {"sort_transparent": true}, "objects": [
    {"shape": {"type": "plane"}},
    {"shape": {"type": "plane"}, "material": {"alpha_mode": "mask"}},
    {"shape": {"type": "plane"}, "material": {"alpha_mode": "mask", "alpha_cutoff": 0.25}},
    {"shape": {"type": "plane"}, "material": {"alpha_mode": "blend", "diffuse": [1, 0, 0, 0.5]}}]})");
  EXPECT_TRUE(s.render.sortTransparent);
  EXPECT_FALSE(Scene().render.sortTransparent);
  EXPECT_EQ(s.objects[0].material.alphaMode, glint::AlphaMode::Opaque);
  EXPECT_EQ(s.objects[1].material.alphaMode, glint::AlphaMode::Mask);
  EXPECT_FLOAT_EQ(s.objects[1].material.alphaCutoff, 0.5f);
  EXPECT_FLOAT_EQ(s.objects[2].material.alphaCutoff, 0.25f);
  EXPECT_EQ(s.objects[3].material.alphaMode, glint::AlphaMode::Blend);
}

TEST(SceneJson, AlphaErrorsNameTheField) {
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "material": {"alpha_mode": "glass"}}]})",
                      "/objects/0/material/alpha_mode: "));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "material": {"alpha_mode": "mask", "alpha_cutoff": 1.5}}]})",
                      "/objects/0/material/alpha_cutoff: "));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "material": {"alpha_mode": "mask", "alpha_cutoff": "half"}}]})",
                      "/objects/0/material/alpha_cutoff: "));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"alpha_cutoff": 0.3}}})", "/materials/m/alpha_cutoff: applies to \"alpha_mode\": \"mask\" only"));
  EXPECT_TRUE(Rejects(R"({"render": {"sort_transparent": "yes"}})", "/render/sort_transparent: expected true or false"));
  EXPECT_TRUE(Rejects(R"({"objects": [{"shape": {"type": "plane"}, "back_material": {"alpha_mode": "blend"}}]})",
                      "/objects/0/back_material: a back material cannot have an alpha_mode"));
  EXPECT_EQ(errorOf(R"({"objects": [{"shape": {"type": "plane"}, "material": {"alpha_mode": 1}}]})").find('\n'), std::string::npos);
}

}  // namespace

TEST(SceneJsonGgx, ReadsTheMetallicRoughnessKeysOnTheMaterial) {
  const Scene s = parse(R"({"objects": [{"shape": {"type": "sphere"}, "material": {"reflection": "ggx",
      "base_color": [0.9, 0.5, 0.25, 0.75], "metallic": 1, "roughness": 0.3, "emissive": [2, 0, 0.5], "ao": 0.5}}]})");
  const glint::Material& m = s.objects.at(0).material;
  ASSERT_TRUE(m.reflection.has_value());
  EXPECT_EQ(*m.reflection, glint::Reflection::Ggx);
  ASSERT_TRUE(m.pbr.has_value());
  EXPECT_EQ(m.pbr->baseColor, glm::vec4(0.9f, 0.5f, 0.25f, 0.75f));
  EXPECT_EQ(m.pbr->metallic, 1.0f);
  EXPECT_EQ(m.pbr->roughness, 0.3f);
  EXPECT_EQ(m.pbr->emissive, glm::vec3(2.0f, 0.0f, 0.5f));
  EXPECT_EQ(m.pbr->ao, 0.5f);
}

TEST(SceneJsonGgx, DefaultsAreAWhitePlasticAndTheSceneReflectionApplies) {
  const Scene s = parse(R"({"render": {"reflection": "ggx"},
      "objects": [{"shape": {"type": "sphere"}, "material": {"reflection": "ggx"}},
                  {"shape": {"type": "sphere"}, "material": {"pbr": {"roughness": 0.25}}},
                  {"shape": {"type": "sphere"}, "material": {"reflection": "blinn-phong"}}]})");
  EXPECT_EQ(s.render.reflection, glint::Reflection::Ggx);
  const glint::Material& a = s.objects.at(0).material;
  ASSERT_TRUE(a.pbr.has_value());
  EXPECT_EQ(a.pbr->baseColor, glm::vec4(1.0f));
  EXPECT_EQ(a.pbr->metallic, 0.0f);
  EXPECT_EQ(a.pbr->roughness, 0.5f);
  EXPECT_EQ(a.pbr->emissive, glm::vec3(0.0f));
  EXPECT_EQ(a.pbr->ao, 1.0f);
  const glint::Material& b = s.objects.at(1).material;
  EXPECT_FALSE(b.reflection.has_value());  // the scene's ggx
  ASSERT_TRUE(b.pbr.has_value());
  EXPECT_EQ(b.pbr->roughness, 0.25f);
  EXPECT_EQ(b.pbr->metallic, 0.0f);
  EXPECT_EQ(s.objects.at(2).material.reflection, glint::Reflection::BlinnPhong);
}

TEST(SceneJsonGgx, BadValuesNameTheField) {
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"reflection": "cook-torrance"}}})",
                      "/materials/m/reflection: \"cook-torrance\" is not one of"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"roughness": 1.5}}})", "/materials/m/roughness: "));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"metallic": -0.1}}})", "/materials/m/metallic: "));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"ao": 2}}})", "/materials/m/ao: "));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"base_color": [0.5, 1.2, 0]}}})", "/materials/m/base_color/1: "));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"emissive": [0, -1, 0]}}})", "/materials/m/emissive/1: "));
  EXPECT_TRUE(Contains(errorOf(R"({"materials": {"m": {"roughness": NaN}}})"), "scene.json: line 1, column "));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"metallic": 1, "pbr": {"roughness": 0.2}}}})",
                      "/materials/m/pbr: give the metallic-roughness keys (base_color, metallic, roughness, emissive, ao, normal_scale, occlusion_strength) either here or on the material"));
  EXPECT_TRUE(Rejects(R"({"materials": {"m": {"pbr": {"shine": 1}}}})", "/materials/m/pbr"));
}
