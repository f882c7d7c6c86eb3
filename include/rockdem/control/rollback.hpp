#pragma once
/// @file
/// @brief The paper's radial strain control (section 3.2, Fig 6): the platen rate is revised
/// every interval; an interval whose feedback error exceeds the tolerance is rolled back to its
/// start (exact state restore) and re-run with a corrected rate.

#include "rockdem/control/concepts.hpp"
#include "rockdem/control/feedback.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/measure/curve.hpp"
#include "rockdem/sim/build.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <vector>

namespace rockdem::control {

/// @brief What an interval's rate aims the feedback at (rollback::correction): the target at the
/// interval's end `goal`, or, with correction < 1 and the feedback y behind its target by `lag`
/// > 0 at the interval's start, y + the target's rise over the interval + correction x lag, kept
/// within half the tolerance band around `goal`.
inline double interval_aim(double y, double lag, double goal, double rise, double correction,
                           double half_band) {
  if (correction == 1.0 || !(lag > 0)) return goal;
  return std::clamp(y + rise + correction * lag, goal - half_band, goal + half_band);
}

/// @brief Interval control with rollback.
///
/// Target y*(t) = y0 + rate (t - t0). For an interval of T = interval * dt the trials aim at
/// y_start + rate T + correction (y*(t_start) - y_start) (within half the tolerance band of
/// y*(t_start + T)) when the feedback lags its target, at y*(t_start + T) itself when it is
/// ahead; the first trial's rate comes from the response dy/d(displacement) of the accepted
/// intervals, weighted by response_memory. If the end error |y - y*| exceeds
/// `tolerance` * max(|y*|, rate T) (paper: 5% of the target), the state is restored and the rate
/// corrected by the secant method on the two latest trials (the response is monotone in the rate
/// over one interval). After the peak the corrected rate turns negative and the platen backs off.
/// After `max_reruns` failed trials the interval is halved; see advance(). Every accepted
/// interval is counted in the rig's `intervals` and, where the rig has an `interval_log`
/// (lab::rig), logged there with its end step and relative end error (measure::classify reads it).
///
/// The paper (section 3.2) gives the tolerance and the interval, not how the rate is revised.
/// response_memory = 0 with correction = 1 is the dead-beat rule (each first trial from the
/// latest interval's response alone, aimed at the target itself); at the paper's size it makes
/// the platen alternate between bursts at the advance limit and standstill, and E read off the
/// curve comes out 2.8-5.2% above the axial control's on five seeds, against 1.2-1.6% on four of
/// them and 3.9% on the fifth with the defaults (docs/accuracy-cost.md).
template <class Feedback = radial_strain>
struct rollback {
  Feedback feedback{};
  double rate = 1.0;               ///< dy*/dt, units of y per s
  std::uint64_t interval = 20000;  ///< steps per interval (paper: 20000)
  double tolerance = 0.05;         ///< relative error allowed at the end of an interval
  int max_reruns = 12;             ///< trials per interval length before halving it
  std::uint64_t min_interval = 0;  ///< shortest interval when halving; 0 = interval / 8
  /// @brief When even the shortest interval misses the tolerance: accept its best trial and go on
  /// (counted in `misses`), or stop with control_error. The run also stops once `max_misses`
  /// intervals have been accepted out of tolerance.
  bool accept_best = true;
  std::uint64_t max_misses = 50;
  std::uint64_t misses = 0;   ///< intervals accepted out of tolerance
  double max_velocity = 0.5;  ///< m/s, both directions
  /// @brief m/s, the limit when the platen advances (compresses); the lower of it and
  /// max_velocity applies. The secant search can ask for a fast advance where the feedback
  /// hardly answers within the interval (at the peak, in intervals halved to shorter than a
  /// stress wave's transit of the specimen); backing off after the peak is what needs speed.
  double max_advance_velocity = std::numeric_limits<double>::infinity();
  double initial_velocity = 0.05;  ///< m/s, the first interval's first trial
  /// Steps over which each trial's platen speed goes linearly from the last accepted interval's
  /// to its own (0: at once, the paper's). A jump dv in the platen's speed sends a stress wave of
  /// about rho c dv into the specimen, which the platen's force reads at once.
  std::uint64_t ramp_steps = 0;
  /// @brief Weight m in [0, 1) of the earlier intervals in the response dy/d(displacement) that
  /// sets each interval's first trial: the response is (sum of m^k dy_k) / (sum of m^k v_k T_k)
  /// over the accepted intervals, k = 0 the latest. 0: the latest interval alone (with
  /// correction = 1, the dead-beat rule). One interval's ratio is noise where the platen hardly
  /// moved (the radial strain still rings and creeps), and a first trial from it swings the
  /// platen between bursts and standstill.
  double response_memory = 0.75;
  /// @brief Share k in (0, 1] of a lag at an interval's start that its trials set out to make up:
  /// while the feedback is behind its target they aim at y_start + rate T + k (y*(t_start) -
  /// y_start), kept within half the tolerance band around the target y*(t_start + T); while it is
  /// ahead (the specimen dilating faster than asked: cracking) they aim at the target itself, so
  /// that the platen backs off in full. Acceptance is judged against the target either way. 1: the
  /// trials always aim at the target (with response_memory = 0, the dead-beat rule). The radial
  /// strain lags the platen by part of an interval, so making up a whole lag in one interval
  /// overshoots and the rate alternates between intervals; at the peak a secant search that makes
  /// up a band-edge lag in one interval drives the platen into the specimen. Tried at the paper's
  /// size (docs/accuracy-cost.md): a lead, too, corrected in part let seeds 4 and 5 of five fail as
  /// Class I; a lead corrected in part up to half the band, in full beyond, read seed 5's E 7%
  /// high.
  double correction = 0.3;

