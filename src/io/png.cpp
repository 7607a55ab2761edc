// PNG via stb_image_write / stb_image, written atomically (writeFileAtomically), so a failure never
// leaves a partial or clobbered file.
#include <glint/error.h>
#include <glint/io.h>

#include "io/atomic_file.h"
#include "io/input_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace glint {

namespace {

void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

[[noreturn]] void ioFail(const std::filesystem::path& path, const std::string& what) {
  throw Error(path.string(), "", what, ErrorKind::Io);
}

}  // namespace

void writePng(const std::filesystem::path& path, const Image& image) {
  GLINT_CHECK(image.width > 0 && image.height > 0);
  std::vector<unsigned char> png;
  stbi_write_png_compression_level = 6;
  if (!stbi_write_png_to_func(appendBytes, &png, image.width, image.height, 4, image.rgba.data(), image.width * 4))
    ioFail(path, "PNG encoding failed");

  writeFileAtomically(path, png);
}

Image readPng(const std::filesystem::path& path) {
  // A PNG of the largest size accepted below is at most a few GiB; 1 GiB is plenty for 8-bit RGBA.
  const std::string file = readInputFile(path, path.string(), {std::uintmax_t(1) << 30, "PNG image", ErrorKind::Io});
  const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(bytes, int(file.size()), &w, &h, &comp)) ioFail(path, "not a PNG image");
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536 || std::uint64_t(w) * std::uint64_t(h) > (1ull << 30))
    ioFail(path, "image size " + std::to_string(w) + "x" + std::to_string(h) + " is too large");
  unsigned char* data = stbi_load_from_memory(bytes, int(file.size()), &w, &h, &comp, 4);
  if (!data) ioFail(path, std::string("cannot decode PNG: ") + stbi_failure_reason());
  Image img(w, h);
  std::memcpy(img.rgba.data(), data, img.rgba.size());
  stbi_image_free(data);
  return img;
}

}  // namespace glint
