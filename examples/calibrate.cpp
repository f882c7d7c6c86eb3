// calibrate: the calibration of section 3.3 (Fig 7) done for the user. Given target macro
// properties (UCS, E, nu, Brazilian tensile strength; defaults: Table 1, Aspo diorite) and a
// specimen (--particles, --seed), it runs axial-control UCS tests and Brazilian tests and adjusts
// the particle Young's modulus and Poisson's ratio and the bond tensile and shear strengths until
// every target is met within its tolerance (lab/calibration.hpp), then runs the calibrated model
// on --seeds packings and reports the mean and spread of its macro properties.
// Writes into --out DIR: calibration.json (targets, achieved, parameters, trials, seeds) and
// calibration_convergence.svg; prints one progress line per trial. Exit status 3 when a target
// is not met (the message names it and the closest value reached).

#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/calibration.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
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
  double target_ucs_MPa = 195.1, target_E_GPa = 67.4, target_nu = 0.27, target_st_MPa = 15.5;
  double tol_ucs = 0.02, tol_E = 0.02, tol_nu = 0.01, tol_st = 0.03;
  double diameter_mm = 96;
};

io::options make_options(parameters& p) {
  io::options o("calibrate",
                "Calibrate E_p, nu_p, sigma_c and tau_c to target UCS, E, nu and Brazilian "
                "tensile strength (Shimizu et al. 2010, section 3.3); the Table 2 options are the "
                "starting values.");
  o.text("out", p.out, "output directory");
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
      .real("diameter_mm", p.diameter_mm, 0, 1e4, "Brazilian disk diameter, mm (paper: 96)", true);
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

int run(parameters& p, io::options& opts) {
  apply_lists(p);
  const fs::path out = io::make_output_directory(p.out);
  const lab::micro_parameters start = lab::micro_of(p.tests.model);
  const auto runner = [&](const lab::micro_parameters& m, const lab::measurement_request& req) {
    return p.calibration_seeds == 1
               ? lab::run_macro_tests(p.tests, m, req)
               : lab::run_macro_tests_averaged(p.tests, m, req, p.calibration_seeds);
  };
  std::fprintf(stderr, "calibrating on %lld particles, seed %lld (at most %lld trials)\n",
               static_cast<long long>(p.tests.model.particles),
               static_cast<long long>(p.tests.model.seed), static_cast<long long>(p.max_trials));
  const lab::calibration_result r = lab::calibrate(
      start, p.targets, p.calibration, runner,
      [&](const lab::calibration_trial& tr, std::size_t k) {
        std::fprintf(stderr, "%s\n",
                     lab::describe(tr, k, p.calibration.max_trials, p.targets).c_str());
      });
  if (r.converged)
    std::fprintf(stderr, "converged in %zu trials (best: trial %zu)\n", r.trials.size(),
                 r.best + 1);
  else
    std::fprintf(stderr, "calibrate: not converged after %zu trials:\n%s\n", r.trials.size(),
                 r.message.c_str());

  // The calibrated model on several packings.
  std::vector<lab::macro_properties> runs;
  std::vector<std::int64_t> seeds;
  for (std::int64_t k = 0; k < p.seeds; ++k) {
    lab::macro_test_settings s = p.tests;
    s.model.seed = p.tests.model.seed + k;
    lab::macro_properties m =
        k == 0 && p.calibration_seeds == 1 ? r.achieved : lab::macro_properties{};
    lab::measurement_request req{!std::isfinite(m.ucs), !std::isfinite(m.tensile_strength)};
    if (req.compression || req.tension) {
      const lab::macro_properties add = lab::run_macro_tests(s, r.parameters, req);
      for (const lab::property q : lab::all_properties)
        if (!std::isfinite(lab::get(m, q))) lab::get(m, q) = lab::get(add, q);
    }
    std::fprintf(stderr, "seed %lld: UCS %.1f MPa, E %.2f GPa, nu %.3f, sigma_t %.2f MPa\n",
                 static_cast<long long>(s.model.seed), m.ucs / 1e6, m.youngs_modulus / 1e9,
                 m.poissons_ratio, m.tensile_strength / 1e6);
    runs.push_back(m);
    seeds.push_back(s.model.seed);
  }

  io::json j = io::json::object();
  lab::add_json_members(j, r, p.targets);
  j["start"] = lab::to_json(start);
  io::json fixed = io::json::array();
  for (const std::string& k : split(p.fix))
    if (k != "none") fixed.push_back(k);
  j["fixed"] = std::move(fixed);
  j["simulations"] =
      r.trials.size() * ((p.targets.ucs.enabled || p.targets.youngs_modulus.enabled ||
                          p.targets.poissons_ratio.enabled) +
                         p.targets.tensile_strength.enabled);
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
  std::fprintf(stderr, "wrote %s/{calibration.json,calibration_convergence.svg}\n", p.out.c_str());
  std::printf("%s\n", io::json_text(j).c_str());
  return r.converged ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  return rockdem::io::guarded_main("calibrate", [&] {
    io::options o = make_options(p);
    if (!o.parse(argc, argv, std::cout)) return 0;
    return run(p, o);
  });
}
