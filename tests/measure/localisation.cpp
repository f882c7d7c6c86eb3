// Tests of the shear-localisation measure (measure/localisation.hpp): cracks along one inclined
// line put all their energy in one band at the line's angle; two distant parallel lines split it
// in two bands; an even spread gives about the share of the area a band covers; cracks up to the
// step are left out; the energy and the count are the sums worked by hand; and bad sizes are
// refused by name.
#include <rockdem/measure/localisation.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace {

using rockdem::vec2;
using rockdem::bond::crack;

crack at(vec2 x, double energy, std::uint64_t step = 10) {
  crack c;
  c.position = x;
  c.energy = energy;
  c.step = step;
  return c;
}

}  // namespace

TEST_CASE("crack_band: cracks along one line lie in one band at its angle") {
  // A line 45 mm long in a 50 mm square, a band 2 mm wide: a band turned by 3 degrees or more
  // off the line is over 2.3 mm across it, so only angles within 2.5 degrees of the line's hold
  // every crack.
  const double W = 0.05, H = 0.05, w = 2e-3;
  for (int deg : {0, 30, 60, 90, 135}) {
    CAPTURE(deg);
    const double phi = deg * std::numbers::pi / 180;
    const vec2 dir(std::cos(phi), std::sin(phi));
    std::vector<crack> cracks;
    double total = 0;
    for (int k = -15; k <= 15; ++k) {
      const double e = 1.0 + 0.1 * ((k + 15) % 3);
      cracks.push_back(at(vec2(W / 2, H / 2) + 1.5e-3 * k * dir, e));
      total += e;
    }
    const auto b = rockdem::measure::crack_band(cracks, 0, W, H, w);
    CHECK(b.cracks == 31);
    CHECK(std::abs(b.energy - total) < 1e-12);
    CHECK(std::abs(b.fraction - 1.0) < 1e-12);
    const double off = std::abs(b.angle_deg - deg);
    CHECK(std::min(off, 180 - off) <= 2.5);
    CHECK(b.band());
  }
}

TEST_CASE("crack_band: two distant parallel lines hold half each; the second band finds the rest") {
  const double W = 0.05, H = 0.14;
  std::vector<crack> cracks;
  for (int k = 0; k < 30; ++k) {
    cracks.push_back(at(vec2(0.002 + k * 0.0015, 0.02), 2.0));
    cracks.push_back(at(vec2(0.002 + k * 0.0015, 0.12), 2.0));
  }
  const auto b = rockdem::measure::crack_band(cracks, 0, W, H, 0.2 * W);
  CHECK(std::abs(b.fraction - 0.5) < 1e-12);
  CHECK(b.angle_deg == 0);
  CHECK(std::abs(b.two_bands - 1.0) < 1e-12);
}

TEST_CASE("crack_band: an even spread gives the share of the area a band covers") {
  const double W = 0.05, H = 0.14, w = 0.2 * W;
  std::vector<crack> cracks;
  for (double y = 0.0005; y < H; y += 0.001)
    for (double x = 0.0005; x < W; x += 0.001) cracks.push_back(at(vec2(x, y), 1.0));
  const auto b = rockdem::measure::crack_band(cracks, 0, W, H, w);
  // The widest chord of the rectangle is its diagonal; a band along it covers about
  // w sqrt(W^2 + H^2) / (W H) of the area.
  const double diagonal = w * std::hypot(W, H) / (W * H);
  CHECK(b.uniform_fraction == doctest::Approx(diagonal).epsilon(0.1));
  CHECK(b.fraction == doctest::Approx(b.uniform_fraction).epsilon(0.1));
  CHECK_FALSE(b.band());
}

TEST_CASE("crack_band: cracks up to the step are left out; no cracks, no band") {
  std::vector<crack> cracks = {at(vec2(0.01, 0.01), 5.0, 100), at(vec2(0.04, 0.13), 1.0, 101)};
  const auto b = rockdem::measure::crack_band(cracks, 100, 0.05, 0.14, 0.01);
  CHECK(b.cracks == 1);
  CHECK(b.energy == 1.0);
  CHECK(b.fraction == 1.0);
  const auto none = rockdem::measure::crack_band({}, 0, 0.05, 0.14, 0.01);
  CHECK(none.cracks == 0);
  CHECK(none.fraction == 0);
  CHECK(none.two_bands == 0);
  CHECK(none.uniform_fraction > 0);
  CHECK_THROWS_WITH_AS(rockdem::measure::crack_band({}, 0, 0.05, 0.14, 0.0),
                       doctest::Contains("band_width"), rockdem::parameter_error);
}
