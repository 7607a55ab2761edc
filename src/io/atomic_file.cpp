#include "io/atomic_file.h"

#include <glint/error.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <functional>
#include <mutex>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace glint {

namespace {

[[noreturn]] void ioFail(const std::filesystem::path& path, const std::string& what) {
  throw Error(path.string(), "", what, ErrorKind::Io);
}

// Temporary files being written, so that SIGINT, SIGTERM or SIGHUP arriving during a write
// removes them before the process dies (the one piece of process-wide state glint keeps: a signal
// handler can reach nothing else). Slots are claimed with an atomic flag; the handler only reads
// them and calls unlink, which is async-signal-safe.
constexpr int kSlots = 16;
char gTempNames[kSlots][PATH_MAX];
std::atomic<int> gTempUsed[kSlots];

extern "C" void removeTempFilesAndDie(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (gTempUsed[i].load() == 2) ::unlink(gTempNames[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void installSignalCleanup() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      // A handler the program installed itself stays; only the default (die) is wrapped.
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_DFL) {
        struct sigaction sa {};
        sa.sa_handler = removeTempFilesAndDie;
        sigemptyset(&sa.sa_mask);
        ::sigaction(sig, &sa, nullptr);
      }
    }
  });
}

// Registers a temporary file for removal on a signal while it exists.
class TempFile {
public:
  explicit TempFile(const std::string& name) {
    installSignalCleanup();
    if (name.size() >= PATH_MAX) return;
    for (int i = 0; i < kSlots; ++i) {
      int expected = 0;
      if (gTempUsed[i].compare_exchange_strong(expected, 1)) {
        std::memcpy(gTempNames[i], name.c_str(), name.size() + 1);
        gTempUsed[i].store(2);
        slot_ = i;
        return;
      }
    }
  }
  ~TempFile() {
    if (slot_ >= 0) gTempUsed[slot_].store(0);
  }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

private:
  int slot_ = -1;
};

void writeAll(int fd, const std::vector<unsigned char>& bytes, const std::filesystem::path& path,
              const std::function<void()>& cleanup) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int err = n < 0 ? errno : EIO;
      ::close(fd);
      cleanup();
      ioFail(path, std::string("write failed: ") + std::strerror(err));
    }
    done += std::size_t(n);
  }
}

// `path` with its symbolic links followed (at most 40, as the kernel does): the file to write.
std::filesystem::path followLinks(const std::filesystem::path& path) {
  std::filesystem::path p = path;
  for (int hops = 0; hops < 40; ++hops) {
    struct stat st {};
    if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode)) return p;
    std::error_code ec;
    std::filesystem::path target = std::filesystem::read_symlink(p, ec);
    if (ec) ioFail(path, "cannot follow the symbolic link: " + ec.message());
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  ioFail(path, "too many levels of symbolic links");
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& requested, const std::vector<unsigned char>& bytes,
                         const std::function<void()>& whileTemporary) {
  // A symbolic link is written through: its target is replaced, atomically, in its own directory.
  const std::filesystem::path path = followLinks(requested);
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISCHR(st.st_mode)) {
    // A character device (/dev/null, /dev/stdout, a terminal) is written through, like cp does:
    // it cannot be renamed over.
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) ioFail(requested, std::string("cannot write: ") + std::strerror(errno));
    writeAll(fd, bytes, requested, [] {});
    if (::close(fd) != 0) ioFail(requested, std::string("write failed: ") + std::strerror(errno));
    return;
  }
  if (exists && S_ISDIR(st.st_mode)) ioFail(requested, "is a directory");
  if (exists && !S_ISREG(st.st_mode))
    ioFail(requested, std::string(S_ISFIFO(st.st_mode) ? "is a FIFO" : "is a special file") +
                          ": glint writes regular files (and character devices)");

  std::filesystem::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  // ".NAME.tmp.XXXXXX" beside the target, or a shorter name when NAME is near NAME_MAX.
  const std::string base = path.filename().string();
  const std::string tmpName = base.size() + 12 <= 255 ? "." + base + ".tmp.XXXXXX" : ".glint.tmp.XXXXXX";
  std::string tmpl = (dir / tmpName).string();
  std::vector<char> name(tmpl.begin(), tmpl.end());
  name.push_back('\0');
  int fd = ::mkstemp(name.data());
  if (fd < 0) ioFail(requested, std::string("cannot create a temporary file in ") + dir.string() + ": " + std::strerror(errno));
  TempFile guard(name.data());
  writeAll(fd, bytes, requested, [&] { ::unlink(name.data()); });
  // A new file gets rw-r--r--; a replaced one keeps its permission bits.
  ::fchmod(fd, exists ? (st.st_mode & 07777) : 0644);
  // The descriptor is closed even when fsync fails.
  int err = ::fsync(fd) == 0 ? 0 : errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    ::unlink(name.data());
    ioFail(requested, std::string("write failed: ") + std::strerror(err));
  }
  if (whileTemporary) whileTemporary();
  if (std::rename(name.data(), path.c_str()) != 0) {
    int e = errno;
    ::unlink(name.data());
    ioFail(requested, std::string("cannot replace the file: ") + std::strerror(e));
  }
}

}  // namespace glint
