// The pieces of `glint render --tile` and `glint merge` below the CLI: the strip arithmetic, the
// Renderer's default renderRows, strip files (PNG chunks, OpenEXR windows) and mergeStrips.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/raster.h>
#include <glint/renderer.h>

#include <gtest/gtest.h>

#include "../exr_read.h"
#include "../test_util.h"
#include "io/strip_file.h"

#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;
using glint::testing::freshDir;
using glint::testing::readFile;

// The message of the glint::Error that `f` throws (empty when it throws none).
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const glint::Error& e) {
    return e.text();
  }
  return "";
}

// --- stripRows ------------------------------------------------------------------------------------

TEST(StripRows, OneStripIsTheWholeImage) {
  EXPECT_EQ(glint::stripRows(540, 1, 1), std::make_pair(0, 540));
  EXPECT_EQ(glint::stripRows(1, 1, 1), std::make_pair(0, 1));
}

TEST(StripRows, AsManyStripsAsRowsGivesOneRowEach) {
  for (int i = 1; i <= 37; ++i) EXPECT_EQ(glint::stripRows(37, i, 37), std::make_pair(i - 1, i)) << i;
}

TEST(StripRows, UnevenDivisionCoversEveryRowOnceWithinARowOfEachOther) {
  // 10 rows in 3: floor(0), floor(10/3), floor(20/3), 10.
  EXPECT_EQ(glint::stripRows(10, 1, 3), std::make_pair(0, 3));
  EXPECT_EQ(glint::stripRows(10, 2, 3), std::make_pair(3, 6));
  EXPECT_EQ(glint::stripRows(10, 3, 3), std::make_pair(6, 10));
  for (int height : {7, 100, 540, 1081}) {
    for (int count : {2, 3, 7, height / 2, height - 1}) {
      int next = 0, smallest = height, largest = 0;
      for (int i = 1; i <= count; ++i) {
        const auto [y0, y1] = glint::stripRows(height, i, count);
        ASSERT_EQ(y0, next) << height << " rows, strip " << i << "/" << count;
        ASSERT_LT(y0, y1);
        smallest = std::min(smallest, y1 - y0);
        largest = std::max(largest, y1 - y0);
        next = y1;
      }
      EXPECT_EQ(next, height);
      EXPECT_LE(largest - smallest, 1) << height << " rows in " << count;
    }
  }
}

TEST(StripRows, ProductsDoNotOverflowInt) {
  // (index - 1) * height is past 2^31 here: computed in 64 bits.
  EXPECT_EQ(glint::stripRows(2'000'000'000, 3, 3), std::make_pair(1'333'333'333, 2'000'000'000));
  EXPECT_EQ(glint::stripRows(2'000'000'000, 2, 3), std::make_pair(666'666'666, 1'333'333'333));
}

TEST(StripRows, OutOfRangeIsAOneLineErrorQuotingTheTile) {
  EXPECT_EQ(errorOf([] { glint::stripRows(540, 0, 4); }), "--tile 0/4: I (the strip) must be 1..4");
  EXPECT_EQ(errorOf([] { glint::stripRows(540, 5, 4); }), "--tile 5/4: I (the strip) must be 1..4");
  EXPECT_EQ(errorOf([] { glint::stripRows(540, 3, 0); }), "--tile 3/0: N (the number of strips) must be at least 1");
  EXPECT_EQ(errorOf([] { glint::stripRows(32, 1, 33); }),
            "--tile 1/33: N is more than the image's 32 rows (at most one strip per row)");
  EXPECT_EQ(errorOf([] { glint::stripRows(540, -1, -1); }), "--tile -1/-1: N (the number of strips) must be at least 1");
}

// --- Renderer::renderRows (the default: render all, keep the rows) -------------------------------

constexpr const char* kScene = R"({
  "image": {"width": 40, "height": 30, "background": [0.1, 0.2, 0.3, 1], "exposure": 1.5},
  "lights": [{"position": [1, 1, 1, 0]}],
  "objects": [{"shape": {"type": "sphere", "subdivisions": 2}, "shading": "phong",
               "material": {"diffuse": [0.2, 0.6, 0.9], "specular": [1, 1, 1], "shininess": 20}}]})";

glint::Scene testScene() { return glint::parseScene(kScene, "s.json", "."); }

