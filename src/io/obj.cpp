// Wavefront OBJ with MTL materials, read by tinyobjloader.
//
// tinyobjloader is lenient: it fills missing numbers with 0, reports bad references as warnings
// without a line, and silently ignores an undefined usemtl. So glint first checks the text itself
// (every number, index, mtllib and usemtl, with the file and line of the first problem), then lets
// tinyobjloader parse it, and builds the mesh from tinyobjloader's data: positions, normals, face
// corners and MTL values. The check also records what tinyobjloader does not keep: each vertex's w,
// each face's corner count and material, and which MTL keys each material gave.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/shapes.h>
#include <glint/texture.h>

#include "core/text.h"
#include "io/model_file.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <streambuf>
#include <unordered_map>

namespace glint {

namespace {


constexpr double kMaxMagnitude = 1e18;  // larger coordinates overflow a float in cross products
constexpr std::size_t kMaxMaterials = 65535;  // Mesh::vertexMaterial is 16-bit
constexpr std::uint32_t kNoMaterial = 0xffffffffu;

// Splits text into lines exactly as tinyobjloader's safeGetline does: "\n", "\r\n" or "\r" ends one.
class Lines {
public:
  explicit Lines(std::string_view text) : text_(text) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find_first_of("\r\n", pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end;
    if (pos_ < text_.size()) {
      if (text_[pos_] == '\r' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '\n') ++pos_;
      ++pos_;
    }
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }

private:
  std::string_view text_;
  std::size_t pos_ = 0, number_ = 0;
};

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (j > i) out.emplace_back(s.data() + i, j - i);
    i = j;
  }
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Errors at a line of one file.
struct Where {
  const std::string& file;
  std::size_t line;
  [[noreturn]] void fail(const std::string& msg) const { throw Error(file, "line " + std::to_string(line), msg); }
};

// tinyobjloader accumulates every digit of a number in a double: a longer number (which no
// exporter writes) can overflow there to inf or NaN even when its value is fine.
constexpr std::size_t kMaxNumberChars = 100;

float number(std::string_view tok, const Where& at) {
  if (tok.size() > kMaxNumberChars)
    at.fail("a number of " + std::to_string(tok.size()) + " characters (at most " + std::to_string(kMaxNumberChars) + ")");
  std::string_view digits = tok;
  if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-') digits.remove_prefix(1);  // some exporters write +1.0
  double v = 0.0;
  auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ptr != digits.data() + digits.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    at.fail("\"" + std::string(tok) + "\" is not a number");
  if (std::isnan(v) || (std::isinf(v) && ec == std::errc())) at.fail("\"" + std::string(tok) + "\" is not a finite number");
  if (ec == std::errc::result_out_of_range && std::fabs(v) < 1.0) v = 0.0;  // underflow: as good as 0
  else if (ec != std::errc() || std::fabs(v) > kMaxMagnitude)
    at.fail("\"" + std::string(tok) + "\" is out of range (numbers in a model are at most 1e18 in magnitude)");
  return float(v);
}

// --- MTL ------------------------------------------------------------------------------------------

// What the check learned of one material (tinyobjloader gives the values).
struct MtlInfo {
  std::string name, file;
  std::size_t line = 0;
  bool ka = false, kd = false, ks = false, ke = false, tf = false, ns = false, d = false, tr = false, ni = false, illum = false;
  int illumModel = 2;
  std::array<bool, 5> single{};  // Ka, Kd, Ks, Ke, Tf given as one number: g = b = r
  // map_Kd: the image (as written, relative to the MTL file's directory), its line, -clamp on,
  // and the -o (origin offset) and -s (scale) of its texture coordinates (u and v; w unused).
  std::string mapKd = {};
  std::size_t mapKdLine = 0;
  bool clamp = false;
  glm::vec2 offset{0.0f}, scale{1.0f};
};

// map_Kd [options] file (MTL spec, "Texture map statements"): the options glint reads (-clamp,
// -o u [v [w]] and -s u [v [w]], v defaulting to 0 and 1 as in the spec's defaults) and those it
// skips with their arguments; the file is what follows them (it may hold spaces).
// Returns the options it ignored, for one warning per file.
std::vector<std::string> parseMapKd(std::string_view line, MtlInfo& m, const Where& at) {
  std::vector<std::string_view> tok = split(line);
  std::vector<std::string> ignored;
  // The number of arguments of each option: -o, -s and -t take 1 to 3 numbers.
  auto arity = [](std::string_view o) -> int {
    if (o == "-blendu" || o == "-blendv" || o == "-cc" || o == "-clamp" || o == "-bm" || o == "-boost" ||
        o == "-imfchan" || o == "-texres" || o == "-type")
      return 1;
    if (o == "-mm") return 2;
    if (o == "-o" || o == "-s" || o == "-t") return 3;
    return -1;
  };
  auto isNumber = [](std::string_view t) {
    double v = 0.0;
    auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && ptr == t.data() + t.size();
  };
  std::size_t i = 1;
  while (i + 1 < tok.size() && tok[i].size() > 1 && tok[i][0] == '-') {
    const std::string_view option = tok[i++];
    const int n = arity(option);
    if (option == "-clamp") {
      if (tok[i] != "on" && tok[i] != "off") at.fail("map_Kd -clamp needs on or off, got \"" + std::string(tok[i]) + "\"");
      m.clamp = tok[i++] == "on";
      continue;
    }
    if (option == "-o" || option == "-s") {  // 1 to 3 numbers: u, v, w
      glm::vec2& into = option == "-o" ? m.offset : m.scale;
      int k = 0;
      for (; k < 3 && i + 1 < tok.size() && isNumber(tok[i]); ++k, ++i) {
        const float v = number(tok[i], at);
        if (!std::isfinite(v) || std::fabs(v) > 1e6f)
          at.fail("map_Kd " + std::string(option) + " " + std::string(tok[i]) + " is outside [-1e6, 1e6]");
        if (k < 2) into[k] = v;
      }
      if (k == 0) at.fail("map_Kd " + std::string(option) + " needs 1 to 3 numbers (u [v [w]])");
      continue;
    }
    ignored.emplace_back(option);
    if (n == 3) {  // 1 to 3 numbers
      for (int k = 0; k < 3 && i + 1 < tok.size() && isNumber(tok[i]); ++k) ++i;
    } else if (n > 0) {
      for (int k = 0; k < n && i + 1 < tok.size(); ++k) ++i;
    } else {  // unknown: its arguments are what comes before the next option or the file
      while (i + 1 < tok.size() && !(tok[i].size() > 1 && tok[i][0] == '-')) ++i;
    }
  }
  if (i >= tok.size()) at.fail("map_Kd needs an image file");
  // The file: the rest of the line as written, from its first token.
  const std::string_view rest = trim(line.substr(std::size_t(tok[i].data() - line.data())));
  m.mapKd = std::string(rest);
  m.mapKdLine = at.line;
  return ignored;
}

struct MtlFile {
  std::string name;  // path as opened
  std::string text;
};

// Checks one MTL file, appending its materials to `out` (names must be unique across files).
void checkMtl(const MtlFile& mtl, std::vector<MtlInfo>& out, std::map<std::string, std::size_t>& byName,
              const ModelOptions& options) {
  Lines lines(mtl.text);
  std::string_view text;
  MtlInfo* cur = nullptr;
  std::size_t clamped = 0, firstClampLine = 0;
  float firstClamp = 0.0f;
  std::vector<std::string> ignoredOptions;
  std::size_t firstIgnoredLine = 0;
  while (lines.next(text)) {
    const Where at{mtl.name, lines.number()};
    if (text.find('\0') != std::string_view::npos) at.fail("contains a NUL byte");
    std::vector<std::string_view> tok = split(text);
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::string_view key = tok[0];
    if (key == "newmtl") {
      std::string name(trim(trim(text).substr(6)));
      if (name.empty()) at.fail("newmtl needs a material name");
      auto [it, inserted] = byName.try_emplace(name, out.size());
      if (!inserted) {
        const MtlInfo& first = out[it->second];
        at.fail("material \"" + name + "\" is already defined (" + first.file + " line " + std::to_string(first.line) + ")");
      }
      out.push_back({name, mtl.name, lines.number()});
      cur = &out.back();
      continue;
    }
    if (key == "map_Kd") {
      if (!cur) at.fail("map_Kd before any newmtl");
      std::vector<std::string> ignored = parseMapKd(text, *cur, at);
      if (!ignored.empty() && ignoredOptions.empty()) firstIgnoredLine = lines.number();
      for (std::string& o : ignored)
        if (std::find(ignoredOptions.begin(), ignoredOptions.end(), o) == ignoredOptions.end()) ignoredOptions.push_back(std::move(o));
      continue;
    }
    const int color = key == "Ka" ? 0 : key == "Kd" ? 1 : key == "Ks" ? 2 : key == "Ke" ? 3 : key == "Tf" ? 4 : -1;
    const bool known = color >= 0 || key == "Ns" || key == "d" || key == "Tr" || key == "Ni" || key == "illum";
    if (!known) continue;  // map_Ks, Pr, ...: not part of the lighting model
    if (!cur) at.fail(std::string(key) + " before any newmtl");
    const std::size_t n = tok.size() - 1;
    if (color >= 0) {
      if (color == 4 && n >= 1 && (tok[1] == "spectral" || tok[1] == "xyz")) continue;  // Tf: optics only, left out
      if (n >= 1 && (tok[1] == "spectral" || tok[1] == "xyz"))
        at.fail(std::string(key) + " " + std::string(tok[1]) + " is not supported (give r g b)");
      if (n != 1 && n != 3) at.fail(std::string(key) + " needs 1 or 3 numbers (r [g b]), got " + std::to_string(n));
      for (std::size_t i = 1; i <= n; ++i) number(tok[i], at);
      bool* has[] = {&cur->ka, &cur->kd, &cur->ks, &cur->ke, &cur->tf};
      *has[color] = true;
      cur->single[std::size_t(color)] = n == 1;
      continue;
    }
    if (n != 1) at.fail(std::string(key) + " needs 1 number, got " + std::to_string(n));
    const float v = number(tok[1], at);
    if (key == "Ns") {
      if (v < 0.0f) at.fail("Ns " + fmtNumber(v) + " must not be negative");
      if (v > 128.0f && clamped++ == 0) {
        firstClamp = v;
        firstClampLine = lines.number();
      }
      cur->ns = true;
    } else if (key == "d" || key == "Tr") {
      if (v < 0.0f || v > 1.0f) at.fail(std::string(key) + " " + fmtNumber(v) + " is outside [0, 1]");
      (key == "d" ? cur->d : cur->tr) = true;
    } else if (key == "Ni") {
      if (v < 0.0f) at.fail("Ni " + fmtNumber(v) + " must not be negative");
      cur->ni = v > 0.0f;  // some exporters write Ni 0 for "none"
    } else {  // illum
      if (v != std::floor(v) || v < 0.0f || v > 10.0f) at.fail("illum " + std::string(tok[1]) + " is not an integer in [0, 10]");
      cur->illum = true;
      cur->illumModel = int(v);
    }
  }
  if (clamped > 0)
    detail::warn(options, mtl.name,
                 "line " + std::to_string(firstClampLine) + ": Ns " + fmtNumber(firstClamp) +
                     " is above OpenGL's limit of 128; clamped to 128" +
                     (clamped > 1 ? " (and " + std::to_string(clamped - 1) + " more Ns in this file)" : ""));
  if (!ignoredOptions.empty()) {
    std::string list;
    for (const std::string& o : ignoredOptions) list += (list.empty() ? "" : ", ") + o;
    detail::warn(options, mtl.name,
                 "line " + std::to_string(firstIgnoredLine) + ": map_Kd option" + (ignoredOptions.size() > 1 ? "s " : " ") + list +
                     (ignoredOptions.size() > 1 ? " are" : " is") + " not supported; ignored (glint reads -clamp, -o and -s)");
  }
}

// --- OBJ ------------------------------------------------------------------------------------------

struct Face {
  std::uint32_t corners;
  std::uint32_t material;  // index into the check's materials, or kNoMaterial
};

// The result of checking an OBJ file.
struct Checked {
  std::vector<float> w;              // per vertex
  std::vector<glm::vec4> colors;     // per vertex: its r g b, or white without
  bool hasColors = false;            // some vertex had a colour
  std::vector<Face> faces;           // in file order
  std::vector<MtlFile> mtlFiles;     // in order of first mtllib
  std::vector<MtlInfo> materials;    // in the order tinyobjloader will list them
  std::size_t corners = 0;
  std::uint64_t triangles = 0;
};

class ObjChecker {
public:
  ObjChecker(const std::string& file, std::filesystem::path dir, const ModelOptions& options)
      : file_(file), dir_(std::move(dir)), options_(options) {}

