// Tests of the paper's bond with a Coulomb shear strength (bond/timoshenko_beam_coulomb.hpp):
// |F_s| >= tau_c D + mu max(F_n, 0) at the loads worked out by hand, in compression (where the
// paper's bond breaks and this one holds), in tension (where the two agree) and at mu = 0 (the
// paper's bond on random loads); its inherited lane test holds wherever its check_failure gives a
// crack (the superset the bond loop needs); over the fibre's tension (timoshenko_beam_coulomb<
// timoshenko_beam_fibre>) a bending moment breaks it in tension where the paper's tension holds,
// its shear criterion is the Coulomb one, and its lanes (the fibre law's) hold a superset; the
// friction refused outside [0, 10] by name.
// (tests/sim/space_kernels.cpp holds its SIMD bond loop to the generic kernel through breakage.)
#include <rockdem/bond/timoshenko_beam_coulomb.hpp>
#include <rockdem/bond/timoshenko_beam_fibre.hpp>

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

namespace {

using namespace rockdem_test;
using rockdem::bond::break_criterion;
using rockdem::bond::force;
using rockdem::bond::timoshenko_beam;
using coulomb = rockdem::bond::timoshenko_beam_coulomb<>;

constexpr double ra = 0.4e-3, rb = 0.5e-3, d0 = ra + rb;

}  // namespace

TEST_CASE("timoshenko_beam_coulomb: the shear strength grows with the compression, by hand") {
  coulomb law;
  law.shear_friction = 0.6;
  const timoshenko_beam paper;
  const auto s = law.make_state(ra, rb, d0);
  const double D = s.diameter;
  // Compressed at sigma = 100 MPa: the limit is tau_c + 0.6 x 100 MPa = 305 MPa.
  const double fn = 100e6 * D, lim = (tau_c + 60e6) * D;
  for (double sign : {1.0, -1.0}) {
    CAPTURE(sign);
    CHECK(paper.check_failure(s, force{fn, sign * tau_c * D * 1.01, 0}).has_value());
    CHECK_FALSE(law.check_failure(s, force{fn, sign * tau_c * D * 1.01, 0}).has_value());
    CHECK_FALSE(law.check_failure(s, force{fn, sign * lim * (1 - 1e-6), 0}).has_value());
    const auto c = law.check_failure(s, force{fn, sign * lim * (1 + 1e-6), 0});
    REQUIRE(c.has_value());
    CHECK(c->criterion == break_criterion::shear);
    CHECK(std::abs(c->tau / (sign * (tau_c + 60e6)) - 1) < 2e-6);
  }
  // In tension the friction adds nothing: both criteria are the paper's.
  for (double f : {0.999, 1.001}) {
    const force sh{-0.5 * sigma_c * D, f * tau_c * D, 0};
    CHECK(law.check_failure(s, sh).has_value() == paper.check_failure(s, sh).has_value());
    const force t{-f * sigma_c * D, 0, 0};
    CHECK(law.check_failure(s, t).has_value() == paper.check_failure(s, t).has_value());
  }
}

TEST_CASE("timoshenko_beam_coulomb: mu = 0 is the paper's bond; the lanes hold a superset") {
  coulomb law;
  const auto s = law.make_state(ra, rb, d0);
  const double D = s.diameter;
  std::mt19937_64 g(5);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  coulomb::lanes<double> l;
  const coulomb::state_type* in[1] = {&s};
  law.gather<double, 1>(in, l);
  int differ = 0;
  for (double mu : {0.0, 0.7}) {
    law.shear_friction = mu;
    for (int i = 0; i < 20000; ++i) {
      const force f{u(g) * 2 * tau_c * D, u(g) * tau_c * D, 0};
      const bool crack = law.check_failure(s, f).has_value();
      bool lanes = false;
      law.fails_lanes<double>(l, rockdem::bond::lane_force<double>{f.fn, f.fs, f.m}, lanes);
      if (crack) REQUIRE(lanes);  // what the bond loop needs
      if (mu == 0) REQUIRE(crack == timoshenko_beam{}.check_failure(s, f).has_value());
      differ += crack != lanes;
    }
  }
  CHECK(differ > 1000);  // at mu = 0.7 the lanes flag groups that check_failure keeps intact
}

