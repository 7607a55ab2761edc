// Helpers shared by the unit tests.
#pragma once
#include <glint/renderer.h>

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace glint::testing {

// Render options with only the thread count set.
inline RenderOptions withThreads(int threads) {
  RenderOptions o;
  o.threads = threads;
  return o;
}

// A fresh, empty directory under GoogleTest's temp dir, named after the running test, so tests run
// in parallel (ctest -j) never share files.
inline std::filesystem::path freshDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                              (std::string("glint_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The names of the entries of a directory, sorted.
inline std::set<std::string> listDir(const std::filesystem::path& dir) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// The scene files (*.json) in dir, sorted by path.
inline std::vector<std::filesystem::path> sceneFiles(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

inline void writeFile(const std::filesystem::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A shell command's exit status (-1 when it did not exit normally) and what it wrote.
struct CommandResult {
  int code = -1;
  std::string out, err;
};

// `s` as one word for the shell, in single quotes.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `command` through the shell with stdout and stderr redirected to the two files, then
// reads them.
inline CommandResult runShell(const std::string& command, const std::filesystem::path& outFile,
                              const std::filesystem::path& errFile) {
  const std::string cmd = command + " >" + shellQuote(outFile.string()) + " 2>" + shellQuote(errFile.string());
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(outFile);
  r.err = readFile(errFile);
  return r;
}

}  // namespace glint::testing
