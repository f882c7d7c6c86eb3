// fall_study: how fast the specimen collapses by itself after the peak, with nothing driving it
// (docs/accuracy-cost.md, "Following the post-peak fall"; scripts/fall_study.sh runs it).
//
// The paper's compression test (lab::run_paper_ucs, Table 2 parameters from the flags) is loaded
// under axial strain control at --platen_velocity to 50% of the peak; then the same test is run
// again, step for step the same, up to the first recorded point after the peak with the stress
// below --hold_fraction x the peak (so that a crack burst before the peak that drops the stress
// as much is passed by), and from there the top platen is held still (zero speed) and the
// specimen is stepped until the stress is below --end_fraction x the peak, or --max_hold_steps
// steps have gone by. The curve is recorded every --record_every steps (the axial control's
// interval too).
//
// stdout: one line of `key=value` pairs: the packing, the time step, four P-wave transits of the
// specimen height, the peak, the step and stress at the hold, and the steps from the last point
// above 95% of the peak to the first below 90%, 75%, 60% and 50% (-1: not reached), the fall's
// recorded points between 95% and 50% and its largest drop and rise (measure::describe_fall),
// and the bonds broken by the peak, by the hold and by the end, with the steps from the hold to
// the last recorded point where more broke. --hold_velocity < 0 backs the platen off from the
// hold instead of holding it: whether unloading the specimen stops the cracking, and how soon.
// `--curve FILE` writes the recorded curve of the second pass, or of --mode control's run (step,
// time_s, axial_strain, radial_strain, axial_stress_MPa, platen_velocity_m_s, cracks,
// ae_energy_J_m); `--intervals FILE` the accepted control intervals of --mode control and switch.
//
// --damping local replaces the paper's critical dashpots by Cundall's local damping
// (damping::local_cundall, --local_damping_alpha), in every mode: how a damping that does not
// act on the relative velocities of a pair changes the collapse. --mode control --trials FILE
// writes every trial of the rollback (the interval's start, the trial, its platen rate, its end
// error over the tolerance's scale, the stress and the cracks at its end): how the radial strain
// at an interval's end answers the platen rate. --bond_strength_weibull M scatters the bonds'
// strengths (bond::weibull_strength over the paper's bond: each bond's sigma_c and tau_c times
// one factor of a Weibull law of modulus M and mean 1, --bond_strength_seed), in every mode:
// whether a heterogeneous specimen fails in smaller bursts. --bond_softening R makes every bond
// soften instead of snapping (bond::linear_softening over the paper's bond: the load falls linearly
// from the strength to zero over R times the deformation at the strength), in every mode: whether
// bonds that dissipate a finite work as they break let the control follow the fall. --mode control
// --feedback rows_mean|rows_largest holds, instead of the paper's single radial gauge at
// mid-height, the mean or the largest widening of --feedback_rows radial gauges between edge
// particles spread over the height (control::lateral_rows): whether a feedback that sees a band
// forming anywhere lets the rollback follow the fall. --mode control --sliding_lookback N judges
// the feedback every --sliding_check_every steps instead of at each interval's end and, on a
// miss, goes back --sliding_first_lookback steps (doubled up to N where no rate passes) to search
// one rate from there (control::sliding_rollback, with paper_ucs's settings otherwise): whether
// the paper's every-step check with a shorter way back follows the fall. --bond_tension fibre and
// --bond_shear_friction MU put the Brazilian test's bond variants (bond::timoshenko_beam_fibre,
// bond::timoshenko_beam_coulomb) on the specimen, and --mode axial runs the axial pass alone and
// prints its UCS, E and nu: what those criteria do to the compression test. --mode control
// --feedback okubo puts Okubo's axial strain - alpha stress / E (control::okubo) on the paper's
// rollback in place of the radial strain: whether a feedback that falls back when the platen
// unloads lets the rollback follow the fall. --loading_fall_interval N and
// --loading_fall_rate_factor F change the rollback's interval and its target's rate once the
// stress has fallen below --loading_fall_fraction x its running peak (a slower rate after the
// peak, as laboratories do). --mode switch --switch_to ae hands the platen at the hold, after
// --switch_after steps held still, to paper_ucs's AE-energy servo (--loading_ae_rate,
// --loading_servo_time, --servo_interval): whether a feedback that rises with the breaks holds the
// fall where the specimen stands past its peak; --switch_to ae_rollback puts the same AE energy
// on the paper's rollback (trials from a checkpoint instead of a servo's continuous updates).
// --bond_breakage_delay T makes every bond break only once it has spent T seconds over its
// strength (bond::delayed_breakage over the paper's bond), in every mode: whether cracks that
// wait for the platen let a control follow the fall. --ramp_steps N takes the rollback's platen
// speed linearly from one accepted rate to the next trial's (control::rollback::ramp_steps).

#include <rockdem/bond/criteria.hpp>
#include <rockdem/bond/delayed_breakage.hpp>
#include <rockdem/bond/linear_softening.hpp>
#include <rockdem/bond/weibull_strength.hpp>
#include <rockdem/control/sliding_rollback.hpp>
#include <rockdem/damping/local_cundall.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/lab/paper_ucs.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace rockdem;

