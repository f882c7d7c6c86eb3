// Archetype laws: a bond law and two contact laws written from the concepts alone
// (bond/concepts.hpp, contact/concepts.hpp), each with its parameters and exactly the types and
// functions its concepts ask for, and state types whose members are named unlike any shipped
// law's (no d0, fs, m, kn, diameter, beta, tangential). Every consumer of a law is run with them,
// so this file fails to compile where a consumer reads past a concept:
//
// - stepping: the loads of a stretched and of a turned bonded pair are the hand formulas of the
//   linear springs, and a bonded specimen compressed by platens steps without a non-finite value;
// - the energy audit: its residual on a compressed specimen with frictional contacts, dashpots
//   and breakage stays within 1% of the platen work;
// - the stable time step: positive and finite, below the pair's normal mode bound, and halved
//   when every stiffness is multiplied by 4;
// - a checkpoint: saved, loaded into a fresh simulation, and both stepped on to the same bytes;
// - the Odeint adapter (a total-form bond law, a frictionless contact law): a pair's axial
//   oscillation against the analytic one, the engine's energy functions read the bond state the
//   adapter stores back, and an elastic collision through the contact law swaps the velocities
//   of two equal disks (adapter and engine);
// - a compression test under axial strain control runs to a stop with a positive peak stress.
//
// The bond law has no lane interface (bond::LaneBondLaw): the engine steps it bond by bond.
#include <rockdem/control/axial_strain.hpp>
#include <rockdem/integrate/external/odeint.hpp>
#include <rockdem/io/checkpoint.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/observe/energy_audit.hpp>
#include <rockdem/rockdem.hpp>

