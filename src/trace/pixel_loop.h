// The tracers' frame loop: tiles of pixels over worker threads, each pixel computed alone (from
// its own seed), so the film does not depend on the thread count or the order of tiles.
#pragma once
#include <glint/film.h>
#include <glint/renderer.h>

#include <functional>

namespace glint::trace {

// Fills rows [y0, y1) of the view into `film` (resized to width x (y1 - y0)): pixel(x, y, rgba)
// writes the 4 floats of image pixel (x, y); `thread` (0..threads-1) indexes per-thread scratch. Calls options.progress with the fraction of tiles done.
void renderTiles(Film& film, int width, int y0, int y1, const RenderOptions& options,
                 const std::function<void(int x, int y, int thread, float* rgba)>& pixel);

// The same, a span of up to 8 neighbouring pixels of a row at a time (for packets of rays): span(x,
// y, count, thread, rgba) writes pixels x .. x + count - 1 of row y, 4 floats each. Spans start at
// multiples of 8 whatever rows are rendered, so pixels are grouped the same way every time.
void renderSpans(Film& film, int width, int y0, int y1, const RenderOptions& options,
                 const std::function<void(int x, int y, int count, int thread, float* rgba)>& span);

}  // namespace glint::trace
