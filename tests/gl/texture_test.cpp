// Fixed-function texturing (OpenGL 2.1 §3.8, Table 3.22, §3.9) in the gl backend, held against
// Mesa's legacy fixed function (glEnable(GL_TEXTURE_2D), glTexEnv) at the Mesa suite's tolerance,
// and against texel values worked out by hand where the answer is exact.
#include "exported_program.h"
#include "gl_test_util.h"

#include "../test_util.h"

#include "../mesa/mesa_gl.h"
#include "../mesa/mesa_test_util.h"
#include "gl/glsl_program.h"

#include <glint/error.h>
#include <glint/gl.h>
#include <glint/raster.h>
#include <glint/texture.h>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <memory>

namespace glint::gltest {
namespace {

using Rgba = std::array<std::uint8_t, 4>;

// A size x size checker of `cell`-texel squares, colours a and b (with their alphas), mipmapped.
std::shared_ptr<const TextureImage> checker(int size, int cell, Rgba a, Rgba b) {
  auto image = std::make_shared<TextureImage>();
  image->name = "checker";
  TextureLevel l;
  l.width = l.height = size;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const Rgba& c = ((x / cell + y / cell) % 2) ? b : a;
      l.rgba.insert(l.rgba.end(), c.begin(), c.end());
    }
  image->levels.push_back(std::move(l));
  buildMipmaps(*image);
  return image;
}

// A 2x2 image of four distinct texels: (s, t) = (0, 0), (1, 0), (0, 1), (1, 1) in that order.
std::shared_ptr<const TextureImage> fourTexels() {
  auto image = std::make_shared<TextureImage>();
  image->name = "four";
  TextureLevel l;
  l.width = l.height = 2;
  l.rgba = {200, 30, 40, 255, 20, 210, 60, 255, 10, 70, 220, 255, 230, 180, 90, 255};
  image->levels.push_back(std::move(l));
  buildMipmaps(*image);
  return image;
}

// A quad in the z = 0 plane from (x0, y0) to (x1, y1), facing +z, with texture coordinates from
// (s0, t0) at the lower left to (s1, t1) at the upper right (or none).
std::shared_ptr<Mesh> quad(glm::vec2 p0, glm::vec2 p1, glm::vec2 st0, glm::vec2 st1, bool texcoords = true) {
  auto m = std::make_shared<Mesh>();
  m->positions = {{p0.x, p0.y, 0}, {p1.x, p0.y, 0}, {p1.x, p1.y, 0}, {p0.x, p1.y, 0}};
  m->normals.assign(4, glm::vec3(0, 0, 1));
  if (texcoords) m->texcoords = {{st0.x, st0.y}, {st1.x, st0.y}, {st1.x, st1.y}, {st0.x, st1.y}};
  m->indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// 64x64, an orthographic camera whose view is exactly [-1, 1]^2, one white directional light
// from the eye.
Scene baseScene() {
  Scene s;
  s.image.width = s.image.height = 64;
  s.image.background = {0.1f, 0.1f, 0.1f, 1.0f};
  s.camera.projection = Projection::Orthographic;
  s.camera.eye = {0, 0, 3};
  s.camera.near = 0.1f;
  s.camera.far = 10.0f;
  Light l;
  l.position = {0.3f, 0.4f, 1.0f, 0.0f};
  s.lights.push_back(l);
  return s;
}

Object texturedObject(std::shared_ptr<Mesh> mesh, Texture t) {
  Object o;
  o.name = "quad";
  o.mesh = std::move(mesh);
  o.material.texture = std::move(t);
  return o;
}

Texture textureOf(std::shared_ptr<const TextureImage> image, TextureFilter min, TextureFilter mag,
                  TextureEnv env = TextureEnv::Modulate, TextureWrap wrap = TextureWrap::Repeat) {
  Texture t;
  t.image = std::move(image);
  t.minFilter = min;
  t.magFilter = mag;
  t.env = env;
  t.wrapS = t.wrapT = wrap;
  return t;
}

Rgba pixel(const Image& im, int x, int y) {
  const std::uint8_t* p = im.pixel(x, y);
  return {p[0], p[1], p[2], p[3]};
}

// The gl backend against Mesa's fixed function and, with `raster`, the software rasterizer too
// (both take the level of detail per 2x2 quad from differences of (s, t), as llvmpipe does).
Image expectVsMesa(const Scene& scene, const std::string& label, bool raster = true) {
  const Image mesa = mesa::renderWithMesa(scene);
  Image gl = renderGl(scene);
  expectAgree(gl, mesa, label, "gl", "mesa_ff");
  if (raster) {
    expectAgree(gl, rasterize(scene), label, "gl", "raster");
  } else {
    const mesa::test::DiffStats d = mesa::test::compareImages(gl, rasterize(scene), kTolerance);
    std::printf("[ stats    ] %s gl vs raster (not asserted): %zu of %zu pixels over %d/255 (%.4f%%), mean |diff| %.4f/255, "
                "max %d/255 at (%d, %d)\n",
                label.c_str(), d.over, d.pixels, kTolerance, 100.0 * d.overFraction, d.meanAbs, d.maxAbs, d.worstX, d.worstY);
  }
  return gl;
}

// Two renderings that a test means to tell apart differ in many pixels (so that a state both
// renderers ignored would not pass unnoticed).
void expectDiffer(const Image& a, const Image& b, const std::string& what) {
  const mesa::test::DiffStats d = mesa::test::compareImages(a, b, kTolerance);
  EXPECT_GT(d.overFraction, 0.05) << what << ": the images should differ";
}

const Rgba kRed{220, 40, 30, 255}, kCream{240, 230, 200, 255};

TEST(GlTexture, NearestMagnificationVsMesa) {
  Scene s = baseScene();
  s.objects.push_back(texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}),
                                     textureOf(checker(8, 1, kRed, kCream), TextureFilter::Nearest, TextureFilter::Nearest)));
  expectVsMesa(s, "tex_nearest_mag");
}

