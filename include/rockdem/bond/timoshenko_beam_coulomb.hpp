#pragma once
/// @file
/// @brief The paper's bond with a Coulomb shear strength: tau_c plus friction times the bond's
/// compressive normal stress (a variant of section 2.2's criterion 2), over the paper's tension
/// or the extreme fibre's.

#include "rockdem/bond/timoshenko_beam.hpp"
#include "rockdem/bond/timoshenko_beam_fibre.hpp"
#include "rockdem/core/error.hpp"

#include <algorithm>
#include <optional>

namespace rockdem::bond {

/// @brief The springs, stiffnesses, state and tensile criterion of `Tension` (timoshenko_beam:
/// the paper's eq 13; timoshenko_beam_fibre: the extreme fibre), with the shear criterion
/// |tau| >= tau_c + mu max(sigma, 0) (sigma = F_n / D > 0 in compression, eq 13-14): a bond
/// pressed together holds more shear, as a cohesive-frictional interface does. mu = 0 is
/// `Tension`'s bond. The paper's criterion 2 has no normal-stress term; this law tests whether
/// one keeps the bonds under the platens of a Brazilian test from breaking in shear
/// (docs/laboratory-tension-brazilian.md).
///
/// The SIMD lanes run `Tension`'s test (fails_lanes is inherited), which holds wherever this
/// law's does (the same tension, and tau_c + mu max(sigma, 0) >= tau_c): a group where it holds
/// runs bond by bond through check_failure, which decides. The crack is `Tension`'s (its
/// check_failure, whose test is a superset of this one).
template <class Tension = timoshenko_beam>
struct timoshenko_beam_coulomb : Tension {
  double shear_friction = 0.5;  ///< mu, in [0, 10]

  using typename Tension::state_type;

  void validate() const {
    Tension::validate();
    if (!(shear_friction >= 0.0 && shear_friction <= 10.0))
      rockdem::detail::throw_range("bond_shear_friction", shear_friction, "[0, 10]");
  }

  /// @brief `Tension`'s tensile criterion, and |F_s| >= tau_c D + mu max(F_n, 0).
  bool fails(const state_type& s, const force& f) const {
    const double tau = this->shear_strength * s.diameter + shear_friction * std::max(f.fn, 0.0);
    return this->tension_fails(s, f) || f.fs >= tau || f.fs <= -tau;
  }

  /// @brief The crack where this law's criteria hold: `Tension`'s crack, which its own test (a
  /// superset of this one) then builds.
  std::optional<crack> check_failure(const state_type& s, const force& f) const {
    if (!fails(s, f)) [[likely]]
      return std::nullopt;
    return Tension::check_failure(s, f);
  }
};

static_assert(BondLaw<timoshenko_beam_coulomb<>>);
static_assert(LaneBondLaw<timoshenko_beam_coulomb<>, double>);
static_assert(TotalFormBondLaw<timoshenko_beam_coulomb<>>);
static_assert(BondLaw<timoshenko_beam_coulomb<timoshenko_beam_fibre>>);
static_assert(LaneBondLaw<timoshenko_beam_coulomb<timoshenko_beam_fibre>, double>);
static_assert(TotalFormBondLaw<timoshenko_beam_coulomb<timoshenko_beam_fibre>>);

}  // namespace rockdem::bond
