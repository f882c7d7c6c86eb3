#pragma once
/// @file
/// @brief The candidate lists of the step: the neighbour rebuild and its skin check, the
/// contact gap filter (its rule, the gaps found at a rebuild, a pass's limit, the mask the
/// contact pass reads), the candidates that broken bonds add, and the pair order the chunk
/// plan needs.

#include "rockdem/core/lanes.hpp"
#include "rockdem/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <utility>
#include <vector>

namespace rockdem {

namespace detail {

/// @brief The gap filter's rule (scratch::gap_filter), written here alone. A candidate's gap
/// is its clearance d - (ra + rb) at the rebuild in whole units of gap_unit(skin), rounded down
/// with a margin far above the rounding of d (gap_units); a pass's limit is twice the largest
/// move since the rebuild in the same units, rounded up with the same margin (gap_limit); the
/// pass tests the pairs with gap <= limit (gap_may_touch) and skips the others, which cannot
/// touch. A limit of 255 tests every pair.
inline double gap_unit(double skin) { return skin / 254.0; }

/// @brief A clearance (m) in gap units, rounded down: 0 below one unit, at most 255.
inline std::uint8_t gap_units(double clearance, double unit) {
  const double u = clearance / unit * (1.0 - 1e-9) - 1e-6;
  return u >= 255.0 ? std::uint8_t{255} : u >= 1.0 ? static_cast<std::uint8_t>(u) : 0;
}

/// @brief A pass's limit from the largest move since the rebuild (m), rounded up: 255 (every
/// pair tested) where it reaches the top.
inline std::uint8_t gap_limit(double moved, double unit) {
  const double t = 2.0 * moved / unit * (1.0 + 1e-9) + 1e-6;
  return t < 255.0 ? static_cast<std::uint8_t>(t) : std::uint8_t{255};
}

/// @brief Whether a pass with this limit tests the pair with this gap.
constexpr bool gap_may_touch(std::uint8_t gap, std::uint8_t limit) { return gap <= limit; }

/// @brief The candidates' gaps at the positions of a rebuild (scratch::gap_filter), rounded
/// down with a margin far above the rounding of d; 0 (always tested) for a pair that touches or
/// whose history is not the law's rest state bit for bit. The swept move is 0 there.
template <class M>
void find_contact_gaps(simulation<M>& sim) {
  auto& st = sim.st;
  auto& f = sim.work.gaps;
  const auto* const x = st.particles.x.data();
  const double* const r = st.particles.r.data();
  f.gap.resize(st.contacts.size());
  f.unit = gap_unit(sim.skin);
  f.moved = 0;
  f.rebuilds = st.rebuilds;
  for (std::size_t k = 0; k < st.contacts.size(); ++k) {
    const auto& c = st.contacts[k];
    std::uint8_t g = 0;
    const double d2 = (x[c.b] - x[c.a]).squaredNorm(), reach = r[c.a] + r[c.b];
    if (f.unit > 0 && d2 >= reach * reach) {
      auto rest = c.s;
      sim.law.contact.reset(rest);
      if (std::memcmp(static_cast<const void*>(&rest), static_cast<const void*>(&c.s),
                      sizeof rest) == 0) {
        g = gap_units(std::sqrt(d2) - reach, f.unit);
      }
    }
    f.gap[k] = g;
  }
  sim.work.drift = {0.0, st.rebuilds, st.step};
}

}  // namespace detail

/// @brief Rebuild the candidate contact and wall-contact lists, keeping the history of pairs
/// that stay candidates (merge of two sorted lists).
template <class M>
void rebuild_neighbors(simulation<M>& sim) {
  auto& st = sim.st;
  auto& w = sim.work;
  const auto& p = st.particles;
  st.x_at_rebuild = p.x;
  st.wall_at_rebuild.resize(st.walls.size());
  for (std::size_t k = 0; k < st.walls.size(); ++k) st.wall_at_rebuild[k] = st.walls[k].point;
  ++st.rebuilds;
  if constexpr (M::has_contacts) {
    if constexpr (M::has_bonds)
      w.excluded.build(p.size(), st.bonds, [](const auto& b) { return std::pair{b.a, b.b}; });
    w.cells.find_pairs(p.x, p.r, sim.skin, w.excluded, w.pairs);
    std::vector<contact_record<M>> next;
    next.reserve(w.pairs.size());
    std::size_t k = 0;
    for (const auto& [a, b] : w.pairs) {
      const auto key = neighbor::pair_key(a, b);
      while (k < st.contacts.size() && neighbor::pair_key(st.contacts[k].a, st.contacts[k].b) < key)
        ++k;
      if (k < st.contacts.size() && st.contacts[k].a == a && st.contacts[k].b == b)
        next.push_back(st.contacts[k]);
      else
        next.push_back({a, b, sim.law.contact.make_state(p.r[a], p.r[b])});
    }
    st.contacts = std::move(next);
    detail::find_contact_gaps(sim);

    std::vector<wall_contact_record<M>> wnext;
    std::size_t q = 0;
    for (index_t wi = 0; wi < st.walls.size(); ++wi)
      for (index_t i = 0; i < p.size(); ++i) {
        if (st.walls[wi].distance(p.x[i]) >= p.r[i] + sim.skin) continue;
        while (q < st.wall_contacts.size() &&
               neighbor::pair_key(st.wall_contacts[q].wall, st.wall_contacts[q].p) <
                   neighbor::pair_key(wi, i))
          ++q;
        if (q < st.wall_contacts.size() && st.wall_contacts[q].wall == wi &&
            st.wall_contacts[q].p == i)
          wnext.push_back(st.wall_contacts[q]);
        else
          wnext.push_back({wi, i, sim.law.contact.make_wall_state(p.r[i], st.walls[wi])});
      }
    st.wall_contacts = std::move(wnext);
    // The grid, the exclusion lists and the candidate pairs serve this rebuild only: freed, so
    // that between rebuilds the simulation holds its state and the step's scratch alone
    // (memory_report; about 45 bytes per particle on the paper's specimen).
    w.cells.release();
    w.excluded.release();
    neighbor::pair_list().swap(w.pairs);
  }
}

namespace detail {

/// @brief Whether the step runs the AVX2 copies of its SIMD loops (bond_loop.inl,
/// integrate/leapfrog_group.inl).
inline bool use_avx2_lanes(const settings& config) {
#if defined(ROCKDEM_AVX2_COPIES)
  return config.wide_lanes && processor_has_avx2();
#else
  (void)config;
  return false;
#endif
}

#if defined(ROCKDEM_AVX2_COPIES)
/// @brief max_drift2 on AVX2, four particles at a time: two pairs a register, their squares
/// summed by one horizontal add (dx^2 + dy^2, the same numbers), the largest kept lane by lane.
[[gnu::target("avx2")]] inline double max_drift2_avx2(const vec2* __restrict x,
                                                      const vec2* __restrict x0, std::size_t b,
                                                      std::size_t e) {
  const double* p = x->data();
  const double* q = x0->data();
  __m256d m = _mm256_setzero_pd();
  std::size_t i = b;
  for (; i + 4 <= e; i += 4) {
    const __m256d d0 = _mm256_sub_pd(_mm256_loadu_pd(p + 2 * i), _mm256_loadu_pd(q + 2 * i));
    const __m256d d1 =
        _mm256_sub_pd(_mm256_loadu_pd(p + 2 * i + 4), _mm256_loadu_pd(q + 2 * i + 4));
    const __m256d s = _mm256_hadd_pd(_mm256_mul_pd(d0, d0), _mm256_mul_pd(d1, d1));
    m = _mm256_max_pd(s, m);  // s where s > m; m where s is NaN, as the scalar loop
  }
  alignas(32) double lane[4];
  _mm256_store_pd(lane, m);
  double d2 = std::max(std::max(lane[0], lane[1]), std::max(lane[2], lane[3]));
  for (; i < e; ++i) d2 = std::max(d2, (x[i] - x0[i]).squaredNorm());
  return d2;
}
#endif

/// @brief The largest |x[i] - x0[i]|^2 over [b, e) (a maximum: exact, in any order), for any
/// space's vectors; the plane's has the lanes below.
template <class Vector>
double max_drift2(const Vector* __restrict x, const Vector* __restrict x0, std::size_t b,
                  std::size_t e, bool = false) {
  double d2 = 0;
  for (std::size_t i = b; i < e; ++i) d2 = std::max(d2, (x[i] - x0[i]).squaredNorm());
  return d2;
}

/// @brief The plane's max_drift2, two or four particles a group. `wide`: the AVX2 loop may run
/// (the caller has checked the processor: settings::wide_lanes).
inline double max_drift2(const vec2* __restrict x, const vec2* __restrict x0, std::size_t b,
                         std::size_t e, [[maybe_unused]] bool wide = false) {
#if defined(ROCKDEM_AVX2_COPIES)
  if (wide) return max_drift2_avx2(x, x0, b, e);
#endif
  double d2 = 0;
  std::size_t i = b;
#if defined(__GNUC__)
  // Two particles at a time: the same squared norms (dx^2 + dy^2), their maximum (exact).
  using v2 = double __attribute__((vector_size(2 * sizeof(double))));
  v2 m2{};
  for (; i + 2 <= e; i += 2) {
    const v2 dx = {x[i].x() - x0[i].x(), x[i + 1].x() - x0[i + 1].x()};
    const v2 dy = {x[i].y() - x0[i].y(), x[i + 1].y() - x0[i + 1].y()};
    const v2 q = dx * dx + dy * dy;
    m2 = m2 < q ? q : m2;
  }
  d2 = std::max(m2[0], m2[1]);
#endif
  for (; i < e; ++i) d2 = std::max(d2, (x[i] - x0[i]).squaredNorm());
  return d2;
}

}  // namespace detail

/// @brief True when some pair may have come within contact since the last rebuild: a particle
/// moved more than half the skin, or a particle and a platen together moved more than the skin.
/// The particles' sweep runs on the simulation's threads (a maximum: the same for any count);
/// after a step the integrator's threads have already swept (scratch::drift).
template <class M>
bool needs_rebuild(simulation<M>& sim) {
  if constexpr (!M::has_contacts) {
    return false;
  } else {
    const auto& st = sim.st;
    const auto drift = sim.work.drift;
    double d2max = drift.d2;
    if (drift.step != st.step || drift.rebuilds != st.rebuilds) {
      const auto* x = st.particles.x.data();
      const auto* x0 = st.x_at_rebuild.data();
      parallel::thread_pool& pool = sim.work.pool.get(sim.config.threads);
      const bool wide = detail::use_avx2_lanes(sim.config);
      std::array<double, parallel::max_blocks> part{};
      parallel::for_each_block(pool, st.particles.size(),
                               [&](std::size_t k, std::size_t b, std::size_t e) {
                                 part[k] = detail::max_drift2(x, x0, b, e, wide);
                               });
      d2max = *std::max_element(part.begin(), part.end());
      sim.work.drift = {d2max, st.rebuilds, st.step};  // this step's passes read it too
    }
    const double dmax = std::sqrt(d2max);
    double wmax = 0;
    for (std::size_t k = 0; k < st.walls.size(); ++k)
      wmax = std::max(wmax, (st.walls[k].point - st.wall_at_rebuild[k]).norm());
    return 2.0 * dmax > sim.skin || dmax + wmax > sim.skin;
  }
}

namespace detail {

/// @brief The bond and contact lists must be sorted by (a, b) with a < b for the chunk plan, and
/// the wall contacts by (wall, p).
/// make_simulation and the step keep them so; a state restored or loaded from elsewhere is
/// checked (and sorted if needed) the first time it is stepped.
template <class M>
void ensure_pair_order(simulation<M>& sim) {
  auto& st = sim.st;
  // Verified at this step or the one before: the lists are as the last pass left them.
  // (~0 means never: ~0 + 1 would wrap to step 0.)
  const std::uint64_t checked = sim.work.checked_step;
  if (checked != ~std::uint64_t{0} && (checked == st.step || checked + 1 == st.step)) return;
  auto key_order = [](const auto& x, const auto& y) {
    return neighbor::pair_key(x.a, x.b) < neighbor::pair_key(y.a, y.b);
  };
  if constexpr (M::has_bonds) {
    for (auto& bd : st.bonds)
      if (bd.a > bd.b) std::swap(bd.a, bd.b);
    if (!std::is_sorted(st.bonds.begin(), st.bonds.end(), key_order))
      std::stable_sort(st.bonds.begin(), st.bonds.end(), key_order);
  }
  if constexpr (M::has_contacts) {
    if (!std::is_sorted(st.contacts.begin(), st.contacts.end(), key_order)) {
      std::stable_sort(st.contacts.begin(), st.contacts.end(), key_order);
      sim.work.gaps.rebuilds = ~std::uint64_t{0};  // the gaps were in the old order
    }
    auto wall_order = [](const auto& x, const auto& y) {
      return neighbor::pair_key(x.wall, x.p) < neighbor::pair_key(y.wall, y.p);
    };
    if (!std::is_sorted(st.wall_contacts.begin(), st.wall_contacts.end(), wall_order))
      std::stable_sort(st.wall_contacts.begin(), st.wall_contacts.end(), wall_order);
  }
}

/// @brief This pass's limit of the gap filter (scratch::gap_filter): the swept move of the
/// current positions (the step's skin check found it; else one sweep here) joins the largest so
/// far, and pairs with gap > 2 moved are skipped. Without valid gaps every pair is tested.
template <class M>
void prepare_contact_gaps(simulation<M>& sim) {
  auto& st = sim.st;
  auto& w = sim.work;
  auto& f = w.gaps;
  f.limit = 255;
  if (!f.valid(st.contacts.size(), st.rebuilds)) return;
  if (w.drift.step != st.step || w.drift.rebuilds != st.rebuilds) {
    const bool wide = use_avx2_lanes(sim.config);
    w.drift = {
        max_drift2(st.particles.x.data(), st.x_at_rebuild.data(), 0, st.particles.size(), wide),
        st.rebuilds, st.step};
  }
  const double d2 = w.drift.d2;
  if (!(d2 <= std::numeric_limits<double>::max())) {  // NaN or inf: the step will say so
    f.rebuilds = ~std::uint64_t{0};
    return;
  }
  f.moved = std::max(f.moved, std::sqrt(d2));
  f.limit = gap_limit(f.moved, f.unit);
}

/// @brief Bit i set where gap_may_touch(gap[i], limit), for i < n <= 64 (all n bits without gaps):
/// 16 bytes a compare on SSE2. `readable` >= n bytes may be read from gap: a last block of fewer
/// than 16 is then compared whole where 16 are readable, its extra bits dropped (a chunk's
/// candidates seldom end on a block).
inline std::uint64_t gap_mask(const std::uint8_t* gap, std::size_t n, std::uint8_t limit,
                              [[maybe_unused]] std::size_t readable) {
  const std::uint64_t all = n == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << n) - 1;
  if (gap == nullptr) return all;
  std::uint64_t m = 0;
  std::size_t i = 0;
#if defined(__SSE2__)
  const __m128i l = _mm_set1_epi8(static_cast<char>(limit));
  for (; i < n && i + 16 <= readable; i += 16) {
    const __m128i g = _mm_loadu_si128(reinterpret_cast<const __m128i*>(gap + i));
    // max(g, l) == l: g <= l, gap_may_touch on 16 bytes
    const __m128i le = _mm_cmpeq_epi8(_mm_max_epu8(g, l), l);
    m |= static_cast<std::uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(le))) << i;
  }
  if (i >= n) return m & all;
