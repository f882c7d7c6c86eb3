#pragma once
/// @file
/// @brief The Brazilian (indirect tension) test of sections 3.3 and 4.2: a packed disk between
/// two flat platens (the paper's) or two curved jaws (the ISRM suggested method's,
/// boundary::platen::curvature), the top one moved down at constant speed, the splitting force
/// read off the top platen. The result is the Brazilian tensile strength sigma_t = 2 F_peak / (pi
/// D), F per unit thickness (N/m) in this 2D model.
///
/// The paper's model (section 4.2, Table 2) is a disk of 96 mm with the same particle count and
/// radius distribution as the 51 x 143 mm UCS model (about 9,400 particles), so that the two
/// tests see the same granularity; the laboratory disk was 50.9 mm. Its Case 1 gives
/// sigma_t = 15.51 MPa (Table 3).
///
/// The test is a compression test on another shape, so it reuses lab::rig and
/// lab::run_compression: the rig's `width` is D, its "axial stress" is F / D, and sigma_t is
/// (2 / pi) times the peak of that stress. The rig's gauges are the Fig 5 gauges of the disk's
/// bounding square: the axial pair near the ends of the vertical (loaded) diameter, the radial
/// pair near the ends of the horizontal one, 90% of D apart.

#include "rockdem/core/error.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/measure/curve.hpp"
#include "rockdem/specimen/bond_removal.hpp"
#include "rockdem/specimen/constructive_packing.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>

namespace rockdem::lab {

/// @brief Brazilian tensile strength, Pa: sigma_t = 2 F / (pi D) (ISRM suggested method; the
/// plane-stress solution for a disk under diametral line loads, per unit thickness in 2D).
/// @param peak_force the peak splitting force per unit thickness, N/m
/// @param diameter the disk diameter D, m
inline double brazilian_strength(double peak_force, double diameter) {
  require_positive("diameter", diameter);
  return 2.0 * peak_force / (std::numbers::pi * diameter);
}

/// @brief The disk of a Brazilian test (paper defaults: D = 96 mm, r in [0.3, 0.6] mm).
struct disk_options {
  double diameter = 0.096;    ///< m (section 4.2)
  std::size_t particles = 0;  ///< 0: the given radii; else radii scaled to give about this many
  double r_min = 0.3e-3;      ///< m (used when particles = 0)
  double r_max = 0.6e-3;      ///< m (used when particles = 0; the ratio is kept when scaling)
  std::uint64_t seed = 1;
  std::string order = "rows";  ///< particle numbering (validate_particle_order)
  double removed_bonds = 0;    ///< specimen_options::removed_bonds

  void validate() const {
    require_positive("diameter", diameter);
    require_positive("r_min", r_min);
    if (!(r_max >= r_min)) detail::throw_range("r_max", r_max, "[r_min, inf)");
    validate_particle_order(order);
    specimen::require_removed_fraction(removed_bonds);
  }
  /// @brief The radii actually used: for a particle count, radii_for_count on the disk's area
  /// pi D^2 / 4 with r_max / r_min kept (2 by default, as the UCS model).
  std::pair<double, double> radii() const {
    if (particles == 0) return {r_min, r_max};
    const double area = 0.25 * std::numbers::pi * diameter * diameter;
    return specimen::radii_for_count(area, particles, r_max / r_min);
  }
};

/// @brief Pack the disk of diameter D centred at (D/2, D/2), every touching pair a bond (less
/// `removed_bonds` of them).
inline packed_specimen pack_disk(const disk_options& o) {
  o.validate();
  packed_specimen p;
  std::tie(p.r_min, p.r_max) = o.radii();
  const auto t0 = std::chrono::steady_clock::now();
  p.packing = specimen::pack(specimen::circle{o.diameter},
                             specimen::packing_params{p.r_min, p.r_max, o.seed});
  apply_particle_order(p.packing, o.order);
  specimen::remove_bonds(p.packing, o.removed_bonds, o.seed);
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  p.stats = specimen::stats(p.packing);
  return p;
}

/// @brief A Brazilian test: the simulation and its rig (width = height = D). It is a
/// compression_test, so lab::run_compression drives it with any loading controller.
template <class M>
using brazilian_test = compression_test<M>;

/// @brief Build a Brazilian test on a packed disk of diameter D centred at (D/2, D/2)
/// (specimen::pack(circle{D}, ...)): every touching pair bonded (section 4.1), the bottom
/// platen fixed at the lowest point of the lowest particle, the top platen touching the highest,
/// normals facing each other; `platen` gives their material (Table 2: steel, E 200 GPa, nu 0.3,
/// friction 0.3) and shape (curvature 1 / (1.5 D / 2) for the ISRM jaws, their apexes on the
/// vertical diameter where their circles first meet a particle). Load it with control::axial_strain
/// (the top platen moves down at constant speed) through lab::run_compression with
/// brazilian_stop().
template <class M>
brazilian_test<M> make_brazilian_test(const specimen::packing& pk, double diameter,
                                      const laws<M>& law, const settings& cfg,
                                      const boundary::platen& platen = {},
                                      std::uint64_t record_every = 100) {
  require_positive("diameter", diameter);
  return make_compression_test<M>(pk, diameter, diameter, law, cfg, platen, record_every, false);
}

/// @brief Peak force on the top platen per unit thickness, N/m, from a Brazilian test's curve
/// (the rig records F / D as `axial_stress`).
template <class M>
double brazilian_peak_force(const rig<M>& r) {
  return r.curve[measure::peak_index(r.curve)].axial_stress * r.width;
}

/// @brief The Brazilian tensile strength of a test run so far, Pa: brazilian_strength of the
/// peak force of its curve.
template <class M>
double brazilian_strength(const rig<M>& r) {
  return brazilian_strength(brazilian_peak_force(r), r.width);
}

/// @brief When to stop a Brazilian test: once F / D has fallen below half its peak with 0.5% of
/// the bonds broken (so that a dip in a transient does not count; when the force gets there
/// 5-10% have broken), or at 1% diametral strain (3 to 7 times the strain at the peak)
/// whatever happens.
inline stop_options brazilian_stop() {
  stop_options s;
  s.post_peak_fraction = 0.5;
  s.min_peak_stress = 1e5;  // Pa of F / D: sigma_t = 0.064 MPa
  s.min_crack_fraction = 0.005;
  s.max_axial_strain = 0.01;
  return s;
}

}  // namespace rockdem::lab
