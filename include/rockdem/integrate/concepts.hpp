#pragma once
/// @file
/// @brief The integrator slot: what the step calls on an integrator, and the optional
/// refinements that give it the threaded step and the wide lanes.

#include "rockdem/core/particles.hpp"

#include <concepts>
#include <cstddef>

namespace rockdem::integrate {

/// @brief What an update tells the step's instability check: the largest move of the step in
/// radii (dt |v| / r + dt |w|), the particle that made it, and whether every new position and
/// velocity is finite.
struct update_report {
  double max_relative_move = 0;
  std::size_t worst = 0;
  bool finite = true;
};

/// @brief An integrator advances the particles by one step from the loads of that step:
/// `I::advance(particles, loads, dt, local_alpha)` for every particle store (with and without
/// rotation) and load layout (explicit or implicit dashpots) a model can have, `local_alpha`
/// being the local damping factor (0: none), in the space of the model's shape (core/space.hpp;
/// the plane by default). It declares its order of accuracy, which the property tests measure,
/// and its name.
template <class I, class Space = space<2>>
concept Integrator = requires(particle_store<false, Space>& p, particle_store<true, Space>& pr,
                              loads<false, false, Space>& l, loads<true, false, Space>& lr,
                              loads<false, true, Space>& li, loads<true, true, Space>& lri,
                              double dt, double alpha) {
  { I::order } -> std::convertible_to<int>;
  { I::name } -> std::convertible_to<const char*>;
  { I::advance(p, l, dt, alpha) } -> std::same_as<update_report>;
  { I::advance(pr, lr, dt, alpha) } -> std::same_as<update_report>;
  { I::advance(p, li, dt, alpha) } -> std::same_as<update_report>;
  { I::advance(pr, lri, dt, alpha) } -> std::same_as<update_report>;
};

/// @brief Optional refinement: the update of the particles [first, last) alone, with the same
/// bits as the whole update's. It buys the threaded step (ranges in parallel, the one-pass
/// schedule); without it the step updates on one thread.
template <class I, bool Rot, bool Implicit, class Space = space<2>>
concept RangeIntegrator = Integrator<I, Space> &&
    requires(particle_store<Rot, Space>& p, loads<Rot, Implicit, Space>& l, double dt, double alpha,
             std::size_t first, std::size_t last) {
  { I::advance(p, l, dt, alpha, first, last) } -> std::same_as<update_report>;
};

/// @brief Optional refinement: the range update told whether it may run AVX2 copies of its loops
/// (`wide_lanes`, checked against the processor by the step), with the same bits either way.
template <class I, bool Rot, bool Implicit, class Space = space<2>>
concept LaneIntegrator = RangeIntegrator<I, Rot, Implicit, Space> &&
    requires(particle_store<Rot, Space>& p, loads<Rot, Implicit, Space>& l, double dt, double alpha,
             std::size_t first, std::size_t last, bool wide_lanes) {
  { I::advance(p, l, dt, alpha, first, last, wide_lanes) } -> std::same_as<update_report>;
};

}  // namespace rockdem::integrate
