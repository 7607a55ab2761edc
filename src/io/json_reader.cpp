#include "io/json_reader.h"

#include "core/text.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <set>

namespace glint::json_io {

std::string joinNames(std::initializer_list<const char*> names) {
  std::string s;
  for (const char* n : names) s += (s.empty() ? "" : ", ") + std::string(n);
  return s;
}

const char* typeName(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return "a string";
    case json::value_t::boolean: return "a boolean";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "a number";
    default: return "an unsupported value";
  }
}

// JSON Pointer escaping (RFC 6901) of one key.
std::string escapeKey(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

void JsonReader::fail(const std::string& path, const std::string& message) const {
  throw Error(file_, path.empty() ? "/" : path, message);
}

void JsonReader::requireObject(const json& j, const std::string& path) const {
  if (!j.is_object()) fail(path, std::string("expected an object, got ") + typeName(j));
}
void JsonReader::allowKeys(const json& j, const std::string& path, std::initializer_list<const char*> allowed) const {
  requireObject(j, path);
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok)
      fail(path + "/" + escapeKey(it.key()),
           "unknown key \"" + it.key() + "\" (expected one of: " + joinNames(allowed) + ")");
  }
}
// A number as the file wrote it, for messages: integers exactly (18446744073709551615, not the
// double nearest it), others as the shortest text of their double.
std::string numberText(const json& j) {
  if (j.is_number_unsigned()) return std::to_string(j.get<std::uint64_t>());
  if (j.is_number_integer()) return std::to_string(j.get<std::int64_t>());
  return fmtNumber(j.get<double>());
}

double JsonReader::number(const json& j, const std::string& path) const {
  if (!j.is_number()) fail(path, std::string("expected a number, got ") + typeName(j));
  double v = j.get<double>();
  if (!std::isfinite(v)) fail(path, "must be a finite number");
  return v;
}
float JsonReader::numberIn(const json& j, const std::string& path, double lo, double hi) const {
  double v = number(j, path);
  if (v < lo || v > hi) fail(path, numberText(j) + " is outside [" + fmtNumber(lo) + ", " + fmtNumber(hi) + "]");
  return float(v);
}
float JsonReader::positive(const json& j, const std::string& path) const {
  double v = number(j, path);
  if (!(v > 0.0) || v > 1e30) fail(path, numberText(j) + " must be greater than 0 (and at most 1e30)");
  return float(v);
}
float JsonReader::finiteFloat(const json& j, const std::string& path) const {
  double v = number(j, path);
  if (std::fabs(v) > 3.0e38) fail(path, numberText(j) + " does not fit a 32-bit float");
  return float(v);
}
int JsonReader::integer(const json& j, const std::string& path, long lo, long hi) const {
  double v = number(j, path);
  if (v != std::floor(v)) fail(path, numberText(j) + " must be an integer");
  if (v < double(lo) || v > double(hi))
    fail(path, numberText(j) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return int(v);
}
bool JsonReader::boolean(const json& j, const std::string& path) const {
  if (!j.is_boolean()) fail(path, std::string("expected true or false, got ") + typeName(j));
  return j.get<bool>();
}
std::string JsonReader::string(const json& j, const std::string& path) const {
  if (!j.is_string()) fail(path, std::string("expected a string, got ") + typeName(j));
  return j.get<std::string>();
}
std::vector<float> JsonReader::floats(const json& j, const std::string& path, std::size_t minLen, std::size_t maxLen) const {
  if (!j.is_array()) fail(path, std::string("expected an array of numbers, got ") + typeName(j));
  if (j.size() < minLen || j.size() > maxLen) {
    std::string want = minLen == maxLen ? std::to_string(minLen) : std::to_string(minLen) + " or " + std::to_string(maxLen);
    fail(path, "expected " + want + " numbers, got " + std::to_string(j.size()));
  }
  std::vector<float> out;
  for (std::size_t i = 0; i < j.size(); ++i) out.push_back(finiteFloat(j[i], path + "/" + std::to_string(i)));
  return out;
}
glm::vec3 JsonReader::vec3(const json& j, const std::string& path) const {
  auto v = floats(j, path, 3, 3);
  return {v[0], v[1], v[2]};
}
glm::vec4 JsonReader::vec4(const json& j, const std::string& path) const {
  auto v = floats(j, path, 4, 4);
  return {v[0], v[1], v[2], v[3]};
}
// [r,g,b] or [r,g,b,a]; OpenGL accepts any value for colours (they are clamped after lighting).
glm::vec4 JsonReader::color(const json& j, const std::string& path) const {
  auto v = floats(j, path, 3, 4);
  return {v[0], v[1], v[2], v.size() == 4 ? v[3] : 1.0f};
}

// A list of ops composed as successive glTranslate/glRotate/glScale/glMultMatrix calls:
// M = op0 * op1 * ... so the last op touches the vertices first.
glm::mat4 JsonReader::transform(const json& j, const std::string& path) const {
  if (!j.is_array()) fail(path, std::string("expected an array of transform ops, got ") + typeName(j));
  glm::mat4 m(1.0f);
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string p = path + "/" + std::to_string(i);
    const json& op = j[i];
    requireObject(op, p);
    if (op.size() != 1) fail(p, "a transform op has exactly one key: translate, rotate, scale or matrix");
    const std::string key = op.begin().key();
    const std::string vp = p + "/" + escapeKey(key);
    const json& v = op.begin().value();
    if (key == "translate") {
      m = glm::translate(m, vec3(v, vp));
    } else if (key == "rotate") {
      auto r = floats(v, vp, 4, 4);
      glm::vec3 axis(r[1], r[2], r[3]);
      if (glm::length(axis) == 0.0f) fail(vp, "the rotation axis must not be zero");
      m = glm::rotate(m, glm::radians(r[0]), axis);  // glRotate normalizes the axis (§2.11.2)
    } else if (key == "scale") {
      m = glm::scale(m, vec3(v, vp));
    } else if (key == "matrix") {
      auto f = floats(v, vp, 16, 16);
      m = m * glm::make_mat4(f.data());  // column-major, as glMultMatrixf
    } else {
      fail(vp, "unknown transform op \"" + key + "\" (expected one of: translate, rotate, scale, matrix)");
    }
  }
  if (!std::isfinite(glm::determinant(m))) fail(path, "the transform overflows");
  return m;
}

