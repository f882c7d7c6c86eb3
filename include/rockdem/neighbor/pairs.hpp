#pragma once
/// @file
/// @brief Candidate pairs for contact detection: a cell list (O(N)) and the brute-force N^2
/// reference it is tested against. A pair (i, j), i < j, is a candidate when the gap between the
/// disks is below the Verlet skin and the pair is not bonded.

#include "rockdem/core/error.hpp"
#include "rockdem/core/space.hpp"
#include "rockdem/core/types.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rockdem::neighbor {

using pair_list = std::vector<std::pair<index_t, index_t>>;

/// @brief Pairs that contact detection skips (the intact bonds), as sorted partner lists (CSR).
struct exclusion {
  std::vector<index_t> offset;   ///< size n + 1
  std::vector<index_t> partner;  ///< partners of i in [offset[i], offset[i+1]), sorted

  /// @brief Build from a list of pairs over n particles.
  template <class PairRange, class GetPair>
  void build(std::size_t n, const PairRange& pairs, GetPair get) {
    offset.assign(n + 1, 0);
    for (const auto& p : pairs) {
      auto [a, b] = get(p);
      ++offset[a + 1];
      ++offset[b + 1];
    }
    for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
    partner.resize(offset[n]);
    std::vector<index_t> fill(offset.begin(), offset.end() - 1);
    for (const auto& p : pairs) {
      auto [a, b] = get(p);
      partner[fill[a]++] = b;
      partner[fill[b]++] = a;
    }
    for (std::size_t i = 0; i < n; ++i)
      std::sort(partner.begin() + offset[i], partner.begin() + offset[i + 1]);
  }
  bool excluded(index_t i, index_t j) const {
    if (offset.empty()) return false;
    return std::binary_search(partner.begin() + offset[i], partner.begin() + offset[i + 1], j);
  }
  /// @brief Free the lists (excluding nothing until built again).
  void release() {
    std::vector<index_t>().swap(offset);  // (`offset = {}` would keep the capacity)
    std::vector<index_t>().swap(partner);
  }
  /// @brief Memory held, bytes.
  std::size_t bytes() const { return (offset.capacity() + partner.capacity()) * sizeof(index_t); }
};

inline std::uint64_t pair_key(index_t a, index_t b) {
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

/// @brief Reference: every pair tested, O(N^2). Sorted by (i, j).
inline pair_list brute_force_pairs(const std::vector<vec2>& x, const std::vector<double>& r,
                                   double skin, const exclusion& ex) {
  pair_list out;
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double reach = r[i] + r[j] + skin;
      if ((x[j] - x[i]).squaredNorm() < reach * reach &&
          !ex.excluded(static_cast<index_t>(i), static_cast<index_t>(j)))
        out.emplace_back(static_cast<index_t>(i), static_cast<index_t>(j));
    }
  return out;
}

/// @brief Cell list over the particles' bounding box, cells of side 2 r_max + skin (so only the
/// 3 x 3 neighbouring cells need testing). The number of cells is capped at about 2N: when
/// particles fly apart the cells grow instead of the memory.
class cell_list {
public:
  /// @brief All candidate pairs, sorted by (i, j), into `out`.
  void find_pairs(const std::vector<vec2>& x, const std::vector<double>& r, double skin,
                  const exclusion& ex, pair_list& out) {
    out.clear();
    const std::size_t n = x.size();
    if (n < 2) return;
    vec2 lo = x[0], hi = x[0];
    double rmax = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // Checked per point: min/max skip a NaN, whose cell index would then be undefined.
      if (!x[i].allFinite())
        throw instability_error("contact detection: the position of particle " + std::to_string(i) +
                                " is not finite");
      lo = lo.cwiseMin(x[i]);
      hi = hi.cwiseMax(x[i]);
      rmax = std::max(rmax, r[i]);
    }
    double h = 2.0 * rmax + skin;
    const vec2 ext = hi - lo;
    // Finite positions can still span more than the largest double (e.g. +-1e308): the cell
    // size would become inf, inf/inf a NaN cell count, and the cell indices undefined.
    if (!ext.allFinite())
      throw instability_error(
          "contact detection: the particles span a region too large to grid (extent " +
          std::to_string(ext.x()) + " m x " + std::to_string(ext.y()) +
          " m); positions must stay within +-1e307 m");
    const double max_cells = 2.0 * static_cast<double>(n) + 16.0;
    while ((std::floor(ext.x() / h) + 1) * (std::floor(ext.y() / h) + 1) > max_cells) h *= 1.5;
    nx_ = static_cast<std::size_t>(ext.x() / h) + 1;
    ny_ = static_cast<std::size_t>(ext.y() / h) + 1;
    const std::size_t ncell = nx_ * ny_;
    start_.assign(ncell + 1, 0);
    cell_of_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto cx = std::min(nx_ - 1, static_cast<std::size_t>((x[i].x() - lo.x()) / h));
      const auto cy = std::min(ny_ - 1, static_cast<std::size_t>((x[i].y() - lo.y()) / h));
      cell_of_[i] = static_cast<index_t>(cy * nx_ + cx);
      ++start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) start_[c + 1] += start_[c];
    members_.resize(n);
    fill_.assign(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members_[fill_[cell_of_[i]]++] = static_cast<index_t>(i);

    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t cx = cell_of_[i] % nx_, cy = cell_of_[i] / nx_;
      for (std::size_t yy = (cy ? cy - 1 : 0); yy <= std::min(ny_ - 1, cy + 1); ++yy)
        for (std::size_t xx = (cx ? cx - 1 : 0); xx <= std::min(nx_ - 1, cx + 1); ++xx) {
          const std::size_t c = yy * nx_ + xx;
          for (index_t k = start_[c]; k < start_[c + 1]; ++k) {
            const index_t j = members_[k];
            if (j <= i) continue;
            const double reach = r[i] + r[j] + skin;
            if ((x[j] - x[i]).squaredNorm() < reach * reach &&
                !ex.excluded(static_cast<index_t>(i), j))
              out.emplace_back(static_cast<index_t>(i), j);
          }
        }
    }
    std::sort(out.begin(), out.end());
  }

  std::size_t cells() const { return nx_ * ny_; }
  /// @brief Free the grid's arrays (find_pairs builds them again).
  void release() {
    for (auto* v : {&start_, &cell_of_, &members_, &fill_}) std::vector<index_t>().swap(*v);
  }
  /// @brief Memory held by the grid, bytes.
  std::size_t bytes() const {
    return (start_.capacity() + cell_of_.capacity() + members_.capacity() + fill_.capacity()) *
           sizeof(index_t);
  }

private:
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<index_t> start_, cell_of_, members_, fill_;
};

/// @brief The neighbour grid of a space (core/space.hpp): its `find_pairs` over the space's
/// positions gives the candidate pairs. The plane's is the cell list above.
template <class Space>
struct grid_of;
template <>
struct grid_of<space<2>> {
  using type = cell_list;
};

}  // namespace rockdem::neighbor
