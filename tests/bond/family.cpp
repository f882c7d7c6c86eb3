// The same two-particle checks on every shipped bond law (bond::timoshenko_beam,
// bond::parallel_bond, the paper's bond with its strengths scattered,
// bond::weibull_strength<timoshenko_beam>, softening, bond::linear_softening<timoshenko_beam>,
// and delayed, bond::delayed_breakage<timoshenko_beam>), each through the engine's bond pass and
// the law's own stiffnesses:
//
// - a pure stretch gives fn = -kn (d - d0) along the bond (kn the law's normal_stiffness), no
//   shear force and no torque;
// - the springs are objective: a stretched pair turned rigidly by 90 degrees keeps |force|, and
//   the force stays along the bond;
// - the stored strain_energy equals the work done on the pair in a slow kinematic stretch, and in
//   a slow turn of one disk (shear and rotational springs), within 1%.
#include <rockdem/bond/delayed_breakage.hpp>
#include <rockdem/bond/linear_softening.hpp>
#include <rockdem/bond/parallel_bond.hpp>
#include <rockdem/bond/timoshenko_beam.hpp>
#include <rockdem/bond/weibull_strength.hpp>

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace {

using namespace rockdem_test;

template <class Bond>
using pair_model = rockdem::model<Bond, rockdem::contact::none, rockdem::damping::none>;

constexpr double ra = 0.5e-3, rb = 0.4e-3, L = ra + rb;

template <class Bond>
void make_unbreakable(Bond& b) {
  b.tensile_strength = 1e30;
  b.shear_strength = 1e30;
}
template <class Law>
void make_unbreakable(rockdem::bond::weibull_strength<Law>& b) {
  make_unbreakable(b.law);
}
template <class Law>
void make_unbreakable(rockdem::bond::linear_softening<Law>& b) {
  make_unbreakable(b.law);
}
template <class Law>
void make_unbreakable(rockdem::bond::delayed_breakage<Law>& b) {
  make_unbreakable(b.law);
}

/// Two bonded disks on the x axis, touching, with an unbreakable bond.
template <class Bond>
rockdem::simulation<pair_model<Bond>> bonded_pair() {
  rockdem::laws<pair_model<Bond>> law;
  make_unbreakable(law.bond);
  return rockdem::make_simulation<pair_model<Bond>>(pair_input(ra, rb, L), {}, law);
}

}  // namespace

TEST_CASE_TEMPLATE("bond law family: a pure stretch gives -kn (d - d0) along the bond", Bond,
                   rockdem::bond::timoshenko_beam, rockdem::bond::parallel_bond,
                   rockdem::bond::weibull_strength<rockdem::bond::timoshenko_beam>,
                   rockdem::bond::linear_softening<rockdem::bond::timoshenko_beam>,
                   rockdem::bond::delayed_breakage<rockdem::bond::timoshenko_beam>) {
  auto sim = bonded_pair<Bond>();
  drive(sim, 200, {vec2(0, 0), vec2(0.02, 0)}, {0.0, 0.0});
  const auto& p = sim.st.particles;
  const auto& bd = sim.st.bonds[0];
  const double d = (p.x[1] - p.x[0]).norm();
  REQUIRE(d - L > 1e-9);
  const double fn = -sim.law.bond.normal_stiffness(bd.s) * (d - L);
  const auto& f = sim.work.load;
  CHECK(f.f[1].x() == doctest::Approx(fn).epsilon(1e-9));
  CHECK(f.f[0].x() == doctest::Approx(-fn).epsilon(1e-9));
  CHECK(std::abs(f.f[1].y()) < 1e-12 * std::abs(fn));
  CHECK(std::abs(f.torque[0]) + std::abs(f.torque[1]) < 1e-12 * std::abs(fn) * L);
}