#endif
  for (; i < n; ++i) m |= static_cast<std::uint64_t>(gap_may_touch(gap[i], limit)) << i;
  return m;
}

}  // namespace detail

/// @brief Remove the bonds marked broken (a == b) keeping the order of the others; their pairs
/// become contact candidates at once (they touch), with fresh history.
template <class M>
void drop_broken_bonds(simulation<M>& sim) {
  if constexpr (M::has_bonds) {
    auto& st = sim.st;
    auto& broken = sim.work.broken;
    const std::size_t before = st.bonds.size();
    std::erase_if(st.bonds, [](const bond_record<M>& bd) { return bd.a == bd.b; });
    st.broken += before - st.bonds.size();
    if constexpr (M::has_contacts) {
      // Merged into the sorted list from its end, the gap filter's bytes moving along (the new
      // pairs touch: gap 0). A bonded pair is never a candidate, so no key is there twice.
      const auto& p = st.particles;
      const auto key = [](const auto& c) { return neighbor::pair_key(c.a, c.b); };
      std::vector<contact_record<M>> fresh;
      fresh.reserve(broken.size());
      for (const auto& [a, b] : broken)
        fresh.push_back({a, b, sim.law.contact.make_state(p.r[a], p.r[b])});
      std::sort(fresh.begin(), fresh.end(),
                [&](const auto& x, const auto& y) { return key(x) < key(y); });
      auto& gaps = sim.work.gaps;
      const bool keep = gaps.valid(st.contacts.size(), st.rebuilds);
      std::size_t i = st.contacts.size(), j = fresh.size(), o = i + j;
      st.contacts.resize(o);
      if (keep) gaps.gap.resize(o);
      while (j > 0) {
        --o;
        if (i > 0 && key(st.contacts[i - 1]) > key(fresh[j - 1])) {
          --i;
          st.contacts[o] = st.contacts[i];
          if (keep) gaps.gap[o] = gaps.gap[i];
        } else {
          --j;
          st.contacts[o] = fresh[j];
          if (keep) gaps.gap[o] = 0;
        }
      }
    }
    broken.clear();
  }
}

}  // namespace rockdem
