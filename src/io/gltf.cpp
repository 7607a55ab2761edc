// glTF 2.0 (.gltf and .glb), read by tinygltf: the default scene's triangle meshes with their node
// transforms, metallic-roughness materials (their textures named, the base colour's read) mapped onto glMaterial,
// KHR_lights_punctual lights and cameras, as docs/scene-format.md#gltf describes.
//
// This file loads the document: tinygltf parses the JSON, decodes data URIs and reads the .bin
// files (through the file callbacks below, which keep it inside the model's directory and away
// from images); then GltfReader (gltf_reader.h) checks everything it reads: indices, accessor
// ranges inside their buffers, numbers, the node hierarchy.
#include <glint/error.h>
#include <glint/io.h>

#include "core/text.h"
#include "io/gltf_reader.h"
#include "io/model_file.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <set>

namespace glint {

namespace {

// tinygltf holds the whole JSON document, and a few hundred bytes per value in its own structures:
// bounding the values bounds its memory, whatever the file size.
constexpr std::size_t kMaxJsonValues = std::size_t(1) << 22;
constexpr std::size_t kMaxJsonDepth = 128;

// --- the file callbacks tinygltf reads through ----------------------------------------------------

struct FsContext {
  std::string baseDir;  // absolute, ending in '/'
  bool confine = true;  // ModelOptions::confineUris
  std::filesystem::path realBase;  // baseDir with symbolic links resolved
  std::string refused;  // the first file refused for lying outside the model's directory
  std::set<std::string> images;  // the image files the URIs name: tinygltf leaves them to the reader
  std::uintmax_t bytesRead = 0;  // the .bin files together
};

// Only regular files reached by a URI relative to the model's directory (not tinygltf's fallback
// to the current directory, nothing with a scheme: there is no network access), and unless the
// scene opts out (confine_uris), only files inside that directory's tree once ".." and symbolic
// links are resolved: a model cannot make glint read /etc/passwd.
bool fileExists(const std::string& path, void* user) {
  auto* fs = static_cast<FsContext*>(user);
  if (path.compare(0, fs->baseDir.size(), fs->baseDir) != 0) return false;
  if (path.find("://") != std::string::npos) return false;
  std::error_code ec;
  if (fs->confine) {
    const std::filesystem::path real = std::filesystem::weakly_canonical(path, ec);
    if (ec || !detail::isInsideDirectory(real, fs->realBase)) {
      if (fs->refused.empty()) fs->refused = path.substr(fs->baseDir.size());
      return false;
    }
  }
  return std::filesystem::is_regular_file(path, ec);
}

std::string expandFilePath(const std::string& path, void*) { return path; }  // no shell expansion

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto* fs = static_cast<FsContext*>(user);
  auto failWith = [&](const std::string& why) {
    if (err) *err += why;
    return false;
  };
  // Refusing an image is safe: tinygltf then keeps its URI, with a warning glint does not show.
  if (fs->images.count(path)) return failWith("images are not read");
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return failWith("cannot be read");
  if (size > detail::kMaxModelBytes)
    return failWith("the file is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(detail::kMaxModelBytes));
  if (size > detail::kMaxModelBytes - std::min(fs->bytesRead, detail::kMaxModelBytes))
    return failWith("the model's files together are more than the limit of " + std::to_string(detail::kMaxModelBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) return failWith("cannot be read");
  out->resize(std::size_t(size));
  in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size));
  if (std::uintmax_t(in.gcount()) != size) return failWith("read failed");
  fs->bytesRead += size;
  return true;
}

bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "glint writes no files while loading a model";
  return false;
}

// Images are not decoded here: the reader decodes the base colour images it uses
// (GltfReader::textureImage). A data URI's bytes exist only now, so they are kept as they are
// (Image::as_is); an image in a buffer view is read from its buffer later.
bool keepEncodedImage(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                      int size, void*) {
  if (image->bufferView < 0 && bytes && size > 0) {
    image->image.assign(bytes, bytes + size);
    image->as_is = true;
  }
  return true;
}