struct parameters {
  lab::paper_parameters model;
  std::string mode = "hold";
  std::string intervals;  // --intervals: the accepted control intervals, CSV (empty: not)
  std::int64_t servo_interval = 50;  // --switch_to ae: steps between the servo's updates
  std::int64_t switch_after = 0;     // --mode switch: steps held still before the switch
  std::string switch_to = "radial";  // --mode switch: the control from the hold on
  lab::loading_options loading;      // --mode control: the run; hold: platen_velocity, record_every
  double platen_velocity = 0.05;     // m/s, axial control up to the hold
  double hold_fraction = 0.975;      // hold once the stress is below this x peak after the peak
  double hold_velocity = 0;          // m/s, the platen's speed from there on (< 0: backing off)
  double end_fraction = 0.48;        // stop holding once the stress is below this x peak
  std::int64_t record_every = 50;
  std::int64_t max_hold_steps = 400'000;
  std::string curve;                // empty: not written
  std::string damping = "viscous";  // or "local"
  double local_damping_alpha = 0.7;
  double bond_strength_weibull = 0;  // Weibull modulus of the strength scatter; 0: none
  std::int64_t bond_strength_seed = 0;
  double bond_softening = 0;  // softening ratio of the bonds (bond::linear_softening); 0: brittle
  double bond_breakage_delay = 0;  // s over strength before a bond breaks (bond::delayed_breakage)
  std::string bond_tension = "paper";  // or "fibre": bond::timoshenko_beam_fibre's tension
  double bond_shear_friction = 0;      // > 0: bond::timoshenko_beam_coulomb over that tension
  std::string trials;  // --mode control: the rollback's trials to this CSV file (empty: not)
  std::int64_t gauge_min_bonds = 0;  // gauges on the nearest disks with this many bonds (0: any)
  std::string feedback = "gauge";    // --mode control: gauge, rows_mean, rows_largest or okubo
  std::int64_t feedback_rows = 9;
  std::int64_t sliding_lookback = 0;  // --mode control: control::sliding_rollback's; 0: rollback
  std::int64_t sliding_check_every = 50;
  std::int64_t sliding_first_lookback = 200;
  std::int64_t sliding_max_reruns = 12;
  std::int64_t fall_interval = 0;  // --mode control: the rollback's interval from the fall on
  double fall_fraction = 0.97;     // the fall: the stress below this x its running peak
  double fall_min_peak_MPa = 50;   // ... once that peak is above this
  std::int64_t ramp_steps = 0;     // the rollback's control::rollback::ramp_steps
  double fall_rate_factor = 1;     // --mode control: the target's rate x this from the fall on
};

