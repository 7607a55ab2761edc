// OpenEXR output: the film's linear values (rgb times exposure; no transfer function, no
// clamping) as R, G, B, A scanlines, ZIP compressed, encoded in memory and then written
// atomically like PNG. Strips of a tiled render are placed by their data window; they are read
// back here for mergeStrips.
#include <glint/error.h>
#include <glint/io.h>

#include "io/atomic_file.h"
#include "io/strip_file.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <half.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <exception>
#include <optional>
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

// An Imf::IStream over a file read into memory (by readInputFile: regular files within a limit).
class MemoryIStream : public Imf::IStream {
public:
  MemoryIStream(const std::string& bytes, const std::string& name) : Imf::IStream(name.c_str()), bytes_(bytes) {}
  bool read(char c[], int n) override {
    if (n < 0 || std::uint64_t(n) > bytes_.size() - pos_) throw Iex::InputExc("unexpected end of file");
    std::memcpy(c, bytes_.data() + pos_, std::size_t(n));
    pos_ += std::uint64_t(n);
    return pos_ < bytes_.size();
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override { pos_ = std::min<uint64_t>(pos, bytes_.size()); }

private:
  const std::string& bytes_;
  uint64_t pos_ = 0;
};

constexpr const char* kStripAttribute = "glint:strip";
const char* const kChannelNames[4] = {"R", "G", "B", "A"};

Imf::PixelType exrType(ExrPixels pixels) { return pixels == ExrPixels::Float ? Imf::FLOAT : Imf::HALF; }
std::size_t valueBytes(ExrPixels pixels) { return pixels == ExrPixels::Float ? sizeof(float) : sizeof(Imath::half); }

// Interleaved RGBA values of `pixels`' type for the header's data window (row 0 its top), as
// OpenEXR channels R, G, B, A, ZIP compressed, into `out`.
void encodeExr(MemoryOStream& out, Imf::Header header, const void* rgba, ExrPixels pixels) {
  header.compression() = Imf::ZIP_COMPRESSION;
  const Imath::Box2i window = header.dataWindow();
  const std::size_t xStride = 4 * valueBytes(pixels), yStride = std::size_t(window.max.x - window.min.x + 1) * xStride;
  Imf::FrameBuffer frame;
  for (int k = 0; k < 4; ++k) {
    header.channels().insert(kChannelNames[k], Imf::Channel(exrType(pixels)));
    // Slice takes a mutable base; OutputFile only reads through it.
    char* base = const_cast<char*>(static_cast<const char*>(rgba)) + std::size_t(k) * valueBytes(pixels);
    frame.insert(kChannelNames[k], Imf::Slice::Make(exrType(pixels), base, window, xStride, yStride));
  }
  Imf::OutputFile file(out, header);
  file.setFrameBuffer(frame);
  file.writePixels(window.max.y - window.min.y + 1);
}

// The film's values times the exposure (alpha as it is) in image.exr's type, encoded with `header`.
// Half keeps NaN and saturates beyond 65504 to +-inf (Imath's float-to-half rounding).
std::vector<unsigned char> encodeFilm(const std::filesystem::path& path, const Imf::Header& header, const Film& film,
                                      const ImageSettings& image) {
  GLINT_CHECK(film.width > 0 && film.height > 0);
  GLINT_CHECK(film.rgba.size() == std::size_t(film.width) * std::size_t(film.height) * 4);
  const float exposure = image.exposure;
  auto exposed = [&](std::size_t i) { return i % 4 == 3 ? film.rgba[i] : exposure * film.rgba[i]; };
  MemoryOStream out;
  try {
    if (image.exr == ExrPixels::Float) {
      std::vector<float> rgba(film.rgba.size());
      for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = exposed(i);
      encodeExr(out, header, rgba.data(), ExrPixels::Float);
    } else {
      std::vector<Imath::half> rgba(film.rgba.size());
      for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = Imath::half(exposed(i));
      encodeExr(out, header, rgba.data(), ExrPixels::Half);
    }
  } catch (const std::exception& e) {
    throw Error(path.string(), "", std::string("EXR encoding failed: ") + e.what(), ErrorKind::Io);
  }
  return std::move(out.bytes);
}

[[noreturn]] void readFail(const std::filesystem::path& path, const std::exception& e) {
  throw Error(path.string(), "", std::string("cannot read the OpenEXR file: ") + e.what(), ErrorKind::Io);
}

}  // namespace

