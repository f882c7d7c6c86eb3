#pragma once
/// @file
/// @brief Rigid flat platens (walls): a plane that moves with a prescribed velocity.

#include "rockdem/core/error.hpp"
#include "rockdem/core/types.hpp"

#include <string>

namespace rockdem::boundary {

/// @brief A rigid flat platen in a space whose vectors are `Vector` (core/space.hpp): a line in
/// the plane (`platen`), a plane in 3D. Particles live on the side its normal points to. Its
/// Young's modulus and Poisson's ratio enter the particle-wall Hertz law (eq 18-19); its friction
/// coefficient is separate from the particles' (Table 2: 0.3 against 0.5).
template <class Vector>
struct basic_platen {
  Vector point = Vector::Zero();     ///< a point of the platen's surface, m
  Vector normal = Vector::UnitY();   ///< unit normal pointing into the specimen
  Vector velocity = Vector::Zero();  ///< prescribed velocity, m/s (set by a loading controller)
  double youngs_modulus = 200.0e9;   ///< E_w, Pa (steel, Table 2)
  double poissons_ratio = 0.3;       ///< nu_w (Table 2)
  double friction = 0.3;             ///< mu for particle-wall contacts (Table 2)
  Vector force = Vector::Zero();     ///< total force the platen received in the last step, N/m

  /// @brief Signed distance of a point from the surface, positive on the specimen side.
  double distance(const Vector& x) const { return (x - point).dot(normal); }

  void validate(const std::string& name) const {
    require_positive(name + ".youngs_modulus", youngs_modulus);
    require_open(name + ".poissons_ratio", poissons_ratio, -1.0, 0.5);
    require_non_negative(name + ".friction", friction);
    if (!(std::abs(normal.norm() - 1.0) < 1e-9))
      detail::throw_range(name + ".normal (length)", normal.norm(), "[1 - 1e-9, 1 + 1e-9]");
    if (!point.allFinite() || !velocity.allFinite())
      throw parameter_error(name + ": point and velocity must be finite");
  }
};

/// @brief The plane's platen (per unit thickness).
using platen = basic_platen<vec2>;

}  // namespace rockdem::boundary
