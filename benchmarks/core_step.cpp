// Core engine benchmarks: one full step of the paper-size bonded specimen (Hertz contacts,
// platens, critical damping), the bond step alone (bonds, damping, integration: the same work
// as ../shared/tools/lean-bond-loop.cpp), the bond kernel and contact detection.
// items_per_second = particle-steps per second.

#include <rockdem/lab/ucs.hpp>
#include <rockdem/rockdem.hpp>

#include <benchmark/benchmark.h>

namespace {

using namespace rockdem;

const specimen::packing& paper_packing() {
  static const specimen::packing pk = lab::pack_rectangle(lab::specimen_options{}).packing;
  return pk;
}

template <class M>
lab::compression_test<M> paper_test() {
  auto t =
      lab::make_compression_test<M>(paper_packing(), 0.051, 0.143, {}, settings{}, {}, 1u << 30);
  t.rig.set_platen_velocity(t.sim, 0.1);
  return t;
}

template <class M>
void counters(benchmark::State& state, const simulation<M>& s) {
  const double n = static_cast<double>(s.st.particles.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["particles"] = n;
  state.counters["bonds"] = static_cast<double>(s.st.bonds.size());
  if constexpr (M::has_contacts)
    state.counters["contacts"] = static_cast<double>(s.st.contacts.size());
  state.counters["threads"] = 1;
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The paper's model, intact specimen, platen moving at 0.1 m/s.
void PaperSpecimenFullStep(benchmark::State& state) {
  auto t = paper_test<paper_model>();
  for (auto _ : state) step(t.sim);
  counters(state, t.sim);
}
BENCHMARK(PaperSpecimenFullStep)->Unit(benchmark::kMicrosecond);

// Bonds with critical damping and leapfrog only (no contacts, no platens).
void PaperSpecimenBondStep(benchmark::State& state) {
  using M = model<bond::timoshenko_beam, contact::none>;
  auto t = paper_test<M>();
  for (auto _ : state) step(t.sim);
  counters(state, t.sim);
}
BENCHMARK(PaperSpecimenBondStep)->Unit(benchmark::kMicrosecond);

// The bond kernel alone (forces and dashpots, no integration).
void BondKernel(benchmark::State& state) {
  auto t = paper_test<paper_model>();
  for (auto _ : state) {
    t.sim.work.load.reset(t.sim.st.particles.size());
    bond_pass(t.sim);
    benchmark::ClobberMemory();
  }
  counters(state, t.sim);
}
BENCHMARK(BondKernel)->Unit(benchmark::kMicrosecond);

// Contact detection: a full cell-list rebuild with history merge.
void ContactDetection(benchmark::State& state) {
  auto t = paper_test<paper_model>();
  for (auto _ : state) rebuild_neighbors(t.sim);
  counters(state, t.sim);
}
BENCHMARK(ContactDetection)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
