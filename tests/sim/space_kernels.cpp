// The bond kernel written for any space from its pair frames alone (sim/kernels.hpp,
// detail::bond_range_jacobian: the Jacobian form the contact pass uses), run on the plane beside
// the plane's fused kernel (sim/bond_loop.inl) with settings::fused_bond_kernel = false. It is
// what a space without a fused kernel of its own runs, so it is held to the plane's:
//
// - one step of a bonded lattice with random velocities and spins, after a stretch, a shear and
//   a turn of its bond springs: every particle's force and torque agree with the fused kernel's
//   to 1e-12 of the largest (the two sum the same terms in another order);
// - a bonded rectangle compressed fast enough that bonds break (the paper's bond, the parallel
//   bond, and the paper's bond on its fibre stress and with a Coulomb shear strength, whose SIMD
//   breakage tests are thereby held to their check_failure): the same bonds break in the same
//   steps, and the positions and the cracks' places stay within 1e-7 of a mean radius of the fused
//   run's over 900 steps;
// - with 2 and 3 threads it gives its own one-thread run bit for bit (the chunk plan's deferred
//   bonds and merged cracks go through it as through the fused kernel).
#include <rockdem/bond/parallel_bond.hpp>
#include <rockdem/bond/timoshenko_beam_coulomb.hpp>
#include <rockdem/bond/timoshenko_beam_fibre.hpp>

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace rockdem_test;

template <class Model>
rockdem::simulation<Model> compressed_rectangle(bool fused, unsigned threads = 1) {
  rockdem::settings cfg;
  cfg.threads = threads;
  cfg.fused_bond_kernel = fused;
  return breaking_rectangle<Model>(cfg);
}

double mean_radius(const std::vector<double>& r) {
  double s = 0;
  for (double x : r) s += x;
  return s / static_cast<double>(r.size());
}

// The cracks' particles and steps, in log order.
template <class Sim>
std::vector<std::array<std::uint64_t, 3>> crack_list(const Sim& sim) {
  std::vector<std::array<std::uint64_t, 3>> out;
  for (const auto& c : sim.st.log.cracks) out.push_back({c.a, c.b, c.step});
  return out;
}

template <class Model>
void compare_compressions() {
  auto fused = compressed_rectangle<Model>(true);
  auto jac = compressed_rectangle<Model>(false);
  const double r = mean_radius(fused.st.particles.r);
  double worst = 0, worst_crack = 0;
  for (int block = 0; block < 6; ++block) {
    rockdem::run(fused, 150);
    rockdem::run(jac, 150);
    REQUIRE(fused.st.particles.size() == jac.st.particles.size());
    for (std::size_t i = 0; i < fused.st.particles.size(); ++i)
      worst = std::max(worst, (fused.st.particles.x[i] - jac.st.particles.x[i]).norm() / r);
    REQUIRE(crack_list(fused) == crack_list(jac));
    for (std::size_t k = 0; k < fused.st.log.cracks.size(); ++k)
      worst_crack =
          std::max(worst_crack,
                   (fused.st.log.cracks[k].position - jac.st.log.cracks[k].position).norm() / r);
  }
  MESSAGE("after 900 steps: " << fused.st.broken << " bonds broken (fused), " << jac.st.broken
                              << " (Jacobian form); largest position difference " << worst
                              << " mean radii, of a crack's place " << worst_crack);
  CHECK(fused.st.broken > 50);  // breakage was exercised
  // Rounding apart, amplified by 900 steps of a specimen breaking fast: 3.5e-10 (the paper's
  // bond) and 8.8e-9 (the parallel bond) mean radii measured; a term missing or wrong moves
  // particles by a thousandth of a radius within a few steps.
  CHECK(worst < 1e-7);
  CHECK(worst_crack < 1e-7);
  CHECK(worst > 0);  // two kernels, not one called twice
}

}  // namespace

TEST_CASE("one step of the Jacobian-form bond kernel gives the fused kernel's loads") {
  using M = rockdem::paper_model;
  const auto in = triangular_lattice(12, 10, 1.0e-3, 0.0, 7);
  auto make = [&](bool fused) {
    rockdem::laws<M> law;
    rockdem::settings cfg;
    cfg.fused_bond_kernel = fused;
    auto sim = rockdem::make_simulation<M>(in, {}, law, cfg);
    random_velocities(sim, 0.05, 50.0, 11);
    return sim;
  };
  auto fused = make(true);
  auto jac = make(false);
  // Twenty steps load the springs (the first has no earlier motion to add); then both kernels
  // compute the loads of the same state.
  rockdem::run(fused, 20);
  jac.st = fused.st;
  rockdem::compute_loads(fused);
  rockdem::compute_loads(jac);
  const auto& lf = fused.work.load;
  const auto& lj = jac.work.load;
  double fmax = 0, tmax = 0;
  for (std::size_t i = 0; i < lf.f.size(); ++i) {
    fmax = std::max(fmax, lf.f[i].norm());
    tmax = std::max(tmax, std::abs(lf.torque[i]));
  }
  REQUIRE(fmax > 0);
  REQUIRE(tmax > 0);
  double df = 0, dt = 0;
  for (std::size_t i = 0; i < lf.f.size(); ++i) {
    df = std::max(df, (lf.f[i] - lj.f[i]).norm());
    dt = std::max(dt, std::abs(lf.torque[i] - lj.torque[i]));
  }
  MESSAGE("largest force " << fmax << " N/m, difference " << df << "; largest torque " << tmax
                           << " N m/m, difference " << dt);
  CHECK(df <= 1e-12 * fmax);
  CHECK(dt <= 1e-12 * tmax);
}

TEST_CASE("the Jacobian-form bond kernel follows the fused kernel through breakage") {
  SUBCASE("the paper's bond") { compare_compressions<rockdem::paper_model>(); }
  SUBCASE("the parallel bond") {
    compare_compressions<rockdem::model<rockdem::bond::parallel_bond>>();
  }
  SUBCASE("the paper's bond with the fibre's tension (its lanes against its check_failure)") {
    compare_compressions<rockdem::model<rockdem::bond::timoshenko_beam_fibre>>();
  }
  SUBCASE("the paper's bond with a Coulomb shear strength (its lanes a superset)") {
    compare_compressions<rockdem::model<rockdem::bond::timoshenko_beam_coulomb<>>>();
  }
}

TEST_CASE("the Jacobian-form bond kernel is bit-identical with 1, 2 and 3 threads") {
  using M = rockdem::paper_model;
  auto one = compressed_rectangle<M>(false, 1);
  auto two = compressed_rectangle<M>(false, 2);
  auto three = compressed_rectangle<M>(false, 3);
  for (int block = 0; block < 4; ++block) {
    rockdem::run(one, 150);
    rockdem::run(two, 150);
    rockdem::run(three, 150);
    CHECK(one.st.particles == two.st.particles);
    CHECK(one.st.particles == three.st.particles);
    CHECK(one.st.log.cracks == two.st.log.cracks);
    CHECK(one.st.log.cracks == three.st.log.cracks);
  }
  CHECK(one.st.broken > 0);
}
