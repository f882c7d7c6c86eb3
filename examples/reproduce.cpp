// reproduce: the reproduction of Shimizu et al. (2010) in one run. It calibrates the model to
// the laboratory values of Table 1 (section 3.3, lab/calibration.hpp) and sets rockdem's numbers
// beside the paper's: Table 3 (UCS, E, nu under axial and radial control, Brazilian and uniaxial
// tension strength, with Table 2's parameters and with the calibrated ones), the spread over
// packing seeds, Table 4 (the strength ratios 10, 5, 2, 1, each recalibrated to the laboratory
// UCS and E), the stress-strain curves of Fig 9 and 11, the crack maps of Fig 10 and 12
// with a measure of shear localisation, and the local strains of Fig 14.
// Writes --docs DIR/reproduction.md and DIR/img/repro-*.svg (scripts/reproduce.sh: docs/), and
// the raw data (curves, cracks, local strains, summary.json) into --out DIR.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/ensemble/work_queue.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/number.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/calibration.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/tension.hpp>
#include <rockdem/measure/localisation.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;
using M = paper_model;

// ---- the paper's numbers (Shimizu et al. 2010, Tables 1-4) --------------------------------------

struct lab_values {
  double ucs = 195.1, E = 67.4, nu = 0.27, tensile = 15.5;  // Table 1 (radial control)
};
struct paper_table3 {
  double ucs_axial = 195.47, E_axial = 67.63, nu_axial = 0.276;
  double ucs_radial = 200.65, E_radial = 67.55, nu_radial = 0.286;
  double brazilian = 15.51, tension = 16.05;
};
struct paper_case {
  int number;
  double ratio, shear_MPa, tensile_MPa, youngs_GPa, poisson;
  double ucs, E, tensile;  // results under axial control
};
// Table 4 (the row labels sigma_c / tau_c of the paper are swapped; the ratio row decides).
const std::array<paper_case, 4> paper_table4 = {
    {{2, 10, 320, 32, 170, 0.2, 195.93, 67.83, 8.59},
     {3, 5, 255, 51, 150, 0.2, 196.08, 67.52, 13.69},
     {4, 2, 198.5, 99.25, 140, 0.2, 194.97, 67.06, 26.56},
     {5, 1, 162.5, 162.5, 142, 0.2, 194.66, 67.96, 43.5}}};

// ---- options ------------------------------------------------------------------------------------

// The paper's size is the default: 9,457 disks (section 4.1).
lab::paper_parameters paper_sized() {
  lab::paper_parameters m;
  m.particles = 9457;
  return m;
}

struct parameters {
  lab::paper_parameters model = paper_sized();  // specimen, seed; Table 2 = the calibration's start
  std::string out = "out/reproduce";
  std::string docs = "";  // empty: --out
  std::int64_t max_trials = 20;
  std::int64_t calibration_seeds = 5;  // packings whose mean every calibration fits
  std::int64_t jobs = 2;               // simulations at a time
  std::int64_t seeds = 5;
  std::string table4 = "10,5,2,1";
  std::int64_t paper_size = 9457;
  double band_width = 0.2;  // of the specimen width: the band of the localisation measure
};

io::options make_options(parameters& p) {
  io::options o("reproduce",
                "Reproduce Shimizu et al. (2010): calibrate to Table 1, then Tables 3 and 4 and "
                "Figs 9-12 and 14, written as DOCS/reproduction.md with DOCS/img/repro-*.svg.");
  o.text("out", p.out, "output directory for the raw data (curves, cracks, summary.json)")
      .run_setting()
      .text("docs", p.docs, "directory for reproduction.md and img/repro-*.svg (default: --out)");
  p.model.add_to(o);
  o.integer("max_trials", p.max_trials, 1, 1000, "calibration trials at most, per calibration")
      .integer("calibration_seeds", p.calibration_seeds, 1, 1000,
               "packings (seed, seed+1, ...) whose mean properties every calibration fits, and "
               "on which Table 4's tensile strengths are measured (1: one packing, the paper's "
               "way)")
      .integer("seeds", p.seeds, 1, 1000,
               "packings (seed, seed+1, ...) for the spread of the calibrated model (those the "
               "calibration ran on are not run again)")
      .text("table4", p.table4,
            "strength ratios of Table 4 to recalibrate, comma-separated from 10,5,2,1 (or none)")
      .integer("paper_size", p.paper_size, 0, 5'000'000,
               "particle count of the paper-size check (0: skip it; the paper: 9457)")
      .real("band_width", p.band_width, 0, 1,
            "width of the shear-band window of the localisation measure, x specimen width", true)
      .integer("jobs", p.jobs, 1, 1024,
               "simulations of a calibration trial at a time (threads); the results do not "
               "depend on it")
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

std::vector<const paper_case*> cases_of(const std::string& list) {
  std::vector<const paper_case*> out;
  for (const std::string& k : split(list)) {
    if (k == "none") continue;
    const paper_case* found = nullptr;
    for (const auto& c : paper_table4)
      if (k == io::format_number(static_cast<std::int64_t>(c.ratio))) found = &c;
    if (!found) throw parameter_error("--table4: '" + k + "' is not one of 10|5|2|1|none");
    if (std::find(out.begin(), out.end(), found) == out.end()) out.push_back(found);
  }
  return out;
}

// ---- text -----------------------------------------------------------------------------------

std::string f(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}
std::string pct(double v, double ref, int decimals = 0) {  // signed difference in %
  if (!std::isfinite(v) || !std::isfinite(ref)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%+.*f%%", decimals, 100 * (v - ref) / ref);
  return b;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t k = s.find(from); k != std::string::npos; k = s.find(from, k + to.size()))
    s.replace(k, from.size(), to);
  return s;
}

double now_s() {
  static const auto t0 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
void say(const std::string& s) { std::fprintf(stderr, "[%6.0f s] %s\n", now_s(), s.c_str()); }

// ---- shear localisation (measure/localisation.hpp) ----------------------------------------------

using measure::band_measure;

// ---- one test of each kind ----------------------------------------------------------------------

struct ucs_run {
  std::string control;
  lab::ucs_results res;
  std::vector<measure::curve_point> curve;
  std::vector<std::array<double, 9>> local;
  std::vector<bond::crack> cracks;
  double width = 0, height = 0, wall = 0;
  std::uint64_t steps = 0, rerun_steps = 0;
  std::uint64_t interval = 0;  ///< steps between control revisions (lab::rollback_interval)
  std::string failure;
  band_measure band;
  specimen::packing_stats stats{};
  double r_min = 0, r_max = 0;
  double max_velocity = 0;       ///< radial control: the platen speed limit of this run, m/s
  double impact_ucs = NAN;       ///< the peak of a first run that was an impact (see run_ucs)
  double impact_velocity = NAN;  ///< its platen speed at the peak, m/s
  bool lost = false;             ///< the peak was reached with the platen at its speed limit
  double ucs_controlled = NAN;   ///< then: the highest stress before the platen got there, Pa
  double E() const { return res.elastic ? res.elastic->youngs_modulus : NAN; }
  double nu() const { return res.elastic ? res.elastic->poissons_ratio : NAN; }
  /// E on the curve averaged over four P-wave transits (lab::analyse, paper_ucs's
  /// youngs_modulus_smoothed_GPa).
  double E_smoothed() const {
    return res.elastic_smoothed ? res.elastic_smoothed->youngs_modulus : NAN;
  }
  std::uint64_t peak_step() const { return curve[res.peak].step; }
  bool class_I() const { return res.behaviour == measure::behaviour::class_I; }
  bool class_II() const { return res.behaviour == measure::behaviour::class_II; }
  /// The axial strain fell back, but not along a followed branch (measure::classify).
  bool failed_beyond_control() const {
    return res.behaviour == measure::behaviour::failed_beyond_control;
  }
};

/// Platen speeds above this at the peak make the peak an impact, not a quasi-static failure:
/// 30 times the axial control's 0.1 m/s, 0.5% of the specimen height in 1,000 steps.
constexpr double impact_speed = 3.0;  // m/s

ucs_run run_ucs_once(const lab::paper_parameters& p, const std::string& control, double band_width,
                     double max_velocity) {
  lab::loading_options l;  // the paper_ucs defaults (docs/laboratory.md)
  l.control = control;
  l.max_velocity = max_velocity;
  const lab::ucs_outcome o = lab::run_paper_ucs(p, l, true, [](const auto&, const auto&) {});
  ucs_run u;
  u.control = control;
  u.curve = o.test.rig.curve;
  u.local = o.test.rig.local_axial;
  u.cracks = o.test.sim.st.log.cracks;
  u.res = lab::analyse(u.curve, lab::four_transits(p, o.test.rig.height), o.test.rig.interval_log);
  u.width = o.test.rig.width;
  u.height = o.test.rig.height;
  u.wall = o.wall_seconds;
  u.steps = o.test.sim.st.step;
  u.rerun_steps = o.test.rig.rerun_steps;
  u.interval = o.interval;
  u.failure = o.control_failure;
  u.stats = o.specimen.stats;
  u.r_min = o.specimen.r_min;
  u.r_max = o.specimen.r_max;
  u.max_velocity = max_velocity;
  u.band = measure::crack_band(u.cracks, u.peak_step(), u.width, u.height, band_width * u.width);
  return u;
}

/// One UCS test with the paper_ucs defaults. Under radial control the rollback may drive the
/// platen into the specimen at its speed limit (10 m/s) when the radial strain stops growing
/// just before the peak; a peak reached with the platen faster than `impact_speed` is an
/// impact, and the test is run again with the limit at `impact_speed` (the first peak is kept
/// in `impact_ucs`).
ucs_run run_ucs(const lab::paper_parameters& p, const std::string& control, double band_width) {
  const lab::loading_options defaults;
  ucs_run u = run_ucs_once(p, control, band_width, defaults.max_velocity);
  const double v = u.curve[u.res.peak].platen_velocity;
  if (control == "radial" && v > impact_speed) {
    say("radial control: the peak (" + f(u.res.ucs / 1e6, 1) +
        " MPa) was reached with the "
        "platen at " +
        f(v, 2) + " m/s, an impact: again with a " + f(impact_speed, 0) + " m/s limit");
    ucs_run again = run_ucs_once(p, control, band_width, impact_speed);
    again.impact_ucs = u.res.ucs;
    again.impact_velocity = v;
    again.wall += u.wall;
    u = std::move(again);
  }
  // Still at the limit at the peak: the control was lost, the peak is an impact.
  const auto at_limit = [&](const measure::curve_point& q) {
    return control == "radial" && q.platen_velocity >= 0.99 * u.max_velocity;
  };
  if (at_limit(u.curve[u.res.peak])) {
    u.lost = true;
    double best = 0;
    for (const auto& q : u.curve) {
      if (at_limit(q)) break;
      best = std::max(best, q.axial_stress);
    }
    u.ucs_controlled = best;
  }
  return u;
}

std::string describe_run(const std::string& what, const ucs_run& u) {
  char b[256];
  std::snprintf(b, sizeof b,
                "%s, %s control: UCS %.1f MPa, E %.2f GPa, nu %.3f, %s, band %.2f, %.0f s",
                what.c_str(), u.control.c_str(), u.res.ucs / 1e6, u.E() / 1e9, u.nu(),
                measure::to_string(u.res.behaviour), u.band.fraction, u.wall);
  return b;
}

lab::macro_test_settings settings_of(const lab::paper_parameters& p) {
  lab::macro_test_settings s;
  s.model = p;
  return s;
}

double brazilian(const lab::paper_parameters& p) {
  return lab::run_macro_tests(settings_of(p), lab::micro_of(p), {false, true}).tensile_strength;
}

/// Uniaxial tension (lab/tension.hpp): grips 3 r_max deep, 0.02 m/s (paper_tension's defaults).
double tension(const lab::paper_parameters& p) {
  const lab::specimen_options so = p.make_specimen();
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  auto test = lab::make_tension_test<M>(pk.packing, so.width, so.height, p.make_laws(),
                                        p.make_settings(), 0, 20);
  control::axial_strain c;
  c.velocity = 0.02;
  lab::run_tension(test, c, lab::tension_stop(), [](const auto&, const auto&) {});
  return lab::tensile_strength(test.rig.curve);
}

// ---- results ------------------------------------------------------------------------------------

struct case_result {  // one recalibrated case of Table 4
  const paper_case* paper = nullptr;
  lab::calibration_result cal;
  ucs_run axial, radial;
  double tensile = NAN;              // mean Brazilian strength over the calibration's packings
  std::vector<double> tensile_runs;  // one per packing, seed order
  std::vector<lab::packing_result> packings;  // the best trial's packings (UCS, E)
};

struct results {
  ucs_run t2_axial, t2_radial;  // Table 2's parameters
  double t2_brazilian = NAN, t2_tension = NAN;
  lab::calibration_targets targets;
  lab::calibration_result cal;  // Case 1: calibrated to Table 1
  ucs_run c1_axial, c1_radial;
  double c1_brazilian = NAN, c1_tension = NAN;
  std::vector<std::int64_t> seeds;
  std::vector<lab::macro_properties> seed_runs;
  std::vector<case_result> cases;
  std::int64_t paper_size = 0;
  lab::macro_properties paper_size_c1;  // calibrated parameters at the paper's size
  ucs_run paper_size_t2;                // Table 2's parameters at the paper's size (axial)
  double seconds = 0;
};

// ---- figures ------------------------------------------------------------------------------------

std::string curves_svg(const std::vector<std::pair<std::string, const ucs_run*>>& runs,
                       const std::string& title) {
  std::vector<io::xy_series> s;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::string colour = io::detail::svg::palette[k % io::detail::svg::palette.size()];
    io::xy_series a{runs[k].first, {}, {}, colour, false, false};
    io::xy_series r{"", {}, {}, colour, true, false};
    for (const auto& q : runs[k].second->curve) {
      a.x.push_back(100 * q.axial_strain);
      r.x.push_back(100 * q.radial_strain);
      a.y.push_back(q.axial_stress / 1e6);
      r.y.push_back(q.axial_stress / 1e6);
    }
    s.push_back(std::move(a));
    s.push_back(std::move(r));
  }
  io::xy_plot plot{title, "Strain (%): radial (dashed, < 0) and axial (solid, > 0)",
                   "Axial stress (MPa)"};
  plot.width = 760;
  plot.height = 540;
  return io::xy_svg(s, plot);
}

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
  s.push_back({"tolerance",
               {1, std::max<double>(2, static_cast<double>(r.trials.size()))},
               {1, 1},
               "#888888",
               true,
               false});
  io::xy_plot plot{title, "Trial", "|error| / tolerance"};
  plot.log_y = true;
  return io::xy_svg(s, plot);
}

