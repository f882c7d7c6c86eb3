// Tests of the softening bond (bond/linear_softening.hpp) against its load path worked out by
// hand: along a monotonic stretch the normal force rises with kn to sigma_c D and falls linearly
// to zero at rho_u times the stretch at the strength, where the bond breaks with the onset's
// crack; unloading and reloading run along the secant; compression keeps the intact stiffness;
// the work to break is rho_u times the springs' energy at the strength, and the stored energy's
// derivative is the force; shear softens the same way. Through the engine, two disks pulled apart
// break at the step computed by hand, and softening_ratio = 0 breaks at the step, with the crack,
// of the paper's bond. The ratio is refused outside [0, 1000] by name.
#include "rockdem/bond/linear_softening.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <optional>
#include <string>

namespace {

using namespace rockdem_test;
using rockdem::bond::break_criterion;
using rockdem::bond::crack_mode;
using rockdem::bond::kinematics;
using rockdem::bond::timoshenko_beam;
using softening = rockdem::bond::linear_softening<timoshenko_beam>;

constexpr double ra = 0.4e-3, rb = 0.5e-3, d0 = ra + rb;

/// The hand law: the normal force at stretch lambda times the stretch at the strength, along a
/// monotonic path, over sigma_c D.
double monotonic_share(double lambda, double ru) {
  return lambda <= 1 ? lambda : (ru - lambda) / (ru - 1);
}

}  // namespace

TEST_CASE("linear_softening: a stretch along the hand load path, secant unloading, the break") {
  softening law;
  law.softening_ratio = 2.0;  // rho_u = 3
  const double ru = 3.0;
  auto s = law.make_state(ra, rb, d0);
  CHECK(sizeof s == 56);  // the paper bond's 32 bytes, kappa and the onset's three floats
  static_assert(rockdem::bond::BondLaw<softening>);
  static_assert(!rockdem::bond::TotalFormBondLaw<softening>);
  const double kn = s.inner.kn, D = s.inner.diameter;
  const double u1 = sigma_c * D / kn;  // stretch at the strength
  const auto at = [&](double lambda) {
    return kinematics{vec2(1, 0), d0 + lambda * u1, 0.0, 0.0, 0.0};
  };
  const double dt = 1e-8;
  // Loading to 1.5 u1 in steps of 0.01 u1 (the onset lands on a step: 1.00 u1).
  double lambda = 0;
  for (int i = 1; i <= 150; ++i) {
    lambda = 0.01 * i;
    const auto f = law.update(s, at(lambda), dt);
    CAPTURE(lambda);
    CHECK(std::abs(-f.fn / (sigma_c * D) - monotonic_share(lambda, ru)) < 1e-6);
    CHECK_FALSE(law.check_failure(s, f).has_value());
  }
  CHECK(std::abs(s.kappa - 1.5) < 1e-6);
  // Unloading to 0.5 u1, then into compression: the secant share at kappa = 1.5 in tension,
  // (3 - 1.5) / (2 x 1.5) = 0.5; the intact stiffness in compression.
  for (double l : {1.2, 0.8, 0.5, 0.1}) {
    const auto f = law.update(s, at(l), dt);
    CAPTURE(l);
    CHECK(std::abs(-f.fn / (kn * l * u1) - 0.5) < 1e-6);
  }
  const auto fc = law.update(s, at(-0.3), dt);
  CHECK(std::abs(fc.fn / (kn * 0.3 * u1) - 1.0) < 1e-9);
  // The stored energy: its derivative is the transmitted force, on both sides of d0.
  for (double l : {0.6, -0.4}) {
    const double h = 1e-4 * u1, d = d0 + l * u1;
    const double dE = (law.strain_energy(s, d + h) - law.strain_energy(s, d - h)) / (2 * h);
    const double fn = l > 0 ? -0.5 * kn * l * u1 : -kn * l * u1;
    CAPTURE(l);
    CHECK(std::abs(-dE / fn - 1.0) < 1e-6);
  }
  // Reloading: along the secant to 1.5 u1, then down the softening branch again; the break at
  // the first step at or past rho_u u1 = 3 u1, with the onset's stresses and energy.
  std::optional<rockdem::bond::crack> c;
  for (int i = 1; i <= 3010 && !c; ++i) {
    lambda = 0.001 * i;
    const auto f = law.update(s, at(lambda), dt);
    CAPTURE(lambda);
    if (lambda <= 1.5)
      CHECK(std::abs(-f.fn / (kn * lambda * u1) - 0.5) < 1e-6);
    else if (lambda < ru - 1e-9)
      CHECK(std::abs(-f.fn / (sigma_c * D) - monotonic_share(lambda, ru)) < 1e-6);
    c = law.check_failure(s, f);
  }
  REQUIRE(c.has_value());
  CHECK(std::abs(lambda - ru) < 1.1e-3);  // the step at rho_u, or the next where rounding
  CHECK(c->criterion == break_criterion::tension);
  CHECK(c->mode == crack_mode::tensile);
  // The onset's step is the first at or past the strength: 1.00 u1, or 1.01 u1 where rounding
  // puts 1.00 u1 a hair below it; its stresses, and eq 15 on them.
  CHECK(-c->sigma >= sigma_c * (1 - 1e-6));
  CHECK(-c->sigma <= 1.01 * sigma_c * (1 + 1e-6));
  CHECK(std::abs(c->energy / (0.5 * (c->sigma * D) * (c->sigma * D) / kn) - 1.0) < 1e-6);
  const double e_strength = 0.5 * sigma_c * D * u1;  // eq 15 at the strength
  // A fresh bond stretched monotonically to its break: the work (trapezoid rule) is the
  // triangle's, rho_u x the energy at the strength.
  auto fresh = law.make_state(ra, rb, d0);
  double W = 0, last_f = 0;
  std::optional<rockdem::bond::crack> broke;
  for (int i = 1; i <= 4000 && !broke; ++i) {
    const auto f = law.update(fresh, at(0.001 * i), dt);
    W += 0.5 * (-f.fn + last_f) * 0.001 * u1;
    last_f = -f.fn;
    broke = law.check_failure(fresh, f);
  }
  REQUIRE(broke.has_value());
  CHECK(std::abs(W / (ru * e_strength) - 1.0) < 1e-3);
}