io::options make_options(parameters& p) {
  io::options o("fall_study",
                "The specimen's own collapse after the peak: axial strain control up to a stress "
                "below --hold_fraction x the peak on the way down (found by a first run to 50% of "
                "the peak), then the top platen held still until the stress is below "
                "--end_fraction x the peak. --mode control: one run of the radial control "
                "(rollback) and its fall as measure::classify reads it. --mode axial: the axial "
                "run alone, its UCS, E and nu.");
  p.model.add_to(o);
  o.real("platen_velocity", p.platen_velocity, 0, 100, "axial control platen speed, m/s", true)
      .real("hold_fraction", p.hold_fraction, 0, 1,
            "hold the platen once the stress is below this x peak after the peak", true)
      .real("hold_velocity", p.hold_velocity, -100, 100,
            "platen speed from the hold on, m/s, positive compressing (0: held still; < 0: "
            "backing off at that speed, to see whether unloading stops the cracking)")
      .real("end_fraction", p.end_fraction, 0, 1, "stop once the stress is below this x peak", true)
      .integer("record_every", p.record_every, 1, 100'000,
               "steps between curve points (and between the axial control's calls)")
      .integer("max_hold_steps", p.max_hold_steps, 1, 1'000'000'000,
               "most steps with the platen held")
      .text("curve", p.curve, "write the recorded curve to this CSV file (optional)")
      .text("intervals", p.intervals,
            "--mode control, switch: write the accepted control intervals to this CSV file "
            "(end_step, error_over_scale, out_of_tolerance; optional)")
      .choice("damping", p.damping, {"viscous", "local"},
              "viscous: the paper's critical dashpots at --damping_ratio; local: Cundall's local "
              "damping at --local_damping_alpha instead (--damping_ratio unused)")
      .real("local_damping_alpha", p.local_damping_alpha, 0, 1,
            "--damping local: each force and torque component reduced by alpha |F| against the "
            "velocity")
      .real("bond_strength_weibull", p.bond_strength_weibull, 0, 1000,
            "Weibull modulus m of the bonds' strengths: each bond's sigma_c and tau_c times one "
            "factor of mean 1 (coefficient of variation 0.52 at m = 2, 0.23 at 5, 0.12 at 10); "
            "0: every bond at the paper's strengths")
      .integer("bond_strength_seed", p.bond_strength_seed, 0, 1'000'000'000,
               "--bond_strength_weibull: redraws the factors on the same packing")
      .real("bond_breakage_delay", p.bond_breakage_delay, 0, 1,
            "s a bond spends over its strength, carrying its load, before it breaks "
            "(bond::delayed_breakage over the paper's bond: a platen that unloads it sooner saves "
            "it); 0: the paper's bonds, broken at the step")
      .real("bond_softening", p.bond_softening, 0, 1000,
            "softening ratio R of the bonds: past its strength a bond's load falls linearly to "
            "zero over R times the deformation at the strength, and it breaks there "
            "(bond::linear_softening); 0: the paper's brittle bonds")
      .choice("bond_tension", p.bond_tension, {"paper", "fibre"},
              "the bonds' tensile stress: paper, eq 13's F_n / D; fibre, the beam's extreme fibre "
              "F_n / D - 6 |M| / D^2 (bond::timoshenko_beam_fibre, a variant)")
      .real("bond_shear_friction", p.bond_shear_friction, 0, 10,
            "mu of a Coulomb shear strength tau_c + mu max(sigma, 0), sigma compressive, over "
            "--bond_tension's tension (bond::timoshenko_beam_coulomb, a variant); 0: tau_c")
      .integer("gauge_min_bonds", p.gauge_min_bonds, 0, 12,
               "place each gauge on the nearest disk with at least this many bonds (0: the "
               "nearest disk, as the paper; measure::well_bonded)")
      .choice("feedback", p.feedback, {"gauge", "rows_mean", "rows_largest", "okubo"},
              "--mode control: what the rollback holds on its ramp: gauge, the paper's radial "
              "gauge at mid-height; rows_mean / rows_largest, the mean / the largest widening of "
              "--feedback_rows radial gauges between the edge particles spread over the height "
              "(control::lateral_rows, a variant); okubo, Okubo's axial strain - alpha stress / E "
              "(E = 100 GPa, alpha --loading_okubo_alpha; control::okubo, a variant) at "
              "(1 - alpha) --loading_radial_strain_rate / 0.3")
      .integer("feedback_rows", p.feedback_rows, 1, 1000,
               "--feedback rows_*: the number of rows of edge gauges over the height")
      .integer("sliding_lookback", p.sliding_lookback, 0, 100'000'000,
               "--mode control: judge the feedback every --sliding_check_every steps and, on a "
               "miss, go back this many steps and search one rate from there "
               "(control::sliding_rollback, a reading of the paper's every-step check); 0: the "
               "paper's rollback judged at each interval's end (control::rollback)")
      .integer("sliding_check_every", p.sliding_check_every, 1, 100'000'000,
               "--sliding_lookback: steps between checks (divides the interval and the lookback)")
      .integer("sliding_first_lookback", p.sliding_first_lookback, 1, 100'000'000,
               "--sliding_lookback: steps back of a search's first trials (doubled, up to "
               "--sliding_lookback, where no rate passes)")
      .integer("sliding_max_reruns", p.sliding_max_reruns, 1, 1000,
               "--sliding_lookback: trials per lookback")
      .integer("loading_fall_interval", p.fall_interval, 0, 100'000'000,
               "--mode control (the rollback): steps between rate revisions once a recorded "
               "stress is below --loading_fall_fraction x the highest before it (0: the interval "
               "throughout); the start, where the target and its tolerance are small against the "
               "ringing of the feedback, keeps the longer interval")
      .real("loading_fall_fraction", p.fall_fraction, 0, 1,
            "--loading_fall_interval, --loading_fall_rate_factor: the stress, as a fraction of its "
            "running peak, below which the shorter interval and the slower target apply",
            true)
      .real("loading_fall_rate_factor", p.fall_rate_factor, 0, 1,
            "--mode control (the rollback): from the same point on (--loading_fall_fraction), "
            "the target's rate times this (a slower rate after the peak, as laboratories do; the "
            "target goes on from where it stands)",
            true)
      .integer("ramp_steps", p.ramp_steps, 0, 100'000'000,
               "the rollback (--mode control, --switch_to radial|okubo|ae_rollback): steps over "
               "which each trial's platen speed goes linearly from the last accepted one to its "
               "own (control::rollback::ramp_steps; 0: at once, the paper's)")
      .real("loading_fall_min_peak_MPa", p.fall_min_peak_MPa, 0, 1e6,
            "--loading_fall_interval, --loading_fall_rate_factor: the running peak must be above "
            "this for a fall to count "
            "(the stress rings below its running peak at the start)")
      .text("trials", p.trials,
            "--mode control: write every trial of the rollback to this CSV file (start_time_s, "
            "trial, platen_velocity_m_s, error_over_scale, axial_stress_MPa, cracks at the "
            "trial's end; optional)")
      .choice("mode", p.mode, {"hold", "control", "switch", "axial"},
              "hold: the platen held still after the peak; control: one paper_ucs run with "
              "the --loading_* options (lab::run_paper_ucs), its fall as classify reads it; "
              "switch: the control --switch_to from the hold on; axial: the axial run alone, "
              "its UCS, E and nu (section 3.1's secants)");
  o.choice("switch_to", p.switch_to, {"radial", "ae", "okubo", "ae_rollback"},
           "--mode switch: radial (the rollback, --loading_* options), okubo (the rollback on "
           "Okubo's variable, as --feedback okubo), ae (the AE-energy servo of paper_ucs "
           "--control ae at --loading_ae_rate) or ae_rollback (the paper's rollback on the "
           "cumulative AE energy, its target rising at --loading_ae_rate)");
  o.real("loading_radial_strain_rate", p.loading.radial_strain_rate, 0, 1e3,
         "--mode control: target radial strain rate, 1/s", true)
      .integer("loading_interval", p.loading.interval, 0, 100'000'000,
               "--mode control: steps between rate revisions (0: paper_ucs's rule)")
      .real("loading_tolerance", p.loading.tolerance, 0, 1, "--mode control: tolerance", true)
      .real("loading_max_velocity", p.loading.max_velocity, 0, 1000,
            "--mode control: platen speed limit, m/s", true)
      .real("loading_max_advance_velocity", p.loading.max_advance_velocity, 0, 1000,
            "--mode control: advance limit, m/s (0: paper_ucs's rule)")
      .integer("loading_record_every", p.loading.record_every, 1, 100'000'000,
               "--mode control: steps between curve points")
      .real("loading_response_memory", p.loading.response_memory, 0, 0.99,
            "--mode control: weight of the earlier intervals in the response that sets each "
            "interval's first platen rate (0: the latest interval alone)")
      .real("loading_correction", p.loading.correction, 0, 1,
            "--mode control: share of a lag at an interval's start that its trials make up (1: "
            "all of it)",
            true)
      .real("loading_okubo_alpha", p.loading.okubo_alpha, 0, 1,
            "--feedback okubo: alpha of the feedback axial strain - alpha stress / E")
      .real("loading_ae_rate", p.loading.ae_rate, 0, 1e6,
            "--mode switch --switch_to ae: target AE energy rate, J/m/s", true)
      .real("loading_servo_time", p.loading.servo_time, 0, 1,
            "--mode switch --switch_to ae: the servo's response time tau, s (kp = H / (4e4 J/m "
            "tau), ti = 4 tau)",
            true)
      .integer("switch_after", p.switch_after, 0, 1'000'000'000,
               "--mode switch: steps the platen is held still at the hold before the control "
               "takes over (its target counted from there)")
      .integer("servo_interval", p.servo_interval, 1, 100'000,
               "--mode switch --switch_to ae: steps between the servo's speed updates");
  return o;
}

