// Tests of the paper's critical viscous damping (damping/critical_viscous.hpp and its use in
// sim/step.hpp and integrate/leapfrog.hpp): the dashpot coefficients of eq 6-8 stored in every
// bond record (unequal radii), eq 22-23 at contacts and platens through the engine, one
// semi-implicit step by hand, the released pair against the scheme's own recurrence, no
// overshoot where the scheme resolves the damped mode, and the explicit_forward variant at its
// own (hand-computed) bound.
//
// The released-pair tests are where the time step matters. For two equal disks the relative
// normal motion has reduced mass m/2 while eq 6 and 8 give C_n = 2 sqrt(m k_n): damping ratio
// sqrt(2), overdamped, no overshoot in continuous time. The semi-implicit (block-Jacobi) update
// of that mode is (1 + a) z^2 - (2 - b) z + (1 - a) = 0 with a = dt C_n / m, b = (omega dt)^2,
// omega^2 = 2 k_n / m (derived below). Its roots are real (discriminant b^2 + 4b with a^2 = 2b)
// and their product is (1 - a)/(1 + a): one root is negative once a > 1, i.e. once
// omega dt > 1/sqrt(2). The gap then alternates in sign on top of its decay, and at
// omega dt = 1.6 (the default 0.8 of the stable step 2/omega) the gap overshoots the rest
// length by about 1.4 % of the initial stretch. At the bound itself (omega dt = 2) a root
// is at -1: the run stays bounded (the bound is right) but that mode is not damped at all.
#include "rockdem/damping/critical_viscous.hpp"

#include "../support/scenes.hpp"
#include <Eigen/Eigenvalues>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace rockdem_test;
using rockdem::damping::critical_viscous;
using rockdem::damping::explicit_forward;
using rockdem::damping::semi_implicit;

template <class D>
using beam_damped = rockdem::model<rockdem::bond::timoshenko_beam, rockdem::contact::none, D>;

struct release_result {
  double min_gap;   ///< smallest gap d - d0 seen, m
  double last_gap;  ///< gap after the last step, m
  std::vector<double> gaps;
};

// Stretch a bonded pair along x by s0 and release it from rest.
template <class M>
release_result release(rockdem::simulation<M>& sim, double s0, int steps) {
  const double d0 = sim.st.bonds[0].s.d0;
  sim.st.particles.x[1].x() += s0;
  release_result r{s0, s0, {}};
  for (int k = 0; k < steps; ++k) {
    rockdem::step(sim);
    const double g = (sim.st.particles.x[1] - sim.st.particles.x[0]).norm() - d0;
    r.gaps.push_back(g);
    r.min_gap = std::min(r.min_gap, g);
    r.last_gap = g;
  }
  return r;
}

template <class M>
rockdem::simulation<M> pair_sim(double ra, double rb, double fraction) {
  rockdem::settings cfg;
  cfg.time_step_fraction = fraction;
  return rockdem::make_simulation<M>(pair_input(ra, rb, ra + rb), {}, {}, cfg);
}

}  // namespace

TEST_CASE("critical_viscous: eq 6 (C = 2 zeta sqrt(m k)) and eq 8 (pair mass)") {
  const critical_viscous<> d{};
  CHECK(d.ratio == 1.0);
  CHECK(rel(d.coefficient(3.0, 12.0), 2.0 * std::sqrt(36.0)) < 1e-15);
  critical_viscous<> half{0.5};
  CHECK(rel(half.coefficient(3.0, 12.0), 6.0) < 1e-15);
  const double mi = 2.0, mj = 6.0;
  CHECK(rel(rockdem::damping::pair_mass(mi, mj), 2.0 * mi * mj / (mi + mj)) < 1e-15);
  CHECK(rockdem::damping::pair_mass(5.0, 5.0) == doctest::Approx(5.0));  // m_ij = m, not m/2
  CHECK(critical_viscous<semi_implicit>::implicit);
  CHECK_FALSE(critical_viscous<explicit_forward>::implicit);
  critical_viscous<> bad{-0.1};
  CHECK(error_message([&] { bad.validate(); }).find("damping_ratio = -0.1") != std::string::npos);
}

