// Tests of the optional spatial ordering of a packing (specimen::sort_spatially, the size sweep's
// remedy for cache misses, docs/performance.md): the Hilbert index on small grids (a bijection
// whose consecutive cells are edge neighbours), renumbering keeps every disk and every bonded
// pair (checked geometrically), bonds stay i < j and sorted, neighbours end up closer in memory;
// the row order (specimen::sort_by_rows) puts a bond's disks at most two rows apart; a
// non-permutation is refused.
#include "rockdem/core/error.hpp"
#include "rockdem/lab/brazilian.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/specimen/constructive_packing.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace {

using rockdem::index_t;
using rockdem::specimen::packing;
using rockdem::specimen::packing_params;
using rockdem::specimen::rectangle;

constexpr double mm = 1e-3;

using disk = std::tuple<double, double, double>;
using bond_geometry = std::array<double, 4>;  // the two centres, the lower (x, y) first

std::vector<disk> disks(const packing& pk) {
  std::vector<disk> d;
  for (std::size_t i = 0; i < pk.r.size(); ++i) d.emplace_back(pk.x[i], pk.y[i], pk.r[i]);
  std::sort(d.begin(), d.end());
  return d;
}

std::vector<bond_geometry> bonds(const packing& pk) {
  std::vector<bond_geometry> b;
  for (const auto& [i, j] : pk.bonds) {
    std::pair<double, double> p{pk.x[i], pk.y[i]}, q{pk.x[j], pk.y[j]};
    if (q < p) std::swap(p, q);
    b.push_back({p.first, p.second, q.first, q.second});
  }
  std::sort(b.begin(), b.end());
  return b;
}

/// The fraction of bonds whose disks are more than `window` places apart in memory.
double far_fraction(const packing& pk, index_t window) {
  double far = 0;
  for (const auto& [i, j] : pk.bonds) far += j - i > window;
  return far / static_cast<double>(pk.bonds.size());
}

}  // namespace

TEST_CASE("hilbert_index: a bijection on the grid whose consecutive cells are edge neighbours") {
  using rockdem::specimen::detail::hilbert_index;
  // The order-1 curve by hand: (0,0), (0,1), (1,1), (1,0).
  CHECK(hilbert_index(2, 0, 0) == 0);
  CHECK(hilbert_index(2, 0, 1) == 1);
  CHECK(hilbert_index(2, 1, 1) == 2);
  CHECK(hilbert_index(2, 1, 0) == 3);
  for (std::uint64_t side : {2u, 4u, 8u, 32u}) {
    CAPTURE(side);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> cell(side * side, {side, side});
    for (std::uint64_t x = 0; x < side; ++x)
      for (std::uint64_t y = 0; y < side; ++y) {
        const std::uint64_t d = hilbert_index(side, x, y);
        REQUIRE(d < side * side);
        REQUIRE(cell[d].first == side);  // not seen before
        cell[d] = {x, y};
      }
    for (std::size_t d = 1; d < cell.size(); ++d) {
      const auto dx =
          static_cast<long long>(cell[d].first) - static_cast<long long>(cell[d - 1].first);
      const auto dy =
          static_cast<long long>(cell[d].second) - static_cast<long long>(cell[d - 1].second);
      CHECK(std::llabs(dx) + std::llabs(dy) == 1);
    }
  }
}

TEST_CASE("sort_spatially keeps the disks and the bonded pairs and brings neighbours closer") {
  const packing_params p{0.3 * mm, 0.6 * mm, 3};
  const packing original = rockdem::specimen::pack(rectangle{30 * mm, 40 * mm}, p);
  packing sorted = original;
  rockdem::specimen::sort_spatially(sorted);
  REQUIRE(sorted.r.size() == original.r.size());
  CHECK(sorted.bonds.size() == original.bonds.size());
  CHECK(disks(sorted) == disks(original));
  CHECK(bonds(sorted) == bonds(original));
  CHECK(std::is_sorted(sorted.bonds.begin(), sorted.bonds.end()));
  for (const auto& [i, j] : sorted.bonds) CHECK(i < j);
  const auto s0 = rockdem::specimen::stats(original), s1 = rockdem::specimen::stats(sorted);
  CHECK(s1.porosity == doctest::Approx(s0.porosity).epsilon(1e-12));  // summed in another order
  CHECK(s1.min_contacts == s0.min_contacts);
  CHECK(s1.max_overlap == s0.max_overlap);
  // The advancing front numbers disks by distance from the boundary, so that neighbours within
  // one layer are up to a layer's length apart; along the Hilbert curve most are a few apart.
  for (index_t window : {8u, 16u, 32u, 64u})
    MESSAGE("bonds joining disks more than ", window, " places apart: packing order ",
            far_fraction(original, window), ", Hilbert order ", far_fraction(sorted, window), " (",
            original.r.size(), " disks)");
  CHECK(far_fraction(sorted, 32) < 0.5 * far_fraction(original, 32));
  // Deterministic, and sorting again changes nothing.
  packing twice = sorted;
  rockdem::specimen::sort_spatially(twice);
  CHECK(twice.x == sorted.x);
  CHECK(twice.y == sorted.y);
  CHECK(twice.bonds == sorted.bonds);
}

