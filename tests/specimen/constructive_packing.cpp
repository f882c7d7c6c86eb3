// Tests of the constructive packing (Shimizu et al. 2010, section 4.1, Fig 8). Every property is
// checked against a brute-force O(N^2) pass over all pairs: no overlap beyond tolerance, at least
// three contacts each, radii in range, every disk inside the domain, and the bond list equal to
// the brute-force list of touching pairs. Then the paper's specimens (51 x 143 mm and a 96 mm
// disk, r in [0.3, 0.6] mm: 9,457 and 9,401 particles in the paper), the corners and edges of
// Fig 8, determinism, radii_for_count and the parameter errors.
#include "rockdem/specimen/constructive_packing.hpp"

#include "rockdem/core/error.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using rockdem::index_t;
using rockdem::specimen::circle;
using rockdem::specimen::pack;
using rockdem::specimen::packing;
using rockdem::specimen::packing_params;
using rockdem::specimen::rectangle;

constexpr double pi = std::numbers::pi;
constexpr double mm = 1e-3;

/// Signed distance of disk i from the boundary (>= 0 inside), m.
double clearance(const packing& pk, std::size_t i, const rectangle& s) {
  return std::min({pk.x[i] - pk.r[i], s.width - pk.x[i] - pk.r[i], pk.y[i] - pk.r[i],
                   s.height - pk.y[i] - pk.r[i]});
}
double clearance(const packing& pk, std::size_t i, const circle& s) {
  const double R = 0.5 * s.diameter;
  return R - std::hypot(pk.x[i] - R, pk.y[i] - R) - pk.r[i];
}

/// All the properties of a finished packing, by brute force over all pairs.
template <class Shape>
void check_packing(const packing& pk, const Shape& shape, const packing_params& p) {
  const std::size_t n = pk.r.size();
  REQUIRE(n > 10);
  REQUIRE(pk.x.size() == n);
  REQUIRE(pk.y.size() == n);
  const double tol = p.contact_tolerance;

  double r_lo = std::numeric_limits<double>::infinity(), r_hi = 0.0, worst_clearance = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r_lo = std::min(r_lo, pk.r[i]);
    r_hi = std::max(r_hi, pk.r[i]);
    worst_clearance = std::min(worst_clearance, clearance(pk, i, shape));
  }
  CHECK(r_lo >= p.r_min);
  CHECK(r_hi <= p.r_max);
  CHECK(worst_clearance >= -tol);

  std::vector<std::pair<index_t, index_t>> touching;
  std::vector<std::size_t> contacts(n, 0);
  double max_overlap = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = pk.x[j] - pk.x[i], dy = pk.y[j] - pk.y[i];
      const double s = pk.r[i] + pk.r[j] + tol;
      if (dx * dx + dy * dy > s * s) continue;
      touching.emplace_back(static_cast<index_t>(i), static_cast<index_t>(j));
      ++contacts[i];
      ++contacts[j];
      max_overlap = std::max(max_overlap, pk.r[i] + pk.r[j] - std::hypot(dx, dy));
    }
  }
  CHECK(max_overlap <= tol);
  CHECK(*std::min_element(contacts.begin(), contacts.end()) >= 3);
  CHECK(pk.bonds == touching);

  const auto st = rockdem::specimen::stats(pk);
  CHECK(st.particles == n);
  CHECK(st.bonds == touching.size());
  CHECK(st.min_contacts >= 3.0);
  CHECK(st.max_overlap == doctest::Approx(max_overlap).epsilon(1e-6));
  CHECK(st.mean_coordination == doctest::Approx(2.0 * double(touching.size()) / double(n)));
  double solid = 0.0;
  for (double r : pk.r) solid += pi * r * r;
  CHECK(st.porosity == doctest::Approx(1.0 - solid / pk.area));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST_CASE("a small rectangle passes every brute-force check") {
  const rectangle shape{10 * mm, 20 * mm};
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    const packing_params p{0.3 * mm, 0.6 * mm, seed};
    const packing pk = pack(shape, p);
    CHECK(pk.area == doctest::Approx(200 * mm * mm));
    check_packing(pk, shape, p);
    const auto st = rockdem::specimen::stats(pk);
    CHECK(st.porosity > 0.12);
    CHECK(st.porosity < 0.22);
  }
}

TEST_CASE("a small circle passes every brute-force check") {
  const circle shape{20 * mm};
  for (std::uint64_t seed : {1u, 2u}) {
    CAPTURE(seed);
    const packing_params p{0.3 * mm, 0.6 * mm, seed};
    const packing pk = pack(shape, p);
    CHECK(pk.area == doctest::Approx(pi * 100 * mm * mm));
    check_packing(pk, shape, p);
  }
}

