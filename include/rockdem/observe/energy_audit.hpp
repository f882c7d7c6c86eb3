#pragma once
/// @file
/// @brief The energy audit: an observer, called after every step, that books the work of the
/// platens against the stored strain energy, the kinetic energy, the dissipation of the dashpots
/// and of Coulomb sliding and the energy held by the bonds that broke. Every term is computed
/// from its own forces and motions, none as the remainder of the others; the residual of the
/// balance is what is left (docs/robustness-hard-cases.md, "Energy audit").
///
/// Time levels (leapfrog). Step n takes x(n) and v(n-1/2) to v(n+1/2) and x(n+1); the springs'
/// histories are advanced to x(n) in it and the platens' reactions (`wall.force`) are those of
/// level n. After step n the audit closes the balance of level n, one step behind the state:
///
///   W(n) + E(s) + C(n) + S(n) = U(n) + K(n) + D(n) + F(n) + R(n) + residual(n),
///
/// s the level the audit started at, E(s) = U(s) + K(s), and
/// - U: strain energy at x(n): bonds 1/2 fn^2/kn + 1/2 fs^2/ks + 1/2 m^2/ktheta; contacts
///   (disk-disk and on the platens) the contact law's `strain_energy` and `wall_strain_energy`.
///   For the Hertz law that is the integral of P d delta of delta = alpha P (beta - gamma ln P),
///   eq 16-19, which is P delta - alpha (beta P^2/2 - gamma (P^2 ln P/2 - P^2/4)), plus
///   fs^2 / (2 k_ss) of the tangential spring;
/// - K = sum 1/2 m v(n-1/2).v(n+1/2) + 1/2 I w(n-1/2) w(n+1/2): with it, leapfrog gives
///   K(n) - K(n-1) = 1/2 (F(n-1) + F(n)) . (x(n) - x(n-1)) exactly for every force, the
///   trapezoidal rule over the step, and K + U is invariant for linear springs;
/// - W: platen work, each step adding -wall.force(n) . (p(n+1) - p(n-1)) / 2, p the platen point,
///   and the level a half term -wall.force(n) . (p(n) - p(n-1)) / 2 (the trapezoidal rule in
///   summed form);
/// - D: dashpot dissipation (eq 6-8, 22-23), -(force) x (relative displacement), in the same
///   form, with the forces as the integrator applies them: the semi-implicit scheme
///   (integrate/leapfrog.hpp, docs/laws.md) takes a particle's own part at 2 v(n+1/2) -
///   v(n-1/2) and the other particle's at v(n-1/2); explicit dashpots take v(n-1/2); a platen
///   dashpot's relative displacement includes the platen's motion;
/// - F: friction: the contact law's own accounting (contact::AuditedContactLaw), the
///   `dissipated` part of its `tangential_work` from the pair's state and no-slip force at levels
///   n-1 and n and the step's slip rate vs, plus its `opening_energy` for a contact that opens.
///   For the shipped laws' incremental Coulomb spring (eq 24, contact::coulomb::work) the trial
///   force fs* = fs(n-1) - k_ss vs dt is capped at mu fn; the slip (fs* - fs(n)) / k_ss at the
///   mean force 1/2 (fs(n-1) + fs(n)) is dissipated (the trapezoidal form), and a contact that
///   opens loses its spring's energy fs^2 / (2 k_ss);
/// - R: for every bond that broke, the strain energy it held at its breaking level (the crack
///   log's eq 15 energy plus the rotational spring's 1/2 m^2/ktheta, which eq 15 leaves out)
///   plus the trapezoid's share of its last force, half its work over the breaking step;
/// - C: a bond broken in compression leaves its pair overlapping, and the Hertz contact that
///   replaces it starts loaded: that energy (with the trapezoid's share of the contact's first
///   force) appears without work. It is computed from the contact, not inferred: the law's
///   `strain_energy` of the pair's rest state (`reset`). The engine computes such a contact from
///   the step after the breakage on;
/// - S: the `created` part of the contact law's `tangential_work`: energy the law itself creates
///   or destroys. The shipped laws' incremental spring (contact::coulomb::work) has the stiffness
///   k_ss = s P / delta (eq 20), which follows the normal force, so its energy fs^2 / (2 k_ss)
///   changes by fs^2/2 (1/k_ss(n) - 1/k_ss(n-1)) at a fixed force.
///
/// Rollback: a controller that restores an earlier state (control/rollback.hpp) must call the
/// audit again before stepping on (lab/observed.hpp does): it sees the step number go back and
/// rewinds its sums to that level (kept for `max_rewind` levels). Only the public state is read
/// (sim.st, sim.law, sim.dt), and of a contact law only the members its concepts name
/// (contact::ContactLaw, and contact::AuditedContactLaw, required where the law has a tangential
/// force: without it the audit does not compile). Local (Cundall) damping and rigidly driven
/// particles are not audited. Cost: about 55% of a step of the paper's model (one more pass over
/// bonds and contacts, and a copy of the particles' positions and velocities).

