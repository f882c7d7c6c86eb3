#pragma once
/// @file
/// @brief The integrator slot.

#include <concepts>

namespace rockdem::integrate {

/// @brief An integrator advances particles by one step from the loads of that step. It declares
/// its order of accuracy, which the property tests measure.
template <class I>
concept Integrator = requires {
  { I::order } -> std::convertible_to<int>;
  { I::name } -> std::convertible_to<const char*>;
};

}  // namespace rockdem::integrate
