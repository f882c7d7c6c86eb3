// The contact pass's gap filter (sim/simulation.hpp, scratch::gap_filter; sim/neighbors.hpp,
// its rule; sim/kernels.hpp, contact_range): a candidate whose clearance at the last rebuild
// exceeds twice the largest particle move since then cannot touch, and is skipped. Skipping must
// change nothing: each run is stepped beside a copy whose filter is switched off before every step
// (every candidate tested, the engine as it was without the filter), and the two must agree bit for
// bit. The skipped pairs are checked against the positions of the pass that skipped them.
#include <rockdem/specimen/constructive_packing.hpp>

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace rockdem_test;

// Switch the filter off for the next step: its gaps no longer belong to the state.
template <class Sim>
void forget_gaps(Sim& sim) {
  sim.work.gaps.rebuilds = ~std::uint64_t{0};
}

// The contact candidates with the same pairs and the same history, in the same order.
template <class Sim>
bool same_contacts(const Sim& x, const Sim& y) {
  if (x.st.contacts.size() != y.st.contacts.size()) return false;
  for (std::size_t k = 0; k < x.st.contacts.size(); ++k) {
    const auto& p = x.st.contacts[k];
    const auto& q = y.st.contacts[k];
    if (p.a != q.a || p.b != q.b || p.s.beta != q.s.beta || p.s.tangential.fs != q.s.tangential.fs)
      return false;
  }
  return true;
}

// Every gap is a lower bound of its pair's clearance at the rebuild's positions.
template <class Sim>
bool gaps_bound_the_clearance(const Sim& sim) {
  const auto& st = sim.st;
  const auto& g = sim.work.gaps;
  if (!g.valid(st.contacts.size(), st.rebuilds)) return false;
  const auto& r = st.particles.r;
  for (std::size_t k = 0; k < st.contacts.size(); ++k) {
    const auto& c = st.contacts[k];
    const double clearance = (st.x_at_rebuild[c.b] - st.x_at_rebuild[c.a]).norm() - r[c.a] - r[c.b];
    if (g.gap[k] > 0 && clearance < g.gap[k] * g.unit) return false;
  }
  return true;
}

// One step of `sim` and of `plain` (filter off); counts the pairs `sim` skipped and checks that
// each of them was apart, with its history at rest, at the positions its pass saw.
template <class Sim>
void step_both(Sim& sim, Sim& plain, std::size_t& skipped, bool& skipped_apart) {
  const std::vector<vec2> x = sim.st.particles.x;
  rockdem::step(sim);
  forget_gaps(plain);
  rockdem::step(plain);
  const auto& st = sim.st;
  const auto& g = sim.work.gaps;
  if (!g.valid(st.contacts.size(), st.rebuilds) || g.limit == 255) return;
  for (std::size_t k = 0; k < st.contacts.size(); ++k) {
    if (rockdem::detail::gap_may_touch(g.gap[k], g.limit)) continue;
    ++skipped;
    const auto& c = st.contacts[k];
    const double d = (x[c.b] - x[c.a]).norm();
    const double reach = st.particles.r[c.a] + st.particles.r[c.b];
    if (!(d > reach) || c.s.tangential.fs != 0.0) skipped_apart = false;
  }
}

}  // namespace

TEST_CASE("the gap filter skips only pairs that cannot touch and leaves a granular run unchanged") {
  // A granular gas with friction in a box of four platens: contacts form and part all the time,
  // and a skin of a tenth of the radius keeps many candidates apart between rebuilds.
  using M =
      rockdem::model<rockdem::bond::none, rockdem::contact::hertz_line<rockdem::contact::coulomb>,
                     rockdem::damping::none>;
  const double s = 1.1e-3;
  const auto in = jittered_grid(10, s, 0.45e-3, 0.54e-3, 11);
  const auto walls = box_walls(10 * s);
  rockdem::settings cfg;
  cfg.time_step = 2e-8;
  cfg.skin = 5e-5;
  auto sim = rockdem::make_simulation<M>(in, walls, {}, cfg);
  random_velocities(sim, 5.0, 0.0, 3);
  auto plain = sim;
  std::size_t skipped = 0, touching = 0;
  bool skipped_apart = true, bounds = true;
  for (int k = 0; k < 3000; ++k) {
    step_both(sim, plain, skipped, skipped_apart);
    bounds = bounds && gaps_bound_the_clearance(sim);
    for (const auto& c : sim.st.contacts) touching += c.s.tangential.fs != 0.0;
  }
  MESSAGE("granular gas: " << sim.st.rebuilds << " rebuilds, " << sim.st.contacts.size()
                           << " candidates at the end, " << skipped << " candidate-steps skipped, "
                           << touching << " contact-steps with friction history");
  CHECK(skipped_apart);
  CHECK(bounds);
  CHECK(sim.st.particles == plain.st.particles);
  CHECK(same_contacts(sim, plain));
  CHECK(sim.st.rebuilds == plain.st.rebuilds);
  CHECK(sim.st.rebuilds > 5);  // the gaps were found again and again
  CHECK(skipped > 20000);      // the filter did skip
  CHECK(touching > 1000);      // and the contacts it did not skip did work
}

