// `glint merge`: strip files of a tiled render checked against each other and assembled into the
// whole image. Every check runs before any pixel is decoded, and nothing is written unless the
// strips make exactly one image.
#include <glint/error.h>
#include <glint/io.h>

#include "io/input_file.h"
#include "io/strip_file.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace glint {

namespace {

namespace fs = std::filesystem;

// Strip files as large as the largest PNG readPng takes, or a float OpenEXR of a 16384 x 16384
// image with room for incompressible data.
constexpr std::uintmax_t kMaxStripBytes = std::uintmax_t(5) << 30;
// The largest image a scene can ask for (json_scene.cpp): the whole image is allocated before the
// strips are decoded, so a strip naming a larger one is refused first.
constexpr int kMaxImageSide = 16384;

enum class Format { Png, Exr };

const char* formatName(Format f) { return f == Format::Png ? "PNG" : "OpenEXR"; }

// A strip file, read and checked, not yet decoded.
struct Part {
  fs::path path;
  std::string bytes;
  Format format = Format::Png;
  StripPlacement placement;
  int rows = 0;                            // the pixel rows it holds
  ExrPixels pixels = ExrPixels::Half;      // OpenEXR only
  std::size_t order = 0;                   // its place among the arguments
};

[[noreturn]] void mergeFail(const fs::path& path, const std::string& message) {
  throw Error(path.string(), "", message, ErrorKind::Scene);
}

std::string rowRange(int y0, int rows) { return std::to_string(y0) + ".." + std::to_string(y0 + rows - 1); }

// "index=2 count=4 y=128 width=512 height=512", exactly as stripText writes it.
std::optional<StripPlacement> parseStripText(const std::string& text) {
  StripPlacement p;
  const struct {
    const char* key;
    int* value;
  } fields[] = {{"index", &p.index}, {"count", &p.count}, {"y", &p.y}, {"width", &p.width}, {"height", &p.height}};
  std::size_t at = 0;
  for (const auto& f : fields) {
    const std::string key = std::string(at == 0 ? "" : " ") + f.key + "=";
    if (text.compare(at, key.size(), key) != 0) return std::nullopt;
    at += key.size();
    const char* begin = text.data() + at;
    const char* end = text.data() + text.size();
    if (begin == end || *begin < '0' || *begin > '9') return std::nullopt;  // digits only: no sign
    const auto [next, ec] = std::from_chars(begin, end, *f.value);
    if (ec != std::errc()) return std::nullopt;
    at += std::size_t(next - begin);
  }
  if (at != text.size()) return std::nullopt;
  const auto side = [](int v) { return v >= 1 && v <= kMaxImageSide; };
  if (!side(p.width) || !side(p.height) || p.count < 1 || p.index < 1 || p.index > p.count || p.count > p.height ||
      p.y >= p.height)
    return std::nullopt;
  return p;
}

StripPlacement placementOf(const fs::path& path, const std::optional<std::string>& text, const char* where) {
  if (!text) mergeFail(path, std::string("not a strip of glint render --tile: it has no ") + where + " \"glint:strip\"");
  const std::optional<StripPlacement> p = parseStripText(*text);
  if (!p)
    mergeFail(path, "its glint:strip \"" + *text + "\" is not \"index=I count=N y=Y width=W height=H\" of a strip");
  return *p;
}

Part readPart(const fs::path& path, std::size_t order) {
  Part part;
  part.path = path;
  part.order = order;
  part.bytes = readInputFile(path, path.string(), {kMaxStripBytes, "strip image", ErrorKind::Io});
  const auto startsWith = [&](const char* magic, std::size_t n) {
    return part.bytes.size() >= n && std::memcmp(part.bytes.data(), magic, n) == 0;
  };
  if (startsWith("\x89PNG\r\n\x1a\n", 8)) {
    part.format = Format::Png;
    const PngStripHeader h = readPngStripHeader(part.bytes, path);
    part.placement = placementOf(path, h.stripText, "tEXt chunk");
    part.rows = h.height;
    if (h.width != part.placement.width)
      mergeFail(path, "it is " + std::to_string(h.width) + " pixels wide, but its glint:strip says width=" +
                          std::to_string(part.placement.width));
    if (!h.hasOffset) mergeFail(path, "not a strip of glint render --tile: it has no oFFs chunk");
    if (h.offsetUnit != 0 || h.offsetX != 0 || h.offsetY != part.placement.y)
      mergeFail(path, "its oFFs chunk (" + std::to_string(h.offsetX) + ", " + std::to_string(h.offsetY) +
                          (h.offsetUnit == 0 ? " pixels" : " micrometres") + ") is not (0, " +
                          std::to_string(part.placement.y) + " pixels) as its glint:strip says");
  } else if (startsWith("\x76\x2f\x31\x01", 4)) {
    part.format = Format::Exr;
    const ExrStripHeader h = readExrStripHeader(part.bytes, path);
    part.placement = placementOf(path, h.stripText, "attribute");
    const StripPlacement& p = part.placement;
    if (!h.pixels) mergeFail(path, h.channelProblem);
    part.pixels = *h.pixels;
    if (h.displayMinX != 0 || h.displayMinY != 0 || h.displayMaxX != p.width - 1 || h.displayMaxY != p.height - 1)
      mergeFail(path, "its display window is not the whole " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                          " image its glint:strip names");
    if (h.dataMinX != 0 || h.dataMaxX != p.width - 1 || h.dataMinY != p.y || h.dataMaxY < h.dataMinY)
      mergeFail(path, "its data window does not start at row " + std::to_string(p.y) +
                          " across the whole width, as its glint:strip says");
    part.rows = h.dataMaxY - h.dataMinY + 1;
  } else {
    throw Error(path.string(), "", "not a PNG or OpenEXR image", ErrorKind::Io);
  }
  if (part.rows > part.placement.height - part.placement.y)
    mergeFail(path, "its rows " + rowRange(part.placement.y, part.rows) + " run past the image's " +
                        std::to_string(part.placement.height) + " rows");
  return part;
}

std::string sizeText(const StripPlacement& p) { return std::to_string(p.width) + "x" + std::to_string(p.height); }

}  // namespace

