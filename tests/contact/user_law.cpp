// A contact law written from the concepts alone (contact/concepts.hpp), with a tangential rule
// unlike the shipped laws' incremental Coulomb spring: a linear normal spring and a spring on the
// total elastic tangential displacement, held at the Coulomb cap while the pair slides. It books
// its own energy (contact::AuditedContactLaw), and observe::energy_audit closes the balance of a
// frictional granular pile compressed and sheared by platens with it:
//
// - the residual ends within 0.05% of the platen work, and stays within 0.1% at every level past
//   the first tenth of that work, in a run in which sliding dissipates most of the work;
// - the same law with its sliding left out of its accounting (a wrong dissipation formula) fails
//   that balance by far more than the tolerance: the audit's friction term is the law's;
// - a law without the accounting is a ContactLaw that runs, but the audit does not take it
//   (the compile-time half is in tests/static/concepts.cpp).
#include <rockdem/observe/energy_audit.hpp>

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

namespace {

using namespace rockdem;

/// A linear contact with a total-form tangential spring: f_n = k_n delta (no tension) and
/// f_s = -k_s u_s, u_s the elastic tangential displacement of the pair since it touched, m. A
/// step adds vs dt to u_s; where |k_s u_s| would exceed mu f_n (eq 24), u_s is held at
/// mu f_n / k_s and the rest of the step's displacement slides. The contact law alone, without
/// energy accounting.
struct total_slip_contact {
  double normal_stiffness = 1.0e9;  ///< k_n, N/m/m
  double shear_stiffness = 0.4e9;   ///< k_s, N/m/m, constant
  double friction = 0.5;            ///< mu between particles

  static constexpr bool has_contacts = true;
  static constexpr bool uses_rotation = true;
  struct state_type {
    double us = 0;  ///< elastic tangential displacement, m
  };
  using wall_state_type = state_type;

  void validate() const {}
  state_type make_state(double, double) const { return {}; }
  state_type make_wall_state(double, const boundary::platen&) const { return {}; }
  void reset(state_type& s) const { s.us = 0.0; }
  void reset_wall(state_type& s) const { s.us = 0.0; }
  contact::force update(state_type& s, double delta, double vs, double dt) const {
    return slide(s, delta, vs, dt, friction);
  }
  contact::force update_wall(state_type& s, const boundary::platen& w, double delta, double vs,
                             double dt) const {
    return slide(s, delta, vs, dt, w.friction);
  }
  double tangent_stiffness(const state_type&, double delta) const {
    return delta > 0 ? normal_stiffness : 0.0;
  }
  double wall_tangent_stiffness(const state_type& s, double delta) const {
    return tangent_stiffness(s, delta);
  }
  /// @brief 1/2 k_n delta^2 + 1/2 k_s u_s^2, J/m.
  double strain_energy(const state_type& s, double delta) const {
    return delta > 0 ? 0.5 * normal_stiffness * delta * delta + 0.5 * shear_stiffness * s.us * s.us
                     : 0.0;
  }
  double wall_strain_energy(const state_type& s, double delta) const {
    return strain_energy(s, delta);
  }

protected:
  contact::force slide(state_type& s, double delta, double vs, double dt, double mu) const {
    if (!(delta > 0)) {
      reset(s);
      return {};
    }
    contact::force f;
    f.fn = normal_stiffness * delta;
    f.kn = normal_stiffness;
    f.ks = shear_stiffness;
    s.us += vs * dt;
    const double cap = mu * f.fn / shear_stiffness;  // eq 24 as a displacement, m
    if (std::abs(s.us) > cap) s.us = std::copysign(cap, s.us);
    f.fs = -shear_stiffness * s.us;
    return f;
  }
};

static_assert(contact::ContactLaw<total_slip_contact>);
static_assert(!contact::AuditedContactLaw<total_slip_contact>);

/// The same law with its energy accounting (contact::AuditedContactLaw). `BooksSliding` false:
/// the accounting leaves the sliding out (a wrong dissipation formula, for the audit to catch).
template <bool BooksSliding = true>
struct total_slip_spring : total_slip_contact {
  double tangential_force(const state_type& s) const { return -shear_stiffness * s.us; }
  double wall_tangential_force(const state_type& s) const { return tangential_force(s); }
  /// The step moved the pair by vs dt along the contact; the spring kept u_s1 - u_s0 of it, the
  /// rest slid against the mean spring force (the trapezoidal rule). k_s is constant, so the
  /// spring's energy changes by work alone: nothing is created.
  contact::tangential_energy tangential_work(const state_type& s0, const contact::force&,
                                             const state_type& s1, const contact::force&, double vs,
                                             double dt) const {
    const double slip = s0.us + vs * dt - s1.us;  // m
    contact::tangential_energy e;
    if constexpr (BooksSliding) e.dissipated = 0.5 * shear_stiffness * (s0.us + s1.us) * slip;
    return e;
  }
  contact::tangential_energy wall_tangential_work(const state_type& s0, const contact::force& f0,
                                                  const state_type& s1, const contact::force& f1,
                                                  double vs, double dt) const {
    return tangential_work(s0, f0, s1, f1, vs, dt);
  }
  /// A pair that opens forgets u_s: the spring's 1/2 k_s u_s^2 is lost.
  double opening_energy(const state_type& s0, const contact::force&) const {
    return 0.5 * shear_stiffness * s0.us * s0.us;
  }
  double wall_opening_energy(const state_type& s0, const contact::force& f0) const {
    return opening_energy(s0, f0);
  }
};

static_assert(contact::AuditedContactLaw<total_slip_spring<true>>);
static_assert(contact::AuditedContactLaw<total_slip_spring<false>>);

template <class Law>
using pile_model = model<bond::none, Law, damping::none>;

struct pile_run {
  observe::energy_balance last;
  double worst = 0;  ///< max |residual| / W over the levels with W above 10% of the final W
};

// An unbonded 12 x 12 triangular lattice of 1 mm disks (radii 0.45-0.5 mm, the bottom and top
// rows 0.5 mm) in a box of four platens: the top one moves down at 0.5 m/s for 4000 steps (about
// 9% strain: the disks collide, slide and jam), then sideways at 2 m/s for 4000 steps, dragging
// the top row by friction (mu 0.3) and shearing the pile. Undamped, so that the balance has no
// dashpot terms: sliding is what takes most of the platens' work.
template <class Law>
pile_run shear_pile() {
  using M = pile_model<Law>;
  auto in = rockdem_test::triangular_lattice(12, 12, 1e-3, 0.1, 5, true);
  in.bonds.clear();
  auto walls = rockdem_test::compression_platens(in, 0.5);
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < in.r.size(); ++i)
    lo = std::min(lo, in.x[i] - in.r[i]), hi = std::max(hi, in.x[i] + in.r[i]);
  boundary::platen left, right;
  left.point = vec2(lo, 0);
  left.normal = vec2(1, 0);
  right.point = vec2(hi, 0);
  right.normal = vec2(-1, 0);
  walls.push_back(left);
  walls.push_back(right);
  auto sim = make_simulation<M>(in, walls);
  observe::energy_audit<M> audit(sim, 20);
  run(sim, 4000, audit);
  sim.st.walls[1].velocity = vec2(2.0, 0.0);
  run(sim, 4000, audit);
  pile_run r;
  r.last = audit.points().back();
  for (const auto& e : audit.points())
    if (e.platen_work > 0.1 * r.last.platen_work)
      r.worst = std::max(r.worst, e.relative_residual());
  return r;
}

}  // namespace