#include "support/scenes.hpp"
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace {

using namespace rockdem;
using rockdem_test::rel;

/// A bond of three linear springs of constant stiffness: fn = -k_stretch (d - d0) in total form,
/// the shear force and the moment incremental (-k_slide vs dt, -k_turn dw dt). It breaks when
/// its normal or shear stress over the width `section_` reaches its strength.
struct archetype_bond {
  double stretch_k_ = 1.0e11;     ///< normal spring, N/m/m
  double slide_k_ = 0.4e11;       ///< shear spring, N/m/m
  double turn_k_ = 8.0e3;         ///< rotational spring, N m/m/rad
  double section_ = 1.0e-3;       ///< width that turns the forces into stresses, m
  double pull_limit_ = 60.0e6;    ///< tensile strength, Pa
  double slide_limit_ = 245.0e6;  ///< shear strength, Pa

  static constexpr bool has_bonds = true;
  static constexpr bool uses_rotation = true;
  struct state_type {
    double rest_gap_;  ///< centre distance at bonding, m
    double shear_;     ///< shear force, N/m
    double turn_;      ///< moment, N m/m
  };

  void validate() const {
    for (const double v : {stretch_k_, slide_k_, turn_k_, section_, pull_limit_, slide_limit_})
      require_positive("archetype_bond parameter", v);
  }
  state_type make_state(double, double, double d0) const { return {d0, 0.0, 0.0}; }
  bond::force update(state_type& s, const bond::kinematics& k, double dt) const {
    s.shear_ -= slide_k_ * k.vs * dt;
    s.turn_ -= turn_k_ * k.dw * dt;
    return {-stretch_k_ * (k.distance - s.rest_gap_), s.shear_, s.turn_};
  }
  std::optional<bond::crack> check_failure(const state_type&, const bond::force& f) const {
    const double sigma = f.fn / section_, tau = f.fs / section_;
    const bool pulled = -sigma >= pull_limit_, sheared = std::abs(tau) >= slide_limit_;
    if (!(pulled || sheared)) return std::nullopt;
    bond::crack c;
    c.sigma = sigma;
    c.tau = tau;
    c.criterion = pulled ? bond::break_criterion::tension : bond::break_criterion::shear;
    c.mode = bond::classify(sigma, tau);
    c.energy = bond::ae_energy(f.fn, f.fs, stretch_k_, slide_k_);
    return c;
  }
  double normal_stiffness(const state_type&) const { return stretch_k_; }
  double shear_stiffness(const state_type&) const { return slide_k_; }
  double rotational_stiffness(const state_type&) const { return turn_k_; }
  /// @brief The three springs' energy at centre distance d, J/m.
  double strain_energy(const state_type& s, double d) const {
    const double stretch = d - s.rest_gap_;
    return 0.5 * stretch_k_ * stretch * stretch + s.shear_ * s.shear_ / (2.0 * slide_k_) +
           s.turn_ * s.turn_ / (2.0 * turn_k_);
  }
};

static_assert(bond::BondLaw<archetype_bond>);
static_assert(!bond::LaneBondLaw<archetype_bond, double>);
static_assert(!bond::TotalFormBondLaw<archetype_bond>);

/// The same bond with its total form (bond::TotalFormBondLaw), for the Odeint adapter.
struct archetype_total_bond : archetype_bond {
  double bonded_distance(const state_type& s) const { return s.rest_gap_; }
  double shear_force(const state_type& s) const { return s.shear_; }
  double moment(const state_type& s) const { return s.turn_; }
  void set_shear_and_moment(state_type& s, double fs, double m) const {
    s.shear_ = fs;
    s.turn_ = m;
  }
};

static_assert(bond::TotalFormBondLaw<archetype_total_bond>);

/// A frictionless linear contact, f_n = k delta. Its states hold the stiffness, set by the
/// factories only: a state that a consumer makes by value-initialisation instead of calling the
/// law has k = 0 and gives no force.
struct archetype_contact {
  double press_k_ = 1.0e11;  ///< normal spring, N/m/m

  static constexpr bool has_contacts = true;
  static constexpr bool uses_rotation = false;
  struct state_type {
    double pair_k_;  ///< the pair's normal stiffness, N/m/m
  };
  struct wall_state_type {
    double wall_k_;  ///< the particle-platen normal stiffness, N/m/m
  };

  void validate() const { require_positive("archetype_contact press_k_", press_k_); }
  state_type make_state(double, double) const { return {press_k_}; }
  wall_state_type make_wall_state(double, const boundary::platen&) const { return {press_k_}; }
  contact::force update(state_type& s, double delta, double, double) const {
    return {s.pair_k_ * delta, 0.0, s.pair_k_, 0.0};
  }
  contact::force update_wall(wall_state_type& s, const boundary::platen&, double delta, double,
                             double) const {
    return {s.wall_k_ * delta, 0.0, s.wall_k_, 0.0};
  }
  void reset(state_type&) const {}
  void reset_wall(wall_state_type&) const {}
  double tangent_stiffness(const state_type& s, double) const { return s.pair_k_; }
  double wall_tangent_stiffness(const wall_state_type& s, double) const { return s.wall_k_; }
  double strain_energy(const state_type& s, double delta) const {
    return delta > 0 ? 0.5 * s.pair_k_ * delta * delta : 0.0;
  }
  double wall_strain_energy(const wall_state_type& s, double delta) const {
    return delta > 0 ? 0.5 * s.wall_k_ * delta * delta : 0.0;
  }
};

static_assert(contact::ContactLaw<archetype_contact>);
static_assert(!archetype_contact::uses_rotation);

/// One step of a linear contact with an incremental Coulomb spring on the tangential force
/// `hold`: the trial hold - k_s vs dt, capped at mu k_n delta (eq 24).
contact::force grip_step(double& hold, double kn, double ks, double mu, double delta, double vs,
                         double dt) {
  const double cap = mu * kn * delta, trial = hold - ks * vs * dt;
  hold = std::abs(trial) > cap ? std::copysign(cap, trial) : trial;
  return {kn * delta, hold, kn, ks};
}

/// What that spring turns over in a step from hold h0 to h1 with the pair moving vs dt along the
/// contact: the spring's elastic displacement changes by -(h1 - h0) / k_s, the rest slides
/// against the mean force. k_s is constant: nothing is created.
contact::tangential_energy grip_work(double h0, double h1, double ks, double vs, double dt) {
  const double slip = vs * dt + (h1 - h0) / ks;
  contact::tangential_energy e;
  e.dissipated = -0.5 * (h0 + h1) * slip;
  return e;
}

/// A linear contact with friction, booking its own energy (contact::AuditedContactLaw): particle
/// pairs with mu = grip_, platens with their own friction.
struct archetype_friction {
  double press_k_ = 1.0e11;  ///< normal spring, N/m/m
  double drag_k_ = 0.4e11;   ///< tangential spring, N/m/m
  double grip_ = 0.5;        ///< friction coefficient between particles

  static constexpr bool has_contacts = true;
  static constexpr bool uses_rotation = true;
  struct state_type {
    double hold_;  ///< tangential force, N/m
  };
  struct wall_state_type {
    double wall_hold_;  ///< tangential force against the platen, N/m
  };

  void validate() const {
    require_positive("archetype_friction press_k_", press_k_);
    require_positive("archetype_friction drag_k_", drag_k_);
    require_non_negative("archetype_friction grip_", grip_);
  }
  state_type make_state(double, double) const { return {0.0}; }
  wall_state_type make_wall_state(double, const boundary::platen&) const { return {0.0}; }
  contact::force update(state_type& s, double delta, double vs, double dt) const {
    return grip_step(s.hold_, press_k_, drag_k_, grip_, delta, vs, dt);
  }
  contact::force update_wall(wall_state_type& s, const boundary::platen& w, double delta, double vs,
                             double dt) const {
    return grip_step(s.wall_hold_, press_k_, drag_k_, w.friction, delta, vs, dt);
  }
  void reset(state_type& s) const { s.hold_ = 0.0; }
  void reset_wall(wall_state_type& s) const { s.wall_hold_ = 0.0; }
  double tangent_stiffness(const state_type&, double) const { return press_k_; }
  double wall_tangent_stiffness(const wall_state_type&, double) const { return press_k_; }
  double strain_energy(const state_type& s, double delta) const {
    return (delta > 0 ? 0.5 * press_k_ * delta * delta : 0.0) + s.hold_ * s.hold_ / (2 * drag_k_);
  }
  double wall_strain_energy(const wall_state_type& s, double delta) const {
    return (delta > 0 ? 0.5 * press_k_ * delta * delta : 0.0) +
           s.wall_hold_ * s.wall_hold_ / (2 * drag_k_);
  }
  double tangential_force(const state_type& s) const { return s.hold_; }
  double wall_tangential_force(const wall_state_type& s) const { return s.wall_hold_; }
  contact::tangential_energy tangential_work(const state_type& s0, const contact::force&,
                                             const state_type& s1, const contact::force&, double vs,
                                             double dt) const {
    return grip_work(s0.hold_, s1.hold_, drag_k_, vs, dt);
  }
  contact::tangential_energy wall_tangential_work(const wall_state_type& s0, const contact::force&,
                                                  const wall_state_type& s1, const contact::force&,
                                                  double vs, double dt) const {
    return grip_work(s0.wall_hold_, s1.wall_hold_, drag_k_, vs, dt);
  }
  double opening_energy(const state_type& s0, const contact::force&) const {
    return s0.hold_ * s0.hold_ / (2 * drag_k_);
  }
  double wall_opening_energy(const wall_state_type& s0, const contact::force&) const {
    return s0.wall_hold_ * s0.wall_hold_ / (2 * drag_k_);
  }
};

static_assert(contact::AuditedContactLaw<archetype_friction>);

using pair_model = model<archetype_bond, archetype_contact, damping::none>;
using rock_model = model<archetype_bond, archetype_friction>;  // critical viscous dashpots
using odeint_model = model<archetype_total_bond, archetype_contact, damping::none>;

static_assert(integrate::OdeintModel<odeint_model>);
static_assert(!integrate::OdeintModel<rock_model>);  // friction, and no total form

/// A 10 x 10 triangular lattice of 1 mm disks with every third bond left out, so that the
/// unbonded neighbours meet as contacts once compressed; platens at its bottom and top rows.
specimen_input lattice() {
  auto in = rockdem_test::triangular_lattice(10, 10, 1e-3, 0.1, 7, true);
  std::vector<std::pair<index_t, index_t>> kept;
  for (std::size_t k = 0; k < in.bonds.size(); ++k)
    if (k % 3 != 2) kept.push_back(in.bonds[k]);
  in.bonds = kept;
  return in;
}

simulation<rock_model> compressed_lattice(double speed) {
  const auto in = lattice();
  return make_simulation<rock_model>(in, rockdem_test::compression_platens(in, speed));
}

}  // namespace

