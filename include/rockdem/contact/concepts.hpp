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
///
/// What the engine relies on beyond the signatures (docs/architecture.md, "The contact-law
/// contract"): `uses_rotation` false means the law has no tangential force (`fs` is 0);
/// `update` and `update_wall` take the overlap delta > 0 (m), the tangential slip rate vs (m/s)
/// and the step dt (s), and with vs = 0 and dt = 0 they only evaluate the force and the
/// stiffnesses at that overlap (the energy audit calls them so, on copies); `reset` puts a state
/// back to its rest state, the same bits every time (a pair apart whose state is its rest state
/// is not tested again until its gap closes), and `strain_energy` of a rest state is the normal
/// spring's energy alone. No state member is read outside the law.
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

/// @brief A contact law that does its own energy accounting: the refinement that
/// observe::energy_audit requires of a law with a tangential force (`uses_rotation`).
///
/// - `tangential_force(s)`: the tangential force of state s, N/m (what the last update returned
///   as `fs`).
/// - `tangential_work(s0, f0, s1, f1, vs, dt)`: the energy the tangential rule dissipates and
///   creates over one step, J/m. s0 is the pair's state at the previous level (its rest state if
///   the pair is new), s1 the state after `update(s0, delta, vs, dt)` took it to the current
///   level; f0 and f1 are the law's forces at the two levels, evaluated with no slip (vs = 0,
///   dt = 0, on copies), `force{}` at a level where the pair did not touch.
/// - `opening_energy(s0, f0)`: the energy lost when a pair is apart at the current level (its
///   tangential history is reset), from its state and force at the previous level, J/m. It is
///   also asked of pairs that were apart already (s0 the rest state, f0 = `force{}`): 0 there.
///
/// Each has a `wall_` twin for the particle-platen state. With these the audit's friction and
/// stiffness-change terms are the law's own: it reads no state member and assumes no rule.
template <class C>
concept AuditedContactLaw = ContactLaw<C> &&
    requires(const C& law, const typename C::state_type& s, const typename C::wall_state_type& ws,
             const force& f, double x) {
  { law.tangential_force(s) } -> std::same_as<double>;
  { law.wall_tangential_force(ws) } -> std::same_as<double>;
  { law.tangential_work(s, f, s, f, x, x) } -> std::same_as<tangential_energy>;
  { law.wall_tangential_work(ws, f, ws, f, x, x) } -> std::same_as<tangential_energy>;
  { law.opening_energy(s, f) } -> std::same_as<double>;
  { law.wall_opening_energy(ws, f) } -> std::same_as<double>;
};

}  // namespace rockdem::contact
