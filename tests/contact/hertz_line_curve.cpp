// Tests of the 2D Hertz line contact curve (eq 16-19): the secant against the paper's formulas
// written out literally, the inverse both ways over 18 decades of force, the zero-force limit,
// the tangent against a finite difference, monotonicity, the edge of validity and the errors.
#include "rockdem/contact/hertz_line_curve.hpp"

#include "rockdem/core/error.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace {

using rockdem::contact::disk_disk_curve;
using rockdem::contact::disk_wall_curve;
using rockdem::contact::hertz_line_curve;

constexpr double pi = std::numbers::pi;
// Table 2 of the paper: particles and steel platens.
constexpr double Ep = 146.0e9;  // Pa
constexpr double nup = 0.2;
constexpr double Ew = 200.0e9;  // Pa
constexpr double nuw = 0.3;

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// Eq 16-17 literally: b from eq 17, k_nn from eq 16. N/m/m = Pa.
double eq16_knn(double E, double nu, double r1, double r2, double P) {
  const double b = std::sqrt(32.0 * (1.0 - nu * nu) / (pi * E) * r1 * r2 / (r1 + r2) * P);
  return pi * E /
         (2.0 * (1.0 - nu * nu) * (2.0 / 3.0 + std::log(4.0 * r1 / b) + std::log(4.0 * r2 / b)));
}

// Eq 18-19 literally.
double eq18_knn(double E, double nu, double E_w, double nu_w, double r, double P) {
  const double C = (1.0 - nu * nu) / E + (1.0 - nu_w * nu_w) / E_w;
  const double b = std::sqrt(16.0 * r / pi * C * P);
  return pi / (C * (1.0 / 3.0 + std::log(4.0 * r / b)));
}

std::vector<double> log_space(double lo, double hi, int n) {
  std::vector<double> v;
  v.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) v.push_back(lo * std::pow(hi / lo, i / (n - 1.0)));
  return v;
}

// Curves over the paper's radius range (0.3-0.6 mm), unequal pairs included.
std::vector<hertz_line_curve> paper_curves() {
  return {disk_disk_curve(Ep, nup, 0.3e-3, 0.3e-3),  disk_disk_curve(Ep, nup, 0.3e-3, 0.6e-3),
          disk_disk_curve(Ep, nup, 0.6e-3, 0.6e-3),  disk_disk_curve(Ep, nup, 0.37e-3, 0.52e-3),
          disk_wall_curve(Ep, nup, Ew, nuw, 0.3e-3), disk_wall_curve(Ep, nup, Ew, nuw, 0.6e-3),
          disk_wall_curve(Ep, nup, Ew, nuw, 0.45e-3)};
}

template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("hertz_line_curve: coefficients are the expansion of eq 16-19") {
  const double r1 = 0.31e-3, r2 = 0.57e-3, r = 0.44e-3;
  const hertz_line_curve dd = disk_disk_curve(Ep, nup, r1, r2);
  const double alpha_dd = 2.0 * (1.0 - nup * nup) / (pi * Ep);
  const double cb_dd = 32.0 * (1.0 - nup * nup) / (pi * Ep) * r1 * r2 / (r1 + r2);
  CHECK(rel(dd.alpha, alpha_dd) < 1e-15);
  CHECK(dd.gamma == 1.0);
  CHECK(rel(dd.beta, 2.0 / 3.0 + std::log(16.0 * r1 * r2) - std::log(cb_dd)) < 1e-14);

  const hertz_line_curve dw = disk_wall_curve(Ep, nup, Ew, nuw, r);
  const double C = (1.0 - nup * nup) / Ep + (1.0 - nuw * nuw) / Ew;
  const double cb_dw = 16.0 * r * C / pi;
  CHECK(rel(dw.alpha, C / pi) < 1e-15);
  CHECK(dw.gamma == 0.5);
  CHECK(rel(dw.beta, 1.0 / 3.0 + std::log(4.0 * r) - 0.5 * std::log(cb_dw)) < 1e-14);

  // Disk-disk is symmetric in the radii.
  CHECK(disk_disk_curve(Ep, nup, r2, r1).beta == doctest::Approx(dd.beta).epsilon(1e-15));
}

TEST_CASE("hertz_line_curve: secant is eq 16 and eq 18 exactly") {
  const double r1 = 0.31e-3, r2 = 0.57e-3, r = 0.44e-3;
  const hertz_line_curve dd = disk_disk_curve(Ep, nup, r1, r2);
  const hertz_line_curve dw = disk_wall_curve(Ep, nup, Ew, nuw, r);
  for (double P : {1e-9, 1e-3, 1.0, 37.0, 1e3, 2.5e4, 1e5, 1e6, 1e7}) {
    CAPTURE(P);
    const double k16 = eq16_knn(Ep, nup, r1, r2, P);
    const double k18 = eq18_knn(Ep, nup, Ew, nuw, r, P);
    CHECK(rel(dd.secant(P), k16) < 1e-12);
    CHECK(rel(dw.secant(P), k18) < 1e-12);
    // The overlap is P / k_nn (secant law).
    CHECK(rel(dd.overlap(P), P / k16) < 1e-12);
    CHECK(rel(dw.overlap(P), P / k18) < 1e-12);
    CHECK(rel(dd.force(P / k16), P) < 1e-12);
    CHECK(rel(dw.force(P / k18), P) < 1e-12);
  }
}

