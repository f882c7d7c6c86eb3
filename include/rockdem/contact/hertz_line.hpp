#pragma once
/// @file
/// @brief The paper's contact law for unbonded pairs: 2D Hertz line contact (eq 16-19) in total
/// form, shear stiffness ratio (eq 20-21), Coulomb friction (eq 24), no tension.

#include "rockdem/contact/concepts.hpp"
#include "rockdem/contact/friction.hpp"
#include "rockdem/contact/hertz_line_curve.hpp"
#include "rockdem/core/error.hpp"

#include <cmath>

namespace rockdem::contact {

/// @brief 2D Hertz line contact. The normal force is a function of the total overlap, obtained by
/// inverting delta(P) = P / k_nn(P) (eq 16-19 are secant laws; used incrementally, k_nn(0) = 0
/// and a fresh contact would never carry load). The tangential spring k_ss = s k_nn (eq 20-21)
/// with k_nn the current secant, capped by Coulomb friction (eq 24).
/// @tparam Friction coulomb (default) or frictionless.
template <class Friction = coulomb>
struct hertz_line {
  double youngs_modulus = 146.0e9;  ///< E_p, Pa
  double poissons_ratio = 0.2;      ///< nu_p
  double friction = 0.5;            ///< mu between particles (Table 2); unused if frictionless

  static constexpr bool has_contacts = true;
  static constexpr bool uses_rotation = Friction::tangential;
  using friction_type = Friction;

  /// @brief Per-pair state: beta of the pair's curve (it depends on both radii, eq 17) and the
  /// tangential history, which is an empty member for frictionless contacts.
  struct state_type {
    double beta = 0;
    [[no_unique_address]] typename Friction::state tangential;
  };
  /// @brief Per particle-wall contact: alpha and beta of eq 18-19 and the tangential history.
  struct wall_state_type {
    double alpha = 0, beta = 0;
    [[no_unique_address]] typename Friction::state tangential;
  };

  void validate() const {
    require_positive("particle_youngs_modulus", youngs_modulus);
    require_open("particle_poissons_ratio", poissons_ratio, -1.0, 0.5);
    if constexpr (Friction::tangential) require_non_negative("particle_friction", friction);
  }

  /// @brief alpha of eq 16-17, common to every disk-disk pair: 2 (1 - nu^2) / (pi E).
  double alpha() const {
    return 2.0 * (1.0 - poissons_ratio * poissons_ratio) / (M_PI * youngs_modulus);
  }
  /// @brief Eq 21: s = G / E = 1 / (2 (1 + nu)).
  double shear_ratio() const { return 1.0 / (2.0 * (1.0 + poissons_ratio)); }

  hertz_line_curve curve(const state_type& s) const { return {alpha(), s.beta, 1.0}; }
  static hertz_line_curve curve(const wall_state_type& s) { return {s.alpha, s.beta, 0.5}; }

  state_type make_state(double ra, double rb) const {
    return {disk_disk_curve(youngs_modulus, poissons_ratio, ra, rb).beta, {}};
  }
  wall_state_type make_wall_state(double r, const boundary::platen& w) const {
    const hertz_line_curve c = disk_wall_curve(youngs_modulus, poissons_ratio, w.youngs_modulus,
                                               w.poissons_ratio, w.contact_radius(r));
    return {c.alpha, c.beta, {}};
  }

  void reset(state_type& s) const { Friction::reset(s.tangential); }
  void reset_wall(wall_state_type& s) const { Friction::reset(s.tangential); }

  /// @brief Forces for overlap `delta` (m) and tangential slip rate `vs` (m/s) over `dt`.
  force update(state_type& s, double delta, double vs, double dt) const {
    return evaluate(curve(s), s.tangential, delta, vs, dt, friction);
  }
  force update_wall(wall_state_type& s, const boundary::platen& w, double delta, double vs,
                    double dt) const {
    return evaluate(curve(s), s.tangential, delta, vs, dt, w.friction);
  }

  /// @brief dP/d delta at this overlap, for time-step estimates.
  double tangent_stiffness(const state_type& s, double delta) const {
    return delta > 0 ? curve(s).tangent(curve(s).force(delta)) : 0.0;
  }
  double wall_tangent_stiffness(const wall_state_type& s, double delta) const {
    return delta > 0 ? curve(s).tangent(curve(s).force(delta)) : 0.0;
  }

  /// @brief Elastic energy of the normal spring, J/m: the integral of P d delta, in closed form
  /// P delta - alpha (beta P^2/2 - gamma (P^2 ln P / 2 - P^2 / 4)). The tangential spring's
  /// energy fs^2 / (2 k_ss) is added when the contact has friction.
  double strain_energy(const state_type& s, double delta) const {
    return energy(curve(s), s.tangential, delta);
  }
  double wall_strain_energy(const wall_state_type& s, double delta) const {
    return energy(curve(s), s.tangential, delta);
  }

  /// @brief The energy accounting of AuditedContactLaw: the incremental Coulomb spring's
  /// (coulomb::work, coulomb::opening), with k_ss of the forces f0, f1.
  double tangential_force(const state_type& s) const { return Friction::force(s.tangential); }
  double wall_tangential_force(const wall_state_type& s) const {
    return Friction::force(s.tangential);
  }
  tangential_energy tangential_work(const state_type& s0, const force& f0, const state_type& s1,
                                    const force& f1, double vs, double dt) const {
    return Friction::work(Friction::force(s0.tangential), f0.ks, Friction::force(s1.tangential),
                          f1.ks, vs, dt);
  }
  tangential_energy wall_tangential_work(const wall_state_type& s0, const force& f0,
                                         const wall_state_type& s1, const force& f1, double vs,
                                         double dt) const {
    return Friction::work(Friction::force(s0.tangential), f0.ks, Friction::force(s1.tangential),
                          f1.ks, vs, dt);
  }
  double opening_energy(const state_type& s0, const force& f0) const {
    return Friction::opening(Friction::force(s0.tangential), f0.ks);
  }
  double wall_opening_energy(const wall_state_type& s0, const force& f0) const {
    return Friction::opening(Friction::force(s0.tangential), f0.ks);
  }

private:
  force evaluate(const hertz_line_curve& c, typename Friction::state& t, double delta, double vs,
                 double dt, double mu) const {
    if (!(delta > 0)) {
      Friction::reset(t);
      return {};
    }
    force f;
    f.fn = c.force(delta);
    f.kn = f.fn / delta;          // secant k_nn (eq 16 / eq 18)
    f.ks = shear_ratio() * f.kn;  // eq 20
    f.fs = Friction::slide(t, f.ks, vs, dt, f.fn, mu);
    return f;
  }
  double energy(const hertz_line_curve& c, const typename Friction::state& t, double delta) const {
    if (!(delta > 0)) return 0.0;
    const double P = c.force(delta);
    if (!(P > 0)) return 0.0;
    const double P2 = P * P;
    double e = P * delta - c.alpha * (c.beta * P2 / 2 - c.gamma * (P2 * std::log(P) / 2 - P2 / 4));
    if constexpr (Friction::tangential) {
      const double ks = shear_ratio() * P / delta;
      e += t.fs * t.fs / (2.0 * ks);
    }
    return e;
  }
};

static_assert(AuditedContactLaw<hertz_line<coulomb>>);
static_assert(AuditedContactLaw<hertz_line<frictionless>>);
static_assert(sizeof(hertz_line<frictionless>::state_type) == sizeof(double));

}  // namespace rockdem::contact
