// The step with several threads (sim/parallel.hpp) gives the same run, bit for bit, as with one:
// a bonded 2,000-disk rectangle with the paper's model, weakened so that bonds break and
// contacts form within a few hundred steps, is compressed fast with 1, 2 and 3 threads; the
// whole state (positions, velocities, spins, bond and contact histories, platens) and the crack
// log must be equal after every block of steps. A chunk plan over 2,000 disks has 8 chunks, so
// the colours, the deferred pairs and the merging of cracks are all exercised.
#include <rockdem/bond/parallel_bond.hpp>
#include <rockdem/specimen/constructive_packing.hpp>

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace rockdem_test;
using M = rockdem::paper_model;

// The paper's bond law without its lane update: not a bond::LaneBondLaw, so the step takes every
// bond one at a time (sim/bond_loop.inl), through the law's scalar update.
struct one_at_a_time_beam : rockdem::bond::timoshenko_beam {
  template <class T>
  void update_lanes(lanes<T>&, const rockdem::bond::lane_kinematics<T>&, double,
                    rockdem::bond::lane_force<T>&) const = delete;
};
using Scalar = rockdem::model<one_at_a_time_beam>;
using engine_lanes = rockdem::detail::generic::bond_vec;
static_assert(rockdem::bond::LaneBondLaw<M::bond_law, engine_lanes>);
static_assert(!rockdem::bond::LaneBondLaw<Scalar::bond_law, engine_lanes>);

template <class Model = M>
rockdem::simulation<Model> compressed_specimen(unsigned threads, bool rows = false,
                                               bool wide_lanes = true) {
  rockdem::settings cfg;
  cfg.threads = threads;
  cfg.wide_lanes = wide_lanes;
  return breaking_rectangle<Model>(cfg, rows);
}

// The same bonds, in the same order, with the same spring history (fs, m).
template <class A, class B>
bool same_bond_history(const A& x, const B& y) {
  if (x.st.bonds.size() != y.st.bonds.size()) return false;
  for (std::size_t k = 0; k < x.st.bonds.size(); ++k) {
    const auto& p = x.st.bonds[k];
    const auto& q = y.st.bonds[k];
    if (p.a != q.a || p.b != q.b || p.s.fs != q.s.fs || p.s.m != q.s.m) return false;
  }
  return true;
}

}  // namespace

namespace {

// Steps the three runs side by side, 900 steps in blocks of 150, and checks after each block that
// the second and third equal the first: states, contact counts, crack logs, bond histories and
// platen forces.
template <class Sim>
void run_alike(Sim& one, Sim& two, Sim& three) {
  for (int block = 0; block < 6; ++block) {
    rockdem::run(one, 150);
    rockdem::run(two, 150);
    rockdem::run(three, 150);
    REQUIRE(state_is_finite(one));
    for (const Sim* other : {&two, &three}) {
      CHECK(one.st.particles == other->st.particles);
      CHECK(one.st.contacts.size() == other->st.contacts.size());
      CHECK(one.st.log.cracks == other->st.log.cracks);
      CHECK(same_bond_history(one, *other));
      for (std::size_t k = 0; k < one.st.walls.size(); ++k)
        CHECK(one.st.walls[k].force == other->st.walls[k].force);
    }
  }
}

}  // namespace

TEST_CASE("a run is bit-identical with 1, 2 and 3 threads") {
  auto one = compressed_specimen(1);
  auto two = compressed_specimen(2);
  auto three = compressed_specimen(3);
  const auto plan = rockdem::parallel::plan_chunks(one.st.particles.size(), one.chunk);
  MESSAGE("particles " << one.st.particles.size() << ", bonds " << one.st.bonds.size()
                       << ", chunks " << plan.count << " of " << plan.size);
  REQUIRE(plan.count >= 2 * plan.colors);
  run_alike(one, two, three);
  MESSAGE("after 900 steps: " << one.st.broken << " bonds broken, " << one.st.contacts.size()
                              << " contact candidates");
  CHECK(one.st.broken > 50);  // the run did exercise breakage
}