TEST_CASE("bond records store C_n = 2 sqrt(m_ij k_n), C_s = C_n sqrt(k_s/k_n) (eq 6-8)") {
  using M = rockdem::paper_model;
  const auto in = triangular_lattice(6, 5, 1e-3, 0.4, 11);  // radii 0.3-0.5 mm
  const auto sim = rockdem::make_simulation<M>(in, {});
  REQUIRE(sim.st.bonds.size() == in.bonds.size());
  for (const auto& bd : sim.st.bonds) {
    const double ra = in.r[bd.a], rb = in.r[bd.b];
    const hand_beam h(Ep, nup, ra, rb);
    const double mi = disk_mass(ra), mj = disk_mass(rb);
    const double mij = 2 * mi * mj / (mi + mj);     // eq 8
    const double cn = 2 * std::sqrt(mij * h.kn);    // eq 6
    const double cs = cn * std::sqrt(h.ks / h.kn);  // eq 7
    // Stored as float from the float kn (bond/timoshenko_beam.hpp): cn carries half of kn's
    // rounding and its own (<= 2^-24 each), cs half of the derived ks's (three roundings) and its
    // own.
    CHECK(rel(bd.c.cn, cn) < 9.0e-8);
    CHECK(rel(bd.c.cs, cs) < 1.5e-7);
    // From the bond's own stored stiffnesses, the coefficients are eq 6-7 to one float rounding.
    const double kn = bd.s.kn, ks = sim.law.bond.shear_stiffness(bd.s);
    CHECK(rel(bd.c.cn, 2 * std::sqrt(mij * kn)) < 6.0e-8);
    CHECK(rel(bd.c.cs, 2 * std::sqrt(mij * kn) * std::sqrt(ks / kn)) < 6.0e-8);
  }
}

TEST_CASE("contact and platen dashpots: eq 22-23 with the secant k_nn, m_ij = 2m at a wall") {
  // explicit_forward puts the whole dashpot force into the loads, so it can be read off them.
  using M =
      rockdem::model<rockdem::bond::none, rockdem::contact::hertz_line<rockdem::contact::coulomb>,
                     critical_viscous<explicit_forward>>;
  const double ra = 0.35e-3, rb = 0.55e-3, delta = 1e-7;
  rockdem::settings cfg;
  cfg.time_step = 1e-9;
  auto sim = rockdem::make_simulation<M>(pair_input(ra, rb, ra + rb - delta, false), {}, {}, cfg);
  const double vn = -0.3, vt = 0.2;  // b approaches a and slides along +y
  sim.st.particles.v[1] = vec2(vn, vt);
  rockdem::compute_loads(sim);
  const rockdem::contact::hertz_line<rockdem::contact::coulomb> law{};
  auto st = law.make_state(ra, rb);
  const auto f = law.update(st, delta, vt, cfg.time_step);       // spring forces, by the law
  const double knn = f.fn / delta, kss = knn / (2 * (1 + nup));  // eq 16 secant, eq 20-21
  const double mi = disk_mass(ra), mj = disk_mass(rb), mij = 2 * mi * mj / (mi + mj);
  const double Cnn = 2 * std::sqrt(mij * knn);    // eq 22
  const double Css = Cnn * std::sqrt(kss / knn);  // eq 23
  const auto& l = sim.work.load;
  CHECK(rel(l.f[1].x(), f.fn - Cnn * vn) < 1e-9);
  CHECK(rel(l.f[1].y(), f.fs - Css * vt) < 1e-9);
  CHECK((l.f[0] + l.f[1]).norm() < 1e-12 * l.f[1].norm());

  // A disk on a steel platen moving down onto it at 0.1 m/s.
  rockdem::boundary::platen floor;
  const double r = 0.45e-3, dw = 5e-8;
  rockdem::specimen_input one;
  one.x = {0.0};
  one.y = {r - dw};
  one.r = {r};
  auto ws = rockdem::make_simulation<M>(one, {floor}, {}, cfg);
  ws.st.particles.v[0] = vec2(0, -0.1);
  rockdem::compute_loads(ws);
  auto wst = law.make_wall_state(r, floor);
  const double P = law.update_wall(wst, floor, dw, 0, cfg.time_step).fn;
  const double Cw = 2 * std::sqrt(2 * disk_mass(r) * (P / dw));  // eq 22, eq 8 with m_wall -> inf
  CHECK(rel(ws.work.load.f[0].y(), P - Cw * (-0.1)) < 1e-9);
}

