#pragma once
/// @file
/// @brief What a bond law sees of a bonded pair at one step, and what it returns.

#include "rockdem/core/types.hpp"

namespace rockdem::bond {

/// @brief Relative motion of a bonded pair (a, b) at one step. Sign conventions: `n` points from
/// a to b, the tangent is t = perp(n). The bond's contact point is the midpoint of the centres,
/// so both lever arms are d/2; with d = L at rest this is eq 2's L/2, and using the current d/2
/// makes a rigid rotation of the pair give exactly zero shear velocity (objectivity).
struct kinematics {
  vec2 n;           ///< unit normal from a to b
  double distance;  ///< current centre distance d, m
  double vn;        ///< (v_b - v_a) . n, m/s (positive when the pair separates)
  double vs;        ///< (v_b - v_a) . t - (d/2)(w_a + w_b), m/s (eq 2, rate form)
  double dw;        ///< w_b - w_a, rad/s (eq 3, rate form)
};

/// @brief Spring forces of a bond, per unit thickness, in the bond frame. `fn > 0` is
/// compression (the paper's sign: sigma < 0 is tension). Each scalar acts along the Jacobian of
/// the relative displacement it resists, written (force, torque) per particle:
/// g_n = (-n, 0) on a and (n, 0) on b; g_s = (-t, -d/2) on a and (t, -d/2) on b;
/// g_theta = (0, -1) on a and (0, 1) on b. The load on particle p is
/// fn*g_n(p) + fs*g_s(p) + m*g_theta(p): compression pushes b along +n (docs/laws.md).
struct force {
  double fn = 0;  ///< normal force, N/m, positive in compression
  double fs = 0;  ///< shear force, N/m
  double m = 0;   ///< moment, N m/m
};

/// @brief The part of `kinematics` that a lane update reads (bond/concepts.hpp, LaneBondLaw),
/// for T a number or a vector of numbers, one per bond.
template <class T>
struct lane_kinematics {
  T distance;  ///< current centre distance d, m
  T vs;        ///< shear velocity (eq 2, rate form), m/s
  T dw;        ///< w_b - w_a, rad/s
};

/// @brief `force` on numbers or lanes: the whole load of one step.
template <class T>
struct lane_force {
  T fn;  ///< normal force, N/m, positive in compression
  T fs;  ///< shear force, N/m
  T m;   ///< moment, N m/m
};

}  // namespace rockdem::bond
