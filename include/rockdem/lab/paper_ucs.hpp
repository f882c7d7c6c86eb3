#pragma once
/// @file
/// @brief The paper's uniaxial compression test as one call: pack, build, load under the chosen
/// control until the stress has fallen past the peak, and read off UCS, E, nu and the class.
/// Used by the examples (paper_ucs, paper_local_strain) and by calibration.

#include "rockdem/control/axial_strain.hpp"
#include "rockdem/control/rollback.hpp"
#include "rockdem/control/servo.hpp"
#include "rockdem/io/checkpoint.hpp"
#include "rockdem/lab/observed.hpp"
#include "rockdem/lab/paper_parameters.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/lab/ucs_checkpoint.hpp"
#include "rockdem/observe/energy_audit.hpp"

#include <chrono>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace rockdem::lab {

/// @brief How the test is loaded and when it stops.
struct loading_options {
  std::string control = "radial";   ///< axial | radial | servo | okubo | ae
  double platen_velocity = 0.1;     ///< m/s, axial control
  double radial_strain_rate = 0.1;  ///< 1/s, radial controls
  /// @brief Steps between rate revisions (paper: 20000); 0: automatic, see rollback_interval().
  std::int64_t interval = 0;
  double tolerance = 0.05;     ///< rollback tolerance (paper: 5%)
  double max_velocity = 10.0;  ///< m/s, both directions (3 m/s let a seed run away)
  /// @brief m/s, rollback: the limit on the platen's advance; 0: five times the platen speed
  /// that gives the target radial strain rate at nu = 0.3 (0.24 m/s at 0.1 /s). On 1,000 disks a
  /// single 10 m/s limit let the secant search crush the specimen at the peak (UCS 479 MPa,
  /// Class I); an advance limit of 1 m/s still left spikes that raised the UCS by 7% (331 MPa,
  /// and Class I at 2% tolerance), 0.25 m/s gave 308-314 MPa in the same runs, the axial strain
  /// falling back after the peak.
  double max_advance_velocity = 0;
  /// @brief Rollback: weight of the earlier intervals in the response that sets each interval's
  /// first trial (control::rollback::response_memory; its default).
  double response_memory = control::rollback<>{}.response_memory;
  /// @brief Rollback: share of a lag of the radial strain at an interval's start that its trials
  /// make up (control::rollback::correction; its default).
  double correction = control::rollback<>{}.correction;
  double servo_time = 5e-4;         ///< s, servo response time tau
  double okubo_alpha = 0.5;         ///< with E = 100 GPa (alpha >= 0.7 runs away pre-peak)
  double ae_rate = 2000;            ///< J/m/s, AE-rate control
  std::int64_t record_every = 200;  ///< steps between curve points
  double stop_fraction = 0.5;       ///< stop once the stress is below this x peak
  double max_axial_strain = 0.02;
  std::int64_t energy_audit = 0;  ///< 1: audit the energy balance every step (observe/energy_audit)

