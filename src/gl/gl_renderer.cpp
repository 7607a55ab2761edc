// The gl backend: the scene drawn by gl::SceneDraw on an OpenGL 3.3 core context of a headless
// EGL display, into an RGBA8 + depth24 FBO read back after glFinish.
#include <glint/gl.h>

#include <glint/error.h>

#include "gl/egl_context.h"
#include "gl/gl_api.h"
#include "gl/outline_pass.h"
#include "gl/scene_draw.h"

namespace glint {

struct GlRenderer::Impl {
  gl::EglContext context;
  std::unique_ptr<gl::Framebuffer> framebuffer;
  std::unique_ptr<gl::SceneDraw> draw;
  std::unique_ptr<gl::OutlinePass> outline;  // render.outline

  explicit Impl(const Scene& scene)
      : context(gl::Api::GlCore33,
                scene.render.gl.display == GlDisplay::Mesa ? gl::DisplayChoice::MesaSurfaceless : gl::DisplayChoice::Best) {
    context.makeCurrent();
    if (scene.image.width <= 0 || scene.image.height <= 0)
      throw Error("", "", "gl: image size must be positive", ErrorKind::Io);
    framebuffer = std::make_unique<gl::Framebuffer>(scene.image.width, scene.image.height);
    draw = std::make_unique<gl::SceneDraw>(scene, scene.render.outline.has_value());
    if (scene.render.outline)
      outline = std::make_unique<gl::OutlinePass>(scene.image.width, scene.image.height, *scene.render.outline,
                                                  scene.camera.clipFromEye(scene.image.width, scene.image.height),
                                                  scene.image.encoding, draw->framebufferExposure());
  }

  ~Impl() {
    context.makeCurrent();
    draw.reset();
    outline.reset();
    framebuffer.reset();
  }

  void render(Image& out) {
    context.makeCurrent();
    if (outline) {
      outline->bindScene();
      draw->draw();
      outline->resolve(*framebuffer);
    } else {
      framebuffer->bind();
      draw->draw();
    }
    glFinish();
    framebuffer->read(out);
    gl::checkGlError("read-back");
  }
};

GlRenderer::GlRenderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
GlRenderer::~GlRenderer() = default;
void GlRenderer::render(Image& out) {
  const ImageSettings& image = impl_->draw->scene().image;
  if (image.exposure == 1.0f || impl_->draw->framebufferExposure() == image.exposure) {
    impl_->render(out);  // the framebuffer's bytes are the encoded (and exposed) film
    return;
  }
  Film film;
  render(film);
  out = encode(film, encoderFor(image));
}
void GlRenderer::render(Film& film) {
  Image image;
  impl_->render(image);
  film = decode(image, impl_->draw->scene().image.encoding);
  // A framebuffer of exposed values (every object unlit): the film is divided back, so that the
  // encoder's exposure gives the framebuffer's bytes again. Its values reach at most 1 / exposure.
  if (const float e = impl_->draw->framebufferExposure(); e != 1.0f)
    for (std::size_t i = 0; i < film.rgba.size(); i += 4)
      for (std::size_t k = 0; k < 3; ++k) film.rgba[i + k] /= e;
}
std::string GlRenderer::description() const {
  // A gl frame: clear, draws, glFinish, glReadPixels and the row flip into the image.
  return "backend=gl renderer=\"" + renderer() + "\" platform=" + platform() + " frame=draw+glFinish+glReadPixels";
}
std::string GlRenderer::renderer() const { return impl_->context.renderer(); }
std::string GlRenderer::platform() const { return impl_->context.platform(); }

Image renderGl(const Scene& scene) {
  GlRenderer r(scene);
  return renderImage(r);
}

}  // namespace glint
