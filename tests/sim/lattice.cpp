// A free, undamped, elastic bonded lattice (bond-only model, sim/step.hpp, sim/time_step.hpp,
// sim/energy.hpp): no energy drift over 1e5 steps at 0.8 of the stable step, the stable step
// against a dense eigen-solve of the stiffness assembled in the test, the run at and above the
// bound (stable just below, a clear instability_error just above, parameter_error from
// make_simulation at 1.5x), and conservation of linear and angular momentum.
//
// Energy measures. Leapfrog velocities live at half steps, and after step() the rate-form
// springs (shear and moment, eq 2-3) stored in a bond are those of the positions at the start of
// that step, x(n), while the particles are already at x(n+1). bond_energy() is therefore taken
// with the positions x(n) put back for the call, so that all three springs belong to t(n), and
// the kinetic energy at t(n) is taken
// (a) as the mean of kinetic_energy() before and after the step (the half steps around t(n)), or
// (b), the one the drift requirement is checked on, by the standard half-step correction 1/2 sum m
// v(n-1/2).v(n+1/2) + 1/2 sum I w w, which
//     for a linear system is exactly invariant under leapfrog: what remains is the geometric
//     non-linearity and round-off.
// (c), reported only: bond_energy() straight after the step, mixing two time levels.
#include "../support/scenes.hpp"
#include <Eigen/Eigenvalues>
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace {

using namespace rockdem_test;
using beam_only =
    rockdem::model<rockdem::bond::timoshenko_beam, rockdem::contact::none, rockdem::damping::none>;

// An 8 x 8 lattice, 1 mm spacing, radii 0.45-0.5 mm; `elastic` makes the bonds unbreakable.
rockdem::specimen_input lattice_input() { return triangular_lattice(8, 8, 1e-3, 0.1, 3); }

rockdem::laws<beam_only> elastic_laws() {
  rockdem::laws<beam_only> law;
  law.bond.tensile_strength = 1e300;
  law.bond.shear_strength = 1e300;
  return law;
}

double mean(const std::vector<double>& v, std::size_t from, std::size_t count) {
  double s = 0;
  for (std::size_t i = from; i < from + count; ++i) s += v[i];
  return s / static_cast<double>(count);
}

// omega_max of M^{-1/2} K M^{-1/2}, K assembled here from eq 1-3 and 9-12 along the bond
// Jacobians at the current positions (the lever of eq 2 is d/2 as in bond/kinematics.hpp).
template <class M>
double dense_omega_max(const rockdem::simulation<M>& sim) {
  const auto& p = sim.st.particles;
  const auto n = static_cast<Eigen::Index>(p.size());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(3 * n, 3 * n);
  for (const auto& bd : sim.st.bonds) {
    const vec2 dx = p.x[bd.b] - p.x[bd.a];
    const double d = dx.norm();
    const vec2 nn = dx / d, t = rockdem::perp(nn);
    const hand_beam h(Ep, nup, p.r[bd.a], p.r[bd.b]);
    const Eigen::Index a = 3 * bd.a, b = 3 * bd.b;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(3 * n);
    g[a] = -nn.x(), g[a + 1] = -nn.y(), g[b] = nn.x(), g[b + 1] = nn.y();
    K += h.kn * g * g.transpose();
    g.setZero();
    g[a] = -t.x(), g[a + 1] = -t.y(), g[a + 2] = -d / 2, g[b] = t.x(), g[b + 1] = t.y(),
    g[b + 2] = -d / 2;
    K += h.ks * g * g.transpose();
    g.setZero();
    g[a + 2] = -1, g[b + 2] = 1;
    K += h.kt * g * g.transpose();
  }
  Eigen::VectorXd s(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    s[3 * i] = s[3 * i + 1] = 1 / std::sqrt(disk_mass(p.r[i]));
    s[3 * i + 2] = 1 / std::sqrt(disk_inertia(p.r[i]));
  }
  const Eigen::MatrixXd A = s.asDiagonal() * K * s.asDiagonal();
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly)
                       .eigenvalues()
                       .maxCoeff());
}

}  // namespace

