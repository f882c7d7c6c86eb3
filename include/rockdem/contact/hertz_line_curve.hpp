#pragma once
/// @file
/// @brief The force-overlap curve of the paper's 2D Hertz line contact (eq 16-19) in closed form,
/// its exact inverse, and its secant and tangent stiffness.
///
/// 2D: every force is per unit thickness (N/m), every stiffness N/m/m = Pa, overlaps in m.
///
/// Eq 16 and 18 give a secant stiffness k_nn(P) = P / delta, not a tangent one: the overlap for a
/// force P, not its increment (docs/laws.md, "Contact"). Writing b^2 = c_b P (eq 17, 19) and
/// expanding the logarithms,
///
///   delta(P) = P / k_nn(P) = alpha P (beta - gamma ln P),
///
/// disk-disk (eq 16-17):  alpha = 2 (1 - nu^2) / (pi E), gamma = 1,
///   beta = 2/3 + ln(16 r1 r2) - ln c_b,  c_b = 32 (1 - nu^2) / (pi E) r1 r2 / (r1 + r2)
///        = 2/3 + ln((r1 + r2) / alpha)            (c_b = 16 alpha r1 r2 / (r1 + r2));
/// disk-wall (eq 18-19):  alpha = C / pi, C = (1 - nu_p^2) / E_p + (1 - nu_w^2) / E_w, gamma = 1/2,
///   beta = 1/3 + ln(4 r) - ln(c_b) / 2,  c_b = 16 r C / pi = 16 r alpha
///        = 1/3 + ln(r / alpha) / 2.
///
/// w = beta - gamma ln P is the bracket of eq 16 (2/3 + ln(4 r1/b) + ln(4 r2/b)) or eq 18
/// (1/3 + ln(4 r/b)). The logarithms take P in N/m (SI); beta carries the matching units, so use
/// SI throughout. d delta/dP = alpha (w - gamma) vanishes at w = gamma, i.e. at
/// P* = exp(beta/gamma - 1): above P* the overlap would decrease with the force, the curve has no
/// inverse and eq 16-19 are outside their validity. The curve is used on [0, P*] only.

#include "rockdem/core/error.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace rockdem::contact {

