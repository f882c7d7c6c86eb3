// Tests of the bond strength scatter (bond/weibull_strength.hpp): the factors' distribution
// against the Weibull law of mean 1 (mean, coefficient of variation and the largest distance
// between the empirical and the exact distribution function, computed here), their determinism
// and their seed; the scaled criteria on a state; two bonded disks pulled apart by the engine,
// which break at the stretch computed by hand from the bond's own factor; the stiffness and the
// forces left as the law's; the modulus refused outside its range.
#include "rockdem/bond/weibull_strength.hpp"

#include "rockdem/bond/parallel_bond.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace rockdem_test;
using rockdem::bond::break_criterion;
using rockdem::bond::force;
using rockdem::bond::timoshenko_beam;
using scattered = rockdem::bond::weibull_strength<timoshenko_beam>;

// n bonds of a random packing's kind: radii in [0.3, 0.6] mm, d0 within 1% of r_a + r_b.
struct bond_geometry {
  double ra, rb, d0;
};
std::vector<bond_geometry> random_bonds(int n) {
  std::mt19937_64 g(42);
  std::uniform_real_distribution<double> r(0.3e-3, 0.6e-3), e(-0.01, 0.01);
  std::vector<bond_geometry> b(n);
  for (auto& x : b) {
    x.ra = r(g);
    x.rb = r(g);
    x.d0 = (x.ra + x.rb) * (1 + e(g));
  }
  return b;
}

double weibull_cdf_unit_mean(double m, double x) {
  const double lambda = 1.0 / std::tgamma(1.0 + 1.0 / m);  // scale of mean 1
  return 1.0 - std::exp(-std::pow(x / lambda, m));
}

}  // namespace

TEST_CASE("weibull_strength: the factors follow the Weibull law of mean 1") {
  const auto bonds = random_bonds(20000);
  for (double m : {2.0, 5.0, 10.0}) {
    CAPTURE(m);
    scattered law;
    law.modulus = m;
    std::vector<double> f;
    f.reserve(bonds.size());
    for (const auto& b : bonds) f.push_back(law.factor_of(b.ra, b.rb, b.d0));
    double sum = 0, sum2 = 0;
    for (double x : f) {
      sum += x;
      sum2 += x * x;
    }
    const double n = static_cast<double>(f.size());
    const double mean = sum / n, cv = std::sqrt(sum2 / n - mean * mean) / mean;
    const double g1 = std::tgamma(1 + 1 / m), g2 = std::tgamma(1 + 2 / m);
    const double cv_exact = std::sqrt(g2 / (g1 * g1) - 1);
    // Standard error of the mean: cv / sqrt(n) = 0.4% at m = 2.
    CHECK(std::abs(mean - 1) < 0.012);
    CHECK(std::abs(cv / cv_exact - 1) < 0.03);
    // Kolmogorov-Smirnov distance; the 1% critical value for n = 20000 is 1.63 / sqrt(n) = 0.0115.
    std::sort(f.begin(), f.end());
    double ks = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double F = weibull_cdf_unit_mean(m, f[i]);
      ks = std::max({ks, std::abs(F - static_cast<double>(i) / n),
                     std::abs(F - static_cast<double>(i + 1) / n)});
    }
    CHECK(ks < 0.0115);
  }
  // The quantile function itself: u = 1 - e^-1 gives the scale 1 / Gamma(1 + 1/m).
  CHECK(std::abs(rockdem::bond::weibull_unit_mean(4.0, 1 - std::exp(-1.0)) -
                 1 / std::tgamma(1.25)) < 1e-14);
}

TEST_CASE("weibull_strength: a bond's factor depends on its geometry and the seed only") {
  const auto bonds = random_bonds(2000);
  scattered a, b, c;
  c.seed = 1;
  int same_seed_equal = 0, other_seed_equal = 0;
  double sab = 0, sa = 0, sb = 0, saa = 0, sbb = 0;
  for (const auto& x : bonds) {
    const double fa = a.factor_of(x.ra, x.rb, x.d0), fc = c.factor_of(x.ra, x.rb, x.d0);
    same_seed_equal += fa == b.factor_of(x.ra, x.rb, x.d0);
    other_seed_equal += fa == fc;
    sa += fa;
    sb += fc;
    sab += fa * fc;
    saa += fa * fa;
    sbb += fc * fc;
    CHECK(a.make_state(x.ra, x.rb, x.d0).factor == static_cast<float>(fa));
  }
  CHECK(same_seed_equal == 2000);
  CHECK(other_seed_equal == 0);
  const double n = 2000;
  const double corr = (sab / n - sa * sb / (n * n)) /
                      std::sqrt((saa / n - sa * sa / (n * n)) * (sbb / n - sb * sb / (n * n)));
  CHECK(std::abs(corr) < 0.1);  // independent draws: |corr| ~ 1 / sqrt(n) = 0.022
  // The bond's mirror image (radii swapped) is another bond of the same packing: a factor of
  // its own is allowed, but each is still a function of its three numbers.
  CHECK(a.factor_of(0.4e-3, 0.5e-3, 0.9e-3) == a.factor_of(0.4e-3, 0.5e-3, 0.9e-3));
}

