// The scene: plain data with OpenGL's meaning and defaults. Knows nothing of any backend.
#pragma once
#include <glm/glm.hpp>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

enum class Shading { Flat, Gouraud, Phong };
// How a surface reflects each light: OpenGL's Blinn-Phong (GL_LIGHT_MODEL's default), the
// Phong r.v variant, Cook-Torrance GGX with glTF's metallic-roughness (issue 11 §4,
// docs/scene-format.md#ggx), or toon (cel) shading on the Blinn-Phong terms (ToonMaterial).
enum class Reflection { BlinnPhong, Phong, Ggx, Toon };
enum class Cull { None, Back, Front };
// glPolygonMode (OpenGL 2.1 §3.5.4): how a polygon of each facing is rasterized.
enum class PolygonMode { Fill, Line, Point };
struct PolygonModes {
  PolygonMode front = PolygonMode::Fill, back = PolygonMode::Fill;
  bool fill() const { return front == PolygonMode::Fill && back == PolygonMode::Fill; }
  bool operator==(const PolygonModes&) const = default;
};
enum class ColorControl { Single, SeparateSpecular };
// glColorMaterial (OpenGL 2.1 §2.14.3): with GL_COLOR_MATERIAL enabled, the current colour (per
// vertex: the mesh's colours, else the object's constant colour) replaces the chosen material
// property, or ambient and diffuse both, of the chosen face(s). None: GL_COLOR_MATERIAL disabled.
enum class ColorMaterialMode { None, Ambient, Diffuse, AmbientAndDiffuse, Specular, Emission };
enum class Face { Front, Back, FrontAndBack };
struct ColorMaterial {
  ColorMaterialMode mode = ColorMaterialMode::None;
  Face face = Face::FrontAndBack;  // GL's default
  bool enabled() const { return mode != ColorMaterialMode::None; }
  bool operator==(const ColorMaterial&) const = default;
};
enum class Encoding { Linear, Srgb };
enum class ExrPixels { Half, Float };
enum class Projection { Perspective, Orthographic };
enum class LightFrame { Eye, World };

// OpenGL's fixed-function texture stage (OpenGL 2.1 §3.8), one 2D texture per material.
// glTexEnv's GL_TEXTURE_ENV_MODE: how the texel colour Ct (alpha At) combines with the fragment's
// lit primary colour Cf (alpha Af), before the secondary (specular) colour is added (§3.9):
//   modulate: Cf * Ct, Af * At;  replace: Ct, At;  decal: Cf * (1 - At) + Ct * At, Af.
enum class TextureEnv { Modulate, Replace, Decal };
// GL_TEXTURE_MIN_FILTER (all six) and GL_TEXTURE_MAG_FILTER (Nearest or Linear).
enum class TextureFilter {
  Nearest, Linear, NearestMipmapNearest, LinearMipmapNearest, NearestMipmapLinear, LinearMipmapLinear
};
// GL_TEXTURE_WRAP_S / _T: GL_REPEAT, GL_CLAMP_TO_EDGE, GL_MIRRORED_REPEAT.
enum class TextureWrap { Repeat, ClampToEdge, MirroredRepeat };

// material.alpha_mode: what a fragment's alpha does (OpenGL 2.1 §4.1.4, §4.1.8). The fragment's
// alpha is the lit primary colour's (the diffuse alpha), combined with the texel's by the texture
// environment; fog keeps it (docs/scene-format.md#alpha).
//   opaque: GL's default state (no alpha test, no blending); the alpha is written as computed.
//   mask:   glAlphaFunc(GL_GEQUAL, alphaCutoff): a fragment with alpha < cutoff is discarded
//           (neither colour nor depth written).
//   blend:  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA) on colour and alpha, depth test on,
//           glDepthMask(GL_FALSE); drawn after every other object, back to front (drawOrder).
enum class AlphaMode : std::uint8_t { Opaque, Mask, Blend };

// An RGBA8 image as GL stores a texture: levels[0] is the image, row 0 at t = 0 (the bottom of the
// picture as it is viewed; loaders flip), then its mipmaps down to 1x1, each level
// max(1, floor(size / 2)) of the one before (textureMipmaps in texture.h builds them).
struct TextureLevel {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // width * height * 4, row-major from t = 0
};
struct TextureImage {
  std::string name;  // the file (or "FILE#images/N") it came from, for messages and `glint info`
  std::vector<TextureLevel> levels;
  int width() const { return levels.empty() ? 0 : levels[0].width; }
  int height() const { return levels.empty() ? 0 : levels[0].height; }
};

