// The software rasterizer backend: Image rasterize(scene, options).
#pragma once
#include <glint/image.h>
#include <glint/scene.h>

#include <functional>
#include <memory>

namespace glint {

struct RasterOptions {
  int threads = 0;  // 0: all hardware threads. The output does not depend on this.
  // Called from worker threads with the fraction of tiles done; must be thread-safe.
  std::function<void(double)> progress;
};

Image rasterize(const Scene& scene, const RasterOptions& options = {});

// The same renderer, keeping its buffers between frames (for benchmarks and viewers).
// The scene is copied; its meshes are shared.
class RasterRenderer {
public:
  RasterRenderer(const Scene& scene, const RasterOptions& options);
  ~RasterRenderer();
  RasterRenderer(const RasterRenderer&) = delete;
  RasterRenderer& operator=(const RasterRenderer&) = delete;

  // Renders one frame into `out` (resized to the scene's image size).
  void render(Image& out);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glint
