// Tests of contact detection (neighbor/pairs.hpp): the brute-force reference against a hand
// example, the exclusion lists, the cell list equal to the N^2 reference on random packings (with
// exclusions, a particle far from the rest, tiny and huge skins), its memory cap, and the
// engine's Verlet lists (sim/step.hpp) never missing a contact during a granular run.
#include "rockdem/neighbor/pairs.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace rockdem_test;
using rockdem::neighbor::brute_force_pairs;
using rockdem::neighbor::cell_list;
using rockdem::neighbor::exclusion;
using rockdem::neighbor::pair_list;

struct packing {
  std::vector<vec2> x;
  std::vector<double> r;
};

// n disks at uniform random positions in a square of side L (overlaps allowed: detection must not
// care), radii uniform in [rmin, rmax].
packing random_packing(std::size_t n, double L, double rmin, double rmax, std::uint64_t seed) {
  rng g(seed);
  packing p;
  for (std::size_t i = 0; i < n; ++i) {
    p.x.emplace_back(g.uniform(0, L), g.uniform(0, L));
    p.r.push_back(g.uniform(rmin, rmax));
  }
  return p;
}

exclusion exclude(std::size_t n, const pair_list& pairs) {
  exclusion ex;
  ex.build(n, pairs, [](const auto& q) { return q; });
  return ex;
}

}  // namespace

TEST_CASE("brute_force_pairs: a hand example, the skin and the exclusions") {
  // Three unit-radius disks on a line, centres 0, 2.5 and 4.6: gaps 0.5 and 0.1; 0-2 gap 2.6.
  const std::vector<vec2> x = {vec2(0, 0), vec2(2.5, 0), vec2(4.6, 0)};
  const std::vector<double> r = {1, 1, 1};
  const exclusion none;
  CHECK(brute_force_pairs(x, r, 0.0, none).empty());
  CHECK(brute_force_pairs(x, r, 0.2, none) == pair_list{{1, 2}});
  CHECK(brute_force_pairs(x, r, 0.6, none) == pair_list{{0, 1}, {1, 2}});
  CHECK(brute_force_pairs(x, r, 3.0, none) == pair_list{{0, 1}, {0, 2}, {1, 2}});
  // An excluded (bonded) pair is never a candidate, whichever order it is given in.
  const auto ex = exclude(3, {{2, 1}});
  CHECK(brute_force_pairs(x, r, 3.0, ex) == pair_list{{0, 1}, {0, 2}});
  CHECK(ex.excluded(1, 2));
  CHECK(ex.excluded(2, 1));
  CHECK_FALSE(ex.excluded(0, 1));
}

TEST_CASE("cell_list::find_pairs equals brute_force_pairs on random packings") {
  cell_list cells;
  pair_list got;
  const double rmax = 0.6e-3;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto p = random_packing(500, 20e-3, 0.3e-3, rmax, seed);
    const exclusion no_ex;
    for (double skin : {1e-15, 1e-12, 1e-4, 3e-3, 1.0}) {  // tiny ... larger than the box
      CAPTURE(seed);
      CAPTURE(skin);
      const auto ref = brute_force_pairs(p.x, p.r, skin, no_ex);
      cells.find_pairs(p.x, p.r, skin, no_ex, got);
      CHECK(got == ref);
      if (skin >= 1.0) CHECK(got.size() == 500 * 499 / 2);  // everything is a candidate
    }
    // Exclusions: every other candidate pair at the typical skin is excluded.
    const auto all = brute_force_pairs(p.x, p.r, 1e-4, no_ex);
    pair_list half;
    for (std::size_t k = 0; k < all.size(); k += 2) half.push_back(all[k]);
    const auto ex = exclude(p.x.size(), half);
    const auto ref = brute_force_pairs(p.x, p.r, 1e-4, ex);
    cells.find_pairs(p.x, p.r, 1e-4, ex, got);
    CHECK(got == ref);
    CHECK(ref.size() == all.size() - half.size());

    // One particle very far away: the cells grow instead of the memory, nothing is missed.
    p.x[17] = vec2(1e3, -2e3);
    for (double skin : {1e-12, 1e-4}) {
      cells.find_pairs(p.x, p.r, skin, no_ex, got);
      CHECK(got == brute_force_pairs(p.x, p.r, skin, no_ex));
      CHECK(cells.cells() <= 2 * p.x.size() + 16);
    }
    // ... and with the far particle next to a partner of its own.
    p.x.push_back(p.x[17] + vec2(1.1 * rmax, 0));
    p.r.push_back(rmax);
    cells.find_pairs(p.x, p.r, 1e-4, no_ex, got);
    CHECK(got == brute_force_pairs(p.x, p.r, 1e-4, no_ex));
    CHECK(std::find(got.begin(), got.end(), std::pair<index_t, index_t>{17, 500}) != got.end());
  }
}

