#pragma once
/// @file
/// @brief What a simulation holds in memory, by part: the capacities of its containers.

#include "rockdem/sim/simulation.hpp"

#include <cstddef>
#include <vector>

namespace rockdem {

/// @brief Bytes held by a simulation's containers (capacities, not sizes), by part. The
/// neighbour grid, the exclusion lists and the candidate pairs live only during a rebuild
/// (rebuild_neighbors frees them), so between rebuilds `scratch` is the step's small per-chunk
/// lists alone.
struct memory_report {
  std::size_t particles = 0;  ///< positions, velocities, radii, inverse masses (and rotation)
  std::size_t bonds = 0;      ///< bond records
  std::size_t contacts = 0;   ///< candidate contact and platen-contact records
  std::size_t loads = 0;      ///< forces, torques, damping blocks
  std::size_t rebuild = 0;    ///< positions (and platen points) at the last neighbour rebuild
  std::size_t scratch = 0;    ///< grid, exclusions, pairs, per-chunk lists, platen terms
  std::size_t cracks = 0;     ///< the crack log's records (grows as bonds break)

  std::size_t total() const {
    return particles + bonds + contacts + loads + rebuild + scratch + cracks;
  }
};

namespace detail {

template <class V>
std::size_t capacity_bytes(const V& v) {
  if constexpr (requires { v.capacity(); })
    return v.capacity() * sizeof(typename V::value_type);
  else
    return 0;
}

template <class V>
std::size_t nested_bytes(const std::vector<V>& v) {
  std::size_t b = capacity_bytes(v);
  for (const auto& inner : v) b += capacity_bytes(inner);
  return b;
}

}  // namespace detail

/// @brief The memory a simulation holds now, by part.
template <class M>
memory_report memory_of(const simulation<M>& sim) {
  using detail::capacity_bytes;
  using detail::nested_bytes;
  const auto& st = sim.st;
  const auto& p = st.particles;
  const auto& w = sim.work;
  memory_report m;
  m.particles =
      capacity_bytes(p.x) + capacity_bytes(p.v) + capacity_bytes(p.r) + capacity_bytes(p.inv_mass);
  if constexpr (M::rotational)
    m.particles += capacity_bytes(p.rot.theta) + capacity_bytes(p.rot.omega) +
                   capacity_bytes(p.rot.inv_inertia);
  m.bonds = capacity_bytes(st.bonds);
  m.contacts = capacity_bytes(st.contacts) + capacity_bytes(st.wall_contacts);
  m.loads = capacity_bytes(w.load.f) + capacity_bytes(w.load.torque) + capacity_bytes(w.load.block);
  m.rebuild = capacity_bytes(st.x_at_rebuild) + capacity_bytes(st.wall_at_rebuild);
  m.scratch = w.cells.bytes() + w.excluded.bytes() + capacity_bytes(w.pairs) +
              capacity_bytes(w.broken) + capacity_bytes(w.wall) + capacity_bytes(w.wall_at) +
              capacity_bytes(w.bond_at) + capacity_bytes(w.contact_at) +
              nested_bytes(w.chunk_cracks) + nested_bytes(w.deferred_bonds) +
              nested_bytes(w.deferred_contacts) + capacity_bytes(w.chunk_ns) + w.stamps.bytes() +
              capacity_bytes(w.gaps.gap);
  if constexpr (requires { st.log.cracks; }) m.cracks = capacity_bytes(st.log.cracks);
  return m;
}

}  // namespace rockdem
