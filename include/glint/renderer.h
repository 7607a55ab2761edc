// The renderer interface: every backend renders a scene's view into a film of linear RGBA floats
// (or straight into an 8-bit image encoded with the scene's image settings); makeRenderer makes
// one by name. The CLI, the benchmarks and the tests dispatch through here, once.
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/scene.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>

namespace glint {

struct RenderOptions {
  int threads = 0;  // 0: render.raster.threads, then every hardware thread. Output does not depend on it.
  // Called from worker threads with the fraction done; must be thread-safe. May be empty.
  std::function<void(double)> progress;
  // Progress lines of long stages that are not pixels (the radiosity solver's iterations and
  // unshot power), without a newline; may be empty.
  std::function<void(const std::string&)> status;
};

class Renderer {
public:
  virtual ~Renderer() = default;
  // One frame of linear RGBA values; `film` is resized to the view.
  virtual void render(Film& film) = 0;
  // One frame encoded for 8-bit output: the bytes of encode(film, encoderFor(scene.image)).
  virtual void render(Image& image) = 0;
  // Rows [y0, y1) of the view (0 <= y0 < y1 <= height, row 0 the top): `film` becomes width x (y1 - y0)
  // holding exactly the values render(Film&) gives in those rows. Default: renders all and crops;
  // backends that trace pixels independently override it to render only those rows.
  virtual void renderRows(Film& film, int y0, int y1);
  virtual void renderRows(Image& image, int y0, int y1);  // likewise, encoded
  // What renders, for `glint bench`: "backend=raster threads=2".
  virtual std::string description() const = 0;
};

// The index-th (1-based) of count horizontal strips of a frame, for `glint render --tile I/N`.
struct Strip {
  int index = 1, count = 1;
};

// The rows [y0, y1) of the index-th of count strips of an image `height` rows high:
// [floor((index - 1) * height / count), floor(index * height / count)), so every row is in exactly
// one strip and strips differ in height by at most one row. Throws glint::Error ("--tile 5/4: ...")
// unless 1 <= index <= count <= height.
std::pair<int, int> stripRows(int height, int index, int count);

// Whether this glint was built with the backend (gl needs EGL and OpenGL at build time).
bool backendBuiltIn(Backend backend);

// The backend of scene.render.backend, or the one named. Throws glint::Error (ErrorKind::Io)
// naming the backend when it is not built in, or when it cannot start (no EGL display).
std::unique_ptr<Renderer> makeRenderer(const Scene& scene, const RenderOptions& options = {});
std::unique_ptr<Renderer> makeRenderer(Backend backend, const Scene& scene, const RenderOptions& options = {});

// The radiosity backend drawing a solution solved before (`glint render --solution FILE`), from
// the scene's camera, with render.radiosity.display's backend.
struct RadiositySolution;
std::unique_ptr<Renderer> makeRadiosityRenderer(const Scene& scene, RadiositySolution solution, const RenderOptions& options = {});

// One frame from a renderer.
inline Film renderFilm(Renderer& renderer) {
  Film film;
  renderer.render(film);
  return film;
}
inline Image renderImage(Renderer& renderer) {
  Image image;
  renderer.render(image);
  return image;
}

}  // namespace glint