/// The steps from point `from` to the first point after it with the stress below `x` x `peak`;
/// -1 when none was recorded.
long long steps_below(const std::vector<measure::curve_point>& c, std::size_t from, double peak,
                      double x) {
  for (std::size_t i = from; i < c.size(); ++i)
    if (c[i].axial_stress < x * peak) return static_cast<long long>(c[i].step - c[from].step);
  return -1;
}

/// The recorded curve to CSV file `path` (--curve).
void write_curve(const std::string& path, const std::vector<measure::curve_point>& c) {
  std::ostringstream s;
  s.precision(17);
  s << "step,time_s,axial_strain,radial_strain,axial_stress_MPa,platen_velocity_m_s,cracks,"
       "ae_energy_J_m\n";
  for (const auto& q : c)
    s << q.step << ',' << q.time << ',' << q.axial_strain << ',' << q.radial_strain << ','
      << q.axial_stress / 1e6 << ',' << q.platen_velocity << ','
      << q.tensile_cracks + q.shear_cracks << ',' << q.ae_energy << '\n';
  io::write_file_atomically(path, s.str());
}

/// The control intervals a run accepted (lab::rig::interval_log): the step at each one's end, its
/// end error over the controller's scale, and 1 where that is out of tolerance.
void write_intervals(const std::string& path, const std::vector<measure::control_interval>& log) {
  std::ostringstream s;
  s.precision(17);
  s << "end_step,error_over_scale,out_of_tolerance\n";
  for (const auto& i : log) s << i.end_step << ',' << i.error << ',' << i.out_of_tolerance << '\n';
  io::write_file_atomically(path, s.str());
}

/// The compression test of paper_ucs (lab::run_paper_ucs) with the laws `law`.
template <class M>
lab::compression_test<M> build_test(const parameters& p, const laws<M>& law,
                                    std::int64_t record_every) {
  const lab::specimen_options so = p.model.make_specimen();
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  auto t = lab::make_compression_test<M>(pk.packing, so.width, so.height, law,
                                         p.model.make_settings(), p.model.make_platen(),
                                         static_cast<std::uint64_t>(record_every), false);
  if (p.gauge_min_bonds > 0)  // before the first step: every strain is still zero
    t.rig.gauges = measure::place_gauges(t.sim.st.particles.x, 0.0, 0.0, so.width, so.height, 0.9,
                                         measure::well_bonded(pk.packing.x.size(), pk.packing.bonds,
                                                              static_cast<int>(p.gauge_min_bonds)));
  return t;
}

/// The stop criteria of lab::run_paper_ucs for loading options `l`.
lab::stop_options stop_of(const lab::loading_options& l) {
  lab::stop_options stop;
  stop.post_peak_fraction = l.stop_fraction;
  stop.max_axial_strain = l.max_axial_strain;
  return stop;
}

/// The paper's rollback (lab::radial_rollback's settings) on Okubo's variable, axial strain -
/// alpha stress / E with E = 100 GPa (--feedback okubo, --switch_to okubo), its target rising at
/// (1 - alpha) x the radial rate / 0.3. The variable grows at (1 - alpha E_specimen / E) times the
/// axial strain rate while the specimen is elastic (E_specimen near E here) and, past the peak,
/// with the inelastic strain alone; it falls back when the platen unloads the specimen elastically.
control::rollback<control::okubo> okubo_rollback(const parameters& p, double height, double dt) {
  const double alpha = p.loading.okubo_alpha;
  if (!(alpha < 1))
    throw parameter_error("loading_okubo_alpha = " + std::to_string(alpha) +
                          " with the okubo feedback; allowed range [0, 1)");
  auto c = lab::radial_rollback(p.loading, p.model, height, dt, control::okubo{alpha, 100e9});
  c.rate = (1 - alpha) * p.loading.radial_strain_rate / 0.3;
  return c;
}

