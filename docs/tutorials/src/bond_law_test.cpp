// The test of docs/tutorials/bond-law.md: the linear bond of linear_bond.hpp against the
// analytic two-particle case, first on the law alone, then in the engine.

#include <rockdem/contact/none.hpp>
#include <rockdem/damping/none.hpp>
#include <rockdem/sim/build.hpp>
#include <rockdem/sim/model.hpp>

#include "linear_bond.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

using tutorial::linear_bond;

// [law test]
TEST_CASE("linear_bond: pulled apart by d, the force is kn d; it breaks at the strength") {
  linear_bond law;
  const double r = 1e-3, d0 = 2 * r;  // two disks of 1 mm, touching
  linear_bond::state_type s = law.make_state(r, r, d0);
  CHECK(s.width == doctest::Approx(2 * r));  // eq 5: D = 4 r r / (r + r)
  // Tensile strength as a stretch: sigma_c D / kn.
  const double stretch = law.tensile_strength * s.width / law.kn;
  for (const double d : {0.25 * stretch, 0.5 * stretch, 0.99 * stretch}) {
    const rockdem::bond::kinematics k{rockdem::vec2(1, 0), d0 + d, 0, 0, 0};
    const rockdem::bond::force f = law.update(s, k, 1e-8);
    CHECK(f.fn == doctest::Approx(-law.kn * d));  // tension: fn < 0
    CHECK_FALSE(law.check_failure(s, f).has_value());
  }
  const rockdem::bond::kinematics k{rockdem::vec2(1, 0), d0 + 1.01 * stretch, 0, 0, 0};
  const rockdem::bond::force f = law.update(s, k, 1e-8);
  const auto c = law.check_failure(s, f);
  REQUIRE(c.has_value());
  CHECK(c->mode == rockdem::bond::crack_mode::tensile);
  CHECK(c->criterion == rockdem::bond::break_criterion::tension);
  CHECK(c->sigma == doctest::Approx(-1.01 * law.tensile_strength));
  CHECK(c->energy == doctest::Approx(f.fn * f.fn / (2 * law.kn)));  // eq 15
}

TEST_CASE("linear_bond: sheared at speed v for a time t, the shear force is -ks v t") {
  linear_bond law;
  const double r = 1e-3;
  linear_bond::state_type s = law.make_state(r, r, 2 * r);
  const double v = 1.0, dt = 1e-8;  // m/s, s
  const rockdem::bond::kinematics k{rockdem::vec2(1, 0), 2 * r, 0, v, 0};
  int steps = 0;
  rockdem::bond::force f;
  do {
    f = law.update(s, k, dt);
    ++steps;
  } while (!law.check_failure(s, f).has_value() && steps < 100000);
  CHECK(f.fs == doctest::Approx(-law.ks * v * dt * steps));
  // It breaks at the first step where |fs| reaches tau_c D.
  const double at = law.shear_strength * s.width / (law.ks * v * dt);
  CHECK(steps == static_cast<int>(std::ceil(at)));
  CHECK(law.check_failure(s, f)->mode == rockdem::bond::crack_mode::shear);
}
// [law test]

// [engine test]
// In the engine: two free disks bonded, given a relative speed v0 apart. Without contacts and
// damping their distance oscillates about d0 with amplitude v0 / omega, omega = sqrt(kn / mu),
// mu = m / 2 the reduced mass of two disks of mass m: the bond holds below the stretch of its
// tensile strength and breaks, as one tensile crack, above it.
TEST_CASE("linear_bond in a simulation: two disks fly apart and break as predicted") {
  using M = rockdem::model<linear_bond, rockdem::contact::none, rockdem::damping::none>;
  const double r = 1e-3, density = 2742;
  const double mass = density * std::numbers::pi * r * r;  // per unit thickness, kg/m
  rockdem::laws<M> law;
  const double omega = std::sqrt(law.bond.kn / (0.5 * mass));
  const double stretch = law.bond.tensile_strength * 2 * r / law.bond.kn;  // sigma_c D / kn
  const double period = 2 * std::numbers::pi / omega;
  for (const double share : {0.9, 1.1}) {
    CAPTURE(share);
    rockdem::specimen_input in{{0.0, 2 * r}, {0.0, 0.0}, {r, r}, {{0, 1}}};
    rockdem::settings cfg;
    cfg.density = density;
    cfg.time_step = period / 200;  // the stable bound is period / pi: 200 steps resolve it
    auto sim = rockdem::make_simulation<M>(in, {}, law, cfg);
    const double v0 = share * stretch * omega;  // amplitude = share * stretch
    sim.st.particles.v[0] = rockdem::vec2(-0.5 * v0, 0);
    sim.st.particles.v[1] = rockdem::vec2(0.5 * v0, 0);
    const auto steps = static_cast<std::uint64_t>(std::ceil(period / sim.dt));
    double widest = 0;
    for (std::uint64_t n = 0; n < steps && sim.st.log.cracks.empty(); ++n) {
      rockdem::step(sim);
      widest = std::max(widest, sim.st.particles.x[1].x() - sim.st.particles.x[0].x() - 2 * r);
    }
    if (share < 1) {
      CHECK(sim.st.log.cracks.empty());
      CHECK(widest == doctest::Approx(share * stretch).epsilon(0.02));
    } else {
      REQUIRE(sim.st.log.cracks.size() == 1);
      CHECK(sim.st.log.tensile == 1);
      CHECK(sim.st.bonds.empty());
      // It broke on the way out, a quarter period or less after the start.
      CHECK(sim.st.log.cracks[0].time <= 0.25 * period * 1.02);
    }
  }
}
// [engine test]
