#pragma once
/// @file
/// @brief What a contact law returns for one touching pair at one step.

namespace rockdem::contact {

/// @brief Spring forces of a contact, N/m, and the stiffnesses that set its dashpots (eq 22-23).
struct force {
  double fn = 0;  ///< normal force, >= 0 (no tension)
  double fs = 0;  ///< tangential force, |fs| <= mu fn
  double kn = 0;  ///< normal stiffness for the dashpot: the secant P/delta for Hertz (eq 16, 18)
  double ks = 0;  ///< tangential stiffness (eq 20)
};

}  // namespace rockdem::contact