void writeExr(const std::filesystem::path& path, const Film& film, const ImageSettings& image) {
  writeFileAtomically(path, encodeFilm(path, Imf::Header(film.width, film.height), film, image));
}

void writeExrStrip(const std::filesystem::path& path, const Film& strip, const ImageSettings& image,
                   const StripPlacement& placement) {
  GLINT_CHECK(strip.width == placement.width && placement.y >= 0 && placement.y + strip.height <= placement.height);
  // OpenEXR's own placement: the strip's rows as the data window inside the whole display window.
  const Imath::Box2i display({0, 0}, {placement.width - 1, placement.height - 1});
  const Imath::Box2i data({0, placement.y}, {placement.width - 1, placement.y + strip.height - 1});
  Imf::Header header(display, data);
  header.insert(kStripAttribute, Imf::StringAttribute(stripText(placement)));
  writeFileAtomically(path, encodeFilm(path, header, strip, image));
}

void writeExrPixels(const std::filesystem::path& path, const std::vector<unsigned char>& rgba, int width, int height,
                    ExrPixels pixels) {
  GLINT_CHECK(width > 0 && height > 0);
  GLINT_CHECK(rgba.size() == std::size_t(width) * std::size_t(height) * 4 * valueBytes(pixels));
  MemoryOStream out;
  try {
    encodeExr(out, Imf::Header(width, height), rgba.data(), pixels);
  } catch (const std::exception& e) {
    throw Error(path.string(), "", std::string("EXR encoding failed: ") + e.what(), ErrorKind::Io);
  }
  writeFileAtomically(path, out.bytes);
}

ExrStripHeader readExrStripHeader(const std::string& bytes, const std::filesystem::path& path) {
  ExrStripHeader h;
  try {
    MemoryIStream in(bytes, path.string());
    Imf::InputFile file(in);
    const Imf::Header& header = file.header();
    const Imath::Box2i data = header.dataWindow(), display = header.displayWindow();
    h.dataMinX = data.min.x, h.dataMinY = data.min.y, h.dataMaxX = data.max.x, h.dataMaxY = data.max.y;
    h.displayMinX = display.min.x, h.displayMinY = display.min.y;
    h.displayMaxX = display.max.x, h.displayMaxY = display.max.y;
    if (const auto* text = header.findTypedAttribute<Imf::StringAttribute>(kStripAttribute)) h.stripText = text->value();
    std::string names;
    std::optional<Imf::PixelType> type;
    bool oneType = true;
    for (auto c = header.channels().begin(); c != header.channels().end(); ++c) {
      names += std::string(names.empty() ? "" : ", ") + c.name();
      if (type && *type != c.channel().type) oneType = false;
      if (c.channel().xSampling != 1 || c.channel().ySampling != 1) oneType = false;
      type = c.channel().type;
    }
    // ChannelList is sorted by name: glint's R, G, B, A come as A, B, G, R.
    if (names != "A, B, G, R" || !oneType || (*type != Imf::HALF && *type != Imf::FLOAT))
      h.channelProblem = "its channels (" + names + ") are not R, G, B, A of one type, half or float, as glint writes them";
    else
      h.pixels = *type == Imf::FLOAT ? ExrPixels::Float : ExrPixels::Half;
  } catch (const std::exception& e) {
    readFail(path, e);
  }
  return h;
}

void decodeExrInto(const std::string& bytes, const std::filesystem::path& path, ExrPixels pixels, int width,
                   std::vector<unsigned char>& rgba) {
  const std::size_t xStride = 4 * valueBytes(pixels), yStride = std::size_t(width) * xStride;
  try {
    MemoryIStream in(bytes, path.string());
    Imf::InputFile file(in);
    const Imath::Box2i data = file.header().dataWindow();
    GLINT_CHECK(data.min.x == 0 && data.max.x == width - 1 && data.min.y >= 0 &&
                std::size_t(data.max.y + 1) * yStride <= rgba.size());
    // Row y of the data window is row y of the whole image: the buffer's origin is the display's.
    char* origin = reinterpret_cast<char*>(rgba.data());
    Imf::FrameBuffer frame;
    for (int k = 0; k < 4; ++k)
      frame.insert(kChannelNames[k],
                   Imf::Slice(exrType(pixels), origin + std::size_t(k) * valueBytes(pixels), xStride, yStride));
    file.setFrameBuffer(frame);
    file.readPixels(data.min.y, data.max.y);
  } catch (const std::exception& e) {
    readFail(path, e);
  }
}

bool isExrPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".exr";
}



}  // namespace glint