// material.texture: an image and the GL state it is sampled with. glint's defaults are what GL
// applications set (trilinear minification, repeat), not GL's initial NEAREST_MIPMAP_LINEAR.
struct Texture {
  std::shared_ptr<const TextureImage> image;
  TextureEnv env = TextureEnv::Modulate;
  TextureFilter minFilter = TextureFilter::LinearMipmapLinear;
  TextureFilter magFilter = TextureFilter::Linear;  // Nearest or Linear
  TextureWrap wrapS = TextureWrap::Repeat, wrapT = TextureWrap::Repeat;
  // The texture matrix (glMatrixMode(GL_TEXTURE)), affine: each vertex's (s, t, 0, 1) is
  // multiplied by it before interpolation, e.g. a scale that repeats a texture over a floor.
  glm::mat4 matrix{1.0f};
  bool operator==(const Texture&) const = default;
};

// A texture a material refers to (used by the physically based backends of later issues): the
// image's file, or "FILE#images/N" for an image embedded in a model file; empty: none.
struct TextureRef {
  std::string source;
  int texCoord = 0;  // which TEXCOORD_n set
  bool empty() const { return source.empty(); }
};

// glTF 2.0's metallic-roughness material (glTF 2.0 spec §3.9.2): what `reflection: "ggx"` shades
// with. Importers also derive the GL terms of Material from it (docs/scene-format.md#gltf). The
// defaults are the scene format's (a plastic); glTF's own (metallic 1, roughness 1) are set by
// its importer.
struct PbrMaterial {
  glm::vec4 baseColor{1.0f};   // linear RGBA
  float metallic = 0.0f;       // [0, 1]
  float roughness = 0.5f;      // [0, 1], perceptual (alpha = roughness^2)
  glm::vec3 emissive{0.0f};    // emitted radiance, linear RGB (emissiveStrength applied)
  float ao = 1.0f;             // [0, 1], ambient occlusion: scales the constant ambient term
  float normalScale = 1.0f;
  float occlusionStrength = 1.0f;
  TextureRef baseColorTexture, metallicRoughnessTexture, normalTexture, occlusionTexture, emissiveTexture;
};

// Toon (cel) shading, `reflection: "toon"` (docs/scene-format.md#toon): the Blinn-Phong equation with
// each light's diffuse factor n.L quantised and its specular a hard step.
//   bands (the default): n.L replaced by q = (thresholds t_j <= n.L) / (number of thresholds), so
//     [0.2, 0.5, 0.8] gives the levels 0, 1/3, 2/3, 1; the diffuse term q d_m d_l where n.L > 0;
//   two colours (Angel's example, `colors` given): the diffuse term colors[1] where
//     n.L >= threshold, else colors[0], on both sides of the terminator (neither d_m nor the
//     light's colour: with one white light and no ambient the surface shows the two colours);
//   specular: s_m s_l where n.L > 0 and (n.h)^shininess >= specularThreshold, else nothing.
// Ambient, emission, attenuation and spot cones are GL's.
constexpr std::size_t kMaxToonBands = 4;
struct ToonMaterial {
  std::vector<float> bands{0.2f, 0.5f, 0.8f};  // 1..kMaxToonBands ascending thresholds in (0, 1]
  float specularThreshold = 0.5f;              // [0, 1]; above 1: no highlight
  bool twoColor = false;
  glm::vec3 colors[2] = {glm::vec3(0.0f), glm::vec3(1.0f)};  // below, at or above threshold
  float threshold = 0.5f;                                      // [-1, 1]
};

// How light leaves a surface. The GL terms are glMaterial's state (OpenGL 2.1 Table 6.8
// defaults), used by every backend's local lighting. The optics are what ray backends add:
// a perfect mirror weighted per channel by `reflective`, a perfect refraction weighted by
// `transmissive` with index `ior`. `pbr` describes the surface physically when a model gave it.
// `emission` makes an object a light source for the global-illumination backends.
struct Material {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  glm::vec4 diffuse{0.8f, 0.8f, 0.8f, 1.0f};
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 emission{0.0f, 0.0f, 0.0f, 1.0f};
  float shininess = 0.0f;  // [0, 128]

  glm::vec3 reflective{0.0f};    // [0, 1] per channel: mirror weight
  glm::vec3 transmissive{0.0f};  // [0, 1] per channel: refracted weight
  float ior = 1.0f;              // index of refraction (>= 1; 1: no bending)

