// glint's rasterizer against Mesa's legacy fixed-function OpenGL (llvmpipe), scene by scene.
// Every tests/mesa/scenes/*.json is rendered by both; the images must agree: at most 1% of pixels
// with any channel off by more than 3/255 and a mean absolute difference of at most 0.5/255.
#include "mesa_gl.h"
#include "mesa_test_util.h"

#include <glint/io.h>
#include <glint/raster.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

namespace glint::mesa::test {
namespace {

constexpr int kTolerance = 3;                 // per channel, in 1/255
constexpr double kMaxOverFraction = 0.01;     // of pixels
constexpr double kMaxMeanAbs = 0.5;           // in 1/255, over all channels of all pixels

class MesaDifferential : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(MesaDifferential, ImagesAgree) {
  const std::filesystem::path file = GetParam();
  const Scene scene = loadScene(file);
  const Image mesa = renderWithMesa(scene);
  const Image glint = rasterize(scene);
  ASSERT_EQ(mesa.width, glint.width);
  ASSERT_EQ(mesa.height, glint.height);
  const DiffStats d = compareImages(glint, mesa, kTolerance);
  std::printf("[ stats    ] %s: %zu of %zu pixels over %d/255 (%.4f%%), mean |diff| %.4f/255, max %d/255\n",
              file.filename().string().c_str(), d.over, d.pixels, kTolerance, 100.0 * d.overFraction, d.meanAbs,
              d.maxAbs);
  const bool ok = d.overFraction <= kMaxOverFraction && d.meanAbs <= kMaxMeanAbs;
  if (!ok) {
    const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "glint_mesa" / testName(file);
    std::filesystem::create_directories(dir);
    writePng(dir / "glint.png", glint);
    writePng(dir / "mesa.png", mesa);
    writePng(dir / "diff.png", diffImage(glint, mesa));
    const std::uint8_t* g = glint.pixel(d.worstX, d.worstY);
    const std::uint8_t* m = mesa.pixel(d.worstX, d.worstY);
    ADD_FAILURE() << file.filename().string() << ": " << d.over << " of " << d.pixels << " pixels ("
                  << 100.0 * d.overFraction << "%, limit " << 100.0 * kMaxOverFraction << "%) off by more than "
                  << kTolerance << "/255; mean |diff| " << d.meanAbs << "/255 (limit " << kMaxMeanAbs
                  << "); worst pixel (" << d.worstX << ", " << d.worstY << ") glint " << int(g[0]) << "," << int(g[1])
                  << "," << int(g[2]) << "," << int(g[3]) << " mesa " << int(m[0]) << "," << int(m[1]) << ","
                  << int(m[2]) << "," << int(m[3]) << "\n  images: " << (dir / "glint.png").string() << " "
                  << (dir / "mesa.png").string() << " " << (dir / "diff.png").string();
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, MesaDifferential, ::testing::ValuesIn(sceneFiles()),
                         [](const ::testing::TestParamInfo<std::filesystem::path>& info) { return testName(info.param); });

// The scenes, taken together, must exercise every lighting parameter of the fixed-function
// pipeline; a scene edited away from a feature makes this fail rather than silently drop coverage.
TEST(MesaScenes, CoverEveryParameter) {
  const auto files = sceneFiles();
  EXPECT_GE(files.size(), 10u);
  std::set<std::string> seen;
  auto note = [&](bool cond, const char* what) {
    if (cond) seen.insert(what);
  };
  const Light defaultLight;
  const Material defaultMaterial;
  for (const auto& f : files) {
    const Scene s = loadScene(f);
    note(s.image.encoding == Encoding::Linear, "linear encoding");
    note(s.camera.projection == Projection::Perspective, "perspective");
    note(s.camera.projection == Projection::Orthographic, "orthographic");
    note(s.lightModel.ambient != LightModel().ambient, "global ambient");
    note(s.lightModel.localViewer, "local viewer");
    note(!s.lightModel.localViewer, "infinite viewer");
    note(s.lightModel.twoSide, "two-sided lighting");
    note(s.lightModel.colorControl == ColorControl::SeparateSpecular, "separate specular");
    note(s.render.cull == Cull::Back, "cull back");
    note(s.render.cull == Cull::Front, "cull front");
    note(s.render.cull == Cull::None, "cull none");
    note(s.fog && s.fog->mode == FogMode::Linear, "linear fog");
    note(s.fog && s.fog->mode == FogMode::Exp, "exp fog");
    note(s.fog && s.fog->mode == FogMode::Exp2, "exp2 fog");
    note(s.render.normalize == NormalizeMode::Always, "normalize always");
    note(s.render.normalize == NormalizeMode::Rescale, "normalize rescale");
    note(s.render.normalize == NormalizeMode::Off, "normalize off");
    const PolygonModes& pm = s.render.polygonMode;
    for (PolygonMode m : {pm.front, pm.back}) {
      note(m == PolygonMode::Line, "polygon mode line");
      note(m == PolygonMode::Point, "polygon mode point");
    }
    note(pm.front != pm.back, "front and back polygon modes apart");
    note(!pm.fill() && s.render.cull != Cull::None, "polygon mode with culling");
    note(!pm.fill() && s.fog.has_value(), "polygon mode with fog");
    int enabled = 0;
    for (const Light& l : s.lights) {
      note(!l.enabled, "disabled light");
      if (!l.enabled) continue;
      ++enabled;
      const bool directional = l.position.w == 0.0f;
      note(directional, "directional light");
      note(!directional, "point light");
      note(l.spotCutoff != 180.0f && !directional, "spot light");
      note(l.spotCutoff != 180.0f && directional, "spot on a directional light");
      note(l.spotCutoff != 180.0f && l.spotExponent > 0.0f, "spot exponent");
      note(l.spotCutoff == 90.0f, "spot cutoff 90");
      note(!directional && l.attenuation.x != 1.0f, "constant attenuation");
      note(!directional && l.attenuation.y > 0.0f, "linear attenuation");
      note(!directional && l.attenuation.z > 0.0f, "quadratic attenuation");
      note(l.ambient != defaultLight.ambient, "light ambient");
      note(l.diffuse != defaultLight.diffuse, "light diffuse");
      note(l.specular != defaultLight.specular, "light specular");
      note(l.frame == LightFrame::Eye, "eye-frame light");
      note(l.frame == LightFrame::World, "world-frame light");
      note(l.transform != glm::mat4(1.0f), "light transform");
    }
    note(enabled == 8, "eight lights");
    for (const Object& o : s.objects) {
      const Shading sh = o.shading ? *o.shading : s.render.shading;
      note(sh == Shading::Flat, "flat");
      note(sh == Shading::Gouraud, "gouraud");
      note(o.shading.has_value(), "per-object shading");
      note(o.backMaterial.has_value(), "back material");
      // Colour material (§2.14.3): every mode, both colour sources, each face choice.
      const ColorMaterial cm = colorMaterialOf(o, s.lightModel);
      if (cm.enabled()) {
        note(true, (std::string("colour material ") + nameOf(cm.mode)).c_str());
        note(cm.face != Face::FrontAndBack, "colour material on one face");
        note(cm.face == Face::Back, "colour material on the back face");
        note(o.mesh && o.mesh->hasColors(), "vertex colours");
        note(!(o.mesh && o.mesh->hasColors()), "constant colour");
        note(o.mesh && o.mesh->hasColors() && o.mesh->colorMaterial.has_value() && !o.colorMaterial, "glTF COLOR_0");
        note(sh == Shading::Flat, "colour material flat");
        note(o.color.a != 1.0f && (cm.mode == ColorMaterialMode::Diffuse || cm.mode == ColorMaterialMode::AmbientAndDiffuse),
             "colour material alpha");
        note(s.lightModel.colorMaterial.enabled() && !o.colorMaterial, "scene-wide colour material");
      }
      for (const Material* m : {&o.material, &o.back()}) {
        note(m->ambient != defaultMaterial.ambient, "material ambient");
        note(m->diffuse != defaultMaterial.diffuse, "material diffuse");
        note(m->diffuse.a != 1.0f, "diffuse alpha");
        note(m->specular != defaultMaterial.specular, "material specular");
        note(m->emission != defaultMaterial.emission, "material emission");
        note(m->shininess > 0.0f, "shininess");
        note(m->shininess == 0.0f && m->specular != defaultMaterial.specular, "shininess 0 with specular");
        note(m->shininess == 128.0f, "shininess 128");
      }
      const glm::mat3 l(o.worldFromObject);
      const float sx = glm::length(l[0]), sy = glm::length(l[1]), sz = glm::length(l[2]);
      note(std::abs(sx - sy) > 1e-3f || std::abs(sy - sz) > 1e-3f, "non-uniform scale");
      // render.normalize matters only where the modelview changes normal lengths.
      const bool scaled = std::abs(sx - 1.0f) > 0.1f || std::abs(sy - 1.0f) > 0.1f || std::abs(sz - 1.0f) > 0.1f;
      note(scaled && s.render.normalize == NormalizeMode::Off, "scaled object, normalize off");
      note((std::abs(sx - sy) > 0.1f || std::abs(sy - sz) > 0.1f) && s.render.normalize == NormalizeMode::Rescale,
           "non-uniform scale, normalize rescale");
      note(std::abs(glm::dot(l[0], l[1])) + std::abs(glm::dot(l[0], l[2])) + std::abs(glm::dot(l[1], l[2])) > 1e-3f,
           "sheared transform");
      // A triangle with vertices on both sides of the near plane (eye z = -near).
      note(o.material.alphaMode == AlphaMode::Mask, "alpha mask");
      note(o.material.alphaMode == AlphaMode::Mask && o.material.texture.has_value(), "textured alpha mask");
      note(o.material.alphaMode == AlphaMode::Blend, "alpha blend");
      note(o.material.alphaMode == AlphaMode::Blend && o.material.texture.has_value(), "textured alpha blend");
      note(o.material.alphaMode == AlphaMode::Blend && s.render.sortTransparent, "sort_transparent on");
      note(o.material.alphaMode == AlphaMode::Blend && !s.render.sortTransparent, "sort_transparent off");
      if (o.mesh && s.camera.projection == Projection::Perspective) {
        const glm::mat4 eyeFromObject = s.camera.eyeFromWorld() * o.worldFromObject;
        const Mesh& mesh = *o.mesh;
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
          int in = 0;
          for (int k = 0; k < 3; ++k)
            in += (eyeFromObject * glm::vec4(mesh.positions[mesh.indices[3 * t + std::size_t(k)]], 1.0f)).z < -s.camera.near;
          note(in == 1 || in == 2, "triangle crossing the near plane");
        }
      }
    }
  }
  for (const char* want :
       {"perspective", "orthographic", "global ambient", "local viewer", "infinite viewer", "two-sided lighting",
        "separate specular", "cull back", "cull front", "cull none", "disabled light", "directional light",
        "point light", "spot light", "spot on a directional light", "spot exponent", "spot cutoff 90",
        "constant attenuation", "linear attenuation", "quadratic attenuation", "light ambient", "light diffuse",
        "light specular", "eye-frame light", "world-frame light", "light transform", "eight lights", "flat", "gouraud",
        "per-object shading", "back material", "material ambient", "material diffuse", "diffuse alpha",
        "material specular", "material emission", "shininess", "shininess 0 with specular", "shininess 128",
        "non-uniform scale", "sheared transform", "triangle crossing the near plane", "linear fog", "exp fog",
        "exp2 fog", "normalize always", "normalize rescale", "normalize off", "scaled object, normalize off",
        "non-uniform scale, normalize rescale",
        "polygon mode line", "polygon mode point", "front and back polygon modes apart",
        "polygon mode with culling", "polygon mode with fog", "colour material ambient", "colour material diffuse",
        "colour material ambient_and_diffuse", "colour material specular", "colour material emission",
        "colour material on one face", "colour material on the back face", "vertex colours", "constant colour",
        "glTF COLOR_0", "colour material flat", "colour material alpha", "scene-wide colour material", "alpha mask",
        "textured alpha mask", "alpha blend", "textured alpha blend", "sort_transparent on", "sort_transparent off"})
    EXPECT_TRUE(seen.count(want)) << "no scene in " << sceneDir().string() << " covers: " << want;
}

TEST(MesaContext, IsLlvmpipeCompatibilityProfile) {
  MesaContext& ctx = MesaContext::instance();
  std::printf("[ renderer ] %s, OpenGL %s, GL_MAX_LIGHTS %d\n", ctx.renderer().c_str(), ctx.version().c_str(),
              ctx.maxLights());
  EXPECT_NE(ctx.version().find("Compatibility"), std::string::npos) << ctx.version();
  EXPECT_GE(ctx.maxLights(), 8);
}

TEST(MesaContext, RejectsUnrepresentableScenes) {
  Scene s;
  s.image.width = s.image.height = 8;
  Object o;
  Mesh triangle;
  triangle.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  triangle.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  triangle.indices = {0, 1, 2};
  o.mesh = std::make_shared<const Mesh>(std::move(triangle));
  s.objects.push_back(o);
  s.render.shading = Shading::Phong;
  EXPECT_THROW(renderWithMesa(s), std::runtime_error);
  s.render.shading = Shading::Gouraud;
  s.image.encoding = Encoding::Srgb;
  EXPECT_THROW(renderWithMesa(s), std::runtime_error);
  s.image.encoding = Encoding::Linear;
  s.lights.resize(std::size_t(MesaContext::instance().maxLights()) + 1);
  EXPECT_THROW(renderWithMesa(s), std::runtime_error);
  s.lights.back().enabled = false;  // disabled lights take no GL light
  EXPECT_NO_THROW(renderWithMesa(s));
}

}  // namespace
}  // namespace glint::mesa::test
