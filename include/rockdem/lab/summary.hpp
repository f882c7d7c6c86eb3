#pragma once
/// @file
/// @brief The facts every test's summary.json reports about its specimen and its run.

#include "rockdem/io/json.hpp"
#include "rockdem/lab/ucs.hpp"

#include <algorithm>
#include <cstdint>

namespace rockdem::lab {

/// @brief Specimen (count, bonds, porosity, coordination, packing time, radii) and run (time step,
/// accepted steps, wall time, ns per particle-step counting `rerun_steps` too) members.
inline void summarize_run(io::json_writer& j, const packed_specimen& pk, double dt,
                          std::uint64_t steps, double wall_seconds, std::uint64_t rerun_steps = 0) {
  j.key("particles").value(pk.stats.particles);
  j.key("bonds").value(pk.stats.bonds);
  j.key("porosity").value(pk.stats.porosity);
  j.key("mean_coordination").value(pk.stats.mean_coordination);
  j.key("packing_time_s").value(pk.seconds);
  j.key("r_min_m").value(pk.r_min);
  j.key("r_max_m").value(pk.r_max);
  j.key("time_step_s").value(dt);
  j.key("steps").value(steps);
  j.key("wall_time_s").value(wall_seconds);
  j.key("ns_per_particle_step")
      .value(wall_seconds * 1e9 /
             static_cast<double>(std::max<std::uint64_t>(1, steps + rerun_steps)) /
             static_cast<double>(pk.stats.particles));
}

}  // namespace rockdem::lab