TEST_CASE("the one-pass schedule of several threads gives the one-thread run") {
  // Numbered by rows, no pair reaches past its chunk's colour, so 2 and 3 threads take every
  // step in one pass (no join between the colours and the integrator, sim/step.hpp,
  // detail::one_pass_step) until a rebuild brings a pair that does; 1 thread never does.
  auto one = compressed_specimen(1, true);
  auto two = compressed_specimen(2, true);
  auto three = compressed_specimen(3, true);
  const auto plan = rockdem::parallel::plan_chunks(one.st.particles.size(), one.chunk);
  MESSAGE("chunks " << plan.count << " of " << plan.size);
  REQUIRE(plan.count >= 4 * 3);
  run_alike(one, two, three);
  MESSAGE("one-pass steps of 900: 2 threads " << two.work.one_pass_steps << ", 3 threads "
                                              << three.work.one_pass_steps << "; " << one.st.broken
                                              << " bonds broken");
  MESSAGE("neighbour rebuilds: " << one.st.rebuilds << " (1 thread), " << two.st.rebuilds
                                 << " (2 threads)");
  CHECK(two.st.rebuilds == one.st.rebuilds);
  CHECK(one.st.rebuilds > 2);  // the one-pass steps went through neighbour rebuilds
  CHECK(one.work.one_pass_steps == 0);
  CHECK(two.work.one_pass_steps > 450);
  CHECK(three.work.one_pass_steps > 450);
  CHECK(one.st.broken > 50);
}

TEST_CASE("the SIMD bond groups give the same run as one bond at a time") {
  // Groups of 2 bonds (4 with AVX or on AVX2, bond_loop.inl) against the scalar loop, through
  // breakage: the lanes do the scalar path's operations in the same order, so the runs agree bit
  // for bit unless the compiler contracts multiply-adds (FMA), which it may do differently in the
  // two paths.
  auto grouped = compressed_specimen<M>(2);
  auto single = compressed_specimen<Scalar>(2);
  for (int block = 0; block < 4; ++block) {
    rockdem::run(grouped, 150);
    rockdem::run(single, 150);
    REQUIRE(state_is_finite(grouped));
#if defined(__FMA__)
    const double tol = 1e-6;  // relative, in the positions, before the chaos of breakage grows
    if (block > 0) break;
#else
    const double tol = 0.0;
#endif
    const auto& p = grouped.st.particles;
    const auto& q = single.st.particles;
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      worst = std::max(worst, (p.x[i] - q.x[i]).norm() / p.r[i]);
    CHECK(worst <= tol);
    CHECK(grouped.st.bonds.size() == single.st.bonds.size());
    CHECK(grouped.st.log.cracks.size() == single.st.log.cracks.size());
#if !defined(__FMA__)
    CHECK(p == q);
    CHECK(grouped.st.log.cracks == single.st.log.cracks);
    CHECK(same_bond_history(grouped, single));
#endif
  }
  CHECK(grouped.st.broken > 50);
}

// A specimen of model P on AVX2 lanes (where the processor has them) and on the build's own,
// stepped side by side through breakage: after every block the same state, cracks and platen
// reactions, bit for bit. Returns the bonds broken.
template <class P>
std::size_t wide_against_own(unsigned threads) {
  auto wide = compressed_specimen<P>(threads, true, true);
  auto own = compressed_specimen<P>(threads, true, false);
  MESSAGE(threads << " thread(s): bond loop lanes " << rockdem::bond_loop_lanes(wide.config)
                  << " against " << rockdem::bond_loop_lanes(own.config));
  CHECK(rockdem::bond_loop_lanes(own.config) == rockdem::detail::generic::bond_lanes);
#if defined(ROCKDEM_AVX2_COPIES)
  if (__builtin_cpu_supports("avx2")) CHECK(rockdem::bond_loop_lanes(wide.config) == 4);
#endif
  for (int block = 0; block < 4; ++block) {
    rockdem::run(wide, 150);
    rockdem::run(own, 150);
    REQUIRE(state_is_finite(wide));
    CHECK(wide.st.particles == own.st.particles);
    CHECK(wide.st.log.cracks == own.st.log.cracks);
    CHECK(same_bond_history(wide, own));
    for (std::size_t k = 0; k < wide.st.walls.size(); ++k)
      CHECK(wide.st.walls[k].force == own.st.walls[k].force);
  }
  return wide.st.broken;
}

TEST_CASE("the SIMD loops on AVX2 give the same run as on the build's own lanes") {
  // settings::wide_lanes picks, where the processor has AVX2, the bond loop and the leapfrog's
  // implicit update compiled for it (4 bonds or particles a group, sim/bond_loop.inl,
  // integrate/leapfrog_group.inl) over the build's own (2 without -mavx). Neither
  // contracts multiply-adds, so the runs must agree bit for bit, through breakage, with 1 and 2
  // threads.
  for (unsigned threads : {1u, 2u}) CHECK(wide_against_own<M>(threads) > 50);
}