TEST_CASE_TEMPLATE("bond law family: a rigid turn of a stretched pair leaves |force| unchanged",
                   Bond, rockdem::bond::timoshenko_beam, rockdem::bond::parallel_bond,
                   rockdem::bond::weibull_strength<rockdem::bond::timoshenko_beam>,
                   rockdem::bond::linear_softening<rockdem::bond::timoshenko_beam>,
                   rockdem::bond::delayed_breakage<rockdem::bond::timoshenko_beam>) {
  auto sim = bonded_pair<Bond>();
  drive(sim, 200, {vec2(0, 0), vec2(0.02, 0)}, {0.0, 0.0});
  auto& p = sim.st.particles;
  const double f0 = sim.work.load.f[1].norm();
  REQUIRE(f0 > 0);
  // Turn the pair about its midpoint by 90 degrees in 1000 steps: positions set on the circle,
  // velocities and spins those of the rigid rotation.
  const vec2 c = 0.5 * (p.x[0] + p.x[1]);
  const vec2 a0 = p.x[0] - c, b0 = p.x[1] - c;
  const double th0a = p.rot.theta[0], th0b = p.rot.theta[1];
  const int steps = 1000;
  const double W = 0.5 * pi / (steps * sim.dt);
  double worst = 0, off_axis = 0;
  for (int k = 1; k <= steps; ++k) {
    const double angle = W * sim.dt * k;
    const auto turned = [&](const vec2& r) {
      return vec2(std::cos(angle) * r + std::sin(angle) * rockdem::perp(r));
    };
    p.x[0] = c + turned(a0);
    p.x[1] = c + turned(b0);
    for (int i = 0; i < 2; ++i) {
      p.v[i] = W * rockdem::perp(p.x[i] - c);
      p.rot.omega[i] = W;
    }
    p.rot.theta[0] = th0a + angle;
    p.rot.theta[1] = th0b + angle;
    sim.st.time += sim.dt;
    ++sim.st.step;
    rockdem::compute_loads(sim);
    const vec2 f = sim.work.load.f[1];
    const vec2 n = (p.x[1] - p.x[0]).normalized();
    worst = std::max(worst, rel(f.norm(), f0));
    off_axis = std::max(off_axis, std::abs(rockdem::cross(n, f)) / f0);
  }
  MESSAGE("rigid turn by 90 degrees: |f| within " << worst << ", off the bond axis " << off_axis);
  CHECK(worst < 1e-9);
  CHECK(off_axis < 1e-9);
  // The pair now lies along y.
  CHECK(std::abs((p.x[1] - p.x[0]).normalized().y() - 1.0) < 1e-12);
}

TEST_CASE_TEMPLATE("bond law family: the strain energy is the work of a slow stretch and turn",
                   Bond, rockdem::bond::timoshenko_beam, rockdem::bond::parallel_bond,
                   rockdem::bond::weibull_strength<rockdem::bond::timoshenko_beam>,
                   rockdem::bond::linear_softening<rockdem::bond::timoshenko_beam>,
                   rockdem::bond::delayed_breakage<rockdem::bond::timoshenko_beam>) {
  SUBCASE("stretch: the normal spring") {
    auto sim = bonded_pair<Bond>();
    const double V = 1e-3;  // m/s: 2000 steps stretch the bond by about 1e-4 of its length
    double work = 0, before = 0;
    for (int k = 0; k < 2000; ++k) {
      const double x_before = sim.st.particles.x[1].x();
      drive_step(sim, {vec2(0, 0), vec2(V, 0)}, {0.0, 0.0});
      const double now = -sim.work.load.f[1].x();  // what holds b against its spring
      work += 0.5 * (before + now) * (sim.st.particles.x[1].x() - x_before);
      before = now;
    }
    const double U = rockdem::bond_energy(sim);
    MESSAGE("stretch: work " << work << " J/m, strain energy " << U);
    REQUIRE(U > 0);
    CHECK(rel(work, U) < 1e-2);
  }
  SUBCASE("turn of one disk: the shear and rotational springs") {
    auto sim = bonded_pair<Bond>();
    const double w = 2.0;  // rad/s
    double work = 0, before = 0;
    for (int k = 0; k < 2000; ++k) {
      drive_step(sim, {vec2(0, 0), vec2(0, 0)}, {0.0, w});
      const double now = -sim.work.load.torque[1];  // what turns b against its springs
      work += 0.5 * (before + now) * w * sim.dt;
      before = now;
    }
    const double U = rockdem::bond_energy(sim);
    MESSAGE("turn: work " << work << " J/m, strain energy " << U);
    REQUIRE(U > 0);
    CHECK(rel(work, U) < 1e-2);
  }
}