// ---- the document -------------------------------------------------------------------------------

std::string class_name(const ucs_run& u) {
  return u.lost                      ? "control lost"
         : u.class_II()              ? "Class II"
         : u.failed_beyond_control() ? "failed beyond control"
                                     : "Class I";
}
/// The UCS of a run in MPa; for a run whose control was lost, the highest stress before and the
/// impact peak.
std::string ucs_cell(const ucs_run& u) {
  return u.lost ? f(u.ucs_controlled / 1e6, 2) + " (then an impact: " + f(u.res.ucs / 1e6, 1) + ")"
                : f(u.res.ucs / 1e6, 2);
}

std::string band_text(const band_measure& b) {
  return f(b.fraction, 3) + " at " + f(b.angle_deg, 0) + "° (" + (b.band() ? "a band" : "no band") +
         ") | " + f(b.two_bands, 3);
}

/// Recorded points after the peak with the stress between 95% and 50% of the peak.
std::size_t path_points(const ucs_run& u) {
  const double peak = u.curve[u.res.peak].axial_stress;
  std::size_t n = 0;
  for (std::size_t k = u.res.peak + 1; k < u.curve.size(); ++k)
    n += u.curve[k].axial_stress < 0.95 * peak && u.curve[k].axial_stress > 0.5 * peak;
  return n;
}

/// What the post-peak curve of a radial-control run shows, after its class name.
std::string radial_note(const ucs_run& u) {
  if (u.lost) return "";
  if (u.class_II())
    return ": the platen backs off and the axial strain falls while the stress falls, along a "
           "followed branch";
  if (!u.failed_beyond_control()) return "";
  if (path_points(u) == 0)
    return ": the platen backs off and the axial strain falls back, but the stress falls from the "
           "peak to below half of it between two recorded points, faster than the control, where "
           "the paper's curve falls gradually";
  const measure::classify_options o;
  const auto& fall = u.res.fall;
  return ": the platen backs off and the axial strain falls back, but the fall from 95% to 50% of "
         "the peak is not followed (" +
         std::to_string(fall.points) + " recorded points and " + std::to_string(fall.intervals) +
         " accepted control intervals in it, the stress falling by up to " +
         f(100 * fall.max_drop, 0) + "% of the peak between two points and reloading by up to " +
         f(100 * fall.max_rise, 0) + "%; a followed fall has at least " +
         std::to_string(o.min_points) + " points and " + std::to_string(o.min_intervals) +
         " intervals, falls by at most " + f(100 * o.max_drop, 0) +
         "% between two points and reloads by at most " + f(100 * o.max_rise, 0) +
         "%), where the paper's curve falls gradually";
}

std::string local_row(const std::array<double, 9>& e) {
  std::string s;
  for (int k = 0; k < 9; ++k) s += (k ? (k % 3 == 0 ? " / " : " ") : "") + f(100 * e[k], 2);
  return s;
}

std::string micro_row(const lab::micro_parameters& m) {
  return f(m.youngs_modulus / 1e9, 1) + " | " + f(m.poissons_ratio, 3) + " | " +
         f(m.tensile_strength / 1e6, 1) + " | " + f(m.shear_strength / 1e6, 1) + " | " +
         f(m.strength_ratio(), 2);
}

