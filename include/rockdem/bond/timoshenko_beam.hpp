#pragma once
/// @file
/// @brief The paper's bond: normal, shear and rotational springs (eq 1-5) with Timoshenko-beam
/// stiffnesses (eq 9-12), bond stresses (eq 13-14) and breakage (section 2.2).

#include "rockdem/bond/concepts.hpp"
#include "rockdem/core/error.hpp"

#include <cstddef>
#include <cstring>
#include <optional>

namespace rockdem::bond {

/// @brief Geometry and stiffness of one bond between radii r_a and r_b (per unit thickness).
struct beam_stiffness {
  double length;    ///< L = r_a + r_b (eq 4), m
  double diameter;  ///< D = 2 * 2 r_a r_b / (r_a + r_b) (eq 5), m
  double area;      ///< A = D * 1, m^2/m
  double inertia;   ///< I = D^3 / 12, m^4/m
  double phi;       ///< shear-deformation parameter of eq 10
  double kn;        ///< E A / L (eq 9), N/m/m
  double ks;        ///< 12 E I / ((1 + phi) L^3) (eq 10), N/m/m
  double ktheta;    ///< E I / L (eq 11), N m/m/rad
};

/// @brief Eq 4-5 and 9-12 for a bond between radii r_a, r_b of a particle material with Young's
/// modulus E, Poisson's ratio nu and shear correction factor kappa (5/6 for a rectangle).
constexpr beam_stiffness timoshenko_stiffness(double E, double nu, double kappa, double ra,
                                              double rb) {
  beam_stiffness s{};
  s.length = ra + rb;
  s.diameter = 2.0 * (2.0 * ra * rb / (ra + rb));
  s.area = s.diameter;
  s.inertia = s.diameter * s.diameter * s.diameter / 12.0;
  const double G = E / (2.0 * (1.0 + nu));  // eq 12
  const double L = s.length;
  s.phi = 12.0 * E * s.inertia / (G * kappa * s.area * L * L);
  s.kn = E * s.area / L;
  s.ks = 12.0 * E * s.inertia / ((1.0 + s.phi) * L * L * L);
  s.ktheta = E * s.inertia / L;
  return s;
}

/// @brief The three-spring bond of Shimizu et al. (2010), section 2.1-2.2.
///
/// The normal spring is kept in total form, fn = -kn (d - d0) with d0 the distance at bonding:
/// for a linear spring this equals the sum of eq 1's increments and cannot drift. The shear force
/// and the moment are integrated in rate form (eq 2-3) and stored in the bond frame, so they
/// turn with the bond.
struct timoshenko_beam {
  double youngs_modulus = 146.0e9;      ///< E_p, Pa (Table 2, Case 1)
  double poissons_ratio = 0.2;          ///< nu_p (Table 2)
  double tensile_strength = 60.0e6;     ///< sigma_c, Pa (Table 2)
  double shear_strength = 245.0e6;      ///< tau_c, Pa (Table 2)
  double shear_correction = 5.0 / 6.0;  ///< kappa of eq 10, rectangular section

  static constexpr bool has_bonds = true;
  static constexpr bool uses_rotation = true;

  /// @brief Per-bond state: 32 bytes. The constants kn and D are stored as float (relative
  /// rounding 6e-8, far below what any input is known to); ks and k_theta are derived from them
  /// (shear_stiffness, rotational_stiffness), so a bond record with its dashpots fits in 48
  /// bytes. The history (d0, fs, m) stays double: it accumulates.
  struct state_type {
    double d0 = 0;       ///< centre distance when the bond formed, m
    double fs = 0;       ///< shear spring force, N/m (eq 2 accumulated)
    double m = 0;        ///< rotational spring moment, N m/m (eq 3 accumulated)
    float kn = 0;        ///< eq 9, N/m/m
    float diameter = 0;  ///< eq 5, m
  };

  void validate() const {
    require_positive("particle_youngs_modulus", youngs_modulus);
    require_open("particle_poissons_ratio", poissons_ratio, -1.0, 0.5);
    require_positive("bond_tensile_strength", tensile_strength);
    require_positive("bond_shear_strength", shear_strength);
    require_open("shear_correction_factor", shear_correction, 0.0, 1.0 + 1e-12);
  }

