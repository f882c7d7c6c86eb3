// Core engine benchmarks: one full step of the paper-size bonded specimen (Hertz contacts, platens,
// critical damping), intact and after failure; the bond step alone (bonds, dashpots, integration:
// with explicit dashpots, the same work as benchmarks/lean_loop.cpp; with the default semi-implicit
// ones, which allow a 9x longer step); the same two with the PFC parallel bond; the bond kernel and
// contact detection. Each at 1 and 2 threads (real time). items_per_second = particle-steps per
// second. PaperSpecimenThreadScaling times 1 against 2 threads in alternating bursts,
// ParallelBondAgainstPaperBond the parallel bond against the paper's;
// PaperSpecimenFullStepJacobianBonds the full step with the bond pass of any space (the
// Jacobian-form kernel) instead of the plane's fused one.

#include <rockdem/lab/ucs.hpp>
#include <rockdem/rockdem.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <vector>

namespace {

using namespace rockdem;

const specimen::packing& paper_packing() {
  static const specimen::packing pk = lab::pack_rectangle(lab::specimen_options{}).packing;
  return pk;
}

template <class M>
lab::compression_test<M> paper_test(unsigned threads, laws<M> law = {}) {
  settings cfg;
  cfg.threads = threads;
  auto t = lab::make_compression_test<M>(paper_packing(), 0.051, 0.143, law, cfg, {}, 1u << 30);
  t.rig.set_platen_velocity(t.sim, 0.1);
  return t;
}

// The paper's specimen after failure: bonds weakened 30x and the platen driven at 2 m/s for
// 3,000 steps, which breaks about half the bonds and leaves thousands of sliding contacts.
const lab::compression_test<paper_model>& failed_specimen() {
  static const lab::compression_test<paper_model> t = [] {
    laws<paper_model> law;
    law.bond.tensile_strength /= 30;
    law.bond.shear_strength /= 30;
    auto f = paper_test<paper_model>(2, law);
    f.rig.set_platen_velocity(f.sim, 2.0);
    run(f.sim, 3000);
    return f;
  }();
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
  state.counters["threads"] = s.config.threads;
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["dt_s"] = s.dt;
}

// The median of a burst series (0 when empty).
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

unsigned threads_of(const benchmark::State& state) { return static_cast<unsigned>(state.range(0)); }

// The paper's model, intact specimen, platen moving at 0.1 m/s.
void PaperSpecimenFullStep(benchmark::State& state) {
  auto t = paper_test<paper_model>(threads_of(state));
  for (auto _ : state) step(t.sim);
  counters(state, t.sim);
}
BENCHMARK(PaperSpecimenFullStep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// The same with the bond pass on the Jacobian-form kernel that any space runs from its pair
// frames (settings::fused_bond_kernel = false): what a space without a fused kernel of its own
// pays, against PaperSpecimenFullStep.
void PaperSpecimenFullStepJacobianBonds(benchmark::State& state) {
  auto t = paper_test<paper_model>(threads_of(state));
  t.sim.config.fused_bond_kernel = false;
  for (auto _ : state) step(t.sim);
  counters(state, t.sim);
}
BENCHMARK(PaperSpecimenFullStepJacobianBonds)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// The same after failure (see failed_specimen).
void PaperSpecimenFullStepFailed(benchmark::State& state) {
  auto sim = failed_specimen().sim;
  sim.config.threads = threads_of(state);
  state.counters["broken"] = static_cast<double>(sim.st.broken);
  for (auto _ : state) step(sim);
  counters(state, sim);
}
BENCHMARK(PaperSpecimenFullStepFailed)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Bonds, explicit critical dashpots and leapfrog only: the lean loop's work (no contacts, no
// platens; the crack check stays, the log does not).
void PaperSpecimenBondStep(benchmark::State& state) {
  using M = model<bond::timoshenko_beam, contact::none,
                  damping::critical_viscous<damping::explicit_forward>, integrate::leapfrog,
                  observe::no_crack_log>;
  auto t = paper_test<M>(threads_of(state));
  for (auto _ : state) step(t.sim);
  counters(state, t.sim);
}
BENCHMARK(PaperSpecimenBondStep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// The same with the paper model's semi-implicit dashpots (stable at a 9x longer step).
void PaperSpecimenBondStepSemiImplicit(benchmark::State& state) {
  using M = model<bond::timoshenko_beam, contact::none>;
  auto t = paper_test<M>(threads_of(state));
  for (auto _ : state) step(t.sim);
  counters(state, t.sim);
}
BENCHMARK(PaperSpecimenBondStepSemiImplicit)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Two threads against one in one process: a 1-thread and a 2-thread copy of the intact
// specimen stepped in alternating bursts of 50 steps, so that the machine's drift (up to 40%
// between minutes on a shared VM) hits both alike; `speedup` is the median over the iterations
// of the 1-thread burst's time over the 2-thread burst's. Separate runs of
// PaperSpecimenFullStep/1 and /2 minutes apart give ratios from 1.3 to 2.3 on the same build.
// The two copies must end bit-identical (else the benchmark fails).
void PaperSpecimenThreadScaling(benchmark::State& state) {
  using clock = std::chrono::steady_clock;
  constexpr int burst = 50;
  auto one = paper_test<paper_model>(1);
  auto two = one;
  two.sim.config.threads = 2;
  for (int k = 0; k < burst; ++k) step(one.sim), step(two.sim);
  std::vector<double> t1, t2, ratio;
  for (auto _ : state) {
    const auto a = clock::now();
    for (int k = 0; k < burst; ++k) step(one.sim);
    const auto b = clock::now();
    for (int k = 0; k < burst; ++k) step(two.sim);
    const auto c = clock::now();
    t1.push_back(std::chrono::duration<double, std::micro>(b - a).count() / burst);
    t2.push_back(std::chrono::duration<double, std::micro>(c - b).count() / burst);
    ratio.push_back(t1.back() / t2.back());
  }
  if (one.sim.st.particles.x != two.sim.st.particles.x || one.sim.st.step != two.sim.st.step) {
    state.SkipWithError("the 1- and 2-thread runs differ");
    return;
  }
  const double n = static_cast<double>(one.sim.st.particles.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 2 * burst * n));
  state.counters["particles"] = n;
  state.counters["us_per_step_1_thread"] = median(t1);
  state.counters["us_per_step_2_threads"] = median(t2);
  state.counters["speedup"] = median(ratio);
  state.counters["speedup_min"] =
      ratio.empty() ? 0.0 : *std::min_element(ratio.begin(), ratio.end());
  state.counters["speedup_max"] =
      ratio.empty() ? 0.0 : *std::max_element(ratio.begin(), ratio.end());
}
BENCHMARK(PaperSpecimenThreadScaling)->UseRealTime()->Unit(benchmark::kMillisecond);

// The two schedules of two threads in one process, as above: a 1-thread copy, a 2-thread copy
// with the phased schedule (a join after each colour and after the integrator) and one with the
// one-pass schedule (settings::one_pass, the default), stepped in turn in bursts of 50 steps.
// Counters: each copy's median time per step and the medians of 1 thread over each schedule.
// The three must end bit-identical.
void PaperSpecimenSchedules(benchmark::State& state) {
  using clock = std::chrono::steady_clock;
  constexpr int burst = 50;
  auto one = paper_test<paper_model>(1);
  auto phased = one, pass = one;
  phased.sim.config.threads = pass.sim.config.threads = 2;
  phased.sim.config.one_pass = false;
  for (int k = 0; k < burst; ++k) step(one.sim), step(phased.sim), step(pass.sim);
  std::vector<double> t1, tp, to, rp, ro;
  auto burst_of = [&](auto& t) {
    const auto a = clock::now();
    for (int k = 0; k < burst; ++k) step(t.sim);
    return std::chrono::duration<double, std::micro>(clock::now() - a).count() / burst;
  };
  for (auto _ : state) {
    t1.push_back(burst_of(one));
    tp.push_back(burst_of(phased));
    to.push_back(burst_of(pass));
    rp.push_back(t1.back() / tp.back());
    ro.push_back(t1.back() / to.back());
  }
  if (one.sim.st.particles.x != phased.sim.st.particles.x ||
      one.sim.st.particles.x != pass.sim.st.particles.x ||
      pass.sim.work.one_pass_steps != pass.sim.st.step) {
    state.SkipWithError(
        "the runs differ, or the one-pass copy did not take every step in one pass");
    return;
  }
  const double n = static_cast<double>(one.sim.st.particles.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 3 * burst * n));
  state.counters["particles"] = n;
  state.counters["us_per_step_1_thread"] = median(t1);
  state.counters["us_per_step_2_phased"] = median(tp);
  state.counters["us_per_step_2_one_pass"] = median(to);
  state.counters["speedup_phased"] = median(rp);
  state.counters["speedup_one_pass"] = median(ro);
}
BENCHMARK(PaperSpecimenSchedules)->UseRealTime()->Unit(benchmark::kMillisecond);

// The PFC parallel bond (bond/parallel_bond.hpp) on the paper's specimen, with the stiffnesses of
// the paper's bonds on average: kn_bar = mean kn / mean 2R and ks_bar = mean ks / mean 2R over the
// specimen's bonds (R = min(r_a, r_b), lambda = 1), and the paper's strengths times 10, so that
// no bond breaks in the timed window (the breakage test runs at every step all the same).
bond::parallel_bond paper_like_parallel_bond() {
  static const bond::parallel_bond law = [] {
    const bond::timoshenko_beam beam{};
    const auto& pk = paper_packing();
    double kn = 0, ks = 0, width = 0;
    for (const auto& [a, b] : pk.bonds) {
      const auto s = beam.make_state(pk.r[a], pk.r[b], pk.r[a] + pk.r[b]);
      kn += beam.normal_stiffness(s);
      ks += beam.shear_stiffness(s);
      width += 2.0 * std::min(pk.r[a], pk.r[b]);
    }
    bond::parallel_bond p;
    p.normal_stiffness_per_area = kn / width;
    p.shear_stiffness_per_area = ks / width;
    p.tensile_strength = 10 * beam.tensile_strength;
    p.shear_strength = 10 * beam.shear_strength;
    return p;
  }();
  return law;
}

// The paper's model with the parallel bond in place of the paper's (full step, as
// PaperSpecimenFullStep).
using parallel_bond_model = model<bond::parallel_bond>;
void PaperSpecimenFullStepParallelBond(benchmark::State& state) {
  laws<parallel_bond_model> law;
  law.bond = paper_like_parallel_bond();
  auto t = paper_test<parallel_bond_model>(threads_of(state), law);
  for (auto _ : state) step(t.sim);
  counters(state, t.sim);
  state.counters["broken"] = static_cast<double>(t.sim.st.broken);
}
BENCHMARK(PaperSpecimenFullStepParallelBond)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// Bonds, semi-implicit dashpots and leapfrog only, as PaperSpecimenBondStepSemiImplicit.
void PaperSpecimenBondStepParallelBond(benchmark::State& state) {
  using M = model<bond::parallel_bond, contact::none>;
  laws<M> law;
  law.bond = paper_like_parallel_bond();
  auto t = paper_test<M>(threads_of(state), law);
  for (auto _ : state) step(t.sim);
  counters(state, t.sim);
}
BENCHMARK(PaperSpecimenBondStepParallelBond)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// The parallel bond against the paper's bond in one process, one thread: the two specimens
// stepped in alternating bursts of 50 steps (the machine's drift hits both alike), Arg 0 the full
// step of the paper's model, Arg 1 the bond step (no contacts). `ratio`: the median over the
// iterations of the parallel bond's burst time over the paper bond's.
template <class M, class P>
void alternate(benchmark::State& state, lab::compression_test<M> paper,
               lab::compression_test<P> parallel) {
  using clock = std::chrono::steady_clock;
  constexpr int burst = 50;
  for (int k = 0; k < burst; ++k) step(paper.sim), step(parallel.sim);
  std::vector<double> tp, tq, ratio;
  for (auto _ : state) {
    const auto a = clock::now();
    for (int k = 0; k < burst; ++k) step(paper.sim);
    const auto b = clock::now();
    for (int k = 0; k < burst; ++k) step(parallel.sim);
    const auto c = clock::now();
    tp.push_back(std::chrono::duration<double, std::micro>(b - a).count() / burst);
    tq.push_back(std::chrono::duration<double, std::micro>(c - b).count() / burst);
    ratio.push_back(tq.back() / tp.back());
  }
  const double n = static_cast<double>(paper.sim.st.particles.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 2 * burst * n));
  state.counters["particles"] = n;
  state.counters["us_per_step_paper_bond"] = median(tp);
  state.counters["us_per_step_parallel_bond"] = median(tq);
  state.counters["ratio"] = median(ratio);
  state.counters["broken"] = static_cast<double>(paper.sim.st.broken + parallel.sim.st.broken);
}
void ParallelBondAgainstPaperBond(benchmark::State& state) {
  if (state.range(0) == 0) {
    laws<parallel_bond_model> law;
    law.bond = paper_like_parallel_bond();
    alternate(state, paper_test<paper_model>(1), paper_test<parallel_bond_model>(1, law));
  } else {
    using A = model<bond::timoshenko_beam, contact::none>;
    using B = model<bond::parallel_bond, contact::none>;
    laws<B> law;
    law.bond = paper_like_parallel_bond();
    alternate(state, paper_test<A>(1), paper_test<B>(1, law));
  }
}
BENCHMARK(ParallelBondAgainstPaperBond)
    ->Arg(0)
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// The bond kernel alone (forces and dashpots, no integration).
void BondKernel(benchmark::State& state) {
  auto t = paper_test<paper_model>(threads_of(state));
  for (auto _ : state) {
    t.sim.work.load.reset(t.sim.st.particles.size());
    bond_pass(t.sim);
    benchmark::ClobberMemory();
  }
  counters(state, t.sim);
}
BENCHMARK(BondKernel)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// Contact detection: a full cell-list rebuild with history merge (serial).
void ContactDetection(benchmark::State& state) {
  auto t = paper_test<paper_model>(1);
  for (auto _ : state) rebuild_neighbors(t.sim);
  counters(state, t.sim);
}
BENCHMARK(ContactDetection)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
