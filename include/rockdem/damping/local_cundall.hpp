#pragma once
/// @file
/// @brief Cundall's local non-viscous damping: each force component reduced by alpha |F|
/// against the velocity (as in PFC and YADE's NewtonIntegrator).

#include "rockdem/core/error.hpp"
#include "rockdem/damping/concepts.hpp"

namespace rockdem::damping {

/// @brief F_k <- F_k - alpha |F_k| sign(v_k) for every translational and rotational component.
struct local_cundall {
  double alpha = 0.7;  ///< Potyondy & Cundall (2004) use 0.7

  static constexpr bool viscous = false;
  static constexpr bool local = true;
  static constexpr bool implicit = false;

  void validate() const { require_closed("local_damping_alpha", alpha, 0.0, 1.0); }
  static double coefficient(double, double) { return 0.0; }
  double local_factor() const { return alpha; }
};

static_assert(Damper<local_cundall>);

}  // namespace rockdem::damping
