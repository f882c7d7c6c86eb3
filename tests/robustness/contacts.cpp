// Hard cases of the contact law (eq 16-19).
//
// - A platen a thousand times stiffer than soft particles, and the paper's steel platens on rock
//   (Table 2: E_w 200 GPa, nu_w 0.3 against E_p 146 GPa, nu_p 0.2): a disk squeezed between two
//   platens carries the same force on both, with the overlap of eq 18-19 written out by hand
//   from the paper (k_nn = pi / (C (1/3 + ln(4 r / b))), b^2 = 16 r C P / pi,
//   C = (1 - nu_p^2)/E_p + (1 - nu_w^2)/E_w), and the time-step bound is 2 / omega of the
//   hand-assembled 3 x 3 stiffness with the tangent dP/d delta of that curve, the platen's
//   modulus included.
// - The step is fixed when the scene is built, from the contacts' tangent at that state (at
//   least at an overlap of 1e-3 radii). A Hertz contact stiffens as it loads, so an unbonded,
//   undamped disk squeezed by platens outgrows it: the known limit is recorded below
//   (may_fail), and when it happens the run stops with a clear instability_error, never NaN.
// - Near zero force (the ln P of delta = alpha P (beta - gamma ln P) as P -> 0): forces, secant
//   stiffnesses, dashpot coefficients and energies stay finite and positive down to the
//   smallest double, and equal the paper's eq 16-17 by hand.
// - At the edge of validity (P* = exp(beta/gamma - 1), where d delta/dP = 0; on a platen it is
//   reached at an overlap of exp(-1/3)/2 = 0.358 radii whatever the moduli): a platen driven
//   into a disk stops the run with the error naming the overlap and P*, state finite.
#include <rockdem/rockdem.hpp>

#include "support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace {

using namespace rockdem;
using rockdem_test::pi;
using rockdem_test::rel;

constexpr double r = 1e-3;  // disk radius, m

