#pragma once
/// @file
/// @brief A reading of the paper's radial strain control (section 3.2, Fig 6) in which the error
/// is judged at every check, not only at the end of a rate interval, and a miss sends the run
/// back a fixed number of steps (the lookback), not to the interval's start: the paper computes
/// the error at every loading step and, where it is too large, returns to an earlier step and
/// restarts with a new rate, while it revises the rate every 20,000 steps.

#include "rockdem/control/concepts.hpp"
#include "rockdem/control/feedback.hpp"
#include "rockdem/control/rollback.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/sim/build.hpp"

#include <algorithm>
#include <any>
#include <cmath>
#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace rockdem::control {

/// @brief Rate control judged at every check, with a rollback over a sliding window.
///
/// Target y*(t) = y0 + rate (t - t0), as control::rollback. The platen runs at one rate, revised
/// every `interval` steps from the response dy/d(platen travel) of the accepted intervals
/// (weighted by `response_memory`, aimed by control::interval_aim). Every
/// `check_every` steps the error e = (y - y*(t)) / scale, scale = max(|y*(t)|, rate T) with T the
/// interval's duration, is judged (from the end of the first `settle_intervals` intervals on):
/// within +-`tolerance` the state is kept in a window of the checks of the last `lookback` steps.
/// Outside it a search starts: back `first_lookback` steps, one platen rate from there (a first
/// guess from the response, then steps that double until one trial has missed on each side, then
/// bisection) such that every check up to the missed one is within the tolerance; where
/// `max_reruns` trials find none, twice as far back, up to the window's oldest check. The run goes
/// on from the missed check at the rate found. When no lookback gives one, the trial that ran
/// furthest within the tolerance is run again and accepted out of it (counted in `misses`): the
/// checks are not judged until one is back within the tolerance, the platen does not advance
/// while the feedback is ahead of its target, and no later search goes back across the miss. With
/// accept_best = false, or past `max_misses`, the run stops with control_error instead. Each
/// interval is counted in the rig's `intervals` and logged (control::log_interval) with the
/// largest error of its checks, out of tolerance if one of them was.
///
/// control::rollback judges once per interval and goes back to the interval's start. This control
/// judges the whole path, which is stricter, and goes back a fixed span, so that a revised rate
/// can act before the check where the feedback left its band: a crack burst seen at a check is
/// answered by a rate from up to `lookback` steps earlier.
template <class Feedback = radial_strain>
struct sliding_rollback {
  Feedback feedback{};
  double rate = 1.0;               ///< dy*/dt, units of y per s
  std::uint64_t interval = 1000;   ///< steps between rate revisions (a multiple of check_every)
  std::uint64_t check_every = 50;  ///< steps between checks of the error
  std::uint64_t lookback = 1000;   ///< the most steps back on a miss (a multiple of check_every)
  /// @brief Steps back of a search's first trials; where no rate passes, twice as many, up to
  /// `lookback`. A short one answers a miss by a rate change just before it (a crack burst that
  /// has begun is arrested by backing off at once); a long one lets the new rate act before
  /// the burst, which the feedback sees only after a stress wave's transit.
  std::uint64_t first_lookback = 200;
  double tolerance = 0.05;  ///< relative error allowed at every check (paper: 5%)
  /// @brief Intervals from the start in which the checks are not judged. The feedback answers
  /// the platen only after a stress wave has crossed the specimen, so at the start it lags its
  /// ramp by that delay, which is more than the tolerance while the target is small (500 disks,
  /// 1,000-step intervals: 11% of the scale after one interval, 5% after two, 0.1% after three).
  std::uint64_t settle_intervals = 3;
  int max_reruns = 12;            ///< trials per lookback of a search
  bool accept_best = true;        ///< see the class comment
  std::uint64_t max_misses = 50;  ///< the run stops past this many misses
  /// @brief Misses accepted out of tolerance: searches that found no rate, and misses fewer than
  /// `lookback` steps after the start of the window (an accepted miss), with no search.
  std::uint64_t misses = 0;
  double max_velocity = 0.5;                                              ///< m/s, both directions
  double max_advance_velocity = std::numeric_limits<double>::infinity();  ///< m/s, advancing
  double initial_velocity = 0.05;  ///< m/s, until the first revision
  double response_memory = 0.75;   ///< as control::rollback::response_memory
  double correction = 0.3;         ///< as control::rollback::correction
  double max_error = 0;            ///< largest accepted relative error
  /// @brief Optional: told of every trial of a search (the time it starts from, the trial
  /// number, its rate, its relative error at the check where it ended: the first one outside
  /// the tolerance, or the missed check itself for the trial that passes).
  std::function<void(double, int, double, double)> on_trial;

