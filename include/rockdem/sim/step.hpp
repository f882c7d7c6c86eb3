#pragma once
/// @file
/// @brief One time step: neighbour update, the bond, contact and wall passes, the integrator,
/// the platens' motion. The order is fixed and every sum runs in index order, so a run is
/// reproducible bit for bit.

#include "rockdem/core/lanes.hpp"
#include "rockdem/damping/critical_viscous.hpp"
#include "rockdem/sim/instability.hpp"
#include "rockdem/sim/kernels.hpp"
#include "rockdem/sim/neighbors.hpp"
#include "rockdem/sim/schedule.hpp"
#include "rockdem/sim/simulation.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace rockdem {

/// @brief Advance the simulation by one step. Throws instability_error if a particle moves more
/// than `max_relative_move` radii in one step or its state is not finite.
template <class M>
void step(simulation<M>& sim) {
  auto& st = sim.st;
  if (needs_rebuild(sim)) rebuild_neighbors(sim);
  const integrate::update_report rep = detail::loads_and_advance(sim);
  detail::check_stability(sim, rep);
  wall_reactions(sim);
  for (auto& wall : st.walls) wall.point += sim.dt * wall.velocity;
  st.time += sim.dt;
  ++st.step;
}

/// @brief Run `steps` steps, calling each observer as `obs(const simulation&)` after every step.
template <class M, class... Observers>
void run(simulation<M>& sim, std::uint64_t steps, Observers&&... obs) {
  for (std::uint64_t k = 0; k < steps; ++k) {
    step(sim);
    (obs(static_cast<const simulation<M>&>(sim)), ...);
  }
}

}  // namespace rockdem
