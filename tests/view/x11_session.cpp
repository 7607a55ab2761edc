#include "x11_session.h"

#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XTest.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace glint::viewtest {

namespace {

using Clock = std::chrono::steady_clock;

int remainingMs(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return left < 0 ? 0 : int(left);
}

// Waits for `pid` until `deadline`; -1 when it is still running then.
int waitUntil(int pid, Clock::time_point deadline) {
  for (;;) {
    int status = 0;
    const int r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (r < 0) return -1;
    if (Clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(10ms);
  }
}

void killAndReap(int pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

}  // namespace

Xvfb::Xvfb(int width, int height, const std::filesystem::path& log, const std::vector<std::string>& extra) {
  const char* candidates[] = {"/usr/bin/Xvfb", "/usr/local/bin/Xvfb"};
  std::string binary;
  for (const char* c : candidates)
    if (::access(c, X_OK) == 0) binary = c;
  if (binary.empty()) throw std::runtime_error("Xvfb not found (Debian: apt-get install xvfb)");
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
  const std::string fd = std::to_string(fds[1]);
  pid_ = ::fork();
  if (pid_ == 0) {
    ::close(fds[0]);
    const int logFd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (logFd >= 0) {
      ::dup2(logFd, 1);
      ::dup2(logFd, 2);
    }
    std::vector<std::string> args = {binary, "-displayfd", fd, "-screen", "0", screen, "-nolisten", "tcp", "-noreset"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(binary.c_str(), argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  // Xvfb writes the display number and a newline once it accepts connections.
  std::string number;
  const auto deadline = Clock::now() + 20s;
  while (number.find('\n') == std::string::npos) {
    pollfd p{fds[0], POLLIN, 0};
    if (::poll(&p, 1, remainingMs(deadline)) <= 0) break;
    char buf[32];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n <= 0) break;
    number.append(buf, std::size_t(n));
  }
  ::close(fds[0]);
  if (number.find('\n') == std::string::npos) {
    killAndReap(pid_);
    pid_ = -1;
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    throw std::runtime_error("Xvfb did not start: " + text.str());
  }
  display_ = ":" + number.substr(0, number.find('\n'));
}

Xvfb::~Xvfb() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    if (waitUntil(pid_, Clock::now() + 5s) < 0) killAndReap(pid_);
  }
}

struct XClient::Impl {
  Display* dpy = nullptr;
};

XClient::XClient(const std::string& display) : impl_(std::make_unique<Impl>()) {
  impl_->dpy = XOpenDisplay(display.c_str());
  if (!impl_->dpy) throw std::runtime_error("cannot open X display " + display);
  int event, error, major, minor;
  if (!XTestQueryExtension(impl_->dpy, &event, &error, &major, &minor))
    throw std::runtime_error("the X server has no XTEST extension");
}

XClient::~XClient() {
  if (impl_->dpy) XCloseDisplay(impl_->dpy);
}

std::string XClient::windowName(unsigned long id) {
  char* name = nullptr;
  std::string out;
  if (XFetchName(impl_->dpy, id, &name) && name) {
    out = name;
    XFree(name);
  }
  return out;
}

XClient::Window XClient::findWindow(const std::string& prefix, std::chrono::milliseconds timeout) {
  Display* dpy = impl_->dpy;
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    ::Window root = DefaultRootWindow(dpy), parent = 0, *children = nullptr;
    unsigned count = 0;
    if (XQueryTree(dpy, root, &root, &parent, &children, &count)) {
      for (unsigned i = 0; i < count; ++i) {
        const std::string name = windowName(children[i]);
        XWindowAttributes a;
        if (name.rfind(prefix, 0) != 0 || !XGetWindowAttributes(dpy, children[i], &a) || a.map_state != IsViewable) continue;
        Window w;
        w.id = children[i];
        w.name = name;
        w.width = a.width;
        w.height = a.height;
        ::Window child;
        XTranslateCoordinates(dpy, children[i], root, 0, 0, &w.x, &w.y, &child);
        XFree(children);
        return w;
      }
      if (children) XFree(children);
    }
    if (Clock::now() >= deadline) throw std::runtime_error("no window named '" + prefix + "...' appeared");
    std::this_thread::sleep_for(20ms);
  }
}

Image XClient::capture(const Window& w) {
  XImage* x = XGetImage(impl_->dpy, w.id, 0, 0, unsigned(w.width), unsigned(w.height), AllPlanes, ZPixmap);
  if (!x) throw std::runtime_error("XGetImage failed");
  Image img(w.width, w.height);
  auto channel = [](unsigned long pixel, unsigned long mask) {
    if (!mask) return std::uint8_t(0);
    int shift = 0;
    while (!((mask >> shift) & 1)) ++shift;
    const unsigned long max = mask >> shift;
    return std::uint8_t(((pixel & mask) >> shift) * 255 / max);
  };
  for (int y = 0; y < w.height; ++y)
    for (int xx = 0; xx < w.width; ++xx) {
      const unsigned long p = XGetPixel(x, xx, y);
      std::uint8_t* out = img.pixel(xx, y);
      out[0] = channel(p, x->red_mask);
      out[1] = channel(p, x->green_mask);
      out[2] = channel(p, x->blue_mask);
      out[3] = 255;
    }
  XDestroyImage(x);
  return img;
}

void XClient::key(const char* keysym) {
  Display* dpy = impl_->dpy;
  const KeySym sym = XStringToKeysym(keysym);
  const KeyCode code = sym == NoSymbol ? 0 : XKeysymToKeycode(dpy, sym);
  if (!code) throw std::runtime_error(std::string("no key code for ") + keysym);
  // GLFW drops a key press stamped with the same server millisecond as the one before it (its
  // guard against input methods' duplicates): a few milliseconds apart, as any typist is.
  XTestFakeKeyEvent(dpy, code, True, CurrentTime);
  XSync(dpy, False);
  std::this_thread::sleep_for(4ms);
  XTestFakeKeyEvent(dpy, code, False, CurrentTime);
  XSync(dpy, False);
  std::this_thread::sleep_for(4ms);
}

void XClient::chord(const char* modifier, const char* keysym) {
  Display* dpy = impl_->dpy;
  const KeyCode mod = XKeysymToKeycode(dpy, XStringToKeysym(modifier));
  if (!mod) throw std::runtime_error(std::string("no key code for ") + modifier);
  XTestFakeKeyEvent(dpy, mod, True, CurrentTime);
  XSync(dpy, False);
  std::this_thread::sleep_for(4ms);
  key(keysym);
  XTestFakeKeyEvent(dpy, mod, False, CurrentTime);
  XSync(dpy, False);
  std::this_thread::sleep_for(4ms);
}

void XClient::moveTo(int x, int y) {
  XTestFakeMotionEvent(impl_->dpy, -1, x, y, CurrentTime);
  XFlush(impl_->dpy);
}

void XClient::button(int button, bool press) {
  XTestFakeButtonEvent(impl_->dpy, unsigned(button), press ? True : False, CurrentTime);
  XFlush(impl_->dpy);
}

void XClient::sync() { XSync(impl_->dpy, False); }

ViewerProcess::ViewerProcess(const std::string& display, const std::vector<std::string>& args,
                             const std::filesystem::path& stderrFile)
    : stderrFile_(stderrFile) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  std::vector<std::string> argv = {GLINT_BINARY, "view"};
  argv.insert(argv.end(), args.begin(), args.end());
  pid_ = ::fork();
  if (pid_ == 0) {
    ::close(fds[0]);
    ::dup2(fds[1], 1);
    const int errFd = ::open(stderrFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (errFd >= 0) ::dup2(errFd, 2);
    ::setenv("DISPLAY", display.c_str(), 1);
    ::unsetenv("WAYLAND_DISPLAY");
    ::setenv("GLINT_VIEW_TRACE_WIDGETS", "1", 1);  // where the panel's controls are
    std::vector<char*> v;
    for (std::string& a : argv) v.push_back(a.data());
    v.push_back(nullptr);
    ::execv(v[0], v.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  out_ = fds[0];
}

ViewerProcess::~ViewerProcess() {
  if (out_ >= 0) ::close(out_);
  if (pid_ > 0) killAndReap(pid_);
}

std::string ViewerProcess::waitLine(const std::string& prefix, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  std::string seen;
  for (;;) {
    std::size_t nl;
    while ((nl = buffer_.find('\n')) != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      if (line.rfind(prefix, 0) == 0) return line;
      seen += line + " | ";
    }
    pollfd p{out_, POLLIN, 0};
    const int r = ::poll(&p, 1, remainingMs(deadline));
    if (r <= 0)
      throw std::runtime_error("no line '" + prefix + "...' from glint view (stdout: " + seen + buffer_ + "; stderr: " +
                               stderrText() + ")");
    char buf[4096];
    const ssize_t n = ::read(out_, buf, sizeof buf);
    if (n <= 0)
      throw std::runtime_error("glint view ended before '" + prefix + "...' (stdout: " + seen + buffer_ +
                               "; stderr: " + stderrText() + ")");
    buffer_.append(buf, std::size_t(n));
  }
}

int ViewerProcess::wait(std::chrono::milliseconds timeout) {
  const int status = waitUntil(pid_, Clock::now() + timeout);
  if (status < 0) {
    killAndReap(pid_);
  }
  pid_ = -1;
  return status;
}

std::string ViewerProcess::stderrText() const {
  std::ifstream in(stderrFile_);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace glint::viewtest
