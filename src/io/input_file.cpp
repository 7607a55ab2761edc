#include "io/input_file.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace glint {

namespace {

const char* kindOf(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

std::string problemOf(const struct stat& st, const char* what) {
  if (S_ISDIR(st.st_mode)) return std::string("is a directory, not a ") + what;
  if (!S_ISREG(st.st_mode)) return std::string("is ") + kindOf(st.st_mode) + ", not a regular file";
  return "";
}

std::string tooLarge(std::uintmax_t size, std::uintmax_t max) {
  return "the file is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(max);
}

}  // namespace

std::string inputFileProblem(const std::filesystem::path& path, const char* what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno == ENOENT || errno == ENOTDIR ? "no such file" : std::string("cannot be read: ") + std::strerror(errno);
  return problemOf(st, what);
}

std::string readInputFile(const std::filesystem::path& path, const std::string& name, const InputFileRules& rules) {
  if (std::string p = inputFileProblem(path, rules.what); !p.empty())
    throw Error(name, "", p, p.rfind("cannot be read", 0) == 0 ? ErrorKind::Io : rules.kind);
  // O_NONBLOCK: a FIFO put in the file's place since the check must not hang the open.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw Error(name, "", std::string("cannot be read: ") + std::strerror(errno), ErrorKind::Io);
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw Error(name, "", std::string("cannot be read: ") + std::strerror(errno), ErrorKind::Io);
  if (std::string p = problemOf(st, rules.what); !p.empty()) throw Error(name, "", p, rules.kind);
  if (std::uintmax_t(st.st_size) > rules.maxBytes) throw Error(name, "", tooLarge(std::uintmax_t(st.st_size), rules.maxBytes), rules.kind);
  std::string data;
  data.reserve(std::size_t(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw Error(name, "", std::string("read failed: ") + std::strerror(errno), ErrorKind::Io);
    if (n == 0) break;
    if (data.size() + std::size_t(n) > rules.maxBytes)  // it grew while we read it
      throw Error(name, "", "the file is more than the limit of " + std::to_string(rules.maxBytes) + " bytes", rules.kind);
    data.append(buf, std::size_t(n));
  }
  return data;
}

}  // namespace glint
