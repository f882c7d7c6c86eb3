#pragma once
/// @file
/// @brief The facts every test's summary.json reports about its specimen and its run, and the
/// energy audit of a run that had one.

#include "rockdem/io/json.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/observe/crack_log.hpp"
#include "rockdem/observe/energy_audit.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

namespace rockdem::lab {

/// @brief Specimen (count, bonds, porosity, coordination, radii) and run (time step, accepted
/// steps) members: facts of the computation alone, the same wherever and on how many threads it
/// ran. The wall-clock facts go to timing() (a program's timing.json).
inline void summarize_run(io::json& j, const packed_specimen& pk, double dt, std::uint64_t steps) {
  j["particles"] = pk.stats.particles;
  j["bonds"] = pk.stats.bonds;
  j["porosity"] = pk.stats.porosity;
  j["mean_coordination"] = pk.stats.mean_coordination;
  j["r_min_m"] = pk.r_min;
  j["r_max_m"] = pk.r_max;
  j["time_step_s"] = dt;
  j["steps"] = steps;
}

/// @brief What a run cost on the machine it ran on: the packing's and the loading's wall time and
/// the ns per particle-step (counting `rerun_steps` too), beside the program's run settings
/// (`settings`: output directory, threads; io::options::run_settings_json()). A program writes
/// it as timing.json, apart from summary.json, whose bits depend on the options alone.
inline io::json timing(const packed_specimen& pk, std::uint64_t steps, double wall_seconds,
                       std::uint64_t rerun_steps, io::json settings) {
  io::json j = io::json::object();
  j["packing_time_s"] = pk.seconds;
  j["wall_time_s"] = wall_seconds;
  j["ns_per_particle_step"] = wall_seconds * 1e9 /
                              static_cast<double>(std::max<std::uint64_t>(1, steps + rerun_steps)) /
                              static_cast<double>(pk.stats.particles);
  j["settings"] = std::move(settings);
  return j;
}

/// @brief The crack counts: `tensile_cracks`, `shear_cracks` (section 2.2's modes), the same up
/// to and including `peak_step` (`pre_peak_tensile_cracks`, `pre_peak_shear_cracks`) and the
/// cumulative eq 15 energy `ae_energy_J` (J/m).
inline void summarize_cracks(io::json& j, const observe::crack_log& log, std::uint64_t peak_step) {
  std::size_t pre_tensile = 0, pre_shear = 0;
  for (const bond::crack& c : log.cracks)
    if (c.step <= peak_step) ++(c.mode == bond::crack_mode::tensile ? pre_tensile : pre_shear);
  j["tensile_cracks"] = log.tensile;
  j["shear_cracks"] = log.shear;
  j["pre_peak_tensile_cracks"] = pre_tensile;
  j["pre_peak_shear_cracks"] = pre_shear;
  j["ae_energy_J"] = log.energy;
}

/// @brief An "energy_audit" object (observe/energy_audit.hpp), J/m, at the last recorded level:
/// the platen work, the stored strain energy, the kinetic energy, the damping and friction
/// dissipation, the crack release (and its eq 15 part), the energy of contacts that formed
/// loaded and of the tangential springs' stiffness changes, the residual, and the largest
/// |residual| / platen work over the recorded levels (`max_relative_residual`, at
/// `max_residual_step`).
inline void summarize_energy_audit(io::json& j, const observe::energy_audit_report& r) {
  const observe::energy_balance& e = r.last;
  io::json& a = j["energy_audit"];
  a["step"] = e.step;
  a["platen_work_J"] = e.platen_work;
  a["initial_J"] = e.initial;
  a["strain_J"] = e.strain;
  a["strain_bonds_J"] = e.strain_bonds;
  a["kinetic_J"] = e.kinetic;
  a["damping_J"] = e.damping;
  a["friction_J"] = e.friction;
  a["crack_release_J"] = e.crack_release;
  a["crack_eq15_J"] = e.crack_eq15;
  a["contact_formation_J"] = e.contact_formation;
  a["stiffness_change_J"] = e.stiffness_change;
  a["platen_work_felt_J"] = e.platen_work_felt;
  a["residual_J"] = e.residual();
  a["relative_residual"] = e.relative_residual();
  a["max_relative_residual"] = r.max_relative_residual;
  a["max_residual_step"] = r.max_residual_step;
  a["recorded_levels"] = r.points;
  a["rewinds"] = r.rewinds;
}

}  // namespace rockdem::lab
