#pragma once
/// @file
/// @brief Particle data, structure of arrays, and the per-step loads the force passes produce.

#include "rockdem/core/space.hpp"
#include "rockdem/core/types.hpp"

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <limits>
#include <vector>

namespace rockdem {

/// @brief Rotational degrees of freedom, present only when a law needs them, typed from the
/// space (core/space.hpp).
template <bool Rotational, class Space = space<2>>
struct rotation_fields {
  std::vector<typename Space::angle> theta;  ///< rotation, rad
  std::vector<typename Space::spin> omega;   ///< angular velocity, rad/s
  std::vector<double> inv_inertia;           ///< 1 / I, 1/(kg m)
  bool operator==(const rotation_fields&) const = default;
};
template <class Space>
struct rotation_fields<false, Space> {
  bool operator==(const rotation_fields&) const = default;
};

/// @brief Particles as a structure of arrays, typed from the space (core/space.hpp; the model's
/// is the shape's, model<>::space). Positions and velocities are the space's vectors stored
/// contiguously; indices are stable for the life of a simulation (gauges refer to them).
template <bool Rotational, class Space = space<2>>
struct particle_store {
  static constexpr bool rotational = Rotational;
  using space_type = Space;
  using vector_type = typename Space::vector;
  std::vector<vector_type> x;    ///< centre, m
  std::vector<vector_type> v;    ///< velocity, m/s (leapfrog: at the half step)
  std::vector<double> r;         ///< radius, m
  std::vector<double> inv_mass;  ///< 1 / m, m/kg (per unit thickness)
  [[no_unique_address]] rotation_fields<Rotational, Space> rot;

  std::size_t size() const { return x.size(); }
  double mass(std::size_t i) const { return 1.0 / inv_mass[i]; }
  typename Space::spin omega(std::size_t i) const {
    if constexpr (Rotational)
      return rot.omega[i];
    else
      return zero_of<typename Space::spin>();
  }
  bool operator==(const particle_store&) const = default;
};

/// @brief Loads accumulated during one step (scratch, not part of the state), typed from the
/// space as the particle store is.
template <bool Rotational, bool Implicit, class Space = space<2>>
struct loads {
  static constexpr bool rotational = Rotational;
  static constexpr bool implicit = Implicit;
  using space_type = Space;
  using vector_type = typename Space::vector;
  using block_type = typename Space::block;
  std::vector<vector_type> f;                ///< force, N/m
  std::vector<typename Space::spin> torque;  ///< N m/m (empty when not rotational)
  std::vector<block_type> block;             ///< empty unless dashpots are implicit

  void reset(std::size_t n) {
    f.assign(n, zero_of<vector_type>());
    if constexpr (Rotational) torque.assign(n, zero_of<typename Space::spin>());
    if constexpr (Implicit) block.assign(n, block_type{});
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
    std::memset(static_cast<void*>(f.data() + begin), 0, n * sizeof(vector_type));
    if constexpr (Rotational)
      std::memset(static_cast<void*>(torque.data() + begin), 0, n * sizeof(typename Space::spin));
    if constexpr (Implicit)
      // cppcheck-suppress memsetClassFloat ; IEEE 754 floats, asserted above
      std::memset(static_cast<void*>(block.data() + begin), 0, n * sizeof(block_type));
  }

  /// @brief Apply a generalized force s * (g_t, g_r) to particle i.
  void add(std::size_t i, double s, const vector_type& gt, const typename Space::spin& gr) {
    f[i] += s * gt;
    if constexpr (Rotational) torque[i] += s * gr;
  }
  /// @brief A dashpot's implicit part c g g^T on particle i (the space's block adds it).
  void add_block(std::size_t i, double c, const vector_type& gt, const typename Space::spin& gr) {
    if constexpr (Implicit) block[i].template add<Rotational>(c, gt, gr);
  }
};

}  // namespace rockdem