TEST_CASE("other radius ranges and tolerances pass the brute-force checks") {
  SUBCASE("ratio 4") {
    const packing_params p{0.15 * mm, 0.6 * mm, 7};
    check_packing(pack(rectangle{10 * mm, 15 * mm}, p), rectangle{10 * mm, 15 * mm}, p);
  }
  SUBCASE("ratio 1.5, circle") {
    const packing_params p{0.4 * mm, 0.6 * mm, 7};
    check_packing(pack(circle{15 * mm}, p), circle{15 * mm}, p);
  }
  SUBCASE("equal radii in a rectangle: the straight walls start a crystal") {
    const packing_params p{0.3 * mm, 0.3 * mm, 7};
    check_packing(pack(rectangle{10 * mm, 15 * mm}, p), rectangle{10 * mm, 15 * mm}, p);
  }
  SUBCASE("a tolerance of 1e-13 of the size: every tangency still counts") {
    const packing_params p{0.3 * mm, 0.6 * mm, 7, 1.5e-15};
    check_packing(pack(rectangle{10 * mm, 15 * mm}, p), rectangle{10 * mm, 15 * mm}, p);
  }
  SUBCASE("unit-free scale: metres as millimetres") {
    const packing_params p{0.3, 0.6, 7, 1e-6};
    check_packing(pack(rectangle{10, 15}, p), rectangle{10, 15}, p);
  }
}

TEST_CASE("the paper's specimens: 51 x 143 mm and a 96 mm disk, r in [0.3, 0.6] mm") {
  const packing_params p{0.3 * mm, 0.6 * mm, 1};

  const rectangle ucs{51 * mm, 143 * mm};
  const auto t0 = std::chrono::steady_clock::now();
  const packing pk = pack(ucs, p);
  const double t = seconds_since(t0);
  const auto st = rockdem::specimen::stats(pk);
  MESSAGE("51 x 143 mm: " << t << " s, " << st.particles << " particles (paper 9457), porosity "
                          << st.porosity << ", mean coordination " << st.mean_coordination
                          << ", removed in fix-up " << pk.removed_in_fixup);
  CHECK(t < 10.0);
  check_packing(pk, ucs, p);
  // Within 5 % of the paper's count; porosity of a dense packing of tangent disks.
  CHECK(double(st.particles) == doctest::Approx(9457).epsilon(0.05));
  CHECK(st.porosity > 0.14);
  CHECK(st.porosity < 0.19);
  CHECK(st.mean_coordination > 4.0);
  CHECK(pk.removed_in_fixup < st.particles / 100);
  // The radii stay close to the uniform distribution (mean 0.45 mm): pocket disks, sized to touch
  // three, are only a little smaller than the draws.
  double mean_r = 0.0;
  for (double r : pk.r) mean_r += r;
  mean_r /= double(pk.r.size());
  CHECK(mean_r > 0.95 * 0.45 * mm);
  CHECK(mean_r < 1.01 * 0.45 * mm);

  const circle brazilian{96 * mm};
  const auto t1 = std::chrono::steady_clock::now();
  const packing pc = pack(brazilian, p);
  const double tc = seconds_since(t1);
  const auto sc = rockdem::specimen::stats(pc);
  MESSAGE("96 mm disk: " << tc << " s, " << sc.particles << " particles (paper 9401), porosity "
                         << sc.porosity << ", mean coordination " << sc.mean_coordination
                         << ", removed in fix-up " << pc.removed_in_fixup);
  CHECK(tc < 10.0);
  check_packing(pc, brazilian, p);
  CHECK(double(sc.particles) == doctest::Approx(9401).epsilon(0.05));
  CHECK(sc.porosity > 0.14);
  CHECK(sc.porosity < 0.19);
}

