// Hard cases of the time step (sim/time_step.hpp).
//
// - Radius ratio 10:1 in one packing (constructive packing, r 0.1-1 mm). A small disk bonded to
//   a large one turns against a shear spring with a lever d/2 much longer than its own radius:
//   its rotational stiffness over inertia, (k_s h^2 + k_theta) / I with I = m r^2 / 2, is the
//   stiffest mode of the scene. The computed bound must be below 2 / sqrt of every diagonal of
//   M^-1/2 K M^-1/2 (a Rayleigh quotient bounds omega_max^2 from below), assembled here by hand
//   from eq 9-12; at the bound the run is stable and the small disks' rotations stay of the
//   order of the strain; 10% above it an undamped run blows up, at a small disk.
// - Critical damping with explicit dashpots (damping::critical_viscous<explicit_forward>): the
//   bound (2/omega)(sqrt(1 + zeta^2) - zeta) is tight. At 0.95 and 1.0 of it a compressed,
//   shaken lattice is stable (and its energy balance closes); at 1.05 the run stops with
//   instability_error, caught while the state is still finite, and a step above the bound is
//   refused at once when it is checked.
#include <rockdem/lab/ucs.hpp>
#include <rockdem/observe/energy_audit.hpp>
#include <rockdem/rockdem.hpp>

#include "support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace rockdem;

constexpr double W = 0.012, H = 0.024;  // m

specimen::packing wide_packing() {
  return specimen::pack(specimen::rectangle{W, H}, specimen::packing_params{0.1e-3, 1.0e-3, 3});
}

// The particle named in an instability message ("... particle N moved ...").
std::size_t worst_particle(const std::string& msg) {
  const auto at = msg.find("particle ");
  return at == std::string::npos ? std::size_t(-1)
                                 : std::strtoul(msg.c_str() + at + 9, nullptr, 10);
}

}  // namespace

TEST_CASE("radius ratio 10:1: the bound covers the small disks' rotation, which stays bounded") {
  using M = paper_model;
  const specimen::packing pk = wide_packing();
  const auto [rmin, rmax] = std::minmax_element(pk.r.begin(), pk.r.end());
  CHECK(*rmax / *rmin > 9.5);
  settings cfg;
  cfg.time_step_fraction = 1.0;  // at the bound
  auto t = lab::make_compression_test<M>(pk, W, H, {}, cfg, {}, 100);
  auto& sim = t.sim;
  const auto& p = sim.st.particles;
  const std::size_t n = p.size();

  // Diagonals of M^-1/2 K M^-1/2 from the bonds alone (contacts only add), eq 9-12 by hand.
  std::vector<double> Axx(n, 0), Ayy(n, 0), Att(n, 0);
  for (const auto& bd : sim.st.bonds) {
    const rockdem_test::hand_beam k(rockdem_test::Ep, rockdem_test::nup, p.r[bd.a], p.r[bd.b]);
    const vec2 dx = p.x[bd.b] - p.x[bd.a];
    const double h = 0.5 * dx.norm();
    const vec2 nn = dx.normalized();
    for (const index_t i : {bd.a, bd.b}) {
      const double m = rockdem_test::disk_mass(p.r[i]), I = rockdem_test::disk_inertia(p.r[i]);
      Axx[i] += (k.kn * nn.x() * nn.x() + k.ks * nn.y() * nn.y()) / m;
      Ayy[i] += (k.kn * nn.y() * nn.y() + k.ks * nn.x() * nn.x()) / m;
      Att[i] += (k.ks * h * h + k.kt) / I;
    }
  }
  double largest = 0;
  std::size_t stiffest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = std::max({Axx[i], Ayy[i], Att[i]});
    if (a > largest) largest = a, stiffest = i;
  }
  const time_step_report rep = stable_time_step(sim);
  MESSAGE(n << " disks, r " << *rmin << " - " << *rmax << " m; bound " << rep.bound
            << " s; 2/sqrt(largest diagonal) " << 2 / std::sqrt(largest) << " s, disk of r "
            << p.r[stiffest] << " m, rotational " << (Att[stiffest] == largest));
  CHECK(rep.bound <= 2 / std::sqrt(largest));
  CHECK(p.r[stiffest] < 0.2e-3);                    // a small disk,
  CHECK(Att[stiffest] == largest);                  // turning
  CHECK(rep.bound > 0.8 * 2 / std::sqrt(largest));  // and the bound is not far below it

  // At the bound, 0.05 m/s for 20000 steps: stable, small rotations of the small disks.
  t.rig.set_platen_velocity(sim, 0.05);
  double turn = 0, spin = 0;
  for (int k = 0; k < 40; ++k) {
    run(sim, 500);
    for (std::size_t i = 0; i < n; ++i)
      if (p.r[i] < 0.2e-3) {
        turn = std::max(turn, std::abs(p.rot.theta[i]));
        spin = std::max(spin, std::abs(p.rot.omega[i]) * sim.dt);
      }
  }
  const double strain = t.rig.axial_strain(sim);
  MESSAGE("axial strain " << strain << ": small disks turned at most " << turn << " rad, at most "
                          << spin << " rad in a step");
  CHECK(rockdem_test::state_is_finite(sim));
  CHECK(strain > 1e-4);
  CHECK(turn < 5 * strain);  // rotations of the order of the strain, not spinning
  CHECK(spin < 1e-6);
}