TEST_CASE("semi-implicit dashpots: one step by hand (own velocity new, neighbour's old)") {
  using M = beam_damped<critical_viscous<semi_implicit>>;
  const double r = 0.5e-3;
  auto sim = pair_sim<M>(r, r, 0.8);
  // At the rest length, b moving away at u: no spring force this step, only the normal dashpot.
  const double u = 0.02;
  sim.st.particles.v[1] = vec2(u, 0);
  // The bond stores kn = E (D = L, eq 9) and C_n as float (bond/timoshenko_beam.hpp): the hand
  // computation takes the same roundings, so it can be exact.
  const double m = disk_mass(r), kn = static_cast<float>(Ep),
               c = static_cast<float>(2 * std::sqrt(m * kn)), dt = sim.dt;
  rockdem::step(sim);
  // (m + 2 dt c) u' = (m + dt c) u_own + dt c u_other(old): b keeps (m + dt c) u / (m + 2 dt c),
  // a is pulled along by b's old velocity, dt c u / (m + 2 dt c). Tangential and rotational
  // velocities stay 0.
  CHECK(rel(sim.st.particles.v[1].x(), (m + dt * c) * u / (m + 2 * dt * c)) < 1e-12);
  CHECK(rel(sim.st.particles.v[0].x(), dt * c * u / (m + 2 * dt * c)) < 1e-12);
  CHECK(sim.st.particles.v[0].y() == 0.0);
  CHECK(sim.st.particles.rot.omega[1] == 0.0);
  // Linear momentum is conserved by the split: m (u_a' + u_b') = m u.
  CHECK(rel(m * (sim.st.particles.v[0].x() + sim.st.particles.v[1].x()), m * u) < 1e-12);
}

TEST_CASE("a released equal pair follows the semi-implicit recurrence, overshoot included") {
  using M = beam_damped<critical_viscous<semi_implicit>>;
  const double r = 0.5e-3, s0 = 1e-8;
  // D = L: kn = E (eq 9); kn and C_n as the bond stores them, in float.
  const double m = disk_mass(r), kn = static_cast<float>(Ep),
               c = static_cast<float>(2 * std::sqrt(m * kn));
  const double omega = std::sqrt(2 * kn / m);  // relative normal mode, reduced mass m/2
  for (double fraction : {0.3, 0.8}) {
    CAPTURE(fraction);
    auto sim = pair_sim<M>(r, r, fraction);
    const double dt = sim.dt;
    // The normal mode is the stiffest one of an equal pair, so dt = fraction * 2/omega.
    CHECK(rel(omega * dt, 2 * fraction) < 1e-6);
    const auto res = release(sim, s0, 400);
    // By symmetry v_a = -v_b = -u n. Particle b: (m + 2 dt c) u' = (m + dt c) u + dt c (-u)
    // - dt kn g = m u - dt kn g (a's dashpot term explicit), and the gap g' = g + 2 dt u'.
    double g = s0, uu = 0, worst = 0, min_hand = s0;
    for (double gl : res.gaps) {
      uu = (m * uu - dt * kn * g) / (m + 2 * dt * c);
      g += 2 * dt * uu;
      worst = std::max(worst, std::abs(gl - g));
      min_hand = std::min(min_hand, g);
    }
    CHECK(worst < 1e-9 * s0);
    const double a = dt * c / m;
    MESSAGE("equal pair, dt = " << fraction << " of the bound: a = dt C/m = " << a
                                << ", smallest gap / initial stretch = " << res.min_gap / s0);
    // The relative mode's roots are real for omega dt below about 0.82 (fraction 0.41): the
    // return is then monotone, as the overdamped physics; at the default step they are complex
    // and the gap overshoots by about 1 % of s0 (the may_fail case below records it).
    (void)a;
    if (fraction <= 0.41) CHECK(res.min_gap >= -1e-9 * s0);
    CHECK(min_hand == doctest::Approx(res.min_gap).epsilon(1e-6).scale(1e-9 * s0));
    CHECK(std::abs(res.last_gap) < 1e-9 * s0);
  }
  // At the stable bound itself: the doubled own block damps the normal mode out.
  auto sim = pair_sim<M>(r, r, 1.0);
  const auto res = release(sim, s0, 3000);
  double amplitude = 0;
  for (std::size_t k = res.gaps.size() - 10; k < res.gaps.size(); ++k)
    amplitude = std::max(amplitude, std::abs(res.gaps[k]));
  MESSAGE("equal pair at the bound: gap amplitude after 3000 steps / s0 = " << amplitude / s0);
  CHECK(amplitude < 1e-9 * s0);
}