TEST_CASE("archetype laws: the engine steps them with the springs' hand formulas") {
  const double ra = 0.5e-3, rb = 0.4e-3, L = ra + rb;
  const archetype_bond law;
  SUBCASE("a stretched pair: fn = -k_stretch (d - d0) along the bond, no shear, no moment") {
    auto sim = make_simulation<pair_model>(rockdem_test::pair_input(ra, rb, L), {});
    rockdem_test::drive(sim, 200, {vec2(0, 0), vec2(0.02, 0)}, {0.0, 0.0});
    const auto& p = sim.st.particles;
    const double d = (p.x[1] - p.x[0]).norm();
    REQUIRE(d - L > 1e-9);
    const double fn = -law.stretch_k_ * (d - L);
    const auto& f = sim.work.load;
    CHECK(f.f[1].x() == doctest::Approx(fn).epsilon(1e-9));
    CHECK(f.f[0].x() == doctest::Approx(-fn).epsilon(1e-9));
    CHECK(std::abs(f.f[1].y()) < 1e-12 * std::abs(fn));
    CHECK(f.torque[1] == 0.0);
    CHECK(bond_energy(sim) == doctest::Approx(0.5 * law.stretch_k_ * (d - L) * (d - L)));
  }
  SUBCASE("a turned disk: the shear force and the moment of the rate-form springs") {
    // b spins at w, a is held: each step adds vs dt = -(d/2) w dt to the shear displacement
    // and w dt to the relative rotation.
    auto sim = make_simulation<pair_model>(rockdem_test::pair_input(ra, rb, L), {});
    const double w = 50.0;
    const int steps = 300;
    rockdem_test::drive(sim, steps, {vec2(0, 0), vec2(0, 0)}, {0.0, w});
    const double turn = steps * sim.dt * w;
    const double fs = law.slide_k_ * 0.5 * L * turn, m = -law.turn_k_ * turn;
    const auto& f = sim.work.load;
    CHECK(f.f[1].y() == doctest::Approx(fs).epsilon(1e-9));  // fs along t = perp(n) = +y
    CHECK(f.f[0].y() == doctest::Approx(-fs).epsilon(1e-9));
    CHECK(f.torque[1] == doctest::Approx(-0.5 * L * fs + m).epsilon(1e-9));
    CHECK(f.torque[0] == doctest::Approx(-0.5 * L * fs - m).epsilon(1e-9));
    CHECK(sim.st.bonds.size() == 1);
  }
  SUBCASE("a bonded specimen between platens: 600 steps, finite, loaded from both ends") {
    auto sim = compressed_lattice(0.5);
    const std::size_t bonds = sim.st.bonds.size();
    run(sim, 600);
    CHECK(rockdem_test::state_is_finite(sim));
    CHECK(bond_energy(sim) > 0);
    CHECK(sim.st.bonds.size() + sim.st.broken == bonds);
    // The specimen pushes the platens apart: opposite reactions along y.
    CHECK(sim.st.walls[0].force.y() * sim.st.walls[1].force.y() < 0);
  }
}

