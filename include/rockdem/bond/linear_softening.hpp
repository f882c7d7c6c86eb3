#pragma once
/// @file
/// @brief Bonds that soften instead of snapping: any bond law with a tensile and a shear strength,
/// its load falling linearly from the strength to zero over a further deformation, so that a bond
/// dissipates a finite fracture work before it breaks.

#include "rockdem/bond/concepts.hpp"
#include "rockdem/bond/weibull_strength.hpp"  // StrengthBondLaw
#include "rockdem/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace rockdem::bond {

/// @brief `Law` with a linear softening branch after its strength (a scalar damage, secant
/// unloading).
///
/// The law's springs run as they are (the intact, "effective" load f). The load ratio
/// rho = max(-sigma / sigma_c, |tau| / tau_c) is that of the law's own crack fields (eq 13-14,
/// or what the law compares to its strengths: the parallel bond's sigma includes the moment), so
/// rho >= 1 exactly where the law would break. kappa, the largest rho the bond has carried since
/// it first reached its strength (0 before), sets the share of the effective load it transmits:
///
///     s(kappa) = 1                                             for kappa <= 1,
///     s(kappa) = (rho_u - kappa) / ((rho_u - 1) kappa)         for 1 < kappa < rho_u,
///
/// with rho_u = 1 + `softening_ratio`: along a monotonic path the transmitted load s rho falls
/// linearly from the strength at rho = 1 to zero at rho_u, and the bond breaks (check_failure
/// gives its crack) once kappa reaches rho_u. Below kappa the bond unloads and reloads along the
/// secant (the load s f, the stored energy s times the springs'). The shear force and the moment
/// are scaled by s; the normal force only in tension, so that a softened bond in compression keeps
/// its stiffness (a crack closes). The work a bond of this law dissipates along a monotonic path
/// is rho_u times the springs' energy at the strength (the triangle under the load).
///
/// The crack is logged when the bond breaks, with the stresses, criterion and mode of the onset
/// (the first step at rho >= 1) and, as its energy, the law's eq 15 energy at the onset: the
/// energy that the brittle law releases at the same load. `softening_ratio` = 0 breaks each bond
/// at the step, with the crack, of the law itself.
///
/// The dashpots keep the coefficients of the intact stiffnesses (damping/critical_viscous.hpp sets
/// them when the bond forms), and the stable step is that of the intact springs: the softening
/// branch's tangent is negative, and the secant is softer than the intact springs. The bonds run
/// the step's scalar bond path (this law has no lanes).
template <StrengthBondLaw Law>
struct linear_softening {
  Law law;                       ///< the bond law that softens
  double softening_ratio = 1.0;  ///< rho_u - 1, in [0, 1000]: 0 breaks at the strength

  static constexpr bool has_bonds = Law::has_bonds;
  static constexpr bool uses_rotation = Law::uses_rotation;

  struct state_type {
    typename Law::state_type inner;  ///< the law's own state (the intact springs)
    double kappa = 0;                ///< the largest load ratio carried (>= 1); 0 while intact
    float sigma0 = 0, tau0 = 0;      ///< eq 13-14 stresses at the onset, Pa
    float energy0 = 0;               ///< eq 15 energy at the onset, J/m
    break_criterion criterion0 = break_criterion::tension;  ///< which strength the onset reached
  };

  void validate() const {
    law.validate();
    if (!(softening_ratio >= 0.0 && softening_ratio <= 1000.0))
      rockdem::detail::throw_range("bond_softening_ratio", softening_ratio, "[0, 1000]");
  }

  double ultimate_ratio() const { return 1.0 + softening_ratio; }

  /// @brief The share of the effective load a bond transmits at the largest load ratio kappa.
  double share(double kappa) const {
    if (kappa <= 1.0) return 1.0;
    const double ru = ultimate_ratio();
    if (!(kappa < ru)) return 0.0;
    return (ru - kappa) / ((ru - 1.0) * kappa);
  }

  /// @brief The load ratio of a crack the law gives: its stresses over the law's strengths.
  double ratio_of(const crack& c) const {
    return std::max(std::max(-c.sigma, 0.0) / law.tensile_strength,
                    std::abs(c.tau) / law.shear_strength);
  }

  state_type make_state(double ra, double rb, double d0) const {
    return {law.make_state(ra, rb, d0)};
  }

  /// @brief The law's step on the intact springs; kappa raised where the load passes the
  /// envelope (the law's strengths times kappa); the load transmitted, s(kappa) of it.
  force update(state_type& s, const kinematics& k, double dt) const {
    const force f = law.update(s.inner, k, dt);
    std::optional<crack> c;
    if (s.kappa == 0.0) [[likely]] {
      c = law.check_failure(s.inner, f);
      if (!c) [[likely]]
        return f;
      s.sigma0 = static_cast<float>(c->sigma);  // the onset: what the brittle law logs here
      s.tau0 = static_cast<float>(c->tau);
      s.energy0 = static_cast<float>(c->energy);
      s.criterion0 = c->criterion;
    } else {
      Law envelope = law;
      envelope.tensile_strength *= s.kappa;
      envelope.shear_strength *= s.kappa;
      c = envelope.check_failure(s.inner, f);
    }
    // At least 1 once the law has fired, where rounding puts the ratio a hair under it.
    if (c) s.kappa = std::max({s.kappa, ratio_of(*c), 1.0});
    const double sh = share(s.kappa);
    if (sh == 1.0) return f;
    return {f.fn < 0.0 ? sh * f.fn : f.fn, sh * f.fs, sh * f.m};
  }

  /// @brief The crack, with the onset's stresses and energy, once kappa reaches rho_u.
  std::optional<crack> check_failure(const state_type& s, const force&) const {
    if (s.kappa == 0.0 || s.kappa < ultimate_ratio()) [[likely]]
      return std::nullopt;
    crack c;
    c.sigma = s.sigma0;
    c.tau = s.tau0;
    c.criterion = s.criterion0;
    c.mode = classify(c.sigma, c.tau);
    c.energy = s.energy0;
    return c;
  }

  double normal_stiffness(const state_type& s) const { return law.normal_stiffness(s.inner); }
  double shear_stiffness(const state_type& s) const { return law.shear_stiffness(s.inner); }
  double rotational_stiffness(const state_type& s) const {
    return law.rotational_stiffness(s.inner);
  }

  /// @brief The energy stored at centre distance d: the springs' times s(kappa), the normal
  /// spring's whole in compression (its force is not scaled there).
  double strain_energy(const state_type& s, double d) const requires TotalFormBondLaw<Law> {
    const double e = law.strain_energy(s.inner, d);
    const double sh = share(s.kappa);
    if (sh == 1.0) return e;
    const double kn = law.normal_stiffness(s.inner);
    const double stretch = d - law.bonded_distance(s.inner);
    const double normal = 0.5 * kn * stretch * stretch;
    return stretch < 0.0 ? normal + sh * (e - normal) : sh * e;
  }
};

}  // namespace rockdem::bond