  /// @brief Register the options; `with_control` false for a program that runs several controls.
  void add_to(io::options& o, bool with_control = true) {
    if (with_control)
      o.choice("control", control, {"axial", "radial", "servo", "okubo", "ae"},
               "loading control: axial strain; radial strain with rollback (paper); PI servo on "
               "radial strain; servo on Okubo's strain - alpha stress/E; servo on AE energy");
    o.real("platen_velocity", platen_velocity, 0, 100, "axial control platen speed, m/s", true)
        .real("radial_strain_rate", radial_strain_rate, 0, 1e3, "target radial strain rate, 1/s",
              true)
        .integer("interval", interval, 0, 100'000'000,
                 "radial control (rollback): steps between platen-rate revisions (0: the larger "
                 "of 1000 and four P-wave transits of the specimen height, sqrt(E_p / density)); "
                 "axial control: steps between control calls (0: 1000); the servos revise "
                 "every 50 steps")
        .real("tolerance", tolerance, 0, 1,
              "rollback tolerance on the radial strain; for the servos, the band outside which "
              "an interval is logged as off its ramp (measure::classify)",
              true)
        .real("max_velocity", max_velocity, 0, 1000, "platen speed limit, m/s", true)
        .real("max_advance_velocity", max_advance_velocity, 0, 1000,
              "radial control (rollback): platen speed limit when compressing, m/s (0: five "
              "times radial_strain_rate x height / 0.3)")
        .real("response_memory", response_memory, 0, 0.99,
              "radial control (rollback): weight of the earlier intervals in the response that "
              "sets each interval's first platen rate (0: the latest interval alone)")
        .real("correction", correction, 0, 1,
              "radial control (rollback): share of a lag of the radial strain at an interval's "
              "start that its trials make up, a lead always in full (1: all of it)",
              true)
        .real("servo_time", servo_time, 0, 1, "servo response time, s", true)
        .real("okubo_alpha", okubo_alpha, 0, 10,
              "okubo control: alpha of the feedback axial strain - alpha stress / E, with E = "
              "100 GPa")
        .real("ae_rate", ae_rate, 0, 1e6, "target AE energy rate, J/m/s", true)
        .integer("record_every", record_every, 1, 100'000'000, "steps between curve points")
        .real("stop_fraction", stop_fraction, 0, 0.99,
              "stop when the stress falls below this x peak", true)
        .real("max_axial_strain", max_axial_strain, 0, 1, "stop at this axial strain", true)
        .integer("energy_audit", energy_audit, 0, 1,
                 "1: audit the energy balance every step, reported in summary.json (costs about "
                 "55% more time per step)");
  }
};

/// @brief Field list of paper_parameters, for checkpoints (io/checkpoint.hpp). The structured
/// binding stops the build when a parameter is added and not here.
template <class Ar, class P>
  requires std::same_as<std::remove_const_t<P>, paper_parameters>
void describe(Ar& ar, P& p) {
  auto& [particles, seed, width_mm, height_mm, youngs_GPa, poisson, tensile_MPa, shear_MPa, density,
         friction, wall_youngs_GPa, wall_poisson, wall_friction, damping_ratio, time_step_fraction,
         threads, particle_order, removed_bonds] = p;
  ar(particles, "particles");
  ar(seed, "seed");
  ar(width_mm, "width_mm");
  ar(height_mm, "height_mm");
  ar(youngs_GPa, "particle_youngs_modulus_GPa");
  ar(poisson, "particle_poissons_ratio");
  ar(tensile_MPa, "bond_tensile_strength_MPa");
  ar(shear_MPa, "bond_shear_strength_MPa");
  ar(density, "density");
  ar(friction, "particle_friction");
  ar(wall_youngs_GPa, "wall_youngs_modulus_GPa");
  ar(wall_poisson, "wall_poissons_ratio");
  ar(wall_friction, "wall_friction");
  ar(damping_ratio, "damping_ratio");
  ar(time_step_fraction, "time_step_fraction");
  ar(threads, "threads");
  ar(particle_order, "particle_order");
  ar(removed_bonds, "removed_bonds");
}

/// @brief Field list of loading_options, for checkpoints, as for paper_parameters.
template <class Ar, class L>
  requires std::same_as<std::remove_const_t<L>, loading_options>
void describe(Ar& ar, L& l) {
  auto& [control, platen_velocity, radial_strain_rate, interval, tolerance, max_velocity,
         max_advance_velocity, response_memory, correction, servo_time, okubo_alpha, ae_rate,
         record_every, stop_fraction, max_axial_strain, energy_audit] = l;
  ar(control, "control");
  ar(platen_velocity, "platen_velocity");
  ar(radial_strain_rate, "radial_strain_rate");
  ar(interval, "interval");
  ar(tolerance, "tolerance");
  ar(max_velocity, "max_velocity");
  ar(max_advance_velocity, "max_advance_velocity");
  ar(response_memory, "response_memory");
  ar(correction, "correction");
  ar(servo_time, "servo_time");
  ar(okubo_alpha, "okubo_alpha");
  ar(ae_rate, "ae_rate");
  ar(record_every, "record_every");
  ar(stop_fraction, "stop_fraction");
  ar(max_axial_strain, "max_axial_strain");
  ar(energy_audit, "energy_audit");
}

