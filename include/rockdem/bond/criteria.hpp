#pragma once
/// @file
/// @brief The paper's bond under breakage criteria chosen at run time: its own (section 2.2),
/// the extreme fibre's tension, a Coulomb shear strength, or both variants together.

#include "rockdem/bond/timoshenko_beam.hpp"
#include "rockdem/bond/timoshenko_beam_coulomb.hpp"
#include "rockdem/bond/timoshenko_beam_fibre.hpp"

#include <utility>

namespace rockdem::bond {

/// @brief Calls `f` with `paper`'s springs, stiffnesses and strengths under the criteria chosen:
/// the paper's tension, or with `fibre_tension` the extreme fibre's (timoshenko_beam_fibre); the
/// paper's shear strength, or with `shear_friction` > 0 a Coulomb one
/// (timoshenko_beam_coulomb<Tension>). With neither, `f` gets `paper` itself. Each branch calls
/// `f` with another law type, so `f` is a generic callable whose results share one type.
template <class F>
decltype(auto) with_criteria(const timoshenko_beam& paper, bool fibre_tension,
                             double shear_friction, F&& f) {
  const auto as = [&](auto law) -> decltype(auto) {
    static_cast<timoshenko_beam&>(law) = paper;
    if constexpr (requires { law.shear_friction; }) law.shear_friction = shear_friction;
    return std::forward<F>(f)(std::as_const(law));
  };
  if (shear_friction > 0)
    return fibre_tension ? as(timoshenko_beam_coulomb<timoshenko_beam_fibre>{})
                         : as(timoshenko_beam_coulomb<>{});
  return fibre_tension ? as(timoshenko_beam_fibre{}) : std::forward<F>(f)(paper);
}

}  // namespace rockdem::bond
