#pragma once
/// @file
/// @brief Particle data, structure of arrays, and the per-step loads the force passes produce.

#include "rockdem/core/types.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <limits>
#include <vector>

namespace rockdem {

/// @brief Rotational degrees of freedom, present only when a law needs them.
template <bool Rotational>
struct rotation_fields {
  std::vector<double> theta;        ///< rotation, rad
  std::vector<double> omega;        ///< angular velocity, rad/s
  std::vector<double> inv_inertia;  ///< 1 / I, 1/(kg m)
  bool operator==(const rotation_fields&) const = default;
};
template <>
struct rotation_fields<false> {
  bool operator==(const rotation_fields&) const = default;
};

/// @brief Particles as a structure of arrays. Positions and velocities are 2-vectors stored
/// contiguously; indices are stable for the life of a simulation (gauges refer to them).
template <bool Rotational>
struct particle_store {
  static constexpr bool rotational = Rotational;
  std::vector<vec2> x;           ///< centre, m
  std::vector<vec2> v;           ///< velocity, m/s (leapfrog: at the half step)
  std::vector<double> r;         ///< radius, m
  std::vector<double> inv_mass;  ///< 1 / m, m/kg (per unit thickness)
  [[no_unique_address]] rotation_fields<Rotational> rot;

  std::size_t size() const { return x.size(); }
  double mass(std::size_t i) const { return 1.0 / inv_mass[i]; }
  double omega(std::size_t i) const {
    if constexpr (Rotational)
      return rot.omega[i];
    else
      return 0.0;
  }
  bool operator==(const particle_store&) const = default;
};

/// @brief The symmetric 3x3 (force, torque) damping block of one particle: the sum over its
/// dashpots of c g g^T, g = (g_t, g_r) being the dashpot's Jacobian on this particle. Stored as
/// float: it only scales the implicit part of the dashpots (a relative rounding of 6e-8 in the
/// damping, never in the springs), and halves the largest per-particle scratch array.
struct damping_block {
  float xx = 0, xy = 0, yy = 0, xw = 0, yw = 0, ww = 0;
};

/// @brief Loads accumulated during one step (scratch, not part of the state).
template <bool Rotational, bool Implicit>
struct loads {
  static constexpr bool rotational = Rotational;
  static constexpr bool implicit = Implicit;
  std::vector<vec2> f;               ///< force, N/m
  std::vector<double> torque;        ///< N m/m (empty when not rotational)
  std::vector<damping_block> block;  ///< empty unless dashpots are implicit

  void reset(std::size_t n) {
    f.assign(n, vec2::Zero());
    if constexpr (Rotational) torque.assign(n, 0.0);
    if constexpr (Implicit) block.assign(n, damping_block{});
  }
  /// @brief Size for n particles without clearing (the step clears chunk by chunk).
  void resize(std::size_t n) {
    f.resize(n);
    if constexpr (Rotational) torque.resize(n);
    if constexpr (Implicit) block.resize(n);
  }
  /// @brief Clear the loads of particles [begin, end).
  void zero(std::size_t begin, std::size_t end) {
    // memset: all bits zero is +0.0 in IEEE doubles and floats (checked below), and the
    // library's memset stores whole vector registers where std::fill of Eigen pairs and of
    // 24-byte blocks stores 16 bytes at a time.
    static_assert(std::numeric_limits<double>::is_iec559 && std::numeric_limits<float>::is_iec559,
                  "loads::zero clears doubles and floats by memset: IEEE 754 needed");
    if (end <= begin) return;
    const std::size_t n = end - begin;
    std::memset(static_cast<void*>(f.data() + begin), 0, n * sizeof(vec2));
    if constexpr (Rotational) std::memset(torque.data() + begin, 0, n * sizeof(double));
    if constexpr (Implicit)
      // cppcheck-suppress memsetClassFloat ; IEEE 754 floats, asserted above
      std::memset(static_cast<void*>(block.data() + begin), 0, n * sizeof(damping_block));
  }

  /// @brief Apply a generalized force s * (g_t, g_r) to particle i.
  void add(std::size_t i, double s, const vec2& gt, double gr) {
    f[i] += s * gt;
    if constexpr (Rotational) torque[i] += s * gr;
  }
  /// @brief A dashpot's implicit part c g g^T on particle i.
  void add_block(std::size_t i, double c, const vec2& gt, double gr) {
    if constexpr (Implicit) {
      damping_block& b = block[i];
      b.xx = static_cast<float>(b.xx + c * gt.x() * gt.x());
      b.xy = static_cast<float>(b.xy + c * gt.x() * gt.y());
      b.yy = static_cast<float>(b.yy + c * gt.y() * gt.y());
      if constexpr (Rotational) {
        b.xw = static_cast<float>(b.xw + c * gt.x() * gr);
        b.yw = static_cast<float>(b.yw + c * gt.y() * gr);
        b.ww = static_cast<float>(b.ww + c * gr * gr);
      }
    }
  }
};

}  // namespace rockdem