  std::optional<PbrMaterial> pbr;
  std::optional<ToonMaterial> toon;  // reflection "toon"'s parameters (their defaults when absent)
  // The reflection model of this material; none: the scene's render.reflection. Ggx shades with
  // `pbr` (PbrMaterial's defaults when absent) and ignores the GL terms above.
  std::optional<Reflection> reflection;
  // glEnable(GL_TEXTURE_2D) with this texture bound, for the backends that draw triangles
  // (raster, gl); a mesh without texture coordinates samples at (0, 0), GL's current texcoord.
  std::optional<Texture> texture;
  // An emission texture (glTF's emissiveTexture, or "emission_texture"): when set, the emission
  // (GL: `emission`; GGX: pbr.emissive) is left out of the lit colour, and the raster and gl
  // backends add texel.rgb x that emission after texturing and the secondary colour, clamped to
  // [0, 1], sampled at the (s, t) that `texture` is (after its matrix). Its image holds linear
  // values (sRGB-decoded when loaded: linearizedImage); its env is unused.
  std::optional<Texture> emissionTexture;
  // The metallic-roughness maps (glTF's textures of the same names, or "metallic_roughness_texture",
  // "normal_texture", "occlusion_texture"): per-fragment inputs of a GGX material lit with Phong
  // shading, sampled at the (s, t) that `texture` is (after its matrix), each with its own filters
  // and level of detail, texels read as linear values (docs/scene-format.md#material-maps):
  //   metallic = pbr.metallic x B, roughness = pbr.roughness x G (metallicRoughnessTexture);
  //   n = normalize(T x + B y + N z), (x, y, z) = normalize((2 texel - 1) (s, s, 1)), s = pbr.normalScale,
  //     in the frame of the interpolated normal N and tangent Mesh::tangents (normalTexture);
  //   ao = pbr.ao (1 + pbr.occlusionStrength (R - 1)), scaling the ambient term (occlusionTexture).
  // Under the same conditions `texture` is the base colour map, C = pbr.baseColor x texel (its env
  // unused), instead of the texture stage on the lit colour. Flat and Gouraud shading light each
  // vertex, so they ignore these three and keep the texture stage.
  std::optional<Texture> metallicRoughnessTexture, normalTexture, occlusionTexture;
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;  // [0, 1], AlphaMode::Mask

  bool emits() const { return emission.r > 0.0f || emission.g > 0.0f || emission.b > 0.0f; }
};

// glLight state. Position and spot direction are given in `frame`, then `transform` (the
// modelview ops in force within that frame when glLight was called) maps them to eye space.
struct Light {
  bool enabled = true;
  glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};  // w = 0: directional
  LightFrame frame = LightFrame::Eye;
  glm::mat4 transform{1.0f};
  glm::vec4 ambient{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 diffuse{1.0f, 1.0f, 1.0f, 1.0f};   // glint: white for every light
  glm::vec4 specular{1.0f, 1.0f, 1.0f, 1.0f};
  glm::vec3 spotDirection{0.0f, 0.0f, -1.0f};
  float spotExponent = 0.0f;  // [0, 128]
  float spotCutoff = 180.0f;  // [0, 90] or 180
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // constant, linear, quadratic; each >= 0
  // > 0: a spherical area light of this radius around `position` (positional lights only), for
  // the ray backends' soft shadows. The raster and gl backends light from its centre.
  float radius = 0.0f;
  // The path tracer's physical reading: radiant intensity (point, spot) or irradiance
  // (directional) is diffuse * intensity. The GL backends ignore it.
  float intensity = 1.0f;
  // render.shadows "map": the raster backend renders a shadow map from this light (spot:
  // perspective; point, and a spot wider than 80 degrees: a cube; directional: orthographic,
  // fitted to the view) and a fragment it does not see gets only the light's ambient term.
  bool shadow = false;
  // > 0: the light's reach (point and spot lights; world units, or eye units for an eye-frame
  // light, not scaled by its transform). Every term of the light (ambient, diffuse, specular) is
  // multiplied by the window rangeWindow(d, range) = max(1 - (d / range)^4, 0)^2 (lighting.h) of
  // its distance d, which falls smoothly to exactly zero at d = range, so culling the light where
  // it cannot reach changes nothing. 0: unbounded, as in OpenGL. The raster, gl and trace
  // backends apply it; the path tracer and radiosity read lights physically and ignore it.
  float range = 0.0f;
};

// glLightModel state.
struct LightModel {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  bool localViewer = false;
  bool twoSide = false;
  ColorControl colorControl = ColorControl::Single;
  // light_model.color_material: the scene's default for objects that set none (and whose mesh's
  // file says nothing, Mesh::colorMaterial).
  ColorMaterial colorMaterial;
};

