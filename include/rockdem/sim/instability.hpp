#pragma once
/// @file
/// @brief The step's instability check and its message.

#include "rockdem/core/error.hpp"
#include "rockdem/integrate/concepts.hpp"
#include "rockdem/sim/simulation.hpp"

#include <sstream>

namespace rockdem::detail {

/// @brief Throws instability_error, naming the step, the particle and the time step, if the
/// integrator's report `rep` of this step has a particle that moved more than
/// `max_relative_move` radii or whose state is not finite.
template <class M>
void check_stability(const simulation<M>& sim, const integrate::update_report& rep) {
  const auto& st = sim.st;
  if (!rep.finite || rep.max_relative_move > sim.config.max_relative_move) {
    std::ostringstream msg;
    msg.precision(4);
    msg << "unstable run at step " << st.step << " (t = " << st.time << " s): particle "
        << rep.worst;
    if (rep.finite)
      msg << " moved " << rep.max_relative_move
          << " radii in one step (limit max_relative_move = " << sim.config.max_relative_move
          << ")";
    else
      msg << " has a non-finite position or velocity";
    msg << "; time step " << sim.dt
        << " s. The kinetic energy is running away: reduce the time step or the loading rate, "
           "or check the stiffnesses and the damping.";
    throw instability_error(msg.str());
  }
}

}  // namespace rockdem::detail
