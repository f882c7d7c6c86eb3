#pragma once
/// @file
/// @brief One time step: neighbour update, the bond, contact and wall passes, the integrator,
/// the platens' motion. The order is fixed and every sum runs in index order, so a run is
/// reproducible bit for bit.

#include "rockdem/core/lanes.hpp"
#include "rockdem/damping/critical_viscous.hpp"
#include "rockdem/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace rockdem {

namespace detail {

/// @brief A dashpot between a and b with coefficient c, Jacobians (ga, gra) and (gb, grb), and
/// the current contributions wa = ga . u_a, wb = gb . u_b to its relative velocity: its force at
/// the current velocities, and with implicit damping its own blocks c g g^T (the integrator
/// takes each particle's own part at the new velocity, integrate/leapfrog.hpp).
template <class M>
inline void add_dashpot(scratch<M>& w, const typename M::damper&, index_t a, const vec2& ga,
                        double gra, index_t b, const vec2& gb, double grb, double c, double wa,
                        double wb) {
  auto& l = w.load;
  l.add(a, -c * (wa + wb), ga, gra);
  l.add(b, -c * (wa + wb), gb, grb);
  if constexpr (M::implicit_damping) {
    l.add_block(a, c, ga, gra);
    l.add_block(b, c, gb, grb);
  }
}

/// @brief A one-sided dashpot between particle p and a platen whose motion adds `wwall` to the
/// relative velocity.
template <class M>
inline void add_wall_dashpot(scratch<M>& w, index_t p, const vec2& g, double gr, double c,
                             double wp, double wwall) {
  auto& l = w.load;
  l.add(p, -c * (wp + wwall), g, gr);
  if constexpr (M::implicit_damping) l.add_block(p, c, g, gr);
}

template <class M>
inline double pair_mass_of(const particle_store<M::rotational>& p, index_t a, index_t b) {
  return damping::pair_mass(p.mass(a), p.mass(b));
}

}  // namespace detail

namespace detail {

/// @brief The candidates' gaps at the positions of a rebuild (scratch::gap_filter), rounded
/// down with a margin far above the rounding of d; 0 (always tested) for a pair that touches or
/// whose history is not the law's rest state bit for bit. The swept move is 0 there.
template <class M>
void find_contact_gaps(simulation<M>& sim) {
  auto& st = sim.st;
  auto& f = sim.work.gaps;
  const vec2* const x = st.particles.x.data();
  const double* const r = st.particles.r.data();
  f.gap.resize(st.contacts.size());
  f.unit = sim.skin / 254.0;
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
        const double u = (std::sqrt(d2) - reach) / f.unit * (1.0 - 1e-9) - 1e-6;
        g = u >= 255.0 ? std::uint8_t{255} : u >= 1.0 ? static_cast<std::uint8_t>(u) : 0;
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

/// @brief The largest |x[i] - x0[i]|^2 over [b, e) (a maximum: exact, in any order). `wide`:
/// the AVX2 loop may run (the caller has checked the processor: settings::wide_lanes).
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
      const vec2* x = st.particles.x.data();
      const vec2* x0 = st.x_at_rebuild.data();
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

/// @brief What the bond loop stopped at: a bond that is deferred or that breaks (with its
/// kinematics, spring forces and the crack the law's check_failure gave, to which the pass adds
/// time, step, place and particles).
struct bond_event {
  double d = 0, nx = 0, ny = 0;
  bond::force fr;
  bond::crack c;
};

/// @brief A bond's loads on its two particles and, with implicit dashpots, its block c g g^T
/// (the same for both but for the signs of the xw, yw terms), on numbers or on lanes.
template <class T>
struct bond_terms {
  T fax, fay, fbx, fby, ta, tb;
  T bxx, bxy, byy, bxw, byw, bww;
};

/// @brief The loads of one bond (or of W bonds, lane by lane) from its spring forces (fn, fs, m)
/// and, with a viscous damper, its dashpots cn, cs at the current velocities (eq 6-7). na, nb,
/// ta, tb are the normal and tangential velocities of a and b, wa, wb their spins.
/// Springs along their Jacobians (bond/kinematics.hpp): g_n = (-n, 0 | n, 0),
/// g_s = (-t, -h | t, -h), g_theta = (0, -1 | 0, 1).
template <bool Viscous, bool Implicit, class T>
[[gnu::always_inline]] inline void bond_loads(const T& nx, const T& ny, const T& h, const T& na,
                                              const T& nb, const T& ta, const T& tb, const T& wa,
                                              const T& wb, const T& fn, const T& fs, const T& m,
                                              const T& cn, const T& cs, bond_terms<T>& o) {
  o = bond_terms<T>{};
  T Fa_n = -fn, Fa_t = -fs, Fb_n = fn, Fb_t = fs;
  o.ta = -h * fs - m;
  o.tb = -h * fs + m;
  if constexpr (Viscous) {
    const T sa = -ta - h * wa, sb = tb - h * wb;  // shear parts of a and b
    // With implicit damping the integrator takes each particle's own part at the new velocity
    // through its block.
    const T wn = nb - na, ws = sa + sb;
    Fa_n += cn * wn;
    Fb_n -= cn * wn;
    Fa_t += cs * ws;
    o.ta += cs * h * ws;
    Fb_t -= cs * ws;
    o.tb += cs * h * ws;
    if constexpr (Implicit) {  // t t^T = [ny^2, -nx ny; -nx ny, nx^2]
      const T nxx = nx * nx, nyy = ny * ny, nxy = nx * ny;
      o.bxx = cn * nxx + cs * nyy;
      o.byy = cn * nyy + cs * nxx;
      o.bxy = (cn - cs) * nxy;
      const T csh = cs * h;
      o.bxw = -csh * ny;
      o.byw = csh * nx;
      o.bww = csh * h;
    }
  }
  o.fax = Fa_n * nx - Fa_t * ny;
  o.fay = Fa_n * ny + Fa_t * nx;
  o.fbx = Fb_n * nx - Fb_t * ny;
  o.fby = Fb_n * ny + Fb_t * nx;
}

/// @brief Add lane i of a bond's terms to its particles a and b. The block is rounded to float
/// once and summed in float (core/particles.hpp).
template <bool Rot, bool Implicit, class T>
[[gnu::always_inline]] inline void scatter_bond(const bond_terms<T>& o, int i, index_t a, index_t b,
                                                vec2* __restrict f, double* __restrict tq,
                                                damping_block* __restrict blk) {
  auto lane = [i](const T& v) -> double {
    if constexpr (std::is_same_v<T, double>)
      return v;
    else
      return v[i];
  };
  if constexpr (Implicit) {
    damping_block& A = blk[a];
    damping_block& B = blk[b];
    const float fxx = static_cast<float>(lane(o.bxx)), fxy = static_cast<float>(lane(o.bxy)),
                fyy = static_cast<float>(lane(o.byy));
    A.xx += fxx, A.xy += fxy, A.yy += fyy;
    B.xx += fxx, B.xy += fxy, B.yy += fyy;
    if constexpr (Rot) {
      const float fxw = static_cast<float>(lane(o.bxw)), fyw = static_cast<float>(lane(o.byw)),
                  fww = static_cast<float>(lane(o.bww));
      A.xw += fxw, A.yw += fyw, A.ww += fww;
      B.xw -= fxw, B.yw -= fyw, B.ww += fww;
    }
  }
  f[a].x() += lane(o.fax);
  f[a].y() += lane(o.fay);
  f[b].x() += lane(o.fbx);
  f[b].y() += lane(o.fby);
  if constexpr (Rot) {
    tq[a] += lane(o.ta);
    tq[b] += lane(o.tb);
  }
}

}  // namespace detail

}  // namespace rockdem