// glFog state (OpenGL 2.1 §3.10; defaults of Table 6.13). Scene::fog absent: GL_FOG disabled.
// The fog coordinate is the eye-plane distance |z_eye| (Mesa's legacy-GL default), the factor f
// is evaluated per fragment and clamped to [0, 1]; rgb = f * C + (1 - f) * color, alpha kept.
enum class FogMode { Linear, Exp, Exp2 };
struct Fog {
  FogMode mode = FogMode::Exp;
  float start = 0.0f, end = 1.0f;  // linear
  float density = 1.0f;            // exp, exp2; >= 0
  glm::vec4 color{0.0f};           // [0, 1]; alpha unused
};

struct Camera {
  glm::vec3 eye{0.0f, 0.0f, 5.0f};
  glm::vec3 center{0.0f, 0.0f, 0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  Projection projection = Projection::Perspective;
  float fovy = 45.0f;               // degrees
  std::optional<float> aspect;      // default width / height
  float left = -1.0f, right = 1.0f, bottom = -1.0f, top = 1.0f;  // orthographic
  float near = 0.1f, far = 100.0f;
  // "fit": true in the scene file (or --fit): fitCamera places it. Loaders apply it for the file's
  // image size; whoever changes the size afterwards (--width, --height) applies it again.
  bool fit = false;

  // gluLookAt.
  glm::mat4 eyeFromWorld() const;
  // gluPerspective or glOrtho for an image of the given size.
  glm::mat4 clipFromEye(int width, int height) const;
};

// Whether gluLookAt has a frame: the eye differs from the centre and the up vector is neither zero
// nor parallel to the viewing direction (computed in double, so large coordinates do not overflow).
bool upIsUsable(const Camera& camera);

enum class SphereBase { Tetrahedron, Icosahedron };
// Where the normals of a shape's triangles come from: the shape's own (the exact sphere's), each
// triangle's face normal, or smoothNormals (shapes.h) at a crease angle.
enum class ShapeNormals { Vertex, Face, Averaged };
constexpr float kDefaultCreaseAngle = 60.0f;  // degrees; smoothNormals' default for "averaged"

// An exact sphere in object coordinates: ray backends intersect it as it is; the backends that
// draw triangles draw tessellate(sphere) (shapes.h), made from the fields below.
struct Sphere {
  glm::vec3 center{0.0f};
  float radius = 1.0f;
  int subdivisions = 4;  // recursive subdivisions of the base solid
  SphereBase base = SphereBase::Tetrahedron;
  ShapeNormals normals = ShapeNormals::Vertex;
  float creaseAngle = kDefaultCreaseAngle;  // for ShapeNormals::Averaged
};

// Triangles as an indexed list: 3 indices per triangle, counter-clockwise front faces.
// normals[i] belongs to positions[i].
//
// A mesh may carry its own materials (OBJ usemtl, glTF primitives): `materials` lists them and
// `vertexMaterial[i]` says which one vertex i uses. Loaders never share a vertex between two
// materials, so all three vertices of a triangle agree. Both empty: the object's material.
struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> indices;
  std::vector<Material> materials;
  std::vector<std::string> materialNames;
  std::vector<std::uint16_t> vertexMaterial;
  // Per-vertex linear RGBA colours (one per position, or none): drawn as they are by an object
  // whose `lighting` is off (the radiosity backend's display: radiance per vertex), and the current
  // colour of colour material (ColorMaterial) for a lit one. Loaders fill them from OBJ `v x y z r
  // g b` and glTF COLOR_0. Empty: the object's constant colour.
  std::vector<glm::vec4> colors;
  // Per-vertex texture coordinates (s, t), one per position, or none: t = 0 is the bottom row of
  // an image (OBJ vt as it is; glTF's TEXCOORD_0 as (u, 1 - v) after KHR_texture_transform). The
  // procedural shapes generate theirs (docs/scene-format.md#texture-coordinates).
  std::vector<glm::vec2> texcoords;
  // Per-vertex object-space tangents (one per position, or none), for normal maps: xyz the unit
  // direction of increasing s, w = +-1 so that the bitangent w cross(N, T) is the direction of
  // increasing t, up the image (glTF's TANGENT as it is: its bitangent points up the image too). The
  // glTF loader reads TANGENT; generateTangents() derives them from the texture coordinates.
  std::vector<glm::vec4> tangents;
  // What the file's colours mean, when the format says (glTF: COLOR_0 multiplies the base colour,
  // read as ambient_and_diffuse): the colour material of objects that set none.
  std::optional<ColorMaterial> colorMaterial;
  std::size_t droppedTriangles = 0;  // zero-area triangles removed while loading or building
  std::size_t triangleCount() const { return indices.size() / 3; }
  bool hasMaterials() const { return !materials.empty() && vertexMaterial.size() == positions.size(); }
  bool hasColors() const { return !colors.empty() && colors.size() == positions.size(); }
  bool hasTexcoords() const { return !texcoords.empty() && texcoords.size() == positions.size(); }
  bool hasTangents() const { return !tangents.empty() && tangents.size() == positions.size(); }
};

