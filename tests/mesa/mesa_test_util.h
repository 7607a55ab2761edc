// Shared helpers of the Mesa differential tests: the scene files and image statistics.
#pragma once
#include <glint/image.h>
#include <glint/scene.h>

#include <filesystem>
#include <string>
#include <vector>

namespace glint::mesa::test {

// tests/mesa/scenes, from GLINT_SOURCE_DIR.
std::filesystem::path sceneDir();
// The *.json files there, sorted by name.
std::vector<std::filesystem::path> sceneFiles();
// A file's stem as a gtest parameter name ([A-Za-z0-9_] only).
std::string testName(const std::filesystem::path& file);

// Per-pixel comparison of two images of the same size, in units of 1/255.
struct DiffStats {
  std::size_t pixels = 0;
  std::size_t over = 0;        // pixels with any channel off by more than the tolerance
  double overFraction = 0.0;   // over / pixels
  double meanAbs = 0.0;        // mean |a - b| over all channels of all pixels
  int maxAbs = 0;              // largest channel difference
  int worstX = -1, worstY = -1;  // a pixel with the largest difference
};
DiffStats compareImages(const Image& a, const Image& b, int tolerance);

// |a - b| per RGB channel scaled by `gain` (alpha differences shown in blue), opaque.
Image diffImage(const Image& a, const Image& b, int gain = 16);

// Clip-space view of a scene: true when no vertex of any object lies outside the view volume
// (so OpenGL's feedback returns every triangle unclipped).
bool nothingClipped(const Scene& scene);

}  // namespace glint::mesa::test
