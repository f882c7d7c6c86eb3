#pragma once
/// @file
/// @brief The facts every test's summary.json reports about its specimen and its run, and the
/// energy audit of a run that had one.

#include "rockdem/io/json.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/observe/energy_audit.hpp"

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

/// @brief An "energy_audit" object (observe/energy_audit.hpp), J/m, at the last recorded level:
/// the platen work, the stored strain energy, the kinetic energy, the damping and friction
/// dissipation, the crack release (and its eq 15 part), the energy of contacts that formed
/// loaded and of the tangential springs' stiffness changes, the residual, and the largest
/// |residual| / platen work over the recorded levels (`max_relative_residual`, at
/// `max_residual_step`).
inline void summarize_energy_audit(io::json_writer& j, const observe::energy_audit_report& r) {
  const observe::energy_balance& e = r.last;
  j.key("energy_audit").begin_object();
  j.key("step").value(e.step);
  j.key("platen_work_J").value(e.platen_work);
  j.key("initial_J").value(e.initial);
  j.key("strain_J").value(e.strain);
  j.key("strain_bonds_J").value(e.strain_bonds);
  j.key("kinetic_J").value(e.kinetic);
  j.key("damping_J").value(e.damping);
  j.key("friction_J").value(e.friction);
  j.key("crack_release_J").value(e.crack_release);
  j.key("crack_eq15_J").value(e.crack_eq15);
  j.key("contact_formation_J").value(e.contact_formation);
  j.key("stiffness_change_J").value(e.stiffness_change);
  j.key("platen_work_felt_J").value(e.platen_work_felt);
  j.key("residual_J").value(e.residual());
  j.key("relative_residual").value(e.relative_residual());
  j.key("max_relative_residual").value(r.max_relative_residual);
  j.key("max_residual_step").value(r.max_residual_step);
  j.key("recorded_levels").value(r.points);
  j.key("rewinds").value(r.rewinds);
  j.end_object();
}

}  // namespace rockdem::lab