TEST(GlTexture, LinearMagnificationVsMesa) {
  Scene s = baseScene();
  s.objects.push_back(texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}),
                                     textureOf(checker(8, 1, kRed, kCream), TextureFilter::Linear, TextureFilter::Linear)));
  const Image linear = expectVsMesa(s, "tex_linear_mag");
  s.objects[0].material.texture->magFilter = TextureFilter::Nearest;
  expectDiffer(linear, renderGl(s), "linear vs nearest magnification");
}

// A floor receding to the horizon, its checker repeated 40 times: minification across many levels.
Scene recedingPlane(TextureFilter min) {
  Scene s = baseScene();
  s.image.width = 96;
  s.image.height = 64;
  s.camera.projection = Projection::Perspective;
  s.camera.eye = {0, 1, 2};
  s.camera.center = {0, 0, -6};
  s.camera.far = 100.0f;
  auto m = quad({-4, -40}, {4, 2}, {0, 0}, {8, 40});
  Object o = texturedObject(m, textureOf(checker(64, 8, kRed, kCream), min, TextureFilter::Linear));
  o.worldFromObject = glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, 0, -1, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0, 0, 0, 1));
  s.lights[0].position = {0.2f, 1.0f, 0.5f, 0.0f};
  s.objects.push_back(o);
  return s;
}

TEST(GlTexture, LinearMipmapLinearMinificationVsMesa) {
  const Image trilinear = expectVsMesa(recedingPlane(TextureFilter::LinearMipmapLinear), "tex_linear_mipmap_linear");
  expectDiffer(trilinear, renderGl(recedingPlane(TextureFilter::Linear)), "linear_mipmap_linear vs linear");
}

