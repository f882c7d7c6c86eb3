#pragma once
/// @file
/// @brief Bonds that break after a time over their strength instead of at once: any bond law, its
/// breakage delayed by the time the bond must spend over its strength, a minimal model of the
/// time-dependent (subcritical) cracking that lets a laboratory servo slow a rock's failure.

#include "rockdem/bond/concepts.hpp"
#include "rockdem/core/error.hpp"

#include <optional>

namespace rockdem::bond {

/// @brief `Law`, its bonds breaking once they have spent `delay` seconds over the law's strength.
///
/// The springs are the law's, and so is the load: a bond over its strength carries its whole
/// load until it breaks. Each step that the law's own breakage test (check_failure) fires adds
/// the step's dt to the bond's time over strength; the bond breaks, with the crack the law gives
/// at that step (its stresses, criterion, mode and eq 15 energy), at the first step where that
/// time reaches `delay`. A bond unloaded below its strength first keeps the time it has spent
/// over it (damage does not heal) and breaks when it has spent `delay` over it in all. So a
/// control that unloads a bond within `delay` of its reaching the strength saves it: where the
/// paper's bonds break at the step, the breakage waits for the control. `delay` = 0 breaks at the
/// step, with the crack, of the law itself.
///
/// The stable step and the dashpots are the law's (the springs do not change). The bonds run the
/// step's scalar bond path (this law has no lanes).
template <BondLaw Law>
struct delayed_breakage {
  Law law;             ///< the bond law whose breakage waits
  double delay = 0.0;  ///< s over the strength before a bond breaks, in [0, 1]

  static constexpr bool has_bonds = Law::has_bonds;
  static constexpr bool uses_rotation = Law::uses_rotation;

  struct state_type {
    typename Law::state_type inner;  ///< the law's own state
    double over = 0;                 ///< s spent over the strength
  };

  void validate() const {
    law.validate();
    if (!(delay >= 0.0 && delay <= 1.0))
      rockdem::detail::throw_range("bond_breakage_delay", delay, "[0, 1] s");
  }

  state_type make_state(double ra, double rb, double d0) const {
    return {law.make_state(ra, rb, d0)};
  }

  /// @brief The law's step; the step's dt added to the time over strength where the law's test
  /// fires on the step's load.
  force update(state_type& s, const kinematics& k, double dt) const {
    const force f = law.update(s.inner, k, dt);
    if (law.check_failure(s.inner, f)) [[unlikely]]
      s.over += dt;
    return f;
  }

  /// @brief The law's crack, once the bond has spent `delay` over its strength in all.
  std::optional<crack> check_failure(const state_type& s, const force& f) const {
    if (s.over == 0.0 || s.over < delay) [[likely]]
      return std::nullopt;
    return law.check_failure(s.inner, f);
  }

  double normal_stiffness(const state_type& s) const { return law.normal_stiffness(s.inner); }
  double shear_stiffness(const state_type& s) const { return law.shear_stiffness(s.inner); }
  double rotational_stiffness(const state_type& s) const {
    return law.rotational_stiffness(s.inner);
  }
  double strain_energy(const state_type& s, double d) const {
    return law.strain_energy(s.inner, d);
  }
};

}  // namespace rockdem::bond