TEST_CASE("archetype laws: the energy audit closes the balance of a compressed specimen") {
  auto sim = compressed_lattice(2.0);
  observe::energy_audit<rock_model> audit(sim, 20);
  run(sim, 6000, audit);
  const auto& e = audit.points().back();
  double worst = 0;
  for (const auto& b : audit.points())
    if (b.platen_work > 0.1 * e.platen_work) worst = std::max(worst, b.relative_residual());
  MESSAGE("archetype laws: W = " << e.platen_work << " J/m, U = " << e.strain
                                 << ", K = " << e.kinetic << ", D = " << e.damping
                                 << ", F = " << e.friction << ", R = " << e.crack_release
                                 << "; residual " << e.relative_residual() << " of W, max " << worst
                                 << "; " << sim.st.broken << " bonds broken, "
                                 << sim.st.contacts.size() << " candidate contacts");
  REQUIRE(e.platen_work > 0);
  CHECK(e.strain > 0);
  CHECK(e.damping > 0);
  CHECK(sim.st.broken > 0);  // the crack release term takes part
  CHECK(e.crack_release > 0);
  CHECK(e.friction > 0);           // the law's own sliding term
  CHECK(e.stiffness_change == 0);  // a constant k_s creates nothing
  CHECK(e.relative_residual() < 1e-2);
  CHECK(worst < 1e-2);
}

