// accuracy_cost: what each numerical setting of the paper's UCS test (Shimizu et al. 2010,
// section 3.2; lab/ucs.hpp, lab/paper_ucs.hpp) costs in wall time and what it changes in the
// results (UCS, E, nu of section 3.1, and under radial control the peak and the post-peak curve),
// measured against a reference run at the knob's most accurate setting. docs/accuracy-cost.md
// presents the results.
//
// Knobs (--knob NAME; `all` runs them in this order; `summary` runs none and only redraws the
// summary plot from the CSVs in --out):
//   time_step    time step as a fraction of the stable bound, 0.1 .. 0.9 (axial control)
//   rate         platen speed, halved from 0.4 m/s until UCS changes by under 1% (axial)
//   radial_rate  radial strain rate of the rollback control, halved from 0.4 /s likewise
//   density      mass scaling (density x 1 .. 1024) with quasi-static checks: the unbalanced
//                force ratio and the imbalance of the two platen forces at the peak (axial)
//   particles    particle count 1,000 .. --max_particles, --seeds packing seeds each (axial)
//   integrator   leapfrog against Boost.Odeint steppers (integrate/external/odeint.hpp) on the
//                elastic stage (the adapter has no friction and no breakage): (a) damped loading,
//                leapfrog / velocity_verlet / runge_kutta4; (b) an undamped free vibration,
//                leapfrog / velocity_verlet / symplectic_rkn_sb3a_mclachlan (4th order)
//   radial       radial control: rollback interval length, tolerance and first-trial rule (the
//                response's memory and the share of the error corrected) against the PI servo;
//                UCS, E, nu against an axial-control run at the converged rate (the pre-peak
//                branch does not depend on the control), the post-peak curve against the servo
//                with the slowest response (2 ms)
//   floor        the chaotic floor: the time step changed by 0.5% and 1% either way of 0.8 of
//                the bound, which should not matter, moves UCS, E and nu by this much
//
// Outputs in --out DIR: <knob>.csv and <knob>.json per knob (particles also particles_runs.csv,
// integrator also integrator_free.csv), accuracy-<knob>.svg (error against the setting or the
// wall time), accuracy-error-vs-time.svg (worst error against wall time, one curve per knob, from
// every knob CSV present in DIR) and accuracy-radial-curves.svg. Errors are signed, in percent
// of the reference; `worst_error_pct` is the largest magnitude among a row's errors.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/control/rollback.hpp>
#include <rockdem/control/servo.hpp>
#include <rockdem/damping/none.hpp>
#include <rockdem/integrate/external/odeint.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/sim/energy.hpp>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/symplectic_rkn_sb3a_mclachlan.hpp>
#include <boost/numeric/odeint/stepper/velocity_verlet.hpp>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;
namespace ode = boost::numeric::odeint;
using coor = std::vector<double>;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

/// CPU time of the process, s: the cost of a run on a shared machine, where the wall time also
/// counts the time other users' processes held the core (every run here is one thread).
double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  if (in >> a >> b >> c) return a + " " + b + " " + c;
  return "unknown";
}