#include "rockdem/bond/kinematics.hpp"
#include "rockdem/contact/concepts.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/damping/critical_viscous.hpp"
#include "rockdem/neighbor/pairs.hpp"
#include "rockdem/sim/energy.hpp"
#include "rockdem/sim/pair_kinematics.hpp"
#include "rockdem/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace rockdem::observe {

/// @brief The energy balance of one time level, J/m, every sum since the audit started.
struct energy_balance {
  std::uint64_t step = 0;    ///< the level n: positions x(n)
  double time = 0;           ///< t(n), s
  double initial = 0;        ///< E(s): strain + kinetic energy at the level the audit started at
  double platen_work = 0;    ///< W: work of the platens on the specimen (from wall.force)
  double strain = 0;         ///< U: bonds, contacts and platen contacts at x(n)
  double strain_bonds = 0;   ///< the bonds' part of U
  double kinetic = 0;        ///< K: translation + rotation, centred at level n
  double damping = 0;        ///< D: dissipated by the dashpots
  double friction = 0;       ///< F: dissipated by Coulomb sliding
  double crack_release = 0;  ///< R: the broken bonds' energy at breakage
  double crack_held = 0;     ///< the part of R the bonds held at their breaking level
  double crack_eq15 = 0;     ///< the crack log's eq 15 energy (no rotational spring)
  double contact_formation = 0;  ///< C: Hertz energy of contacts that formed overlapping
  double stiffness_change = 0;   ///< S: energy of the tangential springs' stiffness changes
  /// Diagnostic, not in the balance: the platens' work from the forces the particles felt
  /// (springs, and dashpots as the integrator applied them) instead of wall.force.
  double platen_work_felt = 0;

  /// @brief W + E(s) + C + S - (U + K + D + F + R).
  double residual() const {
    return platen_work + initial + contact_formation + stiffness_change -
           (strain + kinetic + damping + friction + crack_release);
  }
  /// @brief |residual| / W (0 while W is not positive).
  double relative_residual() const {
    return platen_work > 0 ? std::abs(residual()) / platen_work : 0.0;
  }
};

/// @brief What an audited run reports (lab/summary.hpp writes it to summary.json).
struct energy_audit_report {
  energy_balance last;               ///< the latest recorded level
  double max_relative_residual = 0;  ///< max |residual| / W over the levels counted
  std::uint64_t max_residual_step = 0;
  double min_work = 0;        ///< levels with W at or below this were not counted in the maximum
  std::size_t points = 0;     ///< recorded levels
  std::uint64_t rewinds = 0;  ///< rollbacks followed
};