/// @brief What run_paper_ucs was given: with these a saved run can be rebuilt and resumed.
struct paper_ucs_setup {
  paper_parameters model;
  loading_options loading;
  bool local = false;
};

namespace paper_ucs_detail {

/// The `paper_ucs` section of a checkpoint: the setup, then the run's timings so far.
struct paper_ucs_section {
  paper_ucs_setup setup;
  double wall_seconds = 0;     ///< s, the run's wall time up to the checkpoint
  double packing_seconds = 0;  ///< s, the first packing's

  template <class Ar, class Self>
  static void describe_fields(Ar& ar, Self& s) {
    ar(s.setup.model, "parameters");
    ar(s.setup.loading, "loading");
    ar(s.setup.local, "local");
    ar(s.wall_seconds, "wall_seconds");
    ar(s.packing_seconds, "packing_seconds");
  }
  template <class Ar>
  friend void describe(Ar& ar, paper_ucs_section& s) {
    describe_fields(ar, s);
  }
  template <class Ar>
  friend void describe(Ar& ar, const paper_ucs_section& s) {
    describe_fields(ar, s);
  }
};

/// @brief Format of the `paper_ucs` section: 3, with paper_parameters' removed_bonds (2 added
/// loading_options' response_memory and correction); a file of an earlier version is refused by
/// name.
inline constexpr std::uint32_t paper_ucs_section_version = 3;

inline paper_ucs_section read_paper_ucs_section(const io::run_checkpoint& c) {
  paper_ucs_section s;
  io::section_reader in(c, "paper_ucs", paper_ucs_section_version);
  in(s, "paper_ucs");
  in.finish();
  return s;
}

/// Collects each field's bytes under its name, to say which parameter differs.
struct field_list {
  std::vector<std::pair<std::string, std::string>> fields;
  template <class T>
  void operator()(const T& v, std::string_view name) {
    io::section_writer w;
    w(v, name);
    fields.emplace_back(std::string(name), std::move(w).bytes());
  }
};

/// Refuse to resume a checkpoint written with another setup than `given`, naming the first
/// parameter that differs (compared bit for bit).
inline void require_same_setup(const io::run_checkpoint& c, const paper_ucs_setup& saved,
                               const paper_ucs_setup& given) {
  field_list a, b;
  describe(a, saved.model);
  describe(a, saved.loading);
  a(saved.local, "local");
  describe(b, given.model);
  describe(b, given.loading);
  b(given.local, "local");
  for (std::size_t k = 0; k < a.fields.size(); ++k)
    if (a.fields[k].second != b.fields[k].second)
      c.fail("written with another " + a.fields[k].first + " than this run's");
}

}  // namespace paper_ucs_detail

/// @brief The setup a checkpoint of run_paper_ucs was written with (its `paper_ucs` section),
/// exactly as it was given (every number bit for bit): pass it back to run_paper_ucs to resume.
/// @throws io_error naming the checkpoint when the section is missing or damaged.
inline paper_ucs_setup read_paper_ucs_setup(const io::run_checkpoint& c) {
  return paper_ucs_detail::read_paper_ucs_section(c).setup;
}

/// @brief Checkpoints of run_paper_ucs.
struct checkpoint_options {
  /// Steps between checkpoints: one is written at the end of the first control interval that
  /// reaches each multiple of `every` accepted steps (where the run can be resumed exactly);
  /// 0: none.
  std::uint64_t every = 0;
  std::filesystem::path file;  ///< replaced atomically by each checkpoint
  /// Go on with the run saved here (written by run_paper_ucs with the same setup) instead of
  /// starting one.
  const io::run_checkpoint* resume = nullptr;
  /// Called for each checkpoint before it is written: add the caller's own sections (its options,
  /// its observers' state: whatever its outputs depend on).
  std::function<void(io::run_checkpoint&)> add_sections;
};

