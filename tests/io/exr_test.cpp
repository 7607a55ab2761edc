// OpenEXR output, read back with OpenEXR's own API; writeImage's choice of format; atomic writes.
#include <glint/error.h>
#include <glint/io.h>

#include <gtest/gtest.h>

#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <half.h>

#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <limits>
#include <string>
#include <vector>

#include "test_util.h"

namespace glint {
namespace {

using glint::testing::freshDir;
using glint::testing::listDir;
using glint::testing::readFile;

struct ExrContents {
  std::vector<std::string> channels;  // as the file lists them (alphabetical)
  std::vector<Imf::PixelType> types;
  Imath::Box2i dataWindow;
  Imf::Compression compression = Imf::NO_COMPRESSION;
  std::vector<float> rgba;  // read back as float: exact for HALF and FLOAT channels
};

ExrContents readExr(const std::filesystem::path& path) {
  Imf::InputFile file(path.c_str());
  const Imf::Header& header = file.header();
  ExrContents c;
  for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
    c.channels.push_back(it.name());
    c.types.push_back(it.channel().type);
  }
  c.dataWindow = header.dataWindow();
  c.compression = header.compression();
  EXPECT_EQ(c.dataWindow.min.x, 0);
  EXPECT_EQ(c.dataWindow.min.y, 0);
  if (c.dataWindow.min.x != 0 || c.dataWindow.min.y != 0) return c;
  const int w = c.dataWindow.max.x + 1, h = c.dataWindow.max.y + 1;
  c.rgba.assign(std::size_t(w) * std::size_t(h) * 4, -123.0f);
  Imf::FrameBuffer frame;
  const char* names[4] = {"R", "G", "B", "A"};
  for (int k = 0; k < 4; ++k)
    frame.insert(names[k], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(c.rgba.data() + k), 4 * sizeof(float),
                                      std::size_t(w) * 4 * sizeof(float)));
  file.setFrameBuffer(frame);
  file.readPixels(c.dataWindow.min.y, c.dataWindow.max.y);
  return c;
}

// 3x2 with distinct values per pixel and channel, including 0, 1, 0.1 and 17.5.
Film testFilm() {
  Film film(3, 2);
  const std::vector<float> values = {
      0.0f,  1.0f,   0.1f,   1.0f,  17.5f, 0.25f, 0.5f,  0.5f,  0.75f, 3.0f,  0.001f, 0.0f,
      1e-4f, 100.0f, 0.3f,   0.2f,  2.0f,  0.125f, 8.0f, 1.0f,  0.6f,  0.05f, 1.5f,   0.9f};
  film.rgba = values;
  return film;
}

ImageSettings settings(ExrPixels pixels, float exposure) {
  ImageSettings s;
  s.width = 3;
  s.height = 2;
  s.exr = pixels;
  s.exposure = exposure;
  s.encoding = Encoding::Srgb;  // EXR ignores it: always linear
  return s;
}

bool isExr(const std::string& bytes) { return bytes.size() >= 4 && bytes.compare(0, 4, "\x76\x2f\x31\x01") == 0; }
bool isPng(const std::string& bytes) { return bytes.size() >= 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0; }


// The layout glint writes for the 3x2 test film: R, G, B, A of one type, ZIP compressed.
void expectLayout(const ExrContents& c, Imf::PixelType type) {
  EXPECT_EQ(c.channels, (std::vector<std::string>{"A", "B", "G", "R"}));
  for (Imf::PixelType t : c.types) EXPECT_EQ(t, type);
  EXPECT_EQ(c.dataWindow.max.x, 2);
  EXPECT_EQ(c.dataWindow.max.y, 1);
  EXPECT_EQ(c.compression, Imf::ZIP_COMPRESSION);
}

TEST(Exr, FloatIsLinearTimesExposureExactly) {
  const auto dir = freshDir();
  const Film film = testFilm();
  writeExr(dir / "f.exr", film, settings(ExrPixels::Float, 2.0f));
  const ExrContents c = readExr(dir / "f.exr");
  expectLayout(c, Imf::FLOAT);
  ASSERT_EQ(c.rgba.size(), film.rgba.size());
  for (std::size_t i = 0; i < c.rgba.size(); ++i) {
    const float want = i % 4 == 3 ? film.rgba[i] : 2.0f * film.rgba[i];
    EXPECT_EQ(c.rgba[i], want) << "float " << i;
  }
  EXPECT_EQ(c.rgba[4], 35.0f);  // 17.5 times exposure 2, not clamped
}

TEST(Exr, HalfIsLinearTimesExposureInHalfPrecision) {
  const auto dir = freshDir();
  const Film film = testFilm();
  writeExr(dir / "h.exr", film, settings(ExrPixels::Half, 2.0f));
  const ExrContents c = readExr(dir / "h.exr");
  expectLayout(c, Imf::HALF);
  ASSERT_EQ(c.rgba.size(), film.rgba.size());
  for (std::size_t i = 0; i < c.rgba.size(); ++i) {
    const float exact = i % 4 == 3 ? film.rgba[i] : 2.0f * film.rgba[i];
    EXPECT_EQ(c.rgba[i], float(Imath::half(exact))) << "half " << i;
    EXPECT_NEAR(c.rgba[i], exact, std::abs(exact) * 0x1p-11f + 1e-7f) << "half " << i;
  }
}

