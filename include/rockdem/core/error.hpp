#pragma once
/// @file
/// @brief Exceptions thrown by rockdem: bad parameters, unstable runs, unreadable files.

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rockdem {

/// @brief A parameter is outside its allowed range. The message names the parameter, its value
/// and the range, e.g. "particle_poissons_ratio = 0.7 is outside the allowed range (-1, 0.5)".
class parameter_error : public std::invalid_argument {
public:
  using std::invalid_argument::invalid_argument;
};

/// @brief A run became numerically unstable (non-finite state, runaway kinetic energy, a time
/// step above the stable bound). The message says what went wrong and at which step.
class instability_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// @brief A file could not be read or written (missing, truncated, corrupted, wrong version).
class io_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

namespace detail {

inline std::string format_value(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

[[noreturn]] inline void throw_range(std::string_view name, double value, std::string_view range) {
  throw parameter_error(std::string(name) + " = " + format_value(value) +
                        " is outside the allowed range " + std::string(range));
}

}  // namespace detail

/// @brief Require `value > 0` and finite.
inline void require_positive(std::string_view name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) detail::throw_range(name, value, "(0, inf)");
}

/// @brief Require `value >= 0` and finite.
inline void require_non_negative(std::string_view name, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) detail::throw_range(name, value, "[0, inf)");
}

/// @brief Require `lo < value < hi` (open interval).
inline void require_open(std::string_view name, double value, double lo, double hi) {
  if (!(value > lo && value < hi))
    detail::throw_range(name, value,
                        "(" + detail::format_value(lo) + ", " + detail::format_value(hi) + ")");
}

/// @brief Require `lo <= value <= hi` (closed interval).
inline void require_closed(std::string_view name, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    detail::throw_range(name, value,
                        "[" + detail::format_value(lo) + ", " + detail::format_value(hi) + "]");
}

}  // namespace rockdem