  Checked check(std::string_view text) {
    Lines lines(text);
    std::string_view line;
    while (lines.next(line)) {
      const Where at{file_, lines.number()};
      if (line.find('\0') != std::string_view::npos) at.fail("contains a NUL byte");
      std::vector<std::string_view> tok = split(line);
      if (tok.empty() || tok[0][0] == '#') continue;
      const std::string_view key = tok[0];
      if (key == "v") {
        // v x y z [w], or v x y z r g b: a vertex colour (the extension tinyobjloader reads).
        if (tok.size() != 4 && tok.size() != 5 && tok.size() != 7)
          at.fail("a vertex needs 3 coordinates (and an optional w, or a colour r g b)");
        float xyz[3];
        for (int i = 1; i <= 3; ++i) xyz[i - 1] = number(tok[std::size_t(i)], at);
        glm::vec4 rgb(1.0f);  // GL's current colour for a vertex without one
        if (tok.size() == 7) {
          for (int i = 0; i < 3; ++i) {
            rgb[i] = number(tok[std::size_t(4 + i)], at);
            if (!(rgb[i] >= 0.0f && rgb[i] <= 1.0f)) at.fail("a vertex colour's r, g and b must lie in [0, 1]");
          }
          out_.hasColors = true;
        }
        out_.colors.push_back(rgb);
        float w = tok.size() == 5 ? number(tok[4], at) : 1.0f;
        if (w == 0.0f) at.fail("a vertex's w must not be 0");
        for (float x : xyz)  // the position is (x, y, z) / w
          if (std::fabs(double(x) / double(w)) > kMaxMagnitude)
            at.fail("the vertex divided by its w (" + std::string(tok[4]) + ") is out of range (at most 1e18 in magnitude)");
        out_.w.push_back(w);
      } else if (key == "vn") {
        if (tok.size() != 4) at.fail("a normal needs 3 coordinates");
        for (int i = 1; i <= 3; ++i) number(tok[std::size_t(i)], at);
        ++normals_;
      } else if (key == "vt") {
        if (tok.size() < 2 || tok.size() > 4) at.fail("a texture coordinate needs 1 to 3 numbers");
        for (std::size_t i = 1; i < tok.size(); ++i) number(tok[i], at);
        ++texcoords_;
      } else if (key == "f") {
        if (tok.size() < 4) at.fail("a face needs at least 3 vertices");
        for (std::size_t k = 1; k < tok.size(); ++k) corner(tok[k], at);
        const std::uint32_t n = std::uint32_t(tok.size() - 1);
        out_.faces.push_back({n, material_});
        out_.corners += n;
        out_.triangles += n - 2;
        if (out_.triangles > options_.maxTriangles)
          at.fail("the model has more than " + std::to_string(options_.maxTriangles) +
                  " triangles, the limit for it here");
      } else if (key == "l" || key == "p") {
        for (std::size_t k = 1; k < tok.size(); ++k) corner(tok[k], at);  // tinyobjloader reads these too
      } else if (key == "vw") {
        at.fail("\"vw\" (skin weights) is not supported");
      } else if (key == "mtllib") {
        if (tok.size() < 2) at.fail("mtllib needs a file name");
        for (std::size_t k = 1; k < tok.size(); ++k) mtllib(std::string(tok[k]), at);
      } else if (key == "usemtl") {
        if (tok.size() != 2) at.fail("usemtl needs one material name (without spaces)");
        usemtl(std::string(tok[1]), at);
      } else if (key.substr(0, 6) == "usemtl" || key.substr(0, 6) == "mtllib") {
        at.fail("\"" + std::string(key) + "\": " + std::string(key.substr(0, 6)) + " needs a space before its argument");
      }
    }
    if (out_.faces.empty()) throw Error(file_, "", "contains no faces");
    return std::move(out_);
  }

private:
  // Resolves a 1-based (or negative, relative) OBJ index against `count` elements so far.
  void index(std::string_view tok, std::size_t count, const Where& at, const char* what) const {
    std::int64_t i = 0;
    auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), i);
    if (ec != std::errc() || ptr != tok.data() + tok.size())
      at.fail("\"" + std::string(tok) + "\" is not a valid " + what + " index");
    std::int64_t resolved = i > 0 ? i - 1 : std::int64_t(count) + i;
    if (i == 0 || resolved < 0 || resolved >= std::int64_t(count))
      at.fail(std::string(what) + " index " + std::to_string(i) + " refers to no " + what + " (" +
              std::to_string(count) + " defined so far)");
  }

  // v, v/vt, v//vn or v/vt/vn
  void corner(std::string_view tok, const Where& at) const {
    std::size_t s1 = tok.find('/');
    index(tok.substr(0, s1), out_.w.size(), at, "vertex");
    if (s1 == std::string_view::npos) return;
    std::size_t s2 = tok.find('/', s1 + 1);
    std::string_view vt = tok.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
    if (!vt.empty() || s2 == std::string_view::npos) index(vt, texcoords_, at, "texture coordinate");
    if (s2 != std::string_view::npos) index(tok.substr(s2 + 1), normals_, at, "normal");
  }

  void mtllib(const std::string& name, const Where& at) {
    std::filesystem::path rel(name);
    std::filesystem::path full = rel.is_absolute() ? rel : dir_ / rel;
    const std::string key = full.lexically_normal().string();
    for (const MtlFile& f : out_.mtlFiles)
      if (std::filesystem::path(f.name).lexically_normal().string() == key) return;  // loaded already
    std::error_code ec;
    if (!std::filesystem::exists(full, ec)) at.fail("material library \"" + name + "\": no such file (tried " + full.string() + ")");
    if (!std::filesystem::is_regular_file(full, ec)) at.fail("material library \"" + name + "\" is not a file (" + full.string() + ")");
    MtlFile mtl{full.string(), detail::readModelFile(full, full.string())};
    checkMtl(mtl, out_.materials, byName_, options_);
    out_.mtlFiles.push_back(std::move(mtl));
  }

  void usemtl(const std::string& name, const Where& at) {
    auto it = byName_.find(name);
    if (it != byName_.end()) {
      material_ = std::uint32_t(it->second);
      return;
    }
    if (out_.mtlFiles.empty()) at.fail("material \"" + name + "\" is not defined (no mtllib before this line)");
    std::string files;
    for (const MtlFile& f : out_.mtlFiles) files += (files.empty() ? "" : ", ") + f.name;
    at.fail("material \"" + name + "\" is not defined in " + files);
  }

  const std::string& file_;
  std::filesystem::path dir_;
  const ModelOptions& options_;
  Checked out_;
  std::size_t normals_ = 0, texcoords_ = 0;
  std::uint32_t material_ = kNoMaterial;
  std::map<std::string, std::size_t> byName_;
};

