// Drawing a scene with its generated GLSL programs in whatever OpenGL 3.3 context is current:
// the gl backend's headless EGL context (GlRenderer) or the viewer's window (glint view).
#pragma once
#include <glint/scene.h>

#include "gl/glsl_program.h"

#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace glint::gl {

// render.gl.lighting "forward": every light is straight-line code in every lit program, so their
// number is limited; "clustered" and "deferred" loop over the lights in a table and take up to the
// scene format's kMaxLights.
constexpr std::size_t kMaxGlLights = 64;
// Throws glint::Error when `scene` has more than kMaxGlLights enabled lights: forward programs
// are straight-line code per light (`who` names the command or backend in the message).
void requireForwardLightCount(const Scene& scene, const std::string& who);
// Clustered lighting's texture buffers (light table, cluster cells, cluster lists).
constexpr int kLightTableTextureUnit = 6;
constexpr int kClusterCellsTextureUnit = 7;
constexpr int kClusterListsTextureUnit = 8;

class SceneDraw {
public:
  // Generates, compiles and uploads everything in the current context. Throws glint::Error (Io)
  // when a program fails to compile or link or a uniform block is over GL's limit.
  // `surface` (render.outline, gl/outline_pass.h): the programs also write the surface an outline
  // sees to colour attachment 1, which draw() clears to "none" and the blend pass leaves alone.
  explicit SceneDraw(const Scene& scene, bool surface = false);
  ~SceneDraw();
  SceneDraw(const SceneDraw&) = delete;
  SceneDraw& operator=(const SceneDraw&) = delete;

  // A changed scene (camera, lights, lighting model, materials, shading, transforms, meshes):
  // the shaders are generated again, only programs whose text changed are compiled, only meshes
  // not drawn before are uploaded, and every uniform is uploaded again. The image size is the
  // caller's business (the framebuffer it draws into).
  void update(const Scene& scene);

  // Sets the fixed state the rasterizer defines (depth test, culling, last-vertex provoking, no
  // blending, dithering or sRGB conversion) and the viewport to the image size, clears and draws
  // every object into the bound draw framebuffer with the scene's render.polygon_mode.
  // `wireframe` (the viewer's) draws triangle edges only (glPolygonMode GL_LINE on both faces).
  void draw(bool wireframe = false);

  const Scene& scene() const { return scene_; }
  // The image.exposure already applied to the framebuffer's values (SceneShaders): not 1 only when
  // every object is unlit and the exposure is not 1.
  float framebufferExposure() const { return shaders_.framebufferExposure; }

private:
  struct PlainUniform {
    int location;
    const glsl::UniformValue* value;
  };
  // Textured programs draw an object in runs of one material (the triangles whose last vertex
  // has it: the provoking vertex, whose material Phong and the rasterizer use), each binding its material's texture.
  struct TextureRun {
    long firstByte = 0;  // offset into the index buffer
    int count = 0;       // indices
    const Texture* texture = nullptr;  // into scene_; null: textureEnv 0 (GL_TEXTURE_2D disabled)
    unsigned id = 0;                   // its texture object
    float alphaCutoff = kNoAlphaTest;  // the uniform alphaCutoff (programs of scenes with mask materials)
    const Texture* emission = nullptr;  // Material::emissionTexture, on unit kEmissionTextureUnit
    unsigned emissionId = 0;
    glm::vec3 emissionFactor{0.0f};     // the uniform emissionFactor: 0 without an emission texture
    // Mapped programs: the material's maps (MaterialMaps; base is `texture`) on units 2 to 4, their
    // texture objects, and the uniforms mapFlags and mapScales.
    MaterialMaps maps;
    unsigned mapIds[3] = {0, 0, 0};  // metallic-roughness, normal, occlusion
  };
  struct ObjectDraw {
    std::size_t program = 0;
    unsigned vao = 0;
    int count = 0;
    std::vector<TextureRun> runs;  // textured programs only
    int textureEnvLocation = -1, textureMatrixLocation = -1, alphaCutoffLocation = -1, emissionFactorLocation = -1;
    int mapFlagsLocation = -1, mapScalesLocation = -1;  // mapped programs
    bool blend = false;  // drawn in the blend pass (drawOrder's second)
    long materialsOffset = 0;
    std::vector<PlainUniform> uniforms;
    bool constantColor = false;  // unlit or colour material without mesh colours: the colour attribute's constant value
    glm::vec4 color{0.0f};
    glm::mat4 eyeFromObject{1.0f};  // the depth passes of shadow maps
    // render.gl.lighting "deferred": drawn into the G-buffer (opaque Phong objects without
    // textures), with this program, its uniforms' locations and its first material-table texel.
    bool deferred = false;
    unsigned gbufferProgram = 0;
    std::vector<PlainUniform> gbufferUniforms;
    int materialBaseLocation = -1;
    float materialBase = 0.0f;
  };
  struct MeshBuffers {
    unsigned vao = 0;
    std::vector<unsigned> buffers;
    int count = 0;
    std::shared_ptr<const Mesh> mesh;  // keeps the key's address unique while cached
  };
  // The vertex arrays a program reads from a mesh.
  enum class MeshLayout {
    Lit,           // position, normal
    LitMaterials,  // position, normal, materialIndex
    Unlit,         // position (the colour a constant)
    UnlitColors,   // position, color
    LitColors,           // position, normal, color (colour material)
    LitMaterialsColors,  // position, normal, materialIndex, color
  };
  using MeshKey = std::tuple<const Mesh*, MeshLayout, bool, bool>;  // with texture coordinates, with tangents
  struct TextureObject {
    unsigned id = 0;
    std::shared_ptr<const TextureImage> image;  // keeps the key's address unique while cached
  };

