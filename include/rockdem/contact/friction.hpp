#pragma once
/// @file
/// @brief Tangential behaviour of unbonded contacts: Coulomb friction (eq 24) or none.

#include "rockdem/contact/kinematics.hpp"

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
  /// @brief The tangential spring force, N/m.
  static double force(const state& s) { return s.fs; }
  /// @brief Energy over one step, J/m, from the forces fs0, fs1 (N/m) and stiffnesses ks0, ks1
  /// (Pa) of the previous and the current level and the step's slip vs dt. The trial force
  /// fs* = fs0 - ks1 vs dt is capped at mu fn (eq 24): the slip (fs* - fs1) / ks1 at the mean
  /// force (fs0 + fs1) / 2 is dissipated (the trapezoidal rule). The spring's energy
  /// fs^2 / (2 ks) changes by fs0^2 / 2 (1/ks1 - 1/ks0) when ks follows the normal force at a
  /// fixed fs (eq 20): created, without work. Nothing where ks1 = 0 (no tangential spring).
  static tangential_energy work(double fs0, double ks0, double fs1, double ks1, double vs,
                                double dt) {
    tangential_energy e;
    if (ks1 == 0) return e;
    const double trial = fs0 - ks1 * vs * dt;
    e.dissipated = 0.5 * (fs0 + fs1) * (trial - fs1) / ks1;
    if (ks0 > 0) e.created = 0.5 * fs0 * fs0 * (1.0 / ks1 - 1.0 / ks0);
    return e;
  }
  /// @brief A contact that opens loses its spring's energy fs0^2 / (2 ks0), J/m.
  static double opening(double fs0, double ks0) {
    return fs0 != 0 && ks0 > 0 ? fs0 * fs0 / (2.0 * ks0) : 0.0;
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
  static double force(const state&) { return 0.0; }
  static tangential_energy work(double, double, double, double, double, double) { return {}; }
  static double opening(double, double) { return 0.0; }
};

}  // namespace rockdem::contact
