// PNG via stb_image_write / stb_image, written atomically (writeFileAtomically), so a failure never
// leaves a partial or clobbered file. Strip files get two chunks of their own after IHDR, written
// and read here (stb knows neither).
#include <glint/error.h>
#include <glint/io.h>

#include "io/atomic_file.h"
#include "io/input_file.h"
#include "io/strip_file.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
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
// The one stb_image implementation, with every format it reads: texture images (texture_image.cpp)
// may be JPEG, BMP, TGA and the rest; decodePng checks the PNG signature itself.
#define STB_IMAGE_IMPLEMENTATION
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

constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr std::size_t kIhdrEnd = 8 + 4 + 4 + 13 + 4;  // signature, then IHDR's length, type, data, CRC
constexpr const char* kStripKeyword = "glint:strip";

// The CRC-32 of PNG chunks (ISO 3309, PNG spec. annex D), over the type and data.
std::uint32_t crc32(const unsigned char* data, std::size_t n, std::uint32_t crc = 0) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ data[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

void putU32(std::vector<unsigned char>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back((unsigned char)(v >> shift));
}

std::uint32_t getU32(const unsigned char* p) {
  return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | std::uint32_t(p[3]);
}

// One chunk: length, type, data, CRC of type and data.
void putChunk(std::vector<unsigned char>& out, const char type[4], const std::vector<unsigned char>& data) {
  putU32(out, std::uint32_t(data.size()));
  const std::size_t typeAt = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  putU32(out, crc32(out.data() + typeAt, 4 + data.size()));
}

}  // namespace

std::vector<unsigned char> encodePng(const Image& image, const std::filesystem::path& path) {
  GLINT_CHECK(image.width > 0 && image.height > 0);
  std::vector<unsigned char> png;
  stbi_write_png_compression_level = 6;
  if (!stbi_write_png_to_func(appendBytes, &png, image.width, image.height, 4, image.rgba.data(), image.width * 4))
    ioFail(path, "PNG encoding failed");
  return png;
}

void writePng(const std::filesystem::path& path, const Image& image) {
  writeFileAtomically(path, encodePng(image, path));
}

void writePngStrip(const std::filesystem::path& path, const Image& strip, const StripPlacement& placement) {
  GLINT_CHECK(strip.width == placement.width && placement.y >= 0 && placement.y + strip.height <= placement.height);
  const std::vector<unsigned char> png = encodePng(strip, path);
  GLINT_CHECK(png.size() > kIhdrEnd && std::memcmp(png.data() + 12, "IHDR", 4) == 0);
  // oFFs (PNG extensions 1.5.0, 4.1.1): x and y as signed 32-bit integers, unit 0 (pixels).
  std::vector<unsigned char> offset;
  putU32(offset, 0);
  putU32(offset, std::uint32_t(placement.y));
  offset.push_back(0);
  // tEXt: keyword, NUL, Latin-1 text (the placement is ASCII).
  const std::string text = stripText(placement);
  std::vector<unsigned char> comment(kStripKeyword, kStripKeyword + std::strlen(kStripKeyword));
  comment.push_back(0);
  comment.insert(comment.end(), text.begin(), text.end());
  // Both go after IHDR: oFFs must precede the first IDAT.
  std::vector<unsigned char> out(png.begin(), png.begin() + kIhdrEnd);
  putChunk(out, "oFFs", offset);
  putChunk(out, "tEXt", comment);
  out.insert(out.end(), png.begin() + kIhdrEnd, png.end());
  writeFileAtomically(path, out);
}

PngStripHeader readPngStripHeader(const std::string& file, const std::filesystem::path& path) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
  if (file.size() < kIhdrEnd || std::memcmp(bytes, kSignature, 8) != 0 || std::memcmp(bytes + 12, "IHDR", 4) != 0)
    ioFail(path, "not a PNG image");
  PngStripHeader header;
  header.width = int(std::min<std::uint32_t>(getU32(bytes + 16), 0x7FFFFFFF));
  header.height = int(std::min<std::uint32_t>(getU32(bytes + 20), 0x7FFFFFFF));
  for (std::size_t at = 8; at < file.size();) {
    if (file.size() - at < 12) ioFail(path, "a PNG chunk runs past the end of the file");
    const std::uint32_t length = getU32(bytes + at);
    if (length > file.size() - at - 12) ioFail(path, "a PNG chunk runs past the end of the file");
    const std::string type(file, at + 4, 4);
    const unsigned char* data = bytes + at + 8;
    const bool offs = type == "oFFs", text = type == "tEXt";
    if ((offs || text) && crc32(bytes + at + 4, 4 + length) != getU32(data + length))
      ioFail(path, "the PNG's " + type + " chunk has a bad CRC");
    if (offs) {
      if (length != 9) ioFail(path, "the PNG's oFFs chunk is not 9 bytes long");
      if (header.hasOffset) ioFail(path, "the PNG has two oFFs chunks");
      header.hasOffset = true;
      header.offsetX = std::int32_t(getU32(data));
      header.offsetY = std::int32_t(getU32(data + 4));
      header.offsetUnit = data[8];
    } else if (text) {
      const std::string chunk(reinterpret_cast<const char*>(data), length);
      const std::size_t nul = chunk.find('\0');
      if (nul != std::string::npos && chunk.compare(0, nul, kStripKeyword) == 0) {
        if (header.stripText) ioFail(path, std::string("the PNG has two tEXt chunks \"") + kStripKeyword + "\"");
        header.stripText = chunk.substr(nul + 1);
      }
    } else if (type == "IEND") {
      break;
    }
    at += 12 + std::size_t(length);
  }
  return header;
}

Image decodePng(const std::string& file, const std::filesystem::path& path) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
  int w = 0, h = 0, comp = 0;
  if (file.size() < 8 || std::memcmp(bytes, kSignature, 8) != 0) ioFail(path, "not a PNG image");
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

Image readPng(const std::filesystem::path& path) {
  // A PNG of the largest size decodePng accepts is at most a few GiB; 1 GiB is plenty for 8-bit RGBA.
  return decodePng(readInputFile(path, path.string(), {std::uintmax_t(1) << 30, "PNG image", ErrorKind::Io}), path);
}

}  // namespace glint
