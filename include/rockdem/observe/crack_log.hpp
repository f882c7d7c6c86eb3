#pragma once
/// @file
/// @brief The crack log: every bond breakage (time, step, position, mode, sigma, tau, AE energy).

#include "rockdem/bond/crack.hpp"

#include <cstddef>
#include <vector>

namespace rockdem::observe {

/// @brief Keeps every crack in order of occurrence, with running totals.
struct crack_log {
  static constexpr bool enabled = true;
  std::vector<bond::crack> cracks;
  std::size_t tensile = 0;
  std::size_t shear = 0;
  double energy = 0;  ///< cumulative eq 15 energy, J/m

  void record(const bond::crack& c) {
    cracks.push_back(c);
    (c.mode == bond::crack_mode::tensile ? tensile : shear) += 1;
    energy += c.energy;
  }
  bool operator==(const crack_log&) const = default;
};

/// @brief No log: breakage still happens, nothing is recorded and nothing is stored.
struct no_crack_log {
  static constexpr bool enabled = false;
  void record(const bond::crack&) {}
  bool operator==(const no_crack_log&) const = default;
};

}  // namespace rockdem::observe
