#include "io/atomic_file.h"

#include <glint/error.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace glint {

namespace {

[[noreturn]] void ioFail(const std::filesystem::path& path, const std::string& what) {
  throw Error(path.string(), "", what, ErrorKind::Io);
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::string tmpl = (dir / ("." + path.filename().string() + ".tmp.XXXXXX")).string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  int fd = ::mkstemp(name.data());
  if (fd < 0) ioFail(path, std::string("cannot create a temporary file in ") + dir.string() + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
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
  // The descriptor is closed even when fsync fails.
  int err = ::fsync(fd) == 0 ? 0 : errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(name.data());
    ioFail(path, std::string("write failed: ") + std::strerror(err));
  }
  if (std::rename(name.data(), path.c_str()) != 0) {
    int err = errno;
    ::unlink(name.data());
    ioFail(path, std::string("cannot replace the file: ") + std::strerror(err));
  }
}

}  // namespace glint