struct Object {
  std::string name;                       // for messages and `glint info`
  std::optional<Sphere> sphere;           // the exact shape, when the object is a sphere
  std::shared_ptr<const Mesh> mesh;       // the triangles (for a sphere: tessellate(*sphere))
  Material material;                      // front (and back unless backMaterial is set)
  std::optional<Material> backMaterial;
  bool useMeshMaterials = false;          // light with the mesh's own materials (front and back)
  std::optional<Shading> shading;         // overrides RenderSettings::shading
  // Off: as glDisable(GL_LIGHTING), the object shows its colour unlit: Mesh::colors per vertex
  // (interpolated as Gouraud; flat takes the provoking vertex's), else its material's diffuse.
  // Unlike GL's fixed-point colours they are not clamped before the film, so radiances above 1
  // reach image.exposure. Phong shading draws such an object as Gouraud.
  bool lighting = true;
  // Colour material (glColorMaterial): the object's, else its mesh's (Mesh::colorMaterial), else
  // the scene's (LightModel::colorMaterial). `color` is the current colour for a mesh without
  // vertex colours (glColor; GL's default white).
  std::optional<ColorMaterial> colorMaterial;
  glm::vec4 color{1.0f};
  glm::mat4 worldFromObject{1.0f};
  // The index of the scene file's /objects entry this object came from (a glTF model gives
  // several objects one entry); -1 for objects made otherwise.
  int fileObject = -1;
  const Material& back() const { return backMaterial ? *backMaterial : material; }
};

// The colour material an object is lit with: its own, else its mesh's, else the scene's.
ColorMaterial colorMaterialOf(const Object& object, const LightModel& model);

struct ImageSettings {
  int width = 512;
  int height = 512;
  glm::vec4 background{0.0f, 0.0f, 0.0f, 1.0f};
  Encoding encoding = Encoding::Linear;  // the transfer function of 8-bit outputs (PNG)
  float exposure = 1.0f;                 // linear multiplier applied at output, before encoding
  ExrPixels exr = ExrPixels::Half;       // pixel type of .exr outputs (linear, exposure applied)
};

// The backends (renderer.h makes one by name).
enum class Backend { Raster, Gl, Trace, Path, Radiosity };

// render.raster: the software rasterizer's settings.
struct RasterSettings {
  int threads = 0;  // 0: all hardware threads (--threads overrides). The image does not depend on it.
};

// render.gl: the OpenGL backend's settings.
enum class GlDisplay { Best, Mesa };
// render.gl.lighting: how the gl backend evaluates many lights. forward: every light in
// straight-line code per program (at most kMaxGlLights); clustered: the view frustum cut into a
// grid of clusters, each with the list of lights whose range reaches it, the shader looping over
// its fragment's (or vertex's) cluster; deferred: a G-buffer pass, then one lighting pass per
// pixel over the pixel's cluster list.
enum class GlLighting { Forward, Clustered, Deferred };
struct GlSettings {
  // best: a GPU's driver where one exists, else Mesa (llvmpipe); mesa: Mesa's surfaceless
  // platform only, the same renderer on every machine.
  GlDisplay display = GlDisplay::Best;
  GlLighting lighting = GlLighting::Forward;
};

// render.trace: the Whitted ray tracer (docs/scene-format.md#trace gives the exact semantics).
struct TraceSettings {
  int samples = 1;         // stratified samples per pixel; 1: through the pixel centre
  int maxDepth = 5;        // reflection and refraction levels; a ray past it contributes black
  int lightSamples = 16;   // shadow rays per area light (a light with radius > 0)
  bool shadows = true;     // false: every light is visible from everywhere (the raster image)
};

// render.path: the path tracer (docs/scene-format.md#path: the physical reading of the scene).
struct PathSettings {
  int samples = 64;   // stratified samples per pixel
  int maxDepth = 32;  // path vertices after the camera's
};