/// The run of --mode control with the rollback `c` on test `t`.
template <class M, class Control>
int run_control_with(const parameters& p, lab::compression_test<M>& t, Control c) {
  if constexpr (requires { c.ramp_steps; })  // the rollback; run_control_as refuses the others
    c.ramp_steps = static_cast<std::uint64_t>(p.ramp_steps);
  auto& r = t.rig;
  std::ostringstream trials;
  trials.precision(10);
  trials << "start_time_s,trial,platen_velocity_m_s,error_over_scale,axial_stress_MPa,cracks\n";
  if (!p.trials.empty())
    c.on_trial = [&](double start, int trial, double v, double error) {
      const auto& q = r.curve.back();
      trials << start << ',' << trial << ',' << v << ',' << error << ',' << q.axial_stress / 1e6
             << ',' << q.tensile_cracks + q.shear_cracks << '\n';
    };
  std::string failure;
  lab::stop_reason why = lab::stop_reason::max_steps;
  // --loading_fall_interval, --loading_fall_rate_factor: from the first recorded stress below
  // fall_fraction x the running peak on, the rollback revises its rate at the shorter interval
  // and its target rises at the lower rate, going on from where it stands.
  double peak = 0;
  std::size_t seen = 0;
  bool falling = false, slowed = false;
  const auto after_the_peak = [&](const auto& sim, const auto& rig) {
    for (; !falling && seen < rig.curve.size(); ++seen) {
      const double sigma = rig.curve[seen].axial_stress;
      falling = peak > p.fall_min_peak_MPa * 1e6 && sigma < p.fall_fraction * peak;
      peak = std::max(peak, sigma);
    }
    if (!falling || slowed) return;
    slowed = true;
    if (p.fall_interval != 0) c.interval = static_cast<std::uint64_t>(p.fall_interval);
    if (p.fall_rate_factor != 1) {
      c.y0 = c.target(sim.st.time);
      c.t0 = sim.st.time;
      c.rate *= p.fall_rate_factor;
    }
  };
  try {
    why = lab::run_compression(t, c, stop_of(p.loading), after_the_peak);
  } catch (const control::control_error& e) {
    failure = e.what();
  }
  if (!p.trials.empty()) io::write_file_atomically(p.trials, trials.str());
  if (!p.curve.empty()) write_curve(p.curve, r.curve);
  if (!p.intervals.empty()) write_intervals(p.intervals, r.interval_log);
  const lab::ucs_results res = lab::analyse(r.curve, 0, r.interval_log);
  const auto& f = res.fall;
  std::printf(
      "seed=%lld damping=%s bond_strength_weibull=%g bond_softening=%g feedback=%s "
      "sliding_lookback=%lld fall_interval=%lld fall_rate_factor=%g particles=%zu steps=%llu "
      "ucs_MPa=%.3f stop=%s "
      "control_failure=%d reruns=%llu rerun_steps=%llu behaviour=%s "
      "fall_points=%zu fall_intervals=%zu fall_intervals_out_of_tolerance=%zu "
      "fall_max_drop_pct=%.2f fall_max_rise_pct=%.2f fall_retreat=%.4f fall_unloading=%.3f\n",
      static_cast<long long>(p.model.seed), p.damping.c_str(), p.bond_strength_weibull,
      p.bond_softening, p.feedback.c_str(), static_cast<long long>(p.sliding_lookback),
      static_cast<long long>(p.fall_interval), p.fall_rate_factor, t.sim.st.particles.size(),
      static_cast<unsigned long long>(t.sim.st.step), res.ucs / 1e6,
      failure.empty() ? lab::to_string(why) : "control_failure", failure.empty() ? 0 : 1,
      static_cast<unsigned long long>(r.reruns), static_cast<unsigned long long>(r.rerun_steps),
      measure::to_string(res.behaviour), f.points, f.intervals, f.intervals_out_of_tolerance,
      100 * f.max_drop, 100 * f.max_rise, f.retreat, f.unloading);
  if (!failure.empty()) std::fprintf(stderr, "%s\n", failure.c_str());
  return 0;
}

/// The rollback `c` as set, or with --sliding_lookback the same settings judged every
/// --sliding_check_every steps (control::sliding_rollback).
template <class M, class Feedback>
int run_control_as(const parameters& p, lab::compression_test<M>& t,
                   const control::rollback<Feedback>& c) {
  if (p.sliding_lookback == 0) return run_control_with(p, t, c);
  if (p.fall_interval != 0 || p.fall_rate_factor != 1 || p.ramp_steps != 0)
    throw parameter_error(
        "loading_fall_interval, loading_fall_rate_factor and ramp_steps apply to the rollback "
        "(sliding_lookback 0)");
  control::sliding_rollback<Feedback> s;
  s.feedback = c.feedback;
  s.rate = c.rate;
  s.interval = c.interval;
  s.check_every = static_cast<std::uint64_t>(p.sliding_check_every);
  s.lookback = static_cast<std::uint64_t>(p.sliding_lookback);
  s.first_lookback = static_cast<std::uint64_t>(p.sliding_first_lookback);
  s.tolerance = c.tolerance;
  s.max_reruns = static_cast<int>(p.sliding_max_reruns);
  s.max_velocity = c.max_velocity;
  s.max_advance_velocity = c.max_advance_velocity;
  s.initial_velocity = c.initial_velocity;
  s.response_memory = c.response_memory;
  s.correction = c.correction;
  return run_control_with(p, t, s);
}