TEST(Exr, NonFiniteAndHugeValuesAreWrittenNotClamped) {
  const auto dir = freshDir();
  Film film(2, 1);
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  film.rgba = {nan, inf, -inf, 1e6f, 70000.0f, -1e30f, 65504.0f, nan};
  writeExr(dir / "h.exr", film, settings(ExrPixels::Half, 1.0f));
  writeExr(dir / "f.exr", film, settings(ExrPixels::Float, 1.0f));
  const ExrContents h = readExr(dir / "h.exr"), f = readExr(dir / "f.exr");
  ASSERT_EQ(h.rgba.size(), 8u);
  ASSERT_EQ(f.rgba.size(), 8u);
  EXPECT_TRUE(std::isnan(h.rgba[0]));
  EXPECT_EQ(h.rgba[1], inf);
  EXPECT_EQ(h.rgba[2], -inf);
  EXPECT_EQ(h.rgba[3], inf);  // alpha 1e6 saturates in half
  EXPECT_EQ(h.rgba[4], inf);
  EXPECT_EQ(h.rgba[5], -inf);
  EXPECT_EQ(h.rgba[6], 65504.0f);  // the largest half
  EXPECT_TRUE(std::isnan(h.rgba[7]));
  EXPECT_TRUE(std::isnan(f.rgba[0]));
  for (std::size_t i = 1; i < 7; ++i) EXPECT_EQ(f.rgba[i], film.rgba[i]) << i;
  EXPECT_TRUE(std::isnan(f.rgba[7]));
}

TEST(ExrWriteImage, PicksExrByExtensionInAnyCaseAndPngOtherwise) {
  const auto dir = freshDir();
  const Film film = testFilm();
  const ImageSettings s = settings(ExrPixels::Float, 2.0f);
  for (const char* name : {"a.exr", "b.EXR", "c.Exr"}) {
    writeImage(dir / name, film, s);
    EXPECT_TRUE(isExr(readFile(dir / name))) << name;
    EXPECT_EQ(readExr(dir / name).rgba[4], 35.0f) << name;
  }
  const Image want = encode(film, encoderFor(s));
  for (const char* name : {"d.png", "e.PNG", "f.exr.png", "g"}) {
    writeImage(dir / name, film, s);
    EXPECT_TRUE(isPng(readFile(dir / name))) << name;
    const Image got = readPng(dir / name);
    EXPECT_EQ(got.width, 3);
    EXPECT_EQ(got.height, 2);
    EXPECT_EQ(got.rgba, want.rgba) << name;
  }
}

TEST(ExrWriteImage, MissingDirectoryThrowsNamingThePathAndLeavesNothing) {
  const auto dir = freshDir();
  for (const char* name : {"x.exr", "x.png"}) {
    const auto path = dir / "missing" / name;
    try {
      writeImage(path, testFilm(), settings(ExrPixels::Half, 1.0f));
      ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.file(), path.string());
      EXPECT_EQ(e.kind(), ErrorKind::Io);
      EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "missing"));
  EXPECT_TRUE(listDir(dir).empty());
}

// A write that fails part way (the file size limit, which binds root too) keeps the old file and
// leaves no temporary file.
TEST(ExrWriteImage, ExistingTargetSurvivesAFailedWrite) {
  const auto dir = freshDir();
  Film small(1, 1);
  small.rgba = {0.5f, 0.25f, 0.125f, 1.0f};
  Film big(64, 64);
  for (std::size_t i = 0; i < big.rgba.size(); ++i) big.rgba[i] = float(i % 97) / 7.0f;
  for (const char* name : {"t.exr", "t.png"}) {
    const auto path = dir / name;
    writeImage(path, small, settings(ExrPixels::Float, 1.0f));
    const std::string before = readFile(path);
    ASSERT_FALSE(before.empty());

    rlimit old{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
    rlimit tight = old;
    tight.rlim_cur = 64;  // bytes: smaller than any header
    auto* oldHandler = std::signal(SIGXFSZ, SIG_IGN);
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &tight), 0);
    std::string message;
    try {
      writeImage(path, big, settings(ExrPixels::Float, 1.0f));
    } catch (const Error& e) {
      message = e.what();
      EXPECT_EQ(e.file(), path.string());
      EXPECT_EQ(e.kind(), ErrorKind::Io);
    }
    setrlimit(RLIMIT_FSIZE, &old);
    std::signal(SIGXFSZ, oldHandler);

    EXPECT_NE(message.find("write failed"), std::string::npos) << name << ": " << message;
    EXPECT_EQ(readFile(path), before) << name;
    EXPECT_EQ(listDir(dir), std::set<std::string>{name}) << "a temporary file was left behind";
    std::filesystem::remove(path);
  }
}

// A directory in the target's place is refused before anything is written: it stays, and no
// temporary file is made.
TEST(ExrWriteImage, ADirectoryTargetIsRefusedAndLeftAsItIs) {
  const auto dir = freshDir();
  std::filesystem::create_directories(dir / "t.exr" / "inside");
  try {
    writeImage(dir / "t.exr", testFilm(), settings(ExrPixels::Half, 1.0f));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.file(), (dir / "t.exr").string());
    EXPECT_EQ(e.message(), "is a directory");
  }
  EXPECT_TRUE(std::filesystem::is_directory(dir / "t.exr" / "inside"));
  EXPECT_EQ(listDir(dir), std::set<std::string>{"t.exr"});
}

}  // namespace
}  // namespace glint
