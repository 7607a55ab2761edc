// Drawing a radiosity solution: its display triangles as one unlit object whose vertex colours are
// the radiances, Gouraud-shaded by the rasterizer (or the gl backend) from the scene's camera.
// show_mesh outlines the elements: a second pass draws each element in a flat colour that encodes
// its index (an item buffer), and the pixels where that index changes are drawn in black.
#include <glint/radiosity.h>

#include <glint/error.h>
#include <glint/raster.h>

#include <cmath>
#include <memory>

namespace glint {

namespace {

}  // namespace

Scene radiosityDisplayScene(const Scene& scene, const RadiositySolution& s) {
  Scene d;
  d.image = scene.image;
  d.camera = scene.camera;
  d.render.shading = Shading::Gouraud;
  d.render.cull = scene.render.cull;
  d.render.raster = scene.render.raster;
  auto mesh = std::make_shared<Mesh>();
  mesh->positions = s.positions;
  mesh->normals.assign(s.positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
  mesh->indices = s.indices;
  mesh->colors.reserve(s.radiance.size());
  for (const glm::vec3& r : s.radiance) mesh->colors.emplace_back(r, 1.0f);
  Object o;
  o.name = "radiosity solution";
  o.mesh = mesh;
  o.lighting = false;
  d.objects.push_back(std::move(o));
  return d;
}

namespace {

// The item-buffer scene: every display triangle with its own three vertices, all coloured with
// its element's index (exact in a float up to 2^24), drawn flat over a background of -1.
Scene itemScene(const Scene& scene, const RadiositySolution& s) {
  Scene d = radiosityDisplayScene(scene, RadiositySolution{});
  d.render.shading = Shading::Flat;
  d.image.background = glm::vec4(-1.0f, -1.0f, -1.0f, 1.0f);
  auto mesh = std::make_shared<Mesh>();
  for (std::size_t t = 0; t < s.element.size(); ++t) {
    const float id = float(s.element[t]);
    for (int k = 0; k < 3; ++k) {
      mesh->indices.push_back(std::uint32_t(mesh->positions.size()));
      mesh->positions.push_back(s.positions[s.indices[3 * t + std::size_t(k)]]);
      mesh->colors.emplace_back(id, 0.0f, 0.0f, 1.0f);
    }
  }
  mesh->normals.assign(mesh->positions.size(), glm::vec3(0.0f, 0.0f, 1.0f));
  d.objects[0].mesh = mesh;
  return d;
}

}  // namespace

struct RadiosityRenderer::Impl {
  Scene scene;
  RadiositySolution solution;
  RenderOptions options;
  std::unique_ptr<Renderer> display, items;

  Impl(const Scene& s, RadiositySolution sol, std::unique_ptr<Renderer> displayRenderer, const RenderOptions& o)
      : scene(s), solution(std::move(sol)), options(o), display(std::move(displayRenderer)) {
    if (solution.elements >= (1u << 24)) throw Error("", "render/radiosity", "too many elements to draw");
    if (!display) display = std::make_unique<RasterRenderer>(radiosityDisplayScene(scene, solution), RenderOptions{options.threads, options.progress, {}});
    if (scene.render.radiosity.showMesh) items = std::make_unique<RasterRenderer>(itemScene(scene, solution), RenderOptions{options.threads, {}, {}});
  }

  void render(Film& film) {
    display->render(film);
    if (!items) return;
    Film ids;
    items->render(ids);
    // An edge pixel: its element differs from the one to its right or below (or it borders the
    // background while showing an element). The outline is one pixel wide, on the upper-left side.
    for (int y = 0; y < film.height; ++y)
      for (int x = 0; x < film.width; ++x) {
        const float id = ids.pixel(x, y)[0];
        if (id < 0.0f) continue;
        const bool edge = (x + 1 < film.width && ids.pixel(x + 1, y)[0] != id) || (y + 1 < film.height && ids.pixel(x, y + 1)[0] != id);
        if (!edge) continue;
        float* p = film.pixel(x, y);
        p[0] = p[1] = p[2] = 0.0f;
      }
  }
};

RadiosityRenderer::RadiosityRenderer(const Scene& scene, RadiositySolution solution, std::unique_ptr<Renderer> display,
                                     const RenderOptions& options)
    : impl_(std::make_unique<Impl>(scene, std::move(solution), std::move(display), options)) {}
RadiosityRenderer::~RadiosityRenderer() = default;

void RadiosityRenderer::render(Film& film) { impl_->render(film); }
void RadiosityRenderer::render(Image& image) {
  if (!impl_->items) {
    impl_->display->render(image);
    return;
  }
  Film film;
  impl_->render(film);
  image = encode(film, encoderFor(impl_->scene.image));
}
std::string RadiosityRenderer::description() const {
  return "backend=radiosity (" + impl_->solution.method + ") display: " + impl_->display->description();
}
const RadiositySolution& RadiosityRenderer::solution() const { return impl_->solution; }

}  // namespace glint
