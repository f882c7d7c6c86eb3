// Two bonded disks with analytic answers (sim/step.hpp's bond pass, bond/timoshenko_beam.hpp):
// pure stretch, pure shear with its torques, relative and common rotation (eq 1-3, with eq 2's sum
// of rotations), objectivity of a pre-stressed pair turned rigidly by 90 degrees, independence of
// the particle order within a bond, breakage in the very step the strength is reached (tensile and
// shear cracks, eq 13-15), and the stable time step against a hand-assembled eigenproblem.
//
// Prescribed motions use rockdem_test::drive (tests/support/scenes.hpp): velocities are set, the
// particles moved by dt v, and the loads evaluated, so the rate-form springs see exactly the
// prescribed displacement. Breakage runs use step() itself with very heavy particles (density
// 1e20 kg/m^3), whose velocities the bond forces cannot change: a constant-velocity pull.
#include "../support/scenes.hpp"
#include <Eigen/Eigenvalues>
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace {

using namespace rockdem_test;
using rockdem::bond::break_criterion;
using rockdem::bond::crack_mode;
using beam_only =
    rockdem::model<rockdem::bond::timoshenko_beam, rockdem::contact::none, rockdem::damping::none>;

// Two bonded disks: a at `xa`, b at xa + d0 * (cos phi, sin phi).
rockdem::specimen_input tilted_pair(double ra, double rb, double d0, double phi,
                                    vec2 xa = vec2(1e-3, -2e-3)) {
  rockdem::specimen_input in;
  const vec2 xb = xa + d0 * vec2(std::cos(phi), std::sin(phi));
  in.x = {xa.x(), xb.x()};
  in.y = {xa.y(), xb.y()};
  in.r = {ra, rb};
  in.bonds = {{0, 1}};
  return in;
}

template <class M>
rockdem::simulation<M> make(const rockdem::specimen_input& in, double dt = 1e-8,
                            double density = rho) {
  rockdem::settings cfg;
  cfg.time_step = dt;
  cfg.density = density;
  return rockdem::make_simulation<M>(in, {}, {}, cfg);
}

struct frame {
  vec2 n, t;
  double d;
};
template <class M>
frame frame_of(const rockdem::simulation<M>& sim, index_t a = 0, index_t b = 1) {
  const vec2 dx = sim.st.particles.x[b] - sim.st.particles.x[a];
  const double d = dx.norm();
  return {dx / d, rockdem::perp(dx / d), d};
}

constexpr double ra = 0.3e-3, rb = 0.5e-3;  // unequal radii throughout

}  // namespace

TEST_CASE("pure stretch and compression: fn = -kn (d - d0) along n, no shear, no torque") {
  const hand_beam h = as_stored(hand_beam(Ep, nup, ra, rb));  // float kn, D (scenes.hpp)
  for (double u : {2e-9, -3e-9}) {                            // stretch, then compression
    CAPTURE(u);
    auto sim = make<beam_only>(tilted_pair(ra, rb, ra + rb, 0.7));
    const frame f0 = frame_of(sim);
    sim.st.particles.x[1] += u * f0.n;  // prescribed displacement of b along the bond
    rockdem::compute_loads(sim);
    const double fn = -h.kn * u;  // positive in compression
    const auto& l = sim.work.load;
    CHECK((l.f[1] - fn * f0.n).norm() < 1e-9 * std::abs(fn));
    CHECK((l.f[0] + fn * f0.n).norm() < 1e-9 * std::abs(fn));
    CHECK(std::abs(l.torque[0]) < 1e-12 * std::abs(fn) * ra);
    CHECK(std::abs(l.torque[1]) < 1e-12 * std::abs(fn) * ra);
    CHECK(sim.st.bonds[0].s.fs == 0.0);
    CHECK(sim.st.bonds[0].s.m == 0.0);
    CHECK(rel(rockdem::bond_energy(sim), fn * fn / (2 * h.kn)) < 1e-6);
  }
}