  double y0 = 0, t0 = 0, velocity = 0, response = 0;  // response: dy per metre of platen travel
  double sum_dy = 0, sum_travel = 0;  ///< the response's weighted sums (response_memory)
  double max_error = 0;               ///< largest accepted relative error
  /// @brief Optional: told of every trial (start time, trial number, rate, relative error).
  std::function<void(double, int, double, double)> on_trial;

  void validate() const {
    require_positive("rollback_rate", rate);
    require_positive("rollback_tolerance", tolerance);
    require_positive("rollback_max_velocity", max_velocity);
    if (!(max_advance_velocity > 0.0))  // infinity allowed: no limit beyond max_velocity
      detail::throw_range("rollback_max_advance_velocity", max_advance_velocity, "(0, inf]");
    require_positive("rollback_initial_velocity", initial_velocity);
    if (!(response_memory >= 0.0 && response_memory < 1.0))
      detail::throw_range("rollback_response_memory", response_memory, "[0, 1)");
    if (!(correction > 0.0 && correction <= 1.0))
      detail::throw_range("rollback_correction", correction, "(0, 1]");
    if (interval == 0) throw parameter_error("rollback interval = 0 steps; allowed range [1, inf)");
    if (max_reruns < 1)
      throw parameter_error("rollback max_reruns = " + std::to_string(max_reruns) +
                            " is outside the allowed range [1, inf)");
  }
  double target(double t) const { return y0 + rate * (t - t0); }

  template <class Sim, class Rig>
  void start(Sim& s, Rig& r) {
    validate();
    y0 = feedback(s, r);
    t0 = s.st.time;
    velocity = initial_velocity;
    response = 0;
    sum_dy = sum_travel = 0;
    current_ = interval;
    r.set_platen_velocity(s, velocity);
  }

  /// @brief One interval. When `max_reruns` trials cannot meet the tolerance (the specimen runs
  /// away faster than the platen can follow within one interval) the interval is halved and
  /// tried again, down to `min_interval`; the next intervals grow back to `interval`.
  template <class Sim, class Rig>
  void advance(Sim& s, Rig& r) {
    const std::uint64_t shortest =
        min_interval ? min_interval : std::max<std::uint64_t>(1, interval / 8);
    if (current_ == 0) current_ = interval;
    for (std::uint64_t len = current_;; len /= 2) {
      const bool last = len / 2 < shortest;
      if (try_interval(s, r, len, last && accept_best)) {
        current_ = std::min(interval, 2 * len);
        return;
      }
      if (last) {
        std::ostringstream m;
        m << "rollback control: no platen rate in [-" << max_velocity << ", " << advance_limit()
          << "] m/s keeps the feedback within " << tolerance * 100 << "% at t = " << s.st.time
          << " s, even over " << len << " steps (" << max_reruns << " trials each)";
        if (accept_best)
          m << " and " << misses - 1
            << " intervals were already accepted out of tolerance (max_misses " << max_misses
            << ")";
        m << "; raise max_velocity, max_reruns, max_misses or tolerance, or lower the rate";
        throw control_error(m.str());
      }
    }
  }

