// The radiosity backend: the scene's diffuse light transport solved once, independently of the
// view, then drawn from a camera with Gouraud shading by the rasterizer
// (docs/scene-format.md#radiosity gives the method and every setting).
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/renderer.h>
#include <glint/scene.h>

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace glint {

// A solution ready to draw from any camera: the elements as display triangles with the radiance
// B/π (W m^-2 sr^-1, the `path` backend's units) at each vertex, averaged over the elements that
// meet there; an element with a neighbour's vertex on its edge (a T-vertex) is fanned around its
// centre through that vertex, so the drawn surface has neither cracks nor seams.
struct RadiositySolution {
  std::vector<glm::vec3> positions;     // world space
  std::vector<glm::vec3> radiance;      // per position
  std::vector<std::uint32_t> indices;   // 3 per display triangle, counter-clockwise front
  std::vector<std::uint32_t> element;   // per display triangle: the element it draws
  std::uint32_t elements = 0;           // how many elements
  // How it was solved, for messages.
  std::string method;                   // "progressive, ray form factors, 1024 elements"
  int iterations = 0;
  double remainingFraction = 0.0;       // the stopping quantity over the emitted power
  bool converged = false;
};

// Solves the scene's render.radiosity settings. Throws glint::Error on settings it cannot meet
// (a dense matrix too large for memory, no surfaces). options.status receives progress lines.
RadiositySolution solveRadiosity(const Scene& scene, const RenderOptions& options = {});

// A solution file: .json (readable) or .bin (little-endian binary, "GLINTRAD" header); written
// atomically. Reading checks every count and index and names the file and field on error.
void writeRadiositySolution(const RadiositySolution& solution, const std::string& path);
RadiositySolution readRadiositySolution(const std::string& path);

// The scene that draws a solution: the scene's camera, image settings and render.cull, and one
// unlit object (Object::lighting off) of the display triangles, its vertex colours the radiances.
Scene radiosityDisplayScene(const Scene& scene, const RadiositySolution& solution);

// Draws a solution with `display`, a renderer of radiosityDisplayScene(scene, solution) (null: the
// rasterizer's), outlining the elements when render.radiosity.show_mesh is on. makeRenderer
// (renderer.h) makes one with the display backend that render.radiosity.display names.
class RadiosityRenderer final : public Renderer {
public:
  RadiosityRenderer(const Scene& scene, RadiositySolution solution, std::unique_ptr<Renderer> display = nullptr,
                    const RenderOptions& options = {});
  ~RadiosityRenderer() override;
  RadiosityRenderer(const RadiosityRenderer&) = delete;
  RadiosityRenderer& operator=(const RadiosityRenderer&) = delete;

  void render(Film& film) override;
  void render(Image& image) override;
  std::string description() const override;
  const RadiositySolution& solution() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glint
