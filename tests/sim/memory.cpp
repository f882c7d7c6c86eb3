// Tests of memory_of (sim/memory.hpp) and of what a neighbour rebuild keeps: the parts add up to
// the total and are at least what the containers' sizes need (counted by hand from the record
// sizes); the rebuild's grid, exclusion lists and candidate pairs are freed after it, and the
// candidate contacts are still exactly the N^2 reference's, rebuild after rebuild.
#include <rockdem/sim/memory.hpp>

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cstddef>
#include <vector>

namespace {

using namespace rockdem_test;
using M = rockdem::paper_model;

// A jittered triangular lattice with every third bond left out, so that some touching or nearly
// touching pairs are unbonded contact candidates.
rockdem::specimen_input lattice_with_gaps() {
  rockdem::specimen_input in = triangular_lattice(12, 10, 1e-3, 0.02, 5);
  std::vector<std::pair<index_t, index_t>> kept;
  for (std::size_t k = 0; k < in.bonds.size(); ++k)
    if (k % 3 != 0) kept.push_back(in.bonds[k]);
  in.bonds = kept;
  return in;
}

// The reference: every unbonded pair within the skin, by brute force.
rockdem::neighbor::pair_list reference_pairs(const rockdem::simulation<M>& sim) {
  rockdem::neighbor::exclusion ex;
  ex.build(sim.st.particles.size(), sim.st.bonds, [](const auto& b) {
    return std::pair{b.a, b.b};
  });
  return rockdem::neighbor::brute_force_pairs(sim.st.particles.x, sim.st.particles.r, sim.skin, ex);
}

rockdem::neighbor::pair_list candidate_pairs(const rockdem::simulation<M>& sim) {
  rockdem::neighbor::pair_list out;
  for (const auto& c : sim.st.contacts) out.emplace_back(c.a, c.b);
  return out;
}

TEST_CASE("memory_of: the parts add up and cover what the containers hold") {
  auto sim = rockdem::make_simulation<M>(lattice_with_gaps(), {});
  rockdem::step(sim);
  const rockdem::memory_report m = rockdem::memory_of(sim);
  const std::size_t n = sim.st.particles.size();
  CHECK(m.total() ==
        m.particles + m.bonds + m.contacts + m.loads + m.rebuild + m.scratch + m.cracks);
  // x, v (2 x 16 bytes), r, 1/m, theta, omega, 1/I (5 x 8 bytes) per particle.
  CHECK(m.particles >= n * 72);
  CHECK(m.bonds >= sim.st.bonds.size() * sizeof(sim.st.bonds[0]));
  CHECK(m.bonds > 0);
  CHECK(m.contacts >= sim.st.contacts.size() * sizeof(sim.st.contacts[0]));
  // force (16), torque (8), damping block (6 x 4) per particle.
  CHECK(m.loads >= n * 48);
  CHECK(m.rebuild >= n * 16);
  CHECK(m.cracks == 0);
}

TEST_CASE("a rebuild frees its grid, exclusions and pairs and still finds every candidate") {
  auto sim = rockdem::make_simulation<M>(lattice_with_gaps(), {});
  REQUIRE(!reference_pairs(sim).empty());
  for (int round = 0; round < 3; ++round) {
    random_velocities(sim, 0.05, 0.0, 11 + round);
    for (int k = 0; k < 20; ++k) rockdem::step(sim);
    rockdem::rebuild_neighbors(sim);
    CHECK(sim.work.cells.bytes() == 0);
    CHECK(sim.work.excluded.bytes() == 0);
    CHECK(sim.work.pairs.capacity() == 0);
    CHECK(candidate_pairs(sim) == reference_pairs(sim));
  }
}

}  // namespace
