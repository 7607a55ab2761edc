// libFuzzer target: the glTF 2.0 loader (.gltf JSON, or .glb when the input starts with the
// binary container's "glTF" magic), through a file as users give it.
#include <glint/error.h>
#include <glint/io.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("glint_gltf_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::filesystem::path file = dir / (binary ? "input.glb" : "input.gltf");
  if (FILE* f = std::fopen(file.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  std::vector<std::string> warnings;
  glint::ModelOptions options;
  options.warnings = &warnings;
  options.normals = size > 0 ? glint::ObjNormals(data[size - 1] % 3) : glint::ObjNormals::File;
  try {
    glint::ImportedModel model = glint::loadGltf(file, options);
    (void)model;
  } catch (const glint::Error&) {
  }
  return 0;
}
