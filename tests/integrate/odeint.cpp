// The Boost.Odeint adapter (integrate/external/odeint.hpp): its loads against the engine's
// compute_loads on configurations the engine reached (bonds: equal to 1e-9 where the total and
// rate forms agree, i.e. small rotations with second-order normal strain; otherwise apart by the
// second-order term the adapter's file comment derives), dashpots and frictionless contacts,
// objectivity under a rigid rotation by 90 degrees, energy conservation of the undamped lattice
// with runge_kutta4 and the symplectic steppers, and integrate_odeint's bookkeeping.
//
// Engine runs start from make_simulation: the engine adds no rate-form increment at step 0, so
// its springs read zero at x(0) where the bonds formed, as the adapter's total-form springs do
// (tests/integrate/order.cpp).
#include <rockdem/integrate/external/odeint.hpp>

#include "support/scenes.hpp"
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta_dopri5.hpp>
#include <boost/numeric/odeint/stepper/symplectic_rkn_sb3a_mclachlan.hpp>
#include <boost/numeric/odeint/stepper/velocity_verlet.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace {

namespace ode = boost::numeric::odeint;
namespace ig = rockdem::integrate;
using namespace rockdem_test;
using coor = std::vector<double>;
using rockdem::bond::timoshenko_beam;
using rockdem::contact::frictionless;
using explicit_viscous = rockdem::damping::critical_viscous<rockdem::damping::explicit_forward>;

using undamped = rockdem::model<timoshenko_beam, rockdem::contact::none, rockdem::damping::none>;
using damped_explicit = rockdem::model<timoshenko_beam, rockdem::contact::none, explicit_viscous>;
using damped_implicit =
    rockdem::model<timoshenko_beam, rockdem::contact::none, rockdem::damping::critical_viscous<>>;
using grains = rockdem::model<rockdem::bond::none, rockdem::contact::hertz_line<frictionless>,
                              explicit_viscous>;
using grains_implicit =
    rockdem::model<rockdem::bond::none, rockdem::contact::hertz_line<frictionless>,
                   rockdem::damping::critical_viscous<>>;
using bonded_grains = rockdem::model<timoshenko_beam, rockdem::contact::hertz_line<frictionless>,
                                     rockdem::damping::critical_viscous<>>;

// What the adapter accepts, both ways (STYLE.md: concepts tested with static_asserts).
static_assert(ig::OdeintModel<undamped>);
static_assert(ig::OdeintModel<damped_implicit>);
static_assert(ig::OdeintModel<grains>);
static_assert(ig::OdeintModel<
              rockdem::model<timoshenko_beam, rockdem::contact::linear_spring<frictionless>>>);
static_assert(!ig::OdeintModel<rockdem::paper_model>);  // Coulomb friction (eq 24)
// Any bond law with a total form (bond::TotalFormBondLaw), and none without one.
static_assert(ig::OdeintModel<rockdem::model<rockdem::bond::parallel_bond, rockdem::contact::none,
                                             rockdem::damping::none>>);
struct beam_without_total_form : timoshenko_beam {
  void bonded_distance() const = delete;
};
static_assert(!ig::OdeintModel<rockdem::model<beam_without_total_form, rockdem::contact::none,
                                              rockdem::damping::none>>);
static_assert(!ig::OdeintModel<rockdem::model<timoshenko_beam, rockdem::contact::none,
                                              rockdem::damping::local_cundall>>);

template <class M>
rockdem::simulation<M> make(const rockdem::specimen_input& in,
                            std::vector<rockdem::boundary::platen> walls = {}, double dt = 1e-8) {
  rockdem::settings cfg;
  cfg.time_step = dt;
  return rockdem::make_simulation<M>(in, std::move(walls), {}, cfg);
}

/// @brief The engine's accelerations at the simulation's positions and velocities, from a bond
/// pass on a copy: M^-1 f (the loads hold every dashpot in full at the current velocity, as the
/// adapter's explicit ones; the semi-implicit block only enters the velocity update).
template <class M>
coor engine_accelerations(const rockdem::simulation<M>& sim) {
  auto c = sim;
  rockdem::compute_loads(c);
  const auto& p = c.st.particles;
  const auto& l = c.work.load;
  coor a(3 * p.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double f[3] = {l.f[i].x(), l.f[i].y(), M::rotational ? l.torque[i] : 0.0};
    a[3 * i] = f[0] * p.inv_mass[i];
    a[3 * i + 1] = f[1] * p.inv_mass[i];
    if constexpr (M::rotational) a[3 * i + 2] = f[2] * p.rot.inv_inertia[i];
  }
  return a;
}

