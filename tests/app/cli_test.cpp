// The glint command, run as a user runs it: the real binary in a scratch directory, checking exit
// codes (0 success, 1 render or I/O failure, 2 usage or scene error), one-line error messages,
// atomic output, the info/bench/compare reports and byte-identical images for any thread count.
#include <glint/image.h>
#include <glint/io.h>

#include <gtest/gtest.h>


#include "../exr_read.h"
#include "../test_util.h"
#include "shading/lighting_batch.h"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = GLINT_SOURCE_DIR;

using Result = ::glint::testing::CommandResult;
using ::glint::testing::readFile;

void writeFile(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << path;
}

std::string quote(const std::string& s) { return ::glint::testing::shellQuote(s); }

using ::glint::testing::listDir;

std::size_t countLines(const std::string& s) { return std::size_t(std::count(s.begin(), s.end(), '\n')); }

class Cli : public ::testing::Test {
protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::path(::testing::TempDir()) / (std::string("glint_") + info->test_suite_name() + "_" + info->name());
    fs::remove_all(root_);
    fs::create_directories(root_ / "work");
    work_ = root_ / "work";
  }

  // Runs `glint <args>` with the work directory as the current directory; stdout and stderr are
  // captured outside it, so the work directory holds only what glint wrote. `env` is prepended
  // (e.g. "env -u DISPLAY").
  Result glint(const std::string& args, const std::string& env = "") const {
    const std::string cmd = "cd " + quote(work_.string()) + " && " + env + (env.empty() ? "" : " ") + quote(GLINT_BINARY) +
                            " " + args + " </dev/null";
    return ::glint::testing::runShell(cmd, root_ / "stdout.txt", root_ / "stderr.txt");
  }

  // Runs glint with stderr on a pseudo-terminal, as at an interactive shell (stdout to a file, stdin
  // /dev/null); `err` is what the terminal received (its line discipline turns "\n" into "\r\n").
  Result glintOnTerminal(const std::vector<std::string>& args) const {
    Result r;
    const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) return r;
    const std::string terminal = ::ptsname(master);
    const std::string outPath = (root_ / "stdout.txt").string(), dir = work_.string();
    std::vector<std::string> words{GLINT_BINARY};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int in = ::open("/dev/null", O_RDONLY), out = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
                err = ::open(terminal.c_str(), O_RDWR | O_NOCTTY);
      if (in < 0 || out < 0 || err < 0 || ::chdir(dir.c_str()) != 0) ::_exit(126);
      ::dup2(in, 0);
      ::dup2(out, 1);
      ::dup2(err, 2);
      ::close(master);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
    // Read until every writer has closed the terminal (EIO), then reap.
    char buf[4096];
    for (;;) {
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n > 0) r.err.append(buf, std::size_t(n));
      else if (n < 0 && errno == EINTR) continue;
      else break;
    }
    ::close(master);
    int status = 0;
    ::waitpid(pid, &status, 0);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readFile(root_ / "stdout.txt");
    return r;
  }

  // A scene file in the work directory; returns its name (relative to the work directory).
  std::string scene(const std::string& name, std::string_view json) const {
    writeFile(work_ / name, json);
    return name;
  }

  static std::string source(const std::string& rel) { return quote((kSourceDir / rel).string()); }

  fs::path root_, work_;
};

// An error is reported as exactly one line on stderr, "glint: error: ...".
::testing::AssertionResult OneErrorLine(const Result& r) {
  if (r.err.rfind("glint: error: ", 0) != 0)
    return ::testing::AssertionFailure() << "stderr does not start with \"glint: error: \": \"" << r.err << "\"";
  if (countLines(r.err) != 1 || r.err.back() != '\n')
    return ::testing::AssertionFailure() << "stderr is not one line: \"" << r.err << "\"";
  return ::testing::AssertionSuccess();
}

bool isPng(const std::string& bytes) { return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n", 8) == 0; }

constexpr std::string_view kSmallScene = R"({
  "image": {"width": 48, "height": 32},
  "lights": [{"position": [1, 1, 1, 0]}],
  "objects": [{"shape": {"type": "sphere", "subdivisions": 2}, "material": {"diffuse": [0.2, 0.6, 0.9]}}]
})";

constexpr std::string_view kBadScene = R"({"lights": [{"spot_cutoff": 95}]})";

// --- render ---------------------------------------------------------------------------------------

// --- progress on a terminal ---------------------------------------------------------------------