namespace detail {

/// @brief The root s >= 1 of s - ln s = 1 + d (d >= 0) and the iterations it took.
struct scaled_log_term_root {
  double s;        ///< w / gamma, the bracket of eq 16/18 over gamma; 1 at P = P*
  int iterations;  ///< Halley steps taken (0 when the series is already exact)
};

/// @brief The Lambert W_{-1} expansion for the root x = s - 1 of x - log1p(x) = d, d >= 3,
/// given L = ln(1 + d): within 1e-3 (relative) of the root (solve_scaled_log_term, below).
inline double lambert_guess(double d, double L) noexcept {
  const double u = 1.0 / (1.0 + d);
  return d + L + L * u * (1.0 + u * (-(L - 2.0) / 2.0 + u * (2.0 * L * L - 9.0 * L + 6.0) / 6.0));
}

/// @brief Solve x - log1p(x) = d for x = s - 1 >= 0, to full double precision.
///
/// With s = w / gamma, ln P = beta/gamma - s and delta = alpha gamma s exp(beta/gamma - s), so
/// s - ln s = t = beta/gamma - ln(delta / (alpha gamma)) and d = t - 1 >= 0 on the valid branch.
/// Since u = ln P = beta/gamma - 1 - x, the residual is the design's Newton function on ln P,
/// f(u) = u + ln(beta - gamma u) - ln(delta/alpha) = -(x - log1p(x) - d): the same equation in a
/// shifted variable. x - log1p(x) keeps the residual accurate near x = 0 (P near P*), where
/// s - ln s - t would cancel.
///
/// Initial guess: near x = 0 the series x = q + q^2/3 + q^3/36 - q^4/270 + q^5/4320 with
/// q = sqrt(2 d); for d >= 3 the expansion of the Lambert W_{-1} branch, s = t + L + L/t
/// - L(L - 2)/(2 t^2) + L(2 L^2 - 9 L + 6)/(6 t^3), L = ln t. Both are within 1e-3 (relative) of
/// the root on their range, so Halley's cubic convergence (F'' = 1/s^2 comes free) reaches full
/// precision in 2 steps over d in [1e-16, 1e6] (iteration counts checked in the test). The step
/// is kept inside a bracket (0, 1.6 (1 + d)) (s - ln s >= s (1 - 1/e) bounds the root) and falls
/// back to bisection if it ever leaves it. `d` must be finite and >= 0.
inline scaled_log_term_root solve_scaled_log_term(double d) noexcept {
  double x;
  if (d < 3.0) {
    const double q = std::sqrt(2.0 * d);
    x = q * (1.0 + q * (1.0 / 3.0 + q * (1.0 / 36.0 + q * (-1.0 / 270.0 + q * (1.0 / 4320.0)))));
    // The next term, q^6/17010, is below 1e-22 for q < 1e-3: the series is exact in doubles,
    // and the residual x - log1p(x) - d would be rounding noise relative to x there.
    if (q < 1e-3) return {1.0 + x, 0};
  } else {
    const double t = 1.0 + d;  // t itself, as the guess uses it (not log1p: the same bits)
    x = lambert_guess(d, std::log(t));
  }
  double lo = 0.0;
  double hi = 1.6 * (1.0 + d);
  int n = 0;
  while (n < 8) {
    ++n;
    const double s = 1.0 + x;
    const double F = x - std::log1p(x) - d;  // F' = x/s > 0, F'' = 1/s^2 > 0: convex, increasing
    if (F == 0.0) break;
    if (F < 0.0)
      lo = x;
    else
      hi = x;
    // Halley: dx = -F / (F' - F F''/(2 F')) = -2 s x F / (2 x^2 - F); Newton if that flips sign.
    const double den = 2.0 * x * x - F;
    const double dx = den > 0.0 ? -2.0 * s * x * F / den : -F * s / x;
    // The error after a Halley step is about (|dx|/x)^3 x / 3: below 1e-18 x once |dx| <= 1e-6 x.
    // Tested before the bracket: a step below an ulp of x leaves x on the bracket's end.
    if (std::abs(dx) <= 1e-6 * x) {
      x += dx;
      break;
    }
    const double xn = x + dx;
    x = (xn > lo && xn < hi) ? xn : 0.5 * (lo + hi);
  }
  return {1.0 + x, n};
}

/// @brief The root s of s - ln s = t, t = bg - ln r (bg = beta / gamma, r = delta / (alpha
/// gamma)), with one logarithm in double, where t > 4.5 and 1e-30 < r < 1e30: every contact
/// of the paper's runs (P well below P*, d = t - 1 > 3.5). Returns 0 elsewhere, where the
/// caller takes solve_scaled_log_term.
///
/// t and L = ln t come from float logarithms (glibc's logf, within an ulp: ln to about 1e-7 of
/// its size), the Lambert guess is within 1e-3, and a first Halley step on G(s) = s - ln s - t
/// with a float ln s leaves s within about 1e-7 of the root of this rough t. The second step
/// takes G(s) = s - bg + ln(r / s) (the same equation, with the only double logarithm): its
/// error is about the cube of the first's, so s is the root to the rounding of G, whose terms
/// are of size bg (a few ulps of s, checked against long double in the test). Compared with
/// solve_scaled_log_term on d = t - 1 (ln for d, ln for the guess, two log1p): one logarithm
/// instead of four, half the time per contact force.
inline double working_range_root(double r, double bg) noexcept {
  if (!(r > 1e-30 && r < 1e30)) return 0.0;
  const double t = bg - std::log(static_cast<float>(r));
  if (!(t > 4.5 && t < 1e30)) return 0.0;
  // Halley on G: G' = (s - 1)/s, G'' = 1/s^2, so ds = -2 s (s - 1) G / (2 (s - 1)^2 - G).
  auto halley = [](double s, double G) {
    const double w = s - 1.0;
    return s - 2.0 * s * w * G / (2.0 * w * w - G);
  };
  double s = 1.0 + lambert_guess(t - 1.0, std::log(static_cast<float>(t)));
  s = halley(s, s - std::log(static_cast<float>(s)) - t);
  return halley(s, s - bg + std::log(r / s));
}

/// @brief Cold path of hertz_line_curve::force: delta is above the maximum overlap (or not finite).
[[noreturn]] inline void throw_overlap_outside(double delta, double max_delta, double max_P) {
  using rockdem::detail::format_value;
  throw instability_error(
      "2D Hertz line contact: contact overlap delta = " + format_value(delta) +
      " m exceeds the maximum overlap " + format_value(max_delta) +
      " m (reached at the maximum force P* = " + format_value(max_P) +
      " N/m); eq 16-19 are outside their validity there (log term of d delta/dP = "
      "alpha (beta - gamma ln P - gamma) non-positive: no force gives this overlap)");
}

/// @brief Cold path of secant, tangent and overlap: P is above P* (or not finite).
[[noreturn]] inline void throw_force_outside(double P, double max_P) {
  using rockdem::detail::format_value;
  throw instability_error(
      "2D Hertz line contact: contact force P = " + format_value(P) +
      " N/m exceeds the maximum force P* = " + format_value(max_P) +
      " N/m; eq 16-19 are outside their validity there (log term of d delta/dP = "
      "alpha (beta - gamma ln P - gamma) non-positive: the overlap would decrease with the force)");
}

}  // namespace detail