TEST_CASE("pure shear: fs = -ks us, torque -(d/2) fs on both particles") {
  const hand_beam h = as_stored(hand_beam(Ep, nup, ra, rb));  // float kn, D (scenes.hpp)
  auto sim = make<beam_only>(tilted_pair(ra, rb, ra + rb, -0.4));
  const frame f0 = frame_of(sim);
  // b moves along t by us = N u dt = 1e-8 m; the pair turns by us/d ~ 1e-5 rad, which changes
  // the slip by a relative (us/d)^2/6 ~ 3e-11 only.
  const double u = 0.001;
  const int N = 1000;
  const double us = N * u * sim.dt;
  drive(sim, N, {vec2::Zero(), u * f0.t}, {0.0, 0.0});
  const double fs = -h.ks * us;
  CHECK(rel(sim.st.bonds[0].s.fs, fs) < 1e-9);
  CHECK(sim.st.bonds[0].s.m == 0.0);
  const frame f = frame_of(sim);
  const auto& l = sim.work.load;
  CHECK(rel(l.f[1].dot(f.t), fs) < 1e-9);
  CHECK(rel(l.f[0].dot(f.t), -fs) < 1e-9);
  CHECK(rel(l.torque[0], -(f.d / 2) * fs) < 1e-9);
  CHECK(rel(l.torque[1], -(f.d / 2) * fs) < 1e-9);
  // Total torque about a: (x_b - x_a) x f_b + torque_a + torque_b = d fs - d fs = 0.
  const double total = rockdem::cross(f.d * f.n, l.f[1]) + l.torque[0] + l.torque[1];
  CHECK(std::abs(total) < 1e-9 * std::abs(fs) * f.d);
}

TEST_CASE("rotations: the moment is -ktheta dtheta; eq 2 adds both rotations to the shear") {
  const hand_beam h = as_stored(hand_beam(Ep, nup, ra, rb));  // float kn, D (scenes.hpp)
  const int N = 500;
  const double wdot = 2.0;  // rad/s
  SUBCASE("opposite rotations: moment only") {
    auto sim = make<beam_only>(tilted_pair(ra, rb, ra + rb, 1.1));
    drive(sim, N, {vec2::Zero(), vec2::Zero()}, {-wdot, wdot});
    const double dtheta = 2 * wdot * N * sim.dt;  // theta_b - theta_a
    const double m = -h.kt * dtheta;
    CHECK(rel(sim.st.bonds[0].s.m, m) < 1e-12);
    CHECK(sim.st.bonds[0].s.fs == 0.0);
    CHECK(rel(sim.work.load.torque[1], m) < 1e-12);
    CHECK(rel(sim.work.load.torque[0], -m) < 1e-12);
    CHECK(sim.work.load.f[0].norm() == 0.0);
  }
  SUBCASE("equal rotations: shear -ks (-(L/2)(dtheta_a + dtheta_b)) = ks d dtheta, no moment") {
    auto sim = make<beam_only>(tilted_pair(ra, rb, ra + rb, 1.1));
    drive(sim, N, {vec2::Zero(), vec2::Zero()}, {wdot, wdot});
    const double dtheta = wdot * N * sim.dt;
    const double fs = h.ks * (ra + rb) * dtheta;
    CHECK(rel(sim.st.bonds[0].s.fs, fs) < 1e-12);
    CHECK(sim.st.bonds[0].s.m == 0.0);
    CHECK(rel(sim.work.load.torque[0], -(ra + rb) / 2 * fs) < 1e-12);
  }
  SUBCASE("one particle turns: both a moment and a shear force") {
    auto sim = make<beam_only>(tilted_pair(ra, rb, ra + rb, 1.1));
    drive(sim, N, {vec2::Zero(), vec2::Zero()}, {0.0, wdot});
    const double dtheta = wdot * N * sim.dt;
    CHECK(rel(sim.st.bonds[0].s.m, -h.kt * dtheta) < 1e-12);
    CHECK(rel(sim.st.bonds[0].s.fs, h.ks * (ra + rb) / 2 * dtheta) < 1e-12);
  }
}

