#pragma once
/// @file
/// @brief Constructive packing of disks (Shimizu et al. 2010, section 4.1 and Fig 8): corners,
/// edges, an advancing front of tangent disks, then a pass that gives every disk three contacts.
///
/// The algorithm, in the order of the paper:
/// 1. Corners (Fig 8a): a disk tangent to both walls of each corner. It has radius r_max, and its
///    two edge neighbours radii from [r_min, 0.75 r_max]: a corner disk can touch other disks only
///    on its inner quarter, and one no larger than its neighbours is shut in by them (three equal
///    disks leave a hole for a disk of only 0.41 r). With random corner radii the fix-up removed
///    about one disk per corner (105 in 20 specimens of 10 x 20 mm); with these, none.
/// 2. Edges (Fig 8b, c): disks of random radius tangent to the wall and to their predecessor.
///    Each edge is built from both of its corners towards its middle, where the last disk is sized
///    to touch the disk already there exactly; building from both ends keeps that closing disk
///    away from the corners, where the neighbouring edge's disks would get in its way. Where the
///    closing disk would be outside [r_min, r_max], the gap is closed by n equal disks instead
///    (the smallest n that fits the range), and where no n fits, the disk before is taken back and
///    the wider gap retried. A circle has one closed edge, built the same way both ways round.
/// 3. Interior (Fig 8d): each pair of nearby objects (disks or walls) offers two sites, the
///    positions tangent to both on either side. Sites are taken nearest the boundary first, so the
///    front advances inwards layer by layer. At a site, the largest disk that fits (found by
///    bisection on the radius) is taken when it is below r_max: it then touches a third object
///    and fills that pocket, "arranged to contact with at least three" as in the paper. Where even
///    r_max fits (the open front), the disk has a random radius. The fill ends when no site holds a
///    disk of radius r_min.
/// 4. Fix-up: a disk with fewer than three disk contacts (walls do not count: a bond joins two
///    particles) is, in this order of preference: enlarged and/or moved to the largest disk, up
///    to r_max, tangent to two objects near it that also touches a third disk, taking no
///    neighbour below three; given a new neighbour in a hole next to it (a hole that an earlier
///    removal or move opened); touched by a neighbour moved or enlarged, taking nobody below
///    three; moved even so; or removed. Where more disks are removed than kept, pack() throws.
///
/// On the paper's 51 x 143 mm specimen with r in [0.3, 0.6] mm this gives about 9,600 disks
/// (the paper: 9,457) at an area fraction of 0.84 and a coordination of 4.7, in 0.1 s; its 96 mm
/// Brazilian disk gets about 9,500 (the paper: 9,401). The radii stay close to uniform (mean
/// 0.443 mm instead of 0.45 mm: pocket disks are a little smaller than the draws).
///
/// Radii are drawn uniformly with a mapping of our own, so that a seed gives the same packing
/// with every standard library. The geometry uses only + - * / and sqrt, which IEEE 754 rounds
/// exactly, so a seed gives the same packing on every platform, as long as the compiler does not
/// contract a*b+c into fused multiply-adds or reorder floating-point arithmetic (-ffast-math).
///
/// Tangencies are exact to the rounding of the coordinates; a pocket disk is bisected to 1e-15 of
/// its radius. Overlaps stay below 1e-14 of the specimen size (the slack of the overlap test,
/// 1.4e-15 m for the paper's specimen); contact_tolerance must be at least 1e-13 of the size, so
/// that every constructed tangency counts as a contact.

#include "rockdem/core/error.hpp"
#include "rockdem/core/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace rockdem::specimen {

/// @brief The rectangle [0, width] x [0, height], m (uniaxial compression and tension tests).
struct rectangle {
  double width;
  double height;
};

/// @brief The disk of diameter `diameter`, m, centred at (D/2, D/2) (Brazilian test).
struct circle {
  double diameter;
};

/// @brief Parameters of the packing.
struct packing_params {
  double r_min;                     ///< smallest radius, m
  double r_max;                     ///< largest radius, m
  std::uint64_t seed = 1;           ///< seed of the radius sequence
  double contact_tolerance = 1e-9;  ///< m: a gap up to this counts as touching
};

/// @brief A packed specimen, structure of arrays.
struct packing {
  std::vector<double> x, y, r;  ///< centres and radii, m
  /// every pair with gap <= contact_tolerance, i < j, sorted
  std::vector<std::pair<index_t, index_t>> bonds;
  std::size_t removed_in_fixup = 0;  ///< disks removed for want of three contacts
  double area = 0;                   ///< area of the domain, m^2
};

/// @brief Summary of a packing.
struct packing_stats {
  std::size_t particles;
  std::size_t bonds;
  double porosity;           ///< 1 - sum(pi r^2) / area
  double mean_coordination;  ///< 2 bonds / particles
  double min_contacts;       ///< fewest bonds on one particle
  double max_overlap;        ///< largest r_i + r_j - |x_i - x_j| over the bonds, m (0 if none)
};

