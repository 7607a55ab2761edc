// Reading scenes and models, writing and reading images.
#pragma once
#include <glint/film.h>
#include <glint/image.h>
#include <glint/scene.h>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace glint {

// Parses a scene from JSON text. `file` names it in errors; relative mesh paths resolve
// against `baseDir`. Throws glint::Error on any invalid input.
Scene parseScene(std::string_view json, const std::string& file, const std::filesystem::path& baseDir);
Scene loadScene(const std::filesystem::path& path);

// The embedded default scene (scenes/default.json).
std::string_view defaultSceneJson();
Scene defaultScene();

// Where a model's normals come from: the file's (missing ones: the face normal), each triangle's
// face normal, or smoothNormals at a crease angle. For OBJ and glTF alike.
enum class ObjNormals { File, Face, Averaged };

struct ModelOptions {
  ObjNormals normals = ObjNormals::File;
  float creaseAngle = kDefaultCreaseAngle;  // degrees, for ObjNormals::Averaged
  // A model with more triangles is an error, raised before its triangles are built.
  std::uint64_t maxTriangles = 10'000'000;
  // glTF buffer and image URIs may only name files inside the model's directory tree (after ".."
  // and symbolic links are resolved); false allows any file.
  bool confineUris = true;
  // Warnings (e.g. a shininess clamped to 128) go here; null: printed on stderr, one line each,
  // as "glint: warning: FILE: MESSAGE".
  std::vector<std::string>* warnings = nullptr;
  // glTF materials: false lights them with Cook-Torrance GGX (Material::reflection = Ggx, their
  // metallic-roughness in Material::pbr); true with the Blinn-Phong terms derived from it
  // (docs/scene-format.md#gltf), the scene's reflection. The GL terms are derived either way.
  bool legacyMaterials = false;
};

// Loads a Wavefront OBJ with its MTL materials (tinyobjloader): v, vn, vt (Mesh::texcoords), f,
// mtllib, usemtl, map_Kd (Material::texture, its image loaded once per model);
// polygons fan-triangulated in file order. With usemtl the mesh carries its materials per vertex
// (Mesh::materials, vertexMaterial). Zero-area triangles are dropped and counted. Throws
// glint::Error naming the file and line (docs/scene-format.md#mesh).
Mesh loadObj(const std::filesystem::path& path, ObjNormals normals);
Mesh loadObj(const std::filesystem::path& path, const ModelOptions& options);

// A glTF 2.0 file (.gltf or .glb, tinygltf) as glint sees it: its default scene's meshes placed by
// their nodes, its KHR_lights_punctual lights and its cameras, all in the model's coordinates.
struct ImportedObject {
  std::string name;                       // the node's name, or "node N"
  std::shared_ptr<const Mesh> mesh;       // shared by the nodes that use the same glTF mesh
  std::string meshName;                   // the glTF mesh's name, or "mesh N"
  glm::mat4 modelFromObject{1.0f};        // the node's world matrix in the file
};
struct ImportedLight {
  std::string name;
  std::string type;                       // "point", "spot" or "directional"
  Light light;                            // frame World; transform = the node's matrix
};
struct ImportedCamera {
  std::string name;
  Camera camera;                          // eye, center and up in model coordinates
};
struct ImportedModel {
  std::vector<ImportedObject> objects;
  std::vector<ImportedLight> lights;
  std::vector<ImportedCamera> cameras;
  std::vector<std::string> materialNames; // every material in the file
  std::vector<std::string> meshNames;     // every glTF mesh used by the scene
  // The file's extensionsUsed (and extensionsRequired), each once: those glint honours and those
  // it ignores (a warning each when loading).
  std::vector<std::string> extensionsHonoured, extensionsIgnored;
};
// Throws glint::Error naming the file (and a JSON path into it where there is one).
ImportedModel loadGltf(const std::filesystem::path& path, const ModelOptions& options = {});

// What a scene's model files brought in, for `glint info`.
struct ImportReport {
  struct File {
    std::string path;                     // as opened
    std::string entry;                    // the scene entry that loaded it, e.g. /objects/2/shape/path
    std::vector<std::string> materials, meshes, lights, cameras;
    std::vector<std::string> extensionsHonoured, extensionsIgnored;  // glTF
  };
  std::vector<File> files;
  std::string camera;                     // where the scene's camera came from when a model gave it
};
// loadScene and parseScene, also reporting what the model files imported.
Scene loadScene(const std::filesystem::path& path, ImportReport* report);
Scene parseScene(std::string_view json, const std::string& file, const std::filesystem::path& baseDir,
                 ImportReport* report);