TEST_CASE("archetype laws: the stable time step, and its scaling with the stiffness") {
  const double ra = 0.5e-3, rb = 0.4e-3;
  const auto in = rockdem_test::pair_input(ra, rb, ra + rb);
  SUBCASE("a bonded pair: finite, positive, below the normal mode's 2 / omega_n") {
    const auto sim = make_simulation<pair_model>(in, {});
    const time_step_report rep = stable_time_step(sim);
    REQUIRE(std::isfinite(rep.bound));
    REQUIRE(rep.bound > 0);
    const auto& p = sim.st.particles;
    const double omega_n = std::sqrt(archetype_bond{}.stretch_k_ * (p.inv_mass[0] + p.inv_mass[1]));
    CHECK(rep.bound <= 2.0 / omega_n * (1 + 1e-12));
    CHECK(rep.bound > 0.1 * 2.0 / omega_n);
    CHECK(sim.dt == doctest::Approx(0.8 * rep.bound));
  }
  SUBCASE("every stiffness times 4: the bound halves (bonds and contacts)") {
    const auto in2 = lattice();
    const auto walls = rockdem_test::compression_platens(in2, 0.0);
    laws<rock_model> soft, stiff;
    stiff.bond.stretch_k_ *= 4;
    stiff.bond.slide_k_ *= 4;
    stiff.bond.turn_k_ *= 4;
    stiff.contact.press_k_ *= 4;
    stiff.contact.drag_k_ *= 4;
    const auto a = make_simulation<rock_model>(in2, walls, soft);
    const auto b = make_simulation<rock_model>(in2, walls, stiff);
    REQUIRE(!a.st.contacts.empty());  // contacts take part
    const double ta = stable_time_step(a).bound, tb = stable_time_step(b).bound;
    MESSAGE("stable step " << ta << " s, with stiffnesses x4 " << tb << " s");
    REQUIRE(std::isfinite(ta));
    CHECK(rel(tb, 0.5 * ta) < 1e-6);
  }
}

TEST_CASE("archetype laws: a checkpoint round trip continues bit for bit") {
  namespace fs = std::filesystem;
  const fs::path file = fs::temp_directory_path() / "rockdem_archetype_laws.ckpt";
  auto original = compressed_lattice(2.0);
  run(original, 1500);
  REQUIRE(!original.st.wall_contacts.empty());
  io::save_checkpoint(file, original);
  auto loaded = compressed_lattice(2.0);
  io::load_checkpoint(file, loaded);
  fs::remove(file);
  CHECK(io::serialize(loaded.st) == io::serialize(original.st));
  const std::string at_save = io::serialize(original.st);
  run(original, 1500);
  run(loaded, 1500);
  CHECK(io::serialize(original.st) != at_save);  // the run has gone on
  CHECK(io::serialize(loaded.st) == io::serialize(original.st));
  CHECK(original.st.broken > 0);
}