  state_type make_state(double ra, double rb, double d0) const {
    const beam_stiffness k =
        timoshenko_stiffness(youngs_modulus, poissons_ratio, shear_correction, ra, rb);
    return {d0, 0.0, 0.0, static_cast<float>(k.kn), static_cast<float>(k.diameter)};
  }

  static double normal_stiffness(const state_type& s) { return s.kn; }
  /// @brief Eq 10 from kn alone: with q = D / L = kn / E (eq 9) and phi = c q^2,
  /// c = E / (G kappa) = 2 (1 + nu) / kappa (eq 10, 12), ks = E q^3 / (1 + phi)
  /// = kappa kn^3 / (kappa E^2 + 2 (1 + nu) kn^2): one division, no stored ks.
  double shear_stiffness(const state_type& s) const {
    double ks;
    shear_stiffness_of(double{s.kn}, ks);
    return ks;
  }
  static double rotational_stiffness(const state_type& s) {
    double kr;
    rotational_stiffness_of(double{s.kn}, double{s.diameter}, kr);
    return kr;
  }
  /// @brief Eq 10 as above on a number or on a vector of numbers (one per bond). The lane
  /// functions take and give vectors by reference only: the bond loop is also compiled for AVX2
  /// (sim/bond_loop.inl), and a vector passed by value would change the ABI between the two.
  template <class T>
  [[gnu::always_inline]] void shear_stiffness_of(const T& kn, T& ks) const {
    const double E = youngs_modulus, kappa = shear_correction;
    ks = kappa * kn * kn * kn / (kappa * E * E + 2.0 * (1.0 + poissons_ratio) * kn * kn);
  }
  /// @brief Eq 11: E I / L = (E D / L) D^2 / 12.
  template <class T>
  [[gnu::always_inline]] static void rotational_stiffness_of(const T& kn, const T& D, T& kr) {
    kr = kn * D * D * (1.0 / 12.0);
  }

  /// @brief The bond's numbers that one step reads (the constants widened to double), for T a
  /// number or a vector of W numbers: the lane interface (bond/concepts.hpp, LaneBondLaw) that
  /// the step's SIMD bond loop runs (sim/bond_loop.inl).
  template <class T>
  struct lanes {
    T kn, diameter, d0, fs, m;
  };
  template <class T, std::size_t W>
  [[gnu::always_inline]] static void gather(const state_type* const (&s)[W], lanes<T>& l) {
    gather_fields(s, std::tie(l.kn, l.diameter, l.d0, l.fs, l.m), &state_type::kn,
                  &state_type::diameter, &state_type::d0, &state_type::fs, &state_type::m);
  }
  template <class T, std::size_t W>
  [[gnu::always_inline]] static void store(state_type* const (&s)[W], const lanes<T>& l) {
    store_field(s, &state_type::fs, l.fs);
    store_field(s, &state_type::m, l.m);
  }

  /// @brief Eq 1-3 on numbers or lanes: the normal force from the total stretch, the shear
  /// force and the moment advanced by this step's relative motion (vs, dw) over dt.
  template <class T>
  [[gnu::always_inline]] void springs(const T& kn, const T& D, const T& d0, T& fs, T& m, const T& d,
                                      const T& vs, const T& dw, double dt, T& fn) const {
    T ks, kr;
    shear_stiffness_of(kn, ks);
    rotational_stiffness_of(kn, D, kr);
    fs = fs - ks * vs * dt;
    m = m - kr * dw * dt;
    fn = -kn * (d - d0);
  }
  /// @brief Section 2.2's criteria 1-2 as forces (sigma_c D, tau_c D), on numbers or lanes, into
  /// `broke` (a bool, or a mask of lanes): |fs| >= tau_c D written as two comparisons, so that it
  /// needs no absolute value. An out parameter, so that no vector is returned by value across the
  /// instruction sets the bond loop is compiled for (sim/bond_loop.inl).
  template <class T, class Mask>
  [[gnu::always_inline]] void breaks(const T& D, const T& fn, const T& fs, Mask& broke) const {
    const T tau = shear_strength * D;
    broke = (fn <= -tensile_strength * D) | (fs >= tau) | (fs <= -tau);
  }
  /// @brief Eq 1-3 on the lanes (springs), the load in f.
  template <class T>
  [[gnu::always_inline]] void update_lanes(lanes<T>& l, const lane_kinematics<T>& k, double dt,
                                           lane_force<T>& f) const {
    springs<T>(l.kn, l.diameter, l.d0, l.fs, l.m, k.distance, k.vs, k.dw, dt, f.fn);
    f.fs = l.fs;
    f.m = l.m;
  }
  /// @brief Section 2.2 on the lanes (breaks): the paper's criteria do not read the moment.
  template <class T, class Mask>
  [[gnu::always_inline]] void fails_lanes(const lanes<T>& l, const lane_force<T>& f,
                                          Mask& broke) const {
    breaks(l.diameter, f.fn, f.fs, broke);
  }

