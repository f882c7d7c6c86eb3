#pragma once
/// @file
/// @brief The types a space gives the engine: what a position, a velocity, a force, a rotation,
/// a spin and a particle's damping block are. A shape names its dimension (shape::Shape), and
/// model<> takes its space from it: the particle store, the loads and the simulation's state
/// are typed from `M::space`. Only the dimensions the engine steps have a space.

#include "rockdem/core/types.hpp"

#include <cmath>
#include <type_traits>

namespace rockdem {

/// @brief The symmetric 3x3 (force, torque) damping block of one disk: the sum over its
/// dashpots of c g g^T, g = (g_t, g_r) being the dashpot's Jacobian on this particle. Stored as
/// float: it only scales the implicit part of the dashpots (a relative rounding of 6e-8 in the
/// damping, never in the springs), and halves the largest per-particle scratch array.
struct damping_block {
  float xx = 0, xy = 0, yy = 0, xw = 0, yw = 0, ww = 0;

  /// @brief Add a dashpot's c g g^T, g = (gt, gr); the rotational terms only where the
  /// particles rotate.
  template <bool Rotational>
  void add(double c, const vec2& gt, double gr) {
    xx = static_cast<float>(xx + c * gt.x() * gt.x());
    xy = static_cast<float>(xy + c * gt.x() * gt.y());
    yy = static_cast<float>(yy + c * gt.y() * gt.y());
    if constexpr (Rotational) {
      xw = static_cast<float>(xw + c * gt.x() * gr);
      yw = static_cast<float>(yw + c * gt.y() * gr);
      ww = static_cast<float>(ww + c * gr * gr);
    }
  }
};

/// @brief The types of a D-dimensional scene; defined only for the dimensions the engine steps.
template <int D>
struct space;

/// @brief The plane (2D disks, per unit thickness): 2 translations and one rotation about the
/// out-of-plane axis per particle.
template <>
struct space<2> {
  static constexpr int dimension = 2;
  static constexpr int translations = 2;  ///< translational degrees of freedom per particle
  static constexpr int rotations = 1;     ///< rotational degrees of freedom per particle
  using vector = vec2;                    ///< position (m), velocity (m/s), force (N/m)
  using angle = double;                   ///< rotation about the normal of the plane, rad
  using spin = double;                    ///< angular velocity (rad/s), torque (N m/m)
  using block = damping_block;            ///< a particle's implicit damping block
};

/// @brief The zero of a space's number or vector type (a double's 0.0, an Eigen vector's Zero()).
template <class T>
T zero_of() {
  if constexpr (std::is_arithmetic_v<T>)
    return T(0);
  else
    return T::Zero();
}

/// @brief The magnitude of a space's number or vector (|w| of a plane's spin, |v| of a vector).
template <class T>
double magnitude(const T& v) {
  if constexpr (std::is_arithmetic_v<T>)
    return std::abs(v);
  else
    return v.norm();
}

/// @brief The dot product of two of a space's numbers or vectors (a spin with a spin, a vector
/// with a vector).
template <class T>
double dot_of(const T& a, const T& b) {
  if constexpr (std::is_arithmetic_v<T>)
    return a * b;
  else
    return a.dot(b);
}

/// @brief The number of components of a space's number (1) or vector, and component k of it.
template <class T>
inline constexpr int components_of = [] {
  if constexpr (std::is_arithmetic_v<T>)
    return 1;
  else
    return static_cast<int>(T::SizeAtCompileTime);
}();
template <class T>
auto& component(T& v, int k) {
  if constexpr (std::is_arithmetic_v<std::remove_const_t<T>>) {
    (void)k;
    return v;
  } else {
    return v[k];
  }
}

/// @brief Whether the engine steps scenes of dimension D: whether space<D> is defined.
template <int D>
inline constexpr bool supported_dimension = requires {
  typename space<D>::vector;
};

}  // namespace rockdem
