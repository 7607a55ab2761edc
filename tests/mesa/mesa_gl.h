// A reference renderer: the same scene through Mesa's legacy fixed-function OpenGL (llvmpipe,
// EGL surfaceless, compatibility profile), for differential tests and benchmarks.
// glint's scene types carry OpenGL's meaning, so every field maps onto one GL call here.
#pragma once
#include <glint/image.h>
#include <glint/scene.h>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace glint::mesa {

// An EGL surfaceless display with an OpenGL compatibility-profile context, current on the thread
// that created it, rendering into a framebuffer object (RGBA8 colour, 24-bit depth).
// Throws std::runtime_error naming the failing step when EGL or the context is unavailable.
class MesaContext {
public:
  MesaContext();
  ~MesaContext();
  MesaContext(const MesaContext&) = delete;
  MesaContext& operator=(const MesaContext&) = delete;

  // One context per process, created on first use (not thread-safe: use it from one thread).
  static MesaContext& instance();

  // Makes the context current and binds a framebuffer of this size, (re)allocating it if needed.
  void bindFramebuffer(int width, int height);
  // The bound framebuffer's colour, rows flipped so that row 0 is the top (glint::Image).
  Image readPixels() const;
  // glReadPixels of the bound framebuffer into dst (width * height * 4 bytes), bottom row first.
  void readPixelsRaw(std::uint8_t* dst) const;

  std::string renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version() const;   // GL_VERSION
  int maxLights() const;         // GL_MAX_LIGHTS (8 on Mesa)

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Throws std::runtime_error when the scene cannot be expressed in fixed-function GL: Phong shading
// (per-fragment lighting), sRGB encoding, more enabled lights than GL_MAX_LIGHTS, meshes whose
// normals do not match their positions, or an image size of zero.
void checkRepresentable(const Scene& scene, int maxLights);

// Per-frame GL state for the scene, exactly as glint defines it: viewport, projection, lights (each
// specified under its frame's modelview times its transform), light model, enables, depth test
// LESS, clear colour and depth, culling. The image size is scene.image.width x height.
void applySceneState(const Scene& scene, int maxLights);
// Per-object state: modelview = eyeFromWorld * worldFromObject, front and back materials, shade model.
void applyObjectState(const Scene& scene, const Object& object);

// The scene's meshes in vertex buffer objects (positions, normals, colours and texture coordinates
// where the mesh has them, 32-bit indices) and its textures (each image once, every level),
// uploaded once; draw() issues one glDrawElements(GL_TRIANGLES) per object (per material run with
// mesh materials). Needs the context current.
class SceneBuffers {
public:
  explicit SceneBuffers(const Scene& scene);
  ~SceneBuffers();
  SceneBuffers(const SceneBuffers&) = delete;
  SceneBuffers& operator=(const SceneBuffers&) = delete;

  // Draws every object with its state (applyObjectState) and, per material run, its texture
  // (glEnable(GL_TEXTURE_2D), glBindTexture, glTexParameter, glTexEnv). With passThrough, a
  // glPassThrough(object index) marker precedes each object (for feedback mode).
  void draw(const Scene& scene, bool passThrough = false) const;

private:
  struct MeshBuffers;
  struct Textures;
  std::vector<std::shared_ptr<MeshBuffers>> perObject_;
  std::shared_ptr<Textures> textures_;  // each TextureImage once, every level (glTexImage2D)
};

// glClear of colour and depth; glFinish (waits for llvmpipe's rasterizer threads).
void clearFrame();
void finishFrame();

// Renders the scene with Mesa: clear, draw every object, glReadPixels. Only Encoding::Linear
// scenes with flat or Gouraud shading are representable (checkRepresentable).
Image renderWithMesa(const Scene& scene);

// One vertex returned by GL_FEEDBACK in GL_3D_COLOR mode: window coordinates (y up, z in [0,1])
// and the lit colour (for two-sided lighting, the colour of the polygon's facing).
struct FeedbackVertex {
  glm::vec3 window;
  glm::vec4 color;
};
struct FeedbackPolygon {
  std::size_t object = 0;  // index into scene.objects
  std::vector<FeedbackVertex> vertices;
};

// The polygons Mesa would rasterize, after clipping and culling, in submission order.
std::vector<FeedbackPolygon> feedbackPolygons(const Scene& scene);

// The lit colours of all feedback vertices in order (and their window positions if asked).
std::vector<glm::vec4> feedbackColors(const Scene& scene, std::vector<glm::vec3>* windowPositions = nullptr);

}  // namespace glint::mesa
