// The software rasterizer backend.
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/lighting.h>
#include <glint/outline.h>
#include <glint/renderer.h>
#include <glint/scene.h>

#include <cstdint>
#include <array>
#include <memory>
#include <optional>
#include <vector>

namespace glint {

using RasterOptions = RenderOptions;

// One fragment as the rasterizer computed it at a pixel (RasterRenderer::probe, for `glint
// explain`): where it came from, the lighting's inputs and each stage's output, in pipeline order.
struct FragmentProbe {
  std::uint32_t item = 0;  // the global input triangle, as renderItems numbers it
  int object = 0;          // its object's index among the frame's (the scene's objects in drawOrder)
  std::uint16_t materialIndex = 0;  // into the object's materials (the mesh's, else 0: the object's)
  Shading shading = Shading::Gouraud;  // as drawn (an unlit object's Phong draws as Gouraud)
  bool lighting = true;  // Object::lighting
  bool back = false;       // a back face (§3.5.1)
  bool backMaterial = false;  // lit with the back material (two-sided lighting, back face)
  enum Kind : std::uint8_t { kFill, kLine, kPoint } kind = kFill;  // polygon mode's primitive
  float depth = 0.0f;  // window z, [0, 1]
  // The lighting's inputs in eye space. Phong: the fragment's interpolated position and normal as
  // lit (facing the viewer's side, renormalized per render.normalize, a normal map applied) and the
  // material it was lit with (colour material and material maps applied). Flat and Gouraud: the
  // position and normal interpolated from the vertices for reference (the vertices were lit).
  glm::vec3 pEye{0.0f}, nEye{0.0f};
  std::optional<PreparedMaterial> material;  // Phong, lit objects
  std::vector<glm::vec3> visibility;  // render.shadows "map" (Phong): each light's shadow-map visibility
  // GGX material maps (Phong): the texels of base colour, metallic-roughness, normal and occlusion
  // maps ((1, 1, 1, 1) where absent) and the inputs they gave.
  bool mapped = false;
  std::array<glm::vec4, 4> mapTexels{};
  GgxInputs mapInputs;
  // Flat and Gouraud: the input triangle's three vertices as the vertex stage lit them (the
  // material with colour material applied, the stored colour: primary, and secondary apart when
  // texturing comes between), and the fragment's perspective-correct barycentric weights.
  struct Vertex {
    std::uint32_t index = 0;  // into the mesh
    glm::vec3 pEye{0.0f}, nEye{0.0f};
    std::optional<PreparedMaterial> material;  // lit objects
    glm::vec4 color{0.0f};
    glm::vec3 secondary{0.0f};
    std::vector<glm::vec3> visibility;  // render.shadows "map": each light's, as the vertex was lit
  };
  std::array<Vertex, 3> vertices{};
  int provoking = 2;  // flat shading's vertex (§2.14.7: the last)
  glm::vec3 weights{0.0f};
  // The colour that left the lighting stage (Phong: clamped; Gouraud: interpolated; flat: the
  // provoking vertex's), the secondary colour when it is added after texturing.
  glm::vec4 lit{0.0f};
  glm::vec3 litSecondary{0.0f};
  bool splitSpecular = false;
  // Texturing (§3.8): the coordinates, level of detail and texel of the base texture, the colour
  // after the texture environment; the emission texture's texel.
  bool textured = false, emissionTextured = false;
  glm::vec2 texcoord{0.0f};
  float lod = 0.0f;
  glm::vec4 texel{0.0f}, afterTexture{0.0f}, emissionTexel{0.0f};
  TextureEnv env = TextureEnv::Modulate;
  // Fog (§3.10).
  bool fogged = false;
  float fogCoordinate = 0.0f, fogFactor = 1.0f;
  glm::vec4 color{0.0f};  // the fragment's colour, linear, before blending and encoding
};

// Everything that made one pixel: the background, the nearest opaque (or alpha-tested) fragment,
// the blended fragments over it in order, and the pixel as render() writes it.
struct PixelProbe {
  int x = 0, y = 0;  // image pixels, row 0 the top
  glm::vec4 background{0.0f};
  std::optional<FragmentProbe> surface;
  std::vector<FragmentProbe> blended;  // in drawing order, those passing the depth test
  bool blendEncoded = false;           // blended in the encoded (sRGB) values, as GL's framebuffer
  // render.outline: why the pixel is on the outline (None: it is not, or there is no outline) and
  // the surface the rule saw there (SurfaceBuffer's value).
  OutlineEdge outline = OutlineEdge::None;
  glm::vec4 outlineSurface{0.0f, 0.0f, 0.0f, kNoSurface};
  glm::vec4 linear{0.0f};              // render(Film&)'s value (the outline applied)
  std::array<std::uint8_t, 4> rgba8{};  // render(Image&)'s value
};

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

  // A depth pass (a shadow map): per pixel (row-major, row 0 the top) the view depth -z_eye of
  // the visible opaque or alpha-tested surface at the pixel centre, +infinity where there is none.
  // Perspective: 1 / (the interpolated 1/w); orthographic: from the window depth. The same
  // visibility as renderItems; does not depend on the thread count.
  void renderViewDepth(std::vector<float>& depth);

  // The pixel (x, y) (0 <= x < width, 0 <= y < height, row 0 the top) explained: every fragment
  // that reached it with what each stage computed. Runs the geometry stages and that pixel's tile.
  PixelProbe probe(int x, int y);
  // Per pixel (row-major, row 0 the top), the terms of lighting().lights[light] at the visible
  // opaque (or alpha-tested) fragment of a lit Phong object, as explain reports them; nullopt for
  // the background and other fragments. For the teaching views, on a scene whose objects are all
  // Phong. Does not depend on the thread count.
  void renderLightTerms(std::size_t light, std::vector<std::optional<LightTerm>>& out);
  // The lighting state the frame lit with (the lights enabled, in eye space, in the scene's order).
  const LightingState& lighting() const;
  // Light culling (render.light_culling, Light::range): after a frame, how many lights the
  // per-fragment (Phong) lighting of each cell of kCullCell x kCullCell pixels evaluated, cells
  // row by row (the right and bottom ones clipped to the image); empty when nothing was culled
  // (no light has a range, or culling is off). Each kTileSize tile's list holds the lights that
  // reach the part of the tile's frustum its fragments lie in; each cell's, those of the tile's
  // that reach the cell's part (a tile with blended fragments uses the tile's list throughout).
  static constexpr int kTileSize = 64, kCullCell = 16;
  const std::vector<std::uint32_t>& lightListCounts() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glint
