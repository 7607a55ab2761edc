// Radiosity solution files: the display mesh and its vertex radiances, so `glint render
// --solution FILE` draws from any camera without solving again.
//   .json: {"glint_radiosity_solution": 1, "method", "iterations", "remaining", "converged",
//           "elements", "positions": [x, y, z, ...], "radiance": [r, g, b, ...],
//           "indices": [...], "element": [...]}
//   .bin:  "GLINTRAD", then little-endian u32 version (1), u32 positions, u32 triangles,
//          u32 elements, i32 iterations, f64 remaining, u8 converged, u32 method length and its
//          bytes, then positions and radiance (f32 x 3 each), indices (u32 x 3), element (u32).
#include <glint/radiosity.h>

#include <glint/error.h>

#include "io/atomic_file.h"

#include <nlohmann/json.hpp>

#include <bit>
#include <cmath>
#include <limits>
#include <cstring>
#include <fstream>
#include <iterator>

namespace glint {

namespace {

static_assert(std::endian::native == std::endian::little, "solution files are written little-endian");

constexpr char kMagic[8] = {'G', 'L', 'I', 'N', 'T', 'R', 'A', 'D'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint64_t kMaxCount = std::uint64_t(1) << 28;

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

[[noreturn]] void fail(const std::string& path, const std::string& where, const std::string& message) {
  throw Error(path, where, message, ErrorKind::Io);
}

// Every count and index consistent, every value finite.
void validate(const RadiositySolution& s, const std::string& path) {
  if (s.radiance.size() != s.positions.size())
    fail(path, "radiance", std::to_string(s.radiance.size()) + " values for " + std::to_string(s.positions.size()) + " positions");
  if (s.indices.size() % 3 != 0) fail(path, "indices", "the count is not a multiple of 3");
  if (s.element.size() != s.indices.size() / 3)
    fail(path, "element", std::to_string(s.element.size()) + " values for " + std::to_string(s.indices.size() / 3) + " triangles");
  for (std::size_t i = 0; i < s.indices.size(); ++i)
    if (s.indices[i] >= s.positions.size())
      fail(path, "indices/" + std::to_string(i), "vertex " + std::to_string(s.indices[i]) + " does not exist");
  for (std::size_t i = 0; i < s.element.size(); ++i)
    if (s.element[i] >= s.elements) fail(path, "element/" + std::to_string(i), "element " + std::to_string(s.element[i]) + " does not exist");
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    const glm::vec3 p = s.positions[i], r = s.radiance[i];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)))
      fail(path, "positions/" + std::to_string(i), "not a finite point");
    if (!(std::isfinite(r.x) && std::isfinite(r.y) && std::isfinite(r.z) && r.x >= 0.0f && r.y >= 0.0f && r.z >= 0.0f))
      fail(path, "radiance/" + std::to_string(i), "radiance must be finite and not negative");
  }
}

std::vector<unsigned char> toJson(const RadiositySolution& s) {
  nlohmann::json j;
  j["glint_radiosity_solution"] = kVersion;
  j["method"] = s.method;
  j["iterations"] = s.iterations;
  j["remaining"] = s.remainingFraction;
  j["converged"] = s.converged;
  j["elements"] = s.elements;
  auto flat = [](const std::vector<glm::vec3>& v) {
    nlohmann::json a = nlohmann::json::array();
    for (const glm::vec3& p : v) a.insert(a.end(), {p.x, p.y, p.z});
    return a;
  };
  j["positions"] = flat(s.positions);
  j["radiance"] = flat(s.radiance);
  j["indices"] = s.indices;
  j["element"] = s.element;
  const std::string text = j.dump() + "\n";
  return {text.begin(), text.end()};
}