  /// @brief The fields that change during a run, for checkpoints (`describe(ar, c)`,
  /// io/checkpoint.hpp): with the settings above, which the caller sets as for the original run,
  /// they are where the control stands between two intervals. Keep this list in step with the
  /// members: a field left out would make a resumed run differ.
  template <class Ar, class Self>
  static void describe_state(Ar& ar, Self& c) {
    ar(c.misses, "rollback.misses");
    ar(c.y0, "rollback.y0");
    ar(c.t0, "rollback.t0");
    ar(c.velocity, "rollback.velocity");
    ar(c.response, "rollback.response");
    ar(c.sum_dy, "rollback.sum_dy");
    ar(c.sum_travel, "rollback.sum_travel");
    ar(c.max_error, "rollback.max_error");
    ar(c.current_, "rollback.current_interval");
  }
  template <class Ar>
  friend void describe(Ar& ar, rollback& c) {
    describe_state(ar, c);
  }
  template <class Ar>
  friend void describe(Ar& ar, const rollback& c) {
    describe_state(ar, c);
  }

private:
  double advance_limit() const { return std::min(max_velocity, max_advance_velocity); }

  std::uint64_t current_ = 0;  ///< length of the next interval, steps (0: `interval`)

  /// `steps` steps at platen speed `v`, reached from the last accepted speed over `ramp_steps`.
  template <class Sim, class Rig>
  void run_trial(Sim& s, Rig& r, double v, std::uint64_t steps) const {
    const std::uint64_t n = std::min(ramp_steps, steps);
    for (std::uint64_t k = 1; k <= n; ++k) {
      const double w = static_cast<double>(k) / static_cast<double>(n + 1);
      r.set_platen_velocity(s, velocity + w * (v - velocity));
      r.advance(s, 1);
    }
    r.set_platen_velocity(s, v);
    r.advance(s, steps - n);
  }

  template <class Sim, class Rig>
  bool try_interval(Sim& s, Rig& r, std::uint64_t steps, bool take_best) {
    const auto saved = snapshot(s);
    const std::size_t points = r.curve.size();
    const double T = static_cast<double>(steps) * s.dt;
    const double y_start = feedback(s, r);
    const double goal = target(s.st.time + T);
    const double scale = std::max(std::abs(goal), rate * T);
    // What the trials aim at: the target itself, or with correction < 1 and the feedback behind
    // its target the target's rate plus that share of the lag, inside half the tolerance band.
    const double aim = interval_aim(y_start, target(s.st.time) - y_start, goal, rate * T,
                                    correction, 0.5 * tolerance * scale);
    double v = velocity;
    if (response > 0)
      v = std::clamp((aim - y_start) / (response * T), -max_velocity, advance_limit());
    double v_prev = 0, miss_prev = 0;
    bool have_prev = false;
    double best_v = v, best_f = INFINITY;
    for (int trial = 0;; ++trial) {
      run_trial(s, r, v, steps);
      const double y_end = feedback(s, r);
      const double f = y_end - goal;
      if (on_trial) on_trial(s.st.time - T, trial, v, f / scale);
      if (std::abs(f) <= tolerance * scale) {
        max_error = std::max(max_error, std::abs(f) / scale);
        sum_dy = response_memory * sum_dy + (y_end - y_start);
        sum_travel = response_memory * sum_travel + v * T;
        if (sum_travel != 0) response = sum_dy / sum_travel;
        if (!(response > 0)) response = 0;  // past the peak: fall back to the secant next time
        velocity = v;
        ++r.intervals;
        log_interval(s, r, std::abs(f) / scale, false);
        return true;
      }
      if (std::abs(f) < std::abs(best_f)) best_v = v, best_f = f;
      restore(s, saved);
      r.truncate(points);
      ++r.reruns;
      r.rerun_steps += steps;
      if (trial + 1 >= max_reruns) {
        if (!take_best || ++misses > max_misses) return false;
        // Out of tolerance at the shortest interval: take the best rate found and go on.
        run_trial(s, r, best_v, steps);
        velocity = best_v;
        ++r.intervals;
        log_interval(s, r, std::abs(best_f) / scale, true);
        return true;
      }
      // Next rate: secant on the two latest trials' misses of the aim, else the response seen
      // in this trial.
      const double miss = y_end - aim;
      double next;
      if (have_prev && miss != miss_prev) {
        next = v - miss * (v - v_prev) / (miss - miss_prev);
      } else {
        const double resp = v != 0 ? (y_end - y_start) / (v * T) : 0.0;
        next = resp > 0 ? (aim - y_start) / (resp * T)
                        : v - std::copysign(0.5 * std::max(std::abs(v), 1e-3), miss);
      }
      v_prev = v;
      miss_prev = miss;
      have_prev = true;
      v = std::clamp(next, -max_velocity, advance_limit());
    }
  }
};

}  // namespace rockdem::control