namespace detail {

/// @brief A uniform double in [lo, hi] from the top 53 bits of one draw (not
/// std::uniform_real_distribution, whose algorithm differs between standard libraries).
inline double uniform(std::mt19937_64& g, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(g() >> 11) * 0x1.0p-53;
}

/// @brief The centres of a disk of radius r that touch one object: a circle of radius
/// rho0 + s r about c (s = +1 outside a disk of radius rho0; s = -1 inside the circular boundary
/// of radius rho0), or the line n.p = d + r (a wall n.p >= d with inward unit normal n).
struct locus {
  bool line = false;
  vec2 c{0.0, 0.0};
  double rho0 = 0.0;
  double s = 1.0;
  vec2 n{0.0, 0.0};
  double d = 0.0;
};

inline locus disk_locus(const vec2& c, double a) { return {false, c, a, 1.0, {0.0, 0.0}, 0.0}; }
inline locus wall_locus(const vec2& n, double d) { return {true, {0.0, 0.0}, 0.0, 0.0, n, d}; }
inline locus boundary_locus(const vec2& c, double radius) {
  return {false, c, radius, -1.0, {0.0, 0.0}, 0.0};
}

/// @brief The interval of radii r for which the two loci meet.
inline std::pair<double, double> radius_range(const locus& A, const locus& B) {
  double lo = 0.0;
  double hi = std::numeric_limits<double>::infinity();
  // Each condition is alpha + beta r >= 0.
  const auto need = [&](double alpha, double beta) {
    if (beta > 0.0) {
      lo = std::max(lo, -alpha / beta);
    } else if (beta < 0.0) {
      hi = std::min(hi, -alpha / beta);
    } else if (alpha < 0.0) {
      hi = -1.0;
    }
  };
  if (A.line && B.line) {
    if (cross(A.n, B.n) == 0.0) hi = -1.0;
  } else if (A.line || B.line) {
    const locus& L = A.line ? A : B;
    const locus& C = A.line ? B : A;
    // |t| <= rho with t = n.c - d - r the distance of the circle's centre from the line.
    const double h = L.n.dot(C.c) - L.d;
    need(C.rho0 - h, C.s + 1.0);
    need(C.rho0 + h, C.s - 1.0);
  } else {
    // |rho_A - rho_B| <= distance <= rho_A + rho_B.
    const double dist = (B.c - A.c).norm();
    need(A.rho0 + B.rho0 - dist, A.s + B.s);
    need(dist - A.rho0 + B.rho0, B.s - A.s);
    need(dist + A.rho0 - B.rho0, A.s - B.s);
    need(A.rho0, A.s);
    need(B.rho0, B.s);
  }
  return {lo, hi};
}

/// @brief Where the loci meet for radius r: `side` = +1 or -1 picks one of the two points (to the
/// left or right of the line from A's centre to B's, or along +-(n.y, -n.x) on a line). The point
/// is a continuous function of r for a fixed side.
inline std::optional<vec2> meet(const locus& A, const locus& B, double r, int side) {
  // h^2 slightly below zero is rounding at the end of the radius range (the two loci just touch).
  const auto root = [](double h2, double scale2) -> std::optional<double> {
    if (h2 >= 0.0) return std::sqrt(h2);
    if (h2 > -1e-15 * scale2) return 0.0;
    return std::nullopt;
  };
  if (A.line && B.line) {
    if (side < 0) return std::nullopt;
    const double det = cross(A.n, B.n);
    if (det == 0.0) return std::nullopt;
    const double ea = A.d + r;
    const double eb = B.d + r;
    return vec2{(ea * B.n.y() - eb * A.n.y()) / det, (A.n.x() * eb - B.n.x() * ea) / det};
  }
  if (A.line || B.line) {
    const locus& L = A.line ? A : B;
    const locus& C = A.line ? B : A;
    const double rho = C.rho0 + C.s * r;
    if (rho < 0.0) return std::nullopt;
    const double t = L.n.dot(C.c) - L.d - r;
    const auto h = root((rho - t) * (rho + t), rho * rho);
    if (!h) return std::nullopt;
    const vec2 foot = C.c - t * L.n;
    return vec2{foot.x() + side * *h * L.n.y(), foot.y() - side * *h * L.n.x()};
  }
  const double ra = A.rho0 + A.s * r;
  const double rb = B.rho0 + B.s * r;
  if (ra < 0.0 || rb < 0.0) return std::nullopt;
  const vec2 ab = B.c - A.c;
  const double dist = ab.norm();
  if (dist == 0.0) return std::nullopt;
  const vec2 u = ab / dist;
  // The chord through both points, at distance a from A's centre and dist - a from B's. Measured
  // from the smaller circle, so that a disk touching the large circular boundary keeps its digits.
  const double q = (ra - rb) * (ra + rb) / dist;
  const bool from_a = ra <= rb;
  const double rs = from_a ? ra : rb;
  const double a = from_a ? 0.5 * (dist + q) : 0.5 * (dist - q);
  const auto h = root((rs - a) * (rs + a), rs * rs);
  if (!h) return std::nullopt;
  const vec2 o = from_a ? vec2(A.c + a * u) : vec2(B.c - a * u);
  return vec2{o.x() - side * *h * u.y(), o.y() + side * *h * u.x()};
}

/// @brief A domain: up to four walls (rectangle) or a circular boundary.
struct domain {
  bool round = false;
  double width = 0.0, height = 0.0;  // bounding box [0, width] x [0, height]
  vec2 centre{0.0, 0.0};
  double radius = 0.0;
  // Inward normals: bottom, right, top, left (zero for a round domain; Eigen leaves a
  // default-constructed vector uninitialised).
  std::array<vec2, 4> n{vec2::Zero(), vec2::Zero(), vec2::Zero(), vec2::Zero()};
  std::array<double, 4> d{};
  std::size_t walls = 0;
  double area = 0.0;
};

/// @brief The constructive packer: particles, a cell grid, the front and the fix-up.
class packer {
public:
  /// @brief An object a disk can touch: a particle index >= 0, or wall k as -1 - k (the circular
  /// boundary is wall 0).
  using obj = std::int64_t;
  static obj wall_id(std::size_t k) { return -1 - static_cast<obj>(k); }

  packer(const domain& dom, const packing_params& p)
      : dom_(dom), p_(p), gen_(p.seed), cell_(2.0 * p.r_max) {
    // Slack of the overlap test: above the rounding of the coordinates (1e-16 of the size), a
    // tenth of the smallest contact_tolerance allowed.
    slack_ = 1e-14 * std::max(dom.width, dom.height);
    nx_ = static_cast<std::size_t>(dom.width / cell_) + 1;
    ny_ = static_cast<std::size_t>(dom.height / cell_) + 1;
    cells_.resize(nx_ * ny_);
  }

  packing run() {
    if (dom_.round) {
      edges_circle();
    } else {
      corners_and_edges_rectangle();
    }
    fill_interior();
    fix_up();
    return result();
  }

private:
  struct site {
    double key;
    std::uint64_t seq;
    obj a, b;
    int side;
    bool operator>(const site& o) const { return key != o.key ? key > o.key : seq > o.seq; }
  };

  domain dom_;
  packing_params p_;
  std::mt19937_64 gen_;
  double cell_;
  double slack_ = 0.0;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<std::vector<index_t>> cells_;
  std::vector<vec2> c_;
  std::vector<double> r_;
  std::vector<char> alive_;
  std::vector<index_t> near_;
  std::vector<std::vector<index_t>> touch_;
  std::priority_queue<site, std::vector<site>, std::greater<>> front_;
  std::uint64_t seq_ = 0;
  std::size_t removed_ = 0;

  double draw() { return uniform(gen_, p_.r_min, p_.r_max); }

  // --- cell grid (cells of 2 r_max: touching disks are in the same or adjacent cells) ---------

  static std::size_t cell_index(double x, double cell, std::size_t n) {
    const double i = std::floor(x / cell);
    if (!(i > 0.0)) return 0;
    return i >= static_cast<double>(n - 1) ? n - 1 : static_cast<std::size_t>(i);
  }
  std::size_t cell_x(double x) const { return cell_index(x, cell_, nx_); }
  std::size_t cell_y(double y) const { return cell_index(y, cell_, ny_); }
  std::vector<index_t>& cell_of(const vec2& p) {
    return cells_[cell_y(p.y()) * nx_ + cell_x(p.x())];
  }

  index_t add(const vec2& p, double r) {
    const auto i = static_cast<index_t>(c_.size());
    c_.push_back(p);
    r_.push_back(r);
    alive_.push_back(1);
    cell_of(p).push_back(i);
    return i;
  }
  void unlink(index_t i) {
    auto& v = cell_of(c_[i]);
    v.erase(std::find(v.begin(), v.end(), i));
  }

  /// Every live particle whose centre is within `reach` of p, in near_.
  void gather(const vec2& p, double reach) {
    near_.clear();
    const std::size_t x0 = cell_x(p.x() - reach), x1 = cell_x(p.x() + reach);
    const std::size_t y0 = cell_y(p.y() - reach), y1 = cell_y(p.y() + reach);
    const double reach2 = reach * reach;
    for (std::size_t cy = y0; cy <= y1; ++cy)
      for (std::size_t cx = x0; cx <= x1; ++cx)
        for (index_t k : cells_[cy * nx_ + cx])
          if ((c_[k] - p).squaredNorm() <= reach2) near_.push_back(k);
  }