TEST_CASE("Fig 8: a disk in every corner and closed chains of disks along the edges") {
  const rectangle shape{15 * mm, 30 * mm};
  const double tol = 1e-9;
  const packing pk = pack(shape, {0.3 * mm, 0.6 * mm, 3});
  const std::size_t n = pk.r.size();
  // Wall k touched: bottom, right, top, left.
  const auto on_wall = [&](std::size_t i, int k) {
    switch (k) {
      case 0:
        return pk.y[i] - pk.r[i] <= tol;
      case 1:
        return shape.width - pk.x[i] - pk.r[i] <= tol;
      case 2:
        return shape.height - pk.y[i] - pk.r[i] <= tol;
      default:
        return pk.x[i] - pk.r[i] <= tol;
    }
  };
  for (int k = 0; k < 4; ++k) {
    CAPTURE(k);
    std::size_t corner = 0;
    for (std::size_t i = 0; i < n; ++i) corner += on_wall(i, k) && on_wall(i, (k + 1) % 4);
    CHECK(corner == 1);
    // The disks on the wall, in order along it: neighbours touch, but for at most one gap (where
    // the closing disk would have been smaller than r_min, or the fix-up moved one).
    std::vector<std::pair<double, std::size_t>> chain;
    for (std::size_t i = 0; i < n; ++i)
      if (on_wall(i, k)) chain.emplace_back(k % 2 == 0 ? pk.x[i] : pk.y[i], i);
    std::sort(chain.begin(), chain.end());
    const double length = k % 2 == 0 ? shape.width : shape.height;
    CHECK(double(chain.size()) > length / (2 * 0.6 * mm));
    std::size_t gaps = 0;
    for (std::size_t q = 1; q < chain.size(); ++q) {
      const std::size_t i = chain[q - 1].second, j = chain[q].second;
      gaps += std::hypot(pk.x[j] - pk.x[i], pk.y[j] - pk.y[i]) - pk.r[i] - pk.r[j] > tol;
    }
    CHECK(gaps <= 1);
  }
}

TEST_CASE("the circle's edge is a closed ring of disks touching the boundary") {
  const circle shape{30 * mm};
  const double R = 15 * mm, tol = 1e-9;
  const packing pk = pack(shape, {0.3 * mm, 0.6 * mm, 5});
  std::vector<std::pair<double, std::size_t>> ring;
  for (std::size_t i = 0; i < pk.r.size(); ++i)
    if (clearance(pk, i, shape) <= tol) ring.emplace_back(std::atan2(pk.y[i] - R, pk.x[i] - R), i);
  std::sort(ring.begin(), ring.end());
  CHECK(double(ring.size()) > 2 * pi * R / (2 * 0.6 * mm));
  std::size_t gaps = 0;
  for (std::size_t q = 0; q < ring.size(); ++q) {
    const std::size_t i = ring[q].second, j = ring[(q + 1) % ring.size()].second;
    gaps += std::hypot(pk.x[j] - pk.x[i], pk.y[j] - pk.y[i]) - pk.r[i] - pk.r[j] > tol;
  }
  CHECK(gaps <= 1);
}

TEST_CASE("deterministic: the same seed gives identical arrays, another seed another packing") {
  const rectangle shape{10 * mm, 20 * mm};
  const packing a = pack(shape, {0.3 * mm, 0.6 * mm, 42});
  const packing b = pack(shape, {0.3 * mm, 0.6 * mm, 42});
  CHECK(a.x == b.x);
  CHECK(a.y == b.y);
  CHECK(a.r == b.r);
  CHECK(a.bonds == b.bonds);
  CHECK(a.removed_in_fixup == b.removed_in_fixup);
  const packing c = pack(shape, {0.3 * mm, 0.6 * mm, 43});
  CHECK(c.r != a.r);

  const packing d = pack(circle{20 * mm}, {0.3 * mm, 0.6 * mm, 42});
  const packing e = pack(circle{20 * mm}, {0.3 * mm, 0.6 * mm, 42});
  CHECK(d.x == e.x);
  CHECK(d.r == e.r);
  CHECK(pack(circle{20 * mm}, {0.3 * mm, 0.6 * mm, 43}).r != d.r);

  // The radius sequence is our own mapping of mt19937_64, the same with every standard library:
  // the corner disks have r_max, and the first edge disk, next to corner 0, has the first draw
  // mapped to [r_min, 0.75 r_max].
  const packing_params p{0.3 * mm, 0.6 * mm, 42};
  std::mt19937_64 g(42);
  const double u = double(g() >> 11) * 0x1.0p-53;
  const double hi = 0.75 * p.r_max;
  CHECK(a.r[4] == p.r_min + (hi - p.r_min) * u);
}

