// glint render's progress bar (src/app/progress.*): the line it draws, when it draws, and that it
// stays off where it should.
#include "app/progress.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

namespace {

using namespace std::chrono_literals;

TEST(Progress, LineIsABarPercentageElapsedAndEta) {
  // 37% after 1.2 s: 1.2 * 0.63 / 0.37 = 2.04 s to go.
  EXPECT_EQ(glint::progressLine("rendering", 0.37, 1.2), "glint: rendering [#######.............]  37%  1.2 s, ETA 2.0 s");
  EXPECT_EQ(glint::progressLine("rendering", 0.05, 1.0), "glint: rendering [#...................]   5%  1.0 s, ETA 19.0 s");
  EXPECT_EQ(glint::progressLine("rendering", 1.0, 3.25), "glint: rendering [####################] 100%  3.2 s, ETA 0.0 s");
  // Nothing done yet: no rate to extrapolate.
  EXPECT_EQ(glint::progressLine("rendering", 0.0, 1.0), "glint: rendering [....................]   0%  1.0 s, ETA --");
  // The bar and the percentage floor: full only when done.
  EXPECT_EQ(glint::progressLine("rendering", 0.999, 10.0).substr(0, 44), "glint: rendering [###################.]  99%");
}

TEST(Progress, OutOfRangeFractionsAreClamped) {
  EXPECT_EQ(glint::progressLine("t", -0.5, 1.0), glint::progressLine("t", 0.0, 1.0));
  EXPECT_EQ(glint::progressLine("t", 1.5, 1.0), glint::progressLine("t", 1.0, 1.0));
  EXPECT_EQ(glint::progressLine("t", std::nan(""), 1.0), glint::progressLine("t", 0.0, 1.0));
}

TEST(Progress, BackendThatReportsNothingShowsOnlyTheTime) {
  EXPECT_EQ(glint::progressLine("rendering", 0.0, 1.25, false), "glint: rendering, 1.2 s");
  EXPECT_EQ(glint::progressLine("loading a.json: object 2 of 5 (bunny.obj)", 0.7, 3.0, false),
            "glint: loading a.json: object 2 of 5 (bunny.obj), 3.0 s");
}

TEST(Progress, DurationsReadAsSecondsMinutesOrHours) {
  EXPECT_EQ(glint::durationText(0.04), "0.0 s");
  EXPECT_EQ(glint::durationText(12.34), "12.3 s");
  EXPECT_EQ(glint::durationText(59.96), "1 min 00 s");  // never "60.0 s"
  EXPECT_EQ(glint::durationText(125.4), "2 min 05 s");
  EXPECT_EQ(glint::durationText(3599.7), "1 h 00 min");
  EXPECT_EQ(glint::durationText(3725.0), "1 h 02 min");
  EXPECT_EQ(glint::durationText(-1.0), "0.0 s");
}

// What a Progress wrote to a temporary file.
std::string contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string s;
  for (int c; (c = std::fgetc(f)) != EOF;) s += char(c);
  return s;
}

TEST(Progress, DrawsAfterTheDelayAndErasesItselfWhenStopped) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    glint::Progress progress(true, out, 0s, 5ms);
    progress.update(0.5);
    std::this_thread::sleep_for(100ms);
    progress.stop();
    progress.stop();  // idempotent
  }
  const std::string s = contents(out);
  std::fclose(out);
  EXPECT_NE(s.find("\rglint: rendering [##########..........]  50%  "), std::string::npos) << s;
  EXPECT_NE(s.find(", ETA "), std::string::npos) << s;
  EXPECT_EQ(s.substr(s.size() - 4), "\r\033[K") << s;  // erased, so the next line starts clean
}

TEST(Progress, ATaskHasItsLabelAndStartsWithNothingReported) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    glint::Progress progress(true, out, 0s, 5ms);
    progress.update(0.5);
    progress.task("loading a.json: object 1 of 2 (bunny.obj)");
    std::this_thread::sleep_for(60ms);
    progress.task("timing 20 frames");
    progress.update(0.25);
    std::this_thread::sleep_for(60ms);
  }
  const std::string s = contents(out);
  std::fclose(out);
  // The earlier 50% does not leak into the new task: only its time is shown until it reports.
  EXPECT_NE(s.find("\rglint: loading a.json: object 1 of 2 (bunny.obj), 0."), std::string::npos) << s;
  EXPECT_EQ(s.find("(bunny.obj) ["), std::string::npos) << s;
  EXPECT_NE(s.find("\rglint: timing 20 frames [#####...............]  25%  "), std::string::npos) << s;
}

TEST(Progress, WarningsAreLinesAboveTheBarWhileItRuns) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    glint::Progress progress(true, out, 0s, 5ms);
    glint::printWarning("a.obj: no normals");
    progress.stop();
    // Stopped, warnings go back to stderr: the sink the progress installed is gone.
    const glint::WarningSink after = glint::setWarningSink({});
    EXPECT_FALSE(after);
  }
  const std::string s = contents(out);
  std::fclose(out);
  EXPECT_NE(s.find("\rglint: warning: a.obj: no normals\033[K\n"), std::string::npos) << s;
}

TEST(Progress, DrawsNothingBeforeTheDelay) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    glint::Progress progress(true, out, 1h, 5ms);
    progress.update(0.5);
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(contents(out), "");
  std::fclose(out);
}

TEST(Progress, DisabledDrawsNothing) {
  std::FILE* out = std::tmpfile();
  ASSERT_NE(out, nullptr);
  {
    glint::Progress progress(false, out, 0s, 5ms);
    progress.update(0.5);
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(contents(out), "");
  std::fclose(out);
}

TEST(Progress, WantedOnlyOnATerminalAndNeverWhenQuiet) {
  // A pseudo-terminal stands in for an interactive stderr.
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const int terminal = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(terminal, 0);
  EXPECT_TRUE(glint::progressWanted(false, terminal));
  EXPECT_FALSE(glint::progressWanted(true, terminal));
  ::close(terminal);
  ::close(master);
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  EXPECT_FALSE(glint::progressWanted(false, ::fileno(file)));
  std::fclose(file);
  int pipeFds[2];
  ASSERT_EQ(::pipe(pipeFds), 0);
  EXPECT_FALSE(glint::progressWanted(false, pipeFds[1]));
  ::close(pipeFds[0]);
  ::close(pipeFds[1]);
}

}  // namespace
