// The hostile inputs of the hardening issue, one test per class (docs/ROBUSTNESS.md lists which
// test holds which class), run through the real binary: each ends in a one-line error and the
// documented exit code, never a crash, a hang, a runaway allocation or a clobbered file.
#include <glint/image.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include "../test_util.h"

#include <algorithm>
#include <filesystem>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using Result = ::glint::testing::CommandResult;
using ::glint::testing::readFile;
using ::glint::testing::shellQuote;
using ::glint::testing::writeFile;

class Hostile : public ::testing::Test {
protected:
  void SetUp() override { work_ = ::glint::testing::freshDir(); }
  // glint with `args` in the work directory, under `timeout` so that a hang fails the test (exit
  // 124) instead of stalling the suite.
  Result glint(const std::string& args) const {
    const std::string cmd = "cd " + shellQuote(work_.string()) + " && timeout 60 " + shellQuote(GLINT_BINARY) +
                            " " + args + " </dev/null";
    return ::glint::testing::runShell(cmd, work_.parent_path() / (work_.filename().string() + ".out"),
                                      work_.parent_path() / (work_.filename().string() + ".err"));
  }
  std::string file(const std::string& name, const std::string& text) const {
    writeFile(work_ / name, text);
    return name;
  }
  fs::path work_;
};

// One line on stderr, "glint: error: " + `start`..., and the exit code.
::testing::AssertionResult FailsWith(const Result& r, int code, const std::string& start) {
  const std::string want = "glint: error: " + start;
  if (r.code != code) return ::testing::AssertionFailure() << "exit " << r.code << " (want " << code << "): " << r.err;
  if (r.err.rfind(want, 0) != 0) return ::testing::AssertionFailure() << "stderr \"" << r.err << "\" does not start with \"" << want << "\"";
  if (std::count(r.err.begin(), r.err.end(), '\n') != 1 || r.err.back() != '\n')
    return ::testing::AssertionFailure() << "stderr is not one line: \"" << r.err << "\"";
  return ::testing::AssertionSuccess();
}

// Class 1: a shape with 80,000 nested arrays overflowed the stack while its cache key was made.
TEST_F(Hostile, DeepNestingIsAnErrorNotAStackOverflow) {
  const std::string junk = std::string(80000, '[') + std::string(80000, ']');
  const std::string s = file("deep.json", R"({"objects":[{"shape":{"type":"sphere","junk":)" + junk + "}}]}");
  EXPECT_TRUE(FailsWith(glint("render " + s), 2, "deep.json: /objects/0/shape/junk/0/0/0/"));
  EXPECT_NE(glint("info " + s).err.find("the JSON nests deeper than 256 levels"), std::string::npos);
}

// Classes 3 and 4: FIFOs and devices as inputs are refused at once, without blocking or reading.
TEST_F(Hostile, InputsMustBeRegularFiles) {
  ASSERT_EQ(::mkfifo((work_ / "fifo").c_str(), 0644), 0);
  EXPECT_TRUE(FailsWith(glint("render fifo"), 2, "fifo: is a FIFO, not a regular file"));
  EXPECT_TRUE(FailsWith(glint("info /dev/urandom"), 2, "/dev/urandom: is a character device, not a regular file"));
  EXPECT_TRUE(FailsWith(glint("render /dev/zero"), 2, "/dev/zero: is a character device, not a regular file"));
  EXPECT_TRUE(FailsWith(glint("render ."), 2, ".: is a directory, not a scene file"));
  fs::create_symlink("/dev/zero", work_ / "zero.obj");
  const std::string mesh = file("mesh.json", R"({"objects": [{"shape": {"type": "mesh", "path": "zero.obj"}}]})");
  EXPECT_TRUE(FailsWith(glint("render " + mesh), 2, "./zero.obj: is a character device, not a regular file"));
  fs::create_symlink("fifo", work_ / "fifo.obj");
  const std::string fifoObj = file("fifoobj.json", R"({"objects": [{"shape": {"type": "mesh", "path": "fifo.obj"}}]})");
  EXPECT_TRUE(FailsWith(glint("render " + fifoObj), 2, "./fifo.obj: is a FIFO, not a regular file"));
  ASSERT_EQ(glint("render --width 8 --height 8 -o a.png").code, 0);
  EXPECT_TRUE(FailsWith(glint("compare a.png fifo"), 1, "fifo: is a FIFO, not a regular file"));
}

// Class 5: a render that would need unbounded binning memory ends in a one-line error, exit 1
// (an allocation failing in a worker thread reaches main too: ParallelFor's tests).
TEST_F(Hostile, HugeBinningIsAnErrorNotAnAbort) {
  std::string objects;
  for (int i = 0; i < 5000; ++i)  // 10,000 triangles, each over all 65,536 tiles
    objects += std::string(i ? "," : "") + R"({"shape": {"type": "plane", "size": [100, 100]}})";
  const std::string s = file("planes.json", R"({"image": {"width": 16384, "height": 16384}, "camera": {"eye": [0, 0, 1]},
      "objects": [)" + objects + "]}");
  // (No ulimit -v here: the sanitizer build reserves terabytes of address space.)
  const Result r = glint("render " + s + " -o out.png");
  EXPECT_TRUE(FailsWith(r, 1, "the scene's triangles overlap the image's 64x64 tiles more than 268435456 times"));
  EXPECT_FALSE(fs::exists(work_ / "out.png"));
}

// Class 7: 80,000 materials parse in one linear pass (the callback parser took 50 s here).
TEST_F(Hostile, ManyMaterialsParse) {
  std::string materials;
  for (int i = 0; i < 80000; ++i) materials += std::string(i ? "," : "") + "\"m" + std::to_string(i) + "\":{}";
  const std::string s = file("materials.json", R"({"materials": {)" + materials + "}}");
  const Result r = glint("info " + s);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("materials: 80000\n"), std::string::npos);
}

