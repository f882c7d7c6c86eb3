#pragma once
/// @file
/// @brief The stress-strain curve and what is read off it: UCS, secant Young's modulus and
/// Poisson's ratio (section 3.1: between the stress at radial strain -0.01% and at 50% of the
/// peak), and whether the curve is Class I or Class II (Fig 1).

#include "rockdem/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::measure {

/// @brief One recorded point of a test.
struct curve_point {
  std::uint64_t step = 0;
  double time = 0;                 ///< s
  double axial_strain = 0;         ///< eq 25, positive in shortening
  double radial_strain = 0;        ///< eq 26, negative when the specimen widens
  double axial_stress = 0;         ///< Pa, positive in compression
  double platen_velocity = 0;      ///< m/s, positive when loading
  double platen_displacement = 0;  ///< m, positive when loading
  std::uint64_t tensile_cracks = 0;
  std::uint64_t shear_cracks = 0;
  double ae_energy = 0;  ///< cumulative eq 15 energy, J/m
};

enum class behaviour { class_I, class_II };

inline const char* to_string(behaviour b) {
  return b == behaviour::class_I ? "class_I" : "class_II";
}

/// @brief Index of the peak stress.
inline std::size_t peak_index(const std::vector<curve_point>& c) {
  if (c.empty()) throw parameter_error("curve: no points");
  return static_cast<std::size_t>(std::max_element(c.begin(), c.end(),
                                                   [](const auto& a, const auto& b) {
                                                     return a.axial_stress < b.axial_stress;
                                                   }) -
                                  c.begin());
}

/// @brief Secant elastic constants of section 3.1.
struct elastic_constants {
  double youngs_modulus = 0;  ///< Pa
  double poissons_ratio = 0;
  double stress_low = 0, stress_high = 0;  ///< the two stresses of the secant, Pa
};

namespace detail {
/// Linear interpolation of point fields at parameter s between points i-1 and i.
inline curve_point lerp(const curve_point& a, const curve_point& b, double s) {
  curve_point p = a;
  p.axial_strain = a.axial_strain + s * (b.axial_strain - a.axial_strain);
  p.radial_strain = a.radial_strain + s * (b.radial_strain - a.radial_strain);
  p.axial_stress = a.axial_stress + s * (b.axial_stress - a.axial_stress);
  return p;
}

/// The secant of secant_moduli on `c` up to point `last`, the upper point at stress `target`.
inline elastic_constants secant_between(const std::vector<curve_point>& c, std::size_t last,
                                        double target, double radial_threshold) {
  std::optional<curve_point> lo, hi;
  for (std::size_t i = 1; i <= last; ++i) {
    const auto &a = c[i - 1], &b = c[i];
    if (!lo && b.radial_strain <= radial_threshold && a.radial_strain > radial_threshold)
      lo = lerp(a, b, (radial_threshold - a.radial_strain) / (b.radial_strain - a.radial_strain));
    if (!hi && b.axial_stress >= target && a.axial_stress < target)
      hi = lerp(a, b, (target - a.axial_stress) / (b.axial_stress - a.axial_stress));
  }
  if (!lo)
    throw parameter_error("secant moduli: the radial strain never reaches -0.01% before the peak");
  if (!hi) throw parameter_error("secant moduli: the stress never reaches 50% of the peak");
  if (!(hi->axial_strain > lo->axial_strain))
    throw parameter_error(
        "secant moduli: the radial strain reaches -0.01% only after 50% of the peak stress");
  elastic_constants e;
  const double de1 = hi->axial_strain - lo->axial_strain;
  e.youngs_modulus = (hi->axial_stress - lo->axial_stress) / de1;
  e.poissons_ratio = -(hi->radial_strain - lo->radial_strain) / de1;
  e.stress_low = lo->axial_stress;
  e.stress_high = hi->axial_stress;
  return e;
}
}  // namespace detail