TEST(RenderRows, RasterRowsAreTheRowsOfTheWholeFrame) {
  glint::RasterRenderer renderer(testScene());
  const glint::Film film = glint::renderFilm(renderer);
  const glint::Image image = glint::renderImage(renderer);
  for (auto [y0, y1] : {std::pair{0, 30}, {0, 1}, {29, 30}, {7, 19}}) {
    SCOPED_TRACE(std::to_string(y0) + ".." + std::to_string(y1));
    glint::Film rows;
    renderer.renderRows(rows, y0, y1);
    ASSERT_EQ(rows.width, 40);
    ASSERT_EQ(rows.height, y1 - y0);
    ASSERT_EQ(rows.rgba.size(), std::size_t(40 * (y1 - y0) * 4));
    EXPECT_TRUE(std::equal(rows.rgba.begin(), rows.rgba.end(), film.pixel(0, y0)));
    glint::Image bytes;
    renderer.renderRows(bytes, y0, y1);
    ASSERT_EQ(bytes.width, 40);
    ASSERT_EQ(bytes.height, y1 - y0);
    ASSERT_EQ(bytes.rgba.size(), std::size_t(40 * (y1 - y0) * 4));
    EXPECT_TRUE(std::equal(bytes.rgba.begin(), bytes.rgba.end(), image.pixel(0, y0)));
  }
}

// A backend that overrides only render(): each value is its index, so a crop is easy to read.
class CountingRenderer : public glint::Renderer {
public:
  void render(glint::Film& film) override {
    film = glint::Film(3, 5);
    for (std::size_t i = 0; i < film.rgba.size(); ++i) film.rgba[i] = float(i);
  }
  void render(glint::Image& image) override {
    image = glint::Image(3, 5);
    for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = std::uint8_t(i);
  }
  std::string description() const override { return "counting"; }
};