/// @brief The adapter's accelerations at the simulation's state (the second half of dy/dt).
template <class Sys, class M>
coor adapter_accelerations(const Sys& sys, const rockdem::simulation<M>& sim) {
  const coor y = Sys::pack(sim);
  coor dydt(y.size());
  sys(y, dydt, sim.st.time);
  return coor(dydt.begin() + static_cast<std::ptrdiff_t>(y.size() / 2), dydt.end());
}

/// @brief max_i |a_i - b_i| / max_i |b_i| over translations and over rotations separately.
struct gap {
  double translation = 0, rotation = 0;
};
gap relative_gap(const coor& a, const coor& b) {
  double dt = 0, st = 0, dr = 0, sr = 0;
  for (std::size_t i = 0; i < a.size() / 3; ++i) {
    dt = std::max(dt, std::hypot(a[3 * i] - b[3 * i], a[3 * i + 1] - b[3 * i + 1]));
    st = std::max(st, std::hypot(b[3 * i], b[3 * i + 1]));
    dr = std::max(dr, std::abs(a[3 * i + 2] - b[3 * i + 2]));
    sr = std::max(sr, std::abs(b[3 * i + 2]));
  }
  return {st > 0 ? dt / st : dt, sr > 0 ? dr / sr : dr};
}

/// @brief Two bonded disks (radii 0.3 and 0.5 mm, touching) on a line at 35 degrees.
rockdem::specimen_input tilted_pair() {
  rockdem::specimen_input in;
  const double ra = 0.3e-3, rb = 0.5e-3, phi = 35.0 * pi / 180.0;
  const vec2 xa(1e-3, -2e-3), xb = xa + (ra + rb) * vec2(std::cos(phi), std::sin(phi));
  in.x = {xa.x(), xb.x()};
  in.y = {xa.y(), xb.y()};
  in.r = {ra, rb};
  in.bonds = {{0, 1}};
  return in;
}

/// @brief Kick a pair across its bond and spin it: a rotation-dominated motion whose normal
/// strain is of second order in the turn, the amplitude of the turn being about `turn` rad.
template <class M>
void kick_pair(rockdem::simulation<M>& sim, double turn) {
  auto& p = sim.st.particles;
  const vec2 n = (p.x[1] - p.x[0]).normalized();
  const double d = (p.x[1] - p.x[0]).norm(), V = turn * d / 1e-6;  // turn reached in ~1 us
  p.v[1] = V * rockdem::perp(n);
  p.rot.omega[0] = 0.3 * V / d;
  p.rot.omega[1] = -0.2 * V / d;
}

double max_strain(const rockdem::simulation<undamped>& s) {
  double e = 0;
  for (const auto& b : s.st.bonds)
    e = std::max(
        e, std::abs((s.st.particles.x[b.b] - s.st.particles.x[b.a]).norm() - b.s.d0) / b.s.d0);
  return e;
}

/// @brief The undamped 4 x 4 lattice of order.cpp, velocities scaled by `amplitude`.
rockdem::simulation<undamped> lattice(double amplitude, double dt = 1e-8) {
  auto sim = make<undamped>(triangular_lattice(4, 4, 1e-3, 0.1, 1), {}, dt);
  random_velocities(sim, 0.1 * amplitude, 200.0 * amplitude, 3);
  return sim;
}

}  // namespace

TEST_CASE_TEMPLATE("bonded pair at small rotations: the adapter's loads are the engine's to 1e-8",
                   M, undamped, damped_explicit, damped_implicit) {
  // 200 engine steps after a kick that turns the bond by ~5e-5 rad: the total and rate forms
  // differ by the normal strain (~3e-12 here) times the shear force (measured gap 3e-10 to
  // 3e-9 depending on where the damping scheme has taken the pair; it grows as the square of
  // the turn).
  auto sim = make<M>(tilted_pair());
  kick_pair(sim, 5e-5);
  const ig::odeint_system<M> sys(sim);
  const ig::odeint_system<M, ig::conservative_lever> cons(sim);
  rockdem::run(sim, 200);
  const coor ae = engine_accelerations(sim);
  for (const gap g : {relative_gap(adapter_accelerations(sys, sim), ae),
                      relative_gap(adapter_accelerations(cons, sim), ae)}) {
    CHECK(g.translation < 1e-8);
    CHECK(g.rotation < 1e-8);
  }
  // The springs themselves, against the engine's bond state after the bond pass at x(n) (the
  // stored bd.s is that of x(n-1)); and not a trivial comparison: the shear spring is loaded.
  auto probe = sim;
  rockdem::compute_loads(probe);
  const auto& s = probe.st.bonds[0].s;
  const auto f = sys.bond_forces(ig::odeint_system<M>::pack_second_order(sim).first);
  const double fs_scale = sim.law.bond.shear_stiffness(s) * s.d0 * 5e-5,
               m_scale = s.kn * s.diameter * s.diameter / 12 * 5e-5;
  CHECK(std::abs(f[0].fs) > 1e-4 * fs_scale);
  CHECK(std::abs(f[0].fs - s.fs) < 1e-9 * fs_scale);
  CHECK(std::abs(f[0].m - s.m) < 1e-9 * m_scale);
  CHECK(rel(f[0].fn, -s.kn * ((sim.st.particles.x[1] - sim.st.particles.x[0]).norm() - s.d0)) <
        1e-12);
}

