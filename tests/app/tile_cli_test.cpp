// `glint render --tile I/N`, `glint merge` and `--quiet`, run as a user runs them: strips rendered
// apart and merged are the whole render, byte for byte; bad tiles and bad sets of strips are
// one-line errors that leave the output alone.
#include <glint/image.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include "../exr_read.h"
#include "../test_util.h"

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;

using Result = ::glint::testing::CommandResult;
using ::glint::testing::listDir;
using ::glint::testing::readFile;

class TileCli : public ::testing::Test {
protected:
  void SetUp() override {
    root_ = ::glint::testing::freshDir();
    work_ = root_ / "work";
    fs::create_directories(work_);
  }

  // `glint <args>` in the work directory; stdout and stderr are captured outside it.
  Result glint(const std::string& args) const {
    const std::string cmd = "cd " + ::glint::testing::shellQuote(work_.string()) + " && " +
                            ::glint::testing::shellQuote(GLINT_BINARY) + " " + args + " </dev/null";
    return ::glint::testing::runShell(cmd, root_ / "stdout.txt", root_ / "stderr.txt");
  }

  void ok(const std::string& args) const {
    const Result r = glint(args);
    ASSERT_EQ(r.code, 0) << args << ": " << r.err;
    EXPECT_EQ(r.err, "") << args;  // stderr is not a terminal: no progress bar
  }

  std::string scene(const std::string& name, std::string_view json) const {
    ::glint::testing::writeFile(work_ / name, json);
    return name;
  }

  fs::path root_, work_;
};

constexpr std::string_view kSmallScene = R"({
  "image": {"width": 48, "height": 32, "exr": "float"},
  "lights": [{"position": [1, 1, 1, 0]}],
  "objects": [{"shape": {"type": "sphere", "subdivisions": 2}, "shading": "phong",
               "material": {"diffuse": [0.2, 0.6, 0.9], "specular": [1, 1, 1], "shininess": 20}}]
})";

// One line on stderr, "glint: error: MESSAGE".
::testing::AssertionResult errorLine(const Result& r, const std::string& message) {
  if (r.err != "glint: error: " + message + "\n")
    return ::testing::AssertionFailure() << "stderr is \"" << r.err << "\", not \"glint: error: " << message << "\\n\"";
  return ::testing::AssertionSuccess();
}

// --- --tile ---------------------------------------------------------------------------------------

