#pragma once
/// @file
/// @brief Shear localisation: the straight band that holds the largest share of the crack
/// energy released after a step (the post-peak cracks of Fig 10 and 12), against the share an
/// even spread of cracks would put in a band of the same width.

#include "rockdem/bond/crack.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

namespace rockdem::measure {

/// @brief The best band of the cracks after a step (measure::crack_band).
struct band_measure {
  double fraction = 0;          ///< share of the crack energy in the best band
  double two_bands = 0;         ///< ... in the best band and the best one of the rest together
  double uniform_fraction = 0;  ///< largest share of the specimen's area in a band that wide
  double angle_deg = 0;         ///< inclination of the best band to the horizontal, 0-179
  double energy = 0;            ///< crack energy after the step, J/m
  std::size_t cracks = 0;       ///< cracks after the step
  /// @brief A share of 0.5 or more in one band counts as a shear band.
  bool band() const { return fraction >= 0.5; }
};

namespace detail {

/// @brief The largest weight within any window [t, t + w] of the points (position, weight),
/// and the window's lower edge; sorts `d`.
inline std::pair<double, double> best_window(std::vector<std::pair<double, double>>& d, double w) {
  std::sort(d.begin(), d.end());
  double best = 0, sum = 0, edge = d.empty() ? 0.0 : d.front().first;
  std::size_t lo = 0;
  for (std::size_t hi = 0; hi < d.size(); ++hi) {
    sum += d[hi].second;
    while (d[hi].first - d[lo].first > w) sum -= d[lo++].second;
    if (sum > best) best = sum, edge = d[lo].first;
  }
  return {best, edge};
}

/// @brief The unit normal of a line inclined by `deg` degrees to the horizontal.
inline vec2 band_normal(int deg) {
  const double phi = deg * std::numbers::pi / 180;
  return {-std::sin(phi), std::cos(phi)};
}

/// @brief The best band of width w among `cracks` (its share of `total`, its angle and lower
/// edge), over the inclinations 0-179 degrees, 1 degree apart, and every offset.
struct best_band_result {
  double share = 0;
  int angle = 0;
  double edge = 0;
};
inline best_band_result best_band(const std::vector<const bond::crack*>& cracks, double total,
                                  double w) {
  best_band_result best;
  if (!(total > 0)) return best;
  std::vector<std::pair<double, double>> d;
  for (int a = 0; a < 180; ++a) {
    const vec2 n = band_normal(a);
    d.clear();
    for (const auto* c : cracks) d.emplace_back(n.dot(c->position), c->energy);
    const auto [e, edge] = best_window(d, w);
    if (e / total > best.share) best = {e / total, a, edge};
  }
  return best;
}

}  // namespace detail

/// @brief The straight band of width `band_width` (m) that holds the largest share of the eq 15
/// crack energy of the cracks after step `after`, over every inclination (1 degree apart) and
/// offset; the best band among the cracks outside it (conjugate bands, or two splitting
/// fractures, hold their energy in two bands rather than one); and, for comparison, the largest
/// share of the specimen's area [0, width] x [0, height] that such a band covers (a grid of
/// points 4 per band width across): what cracks spread evenly would give.
inline band_measure crack_band(const std::vector<bond::crack>& cracks, std::uint64_t after,
                               double width, double height, double band_width) {
  require_positive("width", width);
  require_positive("height", height);
  require_positive("band_width", band_width);
  band_measure m;
  std::vector<const bond::crack*> post;
  for (const auto& c : cracks)
    if (c.step > after && std::isfinite(c.energy)) post.push_back(&c), m.energy += c.energy;
  m.cracks = post.size();
  std::vector<vec2> grid;
  const double h = band_width / 4;
  const auto points = [h](double length) {
    return static_cast<std::size_t>(std::ceil(length / h - 0.5));
  };
  for (std::size_t i = 0; i < points(height); ++i)
    for (std::size_t j = 0; j < points(width); ++j)
      grid.emplace_back((static_cast<double>(j) + 0.5) * h, (static_cast<double>(i) + 0.5) * h);
  std::vector<std::pair<double, double>> d;
  for (int a = 0; a < 180; ++a) {
    const vec2 n = detail::band_normal(a);
    d.clear();
    for (const auto& g : grid) d.emplace_back(n.dot(g), 1.0);
    m.uniform_fraction = std::max(m.uniform_fraction, detail::best_window(d, band_width).first /
                                                          static_cast<double>(grid.size()));
  }
  const detail::best_band_result first = detail::best_band(post, m.energy, band_width);
  m.fraction = first.share;
  m.angle_deg = first.angle;
  if (m.energy > 0) {
    const vec2 n = detail::band_normal(first.angle);
    std::vector<const bond::crack*> rest;
    for (const auto* c : post) {
      const double t = n.dot(c->position);
      if (t < first.edge || t > first.edge + band_width) rest.push_back(c);
    }
    m.two_bands = m.fraction + detail::best_band(rest, m.energy, band_width).share;
  }
  return m;
}

}  // namespace rockdem::measure