// Phong has no fixed-function counterpart, but on a plane under a directional light with an
// infinite viewer n.l and n.h are the same everywhere, so Phong's lit colour is Gouraud's: the gl
// backend's Phong + trilinear texture + separate specular against Mesa's Gouraud.
TEST(GlTexture, PhongMinificationVsMesaGouraud) {
  Scene s = recedingPlane(TextureFilter::LinearMipmapLinear);
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  s.lights[0].position = {0.0f, 1.0f, 0.3f, 0.0f};
  s.objects[0].material.specular = {0.5f, 0.5f, 0.5f, 1};
  s.objects[0].material.shininess = 2;
  const Image mesa = mesa::renderWithMesa(s);
  s.render.shading = Shading::Phong;
  const Image phong = renderGl(s);
  expectAgree(phong, mesa, "tex_phong_receding", "gl_phong", "mesa_ff_gouraud");
  // The specular term is there: without it the image is darker.
  s.objects[0].material.specular = {0, 0, 0, 1};
  expectDiffer(phong, renderGl(s), "with and without specular");
}

TEST(GlTexture, NearestMipmapNearestMinificationVsMesa) {
  const Image nearest = expectVsMesa(recedingPlane(TextureFilter::NearestMipmapNearest), "tex_nearest_mipmap_nearest");
  expectDiffer(nearest, renderGl(recedingPlane(TextureFilter::LinearMipmapLinear)), "nearest_mipmap_nearest vs linear_mipmap_linear");
}

TEST(GlTexture, WrapModesVsMesa) {
  std::vector<Image> images;
  for (TextureWrap w : {TextureWrap::Repeat, TextureWrap::ClampToEdge, TextureWrap::MirroredRepeat}) {
    Scene s = baseScene();
    s.objects.push_back(texturedObject(quad({-1, -1}, {1, 1}, {-1.3f, -0.7f}, {1.8f, 2.2f}),
                                       textureOf(checker(8, 2, kRed, kCream), TextureFilter::Linear, TextureFilter::Linear,
                                                 TextureEnv::Modulate, w)));
    images.push_back(expectVsMesa(s, std::string("tex_wrap_") + nameOf(w)));
  }
  expectDiffer(images[0], images[1], "repeat vs clamp_to_edge");
  expectDiffer(images[0], images[2], "repeat vs mirrored_repeat");
  expectDiffer(images[1], images[2], "clamp_to_edge vs mirrored_repeat");
}

// The texture matrix (glMatrixMode(GL_TEXTURE)): an affine scale, rotation and translation of (s, t).
TEST(GlTexture, TextureMatrixVsMesa) {
  Scene s = baseScene();
  Texture t = textureOf(checker(8, 1, kRed, kCream), TextureFilter::LinearMipmapLinear, TextureFilter::Linear);
  t.matrix = glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, 0.1f, 0.0f)) *
             glm::rotate(glm::mat4(1.0f), glm::radians(30.0f), glm::vec3(0, 0, 1)) * glm::scale(glm::mat4(1.0f), glm::vec3(3, 2, 1));
  s.objects.push_back(texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}), t));
  const Image transformed = expectVsMesa(s, "tex_matrix");
  s.objects[0].material.texture->matrix = glm::mat4(1.0f);
  expectDiffer(transformed, renderGl(s), "with and without the texture matrix");
}

TEST(GlTexture, EnvironmentsVsMesa) {
  // Alpha varies (one square opaque, the other a quarter), so that decal's Ct At + Cf (1 - At) shows.
  const auto image = checker(8, 2, {220, 40, 30, 255}, {40, 200, 240, 64});
  std::vector<Image> images;
  for (TextureEnv env : {TextureEnv::Modulate, TextureEnv::Replace, TextureEnv::Decal}) {
    Scene s = baseScene();
    Object o = texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}),
                              textureOf(image, TextureFilter::Nearest, TextureFilter::Nearest, env));
    o.material.diffuse = {0.9f, 0.7f, 0.2f, 0.6f};
    s.objects.push_back(o);
    images.push_back(expectVsMesa(s, std::string("tex_env_") + nameOf(env)));
  }
  expectDiffer(images[0], images[1], "modulate vs replace");
  expectDiffer(images[0], images[2], "modulate vs decal");
  expectDiffer(images[1], images[2], "replace vs decal");
}

