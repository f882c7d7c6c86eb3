#pragma once
/// @file
/// @brief Tangential behaviour of unbonded contacts: Coulomb friction (eq 24) or none.

#include <bit>
#include <cmath>
#include <cstdint>

namespace rockdem::contact {

/// @brief Coulomb friction (eq 24): an incremental tangential spring capped at mu * f_n.
struct coulomb {
  static constexpr bool tangential = true;
  /// @brief The tangential spring force, N/m, kept in the contact frame.
  struct state {
    double fs = 0;
  };
  /// @brief Advance the tangential spring by this step's slip and apply |f_s| <= mu f_n.
  static double slide(state& s, double ks, double vs, double dt, double fn, double mu) {
    s.fs -= ks * vs * dt;
    const double cap = mu * fn;  // eq 24
    if (std::abs(s.fs) > cap) s.fs = std::copysign(cap, s.fs);
    return s.fs;
  }
  /// Written only where it is not already +0 (bit for bit): most pairs that are tested apart
  /// were apart before, and a store would dirty their record's cache line for nothing.
  static void reset(state& s) {
    if (std::bit_cast<std::uint64_t>(s.fs) != 0) s.fs = 0;
  }
};

/// @brief No tangential force at all. The contact state then holds no tangential history (it is
/// an empty type stored with [[no_unique_address]]), and a scene with frictionless contacts and
/// no bonds has no rotational degrees of freedom.
struct frictionless {
  static constexpr bool tangential = false;
  struct state {};
  static double slide(state&, double, double, double, double, double) { return 0.0; }
  static void reset(state&) {}
};

}  // namespace rockdem::contact
