#pragma once
/// @file
/// @brief Feedback variables for servo-controlled tests: radial strain (the paper, after Hudson
/// et al.), Okubo's linear combination of axial stress and strain, and the acoustic-emission
/// (crack-energy) count of Terada et al. Each grows monotonically through a Class II failure
/// when the test is controlled on it.

#include "rockdem/measure/gauges.hpp"

#include <algorithm>
#include <vector>

namespace rockdem::control {

/// @brief y = -radial strain (eq 26): grows as the specimen widens.
struct radial_strain {
  template <class Sim, class Rig>
  double operator()(const Sim& s, const Rig& r) const {
    return -r.radial_strain(s);
  }
};

/// @brief y = the specimen's lateral widening read off several radial gauges over its height
/// (measure::place_edge_gauges): their mean (the lateral extent averaged over the height) or,
/// with `largest`, the widest row's. A variant of the paper's single pair at mid-height, which a
/// band forming elsewhere dilates unseen. Each gauge's strain is eq 26's.
struct lateral_rows {
  std::vector<measure::gauge> rows;  ///< radial gauges (axis 0), at least one
  bool largest = false;              ///< the widest row's widening instead of the mean
  template <class Sim, class Rig>
  double operator()(const Sim& s, const Rig&) const {
    const auto& x = s.st.particles.x;
    double sum = 0, widest = -1e300;
    for (const measure::gauge& g : rows) {
      const double e = -g.strain(x);
      sum += e;
      widest = std::max(widest, e);
    }
    return largest ? widest : sum / static_cast<double>(rows.size());
  }
};

/// @brief Okubo (1985): y = axial strain - alpha * axial stress / E. With alpha near 1 it is
/// the inelastic axial strain, which keeps growing when the curve snaps back.
struct okubo {
  double alpha = 1.0;
  double youngs_modulus = 67.4e9;  ///< Pa, scale of the stress term (Table 1)
  template <class Sim, class Rig>
  double operator()(const Sim& s, const Rig& r) const {
    return r.axial_strain(s) - alpha * r.axial_stress(s) / youngs_modulus;
  }
};

/// @brief Cumulative crack (AE) energy, eq 15, J/m. Needs a model with a crack log.
struct ae_energy {
  template <class Sim, class Rig>
  double operator()(const Sim& s, const Rig&) const {
    return s.st.log.energy;
  }
};

}  // namespace rockdem::control