/// @brief What a test produced.
struct ucs_outcome {
  packed_specimen specimen;
  compression_test<paper_model> test;
  stop_reason why = stop_reason::max_steps;
  std::uint64_t interval = 0;           ///< steps between rate revisions, as used
  std::string control_failure;          ///< empty unless the controller gave up
  double tracking_error = 0;            ///< largest feedback error the controller accepted
  double wall_seconds = 0;              ///< of the whole run, the part before a resume included
  std::uint64_t resumed_from_step = 0;  ///< step of the checkpoint resumed from; 0: not resumed
  std::uint64_t checkpoints = 0;        ///< checkpoints written by this call
  /// With loading_options::energy_audit: the balance since the start (or the resumed step).
  std::optional<observe::energy_audit_report> energy_audit;
};

/// @brief Four transits of a P wave (speed sqrt(E_p / density)) over the specimen height, s: about
/// the period of the specimen's axial mode between the platens (the radial control's stress rings
/// at 82-107 us at the paper's size, where this gives 78 us).
inline double four_transits(const paper_parameters& p, double height) {
  return 4.0 * height / std::sqrt(p.youngs_GPa * 1e9 / p.density);
}

/// @brief The interval of the radial controls: `l.interval`, or when that is 0 the larger of
/// 1000 steps and the time a P wave (speed sqrt(E_p / density)) takes to cross the specimen
/// height four times, rounded up to a multiple of 500 steps. Within a shorter interval the radial
/// strain answers a change of the platen rate only in part, and near the peak the rollback's secant
/// search then overshoots: at the paper's size (9457 disks, dt 41 ns) 1000 steps are 2.1 transits,
/// and the axial strain keeps growing past the peak (UCS 332 MPa) where with 2000 steps it falls
/// back (301.6 MPa; a fall that the old curve-only rule called Class II, not checked against
/// measure::classify's followed-branch criteria). Below
/// about 2,600 disks the rule gives 1000 steps, the value every figure at 1,000-2,000 disks in the
/// docs uses.
inline std::uint64_t rollback_interval(const loading_options& l, const paper_parameters& p,
                                       double height, double dt) {
  if (l.interval > 0) return static_cast<std::uint64_t>(l.interval);
  const double transits = four_transits(p, height) / dt;
  const auto n = static_cast<std::uint64_t>(std::ceil(transits / 500.0)) * 500;
  return std::max<std::uint64_t>(1000, n);
}

/// @brief The rollback's limit on the platen's advance: `l.max_advance_velocity`, or when that
/// is 0 five times `initial_velocity`, the platen speed that gives the target radial strain rate
/// (see loading_options::max_advance_velocity for the runs behind the factor).
inline double advance_limit(const loading_options& l, double initial_velocity) {
  return l.max_advance_velocity > 0 ? l.max_advance_velocity : 5.0 * initial_velocity;
}

/// @brief The paper's radial strain control with rollback (section 3.2, Fig 6), set from the
/// loading options as `paper_ucs --control radial` runs it: the target rate, the interval
/// (rollback_interval), the tolerance, the speed limits (advance_limit) and the first trial's
/// rule. The first platen speed is the one that gives the target rate at nu = 0.3, a typical
/// rock Poisson's ratio, which only scales the first guess. `feedback`: the paper's radial gauge
/// by default, or another variable on the same target (control::lateral_rows, a variant).
template <class Feedback = control::radial_strain>
control::rollback<Feedback> radial_rollback(const loading_options& l, const paper_parameters& p,
                                            double height, double dt, Feedback feedback = {}) {
  constexpr double nu = 0.3;
  control::rollback<Feedback> c;
  c.feedback = std::move(feedback);
  c.rate = l.radial_strain_rate;
  c.interval = rollback_interval(l, p, height, dt);
  c.tolerance = l.tolerance;
  c.max_velocity = l.max_velocity;
  c.initial_velocity = l.radial_strain_rate * height / nu;
  c.max_advance_velocity = advance_limit(l, c.initial_velocity);
  c.response_memory = l.response_memory;
  c.correction = l.correction;
  return c;
}

