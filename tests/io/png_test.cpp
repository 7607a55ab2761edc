// writePng / readPng, now written through writeFileAtomically.
#include <glint/error.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "test_util.h"

namespace glint {
namespace {

TEST(Png, WritesAndReadsBackTheSameBytes) {
  const auto dir = glint::testing::freshDir();
  Image img(3, 2);
  for (std::size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = std::uint8_t(i * 11);
  writePng(dir / "a.png", img);
  const Image back = readPng(dir / "a.png");
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.rgba, img.rgba);
  // Replacing an existing file leaves only the new one.
  img.rgba[0] = 1;
  writePng(dir / "a.png", img);
  EXPECT_EQ(readPng(dir / "a.png").rgba, img.rgba);
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(Png, MissingDirectoryThrowsAnIoErrorNamingThePath) {
  const auto dir = glint::testing::freshDir();
  const auto path = dir / "missing" / "a.png";
  try {
    writePng(path, Image(1, 1));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_NE(e.message().find("cannot create a temporary file in"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
}

}  // namespace
}  // namespace glint