RadiositySolution fromJson(const std::string& text, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for numbers past a double
    fail(path, "", std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("glint_radiosity_solution")) fail(path, "", "not a glint radiosity solution (no \"glint_radiosity_solution\")");
  if (j["glint_radiosity_solution"] != kVersion) fail(path, "glint_radiosity_solution", "only version 1 is known");
  RadiositySolution s;
  // Numbers are checked before they are converted: a float or an integer out of the target's
  // range has no defined conversion (the fuzzer's 5e44 as an index).
  auto unsignedOf = [&](const nlohmann::json& v, const std::string& key) {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xFFFFFFFFull)
      fail(path, key, "expected an integer in 0..4294967295");
    return std::uint32_t(v.get<std::uint64_t>());
  };
  auto unsignedArray = [&](const char* key) {
    const nlohmann::json& a = j.at(key);
    if (!a.is_array()) fail(path, key, "expected an array of integers");
    std::vector<std::uint32_t> out;
    out.reserve(a.size());
    for (const nlohmann::json& v : a) out.push_back(unsignedOf(v, key));
    return out;
  };
  try {
    s.method = j.value("method", std::string());
    if (j.contains("iterations")) {
      const nlohmann::json& it = j["iterations"];
      if (!it.is_number_integer() || it.get<std::int64_t>() < 0 || it.get<std::int64_t>() > 2147483647)
        fail(path, "iterations", "expected an integer in 0..2147483647");
      s.iterations = int(it.get<std::int64_t>());
    }
    s.remainingFraction = j.value("remaining", 0.0);
    s.converged = j.value("converged", false);
    s.elements = unsignedOf(j.at("elements"), "elements");
    auto points = [&](const char* key) {
      const nlohmann::json& a = j.at(key);
      if (!a.is_array()) fail(path, key, "expected an array of numbers");
      std::vector<float> flat;
      flat.reserve(a.size());
      for (const nlohmann::json& v : a) {
        if (!v.is_number() || !(std::fabs(v.get<double>()) <= double(std::numeric_limits<float>::max())))
          fail(path, key, "expected finite numbers within a float's range");
        flat.push_back(float(v.get<double>()));
      }
      if (flat.size() % 3 != 0) fail(path, key, "the count is not a multiple of 3");
      std::vector<glm::vec3> v(flat.size() / 3);
      for (std::size_t i = 0; i < v.size(); ++i) v[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
      return v;
    };
    s.positions = points("positions");
    s.radiance = points("radiance");
    s.indices = unsignedArray("indices");
    s.element = unsignedArray("element");
  } catch (const nlohmann::json::exception& e) {
    fail(path, "", std::string("malformed solution: ") + e.what());
  }
  validate(s, path);
  return s;
}

template <class T>
void put(std::vector<unsigned char>& out, const T& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

std::vector<unsigned char> toBinary(const RadiositySolution& s) {
  std::vector<unsigned char> out(kMagic, kMagic + 8);
  put(out, kVersion);
  put(out, std::uint32_t(s.positions.size()));
  put(out, std::uint32_t(s.indices.size() / 3));
  put(out, s.elements);
  put(out, std::int32_t(s.iterations));
  put(out, s.remainingFraction);
  put(out, std::uint8_t(s.converged));
  put(out, std::uint32_t(s.method.size()));
  out.insert(out.end(), s.method.begin(), s.method.end());
  for (const glm::vec3& p : s.positions) put(out, p);
  for (const glm::vec3& r : s.radiance) put(out, r);
  for (std::uint32_t i : s.indices) put(out, i);
  for (std::uint32_t e : s.element) put(out, e);
  return out;
}

RadiositySolution fromBinary(const std::string& bytes, const std::string& path) {
  std::size_t at = 0;
  auto take = [&](void* dst, std::size_t n, const char* what) {
    if (bytes.size() - at < n) fail(path, what, "the file ends early (truncated?)");
    std::memcpy(dst, bytes.data() + at, n);
    at += n;
  };
  char magic[8];
  take(magic, 8, "header");
  if (std::memcmp(magic, kMagic, 8) != 0) fail(path, "header", "not a glint radiosity solution (no GLINTRAD header)");
  std::uint32_t version, positions, triangles, methodLength;
  std::uint8_t converged;
  RadiositySolution s;
  std::int32_t iterations;
  take(&version, 4, "version");
  if (version != kVersion) fail(path, "version", "only version 1 is known, not " + std::to_string(version));
  take(&positions, 4, "positions");
  take(&triangles, 4, "triangles");
  take(&s.elements, 4, "elements");
  take(&iterations, 4, "iterations");
  take(&s.remainingFraction, 8, "remaining");
  take(&converged, 1, "converged");
  take(&methodLength, 4, "method");
  if (positions > kMaxCount || triangles > kMaxCount || methodLength > 4096) fail(path, "header", "absurd counts");
  const std::uint64_t need = std::uint64_t(methodLength) + 24ull * positions + 16ull * triangles;
  if (bytes.size() - at != need) fail(path, "header", "the counts do not match the file's size (" + std::to_string(bytes.size()) + " bytes)");
  s.iterations = iterations;
  s.converged = converged != 0;
  s.method.resize(methodLength);
  take(s.method.data(), methodLength, "method");
  s.positions.resize(positions);
  s.radiance.resize(positions);
  s.indices.resize(std::size_t(triangles) * 3);
  s.element.resize(triangles);
  take(s.positions.data(), 12ull * positions, "positions");
  take(s.radiance.data(), 12ull * positions, "radiance");
  take(s.indices.data(), 12ull * triangles, "indices");
  take(s.element.data(), 4ull * triangles, "element");
  validate(s, path);
  return s;
}

}  // namespace

void writeRadiositySolution(const RadiositySolution& solution, const std::string& path) {
  if (endsWith(path, ".json")) writeFileAtomically(path, toJson(solution));
  else if (endsWith(path, ".bin")) writeFileAtomically(path, toBinary(solution));
  else fail(path, "", "a solution file is .json or .bin");
}

RadiositySolution readRadiositySolution(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "", "cannot open the solution file");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), kMagic, 8) == 0) return fromBinary(bytes, path);
  return fromJson(bytes, path);
}

}  // namespace glint
