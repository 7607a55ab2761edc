// Compiling and linking GLSL programs in the current context.
#include "gl/gl_program.h"

#include "gl/egl_context.h"
#include "gl/gl_api.h"

#include <algorithm>

namespace glint {

namespace {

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
    gl::fail(what + " shader failed to compile: " + firstLine(log));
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
    gl::fail("the " + name + " program failed to link: " + firstLine(log));
  }
  return prog;
}

}  // namespace glint