  // --- objects and placement -------------------------------------------------------------------

  locus locus_of(obj o) const {
    if (o >= 0) return disk_locus(c_[static_cast<std::size_t>(o)], r_[static_cast<std::size_t>(o)]);
    const auto k = static_cast<std::size_t>(-1 - o);
    if (dom_.round) return boundary_locus(dom_.centre, dom_.radius);
    return wall_locus(dom_.n[k], dom_.d[k]);
  }

  /// A centre and a reach such that `gather(centre, reach)` holds every particle that a placement
  /// at the site with radius <= hi could overlap.
  std::pair<vec2, double> anchor(const locus& A, const locus& B, double hi) const {
    // |p - c| = rho0 + r from a disk's centre; an overlapped disk is within r + r_max of p.
    for (const locus* L : {&A, &B})
      if (!L->line && L->s > 0.0) return {L->c, L->rho0 + 2.0 * hi + p_.r_max};
    if (!A.line || !B.line) return {dom_.centre, dom_.radius + p_.r_max};
    // A corner: the placement moves on a straight line from the corner point.
    const vec2 p0 = *meet(A, B, 0.0, +1);
    const vec2 p1 = *meet(A, B, hi, +1);
    return {p0, (p1 - p0).norm() + hi + p_.r_max};
  }

  /// No overlap (beyond slack_) of the disk (p, r) with the walls or the gathered particles,
  /// except objects a and b, which it touches by construction.
  bool fits(const vec2& p, double r, obj a, obj b) const {
    if (dom_.round) {
      if (a != -1 && b != -1 && dom_.radius - r - (p - dom_.centre).norm() < -slack_) return false;
    } else {
      for (std::size_t k = 0; k < dom_.walls; ++k) {
        const obj w = wall_id(k);
        if (w != a && w != b && dom_.n[k].dot(p) - dom_.d[k] - r < -slack_) return false;
      }
    }
    for (index_t k : near_) {
      if (k == a || k == b || !alive_[k]) continue;
      const double s = r + r_[k] - slack_;
      if ((c_[k] - p).squaredNorm() < s * s) return false;
    }
    return true;
  }

  struct fit {
    double r;
    vec2 p;
  };

  /// The largest radius in [lo, hi] whose placement at the site fits (bisection to 1e-15
  /// relative, keeping the fitting end), or nothing if lo does not fit. near_ must be gathered.
  std::optional<fit> largest_fit(const locus& A, const locus& B, obj a, obj b, int side, double lo,
                                 double hi) const {
    const auto plo = meet(A, B, lo, side);
    if (!plo || !fits(*plo, lo, a, b)) return std::nullopt;
    fit best{lo, *plo};
    if (const auto phi = meet(A, B, hi, side); phi && fits(*phi, hi, a, b)) return fit{hi, *phi};
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      const auto pm = meet(A, B, mid, side);
      if (pm && fits(*pm, mid, a, b)) {
        lo = mid;
        best = {mid, *pm};
      } else {
        hi = mid;
      }
    }
    return best;
  }

  /// The radius range of a site, clipped to [r_min, r_max]; empty if lo > hi.
  std::pair<double, double> site_range(const locus& A, const locus& B) const {
    // Kept 1e-13 inside the geometric range, where the loci cross at an angle and the meeting
    // point is exact to rounding rather than only to the square root of the rounding.
    const auto [lo, hi] = radius_range(A, B);
    return {std::max(lo * (1.0 + 1e-13), p_.r_min), std::min(hi * (1.0 - 1e-13), p_.r_max)};
  }

  // --- edges ----------------------------------------------------------------------------------

  /// Place a disk of radius r tangent to wall w and particle `pred` on `side`; where that overlaps
  /// other particles, slide it along the wall past them (each jump goes to the far end of one
  /// blocker's forbidden interval, so no free position is skipped). Returns the new particle, or
  /// nothing if the wall is blocked (by `stop`, by another wall or after too many jumps).
  std::optional<index_t> place_on_wall(obj w, index_t pred, int side, double r, index_t stop) {
    const locus W = locus_of(w);
    obj touch = pred;
    for (int jump = 0; jump < 16; ++jump) {
      const locus P = locus_of(touch);
      const auto p = meet(W, P, r, side);
      if (!p) return std::nullopt;
      gather(*p, r + p_.r_max);
      std::optional<index_t> blocker;
      for (index_t k : near_) {
        if (static_cast<obj>(k) == touch || !alive_[k]) continue;
        const double s = r + r_[k] - slack_;
        if ((c_[k] - *p).squaredNorm() < s * s && (!blocker || k < *blocker)) blocker = k;
      }
      if (!blocker) {
        if (!fits(*p, r, w, touch)) return std::nullopt;
        return add(*p, r);
      }
      if (*blocker == stop) return std::nullopt;
      touch = *blocker;
    }
    return std::nullopt;
  }

  /// The gap between particle T and the disk of radius r placed tangent to wall locus W and the
  /// disk (c, a) on `side`; +inf if there is no such placement.
  static double gap_to(const locus& W, const vec2& c, double a, int side, double r, const vec2& cT,
                       double rT) {
    const auto p = meet(W, disk_locus(c, a), r, side);
    if (!p) return std::numeric_limits<double>::infinity();
    return (*p - cT).norm() - rT - r;
  }

