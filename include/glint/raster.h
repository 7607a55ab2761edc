// The software rasterizer backend.
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/renderer.h>
#include <glint/scene.h>

#include <cstdint>
#include <memory>
#include <vector>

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

  // An item buffer of the view (Weghorst, Hooper and Greenberg 1984, "Improved Computational
  // Methods for Ray Tracing"): per pixel, row-major with row 0 the top, the global index of the
  // input triangle visible there (the scene's objects in order, each mesh's triangles in order;
  // a clipped triangle keeps its index), or kNoItem. The same triangle wins each pixel as in
  // render(): the vertex stage, then clipping, set-up, the scene's culling (render.cull) and the
  // depth test; nothing is resolved or shaded. The vertex stage still lights the vertices of Flat
  // and Gouraud objects: make the objects Shading::Phong to skip that too. Does not depend on the
  // thread count; `items` is resized to width x height.
  static constexpr std::uint32_t kNoItem = 0xFFFFFFFFu;
  void renderItems(std::vector<std::uint32_t>& items);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glint
