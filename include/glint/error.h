// User-facing errors: bad input carries where it came from (file, JSON path or line).
#pragma once
#include <functional>
#include <stdexcept>
#include <string>

namespace glint {

// What kind of failure, for the CLI's exit code: 2 for usage and scene errors, 1 for I/O and render.
enum class ErrorKind { Scene, Io };

class Error : public std::runtime_error {
public:
  // file: the file the problem is in (may be empty); where: JSON path "/lights/0/spot_cutoff" or
  // "line 12" (may be empty); message: what is wrong, in one line.
  Error(std::string file, std::string where, std::string message, ErrorKind kind = ErrorKind::Scene);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }
  ErrorKind kind() const { return kind_; }
  // "file: where: message", whole: what() stops at a NUL byte that a key or name may hold.
  std::string text() const;

private:
  std::string file_, where_, message_;
  ErrorKind kind_;
};

// Warnings: "glint: warning: MESSAGE" as a line of its own on stderr, or handed to the sink a
// command installed (its progress line prints them above itself, so neither garbles the other).
// Thread-safe.
void printWarning(const std::string& message);
// The sink receives the whole line, "glint: warning: MESSAGE"; an empty sink restores stderr.
// Returns the sink it replaces.
using WarningSink = std::function<void(const std::string& line)>;
WarningSink setWarningSink(WarningSink sink);

// Invariants inside glint (not user errors): abort with a message naming the failed condition.
[[noreturn]] void checkFailed(const char* condition, const char* file, int line);
#define GLINT_CHECK(cond) ((cond) ? (void)0 : ::glint::checkFailed(#cond, __FILE__, __LINE__))

}  // namespace glint
