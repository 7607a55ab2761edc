#include "mesa_test_util.h"
#include "../test_util.h"

#include <algorithm>
#include <cstdlib>

namespace glint::mesa::test {

std::filesystem::path sceneDir() { return std::filesystem::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes"; }

std::vector<std::filesystem::path> sceneFiles() { return glint::testing::sceneFiles(sceneDir()); }

std::string testName(const std::filesystem::path& file) {
  std::string s = file.stem().string();
  for (char& c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) c = '_';
  return s;
}

DiffStats compareImages(const Image& a, const Image& b, int tolerance) {
  DiffStats d;
  if (a.width != b.width || a.height != b.height) return d;
  d.pixels = std::size_t(a.width) * std::size_t(a.height);
  double sum = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t* pa = a.pixel(x, y);
      const std::uint8_t* pb = b.pixel(x, y);
      int worst = 0;
      for (int c = 0; c < 4; ++c) {
        int diff = std::abs(int(pa[c]) - int(pb[c]));
        sum += diff;
        worst = std::max(worst, diff);
      }
      if (worst > tolerance) ++d.over;
      if (worst > d.maxAbs) {
        d.maxAbs = worst;
        d.worstX = x;
        d.worstY = y;
      }
    }
  d.overFraction = d.pixels ? double(d.over) / double(d.pixels) : 0.0;
  d.meanAbs = d.pixels ? sum / double(d.pixels * 4) : 0.0;
  return d;
}

Image diffImage(const Image& a, const Image& b, int gain) {
  Image out(a.width, a.height);
  if (a.width != b.width || a.height != b.height) return out;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const std::uint8_t* pa = a.pixel(x, y);
      const std::uint8_t* pb = b.pixel(x, y);
      std::uint8_t* po = out.pixel(x, y);
      for (int c = 0; c < 3; ++c) po[c] = std::uint8_t(std::min(255, gain * std::abs(int(pa[c]) - int(pb[c]))));
      po[2] = std::uint8_t(std::max(int(po[2]), std::min(255, gain * std::abs(int(pa[3]) - int(pb[3])))));
      po[3] = 255;
    }
  return out;
}

bool nothingClipped(const Scene& scene) {
  const glm::mat4 clipFromWorld = scene.camera.clipFromEye(scene.image.width, scene.image.height) * scene.camera.eyeFromWorld();
  for (const Object& o : scene.objects) {
    if (!o.mesh) continue;
    const glm::mat4 clipFromObject = clipFromWorld * o.worldFromObject;
    for (const glm::vec3& p : o.mesh->positions) {
      const glm::vec4 c = clipFromObject * glm::vec4(p, 1.0f);
      // A small margin keeps vertices off the planes, where float differences decide.
      const float w = c.w * 0.999f;
      if (!(c.w > 0.0f) || std::abs(c.x) > w || std::abs(c.y) > w || std::abs(c.z) > w) return false;
    }
  }
  return true;
}

}  // namespace glint::mesa::test
