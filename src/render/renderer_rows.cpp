// The Renderer interface's defaults for rendering some rows of a frame, and the strips of
// `glint render --tile`. Built into glint_lib, not glint_render: every backend's class (the
// rasterizer's in glint_lib among them) needs these definitions, and no backend may depend on the
// registry.
#include <glint/renderer.h>

#include <glint/error.h>

#include <cstdint>
#include <string>

namespace glint {

namespace {

// Keeps rows [y0, y1) of a width x height buffer of RGBA values, in place (no
// second frame in memory).
template <class Buffer>
void cropRows(Buffer& values, int width, int height, int y0, int y1) {
  GLINT_CHECK(0 <= y0 && y0 < y1 && y1 <= height);
  const std::size_t row = values.size() / std::size_t(height);
  GLINT_CHECK(row == std::size_t(width) * 4);
  values.erase(values.begin() + std::ptrdiff_t(std::size_t(y1) * row), values.end());
  values.erase(values.begin(), values.begin() + std::ptrdiff_t(std::size_t(y0) * row));
}

}  // namespace

void Renderer::renderRows(Film& film, int y0, int y1) {
  render(film);
  cropRows(film.rgba, film.width, film.height, y0, y1);
  film.height = y1 - y0;
}

void Renderer::renderRows(Image& image, int y0, int y1) {
  render(image);
  cropRows(image.rgba, image.width, image.height, y0, y1);
  image.height = y1 - y0;
}

std::pair<int, int> stripRows(int height, int index, int count) {
  const std::string tile = "--tile " + std::to_string(index) + "/" + std::to_string(count) + ": ";
  if (count < 1) throw Error("", "", tile + "N (the number of strips) must be at least 1");
  if (index < 1 || index > count)
    throw Error("", "", tile + "I (the strip) must be 1.." + std::to_string(count));
  if (count > height)
    throw Error("", "", tile + "N is more than the image's " + std::to_string(height) +
                            " rows (at most one strip per row)");
  // 64-bit products: index * height overflows int for large counts of tall images.
  const auto row = [&](std::int64_t i) { return int(i * std::int64_t(height) / std::int64_t(count)); };
  return {row(index - 1), row(index)};
}

}  // namespace glint
