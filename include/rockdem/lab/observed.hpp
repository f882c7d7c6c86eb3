#pragma once
/// @file
/// @brief A loading controller run with a per-step observer (e.g. observe::energy_audit): the
/// controller drives the test through a view of the rig whose advance() calls the observer
/// before its first step (where a rollback may have restored an earlier state) and after every
/// step. Nothing else changes: the same steps, the same recorded curve, the same counters.

#include "rockdem/lab/rig.hpp"

#include <cstdint>
#include <vector>

namespace rockdem::lab {

/// @brief The rig `base` as a controller sees it, with `obs(sim)` called around every step.
/// Holds references only: the curve and the counters are the base rig's.
template <class M, class Observer>
struct observed_rig {
  rig<M>& base;
  Observer& obs;
  std::vector<measure::curve_point>& curve;
  std::uint64_t& intervals;
  std::uint64_t& reruns;
  std::uint64_t& rerun_steps;
  std::vector<measure::control_interval>& interval_log;

  observed_rig(rig<M>& r, Observer& o)
      : base(r),
        obs(o),
        curve(r.curve),
        intervals(r.intervals),
        reruns(r.reruns),
        rerun_steps(r.rerun_steps),
        interval_log(r.interval_log) {}

  double axial_strain(const simulation<M>& s) const { return base.axial_strain(s); }
  double radial_strain(const simulation<M>& s) const { return base.radial_strain(s); }
  double axial_stress(const simulation<M>& s) const { return base.axial_stress(s); }
  double platen_velocity(const simulation<M>& s) const { return base.platen_velocity(s); }
  void set_platen_velocity(simulation<M>& s, double v) const { base.set_platen_velocity(s, v); }
  double platen_displacement(const simulation<M>& s) const { return base.platen_displacement(s); }
  measure::curve_point point(const simulation<M>& s) const { return base.point(s); }
  void record(const simulation<M>& s) { base.record(s); }
  void truncate(std::size_t n) { base.truncate(n); }

  /// @brief The base rig's advance, one step at a time, with the observer before and after.
  void advance(simulation<M>& s, std::uint64_t n) {
    obs(static_cast<const simulation<M>&>(s));
    for (std::uint64_t k = 0; k < n; ++k) {
      base.advance(s, 1);
      obs(static_cast<const simulation<M>&>(s));
    }
  }
};

/// @brief `inner` driven through an observed_rig: pass it to run_compression in place of the
/// controller. The controller's own state stays in `inner` (checkpoint that one).
template <class Controller, class Observer>
struct observed_controller {
  Controller& inner;
  Observer& obs;

  template <class M>
  void start(simulation<M>& s, rig<M>& r) {
    observed_rig<M, Observer> view(r, obs);
    inner.start(s, view);
  }
  template <class M>
  void advance(simulation<M>& s, rig<M>& r) {
    observed_rig<M, Observer> view(r, obs);
    inner.advance(s, view);
  }
};

template <class Controller, class Observer>
observed_controller(Controller&, Observer&) -> observed_controller<Controller, Observer>;

}  // namespace rockdem::lab
