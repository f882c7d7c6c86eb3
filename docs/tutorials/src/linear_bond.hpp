#pragma once
// The bond law of docs/tutorials/bond-law.md: linear elastic springs of constant stiffness with
// the paper's strength criteria (section 2.2). It meets rockdem::bond::BondLaw
// (include/rockdem/bond/concepts.hpp), so model<linear_bond> runs it in the paper's engine.

#include <rockdem/bond/concepts.hpp>
#include <rockdem/core/error.hpp>

#include <cmath>
#include <optional>

namespace tutorial {

// [law]
/// Normal, shear and rotational springs of constant stiffness (the same for every bond,
/// whatever the radii), brittle: the bond breaks when its tensile stress -fn / D reaches
/// `tensile_strength` or its shear stress |fs| / D reaches `shear_strength`, with D the
/// paper's bond width (eq 5). Forces per unit thickness, fn > 0 in compression.
struct linear_bond {
  double kn = 146e9;               ///< normal stiffness, N/m/m (eq 9 for E_p = 146 GPa, D = L)
  double ks = 38e9;                ///< shear stiffness, N/m/m (eq 10 for the same, nu_p = 0.2)
  double ktheta = 5e4;             ///< rotational stiffness, N m/m/rad (eq 11 for D = 2 mm)
  double tensile_strength = 60e6;  ///< Pa
  double shear_strength = 245e6;   ///< Pa

  static constexpr bool has_bonds = true;      // the engine keeps a bond list
  static constexpr bool uses_rotation = true;  // it transmits a moment: the disks rotate

  /// What each bond keeps from step to step.
  struct state_type {
    double d0 = 0;     ///< centre distance when the bond formed, m
    double width = 0;  ///< D = 4 r_a r_b / (r_a + r_b) (eq 5), m
    double fs = 0;     ///< shear force, N/m, accumulated (eq 2)
    double m = 0;      ///< moment, N m/m, accumulated (eq 3)
  };

  /// Called once by make_simulation: a bad parameter is a parameter_error naming it.
  void validate() const {
    rockdem::require_positive("bond kn", kn);
    rockdem::require_positive("bond ks", ks);
    rockdem::require_positive("bond ktheta", ktheta);
    rockdem::require_positive("bond tensile_strength", tensile_strength);
    rockdem::require_positive("bond shear_strength", shear_strength);
  }

  /// A new bond between radii ra and rb at centre distance d0, stress-free.
  state_type make_state(double ra, double rb, double d0) const {
    return {d0, 4.0 * ra * rb / (ra + rb), 0.0, 0.0};
  }

  /// One step: the normal force from the total stretch, the shear force and the moment from
  /// this step's relative motion (k.vs, k.dw over dt), as eq 1-3 with constant stiffnesses.
  rockdem::bond::force update(state_type& s, const rockdem::bond::kinematics& k, double dt) const {
    s.fs -= ks * k.vs * dt;
    s.m -= ktheta * k.dw * dt;
    return {-kn * (k.distance - s.d0), s.fs, s.m};
  }

  /// The breakage test, after each update: a crack record (classified by criteria 1-3, with
  /// eq 15's energy) when the bond breaks; the engine fills in time, step, place and particles.
  std::optional<rockdem::bond::crack> check_failure(const state_type& s,
                                                    const rockdem::bond::force& f) const {
    const double sigma = f.fn / s.width, tau = f.fs / s.width;
    const bool tension = -sigma >= tensile_strength;
    if (!tension && !(std::abs(tau) >= shear_strength)) return std::nullopt;
    rockdem::bond::crack c;
    c.sigma = sigma;
    c.tau = tau;
    c.criterion =
        tension ? rockdem::bond::break_criterion::tension : rockdem::bond::break_criterion::shear;
    c.mode = rockdem::bond::classify(sigma, tau);
    c.energy = rockdem::bond::ae_energy(f.fn, f.fs, kn, ks);
    return c;
  }

  // The stiffnesses the engine reads for the stable time step and the dashpots (eq 6-8).
  double normal_stiffness(const state_type&) const { return kn; }
  double shear_stiffness(const state_type&) const { return ks; }
  double rotational_stiffness(const state_type&) const { return ktheta; }

  /// Elastic energy in the three springs at centre distance d, J/m (the energy audit).
  double strain_energy(const state_type& s, double d) const {
    const double fn = -kn * (d - s.d0);
    return fn * fn / (2 * kn) + s.fs * s.fs / (2 * ks) + s.m * s.m / (2 * ktheta);
  }
};

static_assert(rockdem::bond::BondLaw<linear_bond>);
// [law]

}  // namespace tutorial
