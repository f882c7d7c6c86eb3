// Tests of the paper's contact law for unbonded pairs (contact/hertz_line.hpp): the secant
// k_nn = fn/delta it returns against eq 16-17 (disk-disk) and eq 18-19 (disk-wall) written out by
// hand at a given force P, the shear ratio of eq 20-21, no tension, a fresh contact that picks up
// load, the stored energy against a quadrature of P d(delta), the tangent stiffness against a
// finite difference, and the same forces through the engine's contact and wall passes.
// (The curve helpers themselves are tested in tests/contact/hertz_line_curve.cpp.)
#include "rockdem/contact/hertz_line.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace {

using namespace rockdem_test;
using law_t = rockdem::contact::hertz_line<rockdem::contact::coulomb>;
using frictionless_t = rockdem::contact::hertz_line<rockdem::contact::frictionless>;

// Eq 17 then eq 16, literally: the disk-disk secant stiffness at force P (N/m), Pa.
double knn_disk_disk(double P, double r1, double r2) {
  const double b = std::sqrt(32.0 * (1.0 - nup * nup) / (pi * Ep) * r1 * r2 / (r1 + r2) * P);
  return pi * Ep /
         (2.0 * (1.0 - nup * nup) * (2.0 / 3.0 + std::log(4.0 * r1 / b) + std::log(4.0 * r2 / b)));
}

// Eq 19 then eq 18, literally: the disk-wall secant stiffness at force P, Pa.
double knn_disk_wall(double P, double r1) {
  const double C = (1.0 - nup * nup) / Ep + (1.0 - nuw * nuw) / Ew;
  const double b = std::sqrt(16.0 * r1 / pi * C * P);
  return pi / (C * (1.0 / 3.0 + std::log(4.0 * r1 / b)));
}

rockdem::boundary::platen steel_floor() {
  rockdem::boundary::platen w;
  w.point = vec2(0, 0);
  w.normal = vec2(0, 1);
  w.youngs_modulus = Ew;
  w.poissons_ratio = nuw;
  w.friction = 0.3;
  return w;
}

const double forces[] = {1e-3, 1.0, 1e2, 1e4, 3e5, 2e6};  // N/m
constexpr double s_ratio = 1.0 / (2.0 * (1.0 + nup));     // eq 21

}  // namespace

TEST_CASE("hertz_line: disk-disk secant fn/delta is eq 16-17 at the force P") {
  const law_t law{};
  const double radii[][2] = {{0.3e-3, 0.6e-3}, {0.45e-3, 0.45e-3}, {0.6e-3, 0.33e-3}};
  for (const auto& rr : radii) {
    for (double P : forces) {
      CAPTURE(P);
      const double k = knn_disk_disk(P, rr[0], rr[1]);
      const double delta = P / k;  // secant law: k_nn = P / delta
      auto st = law.make_state(rr[0], rr[1]);
      const auto f = law.update(st, delta, 0.0, 1e-8);
      CHECK(rel(f.fn, P) < 1e-11);
      CHECK(rel(f.fn / delta, k) < 1e-11);
      CHECK(rel(f.kn, k) < 1e-11);
      CHECK(rel(f.ks, s_ratio * k) < 1e-11);  // eq 20
      CHECK(f.fs == 0.0);
    }
  }
}

TEST_CASE("hertz_line: disk-wall secant fn/delta is eq 18-19 with the platen's E_w, nu_w") {
  const law_t law{};
  const auto wall = steel_floor();
  for (double r : {0.3e-3, 0.47e-3, 0.6e-3}) {
    for (double P : forces) {
      CAPTURE(P);
      const double k = knn_disk_wall(P, r);
      const double delta = P / k;
      auto st = law.make_wall_state(r, wall);
      const auto f = law.update_wall(st, wall, delta, 0.0, 1e-8);
      CHECK(rel(f.fn, P) < 1e-11);
      CHECK(rel(f.kn, k) < 1e-11);
      CHECK(rel(f.ks, s_ratio * k) < 1e-11);
    }
  }
  // A softer wall gives a softer contact at the same force (eq 18: C grows).
  auto soft = wall;
  soft.youngs_modulus = 10e9;
  auto a = law.make_wall_state(0.5e-3, wall), b = law.make_wall_state(0.5e-3, soft);
  CHECK(law.update_wall(b, soft, 1e-7, 0, 1e-8).fn < law.update_wall(a, wall, 1e-7, 0, 1e-8).fn);
}