// render.radiosity: the radiosity backend (docs/scene-format.md#radiosity gives the semantics).
enum class FormFactorMethod { Ray, Hemicube };
enum class RadiositySolver { Progressive, GaussSeidel, Hierarchical };
struct RadiositySettings {
  float patchSize = 0.0f;  // longest patch edge, scene units; 0: a 16th of the scene's largest extent
  // Adaptive subdivision: an element whose vertex radiances differ by more than refine times the
  // brightest reflected radiance is split in four, up to refineLevels times; 0: off.
  float refine = 0.0f;
  int refineLevels = 3;
  FormFactorMethod formFactors = FormFactorMethod::Ray;
  int samples = 16;                 // ray form factors: rays per element pair
  int hemicubeResolution = 128;     // hemicube: pixels across the top face
  RadiositySolver solver = RadiositySolver::Progressive;
  float tolerance = 1e-3f;          // stop when the unshot (or changed) power is below this share of the emitted
  int maxIterations = 1000000;      // shots (progressive) or sweeps (Gauss-Seidel, hierarchical)
  float epsilon = 1e-3f;            // hierarchical: link refinement threshold (form factor x radiosity)
  int maxDepth = 4;                 // hierarchical: quadtree levels below each patch
  int lightSamples = 16;            // direct light from point, spot and directional lights: points per element
  bool showMesh = false;            // draw the elements' edges over the solution
  Backend display = Backend::Raster;  // what draws the solution: raster or gl
};

// render.normalize: what happens to a normal after the normal matrix (OpenGL 2.1 §2.11.3).
// Always: GL_NORMALIZE (renormalized to unit length); Rescale: GL_RESCALE_NORMAL (scaled by
// f = 1 / |third row of the modelview's inverse upper 3x3|, exact for uniform scales); Off: neither.
enum class NormalizeMode { Always, Rescale, Off };

// render.outline (docs/scene-format.md#outline): lines drawn over the finished frame where the
// visible opaque (and alpha-tested) surfaces have edges. Image: a pixel is on the outline when a
// pixel within `width` of it (a disc) shows the background, a surface farther by more than
// depthThreshold of its own eye depth, or (that neighbour not nearer) a normal turned by more than
// creaseAngle: the outline lies on the nearer object's side. Object (Angel's): a pixel whose
// interpolated normal n and view vector v have |n.v| < threshold. Both backends compute the
// surface's eye depth and unit interpolated normal per pixel and apply the same rule.
enum class OutlineMode { Image, Object };
struct Outline {
  OutlineMode mode = OutlineMode::Image;
  float width = 1.0f;                    // image: pixels, in [1, kMaxOutlineWidth]
  glm::vec4 color{0.0f, 0.0f, 0.0f, 1.0f};  // linear RGBA; alpha mixes it over the pixel
  float depthThreshold = 0.05f;          // image: a relative jump in eye depth
  float creaseAngle = 45.0f;             // image: degrees between neighbouring normals
  float threshold = 0.25f;               // object: |n.v| below it is outline
};
constexpr float kMaxOutlineWidth = 16.0f;

// render.shadows (docs/scene-format.md#shadow-maps): "none", or shadow maps from the lights with
// `shadow` (the raster backend). The ray backends cast shadow rays of their own (render.trace).
enum class Shadows { None, Map };
// render.shadow_map. The depth a fragment is compared with is lowered by
// texel x (bias + slope_bias x (pcf / 2 + 1/2) x slope), texel the map texel's size in scene
// units at the fragment and slope = sin(n, a) / (n.L), at most 20: the depth change per texel of
// the fragment's plane (a the light view's axis; tan(theta) for a directional light).
struct ShadowMapSettings {
  int resolution = 2048;   // texels along each side (each face of a cube)
  float bias = 1.0f;       // in texels
  float slopeBias = 2.0f;  // in texels per unit of tan(theta) and of the kernel's radius
  int pcf = 1;             // percentage-closer filtering over pcf x pcf texels: 1 (hard), 3 or 5
};
// All shadow-map views together hold at most this many texels (1 GiB of float depths); the reader
// refuses more, naming render.shadow_map.resolution.
constexpr std::uint64_t kMaxShadowTexels = std::uint64_t(1) << 28;

struct RenderSettings {
  Backend backend = Backend::Raster;
  Shading shading = Shading::Gouraud;
  Reflection reflection = Reflection::BlinnPhong;
  Cull cull = Cull::None;
  NormalizeMode normalize = NormalizeMode::Always;
  // render.polygon_mode: fill, or the edges of each polygon as width-1 lines (§3.4.1), or its
  // vertices as size-1 points (§3.3); culling first, facing per polygon (§3.5.1).
  PolygonModes polygonMode;
  // render.sort_transparent: each blend object's triangles drawn back to front by the eye-space
  // depth of their centroids (stable), instead of in file order (drawOrder).
  bool sortTransparent = false;
  std::optional<Outline> outline;  // absent: none
  Shadows shadows = Shadows::None;
  ShadowMapSettings shadowMap;
  // render.light_culling: lights with a range are skipped where their window is zero (raster:
  // per screen tile and per block of vertices; gl clustered and deferred: per cluster). The image
  // is the same either way (the skipped lights add exactly zero); false evaluates every light
  // everywhere, the brute-force reference.
  bool lightCulling = true;
  RasterSettings raster;
  GlSettings gl;
  TraceSettings trace;
  PathSettings path;
  RadiositySettings radiosity;
};