TEST_CASE("a user's total-form contact law: the audit closes the balance with its accounting") {
  const pile_run r = shear_pile<total_slip_spring<true>>();
  const auto& e = r.last;
  MESSAGE("granular pile, total-form tangential spring: W = "
          << e.platen_work << " J/m, U = " << e.strain << ", K = " << e.kinetic
          << ", F = " << e.friction << ", S = " << e.stiffness_change << "; residual "
          << e.residual() << " (" << e.relative_residual() << " of W), max " << r.worst);
  REQUIRE(e.platen_work > 0);
  CHECK(e.friction > 0.5 * e.platen_work);  // sliding takes most of the work
  CHECK(e.stiffness_change == 0);           // a constant k_s creates nothing
  CHECK(e.damping == 0);
  CHECK(e.contact_formation == 0);  // no bonds: every contact starts unloaded
  CHECK(e.relative_residual() < 5e-4);
  CHECK(r.worst < 1e-3);
}

TEST_CASE("the same law with its sliding left out of its accounting fails the balance") {
  const pile_run right = shear_pile<total_slip_spring<true>>();
  const pile_run wrong = shear_pile<total_slip_spring<false>>();
  MESSAGE("sliding not booked: residual " << wrong.last.relative_residual() << " of W, max "
                                          << wrong.worst);
  // The same run (the accounting is not part of the dynamics) ...
  CHECK(wrong.last.platen_work == right.last.platen_work);
  CHECK(wrong.last.strain == right.last.strain);
  // ... whose balance is off by the sliding's share of the work.
  CHECK(wrong.last.friction < right.last.friction);
  CHECK(wrong.last.relative_residual() > 0.1);
  CHECK(wrong.worst > 100 * 1e-3);
}

TEST_CASE("a law without the accounting runs as a contact law") {
  // The engine needs ContactLaw alone; observe::energy_audit<pile_model<total_slip_contact>>
  // stops at its static_assert.
  using M = pile_model<total_slip_contact>;
  auto in = rockdem_test::triangular_lattice(6, 6, 1e-3, 0.1, 5, true);
  in.bonds.clear();
  auto sim = make_simulation<M>(in, rockdem_test::compression_platens(in, 0.5));
  run(sim, 500);
  CHECK(rockdem_test::state_is_finite(sim));
  double fastest = 0;  // the top platen has pushed the pile
  for (const vec2& v : sim.st.particles.v) fastest = std::min(fastest, v.y());
  CHECK(fastest < 0);
}
