// The gl backend: the scene's generated GLSL 3.30 programs on an OpenGL 3.3 core context, fed the
// same matrices and per-vertex data as the software rasterizer, into an RGBA8 + depth24 FBO.
#include <glint/gl.h>

#include <glint/error.h>

#include "gl/egl_context.h"
#include "gl/gl_api.h"
#include "gl/gl_program.h"
#include "gl/glsl_program.h"

#include <algorithm>
#include <cstring>
#include <map>

namespace glint {

namespace {

[[noreturn]] void fail(const std::string& message) { throw Error("", "", "gl: " + message, ErrorKind::Io); }

std::string firstLine(std::string log) {
  while (!log.empty() && (log.back() == '\n' || log.back() == '\r' || log.back() == ' ' || log.back() == '\0')) log.pop_back();
  const std::size_t nl = log.find('\n');
  return nl == std::string::npos ? log : log.substr(0, nl);
}

GLuint compileShader(GLenum type, const std::string& source, const std::string& what) {
  GLuint s = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = GL_FALSE;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetShaderInfoLog(s, GLsizei(log.size()), nullptr, log.data());
    glDeleteShader(s);
    fail(what + " shader failed to compile: " + firstLine(log));
  }
  return s;
}

}  // namespace

unsigned gl::linkProgram(const std::string& name, const std::string& vertex, const std::string& fragment) {
  const GLuint vs = compileShader(GL_VERTEX_SHADER, vertex, "the " + name + " vertex");
  GLuint fs = 0;
  try {
    fs = compileShader(GL_FRAGMENT_SHADER, fragment, "the " + name + " fragment");
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  const GLuint prog = glCreateProgram();
  glAttachShader(prog, vs);
  glAttachShader(prog, fs);
  glLinkProgram(prog);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(prog, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(prog, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetProgramInfoLog(prog, GLsizei(log.size()), nullptr, log.data());
    glDeleteProgram(prog);
    fail("the " + name + " program failed to link: " + firstLine(log));
  }
  return prog;
}

namespace {

// Binds a uniform block to its binding point and checks that GL's std140 size is the generator's.
void bindBlock(GLuint prog, const char* name, GLuint binding, std::size_t expectedSize) {
  const GLuint index = glGetUniformBlockIndex(prog, name);
  if (index == GL_INVALID_INDEX) return;  // optimized away (unused)
  glUniformBlockBinding(prog, index, binding);
  GLint size = 0;
  glGetActiveUniformBlockiv(prog, index, GL_UNIFORM_BLOCK_DATA_SIZE, &size);
  GLINT_CHECK(std::size_t(size) == expectedSize);
}

// Copies block members into a std140 buffer image at their offsets.
void pack(std::vector<std::uint8_t>& buffer, std::size_t base, const std::vector<glsl::UniformValue>& values,
          const char* block) {
  for (const glsl::UniformValue& u : values) {
    if (u.block != block) continue;
    const std::size_t bytes = u.value.size() * sizeof(float);
    GLINT_CHECK(base + u.offset + bytes <= buffer.size());
    std::memcpy(&buffer[base + u.offset], u.value.data(), bytes);
  }
}

}  // namespace

struct GlRenderer::Impl {
  gl::EglContext context{gl::Api::GlCore33};
  Scene scene;
  gl::SceneShaders shaders;
  std::unique_ptr<gl::Framebuffer> framebuffer;
  glm::vec4 clearColor{0.0f};

  struct Program {
    GLuint id = 0;
  };
  std::vector<Program> programs;
  struct PlainUniform {
    GLint location;
    const glsl::UniformValue* value;
  };
  struct ObjectDraw {
    std::size_t program = 0;
    GLuint vao = 0;
    GLsizei count = 0;
    GLintptr materialsOffset = 0;
    std::vector<PlainUniform> uniforms;
  };
  std::vector<ObjectDraw> draws;
  std::vector<GLuint> buffers, vaos;
  GLuint lightsUbo = 0, materialsUbo = 0;

  explicit Impl(const Scene& s) : scene(s) {
    context.makeCurrent();
    if (scene.image.width <= 0 || scene.image.height <= 0) fail("image size must be positive");
    shaders = gl::generateSceneShaders(scene, gl::Dialect::Glsl330);
    framebuffer = std::make_unique<gl::Framebuffer>(scene.image.width, scene.image.height);

    GLint maxBlock = 0, alignment = 1;
    glGetIntegerv(GL_MAX_UNIFORM_BLOCK_SIZE, &maxBlock);
    glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &alignment);
    for (const gl::ProgramText& p : shaders.programs) {
      for (std::size_t size : {p.lightsBlockSize, p.materialsBlockSize})
        if (size > std::size_t(maxBlock))
          fail("the " + p.name + " program needs a " + std::to_string(size) + "-byte uniform block; this GL allows " +
               std::to_string(maxBlock) + " (GL_MAX_UNIFORM_BLOCK_SIZE): fewer lights or mesh materials");
      Program prog;
      prog.id = gl::linkProgram(p.name, p.vertex, p.fragment);
      bindBlock(prog.id, "Lights", gl::kLightsBinding, p.lightsBlockSize);
      bindBlock(prog.id, "Materials", gl::kMaterialsBinding, p.materialsBlockSize);
      programs.push_back(prog);
    }

    // The lights: one block shared by every program.
    if (!shaders.lights.empty()) {
      std::vector<std::uint8_t> data(shaders.programs.front().lightsBlockSize, 0);
      pack(data, 0, shaders.lights, "Lights");
      glGenBuffers(1, &lightsUbo);
      glBindBuffer(GL_UNIFORM_BUFFER, lightsUbo);
      glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(data.size()), data.data(), GL_STATIC_DRAW);
    }

    // Materials: one Materials block per object, at aligned offsets of one buffer.
    std::vector<std::uint8_t> materialData;
    std::map<std::pair<const Mesh*, bool>, std::pair<GLuint, GLsizei>> meshes;  // (mesh, material index) -> VAO
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const Object& o = scene.objects[i];
      const gl::ObjectUniforms& u = shaders.objects[i];
      const Mesh* mesh = o.mesh.get();
      if (!mesh || mesh->indices.size() < 3) continue;
      if (mesh->normals.size() != mesh->positions.size())
        fail("object '" + o.name + "': its mesh has " + std::to_string(mesh->normals.size()) + " normals for " +
             std::to_string(mesh->positions.size()) + " positions");
      ObjectDraw d;
      d.program = u.program;
      const gl::ProgramText& p = shaders.programs[u.program];
      const std::size_t blockSize = p.materialsBlockSize;
      const std::size_t at = (materialData.size() + std::size_t(alignment) - 1) / std::size_t(alignment) * std::size_t(alignment);
      materialData.resize(at + blockSize, 0);
      pack(materialData, at, u.uniforms, "Materials");
      d.materialsOffset = GLintptr(at);
      for (const glsl::UniformValue& v : u.uniforms)
        if (v.block.empty()) d.uniforms.push_back({glGetUniformLocation(programs[u.program].id, v.name.c_str()), &v});
      auto& vao = meshes[{mesh, u.meshMaterials}];
      if (!vao.first) vao = upload(*mesh, u.meshMaterials);
      d.vao = vao.first;
      d.count = vao.second;
      draws.push_back(std::move(d));
    }
    if (!materialData.empty()) {
      glGenBuffers(1, &materialsUbo);
      glBindBuffer(GL_UNIFORM_BUFFER, materialsUbo);
      glBufferData(GL_UNIFORM_BUFFER, GLsizeiptr(materialData.size()), materialData.data(), GL_STATIC_DRAW);
    }
    glBindBuffer(GL_UNIFORM_BUFFER, 0);

    // Fixed state, as the rasterizer defines it.
    framebuffer->bind();
    glViewport(0, 0, scene.image.width, scene.image.height);
    glDepthRange(0.0, 1.0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
    glDisable(GL_DITHER);  // glint writes exact rounded values; dithering may perturb them
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_FRAMEBUFFER_SRGB);
    glDisable(GL_MULTISAMPLE);
    glFrontFace(GL_CCW);
    glProvokingVertex(GL_LAST_VERTEX_CONVENTION);  // flat: the last vertex of each triangle (§2.14.7)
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
    glVertexAttrib1f(gl::kMaterialIndexLocation, 0.0f);  // objects without mesh materials: material 0
    const glm::vec4& bg = scene.image.background;
    const bool srgb = scene.image.encoding == Encoding::Srgb;
    // The shaders encode their output; the clear colour is encoded the same way (the rasterizer's
    // background), and GL converts it to 8 bits with the same rounding.
    clearColor = srgb ? glm::vec4(linearToSrgb(bg.r), linearToSrgb(bg.g), linearToSrgb(bg.b), bg.a) : bg;
    gl::checkGlError("set-up");
  }

  std::pair<GLuint, GLsizei> upload(const Mesh& mesh, bool materialIndex) {
    GLuint vao = 0;
    glGenVertexArrays(1, &vao);
    vaos.push_back(vao);
    glBindVertexArray(vao);
    auto arrayBuffer = [&](const void* data, std::size_t bytes, GLuint location, GLint components) {
      GLuint b = 0;
      glGenBuffers(1, &b);
      buffers.push_back(b);
      glBindBuffer(GL_ARRAY_BUFFER, b);
      glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
      glVertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
      glEnableVertexAttribArray(location);
    };
    arrayBuffer(mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3), gl::kPositionLocation, 3);
    arrayBuffer(mesh.normals.data(), mesh.normals.size() * sizeof(glm::vec3), gl::kNormalLocation, 3);
    if (materialIndex) {
      std::vector<float> index(mesh.vertexMaterial.begin(), mesh.vertexMaterial.end());
      arrayBuffer(index.data(), index.size() * sizeof(float), gl::kMaterialIndexLocation, 1);
    }
    GLuint ebo = 0;
    glGenBuffers(1, &ebo);
    buffers.push_back(ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(std::uint32_t)), mesh.indices.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    gl::checkGlError("vertex buffer upload");
    return {vao, GLsizei(mesh.indices.size() / 3 * 3)};
  }

  ~Impl() {
    context.makeCurrent();
    for (const Program& p : programs) glDeleteProgram(p.id);
    if (!buffers.empty()) glDeleteBuffers(GLsizei(buffers.size()), buffers.data());
    if (!vaos.empty()) glDeleteVertexArrays(GLsizei(vaos.size()), vaos.data());
    if (lightsUbo) glDeleteBuffers(1, &lightsUbo);
    if (materialsUbo) glDeleteBuffers(1, &materialsUbo);
    framebuffer.reset();
  }

  void render(Image& out) {
    context.makeCurrent();
    framebuffer->bind();
    glClearColor(clearColor.r, clearColor.g, clearColor.b, clearColor.a);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (lightsUbo) glBindBufferBase(GL_UNIFORM_BUFFER, gl::kLightsBinding, lightsUbo);
    std::size_t current = SIZE_MAX;
    for (const ObjectDraw& d : draws) {
      if (d.program != current) {
        glUseProgram(programs[d.program].id);
        current = d.program;
      }
      for (const PlainUniform& u : d.uniforms) {
        if (u.location < 0) continue;
        const float* v = u.value->value.data();
        if (u.value->type == "mat4")
          glUniformMatrix4fv(u.location, 1, GL_FALSE, v);
        else if (u.value->type == "mat3")
          glUniformMatrix3fv(u.location, 1, GL_FALSE, v);
        else
          glUniform4fv(u.location, 1, v);
      }
      const std::size_t size = shaders.programs[d.program].materialsBlockSize;
      if (size) glBindBufferRange(GL_UNIFORM_BUFFER, gl::kMaterialsBinding, materialsUbo, d.materialsOffset, GLsizeiptr(size));
      glBindVertexArray(d.vao);
      glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
    glFinish();
    framebuffer->read(out);
    gl::checkGlError("draw");
  }
};

GlRenderer::GlRenderer(const Scene& scene) : impl_(std::make_unique<Impl>(scene)) {}
GlRenderer::~GlRenderer() = default;
void GlRenderer::render(Image& out) { impl_->render(out); }
std::string GlRenderer::renderer() const { return impl_->context.renderer(); }
std::string GlRenderer::platform() const { return impl_->context.platform(); }

Image renderGl(const Scene& scene) {
  GlRenderer r(scene);
  Image img;
  r.render(img);
  return img;
}

}  // namespace glint