TEST_CASE("hertz_line: no tension, and a fresh contact picks up load from zero force") {
  const law_t law{};
  auto st = law.make_state(0.5e-3, 0.4e-3);
  // Build a tangential history, then separate: force and history vanish.
  law.update(st, 1e-7, 0.5, 1e-8);
  CHECK(st.tangential.fs != 0.0);
  for (double delta : {0.0, -1e-9, -1.0}) {
    const auto f = law.update(st, delta, 0.5, 1e-8);
    CHECK(f.fn == 0.0);
    CHECK(f.fs == 0.0);
    CHECK(st.tangential.fs == 0.0);
  }
  // Total form: the tiniest overlap gives a positive force (k_nn(0) = 0 would never load an
  // incremental law), and the force grows with the overlap.
  double last = 0;
  for (double delta : {1e-18, 1e-15, 1e-12, 1e-9, 1e-7}) {
    const double fn = law.update(st, delta, 0, 1e-8).fn;
    CHECK(fn > last);
    last = fn;
  }
}

TEST_CASE("hertz_line: stored energy is the integral of P d(delta), and the tangent dP/d(delta)") {
  const frictionless_t law{};
  const double r1 = 0.52e-3, r2 = 0.34e-3;
  auto st = law.make_state(r1, r2);
  for (double P : {10.0, 1e4, 1e6}) {
    CAPTURE(P);
    const double delta = P / knn_disk_disk(P, r1, r2);
    // int_0^delta P d(delta) = P delta - int_0^P delta(p) dp, delta(p) = p / k_nn(p) by hand,
    // Simpson's rule in u = sqrt(p) (the log singularity at p = 0 is integrable; p = u^2 makes
    // the integrand smooth enough).
    const int n = 20000;
    const double U = std::sqrt(P);
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double u = U * i / n;
      const double p = u * u;
      const double g = p > 0 ? (p / knn_disk_disk(p, r1, r2)) * 2.0 * u : 0.0;  // delta dp/du
      sum += g * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    const double integral = sum * (U / n) / 3.0;
    const double expected = P * delta - integral;
    CHECK(rel(law.strain_energy(st, delta), expected) < 1e-7);

    const double h = 1e-6 * delta;
    const double fd =
        (law.update(st, delta + h, 0, 0).fn - law.update(st, delta - h, 0, 0).fn) / (2 * h);
    CHECK(rel(law.tangent_stiffness(st, delta), fd) < 1e-6);
    // The tangent is stiffer than the secant (the curve stiffens with load).
    CHECK(law.tangent_stiffness(st, delta) > P / delta);
  }
  CHECK(law.strain_energy(st, 0.0) == 0.0);
  CHECK(law.tangent_stiffness(st, -1e-9) == 0.0);
}

TEST_CASE("hertz_line through the engine: disk-disk and disk-platen loads are eq 16-19") {
  using M = rockdem::model<rockdem::bond::none, frictionless_t, rockdem::damping::none>;
  const double r1 = 0.4e-3, r2 = 0.55e-3;
  const double P = 5e4;  // N/m
  const double delta = P / knn_disk_disk(P, r1, r2);
  // Along a tilted line, so that the normal is not an axis.
  const vec2 n = vec2(3, 4) / 5.0;
  rockdem::specimen_input in;
  const vec2 xb = (r1 + r2 - delta) * n;
  in.x = {0.0, xb.x()};
  in.y = {0.0, xb.y()};
  in.r = {r1, r2};
  auto sim = rockdem::make_simulation<M>(in, {});
  rockdem::compute_loads(sim);
  const auto& f = sim.work.load.f;
  CHECK((f[1] - P * n).norm() < 1e-9 * P);
  CHECK((f[0] + P * n).norm() < 1e-9 * P);

  // One disk resting on a steel platen with overlap delta_w: the particle is pushed up by P_w,
  // and the platen's reaction (after a step, undamped) is -P_w.
  const double r = 0.45e-3, Pw = 2e4;
  const double dw = Pw / knn_disk_wall(Pw, r);
  rockdem::specimen_input one;
  one.x = {0.0};
  one.y = {r - dw};
  one.r = {r};
  rockdem::settings cfg;
  cfg.time_step = 1e-9;
  auto ws = rockdem::make_simulation<M>(one, {steel_floor()}, {}, cfg);
  rockdem::compute_loads(ws);
  CHECK(rel(ws.work.load.f[0].y(), Pw) < 1e-10);
  CHECK(std::abs(ws.work.load.f[0].x()) < 1e-12 * Pw);
  rockdem::step(ws);
  CHECK(rel(-ws.st.walls[0].force.y(), Pw) < 1e-10);
}

TEST_CASE("hertz_line: validation names the parameter and its value") {
  law_t law{};
  law.friction = -0.1;
  CHECK(error_message([&] { law.validate(); }).find("particle_friction = -0.1") !=
        std::string::npos);
  law = {};
  law.youngs_modulus = 0;
  CHECK(error_message([&] { law.validate(); }).find("particle_youngs_modulus = 0") !=
        std::string::npos);
  law = {};
  law.poissons_ratio = -1.0;
  CHECK(error_message([&] { law.validate(); }).find("particle_poissons_ratio = -1") !=
        std::string::npos);
  // Frictionless contacts have no friction coefficient to check.
  frictionless_t fl{};
  fl.friction = -5;
  CHECK(error_message([&] { fl.validate(); }).empty());
}