/// @brief delta(P) = alpha P (beta - gamma ln P) of the 2D Hertz line contact (eq 16-19), with
/// its inverse and its secant and tangent stiffness, on 0 <= P <= max_force().
///
/// A value type of three numbers; build it with disk_disk_curve or disk_wall_curve (they validate
/// the inputs). Invariants when built by hand: alpha > 0 (m^2/N = 1/Pa), gamma > 0. Every
/// function is inline, allocates nothing and throws only outside the curve's validity.
struct hertz_line_curve {
  double alpha;  ///< compliance factor, 1/Pa: 2 (1 - nu^2)/(pi E) (eq 16) or C/pi (eq 18)
  double beta;   ///< constant of the eq 16/18 bracket, for P in N/m (dimensionless)
  double gamma;  ///< weight of ln P in the bracket: 1 disk-disk (two ln(4r/b)), 1/2 disk-wall

  /// @brief Overlap delta(P) = alpha P (beta - gamma ln P), m, for force P (N/m); 0 for P <= 0.
  /// @throws instability_error if P > max_force() (beyond 1e-12 relative rounding slack).
  [[nodiscard]] double overlap(double P) const {
    if (P <= 0.0) return 0.0;
    return alpha * P * log_term(P);
  }

  /// @brief Secant stiffness k_nn(P) = P / delta = 1 / (alpha (beta - gamma ln P)), Pa: eq 16
  /// (disk-disk) or eq 18 (disk-wall) exactly. Tends to 0 as P -> 0 (like 1/ln(1/P)); 0 for
  /// P <= 0. @throws instability_error if P > max_force().
  [[nodiscard]] double secant(double P) const {
    if (P <= 0.0) return 0.0;
    return 1.0 / (alpha * log_term(P));
  }

  /// @brief Tangent stiffness dP/d delta = 1 / (alpha (beta - gamma ln P - gamma)), Pa, for
  /// time-step estimates. It exceeds the secant by the factor s/(s - 1), s = w/gamma, and grows
  /// without bound as P -> max_force() (+inf there); 0 for P <= 0.
  /// @throws instability_error if P > max_force().
  [[nodiscard]] double tangent(double P) const {
    if (P <= 0.0) return 0.0;
    const double wt = log_term(P) - gamma;
    return wt > 0.0 ? 1.0 / (alpha * wt) : std::numeric_limits<double>::infinity();
  }

  /// @brief Force P(delta), N/m, the exact inverse of overlap(): 0 for delta <= 0, positive for
  /// delta > 0 (P ~ delta / (alpha gamma ln(1/delta)) as delta -> 0, no underflow). Costs one
  /// logarithm and three float ones in the working range (detail::working_range_root), else one
  /// log plus up to two log1p (detail::solve_scaled_log_term).
  /// @throws instability_error if delta > max_overlap() or delta is not finite.
  [[nodiscard]] double force(double delta) const {
    if (delta <= 0.0) return 0.0;
    const double ag = alpha * gamma;
    const double bg = beta / gamma;
    if (const double s = detail::working_range_root(delta / ag, bg); s > 0.0)
      return delta / (ag * s);
    double d = bg - 1.0 - std::log(delta / ag);
    if (!(d >= 0.0)) d = check_overlap(delta);
    // delta = alpha gamma s P: dividing (rather than exp(beta/gamma - s)) keeps P to the
    // relative precision of s and cannot underflow.
    return delta / (ag * detail::solve_scaled_log_term(d).s);
  }