std::string firstLine(const std::string& text) {
  std::size_t b = text.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  std::size_t e = text.find_first_of("\r\n", b);
  std::string line = text.substr(b, e == std::string::npos ? std::string::npos : e - b);
  while (!line.empty() && (line.back() == ' ' || line.back() == '.')) line.pop_back();
  return line;
}

// A pass over the JSON before tinygltf parses it, building nothing: a syntax error gets its line and
// column, and a document too big or too deep for tinygltf's memory and stack is refused. It notes
// the URIs of the images (/images/N/uri), so that the file callbacks can leave those files unread.
class JsonScan : public nlohmann::json_sax<nlohmann::json> {
public:
  std::string error;
  std::size_t errorAt = 0;
  std::vector<std::string> imageUris;  // not data URIs
  std::vector<std::string> required, used;  // extensionsRequired, extensionsUsed

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t& s) override {
    if (imageUri_ && s.rfind("data:", 0) != 0) imageUris.push_back(s);
    if (depth_ == 2 && list_) (list_ == 1 ? required : used).push_back(s);
    return value();
  }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(); }
  bool key(string_t& k) override {
    if (depth_ == 1) {
      inImages_ = k == "images";
      list_ = k == "extensionsRequired" ? 1 : k == "extensionsUsed" ? 2 : 0;
    }
    imageUri_ = inImages_ && depth_ == 3 && k == "uri";
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
    errorAt = position;
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line L, column C: <reason>"
    std::string what = e.what();
    if (what.rfind("[json.exception", 0) == 0 && what.find("] ") != std::string::npos) what = what.substr(what.find("] ") + 2);
    if (what.rfind("parse error", 0) == 0 && what.find(": ") != std::string::npos) what = what.substr(what.find(": ") + 2);
    error = what;
    return false;
  }

private:
  bool value() {
    imageUri_ = false;
    if (++values_ <= kMaxJsonValues) return true;
    error = "the JSON has more than " + std::to_string(kMaxJsonValues) + " values, the limit for a glTF file";
    return false;
  }
  bool open() {
    if (++depth_ > kMaxJsonDepth) {
      error = "the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels";
      return false;
    }
    return value();
  }
  bool close() {
    --depth_;
    return true;
  }
  std::size_t values_ = 0, depth_ = 0;
  bool inImages_ = false, imageUri_ = false;  // within the top level's "images"; the next value is an image's "uri"
  int list_ = 0;  // within the top level's extensionsRequired (1) or extensionsUsed (2)
};

// The document's image URIs and extension lists.
JsonScan scanJson(std::string_view json, const std::string& file, const char* what) {
  JsonScan scan;
  if (nlohmann::json::sax_parse(json.begin(), json.end(), &scan)) return scan;
  if (scan.error.empty()) scan.error = "cannot be parsed";
  if (scan.errorAt == 0) throw Error(file, "", "malformed glTF: " + scan.error);
  throw Error(file, std::string(what) + lineColumnText(json, scan.errorAt - 1),
              "invalid JSON: " + scan.error);
}

// The extensions glint honours (docs/scene-format.md#gltf-20).
bool honoured(const std::string& ext) {
  for (const char* e : {"KHR_lights_punctual", "KHR_materials_ior", "KHR_materials_emissive_strength",
                        "KHR_materials_transmission", "KHR_texture_transform", "KHR_materials_unlit"})
    if (ext == e) return true;
  return false;
}

// A required extension glint cannot honour is an error naming them all; a used one it ignores, one
// warning each (the file still renders, without what the extension adds).
void checkExtensions(const JsonScan& scan, const std::string& file, const ModelOptions& options,
                     std::vector<std::string>& honouredOut, std::vector<std::string>& ignoredOut) {
  std::string missing;
  int count = 0;
  for (const std::string& ext : scan.required)
    if (!honoured(ext)) {
      missing += (missing.empty() ? "" : ", ") + ext;
      ++count;
    }
  if (!missing.empty()) {
    std::string why = std::string(count == 1 ? "requires the extension " : "requires the extensions ") + missing +
                      ", which glint does not support";
    if (missing.find("KHR_draco_mesh_compression") != std::string::npos)
      why += " (its meshes are Draco-compressed: export or convert the file without mesh compression)";
    else if (missing.find("EXT_meshopt_compression") != std::string::npos)
      why += " (its buffers are meshopt-compressed: convert the file without compression)";
    throw Error(file, "/extensionsRequired", why);
  }
  for (const std::vector<std::string>* list : {&scan.used, &scan.required})
    for (const std::string& ext : *list) {
      std::vector<std::string>& out = honoured(ext) ? honouredOut : ignoredOut;
      if (std::find(out.begin(), out.end(), ext) != out.end()) continue;
      out.push_back(ext);
      if (!honoured(ext)) detail::warn(options, file, "uses the extension " + ext + ", which glint ignores (it is drawn without it)");
    }
}

}  // namespace

