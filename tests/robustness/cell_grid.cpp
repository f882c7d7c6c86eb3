// Particles that leave the domain or the cell grid (neighbor/pairs.hpp).
//
// The cell list grids the particles' bounding box with at most about 2N cells: a particle far
// away makes the cells larger instead of the memory, so the search degrades towards N^2 but
// stays exact. Checked: the pairs equal the brute-force reference with one particle up to
// 1e300 m away; a bounding box wider than the largest double (+-1e308 m: finite positions whose
// difference overflows) is a clear instability_error instead of a NaN cell count and writes out
// of bounds (fixed in pairs.hpp); and in a run, a disk that flies far from a cluster and comes
// back finds its contacts again (no contact is ever missed, momentum is kept).
#include <rockdem/neighbor/pairs.hpp>
#include <rockdem/rockdem.hpp>

#include "support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace {

using namespace rockdem;
using neighbor::brute_force_pairs;
using neighbor::cell_list;
using neighbor::exclusion;
using neighbor::pair_list;

// 200 disks of radius 0.3-0.5 mm at random in a 10 mm square, plus `extra`.
void cluster(std::vector<vec2>& x, std::vector<double>& r, std::uint64_t seed) {
  rockdem_test::rng g(seed);
  for (int i = 0; i < 200; ++i) {
    x.emplace_back(g.uniform(0, 1e-2), g.uniform(0, 1e-2));
    r.push_back(g.uniform(0.3e-3, 0.5e-3));
  }
}

}  // namespace

TEST_CASE("a particle far away: the cell list stays exact and small") {
  const exclusion none;
  for (const double far : {1.0, 1e3, 1e6, 1e100, 1e300}) {
    CAPTURE(far);
    std::vector<vec2> x;
    std::vector<double> r;
    cluster(x, r, 11);
    x.emplace_back(far, 0.5 * far);  // one far away
    r.push_back(0.4e-3);
    x.emplace_back(-far, -far);  // and one the other way
    r.push_back(0.4e-3);
    x.emplace_back(-far + 0.7e-3, -far);  // touching it
    r.push_back(0.4e-3);
    cell_list cells;
    pair_list got;
    cells.find_pairs(x, r, 1e-4, none, got);
    const pair_list want = brute_force_pairs(x, r, 1e-4, none);
    CHECK(got == want);
    CHECK(cells.cells() <= 2 * x.size() + 16);
    const std::pair<index_t, index_t> far_pair{201, 202};
    if (far < 1e100) CHECK(std::find(got.begin(), got.end(), far_pair) != got.end());
  }
}

TEST_CASE("a bounding box wider than the largest double is a clear error, not a bad write") {
  std::vector<vec2> x;
  std::vector<double> r;
  cluster(x, r, 12);
  x.emplace_back(1e308, 0.0);
  r.push_back(0.4e-3);
  x.emplace_back(-1e308, 0.0);
  r.push_back(0.4e-3);
  cell_list cells;
  pair_list got;
  CHECK_THROWS_WITH_AS(cells.find_pairs(x, r, 1e-4, exclusion{}, got),
                       doctest::Contains("too large to grid"), instability_error);
  // The same scene given to make_simulation: the error comes from its first contact search.
  using M = model<bond::none, contact::hertz_line<>, damping::none>;
  specimen_input in;
  for (std::size_t i = 0; i < x.size(); ++i) {
    in.x.push_back(x[i].x());
    in.y.push_back(x[i].y());
    in.r.push_back(r[i]);
  }
  CHECK_THROWS_WITH_AS(make_simulation<M>(in, {}, {}, {}), doctest::Contains("too large to grid"),
                       instability_error);
}

TEST_CASE("a disk flies far from a cluster and back: every contact is found again") {
  using M = model<bond::none, contact::hertz_line<contact::frictionless>, damping::none>;
  // A loose cluster of 64 disks (r 0.5 mm, spacing 1.02 mm, at rest) and a projectile beside it.
  specimen_input in;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      in.x.push_back(1.02e-3 * i);
      in.y.push_back(1.02e-3 * j);
      in.r.push_back(0.5e-3);
    }
  const index_t shot = 64;
  in.x.push_back(-1.5e-3);
  in.y.push_back(3.5 * 1.02e-3);
  in.r.push_back(0.5e-3);
  auto sim = make_simulation<M>(in, {}, {}, {});
  auto& p = sim.st.particles;
  const double speed = 0.04 * p.r[shot] / sim.dt;  // 0.04 radii a step (the limit is 0.05)
  p.v[shot] = vec2(-speed, 0.0);
  const vec2 momentum = rockdem_test::linear_momentum(sim);

  // Every overlapping pair must be a candidate (the contact list), at every step checked.
  const auto missed = [&] {
    int n = 0;
    for (index_t a = 0; a < p.size(); ++a)
      for (index_t b = a + 1; b < p.size(); ++b) {
        if ((p.x[b] - p.x[a]).norm() >= p.r[a] + p.r[b]) continue;
        bool found = false;
        for (const auto& c : sim.st.contacts) found = found || (c.a == a && c.b == b);
        n += !found;
      }
    return n;
  };
  int lost = 0;
  run(sim, 20000);  // out to 800 radii
  const double away = p.x[shot].norm();
  p.v[shot] = vec2(speed, 0.0);  // and back into the cluster
  const vec2 momentum_back = rockdem_test::linear_momentum(sim);
  bool hit = false;
  for (int k = 0; k < 22000; ++k) {
    step(sim);
    const bool near = p.x[shot].x() > -2e-3;
    if (near || k % 1000 == 0) lost += missed();
    hit = hit || p.v[shot].x() < 0.99 * speed;
  }
  MESSAGE("projectile went " << away << " m away; " << sim.st.rebuilds << " rebuilds; cells "
                             << sim.work.cells.cells());
  CHECK(away > 0.3);
  CHECK(lost == 0);
  CHECK(hit);  // it struck the cluster (and was slowed)
  CHECK(rockdem_test::linear_momentum(sim).isApprox(momentum_back, 1e-9));
  CHECK(momentum.norm() > 0);
  CHECK(rockdem_test::state_is_finite(sim));
}