  /// The radius in [lo, hi] at which gap(r) (decreasing in r) reaches zero, keeping gap >= 0.
  template <class G>
  static double root_of_gap(G gap, double lo, double hi) {
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (gap(mid) >= 0.0 ? lo : hi) = mid;
    }
    return lo;
  }

  /// Build one edge along wall w. Phase 1 runs from particle `from` on side +1 until the centres
  /// pass `past(p)`; phase 2 runs from particle `to` on side -1 back towards the last disk of
  /// phase 1, and its last disk is sized to touch that disk exactly (Fig 8b).
  template <class Past>
  void build_edge(obj w, index_t from, index_t to, Past past) {
    const locus W = locus_of(w);
    // Next to a corner disk (of radius r_max), a disk from the lower part of the range, so that the
    // corner disk is not shut in by its two neighbours and can touch a third disk (with three of
    // similar size, the hole between them holds only a disk of 0.41 r).
    const auto next_radius = [&](index_t after) {
      // The four corner disks are particles 0 to 3.
      if (dom_.round || after >= 4) return draw();
      return uniform(gen_, p_.r_min, std::max(p_.r_min, 0.75 * p_.r_max));
    };
    index_t pred = from;
    for (std::size_t guard = 0; guard < 1000000; ++guard) {
      const auto n = place_on_wall(w, pred, +1, next_radius(pred), to);
      if (!n) break;
      pred = *n;
      if (past(c_[pred])) break;
    }
    const index_t target = pred;
    pred = to;
    const double rmin = p_.r_min, rmax = p_.r_max;
    std::vector<index_t> placed;
    for (std::size_t guard = 0; guard < 1000000 && pred != target; ++guard) {
      const vec2 cT = c_[target];
      const double rT = r_[target];
      // Close when one r_max disk reaches the target.
      if (gap_to(W, c_[pred], r_[pred], -1, rmax, cT, rT) <= 0.0) break;
      // A random radius, capped so that an r_min disk can still close the gap after it; where
      // even two r_min disks would overshoot, one r_max disk leaves the least gap.
      double r = next_radius(pred);
      const auto after = [&](double rr) {
        const auto p = meet(W, locus_of(pred), rr, -1);
        if (!p) return -1.0;
        return gap_to(W, *p, rr, -1, rmin, cT, rT);
      };
      if (after(r) < 0.0) r = after(rmin) < 0.0 ? rmax : root_of_gap(after, rmin, r);
      const auto n = place_on_wall(w, pred, -1, r, target);
      if (!n) break;
      placed.push_back(*n);
      pred = *n;
    }
    if (pred != target) close_edge(w, to, target, placed);
  }

  /// The n equal disks of radius s that continue the chain from disk (c, a) along wall W on side
  /// -1, and the least gap between any of them and disk T (negative: one overlaps T).
  static double chain_gap(const locus& W, vec2 c, double a, std::size_t n, double s, const vec2& cT,
                          double rT, std::vector<vec2>* out = nullptr) {
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < n; ++k) {
      const auto p = meet(W, disk_locus(c, a), s, -1);
      if (!p) return -std::numeric_limits<double>::infinity();
      c = *p;
      a = s;
      gap = std::min(gap, (c - cT).norm() - rT - s);
      if (out) out->push_back(c);
    }
    return gap;
  }

  /// Close the edge between the last disk of `placed` (or corner `to`) and `target` with n equal
  /// disks, the last touching `target` exactly (Fig 8b), for the smallest n whose radius is in
  /// [r_min, r_max]. Where no n works (n disks of r_max fall short and n + 1 of r_min overshoot,
  /// which narrow radius ranges make likely), the last disk placed is taken back and the span
  /// retried; after 16 tries the gap is left to the interior fill.
  void close_edge(obj w, index_t to, index_t target, std::vector<index_t>& placed) {
    const locus W = locus_of(w);
    const vec2 cT = c_[target];
    const double rT = r_[target];
    const double rmin = p_.r_min, rmax = p_.r_max;
    for (int backup = 0; backup <= 16; ++backup) {
      const index_t pred = placed.empty() ? to : placed.back();
      const vec2 c = c_[pred];
      const double a = r_[pred];
      for (std::size_t n = 1; n <= 64; ++n) {
        if (chain_gap(W, c, a, n, rmax, cT, rT) > 0.0) continue;
        if (chain_gap(W, c, a, n, rmin, cT, rT) < 0.0) break;
        const double s =
            root_of_gap([&](double ss) { return chain_gap(W, c, a, n, ss, cT, rT); }, rmin, rmax);
        std::vector<vec2> at;
        chain_gap(W, c, a, n, s, cT, rT, &at);
        // Every disk must clear the rest of the packing too (near a corner it might not).
        obj prev = pred;
        std::vector<index_t> added;
        bool ok = true;
        for (const vec2& p : at) {
          gather(p, s + rmax);
          if (!fits(p, s, w, prev)) {
            ok = false;
            break;
          }
          added.push_back(add(p, s));
          prev = added.back();
        }
        if (ok) return;
        while (!added.empty()) {
          pop_last();
          added.pop_back();
        }
        return;
      }
      if (placed.empty()) return;
      pop_last();
      placed.pop_back();
    }
  }

  /// Take back the particle added last.
  void pop_last() {
    unlink(static_cast<index_t>(c_.size() - 1));
    c_.pop_back();
    r_.pop_back();
    alive_.pop_back();
  }

  void corners_and_edges_rectangle() {
    const double W = dom_.width, H = dom_.height;
    // Fig 8a: a disk in each corner, tangent to both walls, of radius r_max (see the file comment).
    std::array<index_t, 4> corner{};
    for (int k = 0; k < 4; ++k) {
      const double r = p_.r_max;
      const vec2 p{k == 1 || k == 2 ? W - r : r, k >= 2 ? H - r : r};
      corner[static_cast<std::size_t>(k)] = add(p, r);
    }
    // Fig 8b, c: the four edges counter-clockwise, bottom from corner 0 to corner 1, and so on.
    for (int e = 0; e < 4; ++e) {
      const index_t from = corner[static_cast<std::size_t>(e)];
      const index_t to = corner[static_cast<std::size_t>((e + 1) % 4)];
      const vec2 dir{dom_.n[static_cast<std::size_t>(e)].y(),
                     -dom_.n[static_cast<std::size_t>(e)].x()};
      const vec2 a = c_[from];
      const double mid = 0.5 * dir.dot(c_[to] - a);
      build_edge(-1 - e, from, to, [dir, a, mid](const vec2& p) { return dir.dot(p - a) >= mid; });
    }
  }

  void edges_circle() {
    // The closed edge starts with one disk at the bottom, tangent inside the boundary.
    const double r = draw();
    const index_t first = add({dom_.centre.x(), dom_.centre.y() - dom_.radius + r}, r);
    // Phase 1 goes counter-clockwise until the centres pass the top (half way round).
    const vec2 u0 = c_[first] - dom_.centre;
    const vec2 C = dom_.centre;
    build_edge(-1, first, first, [u0, C](const vec2& p) { return cross(u0, p - C) <= 0.0; });
  }

  // --- interior -------------------------------------------------------------------------------

  /// Priority of a site: the distance of its placement from the boundary, so that the front
  /// advances inwards in layers and the two sides of a gap are filled before it closes.
  double depth(const vec2& p) const {
    if (dom_.round) return dom_.radius - (p - dom_.centre).norm();
    return std::min(std::min(p.x(), dom_.width - p.x()), std::min(p.y(), dom_.height - p.y()));
  }

  void push_site(obj a, obj b, int side) {
    const locus A = locus_of(a), B = locus_of(b);
    const auto [lo, hi] = site_range(A, B);
    if (lo > hi) return;
    const double rk = std::clamp(0.5 * (p_.r_min + p_.r_max), lo, hi);
    const auto p = meet(A, B, rk, side);
    if (!p) return;
    front_.push({depth(*p), seq_++, a, b, side});
  }

  /// Sites between particle n and every earlier particle and wall within reach of one disk.
  void push_sites(index_t n) {
    const double reach = 2.0 * p_.r_max;
    gather(c_[n], r_[n] + reach + p_.r_max);
    std::vector<index_t> pair_with;
    for (index_t k : near_)
      if (k < n && alive_[k] && (c_[k] - c_[n]).norm() - r_[k] - r_[n] < reach)
        pair_with.push_back(k);
    std::sort(pair_with.begin(), pair_with.end());
    for (index_t k : pair_with) {
      push_site(k, n, +1);
      push_site(k, n, -1);
    }
    if (dom_.round) {
      if (dom_.radius - (c_[n] - dom_.centre).norm() - r_[n] < reach) {
        push_site(-1, n, +1);
        push_site(-1, n, -1);
      }
    } else {
      for (std::size_t k = 0; k < dom_.walls; ++k) {
        if (dom_.n[k].dot(c_[n]) - dom_.d[k] - r_[n] < reach) {
          push_site(wall_id(k), n, +1);
          push_site(wall_id(k), n, -1);
        }
      }
    }
  }

  void fill_interior() {
    for (index_t i = 0; i < c_.size(); ++i) push_sites(i);
    while (!front_.empty()) {
      const site s = front_.top();
      front_.pop();
      if ((s.a >= 0 && !alive_[static_cast<std::size_t>(s.a)]) ||
          (s.b >= 0 && !alive_[static_cast<std::size_t>(s.b)]))
        continue;
      const locus A = locus_of(s.a), B = locus_of(s.b);
      const auto [lo, hi] = site_range(A, B);
      if (lo > hi) continue;
      const auto [centre, reach] = anchor(A, B, hi);
      gather(centre, reach);
      // A site that cannot hold an r_min disk is dead for good: the packing only fills up. The
      // largest disk that fits touches a third object if it is below r_max (a pocket); where r_max
      // fits (the open front), a random radius.
      auto f = largest_fit(A, B, s.a, s.b, s.side, lo, hi);
      if (!f) continue;
      if (f->r >= hi) {
        const double r = std::clamp(draw(), lo, hi);
        const auto p = meet(A, B, r, s.side);
        f = p && fits(*p, r, s.a, s.b) ? fit{r, *p} : largest_fit(A, B, s.a, s.b, s.side, lo, r);
        if (!f) continue;
      }
      push_sites(add(f->p, f->r));
    }
  }

  // --- fix-up ---------------------------------------------------------------------------------

  /// Particles touching the disk (p, r) (gap <= tolerance), except particle `self`, sorted.
  std::vector<index_t> contacts_of(const vec2& p, double r, index_t self) {
    gather(p, r + p_.r_max + p_.contact_tolerance);
    std::vector<index_t> out;
    for (index_t k : near_) {
      if (k == self || !alive_[k]) continue;
      const double s = r + r_[k] + p_.contact_tolerance;
      if ((c_[k] - p).squaredNorm() <= s * s) out.push_back(k);
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  /// Objects near particle i: particles whose gap to it is below 2 r_max (a disk of radius
  /// r_max could touch both), then walls as close. Sorted; particle `skip` is left out.
  std::vector<obj> objects_near(index_t i, index_t skip) {
    const double reach = 2.0 * p_.r_max;
    const vec2 ci = c_[i];
    const double ri = r_[i];
    gather(ci, ri + reach + p_.r_max);
    std::vector<obj> objs;
    for (index_t k : near_)
      if (k != i && k != skip && alive_[k] && (c_[k] - ci).norm() - r_[k] - ri < reach)
        objs.push_back(k);
    std::sort(objs.begin(), objs.end());
    if (dom_.round) {
      if (dom_.radius - (ci - dom_.centre).norm() - ri < reach) objs.push_back(-1);
    } else {
      for (std::size_t k = 0; k < dom_.walls; ++k)
        if (dom_.n[k].dot(ci) - dom_.d[k] - ri < reach) objs.push_back(wall_id(k));
    }
    return objs;
  }

  /// A new disk for particle j and its cost: the fewest neighbours pushed below three contacts
  /// ("hurt"), then the least change of position plus radius.
  struct move {
    fit f;
    std::size_t hurt;
    double cost;
    bool operator<(const move& o) const { return hurt != o.hurt ? hurt < o.hurt : cost < o.cost; }
  };

  /// The best new disk for particle j that touches at least three particles: at each site of two
  /// objects near it, the largest disk up to r_max, which grows the disk in place between two of
  /// its contacts where it can and otherwise moves it. With `must` set, only sites of particle
  /// `must` and an object near it are tried, so that the new disk gives `must` a contact.
  std::optional<move> relocate(index_t j, std::optional<index_t> must) {
    const vec2 cj = c_[j];
    const double rj = r_[j];
    const std::vector<index_t> old = touch_[j];
    const std::vector<obj> objs = objects_near(must ? *must : j, j);
    alive_[j] = 0;
    std::optional<move> best;
    const auto consider = [&](obj a, obj b) {
      const locus A = locus_of(a), B = locus_of(b);
      const auto [lo, hi] = site_range(A, B);
      if (lo > hi) return;
      for (int side : {+1, -1}) {
        const auto [centre, reach] = anchor(A, B, hi);
        gather(centre, reach);
        const auto f = largest_fit(A, B, a, b, side, lo, hi);
        if (!f) continue;
        const auto now = contacts_of(f->p, f->r, j);
        if (now.size() < 3) continue;
        std::size_t hurt = 0;
        for (index_t k : old)
          if (touch_[k].size() <= 3 && !std::binary_search(now.begin(), now.end(), k)) ++hurt;
        const move m{*f, hurt, (f->p - cj).norm() + std::abs(f->r - rj)};
        if (!best || m < *best) best = m;
      }
    };
    if (must) {
      for (obj b : objs) consider(static_cast<obj>(*must), b);
    } else {
      for (std::size_t u = 0; u < objs.size(); ++u)
        for (std::size_t v = u + 1; v < objs.size(); ++v) consider(objs[u], objs[v]);
    }
    alive_[j] = 1;
    return best;
  }

  /// A new disk that touches particle i and at least two more particles: at a site of i and an
  /// object near it, the largest disk that fits. Only a hole left by a removal or a move has room.
  std::optional<fit> insert_for(index_t i) {
    std::optional<fit> best;
    for (obj b : objects_near(i, i)) {
      const locus A = locus_of(i), B = locus_of(b);
      const auto [lo, hi] = site_range(A, B);
      if (lo > hi) continue;
      for (int side : {+1, -1}) {
        const auto [centre, reach] = anchor(A, B, hi);
        gather(centre, reach);
        const auto f = largest_fit(A, B, i, b, side, lo, hi);
        if (!f || (best && f->r <= best->r)) continue;
        if (contacts_of(f->p, f->r, i).size() >= 2) best = f;
      }
    }
    return best;
  }

  void fix_up() {
    const std::size_t n = c_.size();
    touch_.assign(n, {});
    for (index_t i = 0; i < n; ++i) touch_[i] = contacts_of(c_[i], r_[i], i);
    std::queue<index_t> todo;
    for (index_t i = 0; i < n; ++i)
      if (touch_[i].size() < 3) todo.push(i);
    const auto drop = [&](index_t k, index_t i) {
      auto& v = touch_[k];
      v.erase(std::remove(v.begin(), v.end(), i), v.end());
      if (v.size() < 3) todo.push(k);
    };
    const auto apply = [&](index_t j, const fit& f) {
      const std::vector<index_t> old = touch_[j];
      unlink(j);
      c_[j] = f.p;
      r_[j] = f.r;
      cell_of(c_[j]).push_back(j);
      touch_[j] = contacts_of(c_[j], r_[j], j);
      const auto& now = touch_[j];
      for (index_t k : old)
        if (!std::binary_search(now.begin(), now.end(), k)) drop(k, j);
      for (index_t k : now)
        if (!std::binary_search(old.begin(), old.end(), k))
          touch_[k].insert(std::lower_bound(touch_[k].begin(), touch_[k].end(), j), j);
    };
    // Moves that hurt nobody only ever add contacts. A move that takes a neighbour's third contact
    // may start a chain; the budget bounds those, after which deficient particles are removed.
    std::size_t budget = 10 * n + 100;
    while (!todo.empty()) {
      const index_t i = todo.front();
      todo.pop();
      if (!alive_[i] || touch_[i].size() >= 3) continue;
      std::optional<move> own;
      if (budget > 0) {
        --budget;
        own = relocate(i, std::nullopt);
      }
      if (own && own->hurt == 0) {
        apply(i, own->f);
        continue;
      }
      // A new disk in a hole next to i takes nothing from anybody.
      if (const auto f = budget > 0 ? insert_for(i) : std::nullopt) {
        const index_t k = add(f->p, f->r);
        touch_.push_back(contacts_of(f->p, f->r, k));
        for (index_t m : touch_[k])
          touch_[m].insert(std::lower_bound(touch_[m].begin(), touch_[m].end(), k), k);
        if (touch_[i].size() < 3) todo.push(i);
        continue;
      }
      // Otherwise a neighbour that does not touch i yet is moved or enlarged to touch it, as long
      // as that costs nobody their third contact (a corner disk, shut in by two walls, gets its
      // third contact only this way).
      std::optional<std::pair<index_t, move>> other;
      if (budget > 0) {
        for (obj o : objects_near(i, i)) {
          if (o < 0) continue;
          const auto k = static_cast<index_t>(o);
          if (std::binary_search(touch_[i].begin(), touch_[i].end(), k)) continue;
          const auto m = relocate(k, i);
          if (m && m->hurt == 0 && (!other || m->cost < other->second.cost)) other = {k, *m};
        }
      }
      if (other) {
        apply(other->first, other->second.f);
        if (touch_[i].size() < 3) todo.push(i);
      } else if (own) {
        apply(i, own->f);
      } else {
        alive_[i] = 0;
        unlink(i);
        ++removed_;
        const std::vector<index_t> old = std::move(touch_[i]);
        touch_[i].clear();
        for (index_t k : old) drop(k, i);
      }
    }
  }

  packing result() const {
    packing out;
    for (std::size_t i = 0; i < c_.size(); ++i) {
      if (!alive_[i]) continue;
      out.x.push_back(c_[i].x());
      out.y.push_back(c_[i].y());
      out.r.push_back(r_[i]);
    }
    out.removed_in_fixup = removed_;
    out.area = dom_.area;
    return out;
  }
};

/// @brief Every pair with gap <= tol, i < j, sorted; a cell grid of the largest contact distance.
inline std::vector<std::pair<index_t, index_t>> touching_pairs(const std::vector<double>& x,
                                                               const std::vector<double>& y,
                                                               const std::vector<double>& r,
                                                               double tol) {
  std::vector<std::pair<index_t, index_t>> out;
  const std::size_t n = r.size();
  if (n == 0) return out;
  const double rmax = *std::max_element(r.begin(), r.end());
  const double x0 = *std::min_element(x.begin(), x.end());
  const double y0 = *std::min_element(y.begin(), y.end());
  const double cs = 2.0 * rmax + tol;
  const auto ix = [&](std::size_t i) { return static_cast<std::size_t>((x[i] - x0) / cs); };
  const auto iy = [&](std::size_t i) { return static_cast<std::size_t>((y[i] - y0) / cs); };
  std::size_t nx = 1, ny = 1;
  for (std::size_t i = 0; i < n; ++i) {
    nx = std::max(nx, ix(i) + 1);
    ny = std::max(ny, iy(i) + 1);
  }
  // Counting sort of the particles by cell.
  std::vector<std::size_t> start(nx * ny + 1, 0), order(n);
  for (std::size_t i = 0; i < n; ++i) ++start[iy(i) * nx + ix(i) + 1];
  for (std::size_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill[iy(i) * nx + ix(i)]++] = i;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t cx = ix(i), cy = iy(i);
    for (std::size_t yy = cy == 0 ? 0 : cy - 1; yy <= std::min(ny - 1, cy + 1); ++yy) {
      for (std::size_t xx = cx == 0 ? 0 : cx - 1; xx <= std::min(nx - 1, cx + 1); ++xx) {
        const std::size_t c = yy * nx + xx;
        for (std::size_t q = start[c]; q < start[c + 1]; ++q) {
          const std::size_t j = order[q];
          if (j <= i) continue;
          const double dx = x[j] - x[i], dy = y[j] - y[i];
          const double s = r[i] + r[j] + tol;
          if (dx * dx + dy * dy <= s * s)
            out.emplace_back(static_cast<index_t>(i), static_cast<index_t>(j));
        }
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// @brief Check the parameters common to both shapes: `extent` is the size of the domain, `limit`
/// the largest r_max allowed and `limit_text` where that comes from.
inline void validate(const packing_params& p, double area, double extent, double limit,
                     const std::string& limit_text) {
  using rockdem::detail::format_value;
  using rockdem::detail::throw_range;
  require_positive("r_min", p.r_min);
  if (!(p.r_max >= p.r_min) || !std::isfinite(p.r_max))
    throw_range("r_max", p.r_max, "[r_min, inf) with r_min = " + format_value(p.r_min));
  if (!(p.r_max <= limit))
    throw_range("r_max", p.r_max, "[r_min, " + limit_text + " = " + format_value(limit) + "]");
  // Memory and time grow with the count; the paper's specimens have 1e4 particles.
  constexpr double max_count = 1e7;
  const double r_floor = std::sqrt(area / (std::numbers::pi * max_count));
  if (!(p.r_min >= r_floor))
    throw_range("r_min", p.r_min,
                "[" + format_value(r_floor) + ", r_max] (at most 1e7 particles in this domain)");
  // Floor: constructed tangencies are exact only to the rounding of the coordinates, so a
  // tolerance of 0 would count about half of them. Ceiling: the tolerance is slack for rounding,
  // not a bond range; beyond r_min / 10, pairs visibly apart would be bonded.
  const double lo = 1e-13 * extent, hi = 0.1 * p.r_min;
  if (!(p.contact_tolerance >= lo && p.contact_tolerance <= hi))
    throw_range("contact_tolerance", p.contact_tolerance,
                "[" + format_value(lo) +
                    " (1e-13 of the specimen size, the rounding of a tangency), " +
                    format_value(hi) + " (r_min / 10)]");
}

/// @brief Fail where the fix-up removed more disks than it kept. Removing a disk takes a contact
/// from each neighbour, and where most disks have exactly three the removals run through the whole
/// packing: with radii within a few per cent of each other (equal disks get three contacts only in
/// a crystal, which a straight wall starts and a curved one does not), or rarely in a domain only
/// a few disks across with a narrow range.
inline void check_kept(const packing& out, const packing_params& p) {
  if (out.removed_in_fixup <= out.r.size()) return;
  using rockdem::detail::format_value;
  throw parameter_error(
      "r_max = " + format_value(p.r_max) + " with r_min = " + format_value(p.r_min) +
      " leaves disks no room to touch three: " + std::to_string(out.removed_in_fixup) + " of " +
      std::to_string(out.removed_in_fixup + out.r.size()) +
      " were removed (widen the range of radii, or use smaller disks)");
}

}  // namespace detail

/// @brief The bonds of section 4.1 for disks placed by other means than pack() (a lattice, a
/// list read from a file): every pair (i, j), i < j, of the disks with centres (x, y) and radii r
/// whose gap |x_i - x_j| - r_i - r_j is at most `tolerance` m (overlapping pairs included),
/// sorted. Positions must be finite, radii positive and the tolerance in [0, inf)
/// (parameter_error otherwise).
inline std::vector<std::pair<index_t, index_t>> touching_pairs(const std::vector<double>& x,
                                                               const std::vector<double>& y,
                                                               const std::vector<double>& r,
                                                               double tolerance = 1e-9) {
  if (x.size() != r.size() || y.size() != r.size())
    throw parameter_error("touching_pairs: x, y and r must have the same length (" +
                          std::to_string(x.size()) + ", " + std::to_string(y.size()) + ", " +
                          std::to_string(r.size()) + ")");
  require_non_negative("touching_pairs tolerance", tolerance);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw parameter_error("touching_pairs: the position of disk " + std::to_string(i) +
                            " is not finite");
    require_positive("touching_pairs: radius of disk " + std::to_string(i), r[i]);
  }
  return detail::touching_pairs(x, y, r, tolerance);
}

/// @brief Pack the rectangle [0, width] x [0, height].
/// @throws parameter_error for a non-positive or non-finite size, r_min <= 0, r_max < r_min,
/// r_max > min(width, height) / 8 (about four disks across; narrower strips lose most disks in the
/// fix-up), r_min so small that more than
/// 1e7 particles would fit, contact_tolerance outside [1e-13 max(width, height), r_min / 10], or
/// when the fix-up removed more than half the disks (r_max within a few per cent of r_min; equal
/// radii do work in a rectangle, where the straight walls start a crystal).
inline packing pack(const rectangle& shape, const packing_params& p) {
  require_positive("width", shape.width);
  require_positive("height", shape.height);
  const double area = shape.width * shape.height;
  detail::validate(p, area, std::max(shape.width, shape.height),
                   0.125 * std::min(shape.width, shape.height), "min(width, height) / 8");
  detail::domain dom;
  dom.width = shape.width;
  dom.height = shape.height;
  dom.walls = 4;
  dom.n = {vec2{0.0, 1.0}, vec2{-1.0, 0.0}, vec2{0.0, -1.0}, vec2{1.0, 0.0}};
  dom.d = {0.0, -shape.width, -shape.height, 0.0};
  dom.area = area;
  packing out = detail::packer(dom, p).run();
  detail::check_kept(out, p);
  out.bonds = detail::touching_pairs(out.x, out.y, out.r, p.contact_tolerance);
  return out;
}

/// @brief Pack the disk of diameter D centred at (D/2, D/2).
/// @throws parameter_error for a non-positive or non-finite diameter, r_min <= 0, r_max < r_min,
/// r_max > D / 8, r_min so small that more than 1e7 particles would fit, contact_tolerance outside
/// [1e-13 D, r_min / 10], or when the fix-up removed more than half the disks (r_max within about
/// 2 % of r_min).
inline packing pack(const circle& shape, const packing_params& p) {
  require_positive("diameter", shape.diameter);
  const double radius = 0.5 * shape.diameter;
  const double area = std::numbers::pi * radius * radius;
  detail::validate(p, area, shape.diameter, shape.diameter / 8.0, "diameter / 8");
  detail::domain dom;
  dom.round = true;
  dom.width = dom.height = shape.diameter;
  dom.centre = {radius, radius};
  dom.radius = radius;
  dom.area = area;
  packing out = detail::packer(dom, p).run();
  detail::check_kept(out, p);
  out.bonds = detail::touching_pairs(out.x, out.y, out.r, p.contact_tolerance);
  return out;
}

namespace detail {

/// @brief Renumber the particles: the new particle k is the old particle order[k] (a
/// permutation of 0..n-1). Bonds follow their particles and stay i < j, sorted.
inline void permute(packing& pk, const std::vector<index_t>& order) {
  const std::size_t n = pk.r.size();
  if (order.size() != n)
    throw parameter_error("permute: the order has " + std::to_string(order.size()) +
                          " entries for " + std::to_string(n) + " particles");
  std::vector<index_t> new_index(n, static_cast<index_t>(n));
  for (std::size_t k = 0; k < n; ++k) {
    if (order[k] >= n || new_index[order[k]] != n)
      throw parameter_error("permute: the order is not a permutation of 0.." +
                            std::to_string(n - 1));
    new_index[order[k]] = static_cast<index_t>(k);
  }
  const auto apply = [&](std::vector<double>& v) {
    std::vector<double> w(n);
    for (std::size_t k = 0; k < n; ++k) w[k] = v[order[k]];
    v = std::move(w);
  };
  apply(pk.x);
  apply(pk.y);
  apply(pk.r);
  for (auto& [i, j] : pk.bonds) {
    i = new_index[i];
    j = new_index[j];
    if (i > j) std::swap(i, j);
  }
  std::sort(pk.bonds.begin(), pk.bonds.end());
}

/// @brief 0, 1, ..., n - 1: the packing's own order.
inline std::vector<index_t> identity_order(std::size_t n) {
  std::vector<index_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<index_t>(k);
  return order;
}

/// @brief The mean radius of a packing of at least one disk, m.
inline double mean_radius(const packing& pk) {
  double rsum = 0;
  for (double r : pk.r) rsum += r;
  return rsum / static_cast<double>(pk.r.size());
}

/// @brief Position of cell (x, y) along the Hilbert curve filling a side x side grid (side a
/// power of two).
inline std::uint64_t hilbert_index(std::uint64_t side, std::uint64_t x, std::uint64_t y) {
  std::uint64_t d = 0;
  for (std::uint64_t s = side / 2; s > 0; s /= 2) {
    const std::uint64_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {  // rotate the quadrant
      if (rx == 1) {
        x = side - 1 - x;
        y = side - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

}  // namespace detail

/// @brief The Hilbert-curve order of sort_spatially without applying it: entry k is the index
/// of the particle that goes to position k (cells of two mean radii).
inline std::vector<index_t> spatial_order(const packing& pk) {
  const std::size_t n = pk.r.size();
  std::vector<index_t> order = detail::identity_order(n);
  if (n < 2) return order;
  const double h = 2.0 * detail::mean_radius(pk);
  const double x0 = *std::min_element(pk.x.begin(), pk.x.end());
  const double y0 = *std::min_element(pk.y.begin(), pk.y.end());
  const double x1 = *std::max_element(pk.x.begin(), pk.x.end());
  const double y1 = *std::max_element(pk.y.begin(), pk.y.end());
  const auto cells = static_cast<std::uint64_t>(std::max(x1 - x0, y1 - y0) / h) + 1;
  std::uint64_t side = 1;
  while (side < cells) side *= 2;
  std::vector<std::pair<std::uint64_t, index_t>> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto cx = std::min(side - 1, static_cast<std::uint64_t>((pk.x[i] - x0) / h));
    const auto cy = std::min(side - 1, static_cast<std::uint64_t>((pk.y[i] - y0) / h));
    key[i] = {detail::hilbert_index(side, cx, cy), static_cast<index_t>(i)};
  }
  std::sort(key.begin(), key.end());
  for (std::size_t k = 0; k < n; ++k) order[k] = key[k].second;
  return order;
}

/// @brief Renumber the particles along a Hilbert curve over cells of the mean diameter, so that
/// particles close in space are close in memory (ties keep the packing's order). The packing
/// itself is unchanged: the same disks and the same bonds, renumbered (bonds i < j, sorted).
/// pack() numbers the disks in the order it places them (corners, edges, then the front moving
/// inwards), which keeps neighbours within about one front length of each other; this order
/// keeps most of them within a few cells' worth of particles.
inline void sort_spatially(packing& pk) {
  if (pk.r.size() < 2) return;
  detail::permute(pk, spatial_order(pk));
}

/// @brief The row order of sort_by_rows without applying it: entry k is the index of the
/// particle that goes to position k. Rows are two mean diameters high and run along the shorter
/// side of the packing's bounding box; particles are numbered row by row, each row along that
/// side (ties keep the packing's order).
inline std::vector<index_t> row_order(const packing& pk) {
  std::vector<index_t> order = detail::identity_order(pk.r.size());
  if (order.size() < 2) return order;
  const double row = 4.0 * detail::mean_radius(pk);  // two mean diameters
  const auto [xlo, xhi] = std::minmax_element(pk.x.begin(), pk.x.end());
  const auto [ylo, yhi] = std::minmax_element(pk.y.begin(), pk.y.end());
  const bool along_x = *xhi - *xlo <= *yhi - *ylo;  // rows along the shorter side
  const std::vector<double>& along = along_x ? pk.x : pk.y;
  const std::vector<double>& across = along_x ? pk.y : pk.x;
  const double c0 = along_x ? *ylo : *xlo;
  auto key = [&](index_t i) { return std::pair{std::floor((across[i] - c0) / row), along[i]}; };
  std::stable_sort(order.begin(), order.end(),
                   [&](index_t a, index_t b) { return key(a) < key(b); });
  return order;
}

/// @brief Renumber the particles row by row (row_order): a bond then joins particles at most
/// about two rows apart in memory, so the particles a step touches are the last few rows' (on
/// the paper's 51 mm wide specimen about 120 disks a row), and the chunk plan of the threaded
/// step defers almost no bond. The same disks and bonds, renumbered (bonds i < j, sorted);
/// results differ from the packing's own order by the order of the sums only (the forces', and
/// the power iteration's of the stable time step, which moved by 0.06% on the paper's specimen).
inline void sort_by_rows(packing& pk) {
  if (pk.r.size() < 2) return;
  detail::permute(pk, row_order(pk));
}

/// @brief Porosity, coordination, fewest contacts and largest overlap of a packing.
inline packing_stats stats(const packing& pk) {
  packing_stats s{};
  s.particles = pk.r.size();
  s.bonds = pk.bonds.size();
  double solid = 0.0;
  for (double r : pk.r) solid += std::numbers::pi * r * r;
  s.porosity = pk.area > 0.0 ? 1.0 - solid / pk.area : 0.0;
  s.mean_coordination =
      s.particles ? 2.0 * static_cast<double>(s.bonds) / static_cast<double>(s.particles) : 0.0;
  std::vector<std::size_t> count(s.particles, 0);
  double overlap = 0.0;
  for (const auto& [i, j] : pk.bonds) {
    ++count[i];
    ++count[j];
    overlap =
        std::max(overlap, pk.r[i] + pk.r[j] - std::hypot(pk.x[j] - pk.x[i], pk.y[j] - pk.y[i]));
  }
  s.min_contacts =
      count.empty() ? 0.0 : static_cast<double>(*std::min_element(count.begin(), count.end()));
  s.max_overlap = overlap;
  return s;
}

/// @brief The count-equivalent area fraction of this algorithm for radius ratio r_max / r_min:
/// particle count times pi E[r^2] of the uniform radius distribution, over the area. Measured on
/// the paper's 51 x 143 mm specimen with E[r^2] as in the paper (0.21 mm^2), three seeds each;
/// linear in between and beyond. It exceeds the true area fraction (0.81 at ratio 1.2, 0.84 at 2,
/// 0.91 at 8) because pocket disks, sized to touch three, are smaller than the draws, and more so
/// for wide ranges. At ratio 2 it is 0.870 (the 96 mm disk: 0.869; the paper's 9,457 particles
/// give 0.855); small specimens run a few per cent higher (10 x 20 mm: 0.897).
inline double count_area_fraction(double ratio) {
  constexpr std::array<std::pair<double, double>, 10> measured{{{1.0, 0.817},
                                                                {1.2, 0.814},
                                                                {1.5, 0.829},
                                                                {2.0, 0.871},
                                                                {2.5, 0.925},
                                                                {3.0, 0.982},
                                                                {4.0, 1.097},
                                                                {5.0, 1.227},
                                                                {6.0, 1.350},
                                                                {8.0, 1.597}}};
  std::size_t k = 1;
  while (k + 1 < measured.size() && ratio > measured[k].first) ++k;
  const auto [x0, y0] = measured[k - 1];
  const auto [x1, y1] = measured[k];
  return y0 + (y1 - y0) * (std::max(ratio, 1.0) - x0) / (x1 - x0);
}

/// @brief Radii (r_min, r_max = ratio r_min) that give about `count` particles in a domain of
/// `area` m^2: count = phi area / (pi E[r^2]) with E[r^2] = r_min^2 (1 + k + k^2) / 3 for the
/// uniform distribution on [r_min, k r_min] and phi = count_area_fraction(k). For the paper's
/// specimen (7.293e-3 m^2, 9,457 particles, k = 2) this gives [0.302, 0.605] mm.
inline std::pair<double, double> radii_for_count(double area, std::size_t count,
                                                 double ratio = 2.0) {
  require_positive("area", area);
  if (count < 1) rockdem::detail::throw_range("count", 0.0, "[1, inf)");
  if (!(ratio >= 1.0) || !std::isfinite(ratio))
    rockdem::detail::throw_range("ratio", ratio, "[1, inf)");
  const double e_r2 = (1.0 + ratio + ratio * ratio) / 3.0;
  const double r_min = std::sqrt(count_area_fraction(ratio) * area /
                                 (std::numbers::pi * e_r2 * static_cast<double>(count)));
  return {r_min, ratio * r_min};
}

}  // namespace rockdem::specimen