  /// @brief One step of eq 1-3: the normal force from the total stretch, the shear force and the
  /// moment from this step's relative motion.
  force update(state_type& s, const kinematics& k, double dt) const {
    double fn;
    springs<double>(s.kn, s.diameter, s.d0, s.fs, s.m, k.distance, k.vs, k.dw, dt, fn);
    return {fn, s.fs, s.m};
  }

  /// @brief Criterion 1 alone, as a force: F_n <= -sigma_c D (a law that keeps this tension and
  /// changes the shear criterion reads it: bond::timoshenko_beam_coulomb).
  bool tension_fails(const state_type& s, const force& f) const {
    return f.fn <= -tensile_strength * s.diameter;
  }

  /// @brief True when the bond breaks (section 2.2), compared as forces (sigma_c D, tau_c D) so
  /// that the intact case costs no division.
  bool fails(const state_type& s, const force& f) const {
    bool broke;
    breaks(double{s.diameter}, f.fn, f.fs, broke);
    return broke;
  }

  /// @brief Section 2.2: the bond breaks when the tensile stress reaches sigma_c (criterion 1) or
  /// the shear stress reaches tau_c (criterion 2), with sigma = fn/D and tau = fs/D (eq 13-14,
  /// spring forces only). The crack is classified by criteria 1-3; its energy is eq 15.
  std::optional<crack> check_failure(const state_type& s, const force& f) const {
    if (!fails(s, f)) [[likely]]
      return std::nullopt;
    crack c;
    const double D = s.diameter;
    c.sigma = f.fn / D;
    c.tau = f.fs / D;
    c.criterion = (c.sigma < 0.0 && -c.sigma >= tensile_strength) ? break_criterion::tension
                                                                  : break_criterion::shear;
    c.mode = classify(c.sigma, c.tau);
    c.energy = ae_energy(f.fn, f.fs, normal_stiffness(s), shear_stiffness(s));
    return c;
  }

  /// @brief The total form (bond/concepts.hpp, TotalFormBondLaw): the normal spring is already
  /// total (fn = -kn (d - d0)), and the shear force and the moment are linear in their
  /// increments with the constant stiffnesses above.
  static double bonded_distance(const state_type& s) { return s.d0; }
  static double shear_force(const state_type& s) { return s.fs; }
  static double moment(const state_type& s) { return s.m; }
  static void set_shear_and_moment(state_type& s, double fs, double m) {
    s.fs = fs;
    s.m = m;
  }

  /// @brief Elastic energy stored in the three springs at centre distance d, J/m.
  double strain_energy(const state_type& s, double d) const {
    const double kn = normal_stiffness(s);
    const double fn = -kn * (d - s.d0);
    return ae_energy(fn, s.fs, kn, shear_stiffness(s)) +
           s.m * s.m / (2.0 * rotational_stiffness(s));
  }
};

static_assert(BondLaw<timoshenko_beam>);
static_assert(LaneBondLaw<timoshenko_beam, double>);
static_assert(TotalFormBondLaw<timoshenko_beam>);

}  // namespace rockdem::bond
