#pragma once
/// @file
/// @brief A model: the compile-time composition of shape, bond law, contact law, damper,
/// integrator and crack log. It holds no data.

#include "rockdem/bond/concepts.hpp"
#include "rockdem/bond/timoshenko_beam.hpp"
#include "rockdem/contact/concepts.hpp"
#include "rockdem/contact/hertz_line.hpp"
#include "rockdem/core/space.hpp"
#include "rockdem/damping/concepts.hpp"
#include "rockdem/damping/critical_viscous.hpp"
#include "rockdem/integrate/concepts.hpp"
#include "rockdem/integrate/leapfrog.hpp"
#include "rockdem/observe/crack_log.hpp"
#include "rockdem/shape/concepts.hpp"
#include "rockdem/shape/disk.hpp"

namespace rockdem {

/// @brief The policies of a scene. The defaults are the paper's model: Timoshenko three-spring
/// bonds, 2D Hertz contacts with Coulomb friction, critical viscous damping, leapfrog, a crack
/// log, disks. Whether the particles rotate follows from the laws: only if a bond or contact law
/// transmits a moment or tangential force.
/// @tparam Bond bond::timoshenko_beam or bond::none
/// @tparam Contact contact::hertz_line<F>, contact::linear_spring<F> (F = coulomb or
/// frictionless) or contact::none
/// @tparam Damper damping::critical_viscous<>, damping::local_cundall or damping::none
/// @tparam Integrator integrate::leapfrog
/// @tparam Log observe::crack_log or observe::no_crack_log
/// @tparam Shape shape::disk: a shape of dimension 2, the only one the engine steps (its
/// positions, velocities and rotations are 2D); a shape of another dimension is refused here, at
/// compile time, rather than run as a 2D scene with its masses.
template <
    bond::BondLaw Bond = bond::timoshenko_beam, contact::ContactLaw Contact = contact::hertz_line<>,
    damping::Damper Damper = damping::critical_viscous<>, class Integrator = integrate::leapfrog,
    class Log = observe::crack_log, shape::Shape Shape = shape::disk>
  requires supported_dimension<Shape::dimension> &&
      integrate::Integrator<Integrator, rockdem::space<Shape::dimension>>
struct model {
  using bond_law = Bond;
  using contact_law = Contact;
  using damper = Damper;
  using integrator = Integrator;
  using log_type = Log;
  using shape = Shape;
  /// @brief The types of positions, velocities, rotations and damping blocks (core/space.hpp),
  /// from the shape's dimension.
  using space = rockdem::space<Shape::dimension>;
  static constexpr bool rotational = Bond::uses_rotation || Contact::uses_rotation;
  static constexpr bool has_bonds = Bond::has_bonds;
  static constexpr bool has_contacts = Contact::has_contacts;
  static constexpr bool tangential = Contact::uses_rotation;
  static constexpr bool implicit_damping = Damper::viscous && Damper::implicit;
};

/// @brief The paper's model with all its effects.
using paper_model = model<>;

}  // namespace rockdem
