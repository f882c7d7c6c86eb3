// Tests of the delayed breakage (bond/delayed_breakage.hpp) against step counts worked out by
// hand: a bond held over its strength carries its whole load and breaks at the first step at
// which its time over the strength reaches the delay, with the crack the paper's bond gives at
// that step; a bond unloaded below its strength before then stays intact and keeps the time it
// has spent over it; delay 0 breaks at the step, with the crack, of the paper's bond; the delay
// is refused outside [0, 1] s by name.
#include "rockdem/bond/delayed_breakage.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace {

using namespace rockdem_test;
using rockdem::bond::kinematics;
using rockdem::bond::timoshenko_beam;
using delayed = rockdem::bond::delayed_breakage<timoshenko_beam>;

constexpr double ra = 0.4e-3, rb = 0.5e-3, d0 = ra + rb;
constexpr double dt = 1e-8;

/// The pair at lambda times the stretch at which the bond's tension reaches sigma_c.
kinematics stretched(const delayed& law, const delayed::state_type& s, double lambda) {
  const double u1 = sigma_c * s.inner.diameter / law.normal_stiffness(s);
  return kinematics{vec2(1, 0), d0 + lambda * u1, 0.0, 0.0, 0.0};
}

}  // namespace

TEST_CASE("delayed_breakage: held over its strength, the bond breaks when the delay has passed") {
  static_assert(rockdem::bond::BondLaw<delayed>);
  delayed law;
  law.delay = 10.5 * dt;  // the 11th step over the strength is the first at or past the delay
  auto s = law.make_state(ra, rb, d0);
  CHECK(sizeof s == 40);  // the paper bond's 32 bytes and the time over strength
  const double D = s.inner.diameter;
  std::optional<rockdem::bond::crack> c;
  int n = 0;
  while (!c && n < 100) {
    ++n;
    const auto f = law.update(s, stretched(law, s, 1.2), dt);
    CAPTURE(n);
    CHECK(std::abs(-f.fn / (1.2 * sigma_c * D) - 1.0) < 1e-9);  // the whole load, carried
    c = law.check_failure(s, f);
  }
  REQUIRE(c.has_value());
  CHECK(n == 11);
  // The paper's crack at that step: its tension, 1.2 sigma_c, and eq 15 on it.
  CHECK(std::abs(-c->sigma / (1.2 * sigma_c) - 1.0) < 1e-9);
  CHECK(c->criterion == rockdem::bond::break_criterion::tension);
  const double kn = law.normal_stiffness(s);
  CHECK(std::abs(c->energy / (0.5 * (c->sigma * D) * (c->sigma * D) / kn) - 1.0) < 1e-9);
}

TEST_CASE("delayed_breakage: unloaded in time the bond survives, and keeps its time over") {
  delayed law;
  law.delay = 10.5 * dt;
  auto s = law.make_state(ra, rb, d0);
  // 6 steps over the strength, then 50 below it: intact, 6 dt over.
  for (int i = 0; i < 6; ++i) {
    const auto f = law.update(s, stretched(law, s, 1.1), dt);
    CHECK_FALSE(law.check_failure(s, f).has_value());
  }
  for (int i = 0; i < 50; ++i) {
    const auto f = law.update(s, stretched(law, s, 0.9), dt);
    CHECK_FALSE(law.check_failure(s, f).has_value());
  }
  CHECK(std::abs(s.over / (6 * dt) - 1.0) < 1e-12);
  // Over it again: 10.5 - 6 = 4.5 dt are left, so the 5th step breaks it.
  std::optional<rockdem::bond::crack> c;
  int n = 0;
  while (!c && n < 100) {
    ++n;
    c = law.check_failure(s, law.update(s, stretched(law, s, 1.1), dt));
  }
  CHECK(n == 5);
}

TEST_CASE("delayed_breakage: delay 0 breaks at the step, with the crack, of the paper's bond") {
  delayed law;
  const timoshenko_beam& paper = law.law;
  auto s = law.make_state(ra, rb, d0);
  auto p = paper.make_state(ra, rb, d0);
  // Stretch in steps of 0.01 of the stretch at the strength, shear and bending with it.
  for (int i = 1; i <= 200; ++i) {
    auto k = stretched(law, s, 0.01 * i);
    k.vs = 0.02;
    k.dw = 3.0;
    const auto f = law.update(s, k, dt);
    const auto g = paper.update(p, k, dt);
    CHECK(f.fn == g.fn);
    CHECK(f.fs == g.fs);
    CHECK(f.m == g.m);
    const auto c = law.check_failure(s, f);
    const auto d = paper.check_failure(p, g);
    REQUIRE(c.has_value() == d.has_value());
    if (c) {
      CHECK(c->sigma == d->sigma);
      CHECK(c->tau == d->tau);
      CHECK(c->energy == d->energy);
      CHECK(c->mode == d->mode);
      break;
    }
  }
}

TEST_CASE("delayed_breakage: a delay outside [0, 1] s is refused by name") {
  delayed law;
  law.delay = -1e-9;
  try {
    law.validate();
    FAIL("a negative delay was accepted");
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    CHECK(what.find("bond_breakage_delay") != std::string::npos);
    CHECK(what.find("[0, 1] s") != std::string::npos);
  }
  law.delay = 2.0;
  CHECK_THROWS(law.validate());
  law.delay = 1e-5;
  CHECK_NOTHROW(law.validate());
}