TEST_F(TileCli, BadTilesAreUsageErrorsAndWriteNothing) {
  const std::string s = scene("s.json", kSmallScene);
  const struct {
    const char* tile;
    const char* message;
  } cases[] = {
      {"0/4", "--tile 0/4: I (the strip) must be 1..4"},
      {"5/4", "--tile 5/4: I (the strip) must be 1..4"},
      {"3/0", "--tile 3/0: N (the number of strips) must be at least 1"},
      {"a/b", "--tile a/b: expected I/N, strip I of N (two positive integers, e.g. --tile 2/8)"},
      {"1/33", "--tile 1/33: N is more than the image's 32 rows (at most one strip per row)"},
      {"2", "--tile 2: expected I/N, strip I of N (two positive integers, e.g. --tile 2/8)"},
      {"-1/4", "--tile -1/4: expected I/N, strip I of N (two positive integers, e.g. --tile 2/8)"},
      {"1/4/2", "--tile 1/4/2: expected I/N, strip I of N (two positive integers, e.g. --tile 2/8)"},
      {"1/99999999999", "--tile 1/99999999999: N is too large (an image has at most 16384 rows)"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.tile);
    for (const char* out : {"out.png", "out.exr"}) {
      const Result r = glint("render " + s + " --tile " + c.tile + " -o " + out);
      EXPECT_EQ(r.code, 2);
      EXPECT_TRUE(errorLine(r, c.message));
      EXPECT_EQ(listDir(work_), std::set<std::string>{"s.json"});
    }
  }
  // The count is checked against the height the render has, after --height.
  const Result r = glint("render " + s + " --height 8 --tile 1/9 -o out.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(errorLine(r, "--tile 1/9: N is more than the image's 8 rows (at most one strip per row)"));
  ok("render " + s + " --height 8 --tile 8/8 -o out.png");
}

TEST_F(TileCli, StripFileIsAPngOfItsRowsThatSaysWhereItGoes) {
  const std::string s = scene("s.json", kSmallScene);
  ok("render " + s + " -o whole.png");
  ok("render " + s + " --tile 2/3 -o strip.png");  // rows 10..20 of 32
  const glint::Image whole = glint::readPng(work_ / "whole.png"), strip = glint::readPng(work_ / "strip.png");
  ASSERT_EQ(strip.width, 48);
  ASSERT_EQ(strip.height, 11);
  EXPECT_TRUE(std::equal(strip.rgba.begin(), strip.rgba.end(), whole.pixel(0, 10)));
  const std::string bytes = readFile(work_ / "strip.png");
  EXPECT_NE(bytes.find(std::string("oFFs\0\0\0\0\0\0\0\x0a\0", 13)), std::string::npos);
  EXPECT_NE(bytes.find(std::string("tEXtglint:strip\0index=2 count=3 y=10 width=48 height=32", 55)), std::string::npos);
}

TEST_F(TileCli, StripFileIsAnExrOfItsRowsPlacedInTheWholeImage) {
  const std::string s = scene("s.json", kSmallScene);
  ok("render " + s + " -o whole.exr");
  ok("render " + s + " --tile 3/3 -o strip.exr");  // rows 21..31
  const glint::testing::ExrRgba whole = glint::testing::readExrRgba(work_ / "whole.exr");
  const glint::testing::ExrRgba strip = glint::testing::readExrRgba(work_ / "strip.exr");
  ASSERT_EQ(strip.width, 48);
  ASSERT_EQ(strip.height, 11);
  EXPECT_TRUE(std::equal(strip.rgba.begin(), strip.rgba.end(), whole.rgba.begin() + 21 * 48 * 4));
  EXPECT_NE(readFile(work_ / "strip.exr").find("index=3 count=3 y=21 width=48 height=32"), std::string::npos);
}

// The issue's promise: the default scene rendered whole and as strips, merged, is the same file.
// The strips render on one thread and the whole frame on two: no output depends on the count.
TEST_F(TileCli, DefaultSceneInThreeStripsMergesToTheWholePngByteForByte) {
  ok("render --threads 2 -o whole.png");
  for (int i = 1; i <= 3; ++i) ok("render --threads 1 --tile " + std::to_string(i) + "/3 -o part-" + std::to_string(i) + ".png");
  EXPECT_EQ(glint::readPng(work_ / "part-1.png").height, 180);
  ok("merge merged.png part-3.png part-1.png part-2.png");
  EXPECT_EQ(readFile(work_ / "merged.png"), readFile(work_ / "whole.png"));
  EXPECT_EQ(listDir(work_), (std::set<std::string>{"whole.png", "part-1.png", "part-2.png", "part-3.png", "merged.png"}));
}

TEST_F(TileCli, DefaultSceneInThreeStripsMergesToTheWholeExr) {
  ok("render --threads 2 -o whole.exr");
  for (int i = 1; i <= 3; ++i) ok("render --threads 1 --tile " + std::to_string(i) + "/3 -o part-" + std::to_string(i) + ".exr");
  ok("merge merged.exr part-2.exr part-3.exr part-1.exr");
  const glint::testing::ExrRgba merged = glint::testing::readExrRgba(work_ / "merged.exr");
  const glint::testing::ExrRgba whole = glint::testing::readExrRgba(work_ / "whole.exr");
  EXPECT_EQ(merged.width, 960);
  EXPECT_EQ(merged.height, 540);
  EXPECT_EQ(merged.rgba, whole.rgba);
  EXPECT_EQ(readFile(work_ / "merged.exr"), readFile(work_ / "whole.exr"));  // and the bytes too
}

// The ray backends render only a strip's rows; the merged strips are still the whole frame's bytes.
TEST_F(TileCli, TraceAndPathStripsMergeToTheWholeFrame) {
  const std::string whitted = (std::filesystem::path(GLINT_SOURCE_DIR) / "scenes" / "whitted.json").string();
  const std::string cornell = (std::filesystem::path(GLINT_SOURCE_DIR) / "scenes" / "cornell-box.json").string();
  for (const auto& [name, args] : {std::pair<std::string, std::string>{"trace", ::glint::testing::shellQuote(whitted) + " --width 64 --height 48"},
                                   {"path", ::glint::testing::shellQuote(cornell) + " --width 32 --height 32"}}) {
    ok("render " + args + " --threads 2 -o " + name + "-whole.png");
    std::string parts;
    for (int i = 1; i <= 3; ++i) {
      const std::string part = name + "-" + std::to_string(i) + ".png";
      ok("render " + args + " --threads 1 --tile " + std::to_string(i) + "/3 -o " + part);
      parts += " " + part;
    }
    ok("merge " + name + "-merged.png" + parts);
    EXPECT_EQ(readFile(work_ / (name + "-merged.png")), readFile(work_ / (name + "-whole.png"))) << name;
  }
}

TEST_F(TileCli, UnevenStripsOfFloatExrAndOneStripMergeToTheWhole) {
  const std::string s = scene("s.json", kSmallScene);
  ok("render " + s + " -o whole.exr");
  ok("render " + s + " -o whole.png");
  std::string exrParts, pngParts;
  for (int i = 1; i <= 7; ++i) {  // 32 rows in 7: 4 or 5 each
    const std::string n = std::to_string(i);
    ok("render " + s + " --tile " + n + "/7 -o p" + n + ".exr");
    ok("render " + s + " --tile " + n + "/7 -o p" + n + ".png");
    exrParts += " p" + n + ".exr";
    pngParts += " p" + n + ".png";
  }
  ok("merge m.exr" + exrParts);
  ok("merge m.png" + pngParts);
  EXPECT_EQ(readFile(work_ / "m.exr"), readFile(work_ / "whole.exr"));
  EXPECT_EQ(readFile(work_ / "m.png"), readFile(work_ / "whole.png"));
  ok("render " + s + " --tile 1/1 -o one.png");
  ok("merge one-merged.png one.png");
  EXPECT_EQ(readFile(work_ / "one-merged.png"), readFile(work_ / "whole.png"));
}

// --- merge errors ---------------------------------------------------------------------------------

class MergeCli : public TileCli {
protected:
  void SetUp() override {
    TileCli::SetUp();
    const std::string s = scene("s.json", kSmallScene);
    for (const char* ext : {"png", "exr"}) {
      for (int i = 1; i <= 4; ++i) {
        const std::string n = std::to_string(i);
        ok("render " + s + " --tile " + n + "/4 -o q" + n + "." + ext);
      }
      ok("render " + s + " --tile 1/2 -o h1." + std::string(ext));  // rows 0..15
      ok("render " + s + " --height 40 --tile 4/4 -o tall4." + std::string(ext));
      ok("render " + s + " -o whole." + std::string(ext));
    }
    ::glint::testing::writeFile(work_ / "not-an-image.png", "hello");
    before_ = listDir(work_);
  }

  // The merge fails with exit `code` and exactly `message`, and leaves the directory as it was
  // (no output, no temporary file).
  void fails(const std::string& args, int code, const std::string& message) {
    SCOPED_TRACE(args);
    const Result r = glint("merge " + args);
    EXPECT_EQ(r.code, code);
    EXPECT_TRUE(errorLine(r, message));
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(listDir(work_), before_);
  }

  std::set<std::string> before_;
};

TEST_F(MergeCli, MissingStripIsAnError) {
  fails("out.png q1.png q2.png q4.png", 2, "merge: rows 16..23 of the 48x32 image are missing (no strip given holds them)");
  fails("out.png q2.png q3.png q4.png", 2, "merge: rows 0..7 of the 48x32 image are missing (no strip given holds them)");
  fails("out.exr q1.exr q2.exr q3.exr", 2, "merge: rows 24..31 of the 48x32 image are missing (no strip given holds them)");
}

TEST_F(MergeCli, OverlappingStripsAreAnError) {
  fails("out.png q1.png h1.png q3.png q4.png", 2, "h1.png: rows 0..15 overlap q1.png's rows 0..7");
  fails("out.png h1.png q2.png q3.png q4.png", 2, "q2.png: rows 8..15 overlap h1.png's rows 0..15");
  fails("out.exr q1.exr q2.exr q3.exr q4.exr q3.exr", 2, "q3.exr: given more than once");
}

TEST_F(MergeCli, StripsOfDifferentImageSizesAreAnError) {
  fails("out.png q1.png q2.png q3.png tall4.png", 2, "tall4.png: a strip of a 48x40 image, but q1.png is of 48x32");
  fails("out.exr tall4.exr q1.exr", 2, "q1.exr: a strip of a 48x32 image, but tall4.exr is of 48x40");
}

TEST_F(MergeCli, MixedFormatsOrAnOutputOfTheOtherFormatAreAnError) {
  fails("out.png q1.png q2.exr q3.png q4.png", 2, "q2.exr: an OpenEXR strip, but q1.png is a PNG: merge strips of one format");
  fails("out.exr q1.exr q2.exr q3.png q4.exr", 2, "q3.png: a PNG strip, but q1.exr is an OpenEXR: merge strips of one format");
  fails("out.exr q1.png q2.png q3.png q4.png", 2, "out.exr: the strips are PNG, so the output must be named .png");
  fails("out.png q1.exr q2.exr q3.exr q4.exr", 2, "out.png: the strips are OpenEXR, so the output must be named .exr");
}

TEST_F(MergeCli, AnImageThatIsNotAStripIsAnError) {
  fails("out.png whole.png", 2, "whole.png: not a strip of glint render --tile: it has no tEXt chunk \"glint:strip\"");
  fails("out.exr whole.exr", 2, "whole.exr: not a strip of glint render --tile: it has no attribute \"glint:strip\"");
}

TEST_F(MergeCli, UnreadableStripsAreIoErrors) {
  fails("out.png q1.png q2.png q3.png missing.png", 1, "missing.png: no such file");
  fails("out.png not-an-image.png", 1, "not-an-image.png: not a PNG or OpenEXR image");
}

TEST_F(MergeCli, UsageErrorsExit2) {
  for (const std::string args : {"", "out.png", "--bogus out.png q1.png"}) {
    SCOPED_TRACE(args);
    const Result r = glint("merge " + args);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind("glint: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(listDir(work_), before_);
  }
}

TEST_F(MergeCli, AFailedMergeLeavesAnExistingOutputAlone) {
  ::glint::testing::writeFile(work_ / "out.png", "the previous frame");
  before_ = listDir(work_);
  fails("out.png q1.png q2.png q4.png", 2, "merge: rows 16..23 of the 48x32 image are missing (no strip given holds them)");
  fails("out.png q1.png h1.png", 2, "h1.png: rows 0..15 overlap q1.png's rows 0..7");
  EXPECT_EQ(readFile(work_ / "out.png"), "the previous frame");
  // And a good merge replaces it.
  ok("merge out.png q4.png q3.png q2.png q1.png");
  EXPECT_EQ(readFile(work_ / "out.png"), readFile(work_ / "whole.png"));
}

// --- --quiet --------------------------------------------------------------------------------------

TEST_F(TileCli, QuietIsAcceptedAndKeepsWarnings) {
  // A far / near past 2^24 warns: --quiet silences only the progress bar.
  const std::string s = scene("deep.json", R"({"image": {"width": 16, "height": 8}, "camera": {"near": 0.001, "far": 100000},
    "objects": [{"shape": {"type": "sphere", "subdivisions": 1}}]})");
  const Result plain = glint("render " + s + " -o a.png");
  ASSERT_EQ(plain.code, 0) << plain.err;
  ASSERT_EQ(plain.err.rfind("glint: warning: deep.json: /camera/far: ", 0), 0u) << plain.err;
  for (const char* flag : {"--quiet", "-q"}) {
    const Result r = glint(std::string("render ") + s + " " + flag + " --tile 1/2 -o b.png");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, plain.err) << flag;
  }
}

}  // namespace
