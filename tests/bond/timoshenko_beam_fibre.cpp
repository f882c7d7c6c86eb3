// Tests of the paper's bond on its extreme-fibre stress (bond/timoshenko_beam_fibre.hpp): the
// tensile criterion sigma = F_n / D - 6 |M| / D^2 <= -sigma_c and the shear criterion
// |F_s| / D >= tau_c at the loads worked out by hand (a pure moment, tension and bending
// together, compression that bending overcomes), where the paper's bond does not break; the lane
// test against check_failure on random loads; two disks turned against each other through the
// engine break in tension at the step computed by hand. (tests/sim/space_kernels.cpp holds its
// SIMD bond loop to the generic kernel through a compression that breaks thousands of bonds.)
#include <rockdem/bond/timoshenko_beam_fibre.hpp>

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <random>

namespace {

using namespace rockdem_test;
using rockdem::bond::break_criterion;
using rockdem::bond::force;
using rockdem::bond::timoshenko_beam;
using rockdem::bond::timoshenko_beam_fibre;

constexpr double ra = 0.4e-3, rb = 0.5e-3, d0 = ra + rb;

}  // namespace

TEST_CASE("timoshenko_beam_fibre: the fibre's tension and the shear at the loads by hand") {
  const timoshenko_beam_fibre law;
  const timoshenko_beam paper;
  const auto s = law.make_state(ra, rb, d0);
  const double D = s.diameter;
  const double m_crit = sigma_c * D * D / 6;  // a pure moment: 6 |M| / D^2 = sigma_c
  for (double sign : {1.0, -1.0}) {
    CAPTURE(sign);
    CHECK_FALSE(law.check_failure(s, force{0, 0, sign * m_crit * (1 - 1e-6)}).has_value());
    const auto c = law.check_failure(s, force{0, 0, sign * m_crit * (1 + 1e-6)});
    REQUIRE(c.has_value());
    CHECK(c->criterion == break_criterion::tension);
    CHECK(std::abs(c->sigma / -sigma_c - 1) < 2e-6);
    CHECK_FALSE(paper.check_failure(s, force{0, 0, sign * m_crit * (1 + 1e-6)}).has_value());
  }
  // Half the strength from the normal force, half from bending.
  CHECK_FALSE(
      law.check_failure(s, force{-0.5 * sigma_c * D, 0, 0.5 * m_crit * (1 - 1e-6)}).has_value());
  CHECK(law.check_failure(s, force{-0.5 * sigma_c * D, 0, -0.5 * m_crit * (1 + 1e-6)}).has_value());
  // Compression of sigma_c D: bending must bring the fibre to -sigma_c, 2 m_crit.
  CHECK_FALSE(law.check_failure(s, force{sigma_c * D, 0, 1.99 * m_crit}).has_value());
  const auto cc = law.check_failure(s, force{sigma_c * D, 0, 2.01 * m_crit});
  REQUIRE(cc.has_value());
  CHECK(cc->criterion == break_criterion::tension);
  // The shear criterion is the paper's.
  CHECK_FALSE(law.check_failure(s, force{0, tau_c * D * (1 - 1e-6), 0}).has_value());
  const auto sh = law.check_failure(s, force{0, -tau_c * D * (1 + 1e-6), 0});
  REQUIRE(sh.has_value());
  CHECK(sh->criterion == break_criterion::shear);
  // Without a moment the law breaks where the paper's does.
  for (double f : {0.999, 1.001}) {
    const force t{-f * sigma_c * D, 0, 0};
    CHECK(law.check_failure(s, t).has_value() == paper.check_failure(s, t).has_value());
  }
}

TEST_CASE("timoshenko_beam_fibre: the lane test gives check_failure's verdict") {
  const timoshenko_beam_fibre law;
  const auto s = law.make_state(ra, rb, d0);
  const double D = s.diameter;
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  timoshenko_beam_fibre::lanes<double> l;
  const timoshenko_beam_fibre::state_type* in[1] = {&s};
  law.gather<double, 1>(in, l);
  int broke_count = 0;
  for (int i = 0; i < 20000; ++i) {
    const force f{u(g) * sigma_c * D, u(g) * tau_c * D, u(g) * sigma_c * D * D / 6};
    bool broke = false;
    law.fails_lanes<double>(l, rockdem::bond::lane_force<double>{f.fn, f.fs, f.m}, broke);
    REQUIRE(broke == law.check_failure(s, f).has_value());
    broke_count += broke;
  }
  CHECK(broke_count > 2000);  // both verdicts were exercised
  CHECK(broke_count < 18000);
}

TEST_CASE("timoshenko_beam_fibre, two disks turned against each other: the step by hand") {
  using M = rockdem::model<timoshenko_beam_fibre, rockdem::contact::none, rockdem::damping::none>;
  rockdem::laws<M> l;
  rockdem::settings cfg;
  cfg.time_step = 1e-8;
  auto sim = rockdem::make_simulation<M>(pair_input(ra, rb, d0), {}, l, cfg);
  REQUIRE(sim.st.bonds.size() == 1);
  const auto& s = sim.st.bonds[0].s;
  const double D = s.diameter, kr = l.bond.rotational_stiffness(s);
  // b turns at w and a at -w: dw = 2 w, |M| = kr 2 w dt n, and the fibre reaches sigma_c when
  // 6 |M| / D^2 = sigma_c; w puts that at 40.5 steps. The shear velocity -(d/2)(w_a + w_b) is 0.
  const double w = sigma_c * D * D / 6 / (kr * 2 * 40.5 * sim.dt);
  int n = 0;
  while (sim.st.bonds.size() == 1 && n < 100) {
    drive_step(sim, {vec2::Zero(), vec2::Zero()}, {-w, w});
    ++n;
  }
  CHECK(n == 41);
  REQUIRE(sim.st.log.cracks.size() == 1);
  CHECK(sim.st.log.cracks[0].criterion == break_criterion::tension);
}