struct Scene {
  ImageSettings image;
  Camera camera;
  RenderSettings render;
  LightModel lightModel;
  std::optional<Fog> fog;  // absent: no fog
  std::map<std::string, Material> materials;
  std::vector<Light> lights;
  std::vector<Object> objects;

  std::size_t triangleCount() const;
};

// What a renderer draws into: a camera and a target size (the scene's camera and image size, or a
// light's view for a shadow-map pass).
struct View {
  Camera camera;
  int width = 512, height = 512;
};
View sceneView(const Scene& scene);

// An axis-aligned box in world space; empty (lo > hi) until a point is added.
struct Bounds {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};
  bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
  void add(const glm::vec3& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
  void add(const Bounds& b) { lo = glm::min(lo, b.lo); hi = glm::max(hi, b.hi); }
};
struct BoundingSphere {
  glm::vec3 center{0.0f};
  float radius = 0.0f;
};

// An object's world-space bounds: the box of the vertices its triangles use, placed by
// worldFromObject; an exact sphere's is the exact box of the transformed sphere (not of its
// tessellation). Empty for an object without triangles.
Bounds objectBounds(const Object& object);
Bounds sceneBounds(const Scene& scene);  // the union over the objects
// A sphere around every object: centred on sceneBounds, reaching the farthest vertex (an exact
// sphere: its centre's distance plus its radius times the transform's largest stretch).
// Radius 0 for a scene without triangles.
BoundingSphere sceneBoundingSphere(const Scene& scene);

// camera "fit": the bounding sphere seen at kFitMargin of the smaller half field of view.
constexpr float kFitMargin = 0.95f;
// The camera moved to show the scene whole: its direction (center - eye), up, fovy and aspect
// kept, it looks at the bounding sphere's centre from d = r / sin(kFitMargin * theta), theta the
// smaller of the vertical and horizontal half-angles (for an image of width x height); near and
// far enclose the sphere with 5% to spare (near at least r / 1000). Orthographic: the eye at 2r,
// the box centred, keeping its width-to-height ratio, its smaller half-extent r / kFitMargin.
// Throws glint::Error (ErrorKind::Scene, no file) for a scene without triangles.
Camera fitCamera(const Camera& camera, const BoundingSphere& sphere, int width, int height);
void fitSceneCamera(Scene& scene);  // scene.camera = fitCamera(..., scene.image's size), fit set

// The order in which the backends that draw triangles (raster, gl, the Mesa harness) submit a
// scene, as GL applications draw transparency (docs/scene-format.md#alpha): every object's
// non-blend triangles first, in scene order; then the blend triangles of each object with any,
// objects sorted back to front by the eye-space depth of their world-bounds centre (farthest
// first, ties in scene order), each object's in file order, or with render.sort_transparent by
// the eye-space depth of their centroids, farthest first (stable). An object whose mesh materials
// mix modes is split: its non-blend triangles in the first pass, its blend triangles in the
// second with the whole object's sort key. A triangle's mode is its provoking (last) vertex's
// material's (the front material: GL has one alpha state for both faces).
struct DrawPart {
  std::size_t object = 0;
  bool blend = false;
  bool allTriangles = true;              // the object's mesh as it is, in file order
  std::vector<std::uint32_t> triangles;  // else these triangles of its mesh, in drawing order
};
// A part's index buffer (3 per triangle) in drawing order.
std::vector<std::uint32_t> partIndices(const Mesh& mesh, const DrawPart& part);
std::vector<DrawPart> drawOrder(const Scene& scene, const glm::mat4& eyeFromWorld);
// The scene as drawOrder submits it: objects in that order, a part drawn with its own triangles
// given a mesh that shares the vertices but holds those indices. `source` (optional) receives,
// per triangle of the result, its index in the input scene's triangle numbering.
Scene sceneInDrawOrder(const Scene& scene, const glm::mat4& eyeFromWorld, std::vector<std::uint32_t>* source = nullptr);
// The alpha mode of an object's triangle t (its provoking vertex's material).
AlphaMode triangleAlphaMode(const Object& object, std::size_t t);
// Whether any material of the scene's objects is not opaque.
bool sceneHasAlpha(const Scene& scene);

// The one spelling of each setting's names, for the scene format, the CLI and the viewer.
template <class E>
struct NamedValue {
  const char* name;
  E value;
};
inline constexpr NamedValue<Shading> kShadingNames[] = {
    {"flat", Shading::Flat}, {"gouraud", Shading::Gouraud}, {"phong", Shading::Phong}};
