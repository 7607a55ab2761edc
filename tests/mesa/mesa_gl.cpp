#include "mesa_gl.h"

#include "gl/egl_context.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>

#include <glm/gtc/type_ptr.hpp>

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>

namespace glint::mesa {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error("mesa: " + what); }

void checkGl(const char* where) {
  GLenum e = glGetError();
  if (e == GL_NO_ERROR) return;
  char buf[32];
  std::snprintf(buf, sizeof buf, "0x%04x", unsigned(e));
  std::string msg = std::string("GL error ") + buf + " after " + where;
  while (glGetError() != GL_NO_ERROR) {
  }
  fail(msg);
}

void material(GLenum face, const Material& m) {
  glMaterialfv(face, GL_AMBIENT, glm::value_ptr(m.ambient));
  glMaterialfv(face, GL_DIFFUSE, glm::value_ptr(m.diffuse));
  glMaterialfv(face, GL_SPECULAR, glm::value_ptr(m.specular));
  // With an emission texture the emission comes from texture unit 1 instead (Textures::bindEmission).
  const glm::vec4 noEmission(0.0f, 0.0f, 0.0f, 1.0f);
  glMaterialfv(face, GL_EMISSION, glm::value_ptr(m.emissionTexture ? noEmission : m.emission));
  glMaterialf(face, GL_SHININESS, m.shininess);
}

// An object's material `material`: the mesh's when it is lit with them, else its own.
const Material& drawnMaterial(const Object& o, std::size_t material) {
  const bool mesh = o.useMeshMaterials && o.mesh && o.mesh->hasMaterials();
  return mesh && material < o.mesh->materials.size() ? o.mesh->materials[material] : o.material;
}

// The emission texture of an object's material `material` (lit objects), or null.
const Texture* emissionTextureOf(const Object& o, std::size_t material) {
  const Material& m = drawnMaterial(o, material);
  return o.lighting && m.emissionTexture && m.emissionTexture->image && !m.emissionTexture->image->levels.empty()
             ? &*m.emissionTexture
             : nullptr;
}

// The texture of an object's material `material` (the mesh's when it is lit with them), or null.
const Texture* textureOf(const Object& o, std::size_t material) {
  const Material& m = drawnMaterial(o, material);
  return m.texture && m.texture->image && !m.texture->image->levels.empty() ? &*m.texture : nullptr;
}

GLint glFilter(TextureFilter f) {
  switch (f) {
    case TextureFilter::Nearest: return GL_NEAREST;
    case TextureFilter::Linear: return GL_LINEAR;
    case TextureFilter::NearestMipmapNearest: return GL_NEAREST_MIPMAP_NEAREST;
    case TextureFilter::LinearMipmapNearest: return GL_LINEAR_MIPMAP_NEAREST;
    case TextureFilter::NearestMipmapLinear: return GL_NEAREST_MIPMAP_LINEAR;
    case TextureFilter::LinearMipmapLinear: return GL_LINEAR_MIPMAP_LINEAR;
  }
  return GL_LINEAR;
}
GLint glWrap(TextureWrap w) {
  switch (w) {
    case TextureWrap::Repeat: return GL_REPEAT;
    case TextureWrap::ClampToEdge: return GL_CLAMP_TO_EDGE;
    case TextureWrap::MirroredRepeat: return GL_MIRRORED_REPEAT;
  }
  return GL_REPEAT;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Context

// The backend's EGL context class, asked for a compatibility profile on Mesa's surfaceless
// display (the reference is Mesa, whatever driver the gl backend would pick), and its FBO.
struct MesaContext::Impl {
  gl::EglContext context{gl::Api::GlCompat, gl::DisplayChoice::MesaSurfaceless};
  std::unique_ptr<gl::Framebuffer> framebuffer;
  void makeCurrent() const { context.makeCurrent(); }
};

MesaContext::MesaContext() : impl_(std::make_unique<Impl>()) {}

MesaContext::~MesaContext() {
  impl_->makeCurrent();
  impl_->framebuffer.reset();
}

MesaContext& MesaContext::instance() {
  static MesaContext context;
  return context;
}

void MesaContext::bindFramebuffer(int width, int height) {
  Impl& s = *impl_;
  s.makeCurrent();
  if (width <= 0 || height <= 0) fail("framebuffer size must be positive");
  if (!s.framebuffer || s.framebuffer->width() != width || s.framebuffer->height() != height) {
    s.framebuffer.reset();
    s.framebuffer = std::make_unique<gl::Framebuffer>(width, height);
  }
  s.framebuffer->bind();
  glDrawBuffer(GL_COLOR_ATTACHMENT0);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  checkGl("framebuffer set-up");
}

void MesaContext::readPixelsRaw(std::uint8_t* dst) const {
  const Impl& s = *impl_;
  s.makeCurrent();
  if (!s.framebuffer) fail("readPixelsRaw before bindFramebuffer");
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, s.framebuffer->width(), s.framebuffer->height(), GL_RGBA, GL_UNSIGNED_BYTE, dst);
  checkGl("glReadPixels");
}

