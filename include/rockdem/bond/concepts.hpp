#pragma once
/// @file
/// @brief The bond-law slot: the contract every bond law meets (BondLaw) and two optional
/// refinements, the lane interface that the step's SIMD bond loop runs (LaneBondLaw) and the
/// total form that the Odeint adapter evaluates (TotalFormBondLaw). docs/architecture.md, "The
/// bond-law contract", tabulates them.

#include "rockdem/bond/crack.hpp"
#include "rockdem/bond/kinematics.hpp"

#include <concepts>
#include <cstddef>
#include <cstring>
#include <optional>
#include <tuple>
#include <utility>

namespace rockdem::bond {

/// @brief A bond law: parameters as a value type, a per-bond `state_type` it declares, a factory
/// for the state of a new bond, the force update for one step and the breakage test.
/// `has_bonds` is false for the "no bond" law: the engine then stores no bond list at all.
///
/// `check_failure` is the one breakage test the engine asks: after every update, and the bond
/// breaks exactly when it gives a crack. The engine calls it for every bond that the SIMD groups
/// do not take (every bond of a law without lanes), so its intact path should be cheap: test,
/// then build the crack only when the bond breaks.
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

/// @brief Numbers per lane group of V: 1 for a double, W for a vector of W doubles (GCC/Clang's
/// vector extension).
template <class V>
inline constexpr std::size_t lane_count = sizeof(V) / sizeof(double);

/// @brief What a lane comparison gives: bool for a double, a vector of all-ones or zero integers
/// for a vector of doubles.
template <class V>
using lane_mask = decltype(std::declval<const V&>() <= std::declval<const V&>());

/// @brief Lane i of v: v itself for a double.
template <class V>
[[gnu::always_inline]] inline double lane_of(const V& v, std::size_t i) {
  if constexpr (std::same_as<V, double>) {
    (void)i;
    return v;
  } else {
    return v[i];
  }
}

/// @brief Row K of v into the K-th vector of `out`, whole (gather_fields' last step).
template <std::size_t W, class... T, std::size_t... K>
[[gnu::always_inline]] inline void copy_lane_rows(const double (&v)[sizeof...(T)][W],
                                                  std::tuple<T&...> out,
                                                  std::index_sequence<K...>) {
  (std::memcpy(&std::get<K>(out), v[K], sizeof v[K]), ...);
}

/// @brief The members `fields...` of W bond states, each as one vector of W doubles (a float
/// member widened) into the matching `out` vector: a lane law's gather. Bond by bond into plain
/// arrays, then each vector copied whole, so that no vector is written lane by lane.
template <std::size_t W, class S, class... T, class... F>
[[gnu::always_inline]] inline void gather_fields(const S* const (&s)[W], std::tuple<T&...> out,
                                                 F S::*... fields) {
  static_assert(sizeof...(T) == sizeof...(F));
  static_assert(((sizeof(T) == W * sizeof(double)) && ...));
  double v[sizeof...(F)][W]{};
  for (std::size_t i = 0; i < W; ++i) {
    std::size_t k = 0;
    ((v[k++][i] = s[i]->*fields), ...);
  }
  copy_lane_rows<W>(v, out, std::make_index_sequence<sizeof...(F)>{});
}

/// @brief Lane i of `in` back into the member `field` of state i, for each of the W states: a
/// lane law's store, field by field.
template <class T, std::size_t W, class S>
[[gnu::always_inline]] inline void store_field(S* const (&s)[W], double S::*field, const T& in) {
  for (std::size_t i = 0; i < W; ++i) s[i]->*field = lane_of(in, i);
}

/// @brief A bond law that also runs W = lane_count<V> bonds at once on vectors V of doubles (the
/// step's SIMD bond loop, sim/bond_loop.inl, with V of 2 or 4 doubles; always checkable with
/// V = double). The law declares `lanes<V>`, its numbers of one step for W bonds, and:
/// - `gather<V, W>(states, l)`: the W bonds' states into the lanes;
/// - `update_lanes<V>(l, k, dt, f)`: the step's update from the lanes and the pairs' kinematics
///   (distance, vs, dw) into the whole load f (fn, fs, m), the lanes' history advanced;
/// - `fails_lanes<V>(l, f, broke)`: the breakage test on the whole load, moment included, into a
///   mask; it must hold in every lane where check_failure gives a crack (where it holds more
///   often, those groups run bond by bond, which costs only time);
/// - `store<V, W>(states, l)`: the lanes' history back into the W states.
/// Lane i must give the bits of update() on bond i: the loop takes a group whole when no bond of
/// it breaks and bond by bond otherwise, and a run must not depend on which. Vectors are taken
/// and given by reference only: the loop is compiled for more than one instruction set, and a
/// vector passed by value would change the ABI between them. Mark the four functions (and what
/// they call on lanes) `[[gnu::always_inline]]`: the law is defined outside the AVX2 copy of the
/// loop, so a lane function that the compiler leaves out of line runs 4-wide vectors without AVX
/// (the same bits, a quarter of the paper's bond step slower where it happened to the gather);
/// gather_fields and store_field do the gather and the store field by field.
template <class B, class V>
concept LaneBondLaw = BondLaw<B> &&
    requires(const B& law, const typename B::state_type* const (&in)[lane_count<V>],
             typename B::state_type* const (&out)[lane_count<V>], typename B::template lanes<V>& l,
             const lane_kinematics<V>& k, lane_force<V>& f, lane_mask<V>& broke, double dt) {
  law.template gather<V, lane_count<V>>(in, l);
  law.template update_lanes<V>(l, k, dt, f);
  law.template fails_lanes<V>(std::as_const(l), std::as_const(f), broke);
  law.template store<V, lane_count<V>>(out, std::as_const(l));
};

/// @brief A bond law with linear springs that the Odeint adapter evaluates in total form
/// (integrate/external/odeint.hpp): fn = -kn (d - d0) from the centre distance at bonding d0,
/// and a shear force and a moment that change by -ks du_s and -k_theta d(theta_b - theta_a)
/// from their stored values, with the law's constant stiffnesses. The law gives d0 and the
/// stored shear force and moment of a state, and sets the latter two.
template <class B>
concept TotalFormBondLaw = BondLaw<B> &&
    requires(const B& law, typename B::state_type& s, const typename B::state_type& cs, double v) {
  { law.bonded_distance(cs) } -> std::same_as<double>;
  { law.shear_force(cs) } -> std::same_as<double>;
  { law.moment(cs) } -> std::same_as<double>;
  law.set_shear_and_moment(s, v, v);
};

}  // namespace rockdem::bond
