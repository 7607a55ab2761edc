// The OpenGL backend: the scene through real OpenGL 3.3 core on a headless EGL context (Mesa
// llvmpipe without a GPU, the vendor driver where one exists), with GLSL generated from the
// scene's lighting state; and the export of those shaders for use in other programs.
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/renderer.h>
#include <glint/scene.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace glint {

// Renders as RasterRenderer does, through OpenGL: the same matrices, per-vertex data and lighting
// equation. Throws glint::Error (ErrorKind::Io) when no EGL display or context can be opened or a
// generated shader fails to compile or link (with the first line of the GL info log).
Image renderGl(const Scene& scene);

// The GL renderer keeping its context, programs and buffers between frames. The scene is copied;
// its meshes are shared. llvmpipe's thread count follows LP_NUM_THREADS at the first construction.
class GlRenderer final : public Renderer {
public:
  explicit GlRenderer(const Scene& scene);
  ~GlRenderer() override;
  GlRenderer(const GlRenderer&) = delete;
  GlRenderer& operator=(const GlRenderer&) = delete;

  // One frame into `out` (resized to the image size): clear, draw every object, glFinish,
  // glReadPixels, rows flipped to top-row-first. The shaders encode (linear or sRGB) into the
  // 8-bit framebuffer; with an image.exposure other than 1 the frame is the film below encoded,
  // except when every object is unlit: the shaders then expose too and the frame is the bytes.
  void render(Image& out) override;
  // The framebuffer's values decoded exactly (decode() in film.h): encoding the film with
  // exposure 1 gives the framebuffer's bytes; exposure scales values already rounded to 8 bits.
  // When every object is unlit (radiosity's display) the framebuffer holds exposed values (unlit
  // colours above 1 exposed before the 8-bit clamp) and the film is divided back by the
  // exposure: encoding it with the exposure gives the bytes; its values reach at most 1 / exposure.
  void render(Film& film) override;
  std::string description() const override;  // backend=gl renderer="..." platform=...
  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string platform() const;  // the EGL platform used: "surfaceless", "device" or "default"

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

enum class GlslVersion { Glsl330, Essl300, Essl100 };

// `glint shaders`: NAME.vert and NAME.frag for each shading mode the scene's objects use (flat,
// gouraud, phong; unlit_flat, unlit_gouraud for unlit objects) and uniforms.json with every uniform value (see docs/glsl.md). Throws
// glint::Error (ErrorKind::Scene) for flat shading under GLSL ES 1.00 (no flat interpolation).
struct ShaderFile {
  std::string name;  // file name, relative to the output directory
  std::string text;
};
std::vector<ShaderFile> exportShaders(const Scene& scene, GlslVersion version);

// Writes each file atomically (a temporary file renamed over it) into `dir`, created if missing.
// Returns the paths written. Throws glint::Error (ErrorKind::Io) on failure.
std::vector<std::filesystem::path> writeShaderFiles(const std::vector<ShaderFile>& files,
                                                    const std::filesystem::path& dir);

// `glint export-web`: one self-contained index.html drawing the scene with WebGL 2 through the
// GLSL ES 3.00 programs of `glint shaders --glsl 300es`, the uniform values of its uniforms.json
// and the meshes (base64-inlined), with orbit controls; at load it shows the scene's camera and
// image size (see docs/glsl.md). Throws glint::Error (Scene) for a mesh the gl backend refuses.
// Textures are embedded with all their levels and drawn as the gl backend draws them.
std::string exportWebPage(const Scene& scene);
// Writes exportWebPage(scene) atomically to dir/index.html (dir created if missing); returns the
// path. Throws glint::Error (ErrorKind::Io) on failure.
std::filesystem::path writeWebPage(const Scene& scene, const std::filesystem::path& dir);

}  // namespace glint
