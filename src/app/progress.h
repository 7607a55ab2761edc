// The progress line every glint command that runs over a second draws on stderr, on a terminal:
// "glint: rendering [#######.............]  37%  1.2 s, ETA 2.1 s", or for a task that counts
// nothing, "glint: loading scene.json: object 3 of 12 (bunny.obj), 1.2 s".
#pragma once
#include <glint/error.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

namespace glint {

// The line for `task` `fraction` (0..1) done after `seconds`; with no fraction reported yet (a
// backend that does not report, a task that counts nothing), only the time: "glint: rendering, 1.2 s".
std::string progressLine(const std::string& task, double fraction, double seconds, bool reported = true);
// "0.4 s", "12.0 s", "2 min 05 s", "1 h 02 min".
std::string durationText(double seconds);

// Whether a command draws progress: never with --quiet, and only onto a terminal (a log file
// or a pipe gets no carriage-return animation).
bool progressWanted(bool quiet, int fd = 2);

class Progress {
public:
  using Clock = std::chrono::steady_clock;
  // Disabled, it draws nothing and starts no thread. `out`, `delay` and `interval` are for tests.
  explicit Progress(bool enabled, std::FILE* out = stderr, Clock::duration delay = std::chrono::seconds(1),
                    Clock::duration interval = std::chrono::milliseconds(200));
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  // While enabled it receives glint's warnings (printWarning) and prints them as message() does.
  // Ends the display and erases the line (before the output is written, so a write error is not
  // overdrawn). Idempotent.
  void stop();
  // The fraction done; thread-safe (renderers call it from their workers).
  void update(double fraction);
  // A new task: its label, no fraction reported yet, its time counted from now (the line appears
  // once the whole command has run for `delay`, whatever the task). Thread-safe.
  void task(const std::string& label);
  // A line of its own (the radiosity solver's status) above the bar, which is redrawn at its next
  // tick; thread-safe. Disabled, it prints nothing.
  void message(const std::string& line);

private:
  void run();

  bool enabled_;
  std::FILE* out_;
  Clock::duration delay_, interval_;
  Clock::time_point start_, taskStart_;
  std::string task_ = "rendering";
  std::atomic<double> fraction_{0.0};
  std::atomic<bool> reported_{false};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false, shown_ = false, stopped_ = false;
  std::thread thread_;
  WarningSink previousSink_;  // while enabled, warnings are printed above the line (message)
};

}  // namespace glint
