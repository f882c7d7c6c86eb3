#pragma once
/// @file
/// @brief Axial strain control: the top platen moves down at constant speed, the bottom one is
/// fixed (section 3.2).

#include "rockdem/core/error.hpp"

#include <cstdint>

namespace rockdem::control {

struct axial_strain {
  double velocity = 0.05;         ///< platen speed, m/s
  std::uint64_t interval = 1000;  ///< steps per advance (no control decisions are made)

  void validate() const {
    require_positive("platen_velocity", velocity);
    if (interval == 0) throw parameter_error("control interval = 0 steps; allowed range [1, inf)");
  }
  template <class Sim, class Rig>
  void start(Sim& s, Rig& r) {
    validate();
    r.set_platen_velocity(s, velocity);
  }
  template <class Sim, class Rig>
  void advance(Sim& s, Rig& r) {
    r.advance(s, interval);
    ++r.intervals;
  }

  /// @brief Nothing changes during a run (the platen speed is in the simulation state): an empty
  /// field list, for checkpoints (`describe(ar, c)`, io/checkpoint.hpp).
  template <class Ar>
  friend void describe(Ar&, const axial_strain&) {}
  template <class Ar>
  friend void describe(Ar&, axial_strain&) {}
};

}  // namespace rockdem::control
