#pragma once
/// @file
/// @brief "No bond": a granular scene. The engine stores no bond list and runs no bond loop.

#include "rockdem/bond/concepts.hpp"

#include <optional>

namespace rockdem::bond {

/// @brief The absent bond law. Every member exists so that generic code compiles, but the engine
/// tests `has_bonds` with `if constexpr` and never calls them.
struct none {
  static constexpr bool has_bonds = false;
  static constexpr bool uses_rotation = false;
  struct state_type {};
  void validate() const {}
  state_type make_state(double, double, double) const { return {}; }
  static force update(state_type&, const kinematics&, double) { return {}; }
  std::optional<crack> check_failure(const state_type&, const force&) const { return std::nullopt; }
  static double normal_stiffness(const state_type&) { return 0; }
  static double shear_stiffness(const state_type&) { return 0; }
  static double rotational_stiffness(const state_type&) { return 0; }
  static double strain_energy(const state_type&, double) { return 0; }
};

static_assert(BondLaw<none>);
static_assert(!BondLaw<int>);

}  // namespace rockdem::bond