TEST_CASE("objectivity: a pre-stressed pair turned rigidly by 90 degrees keeps fn, fs, m") {
  const hand_beam h = as_stored(hand_beam(Ep, nup, ra, rb));  // float kn, D (scenes.hpp)
  // Bonded with a gap (d0 = 1.02 L), so that a lever of L/2 instead of d/2 would show.
  auto sim = make<beam_only>(tilted_pair(ra, rb, 1.02 * (ra + rb), 0.3));
  const frame f0 = frame_of(sim);
  // Pre-stress: stretch (positions), then shear and a relative rotation (rates).
  sim.st.particles.x[1] += 4e-9 * f0.n;
  drive(sim, 200, {vec2::Zero(), 0.04 * f0.t}, {-1.0, 2.0});
  const double fs0 = sim.st.bonds[0].s.fs, m0 = sim.st.bonds[0].s.m;
  const frame f1 = frame_of(sim);
  const double fn0 = sim.work.load.f[1].dot(f1.n);
  const vec2 fb0 = sim.work.load.f[1];
  const double tqa0 = sim.work.load.torque[0], tqb0 = sim.work.load.torque[1];
  CHECK(fs0 != 0.0);
  CHECK(m0 != 0.0);
  CHECK(fn0 < 0.0);  // tension

  // Rigid rotation about the pair's centre by 90 degrees in N steps: positions prescribed
  // exactly, velocities the chord of each step, both particles turning at the same rate.
  auto& p = sim.st.particles;
  const vec2 c = 0.5 * (p.x[0] + p.x[1]);
  const vec2 ra0 = p.x[0] - c, rb0 = p.x[1] - c;
  const int N = 100000;
  const double step = (pi / 2) / N;
  const double dt = sim.dt;
  for (int k = 1; k <= N; ++k) {
    const Eigen::Rotation2Dd R(k * step);
    const vec2 xa = c + R * ra0, xb = c + R * rb0;
    p.v[0] = (xa - p.x[0]) / dt;
    p.v[1] = (xb - p.x[1]) / dt;
    p.x[0] = xa;
    p.x[1] = xb;
    for (int i = 0; i < 2; ++i) {
      p.rot.omega[i] = step / dt;
      p.rot.theta[i] += step;
    }
    rockdem::compute_loads(sim);
  }
  // The rate form integrates the chord of each step against the arc: the shear rate is
  // (v_b - v_a).t - (d/2)(w_a + w_b) = d (sin(step) - step)/dt, so fs grows by
  // ks d N (step - sin(step)) ~ ks d N step^3/6 ~ 2e-3 N/m in all, below 1e-6 of fs0. A lever of
  // L/2 instead of d/2, or a shear force kept in fixed axes, would be off by orders of magnitude.
  const frame f2 = frame_of(sim);
  const double drift = h.ks * f1.d * N * (step - std::sin(step));
  MESSAGE("objectivity: fs0 = " << fs0 << " N/m, fs after 90 degrees - fs0 = "
                                << sim.st.bonds[0].s.fs - fs0 << " N/m (rate-form truncation "
                                << drift << " N/m)");
  CHECK(rel(sim.st.bonds[0].s.fs, fs0) < 1e-6);
  CHECK(std::abs(sim.st.bonds[0].s.fs - fs0 - drift) < 0.05 * drift);
  CHECK(sim.st.bonds[0].s.m == m0);  // no relative rotation: not a single increment
  CHECK(rel(sim.work.load.f[1].dot(f2.n), fn0) < 1e-6);
  // The forces turn with the pair; the torques (scalars in 2D) do not change.
  const vec2 fb_expected = Eigen::Rotation2Dd(pi / 2) * fb0;
  CHECK((sim.work.load.f[1] - fb_expected).norm() < 1e-6 * fb0.norm());
  CHECK(rel(sim.work.load.torque[0], tqa0) < 1e-6);
  CHECK(rel(sim.work.load.torque[1], tqb0) < 1e-6);
}

TEST_CASE("particle order within a bond does not matter: swapped indices, mirrored physics") {
  // The same two physical disks stored as (0, 1) and as (1, 0): every motion gives each physical
  // disk the same loads; the bond's shear force is the same scalar (n and t both flip) and its
  // moment flips sign (theta_b - theta_a does).
  const vec2 xA(0.2e-3, 0.1e-3), xB = xA + (ra + rb) * vec2(std::cos(2.0), std::sin(2.0));
  auto make_order = [&](bool swapped) {
    rockdem::specimen_input in;
    const vec2 x0 = swapped ? xB : xA, x1 = swapped ? xA : xB;
    in.x = {x0.x(), x1.x()};
    in.y = {x0.y(), x1.y()};
    in.r = swapped ? std::vector<double>{rb, ra} : std::vector<double>{ra, rb};
    in.bonds = {{0, 1}};
    return make<beam_only>(in);
  };
  auto s1 = make_order(false), s2 = make_order(true);
  // Physical disk A is index 0 in s1 and index 1 in s2.
  const vec2 vA(0.01, -0.02), vB(-0.015, 0.004);
  const double wA = 3.0, wB = -7.0;
  drive(s1, 300, {vA, vB}, {wA, wB});
  drive(s2, 300, {vB, vA}, {wB, wA});
  const double fscale = s1.work.load.f[0].norm();
  CHECK(fscale > 0);
  for (int i = 0; i < 2; ++i) {
    const int j = 1 - i;
    CHECK((s1.work.load.f[i] - s2.work.load.f[j]).norm() <= 1e-12 * fscale);
    CHECK(std::abs(s1.work.load.torque[i] - s2.work.load.torque[j]) <= 1e-12 * fscale * (ra + rb));
  }
  CHECK(rel(s2.st.bonds[0].s.fs, s1.st.bonds[0].s.fs) < 1e-12);
  CHECK(rel(s2.st.bonds[0].s.m, -s1.st.bonds[0].s.m) < 1e-12);

  // And free dynamics from there (undamped, step()): the trajectories are mirror images.
  s1.config.check_time_step = false;
  s2.config.check_time_step = false;
  const double dt = 0.5 * rockdem::stable_time_step(s1).bound;
  s1.dt = s2.dt = dt;
  rockdem::run(s1, 2000);
  rockdem::run(s2, 2000);
  const auto &p1 = s1.st.particles, &p2 = s2.st.particles;
  for (int i = 0; i < 2; ++i) {
    const int j = 1 - i;
    CHECK((p1.x[i] - p2.x[j]).norm() <= 1e-12 * (ra + rb));
    CHECK((p1.v[i] - p2.v[j]).norm() <= 1e-9 * (p1.v[0].norm() + p1.v[1].norm()));
    CHECK(std::abs(p1.rot.omega[i] - p2.rot.omega[j]) <=
          1e-9 * (std::abs(p1.rot.omega[0]) + std::abs(p1.rot.omega[1])));
  }
}

