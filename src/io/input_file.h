// Reading an input file whole (scene, model, MTL, glTF buffer, PNG): regular files only, within a
// size limit checked before and while reading, never blocking (docs/ROBUSTNESS.md, special files).
#pragma once
#include <glint/error.h>

#include <cstdint>
#include <filesystem>
#include <string>

namespace glint {

struct InputFileRules {
  std::uintmax_t maxBytes;
  const char* what;  // "scene file", "model file": for "is a directory, not a scene file"
  ErrorKind kind = ErrorKind::Scene;  // for missing, special and oversized files; read errors are Io
};

// The file's bytes. Throws glint::Error naming `name` when the file does not exist, is a
// directory, is not a regular file (a FIFO, a device, a socket: opened without blocking and
// refused), is larger than rules.maxBytes (by its size, or by what a read finds), or cannot be read.
std::string readInputFile(const std::filesystem::path& path, const std::string& name, const InputFileRules& rules);

// The same check without reading: empty when the file may be read, else the reason
// ("no such file", "is a FIFO, not a regular file", ...).
std::string inputFileProblem(const std::filesystem::path& path, const char* what);

}  // namespace glint
