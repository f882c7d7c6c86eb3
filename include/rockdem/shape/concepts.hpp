#pragma once
/// @file
/// @brief The particle shape slot: what the engine asks of a shape.

#include <concepts>

namespace rockdem::shape {

/// @brief A particle shape gives mass and rotational inertia from density and radius, and the
/// dimension of the space it lives in. The laws never see the shape: they see the kinematics
/// (normal, overlap, relative velocities) that the engine derives from positions and radii, so
/// a 3D sphere can be added beside the disk without touching the laws' callers.
template <class S>
concept Shape = requires(double rho, double r, double m) {
  { S::dimension } -> std::convertible_to<int>;
  { S::mass(rho, r) } -> std::same_as<double>;
  { S::inertia(m, r) } -> std::same_as<double>;
};

}  // namespace rockdem::shape
