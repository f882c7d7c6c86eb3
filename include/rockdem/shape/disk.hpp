#pragma once
/// @file
/// @brief The 2D disk: a cylinder of unit thickness.

#include "rockdem/shape/concepts.hpp"

#include <numbers>

namespace rockdem::shape {

/// @brief A disk of unit thickness (2D; every quantity is per metre of thickness).
struct disk {
  static constexpr int dimension = 2;
  /// @brief Mass per unit thickness, kg/m: rho * pi * r^2.
  static constexpr double mass(double density, double radius) {
    return density * std::numbers::pi * radius * radius;
  }
  /// @brief Polar moment of inertia per unit thickness, kg m: m r^2 / 2.
  static constexpr double inertia(double mass, double radius) {
    return 0.5 * mass * radius * radius;
  }
};

static_assert(Shape<disk>);
static_assert(!Shape<int>);

}  // namespace rockdem::shape
