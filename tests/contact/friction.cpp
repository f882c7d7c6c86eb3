// Tests of the tangential contact behaviour (contact/friction.hpp): Coulomb's cap of eq 24 on an
// incremental tangential spring, elastic unloading after slip, the frictionless tag that stores
// nothing, the Hertz law's k_ss = s k_nn (eq 20-21) driving the spring, and a sliding disk pair
// in the engine whose tangential force and torques follow eq 24 and the contact lever arms.
#include "rockdem/contact/friction.hpp"

#include "rockdem/contact/hertz_line.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <type_traits>

namespace {
using namespace rockdem_test;
using rockdem::contact::coulomb;
using rockdem::contact::frictionless;
}  // namespace

TEST_CASE("coulomb: an incremental spring below the cap, capped at mu fn (eq 24)") {
  coulomb::state s;
  const double ks = 2e10, fn = 1e3, mu = 0.5, dt = 1e-8, vs = 0.1;  // cap 500 N/m
  // Each step adds -ks vs dt = -20 N/m: 24 steps stay below the cap.
  for (int k = 1; k <= 24; ++k) {
    const double fs = coulomb::slide(s, ks, vs, dt, fn, mu);
    CHECK(fs == doctest::Approx(-20.0 * k).epsilon(1e-12));
  }
  // The 25th reaches -500 = -mu fn and further slip stays there.
  for (int k = 25; k <= 40; ++k) {
    const double fs = coulomb::slide(s, ks, vs, dt, fn, mu);
    CHECK(fs == doctest::Approx(-mu * fn).epsilon(1e-12));
    CHECK(std::abs(fs) <= mu * fn);
  }
  // Reversal: elastic unloading from the cap, 20 N/m a step.
  CHECK(coulomb::slide(s, ks, -vs, dt, fn, mu) == doctest::Approx(-480.0).epsilon(1e-12));
  CHECK(coulomb::slide(s, ks, -vs, dt, fn, mu) == doctest::Approx(-460.0).epsilon(1e-12));
  // A smaller normal force lowers the cap at once.
  CHECK(coulomb::slide(s, ks, 0.0, dt, 100.0, mu) == doctest::Approx(-50.0).epsilon(1e-12));
  // Zero friction, or no normal force: no tangential force.
  CHECK(coulomb::slide(s, ks, vs, dt, fn, 0.0) == 0.0);
  CHECK(coulomb::slide(s, ks, vs, dt, 0.0, mu) == 0.0);
  coulomb::reset(s);
  CHECK(s.fs == 0.0);
}

TEST_CASE("frictionless: no force and no state") {
  frictionless::state s;
  CHECK(frictionless::slide(s, 1e10, 1.0, 1.0, 1e3, 0.5) == 0.0);
  static_assert(std::is_empty_v<frictionless::state>);
  static_assert(!frictionless::tangential && coulomb::tangential);
}

TEST_CASE("hertz_line<coulomb>: the tangential spring is k_ss = s k_nn, capped by mu fn") {
  const rockdem::contact::hertz_line<coulomb> law{};  // mu = 0.5 (Table 2)
  CHECK(law.friction == 0.5);
  auto st = law.make_state(0.4e-3, 0.5e-3);
  const double delta = 2e-7, dt = 1e-8, vs = 0.02;
  const double s_ratio = 1.0 / (2.0 * (1.0 + nup));
  const auto f1 = law.update(st, delta, vs, dt);
  CHECK(rel(f1.fs, -s_ratio * (f1.fn / delta) * vs * dt) < 1e-12);
  const auto f2 = law.update(st, delta, vs, dt);
  CHECK(rel(f2.fs, 2 * f1.fs) < 1e-12);
  for (int k = 0; k < 100000 && std::abs(st.tangential.fs) < 0.5 * f1.fn; ++k)
    law.update(st, delta, vs, dt);
  const auto f3 = law.update(st, delta, vs, dt);
  CHECK(rel(std::abs(f3.fs), 0.5 * f3.fn) < 1e-12);
  CHECK(f3.fs < 0);
  // On a platen the platen's own friction (Table 2: 0.3) applies.
  rockdem::boundary::platen w;
  w.friction = 0.3;
  auto ws = law.make_wall_state(0.5e-3, w);
  rockdem::contact::force fw{};
  for (int k = 0; k < 100000; ++k) fw = law.update_wall(ws, w, delta, vs, dt);
  CHECK(rel(std::abs(fw.fs), 0.3 * fw.fn) < 1e-12);
}

TEST_CASE("friction in the engine: a sliding pair gets f_s = -mu f_n and torques -l f_s") {
  using M = rockdem::model<rockdem::bond::none, rockdem::contact::hertz_line<coulomb>,
                           rockdem::damping::none>;
  static_assert(M::rotational);
  const double ra = 0.5e-3, rb = 0.3e-3, delta = 1e-7;
  auto in = pair_input(ra, rb, ra + rb - delta, false);
  rockdem::settings cfg;
  cfg.time_step = 1e-8;
  auto sim = rockdem::make_simulation<M>(in, {}, {}, cfg);
  // b slides along +t = +y past a (both radii keep their overlap to first order); after enough
  // slip the spring saturates at the Coulomb cap.
  const std::vector<vec2> v = {vec2(0, 0), vec2(0, 0.5)};
  const std::vector<double> w = {0.0, 0.0};
  drive(sim, 2000, v, w);
  const auto& p = sim.st.particles;
  const vec2 dx = p.x[1] - p.x[0];
  const double d = dx.norm();
  const vec2 n = dx / d, t = rockdem::perp(n);
  const double dl = ra + rb - d;
  const auto& load = sim.work.load;
  const double fn = load.f[1].dot(n), fs = load.f[1].dot(t);
  CHECK(fn > 0);
  CHECK(rel(fs, -0.5 * fn) < 1e-9);  // opposes the slip of b along +t
  CHECK((load.f[0] + load.f[1]).norm() < 1e-12 * fn);
  // Torques: the contact point on the overlap's midline, la = ra - delta/2, lb = rb - delta/2.
  CHECK(rel(load.torque[0], -(ra - 0.5 * dl) * fs) < 1e-9);
  CHECK(rel(load.torque[1], -(rb - 0.5 * dl) * fs) < 1e-9);
}