TEST_CASE(
    "a user-style law on the SIMD loop: the parallel bond on AVX2 lanes as on the build's own") {
  // bond::parallel_bond reaches the SIMD groups through its own lane interface
  // (bond::LaneBondLaw), its tensile criterion with the moment in it: 4 bonds a group on AVX2
  // and the build's own lanes must give the same run, through breakage.
  using P = rockdem::model<rockdem::bond::parallel_bond>;
  static_assert(rockdem::bond::LaneBondLaw<P::bond_law, engine_lanes>);
  const std::size_t broken = wide_against_own<P>(1);
  MESSAGE("parallel bond: " << broken << " bonds broken");
  CHECK(broken > 50);
}

TEST_CASE("the skin check swept after the integrator is the full sweep's, and restore drops it") {
  // After a one-pass step, its threads' largest move since the rebuild (scratch::drift) stands
  // in for the next step's sweep in needs_rebuild: it must be the same number, and must not
  // outlive a restore that moves the particles back.
  auto two = compressed_specimen(2, true);
  const auto before = rockdem::snapshot(two);
  rockdem::run(two, 40);
  REQUIRE(two.work.one_pass_steps == 40);
  const auto& st = two.st;
  const double sweep = rockdem::detail::max_drift2(st.particles.x.data(), st.x_at_rebuild.data(), 0,
                                                   st.particles.size());
  CHECK(two.work.drift.step == st.step);
  CHECK(two.work.drift.rebuilds == st.rebuilds);
  CHECK(two.work.drift.d2 == sweep);
  CHECK(sweep > 0);
  // The phased schedule (one thread) sweeps right after its integrator, as the AVX2 loop may:
  // the same number again.
  auto one = compressed_specimen(1, true);
  rockdem::run(one, 40);
  REQUIRE(one.work.one_pass_steps == 0);
  REQUIRE(one.st.particles == st.particles);
  CHECK(one.work.drift.step == st.step);
  CHECK(one.work.drift.d2 == sweep);
  CHECK(rockdem::detail::max_drift2(st.particles.x.data(), st.x_at_rebuild.data(), 0,
                                    st.particles.size(), true) == sweep);
  // A state of the same step and rebuild count with other positions: the swept move must go.
  auto other = compressed_specimen(2, true);
  other.st.walls[1].velocity *= 3.0;
  rockdem::run(other, 40);
  REQUIRE(other.st.step == st.step);
  REQUIRE(other.st.rebuilds == st.rebuilds);
  REQUIRE(!(other.st.particles == st.particles));
  rockdem::restore(two, rockdem::snapshot(other));
  CHECK(two.work.drift.step != two.st.step);
  // Nor the chunk offsets found for the other lists (prepare_chunks keeps them a step later).
  CHECK(!two.work.bond_at_key.holds_for({two.work.bond_at_key.n, two.work.bond_at_key.size,
                                         two.st.bonds.size(), two.st.rebuilds, two.st.step}));
  // And a run restored to its start takes the same steps again, bit for bit.
  rockdem::restore(two, before);
  auto again = compressed_specimen(2, true);
  rockdem::run(two, 40);
  rockdem::run(again, 40);
  CHECK(two.st.particles == again.st.particles);
}

TEST_CASE("threads outside [1, 256] are refused by name") {
  rockdem::settings cfg;
  cfg.threads = 0;
  CHECK(error_message([&] { cfg.validate(); }).find("threads") != std::string::npos);
  cfg.threads = 257;
  CHECK_THROWS_AS(cfg.validate(), rockdem::parameter_error);
}

TEST_CASE("an exception in a worker thread reaches the caller") {
  rockdem::parallel::thread_pool pool(2);
  auto job = [](unsigned t) {
    if (t == 1) throw rockdem::instability_error("worker failed");
  };
  CHECK_THROWS_WITH_AS(pool.run(job), "worker failed", rockdem::instability_error);
  int sum = 0;
  std::vector<int> part(2, 0);
  auto ok = [&](unsigned t) { part[t] = static_cast<int>(t) + 1; };
  pool.run(ok);
  sum = part[0] + part[1];
  CHECK(sum == 3);  // the pool still works after an error
}