TEST_CASE("undamped lattice: no energy drift over 1e5 steps at 0.8 of the stable step") {
  auto sim = rockdem::make_simulation<beam_only>(lattice_input(), {}, elastic_laws());
  CHECK(sim.dt == doctest::Approx(0.8 * rockdem::stable_time_step(sim).bound).epsilon(1e-12));
  random_velocities(sim, 1e-3, 2.0, 4);  // bond strains ~1e-7: the linear regime
  auto& p = sim.st.particles;
  const std::size_t n = p.size();
  const int steps = 100000;
  std::vector<double> Ea, Eb, Ec;
  Ea.reserve(steps);
  Eb.reserve(steps);
  Ec.reserve(steps);
  std::vector<vec2> x_before(n), v_before(n);
  std::vector<double> w_before(n);
  double U_mixed = rockdem::bond_energy(sim);
  for (int k = 0; k < steps; ++k) {
    x_before = p.x;  // x(n)
    v_before = p.v;  // v(n - 1/2)
    w_before = p.rot.omega;
    const double ke_before = rockdem::kinetic_energy(sim);
    rockdem::step(sim);  // now x(n + 1), v(n + 1/2), the bonds' shear and moment at x(n)
    const double ke_after = rockdem::kinetic_energy(sim);
    // bond_energy at x(n), the configuration the bond state belongs to: put x(n) back for the
    // call (the normal spring is recomputed from positions, the others are read from the state).
    std::swap(p.x, x_before);
    const double U = rockdem::bond_energy(sim);
    std::swap(p.x, x_before);
    // (a) the mean kinetic energy of the half steps around t(n).
    Ea.push_back(U + 0.5 * (ke_before + ke_after));
    // (b) the half-step correction: 1/2 m v(n-1/2).v(n+1/2), the exact leapfrog invariant of a
    // linear system.
    double T = 0;
    for (std::size_t i = 0; i < n; ++i)
      T += 0.5 * p.mass(i) * v_before[i].dot(p.v[i]) +
           0.5 * w_before[i] * p.rot.omega[i] / p.rot.inv_inertia[i];
    Eb.push_back(U + T);
    // (c) for the record: bond_energy() as it stands after a step, i.e. springs of two time
    // levels (normal at x(n+1), shear and moment at x(n)), with the mean kinetic energy.
    Ec.push_back(U_mixed + 0.5 * (ke_before + ke_after));
    U_mixed = rockdem::bond_energy(sim);
  }
  const std::size_t W = 1000;
  auto drift = [&](const std::vector<double>& e) {
    const double first = mean(e, 0, W), last = mean(e, e.size() - W, W);
    return (last - first) / first;
  };
  double b_dev = 0;
  for (double e : Eb) b_dev = std::max(b_dev, std::abs(e - Eb[0]) / Eb[0]);
  MESSAGE(
      "energy drift over 1e5 steps (mean of the last 1000 steps vs the first 1000): (a) "
      "bond_energy + mean KE "
      << drift(Ea) << "; (b) bond_energy + half-step KE " << drift(Eb)
      << " (largest deviation of one step " << b_dev << "); (c) bond_energy after the step "
      << "(two time levels) + mean KE " << drift(Ec));
  // The requirement (1e-4) is held by (b) with a wide margin. The mean KE of (a) differs from
  // the invariant by (omega dt)^2/4 of each mode's energy times an oscillation at twice the mode's
  // frequency; a 1000-step mean leaves ~1e-4 of that, which is noise, not drift: (a) is only
  // held to 1e-3.
  CHECK(std::abs(drift(Eb)) < 1e-5);
  CHECK(std::abs(drift(Ea)) < 1e-3);
  CHECK(b_dev < 1e-5);
  CHECK(sim.st.bonds.size() == lattice_input().bonds.size());
}

