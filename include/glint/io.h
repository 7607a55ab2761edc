// Reading scenes and models, writing and reading images.
#pragma once
#include <glint/image.h>
#include <glint/scene.h>
#include <filesystem>
#include <string>
#include <string_view>

namespace glint {

// Parses a scene from JSON text. `file` names it in errors; relative mesh paths resolve
// against `baseDir`. Throws glint::Error on any invalid input.
Scene parseScene(std::string_view json, const std::string& file, const std::filesystem::path& baseDir);
Scene loadScene(const std::filesystem::path& path);

// The embedded default scene (scenes/default.json).
std::string_view defaultSceneJson();
Scene defaultScene();

enum class ObjNormals { File, Face, Averaged };
// Loads a Wavefront OBJ (v, vn, f); polygons fan-triangulated in file order.
Mesh loadObj(const std::filesystem::path& path, ObjNormals normals);

// Writes a PNG atomically: to a temporary file beside `path`, then renamed over it.
void writePng(const std::filesystem::path& path, const Image& image);
Image readPng(const std::filesystem::path& path);

}  // namespace glint
