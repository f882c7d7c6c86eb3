#pragma once
/// @file
/// @brief The bond-law slot.

#include "rockdem/bond/crack.hpp"
#include "rockdem/bond/kinematics.hpp"

#include <concepts>
#include <optional>

namespace rockdem::bond {

/// @brief A bond law: parameters as a value type, a per-bond `state_type` it declares, a factory
/// for the state of a new bond, the force update for one step and the breakage test.
/// `has_bonds` is false for the "no bond" law: the engine then stores no bond list at all.
template <class B>
concept BondLaw = requires(const B& law, typename B::state_type& s, const kinematics& k, double dt,
                           double r) {
  typename B::state_type;
  { B::has_bonds } -> std::convertible_to<bool>;
  { B::uses_rotation } -> std::convertible_to<bool>;
  {law.validate()};
  { law.make_state(r, r, r) } -> std::same_as<typename B::state_type>;
  { law.update(s, k, dt) } -> std::same_as<force>;
  { law.check_failure(s, force{}) } -> std::same_as<std::optional<crack>>;
  { law.normal_stiffness(s) } -> std::same_as<double>;
  { law.shear_stiffness(s) } -> std::same_as<double>;
  { law.rotational_stiffness(s) } -> std::same_as<double>;
  { law.strain_energy(s, r) } -> std::same_as<double>;
};

}  // namespace rockdem::bond