std::string document(const parameters& p, const results& r, const std::string& command) {
  const lab_values L;
  const paper_table3 T3;
  const ucs_run& a = r.c1_axial;
  const ucs_run& b = r.c1_radial;
  std::ostringstream d;
  d << "# Reproducing Shimizu et al. (2010) with rockdem\n\n"
    << "This page is written by `examples/reproduce.cpp` (`bash scripts/reproduce.sh`); do not "
       "edit it by hand. Every number below comes from the run that wrote it, in "
    << f(r.seconds / 60, 0) << " minutes on this machine; the raw curves, crack lists and a "
    << "`summary.json` are in `" << p.out << "/`. It was made with\n\n```bash\n"
    << command << "\n```\n\n";

  d << "## Set-up\n\n"
    << "- Specimen: the paper's 51 x 143 mm rectangle with **" << a.stats.particles
    << " disks** (radii " << f(1e3 * a.r_min, 2) << "-" << f(1e3 * a.r_max, 2)
    << " mm, r_max / r_min = 2, packing seed " << p.model.seed << "; porosity "
    << f(a.stats.porosity, 3) << ", mean coordination " << f(a.stats.mean_coordination, 2) << ", "
    << a.stats.bonds << " bonds). "
    << (a.stats.particles >= 9000 && a.stats.particles <= 10000
            ? "This is the paper's size (section 4.1: 9,457 disks of 0.3-0.6 mm). "
            : "**A quick run, smaller than the paper's specimen** (9,457 disks of 0.3-0.6 mm, "
              "section 4.1), which `bash scripts/reproduce.sh` without `--quick` runs. ")
    << "The Brazilian disk is 96 mm across with the same particle count (section 4.2).\n"
    << "- Loading: axial control moves the top platen at 0.1 m/s; radial control is the paper's "
       "rollback method (Fig 6) at a radial strain rate of 0.1 /s, the rate revised every "
    << b.interval
    << " steps with a 5% tolerance; the Brazilian platen moves at 0.05 m/s, the tension grips at "
       "0.02 m/s (docs/laboratory.md, docs/laboratory-tension-brazilian.md). E and nu are the "
       "secants of section 3.1 (radial strain -0.01% to 50% of the peak).\n"
    << "- Calibration (section 3.3, Fig 7): `lab::calibrate` adjusts E_p, nu_p, sigma_c and "
       "tau_c by a damped quasi-Newton iteration (see docs/calibration.md) until UCS, E (2%), nu "
       "(0.01) and the Brazilian strength (3%) of axial-control tests meet Table 1"
    << (p.calibration_seeds > 1 ? ", each the mean over " + std::to_string(p.calibration_seeds) +
                                      " packings (seeds " + std::to_string(p.model.seed) + "-" +
                                      std::to_string(p.model.seed + p.calibration_seeds - 1) + ")"
                                : std::string(" on one packing"))
    << ".\n\n";

  // --- calibration
  const auto& cal = r.cal;
  d << "## Calibration to Table 1\n\n"
    << "Starting from Table 2 (Case 1: E_p 146 GPa, nu_p 0.2, sigma_c 60 MPa, tau_c 245 MPa), "
    << (cal.converged
            ? "every target was met after **" + std::to_string(cal.trials.size()) +
                  " trials** (each an axial UCS test and a Brazilian test" +
                  (p.calibration_seeds > 1
                       ? " on each of the " + std::to_string(p.calibration_seeds) + " packings, " +
                             std::to_string(2 * p.calibration_seeds * cal.trials.size()) +
                             " simulations in all"
                       : std::string()) +
                  ").\n\n"
            : "the calibration did **not** meet every target:\n\n- " +
                  replace_all(cal.message, "\n", "\n- ") + "\n\n")
    << "| trial | E_p (GPa) | nu_p | sigma_c (MPa) | tau_c (MPa) | tau_c/sigma_c | UCS (MPa) "
       "| E (GPa) | nu | sigma_t (MPa) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < cal.trials.size(); ++k) {
    const auto& t = cal.trials[k];
    d << "| " << k + 1 << (k == cal.best ? " (best)" : "") << " | " << micro_row(t.parameters)
      << " | " << f(t.results.ucs / 1e6, 1) << " | " << f(t.results.youngs_modulus / 1e9, 2)
      << " | " << f(t.results.poissons_ratio, 3) << " | " << f(t.results.tensile_strength / 1e6, 2)
      << " |\n";
  }
  d << "| target (Table 1) | | | | | | " << f(L.ucs, 1) << " | " << f(L.E, 2) << " | " << f(L.nu, 3)
    << " | " << f(L.tensile, 2) << " |\n\n"
    << "![calibration](img/repro-calibration.svg)\n\n"
    << "| parameters | E_p (GPa) | nu_p | sigma_c (MPa) | tau_c (MPa) | tau_c/sigma_c |\n"
    << "|---|---|---|---|---|---|\n"
    << "| paper, Table 2 (Case 1) | 146.0 | 0.200 | 60.0 | 245.0 | 4.08 |\n"
    << "| rockdem, calibrated (Case 1 here) | " << micro_row(cal.parameters) << " |\n\n";

  // --- Table 3
  d << "## Table 3: calibration results\n\n"
    << "| | Table 1 (lab, radial) | paper axial | paper radial | rockdem, Table 2 parameters, "
       "axial | radial | rockdem, calibrated, axial | radial |\n"
    << "|---|---|---|---|---|---|---|---|\n"
    << "| UCS (MPa) | " << f(L.ucs, 2) << " | " << f(T3.ucs_axial, 2) << " | "
    << f(T3.ucs_radial, 2) << " | " << f(r.t2_axial.res.ucs / 1e6, 2) << " | "
    << ucs_cell(r.t2_radial) << " | " << f(a.res.ucs / 1e6, 2) << " | " << ucs_cell(b) << " |\n"
    << "| E (GPa) | " << f(L.E, 2) << " | " << f(T3.E_axial, 2) << " | " << f(T3.E_radial, 2)
    << " | " << f(r.t2_axial.E() / 1e9, 2) << " | " << f(r.t2_radial.E() / 1e9, 2) << " | "
    << f(a.E() / 1e9, 2) << " | " << f(b.E() / 1e9, 2) << " |\n"
    << "| E on the curve averaged over four P-wave transits (GPa) | | | | "
    << f(r.t2_axial.E_smoothed() / 1e9, 2) << " | " << f(r.t2_radial.E_smoothed() / 1e9, 2) << " | "
    << f(a.E_smoothed() / 1e9, 2) << " | " << f(b.E_smoothed() / 1e9, 2) << " |\n"
    << "| nu | " << f(L.nu, 3) << " | " << f(T3.nu_axial, 3) << " | " << f(T3.nu_radial, 3) << " | "
    << f(r.t2_axial.nu(), 3) << " | " << f(r.t2_radial.nu(), 3) << " | " << f(a.nu(), 3) << " | "
    << f(b.nu(), 3) << " |\n"
    << "| class | | Class I | Class II | " << class_name(r.t2_axial) << " | "
    << class_name(r.t2_radial) << " | " << class_name(a) << " | " << class_name(b) << " |\n"
    << "| Brazilian tensile strength (MPa) | " << f(L.tensile, 2) << " | " << f(T3.brazilian, 2)
    << " | | " << f(r.t2_brazilian / 1e6, 2) << " | | " << f(r.c1_brazilian / 1e6, 2) << " | |\n"
    << "| uniaxial tension strength (MPa) | - | " << f(T3.tension, 2) << " | | "
    << f(r.t2_tension / 1e6, 2) << " | | " << f(r.c1_tension / 1e6, 2) << " | |\n\n"
    << "(The tension tests have no loading control of the UCS kind: their values stand in the "
       "axial columns.)\n\n";
  d << "The calibrated model under radial control: UCS " << pct(b.res.ucs, a.res.ucs, 1)
    << " and E " << pct(b.E(), a.E(), 1) << " (on the averaged curves "
    << pct(b.E_smoothed(), a.E_smoothed(), 1) << ")"
    << " against axial control (paper: " << pct(T3.ucs_radial, T3.ucs_axial, 1) << " and "
    << pct(T3.E_radial, T3.E_axial, 1)
    << "); uniaxial tension / Brazilian = " << f(r.c1_tension / r.c1_brazilian, 2)
    << " (paper: " << f(T3.tension / T3.brazilian, 2) << ").\n\n";

  // --- seeds
  if (!r.seed_runs.empty()) {
    const lab::macro_statistics st = lab::statistics(r.seed_runs);
    d << "## The calibrated model over " << r.seed_runs.size() << " packing seeds\n\n"
      << "The calibrated parameters on the packings of seeds " << r.seeds.front() << "-"
      << r.seeds.back() << " (axial control, Brazilian test); "
      << (p.calibration_seeds > 1
              ? "the calibration fitted the mean of the first " +
                    std::to_string(std::min(p.calibration_seeds, p.seeds)) + ".\n\n"
              : std::string("the first is the calibration's own.\n\n"))
      << "| seed | UCS (MPa) | E (GPa) | nu | sigma_t (MPa) |\n|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < r.seed_runs.size(); ++k) {
      const auto& m = r.seed_runs[k];
      d << "| " << r.seeds[k] << " | " << f(m.ucs / 1e6, 1) << " | " << f(m.youngs_modulus / 1e9, 2)
        << " | " << f(m.poissons_ratio, 3) << " | " << f(m.tensile_strength / 1e6, 2) << " |\n";
    }
    d << "| mean | " << f(st.mean.ucs / 1e6, 1) << " | " << f(st.mean.youngs_modulus / 1e9, 2)
      << " | " << f(st.mean.poissons_ratio, 3) << " | " << f(st.mean.tensile_strength / 1e6, 2)
      << " |\n| standard deviation | " << f(st.deviation.ucs / 1e6, 1) << " ("
      << f(100 * st.deviation.ucs / st.mean.ucs, 1) << "%) | "
      << f(st.deviation.youngs_modulus / 1e9, 2) << " ("
      << f(100 * st.deviation.youngs_modulus / st.mean.youngs_modulus, 1) << "%) | "
      << f(st.deviation.poissons_ratio, 3) << " | " << f(st.deviation.tensile_strength / 1e6, 2)
      << " (" << f(100 * st.deviation.tensile_strength / st.mean.tensile_strength, 1)
      << "%) |\n| target (Table 1) | " << f(L.ucs, 1) << " | " << f(L.E, 2) << " | " << f(L.nu, 3)
      << " | " << f(L.tensile, 2) << " |\n\n";
    if (p.calibration_seeds == 1)
      d << "A calibration meets its targets on one packing; on another the same parameters "
           "differ from them by about the spread above: where the spread is as large as the "
           "tolerances (2-3%), `--calibration_seeds` fits the mean of several packings "
           "instead.\n\n";
  }

  // --- paper size
  if (r.paper_size > 0) {
    const auto& m = r.paper_size_c1;
    const auto& t2 = r.paper_size_t2;
    d << "## At the paper's size\n\n"
      << "The same parameters on a " << t2.stats.particles << "-disk specimen (radii "
      << f(1e3 * t2.r_min, 2) << "-" << f(1e3 * t2.r_max, 2) << " mm, coordination "
      << f(t2.stats.mean_coordination, 2) << ", porosity " << f(t2.stats.porosity, 3)
      << "), axial control:\n\n"
      << "| parameters | disks | UCS (MPa) | E (GPa) | nu | sigma_t (MPa) "
         "|\n|---|---|---|---|---|---|\n"
      << "| Table 2 | " << a.stats.particles << " | " << f(r.t2_axial.res.ucs / 1e6, 1) << " | "
      << f(r.t2_axial.E() / 1e9, 2) << " | " << f(r.t2_axial.nu(), 3) << " | "
      << f(r.t2_brazilian / 1e6, 2) << " |\n"
      << "| Table 2 | " << t2.stats.particles << " | " << f(t2.res.ucs / 1e6, 1) << " | "
      << f(t2.E() / 1e9, 2) << " | " << f(t2.nu(), 3) << " | |\n"
      << "| calibrated | " << a.stats.particles << " | " << f(a.res.ucs / 1e6, 1) << " | "
      << f(a.E() / 1e9, 2) << " | " << f(a.nu(), 3) << " | " << f(r.c1_brazilian / 1e6, 2) << " |\n"
      << "| calibrated | " << t2.stats.particles << " | " << f(m.ucs / 1e6, 1) << " | "
      << f(m.youngs_modulus / 1e9, 2) << " | " << f(m.poissons_ratio, 3) << " | "
      << f(m.tensile_strength / 1e6, 2) << " |\n"
      << "| paper (Table 3, axial) | 9457 | " << f(T3.ucs_axial, 1) << " | " << f(T3.E_axial, 2)
      << " | " << f(T3.nu_axial, 3) << " | " << f(T3.brazilian, 2) << " |\n\n";
  }

  // --- Table 4
  if (!r.cases.empty()) {
    d << "## Table 4: four strength ratios, each recalibrated to the laboratory UCS and E\n\n"
      << "As in section 5.2: tau_c / sigma_c and nu_p are held (nu_p at the calibrated Case 1 "
         "value, as the paper keeps its 0.2), E_p and the strengths (together) are calibrated "
         "to UCS "
      << f(L.ucs, 1) << " MPa and E " << f(L.E, 1) << " GPa under axial control, on the same "
      << (p.calibration_seeds > 1 ? std::to_string(p.calibration_seeds) + " packings" : "packing")
      << " as Case 1; then the Brazilian test "
      << (p.calibration_seeds > 1 ? "on each packing gives the tensile strength (their mean) "
                                  : "gives the tensile strength ")
      << "and both controls run to the end on packing seed " << p.model.seed << ".\n\n"
      << "| case | tau_c/sigma_c | paper: sigma_c / tau_c (MPa), E_p (GPa) | rockdem: sigma_c / "
         "tau_c (MPa), E_p (GPa) | trials | UCS (MPa), paper / rockdem | E (GPa), paper / "
         "rockdem | tensile strength (MPa), paper / rockdem | class, axial / radial | "
         "localisation, axial / radial |\n|---|---|---|---|---|---|---|---|---|---|\n";
    d << "| 1 | " << f(cal.parameters.strength_ratio(), 2) << " | 60 / 245, 146 | "
      << f(cal.parameters.tensile_strength / 1e6, 1) << " / "
      << f(cal.parameters.shear_strength / 1e6, 1) << ", "
      << f(cal.parameters.youngs_modulus / 1e9, 1) << " | " << cal.trials.size() << " | "
      << f(T3.ucs_axial, 1) << " / " << f(a.res.ucs / 1e6, 1) << " | " << f(T3.E_axial, 2) << " / "
      << f(a.E() / 1e9, 2) << " | " << f(T3.brazilian, 2) << " / "
      << f((std::isfinite(cal.achieved.tensile_strength) ? cal.achieved.tensile_strength
                                                         : r.c1_brazilian) /
               1e6,
           2)
      << " | " << class_name(a) << " / " << class_name(b) << " | " << f(a.band.fraction, 2) << " / "
      << f(b.band.fraction, 2) << " |\n";
    for (const auto& c : r.cases) {
      const auto& pc = *c.paper;
      const auto& m = c.cal.parameters;
      d << "| " << pc.number << " | " << f(pc.ratio, 0) << " | " << f(pc.tensile_MPa, 2) << " / "
        << f(pc.shear_MPa, 1) << ", " << f(pc.youngs_GPa, 0) << " | "
        << f(m.tensile_strength / 1e6, 1) << " / " << f(m.shear_strength / 1e6, 1) << ", "
        << f(m.youngs_modulus / 1e9, 1) << " | " << c.cal.trials.size()
        << (c.cal.converged ? "" : " (not met)") << " | " << f(pc.ucs, 1) << " / "
        << f(c.axial.res.ucs / 1e6, 1) << " | " << f(pc.E, 2) << " / " << f(c.axial.E() / 1e9, 2)
        << " | " << f(pc.tensile, 2) << " / " << f(c.tensile / 1e6, 2) << " | "
        << class_name(c.axial) << " / " << class_name(c.radial) << " | "
        << f(c.axial.band.fraction, 2) << " / " << f(c.radial.band.fraction, 2) << " |\n";
    }
    d << "\n";
    for (const auto& c : r.cases)
      if (!c.cal.converged)
        d << "- Case " << c.paper->number << ": " << replace_all(c.cal.message, "\n", "; ") << "\n";
    d << "The paper: the tensile strength rises 5-fold from ratio 10 to ratio 1 (8.59 to 43.5 "
         "MPa) at the same UCS and E; every case is Class I under axial and Class II under "
         "radial control.";
    if (r.cases.size() >= 2) {
      const auto& lo = r.cases.front();
      const auto& hi = r.cases.back();
      d << " rockdem: from ratio " << f(lo.paper->ratio, 0) << " to ratio " << f(hi.paper->ratio, 0)
        << " the tensile strength goes from " << f(lo.tensile / 1e6, 2) << " to "
        << f(hi.tensile / 1e6, 2) << " MPa (x" << f(hi.tensile / lo.tensile, 1) << ").";
    }
    std::size_t axial_I = a.class_I() ? 1 : 0, radial_II = b.class_II() && !b.lost ? 1 : 0;
    for (const auto& c : r.cases) {
      axial_I += c.axial.class_I();
      radial_II += c.radial.class_II() && !c.radial.lost;
    }
    d << " Of the " << r.cases.size() + 1 << " cases here, " << axial_I
      << " are Class I under axial control and " << radial_II
      << " Class II under radial control.\n\n";
  }

  // --- figures
  d << "## Fig 9 and 11: the stress-strain curves\n\n"
    << "Case 1 (calibrated) under axial control (" << class_name(a)
    << (a.class_I() ? ": the axial strain keeps growing after the peak" : "") << ") and under "
    << "radial control (" << class_name(b) << radial_note(b) << "):\n\n"
    << "![Fig 9a](img/repro-fig9-axial.svg) ![Fig 9b](img/repro-fig9-radial.svg)\n\n";
  if (!r.cases.empty())
    d << "Cases 1-5 (Fig 11), axial and radial control:\n\n"
      << "![Fig 11a](img/repro-fig11-axial.svg) ![Fig 11b](img/repro-fig11-radial.svg)\n\n";
  d << "Each run is stopped once the stress has fallen below half its peak. A post-peak path "
       "that the control follows has recorded points (every 200 steps) between 95% and 50% of "
       "the peak; a failure faster than the control jumps over them.\n\n"
    << "| run | peak axial strain (%) | axial strain at the end (%) | stress at the end (MPa) | "
       "largest post-peak drop between recorded points (% of the peak, in steps) | post-peak "
       "points between 95% and 50% of the peak | class |\n"
       "|---|---|---|---|---|---|---|\n";
  const auto curve_row = [&](const std::string& name, const ucs_run& u) {
    const auto& pk = u.curve[u.res.peak];
    const auto& end = u.curve.back();
    double drop = 0;
    std::uint64_t over = 0;
    for (std::size_t k = u.res.peak + 1; k < u.curve.size(); ++k) {
      const double dk = u.curve[k - 1].axial_stress - u.curve[k].axial_stress;
      if (dk > drop) drop = dk, over = u.curve[k].step - u.curve[k - 1].step;
    }
    d << "| " << name << " | " << f(100 * pk.axial_strain, 3) << " | "
      << f(100 * end.axial_strain, 3) << " | " << f(end.axial_stress / 1e6, 1) << " | "
      << f(100 * drop / pk.axial_stress, 0) << "% in " << over << " | " << path_points(u) << " | "
      << class_name(u) << " |\n";
  };
  curve_row("Case 1, axial", a);
  curve_row("Case 1, radial", b);
  for (const auto& c : r.cases) {
    curve_row("Case " + std::to_string(c.paper->number) + ", axial", c.axial);
    curve_row("Case " + std::to_string(c.paper->number) + ", radial", c.radial);
  }
  d << "\n";
  // Radial runs whose first peak was an impact (run_ucs).
  std::vector<std::pair<std::string, const ucs_run*>> radial_runs = {{"Table 2", &r.t2_radial},
                                                                     {"Case 1", &b}};
  for (const auto& c : r.cases)
    radial_runs.emplace_back("Case " + std::to_string(c.paper->number), &c.radial);
  std::size_t impacts = 0;
  for (const auto& [name, u] : radial_runs)
    if (std::isfinite(u->impact_ucs)) {
      d << (impacts++ ? "" : "Impacts under radial control:\n\n") << "- " << name
        << ": with the paper_ucs platen speed limit of 10 m/s the rollback, finding the radial "
           "strain no longer growing just before the peak, drove the platen into the specimen "
           "at "
        << f(u->impact_velocity, 1) << " m/s and the stress peaked at " << f(u->impact_ucs / 1e6, 1)
        << " MPa, a dynamic impact; the run above is the same test "
        << "with the limit at " << f(impact_speed, 0) << " m/s (peak " << f(u->res.ucs / 1e6, 1)
        << " MPa"
        << (u->lost ? ", again reached with the platen at the limit: the control was lost; "
                      "the highest stress before was " +
                          f(u->ucs_controlled / 1e6, 1) + " MPa"
                    : ", " + class_name(*u))
        << ").\n";
    }
  if (impacts) d << "\n";

  d << "## Fig 10 and 12: cracks before and after the peak, and shear localisation\n\n"
    << "Tensile cracks filled, shear cracks open, circle area proportional to the eq 15 energy. "
       "Localisation: the share of the post-peak crack energy that lies in the best straight "
       "band of width "
    << f(p.band_width, 2) << " W (" << f(1e3 * p.band_width * a.width, 1)
    << " mm), over all inclinations and offsets; cracks spread evenly would put at most "
    << f(a.band.uniform_fraction, 2)
    << " of it there (the largest share of the area such a band covers; two bands: about twice "
       "that). A share of 0.5 or more in one band is counted as a shear band. The share in the "
       "best two bands (the best band among the cracks outside the first added) tells two "
       "fractures, or a conjugate pair, from a diffuse spread.\n\n"
    << "![Fig 10a](img/repro-fig10-axial.svg) ![Fig 10b](img/repro-fig10-radial.svg)\n\n"
    << "| run | post-peak cracks | post-peak crack energy (J/m) | share in the best band (its "
       "inclination) | share in the best two bands |\n"
    << "|---|---|---|---|---|\n";
  const auto band_row = [&](const std::string& name, const ucs_run& u) {
    d << "| " << name << " | " << u.band.cracks << " | " << f(u.band.energy, 1) << " | "
      << band_text(u.band) << " |\n";
  };
  band_row("Case 1, axial", a);
  band_row("Case 1, radial", b);
  for (const auto& c : r.cases) {
    band_row("Case " + std::to_string(c.paper->number) + ", axial", c.axial);
    band_row("Case " + std::to_string(c.paper->number) + ", radial", c.radial);
  }
  d << "\n";
  if (!r.cases.empty()) {
    d << "Fig 12: Cases 2-5 under axial control.\n\n";
    for (const auto& c : r.cases)
      d << "![Fig 12, case " << c.paper->number << "](img/repro-fig12-case" << c.paper->number
        << ".svg) ";
    d << "\n\n";
  }

  d << "## Fig 14: local axial strain in the 3 x 3 regions\n\n"
    << "Regions numbered row by row from the top left (Fig 13), local axial strain in %:\n\n"
    << "| control | at the peak | at the end (stress) |\n|---|---|---|\n"
    << "| axial (" << class_name(a) << ") | " << local_row(a.local[a.res.peak]) << " | "
    << local_row(a.local.back()) << " (" << f(a.curve.back().axial_stress / 1e6, 1) << " MPa) |\n"
    << "| radial (" << class_name(b) << ") | " << local_row(b.local[b.res.peak]) << " | "
    << local_row(b.local.back()) << " (" << f(b.curve.back().axial_stress / 1e6, 1)
    << " MPa) |\n\n";
  const auto loading_regions = [](const ucs_run& u) {
    std::string s;
    for (int k = 0; k < 9; ++k)
      if (u.local.back()[k] > u.local[u.res.peak][k] + 5e-4)
        s += (s.empty() ? "" : ", ") + std::to_string(k + 1);
    return s.empty() ? std::string("none") : s;
  };
  d << "Regions whose local axial strain grew by more than 0.05% after the peak: axial control "
    << loading_regions(a) << "; radial control " << loading_regions(b)
    << " (the paper: region 5, crossed by the shear band, under axial control; none under "
       "radial control).\n\n"
    << "![Fig 14a](img/repro-fig14-axial.svg) ![Fig 14b](img/repro-fig14-radial.svg)\n\n";

  // --- differences
  // One row per quantity where rockdem and the paper differ: both numbers, the difference, what
  // explains it and how that explanation was tested ("untested" where it was not).
  d << "## Where rockdem differs from the paper, and why\n\n"
    << "| quantity | paper | rockdem | difference | explanation | how the explanation was tested "
       "|\n|---|---|---|---|---|---|\n";
  const auto diff_row = [&](const std::string& q, const std::string& paper, const std::string& ours,
                            const std::string& diff, const std::string& why,
                            const std::string& test) {
    d << "| " << q << " | " << paper << " | " << ours << " | " << diff << " | " << why << " | "
      << test << " |\n";
  };
  const std::string packing_why =
      "the micro parameters are properties of a packing: how many bonds each disk has and how "
      "they are arranged set E / E_p (" +
      f(r.t2_axial.E() / 146e9, 3) + " here, " + f(T3.E_axial / 146, 3) +
      " in the paper); rockdem's constructive packing has mean coordination " +
      f(a.stats.mean_coordination, 2) + " and porosity " + f(a.stats.porosity, 3) +
      ", the paper reports neither for its own (section 4.1)";
  diff_row("E with Table 2's parameters (GPa)", f(T3.E_axial, 2), f(r.t2_axial.E() / 1e9, 2),
           pct(r.t2_axial.E(), T3.E_axial * 1e9), packing_why,
           "[packing-study.md](packing-study.md): a quarter of the bonds removed at random "
           "(coordination 3.5) gives the paper's E and UCS within 3%");
  diff_row("UCS with Table 2's parameters (MPa)", f(T3.ucs_axial, 1),
           f(r.t2_axial.res.ucs / 1e6, 1), pct(r.t2_axial.res.ucs, T3.ucs_axial * 1e6),
           "as E: the packing", "as E");
  diff_row("nu with Table 2's parameters", f(T3.nu_axial, 3), f(r.t2_axial.nu(), 3),
           (r.t2_axial.nu() >= T3.nu_axial ? "+" : "") + f(r.t2_axial.nu() - T3.nu_axial, 3),
           "the arrangement of the bonds, not their number",
           "the number: the packing with coordination 3.5 gives nu 0.395 "
           "([packing-study.md](packing-study.md)); the arrangement: at that coordination, "
           "removing the quarter of the bonds nearest the vertical, the diagonal or the "
           "horizontal instead of a random quarter gives nu 0.270, 0.222 or 0.624 (random "
           "0.395) and E / E_p 0.353, 0.490 or 0.590 (0.450; 2,000 disks, seeds 1-3, "
           "`coordination_study`); none gives Table 3's E, nu and UCS together");
  diff_row("Brazilian strength with Table 2's parameters (MPa)", f(T3.brazilian, 2),
           f(r.t2_brazilian / 1e6, 2), pct(r.t2_brazilian, T3.brazilian * 1e6), "as E: the packing",
           "a quarter of the bonds removed at random (`paper_brazilian --removed_bonds 0.25`, "
           "coordination 3.56) gives 16.10 MPa at the paper's size (seed 1), +3.8% "
           "([packing-study.md](packing-study.md))");
  if (r.paper_size > 0)
    diff_row("E with Table 2's parameters at " + std::to_string(r.paper_size_t2.stats.particles) +
                 " disks (GPa)",
             f(T3.E_axial, 2), f(r.paper_size_t2.E() / 1e9, 2),
             pct(r.paper_size_t2.E(), T3.E_axial * 1e9),
             std::string(std::abs(r.paper_size_t2.E() / r.t2_axial.E() - 1) > 0.1
                             ? "partly the coarseness"
                             : "not the coarseness") +
                 ": E at " + std::to_string(a.stats.particles) + " disks is " +
                 f(r.t2_axial.E() / 1e9, 2) + " GPa",
             "both sizes measured here");
  diff_row("calibrated nu_p", "0.2 (Table 2)", f(cal.parameters.poissons_ratio, 3),
           f(cal.parameters.poissons_ratio - 0.2, 3),
           "with this packing no nu_p >= 0 gives the laboratory's nu: only stiffer shear springs "
           "(ks / kn = 1 / (1 + 2.4 (1 + nu_p)), eq 10) bring nu down, and the tensile cracks "
           "before 50% of the peak raise the secant nu of section 3.1",
           "[calibration.md](calibration.md): with bonds that cannot break the paper-size "
           "packing gives nu 0.295 at nu_p = 0, 0.322 at 0.2");
  diff_row("calibrated tau_c / sigma_c", "4.08 (Table 2)", f(cal.parameters.strength_ratio(), 2),
           pct(cal.parameters.strength_ratio(), 245.0 / 60.0),
           "the Brazilian target needs a lower sigma_c against the tau_c that sets the UCS on "
           "this packing",
           cal.converged ? "the calibration meets all four targets with it (Table 3 above)"
                         : "the calibration did not meet its targets (above)");
  diff_row("UCS under radial control, against axial", pct(T3.ucs_radial, T3.ucs_axial, 1),
           pct(b.res.ucs, a.res.ucs, 1), "-",
           "one specimen's scatter, not the control: on one packing the UCS moves by up to "
           "4.5% with any change to its run, and over 5 packings the two controls agree within "
           "about 2%",
           "[accuracy-cost.md](accuracy-cost.md#radial-against-axial-control-the-calibrated-"
           "models-ucs), `scripts/control_ucs_study.sh` (the calibrated parameters, the paper's "
           "size, seeds 1-5): radial against axial control -0.2% on the mean at 0.1 /s against "
           "0.1 m/s (seed sd 1.9%), -0.9% at half the rates (1.4%); on seed 1 E_p 0.1 GPa "
           "either side moves the axial UCS by +2.8%, and the rollback's interval (2500, "
           "10,000, 20,000 steps) and rate (0.1-0.025 /s) give 191.3-199.9 MPa without a trend "
           "the other seeds confirm");
  {
    std::size_t followed = b.class_II() && !b.lost ? 1 : 0;
    for (const auto& c : r.cases) followed += c.radial.class_II() && !c.radial.lost;
    diff_row("radial control: cases along a followed Class II branch", "all 5 (Fig 9b, 11b)",
             std::to_string(followed) + " of " + std::to_string(1 + r.cases.size()), "-",
             "after the peak the specimen fails in bursts: on 2,001 disks the first takes the "
             "stress below half the peak within one or two of the rollback's intervals; at the "
             "paper's size the radial strain stays within its tolerance, but each burst drops "
             "the stress by 18-77% of the peak and the specimen reloads between them",
             "[accuracy-cost.md](accuracy-cost.md#following-the-post-peak-fall), `fall_study` "
             "on 2,001 and 9,457 disks: the damping, the loading rate, the interval, the "
             "tolerance and the speed limits; the platen held still or backing off; the "
             "paper's rollback on its gauge, on 9 rows of edge gauges, on Okubo's variable and "
             "on the AE energy, judged at every check, or with a ramped platen speed; the AE "
             "servo; scattered, softening and delayed bonds: no run follows the fall. Held still "
             "past its peak the paper-size specimen of seed 1 stands, but once bonds break in the "
             "fall they release 0.6-1.4 MJ/m/s whatever the control asks; where a feedback holds "
             "its tolerance through a smooth fall, the fall lasts 10-11 transits of the height, "
             "2-3 of the rollback's intervals; the controls that slow it do so by unloading the "
             "specimen");
  }
  if (r.cases.size() >= 2) {
    const auto& lo = r.cases.front();
    const auto& hi = r.cases.back();
    const double paper_rise = hi.paper->tensile / lo.paper->tensile;
    const double rise = hi.tensile / lo.tensile;
    // The Brazilian strength over the case's own sigma_c, in the paper and here.
    const auto per_sigma = [](const case_result& c) {
      return c.tensile / c.cal.parameters.tensile_strength;
    };
    diff_row("Table 4: tensile strength, ratio " + f(hi.paper->ratio, 0) + " against ratio " +
                 f(lo.paper->ratio, 0),
             "x" + f(paper_rise, 1), "x" + f(rise, 1), pct(rise, paper_rise),
             "the paper's Brazilian strength is " +
                 f(lo.paper->tensile / lo.paper->tensile_MPa, 3) + " sigma_c at ratio " +
                 f(lo.paper->ratio, 0) + " and " + f(hi.paper->tensile / hi.paper->tensile_MPa, 3) +
                 " at ratio " + f(hi.paper->ratio, 0) + "; rockdem's is " + f(per_sigma(lo), 2) +
                 " and " + f(per_sigma(hi), 2) +
                 ": at low ratios its bonds break in shear before the peak, crushed under the "
                 "flat platens, so the strength stops following sigma_c",
             "[laboratory-tension-brazilian.md](laboratory-tension-brazilian.md#what-limits-the-"
             "brazilian-strength), `paper_brazilian` at the paper's size on each case's "
             "parameters (seed 1): 12-17 shear cracks before the peak at ratios 10 and 5, 63-102 "
             "at 2 and 1; ratio 1 with tau_c x4 breaks in tension (10 shear cracks) and gives "
             "0.52 sigma_c; with Table 4's own ratio-1 parameters (nu_p 0.2) 112 of 179 break in "
             "shear (0.21 sigma_c): the calibrated nu_p < 0 is not the cause; 101 of those 112 are "
             "in compression and 104 within 0.1 D of a platen; with the bending stress in the "
             "tensile criterion (`--bond_tension fibre`) ratios 10-2 give 0.21-0.25 sigma_c and "
             "ratio 1 0.14; with a Coulomb shear strength (`--bond_shear_friction 0.5`) ratio 1 "
             "gives 0.28-0.29 sigma_c (seeds 1, 2) against 0.42-0.43 at ratio 10; with both, "
             "ratios 10-2 give 0.21-0.25 sigma_c and ratio 1 0.17-0.21, with 6-9 shear "
             "cracks before the peak; with both at mu 1, over seeds 1-5, 0.237-0.251 sigma_c at "
             "every ratio and x5.13 from ratio 10 to 1 (the paper's x5.06), 6-12% below the "
             "paper's strengths, but the same laws give a UCS of 56-70 MPa at ratio 10 and "
             "287-304 MPa at ratio 1 (`fall_study --mode axial`, 2,000 disks) where the paper's "
             "cases all have 195 MPa; between the ISRM's curved jaws (`--jaw_radius_ratio "
             "1.5`, Table 4's own parameters, seeds 1-5) ratio 1 rises by 17% to 0.258 sigma_c, "
             "3.7% below the paper's, with as many shear cracks under the jaws, while ratios 10 "
             "and 5 stay at 0.44 sigma_c: x2.99 from ratio 10 to 1 (flat platens x2.64)");
  }
  diff_row("radial control: post-peak crack energy in the best band", "no band",
           f(b.band.fraction, 2) + " (even spread: " + f(b.band.uniform_fraction, 2) + ")", "-",
           "the post-peak branch is not followed (the row above), so the cracks release their "
           "energy as under axial control (" +
               f(a.band.fraction, 2) + " in the best band)",
           "[accuracy-cost.md](accuracy-cost.md#radial-against-axial-control-shear-localisation-"
           "after-the-peak), `scripts/band_study.sh` (the calibrated parameters, the paper's "
           "size, seeds 1-5, "
           "`post_peak_band` of `paper_ucs`): 0.58 (sd 0.04) in the best band under axial "
           "control, 0.60 (0.07) under radial, +0.02 (0.09) packing by packing, every radial "
           "run failed beyond control; whether a followed branch would spread the cracks is "
           "untested, since no control follows one");
  if (!r.seed_runs.empty()) {
    const lab::macro_statistics st = lab::statistics(r.seed_runs);
    diff_row(
        "seed spread of the calibrated model (one standard deviation): UCS, E, nu, "
        "Brazilian strength",
        "not reported (one packing)",
        f(100 * st.deviation.ucs / st.mean.ucs, 1) + "%, " +
            f(100 * st.deviation.youngs_modulus / st.mean.youngs_modulus, 1) + "%, " +
            f(st.deviation.poissons_ratio, 3) + ", " +
            f(100 * st.deviation.tensile_strength / st.mean.tensile_strength, 1) + "%",
        "-", "differences from the paper smaller than these are not meaningful at this size",
        "measured over " + std::to_string(r.seed_runs.size()) + " packings");
  }
  d << "\n";

  const bool follows =
      std::abs(b.res.ucs / a.res.ucs - 1) < 0.05 && std::abs(b.E() / a.E() - 1) < 0.03;
  d << "**Radial control.** rockdem's rollback revises the platen rate every " << b.interval
    << " steps (the paper: 20,000 of its own, smaller, steps); under it the calibrated model's "
    << (follows ? "pre-peak curve follows the axial one" : "peak differs from the axial one")
    << " (UCS " << pct(b.res.ucs, a.res.ucs, 1) << ", E " << pct(b.E(), a.E(), 1) << "; paper "
    << pct(T3.ucs_radial, T3.ucs_axial, 1) << ", " << pct(T3.E_radial, T3.E_axial, 1) << ").";
  {
    std::size_t jumps = 0, unfollowed = 0, lost = 0, growing = 0;
    std::string followed;
    for (const auto& [name, u] : radial_runs) {
      if (u->lost) {
        ++lost;
      } else if (u->class_II()) {
        followed += (followed.empty() ? "" : ", ") + name;
      } else if (u->failed_beyond_control()) {
        ++(path_points(*u) == 0 ? jumps : unfollowed);
      } else {
        ++growing;
      }
    }
    d << " Of " << radial_runs.size() << " radial-control runs, " << jumps
      << " fell from the peak to below half of it between two recorded points (200 steps), "
         "faster than the control can follow, "
      << unfollowed
      << " fell back along a path the control did not follow (between 95% and 50% of the peak "
         "fewer than 20 recorded points or 10 accepted control intervals, a fall of more than "
         "10% of the peak between two points, or reloading by more than 5% of it), "
      << lost << " lost control (an impact at the platen speed limit), " << growing
      << " were Class I, and the rest (" << (followed.empty() ? std::string("none") : followed)
      << ") were Class II along a followed post-peak path; the paper's Fig 9b and 11b fall "
         "gradually. The radial "
         "control is the paper's, but its interval is shorter ("
      << b.interval
      << " steps) and the radial "
         "strain rate (0.1 /s) far above the laboratory's, which the paper does not give for its "
         "model either.\n\n";
  }
  d << "**Shear bands.** Under axial control the post-peak crack energy "
    << (a.band.band() ? "concentrates in a band" : "does not concentrate in one band") << " ("
    << f(a.band.fraction, 2) << " of it in the best band, " << f(a.band.uniform_fraction, 2)
    << " for an even spread, " << f(a.band.two_bands, 2) << " in two bands); under radial control "
    << f(b.band.fraction, 2) << " (" << f(b.band.two_bands, 2) << " in two) of a post-peak "
    << "crack energy " << f(a.band.energy / std::max(b.band.energy, 1e-300), 1)
    << " times smaller. The paper reports a clear band under axial control and none under radial "
       "control, where the platen unloads the specimen and the cracks release little energy.\n\n";

  d << "## Rerun\n\n```bash\nbash scripts/reproduce.sh           # the paper's size: 9,457 "
       "disks, every calibration on 5 packings, 2 simulations at a time\nbash "
       "scripts/reproduce.sh --quick   # 2,000 disks, one packing: minutes\n"
       "build/examples/reproduce --help     # every option\n```\n";
  return d.str();
}

