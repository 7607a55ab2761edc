#include "app/progress.h"

#include <algorithm>
#include <cmath>
#include <unistd.h>

namespace glint {

std::string durationText(double seconds) {
  char buf[64];
  if (!(seconds >= 0.0)) seconds = 0.0;
  if (seconds < 59.95) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else if (seconds < 3599.5) {
    const long s = std::lround(seconds);
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", s / 60, s % 60);
  } else {
    const long m = std::lround(seconds / 60.0);
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", m / 60, m % 60);
  }
  return buf;
}

std::string progressLine(const std::string& task, double fraction, double seconds, bool reported) {
  if (!reported) return "glint: " + task + ", " + durationText(seconds);
  constexpr int kBar = 20;
  const double f = std::clamp(std::isnan(fraction) ? 0.0 : fraction, 0.0, 1.0);
  // Floors, so 100% and a full bar mean done.
  const int filled = int(f * kBar), percent = int(f * 100.0);
  std::string line = "glint: " + task + " [" + std::string(std::size_t(filled), '#') + std::string(std::size_t(kBar - filled), '.') +
                     "] " + std::string(percent < 10 ? 2 : percent < 100 ? 1 : 0, ' ') + std::to_string(percent) +
                     "%  " + durationText(seconds);
  // The rate so far, extrapolated: rough, but it settles as tiles finish.
  line += f > 0.0 ? ", ETA " + durationText(seconds * (1.0 - f) / f) : ", ETA --";
  return line;
}

bool progressWanted(bool quiet, int fd) { return !quiet && ::isatty(fd) == 1; }

Progress::Progress(bool enabled, std::FILE* out, Clock::duration delay, Clock::duration interval)
    : enabled_(enabled), out_(out), delay_(delay), interval_(interval), start_(Clock::now()), taskStart_(start_) {
  if (!enabled_) return;
  previousSink_ = setWarningSink([this](const std::string& line) { message(line); });
  thread_ = std::thread([this] { run(); });
}

Progress::~Progress() { stop(); }

void Progress::stop() {
  if (!enabled_ || stopped_) return;
  stopped_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  cv_.notify_all();
  thread_.join();
  setWarningSink(std::move(previousSink_));
  if (shown_) {
    std::fprintf(out_, "\r\033[K");
    std::fflush(out_);
  }
}

void Progress::update(double fraction) {
  fraction_.store(fraction, std::memory_order_relaxed);
  reported_.store(true, std::memory_order_relaxed);
}

void Progress::task(const std::string& label) {
  std::lock_guard<std::mutex> lock(mutex_);
  task_ = label;
  taskStart_ = Clock::now();
  reported_.store(false, std::memory_order_relaxed);
  fraction_.store(0.0, std::memory_order_relaxed);
}

void Progress::message(const std::string& line) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  std::fprintf(out_, "\r%s\033[K\n", line.c_str());
  std::fflush(out_);
}

void Progress::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!cv_.wait_for(lock, interval_, [this] { return done_; })) {
    const auto now = Clock::now();
    if (now - start_ < delay_) continue;
    const std::string line = progressLine(task_, fraction_.load(std::memory_order_relaxed),
                                          std::chrono::duration<double>(now - taskStart_).count(),
                                          reported_.load(std::memory_order_relaxed));
    // \033[K erases what a longer line before left.
    std::fprintf(out_, "\r%s\033[K", line.c_str());
    std::fflush(out_);
    shown_ = true;
  }
}

}  // namespace glint
