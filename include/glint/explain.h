// Explain a pixel (`glint explain`, the viewer's pixel overlay): which fragments made it and the
// lighting equation's terms at each, as the raster backend computed them, with the final 8-bit
// value of the backend asked for. docs/explain.md documents the text and the JSON keys.
#pragma once
#include <glint/lighting.h>
#include <glint/image.h>
#include <glint/raster.h>
#include <glint/scene.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace glint {

// The equation (§2.14.1 eq. 2.1; GGX: docs/scene-format.md#ggx) at one lit point.
struct LightingExplanation {
  glm::vec3 pEye{0.0f}, nEye{0.0f}, vEye{0.0f};  // the point, the normal lit with, V
  bool infiniteViewer = true;                    // V = (0, 0, 1) (GL's default, not GGX)
  PreparedMaterial material;
  glm::vec3 emission{0.0f}, sceneAmbient{0.0f};  // e_m and a_m a_cs (GGX: emissive, ambient C ao)
  std::vector<int> lightIndex;                   // per term: its index in scene.lights
  std::vector<LightTerm> lights;                 // per enabled light
  LightSum sum;                                  // before clamping
  LitColor clamped;                              // each colour clamped to [0, 1]
  glm::vec4 color{0.0f};                         // the colour sum (§3.9) clamped: combine(clamped)
  bool shadowed = false;  // render.shadows "map": lit with each light's visibility (LightTerm::visibility)
};

// The equation at a point, evaluated as the scalar lighting path does (shadeTerms), with the
// lights' shadow-map visibility where given.
LightingExplanation explainLighting(const Scene& scene, const LightingState& state, const PreparedMaterial& material,
                                    const glm::vec3& pEye, const glm::vec3& nEye, std::span<const glm::vec3> visibility = {});

struct FragmentExplanation {
  FragmentProbe probe;
  int object = -1;              // index into scene.objects
  std::size_t triangle = 0;     // within the object's mesh
  Shading shading = Shading::Gouraud;
  bool lit = true;
  std::string materialName;     // the mesh material's name, or "" (the object's material)
  // Phong: the equation at the fragment. Flat and Gouraud: at each of the three vertices (flat
  // uses the provoking vertex's colour).
  std::optional<LightingExplanation> fragment;
  std::array<std::optional<LightingExplanation>, 3> vertices;
};

struct PixelExplanation {
  int x = 0, y = 0;
  Backend backend = Backend::Raster;
  Encoding encoding = Encoding::Linear;
  float exposure = 1.0f;
  glm::vec4 background{0.0f};
  std::optional<FragmentExplanation> surface;  // the nearest opaque (or alpha-tested) fragment
  std::vector<FragmentExplanation> blended;    // blended over it, in drawing order
  bool blendEncoded = false;                   // blended in sRGB-encoded values
  // render.outline: why the pixel is on the outline (None: not on it) and the surface the rule
  // saw there (unit eye normal, eye depth).
  OutlineEdge outline = OutlineEdge::None;
  glm::vec4 outlineSurface{0.0f};
  // The pixel from the fragments' colours: background or surface, each blend, then encoded (then
  // the outline's colour mixed in).
  std::array<std::uint8_t, 4> fromFragments{};
  std::array<std::uint8_t, 4> raster{};  // the raster backend's rendered pixel
  std::array<std::uint8_t, 4> rgba8{};   // the asked backend's rendered pixel
};

// The pixel (x, y) of the scene's image (row 0 the top, as PNG stores it). backend: Raster or Gl
// (the gl backend's pixel is read from its render; the terms are the raster backend's, which the
// suite holds it to). Throws glint::Error naming X or Y when outside the image, and for the ray
// backends, which do not evaluate this equation per pixel.
PixelExplanation explainPixel(const Scene& scene, int x, int y, Backend backend = Backend::Raster);

// Many pixels of one scene: the geometry (and the gl backend's frame) computed once. The scene
// must outlive it.
class PixelExplainer {
public:
  explicit PixelExplainer(const Scene& scene, Backend backend = Backend::Raster);
  PixelExplanation explain(int x, int y);

private:
  const Scene& scene_;
  Backend backend_;
  RasterRenderer raster_;
  Image image_;  // the gl backend's frame
};

// The teaching views' false colours (docs/explain.md#teaching-views): one term of one light at
// every pixel, per fragment.
enum class TermView { NDotL, NDotH, Attenuation, Spot };
inline constexpr NamedValue<TermView> kTermViewNames[] = {
    {"n_dot_l", TermView::NDotL}, {"n_dot_h", TermView::NDotH}, {"attenuation", TermView::Attenuation}, {"spot", TermView::Spot}};

// The term's value (n.L in [-1, 1]; n.h (r.v under Phong reflection) clamped at 0, attenuation and
// spot >= 0; each whether the equation uses it at the point or not) and its colour: [0, 1] along black, red, yellow, white (values over 1 are
// white); negative n.L in blues; outside a spot cone dark grey.
float termValue(TermView view, const LightTerm& t);
glm::vec3 termColor(TermView view, const LightTerm& t);

// The image of `view` for scene.lights[light] (enabled): the scene with every object shaded Phong
// (the term per fragment at the visible opaque fragment), each pixel termColor's, encoded linearly;
// the background and unlit objects keep the background colour and mid grey. Throws glint::Error
// naming the light when it is out of range or disabled.
Image termImage(const Scene& scene, TermView view, int light);

// The light-count view (`glint render --term light_count`): the scene shaded Phong by the raster
// backend with light culling on, each covered pixel coloured by how many lights its 16-pixel
// cell's list holds (RasterRenderer::lightListCounts), count / most along termColor's scale
// (black, red, yellow, white at `most`); the background keeps its colour. `most` and `mean`
// (over cells with a covered pixel) are returned; without any ranged light every count is the
// light count.
struct LightCountView {
  Image image;
  std::uint32_t most = 0;
  double mean = 0.0;
};
LightCountView lightCountImage(const Scene& scene);

// Human-readable lines (docs/explain.md), and one JSON object whose top-level "rgba8" is the pixel.
std::string explanationText(const Scene& scene, const PixelExplanation& e);
std::string explanationJson(const Scene& scene, const PixelExplanation& e);

}  // namespace glint