// ---- the run --------------------------------------------------------------------------------

void write_run(const fs::path& dir, const std::string& tag, const ucs_run& u) {
  io::write_file_atomically(dir / (tag + "_curve.csv"), io::curve_csv(u.curve));
  io::write_file_atomically(dir / (tag + "_cracks.csv"), io::cracks_csv(u.cracks));
  io::write_file_atomically(dir / (tag + "_local_strain.csv"),
                            io::local_strain_csv(u.curve, u.local));
}

io::json packings_json(const std::vector<lab::packing_result>& packings) {
  io::json a = io::json::array();
  for (const lab::packing_result& q : packings) {
    io::json e = io::json::object();
    e["seed"] = q.seed;
    e["results"] = lab::to_json(q.properties);
    a.push_back(std::move(e));
  }
  return a;
}

io::json json_run(const ucs_run& u) {
  io::json j = io::json::object();
  j["control"] = u.control;
  j["ucs_MPa"] = u.res.ucs / 1e6;
  j["youngs_modulus_GPa"] = u.E() / 1e9;
  j["poissons_ratio"] = u.nu();
  j["behaviour"] = measure::to_string(u.res.behaviour);
  j["peak_step"] = u.peak_step();
  j["steps"] = u.steps;
  j["rerun_steps"] = u.rerun_steps;
  j["wall_time_s"] = u.wall;
  j["control_failure"] = u.failure;
  j["post_peak_crack_energy_J"] = u.band.energy;
  j["post_peak_cracks"] = u.band.cracks;
  j["band_fraction"] = u.band.fraction;
  j["two_band_fraction"] = u.band.two_bands;
  j["band_uniform_fraction"] = u.band.uniform_fraction;
  j["band_angle_deg"] = u.band.angle_deg;
  j["local_axial_strain_at_peak"] = u.local[u.res.peak];
  j["local_axial_strain_at_end"] = u.local.back();
  return j;
}

