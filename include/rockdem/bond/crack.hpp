#pragma once
/// @file
/// @brief Crack records: the paper's classification (criteria 1-3) and AE energy (eq 15).

#include "rockdem/core/types.hpp"

#include <cmath>
#include <cstdint>

namespace rockdem::bond {

/// @brief Mode of a microcrack, from the stress state at breakage (section 2.2).
enum class crack_mode : std::uint8_t { tensile, shear };

/// @brief Which of the two breakage criteria of section 2.2 fired.
enum class break_criterion : std::uint8_t { tension, shear };

/// @brief Classify a crack by the paper's criteria 1-3, sigma < 0 being tension:
/// (1) sigma < 0 and |tau/sigma| <= 1: tensile; (2) sigma < 0 and |tau/sigma| > 1: shear;
/// (3) sigma >= 0 (compression): shear.
constexpr crack_mode classify(double sigma, double tau) {
  if (sigma < 0.0 && std::abs(tau) <= std::abs(sigma)) return crack_mode::tensile;
  return crack_mode::shear;
}

/// @brief Eq 15: the strain energy of the normal and shear springs released at breakage, J/m.
constexpr double ae_energy(double fn, double fs, double kn, double ks) {
  return fn * fn / (2.0 * kn) + fs * fs / (2.0 * ks);
}

/// @brief One bond breakage: when, where, how, and the energy it released.
struct crack {
  double time = 0;         ///< s
  std::uint64_t step = 0;  ///< step number at which the bond broke
  vec2 position{0, 0};     ///< bond midpoint, m
  index_t a = 0, b = 0;    ///< the two particles of the broken bond
  crack_mode mode = crack_mode::tensile;
  break_criterion criterion = break_criterion::tension;
  double sigma = 0;   ///< eq 13 normal stress at failure, Pa (negative: tension)
  double tau = 0;     ///< eq 14 shear stress at failure, Pa
  double energy = 0;  ///< eq 15 AE energy, J/m
  bool operator==(const crack&) const = default;
};

}  // namespace rockdem::bond
