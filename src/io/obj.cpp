// Wavefront OBJ geometry: v, vn and f statements (polygons fan-triangulated in file order).
// Other statements (vt, o, g, s, usemtl, mtllib, l, p) do not affect the geometry and are skipped.
#include <glint/error.h>
#include <glint/io.h>
#include <glint/shapes.h>

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace glint {

namespace {

constexpr std::uintmax_t kMaxObjBytes = 1u << 30;

struct Corner {
  std::int64_t v, vn;  // 0-based; vn = -1 when absent
};

class ObjReader {
public:
  ObjReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(std::size_t line, const std::string& msg) const {
    throw Error(file_, "line " + std::to_string(line), msg);
  }

  float number(std::string_view tok, std::size_t line) const {
    float v = 0.0f;
    std::string_view digits = tok;
    if (digits.size() > 1 && digits[0] == '+' && digits[1] != '-') digits.remove_prefix(1);  // some exporters write +1.0
    auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
    if (ec != std::errc() || ptr != digits.data() + digits.size())
      fail(line, "\"" + std::string(tok) + "\" is not a number");
    if (!std::isfinite(v)) fail(line, "\"" + std::string(tok) + "\" is not a finite number");
    return v;
  }

  // Resolves a 1-based (or negative, relative) OBJ index against `count` elements so far.
  std::int64_t index(std::string_view tok, std::size_t count, std::size_t line, const char* what) const {
    std::int64_t i = 0;
    auto [ptr, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), i);
    if (ec != std::errc() || ptr != tok.data() + tok.size())
      fail(line, "\"" + std::string(tok) + "\" is not a valid " + what + " index");
    std::int64_t resolved = i > 0 ? i - 1 : std::int64_t(count) + i;
    if (i == 0 || resolved < 0 || resolved >= std::int64_t(count))
      fail(line, std::string(what) + " index " + std::to_string(i) + " refers to no " + what + " (" +
                     std::to_string(count) + " defined so far)");
    return resolved;
  }

  void parse(std::istream& in) {
    std::string text;
    std::size_t lineNo = 0;
    while (std::getline(in, text)) {
      ++lineNo;
      if (!text.empty() && text.back() == '\r') text.pop_back();
      std::vector<std::string_view> tok = split(text);
      if (tok.empty() || tok[0][0] == '#') continue;
      if (tok[0] == "v") {
        if (tok.size() < 4 || tok.size() > 5) fail(lineNo, "a vertex needs 3 coordinates (and an optional w)");
        glm::vec3 p(number(tok[1], lineNo), number(tok[2], lineNo), number(tok[3], lineNo));
        if (tok.size() == 5) {
          float w = number(tok[4], lineNo);
          if (w == 0.0f) fail(lineNo, "a vertex's w must not be 0");
          p /= w;
        }
        positions_.push_back(p);
      } else if (tok[0] == "vn") {
        if (tok.size() != 4) fail(lineNo, "a normal needs 3 coordinates");
        normals_.push_back({number(tok[1], lineNo), number(tok[2], lineNo), number(tok[3], lineNo)});
      } else if (tok[0] == "vt") {
        ++texcoords_;
      } else if (tok[0] == "f") {
        if (tok.size() < 4) fail(lineNo, "a face needs at least 3 vertices");
        std::vector<Corner> face;
        for (std::size_t k = 1; k < tok.size(); ++k) face.push_back(corner(tok[k], lineNo));
        for (std::size_t k = 1; k + 1 < face.size(); ++k) triangles_.push_back({face[0], face[k], face[k + 1]});
      }
    }
    if (in.bad()) throw Error(file_, "", "read failed", ErrorKind::Io);
    if (triangles_.empty()) throw Error(file_, "", "contains no faces");
  }

  Mesh build(ObjNormals mode) const {
    Mesh m;
    std::map<std::pair<std::int64_t, std::int64_t>, std::uint32_t> shared;
    for (const auto& tri : triangles_) {
      bool haveNormals = mode == ObjNormals::File && tri[0].vn >= 0 && tri[1].vn >= 0 && tri[2].vn >= 0;
      if (haveNormals) {
        for (const Corner& c : tri) {
          auto [it, inserted] = shared.try_emplace({c.v, c.vn}, std::uint32_t(m.positions.size()));
          if (inserted) {
            m.positions.push_back(positions_[std::size_t(c.v)]);
            glm::vec3 n = normals_[std::size_t(c.vn)];
            m.normals.push_back(n);
          }
          m.indices.push_back(it->second);
        }
      } else if (mode == ObjNormals::Averaged) {
        for (const Corner& c : tri) {
          auto [it, inserted] = shared.try_emplace({c.v, -1}, std::uint32_t(m.positions.size()));
          if (inserted) {
            m.positions.push_back(positions_[std::size_t(c.v)]);
            m.normals.push_back(glm::vec3(0.0f));
          }
          m.indices.push_back(it->second);
        }
      } else {
        glm::vec3 p[3] = {positions_[std::size_t(tri[0].v)], positions_[std::size_t(tri[1].v)], positions_[std::size_t(tri[2].v)]};
        glm::vec3 n = faceNormal(p[0], p[1], p[2]);
        for (int k = 0; k < 3; ++k) {
          m.indices.push_back(std::uint32_t(m.positions.size()));
          m.positions.push_back(p[k]);
          m.normals.push_back(n);
        }
      }
    }
    if (mode == ObjNormals::Averaged) averageNormals(m);
    // A zero normal from the file would light nothing: fall back to the face normal.
    for (std::size_t t = 0; t < m.indices.size(); t += 3)
      for (int k = 0; k < 3; ++k) {
        glm::vec3& n = m.normals[m.indices[t + std::size_t(k)]];
        if (n == glm::vec3(0.0f))
          n = faceNormal(m.positions[m.indices[t]], m.positions[m.indices[t + 1]], m.positions[m.indices[t + 2]]);
      }
    return m;
  }

private:
  static std::vector<std::string_view> split(const std::string& s) {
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

  Corner corner(std::string_view tok, std::size_t line) const {
    // v, v/vt, v//vn or v/vt/vn
    std::size_t s1 = tok.find('/');
    Corner c{index(tok.substr(0, s1), positions_.size(), line, "vertex"), -1};
    if (s1 == std::string_view::npos) return c;
    std::size_t s2 = tok.find('/', s1 + 1);
    std::string_view vt = tok.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
    if (!vt.empty()) index(vt, texcoords_, line, "texture coordinate");
    if (s2 != std::string_view::npos) c.vn = index(tok.substr(s2 + 1), normals_.size(), line, "normal");
    return c;
  }

  std::string file_;
  std::vector<glm::vec3> positions_, normals_;
  std::size_t texcoords_ = 0;
  std::vector<std::array<Corner, 3>> triangles_;
};

}  // namespace

Mesh loadObj(const std::filesystem::path& path, ObjNormals normals) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(name, "", "no such file");
  if (std::filesystem::is_directory(path, ec)) throw Error(name, "", "is a directory, not a model file");
  auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxObjBytes)
    throw Error(name, "", "the model is " + std::to_string(size) + " bytes, more than the limit of " + std::to_string(kMaxObjBytes));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(name, "", "cannot be read");
  ObjReader reader(name);
  reader.parse(in);
  return reader.build(normals);
}

}  // namespace glint
