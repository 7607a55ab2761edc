// Helpers shared by the model loaders (obj.cpp, gltf.cpp): reading a file within the size limit,
// reporting warnings.
#pragma once
#include <glint/error.h>
#include <glint/io.h>

#include "io/input_file.h"

#include <cstdio>
#include <filesystem>
#include <string>

namespace glint::detail {

constexpr std::uintmax_t kMaxModelBytes = std::uintmax_t(1) << 30;  // each model, MTL or buffer file

// The whole file, after checking that it is a regular file within the size limit.
inline std::string readModelFile(const std::filesystem::path& path, const std::string& name) {
  return readInputFile(path, name, {kMaxModelBytes, "model file", ErrorKind::Scene});
}

inline void warn(const ModelOptions& options, const std::string& file, const std::string& message) {
  std::string line = file + ": " + message;
  if (options.warnings) options.warnings->push_back(line);
  else printWarning(line);
}

}  // namespace glint::detail
