// Stable time step with critical damping (docs/laws.md, "Damping": it limits the explicit step):
// the computed bound is tight for the undamped lattice, the semi-implicit dashpots keep it, and
// explicit dashpots cut it by about an order of magnitude. m is a particle's mass, k a bond's kn.

#include <rockdem/rockdem.hpp>

#include <doctest/doctest.h>

#include <random>

namespace {

using namespace rockdem;

specimen_input triangular_lattice(int nx, double r0) {
  specimen_input in;
  std::mt19937 g(1);
  std::uniform_real_distribution<double> radius(0.9, 1.0);
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nx; ++i) {
      in.x.push_back((i + 0.5 * (j & 1)) * 2 * r0);
      in.y.push_back(j * std::sqrt(3.0) * r0);
      in.r.push_back(r0 * radius(g));
    }
  for (int j = 0; j < nx; ++j)
    for (int i = 0; i < nx; ++i) {
      const index_t k = j * nx + i;
      if (i + 1 < nx) in.bonds.push_back({k, k + 1});
      if (j + 1 < nx) {
        const int o = (j & 1) ? 1 : 0;
        if (i + o < nx) in.bonds.push_back({k, k + nx + o});
        if (i + o - 1 >= 0) in.bonds.push_back({k, k + nx + o - 1});
      }
    }
  return in;
}

struct outcome {
  double bound_over_ref;  // computed stable bound / sqrt(m/k)
  bool stable;
};

// Run a randomly shaken lattice at `fraction` of the computed bound for `steps` steps.
template <class M>
outcome shake(double fraction, int steps) {
  settings s;
  s.check_time_step = false;
  laws<M> law;
  law.bond.tensile_strength = 1e30;  // unbreakable: the test is about the integrator
  law.bond.shear_strength = 1e30;
  auto sim = make_simulation<M>(triangular_lattice(16, 0.45e-3), {}, law, s);
  const time_step_report rep = stable_time_step(sim);
  const double ref = std::sqrt(sim.st.particles.mass(0) / sim.st.bonds[0].s.kn);
  sim.dt = fraction * rep.bound;
  std::mt19937 g(2);
  std::normal_distribution<double> n(0, 1e-3);
  for (auto& v : sim.st.particles.v) v = vec2(n(g), n(g));
  bool stable = true;
  try {
    run(sim, static_cast<std::uint64_t>(steps));
  } catch (const instability_error&) {
    stable = false;
  }
  return {rep.bound / ref, stable};
}

using undamped = model<bond::timoshenko_beam, contact::none, damping::none>;
using semi_implicit = model<bond::timoshenko_beam, contact::none, damping::critical_viscous<>>;
using explicit_damped = model<bond::timoshenko_beam, contact::none,
                              damping::critical_viscous<damping::explicit_forward>>;

}  // namespace

TEST_CASE("undamped lattice: the computed bound is tight") {
  const outcome below = shake<undamped>(0.95, 20000);
  const outcome above = shake<undamped>(1.3, 20000);
  MESSAGE("undamped bound = " << below.bound_over_ref << " sqrt(m/k)");
  CHECK(below.stable);
  CHECK_FALSE(above.stable);
  // About 0.63 sqrt(m/k) on this lattice (docs/laws.md, "Damping"): above 0.49, below 0.65.
  CHECK(below.bound_over_ref > 0.49);
  CHECK(below.bound_over_ref < 0.65);
}

TEST_CASE("critical damping, semi-implicit: stable at and well above the undamped bound") {
  // The doubled own block keeps every damping mode decaying monotonically; with springs the
  // scheme stays stable far beyond 2 / omega_max (rockdem still caps the step there, where the
  // springs' own dynamics stop being resolved).
  const outcome at = shake<semi_implicit>(1.0, 20000);
  const outcome twice = shake<semi_implicit>(2.0, 20000);
  MESSAGE("semi-implicit bound = " << at.bound_over_ref << " sqrt(m/k)");
  CHECK(at.stable);
  CHECK(twice.stable);
  CHECK(at.bound_over_ref >= 0.4);  // the step the semi-implicit scheme must allow
}

TEST_CASE("critical damping, explicit dashpots: the bound drops about tenfold and holds") {
  const outcome below = shake<explicit_damped>(0.95, 20000);
  const outcome above = shake<explicit_damped>(1.3, 20000);
  MESSAGE("explicit bound = " << below.bound_over_ref << " sqrt(m/k)");
  CHECK(below.stable);
  CHECK_FALSE(above.stable);
  // About 0.067 sqrt(m/k) on this lattice (docs/laws.md, "Damping"): above 0.05, below 0.082.
  CHECK(below.bound_over_ref > 0.05);
  CHECK(below.bound_over_ref < 0.082);
}