TEST_CASE("bonded lattice: adapter and engine differ by a second-order term") {
  // Here bonds stretch as much as they turn: the gap is of the order of the normal strain
  // (file comment of the adapter) and halves with the amplitude.
  gap g[2];
  double strain[2];
  for (int k = 0; k < 2; ++k) {
    auto sim = lattice(1.0 / (1 << k));
    const ig::odeint_system<undamped> sys(sim);
    rockdem::run(sim, 200);
    g[k] = relative_gap(adapter_accelerations(sys, sim), engine_accelerations(sim));
    strain[k] = max_strain(sim);
    CAPTURE(strain[k]);
    CAPTURE(g[k].translation);
    CAPTURE(g[k].rotation);
    CHECK(strain[k] > 1e-7);
    CHECK(g[k].translation < 20.0 * strain[k]);
    CHECK(g[k].rotation < 20.0 * strain[k]);
  }
  CHECK(g[0].translation / g[1].translation == doctest::Approx(2.0).epsilon(0.1));
  CHECK(g[0].rotation / g[1].rotation == doctest::Approx(2.0).epsilon(0.1));
}

TEST_CASE_TEMPLATE("frictionless contacts and platens: the adapter's loads are the engine's", M,
                   grains, grains_implicit) {
  // Three unbonded disks in a row, overlapping by 1 um, the first one pressed 1 um into a
  // platen below, the last one touched by a platen above that moves down; random velocities.
  rockdem::specimen_input in;
  const double r = 0.5e-3;
  in.r = {r, 0.9 * r, r};
  const vec2 e = vec2(0.3, 0.954).normalized();
  const vec2 x0(0.0, r - 1e-6), x1 = x0 + (in.r[0] + in.r[1] - 1e-6) * e,
                                x2 = x1 + (in.r[1] + in.r[2] - 1e-6) * e;
  in.x = {x0.x(), x1.x(), x2.x()};
  in.y = {x0.y(), x1.y(), x2.y()};
  std::vector<rockdem::boundary::platen> walls(2);
  walls[0].point = vec2(0, 0);
  walls[0].normal = vec2(0, 1);
  walls[1].point = vec2(0, in.y[2] + r - 2e-6);
  walls[1].normal = vec2(0, -1);
  walls[1].velocity = vec2(0, -0.1);
  auto sim = make<M>(in, walls);
  random_velocities(sim, 0.05, 0.0, 11);
  const ig::odeint_system<M> sys(sim);
  const gap g = relative_gap(adapter_accelerations(sys, sim), engine_accelerations(sim));
  CHECK(g.translation < 1e-12);
  // Every disk is loaded (both pairs and both platens touch).
  const coor a = engine_accelerations(sim);
  for (std::size_t i = 0; i < 3; ++i) CHECK(std::hypot(a[3 * i], a[3 * i + 1]) > 0);
  // The platen reactions: minus what the disks receive from them.
  const auto q = ig::odeint_system<M>::pack_second_order(sim);
  const auto reaction = sys.wall_reactions(q.first, q.second, sim.st.time);
  CHECK(reaction[0].y() < 0);  // pushed down by the disk above it
  CHECK(reaction[1].y() > 0);
}