TEST_CASE("linear_softening: shear softens on its own strength, the crack is a shear crack") {
  softening law;
  law.softening_ratio = 1.0;  // rho_u = 2
  auto s = law.make_state(ra, rb, d0);
  const double D = s.inner.diameter, ks = law.shear_stiffness(s);
  const double dt = 1e-8;
  // A shear rate that adds tau_c D / 100 a step: the onset at step 100, the break at step 200.
  const double vs = -(tau_c * D / 100) / (ks * dt);
  std::optional<rockdem::bond::crack> c;
  int n = 0;
  while (!c && n < 1000) {
    ++n;
    const auto f = law.update(s, kinematics{vec2(1, 0), d0, 0.0, vs, 0.0}, dt);
    const double x = n / 100.0;  // the shear displacement over that at the strength
    CAPTURE(n);
    CHECK(std::abs(f.fn) < 1e-9);
    if (n != 100 && n < 200)  // off the corners, where rounding picks the side
      CHECK(std::abs(f.fs / (tau_c * D) - monotonic_share(x, 2.0)) < 1e-5);
    c = law.check_failure(s, f);
  }
  REQUIRE(c.has_value());
  CHECK(std::abs(n - 200) <= 1);
  CHECK(c->criterion == break_criterion::shear);
  CHECK(c->mode == crack_mode::shear);
  CHECK(std::abs(c->tau / tau_c - 1.0) < 2e-2);  // the onset's step: within 1/100 of tau_c D
}