  /// @brief P* = exp(beta/gamma - 1), N/m: the edge of validity, where d delta/dP = 0 and the
  /// bracket of eq 16/18 equals gamma.
  [[nodiscard]] double max_force() const { return std::exp(beta / gamma - 1.0); }

  /// @brief delta(P*) = alpha gamma P*, m: the largest overlap the curve can carry.
  [[nodiscard]] double max_overlap() const { return alpha * gamma * max_force(); }

private:
  /// @brief w = beta - gamma ln P (the eq 16/18 bracket), checked to be >= gamma, i.e. P <= P*.
  /// Rounding slack of 1e-12 in ln P lets force(max_overlap()) be fed back in; NaN and +inf fail.
  double log_term(double P) const {
    const double w = beta - gamma * std::log(P);
    if (!(w >= gamma * (1.0 - 1e-12))) detail::throw_force_outside(P, max_force());
    return w;
  }

  /// @brief Cold path of force(): d < 0 by rounding at delta == max_overlap() gives d = 0; a
  /// larger or non-finite delta throws.
  double check_overlap(double delta) const {
    if (delta <= max_overlap()) return 0.0;
    detail::throw_overlap_outside(delta, max_overlap(), max_force());
  }
};

/// @brief The disk-disk curve of eq 16-17 for particles of Young's modulus E (Pa), Poisson's
/// ratio nu and radii r1, r2 (m). alpha = 2 (1 - nu^2)/(pi E), beta = 2/3 + ln((r1 + r2)/alpha),
/// gamma = 1 (see the file comment for the expansion).
/// @throws parameter_error naming particle_youngs_modulus, particle_poissons_ratio,
/// particle_radius_1 or particle_radius_2 when E <= 0, nu outside (-1, 0.5) or a radius <= 0.
[[nodiscard]] inline hertz_line_curve disk_disk_curve(double E, double nu, double r1, double r2) {
  require_positive("particle_youngs_modulus", E);
  require_open("particle_poissons_ratio", nu, -1.0, 0.5);
  require_positive("particle_radius_1", r1);
  require_positive("particle_radius_2", r2);
  const double alpha = 2.0 * (1.0 - nu * nu) / (std::numbers::pi * E);  // eq 16, 1/Pa
  // eq 17: b^2 = c_b P, c_b = 16 alpha r1 r2/(r1 + r2); ln(4 r1/b) + ln(4 r2/b)
  //   = ln(16 r1 r2) - ln c_b - ln P = ln((r1 + r2)/alpha) - ln P.
  return {alpha, 2.0 / 3.0 + std::log((r1 + r2) / alpha), 1.0};
}

/// @brief The disk-wall curve of eq 18-19 for a particle (E, nu, radius r) on a flat wall
/// (E_w, nu_w). alpha = C/pi with C = (1 - nu^2)/E + (1 - nu_w^2)/E_w, beta = 1/3 + ln(r/alpha)/2,
/// gamma = 1/2.
/// @throws parameter_error naming particle_youngs_modulus, particle_poissons_ratio,
/// wall_youngs_modulus, wall_poissons_ratio or particle_radius.
[[nodiscard]] inline hertz_line_curve disk_wall_curve(double E, double nu, double E_w, double nu_w,
                                                      double r) {
  require_positive("particle_youngs_modulus", E);
  require_open("particle_poissons_ratio", nu, -1.0, 0.5);
  require_positive("wall_youngs_modulus", E_w);
  require_open("wall_poissons_ratio", nu_w, -1.0, 0.5);
  require_positive("particle_radius", r);
  const double C = (1.0 - nu * nu) / E + (1.0 - nu_w * nu_w) / E_w;  // eq 18, 1/Pa
  const double alpha = C / std::numbers::pi;
  // eq 19: b^2 = c_b P, c_b = 16 r alpha; ln(4 r/b) = ln(4 r) - ln(c_b)/2 - ln(P)/2
  //   = ln(r/alpha)/2 - ln(P)/2.
  return {alpha, 1.0 / 3.0 + 0.5 * std::log(r / alpha), 0.5};
}

}  // namespace rockdem::contact
