// Strain gauges (section 3.2, Fig 5, eq 25-26; local regions of section 5.3, Fig 13):
//  - eq 25-26 evaluated by hand on a few moved particles: positive in shortening, the radial
//    strain negative when the specimen widens, and each gauge blind to the other axis;
//  - place_gauges picks the particles nearest to the middles of the edges at 90% span, and with
//    an eligibility mask (well_bonded) the nearest eligible ones;
//  - place_local_gauges numbers the 3 x 3 regions 1..9 row by row from the top left (element
//    k-1 is region k), and a deformation confined to one region shows only in its gauges;
//  - place_edge_gauges puts one radial gauge per row between the edge particles, and
//    control::lateral_rows reads their mean and their largest widening, worked out by hand for a
//    bulge confined to one row (which the mid-height gauge does not see).
#include <rockdem/control/feedback.hpp>
#include <rockdem/measure/gauges.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace {

using rockdem::index_t;
using rockdem::vec2;
using rockdem::measure::region_gauges;

// A grid of particle centres (0.3 + i, 0.3 + j) mm, i < nx, j < ny. The nearest centre to a
// point (px, py) is (0.3 + round(px - 0.3), 0.3 + round(py - 0.3)) mm in each coordinate
// separately (a rectangular grid), with index j nx + i.
struct grid {
  int nx, ny;
  std::vector<vec2> x;
  grid(int nx_, int ny_) : nx(nx_), ny(ny_) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) x.emplace_back(1e-3 * (0.3 + i), 1e-3 * (0.3 + j));
  }
  // Index of the centre nearest to (px, py) mm, by the rule above.
  index_t nearest_mm(double px, double py) const {
    const int i = static_cast<int>(std::lround(px - 0.3));
    const int j = static_cast<int>(std::lround(py - 0.3));
    return static_cast<index_t>(j * nx + i);
  }
};

}  // namespace

TEST_CASE("eq 25-26 by hand: positive in shortening, radial strain negative on widening") {
  // Four monitored particles: 2 (bottom) and 4 (top) of the axial gauge, 1 (left) and 3 (right)
  // of the radial one, plus a bystander.
  std::vector<vec2> x{
      {0.025, 0.010}, {0.025, 0.130}, {0.004, 0.070}, {0.045, 0.070}, {0.020, 0.060}};
  rockdem::measure::gauge axial{0, 1, 1, 0.120};   // y4^0 - y2^0 = 0.12 m
  rockdem::measure::gauge radial{2, 3, 0, 0.041};  // x3^0 - x1^0 = 0.041 m
  CHECK(axial.strain(x) == doctest::Approx(0.0).epsilon(1e-12).scale(1.0));
  CHECK(radial.strain(x) == doctest::Approx(0.0).epsilon(1e-12).scale(1.0));

  // The top particle moves down 1.2 mm, the bottom one up 0.3 mm: (0.12 - 0.1185) / 0.12 =
  // 0.0125, positive (shortening).
  x[1].y() -= 1.2e-3;
  x[0].y() += 0.3e-3;
  CHECK(axial.strain(x) == doctest::Approx(0.0125).epsilon(1e-12));
  // The right particle moves out 41 um, the left one out 20.5 um: (0.041 - 0.0410615) / 0.041
  // = -0.0015, negative (widening).
  x[3].x() += 41e-6;
  x[2].x() -= 20.5e-6;
  CHECK(radial.strain(x) == doctest::Approx(-0.0015).epsilon(1e-12));
  // Eq 25 reads y only, eq 26 x only; the bystander reads nothing.
  x[1].x() += 5e-3;
  x[0].x() -= 5e-3;
  x[2].y() += 5e-3;
  x[3].y() -= 2e-3;
  x[4] = vec2(0.0, 0.0);
  CHECK(axial.strain(x) == doctest::Approx(0.0125).epsilon(1e-12));
  CHECK(radial.strain(x) == doctest::Approx(-0.0015).epsilon(1e-12));
  // Stretching is negative axially; narrowing positive radially.
  x[1].y() = 0.130 + 0.6e-3;
  x[0].y() = 0.010;
  CHECK(axial.strain(x) == doctest::Approx(-0.005).epsilon(1e-12));
  x[3].x() = 0.045 - 82e-6;
  x[2].x() = 0.004;
  CHECK(radial.strain(x) == doctest::Approx(0.002).epsilon(1e-12));

  // Through region_gauges, built with make_gauge from positions (spans measured from them).
  std::vector<vec2> y{{0.025, 0.010}, {0.025, 0.130}, {0.004, 0.070}, {0.045, 0.070}};
  region_gauges g;
  g.axial = rockdem::measure::make_gauge(y, {0.025, 0.0}, {0.025, 0.2}, 1);
  g.radial = rockdem::measure::make_gauge(y, {0.0, 0.07}, {0.05, 0.07}, 0);
  CHECK(g.axial.lo == 0);
  CHECK(g.axial.hi == 1);
  CHECK(g.radial.lo == 2);
  CHECK(g.radial.hi == 3);
  CHECK(g.axial.span0 == doctest::Approx(0.120).epsilon(1e-12));
  CHECK(g.radial.span0 == doctest::Approx(0.041).epsilon(1e-12));
  y[1].y() -= 1.2e-3;
  y[3].x() += 41e-6;
  CHECK(g.axial_strain(y) == doctest::Approx(0.01).epsilon(1e-12));
  CHECK(g.radial_strain(y) == doctest::Approx(-0.001).epsilon(1e-12));
  // Two monitored points that fall on the same particle are refused.
  CHECK_THROWS_AS(rockdem::measure::make_gauge(y, {0.025, 0.0}, {0.025, 0.001}, 1),
                  rockdem::parameter_error);
}

