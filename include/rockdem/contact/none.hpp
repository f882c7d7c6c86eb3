#pragma once
/// @file
/// @brief "No contacts": no detection, no contact list, no wall contacts (a bond-only scene).

#include "rockdem/contact/concepts.hpp"

namespace rockdem::contact {

/// @brief The absent contact law; the engine tests `has_contacts` and never calls it.
struct none {
  static constexpr bool has_contacts = false;
  static constexpr bool uses_rotation = false;
  struct state_type {};
  using wall_state_type = state_type;
  void validate() const {}
  state_type make_state(double, double) const { return {}; }
  state_type make_wall_state(double, const boundary::platen&) const { return {}; }
  void reset(state_type&) const {}
  void reset_wall(state_type&) const {}
  force update(state_type&, double, double, double) const { return {}; }
  force update_wall(state_type&, const boundary::platen&, double, double, double) const {
    return {};
  }
  double tangent_stiffness(const state_type&, double) const { return 0; }
  double wall_tangent_stiffness(const state_type&, double) const { return 0; }
  double strain_energy(const state_type&, double) const { return 0; }
  double wall_strain_energy(const state_type&, double) const { return 0; }
  double tangential_force(const state_type&) const { return 0; }
  double wall_tangential_force(const state_type&) const { return 0; }
  tangential_energy tangential_work(const state_type&, const force&, const state_type&,
                                    const force&, double, double) const {
    return {};
  }
  tangential_energy wall_tangential_work(const state_type&, const force&, const state_type&,
                                         const force&, double, double) const {
    return {};
  }
  double opening_energy(const state_type&, const force&) const { return 0; }
  double wall_opening_energy(const state_type&, const force&) const { return 0; }
};

static_assert(AuditedContactLaw<none>);
static_assert(!ContactLaw<int>);

}  // namespace rockdem::contact
