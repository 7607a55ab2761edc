// Unlit objects (Object::lighting off, as glDisable(GL_LIGHTING)) in the gl backend: their vertex
// colours flat or Gouraud against the rasterizer's, exposure applied before the 8-bit framebuffer
// clamps when every object is unlit, the radiosity display drawn by gl against raster, the
// exported unlit programs, and lit programs untouched by unlit objects beside them.
#include "exported_program.h"
#include "gl_test_util.h"

#include "../mesa/mesa_test_util.h"
#include "../test_util.h"
#include "gl/glsl_program.h"

#include <glint/error.h>
#include <glint/film.h>
#include <glint/gl.h>
#include <glint/io.h>
#include <glint/radiosity.h>
#include <glint/raster.h>
#include <glint/renderer.h>

#include <gtest/gtest.h>

#include <cmath>

namespace glint::gltest {
namespace {

namespace fs = std::filesystem;

// The default scene, small, with objects unlit: the spheres coloured per vertex (a smooth pattern
// of their positions, times `scale`), the rest showing their diffuse colour; `keepLit` leaves the
// first object lit.
Scene unlitScene(float scale, bool keepLit) {
  Scene s = defaultScene();
  s.image.width = 96;
  s.image.height = 72;
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    Object& o = s.objects[i];
    if (keepLit && i == 0) continue;
    o.lighting = false;
    if (!o.mesh || o.name == "lamp") continue;
    auto mesh = std::make_shared<Mesh>(*o.mesh);
    mesh->colors.clear();
    for (const glm::vec3& p : mesh->positions)
      mesh->colors.emplace_back(scale * (0.5f + 0.5f * std::sin(3.0f * p.x)), scale * (0.5f + 0.5f * std::sin(3.0f * p.y + 1.0f)),
                                scale * (0.5f + 0.5f * std::cos(2.0f * p.z)), 1.0f);
    o.mesh = mesh;
  }
  return s;
}

std::string label(const char* what, Shading sh, Encoding e, bool twoSide) {
  return std::string(what) + "_" + shadingName(sh) + (e == Encoding::Srgb ? "_srgb" : "_linear") + (twoSide ? "_two_side" : "");
}

// Vertex colours in [0, 1] beside a lit object, flat and Gouraud (Phong draws unlit objects as
// Gouraud), linear and sRGB, one- and two-sided: the rasterizer's image.
TEST(GlUnlit, VertexColoursAgreeWithTheRasterizer) {
  for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong})
    for (Encoding enc : {Encoding::Linear, Encoding::Srgb})
      for (bool twoSide : {false, true}) {
        Scene s = withShading(unlitScene(1.0f, /*keepLit=*/true), sh);
        s.image.encoding = enc;
        s.lightModel.twoSide = twoSide;
        expectAgree(renderGl(s), rasterize(s), label("unlit", sh, enc, twoSide), "gl", "raster");
      }
}

// Every object unlit, colours up to 4 and exposure 0.25: the unlit programs expose before the
// framebuffer clamps, so the image is the rasterizer's, not white; the film is divided back.
TEST(GlUnlit, ExposureIsAppliedBeforeTheFramebufferClamps) {
  for (Shading sh : {Shading::Flat, Shading::Gouraud})
    for (Encoding enc : {Encoding::Linear, Encoding::Srgb}) {
      Scene s = withShading(unlitScene(4.0f, /*keepLit=*/false), sh);
      s.image.encoding = enc;
      s.image.exposure = 0.25f;
      s.image.background = {0.8f, 1.6f, 2.4f, 1.0f};  // exposed like the film: 0.2, 0.4, 0.6
      const std::string name = label("exposed", sh, enc, false);
      GlRenderer gl(s);
      const Image image = renderImage(gl);
      expectAgree(image, rasterize(s), name, "gl", "raster");
      Film film;
      gl.render(film);
      EXPECT_EQ(encode(film, encoderFor(s.image)).rgba, image.rgba) << name << ": the film does not encode to the image";
      float brightest = 0.0f;
      for (std::size_t i = 0; i < film.rgba.size(); i += 4) brightest = std::max(brightest, film.rgba[i]);
      EXPECT_GT(brightest, 3.5f) << name << ": radiances over 1 were clamped";
    }
}