TEST_CASE_TEMPLATE("a rigid rotation of a bonded pair by 90 degrees gives no bond force", L,
                   ig::engine_lever, ig::conservative_lever) {
  const hand_beam h(Ep, nup, 0.3e-3, 0.5e-3);
  const double f_unit = h.kn * h.L * 1e-12;  // the force of a strain of 1e-12
  auto sim = make<undamped>(tilted_pair());
  const ig::odeint_system<undamped, L> sys(sim);
  const auto [q0, u0] = ig::odeint_system<undamped, L>::pack_second_order(sim);
  // Turn q about the point c by alpha: positions rotated, both rotations increased by alpha.
  const auto turned = [](coor q, double alpha, vec2 c) {
    const double cs = std::cos(alpha), sn = std::sin(alpha);
    for (std::size_t i = 0; i < q.size() / 3; ++i) {
      const vec2 r = vec2(q[3 * i], q[3 * i + 1]) - c;
      const vec2 x = c + vec2(cs * r.x() - sn * r.y(), sn * r.x() + cs * r.y());
      q[3 * i] = x.x();
      q[3 * i + 1] = x.y();
      q[3 * i + 2] += alpha;
    }
    return q;
  };
  const auto loads = [&](const coor& q) {
    coor a;
    sys.conservative()(q, a);
    for (std::size_t i = 0; i < 2; ++i) {
      a[3 * i] *= sim.st.particles.mass(i);
      a[3 * i + 1] *= sim.st.particles.mass(i);
      a[3 * i + 2] *= 1.0 / sim.st.particles.rot.inv_inertia[i] / h.L;  // torque / L
    }
    return a;
  };
  const double half_pi = std::numbers::pi / 2;
  SUBCASE("stress-free pair") {
    for (double alpha : {half_pi, -half_pi, 0.9 * std::numbers::pi}) {
      CAPTURE(alpha);
      const coor F = loads(turned(q0, alpha, vec2(0.4e-3, 0.7e-3)));
      for (double f : F) CHECK(std::abs(f) < f_unit);
      for (const auto& bf : sys.bond_forces(turned(q0, alpha, vec2(0, 0)))) {
        CHECK(std::abs(bf.fn) < f_unit);
        CHECK(std::abs(bf.fs) < f_unit);
        CHECK(std::abs(bf.m) < f_unit * h.L);
      }
    }
  }
  SUBCASE("pre-stressed pair: its forces turn with it") {
    coor q = q0;
    q[3] += 2e-9;  // stretch and shear b
    q[4] -= 3e-9;
    q[2] += 1e-6;  // and turn the particles differently
    q[5] -= 2e-6;
    const coor F0 = loads(q), F1 = loads(turned(q, half_pi, vec2(-1e-3, 2e-3)));
    double scale = 0;
    for (double f : F0) scale = std::max(scale, std::abs(f));
    CHECK(scale > 1e3 * f_unit);
    for (std::size_t i = 0; i < 2; ++i) {
      // R(90) (fx, fy) = (-fy, fx); torques unchanged.
      CHECK(std::abs(F1[3 * i] + F0[3 * i + 1]) < 1e-9 * scale);
      CHECK(std::abs(F1[3 * i + 1] - F0[3 * i]) < 1e-9 * scale);
      CHECK(std::abs(F1[3 * i + 2] - F0[3 * i + 2]) < 1e-9 * scale);
    }
  }
}