// The bond loop for the build's own target, and where GCC builds for x86-64 without AVX, once
// more for AVX2, picked at run time (bond_loop.inl).
#if defined(__AVX__)
#define ROCKDEM_BOND_LANES 4
#else
#define ROCKDEM_BOND_LANES 2
#endif
#define ROCKDEM_BOND_NS generic
#include "rockdem/sim/bond_loop.inl"

#if defined(ROCKDEM_AVX2_COPIES)
#pragma GCC push_options
#pragma GCC target("avx2")
#define ROCKDEM_BOND_LANES 4
#define ROCKDEM_BOND_NS avx2
#include "rockdem/sim/bond_loop.inl"
#pragma GCC pop_options
#endif

namespace rockdem {

namespace detail {

/// @brief The bond kernel on bonds [first, last): eq 1-3 for every intact bond, breakage
/// (section 2.2) in the step where the strength is reached, the bond's loads and dashpots
/// (eq 6-8), by bond_loop. A bond whose a is outside [lo, hi) or whose b is outside [lo, limit)
/// is not computed but appended to `deferred` (it would write outside this chunk's colour).
/// Cracks go to `cracks` in bond order; a broken bond is marked b = a.
template <class M>
void bond_range(simulation<M>& sim, std::size_t first, std::size_t last, std::size_t lo,
                std::size_t hi, std::size_t limit, std::vector<bond::crack>& cracks,
                std::vector<std::size_t>& deferred) {
  if constexpr (M::has_bonds) {
    auto& st = sim.st;
    auto& p = st.particles;
    auto& w = sim.work;
    const auto& law = sim.law.bond;
    // The rate-form springs (eq 2-3) add the motion from x(n-1) to x(n), v(n-1/2) dt. The bonds
    // form at x(0), so at the first step there is no earlier motion to add: the velocities given
    // at the start are v(-1/2) only for the integrator.
    const double dt = st.step == 0 ? 0.0 : sim.dt;
    constexpr bool rot = M::rotational;
    const double* om = nullptr;
    double* tq = nullptr;
    if constexpr (rot) {
      om = p.rot.omega.data();
      tq = w.load.torque.data();
    }
    damping_block* blk = M::implicit_damping ? w.load.block.data() : nullptr;
    (void)lo;
    (void)hi;
    bond_event ev;
    [[maybe_unused]] const bool wide = use_avx2_lanes(sim.config);
    for (std::size_t q = first; q < last; ++q) {
#if defined(ROCKDEM_AVX2_COPIES)
      if (wide)
        q = avx2::bond_loop<rot, M::damper::viscous, M::implicit_damping>(
            law, st.bonds.data(), q, last, limit, p.x.data(), p.v.data(), om, w.load.f.data(), tq,
            blk, dt, &ev);
      else
#endif
        q = generic::bond_loop<rot, M::damper::viscous, M::implicit_damping>(
            law, st.bonds.data(), q, last, limit, p.x.data(), p.v.data(), om, w.load.f.data(), tq,
            blk, dt, &ev);
      if (q == last) break;
      auto& bd = st.bonds[q];
      if (bd.b >= limit) {
        deferred.push_back(q);
        continue;
      }
      bond::crack c = ev.c;
      c.time = st.time;
      c.step = st.step;
      c.position = p.x[bd.a] + (0.5 * ev.d) * vec2(ev.nx, ev.ny);
      c.a = bd.a;
      c.b = bd.b;
      cracks.push_back(c);
      bd.b = bd.a;  // mark: a bond with a == b is dropped after the pass
    }
  }
}

}  // namespace detail

/// @brief Bonds per SIMD group of the step's bond loop with these settings on this processor:
/// 4 on AVX2 (settings::wide_lanes) or where the build enables AVX, else 2; 1 without GCC's
/// vector extension. The results do not depend on it.
inline std::size_t bond_loop_lanes(const settings& config) {
#if defined(__GNUC__)
  return detail::use_avx2_lanes(config) ? 4 : detail::generic::bond_lanes;
#else
  (void)config;
  return 1;
#endif
}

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

namespace detail {

/// @brief Bit i set where gap[i] <= limit, for i < n <= 64 (all n bits without gaps): 16 bytes
/// a compare on SSE2. `readable` >= n bytes may be read from gap: a last block of fewer than
/// 16 is then compared whole where 16 are readable, its extra bits dropped (a chunk's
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
    const __m128i le = _mm_cmpeq_epi8(_mm_max_epu8(g, l), l);  // max(g, l) == l: g <= l
    m |= static_cast<std::uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(le))) << i;
  }
  if (i >= n) return m & all;