/// @brief Macroscopic results read off the curve.
struct ucs_results {
  double ucs = 0;  ///< Pa
  std::optional<measure::elastic_constants> elastic;
  std::string elastic_error;  ///< why E and nu could not be read, if so
  /// @brief The same secants on the curve averaged over `smoothing_window` seconds
  /// (measure::smoothed_secant_moduli), when that is > 0.
  std::optional<measure::elastic_constants> elastic_smoothed;
  double smoothing_window = 0;
  measure::behaviour behaviour = measure::behaviour::class_I;
  /// @brief The post-peak fall that `behaviour` was read from (measure::describe_fall): its
  /// recorded points, the retreat of the axial strain, the largest reloading and, with a log of
  /// the control intervals, the intervals that end within it.
  measure::post_peak_fall fall;
  std::size_t peak = 0;  ///< index of the peak in the curve
};

/// @brief UCS, E and nu (section 3.1) and the class read off the curve; with
/// `smoothing_window` > 0 (s; the paper_ucs program gives four_transits) E and nu also on the
/// curve averaged over that window. The class is measure::classify's at its default thresholds,
/// with the rig's log of the accepted control intervals `intervals` (rig::interval_log: pass it
/// for a run under the rollback control, which logs them; empty, the intervals are not checked).
inline ucs_results analyse(const std::vector<measure::curve_point>& curve,
                           double smoothing_window = 0,
                           const std::vector<measure::control_interval>& intervals = {}) {
  ucs_results r;
  r.peak = measure::peak_index(curve);
  r.ucs = curve[r.peak].axial_stress;
  try {
    r.elastic = measure::secant_moduli(curve);
  } catch (const parameter_error& e) {
    r.elastic_error = e.what();
  }
  r.smoothing_window = smoothing_window;
  if (smoothing_window > 0) {
    try {
      r.elastic_smoothed = measure::smoothed_secant_moduli(curve, smoothing_window);
    } catch (const parameter_error&) {
      // As a rule for the unsmoothed reading's reason, which elastic_error reports.
    }
  }
  r.fall = measure::describe_fall(curve, {}, intervals);
  r.behaviour = measure::classify(r.fall);
  return r;
}

