// PNG via stb_image_write / stb_image, written atomically: a temporary file in the same directory,
// flushed, then renamed over the target, so a failure never leaves a partial or clobbered file.
#include <glint/error.h>
#include <glint/io.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-parameter"
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#include <stb_image_write.h>
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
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

}  // namespace

void writePng(const std::filesystem::path& path, const Image& image) {
  GLINT_CHECK(image.width > 0 && image.height > 0);
  std::vector<unsigned char> png;
  stbi_write_png_compression_level = 6;
  if (!stbi_write_png_to_func(appendBytes, &png, image.width, image.height, 4, image.rgba.data(), image.width * 4))
    ioFail(path, "PNG encoding failed");

  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::string tmpl = (dir / ("." + path.filename().string() + ".tmp.XXXXXX")).string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  int fd = ::mkstemp(name.data());
  if (fd < 0) ioFail(path, std::string("cannot create a temporary file in ") + dir.string() + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < png.size()) {
    ssize_t n = ::write(fd, png.data() + done, png.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int err = errno;
      ::close(fd);
      ::unlink(name.data());
      ioFail(path, std::string("write failed: ") + std::strerror(err));
    }
    done += std::size_t(n);
  }
  ::fchmod(fd, 0644);
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    int err = errno;
    ::unlink(name.data());
    ioFail(path, std::string("write failed: ") + std::strerror(err));
  }
  if (std::rename(name.data(), path.c_str()) != 0) {
    int err = errno;
    ::unlink(name.data());
    ioFail(path, std::string("cannot replace the file: ") + std::strerror(err));
  }
}

Image readPng(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) ioFail(path, "no such file");
  FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) ioFail(path, std::string("cannot be read: ") + std::strerror(errno));
  std::vector<unsigned char> bytes;
  unsigned char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
  std::fclose(f);
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(bytes.data(), int(bytes.size()), &w, &h, &comp)) ioFail(path, "not a PNG image");
  if (w <= 0 || h <= 0 || w > 65536 || h > 65536 || std::uint64_t(w) * std::uint64_t(h) > (1ull << 30))
    ioFail(path, "image size " + std::to_string(w) + "x" + std::to_string(h) + " is too large");
  unsigned char* data = stbi_load_from_memory(bytes.data(), int(bytes.size()), &w, &h, &comp, 4);
  if (!data) ioFail(path, std::string("cannot decode PNG: ") + stbi_failure_reason());
  Image img(w, h);
  std::memcpy(img.rgba.data(), data, img.rgba.size());
  stbi_image_free(data);
  return img;
}

}  // namespace glint