// The Cornell box's radiosity solution (coarse, small) drawn by display "gl" and "raster".
TEST(GlUnlit, RadiosityDisplayAgreesWithRaster) {
  Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "scenes" / "cornell-box.json");
  s.render.backend = Backend::Radiosity;
  s.render.radiosity.patchSize = 150.0f;
  s.image.width = 64;
  s.image.height = 64;
  const RadiositySolution solution = solveRadiosity(s);
  for (float exposure : {1.0f, 0.5f}) {
    s.image.exposure = exposure;
    Image images[2];
    for (int k = 0; k < 2; ++k) {
      Scene d = s;
      d.render.radiosity.display = k == 0 ? Backend::Gl : Backend::Raster;
      std::unique_ptr<Renderer> r = makeRadiosityRenderer(d, solution);
      images[k] = renderImage(*r);
    }
    expectAgree(images[0], images[1], "radiosity_display_exposure_" + std::to_string(exposure), "gl", "raster");
  }
}

// The exported unlit programs, drawn by a program of the user's own, give the gl backend's bytes.
TEST(GlUnlit, ExportedUnlitProgramsRoundTrip) {
  for (bool allUnlit : {false, true})
    for (Shading sh : {Shading::Flat, Shading::Gouraud}) {
      Scene s = withShading(unlitScene(allUnlit ? 4.0f : 1.0f, !allUnlit), sh);
      s.image.encoding = Encoding::Srgb;
      if (allUnlit) s.image.exposure = 0.25f;
      const fs::path dir = glint::testing::freshDir() / (std::string(shadingName(sh)) + (allUnlit ? "_all" : "_mixed"));
      writeShaderFiles(exportShaders(s, GlslVersion::Glsl330), dir);
      const Image backend = renderGl(s);
      gl::EglContext context(gl::Api::GlCore33);
      const Image exported = renderExported(dir, s, gl::Api::GlCore33, true);
      const mesa::test::DiffStats d = mesa::test::compareImages(exported, backend, 0);
      EXPECT_EQ(d.maxAbs, 0) << shadingName(sh) << (allUnlit ? " all unlit" : " mixed") << ": " << d.over << " pixels differ";
    }
}

// Unlit objects add programs of their own after the lit ones; the lit programs, the lights and
// the lit objects' uniforms are what they were without them.
TEST(GlUnlit, LitProgramsAreUnchangedByUnlitObjects) {
  for (gl::Dialect dialect : {gl::Dialect::Glsl330, gl::Dialect::Essl300, gl::Dialect::Essl100})
    for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
      if (dialect == gl::Dialect::Essl100 && sh == Shading::Flat) continue;
      const Scene lit = withShading(defaultScene(), sh);
      Scene mixed = lit;
      Object extra = mixed.objects.at(1);
      extra.name = "unlit";
      extra.lighting = false;
      mixed.objects.push_back(extra);
      const gl::SceneShaders a = gl::generateSceneShaders(lit, dialect), b = gl::generateSceneShaders(mixed, dialect);
      ASSERT_EQ(b.programs.size(), a.programs.size() + 1);
      for (std::size_t i = 0; i < a.programs.size(); ++i) {
        EXPECT_EQ(b.programs[i].vertex, a.programs[i].vertex);
        EXPECT_EQ(b.programs[i].fragment, a.programs[i].fragment);
      }
      const gl::ProgramText& u = b.programs.back();
      EXPECT_FALSE(u.lit);
      EXPECT_EQ(u.name, sh == Shading::Flat ? "unlit_flat" : "unlit_gouraud");  // Phong: Gouraud
      EXPECT_EQ(u.lightsBlockSize + u.materialsBlockSize, 0u);
      EXPECT_EQ(b.framebufferExposure, 1.0f);
      ASSERT_EQ(b.lights.size(), a.lights.size());
      for (std::size_t i = 0; i < a.objects.size(); ++i) {
        ASSERT_EQ(b.objects[i].uniforms.size(), a.objects[i].uniforms.size());
        for (std::size_t k = 0; k < a.objects[i].uniforms.size(); ++k)
          EXPECT_EQ(b.objects[i].uniforms[k].value, a.objects[i].uniforms[k].value);
      }
    }
  Scene flat = withShading(unlitScene(1.0f, false), Shading::Flat);
  EXPECT_THROW(gl::generateSceneShaders(flat, gl::Dialect::Essl100), Error);  // no flat in ES 1.00
}

}  // namespace
}  // namespace glint::gltest