TEST_CASE("hertz_line_curve: force inverts overlap, 1e-12 to 1e6 N/m") {
  for (const hertz_line_curve& c : paper_curves()) {
    CAPTURE(c.beta);
    CAPTURE(c.gamma);
    REQUIRE(c.max_force() > 1e7);
    double worst_P = 0, worst_delta = 0;
    for (double P : log_space(1e-12, 1e6, 4001)) {
      const double delta = c.overlap(P);
      worst_P = std::max(worst_P, rel(c.force(delta), P));
    }
    for (double delta : log_space(c.overlap(1e-12), c.overlap(1e6), 4001))
      worst_delta = std::max(worst_delta, rel(c.overlap(c.force(delta)), delta));
    CHECK(worst_P < 1e-12);
    CHECK(worst_delta < 1e-12);
  }
}

TEST_CASE("hertz_line_curve: the root finder converges in 2 Halley steps to full precision") {
  using rockdem::contact::detail::solve_scaled_log_term;
  // Reference: Newton in long double (80-bit on x86-64) from the double result.
  auto reference = [](double d, double s0) {
    long double x = s0 - 1.0L;
    if (x <= 0) x = std::sqrt(2.0L * d);
    for (int k = 0; k < 60 && x > 0; ++k) {
      const long double F = x - std::log1p(x) - static_cast<long double>(d);
      x -= F * (1.0L + x) / x;
    }
    return static_cast<double>(1.0L + x);
  };
  int max_iterations = 0;
  double worst = 0;
  for (double d : log_space(1e-16, 1e6, 20001)) {
    const auto root = solve_scaled_log_term(d);
    max_iterations = std::max(max_iterations, root.iterations);
    worst = std::max(worst, rel(root.s, reference(d, root.s)));
  }
  CHECK(max_iterations <= 2);
  CHECK(worst < 4 * std::numeric_limits<double>::epsilon());
  // d = 0 is the edge of validity: s = 1 exactly, no iteration.
  CHECK(solve_scaled_log_term(0.0).s == 1.0);
  CHECK(solve_scaled_log_term(0.0).iterations == 0);
}

TEST_CASE("hertz_line_curve: the working-range root (one double logarithm) to full precision") {
  using rockdem::contact::detail::working_range_root;
  // Reference: Newton in long double on s - ln s = t with t = bg - ln r, from the double result.
  auto reference = [](double r, double bg, double s0) {
    const long double t = static_cast<long double>(bg) - std::log(static_cast<long double>(r));
    long double s = s0;
    for (int k = 0; k < 60; ++k) s -= (s - std::log(s) - t) * s / (s - 1.0L);
    return static_cast<double>(s);
  };
  double worst = 0;
  std::size_t taken = 0, declined = 0;
  for (const hertz_line_curve& c : paper_curves()) {
    const double ag = c.alpha * c.gamma, bg = c.beta / c.gamma;
    // From far below P* to its neighbourhood, and overlaps far past the float range of r.
    for (double delta : log_space(1e-60, c.max_overlap(), 20001)) {
      const double r = delta / ag;
      const double s = working_range_root(r, bg);
      const double t = bg - std::log(r);
      if (s == 0.0) {
        // Declined only outside its range (t <= 4.5 up to float rounding, or r outside floats).
        CHECK((t < 4.5 + 1e-5 || r <= 1e-30 || r >= 1e30));
        ++declined;
        continue;
      }
      ++taken;
      REQUIRE(t > 4.5 - 1e-5);
      worst = std::max(worst, rel(s, reference(r, bg, s)));
      // The same root as the general solver's, to the rounding of t.
      CHECK(rel(s, rockdem::contact::detail::solve_scaled_log_term(t - 1.0).s) < 1e-14);
    }
  }
  MESSAGE("taken " << taken << ", declined " << declined << ", worst " << worst / 2.2e-16
                   << " eps");
  CHECK(taken > 10000);
  CHECK(declined > 100);
  CHECK(worst < 8 * std::numeric_limits<double>::epsilon());
  // Outside floats and at the edges: declined, not wrong.
  CHECK(working_range_root(1e-40, 40.0) == 0.0);
  CHECK(working_range_root(1e40, 140.0) == 0.0);
  CHECK(working_range_root(std::numeric_limits<double>::quiet_NaN(), 30.0) == 0.0);
  CHECK(working_range_root(1.0, 4.0) == 0.0);
}