// Reads text in place (tinyobjloader takes a stream; a 1 GiB model should not be copied).
struct MemoryBuf : std::streambuf {
  MemoryBuf(const std::string& s) {
    char* p = const_cast<char*>(s.data());
    setg(p, p, p + s.size());
  }
};

// Hands tinyobjloader every MTL file the check read, all at its first mtllib (tinyobjloader reads
// only the first of several files on one mtllib line; the check has already made sure each usemtl
// follows the definition of its material).
class CheckedMaterials : public tinyobj::MaterialReader {
public:
  explicit CheckedMaterials(const std::vector<MtlFile>& files) : files_(files) {}
  bool operator()(const std::string&, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* matMap, std::string* warn, std::string* err) override {
    if (done_) return true;
    done_ = true;
    for (const MtlFile& f : files_) {
      MemoryBuf buf(f.text);
      std::istream in(&buf);
      std::vector<tinyobj::material_t> loaded;
      std::map<std::string, int> names;
      tinyobj::LoadMtl(&names, &loaded, &in, warn, err);
      // LoadMtl also appends an unnamed material at the end of a file without newmtl; the named
      // ones are the file's newmtl in order, as the check listed them.
      for (tinyobj::material_t& m : loaded) {
        if (m.name.empty()) continue;
        matMap->emplace(m.name, int(materials->size()));
        materials->push_back(std::move(m));
      }
    }
    return true;
  }

private:
  const std::vector<MtlFile>& files_;
  bool done_ = false;
};

