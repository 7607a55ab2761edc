// Texture images from files or memory (stb_image, implemented in png.cpp): RGBA8, flipped so that
// row 0 is the picture's bottom (GL's t = 0), with their mipmaps.
#include <glint/error.h>
#include <glint/texture.h>

#include "io/input_file.h"

#include <cstdint>
#include <cstring>
#include <limits>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace glint {

namespace {

// A texture file is at most this big: far more than a 16384 x 16384 PNG or JPEG needs, and within
// the int that stb_image takes for a length.
constexpr std::uintmax_t kMaxTextureFileBytes = std::uintmax_t(1) << 30;

[[noreturn]] void fail(const std::string& name, const std::string& what) { throw Error(name, "", what, ErrorKind::Io); }

}  // namespace

std::shared_ptr<const TextureImage> decodeTextureImage(const unsigned char* data, std::size_t size, const std::string& name) {
  if (size == 0) fail(name, "the texture image is empty");
  if (size > std::size_t(std::numeric_limits<int>::max())) fail(name, "the texture image is too large");
  int w = 0, h = 0, comp = 0;
  // The size first, from the header: an oversized image is refused before it is decoded.
  if (!stbi_info_from_memory(data, int(size), &w, &h, &comp))
    fail(name, std::string("cannot decode the texture image: ") + stbi_failure_reason());
  if (w <= 0 || h <= 0) fail(name, "the texture image has size " + std::to_string(w) + "x" + std::to_string(h));
  if (w > kMaxTextureSize || h > kMaxTextureSize)
    fail(name, "the texture image is " + std::to_string(w) + "x" + std::to_string(h) + ", larger than the limit of " +
                   std::to_string(kMaxTextureSize) + " per side");
  unsigned char* pixels = stbi_load_from_memory(data, int(size), &w, &h, &comp, 4);
  if (!pixels) fail(name, std::string("cannot decode the texture image: ") + stbi_failure_reason());
  auto image = std::make_shared<TextureImage>();
  image->name = name;
  TextureLevel level;
  level.width = w;
  level.height = h;
  level.rgba.resize(std::size_t(w) * std::size_t(h) * 4);
  // stb_image's first row is the picture's top; GL's row 0 is its bottom.
  const std::size_t row = std::size_t(w) * 4;
  for (std::size_t y = 0; y < std::size_t(h); ++y)
    std::memcpy(level.rgba.data() + y * row, pixels + (std::size_t(h) - 1 - y) * row, row);
  stbi_image_free(pixels);
  image->levels.push_back(std::move(level));
  buildMipmaps(*image);
  return image;
}

std::shared_ptr<const TextureImage> loadTextureImage(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::string bytes = readInputFile(path, name, {kMaxTextureFileBytes, "texture image", ErrorKind::Io});
  return decodeTextureImage(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), name);
}

}  // namespace glint