  double y0 = 0, t0 = 0, velocity = 0;

  void validate() const {
    require_positive("sliding_rollback_rate", rate);
    require_positive("sliding_rollback_tolerance", tolerance);
    require_positive("sliding_rollback_max_velocity", max_velocity);
    if (!(max_advance_velocity > 0.0))
      detail::throw_range("sliding_rollback_max_advance_velocity", max_advance_velocity,
                          "(0, inf]");
    require_positive("sliding_rollback_initial_velocity", initial_velocity);
    if (!(response_memory >= 0.0 && response_memory < 1.0))
      detail::throw_range("sliding_rollback_response_memory", response_memory, "[0, 1)");
    if (!(correction > 0.0 && correction <= 1.0))
      detail::throw_range("sliding_rollback_correction", correction, "(0, 1]");
    if (check_every == 0)
      throw parameter_error("sliding_rollback check_every = 0 steps; allowed range [1, inf)");
    if (interval == 0 || interval % check_every != 0)
      throw parameter_error("sliding_rollback interval = " + std::to_string(interval) +
                            " steps; allowed: a positive multiple of check_every (" +
                            std::to_string(check_every) + ")");
    if (lookback == 0 || lookback % check_every != 0)
      throw parameter_error("sliding_rollback lookback = " + std::to_string(lookback) +
                            " steps; allowed: a positive multiple of check_every (" +
                            std::to_string(check_every) + ")");
    if (first_lookback == 0)
      throw parameter_error("sliding_rollback first_lookback = 0 steps; allowed range [1, inf)");
    if (max_reruns < 1)
      throw parameter_error("sliding_rollback max_reruns = " + std::to_string(max_reruns) +
                            " is outside the allowed range [1, inf)");
  }
  double target(double t) const { return y0 + rate * (t - t0); }

  template <class Sim, class Rig>
  void start(Sim& s, Rig& r) {
    validate();
    y0 = feedback(s, r);
    t0 = s.st.time;
    step0_ = s.st.step;
    velocity = initial_velocity;
    misses = 0;
    max_error = 0;
    book_ = bookkeeping{};
    book_.y_mark = y0;
    book_.travel_mark = r.platen_displacement(s);
    window_ = window_of<Sim>{keep(s, r)};
    r.set_platen_velocity(s, velocity);
  }

  /// @brief Run to the next interval boundary, every check within the tolerance (or a failed
  /// search accepted out of it), then revise the rate.
  template <class Sim, class Rig>
  void advance(Sim& s, Rig& r) {
    if (!window_.has_value()) start(s, r);
    const std::uint64_t done = s.st.step - step0_;
    const std::uint64_t boundary = step0_ + (done / interval + 1) * interval;
    while (s.st.step < boundary) {
      r.set_platen_velocity(s, velocity);
      r.advance(s, std::min(check_every, boundary - s.st.step));
      const double e = error(s, r);
      if (judge(s, e)) {
        commit(s, r, e);
        continue;
      }
      if (s.st.step - window(s).front()->st.step < lookback) {
        // Too soon after the start of the window (an accepted miss, or the first check judged)
        // to go back `lookback` steps: accepted out of tolerance, as a failed search.
        accept_miss(s.st.time);
        book_.suspended = true;
        if (e > 0) velocity = std::min(velocity, 0.0);
        commit(s, r, e);
        continue;
      }
      search(s, r, s.st.step, e);
    }
    revise(s, r);
  }

private:
  /// What the control itself must restore when it goes back.
  struct bookkeeping {
    double sum_dy = 0, sum_travel = 0, response = 0;
    double y_mark = 0, travel_mark = 0;  ///< the feedback and the travel at the last boundary
    double interval_error = 0;           ///< the largest error of this interval's checks so far
    bool interval_missed = false;        ///< one of them accepted out of tolerance
    bool suspended = false;  ///< a failed search was accepted and the feedback is still out
  };
  /// An accepted check: where the test stood, and what the rig and the control had logged.
  template <class State>
  struct entry {
    State st;
    std::size_t points = 0, logged = 0;
    std::uint64_t intervals = 0;
    double velocity = 0, travel = 0;  ///< the platen's rate and travel there
    bookkeeping book;
  };