TEST_CASE("weibull_strength: the criteria scale with the factor, the springs do not") {
  scattered law;
  law.modulus = 3;
  const double ra = 0.4e-3, rb = 0.5e-3, d0 = ra + rb;
  const auto s = law.make_state(ra, rb, d0);
  CHECK(sizeof s == 40);  // the paper bond's 32 bytes and the float factor, aligned
  const double k = s.factor;
  REQUIRE(std::abs(k - 1) > 0.01);  // a factor that differs from 1, so that the test can fail
  const hand_beam beam(Ep, nup, ra, rb);
  CHECK(rel(law.normal_stiffness(s), beam.kn) < 1e-7);
  CHECK(rel(law.shear_stiffness(s), beam.ks) < 1e-7);
  CHECK(rel(law.rotational_stiffness(s), beam.kt) < 3e-7);
  const double D = s.inner.diameter;
  const double fn_crit = -k * sigma_c * D, fs_crit = k * tau_c * D;
  CHECK_FALSE(law.check_failure(s, force{fn_crit * (1 - 1e-6), 0, 0}).has_value());
  const auto t = law.check_failure(s, force{fn_crit * (1 + 1e-6), 0, 0});
  REQUIRE(t.has_value());
  CHECK(t->criterion == break_criterion::tension);
  CHECK(rel(t->sigma, -k * sigma_c) < 2e-6);
  CHECK_FALSE(law.check_failure(s, force{0, -fs_crit * (1 - 1e-6), 0}).has_value());
  const auto sh = law.check_failure(s, force{0, -fs_crit * (1 + 1e-6), 0});
  REQUIRE(sh.has_value());
  CHECK(sh->criterion == break_criterion::shear);
  // The paper's bond alone breaks at sigma_c D whatever the factor.
  const timoshenko_beam paper{};
  CHECK(paper.check_failure(s.inner, force{-sigma_c * D * (1 + 1e-6), 0, 0}).has_value() ==
        (k < 1 + 1e-6));
  // Any law with two strengths takes the scatter: the parallel bond's tension criterion too.
  rockdem::bond::weibull_strength<rockdem::bond::parallel_bond> pb;
  pb.modulus = 3;
  const auto ps = pb.make_state(ra, rb, d0);
  const double A = 2.0 * ps.inner.radius;
  CHECK_FALSE(
      pb.check_failure(ps, force{-ps.factor * pb.law.tensile_strength * A * (1 - 1e-6), 0, 0})
          .has_value());
  CHECK(pb.check_failure(ps, force{-ps.factor * pb.law.tensile_strength * A * (1 + 1e-6), 0, 0})
            .has_value());
}

TEST_CASE("weibull_strength, two disks pulled apart: the crack at the step computed by hand") {
  using M = rockdem::model<scattered, rockdem::contact::none, rockdem::damping::none>;
  const double ra = 0.3e-3, rb = 0.5e-3;
  rockdem::laws<M> l;
  l.bond.modulus = 2;
  l.bond.seed = 7;
  rockdem::settings cfg;
  cfg.time_step = 1e-8;
  auto sim = rockdem::make_simulation<M>(pair_input(ra, rb, ra + rb), {}, l, cfg);
  REQUIRE(sim.st.bonds.size() == 1);
  const auto& s = sim.st.bonds[0].s;
  const double k = s.factor, kn = s.inner.kn, D = s.inner.diameter;
  REQUIRE(k == static_cast<float>(l.bond.factor_of(ra, rb, ra + rb)));
  // b moves away along +x at u m/s: the stretch after n steps is n u dt, fn = -kn n u dt, and the
  // bond breaks at the first step with kn n u dt >= k sigma_c D; u puts that at 30.5 steps.
  const double u = k * sigma_c * D / (kn * 30.5 * sim.dt);
  int n = 0;
  while (sim.st.bonds.size() == 1 && n < 100) {
    drive_step(sim, {vec2::Zero(), vec2(u, 0)}, {0.0, 0.0});
    ++n;
  }
  CHECK(n == 31);
  REQUIRE(sim.st.log.cracks.size() == 1);
  CHECK(sim.st.log.cracks[0].criterion == break_criterion::tension);
  CHECK(rel(sim.st.log.cracks[0].sigma, -kn * 31 * u * sim.dt / D) < 1e-9);
}

TEST_CASE("weibull_strength: the modulus is refused outside (0, 1000] by name") {
  scattered law;
  for (double m : {0.0, -1.0, 1001.0, std::nan("")}) {
    law.modulus = m;
    std::string what;
    try {
      law.validate();
    } catch (const rockdem::parameter_error& e) {
      what = e.what();
    }
    CAPTURE(m);
    CHECK(what.find("bond_strength_weibull_modulus") != std::string::npos);
    CHECK(what.find("(0, 1000]") != std::string::npos);
  }
  law.modulus = 1000;
  CHECK_NOTHROW(law.validate());
  law.modulus = 5;
  law.law.tensile_strength = -1;  // the inner law's own checks still run
  CHECK_THROWS_AS(law.validate(), rockdem::parameter_error);
}
