// calibrate: the calibration of section 3.3 (Fig 7) done for the user. Given target macro
// properties (UCS, E, nu, Brazilian tensile strength; defaults: Table 1, Aspo diorite) and a
// specimen (--particles, --seed), it runs axial-control UCS tests and Brazilian tests and adjusts
// the particle Young's modulus and Poisson's ratio and the bond tensile and shear strengths until
// every target is met within its tolerance (lab/calibration.hpp), then runs the calibrated model
// on --seeds packings and reports the mean and spread of its macro properties.
// Writes into --out DIR: calibration.json (targets, achieved, parameters, trials, seeds),
// calibration_convergence.svg and timing.json (each trial's wall time); prints one progress line
// per trial. Exit status 3 when a target is not met (the message names it and the closest value
// reached).
//
// The simulations of a trial (every packing of --calibration_seeds, the compression and the
// Brazilian test) and those of the --seeds study do not depend on each other: they run --jobs at
// a time, and under mpirun (or srun) over the MPI ranks, --jobs on each. Every rank follows the
// same iteration on the same results; calibration.json is the same, bit for bit, however the
// simulations were spread.

#include <rockdem/ensemble/launcher.hpp>
#include <rockdem/ensemble/work_queue.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/calibration.hpp>

#if ROCKDEM_HAVE_MPI
#include <rockdem/ensemble/mpi_work_queue.hpp>
#endif

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;

struct parameters {
  lab::macro_test_settings tests;  // specimen, uncalibrated parameters, start values, loading
  lab::calibration_targets targets;
  lab::calibration_options calibration;
  std::string out = "out/calibrate";
  std::string calibrate = "ucs,youngs_modulus,poissons_ratio,tensile_strength";
  std::string fix = "none";
  std::int64_t max_trials = 20;
  std::int64_t seeds = 5;
  std::int64_t calibration_seeds = 1;
  std::int64_t jobs = 1;
  double target_ucs_MPa = 195.1, target_E_GPa = 67.4, target_nu = 0.27, target_st_MPa = 15.5;
  double tol_ucs = 0.02, tol_E = 0.02, tol_nu = 0.01, tol_st = 0.03;
  double diameter_mm = 96;
};