TEST_CASE("lattice stable_time_step: 2/omega_max of the stiffness assembled by hand") {
  const auto sim = rockdem::make_simulation<beam_only>(lattice_input(), {}, elastic_laws());
  const double omega = dense_omega_max(sim);
  const auto rep = rockdem::stable_time_step(sim);
  MESSAGE("lattice: omega_max dense "
          << omega << " rad/s, power iteration " << rep.omega_max << " (relative "
          << (rep.omega_max - omega) / omega << "), Gershgorin " << rep.omega_gershgorin
          << "; bound = " << rep.bound << " s = " << rep.bound * omega / 2 << " x 2/omega_max");
  // Power iteration converges from below; with its residual added the estimate is on the safe
  // side (omega_max not below the true one), and still close.
  CHECK(rep.omega_max >= omega * (1 - 1e-12));
  CHECK(rel(rep.omega_max, omega) < 1e-3);
  CHECK(rep.omega_gershgorin >= omega * (1 - 1e-12));
  CHECK(rel(rep.bound, 2 / omega) < 1e-3);
}

TEST_CASE("lattice at and above the stable bound") {
  const auto in = lattice_input();
  SUBCASE("just below (0.99 of the bound): stable, energy bounded") {
    auto sim = rockdem::make_simulation<beam_only>(in, {}, elastic_laws());
    sim.dt = 0.99 * rockdem::stable_time_step(sim).bound;
    random_velocities(sim, 1e-3, 2.0, 4);
    const double e0 = rockdem::kinetic_energy(sim) + rockdem::bond_energy(sim);
    double emax = 0;
    CHECK_NOTHROW(rockdem::run(sim, 20000, [&](const auto& s) {
      emax = std::max(emax, rockdem::kinetic_energy(s) + rockdem::bond_energy(s));
    }));
    CHECK(emax < 10 * e0);  // the half-step measure is far off near omega dt = 2, but bounded
  }
  SUBCASE("just above (1.01 of the bound, unchecked): instability_error, never a NaN") {
    rockdem::settings cfg;
    cfg.check_time_step = false;
    auto sim = rockdem::make_simulation<beam_only>(in, {}, elastic_laws(), cfg);
    sim.dt = 1.01 * rockdem::stable_time_step(sim).bound;
    random_velocities(sim, 1e-3, 2.0, 4);
    bool finite = true;
    std::string msg;
    try {
      rockdem::run(sim, 20000, [&](const auto& s) { finite = finite && state_is_finite(s); });
    } catch (const rockdem::instability_error& e) {
      msg = e.what();
    }
    CHECK(msg.find("unstable") != std::string::npos);
    CHECK(finite);
    CHECK(state_is_finite(sim));
    CHECK(sim.st.step < 2000);  // growth by ~1.3 a step: it stops within a few dozen steps
    MESSAGE("1.01 x bound: stopped at step " << sim.st.step << ": " << msg.substr(0, 80));
  }
  SUBCASE("1.5 x the bound: make_simulation refuses it, naming time_step and its value") {
    const auto ref = rockdem::make_simulation<beam_only>(in, {}, elastic_laws());
    const double bound = rockdem::stable_time_step(ref).bound;
    rockdem::settings cfg;
    cfg.time_step = 1.5 * bound;
    std::ostringstream value;
    value.precision(6);
    value << cfg.time_step;
    CHECK_THROWS_WITH_AS(rockdem::make_simulation<beam_only>(in, {}, elastic_laws(), cfg),
                         doctest::Contains(("time_step = " + value.str()).c_str()),
                         rockdem::parameter_error);
    // ... and set_time_step on a built simulation too.
    auto sim = rockdem::make_simulation<beam_only>(in, {}, elastic_laws());
    CHECK_THROWS_WITH_AS(rockdem::set_time_step(sim, 1.5 * bound), doctest::Contains("time_step"),
                         rockdem::parameter_error);
    CHECK_NOTHROW(rockdem::set_time_step(sim, 0.9 * bound));

    // Unchecked, the run stops with instability_error; no state seen by an observer, nor the one
    // left at the throw, holds a NaN or an infinity.
    cfg.check_time_step = false;
    for (bool breakable : {false, true}) {
      CAPTURE(breakable);
      auto law = breakable ? rockdem::laws<beam_only>{} : elastic_laws();
      auto run = rockdem::make_simulation<beam_only>(in, {}, law, cfg);
      CHECK(run.dt == cfg.time_step);
      random_velocities(run, 1e-3, 2.0, 4);
      bool finite = true;
      CHECK_THROWS_WITH_AS(
          rockdem::run(run, 1000, [&](const auto& s) { finite = finite && state_is_finite(s); }),
          doctest::Contains("unstable"), rockdem::instability_error);
      CHECK(finite);
      CHECK(state_is_finite(run));
    }
  }
}