  std::uint64_t step0_ = 0;
  bookkeeping book_;
  template <class Sim>
  using entry_of = entry<std::decay_t<decltype(snapshot(std::declval<const Sim&>()))>>;
  /// Accepted checks, oldest first. Each is kept once and shared: a search's trials start from
  /// the same checks, and the window of each trial is a prefix of the one before the search.
  template <class Sim>
  using window_of = std::deque<std::shared_ptr<const entry_of<Sim>>>;
  /// The window: a window_of<Sim>, made by start() (the controller is a template on its
  /// feedback only, as control::rollback).
  std::any window_;

  template <class Sim>
  window_of<Sim>& window(const Sim&) {
    return *std::any_cast<window_of<Sim>>(&window_);
  }

  template <class Sim, class Rig>
  std::shared_ptr<const entry_of<Sim>> keep(const Sim& s, const Rig& r) const {
    auto x = std::make_shared<entry_of<Sim>>();
    x->st = snapshot(s);
    x->points = r.curve.size();
    x->logged = log_size(r);
    x->intervals = r.intervals;
    x->velocity = velocity;
    x->travel = r.platen_displacement(s);
    x->book = book_;
    return x;
  }

  template <class Rig>
  static std::size_t log_size(const Rig& r) {
    if constexpr (requires { r.interval_log.size(); })
      return r.interval_log.size();
    else
      return 0;
  }

  template <class Sim, class Rig>
  double error(const Sim& s, const Rig& r) const {
    const double goal = target(s.st.time);
    const double scale = std::max(std::abs(goal), rate * static_cast<double>(interval) * s.dt);
    return (feedback(s, r) - goal) / scale;
  }

  /// Whether the check just made (relative error e) lets the run go on: within the tolerance,
  /// not judged yet (settle_intervals), or out of it while a failed search is accepted (until
  /// the first check back within the tolerance).
  template <class Sim>
  bool judge(const Sim& s, double e) {
    if (s.st.step - step0_ < settle_intervals * interval) return true;
    if (std::abs(e) <= tolerance) {
      book_.suspended = false;
      return true;
    }
    return book_.suspended;
  }
  /// A judged check outside the tolerance (accepted while suspended).
  template <class Sim>
  bool out_of_tolerance(const Sim& s, double e) const {
    return s.st.step - step0_ >= settle_intervals * interval && !(std::abs(e) <= tolerance);
  }

  template <class Sim, class Rig>
  void go_back(Sim& s, Rig& r, const auto& x) {
    restore(s, x.st);
    r.truncate(x.points);
    if constexpr (requires { r.interval_log.resize(x.logged); }) r.interval_log.resize(x.logged);
    r.intervals = x.intervals;
    velocity = x.velocity;
    book_ = x.book;
  }

