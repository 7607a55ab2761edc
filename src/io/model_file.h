// Helpers shared by the model loaders (obj.cpp, gltf.cpp): reading a file within the size limit,
// reporting warnings.
#pragma once
#include <glint/error.h>
#include <glint/io.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace glint::detail {

constexpr std::uintmax_t kMaxModelBytes = std::uintmax_t(1) << 30;  // each model, MTL or buffer file

// The whole file, after checking that it exists, is a file and is within the size limit.
inline std::string readModelFile(const std::filesystem::path& path, const std::string& name) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(name, "", "no such file");
  if (std::filesystem::is_directory(path, ec)) throw Error(name, "", "is a directory, not a model file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxModelBytes)
    throw Error(name, "", "the file is " + std::to_string(size) + " bytes, more than the limit of " +
                              std::to_string(kMaxModelBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(name, "", "cannot be read", ErrorKind::Io);
  std::string text;
  if (!ec) text.reserve(std::size_t(size));
  text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(name, "", "read failed", ErrorKind::Io);
  if (text.size() > kMaxModelBytes)  // grew while we read it
    throw Error(name, "", "the file is more than the limit of " + std::to_string(kMaxModelBytes) + " bytes");
  return text;
}

inline void warn(const ModelOptions& options, const std::string& file, const std::string& message) {
  std::string line = file + ": " + message;
  if (options.warnings) options.warnings->push_back(line);
  else std::fprintf(stderr, "glint: warning: %s\n", line.c_str());
}

}  // namespace glint::detail