// Class 9: numbers tinyobjloader cannot read (it overflows while accumulating digits) are refused
// with their line, before it reads them as inf or NaN.
TEST_F(Hostile, ModelNumbersThatTinyobjloaderMisreadsAreRefused) {
  file("v.obj", "v -1" + std::string(400, '0') + "e-400 -1 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string v = file("v.json", R"({"objects": [{"shape": {"type": "mesh", "path": "v.obj"}}]})");
  EXPECT_TRUE(FailsWith(glint("render " + v), 2, "./v.obj: line 1: a number of 407 characters (at most 100)"));
  file("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
  file("m.mtl", "newmtl a\nKd 0." + std::string(499, '0') + "1e500 0.5 0.5\n");
  const std::string m = file("m.json", R"({"objects": [{"shape": {"type": "mesh", "path": "m.obj"}}]})");
  EXPECT_TRUE(FailsWith(glint("render " + m), 2, "./m.mtl: line 2: a number of 506 characters (at most 100)"));
}

// Class 10: a w that sends a vertex to infinity, and projections that overflow, are scene errors;
// depth ranges past float precision warn.
TEST_F(Hostile, DegenerateGeometryAndProjections) {
  file("w.obj", "v 1 0 0 1e-40\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string w = file("w.json", R"({"objects": [{"shape": {"type": "mesh", "path": "w.obj"}}]})");
  EXPECT_TRUE(FailsWith(glint("render " + w), 2, "./w.obj: line 1: the vertex divided by its w (1e-40) is out of range"));
  const std::string fovy = file("fovy.json", R"({"camera": {"fovy": 1e-40}})");
  EXPECT_TRUE(FailsWith(glint("render " + fovy), 2, "fovy.json: /camera/fovy: 1e-40 degrees is too narrow"));
  const std::string aspect = file("aspect.json", R"({"camera": {"aspect": 1e-30}})");
  EXPECT_TRUE(FailsWith(glint("render " + aspect), 2, "aspect.json: /camera/aspect: 1e-30 makes the projection overflow"));
  const std::string plane = file("plane.json", R"({"objects": [{"shape": {"type": "plane", "size": [3e38, 1]}}]})");
  EXPECT_TRUE(FailsWith(glint("render " + plane), 2, "plane.json: /objects/0/shape/size/0: 3e+38 is out of range"));
  const std::string eye = file("eye.json", R"({"camera": {"eye": [1e20, 0, 0]}})");
  EXPECT_TRUE(FailsWith(glint("render " + eye), 2, "eye.json: /camera/eye/0: 1e+20 is out of range"));
  const std::string depth = file("depth.json", R"({"image": {"width": 16, "height": 16}, "camera": {"near": 1e-30, "far": 1e30},
      "objects": [{"shape": {"type": "cube"}}]})");
  const Result r = glint("render " + depth + " -o d.png");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "glint: warning: depth.json: /camera/far: far / near = 1e+60: beyond about 1.68e-23 (1.68e+07 times near) "
                   "every depth rounds to the clear depth and nothing is drawn there\n");
}

// Class 11: outputs that are devices are written through (never replaced by a file), links are
// written through to their target.
TEST_F(Hostile, OutputsToDevicesAndLinks) {
  EXPECT_EQ(glint("render --width 8 --height 8 -o /dev/null").code, 0);
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  if (fs::exists("/dev/full")) {
    EXPECT_TRUE(FailsWith(glint("render --width 8 --height 8 -o /dev/full"), 1, "/dev/full: write failed"));
  }
  fs::create_symlink("target.png", work_ / "link.png");
  ASSERT_EQ(glint("render --width 8 --height 8 -o link.png").code, 0);
  EXPECT_TRUE(fs::is_symlink(work_ / "link.png"));
  EXPECT_EQ(glint::readPng(work_ / "target.png").width, 8);
  ASSERT_EQ(::mkfifo((work_ / "fifo.png").c_str(), 0644), 0);
  EXPECT_TRUE(FailsWith(glint("render --width 8 --height 8 -o fifo.png"), 1, "fifo.png: is a FIFO"));
}

// Class 13 and the smaller ones: what a message quotes is printed whole (NUL bytes), escaped
// (control bytes, invalid UTF-8), within 2,000 characters, and numbers as written.
TEST_F(Hostile, MessagesQuoteInputSafely) {
  const std::string nul = file("nul.json", R"({"image": {"a\u0000b": 1}})");  // a NUL byte in a key
  EXPECT_TRUE(FailsWith(glint("render " + nul), 2, R"(nul.json: /image/a\x00b: unknown key "a\x00b")"));
  // A file name that is not UTF-8 (a Latin-1 byte), beside one that is.
  EXPECT_TRUE(FailsWith(glint("render " + shellQuote("\xff\xc3\xa9.json")), 2, "\\xff\xc3\xa9.json: no such file"));
  const std::string longKey(100000, 'k');
  const std::string big = file("long.json", R"({"image": {")" + longKey + R"(": 1}})");
  const Result r = glint("render " + big);
  EXPECT_EQ(r.code, 2);
  EXPECT_LT(r.err.size(), 2100u);
  EXPECT_NE(r.err.find(" more bytes)\n"), std::string::npos) << r.err.substr(0, 100);
  const std::string width = file("width.json", R"({"image": {"width": 18446744073709551615}})");
  EXPECT_TRUE(FailsWith(glint("render " + width), 2, "width.json: /image/width: 18446744073709551615 is outside [1, 16384]"));
}

}  // namespace