Image MesaContext::readPixels() const {
  const Impl& s = *impl_;
  s.makeCurrent();
  if (!s.framebuffer) fail("readPixels before bindFramebuffer");
  Image out;
  s.framebuffer->read(out);  // rows flipped to top-row-first
  return out;
}

std::string MesaContext::renderer() const {
  impl_->makeCurrent();
  const GLubyte* r = glGetString(GL_RENDERER);
  return r ? reinterpret_cast<const char*>(r) : "";
}

std::string MesaContext::version() const {
  impl_->makeCurrent();
  const GLubyte* r = glGetString(GL_VERSION);
  return r ? reinterpret_cast<const char*>(r) : "";
}

int MesaContext::maxLights() const {
  impl_->makeCurrent();
  GLint n = 0;
  glGetIntegerv(GL_MAX_LIGHTS, &n);
  return n;
}

// ---------------------------------------------------------------------------------------------
// State

void checkRepresentable(const Scene& scene, int maxLights) {
  if (scene.image.width <= 0 || scene.image.height <= 0) fail("image size must be positive");
  if (scene.image.encoding != Encoding::Linear) fail("only linear encoding is comparable with OpenGL");
  if (scene.render.reflection != Reflection::BlinnPhong)
    fail("fixed-function OpenGL has only Blinn-Phong reflection");
  if (scene.render.shadows != Shadows::None) fail("render.shadows is not fixed-function state");
  if (scene.render.outline) fail("render.outline is a post pass of glint's backends, not fixed-function state");
  int enabled = 0;
  for (const Light& l : scene.lights) {
    enabled += l.enabled ? 1 : 0;
    if (l.enabled && l.range > 0.0f) fail("light.range's window is glint's, not fixed-function state");
  }
  if (enabled > maxLights)
    fail(std::to_string(enabled) + " enabled lights exceed GL_MAX_LIGHTS = " + std::to_string(maxLights));
  for (const Object& o : scene.objects) {
    Shading sh = o.shading ? *o.shading : scene.render.shading;
    if (sh == Shading::Phong) fail("object '" + o.name + "': Phong shading has no fixed-function equivalent");
    if (o.mesh && o.mesh->normals.size() != o.mesh->positions.size())
      fail("object '" + o.name + "': mesh normals do not match its positions");
    if (o.mesh && o.mesh->indices.size() % 3 != 0) fail("object '" + o.name + "': index count is not a multiple of 3");
    // An emission texture is texture unit 1 adding its texel (GL_COMBINE, GL_ADD): exact for an
    // emission of 1, which scales nothing.
    const bool mesh = o.useMeshMaterials && o.mesh && o.mesh->hasMaterials();
    for (std::size_t k = 0; k < (mesh ? o.mesh->materials.size() : 1); ++k) {
      const Material& m = mesh ? o.mesh->materials[k] : o.material;
      if (m.emissionTexture && glm::vec3(m.emission) != glm::vec3(1.0f))
        fail("object '" + o.name + "': an emission texture scaled by an emission other than 1 has no fixed-function form");
    }
    // A material's own reflection model (Phong's r.v, GGX, toon) has none either.
    std::vector<const Material*> lit;
    if (mesh)
      for (const Material& m : o.mesh->materials) lit.push_back(&m);
    else
      lit = {&o.material, &o.back()};
    for (const Material* m : lit)
      if (o.lighting && m->reflection.value_or(scene.render.reflection) != Reflection::BlinnPhong)
        fail("object '" + o.name + "': " + nameOf(*m->reflection) + " reflection has no fixed-function form");
  }
}