TEST_CASE("archetype laws: the Odeint adapter integrates the total-form bond") {
  namespace ode = boost::numeric::odeint;
  using coor = std::vector<double>;
  const double ra = 0.5e-3, rb = 0.4e-3, L = ra + rb;
  SUBCASE("axial oscillation of a pair: the analytic d(t) = L + (V / omega) sin(omega t)") {
    auto sim = make_simulation<odeint_model>(rockdem_test::pair_input(ra, rb, L), {});
    auto& p = sim.st.particles;
    const double V = 0.05;  // relative velocity, m/s; no net momentum
    p.v[1] = vec2(V * p.mass(0) / (p.mass(0) + p.mass(1)), 0.0);
    p.v[0] = vec2(-V * p.mass(1) / (p.mass(0) + p.mass(1)), 0.0);
    const double omega = std::sqrt(archetype_bond{}.stretch_k_ * (p.inv_mass[0] + p.inv_mass[1]));
    const double dt = 0.05 / omega;
    const std::size_t steps = 400;  // about 3 periods
    integrate::integrate_odeint(sim, ode::runge_kutta4<coor>{}, dt, steps);
    const double t = dt * static_cast<double>(steps);
    const double d = (p.x[1] - p.x[0]).norm(), amplitude = V / omega;
    const double expected = L + amplitude * std::sin(omega * t);
    MESSAGE("d - d(t) = " << d - expected << " m, amplitude " << amplitude << " m");
    CHECK(std::abs(d - expected) < 1e-5 * amplitude);
    CHECK(std::abs(p.x[0].y()) + std::abs(p.x[1].y()) == 0.0);
  }
  SUBCASE("a kicked and spun pair: the stored shear force and moment are the adapter's") {
    auto sim = make_simulation<odeint_model>(rockdem_test::pair_input(ra, rb, L), {});
    auto& p = sim.st.particles;
    p.v[1] = vec2(0.01, 0.2);
    p.rot.omega = {300.0, -500.0};
    // The conservative lever: the adapter's system is then Hamiltonian, and its energy holds.
    using S = integrate::odeint_system<odeint_model, integrate::conservative_lever>;
    const S sys(sim);
    const double e0 = sys.energy(S::pack(sim), sim.st.time);
    integrate::integrate_odeint(sim, sys, ode::runge_kutta4<coor>{}, 0.05 * sim.dt, 4000);
    const auto& s = sim.st.bonds[0].s;
    const archetype_total_bond law;
    CHECK(law.shear_force(s) != 0.0);
    CHECK(law.moment(s) != 0.0);
    const double e_engine = kinetic_energy(sim) + bond_energy(sim);
    CHECK(rel(e_engine, sys.energy(S::pack(sim), sim.st.time)) < 1e-12);
    CHECK(rel(e_engine, e0) < 1e-4);  // undamped: the energy holds
  }
  SUBCASE("an unbonded pair of equal disks collides: the adapter and the engine swap velocities") {
    // The frictionless linear contact is elastic: after the collision a is at b's velocity, b
    // at rest. The states come from the law's factories (a value-initialised one gives no force).
    const double r = 0.5e-3, V = 0.1;
    const double omega = std::sqrt(2.0 * archetype_contact{}.press_k_ / rockdem_test::disk_mass(r));
    settings cfg;
    cfg.time_step = 0.1 / omega;  // the engine's leapfrog: 31 steps a collision
    auto engine = make_simulation<odeint_model>(rockdem_test::pair_input(r, r, 2 * r + 1e-6, false),
                                                {}, {}, cfg);
    engine.st.particles.v[1] = vec2(-V, 0.0);
    auto adapter = engine;
    const double t_end = 2e-5;  // contact at 1e-5 s, for pi / omega = 0.3 us
    const auto steps = static_cast<std::uint64_t>(t_end * omega / 0.1);
    integrate::integrate_odeint(adapter, ode::runge_kutta4<coor>{}, 0.02 / omega, 5 * steps);
    run(engine, steps);
    for (const auto* s : {&adapter, &engine}) {
      const auto& v = s->st.particles.v;
      MESSAGE("after the collision: v_a = " << v[0].x() << ", v_b = " << v[1].x() << " m/s");
      CHECK(std::abs(v[0].x() + V) < 1e-3 * V);
      CHECK(std::abs(v[1].x()) < 1e-3 * V);
    }
  }
}

TEST_CASE("archetype laws: a compression test under axial strain control") {
  lab::specimen_options o;
  o.width = 0.01;
  o.height = 0.02;
  o.particles = 200;
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  auto t =
      lab::make_compression_test<rock_model>(pk.packing, o.width, o.height, {}, settings{}, {}, 50);
  control::axial_strain c;
  c.velocity = 0.2;
  c.interval = 500;
  lab::stop_options stop;
  stop.post_peak_fraction = 0.7;
  stop.max_axial_strain = 0.01;
  const auto why = lab::run_compression(t, c, stop, [](const auto&, const auto&) {});
  const auto& curve = t.rig.curve;
  const auto& peak = curve[measure::peak_index(curve)];
  MESSAGE("archetype laws, " << pk.packing.r.size() << " disks: "
                             << std::string(lab::to_string(why)) << " after " << t.sim.st.step
                             << " steps, peak " << peak.axial_stress / 1e6 << " MPa at strain "
                             << peak.axial_strain << ", " << t.sim.st.broken << " bonds broken");
  CHECK(why != lab::stop_reason::max_steps);
  CHECK(peak.axial_stress > 1e6);
  CHECK(peak.axial_strain > 0);
  CHECK(t.sim.st.broken > 0);
  CHECK(rockdem_test::state_is_finite(t.sim));
}
