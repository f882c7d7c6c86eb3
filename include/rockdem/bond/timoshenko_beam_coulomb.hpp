#pragma once
/// @file
/// @brief The paper's bond with a Coulomb shear strength: tau_c plus friction times the bond's
/// compressive normal stress (a variant of section 2.2's criterion 2).

#include "rockdem/bond/timoshenko_beam.hpp"
#include "rockdem/core/error.hpp"

#include <algorithm>
#include <optional>

namespace rockdem::bond {

/// @brief timoshenko_beam's springs, stiffnesses, state and tensile criterion, with the shear
/// criterion |tau| >= tau_c + mu max(sigma, 0) (sigma = F_n / D > 0 in compression, eq 13-14): a
/// bond pressed together holds more shear, as a cohesive-frictional interface does. mu = 0 is
/// the paper's bond. The paper's criterion 2 has no normal-stress term; this law tests whether
/// one keeps the bonds under the platens of a Brazilian test from breaking in shear
/// (docs/laboratory-tension-brazilian.md).
///
/// The SIMD lanes run the paper's test (fails_lanes is inherited), which holds wherever this
/// law's does (tau_c + mu max(sigma, 0) >= tau_c): a group where it holds runs bond by bond
/// through check_failure, which decides. The crack is the paper's bond's (its check_failure).
struct timoshenko_beam_coulomb : timoshenko_beam {
  double shear_friction = 0.5;  ///< mu, in [0, 10]

  void validate() const {
    timoshenko_beam::validate();
    if (!(shear_friction >= 0.0 && shear_friction <= 10.0))
      rockdem::detail::throw_range("bond_shear_friction", shear_friction, "[0, 10]");
  }

  /// @brief Criteria 1 and 2 as forces: F_n <= -sigma_c D, |F_s| >= tau_c D + mu max(F_n, 0).
  bool fails(const state_type& s, const force& f) const {
    const double D = s.diameter;
    const double tau = shear_strength * D + shear_friction * std::max(f.fn, 0.0);
    return f.fn <= -tensile_strength * D || f.fs >= tau || f.fs <= -tau;
  }

  /// @brief The crack where this law's criteria hold: the paper's bond's crack, which its own
  /// test (a superset of this one) then builds.
  std::optional<crack> check_failure(const state_type& s, const force& f) const {
    if (!fails(s, f)) [[likely]]
      return std::nullopt;
    return timoshenko_beam::check_failure(s, f);
  }
};

static_assert(BondLaw<timoshenko_beam_coulomb>);
static_assert(LaneBondLaw<timoshenko_beam_coulomb, double>);
static_assert(TotalFormBondLaw<timoshenko_beam_coulomb>);

}  // namespace rockdem::bond
