// Size sweep: the full step of the paper's model (Timoshenko bonds, Hertz contacts with Coulomb
// friction, steel platens, critical damping, leapfrog; Table 2, lab/paper_parameters.hpp) on
// bonded rectangles of 1,000 to 1,000,000 disks with the paper's radii (0.3-0.6 mm, constructive
// packing, specimen/constructive_packing.hpp), the rectangle scaled from 51 x 143 mm to hold the
// count. The cost per particle-step should not depend on the size.
//
// Args: {particles, threads, order}. order 0: the packing's own order (the advancing front of
// the constructive packing: boundary first, then inwards layer by layer); 1: particles sorted
// along a Hilbert curve (specimen::sort_spatially); 2: a random permutation (the worst case for
// the caches, to show what the ordering is worth); 3: row by row (specimen::sort_by_rows: rows
// two mean diameters high along the shorter side, so a bond's particles are at most about two
// rows apart in memory).
//
// items_per_second = particle-steps per second (real time). Counters: particles, bonds,
// contacts (candidate pairs within the Verlet skin), wall_contacts, threads (settings::threads),
// ns_per_particle_step (real time), cpu_ns_per_particle_step (CPU time of all the process's
// threads: on a shared machine the cost without the time other processes held a core),
// bytes_per_particle (memory_of, sim/memory.hpp: the capacities of every state and scratch
// container: particle arrays, its share of the bond, contact and platen-contact records, rebuild
// positions, loads and damping blocks, the per-chunk lists; the neighbour grid, exclusion lists
// and candidate pairs exist only during a rebuild) and bond_bytes_per_particle,
// contact_bytes_per_particle, scratch_bytes_per_particle (those shares alone). Each size is packed
// and built once (1e6 disks take tens of seconds) and copied for every benchmark run, which
// first takes 3 untimed steps; the top platen moves at 0.01 m/s, so a run stays in the elastic
// stage. docs/performance.md has the figures and why the cost grows beyond 1e4 disks.

#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/rockdem.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <ctime>
#include <map>
#include <memory>
#include <random>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;

/// The paper's specimen is 51 x 143 mm and holds 9,566 disks with r in [0.3, 0.6] mm.
constexpr double paper_width = 0.051, paper_height = 0.143, paper_count = 9566;
/// m/s: slow enough that the ~2e4 steps of a benchmark run at 1e3 disks stay below 0.05%
/// axial strain, before any bond breaks (at 0.1 m/s they reach 0.25% and break 1% of them).
constexpr double platen_speed = 0.01;

/// A random permutation of the particles, the bonds renumbered and sorted (worst-case order).
void shuffle(specimen::packing& pk, std::uint64_t seed) {
  const std::size_t n = pk.r.size();
  std::vector<index_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<index_t>(i);
  std::mt19937_64 g(seed);
  for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[g() % i]);
  specimen::detail::permute(pk, order);
}

/// The packing of about `n` disks in the packing's own order, cached (1e6 disks: about 30 s).
const specimen::packing& packing_of(std::int64_t n) {
  static std::map<std::int64_t, specimen::packing> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    const double s = std::sqrt(static_cast<double>(n) / paper_count);
    lab::specimen_options so;  // the paper's radii, 0.3-0.6 mm
    so.width = paper_width * s;
    so.height = paper_height * s;
    it = cache.emplace(n, lab::pack_rectangle(so).packing).first;
  }
  return it->second;
}

/// The built test of about `n` disks in `order`, cached.
const lab::compression_test<paper_model>& scene(std::int64_t n, std::int64_t order) {
  static std::map<std::pair<std::int64_t, std::int64_t>,
                  std::unique_ptr<lab::compression_test<paper_model>>>
      cache;
  auto& t = cache[{n, order}];
  if (!t) {
    specimen::packing pk = packing_of(n);
    if (order == 1) specimen::sort_spatially(pk);
    if (order == 2) shuffle(pk, 7);
    if (order == 3) specimen::sort_by_rows(pk);
    const double s = std::sqrt(static_cast<double>(n) / paper_count);
    const lab::paper_parameters p;  // Table 2, Case 1
    t = std::make_unique<lab::compression_test<paper_model>>(
        lab::make_compression_test<paper_model>(pk, paper_width * s, paper_height * s,
                                                p.make_laws(), p.make_settings(), p.make_platen(),
                                                1u << 30));
    t->rig.set_platen_velocity(t->sim, platen_speed);
  }
  return *t;
}

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void SizeSweep(benchmark::State& state) {
  const std::int64_t n = state.range(0), threads = state.range(1), order = state.range(2);
  auto t = scene(n, order);  // a fresh copy for this run
  auto& sim = t.sim;
  sim.config.threads = static_cast<unsigned>(threads);
  // Untimed steps first: the first step of a simulation sets up what later steps reuse (the
  // neighbour check's reference, the step's work plan), and at 1e6 disks one such step would
  // be a large part of a short run.
  for (int k = 0; k < 3; ++k) step(sim);
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) step(sim);
  const double cpu = process_cpu_seconds() - cpu0;

  const auto& st = sim.st;
  const auto& p = st.particles;
  const double np = static_cast<double>(p.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * p.size()));
  state.counters["particles"] = np;
  state.counters["bonds"] = static_cast<double>(st.bonds.size());
  state.counters["contacts"] = static_cast<double>(st.contacts.size());
  state.counters["wall_contacts"] = static_cast<double>(st.wall_contacts.size());
  state.counters["threads"] = static_cast<double>(threads);
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(np * static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  const memory_report mem = memory_of(sim);
  // CPU time of the whole process (all worker threads) per particle-step: on a shared machine
  // the one-thread cost without the time other processes held the core.
  state.counters["cpu_ns_per_particle_step"] =
      cpu * 1e9 / (np * static_cast<double>(state.iterations()));
  state.counters["bytes_per_particle"] = static_cast<double>(mem.total()) / np;
  state.counters["bond_bytes_per_particle"] = static_cast<double>(mem.bonds) / np;
  state.counters["contact_bytes_per_particle"] = static_cast<double>(mem.contacts) / np;
  state.counters["scratch_bytes_per_particle"] = static_cast<double>(mem.scratch) / np;
  state.counters["order"] = static_cast<double>(order);
}

void sizes(benchmark::internal::Benchmark* b) {
  for (std::int64_t order : {0, 1, 2, 3})
    for (std::int64_t n : {1'000, 10'000, 100'000, 1'000'000})
      for (std::int64_t threads : {1, 2}) b->Args({n, threads, order});
}

BENCHMARK(SizeSweep)
    ->ArgNames({"particles", "threads", "order"})
    ->Apply(sizes)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
