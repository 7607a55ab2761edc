#include "trace/pixel_loop.h"

#include "core/parallel.h"

#include <algorithm>
#include <atomic>

namespace glint::trace {

void renderSpans(Film& film, int width, int y0, int y1, const RenderOptions& options,
                 const std::function<void(int x, int y, int count, int thread, float* rgba)>& span) {
  constexpr int kTile = 16, kSpan = 8;
  static_assert(kTile % kSpan == 0);
  const int rows = y1 - y0;
  if (film.width != width || film.height != rows) film = Film(width, rows);
  const int tilesX = (width + kTile - 1) / kTile, tilesY = (rows + kTile - 1) / kTile;
  std::atomic<int> done{0};
  const int total = tilesX * tilesY;
  parallelFor(total, resolveThreadCount(options.threads), [&](int tile, int thread) {
    const int tx = (tile % tilesX) * kTile, ty = (tile / tilesX) * kTile;
    for (int y = ty; y < std::min(ty + kTile, rows); ++y)
      for (int x = tx; x < std::min(tx + kTile, width); x += kSpan)
        span(x, y0 + y, std::min(kSpan, width - x), thread, film.pixel(x, y));
    const int n = done.fetch_add(1) + 1;
    if (options.progress) options.progress(double(n) / double(total));
  });
}

void renderTiles(Film& film, int width, int y0, int y1, const RenderOptions& options,
                 const std::function<void(int x, int y, int thread, float* rgba)>& pixel) {
  // The spans' tiles and order, one pixel at a time.
  renderSpans(film, width, y0, y1, options, [&pixel](int x, int y, int count, int thread, float* rgba) {
    for (int i = 0; i < count; ++i) pixel(x + i, y, thread, rgba + 4 * i);
  });
}

}  // namespace glint::trace
