// libFuzzer target: the scene JSON parser. Any input must give a Scene or a glint::Error, never a
// crash, hang, sanitizer report or unbounded allocation.
#include <glint/error.h>
#include <glint/io.h>

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    glint::Scene scene = glint::parseScene(text, "fuzz.json", FUZZ_MODEL_DIR);
    (void)scene.triangleCount();
  } catch (const glint::Error&) {
  }
  return 0;
}
