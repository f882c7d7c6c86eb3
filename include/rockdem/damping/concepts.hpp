#pragma once
/// @file
/// @brief The damper slot.

#include <concepts>

namespace rockdem::damping {

/// @brief A damper is one of three kinds, told apart at compile time:
/// `viscous` (dashpots at bonds and contacts, eq 6-8 and 22-23; `implicit` says whether the
/// integrator treats them semi-implicitly), `local` (a per-particle force reduction, Cundall's
/// non-viscous damping), or neither ("none").
template <class D>
concept Damper = requires(const D& d, double m, double k) {
  { D::viscous } -> std::convertible_to<bool>;
  { D::local } -> std::convertible_to<bool>;
  { D::implicit } -> std::convertible_to<bool>;
  {d.validate()};
  { d.coefficient(m, k) } -> std::same_as<double>;
  { d.local_factor() } -> std::same_as<double>;
};

}  // namespace rockdem::damping