TEST_CASE("place_gauges: the particles nearest the middles of the edges, 90% span apart") {
  // Specimen 20 mm x 60 mm (aspect 3) filled by the 1 mm grid. At 90% span the monitored points
  // are (10, 3), (10, 57) axially and (1, 30), (19, 30) radially (mm), whose nearest centres
  // are (10.3, 3.3), (10.3, 57.3), (1.3, 30.3) and (19.3, 30.3): spans 54 mm and 18 mm.
  const grid gr(20, 60);
  const auto g = rockdem::measure::place_gauges(gr.x, 0.0, 0.0, 0.020, 0.060);
  CHECK(g.axial.axis == 1);
  CHECK(g.radial.axis == 0);
  CHECK(g.axial.lo == 3 * 20 + 10);
  CHECK(g.axial.hi == 57 * 20 + 10);
  CHECK(g.radial.lo == 30 * 20 + 1);
  CHECK(g.radial.hi == 30 * 20 + 19);
  CHECK(g.axial.span0 == doctest::Approx(0.054).epsilon(1e-12));
  CHECK(g.radial.span0 == doctest::Approx(0.018).epsilon(1e-12));

  // Another span and an offset region: 80% of [2, 18] x [10, 50] mm -> points (10, 14),
  // (10, 46), (3.6, 30), (16.4, 30) -> centres (10.3, 14.3), (10.3, 46.3), (3.3, 30.3),
  // (16.3, 30.3).
  const auto h = rockdem::measure::place_gauges(gr.x, 0.002, 0.010, 0.016, 0.040, 0.8);
  CHECK(h.axial.lo == gr.nearest_mm(10, 14));
  CHECK(h.axial.lo == 14 * 20 + 10);
  CHECK(h.axial.hi == 46 * 20 + 10);
  CHECK(h.radial.lo == 30 * 20 + 3);
  CHECK(h.radial.hi == 30 * 20 + 16);

  CHECK_THROWS_AS(rockdem::measure::place_gauges(gr.x, 0.0, 0.0, 0.020, 0.060, 0.0),
                  rockdem::parameter_error);
  CHECK_THROWS_AS(rockdem::measure::place_gauges(gr.x, 0.0, 0.0, 0.020, 0.060, 1.5),
                  rockdem::parameter_error);

  // A uniform strain field (shortening 0.2% axially, widening 0.05%) reads the same on the
  // gauges.
  auto x = gr.x;
  for (auto& p : x) p = vec2(p.x() * (1 + 5e-4), p.y() * (1 - 2e-3));
  CHECK(g.axial_strain(x) == doctest::Approx(2e-3).epsilon(1e-9));
  CHECK(g.radial_strain(x) == doctest::Approx(-5e-4).epsilon(1e-9));
}