TEST_CASE("hertz_line_curve: zero-force limit, P ~ delta / ln(1/delta)") {
  for (const hertz_line_curve& c : paper_curves()) {
    CAPTURE(c.gamma);
    double previous = 0.0;
    for (double delta : log_space(1e-30, 1e-12, 1801)) {
      const double P = c.force(delta);
      REQUIRE(std::isfinite(P));
      REQUIRE(P > 0.0);
      REQUIRE(P > previous);
      previous = P;
      CHECK(rel(c.overlap(P), delta) < 1e-12);
      // Leading order: alpha gamma ln(1/delta) P / delta -> 1; at most a few percent off here.
      const double ratio = c.alpha * c.gamma * std::log(1.0 / delta) * P / delta;
      CHECK(ratio > 0.9);
      CHECK(ratio < 1.5);
    }
    // Smallest doubles: no underflow, no NaN.
    for (double delta :
         {1e-300, std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min()}) {
      const double P = c.force(delta);
      CHECK(std::isfinite(P));
      CHECK(P > 0.0);
    }
    CHECK(c.force(0.0) == 0.0);
    CHECK(c.force(-1e-6) == 0.0);
    CHECK(c.overlap(0.0) == 0.0);
    CHECK(c.overlap(-1.0) == 0.0);
    // The secant vanishes at zero force, logarithmically.
    CHECK(c.secant(0.0) == 0.0);
    CHECK(c.tangent(0.0) == 0.0);
    CHECK(c.secant(1e-300) < c.secant(1e-100));
    CHECK(c.secant(1e-100) < c.secant(1e-12));
    CHECK(c.secant(1e-300) < 0.05 * c.secant(1e3));
    CHECK(c.force(1e-30) / 1e-30 < c.force(1e-12) / 1e-12);
  }
}

TEST_CASE("hertz_line_curve: tangent is dP/d delta") {
  for (const hertz_line_curve& c : paper_curves()) {
    CAPTURE(c.gamma);
    for (double P : {1e-9, 1e-3, 1.0, 1e3, 1e5, 1e7, 0.3 * c.max_force()}) {
      CAPTURE(P);
      const double h = 1e-5 * P;
      const double ddelta_dP = (c.overlap(P + h) - c.overlap(P - h)) / (2.0 * h);
      CHECK(rel(c.tangent(P), 1.0 / ddelta_dP) < 1e-8);
      CHECK(c.tangent(P) > c.secant(P));
    }
  }
}

TEST_CASE("hertz_line_curve: monotone over the valid range") {
  for (const hertz_line_curve& c : paper_curves()) {
    CAPTURE(c.gamma);
    double last_delta = 0.0, last_k = 0.0;
    for (double P : log_space(1e-12, c.max_force() * (1.0 - 1e-6), 3001)) {
      const double delta = c.overlap(P);
      const double k = c.secant(P);
      REQUIRE(delta > last_delta);
      REQUIRE(k > last_k);  // the secant stiffens with load
      REQUIRE(c.tangent(P) > 0.0);
      last_delta = delta;
      last_k = k;
    }
    double last_P = 0.0;
    for (double delta : log_space(1e-20, c.max_overlap() * (1.0 - 1e-9), 3001)) {
      const double P = c.force(delta);
      REQUIRE(P > last_P);
      last_P = P;
    }
  }
}