bool detail::isInsideDirectory(const std::filesystem::path& p, const std::filesystem::path& dir) {
  auto d = dir.begin(), q = p.begin();
  for (; d != dir.end(); ++d, ++q)
    if (q == p.end() || *q != *d) return false;
  return q != p.end();
}

// As tinygltf's dlib::urldecode, '+' included, so that the path is the one it opens.
std::string detail::decodeUri(const std::string& uri) {
  auto hex = [](char c) -> unsigned {
    if (c >= '0' && c <= '9') return unsigned(c - '0');
    if (c >= 'a' && c <= 'f') return unsigned(c - 'a' + 10);
    if (c >= 'A' && c <= 'F') return unsigned(c - 'A' + 10);
    return 0;
  };
  std::string out;
  for (std::size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && uri.size() > i + 2) {
      out += char((hex(uri[i + 1]) << 4) | hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

ImportedModel loadGltf(const std::filesystem::path& path, const ModelOptions& options) {
  const std::string name = path.string();
  std::string data = detail::readModelFile(path, name);
  FsContext fs;
  std::error_code ec;
  std::filesystem::path dir = std::filesystem::absolute(path, ec).parent_path();
  fs.baseDir = dir.string();
  if (fs.baseDir.empty() || fs.baseDir.back() != '/') fs.baseDir += '/';
  fs.confine = options.confineUris;
  fs.realBase = std::filesystem::weakly_canonical(dir, ec);

  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &writeWholeFile, &fs});
  loader.SetImageLoader(&keepEncodedImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  const bool binary = data.size() >= 4 && std::memcmp(data.data(), "glTF", 4) == 0;
  const std::size_t size = data.size();
  JsonScan scan;
  if (!binary) {
    scan = scanJson(data, name, "");
  } else if (size >= 20) {  // header, then the JSON chunk's length and type; tinygltf checks the rest
    std::uint32_t jsonLength;
    std::memcpy(&jsonLength, data.data() + 12, 4);
    if (std::uint64_t(jsonLength) + 20 <= size)
      scan = scanJson(std::string_view(data).substr(20, jsonLength), name, "the JSON chunk, ");
  }
  std::vector<std::string> honouredExt, ignoredExt;
  checkExtensions(scan, name, options, honouredExt, ignoredExt);  // before tinygltf, which fails on e.g. Draco's buffers
  for (const std::string& uri : scan.imageUris) fs.images.insert(fs.baseDir + detail::decodeUri(uri));  // tinygltf's join
  data.append(16, '\0');  // slack: tinygltf's GLB reader may look a few bytes past a short chunk
  try {
    if (binary)
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(data.data()),
                                       unsigned(size), fs.baseDir);
    else
      ok = loader.LoadASCIIFromString(&model, &err, &warn, data.data(), unsigned(size), fs.baseDir);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {  // e.g. std::out_of_range from a GLB buffer of length 0
    throw Error(name, "", std::string("malformed glTF: ") + e.what());
  }
  if (!ok) {
    if (!fs.refused.empty())
      throw Error(name, "", "the URI \"" + fs.refused +
                                "\" leads outside the model's directory (give the mesh shape \"confine_uris\": false to allow it)");
    std::string why = firstLine(err);
    throw Error(name, "", "malformed glTF" + (why.empty() ? std::string() : ": " + why));
  }
  detail::GltfReader reader(model, name, options);
  ImportedModel imported = reader.read();
  imported.extensionsHonoured = std::move(honouredExt);
  imported.extensionsIgnored = std::move(ignoredExt);
  return imported;
}

}  // namespace glint
