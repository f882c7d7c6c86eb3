#pragma once
/// @file
/// @brief Strain gauges as in the paper (Fig 5, eq 25-26): pairs of monitored particles whose
/// change of distance gives the axial and radial strain, positive in shortening.

#include "rockdem/core/error.hpp"
#include "rockdem/core/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace rockdem::measure {

/// @brief Two particles and the axis along which their distance is measured.
struct gauge {
  index_t lo = 0, hi = 0;  ///< particle 2 and 4 (axial) or 1 and 3 (radial) of eq 25-26
  int axis = 1;            ///< 0: x (radial), 1: y (axial)
  double span0 = 0;        ///< initial separation along the axis, m

  /// @brief Eq 25 / 26: ((s0) - (s_t)) / s0, positive when the gauge shortens.
  double strain(const std::vector<vec2>& x) const {
    const double s = x[hi][axis] - x[lo][axis];
    return (span0 - s) / span0;
  }
};

/// @brief The particle closest to a point (ties broken by index: deterministic), among those
/// with `eligible[i]` where `eligible` is not empty.
inline index_t nearest(const std::vector<vec2>& x, const vec2& target,
                       const std::vector<bool>& eligible = {}) {
  if (!eligible.empty() && eligible.size() != x.size())
    throw parameter_error("gauge: " + std::to_string(eligible.size()) + " eligibility flags for " +
                          std::to_string(x.size()) + " particles");
  index_t best = 0;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!eligible.empty() && !eligible[i]) continue;
    const double e = (x[i] - target).squaredNorm();
    if (e < d) {
      d = e;
      best = static_cast<index_t>(i);
    }
  }
  return best;
}

/// @brief A gauge between the particles nearest to two points on one axis (among the eligible,
/// as for nearest()).
inline gauge make_gauge(const std::vector<vec2>& x, const vec2& lo, const vec2& hi, int axis,
                        const std::vector<bool>& eligible = {}) {
  if (!eligible.empty() && std::find(eligible.begin(), eligible.end(), true) == eligible.end())
    throw parameter_error("gauge: no particle is eligible");
  gauge g;
  g.lo = nearest(x, lo, eligible);
  g.hi = nearest(x, hi, eligible);
  g.axis = axis;
  g.span0 = x[g.hi][axis] - x[g.lo][axis];
  if (!(g.span0 > 0)) throw parameter_error("gauge: the two monitored particles coincide");
  return g;
}

/// @brief Axial and radial gauges of a region [x0, x0+w] x [y0, y0+h]: four particles near the
/// middle of its edges, `span` (paper: 90%) of the width and height apart (Fig 5, Fig 13).
struct region_gauges {
  gauge axial, radial;
  double axial_strain(const std::vector<vec2>& x) const { return axial.strain(x); }
  double radial_strain(const std::vector<vec2>& x) const { return radial.strain(x); }
};

/// @brief The gauges of a region; with `eligible` not empty, each on the nearest eligible
/// particle (for example the well-bonded ones: well_bonded()).
inline region_gauges place_gauges(const std::vector<vec2>& x, double x0, double y0, double w,
                                  double h, double span = 0.9,
                                  const std::vector<bool>& eligible = {}) {
  require_open("gauge_span", span, 0.0, 1.0 + 1e-12);
  const double cx = x0 + 0.5 * w, cy = y0 + 0.5 * h;
  const double mx = 0.5 * (1.0 - span), my = 0.5 * (1.0 - span);
  region_gauges g;
  g.axial = make_gauge(x, {cx, y0 + my * h}, {cx, y0 + (1.0 - my) * h}, 1, eligible);
  g.radial = make_gauge(x, {x0 + mx * w, cy}, {x0 + (1.0 - mx) * w, cy}, 0, eligible);
  return g;
}

/// @brief `rows` radial gauges spread over the height of [x0, x0+w] x [y0, y0+h], each between
/// the particles nearest to the left and the right edge at the middle of its row (row k at
/// y0 + (k + 1/2) h / rows): the specimen's lateral extent, row by row, where the paper's single
/// radial gauge sees the middle of the height only.
inline std::vector<gauge> place_edge_gauges(const std::vector<vec2>& x, double x0, double y0,
                                            double w, double h, int rows) {
  if (!(rows >= 1 && rows <= 1000))
    rockdem::detail::throw_range("edge_gauge_rows", rows, "[1, 1000]");
  std::vector<gauge> g;
  g.reserve(static_cast<std::size_t>(rows));
  for (int k = 0; k < rows; ++k) {
    const double y = y0 + (k + 0.5) * h / rows;
    g.push_back(make_gauge(x, {x0, y}, {x0 + w, y}, 0));
  }
  return g;
}

/// @brief How many bonds each of n particles has in `bonds` (pairs of indices).
template <class Bonds>
std::vector<int> bond_counts(std::size_t n, const Bonds& bonds) {
  std::vector<int> degree(n, 0);
  for (const auto& [a, b] : bonds) ++degree[a], ++degree[b];
  return degree;
}

/// @brief Which of n particles have at least `min_bonds` bonds in `bonds` (pairs of indices).
template <class Bonds>
std::vector<bool> well_bonded(std::size_t n, const Bonds& bonds, int min_bonds) {
  const std::vector<int> degree = bond_counts(n, bonds);
  std::vector<bool> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = degree[i] >= min_bonds;
  return out;
}

/// @brief The 3 x 3 local regions of section 5.3 (Fig 13), numbered 1..9 row by row from the
/// top left as in the paper's figure; element k-1 is region k.
inline std::array<region_gauges, 9> place_local_gauges(const std::vector<vec2>& x, double x0,
                                                       double y0, double w, double h,
                                                       double span = 0.9) {
  std::array<region_gauges, 9> g;
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col)
      g[3 * row + col] =
          place_gauges(x, x0 + col * w / 3.0, y0 + (2 - row) * h / 3.0, w / 3.0, h / 3.0, span);
  return g;
}

}  // namespace rockdem::measure