TEST_CASE("hertz_line_curve: edge of validity at max_force, clear error beyond") {
  for (const hertz_line_curve& c : paper_curves()) {
    CAPTURE(c.gamma);
    const double Pm = c.max_force();
    const double dm = c.max_overlap();
    CHECK(rel(Pm, std::exp(c.beta / c.gamma - 1.0)) < 1e-15);
    CHECK(rel(dm, c.alpha * c.gamma * Pm) < 1e-15);
    CHECK(rel(c.overlap(Pm), dm) < 1e-14);
    // d delta/dP -> 0: the tangent stiffness blows up, the secant stays finite (= 1/(alpha gamma)).
    CHECK(c.tangent(Pm * (1.0 - 1e-8)) > 1e6 * c.secant(Pm));
    CHECK(rel(c.secant(Pm), 1.0 / (c.alpha * c.gamma)) < 1e-12);
    // At the maximum overlap the inverse is ill conditioned (square-root branch point).
    const double P_at_max = c.force(dm);
    CHECK(rel(P_at_max, Pm) < 1e-6);
    CHECK_NOTHROW((void)c.tangent(P_at_max));
    CHECK_NOTHROW((void)c.overlap(P_at_max));
    CHECK(rel(c.force(dm * (1.0 - 1e-12)), Pm) < 1e-5);

    CHECK_THROWS_AS((void)c.force(dm * (1.0 + 1e-9)), rockdem::instability_error);
    CHECK_THROWS_AS((void)c.force(10.0 * dm), rockdem::instability_error);
    CHECK_THROWS_AS((void)c.force(std::numeric_limits<double>::infinity()),
                    rockdem::instability_error);
    CHECK_THROWS_AS((void)c.force(std::numeric_limits<double>::quiet_NaN()),
                    rockdem::instability_error);
    const std::string m = error_message([&] { (void)c.force(2.0 * dm); });
    CHECK(m.find("contact overlap") != std::string::npos);
    CHECK(m.find("maximum overlap") != std::string::npos);
    CHECK(m.find(rockdem::detail::format_value(2.0 * dm)) != std::string::npos);
    CHECK(m.find(rockdem::detail::format_value(dm)) != std::string::npos);
    CHECK(m.find("eq 16-19") != std::string::npos);
    CHECK(m.find("validity") != std::string::npos);
    CHECK(m.find("non-positive") != std::string::npos);

    // Above P* the formula would give a falling overlap (and beyond exp(beta/gamma) a negative
    // stiffness): refused, not returned.
    CHECK_THROWS_AS((void)c.overlap(Pm * 1.001), rockdem::instability_error);
    CHECK_THROWS_AS((void)c.secant(Pm * 1.001), rockdem::instability_error);
    CHECK_THROWS_AS((void)c.tangent(Pm * 1.001), rockdem::instability_error);
    CHECK_THROWS_AS((void)c.secant(std::exp(c.beta / c.gamma) * 10.0), rockdem::instability_error);
    CHECK_THROWS_AS((void)c.secant(std::numeric_limits<double>::quiet_NaN()),
                    rockdem::instability_error);
    const std::string mf = error_message([&] { (void)c.secant(2.0 * Pm); });
    CHECK(mf.find("contact force") != std::string::npos);
    CHECK(mf.find("maximum force") != std::string::npos);
    CHECK(mf.find("eq 16-19") != std::string::npos);
  }
}

TEST_CASE("hertz_line_curve: the factories validate their inputs") {
  using rockdem::parameter_error;
  auto dd_msg = [](double E, double nu, double r1, double r2) {
    return error_message([&] { (void)disk_disk_curve(E, nu, r1, r2); });
  };
  auto dw_msg = [](double E, double nu, double E_w, double nu_w, double r) {
    return error_message([&] { (void)disk_wall_curve(E, nu, E_w, nu_w, r); });
  };
  CHECK_THROWS_AS((void)disk_disk_curve(0.0, nup, 1e-3, 1e-3), parameter_error);
  CHECK_THROWS_AS((void)disk_wall_curve(Ep, nup, Ew, 0.5, 1e-3), parameter_error);
  CHECK(dd_msg(-1.0, nup, 1e-3, 1e-3).find("particle_youngs_modulus") == 0);
  CHECK(dd_msg(std::nan(""), nup, 1e-3, 1e-3).find("particle_youngs_modulus") == 0);
  CHECK(dd_msg(Ep, 0.5, 1e-3, 1e-3).find("particle_poissons_ratio") == 0);
  CHECK(dd_msg(Ep, -1.0, 1e-3, 1e-3).find("particle_poissons_ratio") == 0);
  CHECK(dd_msg(Ep, nup, 0.0, 1e-3).find("particle_radius_1") == 0);
  CHECK(dd_msg(Ep, nup, 1e-3, -1e-3).find("particle_radius_2") == 0);
  CHECK(dd_msg(Ep, nup, 1e-3, std::numeric_limits<double>::infinity()).find("particle_radius_2") ==
        0);
  CHECK(dw_msg(0.0, nup, Ew, nuw, 1e-3).find("particle_youngs_modulus") == 0);
  CHECK(dw_msg(Ep, 0.7, Ew, nuw, 1e-3).find("particle_poissons_ratio") == 0);
  CHECK(dw_msg(Ep, nup, -Ew, nuw, 1e-3).find("wall_youngs_modulus") == 0);
  CHECK(dw_msg(Ep, nup, Ew, -1.5, 1e-3).find("wall_poissons_ratio") == 0);
  CHECK(dw_msg(Ep, nup, Ew, nuw, 0.0).find("particle_radius") == 0);
  CHECK(dd_msg(Ep, 0.7, 1e-3, 1e-3) ==
        "particle_poissons_ratio = 0.7 is outside the allowed range (-1, 0.5)");
  CHECK_NOTHROW((void)disk_disk_curve(Ep, -0.99, 1e-9, 1.0));
  CHECK_NOTHROW((void)disk_wall_curve(Ep, 0.49, Ew, 0.0, 1e-3));
}