TEST_CASE("linear_softening, two disks pulled apart: the break at the step computed by hand") {
  using M = rockdem::model<softening, rockdem::contact::none, rockdem::damping::none>;
  rockdem::laws<M> l;
  l.bond.softening_ratio = 0.5;  // rho_u = 1.5
  rockdem::settings cfg;
  cfg.time_step = 1e-8;
  auto sim = rockdem::make_simulation<M>(pair_input(ra, rb, d0), {}, l, cfg);
  REQUIRE(sim.st.bonds.size() == 1);
  const double kn = sim.st.bonds[0].s.inner.kn, D = sim.st.bonds[0].s.inner.diameter;
  // b moves away along +x at u: stretch n u dt; the strength at 20.5 steps, the break at the
  // first step past 1.5 x 20.5 = 30.75: step 31. The force on b at step 25, in the softening
  // branch: sigma_c D (1.5 - 25 / 20.5) / 0.5 against the pull.
  const double u = sigma_c * D / (kn * 20.5 * sim.dt);
  int n = 0;
  while (sim.st.bonds.size() == 1 && n < 100) {
    drive_step(sim, {vec2::Zero(), vec2(u, 0)}, {0.0, 0.0});
    ++n;
    if (n == 25)
      CHECK(std::abs(sim.work.load.f[1].x() / (-sigma_c * D * (1.5 - 25 / 20.5) / 0.5) - 1) < 1e-6);
  }
  CHECK(n == 31);
  REQUIRE(sim.st.log.cracks.size() == 1);
  CHECK(sim.st.log.cracks[0].criterion == break_criterion::tension);
  CHECK(sim.st.log.cracks[0].step == 31);
}

TEST_CASE("linear_softening at ratio 0: the paper's bond's break step and crack") {
  const auto pull = [](auto law) {
    using M = rockdem::model<decltype(law), rockdem::contact::none, rockdem::damping::none>;
    rockdem::laws<M> l;
    l.bond = law;
    rockdem::settings cfg;
    cfg.time_step = 1e-8;
    auto sim = rockdem::make_simulation<M>(pair_input(ra, rb, d0), {}, l, cfg);
    // A pull and a turn of b, so that the crack has a shear stress too.
    int n = 0;
    while (sim.st.bonds.size() == 1 && n < 10000) {
      drive_step(sim, {vec2::Zero(), vec2(0.01, 0.004)}, {0.0, 3.0});
      ++n;
    }
    REQUIRE(sim.st.log.cracks.size() == 1);
    return sim.st.log.cracks[0];
  };
  softening brittle;
  brittle.softening_ratio = 0;
  const auto a = pull(timoshenko_beam{});
  const auto b = pull(brittle);
  CHECK(a.step > 10);
  CHECK(a.step == b.step);
  CHECK(a.criterion == b.criterion);
  CHECK(a.mode == b.mode);
  CHECK(std::abs(b.sigma / a.sigma - 1) < 1e-7);  // stored as float
  CHECK(std::abs(b.tau / a.tau - 1) < 1e-7);
  CHECK(std::abs(b.energy / a.energy - 1) < 1e-7);
  CHECK(a.position == b.position);
}

TEST_CASE("linear_softening: the ratio is refused outside [0, 1000] by name") {
  softening law;
  for (double r : {-0.1, 1000.5, std::nan("")}) {
    law.softening_ratio = r;
    std::string what;
    try {
      law.validate();
    } catch (const rockdem::parameter_error& e) {
      what = e.what();
    }
    CAPTURE(r);
    CHECK(what.find("bond_softening_ratio") != std::string::npos);
    CHECK(what.find("[0, 1000]") != std::string::npos);
  }
  law.softening_ratio = 0;
  CHECK_NOTHROW(law.validate());
  law.softening_ratio = 1000;
  CHECK_NOTHROW(law.validate());
  law.law.shear_strength = 0;  // the inner law's own checks still run
  CHECK_THROWS_AS(law.validate(), rockdem::parameter_error);
}
