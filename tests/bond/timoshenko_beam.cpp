// Tests of the three-spring Timoshenko bond (bond/timoshenko_beam.hpp): the stiffnesses of eq 4-5
// and 9-12 for unequal radii computed by hand, the spring updates of eq 1-3 (normal in total
// form, shear and moment in rate form), the stored energy, the breakage thresholds of section
// 2.2 (criteria 1 and 2) with the stresses of eq 13-14, and the bond records the engine builds.
#include "rockdem/bond/timoshenko_beam.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

namespace {

using namespace rockdem_test;
using rockdem::bond::break_criterion;
using rockdem::bond::crack_mode;
using rockdem::bond::kinematics;
using rockdem::bond::timoshenko_beam;

// Unequal radii over the paper's range (0.3-0.6 mm) and beyond it.
constexpr double radius_pairs[][2] = {
    {0.3e-3, 0.6e-3}, {0.6e-3, 0.3e-3}, {0.37e-3, 0.52e-3}, {0.5e-3, 0.5e-3}, {1.0, 0.25}};

}  // namespace

TEST_CASE("timoshenko_stiffness: eq 4-5 and 9-12 by hand, unequal radii") {
  for (const auto& rr : radius_pairs) {
    const double ra = rr[0], rb = rr[1];
    CAPTURE(ra);
    CAPTURE(rb);
    const hand_beam h(Ep, nup, ra, rb);
    const auto s = rockdem::bond::timoshenko_stiffness(Ep, nup, kappa, ra, rb);
    CHECK(rel(s.length, h.L) < 1e-15);
    CHECK(rel(s.diameter, h.D) < 1e-15);
    CHECK(rel(s.area, h.A) < 1e-15);
    CHECK(rel(s.inertia, h.I) < 1e-14);
    CHECK(rel(s.phi, h.phi) < 1e-14);
    CHECK(rel(s.kn, h.kn) < 1e-14);
    CHECK(rel(s.ks, h.ks) < 1e-14);
    CHECK(rel(s.ktheta, h.kt) < 1e-14);
  }
  // Closed forms for equal radii r: L = D = 2r, so kn = E, phi = E/(G kappa) = 2 (1 + nu)/kappa
  // = 2.88, ks = E/(1 + phi), ktheta = E (2r)^2/12. They fail if A or I were taken for a circular
  // section or for a 3D beam.
  const double r = 0.45e-3;
  const auto s = rockdem::bond::timoshenko_stiffness(Ep, nup, kappa, r, r);
  CHECK(rel(s.kn, Ep) < 1e-14);
  CHECK(rel(s.phi, 2.88) < 1e-14);
  CHECK(rel(s.ks, Ep / 3.88) < 1e-14);
  CHECK(rel(s.ktheta, Ep * 4.0 * r * r / 12.0) < 1e-14);
}

TEST_CASE("timoshenko_beam: state of a new bond and its stiffness accessors") {
  const timoshenko_beam law{};  // defaults: Table 2, Case 1
  CHECK(law.youngs_modulus == Ep);
  CHECK(law.poissons_ratio == nup);
  CHECK(law.tensile_strength == sigma_c);
  CHECK(law.shear_strength == tau_c);
  for (const auto& rr : radius_pairs) {
    const double ra = rr[0], rb = rr[1];
    const hand_beam h(Ep, nup, ra, rb);
    const double d0 = 1.01 * (ra + rb);  // bonded with a gap: L is still ra + rb (eq 4)
    const auto st = law.make_state(ra, rb, d0);
    // kn and D are stored as float (rounding <= 2^-24 = 6.0e-8); ks = kappa kn^3 / (kappa E^2 +
    // 2 (1 + nu) kn^2) and ktheta = kn D^2 / 12 are derived from them, so their rounding is at
    // most three float roundings (d ln ks / d ln kn lies in [1, 3]).
    CHECK(rel(timoshenko_beam::normal_stiffness(st), h.kn) < 6.0e-8);
    CHECK(rel(law.shear_stiffness(st), h.ks) < 1.8e-7);
    CHECK(rel(timoshenko_beam::rotational_stiffness(st), h.kt) < 1.8e-7);
    CHECK(rel(st.diameter, h.D) < 6.0e-8);
    // And the derivation of ks is eq 10 itself: with the stored kn and D taken as exact (D / L =
    // kn / E) it agrees with the beam formula to double precision.
    const double L = ra + rb, q = st.kn / Ep;
    const hand_beam exact(Ep, nup, 0.5 * L, 0.5 * L);  // D = L: phi and ks of equal disks
    CHECK(rel(law.shear_stiffness(st), st.kn * q * q / (1.0 + exact.phi * q * q)) < 1e-14);
    CHECK(st.d0 == d0);
    CHECK(st.fs == 0.0);
    CHECK(st.m == 0.0);
  }
}