glm::vec4 rgb(const tinyobj::real_t* c, bool single, float alpha = 1.0f) {
  return single ? glm::vec4(c[0], c[0], c[0], alpha) : glm::vec4(c[0], c[1], c[2], alpha);
}

// map_Kd images, each file loaded once per model (by its normalised path).
class TextureCache {
public:
  std::shared_ptr<const TextureImage> load(const MtlInfo& info) {
    const std::filesystem::path rel(info.mapKd);
    const std::filesystem::path dir = std::filesystem::path(info.file).parent_path();
    const std::filesystem::path full = (rel.is_absolute() || dir.empty() ? rel : dir / rel).lexically_normal();
    auto [it, inserted] = images_.try_emplace(full.string());
    if (inserted) {
      try {
        it->second = loadTextureImage(full);
      } catch (const Error& e) {
        images_.erase(it);
        throw Error(info.file, "line " + std::to_string(info.mapKdLine),
                    "map_Kd \"" + info.mapKd + "\" (" + full.string() + "): " + e.message(), e.kind());
      }
    }
    return it->second;
  }

private:
  std::map<std::string, std::shared_ptr<const TextureImage>> images_;
};

// MTL → glMaterial; keys the file does not give keep OpenGL's defaults. map_Kd modulates the lit
// colour (GL_MODULATE), repeating unless -clamp on; -s and -o are the texture matrix
// (s, t) -> (s scale.u + offset.u, t scale.v + offset.v), as viewers read them.
Material toMaterial(const tinyobj::material_t& t, const MtlInfo& info, TextureCache& textures) {
  Material m;
  if (info.ka) m.ambient = rgb(t.ambient, info.single[0]);
  if (info.kd) m.diffuse = rgb(t.diffuse, info.single[1]);
  if (info.ks) m.specular = rgb(t.specular, info.single[2]);
  if (info.ke) m.emission = rgb(t.emission, info.single[3]);
  if (info.d || info.tr) m.diffuse.a = t.dissolve;  // d wins over Tr (= 1 - d), as in tinyobjloader
  // A dissolved material is see-through: blended (docs/scene-format.md#alpha).
  if (m.diffuse.a < 1.0f) m.alphaMode = AlphaMode::Blend;
  if (info.ns) m.shininess = std::min(float(t.shininess), 128.0f);
  if (info.ni) m.ior = t.ior;
  // The ray-traced illumination models (MTL spec, "illum"): 3-7 add a mirror reflection weighted
  // by Ks; 4, 6, 7 and 9 a refraction weighted by Tf (the transmission filter), or by 1 - d
  // without Tf.
  const int illum = info.illum ? info.illumModel : 2;
  if (illum >= 3 && illum <= 7) m.reflective = glm::vec3(m.specular);
  if (illum == 4 || illum == 6 || illum == 7 || illum == 9)
    m.transmissive = info.tf ? glm::vec3(rgb(t.transmittance, info.single[4])) : glm::vec3(1.0f - m.diffuse.a);
  if (!info.mapKd.empty()) {
    Texture tex;
    tex.image = textures.load(info);
    if (info.clamp) tex.wrapS = tex.wrapT = TextureWrap::ClampToEdge;
    tex.matrix = glm::mat4(1.0f);
    tex.matrix[0][0] = info.scale.x;
    tex.matrix[1][1] = info.scale.y;
    tex.matrix[3][0] = info.offset.x;
    tex.matrix[3][1] = info.offset.y;
    m.texture = std::move(tex);
  }
  return m;
}

