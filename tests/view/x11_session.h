// What the viewer tests need around a real window: an Xvfb server of their own, keyboard and
// mouse input through the XTEST extension (the server delivers it as it would a real device's),
// reading a window's pixels back, and the `glint view` process with its output lines.
#pragma once
#include <glint/image.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace glint::viewtest {

using namespace std::chrono_literals;

// Xvfb on a display number it picks itself (-displayfd), killed on destruction. Throws
// std::runtime_error when Xvfb is missing or does not start.
class Xvfb {
public:
  // `extra`: more server arguments, e.g. {"-extension", "GLX"} for a server without GLX.
  Xvfb(int width, int height, const std::filesystem::path& log, const std::vector<std::string>& extra = {});
  ~Xvfb();
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  const std::string& display() const { return display_; }  // ":N"

private:
  int pid_ = -1;
  std::string display_;
};

// A client connection that finds windows, reads their pixels and sends input with XTEST.
class XClient {
public:
  explicit XClient(const std::string& display);
  ~XClient();
  XClient(const XClient&) = delete;
  XClient& operator=(const XClient&) = delete;

  struct Window {
    unsigned long id = 0;
    int x = 0, y = 0, width = 0, height = 0;  // root coordinates
    std::string name;
  };
  // The first top-level window whose name starts with `prefix`, waiting up to `timeout`.
  Window findWindow(const std::string& prefix, std::chrono::milliseconds timeout);
  std::string windowName(unsigned long id);

  // The window's pixels (alpha 255), top row first.
  Image capture(const Window& w);

  void key(const char* keysym);  // press and release, e.g. "1", "p", "Right", "Escape"
  void chord(const char* modifier, const char* keysym);  // e.g. "Control_L", "s": Ctrl+S
  void moveTo(int x, int y);     // root coordinates
  void button(int button, bool press);  // 1 left, 4/5 wheel up/down
  void sync();

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// `glint view ARGS...` with DISPLAY and GLINT_VIEW_TRACE_WIDGETS set (the panel prints where its
// controls are: "glint view: widget NAME X Y W H"); stdout read line by line, stderr into a file.
class ViewerProcess {
public:
  ViewerProcess(const std::string& display, const std::vector<std::string>& args, const std::filesystem::path& stderrFile);
  ~ViewerProcess();  // kills the process if it is still running
  ViewerProcess(const ViewerProcess&) = delete;
  ViewerProcess& operator=(const ViewerProcess&) = delete;

  // The next stdout line starting with `prefix` (earlier other lines are skipped); throws
  // std::runtime_error on timeout or end of output, with what was read.
  std::string waitLine(const std::string& prefix, std::chrono::milliseconds timeout);
  // Exit status (-1 after the timeout, killed).
  int wait(std::chrono::milliseconds timeout);
  std::string stderrText() const;

private:
  int pid_ = -1, out_ = -1;
  std::string buffer_;
  std::filesystem::path stderrFile_;
};

}  // namespace glint::viewtest
