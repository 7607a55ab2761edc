// Output files (docs/ROBUSTNESS.md, "outputs"): replaced atomically with their permission bits,
// symbolic links written through to their target, character devices written through, other
// special files refused, long names, and no temporary file left by a signal during the write.
#include <glint/error.h>

#include "io/atomic_file.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <set>
#include <sys/stat.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using glint::testing::freshDir;
using glint::testing::listDir;
using glint::testing::readFile;

std::vector<unsigned char> bytes(const std::string& s) { return {s.begin(), s.end()}; }


std::string errorOf(const fs::path& path, const std::string& text = "x") {
  try {
    glint::writeFileAtomically(path, bytes(text));
  } catch (const glint::Error& e) {
    EXPECT_EQ(e.kind(), glint::ErrorKind::Io);
    return e.what();
  }
  return "<no error>";
}

TEST(AtomicFile, ReplacingKeepsThePermissionBits) {
  const fs::path dir = freshDir();
  glint::writeFileAtomically(dir / "new.txt", bytes("one"));
  struct stat st {};
  ASSERT_EQ(::stat((dir / "new.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0644u);
  ASSERT_EQ(::chmod((dir / "new.txt").c_str(), 0600), 0);
  glint::writeFileAtomically(dir / "new.txt", bytes("two"));
  ASSERT_EQ(::stat((dir / "new.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(readFile(dir / "new.txt"), "two");
  EXPECT_EQ(listDir(dir), std::set<std::string>{"new.txt"});
}

TEST(AtomicFile, SymbolicLinksAreWrittenThroughToTheirTarget) {
  const fs::path dir = freshDir();
  fs::create_directories(dir / "real");
  glint::writeFileAtomically(dir / "real" / "target.png", bytes("old"));
  fs::create_symlink("real/target.png", dir / "link.png");
  fs::create_symlink("link.png", dir / "link2.png");  // a chain
  glint::writeFileAtomically(dir / "link2.png", bytes("new"));
  EXPECT_TRUE(fs::is_symlink(dir / "link.png"));
  EXPECT_TRUE(fs::is_symlink(dir / "link2.png"));
  EXPECT_EQ(readFile(dir / "real" / "target.png"), "new");
  EXPECT_EQ(listDir(dir / "real"), std::set<std::string>{"target.png"});  // the temporary file was beside the target
  // A dangling link creates its target.
  fs::create_symlink("real/made.png", dir / "dangling.png");
  glint::writeFileAtomically(dir / "dangling.png", bytes("made"));
  EXPECT_EQ(readFile(dir / "real" / "made.png"), "made");
  // A loop is an error, not a hang.
  fs::create_symlink("loop_b", dir / "loop_a");
  fs::create_symlink("loop_a", dir / "loop_b");
  EXPECT_EQ(errorOf(dir / "loop_a"), (dir / "loop_a").string() + ": too many levels of symbolic links");
}

TEST(AtomicFile, CharacterDevicesAreWrittenThroughNeverReplaced) {
  glint::writeFileAtomically("/dev/null", bytes("discarded"));
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  if (fs::exists("/dev/full")) {
    EXPECT_EQ(errorOf("/dev/full"), "/dev/full: write failed: No space left on device");
    ASSERT_EQ(::stat("/dev/full", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode));
  }
}

TEST(AtomicFile, DirectoriesAndFifosAreRefused) {
  const fs::path dir = freshDir();
  fs::create_directories(dir / "d");
  EXPECT_EQ(errorOf(dir / "d"), (dir / "d").string() + ": is a directory");
  ASSERT_EQ(::mkfifo((dir / "f").c_str(), 0644), 0);
  EXPECT_EQ(errorOf(dir / "f"), (dir / "f").string() + ": is a FIFO: glint writes regular files (and character devices)");
  EXPECT_EQ(listDir(dir), (std::set<std::string>{"d", "f"}));
}

TEST(AtomicFile, NamesNearTheLimitStillWork) {
  const fs::path dir = freshDir();
  const std::string name = std::string(250, 'n') + ".png";  // 254 bytes: the usual temporary name would not fit
  glint::writeFileAtomically(dir / name, bytes("long"));
  EXPECT_EQ(readFile(dir / name), "long");
  EXPECT_EQ(listDir(dir), std::set<std::string>{name});
}

TEST(AtomicFile, ASignalDuringTheWriteLeavesTheOldFileAndNoTemporary) {
  const fs::path dir = freshDir();
  glint::writeFileAtomically(dir / "out.png", bytes("old"));
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    SCOPED_TRACE(sig);
    EXPECT_EXIT(glint::writeFileAtomically(dir / "out.png", bytes("new"), [sig] { std::raise(sig); }),
                ::testing::KilledBySignal(sig), "");
    EXPECT_EQ(readFile(dir / "out.png"), "old");
    EXPECT_EQ(listDir(dir), std::set<std::string>{"out.png"});
  }
}

}  // namespace