  void build();
  // render.gl.lighting clustered or deferred: the light table and the cluster lists for the
  // current camera and image size in texture buffers, and the grid's uniforms on every program.
  void uploadClusters();
  // render.shadows "map": every view's depth into the layers of shadowTexture_, and the lookup's
  // uniforms set on every program.
  void renderShadowMaps();
  static void setCull(Cull cull);
  // One glDrawElements per object, under the current polygon mode and culling: the forward ones,
  // or (gbuffer) the deferred ones with their G-buffer programs.
  void drawObjects(bool gbuffer = false);
  // The polygon-mode passes of draw() (two for different front and back modes), each drawObjects.
  void drawPasses(bool wireframe, bool gbuffer);
  // Deferred: the G-buffer's textures for the image size, its pass, then the lighting pass into
  // the bound framebuffer (colour and depth).
  void drawDeferred(bool wireframe);
  MeshBuffers upload(const std::shared_ptr<const Mesh>& mesh, MeshLayout layout, bool texcoords, bool tangents);
  unsigned textureObject(const std::shared_ptr<const TextureImage>& image,
                         std::map<const TextureImage*, TextureObject>& textures);
  static void release(MeshBuffers& m);

  Scene scene_;
  bool surface_ = false;
  Scene drawn_;  // scene_ in drawOrder (scene.h): what build() uploads and draw() draws
  SceneShaders shaders_;
  std::map<std::string, unsigned> programCache_;  // vertex + "\n//--\n" + fragment -> program
  std::vector<unsigned> programs_;                // per shaders_.programs
  std::map<MeshKey, MeshBuffers> meshes_;
  std::map<const TextureImage*, TextureObject> textures_;  // each image uploaded once, all its levels
  std::vector<ObjectDraw> draws_;
  unsigned lightsUbo_ = 0, materialsUbo_ = 0;
  // Clustered: each texture buffer's buffer and texture object (light table, cells, lists).
  unsigned clusterBuffers_[3] = {0, 0, 0}, clusterTextures_[3] = {0, 0, 0};
  // Deferred: the lighting pass's program, the material table (buffer, texture), the G-buffer
  // (framebuffer, its targets, depth) and the empty vertex array the full-screen triangle needs.
  unsigned deferredProgram_ = 0, materialTableBuffer_ = 0, materialTable_ = 0;
  unsigned gbufferFbo_ = 0, gbufferTargets_[4] = {0, 0, 0, 0}, gbufferDepth_ = 0, emptyVao_ = 0;
  int gbufferWidth_ = 0, gbufferHeight_ = 0;
  bool anyDeferred_ = false;
  std::unique_ptr<ShadowMaps> shadows_;  // the views (their depth rendered here, not by the rasterizer)
  unsigned shadowTexture_ = 0, shadowFbo_ = 0, shadowDepth_ = 0, depthProgram_ = 0;
  int shadowSize_ = 0, shadowLayers_ = 0;
  float clearColor_[4] = {0, 0, 0, 1};
};

}  // namespace glint::gl