TEST_CASE("radius ratio 10:1 undamped: stable at the bound, unstable 10% above at a small disk") {
  using M = model<bond::timoshenko_beam, contact::hertz_line<>, damping::none>;
  const specimen::packing pk = wide_packing();
  for (const double fraction : {1.0, 1.1}) {
    CAPTURE(fraction);
    settings cfg;
    cfg.check_time_step = false;
    auto t = lab::make_compression_test<M>(pk, W, H, {}, cfg, {}, 100);
    t.sim.dt = fraction * stable_time_step(t.sim).bound;
    t.rig.set_platen_velocity(t.sim, 0.05);
    for (auto& w : t.sim.st.particles.rot.omega) w = 1e-3;  // a little spin to seed every mode
    std::string error;
    try {
      run(t.sim, 10000);
    } catch (const instability_error& e) {
      error = e.what();
    }
    if (fraction == 1.0) {
      CHECK(error.empty());
    } else {
      MESSAGE(error);
      REQUIRE(!error.empty());
      CHECK(rockdem_test::state_is_finite(t.sim));
      const std::size_t i = worst_particle(error);
      REQUIRE(i < t.sim.st.particles.size());
      CHECK(t.sim.st.particles.r[i] < 0.2e-3);  // the mode that limits is a small disk's
    }
  }
}

namespace {

using explicit_model = model<bond::timoshenko_beam, contact::hertz_line<>,
                             damping::critical_viscous<damping::explicit_forward>>;

// A bonded 16 x 16 lattice (disk spacing 1 mm) between platens, shaken and compressed at
// `fraction` of the computed bound for `steps` steps; returns the instability message ("" if
// stable) and the audit's balance.
std::string shake_explicit(double fraction, std::uint64_t steps, observe::energy_balance& e,
                           bool& finite) {
  using M = explicit_model;
  auto in = rockdem_test::triangular_lattice(16, 16, 1e-3, 0.1, 3, true);
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < in.r.size(); ++i)
    lo = std::min(lo, in.y[i] - in.r[i]), hi = std::max(hi, in.y[i] + in.r[i]);
  boundary::platen bottom, top;
  bottom.point = vec2(0, lo);
  top.point = vec2(0, hi);
  top.normal = vec2(0, -1);
  laws<M> law;
  law.bond.tensile_strength = 1e30;  // unbreakable: the test is about the integrator
  law.bond.shear_strength = 1e30;
  settings cfg;
  cfg.check_time_step = false;
  auto sim = make_simulation<M>(in, {bottom, top}, law, cfg);
  sim.dt = fraction * stable_time_step(sim).bound;
  sim.st.walls[1].velocity = vec2(0, -0.2);
  rockdem_test::random_velocities(sim, 1e-3, 1.0, 7);
  observe::energy_audit<M> audit(sim, 100);
  std::string error;
  try {
    run(sim, steps, audit);
  } catch (const instability_error& x) {
    error = x.what();
  }
  e = audit.points().back();
  finite = rockdem_test::state_is_finite(sim);
  return error;
}

}  // namespace

TEST_CASE(
    "critical damping, explicit dashpots: stable at 0.95 and 1.0 of the bound, caught at 1.05") {
  for (const double fraction : {0.95, 1.0}) {
    CAPTURE(fraction);
    observe::energy_balance e;
    bool finite = false;
    const std::string error = shake_explicit(fraction, 20000, e, finite);
    CHECK(error.empty());
    CHECK(finite);
    // The dashpots dissipate what they should: the balance closes.
    const double scale = e.platen_work + e.initial;
    MESSAGE("explicit dashpots at " << fraction << " of the bound: W " << e.platen_work
                                    << ", damping " << e.damping << ", residual "
                                    << e.residual() / scale << " of W + E0");
    CHECK(e.damping > 0);
    CHECK(std::abs(e.residual()) < 1e-3 * scale);
  }
  observe::energy_balance e;
  bool finite = false;
  const std::string error = shake_explicit(1.05, 20000, e, finite);
  MESSAGE("at 1.05 of the bound: " << error);
  CHECK(error.find("unstable run at step") != std::string::npos);
  CHECK(error.find("radii in one step (limit max_relative_move") != std::string::npos);
  CHECK(error.find("non-finite") == std::string::npos);
  CHECK(finite);

  // Asked for explicitly, a step above the bound is refused before any step, by name.
  using M = explicit_model;
  auto sim = make_simulation<M>(rockdem_test::triangular_lattice(4, 4, 1e-3, 0.0, 1), {}, {}, {});
  const double bound = stable_time_step(sim).bound;
  CHECK_NOTHROW(set_time_step(sim, 0.999 * bound));
  CHECK_THROWS_WITH_AS(set_time_step(sim, 1.05 * bound), doctest::Contains("time_step = "),
                       parameter_error);
}