/// @brief Pack, build and run the test. `observe(sim, rig)` is called after every control
/// interval; `local` records the 3 x 3 local strains (section 5.3). With `ck`, checkpoints are
/// written every `ck.every` steps, or the run saved in `*ck.resume` goes on: the specimen is
/// packed and the test built again from the same setup, then the simulation, rig, controller and
/// run state are restored, so that the results are bit for bit those of an uninterrupted run.
/// A checkpoint that does not fit this setup is refused (io_error) before any step is taken.
template <class Observer>
ucs_outcome run_paper_ucs(const paper_parameters& p, const loading_options& l, bool local,
                          Observer&& observe, const checkpoint_options& ck) {
  paper_ucs_detail::paper_ucs_section saved;
  if (ck.resume) {
    saved = paper_ucs_detail::read_paper_ucs_section(*ck.resume);
    paper_ucs_detail::require_same_setup(*ck.resume, saved.setup, {p, l, local});
  }
  const double wall_before = saved.wall_seconds;
  const specimen_options so = p.make_specimen();
  packed_specimen pk = pack_rectangle(so);
  if (ck.resume) pk.seconds = saved.packing_seconds;  // the first run's
  auto test = make_compression_test<paper_model>(pk.packing, so.width, so.height, p.make_laws(),
                                                 p.make_settings(), p.make_platen(),
                                                 static_cast<std::uint64_t>(l.record_every), local);
  ucs_outcome out{std::move(pk), std::move(test), {}, 0, {}, 0, 0, 0, 0, {}};
  auto& t = out.test;
  stop_options stop;
  stop.post_peak_fraction = l.stop_fraction;
  stop.max_axial_strain = l.max_axial_strain;
  const double H = so.height;
  const double nu = 0.3;  // a typical rock Poisson's ratio: only scales the first guesses and gains
  const auto t0 = std::chrono::steady_clock::now();
  const auto wall = [&] {
    return wall_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // Restore the run if resuming, then drive it, writing a checkpoint between intervals.
  const auto drive = [&](auto& controller) {
    compression_run run;
    if (ck.resume) {
      load_compression(*ck.resume, t, controller, run);
      out.resumed_from_step = t.sim.st.step;
    }
    const auto next_after = [&](std::uint64_t step) { return (step / ck.every + 1) * ck.every; };
    std::uint64_t next = ck.every ? next_after(t.sim.st.step) : 0;
    const auto between = [&](const auto& sim, const auto&, const compression_run& now) {
      if (ck.every == 0 || sim.st.step < next) return;
      io::run_checkpoint c;
      c.source = ck.file.string();
      io::section_writer w;
      w(paper_ucs_detail::paper_ucs_section{{p, l, local}, wall(), out.specimen.seconds},
        "paper_ucs");
      c.add("paper_ucs", paper_ucs_detail::paper_ucs_section_version, std::move(w).bytes());
      add_compression(c, t, controller, now);
      if (ck.add_sections) ck.add_sections(c);
      io::save_run_checkpoint(ck.file, c);
      ++out.checkpoints;
      next = next_after(sim.st.step);
    };
    if (!l.energy_audit) return run_compression(t, controller, stop, observe, run, between);
    // The audit sees every step through the rig (lab/observed.hpp); checkpoints keep the
    // controller itself.
    observe::energy_audit<paper_model> audit(t.sim, static_cast<std::uint64_t>(l.record_every));
    observed_controller audited{controller, audit};
    try {
      const stop_reason why = run_compression(t, audited, stop, observe, run, between);
      out.energy_audit = audit.report();
      return why;
    } catch (...) {
      out.energy_audit = audit.report();
      throw;
    }
  };
  try {
    if (l.control == "axial") {
      control::axial_strain c;
      c.velocity = l.platen_velocity;
      c.interval = out.interval = l.interval > 0 ? static_cast<std::uint64_t>(l.interval) : 1000;
      out.why = drive(c);
    } else if (l.control == "radial") {
      control::rollback<> c = radial_rollback(l, p, H, t.sim.dt);
      out.interval = c.interval;
      try {
        out.why = drive(c);
      } catch (...) {
        out.tracking_error = c.max_error;
        throw;
      }
      out.tracking_error = c.max_error;
    } else {
      // Tuning (tests/control/controllers.cpp): kp = H / (g tau), ti = 4 tau, g the change of the
      // feedback per unit axial strain: 0.3 for the radial strain, 0.5 for Okubo's variable
      // (alpha 0.5, E 100 GPa), 4e4 J/m for the AE energy.
      const auto servo_run = [&](auto feedback, double rate, double g) {
        control::servo<decltype(feedback)> c;
        c.feedback = feedback;
        c.rate = rate;
        c.kp = H / (g * l.servo_time);
        c.ti = 4 * l.servo_time;
        c.interval = out.interval = 50;
        c.max_velocity = l.max_velocity;
        c.tolerance = l.tolerance;
        out.why = drive(c);
        out.tracking_error = c.max_error;
      };
      if (l.control == "servo")
        servo_run(control::radial_strain{}, l.radial_strain_rate, nu);
      else if (l.control == "okubo")
        servo_run(control::okubo{l.okubo_alpha, 100e9}, l.radial_strain_rate / nu * 0.5, 0.5);
      else if (l.control == "ae")
        servo_run(control::ae_energy{}, l.ae_rate, 4e4);
      else
        throw parameter_error("control = '" + l.control +
                              "' is not one of axial|radial|servo|okubo|ae");
    }
  } catch (const control::control_error& e) {
    out.control_failure = e.what();
  }
  out.wall_seconds = wall();
  return out;
}

/// @brief Pack, build and run the test, without checkpoints. `observe(sim, rig)` is called after
/// every control interval; `local` records the 3 x 3 local strains (section 5.3).
template <class Observer>
ucs_outcome run_paper_ucs(const paper_parameters& p, const loading_options& l, bool local,
                          Observer&& observe) {
  return run_paper_ucs(p, l, local, std::forward<Observer>(observe), checkpoint_options{});
}

}  // namespace rockdem::lab