TEST_CASE("energy of the undamped lattice: symplectic steppers conserve it, runge_kutta4 drifts") {
  // The conservative lever makes the adapter's force field the gradient of its energy, so the
  // discrete energy error is the stepper's alone. dt = 0.1 of the stable bound, 50000 steps
  // (about 1500 periods of the slowest mode... and ~1600 of the fastest).
  const double bound = rockdem::stable_time_step(lattice(1.0)).bound;
  const auto history = [&](auto stepper, double dt, std::size_t steps, auto lever,
                           double amplitude) {
    using L = decltype(lever);
    auto sim = lattice(amplitude, dt);
    const ig::odeint_system<undamped, L> sys(sim);
    const double E0 = sys.energy(sys.pack(sim));
    std::vector<double> err;
    for (int c = 0; c < 10; ++c) {
      ig::integrate_odeint(sim, sys, stepper, dt, steps / 10);
      err.push_back((sys.energy(sys.pack(sim), sim.st.time) - E0) / E0);
    }
    return err;
  };
  const auto max_abs = [](const std::vector<double>& e) {
    double m = 0;
    for (double x : e) m = std::max(m, std::abs(x));
    return m;
  };
  const double dt = 0.1 * bound;
  SUBCASE("symplectic_rkn_sb3a_mclachlan: bounded, ~1e-8") {
    const auto e = history(ode::symplectic_rkn_sb3a_mclachlan<coor>{}, dt, 50000,
                           ig::conservative_lever{}, 1.0);
    MESSAGE("mclachlan: max |dE/E| = ", max_abs(e));
    CHECK(max_abs(e) < 1e-6);
  }
  SUBCASE("velocity_verlet: bounded, O(dt^2)") {
    const auto e = history(ode::velocity_verlet<coor>{}, dt, 50000, ig::conservative_lever{}, 1.0);
    MESSAGE("velocity_verlet: max |dE/E| = ", max_abs(e));
    CHECK(max_abs(e) < 5e-3);
    // No drift: the second half is no worse than the first.
    CHECK(max_abs({e.begin() + 5, e.end()}) < 2.0 * max_abs({e.begin(), e.begin() + 5}));
  }
  SUBCASE("runge_kutta4: a monotone loss that scales as dt^5 over a fixed time") {
    const auto e1 = history(ode::runge_kutta4<coor>{}, dt, 50000, ig::conservative_lever{}, 1.0);
    const auto e2 =
        history(ode::runge_kutta4<coor>{}, dt / 2, 100000, ig::conservative_lever{}, 1.0);
    MESSAGE("runge_kutta4: dE/E = ", e1.back(), " at dt, ", e2.back(), " at dt/2");
    for (std::size_t c = 1; c < e1.size(); ++c) CHECK(e1[c] < e1[c - 1]);
    CHECK(e1.back() < 0);
    CHECK(std::abs(e1.back()) < 2e-2);
    // Per step the fastest mode loses (omega dt)^6 / 72 of its energy: dt^5 over a fixed time.
    CHECK(e1.back() / e2.back() == doctest::Approx(32.0).epsilon(0.35));
  }
  SUBCASE("engine lever: the energy error grows with the amplitude (not a gradient field)") {
    const auto big =
        history(ode::symplectic_rkn_sb3a_mclachlan<coor>{}, dt, 50000, ig::engine_lever{}, 1.0);
    const auto small =
        history(ode::symplectic_rkn_sb3a_mclachlan<coor>{}, dt, 50000, ig::engine_lever{}, 0.1);
    const auto cons = history(ode::symplectic_rkn_sb3a_mclachlan<coor>{}, dt, 50000,
                              ig::conservative_lever{}, 1.0);
    MESSAGE("engine lever, mclachlan: max |dE/E| = ", max_abs(big), " (amplitude 1), ",
            max_abs(small), " (amplitude 0.1); conservative lever ", max_abs(cons));
    CHECK(max_abs(big) / max_abs(small) > 5.0);
    CHECK(max_abs(big) > 10.0 * max_abs(cons));
    CHECK(max_abs(big) < 1e-3);  // still small: a third-order term
  }
}

TEST_CASE("integrate_odeint: pack/unpack, time, bond state, re-basing, platens") {
  auto sim = lattice(1.0);
  using S = ig::odeint_system<undamped>;
  SUBCASE("pack and unpack are inverse") {
    auto other = sim;
    for (auto& x : other.st.particles.x) x *= 2.0;
    S::unpack(S::pack(sim), other);
    CHECK(other.st.particles == sim.st.particles);
    S::unpack(S::pack_second_order(sim), other);
    CHECK(other.st.particles == sim.st.particles);
  }
  SUBCASE("time, steps, and the bond state in bd.s") {
    const double t0 = sim.st.time;
    const S sys(sim);
    ig::integrate_odeint(sim, sys, ode::runge_kutta4<coor>{}, sim.dt, 300);
    CHECK(sim.st.time == doctest::Approx(t0 + 300 * sim.dt));
    CHECK(sim.st.step == 300);
    // The engine's energy functions see the adapter's springs.
    const double e_engine = rockdem::kinetic_energy(sim) + rockdem::bond_energy(sim);
    CHECK(rel(e_engine, sys.energy(S::pack(sim), sim.st.time)) < 1e-12);
  }
  SUBCASE("two calls of 150 steps are one call of 300 (the reference is re-based exactly)") {
    auto once = sim, twice = sim;
    ig::integrate_odeint(once, ode::runge_kutta_dopri5<coor>{}, sim.dt, 300);
    ig::integrate_odeint(twice, ode::runge_kutta_dopri5<coor>{}, sim.dt, 150);
    ig::integrate_odeint(twice, ode::runge_kutta_dopri5<coor>{}, sim.dt, 150);
    double moved = 0, apart = 0;
    for (std::size_t i = 0; i < sim.st.particles.size(); ++i) {
      moved = std::max(moved, (once.st.particles.x[i] - sim.st.particles.x[i]).norm());
      apart = std::max(apart, (once.st.particles.x[i] - twice.st.particles.x[i]).norm());
    }
    CHECK(moved > 1e-9);
    CHECK(apart < 1e-9 * moved);
  }
}

