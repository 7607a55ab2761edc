// Text helpers shared by the readers: numbers printed as written, places in a text.
#pragma once
#include <charconv>
#include <cstdio>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

namespace glint {

// Shortest text that reads back as the same value: a float the scene held as 0.05 prints "0.05".
template <class T>
std::string fmtNumber(T v) {
  static_assert(std::is_floating_point_v<T>);
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Three significant digits, for derived values in messages (a ratio, a distance).
inline std::string fmtShort(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// Line and column (1-based) of the byte at `offset`.
inline std::pair<std::size_t, std::size_t> lineColumn(std::string_view text, std::size_t offset) {
  std::size_t line = 1, col = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

// "line L, column C" of the byte at `offset`.
inline std::string lineColumnText(std::string_view text, std::size_t offset) {
  auto [line, col] = lineColumn(text, offset);
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

}  // namespace glint
