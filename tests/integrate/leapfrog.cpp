// Tests of the leapfrog integrator (integrate/leapfrog.hpp) on its own, with forces written in the
// test: the measured order of convergence equals the declared order (translation and rotation),
// exactness for a constant force, the semi-implicit block solve against its defining equation,
// Cundall's local damping, and the instability report.
#include "rockdem/integrate/leapfrog.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

namespace {

using rockdem::damping_block;
using rockdem::loads;
using rockdem::particle_store;
using rockdem::vec2;
using rockdem::integrate::leapfrog;

particle_store<true> one_particle(double m, double I, double r) {
  particle_store<true> p;
  p.x = {vec2(0, 0)};
  p.v = {vec2(0, 0)};
  p.r = {r};
  p.inv_mass = {1 / m};
  p.rot.theta = {0.0};
  p.rot.omega = {0.0};
  p.rot.inv_inertia = {1 / I};
  return p;
}

// A particle on a linear spring (k) with a torsional spring (kt), from x = x0, theta = th0 at rest
// at t = 0, integrated to T. The leapfrog velocity is the half-step one, so it starts at the exact
// v(-dt/2) (starting from v = 0 would cost an O(dt) phase error: first order). Returns the largest
// error of x and theta at T, relative to the amplitudes.
double oscillator_error(double dt, double T) {
  const double m = 2.0, I = 0.5, k = 8.0, kt = 4.5;  // omega = 2 and 3 rad/s
  const double w = std::sqrt(k / m), wt = std::sqrt(kt / I);
  const double x0 = 0.3, th0 = -0.2;
  auto p = one_particle(m, I, 1.0);
  p.x[0] = vec2(x0, 0);
  p.rot.theta[0] = th0;
  p.v[0] = vec2(x0 * w * std::sin(w * dt / 2), 0);  // v(t) = -x0 w sin(w t) at t = -dt/2
  p.rot.omega[0] = th0 * wt * std::sin(wt * dt / 2);
  loads<true, false> l;
  const auto n = static_cast<long>(std::llround(T / dt));
  for (long s = 0; s < n; ++s) {
    l.reset(1);
    l.f[0] = -k * p.x[0];
    l.torque[0] = -kt * p.rot.theta[0];
    leapfrog::advance(p, l, dt, 0.0);
  }
  const double t = n * dt;
  const double ex = std::abs(p.x[0].x() - x0 * std::cos(w * t)) / x0;
  const double et = std::abs(p.rot.theta[0] - th0 * std::cos(wt * t)) / std::abs(th0);
  return std::max(ex, et);
}

}  // namespace

TEST_CASE("leapfrog: measured order of convergence equals the declared order (2)") {
  static_assert(leapfrog::order == 2);
  const double T = 10.0;
  double prev = oscillator_error(0.01, T);
  for (double dt : {0.005, 0.0025, 0.00125}) {
    const double e = oscillator_error(dt, T);
    const double order = std::log2(prev / e);
    MESSAGE("leapfrog: dt = " << dt << ", error " << e << ", measured order " << order);
    CHECK(order == doctest::Approx(leapfrog::order).epsilon(0.02));
    prev = e;
  }
}

TEST_CASE("leapfrog: exact for a constant force, in translation and rotation") {
  auto p = one_particle(3.0, 0.25, 1.0);
  const vec2 F(1.5, -0.6);
  const double tq = 0.2, dt = 0.125;  // binary fractions: exact in doubles up to rounding
  const vec2 v0(0.3, 0.1);
  const double w0 = -0.4;
  // v(-dt/2) of the exact motion x = v0 t + F t^2/(2m).
  p.v[0] = v0 - (dt / 2) * F / 3.0;
  p.rot.omega[0] = w0 - (dt / 2) * tq / 0.25;
  loads<true, false> l;
  for (int s = 0; s < 64; ++s) {
    l.reset(1);
    l.f[0] = F;
    l.torque[0] = tq;
    leapfrog::advance(p, l, dt, 0.0);
  }
  const double t = 64 * dt;
  CHECK((p.x[0] - (v0 * t + F * t * t / (2 * 3.0))).norm() < 1e-13);
  CHECK(std::abs(p.rot.theta[0] - (w0 * t + tq * t * t / (2 * 0.25))) < 1e-13);
  // The stored velocity is the half-step one: v(t - dt/2).
  CHECK((p.v[0] - (v0 + (t - dt / 2) * F / 3.0)).norm() < 1e-13);
}