TEST_CASE("undamped free lattice: linear and angular momentum conserved") {
  // Off the origin, so that the orbital terms of the angular momentum are large.
  const auto in = triangular_lattice(8, 8, 1e-3, 0.3, 21, false, vec2(-3e-3, 2e-3));
  auto sim = rockdem::make_simulation<beam_only>(in, {}, elastic_laws());
  random_velocities(sim, 1e-2, 20.0, 8);
  const auto& p = sim.st.particles;
  double mv = 0;
  for (std::size_t i = 0; i < p.size(); ++i) mv += p.mass(i) * p.v[i].norm();
  const vec2 P0 = linear_momentum(sim);
  const auto L = angular_momentum(sim);
  const double L0 = L.first, Lscale = L.second;
  double dP = 0, dL = 0;
  rockdem::run(sim, 20000, [&](const auto& s) {
    dP = std::max(dP, (linear_momentum(s) - P0).norm());
    dL = std::max(dL, std::abs(angular_momentum(s).first - L0));
  });
  MESSAGE("momentum over 20000 steps: |dP| / sum m|v| = " << dP / mv << ", |dL| / sum |terms| = "
                                                          << dL / Lscale);
  CHECK(dP < 1e-13 * mv);      // bonds act in equal and opposite pairs: round-off only
  CHECK(dL < 1e-10 * Lscale);  // and their torques balance: sum x cross f + torques = 0
  CHECK(sim.st.bonds.size() == in.bonds.size());
}

TEST_CASE(
    "damped free lattice: explicit dashpots conserve momentum; a rigid motion is not damped") {
  const auto in = triangular_lattice(8, 8, 1e-3, 0.3, 21);
  SUBCASE("explicit_forward: the dashpots are internal forces") {
    using M =
        rockdem::model<rockdem::bond::timoshenko_beam, rockdem::contact::none,
                       rockdem::damping::critical_viscous<rockdem::damping::explicit_forward>>;
    auto sim = rockdem::make_simulation<M>(in, {});
    random_velocities(sim, 1e-3, 2.0, 8);
    double mv = 0;
    for (std::size_t i = 0; i < sim.st.particles.size(); ++i)
      mv += sim.st.particles.mass(i) * sim.st.particles.v[i].norm();
    const vec2 P0 = linear_momentum(sim);
    const auto [L0, Lscale] = angular_momentum(sim);
    const double e0 = rockdem::kinetic_energy(sim);
    rockdem::run(sim, 5000);
    CHECK((linear_momentum(sim) - P0).norm() < 1e-13 * mv);
    CHECK(std::abs(angular_momentum(sim).first - L0) < 1e-10 * Lscale);
    // The relative motion is damped: what is left is the centre-of-mass motion and the spin.
    CHECK(rockdem::kinetic_energy(sim) < 0.2 * e0);
  }
  SUBCASE("semi-implicit: a rigid translation keeps its velocity exactly") {
    auto sim = rockdem::make_simulation<rockdem::paper_model>(in, {});
    for (auto& v : sim.st.particles.v) v = vec2(0.3, -0.1);
    rockdem::run(sim, 2000);
    // Round-off in the moving positions excites the bonds at the 1e-11 level, no more.
    for (const auto& v : sim.st.particles.v) CHECK((v - vec2(0.3, -0.1)).norm() < 1e-10);
  }
}

// --- known defects, recorded as may_fail cases (they pass once the engine is fixed) ----------

