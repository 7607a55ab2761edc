// OpenEXR output: the film's linear values (rgb times exposure; no transfer function, no
// clamping) as R, G, B, A scanlines, ZIP compressed, encoded in memory and then written
// atomically like PNG.
#include <glint/error.h>
#include <glint/io.h>

#include "io/atomic_file.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfOutputFile.h>
#include <half.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <exception>
#include <string>

namespace glint {

namespace {

// An Imf::OStream into memory. OpenEXR seeks back to fill in the line offset table, so writes may
// overwrite earlier bytes.
class MemoryOStream : public Imf::OStream {
public:
  MemoryOStream() : Imf::OStream("memory") {}
  void write(const char c[], int n) override {
    const std::size_t end = std::size_t(pos_) + std::size_t(n);
    if (end > bytes.size()) bytes.resize(end);
    std::memcpy(bytes.data() + pos_, c, std::size_t(n));
    pos_ = end;
  }
  uint64_t tellp() override { return pos_; }
  void seekp(uint64_t pos) override { pos_ = pos; }

  std::vector<unsigned char> bytes;

private:
  uint64_t pos_ = 0;
};

// Interleaved RGBA of type T as OpenEXR channels R, G, B, A of `type`, into `out`.
template <class T>
void encodeExr(MemoryOStream& out, const std::vector<T>& rgba, int width, int height, Imf::PixelType type) {
  Imf::Header header(width, height);
  header.compression() = Imf::ZIP_COMPRESSION;
  static const char* const kNames[4] = {"R", "G", "B", "A"};
  Imf::FrameBuffer frame;
  const std::size_t xStride = 4 * sizeof(T), yStride = std::size_t(width) * xStride;
  for (int k = 0; k < 4; ++k) {
    header.channels().insert(kNames[k], Imf::Channel(type));
    // Slice takes a mutable base; OutputFile only reads through it.
    char* base = reinterpret_cast<char*>(const_cast<T*>(rgba.data() + k));
    frame.insert(kNames[k], Imf::Slice(type, base, xStride, yStride));
  }
  Imf::OutputFile file(out, header);
  file.setFrameBuffer(frame);
  file.writePixels(height);
}

}  // namespace

void writeExr(const std::filesystem::path& path, const Film& film, const ImageSettings& image) {
  GLINT_CHECK(film.width > 0 && film.height > 0);
  GLINT_CHECK(film.rgba.size() == std::size_t(film.width) * std::size_t(film.height) * 4);
  const float exposure = image.exposure;
  auto exposed = [&](std::size_t i) { return i % 4 == 3 ? film.rgba[i] : exposure * film.rgba[i]; };
  MemoryOStream out;
  try {
    if (image.exr == ExrPixels::Float) {
      std::vector<float> rgba(film.rgba.size());
      for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = exposed(i);
      encodeExr(out, rgba, film.width, film.height, Imf::FLOAT);
    } else {
      // Half keeps NaN and saturates beyond 65504 to +-inf (Imath's float-to-half rounding).
      std::vector<Imath::half> rgba(film.rgba.size());
      for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = Imath::half(exposed(i));
      encodeExr(out, rgba, film.width, film.height, Imf::HALF);
    }
  } catch (const std::exception& e) {
    throw Error(path.string(), "", std::string("EXR encoding failed: ") + e.what(), ErrorKind::Io);
  }
  writeFileAtomically(path, out.bytes);
}

bool isExrPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".exr";
}

void writeImage(const std::filesystem::path& path, const Film& film, const ImageSettings& image) {
  if (isExrPath(path))
    writeExr(path, film, image);
  else
    writePng(path, encode(film, encoderFor(image)));
}

}  // namespace glint
