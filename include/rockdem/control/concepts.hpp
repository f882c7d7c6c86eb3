#pragma once
/// @file
/// @brief The loading-controller slot, and the feedback variables a servo can hold on a ramp.

#include "rockdem/measure/curve.hpp"

#include <concepts>
#include <stdexcept>

namespace rockdem::control {

/// @brief A controller could not keep its variable within tolerance (e.g. the rollback limit
/// was reached). The message says which interval and what was tried.
class control_error : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// @brief A loading controller drives a test: `start` sets the platen going, `advance` runs one
/// control interval (at least one step) and leaves the test in an accepted state.
template <class C, class Sim, class Rig>
concept LoadingController = requires(C& c, Sim& sim, Rig& rig) {
  {c.start(sim, rig)};
  {c.advance(sim, rig)};
};

/// @brief A feedback variable: a scalar read off the test that should grow at a constant rate.
template <class F, class Sim, class Rig>
concept Feedback = requires(const F& f, const Sim& sim, const Rig& rig) {
  { f(sim, rig) } -> std::convertible_to<double>;
};

/// @brief Log an interval a controller accepted in the rig's interval_log, where the rig has one
/// (lab::rig): its end step, its end error relative to the controller's scale and whether that
/// is outside the controller's tolerance. measure::classify counts the intervals that end within
/// the post-peak fall, and a fall with one out of tolerance is not a followed branch.
template <class Sim, class Rig>
void log_interval(const Sim& s, Rig& r, double error, bool out_of_tolerance) {
  if constexpr (requires { r.interval_log.push_back(measure::control_interval{}); })
    r.interval_log.push_back(
        measure::control_interval{s.st.step, error, out_of_tolerance ? 1u : 0u});
}

}  // namespace rockdem::control
