#pragma once
/// @file
/// @brief Basic types: the 2D vector, indices, the perpendicular and the 2D cross product.

#include <Eigen/Core>

#include <cstdint>

namespace rockdem {

/// @brief Position, velocity or force in the plane (m, m/s, N/m).
using vec2 = Eigen::Vector2d;
/// @brief Particle index. 32 bits: bonds and contacts store two of them.
using index_t = std::uint32_t;

/// @brief The vector turned +90 degrees: the tangent `t` of a contact with normal `n` (n x t = 1).
inline vec2 perp(const vec2& v) { return {-v.y(), v.x()}; }
/// @brief The z component of the 2D cross product a x b.
inline double cross(const vec2& a, const vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace rockdem
