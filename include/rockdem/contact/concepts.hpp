#pragma once
/// @file
/// @brief The contact-law slot (unbonded touching pairs and particle-wall contacts).

#include "rockdem/boundary/platen.hpp"
#include "rockdem/contact/kinematics.hpp"

#include <concepts>

namespace rockdem::contact {

/// @brief A contact law: parameters as a value type, a per-pair `state_type` (tangential history,
/// cached curve constants), the force from the overlap and the tangential slip of one step, and
/// the same for a particle on a platen. `has_contacts` false means no contact detection at all.
template <class C>
concept ContactLaw = requires(const C& law, typename C::state_type& s,
                              typename C::wall_state_type& ws, const boundary::platen& w,
                              double x) {
  typename C::state_type;
  typename C::wall_state_type;
  { C::has_contacts } -> std::convertible_to<bool>;
  { C::uses_rotation } -> std::convertible_to<bool>;
  {law.validate()};
  { law.make_state(x, x) } -> std::same_as<typename C::state_type>;
  { law.make_wall_state(x, w) } -> std::same_as<typename C::wall_state_type>;
  { law.update(s, x, x, x) } -> std::same_as<force>;
  { law.update_wall(ws, w, x, x, x) } -> std::same_as<force>;
  {law.reset(s)};
  {law.reset_wall(ws)};
  { law.tangent_stiffness(s, x) } -> std::same_as<double>;
  { law.wall_tangent_stiffness(ws, x) } -> std::same_as<double>;
  { law.strain_energy(s, x) } -> std::same_as<double>;
  { law.wall_strain_energy(ws, x) } -> std::same_as<double>;
};

}  // namespace rockdem::contact
