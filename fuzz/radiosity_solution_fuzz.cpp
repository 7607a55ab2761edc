// libFuzzer target: radiosity solution files (glint render --solution), .json and .bin alike,
// read through a file as users give them.
#include <glint/error.h>
#include <glint/radiosity.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("glint_solution_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  const std::filesystem::path file = dir / "solution.bin";
  if (FILE* f = std::fopen(file.c_str(), "wb")) {
    std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  try {
    const glint::RadiositySolution s = glint::readRadiositySolution(file.string());
    // A solution that reads is consistent: every index names a vertex and an element.
    for (std::uint32_t i : s.indices)
      if (i >= s.positions.size()) __builtin_trap();
    for (std::uint32_t e : s.element)
      if (e >= s.elements) __builtin_trap();
  } catch (const glint::Error&) {
  }
  return 0;
}