/// @brief The energy audit of a simulation of model M (see the file comment).
template <class M>
class energy_audit {
  static_assert(!M::damper::local, "energy_audit: local (Cundall) damping is not audited");
  static_assert(!M::has_bonds || M::log_type::enabled,
                "energy_audit: the broken bonds are read from the crack log (observe::crack_log)");
  static_assert(
      !M::tangential || contact::AuditedContactLaw<typename M::contact_law>,
      "energy_audit: the contact law has a tangential force (uses_rotation) but no energy "
      "accounting of its own; contact::AuditedContactLaw (contact/concepts.hpp) asks for "
      "tangential_force, tangential_work and opening_energy, each with its wall_ twin");
  /// The contacts' friction and stiffness-change terms come from the law (false only where the
  /// static_assert above has already failed: it stays the one error).
  static constexpr bool accounted =
      M::tangential && contact::AuditedContactLaw<typename M::contact_law>;

public:
  /// @brief Start at the state as it stands; every `record_every` levels a balance is recorded
  /// (the first level always); the sums of the last `max_rewind` levels are kept for rollbacks.
  explicit energy_audit(const simulation<M>& sim, std::uint64_t record_every = 100,
                        std::uint64_t max_rewind = 1u << 17)
      : every_(record_every), max_rewind_(max_rewind) {
    if (every_ == 0) throw parameter_error("energy_audit record_every = 0; allowed range [1, inf)");
    if (max_rewind_ == 0)
      throw parameter_error("energy_audit max_rewind = 0; allowed range [1, inf)");
    const auto& p = sim.st.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!(p.inv_mass[i] > 0))
        throw parameter_error("energy_audit: particle " + std::to_string(i) +
                              " is rigidly driven (inverse mass " +
                              detail::format_value(p.inv_mass[i]) +
                              "; allowed range (0, inf)): its driving work is not audited");
    start_step_ = sim.st.step;
    capture(sim, nullptr);
  }

  /// @brief Book the step just taken. Called again without a step in between it does nothing;
  /// called on an earlier state (a rollback restored it) it rewinds to that state.
  void operator()(const simulation<M>& sim) {
    const std::uint64_t now = sim.st.step;
    if (now == captured_) return;
    if (now == captured_ + 1) {
      book(sim);
      capture(sim, nullptr);
      return;
    }
    if (now > captured_)
      throw parameter_error("energy_audit: " + std::to_string(now - captured_ - 1) +
                            " steps were taken without the audit (it must see every step)");
    rewind(sim);
  }

  /// @brief The recorded balances, one every `record_every` levels.
  const std::vector<energy_balance>& points() const { return points_; }
  /// @brief Rollbacks followed so far.
  std::uint64_t rewinds() const { return rewinds_; }

  /// @brief The summary: the latest recorded level and the largest relative residual over the
  /// recorded levels whose platen work exceeds `min_work_fraction` of the latest one's (0: every
  /// level with positive work; the first levels of a test, where W is still near zero, weigh a
  /// fixed error the most).
  energy_audit_report report(double min_work_fraction = 0.0) const {
    energy_audit_report r;
    r.points = points_.size();
    r.rewinds = rewinds_;
    if (points_.empty()) return r;
    r.last = points_.back();
    r.min_work = std::max(0.0, min_work_fraction * r.last.platen_work);
    for (const auto& b : points_) {
      if (!(b.platen_work > r.min_work)) continue;
      if (b.relative_residual() > r.max_relative_residual) {
        r.max_relative_residual = b.relative_residual();
        r.max_residual_step = b.step;
      }
    }
    return r;
  }