std::string stripText(const StripPlacement& p) {
  std::ostringstream s;
  s << "index=" << p.index << " count=" << p.count << " y=" << p.y << " width=" << p.width << " height=" << p.height;
  return s.str();
}

void mergeStrips(const fs::path& out, const std::vector<fs::path>& paths) {
  GLINT_CHECK(!paths.empty());
  std::vector<Part> parts;
  parts.reserve(paths.size());
  for (std::size_t i = 0; i < paths.size(); ++i) parts.push_back(readPart(paths[i], i));

  // One format, one image size, one OpenEXR pixel type, and an output named for the format.
  const Part& first = parts.front();
  for (const Part& p : parts) {
    if (p.format != first.format)
      mergeFail(p.path, std::string(p.format == Format::Png ? "a PNG" : "an OpenEXR") + " strip, but " +
                            first.path.string() + " is " + (first.format == Format::Png ? "a PNG" : "an OpenEXR") +
                            ": merge strips of one format");
    if (p.placement.width != first.placement.width || p.placement.height != first.placement.height)
      mergeFail(p.path, "a strip of a " + sizeText(p.placement) + " image, but " + first.path.string() + " is of " +
                            sizeText(first.placement));
    if (p.format == Format::Exr && p.pixels != first.pixels)
      mergeFail(p.path, std::string(p.pixels == ExrPixels::Float ? "float" : "half") + " pixels, but " +
                            first.path.string() + " has " + (first.pixels == ExrPixels::Float ? "float" : "half"));
  }
  if (isExrPath(out) != (first.format == Format::Exr))
    mergeFail(out, std::string("the strips are ") + formatName(first.format) + ", so the output must be named ." +
                       (first.format == Format::Exr ? "exr" : "png"));

  // Every row in exactly one strip: in row order, each strip starts where the last one ended.
  std::vector<const Part*> byRow;
  for (const Part& p : parts) byRow.push_back(&p);
  std::sort(byRow.begin(), byRow.end(), [](const Part* a, const Part* b) {
    return a->placement.y != b->placement.y ? a->placement.y < b->placement.y : a->order < b->order;
  });
  const int width = first.placement.width, height = first.placement.height;
  int next = 0;  // the first row no strip so far holds
  const Part* previous = nullptr;
  for (const Part* p : byRow) {
    if (p->placement.y > next)
      throw Error("", "", "merge: rows " + rowRange(next, p->placement.y - next) + " of the " + sizeText(first.placement) +
                              " image are missing (no strip given holds them)");
    std::error_code ec;
    if (previous && fs::equivalent(previous->path, p->path, ec)) mergeFail(p->path, "given more than once");
    if (p->placement.y < next)
      mergeFail(p->path, "rows " + rowRange(p->placement.y, p->rows) + " overlap " + previous->path.string() +
                             "'s rows " + rowRange(previous->placement.y, previous->rows));
    next = p->placement.y + p->rows;
    previous = p;
  }
  if (next < height)
    throw Error("", "", "merge: rows " + rowRange(next, height - next) + " of the " + sizeText(first.placement) +
                            " image are missing (no strip given holds them)");

  // Decode each strip straight into its rows, then encode the whole as a whole render would.
  if (first.format == Format::Png) {
    Image whole(width, height);
    for (Part& p : parts) {
      const Image strip = decodePng(p.bytes, p.path);
      GLINT_CHECK(strip.width == width && strip.height == p.rows);
      std::copy(strip.rgba.begin(), strip.rgba.end(), whole.pixel(0, p.placement.y));
      std::string().swap(p.bytes);
    }
    writePng(out, whole);
  } else {
    const std::size_t valueBytes = first.pixels == ExrPixels::Float ? 4 : 2;
    std::vector<unsigned char> whole(std::size_t(width) * std::size_t(height) * 4 * valueBytes);
    for (Part& p : parts) {
      decodeExrInto(p.bytes, p.path, first.pixels, width, whole);
      std::string().swap(p.bytes);
    }
    writeExrPixels(out, whole, width, height, first.pixels);
  }
}

}  // namespace glint
