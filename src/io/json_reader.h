// Reading values out of a scene file's JSON, each checked and, when wrong, reported with the file
// and the JSON path (docs/scene-format.md): the one place the scene format's value rules live.
#pragma once
#include <glint/error.h>
#include <glint/scene.h>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace glint::json_io {

using json = nlohmann::json;

const char* typeName(const json& j);
std::string escapeKey(const std::string& key);  // JSON Pointer escaping (RFC 6901)
std::string joinNames(std::initializer_list<const char*> names);
std::string numberText(const json& j);  // a number for messages, integers exactly

// Parses strict JSON: duplicate keys are an error naming their path; syntax errors name the line
// and column.
json parseStrict(std::string_view text, const std::string& file);

class JsonReader {
public:
  explicit JsonReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(const std::string& path, const std::string& message) const;

  void requireObject(const json& j, const std::string& path) const;
  void allowKeys(const json& j, const std::string& path, std::initializer_list<const char*> allowed) const;
  double number(const json& j, const std::string& path) const;          // finite
  float numberIn(const json& j, const std::string& path, double lo, double hi) const;
  float positive(const json& j, const std::string& path) const;         // (0, 1e30]
  float finiteFloat(const json& j, const std::string& path) const;      // fits a float
  int integer(const json& j, const std::string& path, long lo, long hi) const;
  bool boolean(const json& j, const std::string& path) const;
  std::string string(const json& j, const std::string& path) const;
  std::vector<float> floats(const json& j, const std::string& path, std::size_t minLen, std::size_t maxLen) const;
  glm::vec3 vec3(const json& j, const std::string& path) const;
  glm::vec4 vec4(const json& j, const std::string& path) const;
  // [r,g,b] or [r,g,b,a]; OpenGL accepts any value for colours (they are clamped after lighting).
  glm::vec4 color(const json& j, const std::string& path) const;
  // [r,g,b], each in [0, 1].
  glm::vec3 unitColor(const json& j, const std::string& path) const;
  // A list of ops composed as successive glTranslate/glRotate/glScale/glMultMatrix calls.
  glm::mat4 transform(const json& j, const std::string& path) const;

  // One of the names, reported with all of them when it is none.
  template <typename E>
  E choice(const json& j, const std::string& path, std::initializer_list<NamedValue<E>> options) const {
    return choiceIn(j, path, options.begin(), options.end());
  }
  template <typename E, std::size_t N>
  E choice(const json& j, const std::string& path, const NamedValue<E> (&options)[N]) const {
    return choiceIn(j, path, options, options + N);
  }

private:
  template <typename E>
  E choiceIn(const json& j, const std::string& path, const NamedValue<E>* begin, const NamedValue<E>* end) const {
    const std::string s = string(j, path);
    std::string names;
    for (const NamedValue<E>* o = begin; o != end; ++o) {
      if (s == o->name) return o->value;
      names += (names.empty() ? "" : ", ") + std::string("\"") + o->name + "\"";
    }
    fail(path, "\"" + s + "\" is not one of " + names);
  }

  std::string file_;
};

}  // namespace glint::json_io