void applySceneState(const Scene& scene, int maxLights) {
  checkRepresentable(scene, maxLights);
  const int w = scene.image.width, h = scene.image.height;
  const glm::mat4 eyeFromWorld = scene.camera.eyeFromWorld();

  glViewport(0, 0, w, h);
  glDepthRange(0.0, 1.0);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_DITHER);  // glint writes exact rounded values; dithering is allowed to perturb them
  glDisable(GL_BLEND);
  glDisable(GL_ALPHA_TEST);
  glDisable(GL_COLOR_MATERIAL);
  glDisable(GL_TEXTURE_2D);
  // glFog (§3.10): GL's initial state (disabled, mode EXP, start 0, end 1, density 1, colour 0)
  // unless the scene has fog. The fog coordinate is left to Mesa's default (its fragment depth
  // source, GL_FRAGMENT_DEPTH, and distance mode): that default is what glint is held to.
  const Fog fog = scene.fog ? *scene.fog : Fog{};
  glFogi(GL_FOG_MODE, fog.mode == FogMode::Linear ? GL_LINEAR : fog.mode == FogMode::Exp ? GL_EXP : GL_EXP2);
  glFogf(GL_FOG_START, fog.start);
  glFogf(GL_FOG_END, fog.end);
  glFogf(GL_FOG_DENSITY, fog.density);
  glFogfv(GL_FOG_COLOR, glm::value_ptr(fog.color));
  glFogi(GL_FOG_COORDINATE_SOURCE, GL_FRAGMENT_DEPTH);
  glHint(GL_FOG_HINT, GL_DONT_CARE);
  if (scene.fog)
    glEnable(GL_FOG);
  else
    glDisable(GL_FOG);
  glDisable(GL_MULTISAMPLE);
  glDisable(GL_POLYGON_SMOOTH);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glDepthMask(GL_TRUE);

  glMatrixMode(GL_PROJECTION);
  glLoadMatrixf(glm::value_ptr(scene.camera.clipFromEye(w, h)));

  // Lights: position and spot direction are transformed by the modelview in force at glLight
  // time (OpenGL 2.1 §2.14.2), so load the frame's matrix times the light's own transform.
  glMatrixMode(GL_MODELVIEW);
  for (int i = 0; i < maxLights; ++i) glDisable(GLenum(GL_LIGHT0 + i));
  int index = 0;
  for (const Light& l : scene.lights) {
    if (!l.enabled) continue;
    const GLenum id = GLenum(GL_LIGHT0 + index++);
    const glm::mat4 frame = l.frame == LightFrame::World ? eyeFromWorld : glm::mat4(1.0f);
    glLoadMatrixf(glm::value_ptr(frame * l.transform));
    glLightfv(id, GL_POSITION, glm::value_ptr(l.position));
    glLightfv(id, GL_SPOT_DIRECTION, glm::value_ptr(l.spotDirection));
    glLightfv(id, GL_AMBIENT, glm::value_ptr(l.ambient));
    glLightfv(id, GL_DIFFUSE, glm::value_ptr(l.diffuse));
    glLightfv(id, GL_SPECULAR, glm::value_ptr(l.specular));
    glLightf(id, GL_SPOT_EXPONENT, l.spotExponent);
    glLightf(id, GL_SPOT_CUTOFF, l.spotCutoff);
    glLightf(id, GL_CONSTANT_ATTENUATION, l.attenuation.x);
    glLightf(id, GL_LINEAR_ATTENUATION, l.attenuation.y);
    glLightf(id, GL_QUADRATIC_ATTENUATION, l.attenuation.z);
    glEnable(id);
  }
  glLoadIdentity();
  checkGl("glLight");

  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, glm::value_ptr(scene.lightModel.ambient));
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, scene.lightModel.localViewer ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, scene.lightModel.twoSide ? GL_TRUE : GL_FALSE);
  glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, scene.lightModel.colorControl == ColorControl::SeparateSpecular
                                                  ? GL_SEPARATE_SPECULAR_COLOR
                                                  : GL_SINGLE_COLOR);
  glEnable(GL_LIGHTING);
  // render.normalize: GL_NORMALIZE (always), GL_RESCALE_NORMAL (rescale) or neither (off).
  if (scene.render.normalize == NormalizeMode::Always)
    glEnable(GL_NORMALIZE);
  else
    glDisable(GL_NORMALIZE);
  if (scene.render.normalize == NormalizeMode::Rescale)
    glEnable(GL_RESCALE_NORMAL);
  else
    glDisable(GL_RESCALE_NORMAL);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  const glm::vec4& bg = scene.image.background;
  glClearColor(bg.r, bg.g, bg.b, bg.a);
  glClearDepth(1.0);

  glFrontFace(GL_CCW);
  switch (scene.render.cull) {
    case Cull::None: glDisable(GL_CULL_FACE); break;
    case Cull::Back:
      glEnable(GL_CULL_FACE);
      glCullFace(GL_BACK);
      break;
    case Cull::Front:
      glEnable(GL_CULL_FACE);
      glCullFace(GL_FRONT);
      break;
  }
  // Flat shading takes the last vertex of each triangle (the GL default provoking vertex).
  glProvokingVertex(GL_LAST_VERTEX_CONVENTION);
  // render.polygon_mode, per face (the compatibility profile takes GL_FRONT and GL_BACK apart);
  // lines and points keep GL's defaults: width and size 1, no smoothing, no stipple.
  auto polygonMode = [](PolygonMode m) { return m == PolygonMode::Line ? GL_LINE : m == PolygonMode::Point ? GL_POINT : GL_FILL; };
  glPolygonMode(GL_FRONT, polygonMode(scene.render.polygonMode.front));
  glPolygonMode(GL_BACK, polygonMode(scene.render.polygonMode.back));
  glLineWidth(1.0f);
  glPointSize(1.0f);
  glDisable(GL_LINE_SMOOTH);
  glDisable(GL_POINT_SMOOTH);
  glDisable(GL_LINE_STIPPLE);
  checkGl("scene state");
}