#endif
  for (; i < n; ++i) m |= static_cast<std::uint64_t>(gap[i] <= limit) << i;
  return m;
}

/// @brief The contact pass: every candidate pair that overlaps gets the contact law (eq 16-17,
/// 20-21, 24) and its dashpots (eq 22-23). The contact point sits on the overlap's midline, at
/// la = ra - delta/2 from a and lb = rb - delta/2 from b, so la + lb = d (objective).
/// Pairs [first, last) of the contact list; a pair outside [lo, hi) x [lo, limit) is deferred
/// as in bond_range. The pairs that the gap filter cannot rule out (scratch::gap_filter; all of
/// them without valid gaps) are taken 64 at a time as a bit mask. Most candidates do not touch:
/// their test reads the positions and radii through local pointers (a store to a contact's
/// history cannot move them).
template <class M>
void contact_range(simulation<M>& sim, std::size_t first, std::size_t last, std::size_t lo,
                   std::size_t hi, std::size_t limit, std::vector<std::size_t>& deferred) {
  if constexpr (M::has_contacts) {
    contact_record<M>* const cs = sim.st.contacts.data();
    const vec2* const x = sim.st.particles.x.data();
    const double* const r = sim.st.particles.r.data();
    const auto& law = sim.law.contact;
    const auto& gaps = sim.work.gaps;
    const std::uint8_t* const gap = gaps.limit == 255 ? nullptr : gaps.gap.data();
    for (std::size_t q0 = first; q0 < last; q0 += 64) {
      for (std::uint64_t m =
               gap_mask(gap == nullptr ? nullptr : gap + q0, std::min<std::size_t>(64, last - q0),
                        gaps.limit, gap == nullptr ? 0 : gaps.gap.size() - q0);
           m != 0; m &= m - 1) {
        const std::size_t q = q0 + static_cast<std::size_t>(std::countr_zero(m));
        contact_record<M>& c = cs[q];
        const index_t a = c.a, b = c.b;
        if (a < lo || a >= hi || b < lo || b >= limit) [[unlikely]] {
          deferred.push_back(q);
          continue;
        }
        const vec2 dx = x[b] - x[a];
        const double d2 = dx.squaredNorm();
        const double reach = r[a] + r[b];
        if (d2 >= reach * reach) {
          law.reset(c.s);
          continue;
        }
        auto& p = sim.st.particles;
        auto& w = sim.work;
        const double d = std::sqrt(d2);
        const double delta = reach - d;
        const vec2 n = dx / d;
        const vec2 t = perp(n);
        const double la = r[a] - 0.5 * delta, lb = r[b] - 0.5 * delta;
        const vec2 dv = p.v[b] - p.v[a];
        const double wa = p.omega(a), wb = p.omega(b);
        const double vs = M::tangential ? dv.dot(t) - la * wa - lb * wb : 0.0;
        const contact::force f = law.update(c.s, delta, vs, sim.dt);
        w.load.add(a, 1.0, -f.fn * n - f.fs * t, -la * f.fs);
        w.load.add(b, 1.0, f.fn * n + f.fs * t, -lb * f.fs);
        if constexpr (M::damper::viscous) {
          const double mij = detail::pair_mass_of<M>(p, a, b);
          const auto& dmp = sim.law.damper;
          detail::add_dashpot<M>(w, dmp, a, -n, 0.0, b, n, 0.0, dmp.coefficient(mij, f.kn),
                                 -p.v[a].dot(n), p.v[b].dot(n));
          if constexpr (M::tangential)
            detail::add_dashpot<M>(w, dmp, a, -t, -la, b, t, -lb, dmp.coefficient(mij, f.ks),
                                   -p.v[a].dot(t) - la * wa, p.v[b].dot(t) - lb * wb);
        }
      }
    }
  }
}

}  // namespace detail