/// @brief E and nu as secants between the point where the radial strain first reaches
/// `radial_threshold` (paper: -0.01% = -1e-4) and the point where the stress first reaches
/// `fraction` (paper: 0.5) of the peak, both on the pre-peak branch, linearly interpolated.
inline elastic_constants secant_moduli(const std::vector<curve_point>& c,
                                       double radial_threshold = -1e-4, double fraction = 0.5) {
  const std::size_t ip = peak_index(c);
  return detail::secant_between(c, ip, fraction * c[ip].axial_stress, radial_threshold);
}

/// @brief The curve with its two strains and its stress replaced, point by point, by their mean
/// over the points within `window` / 2 seconds on either side, the half-width shrunk at the two
/// ends so that it stays centred (a straight stretch of the curve is kept exactly). The curve is
/// taken as recorded at a fixed number of steps (lab::rig); the half-width in points is
/// floor(window / 2 / (mean spacing)). A window of 0 (or under two spacings) returns the curve;
/// a negative or infinite one is refused (parameter_error).
inline std::vector<curve_point> moving_average(const std::vector<curve_point>& c, double window) {
  require_non_negative("smoothing_window", window);
  const std::size_t n = c.size();
  if (n < 3 || window == 0) return c;
  const double spacing = (c.back().time - c.front().time) / static_cast<double>(n - 1);
  if (!(spacing > 0)) throw parameter_error("moving_average: the curve's time does not advance");
  const auto h = static_cast<std::size_t>(std::floor(0.5 * window / spacing));
  if (h == 0) return c;
  std::vector<double> se(n + 1, 0.0), sr(n + 1, 0.0), ss(n + 1, 0.0);  // prefix sums
  for (std::size_t i = 0; i < n; ++i) {
    se[i + 1] = se[i] + c[i].axial_strain;
    sr[i + 1] = sr[i] + c[i].radial_strain;
    ss[i + 1] = ss[i] + c[i].axial_stress;
  }
  std::vector<curve_point> out = c;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = std::min({h, i, n - 1 - i});
    const std::size_t a = i - k, b = i + k + 1;
    const auto m = static_cast<double>(b - a);
    out[i].axial_strain = (se[b] - se[a]) / m;
    out[i].radial_strain = (sr[b] - sr[a]) / m;
    out[i].axial_stress = (ss[b] - ss[a]) / m;
  }
  return out;
}

/// @brief secant_moduli read on the curve averaged over `window` seconds (moving_average), with
/// the upper point at `fraction` of the recorded curve's own peak (the UCS). With the window one
/// period of the specimen's axial mode, the ringing that a change of the platen's speed starts
/// (about 1% of the stress at the paper's size, under the radial control's interval by interval
/// rate) no longer moves the secant's points; on a smooth curve the reading is unchanged.
inline elastic_constants smoothed_secant_moduli(const std::vector<curve_point>& c, double window,
                                                double radial_threshold = -1e-4,
                                                double fraction = 0.5) {
  const std::size_t ip = peak_index(c);
  return detail::secant_between(moving_average(c, window), ip, fraction * c[ip].axial_stress,
                                radial_threshold);
}

/// @brief Class I or II from the curve alone (Fig 1): Class II when, after the peak, the axial
/// strain falls back (by more than `tolerance` of the peak strain) while the stress falls below
/// `drop` of the peak; Class I when the axial strain keeps growing.
inline behaviour classify(const std::vector<curve_point>& c, double tolerance = 0.02,
                          double drop = 0.95) {
  const std::size_t ip = peak_index(c);
  const double eps_peak = c[ip].axial_strain;
  const double s_peak = c[ip].axial_stress;
  double eps_min = eps_peak;
  for (std::size_t i = ip; i < c.size(); ++i)
    if (c[i].axial_stress < drop * s_peak) eps_min = std::min(eps_min, c[i].axial_strain);
  return eps_peak - eps_min > tolerance * std::abs(eps_peak) ? behaviour::class_II
                                                             : behaviour::class_I;
}

}  // namespace rockdem::measure