/// --mode control: one run of the radial control (the rollback, as paper_ucs --control radial
/// runs it, on the paper's gauge or, with --feedback rows_*, on the edge gauges' rows) and its
/// fall; with --trials, every trial of the rollback.
template <class M>
int run_control(const parameters& p, const laws<M>& law) {
  auto t = build_test(p, law, p.loading.record_every);
  if (p.feedback == "gauge")
    return run_control_as(
        p, t, lab::radial_rollback(p.loading, p.model, p.model.height_mm * 1e-3, t.sim.dt));
  if (p.feedback == "okubo")
    return run_control_as(p, t, okubo_rollback(p, p.model.height_mm * 1e-3, t.sim.dt));
  const lab::specimen_options so = p.model.make_specimen();
  control::lateral_rows rows;
  rows.rows = measure::place_edge_gauges(t.sim.st.particles.x, 0.0, 0.0, so.width, so.height,
                                         static_cast<int>(p.feedback_rows));
  rows.largest = p.feedback == "rows_largest";
  return run_control_as(p, t, lab::radial_rollback(p.loading, p.model, so.height, t.sim.dt, rows));
}

template <class M>
int run_model(const parameters& p, const laws<M>& law) {
  if (p.mode == "control") return run_control(p, law);
  if (!(p.end_fraction < p.hold_fraction))
    throw parameter_error("end_fraction must be below hold_fraction");
  // Pass 1: the axial run to 50% of the peak (paper_ucs --control axial with the loading
  // defaults' stop criteria), for the peak and the step where the stress first falls below
  // hold_fraction x the peak after it (a crack burst before the peak that drops the stress by as
  // much is not the peak).
  control::axial_strain axial;
  axial.velocity = p.platen_velocity;
  axial.interval = static_cast<std::uint64_t>(p.record_every);
  auto first = build_test(p, law, p.record_every);
  lab::run_compression(first, axial, stop_of(lab::loading_options{}),
                       [](const auto&, const auto&) {});
  const auto& c1 = first.rig.curve;
  const std::size_t ip = measure::peak_index(c1);
  const double peak = c1[ip].axial_stress;
  if (p.mode == "axial") {
    const lab::ucs_results res = lab::analyse(c1);
    const double E = res.elastic ? res.elastic->youngs_modulus : NAN;
    const double nu = res.elastic ? res.elastic->poissons_ratio : NAN;
    std::printf(
        "particles=%zu seed=%lld bond_tension=%s bond_shear_friction=%g ucs_MPa=%.3f E_GPa=%.3f "
        "nu=%.4f tensile_cracks_at_peak=%llu shear_cracks_at_peak=%llu steps=%llu\n",
        first.sim.st.particles.size(), static_cast<long long>(p.model.seed), p.bond_tension.c_str(),
        p.bond_shear_friction, peak / 1e6, E / 1e9, nu,
        static_cast<unsigned long long>(c1[ip].tensile_cracks),
        static_cast<unsigned long long>(c1[ip].shear_cracks),
        static_cast<unsigned long long>(first.sim.st.step));
    return 0;
  }
  std::size_t ih = ip + 1;
  while (ih < c1.size() && !(c1[ih].axial_stress < p.hold_fraction * peak)) ++ih;
  if (ih == c1.size()) throw std::runtime_error("the axial run never fell below hold_fraction");
  // Pass 2: the same test (bit for bit the same steps) up to that step, then the platen held.
  const lab::specimen_options so = p.model.make_specimen();
  auto t = build_test(p, law, p.record_every);
  auto& sim = t.sim;
  auto& rig = t.rig;
  const std::size_t bonds = sim.st.bonds.size();
  axial.start(sim, rig);
  while (sim.st.step < c1[ih].step) axial.advance(sim, rig);
  const measure::curve_point held = rig.curve.back();
  if (held.step != c1[ih].step || held.axial_stress != c1[ih].axial_stress)
    throw std::runtime_error("the second pass does not repeat the first");
  const auto n = static_cast<std::uint64_t>(p.record_every);
  std::uint64_t hold_steps = 0;
  if (p.mode == "switch" && p.switch_after > 0) {
    // The platen held still for --switch_after steps first: the burst that starts at the peak
    // runs its course before the control takes over.
    rig.set_platen_velocity(sim, 0.0);
    while (hold_steps < static_cast<std::uint64_t>(p.switch_after)) {
      const std::uint64_t k = std::min(n, static_cast<std::uint64_t>(p.switch_after) - hold_steps);
      rig.advance(sim, k);
      hold_steps += k;
    }
  }
  if (p.mode == "switch" && p.switch_to == "ae") {
    // paper_ucs's AE servo (lab/paper_ucs.hpp): kp = H / (g tau), ti = 4 tau, g = 4e4 J/m.
    const double switch_stress = rig.curve.back().axial_stress;
    control::servo<control::ae_energy> c;
    c.rate = p.loading.ae_rate;
    c.kp = so.height / (4e4 * p.loading.servo_time);
    c.ti = 4 * p.loading.servo_time;
    c.interval = static_cast<std::uint64_t>(p.servo_interval);
    c.max_velocity = p.loading.max_velocity;
    c.start(sim, rig);
    while (rig.curve.back().axial_stress >= p.end_fraction * peak &&
           sim.st.step - held.step < static_cast<std::uint64_t>(p.max_hold_steps))
      c.advance(sim, rig);
    if (!p.curve.empty()) write_curve(p.curve, rig.curve);
    if (!p.intervals.empty()) write_intervals(p.intervals, rig.interval_log);
    const measure::post_peak_fall f = measure::describe_fall(rig.curve, {}, rig.interval_log);
    std::printf(
        "seed=%lld particles=%zu height_m=%.6g bond_breakage_delay=%g ae_rate=%g peak_MPa=%.3f "
        "hold_stress_pct=%.2f "
        "steps_run=%llu "
        "switch_after=%lld switch_stress_pct=%.2f end_stress_pct=%.2f ae_at_switch_J_m=%.4g "
        "ae_at_end_J_m=%.4g ae_target_at_end_J_m=%.4g "
        "fall_points=%zu fall_intervals=%zu fall_intervals_out_of_tolerance=%zu "
        "fall_max_drop_pct=%.2f fall_max_rise_pct=%.2f fall_retreat=%.4f fall_unloading=%.3f "
        "behaviour=%s\n",
        static_cast<long long>(p.model.seed), sim.st.particles.size(), so.height,
        p.bond_breakage_delay, c.rate, peak / 1e6, 100 * held.axial_stress / peak,
        static_cast<unsigned long long>(sim.st.step - held.step),
        static_cast<long long>(p.switch_after), 100 * switch_stress / peak,
        100 * rig.curve.back().axial_stress / peak, c.y0, sim.st.log.energy, c.target(sim.st.time),
        f.points, f.intervals, f.intervals_out_of_tolerance, 100 * f.max_drop, 100 * f.max_rise,
        f.retreat, f.unloading, measure::to_string(measure::classify(f, {})));
    return 0;
  }
  if (p.mode == "switch") {
    // The paper's rollback from the hold on, on the radial strain or on Okubo's variable, its
    // target rate counted from there.
    const auto run_switch = [&](auto c) {
      c.ramp_steps = static_cast<std::uint64_t>(p.ramp_steps);
      c.start(sim, rig);
      std::string failure;
      try {
        while (rig.curve.back().axial_stress >= p.end_fraction * peak &&
               sim.st.step - held.step < static_cast<std::uint64_t>(p.max_hold_steps))
          c.advance(sim, rig);
      } catch (const control::control_error& e) {
        failure = e.what();
      }
      if (!p.curve.empty()) write_curve(p.curve, rig.curve);
      if (!p.intervals.empty()) write_intervals(p.intervals, rig.interval_log);
      const std::uint64_t steps_run = sim.st.step - held.step;
      const measure::post_peak_fall f = measure::describe_fall(rig.curve, {}, rig.interval_log);
      const measure::behaviour b = measure::classify(f, {});
      std::printf(
          "seed=%lld particles=%zu switch_to=%s peak_MPa=%.3f hold_stress_pct=%.2f interval=%llu "
          "steps_run=%llu end_stress_pct=%.2f fall_points=%zu fall_intervals=%zu "
          "fall_intervals_out_of_tolerance=%zu fall_max_drop_pct=%.2f fall_max_rise_pct=%.2f "
          "fall_retreat=%.4f fall_unloading=%.3f misses=%llu behaviour=%s control_failure=%d\n",
          static_cast<long long>(p.model.seed), sim.st.particles.size(), p.switch_to.c_str(),
          peak / 1e6, 100 * held.axial_stress / peak, static_cast<unsigned long long>(c.interval),
          static_cast<unsigned long long>(steps_run), 100 * rig.curve.back().axial_stress / peak,
          f.points, f.intervals, f.intervals_out_of_tolerance, 100 * f.max_drop, 100 * f.max_rise,
          f.retreat, f.unloading, static_cast<unsigned long long>(c.misses), measure::to_string(b),
          failure.empty() ? 0 : 1);
      if (!failure.empty()) std::fprintf(stderr, "%s\n", failure.c_str());
      return 0;
    };
    if (p.switch_to == "okubo") return run_switch(okubo_rollback(p, so.height, sim.dt));
    if (p.switch_to == "ae_rollback") {
      auto c = lab::radial_rollback(p.loading, p.model, so.height, sim.dt, control::ae_energy{});
      c.rate = p.loading.ae_rate;
      return run_switch(c);
    }
    return run_switch(lab::radial_rollback(p.loading, p.model, so.height, sim.dt));
  }
  rig.set_platen_velocity(sim, p.hold_velocity);
  const auto cracks = [](const measure::curve_point& q) {
    return q.tensile_cracks + q.shear_cracks;
  };
  while (rig.curve.back().axial_stress >= p.end_fraction * peak &&
         hold_steps < static_cast<std::uint64_t>(p.max_hold_steps)) {
    rig.advance(sim, n);
    hold_steps += n;
  }
  const bool collapsed = rig.curve.back().axial_stress < p.end_fraction * peak;
  const measure::post_peak_fall f = measure::describe_fall(rig.curve);
  const auto& c = rig.curve;
  const std::size_t from = f.first - 1;  // the last point above 95% of the peak
  const double dt = sim.dt;
  const double transits = lab::four_transits(p.model, p.model.height_mm * 1e-3);
  // The cracks from the hold on, and the step of the last recorded point where their count grew.
  std::uint64_t last_crack_step = held.step;
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i].step > held.step && cracks(c[i]) > cracks(c[i - 1])) last_crack_step = c[i].step;
  std::printf(
      "particles=%zu bonds=%zu seed=%lld damping=%s damping_ratio=%g local_damping_alpha=%g "
      "bond_strength_weibull=%g bond_softening=%g "
      "dt_s=%.6e four_transits_us=%.3f "
      "peak_MPa=%.3f peak_step=%llu hold_step=%llu hold_stress_pct=%.2f collapsed=%d "
      "hold_steps_run=%llu end_stress_pct=%.2f to_90_steps=%lld to_75_steps=%lld "
      "to_60_steps=%lld to_50_steps=%lld fall_points=%zu fall_max_drop_pct=%.2f "
      "fall_max_rise_pct=%.2f hold_velocity=%g cracks_at_peak=%llu cracks_at_hold=%llu "
      "cracks_at_end=%llu last_crack_after_hold_steps=%llu\n",
      sim.st.particles.size(), bonds, static_cast<long long>(p.model.seed), p.damping.c_str(),
      p.model.damping_ratio, p.local_damping_alpha, p.bond_strength_weibull, p.bond_softening, dt,
      transits * 1e6, peak / 1e6, static_cast<unsigned long long>(c1[ip].step),
      static_cast<unsigned long long>(held.step), 100 * held.axial_stress / peak, collapsed ? 1 : 0,
      static_cast<unsigned long long>(hold_steps), 100 * c.back().axial_stress / peak,
      steps_below(c, from, peak, 0.9), steps_below(c, from, peak, 0.75),
      steps_below(c, from, peak, 0.6), steps_below(c, from, peak, 0.5), f.points, 100 * f.max_drop,
      100 * f.max_rise, p.hold_velocity, static_cast<unsigned long long>(cracks(c1[ip])),
      static_cast<unsigned long long>(cracks(held)),
      static_cast<unsigned long long>(cracks(c.back())),
      static_cast<unsigned long long>(last_crack_step - held.step));
  if (!p.curve.empty()) write_curve(p.curve, c);
  return 0;
}

