#pragma once
/// @file
/// @brief The paper's critical viscous contact damping (eq 6-8 for bonds, eq 22-23 for contacts).

#include "rockdem/core/error.hpp"
#include "rockdem/damping/concepts.hpp"

#include <cmath>
#include <type_traits>

namespace rockdem::damping {

/// @brief Scheme tag: each particle's own dashpot terms are taken at the new velocity, the
/// neighbours' at the old one (block-Jacobi implicit). This is unconditionally stable as a
/// damping operator and keeps the explicit step near its undamped bound (docs/laws.md).
struct semi_implicit {};
/// @brief Scheme tag: dashpot forces from the old velocities, as a plain explicit code does.
/// Kept for comparison: on a bonded lattice its stable step is about a ninth of the undamped
/// bound that semi_implicit keeps (docs/laws.md, "Damping").
struct explicit_forward {};

/// @brief Dashpots C = 2 zeta sqrt(m_ij k) in the normal and shear directions of every bond and
/// contact: eq 6 and 22 with zeta = 1 (critical); eq 7 and 23, C_s = C_n sqrt(k_s / k_n), equal
/// 2 zeta sqrt(m_ij k_s); m_ij = 2 m_i m_j / (m_i + m_j) (eq 8).
template <class Scheme = semi_implicit>
struct critical_viscous {
  double ratio = 1.0;  ///< zeta, the fraction of critical damping (paper: 1)

  static constexpr bool viscous = true;
  static constexpr bool local = false;
  static constexpr bool implicit = std::is_same_v<Scheme, semi_implicit>;

  void validate() const { require_closed("damping_ratio", ratio, 0.0, 10.0); }
  /// @brief Eq 6 / 22 (and 7 / 23 when k is the shear stiffness), N s/m/m.
  double coefficient(double m_ij, double k) const { return 2.0 * ratio * std::sqrt(m_ij * k); }
  static double local_factor() { return 0.0; }
};

/// @brief Eq 8: the pair mass of the dashpot, kg/m. A particle driven rigidly (infinite mass,
/// as a grip or a platen) leaves 2 m of the other, the limit of eq 8; between two rigidly driven
/// bodies a dashpot can do nothing and gets no mass (0, not inf * 0 = NaN).
constexpr double pair_mass(double mi, double mj) {
  if (!(mi < INFINITY) && !(mj < INFINITY)) return 0.0;
  if (!(mi < INFINITY)) return 2.0 * mj;
  if (!(mj < INFINITY)) return 2.0 * mi;
  return 2.0 * mi * mj / (mi + mj);
}

static_assert(Damper<critical_viscous<>>);
static_assert(Damper<critical_viscous<explicit_forward>>);

}  // namespace rockdem::damping