namespace detail {

/// @brief The wall contacts [first, last): particles on the platens (eq 18-19 with the wall's
/// modulus, the wall's friction). The contact point is on the wall surface, at r - delta from
/// the centre. Each contact writes only its own particle's loads and its own slot k of the
/// reaction scratch (the spring force, kept so that the platen's reaction can be completed with
/// the dashpots at the new velocities after the update), so ranges of contacts whose particles
/// lie in one chunk run in parallel with the chunk's pairs.
template <class M>
void wall_range(simulation<M>& sim, std::size_t first, std::size_t last) {
  if constexpr (M::has_contacts) {
    auto& st = sim.st;
    auto& w = sim.work;
    auto& p = st.particles;
    const auto& law = sim.law.contact;
    const double dt = sim.dt;
    for (std::size_t k = first; k < last; ++k) {
      auto& c = st.wall_contacts[k];
      const boundary::platen& wall = st.walls[c.wall];
      const index_t i = c.p;
      const double delta = p.r[i] - wall.distance(p.x[i]);
      auto& term = w.wall[k];
      term.touching = delta > 0;
      if (!(delta > 0)) {
        law.reset_wall(c.s);
        continue;
      }
      const vec2 n = wall.normal;
      const vec2 t = perp(n);
      const double l = p.r[i] - delta;
      const vec2 dv = p.v[i] - wall.velocity;
      const double wi = p.omega(i);
      const double vs = M::tangential ? dv.dot(t) - l * wi : 0.0;
      const contact::force f = law.update_wall(c.s, wall, delta, vs, dt);
      const vec2 spring = f.fn * n + f.fs * t;
      w.load.add(i, 1.0, spring, -l * f.fs);
      term.spring = spring;
      double cn = 0, cs = 0;
      if constexpr (M::damper::viscous) {
        const auto& dmp = sim.law.damper;
        const double m = damping::pair_mass(p.mass(i), INFINITY);  // eq 8, rigid wall: 2 m
        cn = dmp.coefficient(m, f.kn);
        detail::add_wall_dashpot<M>(w, i, n, 0.0, cn, p.v[i].dot(n), -wall.velocity.dot(n));
        if constexpr (M::tangential) {
          cs = dmp.coefficient(m, f.ks);
          detail::add_wall_dashpot<M>(w, i, t, -l, cs, p.v[i].dot(t) - l * wi,
                                      -wall.velocity.dot(t));
        }
      }
      term.cn = cn;
      term.cs = cs;
      term.lever = l;
    }
  }
}

/// @brief Size the wall contacts' reaction scratch for this step.
template <class M>
void prepare_wall_scratch(simulation<M>& sim) {
  // Every slot is written by wall_range before wall_reactions reads it (touching first).
  sim.work.wall.resize(sim.st.wall_contacts.size());
}

}  // namespace detail

/// @brief The wall pass alone, serially: every wall contact's loads (detail::wall_range). The
/// step runs the same contacts inside the chunk plan, beside the pairs of their particles.
template <class M>
void wall_pass(simulation<M>& sim) {
  detail::prepare_wall_scratch(sim);
  detail::wall_range(sim, 0, sim.st.wall_contacts.size());
}