// The whole quad in the highlight (directional light and infinite viewer along +z: n.h = 1) over
// a dark texture 51/255. Primary = 0.2 * 0.2 + 0.8 = 0.84 (plus specular 1 under single colour).
Scene highlightScene(ColorControl cc, Shading shading) {
  Scene s = baseScene();
  s.lights[0].position = {0, 0, 1, 0};
  s.lightModel.colorControl = cc;
  s.render.shading = shading;
  const Rgba dark{51, 51, 51, 255};
  Object o = texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}),
                            textureOf(checker(4, 1, dark, dark), TextureFilter::Nearest, TextureFilter::Nearest));
  o.material.specular = {1, 1, 1, 1};
  o.material.shininess = 20;
  s.objects.push_back(o);
  return s;
}

TEST(GlTexture, SeparateSpecularIsAddedAfterTexturing) {
  for (Shading sh : {Shading::Gouraud, Shading::Flat, Shading::Phong}) {
    // separate: 0.84 * 0.2 + 1 -> 1 (white); single: min(1, 0.84 + 1) * 0.2 = 51/255.
    const Image sep = renderGl(highlightScene(ColorControl::SeparateSpecular, sh));
    const Image single = renderGl(highlightScene(ColorControl::Single, sh));
    expectAgree(sep, rasterize(highlightScene(ColorControl::SeparateSpecular, sh)),
                std::string("tex_separate_specular_") + nameOf(sh), "gl", "raster");
    for (auto [x, y] : {std::pair{32, 32}, std::pair{5, 58}, std::pair{60, 3}}) {
      const Rgba a = pixel(sep, x, y), b = pixel(single, x, y);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(a[std::size_t(c)], 255) << nameOf(sh) << " separate, pixel " << x << "," << y;
        EXPECT_NEAR(b[std::size_t(c)], 51, 1) << nameOf(sh) << " single, pixel " << x << "," << y;
      }
    }
    if (sh != Shading::Phong) {
      expectVsMesa(highlightScene(ColorControl::SeparateSpecular, sh), std::string("tex_separate_specular_") + nameOf(sh));
      expectVsMesa(highlightScene(ColorControl::Single, sh), std::string("tex_single_color_") + nameOf(sh));
    }
  }
}

TEST(GlTexture, FlatShadingVsMesa) {
  Scene s = baseScene();
  s.lightModel.localViewer = true;
  s.lights[0].position = {0.5f, 0.5f, 1.0f, 1.0f};  // positional: the vertices' colours differ
  s.render.shading = Shading::Flat;
  Object o = texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {2, 2}),
                            textureOf(checker(16, 2, kRed, kCream), TextureFilter::LinearMipmapLinear, TextureFilter::Linear));
  o.material.specular = {0.6f, 0.6f, 0.6f, 1};
  o.material.shininess = 10;
  s.lightModel.colorControl = ColorControl::SeparateSpecular;
  s.objects.push_back(o);
  expectVsMesa(s, "tex_flat");
  s.render.shading = Shading::Gouraud;
  expectVsMesa(s, "tex_gouraud_positional");
}