TEST_CASE("a bond breaks in the first step where kn (d - d0)/D >= sigma_c: a tensile crack") {
  const hand_beam h = as_stored(hand_beam(Ep, nup, ra, rb));  // float kn, D (scenes.hpp)
  // Heavy disks pulled apart at a constant 2 v = 0.1 m/s: 5e-9 m a step against a breaking
  // stretch of sigma_c D / kn = sigma_c L / E = 3.3e-7 m, so about 66 steps.
  auto sim = make<beam_only>(tilted_pair(ra, rb, ra + rb, 0.9), 5e-8, 1e20);
  const frame f0 = frame_of(sim);
  const double v = 0.05;
  sim.st.particles.v[0] = -v * f0.n;
  sim.st.particles.v[1] = v * f0.n;
  const double d0 = f0.d;
  std::uint64_t expected = 0;
  double d_break = 0;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const frame f = frame_of(sim);  // the positions this step's bond pass sees
    const bool reached = h.kn * (f.d - d0) / h.D >= sigma_c;
    if (reached) {
      expected = k;
      d_break = f.d;
    }
    REQUIRE(sim.st.step == k);
    rockdem::step(sim);
    if (reached) break;
    REQUIRE(sim.st.bonds.size() == 1);  // intact while below the strength
    REQUIRE(sim.st.log.cracks.empty());
  }
  REQUIRE(expected > 10);
  // Broken in that very step, removed at once: it carried no load in the breaking step.
  CHECK(sim.st.bonds.empty());
  CHECK(sim.st.broken == 1);
  CHECK(sim.work.load.f[0].norm() == 0.0);
  REQUIRE(sim.st.log.cracks.size() == 1);
  const auto& c = sim.st.log.cracks[0];
  CHECK(c.step == expected);
  CHECK(rel(c.time, expected * sim.dt) < 1e-12);
  CHECK(c.criterion == break_criterion::tension);
  CHECK(c.mode == crack_mode::tensile);
  CHECK(sim.st.log.tensile == 1);
  CHECK(sim.st.log.shear == 0);
  const double fn = -h.kn * (d_break - d0);
  CHECK(rel(c.sigma, fn / h.D) < 1e-9);
  CHECK(-c.sigma >= sigma_c);
  CHECK(std::abs(c.tau) < 1e-9 * sigma_c);
  CHECK(rel(c.energy, fn * fn / (2 * h.kn)) < 1e-8);  // eq 15, no shear force
  CHECK(rel(sim.st.log.energy, c.energy) < 1e-15);
  CHECK((c.a == 0 && c.b == 1));
}