bool finiteMaterial(const Material& m) {
  for (const glm::vec4& c : {m.ambient, m.diffuse, m.specular, m.emission})
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(c[k])) return false;
  for (const glm::vec3& c : {m.reflective, m.transmissive})
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(c[k])) return false;
  return std::isfinite(m.shininess) && std::isfinite(m.ior);
}

struct VertexKey {
  std::int64_t v, vn, vt;
  std::uint32_t material;
  bool operator==(const VertexKey&) const = default;
};
struct VertexKeyHash {
  std::size_t operator()(const VertexKey& k) const {
    std::uint64_t h = std::uint64_t(k.v) * 0x9E3779B97F4A7C15ull;
    h ^= (std::uint64_t(k.vn) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2));
    h ^= (std::uint64_t(k.vt) + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2));
    h ^= (std::uint64_t(k.material) + 0x85EBCA77C2B2AE63ull + (h << 6) + (h >> 2));
    return std::size_t(h);
  }
};

Mesh build(const Checked& c, const tinyobj::attrib_t& attrib, const std::vector<tinyobj::shape_t>& shapes,
           const std::vector<tinyobj::material_t>& materials, const ModelOptions& options, const std::string& file) {
  // Averaged: face normals first, then smoothNormals welds and smooths them.
  const ObjNormals mode = options.normals == ObjNormals::Averaged ? ObjNormals::Face : options.normals;
  // tinyobjloader's face corners, concatenated in file order.
  std::vector<const tinyobj::index_t*> corners;
  corners.reserve(c.corners);
  for (const auto& s : shapes)
    for (const auto& i : s.mesh.indices) corners.push_back(&i);
  GLINT_CHECK(corners.size() == c.corners);
  GLINT_CHECK(materials.size() == c.materials.size());
  GLINT_CHECK(attrib.vertices.size() == 3 * c.w.size());
  // The check above read every number; tinyobjloader's own parse must agree that they are finite.
  for (const auto* values : {&attrib.vertices, &attrib.normals, &attrib.texcoords})
    for (float v : *values)
      if (!std::isfinite(v)) throw Error(file, "", "tinyobjloader read a number as infinite or NaN (a number it cannot parse)");

  Mesh m;
  TextureCache textures;
  // Texture coordinates when some corner has a vt; corners without take (0, 0), GL's current
  // texture coordinate.
  bool anyTexcoords = false;
  for (const tinyobj::index_t* i : corners) anyTexcoords = anyTexcoords || i->texcoord_index >= 0;
  auto texcoord = [&](int vt) {
    if (vt < 0) return glm::vec2(0.0f);
    return glm::vec2(attrib.texcoords[2 * std::size_t(vt)], attrib.texcoords[2 * std::size_t(vt) + 1]);
  };
  // Materials in order of first use; faces before any usemtl take OpenGL's default material.
  std::vector<std::uint32_t> slot(c.materials.size() + 1, kNoMaterial);
  bool anyMaterial = false;
  for (const Face& f : c.faces) anyMaterial = anyMaterial || f.material != kNoMaterial;
  auto slotOf = [&](std::uint32_t material) -> std::uint32_t {
    if (!anyMaterial) return 0;
    std::uint32_t& s = slot[material == kNoMaterial ? c.materials.size() : material];
    if (s == kNoMaterial) {
      if (m.materials.size() >= kMaxMaterials)
        throw Error(file, "", "uses more than " + std::to_string(kMaxMaterials) + " materials");
      s = std::uint32_t(m.materials.size());
      if (material == kNoMaterial) {
        m.materials.push_back(Material{});
        m.materialNames.push_back("(default)");
      } else {
        m.materials.push_back(toMaterial(materials[material], c.materials[material], textures));
        if (!finiteMaterial(m.materials.back()))
          throw Error(c.materials[material].file, "line " + std::to_string(c.materials[material].line),
                      "material \"" + c.materials[material].name + "\": tinyobjloader read a value as infinite or NaN");
        m.materialNames.push_back(c.materials[material].name);
      }
    }
    return s;
  };

  auto position = [&](std::int64_t v) {
    const float* p = &attrib.vertices[std::size_t(v) * 3];
    return glm::vec3(p[0], p[1], p[2]) / c.w[std::size_t(v)];
  };
  std::unordered_map<VertexKey, std::uint32_t, VertexKeyHash> shared;
  std::vector<std::uint16_t> vertexMaterial;
  auto emit = [&](const VertexKey& key, bool share, const glm::vec3& p, const glm::vec3& n) {
    if (share) {
      auto [it, inserted] = shared.try_emplace(key, std::uint32_t(m.positions.size()));
      if (!inserted) {
        m.indices.push_back(it->second);
        return;
      }
    }
    m.indices.push_back(std::uint32_t(m.positions.size()));
    m.positions.push_back(p);
    m.normals.push_back(n);
    if (c.hasColors) m.colors.push_back(c.colors[std::size_t(key.v)]);
    if (anyTexcoords) m.texcoords.push_back(texcoord(int(key.vt)));
    vertexMaterial.push_back(std::uint16_t(key.material));
  };

  std::size_t next = 0;
  for (const Face& f : c.faces) {
    const std::uint32_t s = slotOf(f.material);
    const tinyobj::index_t* const* face = &corners[next];
    next += f.corners;
    for (std::uint32_t k = 1; k + 1 < f.corners; ++k) {
      const tinyobj::index_t* tri[3] = {face[0], face[k], face[k + 1]};
      glm::vec3 p[3];
      for (int i = 0; i < 3; ++i) p[i] = position(tri[i]->vertex_index);
      if (glm::cross(p[1] - p[0], p[2] - p[0]) == glm::vec3(0.0f)) {
        ++m.droppedTriangles;
        continue;
      }
      const bool fileNormals =
          mode == ObjNormals::File && tri[0]->normal_index >= 0 && tri[1]->normal_index >= 0 && tri[2]->normal_index >= 0;
      if (fileNormals) {
        for (const tinyobj::index_t* i : tri) {
          const float* n = &attrib.normals[std::size_t(i->normal_index) * 3];
          emit({i->vertex_index, i->normal_index, i->texcoord_index, s}, true, position(i->vertex_index),
               glm::vec3(n[0], n[1], n[2]));
        }
      } else {
        const glm::vec3 n = faceNormal(p[0], p[1], p[2]);
        for (int i = 0; i < 3; ++i) emit({tri[i]->vertex_index, -1, tri[i]->texcoord_index, s}, false, p[i], n);
      }
    }
  }
  if (m.indices.empty())
    throw Error(file, "", "all of its " + std::to_string(m.droppedTriangles) + " triangles have zero area");
  // A zero normal from the file would light nothing: fall back to the face normal.
  for (std::size_t t = 0; t < m.indices.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      glm::vec3& n = m.normals[m.indices[t + std::size_t(k)]];
      if (n == glm::vec3(0.0f) || !std::isfinite(n.x + n.y + n.z))
        n = faceNormal(m.positions[m.indices[t]], m.positions[m.indices[t + 1]], m.positions[m.indices[t + 2]]);
    }
  if (!m.materials.empty()) m.vertexMaterial = std::move(vertexMaterial);
  if (options.normals == ObjNormals::Averaged) m = smoothNormals(m, options.creaseAngle);
  // Without vn every triangle gets its face normal: say so, since it looks like a shading bug.
  if (options.normals == ObjNormals::File && attrib.normals.empty())
    detail::warn(options, file,
                 "has no vertex normals (vn): it is drawn faceted; give its mesh shape \"normals\": \"averaged\" to "
                 "shade it smooth (or \"face\" to keep it faceted without this warning)");
  return m;
}

}  // namespace

Mesh loadObj(const std::filesystem::path& path, const ModelOptions& options) {
  const std::string name = path.string();
  const std::string text = detail::readModelFile(path, name);
  std::filesystem::path dir = path.parent_path();
  ObjChecker checker(name, dir.empty() ? std::filesystem::path(".") : dir, options);
  const Checked checked = checker.check(text);

  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  CheckedMaterials reader(checked.mtlFiles);
  MemoryBuf buf(text);
  std::istream in(&buf);
  // No triangulation: tinyobjloader splits quads along their shorter diagonal; glint fans in file order.
  if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &reader, /*triangulate=*/false,
                        /*default_vcols_fallback=*/false))
    throw Error(name, "", "tinyobjloader: " + std::string(trim(err.substr(0, err.find('\n')))));
  return build(checked, attrib, shapes, materials, options, name);
}

Mesh loadObj(const std::filesystem::path& path, ObjNormals normals) {
  ModelOptions options;
  options.normals = normals;
  return loadObj(path, options);
}

}  // namespace glint