// Texturing composes with the rest of the pipeline: two-sided lighting (a quad seen from behind,
// its back material textured too), colour material with per-vertex colours, and fog after the
// colour sum.
TEST(GlTexture, ComposesWithTwoSidedColorMaterialAndFogVsMesa) {
  const Texture t = textureOf(checker(16, 2, kRed, kCream), TextureFilter::LinearMipmapLinear, TextureFilter::Linear);
  for (Shading sh : {Shading::Gouraud, Shading::Flat}) {
    Scene two = baseScene();
    two.render.shading = sh;
    two.lightModel.twoSide = true;
    two.lightModel.colorControl = ColorControl::SeparateSpecular;
    Object back = texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1.5f, 1.5f}), t);
    back.worldFromObject = glm::mat4(glm::vec4(-1, 0, 0, 0), glm::vec4(0, 1, 0, 0), glm::vec4(0, 0, -1, 0), glm::vec4(0, 0, 0, 1));
    back.backMaterial = Material{};
    back.backMaterial->diffuse = {0.3f, 0.9f, 0.4f, 1};
    back.backMaterial->specular = {0.7f, 0.7f, 0.7f, 1};
    back.backMaterial->shininess = 5;
    two.lights[0].position = {0.4f, 0.2f, 1.0f, 1.0f};
    two.objects.push_back(back);
    expectVsMesa(two, std::string("tex_two_sided_") + nameOf(sh));

    Scene cm = baseScene();
    cm.render.shading = sh;
    auto m = quad({-1, -1}, {1, 1}, {0, 0}, {1, 1});
    m->colors = {{1, 0.2f, 0.2f, 1}, {0.2f, 1, 0.2f, 1}, {0.2f, 0.2f, 1, 1}, {1, 1, 0.2f, 1}};
    Object o = texturedObject(m, t);
    o.colorMaterial = ColorMaterial{ColorMaterialMode::AmbientAndDiffuse, Face::FrontAndBack};
    cm.objects.push_back(o);
    expectVsMesa(cm, std::string("tex_color_material_") + nameOf(sh));

    Scene fog = recedingPlane(TextureFilter::LinearMipmapLinear);
    fog.render.shading = sh;
    fog.fog = Fog{FogMode::Linear, 2.0f, 30.0f, 1.0f, {0.5f, 0.6f, 0.7f, 1.0f}};
    expectVsMesa(fog, std::string("tex_fog_") + nameOf(sh));
  }
}

// Phong has no fixed-function counterpart: the lit colour per fragment by hand. A directional
// light along +z, diffuse 0.8 and scene ambient 0.2 * 0.2: primary 0.84 everywhere, modulated by
// the four texels under nearest filtering.
TEST(GlTexture, PhongModulateByHand) {
  Scene s = baseScene();
  s.lights[0].position = {0, 0, 1, 0};
  s.render.shading = Shading::Phong;
  s.objects.push_back(texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}),
                                     textureOf(fourTexels(), TextureFilter::Nearest, TextureFilter::Nearest)));
  const Image im = renderGl(s);
  expectAgree(im, rasterize(s), "tex_phong_modulate", "gl", "raster");
  const TextureLevel& l = s.objects[0].material.texture->image->levels[0];
  for (auto [x, y, texel] : {std::tuple{10, 50, 0}, std::tuple{50, 50, 1}, std::tuple{10, 10, 2}, std::tuple{50, 10, 3}}) {
    const Rgba p = pixel(im, x, y);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(p[std::size_t(c)], 0.84 * l.rgba[std::size_t(texel * 4 + c)], 1.0) << "pixel " << x << "," << y;
  }
}

// A quad filling the view with a 2x2 texture, nearest, replace: every pixel is its texel exactly.
TEST(GlTexture, ReplaceNearestGivesTexelsExactly) {
  Scene s = baseScene();
  s.objects.push_back(texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}),
                                     textureOf(fourTexels(), TextureFilter::Nearest, TextureFilter::Nearest, TextureEnv::Replace)));
  const TextureLevel& l = s.objects[0].material.texture->image->levels[0];
  for (Shading sh : {Shading::Gouraud, Shading::Flat, Shading::Phong}) {
    s.render.shading = sh;
    const Image im = renderGl(s);
    int wrong = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const int texel = (x >= 32 ? 1 : 0) + (y < 32 ? 2 : 0);  // image rows top first; t = 0 at the bottom
        const Rgba p = pixel(im, x, y);
        for (int c = 0; c < 4; ++c) wrong += p[std::size_t(c)] != l.rgba[std::size_t(texel * 4 + c)];
      }
    EXPECT_EQ(wrong, 0) << nameOf(sh);
    if (sh != Shading::Phong) {
      const Image mesa = mesa::renderWithMesa(s);
      EXPECT_EQ(pixel(mesa, 10, 50), pixel(im, 10, 50));
      EXPECT_EQ(pixel(mesa, 50, 10), pixel(im, 50, 10));
    }
  }
}

