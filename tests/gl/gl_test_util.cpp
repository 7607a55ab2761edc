#include "gl_test_util.h"

#include "../mesa/mesa_test_util.h"
#include "../test_util.h"

#include <glint/io.h>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cstdio>

namespace glint::gltest {

namespace fs = std::filesystem;

std::vector<fs::path> allSceneFiles() {
  std::vector<fs::path> files;
  for (const fs::path& dir : {fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes", fs::path(GLINT_SOURCE_DIR) / "scenes"}) {
    const std::vector<fs::path> here = glint::testing::sceneFiles(dir);
    files.insert(files.end(), here.begin(), here.end());
  }
  return files;
}

std::string sceneName(const fs::path& file) {
  std::string s = (file.parent_path().filename() == "scenes" && file.parent_path().parent_path().filename() == "mesa" ? "mesa_" : "scenes_") +
                  file.stem().string();
  for (char& c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) c = '_';
  return s;
}

Scene withShading(Scene scene, std::optional<Shading> s) {
  if (!s) return scene;
  scene.render.shading = *s;
  for (Object& o : scene.objects) o.shading.reset();
  return scene;
}

const char* shadingName(std::optional<Shading> s) {
  if (!s) return "as_written";
  return *s == Shading::Flat ? "flat" : *s == Shading::Gouraud ? "gouraud" : "phong";
}

Scene meshMaterialScene() {
  Scene s = loadScene(fs::path(GLINT_SOURCE_DIR) / "tests" / "mesa" / "scenes" / "01_point_gouraud.json");
  auto mesh = std::make_shared<Mesh>(*s.objects.at(0).mesh);
  Material red, green, blue;
  red.diffuse = {0.9f, 0.1f, 0.1f, 1.0f};
  green.diffuse = {0.1f, 0.9f, 0.1f, 1.0f};
  green.specular = {0.5f, 0.5f, 0.5f, 1.0f};
  green.shininess = 20.0f;
  blue.diffuse = {0.1f, 0.1f, 0.9f, 1.0f};
  blue.emission = {0.0f, 0.0f, 0.2f, 1.0f};
  mesh->materials = {red, green, blue};
  mesh->materialNames = {"red", "green", "blue"};
  // Unshare the vertices so that each triangle has its own (loaders never share a vertex between materials).
  Mesh flat;
  for (std::size_t t = 0; t < mesh->triangleCount(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = mesh->indices[3 * t + std::size_t(k)];
      flat.positions.push_back(mesh->positions[i]);
      flat.normals.push_back(mesh->normals[i]);
      flat.vertexMaterial.push_back(std::uint16_t(t % 3));
      flat.indices.push_back(std::uint32_t(flat.indices.size()));
    }
  }
  flat.materials = mesh->materials;
  flat.materialNames = mesh->materialNames;
  s.objects.at(0).mesh = std::make_shared<const Mesh>(flat);
  s.objects.at(0).useMeshMaterials = true;
  // A second object on the same program without mesh materials reads material 0 of its own block.
  Object plain = s.objects.at(0);
  plain.useMeshMaterials = false;
  plain.worldFromObject = glm::translate(glm::mat4(1.0f), glm::vec3(0.6f, 0.0f, -0.5f)) * plain.worldFromObject;
  s.objects.push_back(plain);
  return s;
}

bool expectAgree(const Image& a, const Image& b, const std::string& label, const char* aName, const char* bName) {
  if (a.width != b.width || a.height != b.height) {
    ADD_FAILURE() << label << ": " << aName << " is " << a.width << "x" << a.height << ", " << bName << " is " << b.width
                  << "x" << b.height;
    return false;
  }
  const mesa::test::DiffStats d = mesa::test::compareImages(a, b, kTolerance);
  std::printf("[ stats    ] %s %s vs %s: %zu of %zu pixels over %d/255 (%.4f%%), mean |diff| %.4f/255, max %d/255\n",
              label.c_str(), aName, bName, d.over, d.pixels, kTolerance, 100.0 * d.overFraction, d.meanAbs, d.maxAbs);
  const bool ok = d.overFraction <= kMaxOverFraction && d.meanAbs <= kMaxMeanAbs;
  if (!ok) {
    const fs::path dir = fs::path(::testing::TempDir()) / "glint_gl" / label;
    fs::create_directories(dir);
    writePng(dir / (std::string(aName) + ".png"), a);
    writePng(dir / (std::string(bName) + ".png"), b);
    writePng(dir / "diff.png", mesa::test::diffImage(a, b));
    const std::uint8_t* pa = a.pixel(d.worstX, d.worstY);
    const std::uint8_t* pb = b.pixel(d.worstX, d.worstY);
    ADD_FAILURE() << label << ": " << d.over << " of " << d.pixels << " pixels (" << 100.0 * d.overFraction << "%, limit "
                  << 100.0 * kMaxOverFraction << "%) off by more than " << kTolerance << "/255; mean |diff| " << d.meanAbs
                  << "/255 (limit " << kMaxMeanAbs << "); worst pixel (" << d.worstX << ", " << d.worstY << ") " << aName
                  << " " << int(pa[0]) << "," << int(pa[1]) << "," << int(pa[2]) << "," << int(pa[3]) << " " << bName << " "
                  << int(pb[0]) << "," << int(pb[1]) << "," << int(pb[2]) << "," << int(pb[3]) << "\n  images: " << dir.string();
  }
  return ok;
}

}  // namespace glint::gltest
