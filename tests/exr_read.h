// Reading an .exr back with OpenEXR's own API (not glint's), for the tests that check what glint
// wrote: the R, G, B, A channels as floats, row 0 the top row.
#pragma once
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <filesystem>
#include <vector>

namespace glint::testing {

struct ExrRgba {
  int width = 0, height = 0;
  std::vector<float> rgba;
};

inline ExrRgba readExrRgba(const std::filesystem::path& path) {
  Imf::InputFile file(path.c_str());
  const Imath::Box2i dw = file.header().dataWindow();
  ExrRgba out;
  out.width = dw.max.x - dw.min.x + 1;
  out.height = dw.max.y - dw.min.y + 1;
  out.rgba.assign(std::size_t(out.width) * std::size_t(out.height) * 4, 0.0f);
  Imf::FrameBuffer frame;
  const char* names[4] = {"R", "G", "B", "A"};
  const std::size_t row = std::size_t(out.width) * 4 * sizeof(float);
  char* origin = reinterpret_cast<char*>(out.rgba.data()) - std::ptrdiff_t(dw.min.y) * std::ptrdiff_t(row) -
                 std::ptrdiff_t(dw.min.x) * std::ptrdiff_t(4 * sizeof(float));
  for (int k = 0; k < 4; ++k) frame.insert(names[k], Imf::Slice(Imf::FLOAT, origin + k * sizeof(float), 4 * sizeof(float), row));
  file.setFrameBuffer(frame);
  file.readPixels(dw.min.y, dw.max.y);
  return out;
}

}  // namespace glint::testing
