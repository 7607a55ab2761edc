// The software rasterizer backend.
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/renderer.h>
#include <glint/scene.h>

#include <memory>

namespace glint {

using RasterOptions = RenderOptions;

// One frame of the scene's view.
Image rasterize(const Scene& scene, const RasterOptions& options = {});

// The rasterizer keeping its buffers between frames (for benchmarks and viewers). The scene is
// copied; its meshes are shared. A view other than the scene's (a light's, for a shadow-map pass)
// renders the scene's objects and lights from there into a target of the view's size.
class RasterRenderer final : public Renderer {
public:
  RasterRenderer(const Scene& scene, const RasterOptions& options = {});
  RasterRenderer(const Scene& scene, const View& view, const RasterOptions& options = {});
  ~RasterRenderer() override;
  RasterRenderer(const RasterRenderer&) = delete;
  RasterRenderer& operator=(const RasterRenderer&) = delete;

  void render(Film& film) override;
  void render(Image& out) override;  // resized to the view's size
  std::string description() const override;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glint