// Long enough on any machine to pass the one-second delay: the default scene's 52k triangles at
// 960x540, 400 times (about 5 s here, 2 cores).
TEST_F(Cli, BenchShowsItsTasksOnATerminalAndNothingWithQuiet) {
  Result r = glintOnTerminal({"bench", "--frames", "400"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("\rglint: timing 400 frames ["), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("%  "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", ETA "), std::string::npos) << r.err;
  // The line is erased before the report, which goes to stdout whole.
  EXPECT_EQ(r.err.substr(r.err.size() - 4), "\r\033[K") << r.err;
  EXPECT_NE(r.out.find("ms_per_frame="), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("glint: "), std::string::npos) << r.out;

  Result quiet = glintOnTerminal({"bench", "--frames", "400", "-q"});
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  EXPECT_NE(quiet.out.find("ms_per_frame="), std::string::npos) << quiet.out;
}

// A warning made while the progress line runs is a line of its own above it; the render's tasks
// are named.
TEST_F(Cli, RenderOnATerminalNamesItsTasksAndKeepsWarningsOnTheirOwnLines) {
  // 32768 traced samples per pixel at 64x48: about 4 s on 2 cores, well past the delay.
  const std::string file = scene("slow.json", R"({"image": {"width": 64, "height": 48},
    "render": {"backend": "trace", "trace": {"samples": 32768}}, "fog": {"mode": "linear", "start": 1, "end": 20},
    "lights": [{"position": [1, 1, 1, 0]}], "objects": [{"shape": {"type": "sphere"}}]})");
  Result r = glintOnTerminal({"render", file, "-o", "out.png"});
  ASSERT_EQ(r.code, 0) << r.err;
  // The warning starts a line of its own and ends it, erasing what a bar left.
  EXPECT_NE(r.err.find("\rglint: warning: the trace backend ignores fog (only raster and gl apply it)\033[K\r\n"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("\rglint: rendering ["), std::string::npos) << r.err;
  EXPECT_EQ(r.err.substr(r.err.size() - 4), "\r\033[K") << r.err;
  EXPECT_TRUE(isPng(readFile(work_ / "out.png")));
}

TEST_F(Cli, RenderWithoutSceneWritesGlintPngInTheCurrentDirectory) {
  Result r = glint("render");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // stderr is not a terminal: no progress line
  EXPECT_EQ(listDir(work_), std::set<std::string>{"glint.png"});
  std::string bytes = readFile(work_ / "glint.png");
  EXPECT_TRUE(isPng(bytes));
  glint::Image img = glint::readPng(work_ / "glint.png");
  EXPECT_EQ(img.width, 960);
  EXPECT_EQ(img.height, 540);
}

TEST_F(Cli, RenderOutputPath) {
  fs::create_directories(work_ / "out");
  std::string s = scene("small.json", kSmallScene);
  Result r = glint("render " + s + " -o out/a.png");
  ASSERT_EQ(r.code, 0) << r.err;
  r = glint("render " + s + " --output out/b.png");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(work_ / "glint.png"));
  EXPECT_EQ(listDir(work_ / "out"), (std::set<std::string>{"a.png", "b.png"}));
  glint::Image img = glint::readPng(work_ / "out" / "a.png");
  EXPECT_EQ(img.width, 48);
  EXPECT_EQ(img.height, 32);
  EXPECT_EQ(readFile(work_ / "out" / "a.png"), readFile(work_ / "out" / "b.png"));
  // An absolute output path works from any directory.
  r = glint("render " + s + " -o " + quote((root_ / "abs.png").string()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(isPng(readFile(root_ / "abs.png")));
}

// An .exr output holds the film: its linear values, times the exposure, which the PNG of the same
// render encodes (linear encoding: toUnorm8 of each value).
TEST_F(Cli, RenderToExrWritesTheFilmThePngEncodes) {
  const std::string base = R"({"image": {"width": 24, "height": 16, "background": [0.1, 0.2, 0.3, 1], "exr": "float")";
  const std::string objects = R"(}, "lights": [{"position": [1, 1, 1, 0]}],
      "objects": [{"shape": {"type": "sphere", "subdivisions": 2}, "shading": "phong",
                   "material": {"diffuse": [0.2, 0.6, 0.9], "specular": [1, 1, 1], "shininess": 20}}]})";
  std::string s1 = scene("e1.json", base + objects), s2 = scene("e2.json", base + R"(, "exposure": 0.5)" + objects);
  for (const std::string& args : {"render " + s1 + " -o a.png", "render " + s1 + " -o a.exr", "render " + s2 + " -o b.EXR"}) {
    Result r = glint(args);
    ASSERT_EQ(r.code, 0) << args << ": " << r.err;
  }
  const glint::testing::ExrRgba ea = glint::testing::readExrRgba(work_ / "a.exr"), eb = glint::testing::readExrRgba(work_ / "b.EXR");
  ASSERT_EQ(ea.width, 24);
  ASSERT_EQ(ea.height, 16);
  const std::vector<float>&a = ea.rgba, &b = eb.rgba;
  const glint::Image png = glint::readPng(work_ / "a.png");
  std::size_t lit = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(glint::toUnorm8(a[i]), png.rgba[i]) << "value " << i;
    EXPECT_EQ(b[i], i % 4 == 3 ? a[i] : 0.5f * a[i]) << "value " << i;  // exposure scales colour, not alpha
    lit += i % 4 == 0 && a[i] != a[0];
  }
  EXPECT_GT(lit, 30u);  // the sphere (about 8 pixels across) is there, not only the background
  EXPECT_FLOAT_EQ(a[0], 0.1f);  // the background's corner pixel, unquantized
}

