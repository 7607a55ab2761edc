// Compiling and linking GLSL programs in the current context.
#pragma once
#include <string>

namespace glint::gl {

// Compiles both stages and links them. Throws glint::Error (ErrorKind::Io) "gl: the NAME vertex
// shader failed to compile: FIRST LINE OF THE INFO LOG" (or fragment, or link) on failure.
unsigned linkProgram(const std::string& name, const std::string& vertex, const std::string& fragment);

}  // namespace glint::gl