TEST_CASE("sort_by_rows keeps the disks and bonds; a bond's disks are at most two rows apart") {
  const packing_params p{0.3 * mm, 0.6 * mm, 4};
  for (const auto& box : {rectangle{30 * mm, 40 * mm}, rectangle{40 * mm, 25 * mm}}) {
    CAPTURE(box.width);
    const packing original = rockdem::specimen::pack(box, p);
    packing sorted = original;
    rockdem::specimen::sort_by_rows(sorted);
    REQUIRE(sorted.r.size() == original.r.size());
    CHECK(disks(sorted) == disks(original));
    CHECK(bonds(sorted) == bonds(original));
    CHECK(std::is_sorted(sorted.bonds.begin(), sorted.bonds.end()));
    for (const auto& [i, j] : sorted.bonds) CHECK(i < j);
    // Rows two mean diameters high across the longer side, each along the shorter one: the row
    // number never decreases along the new order, and within a row the coordinate along it
    // never does either.
    const bool along_x = box.width <= box.height;
    const std::vector<double>& along = along_x ? sorted.x : sorted.y;
    const std::vector<double>& across = along_x ? sorted.y : sorted.x;
    double rsum = 0;
    for (double r : sorted.r) rsum += r;
    const double h = 4.0 * rsum / static_cast<double>(sorted.r.size());
    const double c0 = *std::min_element(across.begin(), across.end());
    std::vector<long> row(sorted.r.size());
    std::vector<std::size_t> count;
    for (std::size_t k = 0; k < row.size(); ++k) {
      row[k] = static_cast<long>(std::floor((across[k] - c0) / h));
      if (count.size() <= static_cast<std::size_t>(row[k])) count.resize(row[k] + 1, 0);
      ++count[row[k]];
      if (k > 0) {
        CHECK(row[k] >= row[k - 1]);
        if (row[k] == row[k - 1]) CHECK(along[k] >= along[k - 1]);
      }
    }
    // A bond is shorter than a row is high, so its disks share a row or sit in adjacent ones:
    // at most two rows' worth of places apart.
    const std::size_t widest = *std::max_element(count.begin(), count.end());
    for (const auto& [i, j] : sorted.bonds) {
      CHECK(row[j] - row[i] <= 1);
      CHECK(j - i < 2 * widest);
    }
  }
}

TEST_CASE(
    "pack_rectangle and pack_disk renumber as particle_order says (rows by default); other names "
    "refused") {
  rockdem::lab::specimen_options so;
  so.width = 12 * mm;
  so.height = 20 * mm;
  so.seed = 2;
  rockdem::lab::disk_options d;
  d.diameter = 15 * mm;
  d.seed = 3;
  const packing by_default = rockdem::lab::pack_rectangle(so).packing;
  const packing by_default_disk = rockdem::lab::pack_disk(d).packing;
  so.order = "packing";
  d.order = "packing";
  const packing plain = rockdem::lab::pack_rectangle(so).packing;
  const packing plain_disk = rockdem::lab::pack_disk(d).packing;
  for (const char* order : {"rows", "hilbert"}) {
    CAPTURE(order);
    packing expected = plain, expected_disk = plain_disk;
    if (std::string(order) == "rows") {
      rockdem::specimen::sort_by_rows(expected);
      rockdem::specimen::sort_by_rows(expected_disk);
    } else {
      rockdem::specimen::sort_spatially(expected);
      rockdem::specimen::sort_spatially(expected_disk);
    }
    so.order = order;
    d.order = order;
    const packing got = rockdem::lab::pack_rectangle(so).packing;
    const packing got_disk = rockdem::lab::pack_disk(d).packing;
    CHECK(got.x == expected.x);
    CHECK(got.bonds == expected.bonds);
    CHECK(got.x != plain.x);
    CHECK(got_disk.x == expected_disk.x);
    CHECK(got_disk.bonds == expected_disk.bonds);
    if (std::string(order) == "rows") {  // the default
      CHECK(by_default.x == got.x);
      CHECK(by_default_disk.x == got_disk.x);
    }
  }
  so.order = "zigzag";
  d.order = "";
  CHECK_THROWS_WITH_AS(rockdem::lab::pack_rectangle(so),
                       doctest::Contains("particle_order = 'zigzag' is not one of"),
                       rockdem::parameter_error);
  CHECK_THROWS_WITH_AS(rockdem::lab::pack_disk(d), doctest::Contains("particle_order"),
                       rockdem::parameter_error);
}

TEST_CASE("permute refuses an order that is not a permutation") {
  packing pk = rockdem::specimen::pack(rectangle{10 * mm, 10 * mm}, {0.5 * mm, 1.0 * mm, 1});
  const std::size_t n = pk.r.size();
  std::vector<index_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<index_t>(n - 1 - k);
  std::vector<index_t> repeated = order;
  repeated[0] = repeated[1];
  CHECK_THROWS_AS(rockdem::specimen::detail::permute(pk, repeated), rockdem::parameter_error);
  CHECK_THROWS_AS(rockdem::specimen::detail::permute(pk, std::vector<index_t>(n - 1)),
                  rockdem::parameter_error);
  // Reversing twice is the identity.
  const packing copy = pk;
  rockdem::specimen::detail::permute(pk, order);
  CHECK(pk.x.front() == copy.x.back());
  rockdem::specimen::detail::permute(pk, order);
  CHECK(pk.x == copy.x);
  CHECK(pk.bonds == copy.bonds);
}
