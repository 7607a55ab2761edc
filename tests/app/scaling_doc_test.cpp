// docs/SCALING.md's recipes, run as written there: the GNU parallel one on this machine's cores
// (Debian's `parallel`, which the README's test command installs), and the Slurm job array with a
// stand-in `sbatch` that runs each array task in turn, as Slurm would set its variables.
#include <gtest/gtest.h>

#include "../test_util.h"

#include <filesystem>
#include <string>
#include <string_view>

namespace {

namespace fs = std::filesystem;

using Result = ::glint::testing::CommandResult;
using ::glint::testing::readFile;
using ::glint::testing::shellQuote;

// The commands between <!-- test:NAME --> and <!-- /test:NAME --> in docs/SCALING.md, without
// the code fence.
std::string docBlock(const std::string& name) {
  const std::string doc = readFile(fs::path(GLINT_SOURCE_DIR) / "docs" / "SCALING.md");
  const std::string open = "<!-- test:" + name + " -->\n```sh\n", close = "```\n<!-- /test:" + name + " -->";
  const std::size_t begin = doc.find(open);
  if (begin == std::string::npos) return "";
  const std::size_t end = doc.find(close, begin);
  if (end == std::string::npos) return "";
  return doc.substr(begin + open.size(), end - begin - open.size());
}

constexpr std::string_view kScene = R"({
  "image": {"width": 64, "height": 40, "background": [0.1, 0.1, 0.2, 1]},
  "lights": [{"position": [1, 1, 1, 0]}, {"position": [0, 2, 1, 1], "diffuse": [1, 0.5, 0.2, 1]}],
  "objects": [{"shape": {"type": "sphere", "subdivisions": 3}, "shading": "phong",
               "material": {"diffuse": [0.2, 0.6, 0.9], "specular": [1, 1, 1], "shininess": 30}}]
})";

class ScalingDoc : public ::testing::Test {
protected:
  void SetUp() override {
    root_ = ::glint::testing::freshDir();
    work_ = root_ / "work";
    fs::create_directories(work_ / "home");
    fs::create_directories(work_ / "bin");
    ::glint::testing::writeFile(work_ / "scene.json", kScene);
  }

  // `script` through bash -euo pipefail in the work directory, with this build's glint first on
  // PATH (as `glint`) and the extra environment `env`.
  Result shell(const std::string& script, const std::string& env = "") const {
    const std::string path = (work_ / "bin").string() + ":" + fs::path(GLINT_BINARY).parent_path().string();
    const std::string cmd = "cd " + shellQuote(work_.string()) + " && env PATH=" + shellQuote(path) + ":\"$PATH\" " + env +
                            " bash -euo pipefail -c " + shellQuote(script) + " </dev/null";
    return ::glint::testing::runShell(cmd, root_ / "stdout.txt", root_ / "stderr.txt");
  }

  // The reference: the whole frame from one glint render.
  void renderWhole() const {
    const Result r = shell("glint render scene.json -o whole.exr");
    ASSERT_EQ(r.code, 0) << r.err;
  }

  fs::path root_, work_;
};

TEST_F(ScalingDoc, GnuParallelRecipeMergesToTheWholeFrame) {
  const Result which = shell("command -v parallel && parallel --version | head -n 1");
  ASSERT_EQ(which.code, 0) << "GNU parallel is not installed: apt-get install parallel "
                              "(the README's test command installs it; this test runs docs/SCALING.md's recipe)";
  ASSERT_NE(which.out.find("GNU parallel"), std::string::npos)
      << "`parallel` is not GNU parallel (moreutils' has the same name): apt-get install parallel\n" << which.out;
  const std::string recipe = docBlock("parallel");
  ASSERT_NE(recipe, "") << "docs/SCALING.md has no <!-- test:parallel --> block";
  ASSERT_NE(recipe.find("parallel glint render scene.json --tile {}/8"), std::string::npos) << recipe;
  renderWhole();
  // --will-cite through $PARALLEL (its default options), so the recipe runs as written; HOME
  // keeps GNU parallel's ~/.parallel in the scratch directory.
  const Result r = shell(recipe, "PARALLEL=--will-cite HOME=" + shellQuote((work_ / "home").string()));
  ASSERT_EQ(r.code, 0) << recipe << "\nstdout: " << r.out << "\nstderr: " << r.err;
  for (int i = 1; i <= 8; ++i) EXPECT_TRUE(fs::exists(work_ / ("part-" + std::to_string(i) + ".exr"))) << i;
  EXPECT_EQ(readFile(work_ / "out.exr"), readFile(work_ / "whole.exr"));
}

// A stand-in for sbatch: a batch script runs once per index of its #SBATCH --array=FIRST-LAST,
// with the variables Slurm sets, and `--wrap CMD` runs CMD; --parsable prints a job id.
constexpr std::string_view kFakeSbatch = R"(#!/bin/bash
set -euo pipefail
wrap= script= cpus=1
while [ $# -gt 0 ]; do
  case "$1" in
    --wrap) wrap=$2; shift ;;
    --wrap=*) wrap=${1#--wrap=} ;;
    --dependency=afterok:*) [ -f "job-${1#--dependency=afterok:}.ok" ] || { echo "sbatch: dependency not met" >&2; exit 1; } ;;
    -*) ;;
    *) script=$1 ;;
  esac
  shift
done
if [ -n "$wrap" ]; then bash -c "$wrap"; echo "Submitted batch job 2"; exit 0; fi
range=$(sed -n 's/^#SBATCH --array=//p' "$script")
cpus=$(sed -n 's/^#SBATCH --cpus-per-task=//p' "$script")
first=${range%-*} last=${range#*-}
for ((i = first; i <= last; i++)); do
  SLURM_ARRAY_JOB_ID=1 SLURM_ARRAY_TASK_ID=$i SLURM_ARRAY_TASK_COUNT=$((last - first + 1)) \
    SLURM_ARRAY_TASK_MIN=$first SLURM_ARRAY_TASK_MAX=$last SLURM_CPUS_PER_TASK=$cpus \
    bash "$script" > "tile-1_$i.log" 2>&1
done
touch job-1.ok
echo 1
)";

TEST_F(ScalingDoc, SlurmArrayScriptAndDependentMergeMergeToTheWholeFrame) {
  const std::string batch = docBlock("slurm-array"), submit = docBlock("slurm-submit");
  ASSERT_NE(batch, "") << "docs/SCALING.md has no <!-- test:slurm-array --> block";
  ASSERT_NE(submit, "") << "docs/SCALING.md has no <!-- test:slurm-submit --> block";
  ASSERT_NE(batch.find("#SBATCH --array=1-16\n"), std::string::npos) << batch;
  ::glint::testing::writeFile(work_ / "render-tiles.sbatch", batch);
  ::glint::testing::writeFile(work_ / "bin" / "sbatch", kFakeSbatch);
  fs::permissions(work_ / "bin" / "sbatch", fs::perms::owner_all);
  renderWhole();
  const Result r = shell(submit);
  ASSERT_EQ(r.code, 0) << submit << "\nstdout: " << r.out << "\nstderr: " << r.err;
  for (int i = 1; i <= 16; ++i) {
    EXPECT_TRUE(fs::exists(work_ / ("part-" + std::to_string(i) + ".exr"))) << i;
    EXPECT_EQ(readFile(work_ / ("tile-1_" + std::to_string(i) + ".log")), "") << i;  // no progress bar in logs
  }
  EXPECT_EQ(readFile(work_ / "frame.exr"), readFile(work_ / "whole.exr"));
}

}  // namespace