TEST_CASE("radii_for_count: the paper's reference and a round trip") {
  using rockdem::specimen::radii_for_count;
  const auto [r_min, r_max] = radii_for_count(51 * mm * 143 * mm, 9457);
  CHECK(r_max == doctest::Approx(2 * r_min));
  CHECK(r_min == doctest::Approx(0.3 * mm).epsilon(0.03));

  const auto [a, b] = radii_for_count(pi * 48 * mm * 48 * mm, 9401);
  CHECK(a == doctest::Approx(0.3 * mm).epsilon(0.03));
  CHECK(b == doctest::Approx(0.6 * mm).epsilon(0.03));

  // A user's resolution: 1,500 particles in a 20 x 40 mm specimen, ratio 3. Small specimens hold a
  // few per cent more than the estimate from the 51 x 143 mm one.
  const rectangle shape{20 * mm, 40 * mm};
  const auto [lo, hi] = radii_for_count(shape.width * shape.height, 1500, 3.0);
  CHECK(hi == doctest::Approx(3 * lo));
  const packing pk = pack(shape, {lo, hi, 1});
  MESSAGE("radii_for_count(800 mm^2, 1500, 3): r in [" << lo / mm << ", " << hi / mm << "] mm, "
                                                       << pk.r.size() << " particles");
  CHECK(double(pk.r.size()) == doctest::Approx(1500).epsilon(0.08));

  CHECK(rockdem::specimen::count_area_fraction(2.0) == doctest::Approx(0.871));
  CHECK(rockdem::specimen::count_area_fraction(2.25) == doctest::Approx(0.898));
  CHECK(rockdem::specimen::count_area_fraction(10.0) == doctest::Approx(1.844));

  CHECK_THROWS_WITH_AS(radii_for_count(0.0, 10), doctest::Contains("area"),
                       rockdem::parameter_error);
  CHECK_THROWS_WITH_AS(radii_for_count(1.0, 0), doctest::Contains("count"),
                       rockdem::parameter_error);
  CHECK_THROWS_WITH_AS(radii_for_count(1.0, 10, 0.5), doctest::Contains("ratio"),
                       rockdem::parameter_error);
}

TEST_CASE("parameter errors name the parameter, its value and the range") {
  using rockdem::parameter_error;
  const rectangle rect{10 * mm, 20 * mm};
  const circle disk{20 * mm};
  const double nan = std::numeric_limits<double>::quiet_NaN();

  CHECK_THROWS_WITH_AS(pack(rectangle{0.0, 20 * mm}, {0.3 * mm, 0.6 * mm}),
                       doctest::Contains("width = 0"), parameter_error);
  CHECK_THROWS_WITH_AS(pack(rectangle{10 * mm, -1.0}, {0.3 * mm, 0.6 * mm}),
                       doctest::Contains("height = -1"), parameter_error);
  CHECK_THROWS_WITH_AS(pack(rectangle{10 * mm, nan}, {0.3 * mm, 0.6 * mm}),
                       doctest::Contains("height"), parameter_error);
  CHECK_THROWS_WITH_AS(pack(circle{0.0}, {0.3 * mm, 0.6 * mm}), doctest::Contains("diameter"),
                       parameter_error);
  CHECK_THROWS_WITH_AS(pack(rect, {0.0, 0.6 * mm}), doctest::Contains("r_min = 0"),
                       parameter_error);
  CHECK_THROWS_WITH_AS(pack(rect, {-0.3 * mm, 0.6 * mm}), doctest::Contains("r_min"),
                       parameter_error);
  CHECK_THROWS_WITH_AS(pack(rect, {0.3 * mm, 0.2 * mm}), doctest::Contains("r_max = 0.0002"),
                       parameter_error);
  CHECK_THROWS_WITH_AS(pack(rect, {0.3 * mm, nan}), doctest::Contains("r_max"), parameter_error);
  // r_max too large for a few disks across the rectangle, or the circle.
  CHECK_THROWS_WITH_AS(pack(rect, {0.3 * mm, 3 * mm}),
                       doctest::Contains("min(width, height) / 8 = 0.00125"), parameter_error);
  CHECK_THROWS_WITH_AS(pack(disk, {0.3 * mm, 3 * mm}), doctest::Contains("diameter / 8 = 0.0025"),
                       parameter_error);
  // r_min so small that the count would run away.
  CHECK_THROWS_WITH_AS(pack(rectangle{1.0, 1.0}, {1e-6, 2e-6}),
                       doctest::Contains("at most 1e7 particles"), parameter_error);
  CHECK_THROWS_WITH_AS(pack(rect, {0.3 * mm, 0.6 * mm, 1, -1e-9}),
                       doctest::Contains("contact_tolerance = -1e-09"), parameter_error);
  CHECK_THROWS_WITH_AS(pack(rect, {0.3 * mm, 0.6 * mm, 1, 0.0}),
                       doctest::Contains("contact_tolerance = 0"), parameter_error);
  CHECK_THROWS_WITH_AS(pack(rect, {0.3 * mm, 0.6 * mm, 1, 0.1 * mm}),
                       doctest::Contains("contact_tolerance"), parameter_error);
  // Equal disks against a curved boundary cannot get three contacts each.
  CHECK_THROWS_WITH_AS(pack(disk, {0.3 * mm, 0.3 * mm}), doctest::Contains("r_max = 0.0003"),
                       parameter_error);
  // At the edge of validity: r_max = min(width, height) / 8 and D / 8 are accepted.
  CHECK_NOTHROW(pack(rectangle{8 * mm, 16 * mm}, {0.5 * mm, 1 * mm}));
  CHECK_NOTHROW(pack(circle{8 * mm}, {0.5 * mm, 1 * mm}));
}