/// @brief The platens' reactions: minus the spring forces on their particles, minus the dashpot
/// forces at the velocities just computed (what the particles actually received).
template <class M>
void wall_reactions(simulation<M>& sim) {
  auto& st = sim.st;
  auto& w = sim.work;
  for (auto& wall : st.walls) wall.force = vec2::Zero();
  if constexpr (M::has_contacts) {
    const auto& p = st.particles;
    for (std::size_t k = 0; k < w.wall.size(); ++k) {
      const auto& term = w.wall[k];
      if (!term.touching) continue;
      const auto& c = st.wall_contacts[k];
      boundary::platen& wall = st.walls[c.wall];
      vec2 f = term.spring;
      if constexpr (M::damper::viscous) {
        const vec2 n = wall.normal, t = perp(n);
        const vec2 dv = p.v[c.p] - wall.velocity;
        f -= term.cn * dv.dot(n) * n;
        if constexpr (M::tangential) f -= term.cs * (dv.dot(t) - term.lever * p.omega(c.p)) * t;
      }
      wall.force -= f;
    }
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
  const double t = 2.0 * f.moved / f.unit * (1.0 + 1e-9) + 1e-6;
  f.limit = t < 255.0 ? static_cast<std::uint8_t>(t) : std::uint8_t{255};
}

/// @brief First element of each chunk in a list sorted by a. The offsets of the last step are
/// kept when they still are the partition points (two neighbours per chunk to read, all
/// independent loads); else each is found by binary search. With several threads the list's
/// records were last written by the chunk's own thread, so each probe of a search is a miss to
/// the other core: 49 searches cost about 4 us a step on the paper's specimen.
template <class List>
void chunk_offsets(const List& list, const parallel::chunk_plan& plan,
                   std::vector<std::size_t>& at) {
  if (at.size() == plan.count + 1 && at[plan.count] == list.size()) {
    bool valid = true;
    for (std::size_t c = 0; c < plan.count && valid; ++c) {
      const std::size_t k = at[c], lo = plan.begin(c);
      valid =
          k <= at[c + 1] && (k == list.size() || list[k].a >= lo) && (k == 0 || list[k - 1].a < lo);
    }
    if (valid) return;
  }
  at.resize(plan.count + 1);
  auto it = list.begin();
  for (std::size_t c = 0; c < plan.count; ++c) {
    const std::size_t lo = plan.begin(c);
    it = std::partition_point(it, list.end(), [lo](const auto& r) { return r.a < lo; });
    at[c] = static_cast<std::size_t>(it - list.begin());
  }
  at[plan.count] = list.size();
}

/// @brief First wall contact of each (wall, chunk): the wall contacts are sorted by (wall, p), so
/// those of wall wi whose particles lie in chunk c are [at[wi (count + 1) + c],
/// at[wi (count + 1) + c + 1]).
template <class List>
void wall_chunk_offsets(const List& list, std::size_t walls, const parallel::chunk_plan& plan,
                        std::vector<std::size_t>& at) {
  const std::size_t stride = plan.count + 1;
  at.resize(walls * stride);
  auto it = list.begin();
  for (std::size_t wi = 0; wi < walls; ++wi) {
    const auto end =
        std::partition_point(it, list.end(), [wi](const auto& r) { return r.wall <= wi; });
    for (std::size_t c = 0; c < plan.count; ++c) {
      const std::size_t lo = plan.begin(c);
      it = std::partition_point(it, end, [lo](const auto& r) { return r.p < lo; });
      at[wi * stride + c] = static_cast<std::size_t>(it - list.begin());
    }
    at[wi * stride + plan.count] = static_cast<std::size_t>(end - list.begin());
    it = end;
  }
}

/// @brief What the passes over the chunk plan need before a step's chunks run: the lists in
/// pair order, the plan, each chunk's first bond, contact and wall contact, the per-chunk crack
/// and deferral lists.
template <bool Bonds, bool Contacts, bool Walls, class M>
parallel::chunk_plan prepare_chunks(simulation<M>& sim) {
  auto& st = sim.st;
  auto& w = sim.work;
  ensure_pair_order(sim);
  const parallel::chunk_plan plan = parallel::plan_chunks(st.particles.size(), sim.chunk);
  // A list is only changed by a rebuild or by the bonds broken in a step, which change its
  // length (ensure_pair_order's rule): offsets found at this step or the last one still hold.
  using key = typename scratch<M>::offsets_key;
  auto refresh = [&](key& k, std::size_t length, auto&& find) {
    const key now{plan.n, plan.size, length, st.rebuilds, st.step};
    if (!k.holds_for(now)) find();
    k = now;
  };
  if constexpr (Bonds && M::has_bonds)
    refresh(w.bond_at_key, st.bonds.size(), [&] { chunk_offsets(st.bonds, plan, w.bond_at); });
  if constexpr (Contacts && M::has_contacts) {
    refresh(w.contact_at_key, st.contacts.size(),
            [&] { chunk_offsets(st.contacts, plan, w.contact_at); });
    prepare_contact_gaps(sim);
  }
  if constexpr (Walls && M::has_contacts) {
    prepare_wall_scratch(sim);
    refresh(w.wall_at_key, st.wall_contacts.size(),
            [&] { wall_chunk_offsets(st.wall_contacts, st.walls.size(), plan, w.wall_at); });
  }
  w.chunk_cracks.resize(plan.count);
  w.deferred_bonds.resize(plan.count);
  w.deferred_contacts.resize(plan.count);
  return plan;
}

/// @brief The loads of chunk c: its pairs (bonds, contacts), then the wall contacts of its own
/// particles; with `Zero` and `clear` the range it may write is cleared first (the first
/// colour's chunks do that).
template <bool Bonds, bool Contacts, bool Zero, bool Walls, class M>
void chunk_loads(simulation<M>& sim, const parallel::chunk_plan& plan, std::size_t c,
                 [[maybe_unused]] bool clear) {
  auto& w = sim.work;
  const std::size_t lo = plan.begin(c), hi = plan.end(c), limit = plan.limit(c);
  if constexpr (Zero)
    if (clear) w.load.zero(lo, limit);
  if constexpr (Bonds && M::has_bonds)
    bond_range(sim, w.bond_at[c], w.bond_at[c + 1], lo, hi, limit, w.chunk_cracks[c],
               w.deferred_bonds[c]);
  if constexpr (Contacts && M::has_contacts)
    contact_range(sim, w.contact_at[c], w.contact_at[c + 1], lo, hi, limit, w.deferred_contacts[c]);
  if constexpr (Walls && M::has_contacts) {
    const std::size_t walls = sim.st.walls.size(), stride = plan.count + 1;
    for (std::size_t wi = 0; wi < walls; ++wi)
      wall_range(sim, w.wall_at[wi * stride + c], w.wall_at[wi * stride + c + 1]);
  }
}

/// @brief A chunk's share of the step's work, counted in pairs: for the threads' split.
template <bool Bonds, bool Contacts, bool Walls, class M>
double chunk_weight(const simulation<M>& sim, const parallel::chunk_plan& plan, std::size_t c) {
  const auto& w = sim.work;
  std::size_t k = 0;
  if constexpr (Bonds && M::has_bonds) k += w.bond_at[c + 1] - w.bond_at[c];
  if constexpr (Contacts && M::has_contacts) k += w.contact_at[c + 1] - w.contact_at[c];
  if constexpr (Walls && M::has_contacts) {  // a platen contact costs about three bonds
    const std::size_t walls = sim.st.walls.size(), stride = plan.count + 1;
    for (std::size_t wi = 0; wi < walls; ++wi)
      k += 3 * (w.wall_at[wi * stride + c + 1] - w.wall_at[wi * stride + c]);
  }
  return static_cast<double>(k);
}

/// @brief After the chunks: the deferred pairs serially in list order, the cracks logged in
/// chunk order, the broken bonds dropped.
template <bool Bonds, bool Contacts, class M>
void finish_chunks(simulation<M>& sim, const parallel::chunk_plan& plan) {
  auto& st = sim.st;
  auto& w = sim.work;
  const std::size_t n = st.particles.size();
  std::vector<std::size_t> none;
  bool broke = false;
  for (std::size_t c = 0; c < plan.count; ++c) {
    if constexpr (Bonds && M::has_bonds) {
      for (const std::size_t q : w.deferred_bonds[c])
        bond_range(sim, q, q + 1, 0, n, n, w.chunk_cracks[c], none);
      w.deferred_bonds[c].clear();
      for (const auto& crk : w.chunk_cracks[c]) {
        st.log.record(crk);
        w.broken.emplace_back(crk.a, crk.b);
        broke = true;
      }
      w.chunk_cracks[c].clear();
    }
    if constexpr (Contacts && M::has_contacts) {
      for (const std::size_t q : w.deferred_contacts[c])
        contact_range(sim, q, q + 1, 0, n, n, none);
      w.deferred_contacts[c].clear();
    }
  }
  // The pairs of the bonds just broken touch: they become contacts (with fresh history) that act
  // from the next step on (observe/energy_audit.hpp accounts for them as formed loaded).
  if (broke) drop_broken_bonds(sim);
  w.checked_step = st.step;
}

/// @brief The bond, contact and/or wall passes over the chunk plan (sim/parallel.hpp): colour by
/// colour, the chunks of a colour in parallel (a chunk's pairs, then the wall contacts of its
/// own particles), then the deferred pairs in list order, then the cracks logged in chunk order
/// and the broken bonds dropped. With `Zero` the loads are cleared first (by the first colour's
/// chunks, each clearing the range it may write).
template <bool Bonds, bool Contacts, bool Zero, bool Walls = false, class M>
void pair_passes(simulation<M>& sim) {
  auto& w = sim.work;
  const parallel::chunk_plan plan = prepare_chunks<Bonds, Contacts, Walls>(sim);
  parallel::thread_pool& pool = w.pool.get(sim.config.threads);
  // The step's passes (all of them) with more than two threads time each chunk, and the next
  // step splits every colour by those times: the pair counts miss what a pair costs (a candidate
  // contact that does not touch, one that does, a bond, a platen contact). Two threads share
  // each colour from both ends instead (parallel::for_each_chunk), which needs no weights.
  constexpr bool timed = Bonds && Contacts && Walls && M::has_bonds && M::has_contacts;
  [[maybe_unused]] const bool measure = pool.size() > 2;
  [[maybe_unused]] bool measured = false;
  if constexpr (timed) {
    if (measure && w.chunk_ns.size() != plan.count) w.chunk_ns.assign(plan.count, 0.0);
    measured = measure &&
               std::all_of(w.chunk_ns.begin(), w.chunk_ns.end(), [](double ns) { return ns > 0; });
  }
  for (std::size_t color = 0; color < parallel::chunk_plan::colors; ++color) {
    auto chunk = [&](std::size_t c) {
      [[maybe_unused]] std::chrono::steady_clock::time_point t0;
      if constexpr (timed)
        if (measure) t0 = std::chrono::steady_clock::now();
      chunk_loads<Bonds, Contacts, Zero, Walls>(sim, plan, c, color == 0);
      if constexpr (timed)
        if (measure) {
          const double ns = std::max(
              1.0, static_cast<double>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                           std::chrono::steady_clock::now() - t0)
                                           .count()));
          double& avg = w.chunk_ns[c];
          avg = avg > 0 ? 0.5 * (avg + ns) : ns;
        }
    };
    auto weight = [&](std::size_t c) -> double {
      if constexpr (timed)
        if (measured) return w.chunk_ns[c];
      return chunk_weight<Bonds, Contacts, Walls>(sim, plan, c);
    };
    parallel::for_each_chunk(pool, plan, color, chunk, weight);
  }
  finish_chunks<Bonds, Contacts>(sim, plan);
}

}  // namespace detail