void applyObjectState(const Scene& scene, const Object& object) {
  const glm::mat4 eyeFromObject = scene.camera.eyeFromWorld() * object.worldFromObject;
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixf(glm::value_ptr(eyeFromObject));
  // The materials with GL_COLOR_MATERIAL off (so that no colour of the last object is left in a
  // tracked property), then colour material as the object has it (§2.14.3); SceneBuffers::draw
  // gives the colour (an array, or glColor).
  glDisable(GL_COLOR_MATERIAL);
  material(GL_FRONT, object.material);
  material(GL_BACK, object.back());
  const ColorMaterial cm = colorMaterialOf(object, scene.lightModel);
  if (cm.enabled()) {
    const GLenum face = cm.face == Face::Front ? GL_FRONT : cm.face == Face::Back ? GL_BACK : GL_FRONT_AND_BACK;
    GLenum mode = GL_AMBIENT_AND_DIFFUSE;
    switch (cm.mode) {
      case ColorMaterialMode::Ambient: mode = GL_AMBIENT; break;
      case ColorMaterialMode::Diffuse: mode = GL_DIFFUSE; break;
      case ColorMaterialMode::Specular: mode = GL_SPECULAR; break;
      case ColorMaterialMode::Emission: mode = GL_EMISSION; break;
      default: break;
    }
    glColorMaterial(face, mode);
    glEnable(GL_COLOR_MATERIAL);
  }
  const Shading shading = object.shading ? *object.shading : scene.render.shading;
  glShadeModel(shading == Shading::Flat ? GL_FLAT : GL_SMOOTH);
  checkGl("object state");
}

