#pragma once
/// @file
/// @brief The parallel bond of Potyondy and Cundall (2004), "A bonded-particle model for rock",
/// Int. J. Rock Mech. Min. Sci. 41, 1329-1364, in 2D per unit thickness: a slab of
/// elastic springs of width 2R between the two disks, which carries a force and a moment and
/// breaks at its strength in tension (with the moment's bending stress) or in shear.

#include "rockdem/bond/concepts.hpp"
#include "rockdem/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <optional>

namespace rockdem::bond {

/// @brief The PFC parallel bond, 2D per unit thickness. Its cross-section is a rectangle of width
/// 2R and unit thickness with R = lambda min(r_a, r_b): area A = 2R (m^2/m) and moment of inertia
/// I = (2R)^3 / 12 (m^4/m). Stiffnesses: kn = kn_bar A and ks = ks_bar A (N/m/m), k_theta =
/// kn_bar I (N m/m/rad).
///
/// The normal force is kept in total form, fn = -kn (d - d0) with d0 the centre distance at
/// bonding (the sign of bond::timoshenko_beam: fn < 0 is tension); for a linear spring this is
/// the sum of the force increments -kn_bar A dU_n and cannot drift. The shear force and the
/// moment are incremental, fs -= ks vs dt and m -= k_theta dw dt, stored in the bond frame. The
/// bond breaks when the largest tensile stress
/// sigma_max = -fn / A + |m| R / I reaches sigma_c or the shear stress tau_max = |fs| / A
/// reaches tau_c.
///
/// The defaults are a starting point that matches the paper's Timoshenko bond (Shimizu et al.
/// 2010, Table 2, Case 1) for equal disks of radius 0.45 mm: kn = kn_bar 2R = E_p and
/// ks = E_p / (1 + phi) = E_p / 3.88 (eq 9-10 with D = L); the strengths are Table 2's.
/// They are not calibrated for this law.
struct parallel_bond {
  double normal_stiffness_per_area = 146.0e9 / 0.9e-3;        ///< kn_bar, Pa/m
  double shear_stiffness_per_area = 146.0e9 / 0.9e-3 / 3.88;  ///< ks_bar, Pa/m
  double radius_multiplier = 1.0;                             ///< lambda, in (0, 1]
  double tensile_strength = 60.0e6;                           ///< sigma_c, Pa
  double shear_strength = 245.0e6;                            ///< tau_c, Pa

  static constexpr bool has_bonds = true;
  static constexpr bool uses_rotation = true;

  /// @brief Per-bond state: 32 bytes. The bond radius R is stored as float (relative rounding
  /// 6e-8); the stiffnesses follow from it. The history (d0, fs, m) stays double: it accumulates.
  struct state_type {
    double d0 = 0;     ///< centre distance when the bond formed, m
    double fs = 0;     ///< shear force, N/m (accumulated)
    double m = 0;      ///< moment, N m/m (accumulated)
    float radius = 0;  ///< R = lambda min(r_a, r_b), m
  };

  void validate() const {
    require_positive("parallel_bond_normal_stiffness_per_area (kn_bar, Pa/m)",
                     normal_stiffness_per_area);
    require_positive("parallel_bond_shear_stiffness_per_area (ks_bar, Pa/m)",
                     shear_stiffness_per_area);
    if (!(radius_multiplier > 0.0 && radius_multiplier <= 1.0))
      detail::throw_range("parallel_bond_radius_multiplier (lambda)", radius_multiplier, "(0, 1]");
    require_positive("parallel_bond_tensile_strength (sigma_c, Pa)", tensile_strength);
    require_positive("parallel_bond_shear_strength (tau_c, Pa)", shear_strength);
  }

  state_type make_state(double ra, double rb, double d0) const {
    return {d0, 0.0, 0.0, static_cast<float>(radius_multiplier * std::min(ra, rb))};
  }

  /// @brief kn = kn_bar A, ks = ks_bar A and k_theta = kn_bar I with A = 2R and I = A^3 / 12, on
  /// a number or on lanes (every path computes them by these operations, so the same bits).
  template <class T>
  [[gnu::always_inline]] void stiffnesses_of(const T& R, T& kn, T& ks, T& kr) const {
    const T A = 2.0 * R;
    kn = normal_stiffness_per_area * A;
    ks = shear_stiffness_per_area * A;
    kr = normal_stiffness_per_area * (A * A * A) * (1.0 / 12.0);
  }

  double normal_stiffness(const state_type& s) const {
    double kn, ks, kr;
    stiffnesses_of(double{s.radius}, kn, ks, kr);
    return kn;
  }
  double shear_stiffness(const state_type& s) const {
    double kn, ks, kr;
    stiffnesses_of(double{s.radius}, kn, ks, kr);
    return ks;
  }
  double rotational_stiffness(const state_type& s) const {
    double kn, ks, kr;
    stiffnesses_of(double{s.radius}, kn, ks, kr);
    return kr;
  }