TEST_CASE("timoshenko_beam_coulomb over the fibre's tension: both variants, by hand") {
  using both = rockdem::bond::timoshenko_beam_coulomb<rockdem::bond::timoshenko_beam_fibre>;
  both law;
  law.shear_friction = 0.6;
  const auto s = law.make_state(ra, rb, d0);
  const double D = s.diameter;
  // Tension at half sigma_c and a moment whose bending stress 6 M / D^2 is 0.6 sigma_c: the
  // fibre is at -1.1 sigma_c (broken in tension), the paper's tension at -0.5 sigma_c (intact).
  const double M = 0.6 * sigma_c * D * D / 6;
  const force bent{-0.5 * sigma_c * D, 0, M};
  CHECK_FALSE(coulomb{}.check_failure(s, bent).has_value());
  const auto c = law.check_failure(s, bent);
  REQUIRE(c.has_value());
  CHECK(c->criterion == break_criterion::tension);
  CHECK(std::abs(c->sigma / (-1.1 * sigma_c) - 1) < 1e-12);
  // At 0.4 sigma_c of bending the fibre is at -0.9 sigma_c: intact.
  CHECK_FALSE(
      law.check_failure(s, force{-0.5 * sigma_c * D, 0, -0.4 * sigma_c * D * D / 6}).has_value());
  // Compressed at 100 MPa with no moment: the shear limit is tau_c + 0.6 x 100 MPa, where the
  // fibre law alone breaks at tau_c.
  const double fn = 100e6 * D, lim = (tau_c + 60e6) * D;
  CHECK(rockdem::bond::timoshenko_beam_fibre{}
            .check_failure(s, force{fn, 1.01 * tau_c * D, 0})
            .has_value());
  CHECK_FALSE(law.check_failure(s, force{fn, 1.01 * tau_c * D, 0}).has_value());
  CHECK_FALSE(law.check_failure(s, force{fn, -lim * (1 - 1e-6), 0}).has_value());
  const auto sh = law.check_failure(s, force{fn, -lim * (1 + 1e-6), 0});
  REQUIRE(sh.has_value());
  CHECK(sh->criterion == break_criterion::shear);
  // Its lanes, the fibre law's, flag every load it breaks on.
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  both::lanes<double> l;
  const both::state_type* in[1] = {&s};
  law.gather<double, 1>(in, l);
  int cracks = 0;
  for (int i = 0; i < 20000; ++i) {
    const force f{u(g) * 2 * tau_c * D, u(g) * tau_c * D, u(g) * sigma_c * D * D / 6};
    const bool crack = law.check_failure(s, f).has_value();
    bool lanes = false;
    law.fails_lanes<double>(l, rockdem::bond::lane_force<double>{f.fn, f.fs, f.m}, lanes);
    if (crack) REQUIRE(lanes);
    cracks += crack;
  }
  CHECK(cracks > 1000);
}

TEST_CASE("timoshenko_beam_coulomb: the friction is refused outside [0, 10] by name") {
  coulomb law;
  for (double mu : {-0.1, 10.5, std::nan("")}) {
    law.shear_friction = mu;
    std::string what;
    try {
      law.validate();
    } catch (const rockdem::parameter_error& e) {
      what = e.what();
    }
    CAPTURE(mu);
    CHECK(what.find("bond_shear_friction") != std::string::npos);
    CHECK(what.find("[0, 10]") != std::string::npos);
  }
  law.shear_friction = 10;
  CHECK_NOTHROW(law.validate());
  law.tensile_strength = -1;  // the paper bond's own checks still run
  CHECK_THROWS_AS(law.validate(), rockdem::parameter_error);
}