TEST_CASE("at exactly the reported bound (time_step_fraction = 1) the lattice is stable") {
  // Regression: power iteration converges to omega_max from below (300 iterations leave it
  // 1.7e-4 low on this lattice), so the bound was above the true one and a step equal to it,
  // which set_time_step accepts, was unstable. The residual is now added to the estimate.
  rockdem::settings cfg;
  cfg.time_step_fraction = 1.0;
  auto sim = rockdem::make_simulation<beam_only>(lattice_input(), {}, elastic_laws(), cfg);
  random_velocities(sim, 1e-3, 2.0, 4);
  CHECK_NOTHROW(rockdem::run(sim, 20000));
  MESSAGE("lattice at fraction 1 of the bound: ran " << sim.st.step << " steps");
}

TEST_CASE("above the bound a breakable lattice also stops with instability_error" *
          doctest::may_fail()) {
  // Expected to fail: at 1.01 of the bound the energy grows by ~1e9 until the bonds break; the
  // fragments then spin at just under max_relative_move a step and the run goes on silently.
  rockdem::settings cfg;
  cfg.check_time_step = false;
  auto sim = rockdem::make_simulation<beam_only>(lattice_input(), {}, {}, cfg);
  sim.dt = 1.01 * rockdem::stable_time_step(sim).bound;
  random_velocities(sim, 1e-3, 2.0, 4);
  CHECK_THROWS_AS(rockdem::run(sim, 20000), rockdem::instability_error);
  MESSAGE("breakable lattice at 1.01 x bound: "
          << sim.st.broken << " of " << lattice_input().bonds.size() << " bonds broken, no error");
}

TEST_CASE("semi-implicit dashpots conserve the momentum of a free vibrating lattice" *
          doctest::may_fail()) {
  // Expected to fail: block-Jacobi takes each particle's own dashpot velocity new and its
  // neighbour's old, so the two dashpot forces of a pair are no longer equal and opposite
  // (explicit_forward, above, conserves momentum to round-off).
  auto sim =
      rockdem::make_simulation<rockdem::paper_model>(triangular_lattice(8, 8, 1e-3, 0.3, 21), {});
  random_velocities(sim, 1e-3, 2.0, 8);
  double mv = 0;
  for (std::size_t i = 0; i < sim.st.particles.size(); ++i)
    mv += sim.st.particles.mass(i) * sim.st.particles.v[i].norm();
  const vec2 P0 = linear_momentum(sim);
  rockdem::run(sim, 5000);
  const double dP = (linear_momentum(sim) - P0).norm() / mv;
  MESSAGE("semi-implicit damping, 5000 steps: |dP| / sum m|v| = " << dP);
  CHECK(dP < 1e-12);
}

TEST_CASE("bond_energy is taken at one time level: the leapfrog invariant of a linear pair" *
          doctest::may_fail()) {
  // Expected to fail: after step() the positions are x(n+1) but the rate-form springs (shear,
  // moment) in the bond state are those at x(n), and bond_energy mixes the two. For a pair in
  // its shear-rotation mode (linear), U + 1/2 m v(n-1/2).v(n+1/2) + 1/2 I w(n-1/2) w(n+1/2) is
  // exactly invariant under leapfrog if U is taken at x(n); with bond_energy it swings by ~16 %.
  auto sim = rockdem::make_simulation<beam_only>(pair_input(0.3e-3, 0.5e-3, 0.8e-3), {});
  auto& p = sim.st.particles;
  p.v[1] = vec2(0, 1e-3);
  std::vector<double> H;
  for (int k = 0; k < 2000; ++k) {
    const double U = rockdem::bond_energy(sim);  // at x(k)
    const auto v = p.v;
    const auto w = p.rot.omega;
    rockdem::step(sim);
    double T = 0;
    for (std::size_t i = 0; i < 2; ++i)
      T += 0.5 * p.mass(i) * v[i].dot(p.v[i]) + 0.5 * w[i] * p.rot.omega[i] / p.rot.inv_inertia[i];
    H.push_back(U + T);
  }
  double dev = 0;
  for (double h : H) dev = std::max(dev, std::abs(h - H[1]) / H[1]);
  MESSAGE("pair shear mode: largest deviation of bond_energy + half-step KE = " << dev);
  CHECK(dev < 1e-6);
}