// Called as a scene's objects are built, before object `index` (0-based) of `count`, with what it
// is made of: its model file's name, or for a procedural shape the object's name. For progress
// lines: a scene of large models can take seconds to load.
using LoadProgress = std::function<void(std::size_t index, std::size_t count, const std::string& what)>;
Scene loadScene(const std::filesystem::path& path, ImportReport* report, const LoadProgress& progress);
Scene parseScene(std::string_view json, const std::string& file, const std::filesystem::path& baseDir,
                 ImportReport* report, const LoadProgress& progress);

// What the command line decides about loading, over the scene file's own settings.
struct SceneLoadOptions {
  bool legacyMaterials = false;  // --legacy-materials: as "gltf": {"materials": "blinn-phong"}
};
Scene loadScene(const std::filesystem::path& path, ImportReport* report, const LoadProgress& progress,
                const SceneLoadOptions& options);
Scene parseScene(std::string_view json, const std::string& file, const std::filesystem::path& baseDir,
                 ImportReport* report, const LoadProgress& progress, const SceneLoadOptions& options);

// Writes a PNG atomically: to a temporary file beside `path`, then renamed over it.
void writePng(const std::filesystem::path& path, const Image& image);
Image readPng(const std::filesystem::path& path);

// Writes an OpenEXR file atomically, like writePng: channels R, G, B, A, ZIP compressed, of
// image.exr's pixel type; rgb times image.exposure, linear (no transfer function, no clamping),
// alpha as it is. With Half, NaN stays NaN and magnitudes beyond 65504 become infinite.
void writeExr(const std::filesystem::path& path, const Film& film, const ImageSettings& image);
// The film as `path`'s extension asks (imageFormatOf): EXR and PFM from the film, PNG, JPEG and
// PPM of encode(film, encoderFor(image)). Throws glint::Error (ErrorKind::Io) naming `path`, also
// for an extension imageFormatOf does not know.
void writeImage(const std::filesystem::path& path, const Film& film, const ImageSettings& image);
bool isExrPath(const std::filesystem::path& path);  // .exr in any case: a float output

// The image formats `glint render -o` writes, by the name's extension (any case): .png, .exr,
// .jpg or .jpeg, .ppm, .pfm; a name without an extension (-o out, /dev/null) is a PNG. Another
// extension: nullopt. Float formats (EXR, PFM) are written from the film, the others from the
// 8-bit image (whose alpha JPEG and PPM drop).
enum class ImageFormat { Png, Exr, Jpeg, Ppm, Pfm };
std::optional<ImageFormat> imageFormatOf(const std::filesystem::path& path);
bool isFloatFormat(ImageFormat format);
constexpr int kJpegQuality = 95;  // stb_image_write's quality scale, 1..100
// Each written atomically, like writePng; errors are glint::Error (ErrorKind::Io) naming `path`.
// JPEG: baseline, 8-bit RGB, kJpegQuality, via stb_image_write.
void writeJpeg(const std::filesystem::path& path, const Image& image);
// PPM: binary "P6", "P6\nW H\n255\n" then 8-bit RGB, top row first.
void writePpm(const std::filesystem::path& path, const Image& image);
// PFM: "PF\nW H\n-1\n" then 32-bit little-endian float RGB, bottom row first (the format's order);
// rgb times image.exposure, linear, unclamped (as writeExr).
void writePfm(const std::filesystem::path& path, const Film& film, const ImageSettings& image);

// Where a strip of a tiled render (`glint render --tile I/N`) belongs: the index-th of count
// strips, starting at row y of the whole image of width x height. A strip file records it as the
// text "index=2 count=4 y=128 width=512 height=512" (stripText): in a PNG, a tEXt chunk with the
// keyword "glint:strip" beside an oFFs chunk (0, y pixels); in an OpenEXR, a string attribute
// "glint:strip" beside OpenEXR's own placement, a data window of the strip's rows in a display
// window of the whole image.
struct StripPlacement {
  int index = 1, count = 1;
  int y = 0;
  int width = 0, height = 0;  // the whole image's
};
std::string stripText(const StripPlacement& placement);

// A strip as a PNG (the pixels' encoding as writePng's, plus the two chunks) or an OpenEXR (as
// writeExr's, placed), written atomically. The strip's width must be placement.width.
void writePngStrip(const std::filesystem::path& path, const Image& strip, const StripPlacement& placement);
void writeExrStrip(const std::filesystem::path& path, const Film& strip, const ImageSettings& image,
                   const StripPlacement& placement);

// `glint merge`: assembles strip files (all PNG or all OpenEXR, as `out`'s extension asks, from one
// whole image, each row in exactly one, in any order) into `out`, atomically: the same bytes as
// writePng, or writeExr of the same pixel type, of the whole frame. Nothing is written on error:
// ErrorKind::Io when a file cannot be read or decoded, ErrorKind::Scene when the strips do not
// make one image (the message names the file: "b.png: rows 128..255 overlap a.png's rows 0..191").
void mergeStrips(const std::filesystem::path& out, const std::vector<std::filesystem::path>& parts);

}  // namespace glint
