#pragma once
/// @file
/// @brief A continuous feedback servo: PI control of the platen speed so that a feedback
/// variable (radial strain, Okubo's combination, AE energy) follows a ramp. No rollback: the
/// cheaper alternative to the paper's method.

#include "rockdem/control/concepts.hpp"
#include "rockdem/control/feedback.hpp"
#include "rockdem/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace rockdem::control {

/// @brief v = clamp(kp (e + I / ti)), e = y*(t) - y(t), I = integral of e dt, y*(t) = y0 + rate t.
/// `kp` is in m/s per unit of y. For radial strain a natural choice is kp = H / (nu tau): a
/// radial-strain error is corrected in about tau through the elastic ratio nu. The speed is
/// limited to [-max_velocity, max_velocity]: after the peak the platen must be able to back off.
template <class Feedback = radial_strain>
struct servo {
  Feedback feedback{};
  double rate = 1.0;            ///< dy*/dt, units of y per s
  double kp = 1.0;              ///< m/s per unit of y
  double ti = 1e-3;             ///< integral time, s
  double max_velocity = 0.5;    ///< m/s
  std::uint64_t interval = 50;  ///< steps between speed updates
  /// @brief Relative end error |y - y*| / max(|y*|, rate T) of an interval (T its length) beyond
  /// which it is logged as out of tolerance (control::log_interval, measure::classify). The
  /// servo does not act on it: it only says whether the feedback was on its ramp.
  double tolerance = 0.05;

  double y0 = 0, t0 = 0, integral = 0;
  double max_error = 0;  ///< largest |e| seen, units of y

  void validate() const {
    require_positive("servo_rate", rate);
    require_positive("servo_gain", kp);
    require_positive("servo_integral_time", ti);
    require_positive("servo_max_velocity", max_velocity);
    if (interval == 0) throw parameter_error("servo interval = 0 steps; allowed range [1, inf)");
    require_positive("servo_tolerance", tolerance);
  }
  double target(double t) const { return y0 + rate * (t - t0); }

  template <class Sim, class Rig>
  void start(Sim& s, Rig& r) {
    validate();
    y0 = feedback(s, r);
    t0 = s.st.time;
    integral = 0;
    r.set_platen_velocity(s, 0.0);
  }
  template <class Sim, class Rig>
  void advance(Sim& s, Rig& r) {
    const double e = target(s.st.time) - feedback(s, r);
    max_error = std::max(max_error, std::abs(e));
    const double dt = static_cast<double>(interval) * s.dt;
    // Anti-windup: integrate only while the output is not saturated.
    const double trial = kp * (e + (integral + e * dt) / ti);
    if (std::abs(trial) < max_velocity) integral += e * dt;
    const double v = std::clamp(kp * (e + integral / ti), -max_velocity, max_velocity);
    r.set_platen_velocity(s, v);
    r.advance(s, interval);
    ++r.intervals;
    const double goal = target(s.st.time);
    const double miss = std::abs(feedback(s, r) - goal) / std::max(std::abs(goal), rate * dt);
    log_interval(s, r, miss, miss > tolerance);
  }

  /// @brief The fields that change during a run, for checkpoints (`describe(ar, c)`,
  /// io/checkpoint.hpp); the settings are the caller's, as for the original run.
  template <class Ar, class Self>
  static void describe_state(Ar& ar, Self& c) {
    ar(c.y0, "servo.y0");
    ar(c.t0, "servo.t0");
    ar(c.integral, "servo.integral");
    ar(c.max_error, "servo.max_error");
  }
  template <class Ar>
  friend void describe(Ar& ar, servo& c) {
    describe_state(ar, c);
  }
  template <class Ar>
  friend void describe(Ar& ar, const servo& c) {
    describe_state(ar, c);
  }
};

}  // namespace rockdem::control