TEST_CASE("timoshenko_beam: eq 1-3, normal spring in total form, shear and moment by rate") {
  const timoshenko_beam law{};
  const double ra = 0.31e-3, rb = 0.55e-3, d0 = ra + rb;
  const hand_beam h(Ep, nup, ra, rb);
  auto st = law.make_state(ra, rb, d0);
  const double dt = 1e-8;
  // Three steps of different relative motions; the normal force depends only on the current
  // distance, the shear force and the moment on the sum of the increments.
  const double vs[] = {0.3, -0.1, 0.05};   // m/s, eq 2 rate
  const double dw[] = {20.0, 5.0, -60.0};  // rad/s, eq 3 rate
  const double dist[] = {d0 + 1e-8, d0 - 3e-9, d0 + 2e-9};
  double fs = 0, m = 0;
  for (int k = 0; k < 3; ++k) {
    const kinematics kin{vec2(1, 0), dist[k], 0.0, vs[k], dw[k]};
    const auto f = law.update(st, kin, dt);
    fs += -h.ks * vs[k] * dt;
    m += -h.kt * dw[k] * dt;
    // The stiffnesses carry the float rounding of kn and D (above).
    CHECK(rel(f.fn, -h.kn * (dist[k] - d0)) < 6.0e-8);
    CHECK(rel(f.fs, fs) < 1.8e-7);
    CHECK(rel(f.m, m) < 1.8e-7);
    CHECK(f.fs == st.fs);
    CHECK(f.m == st.m);
  }
  // Compression is positive: a shortened bond pushes (fn > 0).
  const auto fc = law.update(st, kinematics{vec2(1, 0), d0 - 1e-9, 0, 0, 0}, dt);
  CHECK(fc.fn > 0);
}

TEST_CASE("timoshenko_beam: stored energy of the three springs") {
  const timoshenko_beam law{};
  const double ra = 0.42e-3, rb = 0.33e-3, d0 = ra + rb;
  const hand_beam h(Ep, nup, ra, rb);
  auto st = law.make_state(ra, rb, d0);
  st.fs = 1234.0;
  st.m = -0.0321;
  const double d = d0 + 4e-9;
  const double fn = -h.kn * (d - d0);
  const double expected =
      fn * fn / (2 * h.kn) + st.fs * st.fs / (2 * h.ks) + st.m * st.m / (2 * h.kt);
  CHECK(rel(law.strain_energy(st, d), expected) < 3.6e-7);
  // With the stored stiffnesses the energy is exact: eq 1-3's springs, 1/2 f^2 / k each.
  const double kn = st.kn, ks = law.shear_stiffness(st),
               kt = timoshenko_beam::rotational_stiffness(st), fn_s = -kn * (d - d0);
  CHECK(rel(law.strain_energy(st, d),
            fn_s * fn_s / (2 * kn) + st.fs * st.fs / (2 * ks) + st.m * st.m / (2 * kt)) < 1e-14);
}