TEST_CASE("cell_list: degenerate inputs") {
  cell_list cells;
  pair_list got{{0, 1}};
  const exclusion no_ex;
  cells.find_pairs({}, {}, 0.1, no_ex, got);
  CHECK(got.empty());
  cells.find_pairs({vec2(0, 0)}, {1.0}, 0.1, no_ex, got);
  CHECK(got.empty());
  // All particles at one point, and all on one line.
  std::vector<vec2> x(10, vec2(1, 1));
  std::vector<double> r(10, 0.5);
  cells.find_pairs(x, r, 0.0, no_ex, got);
  CHECK(got.size() == 45);
  for (int i = 0; i < 10; ++i) x[i] = vec2(i * 0.9, 0);
  cells.find_pairs(x, r, 0.0, no_ex, got);
  CHECK(got == brute_force_pairs(x, r, 0.0, no_ex));
  CHECK(got.size() == 9);
  x[3] = vec2(std::nan(""), 0);
  CHECK_THROWS_AS(cells.find_pairs(x, r, 0.0, no_ex, got), rockdem::instability_error);
}

TEST_CASE("the engine's Verlet lists never miss a contact in a granular run") {
  // A granular gas in a box of four platens: 100 disks on a jittered grid with random velocities
  // of up to 10 m/s and a small skin, so that the lists are rebuilt every few steps. After every
  // step each overlapping pair must be in the contact list and each disk overlapping a platen in
  // the wall-contact list.
  using M =
      rockdem::model<rockdem::bond::none, rockdem::contact::hertz_line<rockdem::contact::coulomb>,
                     rockdem::damping::none>;
  const double s = 1.2e-3;
  const auto in = jittered_grid(10, s, 0.4e-3, 0.54e-3, 5);
  const auto walls = box_walls(10 * s);
  rockdem::settings cfg;
  cfg.time_step = 2e-8;
  cfg.skin = 2e-6;
  auto sim = rockdem::make_simulation<M>(in, walls, {}, cfg);
  random_velocities(sim, 10.0, 0.0, 9);
  int contacts_seen = 0, wall_contacts_seen = 0;
  const auto& st = sim.st;
  const auto& p = st.particles;
  bool all_found = true;
  for (int k = 0; k < 3000 && all_found; ++k) {
    rockdem::step(sim);
    for (index_t a = 0; a < p.size(); ++a) {
      for (index_t b = a + 1; b < p.size(); ++b) {
        if ((p.x[b] - p.x[a]).norm() >= p.r[a] + p.r[b]) continue;
        ++contacts_seen;
        const bool found = std::any_of(st.contacts.begin(), st.contacts.end(),
                                       [&](const auto& c) { return c.a == a && c.b == b; });
        if (!found) all_found = false;
      }
      for (index_t w = 0; w < st.walls.size(); ++w) {
        if (st.walls[w].distance(p.x[a]) >= p.r[a]) continue;
        ++wall_contacts_seen;
        const bool found = std::any_of(st.wall_contacts.begin(), st.wall_contacts.end(),
                                       [&](const auto& c) { return c.wall == w && c.p == a; });
        if (!found) all_found = false;
      }
    }
  }
  CHECK(all_found);
  MESSAGE("granular gas: " << st.rebuilds << " rebuilds, " << contacts_seen << " contact-steps, "
                           << wall_contacts_seen << " wall-contact-steps");
  CHECK(st.rebuilds > 50);
  CHECK(contacts_seen > 1000);
  CHECK(wall_contacts_seen > 100);
  // The contact list stays sorted by (a, b): the merge of histories relies on it.
  CHECK(std::is_sorted(st.contacts.begin(), st.contacts.end(), [](const auto& x, const auto& y) {
    return std::pair(x.a, x.b) < std::pair(y.a, y.b);
  }));
}