  /// Keep the check that the test has just passed (its relative error `e`), logging the
  /// interval where the check closes one.
  template <class Sim, class Rig>
  void commit(Sim& s, Rig& r, double e) {
    const bool missed = out_of_tolerance(s, e);
    if (s.st.step - step0_ >= settle_intervals * interval)
      max_error = std::max(max_error, std::abs(e));
    book_.interval_error = std::max(book_.interval_error, std::abs(e));
    book_.interval_missed = book_.interval_missed || missed;
    if ((s.st.step - step0_) % interval == 0) {
      ++r.intervals;
      log_interval(s, r, book_.interval_error, book_.interval_missed);
      const double dy = feedback(s, r) - book_.y_mark;
      const double travel = r.platen_displacement(s) - book_.travel_mark;
      book_.sum_dy = response_memory * book_.sum_dy + dy;
      book_.sum_travel = response_memory * book_.sum_travel + travel;
      book_.response = book_.sum_travel != 0 ? book_.sum_dy / book_.sum_travel : 0.0;
      if (!(book_.response > 0)) book_.response = 0;  // past the peak: keep the rate
      book_.y_mark = feedback(s, r);
      book_.travel_mark = r.platen_displacement(s);
      book_.interval_error = 0;
      book_.interval_missed = false;
    }
    auto& w = window(s);
    w.push_back(keep(s, r));
    // The oldest check kept: `lookback` steps before the next check.
    while (w.size() > 1 && s.st.step + check_every - w.front()->st.step > lookback) w.pop_front();
  }

  /// The next interval's rate, from the accepted intervals' response (control::rollback's first
  /// trial).
  template <class Sim, class Rig>
  void revise(Sim& s, Rig& r) {
    const double y = feedback(s, r);
    // A miss accepted with the feedback ahead of its target (a crack burst): no advance.
    if (book_.suspended && y > target(s.st.time)) velocity = std::min(velocity, 0.0);
    if (!(book_.response > 0)) return;
    const double T = static_cast<double>(interval) * s.dt;
    const double goal = target(s.st.time + T);
    const double scale = std::max(std::abs(goal), rate * T);
    const double aim =
        interval_aim(y, target(s.st.time) - y, goal, rate * T, correction, 0.5 * tolerance * scale);
    velocity = std::clamp((aim - y) / (book_.response * T), -max_velocity, advance_limit());
  }

  double advance_limit() const { return std::min(max_velocity, max_advance_velocity); }

  /// Count a miss accepted out of tolerance, or stop (accept_best = false, or max_misses) with
  /// control_error. `time`: the missed check's; `span`: the most steps back a search went (0: no
  /// search, the window was shorter than the lookback).
  void accept_miss(double time, std::uint64_t span = 0) {
    if (accept_best && ++misses <= max_misses) return;
    std::ostringstream m;
    m << "sliding_rollback control: the check at t = " << time << " s is off its target by more "
      << "than " << tolerance * 100 << "%";
    if (span > 0)
      m << ", and no platen rate in [-" << max_velocity << ", " << advance_limit()
        << "] m/s from up to " << span << " steps before it keeps every check within it ("
        << max_reruns << " trials per lookback)";
    else
      m << ", fewer than lookback = " << lookback << " steps after an accepted miss or the start";
    if (accept_best)
      m << "; " << misses - 1 << " misses were already accepted out of tolerance (max_misses "
        << max_misses << ")";
    m << "; raise lookback, max_velocity, max_reruns, max_misses or tolerance, or lower the rate";
    throw control_error(m.str());
  }

  /// Run from the current state at rate v, checking every check_every steps, up to step `end`
  /// or the first check that does not pass: the number of checks passed (each committed: kept
  /// in the window, its interval logged), and in `e` the error where it stopped.
  template <class Sim, class Rig>
  std::uint64_t run_checked(Sim& s, Rig& r, double v, std::uint64_t end, double& e) {
    std::uint64_t passed = 0;
    e = 0;
    velocity = v;
    while (s.st.step < end) {
      r.set_platen_velocity(s, v);
      r.advance(s, std::min(check_every, end - s.st.step));
      e = error(s, r);
      if (!judge(s, e)) return passed;
      commit(s, r, e);
      ++passed;
    }
    return passed;
  }