TEST_CASE("place_local_gauges: regions 1..9 row by row from the top left (Fig 13)") {
  // Specimen 21 mm x 63 mm: regions 7 mm x 21 mm. Region k (1..9) is in row (k-1)/3 from the
  // top and column (k-1)%3 from the left: x0 = 7 col, y0 = 21 (2 - row) mm. Its monitored
  // points at 90% span are (x0 + 3.5, y0 + 1.05), (x0 + 3.5, y0 + 19.95), (x0 + 0.35, y0 + 10.5)
  // and (x0 + 6.65, y0 + 10.5) mm.
  const grid gr(21, 63);
  const auto g = rockdem::measure::place_local_gauges(gr.x, 0.0, 0.0, 0.021, 0.063);
  for (int k = 1; k <= 9; ++k) {
    CAPTURE(k);
    const int row = (k - 1) / 3, col = (k - 1) % 3;
    const double x0 = 7.0 * col, y0 = 21.0 * (2 - row);
    const auto& r = g[static_cast<std::size_t>(k - 1)];
    CHECK(r.axial.lo == gr.nearest_mm(x0 + 3.5, y0 + 1.05));
    CHECK(r.axial.hi == gr.nearest_mm(x0 + 3.5, y0 + 19.95));
    CHECK(r.radial.lo == gr.nearest_mm(x0 + 0.35, y0 + 10.5));
    CHECK(r.radial.hi == gr.nearest_mm(x0 + 6.65, y0 + 10.5));
  }
  // Spelled out for region 1 (top left) and region 9 (bottom right): region 1 spans
  // x [0, 7], y [42, 63] mm; its axial gauge is near x = 3.5 -> 3.3, y = 43.05 -> 43.3 and
  // y = 61.95 -> 62.3.
  CHECK(gr.x[g[0].axial.lo].isApprox(vec2(3.3e-3, 43.3e-3)));
  CHECK(gr.x[g[0].axial.hi].isApprox(vec2(3.3e-3, 62.3e-3)));
  CHECK(gr.x[g[0].radial.lo].isApprox(vec2(0.3e-3, 52.3e-3)));
  CHECK(gr.x[g[0].radial.hi].isApprox(vec2(6.3e-3, 52.3e-3)));
  // Region 9: x [14, 21], y [0, 21] mm.
  CHECK(gr.x[g[8].axial.lo].isApprox(vec2(17.3e-3, 1.3e-3)));
  CHECK(gr.x[g[8].axial.hi].isApprox(vec2(17.3e-3, 20.3e-3)));
  // Region 3 is top right, region 7 bottom left.
  CHECK(gr.x[g[2].axial.lo].x() > 14e-3);
  CHECK(gr.x[g[2].axial.lo].y() > 42e-3);
  CHECK(gr.x[g[6].axial.lo].x() < 7e-3);
  CHECK(gr.x[g[6].axial.lo].y() < 21e-3);

  // Shorten only the top-left region (x < 7 mm, y > 42 mm) by 1%, squeezing it towards its
  // middle y = 52.5 mm: only region 1 reads it (its axial gauge, 43.3 -> 62.3 mm, spans 19 mm).
  auto x = gr.x;
  for (auto& p : x)
    if (p.x() < 7e-3 && p.y() > 42e-3) p.y() = 52.5e-3 + (p.y() - 52.5e-3) * (1 - 0.01);
  for (int k = 1; k <= 9; ++k) {
    CAPTURE(k);
    const double expected = k == 1 ? 0.01 : 0.0;
    CHECK(g[static_cast<std::size_t>(k - 1)].axial_strain(x) ==
          doctest::Approx(expected).epsilon(1e-9).scale(1.0));
  }
  // And widen only the centre region (5) by 2%: only its radial gauge reads -2%.
  x = gr.x;
  for (auto& p : x)
    if (p.x() > 7e-3 && p.x() < 14e-3 && p.y() > 21e-3 && p.y() < 42e-3)
      p.x() = 10.5e-3 + (p.x() - 10.5e-3) * 1.02;
  for (int k = 1; k <= 9; ++k) {
    CAPTURE(k);
    const double expected = k == 5 ? -0.02 : 0.0;
    CHECK(g[static_cast<std::size_t>(k - 1)].radial_strain(x) ==
          doctest::Approx(expected).epsilon(1e-9).scale(1.0));
  }
}