TEST(RenderRows, DefaultCropsWhatRenderGives) {
  CountingRenderer renderer;
  glint::Film film;
  renderer.renderRows(film, 1, 3);
  ASSERT_EQ(film.width, 3);
  ASSERT_EQ(film.height, 2);
  ASSERT_EQ(film.rgba.size(), 24u);
  for (std::size_t i = 0; i < 24; ++i) EXPECT_EQ(film.rgba[i], float(12 + i));
  glint::Image image;
  renderer.renderRows(image, 4, 5);
  ASSERT_EQ(image.height, 1);
  ASSERT_EQ(image.rgba.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(int(image.rgba[i]), int(48 + i));
}

// --- strip files ------------------------------------------------------------------------------------

glint::Image rowsOf(const glint::Image& image, int y0, int y1) {
  glint::Image out(image.width, y1 - y0);
  std::copy(image.pixel(0, y0), image.pixel(0, y0) + out.rgba.size(), out.rgba.begin());
  return out;
}

glint::Film rowsOf(const glint::Film& film, int y0, int y1) {
  glint::Film out(film.width, y1 - y0);
  std::copy(film.pixel(0, y0), film.pixel(0, y0) + out.rgba.size(), out.rgba.begin());
  return out;
}

TEST(StripFiles, StripTextNamesThePlacementAndTheWholeSize) {
  EXPECT_EQ(glint::stripText({2, 4, 128, 512, 512}), "index=2 count=4 y=128 width=512 height=512");
}

TEST(StripFiles, PngStripIsAValidPngOfItsRowsWithOffsetAndText) {
  const fs::path dir = freshDir();
  glint::RasterRenderer renderer(testScene());
  const glint::Image whole = glint::renderImage(renderer);
  glint::writePngStrip(dir / "s.png", rowsOf(whole, 10, 20), {2, 3, 10, 40, 30});
  // Any PNG reader takes it (the chunks are ancillary): here stb_image through readPng.
  const glint::Image back = glint::readPng(dir / "s.png");
  EXPECT_EQ(back.width, 40);
  EXPECT_EQ(back.height, 10);
  EXPECT_EQ(back.rgba, rowsOf(whole, 10, 20).rgba);
  const glint::PngStripHeader h = glint::readPngStripHeader(readFile(dir / "s.png"), dir / "s.png");
  EXPECT_EQ(h.width, 40);
  EXPECT_EQ(h.height, 10);
  ASSERT_TRUE(h.stripText.has_value());
  EXPECT_EQ(*h.stripText, "index=2 count=3 y=10 width=40 height=30");
  EXPECT_TRUE(h.hasOffset);
  EXPECT_EQ(h.offsetX, 0);
  EXPECT_EQ(h.offsetY, 10);
  EXPECT_EQ(h.offsetUnit, 0);
  // The chunks sit right after IHDR, in PNG's byte layout: length, type, data, CRC.
  const std::string bytes = readFile(dir / "s.png");
  EXPECT_EQ(bytes.substr(33, 8), std::string("\0\0\0\x09oFFs", 8));
  EXPECT_EQ(bytes.substr(41, 9), std::string("\0\0\0\0\0\0\0\x0a\0", 9));
  EXPECT_EQ(bytes.substr(54 + 4, 4), "tEXt");
}

TEST(StripFiles, PngChunkWithABadCrcIsAnIoError) {
  const fs::path dir = freshDir();
  glint::writePngStrip(dir / "s.png", glint::Image(4, 2), {1, 2, 0, 4, 4});
  std::string bytes = readFile(dir / "s.png");
  const std::size_t at = bytes.find("index=");
  ASSERT_NE(at, std::string::npos);
  bytes[at] = 'X';
  try {
    glint::readPngStripHeader(bytes, "s.png");
    FAIL() << "no error";
  } catch (const glint::Error& e) {
    EXPECT_EQ(e.text(), "s.png: the PNG's tEXt chunk has a bad CRC");
    EXPECT_EQ(e.kind(), glint::ErrorKind::Io);
  }
  EXPECT_EQ(errorOf([&] { glint::readPngStripHeader(bytes.substr(0, 40), "s.png"); }),
            "s.png: a PNG chunk runs past the end of the file");
}

TEST(StripFiles, ExrStripHasTheStripAsDataWindowInTheWholeDisplayWindow) {
  const fs::path dir = freshDir();
  glint::Scene scene = testScene();
  scene.image.exr = glint::ExrPixels::Float;
  glint::RasterRenderer renderer(scene);
  const glint::Film film = glint::renderFilm(renderer);
  glint::writeExrStrip(dir / "s.exr", rowsOf(film, 12, 19), scene.image, {3, 5, 12, 40, 30});
  Imf::InputFile file((dir / "s.exr").c_str());
  const Imath::Box2i data = file.header().dataWindow(), display = file.header().displayWindow();
  EXPECT_EQ(data.min, Imath::V2i(0, 12));
  EXPECT_EQ(data.max, Imath::V2i(39, 18));
  EXPECT_EQ(display.min, Imath::V2i(0, 0));
  EXPECT_EQ(display.max, Imath::V2i(39, 29));
  const auto* text = file.header().findTypedAttribute<Imf::StringAttribute>("glint:strip");
  ASSERT_NE(text, nullptr);
  EXPECT_EQ(text->value(), "index=3 count=5 y=12 width=40 height=30");
  const glint::testing::ExrRgba back = glint::testing::readExrRgba(dir / "s.exr");
  ASSERT_EQ(back.height, 7);
  for (std::size_t i = 0; i < back.rgba.size(); ++i) {
    const float v = film.rgba[std::size_t(12) * 40 * 4 + i];
    ASSERT_EQ(back.rgba[i], i % 4 == 3 ? v : 1.5f * v) << i;  // exposure applied, as writeExr does
  }
}

// --- mergeStrips ----------------------------------------------------------------------------------

TEST(MergeStrips, PngStripsInAnyOrderMergeToTheBytesOfTheWholePng) {
  const fs::path dir = freshDir();
  glint::RasterRenderer renderer(testScene());
  const glint::Image whole = glint::renderImage(renderer);
  glint::writePng(dir / "whole.png", whole);
  std::vector<fs::path> parts;
  for (int i = 7; i >= 1; --i) {
    const auto [y0, y1] = glint::stripRows(30, i, 7);
    parts.push_back(dir / ("p" + std::to_string(i) + ".png"));
    glint::writePngStrip(parts.back(), rowsOf(whole, y0, y1), {i, 7, y0, 40, 30});
  }
  glint::mergeStrips(dir / "merged.png", parts);
  EXPECT_EQ(readFile(dir / "merged.png"), readFile(dir / "whole.png"));
}

TEST(MergeStrips, ExrStripsMergeToTheBytesOfTheWholeExr) {
  for (glint::ExrPixels pixels : {glint::ExrPixels::Half, glint::ExrPixels::Float}) {
    SCOPED_TRACE(pixels == glint::ExrPixels::Half ? "half" : "float");
    const fs::path dir = freshDir();
    glint::Scene scene = testScene();
    scene.image.exr = pixels;
    glint::RasterRenderer renderer(scene);
    const glint::Film film = glint::renderFilm(renderer);
    glint::writeExr(dir / "whole.exr", film, scene.image);
    std::vector<fs::path> parts;
    for (int i = 1; i <= 4; ++i) {
      const auto [y0, y1] = glint::stripRows(30, i, 4);
      parts.push_back(dir / ("p" + std::to_string(i) + ".exr"));
      glint::writeExrStrip(parts.back(), rowsOf(film, y0, y1), scene.image, {i, 4, y0, 40, 30});
    }
    glint::mergeStrips(dir / "merged.exr", parts);
    EXPECT_EQ(glint::testing::readExrRgba(dir / "merged.exr").rgba, glint::testing::readExrRgba(dir / "whole.exr").rgba);
    EXPECT_EQ(readFile(dir / "merged.exr"), readFile(dir / "whole.exr"));
  }
}

TEST(MergeStrips, ExrStripsOfDifferentPixelTypesAreRefused) {
  const fs::path dir = freshDir();
  glint::ImageSettings half, single;
  single.exr = glint::ExrPixels::Float;
  glint::writeExrStrip(dir / "a.exr", glint::Film(4, 2), half, {1, 2, 0, 4, 4});
  glint::writeExrStrip(dir / "b.exr", glint::Film(4, 2), single, {2, 2, 2, 4, 4});
  EXPECT_EQ(errorOf([&] { glint::mergeStrips(dir / "m.exr", {dir / "a.exr", dir / "b.exr"}); }),
            (dir / "b.exr").string() + ": float pixels, but " + (dir / "a.exr").string() + " has half");
  EXPECT_FALSE(fs::exists(dir / "m.exr"));
}

TEST(MergeStrips, StripTextMustBeGlintsOwn) {
  const fs::path dir = freshDir();
  // A PNG whose glint:strip text is not what stripText writes: refused before any pixel is read.
  glint::writePngStrip(dir / "a.png", glint::Image(4, 4), {1, 1, 0, 4, 4});
  std::string bytes = readFile(dir / "a.png");
  const std::string good = "index=1 count=1 y=0 width=4 height=4";
  // Each as long as the good text, so that the chunk's length stays right.
  for (const std::string bad : {"index=1 count=1 y=0 width=+ height=4", "index=1 count=1 y=0 width=4 heigh=44",
                                "index=2 count=1 y=0 width=4 height=4", "index=1 count=1 y=4 width=4 height=4",
                                "index=1 count=1 y=0 width=4 height=0", "index=1 count=1 y=0 width=4 height=x"}) {
    SCOPED_TRACE(bad);
    ASSERT_EQ(bad.size(), good.size());
    std::string edited = bytes;
    const std::size_t at = edited.find(good);
    ASSERT_NE(at, std::string::npos);
    edited.replace(at, good.size(), bad);
    // Recompute the tEXt chunk's CRC (type and data) so that only the text is wrong.
    const std::size_t type = at - std::string("glint:strip").size() - 1 - 4;
    ASSERT_EQ(edited.substr(type, 4), "tEXt");
    std::uint32_t crc = 0xFFFFFFFFu;
    for (std::size_t i = type; i < at + good.size(); ++i) {
      crc ^= std::uint8_t(edited[i]);
      for (int k = 0; k < 8; ++k) crc = crc & 1 ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
    }
    crc = ~crc;
    for (int k = 0; k < 4; ++k) edited[at + good.size() + std::size_t(k)] = char(crc >> (24 - 8 * k));
    glint::testing::writeFile(dir / "b.png", edited);
    EXPECT_EQ(errorOf([&] { glint::mergeStrips(dir / "m.png", {dir / "b.png"}); }),
              (dir / "b.png").string() + ": its glint:strip \"" + bad +
                  "\" is not \"index=I count=N y=Y width=W height=H\" of a strip");
  }
  EXPECT_FALSE(fs::exists(dir / "m.png"));
}

}  // namespace