TEST_CASE("a shear-driven break is a shear crack, in the step tau reaches tau_c") {
  const hand_beam h = as_stored(hand_beam(Ep, nup, ra, rb));  // float kn, D (scenes.hpp)
  for (double approach : {0.0, 4e-4}) {  // pure shear (slight tension), then under compression
    CAPTURE(approach);
    auto sim = make<beam_only>(tilted_pair(ra, rb, ra + rb, -1.3), 5e-8, 1e20);
    const frame f0 = frame_of(sim);
    const double d0 = f0.d;
    // b slides along t: breaking slip tau_c D / ks ~ 5e-6 m at 2e-9 m a step.
    const vec2 vb = 0.04 * f0.t - approach * f0.n;
    sim.st.particles.v[1] = vb;
    // Step 0 first: what its bond pass makes of the given velocities is the engine's start-up
    // convention (the bonds form at x(0)); from step 1 on every increment is checked by hand.
    rockdem::step(sim);
    REQUIRE(sim.st.bonds.size() == 1);
    double fs_prev = sim.st.bonds[0].s.fs;
    bool broke = false;
    for (int k = 1; k < 20000 && !broke; ++k) {
      const frame f = frame_of(sim);
      const auto& p = sim.st.particles;
      // This step's shear increment by hand (eq 2 rate form, no rotation of the heavy disks).
      const double vs = (p.v[1] - p.v[0]).dot(f.t) - f.d / 2 * (p.rot.omega[0] + p.rot.omega[1]);
      const double fs_now = fs_prev - h.ks * vs * sim.dt;
      const double fn_now = -h.kn * (f.d - d0);
      rockdem::step(sim);
      if (!sim.st.log.cracks.empty()) {
        broke = true;
        const auto& c = sim.st.log.cracks[0];
        CHECK(c.step == static_cast<std::uint64_t>(k));
        CHECK(std::abs(fs_now) / h.D >= tau_c);
        CHECK(std::abs(fs_prev) / h.D < tau_c);
        CHECK(rel(c.tau, fs_now / h.D) < 1e-9);
        CHECK(rel(c.sigma, fn_now / h.D) < 1e-6);
        CHECK(c.criterion == break_criterion::shear);
        CHECK(c.mode == crack_mode::shear);
        if (approach > 0)
          CHECK(c.sigma > 0);  // compression: criterion 3
        else
          CHECK(std::abs(c.tau / c.sigma) > 1);  // tension with |tau/sigma| > 1: criterion 2
        CHECK(rel(c.energy, fn_now * fn_now / (2 * h.kn) + fs_now * fs_now / (2 * h.ks)) < 1e-8);
        CHECK(sim.st.log.shear == 1);
      } else {
        REQUIRE(sim.st.bonds.size() == 1);
        REQUIRE(rel(sim.st.bonds[0].s.fs, fs_now) < 1e-9);
        fs_prev = sim.st.bonds[0].s.fs;
      }
    }
    CHECK(broke);
  }
}

TEST_CASE("stable_time_step of a bonded pair: 2/omega_max of the hand-assembled K and M") {
  const hand_beam h = as_stored(hand_beam(Ep, nup, ra, rb));  // float kn, D (scenes.hpp)
  // Along x: dofs (x_a, y_a, theta_a, x_b, y_b, theta_b). Eq 1: the normal spring acts on
  // x_b - x_a; eq 2: the shear spring on y_b - y_a - (L/2)(theta_a + theta_b); eq 3: the
  // rotational spring on theta_b - theta_a.
  auto sim = make<beam_only>(tilted_pair(ra, rb, ra + rb, 0.0));
  using Mat = Eigen::Matrix<double, 6, 6>;
  using Vec = Eigen::Matrix<double, 6, 1>;
  const double L2 = (ra + rb) / 2;
  Vec gn, gs, gt;
  gn << -1, 0, 0, 1, 0, 0;
  gs << 0, -1, -L2, 0, 1, -L2;
  gt << 0, 0, -1, 0, 0, 1;
  const Mat K =
      h.kn * gn * gn.transpose() + h.ks * gs * gs.transpose() + h.kt * gt * gt.transpose();
  Vec m;
  m << disk_mass(ra), disk_mass(ra), disk_inertia(ra), disk_mass(rb), disk_mass(rb),
      disk_inertia(rb);
  const Mat Minv_half = m.cwiseSqrt().cwiseInverse().asDiagonal();
  const Mat A = Minv_half * K * Minv_half;
  const double omega_max =
      std::sqrt(Eigen::SelfAdjointEigenSolver<Mat>(A).eigenvalues().maxCoeff());
  const auto rep = rockdem::stable_time_step(sim);
  CHECK(rel(rep.omega_max, omega_max) < 1e-7);  // the power iteration's residual is added
  CHECK(rel(rep.bound, 2.0 / omega_max) < 1e-7);
  CHECK(rep.omega_gershgorin >= omega_max * (1 - 1e-12));
  // The default step is 0.8 of it.
  const auto dflt = rockdem::make_simulation<beam_only>(tilted_pair(ra, rb, ra + rb, 0.0), {});
  CHECK(rel(dflt.dt, 0.8 * 2.0 / omega_max) < 1e-7);
}
