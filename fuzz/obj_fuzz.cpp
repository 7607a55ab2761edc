// libFuzzer target: the OBJ/MTL loader, through a file as users give it (with every normals mode).
#include <glint/error.h>
#include <glint/io.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("glint_obj_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path file = dir / "input.obj";
  if (FILE* f = std::fopen(file.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  std::vector<std::string> warnings;  // keeps stderr quiet
  glint::ModelOptions options;
  options.warnings = &warnings;
  options.normals = size > 0 ? glint::ObjNormals(data[0] % 3) : glint::ObjNormals::File;
  try {
    glint::Mesh mesh = glint::loadObj(file, options);
    (void)mesh.triangleCount();
  } catch (const glint::Error&) {
  }
  return 0;
}
