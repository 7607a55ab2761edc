// Helpers shared by the gl backend tests: the scene files, shading overrides and the image
// comparison with the Mesa suite's tolerance.
#pragma once
#include <glint/image.h>
#include <glint/scene.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace glint::gltest {

// The Mesa suite's tolerance (tests/mesa/differential_test.cpp): at most 1% of pixels with any
// channel off by more than 3/255, and a mean absolute difference of at most 0.5/255.
constexpr int kTolerance = 3;
constexpr double kMaxOverFraction = 0.01;
constexpr double kMaxMeanAbs = 0.5;

// tests/mesa/scenes/*.json then scenes/*.json, each sorted by name.
std::vector<std::filesystem::path> allSceneFiles();
// "mesa_03_spot_attenuation", "scenes_default": a gtest-safe name for a scene file.
std::string sceneName(const std::filesystem::path& file);

// Every object shaded `s` (as `--shading` does); nullopt leaves the scene as written.
Scene withShading(Scene scene, std::optional<Shading> s);
const char* shadingName(std::optional<Shading> s);  // "flat", "gouraud", "phong", "as_written"

// tests/mesa/scenes/01_point_gouraud.json with its mesh unshared and given three materials, one
// per triangle in turn (useMeshMaterials), plus a copy of the object without them.
Scene meshMaterialScene();

// Compares `a` against `b` with the tolerance above; prints one "[ stats    ]" line naming
// `label`, `aName` and `bName`, and on failure adds a gtest failure naming the worst pixel and
// writes both images and their difference to the test temp dir. Returns whether they agree.
bool expectAgree(const Image& a, const Image& b, const std::string& label, const char* aName, const char* bName);

}  // namespace glint::gltest
