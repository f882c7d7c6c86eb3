#pragma once
/// @file
/// @brief What a contact law returns for one touching pair at one step, and what its tangential
/// rule does with energy over a step.

namespace rockdem::contact {

/// @brief Spring forces of a contact, N/m, and the stiffnesses that set its dashpots (eq 22-23).
struct force {
  double fn = 0;  ///< normal force, >= 0 (no tension)
  double fs = 0;  ///< tangential force, |fs| <= mu fn
  double kn = 0;  ///< normal stiffness for the dashpot: the secant P/delta for Hertz (eq 16, 18)
  double ks = 0;  ///< tangential stiffness (eq 20)
};

/// @brief The energy a contact's tangential rule turns over in one step, J/m: what
/// observe::energy_audit books as friction (F) and as the springs' stiffness change (S).
struct tangential_energy {
  double dissipated = 0;  ///< work of the tangential force over the slip, lost to sliding
  double created = 0;     ///< energy the rule stores (> 0) or removes (< 0) without any work
};

}  // namespace rockdem::contact
