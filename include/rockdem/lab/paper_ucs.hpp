#pragma once
/// @file
/// @brief The paper's uniaxial compression test as one call: pack, build, load under the chosen
/// control until the stress has fallen past the peak, and read off UCS, E, nu and the class.
/// Used by the examples (paper_ucs, paper_local_strain) and by calibration.

#include "rockdem/control/axial_strain.hpp"
#include "rockdem/control/rollback.hpp"
#include "rockdem/control/servo.hpp"
#include "rockdem/lab/paper_parameters.hpp"
#include "rockdem/lab/ucs.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace rockdem::lab {

/// @brief How the test is loaded and when it stops.
struct loading_options {
  std::string control = "radial";   ///< axial | radial | servo | okubo | ae
  double platen_velocity = 0.1;     ///< m/s, axial control
  double radial_strain_rate = 0.1;  ///< 1/s, radial controls
  std::int64_t interval = 1000;     ///< steps between rate revisions (paper: 20000)
  double tolerance = 0.05;          ///< rollback tolerance (paper: 5%)
  double max_velocity = 10.0;       ///< m/s, both directions (3 m/s let a seed run away)
  double servo_time = 5e-4;         ///< s, servo response time tau
  double okubo_alpha = 0.5;         ///< with E = 100 GPa (alpha >= 0.7 runs away pre-peak)
  double ae_rate = 2000;            ///< J/m/s, AE-rate control
  std::int64_t record_every = 200;  ///< steps between curve points
  double stop_fraction = 0.5;       ///< stop once the stress is below this x peak
  double max_axial_strain = 0.02;

  /// @brief Register the options; `with_control` false for a program that runs several controls.
  void add_to(io::options& o, bool with_control = true) {
    if (with_control)
      o.choice("control", control, {"axial", "radial", "servo", "okubo", "ae"},
               "loading control: axial strain; radial strain with rollback (paper); PI servo on "
               "radial strain; servo on Okubo's strain - alpha stress/E; servo on AE energy");
    o.real("platen_velocity", platen_velocity, 0, 100, "axial control platen speed, m/s", true)
        .real("radial_strain_rate", radial_strain_rate, 0, 1e3, "target radial strain rate, 1/s",
              true)
        .integer("interval", interval, 1, 100'000'000, "steps between platen-rate revisions")
        .real("tolerance", tolerance, 0, 1, "rollback tolerance on the radial strain", true)
        .real("max_velocity", max_velocity, 0, 1000, "platen speed limit, m/s", true)
        .real("servo_time", servo_time, 0, 1, "servo response time, s", true)
        .real("okubo_alpha", okubo_alpha, 0, 10, "Okubo's alpha")
        .real("ae_rate", ae_rate, 0, 1e6, "target AE energy rate, J/m/s", true)
        .integer("record_every", record_every, 1, 100'000'000, "steps between curve points")
        .real("stop_fraction", stop_fraction, 0, 1, "stop when the stress falls below this x peak",
              true)
        .real("max_axial_strain", max_axial_strain, 0, 1, "stop at this axial strain", true);
  }
};

/// @brief What a test produced.
struct ucs_outcome {
  packed_specimen specimen;
  compression_test<paper_model> test;
  stop_reason why = stop_reason::max_steps;
  std::string control_failure;  ///< empty unless the controller gave up
  double tracking_error = 0;    ///< largest feedback error the controller accepted
  double wall_seconds = 0;
};

/// @brief Macroscopic results read off the curve.
struct ucs_results {
  double ucs = 0;  ///< Pa
  std::optional<measure::elastic_constants> elastic;
  std::string elastic_error;  ///< why E and nu could not be read, if so
  measure::behaviour behaviour = measure::behaviour::class_I;
  std::size_t peak = 0;  ///< index of the peak in the curve
};

inline ucs_results analyse(const std::vector<measure::curve_point>& curve) {
  ucs_results r;
  r.peak = measure::peak_index(curve);
  r.ucs = curve[r.peak].axial_stress;
  try {
    r.elastic = measure::secant_moduli(curve);
  } catch (const parameter_error& e) {
    r.elastic_error = e.what();
  }
  r.behaviour = measure::classify(curve);
  return r;
}

/// @brief Pack, build and run the test. `observe(sim, rig)` is called after every control
/// interval; `local` records the 3 x 3 local strains (section 5.3).
template <class Observer>
ucs_outcome run_paper_ucs(const paper_parameters& p, const loading_options& l, bool local,
                          Observer&& observe) {
  const specimen_options so = p.make_specimen();
  packed_specimen pk = pack_rectangle(so);
  auto test = make_compression_test<paper_model>(pk.packing, so.width, so.height, p.make_laws(),
                                                 p.make_settings(), p.make_platen(),
                                                 static_cast<std::uint64_t>(l.record_every), local);
  ucs_outcome out{std::move(pk), std::move(test), {}, {}, 0, 0};
  auto& t = out.test;
  stop_options stop;
  stop.post_peak_fraction = l.stop_fraction;
  stop.max_axial_strain = l.max_axial_strain;
  const double H = so.height;
  const double nu = 0.3;  // a typical rock Poisson's ratio: only scales the first guesses and gains
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (l.control == "axial") {
      control::axial_strain c;
      c.velocity = l.platen_velocity;
      c.interval = static_cast<std::uint64_t>(l.interval);
      out.why = run_compression(t, c, stop, observe);
    } else if (l.control == "radial") {
      control::rollback<> c;
      c.rate = l.radial_strain_rate;
      c.interval = static_cast<std::uint64_t>(l.interval);
      c.tolerance = l.tolerance;
      c.max_velocity = l.max_velocity;
      c.initial_velocity = l.radial_strain_rate * H / nu;
      try {
        out.why = run_compression(t, c, stop, observe);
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
        c.interval = 50;
        c.max_velocity = l.max_velocity;
        out.why = run_compression(t, c, stop, observe);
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
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace rockdem::lab