// -o's extension picks the format: JPEG (stb, quality 95), PPM (P6) and PFM (the film, bottom row
// first) beside PNG and OpenEXR; any other extension is refused before the scene is even read.
TEST_F(Cli, RenderWritesJpegPpmAndPfmByExtension) {
  std::string s = scene("f.json", R"({"image": {"width": 24, "height": 16, "background": [0.1, 0.2, 0.3, 1], "exr": "float",
      "exposure": 0.5}, "lights": [{"position": [1, 1, 1, 0]}],
      "objects": [{"shape": {"type": "sphere", "subdivisions": 2}, "material": {"diffuse": [0.2, 0.6, 0.9]}}]})");
  for (const std::string out : {"a.png", "a.exr", "a.jpg", "b.JPEG", "a.ppm", "a.pfm"}) {
    Result r = glint("render " + s + " -q -o " + out);
    ASSERT_EQ(r.code, 0) << out << ": " << r.err;
  }
  const glint::Image png = glint::readPng(work_ / "a.png");

  // PPM: the header, then the PNG's RGB bytes without alpha, top row first.
  const std::string ppm = readFile(work_ / "a.ppm");
  const std::string ppmHeader = "P6\n24 16\n255\n";
  ASSERT_EQ(ppm.size(), ppmHeader.size() + 24 * 16 * 3);
  EXPECT_EQ(ppm.substr(0, ppmHeader.size()), ppmHeader);
  for (std::size_t p = 0; p < 24 * 16; ++p)
    for (std::size_t c = 0; c < 3; ++c)
      ASSERT_EQ(std::uint8_t(ppm[ppmHeader.size() + 3 * p + c]), png.rgba[4 * p + c]) << "pixel " << p;

  // PFM: the header (scale -1: little-endian), then the EXR's floats (exposure applied), rows flipped.
  const std::string pfm = readFile(work_ / "a.pfm");
  const std::string pfmHeader = "PF\n24 16\n-1\n";
  ASSERT_EQ(pfm.size(), pfmHeader.size() + 24 * 16 * 12);
  EXPECT_EQ(pfm.substr(0, pfmHeader.size()), pfmHeader);
  const glint::testing::ExrRgba exr = glint::testing::readExrRgba(work_ / "a.exr");
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 24; ++x)
      for (int c = 0; c < 3; ++c) {
        float v;
        std::memcpy(&v, pfm.data() + pfmHeader.size() + 12 * std::size_t((15 - y) * 24 + x) + 4 * std::size_t(c), 4);
        ASSERT_EQ(v, exr.rgba[4 * std::size_t(y * 24 + x) + std::size_t(c)]) << x << "," << y;
      }
  float corner;  // the top-left pixel is the last row's first: background 0.1 * exposure 0.5
  std::memcpy(&corner, pfm.data() + pfmHeader.size() + 12 * 15 * 24, 4);
  EXPECT_EQ(corner, 0.05f);

  // JPEG: SOI, a baseline frame (SOF0) of 8-bit precision, 16 rows, 24 columns, 3 components; EOI.
  for (const char* name : {"a.jpg", "b.JPEG"}) {
    const std::string jpg = readFile(work_ / name);
    ASSERT_GT(jpg.size(), 4u) << name;
    EXPECT_EQ(jpg.substr(0, 3), std::string("\xFF\xD8\xFF")) << name;
    EXPECT_EQ(jpg.substr(jpg.size() - 2), std::string("\xFF\xD9")) << name;
    const std::size_t sof = jpg.find("\xFF\xC0");
    ASSERT_NE(sof, std::string::npos) << name;
    EXPECT_EQ(jpg.substr(sof + 4, 6), std::string("\x08\x00\x10\x00\x18\x03", 6)) << name;
  }

  // Unknown: exit 2, one line naming the file, before the (missing) scene is read; nothing written.
  const std::set<std::string> before = listDir(work_);
  Result bad = glint("render missing.json -o out.gif");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(OneErrorLine(bad));
  EXPECT_EQ(bad.err, "glint: error: out.gif: unknown image format \".gif\": -o writes .png, .exr, .jpg or .jpeg, .ppm or "
                     ".pfm (a name without an extension is a PNG)\n");
  Result tile = glint("render " + s + " --tile 1/2 -o strip.ppm");
  EXPECT_EQ(tile.code, 2);
  EXPECT_TRUE(OneErrorLine(tile));
  EXPECT_EQ(listDir(work_), before);
}

TEST_F(Cli, RenderSizeOverrides) {
  Result r = glint("render --width 64 --height 36 -o small.png");
  ASSERT_EQ(r.code, 0) << r.err;
  glint::Image img = glint::readPng(work_ / "small.png");
  EXPECT_EQ(img.width, 64);
  EXPECT_EQ(img.height, 36);
  r = glint("render " + scene("s.json", kSmallScene) + " --width 20 -o w.png");
  ASSERT_EQ(r.code, 0) << r.err;
  img = glint::readPng(work_ / "w.png");
  EXPECT_EQ(img.width, 20);
  EXPECT_EQ(img.height, 32);  // from the scene
}

// --shading replaces every object's own shading, not just render.shading.
TEST_F(Cli, ShadingFlagOverridesEveryObject) {
  std::string mixed = scene("mixed.json", R"({
    "image": {"width": 64, "height": 48}, "render": {"shading": "gouraud"},
    "lights": [{"position": [1, 2, 3, 0]}],
    "objects": [
      {"shape": {"type": "sphere", "subdivisions": 1}, "shading": "phong", "transform": [{"translate": [-1.1, 0, 0]}],
       "material": {"specular": [1, 1, 1], "shininess": 20}},
      {"shape": {"type": "sphere", "subdivisions": 1}, "shading": "gouraud", "transform": [{"translate": [1.1, 0, 0]}],
       "material": {"specular": [1, 1, 1], "shininess": 20}}]})");
  std::string flat = scene("flat.json", R"({
    "image": {"width": 64, "height": 48}, "render": {"shading": "flat"},
    "lights": [{"position": [1, 2, 3, 0]}],
    "objects": [
      {"shape": {"type": "sphere", "subdivisions": 1}, "transform": [{"translate": [-1.1, 0, 0]}],
       "material": {"specular": [1, 1, 1], "shininess": 20}},
      {"shape": {"type": "sphere", "subdivisions": 1}, "transform": [{"translate": [1.1, 0, 0]}],
       "material": {"specular": [1, 1, 1], "shininess": 20}}]})");
  ASSERT_EQ(glint("render " + mixed + " --shading flat -o a.png").code, 0);
  ASSERT_EQ(glint("render " + flat + " -o b.png").code, 0);
  ASSERT_EQ(glint("render " + mixed + " -o c.png").code, 0);
  EXPECT_EQ(readFile(work_ / "a.png"), readFile(work_ / "b.png"));
  EXPECT_NE(readFile(work_ / "a.png"), readFile(work_ / "c.png"));
}

TEST_F(Cli, MeshPathIsRelativeToTheSceneFileNotTheCurrentDirectory) {
  Result r = glint("render " + source("scenes/mesh.json") + " --width 90 --height 36 -o mesh.png");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(isPng(readFile(work_ / "mesh.png")));
}

// --- errors and exit codes ------------------------------------------------------------------------

