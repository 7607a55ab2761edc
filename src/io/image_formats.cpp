// The output formats besides PNG and OpenEXR: JPEG (stb_image_write), PPM and PFM (written here),
// each atomically, and the choice of format by extension.
#include <glint/error.h>
#include <glint/io.h>

#include "io/atomic_file.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <string>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <stb_image_write.h>  // declarations; the implementation is compiled in png.cpp
#pragma GCC diagnostic pop

namespace glint {

namespace {

[[noreturn]] void ioFail(const std::filesystem::path& path, const std::string& what) {
  throw Error(path.string(), "", what, ErrorKind::Io);
}

void appendBytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

std::vector<unsigned char> rgbOf(const Image& image) {
  std::vector<unsigned char> rgb;
  rgb.reserve(std::size_t(image.width) * std::size_t(image.height) * 3);
  for (std::size_t i = 0; i < image.rgba.size(); i += 4) rgb.insert(rgb.end(), &image.rgba[i], &image.rgba[i] + 3);
  return rgb;
}

void appendText(std::vector<unsigned char>& out, const std::string& text) { out.insert(out.end(), text.begin(), text.end()); }

}  // namespace

std::optional<ImageFormat> imageFormatOf(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext.empty() || ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::Jpeg;
  if (ext == ".ppm") return ImageFormat::Ppm;
  if (ext == ".pfm") return ImageFormat::Pfm;
  return std::nullopt;
}

bool isFloatFormat(ImageFormat format) { return format == ImageFormat::Exr || format == ImageFormat::Pfm; }

void writeJpeg(const std::filesystem::path& path, const Image& image) {
  GLINT_CHECK(image.width > 0 && image.height > 0);
  const std::vector<unsigned char> rgb = rgbOf(image);
  std::vector<unsigned char> jpeg;
  if (!stbi_write_jpg_to_func(appendBytes, &jpeg, image.width, image.height, 3, rgb.data(), kJpegQuality))
    ioFail(path, "JPEG encoding failed");
  writeFileAtomically(path, jpeg);
}

void writePpm(const std::filesystem::path& path, const Image& image) {
  std::vector<unsigned char> out;
  appendText(out, "P6\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n");
  const std::vector<unsigned char> rgb = rgbOf(image);
  out.insert(out.end(), rgb.begin(), rgb.end());
  writeFileAtomically(path, out);
}

void writePfm(const std::filesystem::path& path, const Film& film, const ImageSettings& image) {
  static_assert(std::endian::native == std::endian::little, "PFM is written as little-endian floats (scale -1)");
  std::vector<unsigned char> out;
  appendText(out, "PF\n" + std::to_string(film.width) + " " + std::to_string(film.height) + "\n-1\n");
  out.reserve(out.size() + std::size_t(film.width) * std::size_t(film.height) * 12);
  for (int y = film.height - 1; y >= 0; --y)
    for (int x = 0; x < film.width; ++x) {
      const float* p = film.pixel(x, y);
      for (int c = 0; c < 3; ++c) {
        const float v = image.exposure * p[c];
        unsigned char bytes[4];
        std::memcpy(bytes, &v, 4);
        out.insert(out.end(), bytes, bytes + 4);
      }
    }
  writeFileAtomically(path, out);
}

void writeImage(const std::filesystem::path& path, const Film& film, const ImageSettings& image) {
  const std::optional<ImageFormat> format = imageFormatOf(path);
  if (!format) ioFail(path, "unknown image format \"" + path.extension().string() + "\"");
  switch (*format) {
    case ImageFormat::Exr: writeExr(path, film, image); return;
    case ImageFormat::Pfm: writePfm(path, film, image); return;
    case ImageFormat::Png: writePng(path, encode(film, encoderFor(image))); return;
    case ImageFormat::Jpeg: writeJpeg(path, encode(film, encoderFor(image))); return;
    case ImageFormat::Ppm: writePpm(path, encode(film, encoderFor(image))); return;
  }
}

}  // namespace glint
