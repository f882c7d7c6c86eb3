#pragma once
/// @file
/// @brief A packing with part of its bonds removed at random: a lower mean coordination on the
/// same geometry (docs/packing-study.md).

#include "rockdem/core/error.hpp"
#include "rockdem/specimen/constructive_packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <utility>

namespace rockdem::specimen {

/// @brief Require a removed fraction in [0, 1), named `removed_bonds` in the error.
inline void require_removed_fraction(double fraction) {
  if (!(fraction >= 0.0 && fraction < 1.0))
    rockdem::detail::throw_range("removed_bonds", fraction, "[0, 1)");
}

/// @brief Remove round(fraction x bonds) of the packing's bonds, drawn without replacement (a
/// partial Fisher-Yates shuffle on a 64-bit Mersenne Twister seeded from `seed`); the rest stay
/// sorted. The disks stay where they are, so the geometry and the porosity are the packing's and
/// a disk may be left with fewer than three bonds; touching pairs whose bond is removed still
/// meet through the contact law. Section 4.1 of the paper bonds every touching pair: this is a
/// variant of it, 0 leaves the packing as it is.
inline void remove_bonds(packing& pk, double fraction, std::uint64_t seed) {
  require_removed_fraction(fraction);
  auto& b = pk.bonds;
  const std::size_t n = b.size();
  const auto drop = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(n)));
  if (drop == 0) return;
  std::mt19937_64 g(0x9e3779b97f4a7c15ULL ^ seed);
  for (std::size_t k = 0; k < drop; ++k) {
    const std::size_t j = k + static_cast<std::size_t>(g() % (n - k));
    std::swap(b[k], b[j]);
  }
  b.erase(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(drop));
  std::sort(b.begin(), b.end());
}

}  // namespace rockdem::specimen