TEST_CASE("bonded lattice between platens: the adapter with rk4 and the engine agree") {
  // A 4 x 4 lattice (rows touching the platens), the upper platen moving down at 0.05 m/s,
  // critical damping, 2000 engine steps (~40 periods: quasi-static). The adapter takes the
  // dashpots explicitly, so runge_kutta4 needs a smaller step than the engine's semi-implicit
  // leapfrog (at 1/4 of it it diverges; 1/8 is stable); the platen force must agree within
  // 0.2% (measured 6e-4: the rate and total forms, and the dashpots' time discretisation).
  const auto in = triangular_lattice(4, 4, 1e-3, 0.0, 5, true);
  const double top = *std::max_element(in.y.begin(), in.y.end());
  std::vector<rockdem::boundary::platen> walls(2);
  walls[0].point = vec2(0, -0.5e-3);
  walls[0].normal = vec2(0, 1);
  walls[1].point = vec2(0, top + 0.5e-3);
  walls[1].normal = vec2(0, -1);
  walls[1].velocity = vec2(0, -0.05);
  rockdem::settings cfg;
  auto engine = rockdem::make_simulation<bonded_grains>(in, walls, {}, cfg);
  auto adapter = engine;
  const std::size_t steps = 2000;
  rockdem::run(engine, steps);
  // Explicit dashpots need a smaller step than the engine's semi-implicit ones.
  ig::integrate_odeint(adapter, ode::runge_kutta4<coor>{}, engine.dt / 8, 8 * steps);
  CHECK(adapter.st.time == doctest::Approx(engine.st.time));
  CHECK(adapter.st.walls[1].point.y() == doctest::Approx(engine.st.walls[1].point.y()));
  const double fe = engine.st.walls[1].force.y(), fa = adapter.st.walls[1].force.y();
  MESSAGE("upper platen force: engine ", fe, " N/m, adapter ", fa, " N/m");
  CHECK(fe > 0);  // the compressed specimen pushes the upper platen up
  CHECK(rel(fa, fe) < 2e-3);
  CHECK(rel(adapter.st.walls[0].force.y(), -fa) < 1e-3);  // the lower platen: the same, down
}

TEST_CASE("conservative(): the springs of a damped model, for symplectic steppers and splitting") {
  // The conservative part of a damped model is the undamped model's force field: a symplectic
  // stepper on it reproduces the undamped run exactly (the dashpots are left to a split step).
  auto damped = make<damped_explicit>(triangular_lattice(4, 4, 1e-3, 0.1, 1), {}, 5e-9);
  auto free = make<undamped>(triangular_lattice(4, 4, 1e-3, 0.1, 1), {}, 5e-9);
  random_velocities(damped, 0.1, 200.0, 3);
  random_velocities(free, 0.1, 200.0, 3);
  const ig::odeint_system<damped_explicit> sys(damped);
  auto x = sys.pack_second_order(damped);
  ode::symplectic_rkn_sb3a_mclachlan<coor> stepper;
  for (int k = 0; k < 100; ++k) stepper.do_step(sys.conservative(), x, 0.0, 5e-9);
  ig::integrate_odeint(free, ode::symplectic_rkn_sb3a_mclachlan<coor>{}, 5e-9, 100);
  const auto y = ig::odeint_system<undamped>::pack_second_order(free);
  CHECK(x.first == y.first);
  CHECK(x.second == y.second);
}

TEST_CASE("symplectic steppers refuse moving platens (dp/dt = f(q) has no time)") {
  using M = rockdem::model<timoshenko_beam, rockdem::contact::hertz_line<frictionless>,
                           rockdem::damping::none>;
  std::vector<rockdem::boundary::platen> walls(1);
  walls[0].point = vec2(0, -0.6e-3);
  walls[0].velocity = vec2(0, 0.01);
  auto sim = make<M>(triangular_lattice(4, 4, 1e-3, 0.0, 5, true), walls);
  CHECK_THROWS_AS(ig::integrate_odeint(sim, ode::symplectic_rkn_sb3a_mclachlan<coor>{}, sim.dt, 1),
                  std::logic_error);
  CHECK_NOTHROW(ig::integrate_odeint(sim, ode::velocity_verlet<coor>{}, sim.dt, 10));
}