// ---------------------------------------------------------------------------------------------
// Buffers

// Texture objects by image, with all the image's levels (GL_TEXTURE_MAX_LEVEL = levels - 1).
struct SceneBuffers::Textures {
  std::map<const TextureImage*, GLuint> ids;
  GLuint get(const TextureImage& image) {
    GLuint& id = ids[&image];
    if (id) return id;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (std::size_t k = 0; k < image.levels.size(); ++k) {
      const TextureLevel& l = image.levels[k];
      glTexImage2D(GL_TEXTURE_2D, GLint(k), GL_RGBA8, l.width, l.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, l.rgba.data());
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(image.levels.size()) - 1);
    checkGl("texture upload");
    return id;
  }
  ~Textures() {
    for (auto& [image, id] : ids) glDeleteTextures(1, &id);
  }
  void bind(const Texture* t);
  void bindEmission(const Texture* t, const Texture* base);
};

// The alpha state of a material (docs/scene-format.md#alpha): GL_ALPHA_TEST with
// glAlphaFunc(GL_GEQUAL, cutoff) for mask; GL_BLEND with glBlendFunc(GL_SRC_ALPHA,
// GL_ONE_MINUS_SRC_ALPHA) and glDepthMask(GL_FALSE) for blend; neither for opaque.
void applyAlphaState(const Material& m) {
  if (m.alphaMode == AlphaMode::Mask) {
    glEnable(GL_ALPHA_TEST);
    glAlphaFunc(GL_GEQUAL, m.alphaCutoff);
  } else {
    glDisable(GL_ALPHA_TEST);
  }
  if (m.alphaMode == AlphaMode::Blend) {
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
  } else {
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
  }
}

// The bound texture's filters and wraps (§3.8.4), as the material's Texture gives them.
void setSampling(const Texture& t) {
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, glFilter(t.minFilter));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, t.magFilter == TextureFilter::Nearest ? GL_NEAREST : GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, glWrap(t.wrapS));
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, glWrap(t.wrapT));
}

// GL_TEXTURE_2D as a material has it: enabled with its texture bound and parameters set, or disabled.
void SceneBuffers::Textures::bind(const Texture* t) {
  if (!t) {
    glDisable(GL_TEXTURE_2D);
    return;
  }
  glBindTexture(GL_TEXTURE_2D, get(*t->image));
  setSampling(*t);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE,
            t->env == TextureEnv::Replace ? GL_REPLACE : t->env == TextureEnv::Decal ? GL_DECAL : GL_MODULATE);
  glMatrixMode(GL_TEXTURE);  // the texture matrix (§2.11.2)
  glLoadMatrixf(glm::value_ptr(t->matrix));
  glMatrixMode(GL_MODELVIEW);
  glEnable(GL_TEXTURE_2D);
}

// Texture unit 1 as a material's emission texture needs it: enabled with the texture bound,
// adding its RGB to the textured colour (GL_COMBINE: GL_ADD of GL_PREVIOUS and GL_TEXTURE; alpha
// GL_REPLACE of GL_PREVIOUS), sampled where unit 0 is (unit 0's texture matrix); or disabled.
// The colour sum (§3.9) follows both units, which equals glint's order for non-negative colours:
// clamp(clamp(a + e) + s) = clamp(clamp(a + s) + e).
void SceneBuffers::Textures::bindEmission(const Texture* t, const Texture* base) {
  glActiveTexture(GL_TEXTURE1);
  if (!t) {
    glDisable(GL_TEXTURE_2D);
    glActiveTexture(GL_TEXTURE0);
    return;
  }
  glBindTexture(GL_TEXTURE_2D, get(*t->image));
  setSampling(*t);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
  glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GL_ADD);
  glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB, GL_PREVIOUS);
  glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
  glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_RGB, GL_TEXTURE);
  glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_RGB, GL_SRC_COLOR);
  glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GL_REPLACE);
  glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_ALPHA, GL_PREVIOUS);
  glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
  glMatrixMode(GL_TEXTURE);
  glLoadMatrixf(glm::value_ptr(base ? base->matrix : glm::mat4(1.0f)));
  glMatrixMode(GL_MODELVIEW);
  glEnable(GL_TEXTURE_2D);
  glActiveTexture(GL_TEXTURE0);
}

