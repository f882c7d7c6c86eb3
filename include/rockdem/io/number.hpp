#pragma once
/// @file
/// @brief Numbers as text that read back exactly: the number format of the text writers
/// (csv.hpp, vtk.hpp) and of the programs' messages and plot labels.

#include <charconv>
#include <concepts>
#include <cstddef>
#include <string>
#include <string_view>

namespace rockdem::io {

/// @brief Append the shortest decimal that reads back (strtod, std::from_chars, Python's float)
/// as the very same double: std::to_chars without a precision, which guarantees the round trip.
/// Non-finite values come out as `inf`, `-inf` and `nan`, which strtod reads back.
inline void append_number(std::string& out, double v) {
  char buf[32];  // the longest shortest form, "-2.2250738585072014e-308", is 24 characters
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out += std::string_view(buf, static_cast<std::size_t>(res.ptr - buf));
}

/// @brief Append an integer in decimal (not bool: write bools as words where they occur).
template <std::integral T>
  requires(!std::same_as<T, bool>)
inline void append_number(std::string& out, T v) {
  char buf[24];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  // Through a string_view: GCC 12 warns (-Wrestrict, a known false positive in its
  // std::string, GCC bug 105329) on append(first, last) here.
  out += std::string_view(buf, static_cast<std::size_t>(res.ptr - buf));
}

/// @brief The double as append_number writes it.
inline std::string format_number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

/// @brief The integer as append_number writes it.
template <std::integral T>
  requires(!std::same_as<T, bool>)
inline std::string format_number(T v) {
  std::string s;
  append_number(s, v);
  return s;
}

}  // namespace rockdem::io