std::string fmt(double v, const char* f = "%.6g") {
  if (!std::isfinite(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// Signed relative error in percent; NaN when either value is missing.
double err_pct(double x, double ref) {
  if (!std::isfinite(x) || !std::isfinite(ref) || ref == 0) return NAN;
  return 100.0 * (x - ref) / ref;
}

double worst(std::initializer_list<double> e) {
  double w = 0;
  bool any = false;
  for (double v : e)
    if (std::isfinite(v)) w = std::max(w, std::abs(v)), any = true;
  return any ? w : NAN;
}

// ---- program options -------------------------------------------------------------------------

struct program_options {
  std::string knob = "all";
  std::int64_t particles = 1000;
  std::int64_t seed = 1;
  std::int64_t seeds = 5;
  std::int64_t max_particles = 9500;
  std::string out = "out/accuracy_cost";
};

const std::vector<std::string> knob_names = {"time_step", "rate",       "radial_rate", "density",
                                             "particles", "integrator", "radial",      "floor"};

io::options make_options(program_options& p) {
  std::vector<std::string> choices = knob_names;
  choices.insert(choices.begin(), "all");
  choices.push_back("summary");
  io::options o("accuracy_cost",
                "The accuracy-cost study of the paper's UCS test: wall time and error in UCS, E, "
                "nu (and the radial control's peak and post-peak curve) against a reference run, "
                "for each numerical setting.");
  o.choice("knob", p.knob, choices,
           "which knob to run ('summary': none, only redraw accuracy-error-vs-time.svg from the "
           "CSVs in --out)")
      .integer("particles", p.particles, 100, 1'000'000,
               "specimen size of every knob but 'particles' (51 x 143 mm, radii scaled)")
      .integer("seed", p.seed, 0, 1'000'000, "packing seed of every knob but 'particles'")
      .integer("seeds", p.seeds, 1, 20, "packing seeds per count of the 'particles' knob")
      .integer("max_particles", p.max_particles, 1000, 1'000'000,
               "largest count of the 'particles' knob (1000, 2000, 4000, 9500, 19000, ... up to "
               "this; counts above 9500 run at most 2 seeds)")
      .text("out", p.out, "output directory");
  return o;
}

// ---- the UCS runs ----------------------------------------------------------------------------

/// One setting of the UCS test.
struct setting {
  std::string knob, label;
  double value = 0;  ///< the knob's value, for plots
  std::int64_t particles = 1000, seed = 1;
  double fraction = 0.8;        ///< time step / stable bound
  double density_factor = 1.0;  ///< mass scaling
  double platen_velocity = 0.1;
  double radial_rate = 0.1;
  std::string control = "axial";  ///< axial | rollback | servo
  std::int64_t interval = 1000;   ///< rollback interval, steps
  double tolerance = 0.05;        ///< rollback tolerance
  /// Rollback first trial (control::rollback): the response's memory and the share of the
  /// error corrected; the library's defaults but in the 'radial' knob's first_trial ladder.
  double response_memory = control::rollback<>{}.response_memory;
  double correction = control::rollback<>{}.correction;
  double servo_time = 5e-4;  ///< s
  /// Steps between curve points: 200 for axial control; radial controls record every 20 steps,
  /// so that the post-peak branch (at 1,000 disks often only a few thousand steps) is resolved.
  std::uint64_t record_every = 200;
};

/// What one run gave.
struct outcome {
  setting s;
  std::string failure;  ///< empty when the run ended normally
  double bound = 0, dt = 0;
  std::uint64_t steps = 0, rerun_steps = 0, reruns = 0, particles = 0, bonds = 0;
  double build_s = 0, wall_s = 0, cpu_s = 0;
  double ucs = NAN, E = NAN, nu = NAN, peak_strain = NAN;
  /// E read on the curve averaged over four P-wave transits (measure::smoothed_secant_moduli,
  /// as paper_ucs's youngs_modulus_smoothed_GPa).
  double E_smoothed = NAN;
  double max_speed = NAN;  ///< largest platen speed recorded up to the peak, m/s
  std::string behaviour;
  std::string stop;
  double unbalanced_peak = NAN;  ///< mean |m dv/dt| / mean |bond normal force| at the peak
  double imbalance_peak = NAN;   ///< |F_top + F_bottom| / |F_top| at the peak
  double imbalance_max = NAN;    ///< largest of it before the peak (stress > 20% of the peak)
  std::vector<measure::curve_point> curve;
  // Errors against the knob's reference, %.
  double e_ucs = NAN, e_E = NAN, e_nu = NAN, e_peak_strain = NAN;
  double e_E_smoothed = NAN;  ///< against the reference's E_smoothed; not in worst_error
  double e_post_stress = NAN, e_post_strain = NAN;  ///< RMS post-peak, % of the reference peak
  double worst_error = NAN;
};

/// Axial strain control (control::axial_strain) that also measures, at the end of every
/// interval, the unbalanced force (from the last step's velocity change, m |v(n+1/2) -
/// v(n-1/2)| / dt, which is the net force of that step, dashpots included) and the platen force
/// imbalance.
struct axial_probe {
  double velocity = 0.1;
  std::uint64_t interval = 1000;
  struct sample {
    double stress, unbalanced, imbalance;
  };
  std::vector<sample> samples;
  std::vector<vec2> v_before;

  template <class Sim, class Rig>
  void start(Sim& s, Rig& r) {
    require_positive("platen_velocity", velocity);
    r.set_platen_velocity(s, velocity);
  }
  template <class Sim, class Rig>
  void advance(Sim& s, Rig& r) {
    r.advance(s, interval - 1);
    v_before = s.st.particles.v;
    r.advance(s, 1);
    const auto& p = s.st.particles;
    double fnet = 0, fbond = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      fnet += p.mass(i) * (p.v[i] - v_before[i]).norm() / s.dt;
    for (const auto& bd : s.st.bonds)
      fbond += bd.s.kn * std::abs((p.x[bd.b] - p.x[bd.a]).norm() - bd.s.d0);
    fnet /= static_cast<double>(p.size());
    fbond /= static_cast<double>(std::max<std::size_t>(1, s.st.bonds.size()));
    const double top = s.st.walls[r.top].force.y(), bottom = s.st.walls[r.bottom].force.y();
    samples.push_back({r.axial_stress(s), fbond > 0 ? fnet / fbond : NAN,
                       std::abs(top) > 0 ? std::abs(top + bottom) / std::abs(top) : NAN});
    ++r.intervals;
  }
};

outcome run_ucs(const setting& s) {
  outcome o;
  o.s = s;
  lab::paper_parameters p;
  p.particles = s.particles;
  p.seed = s.seed;
  p.time_step_fraction = s.fraction;
  p.density *= s.density_factor;
  const lab::specimen_options so = p.make_specimen();
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  const auto t0 = clock_type::now();
  const std::uint64_t record_every = s.control == "axial" ? s.record_every : 20;
  auto test =
      lab::make_compression_test<paper_model>(pk.packing, so.width, so.height, p.make_laws(),
                                              p.make_settings(), p.make_platen(), record_every);
  o.build_s = seconds_since(t0);
  o.dt = test.sim.dt;
  o.bound = test.sim.dt / s.fraction;
  o.particles = test.sim.st.particles.size();
  o.bonds = test.sim.st.bonds.size();
  lab::stop_options stop;  // post-peak 50%, axial strain 2%
  const double H = so.height, nu_guess = 0.3;
  axial_probe probe;
  const auto t1 = clock_type::now();
  const double c1 = cpu_seconds();
  try {
    lab::stop_reason why{};
    const auto none = [](const auto&, const auto&) {};
    if (s.control == "axial") {
      probe.velocity = s.platen_velocity;
      why = lab::run_compression(test, probe, stop, none);
    } else if (s.control == "rollback") {
      control::rollback<> c;  // as lab::run_paper_ucs
      c.rate = s.radial_rate;
      c.interval = static_cast<std::uint64_t>(s.interval);
      c.tolerance = s.tolerance;
      c.response_memory = s.response_memory;
      c.correction = s.correction;
      c.max_velocity = 10.0;
      c.initial_velocity = s.radial_rate * H / nu_guess;
      c.max_advance_velocity = lab::advance_limit(lab::loading_options{}, c.initial_velocity);
      why = lab::run_compression(test, c, stop, none);
    } else {
      control::servo<control::radial_strain> c;  // as lab::run_paper_ucs
      c.rate = s.radial_rate;
      c.kp = H / (nu_guess * s.servo_time);
      c.ti = 4 * s.servo_time;
      c.interval = 50;
      c.max_velocity = 10.0;
      why = lab::run_compression(test, c, stop, none);
    }
    o.stop = lab::to_string(why);
  } catch (const control::control_error& e) {
    o.failure = e.what();
    o.stop = "control_failure";
  } catch (const instability_error& e) {
    o.failure = e.what();
    o.stop = "unstable";
  }
  o.wall_s = seconds_since(t1);
  o.cpu_s = cpu_seconds() - c1;
  o.steps = test.sim.st.step;
  o.rerun_steps = test.rig.rerun_steps;
  o.reruns = test.rig.reruns;
  o.curve = test.rig.curve;
  if (o.stop != "unstable" && o.curve.size() > 2) {
    const lab::ucs_results res =
        lab::analyse(o.curve, lab::four_transits(p, so.height), test.rig.interval_log);
    o.ucs = res.ucs;
    o.peak_strain = o.curve[res.peak].axial_strain;
    if (res.elastic) o.E = res.elastic->youngs_modulus, o.nu = res.elastic->poissons_ratio;
    if (res.elastic_smoothed) o.E_smoothed = res.elastic_smoothed->youngs_modulus;
    o.behaviour = measure::to_string(res.behaviour);
    o.max_speed = 0;
    for (std::size_t k = 0; k <= res.peak; ++k)
      o.max_speed = std::max(o.max_speed, std::abs(o.curve[k].platen_velocity));
  }
  if (!probe.samples.empty()) {
    std::size_t ip = 0;
    for (std::size_t k = 0; k < probe.samples.size(); ++k)
      if (probe.samples[k].stress > probe.samples[ip].stress) ip = k;
    o.unbalanced_peak = probe.samples[ip].unbalanced;
    o.imbalance_peak = probe.samples[ip].imbalance;
    o.imbalance_max = 0;
    for (std::size_t k = 0; k <= ip; ++k)
      if (probe.samples[k].stress > 0.2 * probe.samples[ip].stress)
        o.imbalance_max = std::max(o.imbalance_max, probe.samples[k].imbalance);
  }
  return o;
}

/// The post-peak branch against the reference's, each aligned at its own peak: for every
/// reference point after its peak, the run's point the same target radial strain (rate x time,
/// the radial control's ramp) after the run's peak, interpolated in time. RMS differences of the
/// stress over its peak (% of the peak) and of the axial strain change since the peak (% of the
/// reference's peak axial strain), over the part both runs reached (at least 3 points). Aligning
/// at the peaks compares the shape of the branch (how fast it falls, whether it snaps back)
/// independently of where the peak came, which the UCS and peak-strain errors report.
std::pair<double, double> post_peak_error(const std::vector<measure::curve_point>& run,
                                          double run_rate,
                                          const std::vector<measure::curve_point>& ref,
                                          double ref_rate) {
  if (run.size() < 3 || ref.size() < 3) return {NAN, NAN};
  const std::size_t pr = measure::peak_index(run), pf = measure::peak_index(ref);
  const auto& r0 = run[pr];
  const auto& f0 = ref[pf];
  double s2 = 0, e2 = 0;
  std::size_t n = 0, j = pr + 1;
  for (std::size_t i = pf; i < ref.size(); ++i) {
    const double t = r0.time + (ref[i].time - f0.time) * ref_rate / run_rate;
    while (j < run.size() && run[j].time < t) ++j;
    if (j >= run.size()) break;
    const auto &a = run[j - 1], &b = run[j];
    const double w = b.time > a.time ? (t - a.time) / (b.time - a.time) : 0.0;
    const double stress = a.axial_stress + w * (b.axial_stress - a.axial_stress);
    const double strain = a.axial_strain + w * (b.axial_strain - a.axial_strain);
    s2 += std::pow(stress / r0.axial_stress - ref[i].axial_stress / f0.axial_stress, 2);
    e2 += std::pow((strain - r0.axial_strain) - (ref[i].axial_strain - f0.axial_strain), 2);
    ++n;
  }
  if (n < 3) return {NAN, NAN};
  return {100.0 * std::sqrt(s2 / static_cast<double>(n)),
          100.0 * std::sqrt(e2 / static_cast<double>(n)) / f0.axial_strain};
}

/// Every point of every run's curve, for plots made later.
void write_curves(const fs::path& file, const std::vector<outcome>& runs) {
  std::string out = "label,step,time_s,axial_strain,radial_strain,axial_stress_MPa\n";
  for (const auto& o : runs)
    for (const auto& p : o.curve)
      out += o.s.label + "," + std::to_string(p.step) + "," + fmt(p.time) + "," +
             fmt(p.axial_strain) + "," + fmt(p.radial_strain) + "," + fmt(p.axial_stress / 1e6) +
             "\n";
  io::write_file_atomically(file, out);
}

void report(const outcome& o);

void compare(outcome& o, const outcome& ref, bool post_peak) {
  o.e_ucs = err_pct(o.ucs, ref.ucs);
  o.e_E = err_pct(o.E, ref.E);
  o.e_E_smoothed = err_pct(o.E_smoothed, ref.E_smoothed);
  o.e_nu = err_pct(o.nu, ref.nu);
  o.e_peak_strain = err_pct(o.peak_strain, ref.peak_strain);
  if (post_peak)
    std::tie(o.e_post_stress, o.e_post_strain) =
        post_peak_error(o.curve, o.s.radial_rate, ref.curve, ref.s.radial_rate);
  o.worst_error = worst({o.e_ucs, o.e_E, o.e_nu, o.e_post_stress});
  if (!o.failure.empty() && !std::isfinite(o.ucs)) o.worst_error = NAN;
}

/// Radial control: UCS, E, nu and the peak strain are read on the pre-peak branch, which does not
/// depend on the control (the paper's section 4.3: the same specimen has the same pre-peak curve
/// under both controls), so they are compared with the axial-control reference `pre` (the rate
/// knob's converged run); the post-peak branch, which only a radial control can follow, with the
/// run `post`.
void compare_radial(outcome& o, const outcome& pre, const outcome& post) {
  compare(o, pre, false);
  std::tie(o.e_post_stress, o.e_post_strain) =
      post_peak_error(o.curve, o.s.radial_rate, post.curve, post.s.radial_rate);
  o.worst_error = worst({o.e_ucs, o.e_E, o.e_nu, o.e_post_stress});
  if (!o.failure.empty() && !std::isfinite(o.ucs)) o.worst_error = NAN;
}

/// The axial-control reference of the radial knobs: the rate knob's converged setting, 0.0125 m/s
/// (UCS within 0.9% of the run at twice the speed, E within 0.14%).
outcome axial_reference(const setting& like) {
  setting s = like;
  s.control = "axial";
  s.platen_velocity = s.value = 0.0125;
  s.label = "axial_reference:v=0.0125m/s";
  outcome o = run_ucs(s);
  report(o);
  return o;
}

void report(const outcome& o) {
  std::fprintf(
      stderr,
      "[%s] %-28s %7.1f s (cpu %7.1f s)  %9llu steps (+%llu rerun)  UCS %7.2f MPa  E %6.2f GPa  nu "
      "%.4f  %s %s  (load %s)\n",
      o.s.knob.c_str(), o.s.label.c_str(), o.wall_s, o.cpu_s,
      static_cast<unsigned long long>(o.steps), static_cast<unsigned long long>(o.rerun_steps),
      o.ucs / 1e6, o.E / 1e9, o.nu, o.behaviour.c_str(),
      o.failure.empty() ? "" : ("FAILED: " + o.failure).c_str(), load_average().c_str());
}

// ---- output ----------------------------------------------------------------------------------

struct context {
  program_options opt;
  fs::path out;
  std::string started;
};

std::string now_text() {
  char buf[64];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

const char* ucs_csv_header =
    "knob,label,value,particles,seed,bonds,control,time_step_fraction,dt_s,density_factor,"
    "platen_velocity_m_s,radial_rate_1_s,interval,tolerance,response_memory,correction,"
    "servo_time_s,steps,rerun_steps,"
    "reruns,build_s,wall_s,cpu_s,ucs_MPa,E_GPa,nu,peak_axial_strain,max_platen_speed_m_s,class,"
    "stop,unbalanced_ratio_peak,"
    "platen_imbalance_peak,platen_imbalance_max,err_ucs_pct,err_E_pct,err_nu_pct,"
    "err_peak_strain_pct,err_post_peak_stress_pct,err_post_peak_strain_pct,worst_error_pct,"
    "reference,E_smoothed_GPa,err_E_smoothed_pct\n";

std::string ucs_csv_row(const outcome& o, bool is_ref) {
  const setting& s = o.s;
  std::string r =
      s.knob + "," + s.label + "," + fmt(s.value) + "," + std::to_string(o.particles) + "," +
      std::to_string(s.seed) + "," + std::to_string(o.bonds) + "," + s.control + "," +
      fmt(s.fraction) + "," + fmt(o.dt) + "," + fmt(s.density_factor) + "," +
      fmt(s.platen_velocity) + "," + fmt(s.radial_rate) + "," + std::to_string(s.interval) + "," +
      fmt(s.tolerance) + "," + fmt(s.response_memory) + "," + fmt(s.correction) + "," +
      fmt(s.servo_time) + "," + std::to_string(o.steps) + "," + std::to_string(o.rerun_steps) +
      "," + std::to_string(o.reruns) + "," + fmt(o.build_s, "%.3f") + "," + fmt(o.wall_s, "%.3f") +
      "," + fmt(o.cpu_s, "%.3f") + "," + fmt(o.ucs / 1e6) + "," + fmt(o.E / 1e9) + "," + fmt(o.nu) +
      "," + fmt(o.peak_strain) + "," + fmt(o.max_speed) + "," + o.behaviour + "," + o.stop + "," +
      fmt(o.unbalanced_peak) + "," + fmt(o.imbalance_peak) + "," + fmt(o.imbalance_max) + "," +
      fmt(o.e_ucs) + "," + fmt(o.e_E) + "," + fmt(o.e_nu) + "," + fmt(o.e_peak_strain) + "," +
      fmt(o.e_post_stress) + "," + fmt(o.e_post_strain) + "," + fmt(o.worst_error) + "," +
      (is_ref ? "1" : "0") + "," + fmt(o.E_smoothed / 1e9) + "," + fmt(o.e_E_smoothed) + "\n";
  return r;
}

void json_number(io::json& j, const char* k, double v) {
  if (std::isfinite(v))
    j[k] = v;
  else
    j[k] = nullptr;
}

void json_meta(io::json& j, const context& c, const std::string& knob, double seconds) {
  j["knob"] = knob;
  j["started"] = c.started;
  j["finished"] = now_text();
  j["knob_wall_s"] = seconds;
  j["load_average_at_end"] = load_average();
  j["machine"] = "2-core shared VM (AMD EPYC), one thread per run";
}

void write_ucs_knob(const context& c, const std::string& knob, const std::vector<outcome>& runs,
                    std::size_t ref, double seconds) {
  std::string csv = ucs_csv_header;
  for (std::size_t k = 0; k < runs.size(); ++k) csv += ucs_csv_row(runs[k], k == ref);
  io::write_file_atomically(c.out / (knob + ".csv"), csv);
  io::json j = io::json::object();
  json_meta(j, c, knob, seconds);
  j["reference"] = runs[ref].s.label;
  io::json list = io::json::array();
  for (const auto& o : runs) {
    io::json e = io::json::object();
    e["label"] = o.s.label;
    json_number(e, "value", o.s.value);
    e["particles"] = o.particles;
    e["seed"] = o.s.seed;
    e["control"] = o.s.control;
    json_number(e, "dt_s", o.dt);
    json_number(e, "stable_bound_s", o.bound);
    e["steps"] = o.steps;
    e["rerun_steps"] = o.rerun_steps;
    json_number(e, "wall_s", o.wall_s);
    json_number(e, "cpu_s", o.cpu_s);
    json_number(e, "ucs_MPa", o.ucs / 1e6);
    json_number(e, "E_GPa", o.E / 1e9);
    json_number(e, "nu", o.nu);
    json_number(e, "peak_axial_strain", o.peak_strain);
    json_number(e, "max_platen_speed_up_to_peak_m_s", o.max_speed);
    e["class"] = o.behaviour;
    e["stop"] = o.stop;
    if (!o.failure.empty()) e["failure"] = o.failure;
    json_number(e, "unbalanced_ratio_peak", o.unbalanced_peak);
    json_number(e, "platen_imbalance_peak", o.imbalance_peak);
    json_number(e, "err_ucs_pct", o.e_ucs);
    json_number(e, "err_E_pct", o.e_E);
    json_number(e, "E_smoothed_GPa", o.E_smoothed / 1e9);
    json_number(e, "err_E_smoothed_pct", o.e_E_smoothed);
    json_number(e, "err_nu_pct", o.e_nu);
    json_number(e, "err_peak_strain_pct", o.e_peak_strain);
    json_number(e, "err_post_peak_stress_pct", o.e_post_stress);
    json_number(e, "err_post_peak_strain_pct", o.e_post_strain);
    json_number(e, "worst_error_pct", o.worst_error);
    list.push_back(std::move(e));
  }
  j["runs"] = std::move(list);
  io::write_json_file(c.out / (knob + ".json"), j);
}

void write_svg(const context& c, const std::string& name, const std::vector<io::xy_series>& s,
               const io::xy_plot& plot) {
  io::write_file_atomically(c.out / name, io::xy_svg(s, plot));
}

/// |error| of the runs against the knob's value, one series per quantity.
void plot_errors(const context& c, const std::string& knob, const std::vector<outcome>& runs,
                 const std::string& x_label, bool log_x, bool post_peak) {
  std::vector<io::xy_series> s(post_peak ? 5 : 3);
  s[0].name = "UCS";
  s[1].name = "E";
  s[2].name = "nu";
  if (post_peak) s[3].name = "post-peak stress (RMS)", s[4].name = "peak axial strain";
  for (auto& q : s) q.markers = true;
  for (const auto& o : runs) {
    if (o.e_ucs == 0 && o.e_E == 0 && o.e_nu == 0) continue;  // the reference itself
    const double v = o.s.value;
    const double e[5] = {o.e_ucs, o.e_E, o.e_nu, o.e_post_stress, o.e_peak_strain};
    for (std::size_t k = 0; k < s.size(); ++k) {
      s[k].x.push_back(v);
      s[k].y.push_back(std::isfinite(e[k]) ? std::max(std::abs(e[k]), 1e-3) : NAN);
    }
  }
  io::xy_plot plot;
  plot.title = "knob " + knob + ", " + std::to_string(runs.front().particles) + " disks";
  plot.x_label = x_label;
  plot.y_label = "|error| against the reference, % (floor 0.001)";
  plot.log_x = log_x;
  plot.log_y = true;
  write_svg(c, "accuracy-" + knob + ".svg", s, plot);
}

// ---- the knobs -------------------------------------------------------------------------------

setting base(const context& c, const std::string& knob) {
  setting s;
  s.knob = knob;
  s.particles = c.opt.particles;
  s.seed = c.opt.seed;
  return s;
}

void knob_time_step(const context& c) {
  const auto t0 = clock_type::now();
  std::vector<outcome> runs;
  // 0.808 is 0.8 changed by 1%: how far a run moves for a change that should not matter (the
  // failure is chaotic: a small change of any setting changes the crack path).
  for (double f : {0.1, 0.2, 0.3, 0.5, 0.7, 0.8, 0.808, 0.9}) {
    setting s = base(c, "time_step");
    s.fraction = s.value = f;
    s.label = "dt=" + fmt(f) + "x_bound";
    // The same recording times in every run: 200 steps at 0.8 of the bound.
    s.record_every = static_cast<std::uint64_t>(std::lround(200 * 0.8 / f));
    runs.push_back(run_ucs(s));
    report(runs.back());
  }
  for (auto& o : runs) compare(o, runs.front(), false);
  write_ucs_knob(c, "time_step", runs, 0, seconds_since(t0));
  plot_errors(c, "time_step", runs, "time step / stable bound", false, false);
}

/// Halve `start` until the UCS changes by less than 1% between two halvings (at least four runs,
/// at most `max_runs`); the slowest run is the reference.
void knob_rate(const context& c, bool radial) {
  const std::string knob = radial ? "radial_rate" : "rate";
  const auto t0 = clock_type::now();
  std::vector<outcome> runs;
  double v = 0.4;
  const int max_runs = radial ? 6 : 8;
  for (int k = 0; k < max_runs; ++k, v /= 2) {
    setting s = base(c, knob);
    s.value = v;
    if (radial) {
      s.control = "rollback";
      s.radial_rate = v;
      s.label = "rate=" + fmt(v) + "/s";
    } else {
      s.platen_velocity = v;
      s.label = "v=" + fmt(v) + "m/s";
    }
    runs.push_back(run_ucs(s));
    report(runs.back());
    if (runs.size() >= 4) {
      const double change = err_pct(runs.back().ucs, runs[runs.size() - 2].ucs);
      std::fprintf(stderr, "[%s] UCS change on halving: %.3f%%\n", knob.c_str(), change);
      if (std::abs(change) < 1.0) break;
    }
  }
  std::size_t ref = runs.size() - 1;
  if (radial) {
    // Pre-peak against axial control, post-peak against the slowest rate.
    runs.push_back(axial_reference(base(c, knob)));
    for (std::size_t k = 0; k + 1 < runs.size(); ++k)
      compare_radial(runs[k], runs.back(), runs[runs.size() - 2]);
    compare(runs.back(), runs.back(), false);
    ref = runs.size() - 1;
  } else {
    for (auto& o : runs) compare(o, runs[ref], false);
  }
  write_ucs_knob(c, knob, runs, ref, seconds_since(t0));
  write_curves(c.out / (knob + "_curves.csv"), runs);
  plot_errors(c, knob, runs, radial ? "radial strain rate, 1/s" : "platen speed, m/s", true,
              radial);
}

/// The floor under every knob's errors: the failure of a bonded specimen is chaotic, so a change
/// that should not matter (the time step by 0.5% and 1% either way of 0.8 of the bound) moves
/// UCS, E and nu by about as much as some knobs do. Reference 0.8.
void knob_floor(const context& c) {
  const auto t0 = clock_type::now();
  std::vector<outcome> runs;
  for (double f : {0.8, 0.792, 0.796, 0.804, 0.808}) {
    setting s = base(c, "floor");
    s.fraction = s.value = f;
    s.label = "dt=" + fmt(f) + "x_bound";
    s.record_every = static_cast<std::uint64_t>(std::lround(200 * 0.8 / f));
    runs.push_back(run_ucs(s));
    report(runs.back());
  }
  for (auto& o : runs) compare(o, runs.front(), false);
  write_ucs_knob(c, "floor", runs, 0, seconds_since(t0));
  const auto sd = [&](auto get) {
    double m = 0, s2 = 0;
    for (const auto& o : runs) m += get(o) / static_cast<double>(runs.size());
    for (const auto& o : runs) s2 += std::pow(get(o) - m, 2);
    return 100 * std::sqrt(s2 / static_cast<double>(runs.size() - 1)) / m;
  };
  std::fprintf(stderr,
               "[floor] spread (sd / mean) over %zu runs: UCS %.2f%%, E %.2f%%, nu %.2f%%\n",
               runs.size(), sd([](const outcome& o) { return o.ucs; }),
               sd([](const outcome& o) { return o.E; }), sd([](const outcome& o) { return o.nu; }));
}

void knob_density(const context& c) {
  const auto t0 = clock_type::now();
  std::vector<outcome> runs;
  for (double f : {1.0, 4.0, 16.0, 64.0, 256.0, 1024.0}) {
    setting s = base(c, "density");
    s.density_factor = s.value = f;
    s.label = "mass_x" + fmt(f);
    runs.push_back(run_ucs(s));
    report(runs.back());
    std::fprintf(stderr, "[density] x%g: unbalanced ratio at peak %.3g, platen imbalance %.3g\n", f,
                 runs.back().unbalanced_peak, runs.back().imbalance_peak);
  }
  for (auto& o : runs) compare(o, runs.front(), false);
  write_ucs_knob(c, "density", runs, 0, seconds_since(t0));
  plot_errors(c, "density", runs, "density (mass) scaling factor", true, false);
}

struct count_summary {
  std::int64_t count = 0;
  std::size_t runs = 0;
  double particles = 0, wall = 0, cpu = 0;
  double ucs = 0, E = 0, nu = 0, sd_ucs = 0, sd_E = 0, sd_nu = 0;
  double e_ucs = NAN, e_E = NAN, e_nu = NAN, worst = NAN;
};

void knob_particles(const context& c) {
  const auto t0 = clock_type::now();
  std::vector<std::int64_t> counts = {1000, 2000, 4000, 9500};
  for (std::int64_t n = 19000; n <= c.opt.max_particles; n *= 2) counts.push_back(n);
  std::vector<outcome> runs;
  std::vector<count_summary> sums;
  for (const std::int64_t n : counts) {
    if (n > c.opt.max_particles) continue;
    const std::int64_t seeds = n > 9500 ? std::min<std::int64_t>(2, c.opt.seeds) : c.opt.seeds;
    count_summary cs;
    cs.count = n;
    std::vector<double> u, e, v;
    for (std::int64_t seed = 1; seed <= seeds; ++seed) {
      setting s;
      s.knob = "particles";
      s.particles = n;
      s.seed = seed;
      s.value = static_cast<double>(n);
      s.label = "n=" + std::to_string(n) + "_seed=" + std::to_string(seed);
      runs.push_back(run_ucs(s));
      report(runs.back());
      const auto& o = runs.back();
      cs.particles += static_cast<double>(o.particles);
      cs.wall += o.wall_s;
      cs.cpu += o.cpu_s;
      if (std::isfinite(o.ucs)) u.push_back(o.ucs);
      if (std::isfinite(o.E)) e.push_back(o.E);
      if (std::isfinite(o.nu)) v.push_back(o.nu);
    }
    cs.runs = static_cast<std::size_t>(seeds);
    cs.particles /= static_cast<double>(seeds);
    cs.wall /= static_cast<double>(seeds);
    cs.cpu /= static_cast<double>(seeds);
    const auto mean_sd = [](const std::vector<double>& x, double& m, double& sd) {
      m = sd = NAN;
      if (x.empty()) return;
      m = 0;
      for (double q : x) m += q / static_cast<double>(x.size());
      if (x.size() < 2) return;
      double s2 = 0;
      for (double q : x) s2 += (q - m) * (q - m);
      sd = std::sqrt(s2 / static_cast<double>(x.size() - 1));
    };
    mean_sd(u, cs.ucs, cs.sd_ucs);
    mean_sd(e, cs.E, cs.sd_E);
    mean_sd(v, cs.nu, cs.sd_nu);
    sums.push_back(cs);
  }
  const count_summary& ref = sums.back();
  for (auto& cs : sums) {
    cs.e_ucs = err_pct(cs.ucs, ref.ucs);
    cs.e_E = err_pct(cs.E, ref.E);
    cs.e_nu = err_pct(cs.nu, ref.nu);
    cs.worst = worst({cs.e_ucs, cs.e_E, cs.e_nu});
  }
  // Each run against the reference count's means.
  for (auto& o : runs) {
    o.e_ucs = err_pct(o.ucs, ref.ucs);
    o.e_E = err_pct(o.E, ref.E);
    o.e_nu = err_pct(o.nu, ref.nu);
    o.worst_error = worst({o.e_ucs, o.e_E, o.e_nu});
  }
  std::string rcsv = ucs_csv_header;
  for (const auto& o : runs) rcsv += ucs_csv_row(o, o.s.particles == ref.count);
  io::write_file_atomically(c.out / "particles_runs.csv", rcsv);
  std::string csv =
      "knob,label,count,seeds,particles_mean,wall_s,cpu_s,ucs_MPa,ucs_sd_MPa,E_GPa,E_sd_GPa,nu,nu_"
      "sd,"
      "spread_ucs_pct,spread_E_pct,spread_nu_pct,err_ucs_pct,err_E_pct,err_nu_pct,"
      "worst_error_pct,reference\n";
  for (const auto& cs : sums)
    csv += "particles,n=" + std::to_string(cs.count) + "," + std::to_string(cs.count) + "," +
           std::to_string(cs.runs) + "," + fmt(cs.particles) + "," + fmt(cs.wall, "%.3f") + "," +
           fmt(cs.cpu, "%.3f") + "," + fmt(cs.ucs / 1e6) + "," + fmt(cs.sd_ucs / 1e6) + "," +
           fmt(cs.E / 1e9) + "," + fmt(cs.sd_E / 1e9) + "," + fmt(cs.nu) + "," + fmt(cs.sd_nu) +
           "," + fmt(100 * cs.sd_ucs / cs.ucs) + "," + fmt(100 * cs.sd_E / cs.E) + "," +
           fmt(100 * cs.sd_nu / cs.nu) + "," + fmt(cs.e_ucs) + "," + fmt(cs.e_E) + "," +
           fmt(cs.e_nu) + "," + fmt(cs.worst) + "," + (&cs == &ref ? "1" : "0") + "\n";
  io::write_file_atomically(c.out / "particles.csv", csv);
  io::json j = io::json::object();
  json_meta(j, c, "particles", seconds_since(t0));
  j["reference"] = "n=" + std::to_string(ref.count) + " (mean over its seeds)";
  io::json list = io::json::array();
  for (const auto& cs : sums) {
    io::json e = io::json::object();
    e["count"] = cs.count;
    e["seeds"] = cs.runs;
    json_number(e, "particles_mean", cs.particles);
    json_number(e, "wall_s_mean", cs.wall);
    json_number(e, "cpu_s_mean", cs.cpu);
    json_number(e, "ucs_MPa", cs.ucs / 1e6);
    json_number(e, "ucs_sd_MPa", cs.sd_ucs / 1e6);
    json_number(e, "E_GPa", cs.E / 1e9);
    json_number(e, "E_sd_GPa", cs.sd_E / 1e9);
    json_number(e, "nu", cs.nu);
    json_number(e, "nu_sd", cs.sd_nu);
    json_number(e, "err_ucs_pct", cs.e_ucs);
    json_number(e, "err_E_pct", cs.e_E);
    json_number(e, "err_nu_pct", cs.e_nu);
    list.push_back(std::move(e));
  }
  j["counts"] = std::move(list);
  io::write_json_file(c.out / "particles.json", j);

  std::vector<io::xy_series> s(6);
  const char* names[3] = {"UCS", "E", "nu"};
  for (int k = 0; k < 3; ++k) {
    s[k].name = std::string(names[k]) + ": |mean - reference mean|";
    s[k + 3].name = std::string(names[k]) + ": spread over seeds (sd / mean)";
    s[k].markers = s[k + 3].markers = true;
    s[k + 3].dashed = true;
    s[k + 3].colour = io::detail::svg::palette[k];
    s[k].colour = io::detail::svg::palette[k];
  }
  for (const auto& cs : sums) {
    const double e[3] = {cs.e_ucs, cs.e_E, cs.e_nu};
    const double sp[3] = {100 * cs.sd_ucs / cs.ucs, 100 * cs.sd_E / cs.E, 100 * cs.sd_nu / cs.nu};
    for (int k = 0; k < 3; ++k) {
      s[k].x.push_back(cs.particles);
      s[k].y.push_back(std::isfinite(e[k]) ? std::max(std::abs(e[k]), 1e-2) : NAN);
      s[k + 3].x.push_back(cs.particles);
      s[k + 3].y.push_back(sp[k]);
    }
  }
  io::xy_plot plot;
  plot.title = "particle count (reference: n = " + std::to_string(ref.count) + ")";
  plot.x_label = "particles";
  plot.y_label = "%, floor 0.01";
  plot.log_x = plot.log_y = true;
  write_svg(c, "accuracy-particles.svg", s, plot);
}

void knob_radial(const context& c) {
  const auto t0 = clock_type::now();
  std::vector<setting> ladder;
  const auto rollback = [&](std::int64_t n, double tol, const std::string& group) {
    setting s = base(c, "radial");
    s.control = "rollback";
    s.interval = n;
    s.tolerance = tol;
    s.label = group + ":rollback_n=" + std::to_string(n) + "_tol=" + fmt(100 * tol) + "%";
    s.value = group == "interval" ? static_cast<double>(n) : tol;
    ladder.push_back(s);
  };
  // Shorter intervals are not more accurate: below the time a stress wave needs to cross the
  // specimen the radial strain barely answers within an interval, and the secant search drives
  // the platen to its speed limit (the 250- and 500-step runs show it).
  rollback(1000, 0.01, "tolerance");
  for (std::int64_t n : {250, 500, 1000, 2000, 4000}) rollback(n, 0.05, "interval");
  for (double tol : {0.02, 0.1}) rollback(1000, tol, "tolerance");
  // The first trial's rule (1000 steps, 5%): memory 0 with correction 1 is the dead-beat rule
  // (control/rollback.hpp); the library's default (0.75, 0.3) is the interval:n=1000 run.
  for (const auto& [m, k] : {std::pair{0.0, 1.0}, {0.5, 0.5}, {0.9, 0.15}}) {
    rollback(1000, 0.05, "first_trial");
    auto& s = ladder.back();
    s.response_memory = m;
    s.correction = s.value = k;
    s.label = "first_trial:rollback_memory=" + fmt(m) + "_correction=" + fmt(k);
  }
  for (double tau : {2e-4, 5e-4, 1e-3, 2e-3}) {
    setting s = base(c, "radial");
    s.control = "servo";
    s.servo_time = s.value = tau;
    s.label = "servo:tau=" + fmt(tau * 1e3) + "ms";
    ladder.push_back(s);
  }
  std::vector<outcome> runs;
  for (const auto& s : ladder) {
    runs.push_back(run_ucs(s));
    report(runs.back());
  }
  // Pre-peak against the axial-control reference, post-peak against the servo with the slowest
  // response (2 ms: the smoothest control, no reruns).
  runs.push_back(axial_reference(base(c, "radial")));
  const outcome& pre = runs.back();
  const outcome& post = *std::find_if(runs.begin(), runs.end(), [](const outcome& o) {
    return o.s.control == "servo" && o.s.servo_time == 2e-3;
  });
  for (auto& o : runs)
    if (&o != &pre) compare_radial(o, pre, post);
  compare(runs.back(), runs.back(), false);
  write_ucs_knob(c, "radial", runs, runs.size() - 1, seconds_since(t0));

  // Error against wall time, one series per ladder.
  std::vector<io::xy_series> s(4);
  s[0].name = "rollback, interval 250..4000 steps (5%)";
  s[1].name = "rollback, tolerance 1..10% (1000 steps)";
  s[2].name = "PI servo, tau 0.2..2 ms";
  s[3].name = "rollback, first trial's memory and correction (1000 steps, 5%)";
  for (auto& q : s) q.markers = true;
  for (const auto& o : runs) {
    const std::string g = o.s.label.substr(0, o.s.label.find(':'));
    if (g != "interval" && g != "tolerance" && g != "servo" && g != "first_trial") continue;
    const int k = g == "interval" ? 0 : g == "tolerance" ? 1 : g == "servo" ? 2 : 3;
    const double y = std::isfinite(o.worst_error) ? std::max(o.worst_error, 1e-3) : NAN;
    s[k].x.push_back(o.cpu_s);
    s[k].y.push_back(y);
    if (k == 0 && o.s.interval == 1000) {
      s[1].x.push_back(o.cpu_s), s[1].y.push_back(y);
      s[3].x.push_back(o.cpu_s), s[3].y.push_back(y);
    }
  }
  for (auto& q : s) {  // in order of cost
    std::vector<std::pair<double, double>> v;
    for (std::size_t k = 0; k < q.x.size(); ++k) v.emplace_back(q.x[k], q.y[k]);
    std::sort(v.begin(), v.end());
    for (std::size_t k = 0; k < v.size(); ++k) q.x[k] = v[k].first, q.y[k] = v[k].second;
  }
  io::xy_plot plot;
  plot.title = "radial control, " + std::to_string(runs.front().particles) + " disks";
  plot.x_label = "CPU time of the run, s";
  plot.y_label = "worst |error|: UCS, E, nu (vs axial), post-peak (vs servo 2 ms), %";
  plot.log_x = plot.log_y = true;
  write_svg(c, "accuracy-radial.svg", s, plot);

  // The curves: all of them in radial_curves.csv, a few in the plot.
  write_curves(c.out / "radial_curves.csv", runs);
  std::vector<io::xy_series> cs;
  for (const auto& o : runs) {
    const auto& l = o.s.label;
    const bool shown =
        &o == &runs.front() || (o.s.control == "rollback" && o.s.tolerance == 0.1) ||
        (o.s.control == "rollback" && o.s.interval == 4000) ||
        (o.s.control == "servo" && (o.s.servo_time == 2e-4 || o.s.servo_time == 2e-3));
    if (!shown) continue;
    io::xy_series q;
    q.name = l.substr(l.find(':') + 1) + (&o == &post ? " (post-peak reference)" : "");
    for (const auto& p : o.curve) {
      q.x.push_back(100 * p.axial_strain);
      q.y.push_back(p.axial_stress / 1e6);
    }
    q.dashed = o.s.control == "servo";
    cs.push_back(std::move(q));
  }
  io::xy_plot cp;
  cp.title = "radial control: curves (" + std::to_string(runs.front().particles) +
             " particles; all in radial_curves.csv)";
  cp.x_label = "axial strain, %";
  cp.y_label = "axial stress, MPa";
  cp.width = 900;
  cp.height = 620;
  write_svg(c, "accuracy-radial-curves.svg", cs, cp);
}

// ---- the integrator knob ---------------------------------------------------------------------

using elastic_damped =
    model<bond::timoshenko_beam, contact::hertz_line<contact::frictionless>,
          damping::critical_viscous<>, integrate::leapfrog, observe::no_crack_log>;
using elastic_free = model<bond::timoshenko_beam, contact::hertz_line<contact::frictionless>,
                           damping::none, integrate::leapfrog, observe::no_crack_log>;

template <class M>
laws<M> elastic_laws(const lab::paper_parameters& p) {
  laws<M> law;
  law.bond.youngs_modulus = p.youngs_GPa * 1e9;
  law.bond.poissons_ratio = p.poisson;
  law.bond.tensile_strength = law.bond.shear_strength = 1e30;  // the adapter does not break bonds
  law.contact.youngs_modulus = p.youngs_GPa * 1e9;
  law.contact.poissons_ratio = p.poisson;
  if constexpr (M::damper::viscous) law.damper.ratio = p.damping_ratio;
  return law;
}

struct integrator_row {
  std::string scene, stepper;
  double fraction = 0, dt = 0, wall_s = 0, cpu_s = 0;
  std::uint64_t steps = 0;
  bool stable = true;
  // scene a: stress at the end, secant E and nu between T/5 and T; scene b: positions at T.
  double stress = NAN, E = NAN, nu = NAN;
  coor q;  // scene b: positions at T
  double e_stress = NAN, e_E = NAN, e_nu = NAN, e_curve = NAN, e_pos = NAN, worst_error = NAN;
  std::vector<double> curve;  // scene a: stress at the recording times
  double drift = NAN;         // scene b: relative error of the total energy at T (adapter steppers)
};

/// Scene (a): the specimen of the other knobs with unbreakable bonds and frictionless contacts,
/// critically damped, the top platen at 0.1 m/s to an axial strain of 0.05%, recorded at 100
/// equal times. The step of a run is the recording interval over the smallest whole number of
/// steps that keeps it below fraction x the leapfrog's stable bound.
template <class Run>
integrator_row elastic_run(const context& c, const std::string& stepper, double fraction,
                           Run&& advance) {
  lab::paper_parameters p;
  p.particles = c.opt.particles;
  p.seed = c.opt.seed;
  const lab::specimen_options so = p.make_specimen();
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  auto test = lab::make_compression_test<elastic_damped>(pk.packing, so.width, so.height,
                                                         elastic_laws<elastic_damped>(p),
                                                         p.make_settings(), p.make_platen());
  const double bound = stable_time_step(test.sim).bound;
  const double v = 0.1, T = 5e-4 * so.height / v;
  const int records = 100;
  const double t_rec = T / records;
  const auto per = static_cast<std::uint64_t>(std::ceil(t_rec / (fraction * bound)));
  integrator_row row;
  row.scene = "damped_loading";
  row.stepper = stepper;
  row.fraction = fraction;
  row.dt = t_rec / static_cast<double>(per);
  test.sim.dt = row.dt;
  test.rig.set_platen_velocity(test.sim, v);
  test.rig.curve.clear();
  const auto t0 = clock_type::now();
  const double c0 = cpu_seconds();
  std::vector<measure::curve_point> pts;
  try {
    for (int k = 0; k < records; ++k) {
      advance(test.sim, test.rig, row.dt, per);
      pts.push_back(test.rig.point(test.sim));
      if (!std::isfinite(pts.back().axial_stress) || std::abs(pts.back().axial_stress) > 1e12)
        throw instability_error("stress diverged");
    }
  } catch (const instability_error&) {
    row.stable = false;
  }
  row.wall_s = seconds_since(t0);
  row.cpu_s = cpu_seconds() - c0;
  row.steps = test.sim.st.step;
  if (row.stable) {
    const auto& a = pts[records / 5 - 1];
    const auto& b = pts.back();
    row.stress = b.axial_stress;
    row.E = (b.axial_stress - a.axial_stress) / (b.axial_strain - a.axial_strain);
    row.nu = -(b.radial_strain - a.radial_strain) / (b.axial_strain - a.axial_strain);
    for (const auto& q : pts) row.curve.push_back(q.axial_stress);
  }
  return row;
}

/// Scene (b): the same specimen, undamped, platens at rest, set vibrating by an initial
/// velocity field (a squeeze v_y = -v0 (2 (y - y_min) / H - 1), v0 = 0.05 m/s, plus a random
/// part of 0.02 m/s in both directions, seeded) and integrated to a fixed time T (1000 steps at
/// 0.8 of the bound); the error is the RMS distance of the positions at T from the reference
/// run's, over the RMS displacement of the reference.
template <class Run>
integrator_row free_run(const context& c, const std::string& stepper, double fraction,
                        Run&& advance) {
  lab::paper_parameters p;
  p.particles = c.opt.particles;
  p.seed = c.opt.seed;
  const lab::specimen_options so = p.make_specimen();
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  auto test = lab::make_compression_test<elastic_free>(pk.packing, so.width, so.height,
                                                       elastic_laws<elastic_free>(p),
                                                       p.make_settings(), p.make_platen());
  auto& sim = test.sim;
  const double bound = stable_time_step(sim).bound;
  const double T = 1000 * 0.8 * bound;
  const auto steps = static_cast<std::uint64_t>(std::ceil(T / (fraction * bound)));
  integrator_row row;
  row.scene = "free_vibration";
  row.stepper = stepper;
  row.fraction = fraction;
  row.dt = T / static_cast<double>(steps);
  sim.dt = row.dt;
  auto& P = sim.st.particles;
  double ylo = INFINITY, yhi = -INFINITY;
  for (const auto& x : P.x) ylo = std::min(ylo, x.y()), yhi = std::max(yhi, x.y());
  std::uint64_t g = 12345;
  const auto uni = [&] {  // splitmix64, uniform in [-1, 1)
    std::uint64_t z = (g += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return 2.0 * static_cast<double>(z >> 11) * 0x1.0p-53 - 1.0;
  };
  for (std::size_t i = 0; i < P.size(); ++i) {
    const double s = 2 * (P.x[i].y() - ylo) / (yhi - ylo) - 1;
    P.v[i] = vec2(0.02 * uni(), -0.05 * s + 0.02 * uni());
  }
  const coor x0 = [&] {
    coor q;
    for (const auto& x : P.x) q.push_back(x.x()), q.push_back(x.y());
    return q;
  }();
  const auto energy = [&] { return kinetic_energy(sim) + bond_energy(sim) + contact_energy(sim); };
  const double e0 = energy();
  const auto t0 = clock_type::now();
  const double c0 = cpu_seconds();
  try {
    advance(sim, test.rig, row.dt, steps);
  } catch (const instability_error&) {
    row.stable = false;
  }
  row.wall_s = seconds_since(t0);
  row.cpu_s = cpu_seconds() - c0;
  row.steps = steps;
  for (const auto& x : P.x) {
    row.q.push_back(x.x());
    row.q.push_back(x.y());
    if (!x.allFinite() || (x - vec2(x0[row.q.size() - 2], x0[row.q.size() - 1])).norm() > 1e-3)
      row.stable = false;
  }
  if (row.stable && stepper != "leapfrog") row.drift = (energy() - e0) / e0;
  row.q.insert(row.q.end(), x0.begin(), x0.end());  // keep the start for the error's scale
  return row;
}

void knob_integrator(const context& c) {
  const auto t0 = clock_type::now();
  // Steppers of scene (a): the engine, and the adapter with explicit dashpots.
  const auto leapfrog_a = [](auto& sim, auto& rig, double, std::uint64_t n) {
    rig.advance(sim, n);
  };
  const auto odeint_a = [](auto stepper) {
    return [stepper](auto& sim, auto&, double dt, std::uint64_t n) {
      integrate::integrate_odeint(sim, stepper, dt, n);
    };
  };
  std::vector<integrator_row> a;
  const auto run_a = [&](const std::string& name, double f, auto&& adv) {
    a.push_back(elastic_run(c, name, f, adv));
    const auto& r = a.back();
    std::fprintf(stderr,
                 "[integrator] damped %-16s dt=%.4g x bound  %7.1f s  %s  stress %.4g MPa  E "
                 "%.4g GPa  nu %.4f  (load %s)\n",
                 name.c_str(), f, r.cpu_s, r.stable ? "stable" : "UNSTABLE", r.stress / 1e6,
                 r.E / 1e9, r.nu, load_average().c_str());
  };
  for (double f : {0.025, 0.05, 0.1, 0.2, 0.4, 0.8, 0.95}) run_a("leapfrog", f, leapfrog_a);
  for (double f : {0.0125, 0.025, 0.05, 0.1, 0.2})
    run_a("velocity_verlet", f, odeint_a(ode::velocity_verlet<coor>{}));
  for (double f : {0.025, 0.05, 0.1, 0.2})
    run_a("runge_kutta4", f, odeint_a(ode::runge_kutta4<coor>{}));
  // The reference: runge_kutta4 at its smallest step (4th order: converged far below the
  // others' errors); leapfrog at its smallest step shows the floor of the engine's own forms
  // (rate-form shear springs, semi-implicit dashpots) against the adapter's.
  const integrator_row& ra = *std::find_if(
      a.begin(), a.end(), [](const integrator_row& r) { return r.stepper == "runge_kutta4"; });
  for (auto& r : a) {
    if (!r.stable) continue;
    r.e_stress = err_pct(r.stress, ra.stress);
    r.e_E = err_pct(r.E, ra.E);
    r.e_nu = err_pct(r.nu, ra.nu);
    double s2 = 0;
    for (std::size_t k = 0; k < r.curve.size(); ++k) s2 += std::pow(r.curve[k] - ra.curve[k], 2);
    r.e_curve = 100 * std::sqrt(s2 / static_cast<double>(r.curve.size())) / std::abs(ra.stress);
    r.worst_error = worst({r.e_stress, r.e_E, r.e_nu});
  }

  // Scene (b): leapfrog, velocity Verlet and the 4th-order symplectic McLachlan stepper.
  const auto leapfrog_b = [](auto& sim, auto&, double, std::uint64_t n) { run(sim, n); };
  std::vector<integrator_row> b;
  const auto run_b = [&](const std::string& name, double f, auto&& adv) {
    b.push_back(free_run(c, name, f, adv));
    std::fprintf(stderr, "[integrator] free   %-16s dt=%.4g x bound  %7.1f s  %s  (load %s)\n",
                 name.c_str(), f, b.back().cpu_s, b.back().stable ? "stable" : "UNSTABLE",
                 load_average().c_str());
  };
  run_b("mclachlan", 0.05, odeint_a(ode::symplectic_rkn_sb3a_mclachlan<coor>{}));  // reference
  for (double f : {0.1, 0.2, 0.4, 0.8, 1.0, 1.5})
    run_b("mclachlan", f, odeint_a(ode::symplectic_rkn_sb3a_mclachlan<coor>{}));
  for (double f : {0.05, 0.1, 0.2, 0.4, 0.8, 0.95}) run_b("leapfrog", f, leapfrog_b);
  for (double f : {0.05, 0.1, 0.2, 0.4, 0.8, 0.95})
    run_b("velocity_verlet", f, odeint_a(ode::velocity_verlet<coor>{}));
  const integrator_row& rb = b.front();
  const std::size_t half = rb.q.size() / 2;
  double scale = 0;
  for (std::size_t k = 0; k < half; ++k) scale += std::pow(rb.q[k] - rb.q[half + k], 2);
  for (auto& r : b) {
    if (!r.stable) continue;
    double s2 = 0;
    for (std::size_t k = 0; k < half; ++k) s2 += std::pow(r.q[k] - rb.q[k], 2);
    r.e_pos = 100 * std::sqrt(s2 / scale);
    r.worst_error = r.e_pos;
  }

  const auto row_text = [](const integrator_row& r, bool ref) {
    return std::string("integrator,") + r.scene + ":" + r.stepper + "_dt=" + fmt(r.fraction) + "," +
           r.scene + "," + r.stepper + "," + fmt(r.fraction) + "," + fmt(r.dt) + "," +
           std::to_string(r.steps) + "," + fmt(r.wall_s, "%.3f") + "," + fmt(r.cpu_s, "%.3f") +
           "," + (r.stable ? "1" : "0") + "," + fmt(r.stress / 1e6) + "," + fmt(r.E / 1e9) + "," +
           fmt(r.nu) + "," + fmt(r.e_stress) + "," + fmt(r.e_E) + "," + fmt(r.e_nu) + "," +
           fmt(r.e_curve) + "," + fmt(r.e_pos) + "," + fmt(r.drift) + "," + fmt(r.worst_error) +
           "," + (ref ? "1" : "0") + "\n";
  };
  const std::string header =
      "knob,label,scene,stepper,time_step_fraction,dt_s,steps,wall_s,cpu_s,stable,stress_end_MPa,"
      "E_GPa,nu,err_stress_pct,err_E_pct,err_nu_pct,err_curve_rms_pct,err_position_pct,"
      "energy_error,worst_error_pct,reference\n";
  std::string csv = header;
  for (const auto& r : a) csv += row_text(r, &r == &ra);
  io::write_file_atomically(c.out / "integrator.csv", csv);
  std::string csvb = header;
  for (const auto& r : b) csvb += row_text(r, &r == &rb);
  io::write_file_atomically(c.out / "integrator_free.csv", csvb);
  io::json j = io::json::object();
  json_meta(j, c, "integrator", seconds_since(t0));
  j["particles"] = c.opt.particles;
  j["reference_damped"] = "runge_kutta4 dt=0.025 x bound";
  j["reference_free"] = "symplectic_rkn_sb3a_mclachlan dt=0.05 x bound";
  for (const auto* rows : {&a, &b}) {
    io::json list = io::json::array();
    for (const auto& r : *rows) {
      io::json e = io::json::object();
      e["stepper"] = r.stepper;
      e["time_step_fraction"] = r.fraction;
      e["dt_s"] = r.dt;
      e["steps"] = r.steps;
      e["wall_s"] = r.wall_s;
      e["cpu_s"] = r.cpu_s;
      e["stable"] = r.stable;
      json_number(e, "err_stress_pct", r.e_stress);
      json_number(e, "err_E_pct", r.e_E);
      json_number(e, "err_nu_pct", r.e_nu);
      json_number(e, "err_curve_rms_pct", r.e_curve);
      json_number(e, "err_position_pct", r.e_pos);
      json_number(e, "energy_error", r.drift);
      list.push_back(std::move(e));
    }
    j[rows == &a ? "damped_loading" : "free_vibration"] = std::move(list);
  }
  io::write_json_file(c.out / "integrator.json", j);

  const auto plot_rows = [&](const std::vector<integrator_row>& rows, const integrator_row& ref,
                             const std::string& file, const std::string& title,
                             const std::string& ylab) {
    std::vector<io::xy_series> s;
    for (const auto& r : rows) {
      if (&r == &ref) continue;
      auto it = std::find_if(s.begin(), s.end(), [&](auto& q) { return q.name == r.stepper; });
      if (it == s.end()) {
        s.push_back({});
        s.back().name = r.stepper;
        s.back().markers = true;
        it = s.end() - 1;
      }
      if (!r.stable) continue;
      it->x.push_back(r.cpu_s);
      it->y.push_back(std::max(r.worst_error, 1e-6));
    }
    for (auto& q : s) {  // sort by wall time
      std::vector<std::size_t> idx(q.x.size());
      for (std::size_t k = 0; k < idx.size(); ++k) idx[k] = k;
      std::sort(idx.begin(), idx.end(), [&](auto u, auto v) { return q.x[u] < q.x[v]; });
      io::xy_series t = q;
      for (std::size_t k = 0; k < idx.size(); ++k) t.x[k] = q.x[idx[k]], t.y[k] = q.y[idx[k]];
      q = t;
    }
    io::xy_plot plot;
    plot.title = title;
    plot.x_label = "CPU time of the run, s";
    plot.y_label = ylab;
    plot.log_x = plot.log_y = true;
    write_svg(c, file, s, plot);
  };
  plot_rows(a, ra, "accuracy-integrator.svg",
            "damped elastic loading, " + std::to_string(c.opt.particles) + " disks",
            "worst |error| of stress, E, nu vs RK4 (dt 0.025 bound), %");
  plot_rows(b, rb, "accuracy-integrator-free.svg",
            "undamped free vibration, " + std::to_string(c.opt.particles) + " disks",
            "RMS position error vs McLachlan (dt 0.05 bound), %");
}

// ---- the summary plot ------------------------------------------------------------------------

/// Worst error against wall time, one curve per knob, from every knob CSV in the directory.
void summary_plot(const context& c) {
  std::vector<io::xy_series> s;
  for (const std::string knob :
       {"time_step", "rate", "radial_rate", "density", "particles", "integrator", "radial"}) {
    std::ifstream in(c.out / (knob + ".csv"));
    if (!in) continue;
    std::string line;
    std::getline(in, line);
    std::vector<std::string> head;
    {
      std::stringstream ss(line);
      std::string f;
      while (std::getline(ss, f, ',')) head.push_back(f);
    }
    const auto col = [&](const std::string& n) {
      return static_cast<std::size_t>(std::find(head.begin(), head.end(), n) - head.begin());
    };
    const std::size_t cw = col("cpu_s"), ce = col("worst_error_pct"), cl = col("label"),
                      cr = col("reference");
    io::xy_series q;
    q.name = knob;
    q.markers = true;
    std::vector<std::pair<double, double>> pts;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ss(line);
      std::string x;
      while (std::getline(ss, x, ',')) f.push_back(x);
      if (f.size() != head.size() || f[cr] == "1") continue;  // the reference: 0 by definition
      // The integrator knob: its leapfrog ladder only (the other steppers have their own plot).
      if (knob == "integrator" && f[cl].find("leapfrog") == std::string::npos) continue;
      const double w = std::atof(f[cw].c_str()), e = std::atof(f[ce].c_str());
      if (f[ce] == "nan") continue;
      pts.emplace_back(w, std::max(e, 1e-3));
    }
    std::sort(pts.begin(), pts.end());
    for (const auto& [w, e] : pts) q.x.push_back(w), q.y.push_back(e);
    if (!q.x.empty()) s.push_back(std::move(q));
  }
  if (s.empty()) return;
  io::xy_plot plot;
  plot.title = "accuracy against cost, every knob (" + std::to_string(c.opt.particles) +
               " disks but 'particles')";
  plot.x_label = "CPU time of a run, s (one thread)";
  plot.y_label = "worst |error| against the knob's reference, %";
  plot.log_x = plot.log_y = true;
  plot.width = 820;
  plot.height = 540;
  write_svg(c, "accuracy-error-vs-time.svg", s, plot);
}

int run_program(const program_options& opt) {
  context c;
  c.opt = opt;
  c.out = io::make_output_directory(opt.out);
  c.started = now_text();
  std::fprintf(stderr, "accuracy_cost: knob %s, %lld particles, out %s, load %s\n",
               opt.knob.c_str(), static_cast<long long>(opt.particles), opt.out.c_str(),
               load_average().c_str());
  const auto want = [&](const char* k) { return opt.knob == "all" || opt.knob == k; };
  if (want("time_step")) knob_time_step(c);
  if (want("rate")) knob_rate(c, false);
  if (want("radial_rate")) knob_rate(c, true);
  if (want("density")) knob_density(c);
  if (want("particles")) knob_particles(c);
  if (want("integrator")) knob_integrator(c);
  if (want("radial")) knob_radial(c);
  if (want("floor")) knob_floor(c);
  summary_plot(c);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return io::guarded_main("accuracy_cost", [&] {
    program_options p;
    if (!make_options(p).parse(argc, argv, std::cout)) return 0;
    return run_program(p);
  });
}