/// @brief The bond pass: adds every intact bond's loads (detail::bond_range) to the current
/// loads; bonds that reach their strength break, are logged and dropped.
template <class M>
void bond_pass(simulation<M>& sim) {
  detail::pair_passes<true, false, false>(sim);
}

/// @brief The contact pass: adds the loads of every touching candidate pair (contact_range).
template <class M>
void contact_pass(simulation<M>& sim) {
  detail::pair_passes<false, true, false>(sim);
}

/// @brief All loads of this step, from the current positions and velocities.
template <class M>
void compute_loads(simulation<M>& sim) {
  sim.work.load.resize(sim.st.particles.size());
  detail::pair_passes<true, true, true, true>(sim);
}

namespace detail {

// Whether model M's integrator updates ranges (integrate::RangeIntegrator), on M's layout.
template <class M>
concept range_integrator =
    integrate::RangeIntegrator<typename M::integrator, M::rotational, M::implicit_damping>;

/// @brief A range integrator's update of [first, last), told whether it may run AVX2 copies of
/// its loops where it has them (leapfrog: integrate/leapfrog_group.inl).
template <class I, class P, class L>
integrate::update_report advance_range(const settings& config, P& p, L& l, double dt, double alpha,
                                       std::size_t first, std::size_t last) {
  if constexpr (integrate::LaneIntegrator<I, P::rotational, L::implicit>)
    return I::advance(p, l, dt, alpha, first, last, use_avx2_lanes(config));
  else
    return I::advance(p, l, dt, alpha, first, last);
}

/// @brief The integrator over all particles, in parallel where it updates particle ranges; the
/// reports are merged in index order so the diagnosis is the same for any thread count.
template <class M>
integrate::update_report advance_all(simulation<M>& sim) {
  auto& p = sim.st.particles;
  auto& l = sim.work.load;
  using I = typename M::integrator;
  const double alpha = sim.law.damper.local_factor();
  if constexpr (range_integrator<M>) {
    parallel::thread_pool& pool = sim.work.pool.get(sim.config.threads);
    std::array<integrate::update_report, parallel::max_blocks> part{};
    [[maybe_unused]] std::array<double, parallel::max_blocks> drift{};
    const std::size_t parts =
        parallel::for_each_block(pool, p.size(), [&](std::size_t k, std::size_t b, std::size_t e) {
          part[k] = advance_range<I>(sim.config, p, l, sim.dt, alpha, b, e);
          // The next step's skin check, while these positions are in cache (one_pass_step).
          if constexpr (M::has_contacts)
            drift[k] = max_drift2(p.x.data(), sim.st.x_at_rebuild.data(), b, e,
                                  use_avx2_lanes(sim.config));
        });
    if constexpr (M::has_contacts)
      sim.work.drift = {*std::max_element(drift.begin(), drift.begin() + parts), sim.st.rebuilds,
                        sim.st.step + 1};
    integrate::update_report rep = part[0];
    for (std::size_t k = 1; k < parts; ++k) {
      const auto& q = part[k];
      if (!rep.finite) break;
      if (!q.finite || q.max_relative_move > rep.max_relative_move) rep = q;
    }
    return rep;
  } else {
    return I::advance(p, l, sim.dt, alpha);
  }
}

/// @brief Whether every bond and contact (a, b) of the lists lies within the colour of a's chunk
/// (b < plan.limit), so that none would be deferred to the serial pass. Scanned when the plan,
/// the list sizes or the neighbour lists changed, or the lists were not stepped at the last step
/// (the rule of ensure_pair_order); else the last answer. Bonds broken since keep it: their pairs
/// were within reach, and the contacts they become are the same pairs.
template <class M>
bool pairs_within_reach(simulation<M>& sim, const parallel::chunk_plan& plan) {
  const auto& st = sim.st;
  auto& r = sim.work.reach;
  std::size_t nb = 0, nc = 0;
  if constexpr (M::has_bonds) nb = st.bonds.size();
  if constexpr (M::has_contacts) nc = st.contacts.size();
  const bool known = r.size == plan.size && r.n == plan.n && r.bonds == nb && r.contacts == nc &&
                     r.rebuilds == st.rebuilds && (r.step == st.step || r.step + 1 == st.step);
  if (!known) {
    bool ok = true;
    auto scan = [&](const auto& list) {
      for (const auto& q : list)
        if (q.b >= plan.limit(q.a / plan.size)) {
          ok = false;
          return;
        }
    };
    if constexpr (M::has_bonds) scan(st.bonds);
    if constexpr (M::has_contacts) scan(st.contacts);
    r.ok = ok;
    r.size = plan.size;
    r.n = plan.n;
    r.bonds = nb;
    r.contacts = nc;
    r.rebuilds = st.rebuilds;
  }
  r.step = st.step;
  return r.ok;
}

/// @brief The loads and the integrator of a step with several threads in one pass of the pool:
/// no join between the colours, nor before the integrator. Thread t owns a run of whole chunks
/// [first[t], first[t + 1]) (at least four) and does its chunks colour by colour, then integrates
/// its particles. A chunk c of colour k > 0 writes particles [c, c + 4) chunks, which the chunks
/// c - 3 ... c + 3 also write; those of lower colours must come first. Its direct predecessors
/// are c - 1 and c + 3 (colour k - 1); they in turn follow theirs, so waiting for those two
/// orders all six. Within a thread's run the order is the thread's own; across its edges the
/// thread waits for the neighbour's chunk stamp (parallel::chunk_stamps). A thread's particles
/// are written and read by its own chunks, except those of its first three chunks, which its
/// predecessor's last three also touch: it integrates them last, when those are stamped. Every
/// particle therefore receives its terms in the order of the phased schedule (colour by
/// colour), each chunk computes exactly what it would there, and the result is the same bit for
/// bit with any thread count. The runs follow the threads' measured speeds (thread_rate), so a
/// slow core gets less work the next step.
///
/// It applies when no pair is deferred (pairs_within_reach), the chunks hold an even number of
/// particles (the integrator's lane pairs then start where a one-thread run's do), there are at
/// least four chunks per thread and at most max_pass_threads threads; else the step takes the
/// phased schedule (returns false, nothing done).
template <class M>
bool one_pass_step(simulation<M>& sim, integrate::update_report& report) {
  using I = typename M::integrator;
  auto& st = sim.st;
  auto& w = sim.work;
  auto& p = st.particles;
  if constexpr (!range_integrator<M> || !(M::has_bonds || M::has_contacts)) {
    return false;
  } else {
    const unsigned T = sim.config.threads;
    if (T < 2 || T > parallel::max_pass_threads || !sim.config.one_pass) return false;
    // A chunk writes `reach` chunks ahead; a run of at least `least` chunks keeps every wait on
    // the adjacent runs.
    constexpr std::size_t colors = parallel::chunk_plan::colors, reach = colors - 1, least = colors;
    const std::size_t n = p.size();
    ensure_pair_order(sim);
    {
      const parallel::chunk_plan plan = parallel::plan_chunks(n, sim.chunk);
      if (plan.size % 2 != 0 || plan.count < least * T || !pairs_within_reach(sim, plan))
        return false;
    }
    w.load.resize(n);
    const parallel::chunk_plan plan = prepare_chunks<true, true, true>(sim);
    parallel::thread_pool& pool = w.pool.get(T);
    if (w.rate_threads != T) {
      w.thread_rate.fill(1.0);
      w.rate_threads = T;
    }
    auto weight = [&](std::size_t c) {
      return chunk_weight<true, true, true>(sim, plan, c) +
             static_cast<double>(plan.end(c) - plan.begin(c)) + 1.0;
    };
    std::array<std::size_t, parallel::max_pass_threads + 1> first{};
    parallel::split_regions(plan.count, T, least, w.thread_rate.data(), weight, first.data());
    const std::uint64_t run = w.stamps.start(plan.count);
    const double alpha = sim.law.damper.local_factor();
    // Thread t's reports: its first three chunks' particles (t > 0) and the rest of its run.
    std::array<integrate::update_report, parallel::max_pass_threads> seam_part{}, rest_part{};
    std::array<double, parallel::max_pass_threads> busy{}, drift_part{};
    std::atomic<bool> failed{false};
    using clock = std::chrono::steady_clock;
    auto job = [&](unsigned t) {
      try {
        const auto t0 = clock::now();
        clock::duration waited{};
        auto wait = [&](std::size_t c) {
          if (w.stamps.done(c, run)) return true;
          const auto s = clock::now();
          const bool ok =
              parallel::spin_until([&] { return w.stamps.done(c, run); },
                                   [&] { return failed.load(std::memory_order_relaxed); });
          waited += clock::now() - s;
          return ok;
        };
        const std::size_t c0 = first[t], c1 = first[t + 1];
        // A run's first chunk (of a colour k > 0) needs the run before's last chunk of colour
        // k - 1, which comes at the end of that run's sweep: it goes last in this run's sweep of
        // colour k, the others in index order (the order of one colour's chunks, which write
        // disjoint particles, changes nothing).
        for (std::size_t color = 0; color < colors; ++color) {
          const std::size_t lowest = c0 + (color + colors - c0 % colors) % colors;
          if (lowest >= c1) continue;
          const std::size_t count = (c1 - 1 - lowest) / colors + 1;
          const std::size_t skip = (color > 0 && lowest == c0 && c0 > 0 && count > 1);
          for (std::size_t i = 0; i < count; ++i) {
            const std::size_t c = lowest + colors * ((i + skip) % count);
            if (color > 0) {
              if (c == c0 && c > 0 && !wait(c - 1)) return;
              if (c + reach >= c1 && c + reach < plan.count && !wait(c + reach)) return;
            }
            chunk_loads<true, true, true, true>(sim, plan, c, color == 0);
            w.stamps.publish(c, run);
          }
        }
        const std::size_t lo = plan.begin(c0), hi = plan.end(c1 - 1);
        const std::size_t seam = t == 0 ? lo : plan.begin(c0 + reach);
        rest_part[t] = advance_range<I>(sim.config, p, w.load, sim.dt, alpha, seam, hi);
        if (t > 0) {
          for (std::size_t c = c0 - reach; c < c0; ++c)
            if (!wait(c)) return;
          seam_part[t] = advance_range<I>(sim.config, p, w.load, sim.dt, alpha, lo, seam);
        }
        // The next step's skin check, while these positions are in cache.
        if constexpr (M::has_contacts)
          drift_part[t] =
              max_drift2(p.x.data(), st.x_at_rebuild.data(), lo, hi, use_avx2_lanes(sim.config));
        busy[t] = std::chrono::duration<double, std::nano>(clock::now() - t0 - waited).count();
      } catch (...) {
        failed.store(true, std::memory_order_relaxed);
        throw;
      }
    };
    pool.run(job);
    for (std::size_t c = 0; c < plan.count; ++c)
      if (!w.deferred_bonds[c].empty() || !w.deferred_contacts[c].empty())
        throw std::logic_error(
            "rockdem::step: a bond or contact reaches past its chunk's colour although the "
            "lists were checked; were st.bonds or st.contacts changed between two steps? Change "
            "them only before the first step or after a rebuild_neighbors.");
    for (unsigned t = 0; t < T; ++t) {
      double wt = 0;
      for (std::size_t c = first[t]; c < first[t + 1]; ++c) wt += weight(c);
      if (busy[t] > 0) w.thread_rate[t] = 0.5 * (w.thread_rate[t] + wt / busy[t]);
    }
    // In index order, as the phased schedule merges its blocks (advance_all).
    auto merge = [&report](const integrate::update_report& q) {
      if (!report.finite) return;
      if (!q.finite || q.max_relative_move > report.max_relative_move) report = q;
    };
    report = rest_part[0];
    for (unsigned t = 1; t < T; ++t) {
      merge(seam_part[t]);
      merge(rest_part[t]);
    }
    finish_chunks<true, true>(sim, plan);
    ++w.one_pass_steps;
    if constexpr (M::has_contacts)
      w.drift = {*std::max_element(drift_part.begin(), drift_part.begin() + T), st.rebuilds,
                 st.step + 1};
    // Bonds broken in this step keep the answer (pairs_within_reach).
    if (w.reach.ok && w.reach.step == st.step) {
      if constexpr (M::has_bonds) w.reach.bonds = st.bonds.size();
      if constexpr (M::has_contacts) w.reach.contacts = st.contacts.size();
    }
    return true;
  }
}

/// @brief The loads of the step and the integrator: in one pass of the threads where it
/// applies (one_pass_step), else the phased passes (compute_loads, advance_all).
template <class M>
integrate::update_report loads_and_advance(simulation<M>& sim) {
  integrate::update_report rep;
  if (one_pass_step(sim, rep)) return rep;
  compute_loads(sim);
  return advance_all(sim);
}

}  // namespace detail

