#pragma once
/// @file
/// @brief The paper's bond with breakage on the beam's extreme-fibre stress: eq 13's normal stress
/// plus the bending stress of the moment, against sigma_c (a variant of section 2.2).

#include "rockdem/bond/timoshenko_beam.hpp"

#include <cmath>
#include <optional>

namespace rockdem::bond {

/// @brief timoshenko_beam's springs, stiffnesses, state and lanes, with the tensile criterion read
/// at the beam's extreme fibre: sigma = F_n / D - 6 |M| / D^2 (eq 13 plus M c / I, with
/// I = D^3 / 12 and c = D / 2 per unit thickness), the bond breaking in tension where
/// sigma <= -sigma_c. The shear criterion is the paper's, |F_s| / D >= tau_c. The paper's
/// eq 13-14 do not read the moment; PFC's parallel bond does (bond::parallel_bond). This law puts
/// that one change on the paper's bond: whether bending makes the bonds break in tension where
/// the paper's criteria make them break in shear (docs/laboratory-tension-brazilian.md).
///
/// The crack's sigma is the extreme fibre's; its energy is eq 15's, as the paper's bond's. The
/// bonds run the step's SIMD bond loop: fails_lanes tests the fibre in two comparisons, without
/// an absolute value, as timoshenko_beam::breaks does for the shear.
struct timoshenko_beam_fibre : timoshenko_beam {
  /// @brief The fibre's tension and the paper's shear criterion as forces, on numbers or lanes:
  /// F_n D - 6 |M| <= -sigma_c D^2 (the tensile fibre, times D^2 > 0), |F_s| >= tau_c D.
  template <class T, class Mask>
  [[gnu::always_inline]] void breaks_fibre(const T& D, const T& fn, const T& fs, const T& m,
                                           Mask& broke) const {
    const T tau = shear_strength * D;
    const T limit = -tensile_strength * D * D;
    const T axial = fn * D;
    broke = (axial - 6.0 * m <= limit) | (axial + 6.0 * m <= limit) | (fs >= tau) | (fs <= -tau);
  }
  template <class T, class Mask>
  [[gnu::always_inline]] void fails_lanes(const lanes<T>& l, const lane_force<T>& f,
                                          Mask& broke) const {
    breaks_fibre(l.diameter, f.fn, f.fs, f.m, broke);
  }

  bool fails(const state_type& s, const force& f) const {
    bool broke;
    breaks_fibre(double{s.diameter}, f.fn, f.fs, f.m, broke);
    return broke;
  }
  /// @brief The fibre's tension alone: F_n D - 6 |M| <= -sigma_c D^2.
  bool tension_fails(const state_type& s, const force& f) const {
    const double D = s.diameter;
    return f.fn * D - 6.0 * std::abs(f.m) <= -tensile_strength * D * D;
  }

  /// @brief The crack where the fibre reaches sigma_c or the shear stress tau_c; sigma is the
  /// fibre's, the criterion tension where the fibre's test holds, the mode by criteria 1-3.
  std::optional<crack> check_failure(const state_type& s, const force& f) const {
    if (!fails(s, f)) [[likely]]
      return std::nullopt;
    const double D = s.diameter;
    crack c;
    c.sigma = f.fn / D - 6.0 * std::abs(f.m) / (D * D);
    c.tau = f.fs / D;
    c.criterion = tension_fails(s, f) ? break_criterion::tension : break_criterion::shear;
    c.mode = classify(c.sigma, c.tau);
    c.energy = ae_energy(f.fn, f.fs, normal_stiffness(s), shear_stiffness(s));
    return c;
  }
};

static_assert(BondLaw<timoshenko_beam_fibre>);
static_assert(LaneBondLaw<timoshenko_beam_fibre, double>);
static_assert(TotalFormBondLaw<timoshenko_beam_fibre>);

}  // namespace rockdem::bond
