#pragma once
/// @file
/// @brief Strength scatter for any bond law with a tensile and a shear strength: each bond's
/// strengths are the law's times a factor drawn once, when the bond forms, from a Weibull
/// distribution of mean 1.

#include "rockdem/bond/concepts.hpp"
#include "rockdem/core/error.hpp"

#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <optional>

namespace rockdem::bond {

/// @brief A bond law whose breakage is set by two strengths it holds as members, so that a
/// strength scatter can scale them (timoshenko_beam, parallel_bond).
template <class B>
concept StrengthBondLaw = BondLaw<B> && requires(B& law) {
  { law.tensile_strength } -> std::convertible_to<double>;
  { law.shear_strength } -> std::convertible_to<double>;
};

/// @brief The factor of a Weibull distribution of modulus m scaled to mean 1 at the quantile u
/// in (0, 1): (-ln(1 - u))^(1/m) / Gamma(1 + 1/m). Its coefficient of variation is
/// sqrt(Gamma(1 + 2/m) / Gamma(1 + 1/m)^2 - 1): 0.52 at m = 2, 0.23 at m = 5, 0.12 at m = 10.
inline double weibull_unit_mean(double m, double u) {
  return std::pow(-std::log1p(-u), 1.0 / m) / std::tgamma(1.0 + 1.0 / m);
}

/// @brief `Law` with each bond's tensile and shear strengths multiplied by one factor of a
/// Weibull distribution of modulus `modulus` and mean 1, drawn when the bond forms; stiffness,
/// forces and energy are the law's own. The factor comes from a hash of the bond's radii, its
/// distance at bonding and `seed`, so a packing gets the same strengths whatever the order in
/// which its bonds are made, on any thread count; two bonds with the same three numbers get
/// the same factor (in a random packing they do not occur). A smaller modulus scatters more; the
/// mean strength stays the law's.
///
/// The bonds run the step's scalar bond path (this law has no lanes).
template <StrengthBondLaw Law>
struct weibull_strength {
  Law law;                 ///< the bond law whose strengths are scattered
  double modulus = 5.0;    ///< Weibull modulus m, in (0, 1000]
  std::uint64_t seed = 0;  ///< redraws the factors of the same packing

  static constexpr bool has_bonds = Law::has_bonds;
  static constexpr bool uses_rotation = Law::uses_rotation;

  struct state_type {
    typename Law::state_type inner;  ///< the law's own state
    float factor = 1;                ///< this bond's strength over the law's
  };

  void validate() const {
    law.validate();
    if (!(modulus > 0.0 && modulus <= 1000.0))
      rockdem::detail::throw_range("bond_strength_weibull_modulus", modulus, "(0, 1000]");
  }

  /// @brief The factor of a bond between radii ra, rb formed at distance d0.
  double factor_of(double ra, double rb, double d0) const {
    std::uint64_t h = mix(seed);
    for (double x : {ra, rb, d0}) {
      std::uint64_t b;
      std::memcpy(&b, &x, sizeof b);
      h = mix(h ^ b);
    }
    const double u = (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53;  // in (0, 1)
    return weibull_unit_mean(modulus, u);
  }

  state_type make_state(double ra, double rb, double d0) const {
    return {law.make_state(ra, rb, d0), static_cast<float>(factor_of(ra, rb, d0))};
  }
  force update(state_type& s, const kinematics& k, double dt) const {
    return law.update(s.inner, k, dt);
  }
  /// @brief The law's breakage test with its strengths times the bond's factor.
  std::optional<crack> check_failure(const state_type& s, const force& f) const {
    Law scaled = law;
    scaled.tensile_strength *= s.factor;
    scaled.shear_strength *= s.factor;
    return scaled.check_failure(s.inner, f);
  }
  double normal_stiffness(const state_type& s) const { return law.normal_stiffness(s.inner); }
  double shear_stiffness(const state_type& s) const { return law.shear_stiffness(s.inner); }
  double rotational_stiffness(const state_type& s) const {
    return law.rotational_stiffness(s.inner);
  }
  double strain_energy(const state_type& s, double d) const {
    return law.strain_energy(s.inner, d);
  }

  /// @brief The total form of the law, where it has one (bond/concepts.hpp, TotalFormBondLaw).
  double bonded_distance(const state_type& s) const requires TotalFormBondLaw<Law> {
    return law.bonded_distance(s.inner);
  }
  double shear_force(const state_type& s) const requires TotalFormBondLaw<Law> {
    return law.shear_force(s.inner);
  }
  double moment(const state_type& s) const requires TotalFormBondLaw<Law> {
    return law.moment(s.inner);
  }
  void set_shear_and_moment(state_type& s, double fs,
                            double m) const requires TotalFormBondLaw<Law> {
    law.set_shear_and_moment(s.inner, fs, m);
  }

private:
  /// SplitMix64's finaliser: every input bit reaches every output bit.
  static std::uint64_t mix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
};

}  // namespace rockdem::bond
