#pragma once
/// @file
/// @brief A linear spring contact: the simpler alternative to the Hertz law.

#include "rockdem/contact/concepts.hpp"
#include "rockdem/contact/friction.hpp"
#include "rockdem/core/error.hpp"

namespace rockdem::contact {

/// @brief f_n = k_n delta (no tension), k_s = ratio * k_n, Coulomb cap (eq 24). Walls use the
/// same stiffnesses.
template <class Friction = coulomb>
struct linear_spring {
  double normal_stiffness = 1.0e10;  ///< k_n, N/m/m
  double shear_ratio = 0.25;         ///< k_s / k_n
  double friction = 0.5;             ///< mu between particles

  static constexpr bool has_contacts = true;
  static constexpr bool uses_rotation = Friction::tangential;
  using friction_type = Friction;

  struct state_type {
    [[no_unique_address]] typename Friction::state tangential;
  };
  using wall_state_type = state_type;

  void validate() const {
    require_positive("contact_normal_stiffness", normal_stiffness);
    require_non_negative("contact_shear_ratio", shear_ratio);
    if constexpr (Friction::tangential) require_non_negative("particle_friction", friction);
  }
  state_type make_state(double, double) const { return {}; }
  state_type make_wall_state(double, const boundary::platen&) const { return {}; }
  void reset(state_type& s) const { Friction::reset(s.tangential); }
  void reset_wall(state_type& s) const { Friction::reset(s.tangential); }

  force update(state_type& s, double delta, double vs, double dt) const {
    return evaluate(s, delta, vs, dt, friction);
  }
  force update_wall(state_type& s, const boundary::platen& w, double delta, double vs,
                    double dt) const {
    return evaluate(s, delta, vs, dt, w.friction);
  }
  double tangent_stiffness(const state_type&, double delta) const {
    return delta > 0 ? normal_stiffness : 0.0;
  }
  double wall_tangent_stiffness(const state_type& s, double delta) const {
    return tangent_stiffness(s, delta);
  }
  double strain_energy(const state_type& s, double delta) const {
    if (!(delta > 0)) return 0.0;
    double e = 0.5 * normal_stiffness * delta * delta;
    if constexpr (Friction::tangential)
      if (shear_ratio > 0)
        e += s.tangential.fs * s.tangential.fs / (2.0 * shear_ratio * normal_stiffness);
    return e;
  }
  double wall_strain_energy(const state_type& s, double delta) const {
    return strain_energy(s, delta);
  }

  /// @brief The energy accounting of AuditedContactLaw: the incremental Coulomb spring's
  /// (coulomb::work, coulomb::opening). Walls use the same rule.
  double tangential_force(const state_type& s) const { return Friction::force(s.tangential); }
  double wall_tangential_force(const state_type& s) const { return tangential_force(s); }
  tangential_energy tangential_work(const state_type& s0, const force& f0, const state_type& s1,
                                    const force& f1, double vs, double dt) const {
    return Friction::work(Friction::force(s0.tangential), f0.ks, Friction::force(s1.tangential),
                          f1.ks, vs, dt);
  }
  tangential_energy wall_tangential_work(const state_type& s0, const force& f0,
                                         const state_type& s1, const force& f1, double vs,
                                         double dt) const {
    return tangential_work(s0, f0, s1, f1, vs, dt);
  }
  double opening_energy(const state_type& s0, const force& f0) const {
    return Friction::opening(Friction::force(s0.tangential), f0.ks);
  }
  double wall_opening_energy(const state_type& s0, const force& f0) const {
    return opening_energy(s0, f0);
  }

private:
  force evaluate(state_type& s, double delta, double vs, double dt, double mu) const {
    if (!(delta > 0)) {
      Friction::reset(s.tangential);
      return {};
    }
    force f;
    f.fn = normal_stiffness * delta;
    f.kn = normal_stiffness;
    f.ks = shear_ratio * normal_stiffness;
    f.fs = Friction::slide(s.tangential, f.ks, vs, dt, f.fn, mu);
    return f;
  }
};

static_assert(AuditedContactLaw<linear_spring<coulomb>>);
static_assert(AuditedContactLaw<linear_spring<frictionless>>);

}  // namespace rockdem::contact