  /// A check at step `missed` fell outside the tolerance (error e): go back `first_lookback`
  /// steps and search one rate from there that passes every check up to `missed`; where none
  /// does, go back twice as far, up to the window's oldest check (`lookback` steps).
  template <class Sim, class Rig>
  void search(Sim& s, Rig& r, std::uint64_t missed, double e_missed) {
    const auto w = window(s);  // the accepted checks before the miss, oldest first (shared)
    const double travel_missed = r.platen_displacement(s);
    const double scale_missed =
        std::max(std::abs(target(s.st.time)), rate * static_cast<double>(interval) * s.dt);
    std::size_t best_from = 0;
    double best_v = 0;
    std::uint64_t best_passed = 0;
    double best_e = INFINITY;
    bool have_best = false;
    for (std::uint64_t back = std::min(first_lookback, lookback);; back *= 2) {
      // The latest accepted check at least `back` steps before the miss (the oldest if none).
      std::size_t k = w.size() - 1;
      while (k > 0 && missed - w[k]->st.step < back) --k;
      const auto& from = *w[k];
      const double span = static_cast<double>(missed - from.st.step) * s.dt;
      // The rate that the failed path ran at on average, and a first correction from the
      // response.
      const double v_path = (travel_missed - from.travel) / span;
      double step = 0.5 * std::max(std::abs(v_path), initial_velocity);
      double v = from.book.response > 0
                     ? v_path - e_missed * scale_missed / (from.book.response * span)
                     : v_path - std::copysign(step, e_missed);
      v = std::clamp(v, -max_velocity, advance_limit());
      double lo = -std::numeric_limits<double>::infinity();  // rates that fell behind: faster
      double hi = std::numeric_limits<double>::infinity();   // rates that ran ahead: slower
      for (int trial = 0; trial < max_reruns; ++trial) {
        go_back(s, r, from);
        window(s).assign(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(k) + 1);
        double e = 0;
        const std::uint64_t passed = run_checked(s, r, v, missed, e);
        if (on_trial) on_trial(from.st.time, trial, v, e);
        if (s.st.step == missed && judge(s, e)) return;  // every check passed: go on from here
        ++r.reruns;
        r.rerun_steps += s.st.step - from.st.step;
        // The best trial: the one whose path ran the furthest within the tolerance, then the
        // one nearest to it where it left.
        const std::uint64_t reached = from.st.step + passed * check_every;
        const std::uint64_t best_reached =
            have_best ? w[best_from]->st.step + best_passed * check_every : 0;
        if (!have_best || reached > best_reached ||
            (reached == best_reached && std::abs(e) < std::abs(best_e)))
          best_from = k, best_v = v, best_passed = passed, best_e = e, have_best = true;
        if (e > 0)
          hi = std::min(hi, v);
        else
          lo = std::max(lo, v);
        double next;
        if (std::isfinite(lo) && std::isfinite(hi)) {
          next = 0.5 * (lo + hi);
        } else {
          next = std::isfinite(hi) ? hi - step : lo + step;
          step *= 2;
        }
        next = std::clamp(next, -max_velocity, advance_limit());
        if (next == v) break;  // held at a speed limit: no other rate to try on this side
        v = next;
      }
      if (k == 0) break;
    }
    const auto& from = *w[best_from];
    go_back(s, r, from);
    window(s).assign(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(best_from) + 1);
    accept_miss(static_cast<double>(missed - step0_) * s.dt + t0, missed - w.front()->st.step);
    // The trial that ran the furthest within the tolerance, again (the state was restored
    // exactly), accepted out of tolerance from its first check outside it until the feedback is
    // back within it.
    velocity = best_v;
    while (s.st.step < missed) {
      r.set_platen_velocity(s, best_v);
      r.advance(s, std::min(check_every, missed - s.st.step));
      const double e = error(s, r);
      if (!judge(s, e)) book_.suspended = true;
      commit(s, r, e);
    }
    if (book_.suspended && feedback(s, r) > target(s.st.time)) velocity = std::min(velocity, 0.0);
    auto& win = window(s);  // no later search goes back across the accepted miss
    win.erase(win.begin(), win.end() - 1);
  }
};

}  // namespace rockdem::control