struct SceneBuffers::MeshBuffers {
  GLuint positions = 0, normals = 0, indices = 0, colors = 0;  // colors: 0 without Mesh::colors
  GLuint texcoords = 0;                                         // 0 without Mesh::texcoords
  GLsizei count = 0;
  // A mesh with its own materials: consecutive triangles of one material, in order.
  struct Run {
    std::uint16_t material;
    GLsizei first, count;  // in indices
  };
  std::vector<Run> runs;
  ~MeshBuffers() {
    const GLuint b[5] = {positions, normals, indices, colors, texcoords};
    glDeleteBuffers(5, b);  // zeros are ignored
  }
};

SceneBuffers::SceneBuffers(const Scene& scene) : textures_(std::make_shared<Textures>()) {
  std::map<const Mesh*, std::shared_ptr<MeshBuffers>> uploaded;  // meshes shared between objects go up once
  for (const Object& o : scene.objects) {
    const Mesh* mesh = o.mesh.get();
    if (!mesh || mesh->indices.empty()) {
      perObject_.push_back(nullptr);
      continue;
    }
    auto& buf = uploaded[mesh];
    if (!buf) {
      if (mesh->normals.size() != mesh->positions.size()) fail("object '" + o.name + "': normals do not match positions");
      buf = std::make_shared<MeshBuffers>();
      glGenBuffers(1, &buf->positions);
      glGenBuffers(1, &buf->normals);
      glGenBuffers(1, &buf->indices);
      glBindBuffer(GL_ARRAY_BUFFER, buf->positions);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh->positions.size() * sizeof(glm::vec3)), mesh->positions.data(),
                   GL_STATIC_DRAW);
      glBindBuffer(GL_ARRAY_BUFFER, buf->normals);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh->normals.size() * sizeof(glm::vec3)), mesh->normals.data(),
                   GL_STATIC_DRAW);
      if (mesh->hasColors()) {
        glGenBuffers(1, &buf->colors);
        glBindBuffer(GL_ARRAY_BUFFER, buf->colors);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh->colors.size() * sizeof(glm::vec4)), mesh->colors.data(), GL_STATIC_DRAW);
      }
      if (!mesh->texcoords.empty()) {
        if (mesh->texcoords.size() != mesh->positions.size()) fail("object '" + o.name + "': texcoords do not match positions");
        glGenBuffers(1, &buf->texcoords);
        glBindBuffer(GL_ARRAY_BUFFER, buf->texcoords);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(mesh->texcoords.size() * sizeof(glm::vec2)), mesh->texcoords.data(),
                     GL_STATIC_DRAW);
      }
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf->indices);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh->indices.size() * sizeof(std::uint32_t)),
                   mesh->indices.data(), GL_STATIC_DRAW);
      buf->count = GLsizei(mesh->indices.size() / 3 * 3);
      if (mesh->hasMaterials())
        for (GLsizei i = 0; i < buf->count; i += 3) {
          const std::uint16_t m = mesh->vertexMaterial[mesh->indices[std::size_t(i)]];
          if (m >= mesh->materials.size()) fail("object '" + o.name + "': vertex material out of range");
          if (buf->runs.empty() || buf->runs.back().material != m) buf->runs.push_back({m, i, 0});
          buf->runs.back().count += 3;
        }
      glBindBuffer(GL_ARRAY_BUFFER, 0);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
      checkGl("buffer upload");
    }
    perObject_.push_back(buf);
  }
}

SceneBuffers::~SceneBuffers() = default;