TEST_CASE("timoshenko_beam: breakage thresholds of criteria 1 and 2 (sigma = fn/D, tau = fs/D)") {
  const timoshenko_beam law{};
  // A state with D = 0.5 m (a power of two) makes sigma = fn/D exact, so the thresholds can be
  // probed at exactly sigma_c and tau_c.
  timoshenko_beam::state_type st{1.0, 0, 0, 1e10f, 0.5f};
  const double D = st.diameter;
  const double below = 1.0 - 1e-12;
  using rockdem::bond::force;

  SUBCASE("criterion 1: tension at sigma_c breaks, just below does not") {
    CHECK_FALSE(law.check_failure(st, force{-sigma_c * D * below, 0, 0}).has_value());
    const auto c = law.check_failure(st, force{-sigma_c * D, 0, 0});
    REQUIRE(c.has_value());
    CHECK(c->criterion == break_criterion::tension);
    CHECK(c->mode == crack_mode::tensile);
    CHECK(c->sigma == -sigma_c);
    CHECK(c->tau == 0.0);
  }
  SUBCASE("criterion 1 needs tension: any compression leaves the bond intact") {
    CHECK_FALSE(law.check_failure(st, force{+sigma_c * D, 0, 0}).has_value());
    CHECK_FALSE(law.check_failure(st, force{+100 * sigma_c * D, 0, 0}).has_value());
  }
  SUBCASE("criterion 2: |tau| at tau_c breaks in either direction, just below does not") {
    CHECK_FALSE(law.check_failure(st, force{0, tau_c * D * below, 0}).has_value());
    CHECK_FALSE(law.check_failure(st, force{0, -tau_c * D * below, 0}).has_value());
    for (double sign : {1.0, -1.0}) {
      const auto c = law.check_failure(st, force{0, sign * tau_c * D, 0});
      REQUIRE(c.has_value());
      CHECK(c->criterion == break_criterion::shear);
      CHECK(c->mode == crack_mode::shear);  // sigma = 0: not tension, criterion 3's side
      CHECK(c->tau == sign * tau_c);
    }
  }
  SUBCASE("criterion 2 under compression: a shear crack (classification criterion 3)") {
    const auto c = law.check_failure(st, force{2 * sigma_c * D, -tau_c * D, 0});
    REQUIRE(c.has_value());
    CHECK(c->criterion == break_criterion::shear);
    CHECK(c->mode == crack_mode::shear);
    CHECK(c->sigma == 2 * sigma_c);
  }
  SUBCASE("the moment does not enter the stresses (section 2.2: average normal stress)") {
    CHECK_FALSE(law.check_failure(st, force{0, 0, 1e30}).has_value());
    CHECK_FALSE(law.check_failure(st, force{-sigma_c * D * below, 0, -1e30}).has_value());
  }
  SUBCASE("the AE energy of the crack is eq 15 with the bond's own kn and ks") {
    const double fn = -1.3 * sigma_c * D, fs = 0.4 * tau_c * D;
    const auto c = law.check_failure(st, force{fn, fs, 0.7});
    REQUIRE(c.has_value());
    CHECK(rel(c->energy, fn * fn / (2 * st.kn) + fs * fs / (2 * law.shear_stiffness(st))) < 1e-14);
  }
}

TEST_CASE("timoshenko_beam: validation names the parameter and its value") {
  auto msg = [](timoshenko_beam law) { return error_message([&] { law.validate(); }); };
  timoshenko_beam law{};
  CHECK(msg(law).empty());
  law = {};
  law.youngs_modulus = -2.0;
  CHECK(msg(law).find("particle_youngs_modulus = -2") != std::string::npos);
  law = {};
  law.poissons_ratio = 0.5;
  CHECK(msg(law).find("particle_poissons_ratio = 0.5") != std::string::npos);
  law = {};
  law.tensile_strength = 0.0;
  CHECK(msg(law).find("bond_tensile_strength = 0") != std::string::npos);
  law = {};
  law.shear_strength = -1.0;
  CHECK(msg(law).find("bond_shear_strength = -1") != std::string::npos);
}

TEST_CASE("make_simulation: every bond record carries eq 9-12 for its own radii") {
  using M = rockdem::model<timoshenko_beam, rockdem::contact::none, rockdem::damping::none>;
  const auto in = triangular_lattice(5, 4, 1e-3, 0.3, 7);
  const auto sim = rockdem::make_simulation<M>(in, {});
  REQUIRE(sim.st.bonds.size() == in.bonds.size());
  for (const auto& bd : sim.st.bonds) {
    const double ra = in.r[bd.a], rb = in.r[bd.b];
    const hand_beam h(Ep, nup, ra, rb);
    CHECK(bd.a < bd.b);
    CHECK(rel(bd.s.kn, h.kn) < 6.0e-8);  // float storage
    CHECK(rel(sim.law.bond.shear_stiffness(bd.s), h.ks) < 1.8e-7);
    CHECK(rel(timoshenko_beam::rotational_stiffness(bd.s), h.kt) < 1.8e-7);
    CHECK(rel(bd.s.diameter, h.D) < 6.0e-8);
    // Stress-free at its length when bonded (here the lattice spacing, not ra + rb).
    CHECK(rel(bd.s.d0, 1e-3) < 1e-14);
  }
}
