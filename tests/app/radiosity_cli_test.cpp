// `glint radiosity SCENE -o FILE` and `glint render --solution FILE`, run as a user runs them: a
// saved solution draws the same bytes as solving in the render; errors are one line naming the
// file and the setting, and leave the output alone.
#include <gtest/gtest.h>

#include "../test_util.h"

#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;
using Result = ::glint::testing::CommandResult;
using ::glint::testing::readFile;

class RadiosityCli : public ::testing::Test {
protected:
  void SetUp() override {
    root_ = ::glint::testing::freshDir();
    work_ = root_ / "work";
    fs::create_directories(work_);
    fs::copy_file(fs::path(GLINT_SOURCE_DIR) / "scenes" / "models" / "cornell-box.obj", work_ / "cornell-box.obj");
    fs::copy_file(fs::path(GLINT_SOURCE_DIR) / "scenes" / "models" / "cornell-box.mtl", work_ / "cornell-box.mtl");
  }
  Result glint(const std::string& args) const {
    const std::string cmd = "cd " + ::glint::testing::shellQuote(work_.string()) + " && " + ::glint::testing::shellQuote(GLINT_BINARY) +
                            " " + args + " </dev/null";
    return ::glint::testing::runShell(cmd, root_ / "stdout.txt", root_ / "stderr.txt");
  }
  std::string scene(const std::string& name, const std::string& radiosity) const {
    ::glint::testing::writeFile(work_ / name, R"({
  "image": {"width": 40, "height": 40},
  "camera": {"eye": [278, 273, -800], "center": [278, 273, 0], "fovy": 39.3, "near": 10, "far": 3000},
  "render": {"backend": "radiosity", "radiosity": )" + radiosity + R"(},
  "objects": [{"shape": {"type": "mesh", "path": "cornell-box.obj", "normals": "face"}}]
})");
    return name;
  }
  fs::path root_, work_;
};

TEST_F(RadiosityCli, ASavedSolutionDrawsTheSameBytes) {
  const std::string s = scene("s.json", R"({"patch_size": 150})");
  for (const char* file : {"solution.json", "solution.bin"}) {
    const Result solve = glint(std::string("radiosity ") + s + " -o " + file + " --quiet");
    ASSERT_EQ(solve.code, 0) << solve.err;
    EXPECT_EQ(solve.err, "");
    ASSERT_TRUE(fs::exists(work_ / file));
    const Result drawn = glint(std::string("render ") + s + " --solution " + file + " -o drawn.png -q");
    ASSERT_EQ(drawn.code, 0) << drawn.err;
    const Result direct = glint("render " + s + " -o direct.png -q");
    ASSERT_EQ(direct.code, 0) << direct.err;
    EXPECT_EQ(readFile(work_ / "drawn.png"), readFile(work_ / "direct.png")) << file;
  }
}

TEST_F(RadiosityCli, ProgressLinesOnStderrUnlessQuiet) {
  const std::string s = scene("s.json", R"({"patch_size": 200})");
  const Result r = glint("radiosity " + s + " -o out.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("glint: radiosity: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("of the emitted power left"), std::string::npos) << r.err;
}

TEST_F(RadiosityCli, SettingsErrorsNameTheFileAndTheField) {
  const Result bad = glint("render " + scene("bad.json", R"({"solver": "jacobi"})") + " -o x.png");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("/render/radiosity/solver"), std::string::npos) << bad.err;
  // Too many patches for a dense matrix: refused before any work, naming patch_size.
  const Result big = glint("render " + scene("big.json", R"({"patch_size": 1})") + " -o x.png -q");
  EXPECT_EQ(big.code, 2) << big.err;
  EXPECT_NE(big.err.find("big.json: render/radiosity/patch_size: "), std::string::npos) << big.err;
  EXPECT_FALSE(fs::exists(work_ / "x.png"));
  const Result missing = glint("render " + scene("s.json", "{}") + " --solution nowhere.bin -o x.png");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("nowhere.bin"), std::string::npos) << missing.err;
  const Result wrong = glint("render " + scene("s.json", "{}") + " --solution nowhere.bin --backend path -o x.png");
  EXPECT_EQ(wrong.code, 2) << wrong.err;
  EXPECT_FALSE(fs::exists(work_ / "x.png"));
}

}  // namespace