void SceneBuffers::draw(const Scene& scene, bool passThrough) const {
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  for (std::size_t i = 0; i < scene.objects.size() && i < perObject_.size(); ++i) {
    const MeshBuffers* buf = perObject_[i].get();
    if (!buf) continue;
    applyObjectState(scene, scene.objects[i]);
    if (passThrough) glPassThrough(GLfloat(i));
    glBindBuffer(GL_ARRAY_BUFFER, buf->positions);
    glVertexPointer(3, GL_FLOAT, 0, nullptr);
    glBindBuffer(GL_ARRAY_BUFFER, buf->normals);
    glNormalPointer(GL_FLOAT, 0, nullptr);
    // The mesh's colours per vertex (glColorPointer) where colour material reads them; else the
    // object's constant colour (glColor, applyObjectState).
    const bool colorArray = buf->colors && colorMaterialOf(scene.objects[i], scene.lightModel).enabled();
    if (colorArray) {
      glEnableClientState(GL_COLOR_ARRAY);
      glBindBuffer(GL_ARRAY_BUFFER, buf->colors);
      glColorPointer(4, GL_FLOAT, 0, nullptr);
    } else {
      // The array off first: Mesa leaves the last draw's array colour current otherwise.
      glDisableClientState(GL_COLOR_ARRAY);
      glColor4fv(glm::value_ptr(scene.objects[i].color));  // the current colour, glColor
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buf->indices);
    const Object& o = scene.objects[i];
    // Texture coordinates from the mesh, else GL's current texture coordinate (0, 0).
    for (GLenum unit : {GL_TEXTURE1, GL_TEXTURE0}) {  // unit 1 (emission textures) reads the same set
      glClientActiveTexture(unit);
      if (buf->texcoords) {
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glBindBuffer(GL_ARRAY_BUFFER, buf->texcoords);
        glTexCoordPointer(2, GL_FLOAT, 0, nullptr);
      } else {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
        glMultiTexCoord2f(unit, 0.0f, 0.0f);
      }
    }
    if (o.useMeshMaterials && !buf->runs.empty()) {
      // As glint lights them: the mesh's material on both faces, switched between runs.
      for (const MeshBuffers::Run& run : buf->runs) {
        textures_->bind(textureOf(o, run.material));
        textures_->bindEmission(emissionTextureOf(o, run.material), textureOf(o, run.material));
        applyAlphaState(o.mesh->materials[run.material]);
        material(GL_FRONT_AND_BACK, o.mesh->materials[run.material]);
        // glMaterial set the tracked property too: the constant colour again (arrays set it per vertex).
        if (!colorArray && colorMaterialOf(o, scene.lightModel).enabled()) glColor4fv(glm::value_ptr(o.color));
        glDrawElements(GL_TRIANGLES, run.count, GL_UNSIGNED_INT,
                       reinterpret_cast<const void*>(std::uintptr_t(run.first) * sizeof(std::uint32_t)));
      }
    } else {
      textures_->bind(textureOf(o, 0));
      textures_->bindEmission(emissionTextureOf(o, 0), textureOf(o, 0));
      applyAlphaState(o.material);
      glDrawElements(GL_TRIANGLES, buf->count, GL_UNSIGNED_INT, nullptr);
    }
  }
  glDisable(GL_ALPHA_TEST);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glActiveTexture(GL_TEXTURE1);
  glClientActiveTexture(GL_TEXTURE1);
  glDisable(GL_TEXTURE_2D);
  glDisableClientState(GL_TEXTURE_COORD_ARRAY);
  glMatrixMode(GL_TEXTURE);
  glLoadIdentity();
  glActiveTexture(GL_TEXTURE0);
  glClientActiveTexture(GL_TEXTURE0);
  glDisable(GL_TEXTURE_2D);
  glDisableClientState(GL_TEXTURE_COORD_ARRAY);
  glMatrixMode(GL_TEXTURE);
  glLoadIdentity();
  glMatrixMode(GL_MODELVIEW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glDisableClientState(GL_COLOR_ARRAY);
  glDisable(GL_COLOR_MATERIAL);
  checkGl("draw");
}

// ---------------------------------------------------------------------------------------------
// Entry points

void clearFrame() { glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT); }
void finishFrame() { glFinish(); }

