// Strip files read back, for mergeStrips (strip.cpp): what each format's own fields and glint's
// "glint:strip" text say, and the pixels, decoded into the whole image's rows.
#pragma once
#include <glint/image.h>
#include <glint/scene.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glint {

// What a PNG's chunks say about where it goes (png.cpp).
struct PngStripHeader {
  int width = 0, height = 0;              // IHDR
  std::optional<std::string> stripText;   // the tEXt chunk "glint:strip"
  bool hasOffset = false;                 // an oFFs chunk
  long long offsetX = 0, offsetY = 0;
  int offsetUnit = 0;                     // 0 pixels, 1 micrometres
};
// Reads the chunks of a PNG file's bytes (no pixels decoded). Throws glint::Error (Io) naming
// `path` when it is not a PNG, a chunk runs past the end, or a chunk glint reads has a bad CRC.
PngStripHeader readPngStripHeader(const std::string& bytes, const std::filesystem::path& path);
// The PNG's pixels as 8-bit RGBA, as readPng decodes them.
Image decodePng(const std::string& bytes, const std::filesystem::path& path);
// The bytes writePng writes.
std::vector<unsigned char> encodePng(const Image& image, const std::filesystem::path& path);

// What an OpenEXR's header says about where it goes (exr.cpp). Windows are inclusive, as in
// OpenEXR.
struct ExrStripHeader {
  int dataMinX = 0, dataMinY = 0, dataMaxX = -1, dataMaxY = -1;
  int displayMinX = 0, displayMinY = 0, displayMaxX = -1, displayMaxY = -1;
  std::optional<std::string> stripText;  // the string attribute "glint:strip"
  // Channels R, G, B, A all of one type, as glint writes them (else empty: see channelProblem).
  std::optional<ExrPixels> pixels;
  std::string channelProblem;
};
ExrStripHeader readExrStripHeader(const std::string& bytes, const std::filesystem::path& path);
// Decodes the file's data window into `rgba`: interleaved R, G, B, A of `pixels`' type (2 or 4
// bytes each), `width` pixels a row, row 0 the display window's top. The header must have been
// read (and checked) first.
void decodeExrInto(const std::string& bytes, const std::filesystem::path& path, ExrPixels pixels, int width,
                   std::vector<unsigned char>& rgba);
// Writes a whole image of such values as writeExr writes a film of that pixel type.
void writeExrPixels(const std::filesystem::path& path, const std::vector<unsigned char>& rgba, int width, int height,
                    ExrPixels pixels);

}  // namespace glint