// Without texture coordinates every fragment samples (0, 0): GL's current texture coordinate.
TEST(GlTexture, NoTexcoordsSampleTheOrigin) {
  Scene s = baseScene();
  s.objects.push_back(texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}, /*texcoords=*/false),
                                     textureOf(fourTexels(), TextureFilter::Nearest, TextureFilter::Nearest, TextureEnv::Replace)));
  const Image im = renderGl(s);
  EXPECT_EQ(pixel(im, 50, 10), (Rgba{200, 30, 40, 255}));
  expectVsMesa(s, "tex_no_texcoords");
}

// Mesh materials, one textured and one not, and an untextured object beside: the texture is bound
// per material run and GL_TEXTURE_2D disabled for the others.
Scene meshMaterialRunScene() {
  Scene s = baseScene();
  auto m = quad({-1, -1}, {1, 1}, {0, 0}, {2, 2});
  // Unshare the two triangles so that each has its own material.
  auto mm = std::make_shared<Mesh>();
  for (std::uint32_t i : m->indices) {
    mm->positions.push_back(m->positions[i]);
    mm->normals.push_back(m->normals[i]);
    mm->texcoords.push_back(m->texcoords[i]);
    mm->indices.push_back(std::uint32_t(mm->indices.size()));
  }
  Material a, b;
  a.texture = textureOf(checker(8, 1, kRed, kCream), TextureFilter::Linear, TextureFilter::Nearest, TextureEnv::Modulate);
  b.diffuse = {0.2f, 0.6f, 0.9f, 1};
  mm->materials = {a, b};
  mm->vertexMaterial = {0, 0, 0, 1, 1, 1};
  Object o;
  o.name = "materials";
  o.mesh = mm;
  o.useMeshMaterials = true;
  o.worldFromObject = glm::mat4(0.5f);
  o.worldFromObject[3] = glm::vec4(-0.45f, 0.0f, 0.0f, 1.0f);
  s.objects.push_back(o);
  Object plain;
  plain.name = "plain";
  plain.mesh = quad({0.1f, -0.5f}, {0.9f, 0.5f}, {0, 0}, {1, 1});
  s.objects.push_back(plain);
  return s;
}

TEST(GlTexture, MeshMaterialRunsVsMesa) { expectVsMesa(meshMaterialRunScene(), "tex_mesh_materials"); }