Image renderWithMesa(const Scene& input) {
  // Alpha: the objects in drawOrder (scene.h), blend parts last with their triangles in drawing
  // order in their own index buffers; each run then sets its material's alpha state.
  const Scene scene = sceneHasAlpha(input) ? sceneInDrawOrder(input, input.camera.eyeFromWorld()) : input;
  MesaContext& ctx = MesaContext::instance();
  const int maxLights = ctx.maxLights();
  checkRepresentable(scene, maxLights);
  ctx.bindFramebuffer(scene.image.width, scene.image.height);
  applySceneState(scene, maxLights);
  SceneBuffers buffers(scene);
  clearFrame();
  buffers.draw(scene);
  finishFrame();
  return ctx.readPixels();
}

std::vector<FeedbackPolygon> feedbackPolygons(const Scene& scene) {
  MesaContext& ctx = MesaContext::instance();
  const int maxLights = ctx.maxLights();
  checkRepresentable(scene, maxLights);
  ctx.bindFramebuffer(scene.image.width, scene.image.height);
  applySceneState(scene, maxLights);
  // Polygons, whatever render.polygon_mode says: feedback then returns each as GL_POLYGON_TOKEN
  // (the lit vertex colours do not depend on the polygon mode).
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
  SceneBuffers buffers(scene);

  // GL_3D_COLOR in RGBA mode: x, y, z then 4 colour values per vertex (OpenGL 2.1 §5.3, Table 5.2).
  constexpr std::size_t kVertexFloats = 7;
  std::size_t triangles = 0;
  for (const Object& o : scene.objects) triangles += o.mesh ? o.mesh->triangleCount() : 0;
  // A triangle clipped by six planes has at most nine vertices; two floats for token and count.
  std::vector<GLfloat> buffer((triangles * (2 + 9 * kVertexFloats)) + 2 * scene.objects.size() + 16);
  if (buffer.size() > std::size_t(0x7fffffff)) fail("scene too large for a feedback buffer");
  glFeedbackBuffer(GLsizei(buffer.size()), GL_3D_COLOR, buffer.data());
  glRenderMode(GL_FEEDBACK);
  buffers.draw(scene, /*passThrough=*/true);
  const GLint used = glRenderMode(GL_RENDER);
  checkGl("feedback");
  if (used < 0) fail("feedback buffer overflow");

  std::vector<FeedbackPolygon> out;
  std::size_t object = 0;
  std::size_t i = 0;
  const std::size_t n = std::size_t(used);
  auto next = [&]() -> float {
    if (i >= n) fail("truncated feedback buffer");
    return buffer[i++];
  };
  while (i < n) {
    const GLenum token = GLenum(next());
    if (token == GL_PASS_THROUGH_TOKEN) {
      object = std::size_t(next());
    } else if (token == GL_POLYGON_TOKEN) {
      FeedbackPolygon p;
      p.object = object;
      const int count = int(next());
      for (int k = 0; k < count; ++k) {
        FeedbackVertex v;
        for (int c = 0; c < 3; ++c) v.window[c] = next();
        for (int c = 0; c < 4; ++c) v.color[c] = next();
        p.vertices.push_back(v);
      }
      out.push_back(std::move(p));
    } else {
      fail("unexpected feedback token " + std::to_string(token));
    }
  }
  return out;
}

std::vector<glm::vec4> feedbackColors(const Scene& scene, std::vector<glm::vec3>* windowPositions) {
  std::vector<glm::vec4> colors;
  if (windowPositions) windowPositions->clear();
  for (const FeedbackPolygon& p : feedbackPolygons(scene))
    for (const FeedbackVertex& v : p.vertices) {
      colors.push_back(v.color);
      if (windowPositions) windowPositions->push_back(v.window);
    }
  return colors;
}

}  // namespace glint::mesa
