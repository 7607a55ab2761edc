#include <glint/error.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <utility>

namespace glint {

static std::string joinWhat(const std::string& file, const std::string& where, const std::string& message) {
  std::string s;
  for (const std::string* part : {&file, &where}) {
    if (part->empty()) continue;
    s.append(*part);
    s.append(": ");
  }
  s.append(message);
  return s;
}

Error::Error(std::string file, std::string where, std::string message, ErrorKind kind)
    : std::runtime_error(joinWhat(file, where, message)),
      file_(std::move(file)),
      where_(std::move(where)),
      message_(std::move(message)),
      kind_(kind) {}

std::string Error::text() const { return joinWhat(file_, where_, message_); }

namespace {
std::mutex warningMutex;
WarningSink warningSink;
}  // namespace

void printWarning(const std::string& message) {
  const std::string line = "glint: warning: " + message;
  std::lock_guard<std::mutex> lock(warningMutex);
  if (warningSink) warningSink(line);
  else std::fprintf(stderr, "%s\n", line.c_str());
}

WarningSink setWarningSink(WarningSink sink) {
  std::lock_guard<std::mutex> lock(warningMutex);
  return std::exchange(warningSink, std::move(sink));
}

void checkFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "glint: internal error: %s:%d: check failed: %s\n", file, line, condition);
  std::abort();
}

}  // namespace glint