glm::vec3 JsonReader::unitColor(const json& j, const std::string& path) const {
  const std::vector<float> v = floats(j, path, 3, 3);
  for (std::size_t i = 0; i < 3; ++i)
    if (v[i] < 0.0f || v[i] > 1.0f) fail(path + "/" + std::to_string(i), fmtNumber(v[i]) + " is outside [0, 1]");
  return {v[0], v[1], v[2]};
}

namespace {

constexpr std::size_t kMaxDepth = 256;  // scenes nest 5 deep; this bounds the DOM's recursion

// A first pass over the text that builds nothing: duplicate keys (nlohmann keeps the last one
// silently), nesting too deep, numbers that overflow a double and syntax errors, each reported
// with its JSON path or line and column. Linear in the text: nlohmann's callback parser, used
// before, scanned every sibling at each object's end (quadratic on 80,000 materials).
class StrictScan : public json::json_sax_t {
public:
  StrictScan(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }
  bool key(string_t& key) override {
    Frame& f = stack_.back();
    f.key = key;
    if (!f.keys.insert(key).second) throw Error(file_, path(), "duplicate key \"" + key + "\"");
    return true;
  }
  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) override {
    std::string what = e.what();
    if (e.id == 406) {  // out_of_range.406: a number too large for a double (e.g. 1e400)
      const std::size_t at = what.find("number overflow");
      throw Error(file_, path(), at == std::string::npos ? what : what.substr(at));
    }
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line L, column C: <reason>"
    const std::size_t colon = what.find(": ", what.find("parse error"));
    const std::string reason = colon == std::string::npos ? what : what.substr(colon + 2);
    throw Error(file_, lineColumnText(text_, position == 0 ? 0 : position - 1), "invalid JSON: " + reason);
  }

private:
  struct Frame {
    bool array;
    std::size_t index = 0;  // arrays: the element being read
    std::string key;        // objects: the member being read
    std::set<std::string> keys;
  };
  // The path of the value being read.
  std::string path() const {
    std::string p;
    for (const Frame& f : stack_) p += "/" + (f.array ? std::to_string(f.index) : escapeKey(f.key));
    return p.empty() ? "/" : p;
  }
  bool value() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
    return true;
  }
  bool open(bool array) {
    if (stack_.size() >= kMaxDepth)
      throw Error(file_, path(), "the JSON nests deeper than " + std::to_string(kMaxDepth) + " levels");
    stack_.emplace_back().array = array;
    return true;
  }
  bool close() {
    stack_.pop_back();
    return value();
  }

  std::string_view text_;
  const std::string& file_;
  std::vector<Frame> stack_;
};

}  // namespace

json parseStrict(std::string_view text, const std::string& file) {
  StrictScan scan(text, file);
  json::sax_parse(text.begin(), text.end(), &scan);
  return json::parse(text.begin(), text.end());  // valid now, and at most kMaxDepth deep
}

}  // namespace glint::json_io