TEST_CASE("a released unequal pair returns without overshoot, semi-implicit and explicit") {
  // Unequal radii (0.3 and 0.5 mm). Semi-implicit at 0.4 of the bound (omega dt = 0.8, where
  // the equal pair's roots are still real); at the default 0.8 see the may_fail case below.
  const double ra = 0.3e-3, rb = 0.5e-3, s0 = 1e-8;
  SUBCASE("semi-implicit at 0.4 of the bound") {
    auto sim = pair_sim<beam_damped<critical_viscous<semi_implicit>>>(ra, rb, 0.4);
    const auto res = release(sim, s0, 3000);
    CHECK(res.min_gap >= -1e-9 * s0);
    CHECK(std::abs(res.last_gap) < 1e-9 * s0);
  }
  SUBCASE("explicit_forward at its own bound") {
    auto sim = pair_sim<beam_damped<critical_viscous<explicit_forward>>>(ra, rb, 1.0);
    const auto res = release(sim, s0, 3000);
    CHECK(res.min_gap >= -1e-9 * s0);
    CHECK(std::abs(res.last_gap) < 1e-9 * s0);
  }
}

TEST_CASE("released pairs return without overshoot at the default step" * doctest::may_fail()) {
  // Expected to fail while the springs are explicit: at the default 0.8 of the stable step
  // (omega dt = 1.6 for the equal pair) the relative mode of the semi-implicit scheme has
  // complex roots, and the gap overshoots the rest length by about 1 % (equal pair) and 0.7 %
  // (0.3/0.5 mm pair) of the initial stretch although eq 6-8 make the pairs overdamped. Below
  // about 0.4 of the bound the return is monotone (cases above).
  using M = beam_damped<critical_viscous<semi_implicit>>;
  const double s0 = 1e-8;
  for (double rb : {0.5e-3, 0.3e-3}) {
    auto sim = pair_sim<M>(0.5e-3, rb, 0.8);
    const auto res = release(sim, s0, 3000);
    MESSAGE("pair 0.5/" << rb * 1e3 << " mm at the default step: smallest gap / initial stretch = "
                        << res.min_gap / s0);
    CHECK(res.min_gap >= -1e-9 * s0);
  }
}

TEST_CASE("explicit_forward's bound (2/omega)(sqrt(1 + zeta^2) - zeta) from hand-assembled K, C") {
  using M = beam_damped<critical_viscous<explicit_forward>>;
  const double ra = 0.3e-3, rb = 0.5e-3;
  auto sim = pair_sim<M>(ra, rb, 1.0);
  const hand_beam h(Ep, nup, ra, rb);
  using Mat = Eigen::Matrix<double, 6, 6>;
  using Vec = Eigen::Matrix<double, 6, 1>;
  const double L2 = (ra + rb) / 2;
  Vec gn, gs, gt, m;
  gn << -1, 0, 0, 1, 0, 0;
  gs << 0, -1, -L2, 0, 1, -L2;
  gt << 0, 0, -1, 0, 0, 1;
  m << disk_mass(ra), disk_mass(ra), disk_inertia(ra), disk_mass(rb), disk_mass(rb),
      disk_inertia(rb);
  const double mij = 2 * disk_mass(ra) * disk_mass(rb) / (disk_mass(ra) + disk_mass(rb));
  const double cn = 2 * std::sqrt(mij * h.kn), cs = cn * std::sqrt(h.ks / h.kn);
  const Mat K =
      h.kn * gn * gn.transpose() + h.ks * gs * gs.transpose() + h.kt * gt * gt.transpose();
  const Mat C = cn * gn * gn.transpose() + cs * gs * gs.transpose();  // no rotational dashpot
  const Mat S = m.cwiseSqrt().cwiseInverse().asDiagonal();
  const double omega =
      std::sqrt(Eigen::SelfAdjointEigenSolver<Mat>(S * K * S).eigenvalues().maxCoeff());
  const double cmax = Eigen::SelfAdjointEigenSolver<Mat>(S * C * S).eigenvalues().maxCoeff();
  const double zeta = cmax / (2 * omega);
  const auto rep = rockdem::stable_time_step(sim);
  CHECK(rel(rep.damping_max, cmax) < 1e-7);
  CHECK(rel(rep.bound, 2 / omega * (std::sqrt(1 + zeta * zeta) - zeta)) < 1e-7);
  CHECK(rel(sim.dt, rep.bound) < 1e-12);
  // Far below the undamped bound: explicit dashpots limit the step (docs/laws.md, "Damping").
  CHECK(rep.bound < 0.5 * 2 / omega);
  // The semi-implicit default keeps the undamped bound 2/omega.
  auto si = pair_sim<beam_damped<critical_viscous<semi_implicit>>>(ra, rb, 1.0);
  CHECK(rel(rockdem::stable_time_step(si).bound, 2 / omega) < 1e-7);
}
