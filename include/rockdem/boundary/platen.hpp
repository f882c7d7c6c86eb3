#pragma once
/// @file
/// @brief Rigid platens (walls): a flat or a concave surface that moves with a prescribed
/// velocity.

#include "rockdem/core/error.hpp"
#include "rockdem/core/types.hpp"

#include <cmath>
#include <string>

namespace rockdem::boundary {

/// @brief A rigid platen in a space whose vectors are `Vector` (core/space.hpp): a line or a
/// circular arc in the plane (`platen`). Particles live on the side its normal points to. Its
/// Young's modulus and Poisson's ratio enter the particle-wall Hertz law (eq 18-19); its friction
/// coefficient is separate from the particles' (Table 2: 0.3 against 0.5).
///
/// With `curvature` = 0 the surface is flat: the line through `point` normal to `normal`. With
/// `curvature` = 1 / R > 0 it is concave towards the specimen, a circle of radius R through
/// `point` whose centre lies at point + R normal: the curved jaw of the Brazilian test (ISRM
/// suggests R = 1.5 times the specimen's radius). A particle at x then meets the surface along
/// the line to the centre: its distance is R - |x - centre| and its normal (c - x) / |c - x|,
/// which is `normal` at `point`. The whole circle acts; a specimen that fits inside it touches
/// it only near `point`.
template <class Vector>
struct basic_platen {
  Vector point = Vector::Zero();     ///< a point of the surface (a jaw's apex), m
  Vector normal = Vector::UnitY();   ///< unit normal at `point`, pointing into the specimen
  Vector velocity = Vector::Zero();  ///< prescribed velocity, m/s (set by a loading controller)
  double youngs_modulus = 200.0e9;   ///< E_w, Pa (steel, Table 2)
  double poissons_ratio = 0.3;       ///< nu_w (Table 2)
  double friction = 0.3;             ///< mu for particle-wall contacts (Table 2)
  Vector force = Vector::Zero();     ///< total force the platen received in the last step, N/m
  double curvature = 0.0;            ///< 1 / R, 1/m: 0 flat, > 0 concave towards the specimen

  bool flat() const { return curvature == 0.0; }

  /// @brief The centre of a curved platen's circle (meaningless when flat).
  Vector centre() const { return point + normal / curvature; }

  /// @brief Signed distance of a point from the surface, positive on the specimen side.
  double distance(const Vector& x) const {
    if (flat()) return (x - point).dot(normal);
    return 1.0 / curvature - (x - centre()).norm();
  }

  /// @brief The unit normal of the surface where the line from `x` meets it, into the specimen.
  Vector normal_at(const Vector& x) const {
    if (flat()) return normal;
    const Vector d = centre() - x;
    const double n = d.norm();
    return n > 0 ? Vector(d / n) : normal;
  }

  /// @brief The radius the Hertz law of a particle of radius r on this surface takes (eq 18-19
  /// are for a disk on a plane): r R / (R - r) on a jaw of radius R, whose concave side widens
  /// the contact; r itself on a flat platen.
  double contact_radius(double r) const { return r / (1.0 - r * curvature); }

  void validate(const std::string& name) const {
    require_positive(name + ".youngs_modulus", youngs_modulus);
    require_open(name + ".poissons_ratio", poissons_ratio, -1.0, 0.5);
    require_non_negative(name + ".friction", friction);
    require_non_negative(name + ".curvature", curvature);
    if (!(std::abs(normal.norm() - 1.0) < 1e-9))
      detail::throw_range(name + ".normal (length)", normal.norm(), "[1 - 1e-9, 1 + 1e-9]");
    if (!point.allFinite() || !velocity.allFinite())
      throw parameter_error(name + ": point and velocity must be finite");
  }
};

/// @brief The plane's platen (per unit thickness).
using platen = basic_platen<vec2>;

}  // namespace rockdem::boundary
