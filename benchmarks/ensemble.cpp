// An ensemble of 16 short runs (paper_ucs, axial control, 1,000 disks, seeds 1-16) through the
// sweep program: on local processes (--jobs 1 and 2) and, where sweep is built with MPI, under
// `mpirun -np 1` and `-np 2` (one run at a time on each rank). On a machine with two free cores
// the two-slot cases take a little over half the time of the one-slot cases.
//
// Counters:
//   items_per_second   particle-steps per second of the whole ensemble (summary.json's
//                      particles x steps, summed over the runs, over the sweep's wall time)
//   runs_per_s         runs per second
//   sched_ms_per_run   the scheduling overhead per run: slots x wall time - the sum of the runs'
//                      own wall times (timing.csv: the child process from start to exit), over
//                      the runs; it holds the sweep's start (and mpirun's), the checks of the
//                      runs, the hand-outs, the moves of the run directories and the idle tail
//
//   build/benchmarks/ensemble [--benchmark_filter=mpi]
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/json.hpp>

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

constexpr int runs = 16;

// The sum of the runs' wall times (timing.csv's fourth column) and of their particle-steps.
void read_outputs(const fs::path& out, double& run_seconds, double& particle_steps) {
  run_seconds = 0;
  std::ifstream t(out / "timing.csv");
  std::string line;
  std::getline(t, line);  // header
  while (std::getline(t, line)) {
    std::stringstream in(line);
    std::string cell;
    for (int c = 0; c < 4 && std::getline(in, cell, ','); ++c)
      if (c == 3) run_seconds += std::stod(cell);
  }
  particle_steps = 0;
  const rockdem::io::json j =
      rockdem::io::json::parse(rockdem::io::read_file(out / "summary.json", 1u << 26));
  for (const auto& r : j["runs"])
    particle_steps += r["results"]["particles"].get<double>() * r["results"]["steps"].get<double>();
}

void ensemble(benchmark::State& state, const std::string& launcher, int slots) {
  const fs::path out = fs::temp_directory_path() / "rockdem-bench-ensemble";
  const std::string sweep = ROCKDEM_SWEEP;
  const std::string args =
      " --program paper_ucs --grid 'seed 1-" + std::to_string(runs) +
      "' --options '{\"particles\": 1000, \"control\": \"axial\", \"snapshots\": 0}' --out " +
      out.string() + " >/dev/null 2>&1";
  const std::string command = launcher.empty() ? sweep + " --jobs " + std::to_string(slots) + args
                                               : launcher + " -np " + std::to_string(slots) +
                                                     " --oversubscribe " + sweep + args;
  double wall = 0, run_seconds = 0, particle_steps = 0;
  for (auto _ : state) {
    fs::remove_all(out);
    const auto t0 = std::chrono::steady_clock::now();
    const int rc = std::system(command.c_str());
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(wall);
    if (rc != 0) {
      state.SkipWithError(("sweep failed: " + command).c_str());
      return;
    }
    read_outputs(out, run_seconds, particle_steps);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(particle_steps) *
                          static_cast<std::int64_t>(state.iterations()));
  state.counters["runs_per_s"] = benchmark::Counter(runs / wall);
  state.counters["sched_ms_per_run"] =
      benchmark::Counter(1e3 * (slots * wall - run_seconds) / runs);
  fs::remove_all(out);
}

void BM_Ensemble_jobs(benchmark::State& state) {
  ensemble(state, "", static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Ensemble_jobs)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

#ifdef ROCKDEM_MPIEXEC
void BM_Ensemble_mpi(benchmark::State& state) {
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  ensemble(state, ROCKDEM_MPIEXEC, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_Ensemble_mpi)
    ->ArgName("ranks")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);
#endif

}  // namespace

BENCHMARK_MAIN();