TEST_CASE("place_gauges with well_bonded: the nearest disk that keeps enough bonds") {
  // The 1 mm grid of the test above, every disk bonded to its right and upper neighbours, less
  // every bond of the four disks place_gauges picks: those keep none, their neighbours one
  // fewer (three inside the grid, two on its edge).
  const grid gr(20, 60);
  const index_t picked[4] = {3 * 20 + 10, 57 * 20 + 10, 30 * 20 + 1, 30 * 20 + 19};
  const auto is_picked = [&](index_t k) {
    return k == picked[0] || k == picked[1] || k == picked[2] || k == picked[3];
  };
  std::vector<std::pair<index_t, index_t>> bonds;
  for (int j = 0; j < gr.ny; ++j)
    for (int i = 0; i < gr.nx; ++i) {
      const auto k = static_cast<index_t>(j * gr.nx + i);
      for (const index_t m : {i + 1 < gr.nx ? k + 1 : k, j + 1 < gr.ny ? k + gr.nx : k})
        if (m != k && !is_picked(k) && !is_picked(m)) bonds.emplace_back(k, m);
    }
  const auto ok = rockdem::measure::well_bonded(gr.x.size(), bonds, 3);
  for (const index_t k : picked) CHECK_FALSE(ok[k]);
  // The nearest disks with three bonds or more, 0.76 mm from the monitored points (ties go to
  // the lower index): for (10, 3) and (10, 57) mm, (10.3, 2.3) and (10.3, 56.3) before
  // (9.3, 3.3) and (9.3, 57.3); for (1, 30) mm, (1.3, 29.3), (0.3, 30.3) on the left edge
  // keeping two; for (19, 30) mm, (18.3, 30.3), (19.3, 29.3) on the right edge keeping two.
  const auto g = rockdem::measure::place_gauges(gr.x, 0.0, 0.0, 0.020, 0.060, 0.9, ok);
  CHECK(g.axial.lo == 2 * 20 + 10);
  CHECK(g.axial.hi == 56 * 20 + 10);
  CHECK(g.radial.lo == 29 * 20 + 1);
  CHECK(g.radial.hi == 30 * 20 + 18);
  // Without the mask, the paper's rule: the nearest disks.
  const auto plain = rockdem::measure::place_gauges(gr.x, 0.0, 0.0, 0.020, 0.060);
  CHECK(plain.axial.lo == picked[0]);
  // A mask of the wrong size, or one that admits no disk, is refused.
  CHECK_THROWS_AS(
      rockdem::measure::place_gauges(gr.x, 0.0, 0.0, 0.020, 0.060, 0.9, std::vector<bool>(3, true)),
      rockdem::parameter_error);
  CHECK_THROWS_AS(rockdem::measure::place_gauges(gr.x, 0.0, 0.0, 0.020, 0.060, 0.9,
                                                 std::vector<bool>(gr.x.size(), false)),
                  rockdem::parameter_error);
}

TEST_CASE("place_edge_gauges and lateral_rows: the rows' mean and largest widening, by hand") {
  // A 10 x 30 mm grid, 5 rows over the 30 mm height: row k at y = 3 + 6 k mm, between the
  // centres nearest to (0, y) and (10, y): columns 0 and 9 (x 0.3 and 9.3 mm), span 9 mm.
  const grid g(10, 30);
  const auto rows = rockdem::measure::place_edge_gauges(g.x, 0, 0, 10e-3, 30e-3, 5);
  REQUIRE(rows.size() == 5);
  for (int k = 0; k < 5; ++k) {
    CAPTURE(k);
    CHECK(rows[k].lo == g.nearest_mm(0, 3 + 6 * k));
    CHECK(rows[k].hi == g.nearest_mm(9.3, 3 + 6 * k));  // the last column, i = 9
    CHECK(rows[k].axis == 0);
    CHECK(std::abs(rows[k].span0 - 9e-3) < 1e-15);
  }
  // The right edge particle of row 1 moves out by 0.09 mm (1% of the span), that of row 3 by
  // 0.045 mm, that of row 4 in by 0.018 mm: widenings 1%, 0, 0.5%, 0, -0.2%... in rows 1, 3, 4.
  struct fake_sim {
    struct {
      struct {
        std::vector<vec2> x;
      } particles;
    } st;
  } s;
  s.st.particles.x = g.x;
  s.st.particles.x[rows[1].hi].x() += 0.09e-3;
  s.st.particles.x[rows[3].hi].x() += 0.045e-3;
  s.st.particles.x[rows[4].hi].x() -= 0.018e-3;
  rockdem::control::lateral_rows f;
  f.rows = rows;
  const int rig = 0;
  CHECK(std::abs(f(s, rig) - (0.01 + 0.005 - 0.002) / 5) < 1e-12);
  f.largest = true;
  CHECK(std::abs(f(s, rig) - 0.01) < 1e-12);
  // The mid-height radial gauge of place_gauges sits on row 2 (y = 15 mm), which did not move.
  const auto mid = rockdem::measure::place_gauges(s.st.particles.x, 0, 0, 10e-3, 30e-3);
  CHECK(mid.radial_strain(s.st.particles.x) == 0.0);
  CHECK_THROWS_AS(rockdem::measure::place_edge_gauges(g.x, 0, 0, 10e-3, 30e-3, 0),
                  rockdem::parameter_error);
}