TEST_CASE("leapfrog: semi-implicit damping solves (M + 2 dt B) (u' - u) = dt F") {
  const double m = 2.5, I = 0.3, dt = 0.01;
  SUBCASE("with rotation: a full 3x3 block") {
    auto p = one_particle(m, I, 1.0);
    p.v[0] = vec2(0.7, -0.2);
    p.rot.omega[0] = 1.3;
    loads<true, true> l;
    l.reset(1);
    l.f[0] = vec2(0.4, 1.1);
    l.torque[0] = -0.25;
    // B = sum of c g g^T over two dashpots (a positive semi-definite block), added through the
    // same call the engine uses.
    l.add_block(0, 40.0, vec2(0.6, 0.8), -0.3);
    l.add_block(0, 25.0, vec2(-0.8, 0.6), 0.45);
    const damping_block b = l.block[0];
    const Eigen::Vector3d u0(0.7, -0.2, 1.3);
    Eigen::Matrix3d Mb;
    Mb << b.xx, b.xy, b.xw, b.xy, b.yy, b.yw, b.xw, b.yw, b.ww;
    const Eigen::Matrix3d Md = Eigen::Vector3d(m, m, I).asDiagonal().toDenseMatrix();
    const Eigen::Matrix3d A = Md + 2 * dt * Mb;
    const Eigen::Vector3d rhs = dt * Eigen::Vector3d(0.4, 1.1, -0.25);
    leapfrog::advance(p, l, dt, 0.0);
    const Eigen::Vector3d u1(p.v[0].x(), p.v[0].y(), p.rot.omega[0]);
    CHECK((A * (u1 - u0) - rhs).norm() < 1e-13 * rhs.norm());
    CHECK((u1 - u0).norm() > 1e-3);  // the dashpots did act
    // Positions follow the new velocity.
    CHECK((p.x[0] - dt * p.v[0]).norm() < 1e-16);
    CHECK(std::abs(p.rot.theta[0] - dt * p.rot.omega[0]) < 1e-16);
  }
  SUBCASE("without rotation: a 2x2 block") {
    particle_store<false> p;
    p.x = {vec2(0, 0)};
    p.v = {vec2(-0.5, 0.9)};
    p.r = {1.0};
    p.inv_mass = {1 / m};
    loads<false, true> l;
    l.reset(1);
    l.f[0] = vec2(2.0, -1.0);
    l.add_block(0, 60.0, vec2(0.6, 0.8), 0.0);
    const damping_block b = l.block[0];
    Eigen::Matrix2d A;
    A << m + 2 * dt * b.xx, 2 * dt * b.xy, 2 * dt * b.xy, m + 2 * dt * b.yy;
    const Eigen::Vector2d rhs = dt * Eigen::Vector2d(2.0, -1.0);
    leapfrog::advance(p, l, dt, 0.0);
    const Eigen::Vector2d du = Eigen::Vector2d(p.v[0].x(), p.v[0].y()) - Eigen::Vector2d(-0.5, 0.9);
    CHECK((A * du - rhs).norm() < 1e-13 * rhs.norm());
  }
}

TEST_CASE("leapfrog: Cundall's local damping reduces each component by alpha |F| against v") {
  auto p = one_particle(2.0, 0.5, 1.0);
  p.v[0] = vec2(1.0, -1.0);
  p.rot.omega[0] = 2.0;
  loads<true, false> l;
  l.reset(1);
  l.f[0] = vec2(2.0, 2.0);
  l.torque[0] = -1.0;
  const double dt = 0.1, alpha = 0.7;
  leapfrog::advance(p, l, dt, alpha);
  // x: F = 2 along v_x > 0 -> 2 - 1.4; y: F = 2 against v_y < 0 -> 2 + 1.4; torque -1 against
  // omega > 0 -> -1 - 0.7.
  CHECK(p.v[0].x() == doctest::Approx(1.0 + dt * 0.6 / 2.0));
  CHECK(p.v[0].y() == doctest::Approx(-1.0 + dt * 3.4 / 2.0));
  CHECK(p.rot.omega[0] == doctest::Approx(2.0 + dt * -1.7 / 0.5));
}

TEST_CASE("leapfrog: the update report flags large moves and non-finite states") {
  particle_store<true> p = one_particle(1.0, 1.0, 0.5);
  p.x.push_back(vec2(1, 0));
  p.v.push_back(vec2(3, 4));
  p.r.push_back(0.25);
  p.inv_mass.push_back(1.0);
  p.rot.theta.push_back(0);
  p.rot.omega.push_back(0.5);
  p.rot.inv_inertia.push_back(1.0);
  loads<true, false> l;
  l.reset(2);
  const double dt = 0.01;
  auto rep = leapfrog::advance(p, l, dt, 0.0);
  CHECK(rep.finite);
  CHECK(rep.worst == 1);
  CHECK(rep.max_relative_move == doctest::Approx(dt * 5.0 / 0.25 + dt * 0.5));
  l.reset(2);
  l.f[0] = vec2(std::numeric_limits<double>::quiet_NaN(), 0);
  rep = leapfrog::advance(p, l, dt, 0.0);
  CHECK_FALSE(rep.finite);
  CHECK(rep.worst == 0);
  l.reset(2);
  p.v[0] = vec2(0, 0);
  p.x[0] = vec2(0, 0);
  l.torque[1] = std::numeric_limits<double>::infinity();
  rep = leapfrog::advance(p, l, dt, 0.0);
  CHECK_FALSE(rep.finite);
  CHECK(rep.worst == 1);
}