// Eq 18-19 as printed: the overlap of a disk on a plate under the force P (N/m).
double wall_overlap_by_hand(double P, double C) {
  const double b = std::sqrt(16.0 * r * C * P / pi);                   // eq 19
  const double k_nn = pi / (C * (1.0 / 3.0 + std::log(4.0 * r / b)));  // eq 18
  return P / k_nn;
}
// Its inverse by bisection on [0, P*) and its tangent dP/d delta by central differences.
double wall_force_by_hand(double delta, double C) {
  double lo = 0, hi = 1.0;
  while (wall_overlap_by_hand(hi, C) < delta) hi *= 2;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (wall_overlap_by_hand(mid, C) < delta ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
double wall_tangent_by_hand(double P, double C) {
  const double h = 1e-5 * P;
  return 2 * h / (wall_overlap_by_hand(P + h, C) - wall_overlap_by_hand(P - h, C));
}

// One disk at the origin touching two platens (y = -r and y = r), of the given materials.
template <class M>
simulation<M> squeezed_disk(double Ep, double Ew, double nuw, const settings& s) {
  specimen_input in;
  in.x = {0.0};
  in.y = {0.0};
  in.r = {r};
  boundary::platen bottom, top;
  bottom.point = vec2(0, -r);
  bottom.normal = vec2(0, 1);
  top.point = vec2(0, r);
  top.normal = vec2(0, -1);
  bottom.youngs_modulus = top.youngs_modulus = Ew;
  bottom.poissons_ratio = top.poissons_ratio = nuw;
  laws<M> law;
  law.contact.youngs_modulus = Ep;
  if constexpr (M::has_bonds) law.bond.youngs_modulus = Ep;
  return make_simulation<M>(in, {bottom, top}, law, s);
}

// The stable bound of the disk between the two platens, by hand: each platen adds k along its
// normal and k along (t, -l) (the estimate's tangential term), t = perp(n), l = r - delta. With
// the platens' normals opposite the x-theta coupling cancels: omega^2 = max(2 k / m, 2 k l^2 / I).
double bound_by_hand(double k, double delta, double m, double I) {
  const double l = r - delta;
  return 2.0 / std::sqrt(std::max(2 * k / m, 2 * k * l * l / I));
}

struct materials {
  std::string name;
  double Ep, Ew, nuw;
};

}  // namespace

TEST_CASE("a disk squeezed between platens: eq 18-19 with the platen's modulus, and its step") {
  using M = paper_model;
  const double nup = 0.2;
  for (const materials& c : {materials{"platen 1000 x stiffer than the particle", 1e9, 1e12, 0.3},
                             materials{"the paper's steel on rock", 146e9, 200e9, 0.3}}) {
    settings s;
    s.time_step_fraction = 1.0;  // at the computed bound
    auto sim = squeezed_disk<M>(c.Ep, c.Ew, c.nuw, s);
    const auto& p = sim.st.particles;
    const double m = p.mass(0), I = 1.0 / p.rot.inv_inertia[0];
    const double C = (1 - nup * nup) / c.Ep + (1 - c.nuw * c.nuw) / c.Ew;  // eq 18
    // At the build the disk only touches: the estimate counts the contact at 1e-3 r.
    const double P_ref = wall_force_by_hand(1e-3 * r, C);
    CHECK(rel(sim.dt, bound_by_hand(wall_tangent_by_hand(P_ref, C), 1e-3 * r, m, I)) < 1e-6);
    // The wall's modulus is in it: with a platen as soft as the particle the step is longer.
    const double C_soft = (1 - nup * nup) / c.Ep + (1 - c.nuw * c.nuw) / c.Ep;
    CHECK(sim.dt <
          0.99 * bound_by_hand(wall_tangent_by_hand(wall_force_by_hand(1e-3 * r, C_soft), C_soft),
                               1e-3 * r, m, I));

    // Squeeze by 2% of the radius at 0.05 m/s, then hold and let the dashpots settle it.
    sim.st.walls[1].velocity = vec2(0, -0.05);
    run(sim, static_cast<std::uint64_t>(2e-2 * r / (0.05 * sim.dt)));
    sim.st.walls[1].velocity = vec2(0, 0);
    run(sim, 20000);
    const double d_top = r - sim.st.walls[1].distance(p.x[0]);
    const double d_bottom = r - sim.st.walls[0].distance(p.x[0]);
    const double P = sim.st.walls[1].force.y();
    MESSAGE(c.name << ": overlap " << d_top / r << " r, force " << P << " N/m, step " << sim.dt
                   << " s");
    CHECK(rel(d_top, d_bottom) < 1e-9);                     // symmetric
    CHECK(rel(-sim.st.walls[0].force.y(), P) < 1e-9);       // force balance
    CHECK(rel(wall_overlap_by_hand(P, C), d_top) < 1e-9);   // eq 18-19
    CHECK(std::abs(sim.st.walls[1].force.x()) < 1e-9 * P);  // no shear
    // The bound now, with the loaded contact's tangent.
    const time_step_report rep = stable_time_step(sim);
    CHECK(rel(rep.bound, bound_by_hand(wall_tangent_by_hand(P, C), d_top, m, I)) < 1e-6);
    CHECK(rockdem_test::state_is_finite(sim));
  }
}

namespace {

using undamped_granular = model<bond::none, contact::hertz_line<>, damping::none>;

// Squeeze an unbonded, undamped disk at the default step (0.8 of the bound at the build) by up
// to `depth` of the platen travel; true if it stays stable. `bound_loaded` gets the bound of the
// loaded state just before the end or the failure.
bool squeeze_undamped(double depth, double& dt, double& bound_loaded, double& overlap,
                      std::string& error) {
  auto sim = squeezed_disk<undamped_granular>(1e9, 1e12, 0.3, settings{});
  dt = sim.dt;
  sim.st.walls[1].velocity = vec2(0, -0.05);
  const auto steps = static_cast<std::uint64_t>(depth / (0.05 * sim.dt));
  try {
    for (std::uint64_t k = 0; k < steps; ++k) {
      if (k % 100 == 0) {
        bound_loaded = stable_time_step(sim).bound;
        overlap = r - sim.st.walls[1].distance(sim.st.particles.x[0]);
      }
      step(sim);
    }
  } catch (const instability_error& e) {
    error = e.what();
    CHECK(rockdem_test::state_is_finite(sim));  // caught before anything turned NaN
    return false;
  }
  return true;
}

}  // namespace

TEST_CASE("a stiffening contact outgrows the step of the build: the run stops with a clear error") {
  double dt = 0, bound = 0, overlap = 0;
  std::string error;
  const bool stable = squeeze_undamped(0.2 * r, dt, bound, overlap, error);
  MESSAGE("undamped disk (E_p 1 GPa) between 1000 GPa platens at 0.8 of the build's bound: "
          << (stable ? "stable" : "unstable") << "; step " << dt << " s, bound of the loaded state "
          << bound << " s at an overlap of " << overlap / r << " r; " << error);
  // The Hertz tangent grows with the load: the loaded state's bound falls below the step in use.
  CHECK(bound < dt);
  if (!stable) {
    CHECK(error.find("unstable run at step") != std::string::npos);
    CHECK(error.find("reduce the time step") != std::string::npos);
  }
}

TEST_CASE("known limit: the step is not revised as contacts stiffen" * doctest::may_fail()) {
  // Fails today: at 0.8 of the bound computed at the build, the disk goes unstable at an
  // overlap of about 10% of its radius, where the loaded contact's bound is 0.78 of the step
  // (the critically damped paper model stays stable there).
  double dt = 0, bound = 0, overlap = 0;
  std::string error;
  CHECK(squeeze_undamped(0.2 * r, dt, bound, overlap, error));
}

TEST_CASE("Hertz contacts at zero and near-zero force: finite, positive, eq 16-17 by hand") {
  const contact::hertz_line<> law;  // Table 2: E_p 146 GPa, nu_p 0.2, mu 0.5
  const double E = law.youngs_modulus, nu = law.poissons_ratio;
  const double r1 = 0.5e-3, r2 = 0.3e-3;
  const damping::critical_viscous<> dmp;
  const double mij = damping::pair_mass(rockdem_test::disk_mass(r1), rockdem_test::disk_mass(r2));
  auto s = law.make_state(r1, r2);

  // Exactly touching: nothing, and no NaN from ln 0.
  contact::force f0 = law.update(s, 0.0, 1.0, 1e-8);
  CHECK(f0.fn == 0);
  CHECK(f0.kn == 0);
  CHECK(f0.fs == 0);
  CHECK(law.strain_energy(s, 0.0) == 0);
  CHECK(law.tangent_stiffness(s, 0.0) == 0);

  double previous_secant = 0;
  for (const double delta :
       {5e-324, 1e-300, 1e-200, 1e-100, 1e-50, 1e-30, 1e-20, 1e-15, 1e-12, 1e-9, 1e-6}) {
    CAPTURE(delta);
    auto st = law.make_state(r1, r2);
    const contact::force f = law.update(st, delta, 0.0, 1e-8);
    REQUIRE(std::isfinite(f.fn));
    REQUIRE(std::isfinite(f.kn));
    CHECK(f.fn > 0);
    CHECK(f.kn > previous_secant);  // the secant stiffens with the load, from 0
    previous_secant = f.kn;
    // Eq 16-17 by hand at the force found (b from eq 17; fine in doubles even at P ~ 1e-310).
    const double P = f.fn;
    const double b = std::sqrt(32 * (1 - nu * nu) / (pi * E) * r1 * r2 / (r1 + r2) * P);
    const double k_nn =
        pi * E / (2 * (1 - nu * nu) * (2.0 / 3 + std::log(4 * r1 / b) + std::log(4 * r2 / b)));
    if (delta > 1e-300) CHECK(rel(f.kn, k_nn) < 1e-12);  // at 5e-324 b^2 itself underflows
    // Dashpot (eq 22) and tangent finite, energy between 0 and P delta / 2 (a stiffening law).
    CHECK(std::isfinite(dmp.coefficient(mij, f.kn)));
    const double k_t = law.tangent_stiffness(st, delta);
    CHECK(std::isfinite(k_t));
    CHECK(k_t >= f.kn);
    const double U = law.strain_energy(st, delta);
    CHECK(U >= 0);
    CHECK(U <= 0.5 * P * delta * (1 + 1e-12));
  }

  // The closed-form energy is the integral of P d delta (eq 16-19 by Simpson's rule).
  for (const double delta : {1e-12, 1e-9, 1e-6}) {
    CAPTURE(delta);
    auto st = law.make_state(r1, r2);
    const int n = 2000;
    double integral = 0;
    for (int k = 0; k <= n; ++k) {
      auto q = st;
      const double w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
      integral += w * law.update(q, delta * k / n, 0.0, 0.0).fn;
    }
    integral *= delta / (3.0 * n);
    CHECK(rel(law.strain_energy(st, delta), integral) < 1e-6);
  }
}

TEST_CASE("two touching, unbonded disks barely overlapping: the engine stays finite") {
  using M = model<bond::none, contact::hertz_line<>, damping::critical_viscous<>>;
  for (const double delta : {0.0, 1e-300, 1e-30, 1e-15}) {
    CAPTURE(delta);
    auto sim = make_simulation<M>(rockdem_test::pair_input(0.5e-3, 0.3e-3, 0.8e-3 - delta, false),
                                  {}, {}, {});
    CHECK(std::isfinite(sim.dt));
    CHECK(sim.dt > 0);
    const double stored = contact_energy(sim);
    run(sim, 100);
    CHECK(rockdem_test::state_is_finite(sim));
    // Whatever moves was stored in the overlap (the centred kinetic energy is within a step's
    // work of the half-step one).
    CHECK(kinetic_energy(sim) <= stored * (1 + 1e-6));
    CHECK(sim.st.particles.v[1].x() - sim.st.particles.v[0].x() >= 0);  // pushed apart
  }
}

TEST_CASE("at the edge of validity of eq 16-19 the run stops with a clear error, not NaN") {
  using M = paper_model;
  for (const double Ep : {146e9, 1e9}) {
    CAPTURE(Ep);
    auto sim = squeezed_disk<M>(Ep, 200e9, 0.3, settings{});
    const auto curve = contact::disk_wall_curve(Ep, 0.2, 200e9, 0.3, r);
    // The edge on a platen: 0.358 radii whatever the moduli (exp(-1/3) / 2).
    CHECK(rel(curve.max_overlap(), std::exp(-1.0 / 3) / 2 * r) < 1e-12);
    sim.st.walls[1].velocity = vec2(0, -10.0);  // drive the platen into the disk
    double largest = 0;
    std::string error;
    try {
      for (int k = 0; k < 100000; ++k) {
        step(sim);
        largest = std::max(largest, sim.st.walls[1].force.y());
      }
    } catch (const instability_error& e) {
      error = e.what();
    }
    MESSAGE("E_p " << Ep << ": " << error);
    CHECK(error.find("exceeds the maximum overlap") != std::string::npos);
    CHECK(error.find("outside their validity") != std::string::npos);
    CHECK(rockdem_test::state_is_finite(sim));
    CHECK(largest > 0.5 * curve.max_force());  // loaded close to P*, never beyond it
    CHECK(largest <= curve.max_force());
  }
  // Two disks built overlapping beyond the edge: refused when the step is estimated.
  using G = model<bond::none, contact::hertz_line<>, damping::none>;
  const double d = 0.6e-3 * (1 - 0.75);  // overlap 0.75 (r1 + r2) > exp(-1/3) (r1 + r2)
  CHECK_THROWS_WITH_AS(
      make_simulation<G>(rockdem_test::pair_input(0.3e-3, 0.3e-3, d, false), {}, {}, {}),
      doctest::Contains("outside their validity"), instability_error);
}
