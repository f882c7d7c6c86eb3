#pragma once
/// @file
/// @brief The schedule of a step's loads and integrator over the chunk plan (sim/parallel.hpp):
/// the chunk offsets, the phased passes colour by colour, and the one pass of several threads
/// with no join between the colours and the integrator.

#include "rockdem/sim/kernels.hpp"
#include "rockdem/sim/neighbors.hpp"
#include "rockdem/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace rockdem {

namespace detail {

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
concept range_integrator = integrate::RangeIntegrator<typename M::integrator, M::rotational,
                                                      M::implicit_damping, typename M::space>;

/// @brief A range integrator's update of [first, last), told whether it may run AVX2 copies of
/// its loops where it has them (leapfrog: integrate/leapfrog_group.inl).
template <class I, class P, class L>
integrate::update_report advance_range(const settings& config, P& p, L& l, double dt, double alpha,
                                       std::size_t first, std::size_t last) {
  if constexpr (integrate::LaneIntegrator<I, P::rotational, L::implicit, typename P::space_type>)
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

}  // namespace rockdem