/// The paper's contacts with the bond law `bond` and the damper `damper`.
template <class Bond, class Damper>
int run_with(const parameters& p, const Bond& bond, const Damper& damper) {
  using M = model<Bond, contact::hertz_line<>, Damper>;
  laws<M> law;
  law.bond = bond;
  law.contact = p.model.make_laws().contact;
  law.damper = damper;
  return run_model<M>(p, law);
}

template <class Bond>
int run_with_bond(const parameters& p, const Bond& bond) {
  if (p.damping == "viscous") return run_with(p, bond, p.model.make_laws().damper);
  damping::local_cundall local;
  local.alpha = p.local_damping_alpha;
  return run_with(p, bond, local);
}

int run(const parameters& p) {
  const bond::timoshenko_beam paper = p.model.make_laws().bond;
  if (p.bond_tension != "paper" || p.bond_shear_friction > 0) {
    if (p.bond_softening > 0 || p.bond_strength_weibull > 0 || p.bond_breakage_delay > 0)
      throw parameter_error(
          "bond_tension fibre or bond_shear_friction > 0: not with bond_softening, "
          "bond_strength_weibull or bond_breakage_delay");
    return bond::with_criteria(paper, p.bond_tension == "fibre", p.bond_shear_friction,
                               [&](const auto& b) { return run_with_bond(p, b); });
  }
  if (p.bond_breakage_delay > 0) {
    if (p.bond_softening > 0 || p.bond_strength_weibull > 0)
      throw parameter_error(
          "bond_breakage_delay > 0: not with bond_softening or bond_strength_weibull");
    bond::delayed_breakage<bond::timoshenko_beam> delayed;
    delayed.law = paper;
    delayed.delay = p.bond_breakage_delay;
    return run_with_bond(p, delayed);
  }
  if (p.bond_softening > 0) {
    if (p.bond_strength_weibull > 0)
      throw parameter_error("bond_softening and bond_strength_weibull: give one of the two");
    bond::linear_softening<bond::timoshenko_beam> soft;
    soft.law = paper;
    soft.softening_ratio = p.bond_softening;
    return run_with_bond(p, soft);
  }
  if (p.bond_strength_weibull == 0) return run_with_bond(p, paper);
  bond::weibull_strength<bond::timoshenko_beam> scattered;
  scattered.law = paper;
  scattered.modulus = p.bond_strength_weibull;
  scattered.seed = static_cast<std::uint64_t>(p.bond_strength_seed);
  return run_with_bond(p, scattered);
}

}  // namespace

int main(int argc, char** argv) {
  return io::guarded_main("fall_study", [&] {
    parameters p;
    if (!make_options(p).parse(argc, argv, std::cout)) return 0;
    return run(p);
  });
}
