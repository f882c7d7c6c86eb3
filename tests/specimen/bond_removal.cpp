// Tests of specimen::remove_bonds (specimen/bond_removal.hpp) and of the packing options that
// apply it (lab::specimen_options::removed_bonds, lab::disk_options::removed_bonds): the number
// removed is round(fraction x bonds), the rest is a sorted subset of the packing's bonds, the
// draw depends on the seed alone, and the fraction is refused outside [0, 1) by name.
#include "rockdem/specimen/bond_removal.hpp"

#include "rockdem/lab/brazilian.hpp"
#include "rockdem/lab/ucs.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

rockdem::specimen::packing small_packing(std::uint64_t seed) {
  return rockdem::specimen::pack(rockdem::specimen::rectangle{0.02, 0.03},
                                 rockdem::specimen::packing_params{0.5e-3, 1.0e-3, seed});
}

std::string error_of(double fraction) {
  auto pk = small_packing(1);
  try {
    rockdem::specimen::remove_bonds(pk, fraction, 1);
  } catch (const rockdem::parameter_error& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("remove_bonds: round(f x n) bonds go, the rest is a sorted subset") {
  const auto original = small_packing(3);
  const std::size_t n = original.bonds.size();
  REQUIRE(n > 300);
  for (double f : {0.0, 0.1, 0.25, 0.5, 0.9}) {
    CAPTURE(f);
    auto pk = original;
    rockdem::specimen::remove_bonds(pk, f, 3);
    const auto expected = n - static_cast<std::size_t>(std::llround(f * static_cast<double>(n)));
    CHECK(pk.bonds.size() == expected);
    CHECK(std::is_sorted(pk.bonds.begin(), pk.bonds.end()));
    CHECK(std::adjacent_find(pk.bonds.begin(), pk.bonds.end()) == pk.bonds.end());
    CHECK(std::includes(original.bonds.begin(), original.bonds.end(), pk.bonds.begin(),
                        pk.bonds.end()));
    CHECK(pk.x == original.x);  // the geometry is the packing's
    CHECK(pk.r == original.r);
  }
}

TEST_CASE("remove_bonds: the same seed removes the same bonds, another seed others") {
  const auto original = small_packing(2);
  auto a = original, b = original, c = original;
  rockdem::specimen::remove_bonds(a, 0.25, 7);
  rockdem::specimen::remove_bonds(b, 0.25, 7);
  rockdem::specimen::remove_bonds(c, 0.25, 8);
  CHECK(a.bonds == b.bonds);
  CHECK(a.bonds.size() == c.bonds.size());
  CHECK(a.bonds != c.bonds);
  // A random draw: the kept bonds are spread over the list, not its head or tail. Each quarter
  // of the original list keeps about 75% of its bonds (binomial: sd about 4% here).
  const std::size_t n = original.bonds.size();
  for (int q = 0; q < 4; ++q) {
    const auto lo = original.bonds.begin() + static_cast<std::ptrdiff_t>(q * n / 4);
    const auto hi = original.bonds.begin() + static_cast<std::ptrdiff_t>((q + 1) * n / 4);
    const auto kept = std::count_if(lo, hi, [&](const auto& bond) {
      return std::binary_search(a.bonds.begin(), a.bonds.end(), bond);
    });
    CAPTURE(q);
    CHECK(std::abs(static_cast<double>(kept) / static_cast<double>(hi - lo) - 0.75) < 0.15);
  }
}

TEST_CASE("removed_bonds: the packing options apply it, and bad fractions are refused by name") {
  rockdem::lab::specimen_options so;
  so.width = 0.02;
  so.height = 0.03;
  so.r_min = 0.5e-3;
  so.r_max = 1.0e-3;
  so.seed = 4;
  const auto full = rockdem::lab::pack_rectangle(so);
  so.removed_bonds = 0.25;
  const auto fewer = rockdem::lab::pack_rectangle(so);
  auto by_hand = full.packing;
  rockdem::specimen::remove_bonds(by_hand, 0.25, 4);
  CHECK(fewer.packing.bonds == by_hand.bonds);
  CHECK(fewer.stats.bonds == by_hand.bonds.size());
  CHECK(fewer.stats.mean_coordination < 0.8 * full.stats.mean_coordination);

  rockdem::lab::disk_options d;
  d.diameter = 0.03;
  d.r_min = 0.5e-3;
  d.r_max = 1.0e-3;
  const auto disk = rockdem::lab::pack_disk(d);
  d.removed_bonds = 0.5;
  CHECK(rockdem::lab::pack_disk(d).packing.bonds.size() ==
        disk.packing.bonds.size() - static_cast<std::size_t>(std::llround(
                                        0.5 * static_cast<double>(disk.packing.bonds.size()))));

  for (double f : {-0.1, 1.0, 2.0}) {
    CAPTURE(f);
    const std::string what = error_of(f);
    CHECK(what.find("removed_bonds") != std::string::npos);
    CHECK(what.find("[0, 1)") != std::string::npos);
    so.removed_bonds = f;
    CHECK_THROWS_AS(so.validate(), rockdem::parameter_error);
  }
  CHECK(error_of(std::nan("")).find("removed_bonds") != std::string::npos);
}
