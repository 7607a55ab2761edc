// The ray-tracing backends over Embree: `trace` (Whitted: the OpenGL lighting equation at each hit
// with shadow rays, mirrors and glass) and `path` (Monte Carlo path tracing of the rendering
// equation, the physical reading of the same scene). docs/scene-format.md#trace and #path give
// their exact semantics.
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/renderer.h>
#include <glint/scene.h>

#include <cstdint>
#include <memory>

namespace glint {

namespace trace {
struct PathTuning;  // src/trace/path.h
}

// Rays cast by the last render(), for benchmarks: camera rays, shadow rays, and the mirror and
// refraction rays of secondary bounces.
struct RayCounts {
  std::uint64_t primary = 0, shadow = 0, secondary = 0;
  std::uint64_t total() const { return primary + shadow + secondary; }
};

class TraceRenderer final : public Renderer {
public:
  // The scene is copied (its meshes shared); Embree's scene is built here. Throws glint::Error
  // (ErrorKind::Io) when Embree cannot start.
  TraceRenderer(const Scene& scene, const RenderOptions& options = {});
  ~TraceRenderer() override;
  void render(Film& film) override;
  void render(Image& image) override;
  // Rows [y0, y1) only: every pixel is traced alone, so the rows equal those of the whole frame.
  void renderRows(Film& film, int y0, int y1) override;
  void renderRows(Image& image, int y0, int y1) override;
  std::string description() const override;
  RayCounts rayCounts() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class PathRenderer final : public Renderer {
public:
  // The scene is copied (its meshes shared); Embree's scene is built here and the materials are
  // read physically, with one warning on stderr for each one scaled to conserve energy. Throws
  // glint::Error (ErrorKind::Io) when Embree cannot start.
  PathRenderer(const Scene& scene, const RenderOptions& options = {});
  // The same with the estimator's internal switches (tests and benchmarks).
  PathRenderer(const Scene& scene, const RenderOptions& options, const trace::PathTuning& tuning);
  ~PathRenderer() override;
  void render(Film& film) override;
  void render(Image& image) override;
  // Rows [y0, y1) only: every pixel is traced alone, so the rows equal those of the whole frame.
  // Samples that come out non-finite are dropped, with one warning for the call.
  void renderRows(Film& film, int y0, int y1) override;
  void renderRows(Image& image, int y0, int y1) override;
  std::string description() const override;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glint
