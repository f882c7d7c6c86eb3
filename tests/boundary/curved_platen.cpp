// Tests of the curved platen (boundary/platen.hpp, curvature > 0: the Brazilian test's jaws): its
// distance and normal against the circle's geometry worked by hand, the flat limit, the Hertz
// law's radius r R / (R - r), a disk in a jaw off its apex loaded along the jaw's radius by eq
// 18-19 solved by hand (mirror-symmetric, the reaction equal and opposite), the validation of the
// curvature, a Brazilian disk placed between jaws without overlap, and the energy audit's balance
// on a disk split between jaws.
#include <rockdem/boundary/platen.hpp>
#include <rockdem/lab/brazilian.hpp>
#include <rockdem/observe/energy_audit.hpp>
#include <rockdem/rockdem.hpp>

#include "support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>

namespace {

using namespace rockdem;
using rockdem_test::Ep;
using rockdem_test::Ew;
using rockdem_test::nup;
using rockdem_test::nuw;
using rockdem_test::pi;
using rockdem_test::rel;

// A jaw of radius R cupping the specimen from below: apex at the origin, normal +y, so the centre
// of its circle is (0, R).
boundary::platen jaw(double R) {
  boundary::platen w;
  w.point = vec2(0, 0);
  w.normal = vec2(0, 1);
  w.youngs_modulus = Ew;
  w.poissons_ratio = nuw;
  w.friction = 0.3;
  w.curvature = 1.0 / R;
  return w;
}

// Eq 18 solved for the force P at overlap delta, by bisection on the secant law
// delta = P / k_nn(P), k_nn = pi / (C (1/3 + ln(4 r / b))), b = sqrt(16 r C P / pi) (eq 19).
double hertz_wall_force(double delta, double r) {
  const double C = (1.0 - nup * nup) / Ep + (1.0 - nuw * nuw) / Ew;
  const auto overlap = [&](double P) {
    const double b = std::sqrt(16.0 * r / pi * C * P);
    return P * C * (1.0 / 3.0 + std::log(4.0 * r / b)) / pi;
  };
  double lo = 1e-6, hi = 1e7;
  for (int k = 0; k < 200; ++k) {
    const double mid = std::sqrt(lo * hi);
    (overlap(mid) < delta ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

}  // namespace

TEST_CASE("curved platen: distance and normal are the circle's, worked by hand") {
  const double R = 0.01;
  const boundary::platen w = jaw(R);
  CHECK(!w.flat());
  CHECK((w.centre() - vec2(0, R)).norm() < 1e-18);
  // (3, 2) mm: 8.5440037 mm from the centre (0, 10) mm.
  const vec2 x(0.003, 0.002);
  const double from_centre = std::sqrt(0.003 * 0.003 + 0.008 * 0.008);
  CHECK(rel(w.distance(x), R - from_centre) < 1e-13);
  CHECK((w.normal_at(x) - vec2(-0.003, 0.008) / from_centre).norm() < 1e-15);
  // At the apex the normal is the platen's, and the surface passes through its point.
  CHECK(std::abs(w.distance(vec2(0, 0))) < 1e-18);
  CHECK((w.normal_at(vec2(0, 0.004)) - vec2(0, 1)).norm() < 1e-15);
  // Points on the circle are on the surface, wherever they are.
  for (double t : {-1.2, -0.3, 0.5, 2.0}) {
    const vec2 on = w.centre() + R * vec2(std::sin(t), -std::cos(t));
    CHECK(std::abs(w.distance(on)) < 1e-17);
    CHECK((w.normal_at(on) - vec2(-std::sin(t), std::cos(t))).norm() < 1e-12);
  }
  // Hertz's radius: r R / (R - r) (a disk of 0.5 mm in a 10 mm jaw: 0.526316 mm); r when flat.
  CHECK(rel(w.contact_radius(0.5e-3), 0.5e-3 * R / (R - 0.5e-3)) < 1e-14);
  boundary::platen flat = w;
  flat.curvature = 0;
  CHECK(flat.flat());
  CHECK(flat.contact_radius(0.5e-3) == 0.5e-3);
  CHECK(flat.normal_at(x) == vec2(0, 1));
  CHECK(flat.distance(x) == 0.002);
  // The flat limit: a jaw of 10 km is the flat platen to within x^2 / (2 R) near the apex.
  boundary::platen wide = w;
  wide.curvature = 1e-4;
  CHECK(std::abs(wide.distance(x) - 0.002) < 1e-9);
  CHECK((wide.normal_at(x) - vec2(0, 1)).norm() < 1e-6);
}

TEST_CASE(
    "curved platen: a disk in a jaw off its apex is pushed along the jaw's radius by eq 18-19") {
  using M = model<bond::none, contact::hertz_line<contact::frictionless>, damping::none>;
  const double R = 0.072, r = 0.45e-3;
  const double r_eff = r * R / (R - r);
  const double P = 3e4;  // N/m
  // The overlap of eq 18 at P for the radius r_eff, found back by the hand bisection.
  double delta = 0;
  {
    double lo = 0, hi = 1e-5;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (hertz_wall_force(mid, r_eff) < P ? lo : hi) = mid;
    }
    delta = 0.5 * (lo + hi);
  }
  settings cfg;
  cfg.time_step = 1e-9;
  vec2 force_left, force_right;
  for (double angle : {-0.3, 0.3}) {  // rad from the apex
    CAPTURE(angle);
    const boundary::platen w = jaw(R);
    // The disk's centre on the jaw's radius through the contact, R - r + delta from the centre.
    const vec2 n(-std::sin(angle), std::cos(angle));  // the surface's normal at the contact
    const vec2 x = w.centre() - (R - r + delta) * n;
    specimen_input one;
    one.x = {x.x()};
    one.y = {x.y()};
    one.r = {r};
    auto sim = make_simulation<M>(one, {w}, {}, cfg);
    compute_loads(sim);
    const vec2 f = sim.work.load.f[0];
    CHECK(rel(f.dot(n), P) < 1e-9);
    CHECK(std::abs(f.dot(vec2(-n.y(), n.x()))) < 1e-9 * P);
    step(sim);
    CHECK((sim.st.walls[0].force + f).norm() < 1e-9 * P);
    (angle < 0 ? force_left : force_right) = f;
  }
  // Mirror images: x flips, y stays.
  CHECK(std::abs(force_left.x() + force_right.x()) < 1e-9 * P);
  CHECK(std::abs(force_left.y() - force_right.y()) < 1e-9 * P);
  // The same overlap on a flat platen gives more force: in 2D the approach grows with the
  // Hertz radius (ln(4 r / b), b ~ sqrt(r)), which is r there, not r_eff.
  CHECK(hertz_wall_force(delta, r) > P);
}

TEST_CASE("curved platen: validation names the curvature and its range") {
  boundary::platen w = jaw(0.01);
  w.curvature = -1;
  CHECK_THROWS_WITH_AS(w.validate("platen 0"), doctest::Contains("platen 0.curvature = -1"),
                       parameter_error);
  // A particle as large as the jaw's radius does not fit in it.
  using M = model<bond::none, contact::hertz_line<contact::frictionless>, damping::none>;
  specimen_input one;
  one.x = {0.0};
  one.y = {0.002};
  one.r = {0.001};
  const std::string msg =
      rockdem_test::error_message([&] { auto s = make_simulation<M>(one, {jaw(0.0008)}, {}, {}); });
  CHECK(msg.find("platen 0.curvature 1250") != std::string::npos);
  CHECK(msg.find("[0, 1000)") != std::string::npos);
  // A jaw too narrow for the disk it should hold is refused when the test is built.
  lab::disk_options o;
  o.particles = 300;
  const lab::packed_specimen pk = lab::pack_disk(o);
  boundary::platen narrow;
  narrow.curvature = 1.0 / (0.4 * o.diameter);
  CHECK_THROWS_WITH_AS(
      (void)lab::make_brazilian_test<paper_model>(pk.packing, o.diameter, {}, {}, narrow),
      doctest::Contains("platen.curvature"), parameter_error);
}

TEST_CASE("curved platen: Brazilian jaws sit on the disk's axis and touch it without overlap") {
  lab::disk_options o;
  o.particles = 400;
  const lab::packed_specimen pk = lab::pack_disk(o);
  const double D = o.diameter;
  boundary::platen shape;
  shape.curvature = 1.0 / (1.5 * 0.5 * D);  // ISRM: 1.5 times the disk's radius
  auto t = lab::make_brazilian_test<paper_model>(pk.packing, D, {}, {}, shape);
  const auto& p = t.sim.st.particles;
  for (const auto& w : t.sim.st.walls) {
    CHECK(w.point.x() == 0.5 * D);
    double gap = INFINITY;
    for (std::size_t i = 0; i < p.size(); ++i) gap = std::min(gap, w.distance(p.x[i]) - p.r[i]);
    CHECK(gap > -1e-15);
    CHECK(gap < 1e-15);
  }
  // A jaw's apex stands off the flat platen's place: a particle off the axis would touch the
  // jaw's rising sides first.
  auto f = lab::make_brazilian_test<paper_model>(pk.packing, D, {}, {}, {});
  CHECK(t.sim.st.walls[1].point.y() > f.sim.st.walls[1].point.y() - 1e-15);
  CHECK(t.sim.st.walls[0].point.y() < f.sim.st.walls[0].point.y() + 1e-15);
}

TEST_CASE("curved platen: the energy audit balances a disk split between jaws") {
  using M = paper_model;
  lab::disk_options o;
  o.particles = 300;
  const lab::packed_specimen pk = lab::pack_disk(o);
  boundary::platen shape;
  shape.curvature = 1.0 / (1.5 * 0.5 * o.diameter);
  auto t = lab::make_brazilian_test<M>(pk.packing, o.diameter, {}, {}, shape, 100);
  auto& sim = t.sim;
  observe::energy_audit<M> audit(sim, 100);
  t.rig.set_platen_velocity(sim, 0.1);
  double peak = 0;
  bool split = false;
  while (sim.st.step < 200000 && !split) {
    run(sim, 500, audit);
    const double s = t.rig.axial_stress(sim);
    peak = std::max(peak, s);
    split = peak > 1e6 && s < 0.5 * peak;
  }
  REQUIRE(split);
  const observe::energy_audit_report r = audit.report();
  MESSAGE("Brazilian disk between jaws, 300 particles, "
          << sim.st.step << " steps: W = " << r.last.platen_work << " J/m, residual "
          << r.last.residual() << ", max relative " << r.max_relative_residual);
  CHECK(r.max_relative_residual < 0.01);
  CHECK(r.last.relative_residual() < 1e-3);
  CHECK(r.last.crack_release > 0);
}