TEST_F(Cli, BadSceneExits2WithOneLine) {
  Result r = glint("render " + scene("bad.json", kBadScene));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "glint: error: bad.json: /lights/0/spot_cutoff: 95 is outside [0, 90] and is not 180\n");
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(listDir(work_), std::set<std::string>{"bad.json"});  // no glint.png, no temp file
  r = glint("info bad.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(OneErrorLine(r));
  r = glint("bench bad.json --frames 1");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(OneErrorLine(r));
}

TEST_F(Cli, SceneErrorsOfEveryKindExit2) {
  struct Case {
    const char* json;
    const char* message;
  } cases[] = {
      {"{\n  \"image\": {,}\n}", "glint: error: s.json: line 2, column 13: invalid JSON: "},
      {R"({"imag": {}})", "glint: error: s.json: /imag: unknown key \"imag\""},
      {R"({"image": {"width": 1, "width": 2}})", "glint: error: s.json: /image/width: duplicate key \"width\""},
      {R"({"image": {"width": 0}})", "glint: error: s.json: /image/width: 0 is outside [1, 16384]"},
      {R"({"objects": [{"shape": {"type": "sphere", "subdivisions": 11}}]})",
       "glint: error: s.json: /objects/0/shape/subdivisions: 11 is outside [0, 10]"},
      {R"({"objects": [{"shape": {"type": "plane"}, "material": "nope"}]})",
       "glint: error: s.json: /objects/0/material: material \"nope\" is not defined in /materials"},
      {R"({"objects": [{"shape": {"type": "mesh", "path": "missing.obj"}}]})", "glint: error: ./missing.obj: no such file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.json);
    Result r = glint("render " + scene("s.json", c.json));
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(OneErrorLine(r));
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << r.err;
  }
}

TEST_F(Cli, MissingSceneFileExits2) {
  Result r = glint("render nope.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "glint: error: nope.json: no such file\n");
  r = glint("info nope.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(OneErrorLine(r));
}

// JSON cannot hold infinity, but 1e400 overflows to it: a scene error (exit 2) naming the file.
TEST_F(Cli, NumberOverflowIsASceneError) {
  Result r = glint("render " + scene("big.json", R"({"image": {"background": [1e400, 0, 0]}})"));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(OneErrorLine(r));
  EXPECT_EQ(r.err.rfind("glint: error: big.json: ", 0), 0u) << r.err;
}

// The message stays on one line even when the offending key holds a newline or other control
// characters (they have to be escaped in the message).
TEST_F(Cli, ErrorIsOneLineEvenForKeysWithControlCharacters) {
  Result r = glint("info " + scene("nl.json", R"({"ima\nge": {}})"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(OneErrorLine(r));
  r = glint("info " + scene("nl2.json", R"({"objects": [{"shape": {"type": "plane"}, "material": "go\nld"}]})"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(OneErrorLine(r));
}

TEST_F(Cli, BadUsageExits2) {
  std::string s = scene("s.json", kSmallScene);
  for (std::string args : {"", "frobnicate", "render --bogus", "render --width 0", "render --width 16385", "render --height -3",
                           "render --width abc", "render --threads 0", "render --shading smooth", "render a.json b.json",
                           "render -o", "info", "info --frames 3 s.json", "bench --frames 0", "compare a.png",
                           "compare a.png b.png --tolerance 256", "compare a.png b.png --tolerance -1", "--bogus"}) {
    SCOPED_TRACE(args);
    Result r = glint(args);
    EXPECT_EQ(r.code, 2);
    EXPECT_TRUE(OneErrorLine(r));
    EXPECT_EQ(listDir(work_), std::set<std::string>{"s.json"});
  }
}

TEST_F(Cli, MissingOutputDirectoryExits1) {
  Result r = glint("render " + scene("s.json", kSmallScene) + " -o no/such/dir/out.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(OneErrorLine(r));
  EXPECT_NE(r.err.find("no/such/dir/out.png"), std::string::npos) << r.err;
  EXPECT_EQ(listDir(work_), std::set<std::string>{"s.json"});
}

// --- atomic output --------------------------------------------------------------------------------

TEST_F(Cli, ExistingOutputSurvivesAFailedRender) {
  std::string s = scene("s.json", kSmallScene);
  ASSERT_EQ(glint("render " + s + " -o out.png").code, 0);
  const std::string before = readFile(work_ / "out.png");
  ASSERT_TRUE(isPng(before));
  // A scene error.
  Result r = glint("render " + scene("bad.json", kBadScene) + " -o out.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(readFile(work_ / "out.png"), before);
  // A usage error after a valid scene.
  r = glint("render " + s + " -o out.png --width 0");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(readFile(work_ / "out.png"), before);
  EXPECT_EQ(listDir(work_), (std::set<std::string>{"s.json", "bad.json", "out.png"}));  // no temp files left
}

TEST_F(Cli, FailedWriteLeavesNoTempFile) {
  // The output path is a directory: the rename over it fails after the PNG was written to a temp file.
  fs::create_directories(work_ / "out.png" / "keep");
  Result r = glint("render " + scene("s.json", kSmallScene) + " -o out.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(OneErrorLine(r));
  EXPECT_TRUE(fs::is_directory(work_ / "out.png" / "keep"));
  EXPECT_EQ(listDir(work_), (std::set<std::string>{"s.json", "out.png"}));
  EXPECT_EQ(listDir(work_ / "out.png"), std::set<std::string>{"keep"});
}

TEST_F(Cli, SuccessfulRenderReplacesTheFileAndLeavesNoTempFile) {
  writeFile(work_ / "out.png", "not a png, about to be replaced");
  Result r = glint("render " + scene("s.json", kSmallScene) + " -o out.png");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(isPng(readFile(work_ / "out.png")));
  EXPECT_EQ(listDir(work_), (std::set<std::string>{"s.json", "out.png"}));
  EXPECT_EQ(fs::status(work_ / "out.png").permissions() & fs::perms::owner_read, fs::perms::owner_read);
}

// --- info -----------------------------------------------------------------------------------------

// --- view (errors only: the window itself is tested under Xvfb in tests/view) ----------------

TEST_F(Cli, ViewWithoutADisplayExits1WithOneLine) {
  const std::string name = scene("small.json", kSmallScene);
  // Without DISPLAY and WAYLAND_DISPLAY, whatever the environment has.
  const Result r = glint("view " + name, "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(OneErrorLine(r));
  EXPECT_NE(r.err.find("view: cannot open a window: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("DISPLAY"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(Cli, ViewChecksTheSceneAndScreenshotDirectoryBeforeOpeningAWindow) {
  Result r = glint("view " + scene("bad.json", kBadScene));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "glint: error: bad.json: /lights/0/spot_cutoff: 95 is outside [0, 90] and is not 180\n");
  r = glint("view missing.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(OneErrorLine(r));
  EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
  r = glint("view " + scene("small.json", kSmallScene) + " --screenshot-dir no/such/dir");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "glint: error: view: the screenshot directory 'no/such/dir' does not exist\n");
}

TEST_F(Cli, InfoPrintsCounts) {
  writeFile(work_ / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  std::string s = scene("info.json", R"({
    "materials": {"red": {"diffuse": [1, 0, 0]}, "blue": {"diffuse": [0, 0, 1]}},
    "lights": [{}, {"position": [0, 4, 0, 1], "spot_cutoff": 30}, {"enabled": false}],
    "objects": [
      {"name": "ball", "shape": {"type": "sphere", "subdivisions": 1}, "material": "red"},
      {"name": "floor", "shape": {"type": "plane", "segments": 2}, "material": "blue", "shading": "phong"},
      {"name": "ico", "shape": {"type": "sphere", "subdivisions": 0, "base": "icosahedron"}},
      {"name": "quad", "shape": {"type": "mesh", "path": "quad.obj", "normals": "face"}}]})");
  Result r = glint("info " + s);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  auto hasLine = [&](const std::string& line) {
    std::istringstream in(r.out);
    std::string l;
    while (std::getline(in, l))
      if (l == line) return true;
    return false;
  };
  EXPECT_TRUE(hasLine("objects: 4")) << r.out;
  EXPECT_TRUE(hasLine("triangles: 46")) << r.out;  // 16 + 8 + 20 + 2
  EXPECT_TRUE(hasLine("lights: 3 (2 enabled)")) << r.out;
  EXPECT_TRUE(hasLine("materials: 2")) << r.out;
  EXPECT_NE(r.out.find("ball: 16 triangles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("floor: 8 triangles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("phong shading, blinn-phong reflection"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("quad: 2 triangles"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("image: 512x512"), std::string::npos) << r.out;
  EXPECT_EQ(listDir(work_), (std::set<std::string>{"info.json", "quad.obj"}));  // info writes nothing
}

TEST_F(Cli, InfoPrintsWorldBounds) {
  writeFile(work_ / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  std::string s = scene("bounds.json", R"({"objects": [
      {"name": "ball", "shape": {"type": "sphere"}, "transform": [{"translate": [0, 1, 0]}]},
      {"name": "quad", "shape": {"type": "mesh", "path": "quad.obj"}, "transform": [{"translate": [2, 0, 0]}]}]})");
  Result r = glint("info " + s);
  ASSERT_EQ(r.code, 0) << r.err;
  // The exact sphere's box, not its tessellation's; the quad moved by (2, 0, 0); their union.
  std::vector<std::string> lines;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  const auto ball = std::find_if(lines.begin(), lines.end(), [](const std::string& l) { return l.rfind("  ball: ", 0) == 0; });
  ASSERT_TRUE(ball != lines.end() && ball + 4 < lines.end()) << r.out;
  EXPECT_EQ(ball[1], "    bounds: [-1, 0, -1] .. [1, 2, 1]");
  EXPECT_EQ(ball[2].rfind("  quad: 2 triangles", 0), 0u) << ball[2];
  EXPECT_EQ(ball[3], "    bounds: [2, 0, 0] .. [3, 1, 0]");
  EXPECT_EQ(ball[4], "bounds: [-1, 0, -1] .. [3, 2, 1]");
}

// --fit: a sphere seen from far away fills 95% of the smaller half-angle. 64x32, fovy 60: the
// silhouette's top is at NDC y = tan(0.95 * 30) / tan(30) = 0.9404, so in the middle column rows 1..30
// (pixel centres at |NDC y| <= 0.906) are the sphere and rows 0 and 31 (0.969) the background.
TEST_F(Cli, RenderFitFramesTheScene) {
  std::string s = scene("far.json", R"({"image": {"width": 64, "height": 32},
      "camera": {"eye": [0, 0, 500], "fovy": 60},
      "objects": [{"shape": {"type": "sphere", "center": [3, 0, 0], "radius": 0.25, "subdivisions": 6},
                   "material": {"emission": [1, 1, 1], "diffuse": [0, 0, 0], "ambient": [0, 0, 0]}}]})");
  Result r = glint("render " + s + " --fit -q -o fit.png");
  ASSERT_EQ(r.code, 0) << r.err;
  const glint::Image im = glint::readPng(work_ / "fit.png");
  ASSERT_EQ(im.width, 64);
  auto lit = [&](int x, int y) { return im.pixel(x, y)[0] > 0; };
  for (int y = 0; y < 32; ++y) EXPECT_EQ(lit(32, y), y >= 1 && y <= 30) << "row " << y;
  for (int y = 0; y < 32; ++y) EXPECT_FALSE(lit(0, y) || lit(63, y)) << "row " << y;  // inside the image

  // Without --fit the far-away sphere is a dot off to the side; the same scene with "fit": true
  // renders as --fit does, also after --width/--height change the aspect.
  std::string f = scene("fit.json", R"({"image": {"width": 64, "height": 32},
      "camera": {"eye": [0, 0, 500], "fovy": 60, "fit": true},
      "objects": [{"shape": {"type": "sphere", "center": [3, 0, 0], "radius": 0.25, "subdivisions": 6},
                   "material": {"emission": [1, 1, 1], "diffuse": [0, 0, 0], "ambient": [0, 0, 0]}}]})");
  ASSERT_EQ(glint("render " + f + " -q -o file.png").code, 0);
  EXPECT_EQ(readFile(work_ / "file.png"), readFile(work_ / "fit.png"));
  ASSERT_EQ(glint("render " + f + " -q --width 32 --height 64 -o tall.png").code, 0);
  ASSERT_EQ(glint("render " + s + " -q --fit --width 32 --height 64 -o tallfit.png").code, 0);
  EXPECT_EQ(readFile(work_ / "tall.png"), readFile(work_ / "tallfit.png"));

  std::string e = scene("empty.json", "{}");
  Result bad = glint("render " + e + " --fit -o x.png");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(OneErrorLine(bad));
  EXPECT_NE(bad.err.find("empty.json: --fit: the scene has no triangles to fit the camera to"), std::string::npos) << bad.err;
}

// --- bench ----------------------------------------------------------------------------------------

// threads= is the number that worked: every core by default (never "threads=0"), else
// render.raster.threads, else --threads; the description line agrees.
TEST_F(Cli, BenchPrintsTheThreadsItUsed) {
  const unsigned hw = std::thread::hardware_concurrency();
  const std::string all = "threads=" + std::to_string(hw == 0 ? 1u : hw) + " ";
  Result r = glint("bench --frames 1 --width 8 --height 8");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out.find("threads=0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("size=8x8 triangles="), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(all + "frames=1"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.rfind("backend=raster " + all.substr(0, all.size() - 1) + "\n", 0), 0u) << r.out;
  std::string s = scene("three.json", R"({"image": {"width": 8, "height": 8}, "render": {"raster": {"threads": 3}}})");
  Result three = glint("bench " + s + " --frames 1");
  ASSERT_EQ(three.code, 0) << three.err;
  EXPECT_NE(three.out.find(" threads=3 frames=1"), std::string::npos) << three.out;
  Result two = glint("bench " + s + " --frames 1 --threads 2");
  EXPECT_NE(two.out.find(" threads=2 frames=1"), std::string::npos) << two.out;
}

// --simd picks the lanes' instruction set (default: the best this CPU has), bench names it, a
// name it does not know is a usage error, and SSE2 and AVX2 render the same bytes.
TEST_F(Cli, SimdPicksTheLanesInstructionSet) {
  Result def = glint("bench --frames 1 --width 8 --height 8");
  ASSERT_EQ(def.code, 0) << def.err;
  EXPECT_NE(def.out.find(std::string(" simd=") + glint::simdName(glint::bestSimd()) + "\n"), std::string::npos) << def.out;
  Result sse2 = glint("bench --frames 1 --width 8 --height 8 --simd sse2");
  ASSERT_EQ(sse2.code, 0) << sse2.err;
  EXPECT_NE(sse2.out.find(" simd=sse2\n"), std::string::npos) << sse2.out;
  Result bad = glint("render --simd avx9 -o bad.png");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(OneErrorLine(bad));
  EXPECT_NE(bad.err.find("--simd"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(work_ / "bad.png"));
  if (!glint::simdSupported(glint::SimdPath::Avx2)) GTEST_SKIP() << "no AVX2 to compare with";
  ASSERT_EQ(glint("render --shading phong --width 96 --height 64 --simd sse2 -q -o a.png").code, 0);
  ASSERT_EQ(glint("render --shading phong --width 96 --height 64 --simd avx2 -q -o b.png").code, 0);
  EXPECT_EQ(readFile(work_ / "a.png"), readFile(work_ / "b.png"));
}

TEST_F(Cli, BenchEndsWithMsPerFrameLine) {
  const std::regex last(R"(ms_per_frame=[0-9]+(\.[0-9]+)? fps=[0-9]+(\.[0-9]+)?)");
  for (std::string args : {std::string("bench --frames 3"), "bench " + scene("s.json", kSmallScene) + " --frames 3 --threads 2 --shading phong"}) {
    SCOPED_TRACE(args);
    Result r = glint(args);
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_FALSE(r.out.empty());
    ASSERT_EQ(r.out.back(), '\n');
    std::string body = r.out.substr(0, r.out.size() - 1);
    std::string lastLine = body.substr(body.rfind('\n') == std::string::npos ? 0 : body.rfind('\n') + 1);
    EXPECT_TRUE(std::regex_match(lastLine, last)) << "last line: \"" << lastLine << "\"";
    EXPECT_NE(r.out.find("frames=3"), std::string::npos) << r.out;
  }
  EXPECT_EQ(listDir(work_), std::set<std::string>{"s.json"});  // bench writes no image
}

// --- compare --------------------------------------------------------------------------------------

class CliCompare : public Cli {
protected:
  void SetUp() override {
    Cli::SetUp();
    glint::Image a(4, 4);
    for (std::size_t i = 0; i < a.rgba.size(); i += 4) {
      a.rgba[i] = 10;
      a.rgba[i + 1] = 20;
      a.rgba[i + 2] = 30;
      a.rgba[i + 3] = 255;
    }
    glint::Image b = a;
    b.pixel(1, 2)[0] = 15;  // one pixel's red channel off by 5
    glint::Image c(5, 4);
    glint::writePng(work_ / "a.png", a);
    glint::writePng(work_ / "a2.png", a);
    glint::writePng(work_ / "b.png", b);
    glint::writePng(work_ / "c.png", c);
  }
};

TEST_F(CliCompare, IdenticalImagesExit0) {
  Result r = glint("compare a.png a2.png");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("mean_abs=0.0000 max_abs=0 psnr=inf"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("images match"), std::string::npos) << r.out;
}

TEST_F(CliCompare, DifferentImagesExit1WithMeanAndMax) {
  Result r = glint("compare a.png b.png");
  EXPECT_EQ(r.code, 1);
  // 5 levels in one channel of 16 pixels x 4 channels: mean 5/64.
  EXPECT_NE(r.out.find("mean_abs=0.0781 max_abs=5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("fraction_over=0.062500 pixels_over=1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("images differ"), std::string::npos) << r.out;
}

TEST_F(CliCompare, ToleranceAdmitsSmallDifferences) {
  EXPECT_EQ(glint("compare a.png b.png --tolerance 5").code, 0);
  EXPECT_EQ(glint("compare a.png b.png --tolerance 4").code, 1);
  EXPECT_EQ(glint("compare b.png a.png --tolerance 255").code, 0);
  // Or a fraction of pixels over the tolerance.
  EXPECT_EQ(glint("compare a.png b.png --max-fraction 0.0625").code, 0);
  EXPECT_EQ(glint("compare a.png b.png --max-fraction 0.06").code, 1);
}

// --preset mesa: 3/255, 1% of pixels, mean 0.5/255 (tests/mesa/differential_test.cpp).
TEST_F(CliCompare, MesaPresetIsTheDifferentialSuitesLimits) {
  glint::Image a(20, 20);
  for (std::uint8_t& v : a.rgba) v = 100;
  glint::Image oneOff = a, oneChannel = a, allOff = a;
  oneOff.pixel(3, 4)[1] = 105;  // 1 pixel of 400 (0.25%) off by 5: mean 5 / 1600
  for (int i = 0; i < 4; ++i) oneChannel.pixel(i, 0)[0] = 110;  // 4 of 400 = 1%: at the limit
  oneChannel.pixel(4, 0)[0] = 110;                              // 5 of 400 = 1.25%: over it
  for (std::size_t i = 0; i < allOff.rgba.size(); i += 4)       // every pixel off by 1 in r, g, b: within
    for (int c = 0; c < 3; ++c) allOff.rgba[i + std::size_t(c)] = 101;  // 3 levels, but mean 0.75 > 0.5
  glint::writePng(work_ / "big.png", a);
  glint::writePng(work_ / "one.png", oneOff);
  glint::writePng(work_ / "five.png", oneChannel);
  glint::writePng(work_ / "all.png", allOff);

  Result r = glint("compare big.png one.png --preset mesa");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("tolerance=3 max_fraction=0.01 max_mean=0.5\nimages match"), std::string::npos) << r.out;
  EXPECT_EQ(glint("compare big.png one.png").code, 1);  // the defaults: exact
  EXPECT_EQ(glint("compare big.png five.png --preset mesa").code, 1);
  Result all = glint("compare big.png all.png --preset mesa");
  EXPECT_EQ(all.code, 1);
  EXPECT_NE(all.out.find("mean_abs=0.7500 max_abs=1"), std::string::npos) << all.out;
  EXPECT_NE(all.out.find("pixels_over=0 "), std::string::npos) << all.out;
  EXPECT_EQ(glint("compare big.png all.png --tolerance 3").code, 0);  // no mean limit without the preset
  // An option beside the preset wins.
  EXPECT_EQ(glint("compare big.png all.png --preset mesa --max-mean 0.75").code, 0);
  EXPECT_EQ(glint("compare big.png five.png --preset mesa --max-fraction 0.0125").code, 0);
  Result bad = glint("compare big.png one.png --preset strict");
  EXPECT_EQ(bad.code, 2);
  EXPECT_TRUE(OneErrorLine(bad));
}

TEST_F(CliCompare, HelpShowsEveryDefault) {
  Result r = glint("compare --help");
  ASSERT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("(0..255 levels) that still counts as equal (default 0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("over the tolerance (default 0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(default: no limit)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--tolerance 3 --max-fraction 0.01 --max-mean 0.5"), std::string::npos) << r.out;
}

TEST_F(CliCompare, SizeMismatchAndUnreadableFilesExit1) {
  Result r = glint("compare a.png c.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(OneErrorLine(r));
  EXPECT_NE(r.err.find("4x4"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("5x4"), std::string::npos) << r.err;
  r = glint("compare a.png missing.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(OneErrorLine(r));
  EXPECT_NE(r.err.find("missing.png"), std::string::npos) << r.err;
  writeFile(work_ / "text.png", "hello");
  r = glint("compare a.png text.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(OneErrorLine(r));
}

TEST_F(CliCompare, RendersCompareThroughTheCommand) {
  ASSERT_EQ(glint("render --width 96 --height 54 -o x.png").code, 0);
  ASSERT_EQ(glint("render --width 96 --height 54 -o y.png --shading flat").code, 0);
  EXPECT_EQ(glint("compare x.png x.png").code, 0);
  Result r = glint("compare x.png y.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("images differ"), std::string::npos) << r.out;
}

// --- help -----------------------------------------------------------------------------------------

TEST_F(Cli, HelpForEachSubcommandExits0) {
  struct Case {
    const char* args;
    std::vector<const char*> mentions;
  } cases[] = {
      {"--help", {"render", "info", "bench", "compare"}},
      {"-h", {"render"}},
      {"render --help", {"--output", "--shading", "--width", "--height", "--threads"}},
      {"info --help", {"SCENE"}},
      {"bench --help", {"--frames", "--threads", "--shading"}},
      {"compare --help", {"--tolerance"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    Result r = glint(c.args);
    EXPECT_EQ(r.code, 0) << r.err;
    for (const char* m : c.mentions) EXPECT_NE(r.out.find(m), std::string::npos) << m << " not in:\n" << r.out;
  }
  EXPECT_TRUE(listDir(work_).empty());
  EXPECT_EQ(glint("--version").code, 0);
}

// --- determinism ------------------------------------------------------------------------------------

TEST_F(Cli, ThreadCountDoesNotChangeTheImage) {
  for (std::string sceneArg : {std::string(""), source("scenes/materials.json"), source("scenes/spotlights.json")}) {
    SCOPED_TRACE(sceneArg.empty() ? "default scene" : sceneArg);
    std::string one;
    for (int threads : {1, 2, 3}) {
      std::string out = "t" + std::to_string(threads) + ".png";
      Result r = glint("render " + sceneArg + " --threads " + std::to_string(threads) + " -o " + out);
      ASSERT_EQ(r.code, 0) << r.err;
      std::string bytes = readFile(work_ / out);
      ASSERT_TRUE(isPng(bytes));
      if (threads == 1)
        one = bytes;
      else
        EXPECT_TRUE(bytes == one) << out << " differs from the single-threaded render";
    }
  }
}

// render.polygon_mode is the rasterizer's: the ray and radiosity backends warn once and draw the
// surfaces filled; raster draws it without a word; a bad value is one error line naming the key.
TEST_F(Cli, PolygonModeWarnsOnceOnTheRayBackends) {
  const std::string s = scene("pm.json", R"({"image": {"width": 16, "height": 12}, "render": {"polygon_mode": "line"},
    "lights": [{"position": [0, 0, 1, 0]}], "objects": [{"shape": {"type": "sphere", "subdivisions": 1}}]})");
  Result raster = glint("render " + s + " -o pm.png");
  EXPECT_EQ(raster.code, 0) << raster.err;
  EXPECT_EQ(raster.err, "");
  Result trace = glint("render " + s + " --backend trace -o pm.png");
  EXPECT_EQ(trace.code, 0) << trace.err;
  EXPECT_EQ(trace.err, "glint: warning: the trace backend ignores render.polygon_mode (only raster and gl apply it)\n");
  const std::string bad = scene("bad.json", R"({"render": {"polygon_mode": {"front": "wire"}}})");
  Result r = glint("render " + bad + " -o pm.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(OneErrorLine(r));
  EXPECT_NE(r.err.find("bad.json: /render/polygon_mode/front: \"wire\" is not one of"), std::string::npos) << r.err;
}

// glint info says which colour material each object gets and where its colour comes from; an
// unused set of vertex colours is a warning on load, and the ray backends say they ignore them.
TEST_F(Cli, ColourMaterialInInfoAndWarnings) {
  const std::string box = (kSourceDir / "scenes" / "models" / "color_box.gltf").string();
  const std::string sphere = (kSourceDir / "scenes" / "models" / "color_sphere.obj").string();
  Result r = glint("info " + scene("cm.json", R"({"objects": [{"shape": {"type": "mesh", "path": ")" + box + R"("}},
      {"shape": {"type": "plane"}, "color_material": {"mode": "specular", "face": "back"}, "color": [0.5, 0.25, 1]}]})"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("colour material: ambient_and_diffuse; colour: the mesh's vertex colours"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("colour material: specular (back); colour: constant [0.5, 0.25, 1, 1]"), std::string::npos) << r.out;
  EXPECT_EQ(r.err, "");
  r = glint("info " + scene("unused.json", R"({"objects": [{"name": "ball", "shape": {"type": "mesh", "path": ")" + sphere + R"("}}]})"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("object \"ball\": its mesh has vertex colours, which are not drawn without colour material"), std::string::npos)
      << r.err;
  r = glint("render " + scene("trace.json", R"({"objects": [{"name": "box", "shape": {"type": "mesh", "path": ")" + box +
                                              R"("}}]})") + " --backend trace --width 16 --height 16 -o t.png");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("the trace backend ignores colour material"), std::string::npos) << r.err;
}

TEST_F(Cli, TexturesInInfoAndTheRayBackendsWarning) {
  const std::string glb = (kSourceDir / "scenes" / "models" / "textured_box.glb").string();
  const std::string checker = (kSourceDir / "scenes" / "models" / "checker.png").string();
  const std::string file = scene("tex.json", R"({"objects": [{"name": "box", "shape": {"type": "mesh", "path": ")" + glb + R"("}},
      {"name": "floor", "shape": {"type": "plane"}, "material": {"texture": {"path": ")" + checker +
                                                  R"(", "env": "decal", "wrap": ["repeat", "clamp_to_edge"]}}},
      {"name": "ball", "shape": {"type": "mesh", "path": ")" + (kSourceDir / "tests" / "mesa" / "scenes" / "box.obj").string() +
                                                  R"("}, "material": {"texture": ")" + checker + R"("}}]})");
  Result r = glint("info " + file);
  EXPECT_EQ(r.code, 0) << r.err;
  // Three textures: the glb's embedded image (64x64: 7 levels) and the checker (256x256: 9 levels), used twice.
  EXPECT_NE(r.out.find("textures: 2\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("textured_box.glb#images/0 (linear): 64x64, 7 mipmap levels; used by box/box (base colour map, linear_mipmap_linear/linear, repeat)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("checker.png: 256x256, 9 mipmap levels; used by floor (decal, linear_mipmap_linear/linear, "
                       "repeat/clamp_to_edge); ball (modulate, linear_mipmap_linear/linear, repeat, no texture coordinates: "
                       "sampled at (0, 0))"),
            std::string::npos)
      << r.out;
  r = glint("render " + file + " --backend trace --width 16 --height 16 -o t.png");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("the trace backend ignores textures (object \"box/box\" and any others; only raster and gl apply them)"),
            std::string::npos)
      << r.err;
}

TEST_F(Cli, EveryExampleSceneRenders) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kSourceDir / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    SCOPED_TRACE(entry.path().string());
    Result r = glint("render " + quote(entry.path().string()) + " --width 160 --height 120 -o example.png");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
  }
  EXPECT_GE(count, 5);
}

}  // namespace