io::options make_options(parameters& p) {
  io::options o("calibrate",
                "Calibrate E_p, nu_p, sigma_c and tau_c to target UCS, E, nu and Brazilian "
                "tensile strength (Shimizu et al. 2010, section 3.3); the Table 2 options are the "
                "starting values.");
  o.text("out", p.out, "output directory").run_setting();
  p.tests.model.add_to(o);
  o.real("target_ucs_MPa", p.target_ucs_MPa, 0, 1e6, "target UCS, MPa (Table 1)", true)
      .real("target_youngs_modulus_GPa", p.target_E_GPa, 0, 1e5, "target E, GPa (Table 1)", true)
      .real("target_poissons_ratio", p.target_nu, -0.999, 0.999, "target nu (Table 1)")
      .real("target_tensile_strength_MPa", p.target_st_MPa, 0, 1e6,
            "target Brazilian tensile strength, MPa (Table 1)", true)
      .real("ucs_tolerance", p.tol_ucs, 0, 1, "relative tolerance on the UCS", true)
      .real("youngs_modulus_tolerance", p.tol_E, 0, 1, "relative tolerance on E", true)
      .real("poissons_ratio_tolerance", p.tol_nu, 0, 1, "absolute tolerance on nu", true)
      .real("tensile_strength_tolerance", p.tol_st, 0, 1,
            "relative tolerance on the tensile strength", true)
      .text("calibrate", p.calibrate,
            "targets to meet, comma-separated from ucs,youngs_modulus,poissons_ratio,"
            "tensile_strength (or all)")
      .text("fix", p.fix,
            "micro parameters held at their starting values, comma-separated from "
            "youngs_modulus,poissons_ratio,tensile_strength,shear_strength,strength_ratio (or "
            "none); Table 4 fixes strength_ratio and poissons_ratio")
      .integer("max_trials", p.max_trials, 1, 1000, "simulations (UCS + Brazilian pairs) at most")
      .real("min_particle_poissons_ratio", p.calibration.min_poissons_ratio, -0.999, 0.499,
            "lower bound of nu_p")
      .real("max_particle_poissons_ratio", p.calibration.max_poissons_ratio, -0.999, 0.499,
            "upper bound of nu_p")
      .integer("calibration_seeds", p.calibration_seeds, 1, 1000,
               "packings (seed, seed+1, ...) whose mean properties are calibrated (1: the "
               "paper's way, one packing)")
      .integer("seeds", p.seeds, 0, 1000,
               "packings (seed, seed+1, ...) to run the calibrated model on for mean and spread "
               "(0: none)")
      .real("platen_velocity", p.tests.platen_velocity, 0, 100, "UCS test platen speed, m/s", true)
      .real("brazilian_velocity", p.tests.brazilian_velocity, 0, 100,
            "Brazilian test platen speed, m/s", true)
      .real("diameter_mm", p.diameter_mm, 0, 1e4, "Brazilian disk diameter, mm (paper: 96)", true)
      .integer("jobs", p.jobs, 1, 1024,
               "simulations at a time on this machine (under MPI: on each rank); the results do "
               "not depend on it")
      .run_setting();
  return o;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

void apply_lists(parameters& p) {
  auto& t = p.targets;
  t.ucs = {p.target_ucs_MPa * 1e6, p.tol_ucs, true, false};
  t.youngs_modulus = {p.target_E_GPa * 1e9, p.tol_E, true, false};
  t.poissons_ratio = {p.target_nu, p.tol_nu, false, false};
  t.tensile_strength = {p.target_st_MPa * 1e6, p.tol_st, true, false};
  for (const std::string& k : split(p.calibrate)) {
    bool found = k == "all";
    for (const lab::property q : lab::all_properties)
      if (k == "all" || k == lab::id_of(q)) t[q].enabled = true, found = true;
    if (!found)
      throw parameter_error(
          "--calibrate: '" + k +
          "' is not one of ucs|youngs_modulus|poissons_ratio|tensile_strength|all");
  }
  auto& c = p.calibration;
  for (const std::string& k : split(p.fix)) {
    if (k == "none") continue;
    if (k == "youngs_modulus")
      c.fix_youngs_modulus = true;
    else if (k == "poissons_ratio")
      c.fix_poissons_ratio = true;
    else if (k == "tensile_strength")
      c.fix_tensile_strength = true;
    else if (k == "shear_strength")
      c.fix_shear_strength = true;
    else if (k == "strength_ratio")
      c.fix_strength_ratio = true;
    else
      throw parameter_error("--fix: '" + k +
                            "' is not one of youngs_modulus|poissons_ratio|tensile_strength|"
                            "shear_strength|strength_ratio|none");
  }
  c.max_trials = static_cast<std::size_t>(p.max_trials);
  p.tests.diameter = p.diameter_mm * 1e-3;
  // What lab::calibrate refuses, refused before the output directory is made and the first test
  // is run (one line, no output left behind).
  bool any = false;
  for (const lab::property q : lab::all_properties) any = any || t[q].enabled;
  if (!any)
    throw parameter_error("--calibrate = '" + p.calibrate +
                          "' names no target (one or more of "
                          "ucs,youngs_modulus,poissons_ratio,tensile_strength, or all)");
  t.validate();
  c.validate();
  const double nu = p.tests.model.poisson;
  if (nu < c.min_poissons_ratio || nu > c.max_poissons_ratio)
    throw parameter_error("--particle_poissons_ratio = " + rockdem::detail::format_value(nu) +
                          " (the start) is outside [--min_particle_poissons_ratio, "
                          "--max_particle_poissons_ratio] = [" +
                          rockdem::detail::format_value(c.min_poissons_ratio) + ", " +
                          rockdem::detail::format_value(c.max_poissons_ratio) + "]");
}

/// |error| / tolerance of each calibrated target against the trial number (log scale).
std::string convergence_svg(const lab::calibration_result& r, const lab::calibration_targets& t,
                            const std::string& title) {
  std::vector<io::xy_series> s;
  for (const lab::property p : lab::all_properties) {
    if (!t[p].enabled) continue;
    io::xy_series line{std::string(lab::name_of(p)), {}, {}, "", false, true};
    for (std::size_t k = 0; k < r.trials.size(); ++k) {
      line.x.push_back(static_cast<double>(k + 1));
      const double e = std::abs(lab::normalized_error(t, r.trials[k].results, p));
      line.y.push_back(std::isfinite(e) ? std::max(e, 1e-3) : NAN);
    }
    s.push_back(std::move(line));
  }
  io::xy_series tol{"tolerance", {1, std::max<double>(2, static_cast<double>(r.trials.size()))},
                    {1, 1},      "#888888",
                    true,        false};
  s.push_back(tol);
  io::xy_plot plot{title, "Trial", "|error| / tolerance"};
  plot.log_y = true;
  return io::xy_svg(s, plot);
}

// Where the simulations run: `jobs` threads here, and the other MPI ranks where there are.
struct spread {
  unsigned jobs = 1;
  bool mpi = false;
  int rank = 0;
  std::size_t simulations = 0;  // run so far, for calibration.json

  bool root() const { return rank == 0; }

  // lab::run_macro_tests_averaged's map: task(k) for k < n, the longest first.
  template <class Task>
  std::vector<lab::macro_properties> operator()(std::size_t n, const std::vector<double>& cost,
                                                Task&& task) {
    simulations += n;
#if ROCKDEM_HAVE_MPI
    if (mpi) return ensemble::mpi_map{MPI_COMM_WORLD, jobs}(n, cost, task);
#endif
    return ensemble::threaded_map{jobs}(n, cost, task);
  }
};

int run(parameters& p, io::options& opts, spread& where) {
  apply_lists(p);
  // Rank 0 writes; the others compute beside it.
  const fs::path out = where.root() ? io::make_output_directory(p.out) : fs::path(p.out);
  const lab::micro_parameters start = lab::micro_of(p.tests.model);
  // Each trial's results packing by packing (the calibration sees their means), for its seed
  // spread in calibration.json and so that the calibrated model's own packings are not run again.
  std::vector<std::vector<lab::packing_result>> trial_packings;
  const auto runner = [&](const lab::micro_parameters& m, const lab::measurement_request& req) {
    return lab::run_macro_tests_averaged(p.tests, m, req, p.calibration_seeds, where,
                                         &trial_packings.emplace_back());
  };
  const auto say = [&](const std::string& line) {
    if (where.root()) std::fprintf(stderr, "%s\n", line.c_str());
  };
  say("calibrating on " + std::to_string(p.tests.model.particles) + " particles, seed " +
      std::to_string(p.tests.model.seed) +
      (p.calibration_seeds > 1
           ? " to " + std::to_string(p.tests.model.seed + p.calibration_seeds - 1)
           : std::string()) +
      " (at most " + std::to_string(p.max_trials) + " trials)");
  const lab::calibration_result r =
      lab::calibrate(start, p.targets, p.calibration, runner,
                     [&](const lab::calibration_trial& tr, std::size_t k) {
                       say(lab::describe(tr, k, p.calibration.max_trials, p.targets));
                     });
  if (r.converged)
    say("converged in " + std::to_string(r.trials.size()) + " trials (best: trial " +
        std::to_string(r.best + 1) + ")");
  else
    say("calibrate: not converged after " + std::to_string(r.trials.size()) + " trials:\n" +
        r.message);
  const std::size_t calibration_simulations = where.simulations;

  // The calibrated model on several packings. Those the calibration ran on are the best trial's:
  // only the tests its targets did not need run again.
  const auto seeds_t0 = std::chrono::steady_clock::now();
  const std::vector<lab::packing_result> best_packings =
      r.best < trial_packings.size() ? trial_packings[r.best] : std::vector<lab::packing_result>{};
  const auto known = [&](std::int64_t seed) {
    for (const lab::packing_result& q : best_packings)
      if (q.seed == seed) return q.properties;
    return lab::macro_properties{};
  };
  std::vector<std::int64_t> seeds;
  std::vector<lab::macro_test> tests;
  for (std::int64_t k = 0; k < p.seeds; ++k) {
    seeds.push_back(p.tests.model.seed + k);
    const lab::macro_properties have = known(seeds.back());
    const lab::measurement_request req = {!std::isfinite(have.ucs),
                                          !std::isfinite(have.tensile_strength)};
    if (!req.compression && !req.tension) continue;
    for (const lab::macro_test& t : lab::macro_tests(p.tests, req, 1))
      tests.push_back({t.seed + k, t.tension});
  }
  std::vector<double> cost;
  for (const lab::macro_test& t : tests) cost.push_back(t.cost());
  const std::vector<lab::macro_properties> results = where(tests.size(), cost, [&](std::size_t k) {
    return lab::run_macro_test(p.tests, r.parameters, tests[k]);
  });
  std::vector<lab::macro_properties> runs;
  for (std::size_t q = 0; q < seeds.size(); ++q) {
    lab::macro_properties m = known(seeds[q]);
    std::vector<lab::macro_test> mine;
    std::vector<lab::macro_properties> theirs;
    for (std::size_t k = 0; k < tests.size(); ++k)
      if (tests[k].seed == seeds[q]) mine.push_back(tests[k]), theirs.push_back(results[k]);
    if (!mine.empty()) {
      const lab::macro_properties add = lab::combine_macro_tests(mine, theirs);
      for (const lab::property x : lab::all_properties)
        if (!std::isfinite(lab::get(m, x))) lab::get(m, x) = lab::get(add, x);
    }
    char line[160];
    std::snprintf(line, sizeof line,
                  "seed %lld: UCS %.1f MPa, E %.2f GPa, nu %.3f, sigma_t %.2f MPa",
                  static_cast<long long>(seeds[q]), m.ucs / 1e6, m.youngs_modulus / 1e9,
                  m.poissons_ratio, m.tensile_strength / 1e6);
    say(line);
    runs.push_back(m);
  }
  const double seeds_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - seeds_t0).count();
  if (!where.root()) return r.converged ? 0 : 3;

  io::json j = io::json::object();
  lab::add_json_members(j, r, p.targets);
  // Each trial's packings and their spread (sample standard deviation) about the trial's means.
  if (trial_packings.size() == r.trials.size())
    for (std::size_t k = 0; k < r.trials.size(); ++k) {
      io::json packings = io::json::array();
      std::vector<lab::macro_properties> runs_k;
      for (const lab::packing_result& q : trial_packings[k]) {
        io::json e = io::json::object();
        e["seed"] = q.seed;
        e["results"] = lab::to_json(q.properties);
        packings.push_back(std::move(e));
        runs_k.push_back(q.properties);
      }
      io::json& tr = j["trials"][k];
      tr["packings"] = std::move(packings);
      tr["deviation"] = lab::to_json(lab::statistics(runs_k).deviation);
    }
  j["start"] = lab::to_json(start);
  io::json fixed = io::json::array();
  for (const std::string& k : split(p.fix))
    if (k != "none") fixed.push_back(k);
  j["fixed"] = std::move(fixed);
  j["simulations"] = calibration_simulations;  // of the trials
  j["seed_simulations"] = where.simulations - calibration_simulations;
  io::json by_seed = io::json::object();
  by_seed["seeds"] = seeds;
  by_seed["runs"] = io::json::array();
  for (const auto& m : runs) by_seed["runs"].push_back(lab::to_json(m));
  if (!runs.empty()) {
    const lab::macro_statistics st = lab::statistics(runs);
    by_seed["mean"] = lab::to_json(st.mean);
    by_seed["deviation"] = lab::to_json(st.deviation);
    by_seed["min"] = lab::to_json(st.min);
    by_seed["max"] = lab::to_json(st.max);
  }
  j["seeds"] = std::move(by_seed);
  j["settings"] = opts.to_json();

  io::write_json_file(out / "calibration.json", j);
  io::write_file_atomically(
      out / "calibration_convergence.svg",
      convergence_svg(r, p.targets,
                      "calibrate: " + std::to_string(p.tests.model.particles) +
                          " particles, seed " + std::to_string(p.tests.model.seed)));
  io::json timing = io::json::object();
  io::json trial_seconds = io::json::array();
  for (const lab::calibration_trial& tr : r.trials) trial_seconds.push_back(tr.seconds);
  timing["trial_wall_time_s"] = std::move(trial_seconds);
  timing["seeds_wall_time_s"] = seeds_seconds;
  timing["settings"] = opts.run_settings_json();
  io::write_json_file(out / "timing.json", timing);
  std::fprintf(stderr, "wrote %s/{calibration.json,calibration_convergence.svg,timing.json}\n",
               p.out.c_str());
  std::printf("%s\n", io::json_text(j).c_str());
  return r.converged ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  spread where;
#if ROCKDEM_HAVE_MPI
  // Under a launcher (mpirun, srun): MPI, only the main thread calling it.
  std::optional<ensemble::mpi_session> mpi;
  if (ensemble::launched_by_mpi()) {
    try {
      mpi.emplace(argc, argv);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "calibrate: error: %s\n", e.what());
      return 1;
    }
    where.mpi = true;
    where.rank = mpi->rank;
  }
#else
  if (const int n = ensemble::launched_processes(); ensemble::launched_by_mpi() && n > 1) {
    std::fprintf(stderr,
                 "calibrate: error: built without MPI, but runs as one of %d MPI processes (each "
                 "would run the whole calibration): install Open MPI (libopenmpi-dev "
                 "openmpi-bin) and build again, or use --jobs\n",
                 n);
    return 2;
  }
#endif
  const auto body = [&] {
    io::options o = make_options(p);
    std::ostringstream quiet;  // the usage text, from rank 0 only
    if (!o.parse(argc, argv, where.root() ? std::cout : quiet)) return 0;
    where.jobs = static_cast<unsigned>(p.jobs);
    return run(p, o, where);
  };
  int code = 0;
  if (where.root()) {
    code = rockdem::io::guarded_main("calibrate", body);
  } else {
    try {  // the same error as rank 0's, which says it
      code = body();
    } catch (const parameter_error&) {
      code = 2;
    } catch (const std::exception&) {
      code = 1;
    }
  }
  // Bad input stops every rank the same way (each reads the same options); a failure during the
  // run (a simulation that threw) reaches every rank through the work queue.
  return code;
}