TEST_CASE("the gap filter through bond breakage: new contacts keep the list and its gaps aligned") {
  // A bonded specimen (the paper's model, weakened) compressed fast: bonds break every few steps
  // and their pairs join the candidate list in its sorted place (drop_broken_bonds), the gaps
  // moving along.
  using M = rockdem::paper_model;
  const double w = 0.02, h = 0.04;
  auto pk = rockdem::specimen::pack(rockdem::specimen::rectangle{w, h},
                                    rockdem::specimen::packing_params{0.25e-3, 0.5e-3, 5});
  const rockdem::specimen_input in{pk.x, pk.y, pk.r, pk.bonds};
  rockdem::laws<M> law;
  law.bond.tensile_strength = 2e6;
  law.bond.shear_strength = 8e6;
  auto sim = rockdem::make_simulation<M>(in, compression_platens(in, 2.0), law, {});
  auto plain = sim;
  std::size_t skipped = 0;
  bool skipped_apart = true, bounds = true;
  for (int k = 0; k < 600; ++k) {
    step_both(sim, plain, skipped, skipped_apart);
    bounds = bounds && gaps_bound_the_clearance(sim);
  }
  MESSAGE("bonded specimen: " << sim.st.particles.size() << " disks, " << sim.st.broken
                              << " bonds broken, " << sim.st.rebuilds << " rebuilds, " << skipped
                              << " candidate-steps skipped");
  CHECK(sim.st.broken > 50);
  CHECK(skipped_apart);
  CHECK(bounds);
  CHECK(skipped > 10000);
  CHECK(sim.st.particles == plain.st.particles);
  CHECK(sim.st.log.cracks == plain.st.log.cracks);
  CHECK(same_contacts(sim, plain));
  CHECK(std::is_sorted(
      sim.st.contacts.begin(), sim.st.contacts.end(),
      [](const auto& x, const auto& y) { return std::pair(x.a, x.b) < std::pair(y.a, y.b); }));
}

TEST_CASE("restore and an unsorted list switch the gap filter off until the next rebuild") {
  using M =
      rockdem::model<rockdem::bond::none, rockdem::contact::hertz_line<rockdem::contact::coulomb>,
                     rockdem::damping::none>;
  auto in = triangular_lattice(6, 6, 1.02e-3, 0.1, 7);
  in.bonds.clear();
  rockdem::settings cfg;
  cfg.skin = 1e-4;
  auto sim = rockdem::make_simulation<M>(in, {}, {}, cfg);
  REQUIRE(sim.work.gaps.valid(sim.st.contacts.size(), sim.st.rebuilds));
  const auto snap = rockdem::snapshot(sim);
  rockdem::step(sim);
  rockdem::restore(sim, snap);
  CHECK(!sim.work.gaps.valid(sim.st.contacts.size(), sim.st.rebuilds));
  rockdem::rebuild_neighbors(sim);
  CHECK(sim.work.gaps.valid(sim.st.contacts.size(), sim.st.rebuilds));
  REQUIRE(sim.st.contacts.size() >= 2);
  std::swap(sim.st.contacts.front(), sim.st.contacts.back());
  rockdem::step(sim);  // ensure_pair_order sorts the list again: its gaps were for the old order
  CHECK(!sim.work.gaps.valid(sim.st.contacts.size(), sim.st.rebuilds));
}