private:
  using bond_state = typename M::bond_law::state_type;
  /// The sums carried from level to level (and kept per level for rollbacks).
  struct sums {
    std::uint64_t level = 0;
    double platen = 0, platen_felt = 0, damping = 0;  // the centred terms summed over steps
    double friction = 0, crack = 0, crack_held = 0, crack15 = 0, formation = 0, stiffness = 0;
  };
  struct bond_prev {
    std::uint64_t key;
    bond_state s;
  };
  /// A contact at the previous level, keyed like the engine's sorted lists: its state and the
  /// law's force there with no slip (what the law's tangential_work and opening_energy take).
  template <class S>
  struct contact_prev {
    std::uint64_t key;
    S s;
    contact::force f;
  };
  using pair_prev = contact_prev<typename M::contact_law::state_type>;
  using wall_prev = contact_prev<typename M::contact_law::wall_state_type>;

  std::uint64_t every_, max_rewind_;
  std::uint64_t start_step_ = 0;  ///< st.step when the audit began: the first level booked
  std::uint64_t captured_ = 0;    ///< st.step of the state captured below
  bool started_ = false;          ///< the first level (the baseline) has been booked
  double initial_ = 0;            ///< U + K at the first level
  double half_platen0_ = 0, half_felt0_ = 0, half_damping0_ = 0;  ///< first level's half terms
  sums sum_;
  std::uint64_t rewinds_ = 0;
  std::size_t cracks_ = 0;  ///< crack log size at capture
  // The captured state: x(n), v(n-1/2), w(n-1/2), platen points p(n) and p(n-1).
  using vector = typename M::space::vector;
  using spin = typename M::space::spin;
  using frames = frames_of<M>;
  std::vector<vector> x_, v_;
  std::vector<spin> w_;
  std::vector<vector> wall_, wall_before_;
  // Bonds and contacts at capture (their level n-1 histories).
  std::vector<bond_prev> bond_prev_;
  std::vector<pair_prev> contact_prev_;
  std::vector<wall_prev> wall_prev_;
  std::deque<sums> history_;          ///< the sums after each level, for rewinds
  std::deque<vector> history_walls_;  ///< the platen points of each level in history_
  std::vector<energy_balance> points_;
  // Scratch reused every step.
  std::vector<bond_prev> next_bond_;
  std::vector<pair_prev> next_contact_;
  std::vector<wall_prev> next_wall_;
  std::vector<std::uint64_t> broke_;  ///< keys of the bonds broken in the step, sorted

  static spin omega_of(const std::vector<spin>& w, std::size_t i) {
    if constexpr (M::rotational)
      return w[i];
    else
      return zero_of<spin>();
  }
  bool broke_now(std::uint64_t key) const {
    return !broke_.empty() && std::binary_search(broke_.begin(), broke_.end(), key);
  }

  /// @brief The keys of the bonds logged since crack `from`, sorted.
  void collect_broken(const simulation<M>& sim, std::size_t from) {
    broke_.clear();
    if constexpr (M::has_bonds) {
      const auto& log = sim.st.log.cracks;
      for (std::size_t k = from; k < log.size(); ++k)
        broke_.push_back(
            neighbor::pair_key(std::min(log[k].a, log[k].b), std::max(log[k].a, log[k].b)));
      std::sort(broke_.begin(), broke_.end());
    }
  }

  /// @brief Take the state as the start of the next step. `walls_before` are the platen points
  /// one level earlier: from the history on a rewind; from the step just booked otherwise;
  /// unknown, and irrelevant (the first level's work does not depend on them), at the start.
  void capture(const simulation<M>& sim, const std::vector<vector>* walls_before) {
    const auto& st = sim.st;
    const auto& p = st.particles;
    const bool continuing = !walls_before && started_;
    if (continuing) {
      wall_before_ = wall_;
    } else if (walls_before) {
      wall_before_ = *walls_before;
    }
    x_ = p.x;
    v_ = p.v;
    if constexpr (M::rotational) w_ = p.rot.omega;
    wall_.resize(st.walls.size());
    for (std::size_t k = 0; k < st.walls.size(); ++k) wall_[k] = st.walls[k].point;
    if (!continuing && !walls_before) {
      wall_before_ = wall_;
      for (std::size_t k = 0; k < st.walls.size(); ++k)
        wall_before_[k] -= sim.dt * st.walls[k].velocity;
    }
    captured_ = st.step;
    if (continuing) {
      if constexpr (M::log_type::enabled) cracks_ = st.log.cracks.size();
      swap(bond_prev_, next_bond_);
      swap(contact_prev_, next_contact_);
      swap(wall_prev_, next_wall_);
      return;
    }
    // A fresh capture: the histories as they stand are those of level n - 1. Contacts that
    // replaced bonds broken in the last step have not acted yet: they stay out of the list, so
    // that their first level books them as formed.
    if constexpr (M::log_type::enabled) {
      cracks_ = st.log.cracks.size();
      std::size_t from = cracks_;
      while (from > 0 && st.log.cracks[from - 1].step + 1 == st.step) --from;
      collect_broken(sim, from);
    }
    bond_prev_.clear();
    if constexpr (M::has_bonds)
      for (const auto& bd : st.bonds) bond_prev_.push_back({neighbor::pair_key(bd.a, bd.b), bd.s});
    contact_prev_.clear();
    wall_prev_.clear();
    if constexpr (M::has_contacts) {
      const auto& law = sim.law.contact;
      // The law's force with no slip at x(n-1) = x(n) - dt v(n-1/2), p(n-1).
      for (const auto& c : st.contacts) {
        const std::uint64_t key = neighbor::pair_key(c.a, c.b);
        if (broke_now(key)) continue;
        contact::force f;
        if constexpr (M::tangential) {
          const vector xa = p.x[c.a] - sim.dt * p.v[c.a], xb = p.x[c.b] - sim.dt * p.v[c.b];
          const double delta = p.r[c.a] + p.r[c.b] - (xb - xa).norm();
          if (delta > 0) {
            auto s = c.s;
            f = law.update(s, delta, 0.0, 0.0);
          }
        }
        contact_prev_.push_back({key, c.s, f});
      }
      for (const auto& c : st.wall_contacts) {
        contact::force f;
        if constexpr (M::tangential) {
          auto w = st.walls[c.wall];
          w.point = wall_before_[c.wall];
          const double delta = p.r[c.p] - w.distance(p.x[c.p] - sim.dt * p.v[c.p]);
          if (delta > 0) {
            auto s = c.s;
            f = law.update_wall(s, w, delta, 0.0, 0.0);
          }
        }
        wall_prev_.push_back({neighbor::pair_key(c.wall, c.p), c.s, f});
      }
    }
    broke_.clear();
  }

  /// @brief Back to an earlier state: the sums of level now - 1 and a fresh capture.
  void rewind(const simulation<M>& sim) {
    const std::uint64_t now = sim.st.step;
    if (now < start_step_)
      throw parameter_error("energy_audit: the state went back to step " + std::to_string(now) +
                            ", before the audit started (step " + std::to_string(start_step_) +
                            ")");
    ++rewinds_;
    while (!points_.empty() && points_.back().step >= now) points_.pop_back();
    if (now == start_step_) {
      started_ = false;
      history_.clear();
      history_walls_.clear();
      sum_ = {};
      capture(sim, nullptr);
      return;
    }
    const std::size_t nw = sim.st.walls.size();
    while (!history_.empty() && history_.back().level >= now) {
      history_.pop_back();
      history_walls_.resize(history_walls_.size() - nw);
    }
    if (history_.empty() || history_.back().level != now - 1)
      throw parameter_error("energy_audit: cannot go back to step " + std::to_string(now) +
                            ": only the last max_rewind = " + std::to_string(max_rewind_) +
                            " levels are kept; raise max_rewind");
    sum_ = history_.back();
    const std::vector<vector> before(history_walls_.end() - static_cast<std::ptrdiff_t>(nw),
                                     history_walls_.end());
    capture(sim, &before);
  }

  /// @brief One dashpot between a and b with coefficient c: (a0, a1) and (b0, b1) are the
  /// projections of the particles' old and new velocities on its Jacobians. Adds the
  /// dissipation of the force the integrator applies, over the centred displacement and over
  /// the last half step.
  static void dashpot(double c, double dt, double a0, double a1, double b0, double b1,
                      double& central, double& half) {
    double fa, fb;
    if constexpr (M::implicit_damping) {
      fa = -c * (2.0 * a1 - a0 + b0);
      fb = -c * (2.0 * b1 - b0 + a0);
    } else {
      fa = fb = -c * (a0 + b0);
    }
    central -= 0.5 * dt * (fa * (a0 + a1) + fb * (b0 + b1));
    half -= 0.5 * dt * (fa * a0 + fb * b0);
  }
  /// @brief A platen dashpot: the particle's projections (a0, a1), the platen's velocity
  /// projection `wv` of this step and its centred and half displacements `wc`, `wh`. Returns
  /// the force on the particle.
  static double wall_dashpot(double c, double dt, double a0, double a1, double wv, double wc,
                             double wh, double& central, double& half) {
    double f;
    if constexpr (M::implicit_damping)
      f = -c * (2.0 * a1 - a0 - wv);
    else
      f = -c * (a0 - wv);
    central -= f * (0.5 * dt * (a0 + a1) - wc);
    half -= f * (0.5 * dt * a0 - wh);
    return f;
  }

  /// @brief Close the balance of the captured level n with the state after step n.
  void book(const simulation<M>& sim) {
    const auto& st = sim.st;
    const auto& p = st.particles;
    const double dt = sim.dt;
    const std::uint64_t level = captured_;
    const bool first = !started_;
    const bool record = first || level % every_ == 0;
    const std::vector<vector>& x = x_;  // x(n)
    const std::vector<vector>& u = v_;  // v(n-1/2)
    const std::vector<vector>& u1 = p.v;
    const auto w0 = [&](std::size_t i) { return omega_of(w_, i); };
    const auto w1 = [&](std::size_t i) { return p.omega(i); };
    if constexpr (M::log_type::enabled) collect_broken(sim, cracks_);

    double damp_c = 0, damp_h = 0, felt_c = 0, felt_h = 0;
    double friction = 0, stiffness = 0, crack = 0, crack_held = 0, crack15 = 0, formation = 0;
    double strain_contacts = 0;

    // --- bonds: dashpots (eq 6-7), the states for the next step, the ones that broke ---------
    next_bond_.clear();
    if constexpr (M::has_bonds) {
      const auto& law = sim.law.bond;
      for (const auto& bd : st.bonds) {
        next_bond_.push_back({neighbor::pair_key(bd.a, bd.b), bd.s});
        if constexpr (M::damper::viscous) {
          const index_t a = bd.a, b = bd.b;
          // One geometry at x(n), the rates at the old and the new velocities.
          const auto k0 = frames::bond_frame(x[a], x[b], u[a], u[b], w0(a), w0(b));
          const auto k1 = frames::bond_frame(x[a], x[b], u1[a], u1[b], w1(a), w1(b));
          dashpot(bd.c.cn, dt, -k0.na, -k1.na, k0.nb, k1.nb, damp_c, damp_h);
          if constexpr (M::rotational)
            dashpot(bd.c.cs, dt, k0.sa, k1.sa, k0.sb, k1.sb, damp_c, damp_h);
        }
      }
      // The broken bonds' state at level n is the engine's update from level n - 1, redone
      // here on a copy; the bond's force of level n was not applied, so the trapezoid's share of
      // it, half its work over x(n) - x(n-1), goes with the release.
      if (!broke_.empty()) {
        for (const auto& bp : bond_prev_) {
          if (!broke_now(bp.key)) continue;
          const auto a = static_cast<index_t>(bp.key >> 32), b = static_cast<index_t>(bp.key);
          bond_state s = bp.s;
          const auto k = frames::bond_frame(x[a], x[b], u[a], u[b], w0(a), w0(b));
          const bond::kinematics kin = frames::bond_kinematics(k);
          const bond::force fr = law.update(s, kin, level == 0 ? 0.0 : dt);
          const double held = law.strain_energy(s, k.d);
          crack_held += held;
          crack += held + 0.5 * dt * (fr.fn * kin.vn + fr.fs * kin.vs + fr.m * kin.dw);
        }
        if constexpr (M::log_type::enabled)
          for (std::size_t k = cracks_; k < st.log.cracks.size(); ++k)
            crack15 += st.log.cracks[k].energy;
      }
    }

    // --- contacts: dashpots (eq 22-23), friction (eq 24), contacts that formed loaded --------
    next_contact_.clear();
    next_wall_.clear();
    if constexpr (M::has_contacts) {
      const auto& law = sim.law.contact;
      std::size_t q = 0;
      for (const auto& c : st.contacts) {
        const index_t a = c.a, b = c.b;
        const std::uint64_t key = neighbor::pair_key(a, b);
        if (broke_now(key)) continue;  // replaces a bond broken in this step: acts from the next
        while (q < contact_prev_.size() && contact_prev_[q].key < key) ++q;
        const bool known = q < contact_prev_.size() && contact_prev_[q].key == key;
        auto rest = c.s;  // the rest state: a new pair's previous level, an open pair's next
        law.reset(rest);
        const auto& s0 = known ? contact_prev_[q].s : rest;
        const contact::force f0 = known ? contact_prev_[q].f : contact::force{};
        const vector dx = x[b] - x[a];
        const double d2 = dx.squaredNorm();
        const double reach = p.r[a] + p.r[b];
        if (d2 >= reach * reach) {
          if constexpr (accounted)
            if (known) friction += law.opening_energy(s0, f0);  // opened
          next_contact_.push_back({key, rest, {}});
          continue;
        }
        const double d = std::sqrt(d2);
        const typename frames::contact g = frames::contact::at(dx, d, p.r[a], p.r[b], reach - d);
        const double delta = g.delta;
        auto s = c.s;
        const contact::force f = law.update(s, delta, 0.0, 0.0);  // kn, ks at x(n)
        if (record) strain_contacts += law.strain_energy(c.s, delta);
        if (!known) {
          // First level of a pair that is already loaded: its normal energy and the
          // trapezoid's share of its first force (the tangential spring starts from rest).
          formation += law.strain_energy(rest, delta) + 0.5 * dt * f.fn * g.n.dot(u[b] - u[a]);
        }
        if constexpr (accounted) {
          const double vs = g.shear_rate(u[b] - u[a], w0(a), w0(b));
          const contact::tangential_energy e = law.tangential_work(s0, f0, c.s, f, vs, dt);
          friction += e.dissipated;
          stiffness += e.created;
        }
        next_contact_.push_back({key, c.s, f});
        if constexpr (M::damper::viscous) {
          const auto& dmp = sim.law.damper;
          const double mij = damping::pair_mass(p.mass(a), p.mass(b));
          dashpot(dmp.coefficient(mij, f.kn), dt, g.normal_part_a(u[a]), g.normal_part_a(u1[a]),
                  g.normal_part_b(u[b]), g.normal_part_b(u1[b]), damp_c, damp_h);
          if constexpr (M::tangential)
            dashpot(dmp.coefficient(mij, f.ks), dt, g.shear_part_a(u[a], w0(a)),
                    g.shear_part_a(u1[a], w1(a)), g.shear_part_b(u[b], w0(b)),
                    g.shear_part_b(u1[b], w1(b)), damp_c, damp_h);
        }
      }

      q = 0;
      for (const auto& c : st.wall_contacts) {
        const index_t i = c.p;
        const std::uint64_t key = neighbor::pair_key(c.wall, i);
        while (q < wall_prev_.size() && wall_prev_[q].key < key) ++q;
        const bool known = q < wall_prev_.size() && wall_prev_[q].key == key;
        auto rest = c.s;
        law.reset_wall(rest);
        const auto& s0 = known ? wall_prev_[q].s : rest;
        const contact::force f0 = known ? wall_prev_[q].f : contact::force{};
        auto wall = st.walls[c.wall];  // velocity: the one of this step
        wall.point = wall_[c.wall];    // p(n)
        const typename frames::wall g = frames::wall::at(wall, x[i], p.r[i]);
        const double delta = g.delta;
        if (!g.touching()) {
          if constexpr (accounted)
            if (known) friction += law.wall_opening_energy(s0, f0);
          next_wall_.push_back({key, rest, {}});
          continue;
        }
        auto s = c.s;
        const contact::force f = law.update_wall(s, wall, delta, 0.0, 0.0);
        if (record) strain_contacts += law.wall_strain_energy(c.s, delta);
        // The platen's displacements over the centred step and the last half step.
        const vector pc = 0.5 * (st.walls[c.wall].point - wall_before_[c.wall]);
        const vector ph = 0.5 * (wall_[c.wall] - wall_before_[c.wall]);
        if (!known)
          formation +=
              law.wall_strain_energy(rest, delta) + f.fn * g.normal_part(0.5 * dt * u[i] - ph);
        double fs1 = 0;
        if constexpr (accounted) {
          fs1 = law.wall_tangential_force(c.s);
          const double vs = g.shear_rate(u[i], wall.velocity, w0(i));
          const contact::tangential_energy e = law.wall_tangential_work(s0, f0, c.s, f, vs, dt);
          friction += e.dissipated;
          stiffness += e.created;
        }
        next_wall_.push_back({key, c.s, f});
        vector felt = g.along_normal(f.fn) + g.along_shear(fs1);  // the springs on the particle
        if constexpr (M::damper::viscous) {
          const auto& dmp = sim.law.damper;
          const double m2 = damping::pair_mass(p.mass(i), INFINITY);  // eq 8 on a platen: 2 m
          felt += g.along_normal(wall_dashpot(
              dmp.coefficient(m2, f.kn), dt, g.normal_part(u[i]), g.normal_part(u1[i]),
              g.normal_part(wall.velocity), g.normal_part(pc), g.normal_part(ph), damp_c, damp_h));
          if constexpr (M::tangential)
            felt += g.along_shear(
                wall_dashpot(dmp.coefficient(m2, f.ks), dt, g.shear_part(u[i], w0(i)),
                             g.shear_part(u1[i], w1(i)), g.tangential_part(wall.velocity),
                             g.tangential_part(pc), g.tangential_part(ph), damp_c, damp_h));
        }
        felt_c += felt.dot(pc);
        felt_h += felt.dot(ph);
      }
    }

    // --- platens: their reactions over their motion ------------------------------------------
    double plat_c = 0, plat_h = 0;
    for (std::size_t k = 0; k < st.walls.size(); ++k) {
      const vector F = -st.walls[k].force;  // on the specimen
      plat_c += F.dot(0.5 * (st.walls[k].point - wall_before_[k]));
      plat_h += F.dot(0.5 * (wall_[k] - wall_before_[k]));
    }

    // --- the balance of level n ---------------------------------------------------------------
    if (first) {
      started_ = true;
      sum_ = {};
      half_platen0_ = plat_h;
      half_felt0_ = felt_h;
      half_damping0_ = damp_h;
    } else {
      sum_.friction += friction;
      sum_.crack += crack;
      sum_.crack_held += crack_held;
      sum_.crack15 += crack15;
      sum_.formation += formation;
      sum_.stiffness += stiffness;
    }
    if (record) {
      energy_balance e;
      e.step = level;
      e.time = st.time - dt;
      e.platen_work = sum_.platen + plat_h - half_platen0_;
      e.platen_work_felt = sum_.platen_felt + felt_h - half_felt0_;
      e.damping = sum_.damping + damp_h - half_damping0_;
      e.friction = sum_.friction;
      e.crack_release = sum_.crack;
      e.crack_held = sum_.crack_held;
      e.crack_eq15 = sum_.crack15;
      e.contact_formation = sum_.formation;
      e.stiffness_change = sum_.stiffness;
      e.strain_bonds = bond_energy(sim, x);
      e.strain = e.strain_bonds + strain_contacts;
      e.kinetic = kinetic_energy_centred(sim, u, w_);
      if (first) initial_ = e.strain + e.kinetic;
      e.initial = initial_;
      points_.push_back(e);
    }
    sum_.platen += plat_c;
    sum_.platen_felt += felt_c;
    sum_.damping += damp_c;
    sum_.level = level;
    history_.push_back(sum_);
    history_walls_.insert(history_walls_.end(), wall_.begin(), wall_.end());
    while (history_.size() > max_rewind_) {
      history_.pop_front();
      history_walls_.erase(history_walls_.begin(),
                           history_walls_.begin() + static_cast<std::ptrdiff_t>(wall_.size()));
    }
  }
};

}  // namespace rockdem::observe
