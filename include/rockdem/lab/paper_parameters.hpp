#pragma once
/// @file
/// @brief The paper's model parameters (Table 2, Case 1) as one value, with the options that let
/// the example programs and the calibration set every one of them from flags or a config file.

#include "rockdem/boundary/platen.hpp"
#include "rockdem/io/options.hpp"
#include "rockdem/lab/brazilian.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/sim/model.hpp"
#include "rockdem/sim/simulation.hpp"

#include <cstdint>
#include <limits>
#include <string>

namespace rockdem::lab {

/// @brief Material, specimen and numerical parameters of the paper's tests, in the units the
/// paper quotes them in (GPa, MPa, mm). Defaults: Table 2, Case 1.
struct paper_parameters {
  std::int64_t particles = 2000;  ///< 9457 is the paper's UCS model
  std::int64_t seed = 1;
  double width_mm = 51, height_mm = 143;
  double youngs_GPa = 146, poisson = 0.2, tensile_MPa = 60, shear_MPa = 245;
  double density = 2742, friction = 0.5;
  double wall_youngs_GPa = 200, wall_poisson = 0.3, wall_friction = 0.3;
  double damping_ratio = 1.0;
  double time_step_fraction = 0.8;
  std::int64_t threads = 1;             ///< worker threads; results are bit-identical for any count
  std::string particle_order = "rows";  ///< specimen_options::order
  double removed_bonds = 0;             ///< specimen_options::removed_bonds

  /// @brief Register the parameters under their flag / config-key names; `rectangle` adds the
  /// specimen's width and height, `platens` the platen material (a test without platens or of
  /// another shape leaves them out, so that no option does nothing).
  void add_to(io::options& o, bool rectangle = true, bool platens = true) {
    o.integer("particles", particles, 50, 5'000'000,
              "particle count (radii scaled, r_max/r_min = 2 kept; 9457 = the paper's UCS size)")
        .integer("seed", seed, 0, std::numeric_limits<std::int64_t>::max(), "packing seed")
        .choice("particle_order", particle_order, {"packing", "rows", "hilbert"},
                "particle numbering: 'rows' (the default: a bond's disks at most two rows apart in "
                "memory), 'packing' (the packer's placement order) or 'hilbert' (along a Hilbert "
                "curve); the same specimen, the sums in another order")
        .real("removed_bonds", removed_bonds, 0, 0.999,
              "fraction of the packing's bonds removed at random (0: every touching pair "
              "bonded, as section 4.1; 0.25 brings E and UCS to Table 3's from Table 2's "
              "parameters, docs/packing-study.md)");
    if (rectangle)
      o.real("width_mm", width_mm, 0, 1e4, "specimen width, mm", true)
          .real("height_mm", height_mm, 0, 1e4, "specimen height, mm", true);
    o.real("particle_youngs_modulus_GPa", youngs_GPa, 0, 1e4, "E_p (Table 2)", true)
        .real("particle_poissons_ratio", poisson, -0.999, 0.499, "nu_p (Table 2)")
        .real("bond_tensile_strength_MPa", tensile_MPa, 0, 1e6, "sigma_c (Table 2)", true)
        .real("bond_shear_strength_MPa", shear_MPa, 0, 1e6, "tau_c (Table 2)", true)
        .real("density", density, 0, 1e6, "particle density, kg/m^3", true)
        .real("particle_friction", friction, 0, 10, "friction between particles");
    if (platens)
      o.real("wall_youngs_modulus_GPa", wall_youngs_GPa, 0, 1e5, "platen E_w", true)
          .real("wall_poissons_ratio", wall_poisson, -0.999, 0.499, "platen nu_w")
          .real("wall_friction", wall_friction, 0, 10, "friction on the platens");
    o.real("damping_ratio", damping_ratio, 0, 10, "fraction of critical damping (eq 6, 22)")
        .real("time_step_fraction", time_step_fraction, 0, 1, "time step / stable bound", true)
        .integer("threads", threads, 1, 256,
                 "worker threads of the step (the results do not depend on it)")
        .run_setting();
  }

  rockdem::laws<paper_model> make_laws() const {
    rockdem::laws<paper_model> law;
    law.bond.youngs_modulus = youngs_GPa * 1e9;
    law.bond.poissons_ratio = poisson;
    law.bond.tensile_strength = tensile_MPa * 1e6;
    law.bond.shear_strength = shear_MPa * 1e6;
    law.contact.youngs_modulus = youngs_GPa * 1e9;
    law.contact.poissons_ratio = poisson;
    law.contact.friction = friction;
    law.damper.ratio = damping_ratio;
    return law;
  }
  rockdem::settings make_settings() const {
    rockdem::settings cfg;
    cfg.density = density;
    cfg.time_step_fraction = time_step_fraction;
    cfg.threads = static_cast<unsigned>(threads);
    return cfg;
  }
  boundary::platen make_platen() const {
    boundary::platen steel;
    steel.youngs_modulus = wall_youngs_GPa * 1e9;
    steel.poissons_ratio = wall_poisson;
    steel.friction = wall_friction;
    return steel;
  }
  specimen_options make_specimen() const {
    specimen_options so;
    so.width = width_mm * 1e-3;
    so.height = height_mm * 1e-3;
    so.particles = static_cast<std::size_t>(particles);
    so.seed = static_cast<std::uint64_t>(seed);
    so.order = particle_order;
    so.removed_bonds = removed_bonds;
    return so;
  }
  /// @brief The Brazilian disk of diameter D (m) packed from these parameters.
  disk_options make_disk(double diameter) const {
    disk_options d;
    d.diameter = diameter;
    d.particles = static_cast<std::size_t>(particles);
    d.seed = static_cast<std::uint64_t>(seed);
    d.order = particle_order;
    d.removed_bonds = removed_bonds;
    return d;
  }
};

}  // namespace rockdem::lab