  /// @brief The bond's numbers that one step reads (R widened to double), for T a number or a
  /// vector of W numbers: the lane interface (bond/concepts.hpp, LaneBondLaw).
  template <class T>
  struct lanes {
    T radius, d0, fs, m;
  };
  template <class T, std::size_t W>
  [[gnu::always_inline]] static void gather(const state_type* const (&s)[W], lanes<T>& l) {
    gather_fields(s, std::tie(l.radius, l.d0, l.fs, l.m), &state_type::radius, &state_type::d0,
                  &state_type::fs, &state_type::m);
  }
  template <class T, std::size_t W>
  [[gnu::always_inline]] static void store(state_type* const (&s)[W], const lanes<T>& l) {
    store_field(s, &state_type::fs, l.fs);
    store_field(s, &state_type::m, l.m);
  }

  /// @brief One step on numbers or lanes: the normal force from the total stretch, the shear
  /// force and the moment advanced by this step's relative motion (vs, dw) over dt.
  template <class T>
  [[gnu::always_inline]] void update_lanes(lanes<T>& l, const lane_kinematics<T>& k, double dt,
                                           lane_force<T>& f) const {
    T kn, ks, kr;
    stiffnesses_of(l.radius, kn, ks, kr);
    l.fs = l.fs - ks * k.vs * dt;
    l.m = l.m - kr * k.dw * dt;
    f.fn = -kn * (k.distance - l.d0);
    f.fs = l.fs;
    f.m = l.m;
  }

  /// @brief The two strength criteria on numbers or lanes, without a division or an absolute
  /// value. Tension: sigma_max = -fn / A + |m| R / I = (3 |m| - fn R) / (2 R^2) >= sigma_c, i.e.
  /// 3 |m| >= 2 sigma_c R^2 + fn R, as two comparisons of +-3m. Shear: |fs| >= tau_c A.
  template <class T, class Mask>
  [[gnu::always_inline]] void criteria(const T& R, const lane_force<T>& f, Mask& tension,
                                       Mask& shear) const {
    const T t = (2.0 * tensile_strength) * R * R + f.fn * R;
    const T m3 = 3.0 * f.m;
    const T tau = (2.0 * shear_strength) * R;
    tension = (m3 >= t) | (-m3 >= t);
    shear = (f.fs >= tau) | (f.fs <= -tau);
  }
  /// @brief The criteria on the lanes into `broke`: the moment takes part through sigma_max.
  template <class T, class Mask>
  [[gnu::always_inline]] void fails_lanes(const lanes<T>& l, const lane_force<T>& f,
                                          Mask& broke) const {
    Mask tension, shear;
    criteria(l.radius, f, tension, shear);
    broke = tension | shear;
  }

  force update(state_type& s, const kinematics& k, double dt) const {
    lanes<double> l{double{s.radius}, s.d0, s.fs, s.m};
    lane_force<double> f;
    update_lanes<double>(l, {k.distance, k.vs, k.dw}, dt, f);
    s.fs = l.fs;
    s.m = l.m;
    return {f.fn, f.fs, f.m};
  }

  /// @brief The strength criteria on one bond. The crack's sigma is the normal stress of the bond's
  /// most tensile fibre, fn / A - |m| R / I (negative: tension, the sign of crack::sigma), its tau
  /// = fs / A; the mode follows criteria 1-3 of bond/crack.hpp on these, the criterion is tension
  /// where the tensile criterion holds, and the energy is that of the three springs (eq 15 and the
  /// moment's m^2 / (2 k_theta)).
  std::optional<crack> check_failure(const state_type& s, const force& f) const {
    const double R = s.radius;
    bool tension, shear;
    criteria<double>(R, {f.fn, f.fs, f.m}, tension, shear);
    if (!(tension || shear)) [[likely]]
      return std::nullopt;
    double kn, ks, kr;
    stiffnesses_of(R, kn, ks, kr);
    const double A = 2.0 * R, I = A * A * A / 12.0;
    crack c;
    c.sigma = f.fn / A - std::abs(f.m) * R / I;
    c.tau = f.fs / A;
    c.criterion = tension ? break_criterion::tension : break_criterion::shear;
    c.mode = classify(c.sigma, c.tau);
    c.energy = ae_energy(f.fn, f.fs, kn, ks) + f.m * f.m / (2.0 * kr);
    return c;
  }

  /// @brief Elastic energy stored in the bond at centre distance d, J/m: normal, shear and
  /// rotational springs.
  double strain_energy(const state_type& s, double d) const {
    double kn, ks, kr;
    stiffnesses_of(double{s.radius}, kn, ks, kr);
    const double fn = -kn * (d - s.d0);
    return ae_energy(fn, s.fs, kn, ks) + s.m * s.m / (2.0 * kr);
  }

  /// @brief The total form (bond/concepts.hpp, TotalFormBondLaw): linear springs of constant
  /// stiffness, the normal one already total.
  static double bonded_distance(const state_type& s) { return s.d0; }
  static double shear_force(const state_type& s) { return s.fs; }
  static double moment(const state_type& s) { return s.m; }
  static void set_shear_and_moment(state_type& s, double fs, double m) {
    s.fs = fs;
    s.m = m;
  }
};

static_assert(BondLaw<parallel_bond>);
static_assert(LaneBondLaw<parallel_bond, double>);
static_assert(TotalFormBondLaw<parallel_bond>);

}  // namespace rockdem::bond