// `glint shaders` output with texturing, compiled and fed by a separate program (uniforms.json's
// "textures" and the scene's texels), renders the gl backend's image in every dialect.
TEST(GlTexture, ShaderExportRoundTrip) {
  std::vector<std::pair<std::string, Scene>> scenes = {{"receding", recedingPlane(TextureFilter::LinearMipmapLinear)},
                                                       {"mesh_materials", meshMaterialRunScene()}};
  scenes[0].second.objects[0].material.texture->matrix = glm::scale(glm::mat4(1.0f), glm::vec3(0.5f, 1.5f, 1.0f));
  scenes[1].second.lightModel.colorControl = ColorControl::SeparateSpecular;
  scenes[1].second.objects[1].material.specular = {1, 1, 1, 1};
  scenes[1].second.objects[1].material.shininess = 8;
  scenes[1].second.objects[1].lighting = false;
  scenes[1].second.objects[1].material.texture =
      textureOf(fourTexels(), TextureFilter::Nearest, TextureFilter::Linear, TextureEnv::Decal, TextureWrap::MirroredRepeat);
  for (auto& [name, s] : scenes)
    for (GlslVersion v : {GlslVersion::Glsl330, GlslVersion::Essl300, GlslVersion::Essl100})
      for (Shading sh : {Shading::Flat, Shading::Gouraud, Shading::Phong}) {
        if (v == GlslVersion::Essl100 && sh == Shading::Flat) continue;
        const Scene scene = withShading(s, sh);
        const std::string vn = v == GlslVersion::Glsl330 ? "glsl330" : v == GlslVersion::Essl300 ? "essl300" : "essl100";
        const std::filesystem::path dir = glint::testing::freshDir() / (name + vn + nameOf(sh));
        writeShaderFiles(exportShaders(scene, v), dir);
        const Image backend = renderGl(scene);
        const gl::Api api = v == GlslVersion::Glsl330 ? gl::Api::GlCore33 : v == GlslVersion::Essl300 ? gl::Api::Gles3 : gl::Api::Gles2;
        gl::EglContext context(api);
        const Image exported = renderExported(dir, scene, api, true);
        expectAgree(exported, backend, "tex_export_" + name + "_" + vn + "_" + nameOf(sh), "exported", "gl");
        if (v == GlslVersion::Glsl330) {
          EXPECT_EQ(mesa::test::compareImages(exported, backend, 0).maxAbs, 0) << name << " " << nameOf(sh);
        }
      }
}

// An unlit object is textured too: its colour (the material's diffuse) is the primary colour.
TEST(GlTexture, UnlitModulateByHand) {
  Scene s = baseScene();
  Object o = texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}),
                            textureOf(fourTexels(), TextureFilter::Nearest, TextureFilter::Nearest));
  o.lighting = false;
  o.material.diffuse = {0.5f, 1.0f, 0.25f, 1.0f};
  s.objects.push_back(o);
  const TextureLevel& l = s.objects[0].material.texture->image->levels[0];
  for (Shading sh : {Shading::Gouraud, Shading::Flat}) {
    s.render.shading = sh;
    const Image im = renderGl(s);
    expectAgree(im, rasterize(s), std::string("tex_unlit_") + nameOf(sh), "gl", "raster");
    const Rgba p = pixel(im, 50, 10);  // texel 3
    EXPECT_NEAR(p[0], 0.5 * l.rgba[12], 1.0);
    EXPECT_NEAR(p[1], 1.0 * l.rgba[13], 1.0);
    EXPECT_NEAR(p[2], 0.25 * l.rgba[14], 1.0);
  }
}

TEST(GlTexture, ShaderTextHasTexturing) {
  Scene s = baseScene();
  s.objects.push_back(texturedObject(quad({-1, -1}, {1, 1}, {0, 0}, {1, 1}),
                                     textureOf(fourTexels(), TextureFilter::Nearest, TextureFilter::Nearest)));
  for (gl::Dialect d : {gl::Dialect::Glsl330, gl::Dialect::Essl300, gl::Dialect::Essl100}) {
    const gl::SceneShaders sh = gl::generateSceneShaders(s, d);
    ASSERT_EQ(sh.programs.size(), 1u);
    EXPECT_TRUE(sh.programs[0].textured);
    EXPECT_NE(sh.programs[0].vertex.find("texcoord"), std::string::npos);
    EXPECT_NE(sh.programs[0].fragment.find(d == gl::Dialect::Essl100 ? "texture2D(tex" : "texture(tex"), std::string::npos);
    EXPECT_NE(gl::uniformsJson(sh, s).find("\"textures\""), std::string::npos);
  }
  // Without the texture, the untextured program.
  s.objects[0].material.texture.reset();
  EXPECT_FALSE(gl::generateSceneShaders(s, gl::Dialect::Essl300).programs[0].textured);
}

}  // namespace
}  // namespace glint::gltest