int run(parameters& p, io::options& opts, const std::string& command) {
  const std::vector<const paper_case*> cases = cases_of(p.table4);
  if (p.paper_size > 0 && p.paper_size < 50)
    throw parameter_error("--paper_size = " + std::to_string(p.paper_size) +
                          " is outside the allowed range {0} or [50, 5000000]");
  {
    const lab::calibration_options defaults;
    const double nu = p.model.poisson;
    if (nu < defaults.min_poissons_ratio || nu > defaults.max_poissons_ratio)
      throw parameter_error("--particle_poissons_ratio = " + rockdem::detail::format_value(nu) +
                            " (the calibration's start) is outside the allowed range [" +
                            rockdem::detail::format_value(defaults.min_poissons_ratio) + ", " +
                            rockdem::detail::format_value(defaults.max_poissons_ratio) + "]");
  }
  const fs::path out = io::make_output_directory(p.out);
  const fs::path docs = io::make_output_directory(p.docs.empty() ? p.out : p.docs);
  const fs::path img = io::make_output_directory((docs / "img").string());
  results r;
  const double band = p.band_width;
  const lab::paper_parameters t2 = p.model;  // Table 2 (Case 1) and the specimen

  say("Table 2 parameters: axial, radial, Brazilian and tension tests");
  r.t2_axial = run_ucs(t2, "axial", band);
  say(describe_run("Table 2", r.t2_axial));
  r.t2_radial = run_ucs(t2, "radial", band);
  say(describe_run("Table 2", r.t2_radial));
  r.t2_brazilian = brazilian(t2);
  r.t2_tension = tension(t2);
  say("Table 2: Brazilian " + f(r.t2_brazilian / 1e6, 2) + " MPa, tension " +
      f(r.t2_tension / 1e6, 2) + " MPa");

  say("calibration to Table 1" + (p.calibration_seeds > 1
                                      ? ", the mean of seeds " + std::to_string(t2.seed) + " to " +
                                            std::to_string(t2.seed + p.calibration_seeds - 1)
                                      : std::string()));
  lab::calibration_options co;
  co.max_trials = static_cast<std::size_t>(p.max_trials);
  const lab::macro_test_settings base = settings_of(t2);
  const ensemble::threaded_map map{static_cast<unsigned>(p.jobs)};
  // Each trial's packings, for the spread of the best one (cleared before each calibration).
  std::vector<std::vector<lab::packing_result>> trial_packings;
  const auto runner = [&](const lab::micro_parameters& m, const lab::measurement_request& q) {
    return lab::run_macro_tests_averaged(base, m, q, p.calibration_seeds, map,
                                         &trial_packings.emplace_back());
  };
  const auto best_packings = [&](const lab::calibration_result& c) {
    return c.best < trial_packings.size() ? trial_packings[c.best]
                                          : std::vector<lab::packing_result>{};
  };
  const auto progress = [&](const lab::calibration_trial& tr, std::size_t k) {
    say(lab::describe(tr, k, co.max_trials, r.targets));
  };
  r.cal = lab::calibrate(lab::micro_of(t2), r.targets, co, runner, progress);
  if (!r.cal.converged) say("calibration: " + r.cal.message);
  const std::vector<lab::packing_result> c1_packings = best_packings(r.cal);
  const lab::paper_parameters c1 = lab::with_micro(t2, r.cal.parameters);

  say("calibrated parameters (Case 1): axial, radial, Brazilian and tension tests");
  r.c1_axial = run_ucs(c1, "axial", band);
  say(describe_run("Case 1", r.c1_axial));
  r.c1_radial = run_ucs(c1, "radial", band);
  say(describe_run("Case 1", r.c1_radial));
  r.c1_brazilian = brazilian(c1);
  r.c1_tension = tension(c1);
  say("Case 1: Brazilian " + f(r.c1_brazilian / 1e6, 2) + " MPa, tension " +
      f(r.c1_tension / 1e6, 2) + " MPa");

  // The calibrated model's spread: the packings the calibration ran on are the best trial's,
  // the others run here (their tests at once, `jobs` at a time).
  std::vector<lab::macro_test> spread_tests;
  for (std::int64_t k = 0; k < p.seeds; ++k) {
    lab::macro_properties have;
    for (const auto& q : c1_packings)
      if (q.seed == t2.seed + k) have = q.properties;
    if (!std::isfinite(have.ucs)) spread_tests.push_back({t2.seed + k, false});
    if (!std::isfinite(have.tensile_strength) && k > 0) spread_tests.push_back({t2.seed + k, true});
  }
  std::vector<double> spread_cost;
  for (const auto& t : spread_tests) spread_cost.push_back(t.cost());
  const std::vector<lab::packing_result> spread = lab::results_by_packing(
      spread_tests, map(spread_tests.size(), spread_cost, [&](std::size_t k) {
        return lab::run_macro_test(base, r.cal.parameters, spread_tests[k]);
      }));
  for (std::int64_t k = 0; k < p.seeds; ++k) {
    lab::macro_properties m;
    for (const auto* from : {&c1_packings, &spread})
      for (const auto& q : *from)
        if (q.seed == t2.seed + k)
          for (const lab::property x : lab::all_properties)
            if (!std::isfinite(lab::get(m, x))) lab::get(m, x) = lab::get(q.properties, x);
    if (k == 0 && !std::isfinite(m.tensile_strength)) m.tensile_strength = r.c1_brazilian;
    r.seeds.push_back(t2.seed + k);
    r.seed_runs.push_back(m);
    say("seed " + std::to_string(t2.seed + k) + ": UCS " + f(m.ucs / 1e6, 1) + " MPa, E " +
        f(m.youngs_modulus / 1e9, 2) + " GPa, nu " + f(m.poissons_ratio, 3) + ", sigma_t " +
        f(m.tensile_strength / 1e6, 2) + " MPa");
  }

  for (const paper_case* pc : cases) {
    case_result c;
    c.paper = pc;
    say("Table 4, case " + std::to_string(pc->number) + " (tau_c / sigma_c = " + f(pc->ratio, 0) +
        "): calibration to UCS and E");
    // Start: Case 1's E_p and nu_p, the strengths at the new ratio scaled so that
    // sigma_c^0.25 tau_c^0.8 (the UCS of the prior Jacobian) stays Case 1's.
    const lab::micro_parameters& m1 = r.cal.parameters;
    const double level = std::pow(m1.tensile_strength, 0.25) * std::pow(m1.shear_strength, 0.8);
    lab::micro_parameters start = m1;
    start.tensile_strength = std::pow(level / std::pow(pc->ratio, 0.8), 1.0 / 1.05);
    start.shear_strength = pc->ratio * start.tensile_strength;
    lab::calibration_targets t = r.targets;
    t.poissons_ratio.enabled = false;
    t.tensile_strength.enabled = false;
    lab::calibration_options o = co;
    o.fix_poissons_ratio = true;
    o.fix_strength_ratio = true;
    trial_packings.clear();
    c.cal =
        lab::calibrate(start, t, o, runner, [&](const lab::calibration_trial& tr, std::size_t k) {
          say(lab::describe(tr, k, o.max_trials, t));
        });
    c.packings = best_packings(c.cal);
    const lab::paper_parameters pp = lab::with_micro(t2, c.cal.parameters);
    // The tensile strength: the Brazilian test on the packings the case was calibrated on.
    const std::vector<lab::macro_test> discs =
        lab::macro_tests(base, {false, true}, p.calibration_seeds);
    const std::vector<double> disc_cost(discs.size(), 1.0);
    double sum = 0;
    for (const lab::macro_properties& m : map(discs.size(), disc_cost, [&](std::size_t k) {
           return lab::run_macro_test(base, c.cal.parameters, discs[k]);
         })) {
      c.tensile_runs.push_back(m.tensile_strength);
      sum += m.tensile_strength;
    }
    c.tensile = sum / static_cast<double>(c.tensile_runs.size());
    c.axial = run_ucs(pp, "axial", band);
    say(describe_run("Case " + std::to_string(pc->number), c.axial));
    c.radial = run_ucs(pp, "radial", band);
    say(describe_run("Case " + std::to_string(pc->number), c.radial));
    say("Case " + std::to_string(pc->number) + ": Brazilian " + f(c.tensile / 1e6, 2) + " MPa");
    r.cases.push_back(std::move(c));
  }

  if (p.paper_size > 0 && p.paper_size != t2.particles) {
    r.paper_size = p.paper_size;
    say("paper size (" + std::to_string(p.paper_size) +
        " disks): Table 2 axial; calibrated axial and Brazilian");
    lab::paper_parameters big = t2;
    big.particles = p.paper_size;
    r.paper_size_t2 = run_ucs(big, "axial", band);
    say(describe_run("Table 2, paper size", r.paper_size_t2));
    r.paper_size_c1 = lab::run_macro_tests(settings_of(big), r.cal.parameters, {});
    say("calibrated, paper size: UCS " + f(r.paper_size_c1.ucs / 1e6, 1) + " MPa, E " +
        f(r.paper_size_c1.youngs_modulus / 1e9, 2) + " GPa, nu " +
        f(r.paper_size_c1.poissons_ratio, 3) + ", sigma_t " +
        f(r.paper_size_c1.tensile_strength / 1e6, 2) + " MPa");
  }
  r.seconds = now_s();

  // Raw data.
  write_run(out, "table2_axial", r.t2_axial);
  write_run(out, "table2_radial", r.t2_radial);
  write_run(out, "case1_axial", r.c1_axial);
  write_run(out, "case1_radial", r.c1_radial);
  for (const auto& c : r.cases) {
    write_run(out, "case" + std::to_string(c.paper->number) + "_axial", c.axial);
    write_run(out, "case" + std::to_string(c.paper->number) + "_radial", c.radial);
  }
  io::json j = io::json::object();
  j["table2_axial"] = json_run(r.t2_axial);
  j["table2_radial"] = json_run(r.t2_radial);
  j["table2_brazilian_MPa"] = r.t2_brazilian / 1e6;
  j["table2_tension_MPa"] = r.t2_tension / 1e6;
  io::json calibration = io::json::object();
  lab::add_json_members(calibration, r.cal, r.targets);
  calibration["best_trial_packings"] = packings_json(c1_packings);
  j["calibration"] = std::move(calibration);
  j["case1_axial"] = json_run(r.c1_axial);
  j["case1_radial"] = json_run(r.c1_radial);
  j["case1_brazilian_MPa"] = r.c1_brazilian / 1e6;
  j["case1_tension_MPa"] = r.c1_tension / 1e6;
  io::json seeds = io::json::object();
  seeds["seeds"] = r.seeds;
  seeds["runs"] = io::json::array();
  for (const auto& m : r.seed_runs) seeds["runs"].push_back(lab::to_json(m));
  const lab::macro_statistics st = lab::statistics(r.seed_runs);
  seeds["mean"] = lab::to_json(st.mean);
  seeds["deviation"] = lab::to_json(st.deviation);
  j["seeds"] = std::move(seeds);
  io::json table4 = io::json::array();
  for (const auto& c : r.cases) {
    io::json e = io::json::object();
    e["case"] = c.paper->number;
    e["strength_ratio"] = c.paper->ratio;
    lab::calibration_targets t = r.targets;
    t.poissons_ratio.enabled = t.tensile_strength.enabled = false;
    io::json cal = io::json::object();
    lab::add_json_members(cal, c.cal, t);
    e["calibration"] = std::move(cal);
    e["tensile_strength_MPa"] = c.tensile / 1e6;
    io::json runs = io::json::array();
    for (const double v : c.tensile_runs) runs.push_back(v / 1e6);
    e["tensile_strength_runs_MPa"] = std::move(runs);
    e["packings"] = packings_json(c.packings);
    e["axial"] = json_run(c.axial);
    e["radial"] = json_run(c.radial);
    table4.push_back(std::move(e));
  }
  j["table4"] = std::move(table4);
  if (r.paper_size > 0) {
    io::json ps = io::json::object();
    ps["particles"] = r.paper_size;
    ps["table2_axial"] = json_run(r.paper_size_t2);
    ps["calibrated"] = lab::to_json(r.paper_size_c1);
    j["paper_size"] = std::move(ps);
  }
  j["wall_time_s"] = r.seconds;
  j["settings"] = opts.to_json();
  io::write_json_file(out / "summary.json", j);

  // Figures.
  const std::string n = std::to_string(r.c1_axial.stats.particles) + " disks";
  const auto svg = [&](const std::string& name, const std::string& text) {
    io::write_file_atomically(img / ("repro-" + name + ".svg"), text);
  };
  svg("calibration", convergence_svg(r.cal, r.targets, "Calibration to Table 1, " + n));
  svg("fig9-axial", io::stress_strain_svg(r.c1_axial.curve, "Fig 9a: axial control, Case 1, " + n));
  svg("fig9-radial",
      io::stress_strain_svg(r.c1_radial.curve, "Fig 9b: radial control, Case 1, " + n));
  for (const ucs_run* u : {&r.c1_axial, &r.c1_radial})
    svg("fig10-" + u->control, io::crack_map_svg(u->cracks, u->width, u->height, u->peak_step(),
                                                 "Fig 10: cracks, " + u->control +
                                                     " control, Case 1 (tensile filled, "
                                                     "shear open)"));
  for (const ucs_run* u : {&r.c1_axial, &r.c1_radial})
    svg("fig14-" + u->control,
        io::local_strain_svg(u->curve, u->local,
                             "Fig 14: local axial strain, " + u->control + " control, Case 1"));
  if (!r.cases.empty()) {
    for (const std::string control : {"axial", "radial"}) {
      std::vector<std::pair<std::string, const ucs_run*>> runs;
      runs.emplace_back("Case 1", control == "axial" ? &r.c1_axial : &r.c1_radial);
      for (const auto& c : r.cases)
        runs.emplace_back("Case " + std::to_string(c.paper->number),
                          control == "axial" ? &c.axial : &c.radial);
      svg("fig11-" + control, curves_svg(runs, "Fig 11: " + control + " control, Cases 1-5, " + n));
    }
    for (const auto& c : r.cases)
      svg("fig12-case" + std::to_string(c.paper->number),
          io::crack_map_svg(c.axial.cracks, c.axial.width, c.axial.height, c.axial.peak_step(),
                            "Fig 12: case " + std::to_string(c.paper->number) +
                                " (tau_c / sigma_c = " + f(c.paper->ratio, 0) +
                                "), axial control"));
  }
  io::write_file_atomically(docs / "reproduction.md", document(p, r, command));
  say("wrote " + (docs / "reproduction.md").string() + ", " + (img / "repro-*.svg").string() +
      " and " + (out / "summary.json").string());
  return r.cal.converged ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  return rockdem::io::guarded_main("reproduce", [&] {
    io::options o = make_options(p);
    if (!o.parse(argc, argv, std::cout)) return 0;
    std::string command = "build/examples/reproduce";
    for (int k = 1; k < argc; ++k) command += std::string(" ") + argv[k];
    return run(p, o, command);
  });
}
