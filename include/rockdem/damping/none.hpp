#pragma once
/// @file
/// @brief No damping: the undamped (energy-conserving) scene.

#include "rockdem/damping/concepts.hpp"

namespace rockdem::damping {

struct none {
  static constexpr bool viscous = false;
  static constexpr bool local = false;
  static constexpr bool implicit = false;
  static void validate() {}
  static double coefficient(double, double) { return 0.0; }
  static double local_factor() { return 0.0; }
};

static_assert(Damper<none>);
static_assert(!Damper<int>);

}  // namespace rockdem::damping