inline constexpr NamedValue<Reflection> kReflectionNames[] = {
    {"blinn-phong", Reflection::BlinnPhong}, {"phong", Reflection::Phong}, {"ggx", Reflection::Ggx}, {"toon", Reflection::Toon}};
inline constexpr NamedValue<Backend> kBackendNames[] = {
    {"raster", Backend::Raster}, {"gl", Backend::Gl}, {"trace", Backend::Trace}, {"path", Backend::Path},
    {"radiosity", Backend::Radiosity}};
inline constexpr NamedValue<FormFactorMethod> kFormFactorNames[] = {{"ray", FormFactorMethod::Ray},
                                                                    {"hemicube", FormFactorMethod::Hemicube}};
inline constexpr NamedValue<RadiositySolver> kRadiositySolverNames[] = {{"progressive", RadiositySolver::Progressive},
                                                                        {"gauss-seidel", RadiositySolver::GaussSeidel},
                                                                        {"hierarchical", RadiositySolver::Hierarchical}};
inline constexpr NamedValue<NormalizeMode> kNormalizeNames[] = {
    {"always", NormalizeMode::Always}, {"rescale", NormalizeMode::Rescale}, {"off", NormalizeMode::Off}};
inline constexpr NamedValue<PolygonMode> kPolygonModeNames[] = {
    {"fill", PolygonMode::Fill}, {"line", PolygonMode::Line}, {"point", PolygonMode::Point}};
inline constexpr NamedValue<ColorMaterialMode> kColorMaterialNames[] = {
    {"none", ColorMaterialMode::None},         {"ambient", ColorMaterialMode::Ambient},
    {"diffuse", ColorMaterialMode::Diffuse},   {"ambient_and_diffuse", ColorMaterialMode::AmbientAndDiffuse},
    {"specular", ColorMaterialMode::Specular}, {"emission", ColorMaterialMode::Emission}};
inline constexpr NamedValue<Face> kFaceNames[] = {
    {"front", Face::Front}, {"back", Face::Back}, {"front_and_back", Face::FrontAndBack}};
inline constexpr NamedValue<TextureEnv> kTextureEnvNames[] = {
    {"modulate", TextureEnv::Modulate}, {"replace", TextureEnv::Replace}, {"decal", TextureEnv::Decal}};
inline constexpr NamedValue<TextureFilter> kTextureFilterNames[] = {
    {"nearest", TextureFilter::Nearest},
    {"linear", TextureFilter::Linear},
    {"nearest_mipmap_nearest", TextureFilter::NearestMipmapNearest},
    {"linear_mipmap_nearest", TextureFilter::LinearMipmapNearest},
    {"nearest_mipmap_linear", TextureFilter::NearestMipmapLinear},
    {"linear_mipmap_linear", TextureFilter::LinearMipmapLinear}};
inline constexpr NamedValue<TextureWrap> kTextureWrapNames[] = {
    {"repeat", TextureWrap::Repeat}, {"clamp_to_edge", TextureWrap::ClampToEdge},
    {"mirrored_repeat", TextureWrap::MirroredRepeat}};
inline constexpr NamedValue<AlphaMode> kAlphaModeNames[] = {
    {"opaque", AlphaMode::Opaque}, {"mask", AlphaMode::Mask}, {"blend", AlphaMode::Blend}};
inline constexpr NamedValue<FogMode> kFogModeNames[] = {
    {"linear", FogMode::Linear}, {"exp", FogMode::Exp}, {"exp2", FogMode::Exp2}};
const char* nameOf(Shading shading);
const char* nameOf(Reflection reflection);
const char* nameOf(Backend backend);
const char* nameOf(PolygonMode mode);
const char* nameOf(FormFactorMethod method);
const char* nameOf(RadiositySolver solver);
const char* nameOf(NormalizeMode mode);
const char* nameOf(ColorMaterialMode mode);
const char* nameOf(Face face);
const char* nameOf(TextureEnv env);
const char* nameOf(TextureFilter filter);
const char* nameOf(TextureWrap wrap);
const char* nameOf(AlphaMode mode);
template <class E, std::size_t N>
std::optional<E> valueNamed(const NamedValue<E> (&names)[N], std::string_view name) {
  for (const NamedValue<E>& n : names)
    if (name == n.name) return n.value;
  return std::nullopt;
}
template <class E, std::size_t N>
std::vector<std::string> namesOf(const NamedValue<E> (&names)[N]) {
  std::vector<std::string> out;
  for (const NamedValue<E>& n : names) out.emplace_back(n.name);
  return out;
}

}  // namespace glint