/// @brief Advance the simulation by one step. Throws instability_error if a particle moves more
/// than `max_relative_move` radii in one step or its state is not finite.
template <class M>
void step(simulation<M>& sim) {
  auto& st = sim.st;
  if (needs_rebuild(sim)) rebuild_neighbors(sim);
  const integrate::update_report rep = detail::loads_and_advance(sim);
  if (!rep.finite || rep.max_relative_move > sim.config.max_relative_move) {
    std::ostringstream msg;
    msg.precision(4);
    msg << "unstable run at step " << st.step << " (t = " << st.time << " s): particle "
        << rep.worst;
    if (rep.finite)
      msg << " moved " << rep.max_relative_move
          << " radii in one step (limit max_relative_move = " << sim.config.max_relative_move
          << ")";
    else
      msg << " has a non-finite position or velocity";
    msg << "; time step " << sim.dt
        << " s. The kinetic energy is running away: reduce the time step or the loading rate, "
           "or check the stiffnesses and the damping.";
    throw instability_error(msg.str());
  }
  wall_reactions(sim);
  for (auto& wall : st.walls) wall.point += sim.dt * wall.velocity;
  st.time += sim.dt;
  ++st.step;
}

/// @brief Run `steps` steps, calling each observer as `obs(const simulation&)` after every step.
template <class M, class... Observers>
void run(simulation<M>& sim, std::uint64_t steps, Observers&&... obs) {
  for (std::uint64_t k = 0; k < steps; ++k) {
    step(sim);
    (obs(static_cast<const simulation<M>&>(sim)), ...);
  }
}

}  // namespace rockdem