TEST_CASE("the threads' shares cover every chunk and every particle exactly once") {
  namespace par = rockdem::parallel;
  for (unsigned T : {1u, 2u, 3u, 4u}) {
    par::thread_pool pool(T);
    CAPTURE(T);
    // Chunks of a colour: two threads take them from both ends, more by weight.
    const par::chunk_plan plan = par::plan_chunks(9572, 192);
    for (std::size_t color = 0; color < par::chunk_plan::colors; ++color)
      for (int rep = 0; rep < 50; ++rep) {
        std::vector<int> seen(plan.count, 0);
        par::for_each_chunk(
            pool, plan, color, [&](std::size_t c) { ++seen[c]; },
            [](std::size_t c) { return static_cast<double>(c % 7); });
        for (std::size_t c = 0; c < plan.count; ++c)
          REQUIRE(seen[c] == (c % par::chunk_plan::colors == color ? 1 : 0));
      }
    // Particle blocks: contiguous parts in ascending order, each index once.
    for (std::size_t n :
         {std::size_t{0}, std::size_t{1}, std::size_t{511}, std::size_t{512}, std::size_t{513},
          std::size_t{9572}, std::size_t{100003}, std::size_t{5000011}})
      for (int rep = 0; rep < 20; ++rep) {
        CAPTURE(n);
        const std::size_t m = par::block_count(n, T);
        REQUIRE(m <= par::max_blocks);
        std::vector<std::pair<std::size_t, std::size_t>> part(m, {1, 0});
        std::vector<int> calls(m, 0);
        const std::size_t parts =
            par::for_each_block(pool, n, [&](std::size_t k, std::size_t b, std::size_t e) {
              part[k] = {b, e};
              ++calls[k];
            });
        REQUIRE(parts == m);
        std::size_t next = 0;
        for (std::size_t k = 0; k < m; ++k) {
          REQUIRE(calls[k] == 1);
          REQUIRE(part[k].first == next);
          REQUIRE(part[k].second >= part[k].first);
          next = part[k].second;
        }
        REQUIRE(next == n);
      }
  }
}

TEST_CASE("the one-pass runs are contiguous, follow the threads' rates and keep four chunks") {
  namespace par = rockdem::parallel;
  auto uniform = [](std::size_t) { return 1.0; };
  std::array<std::size_t, 5> first{};
  // Equal rates, equal weights: 150 chunks in halves of 75.
  const std::array<double, 4> equal{1.0, 1.0, 1.0, 1.0};
  par::split_regions(150, 2, 4, equal.data(), uniform, first.data());
  CHECK(first[0] == 0);
  CHECK(first[1] == 75);
  CHECK(first[2] == 150);
  // A thread three times as fast gets three quarters of the weight (the cut nearer 37.5: 37 or
  // 38 chunks for the slow thread).
  const std::array<double, 2> skewed{1.0, 3.0};
  par::split_regions(150, 2, 4, skewed.data(), uniform, first.data());
  CHECK(first[1] >= 37);
  CHECK(first[1] <= 38);
  // Weights, not chunk counts: the first 10 chunks weigh 10 each, the other 90 two each
  // (280 in all), so half the weight (140) ends after 10 + 20 chunks.
  auto heavy_front = [](std::size_t c) { return c < 10 ? 10.0 : 2.0; };
  par::split_regions(100, 2, 4, equal.data(), heavy_front, first.data());
  CHECK(first[1] == 30);
  // A thread that has all but stopped still keeps the least run of 4 chunks, from either end.
  const std::array<double, 3> stalled{1e-9, 1.0, 1e-9};
  par::split_regions(40, 3, 4, stalled.data(), uniform, first.data());
  CHECK(first[0] == 0);
  CHECK(first[1] == 4);
  CHECK(first[2] == 36);
  CHECK(first[3] == 40);
  // Any rates: contiguous, ascending runs of at least 4 that cover every chunk.
  for (unsigned T : {2u, 3u, 4u})
    for (int rep = 0; rep < 200; ++rep) {
      std::array<double, 4> rate{};
      for (unsigned t = 0; t < T; ++t)
        rate[t] = 1e-6 + static_cast<double>((rep * 7 + t * 13) % 17);
      const std::size_t count = 4 * T + static_cast<std::size_t>(rep % 50);
      par::split_regions(count, T, 4, rate.data(), heavy_front, first.data());
      CAPTURE(T);
      CAPTURE(rep);
      REQUIRE(first[0] == 0);
      REQUIRE(first[T] == count);
      for (unsigned t = 0; t < T; ++t) REQUIRE(first[t + 1] >= first[t] + 4);
    }
}

TEST_CASE("chunk stamps mark a chunk done for one run only; a copy shares none") {
  rockdem::parallel::chunk_stamps s;
  const auto r1 = s.start(8);
  CHECK_FALSE(s.done(3, r1));
  s.publish(3, r1);
  CHECK(s.done(3, r1));
  const auto r2 = s.start(8);
  CHECK(r2 != r1);
  CHECK_FALSE(s.done(3, r2));  // no clearing needed between runs
  const rockdem::parallel::chunk_stamps copy = s;
  CHECK(copy.bytes() == 0);
  CHECK(s.bytes() == 8 * 64);
}
