#pragma once
/// @file
/// @brief The kinematics of one interacting pair, written once for every consumer: the step's
/// bond, contact and wall passes (sim/kernels.hpp, sim/bond_loop.inl), the energy audit, the
/// stable time step's stiffness terms (sim/time_step.hpp) and the Odeint adapter. Each frame
/// gives the pair's unit normal and tangent, its lever arms, the relative rates a law reads and
/// the Jacobians along which its forces and dashpots act (docs/laws.md):
///
/// | pair          | contact point                         | g_n            | g_s |
/// |---------------|---------------------------------------|----------------|----------------------|
/// | bond (a, b)   | midpoint, lever h = d/2 (eq 2)        | (-n, 0 | n, 0) | (-t, -h | t, -h) | |
/// contact (a,b) | overlap's midline, la = ra - delta/2  | (-n, 0 | n, 0) | (-t, -la | t, -lb)   |
/// | platen (p)    | platen surface, l = r - delta         | (n, 0)         | (t, -l) |
///
/// plus g_theta = (0, -1 | 0, 1) for a bond's moment. n points from a to b (into the specimen
/// for a platen); t = perp(n). A velocity's "part" on a Jacobian is the side's own term of the
/// relative rate (for a dashpot whose integrator takes each side at its new velocity).

#include "rockdem/bond/kinematics.hpp"
#include "rockdem/boundary/platen.hpp"
#include "rockdem/core/space.hpp"
#include "rockdem/core/types.hpp"

#include <cmath>

namespace rockdem {

/// @brief A Jacobian of one relative displacement of a pair (a, b), written (translation,
/// rotation) per particle; a platen pair has gb = 0, grb = 0 and b = a.
struct pair_jacobian {
  vec2 ga;
  double gra;
  vec2 gb;
  double grb;
};

/// @brief A bonded pair's frame and its relative rates (eq 2-3, rate form), on numbers or on
/// lanes of W bonds (T a GCC vector): the SIMD bond loop and the scalar paths run the same
/// arithmetic. Filled by bond_pair_at (an output argument, as lanes are passed everywhere in the
/// bond loop: a vector returned by value has another ABI where AVX is not enabled).
template <class T>
struct bond_pair {
  T d, nx, ny, h;    ///< centre distance, unit normal a -> b, lever d/2
  T na, nb, ta, tb;  ///< v_a . n, v_b . n, v_a . t, v_b . t
  T vn;              ///< normal rate (v_b - v_a) . n, positive when the pair separates
  T vs;              ///< shear rate (v_b - v_a) . t - h (w_a + w_b) (eq 2)
  T dw;              ///< relative spin w_b - w_a (eq 3)
  T sa, sb;          ///< a's and b's parts of the shear rate along g_s: -v_a . t - h w_a, ...
};

/// @brief The bond frame from the centre offset (dx, dy) = x_b - x_a, its length d, the
/// velocities and the spins, into k.
template <class T>
[[gnu::always_inline]] inline void bond_pair_at(const T& dx, const T& dy, const T& d, const T& vax,
                                                const T& vay, const T& vbx, const T& vby,
                                                const T& wa, const T& wb, bond_pair<T>& k) {
  const T inv_d = 1.0 / d;
  k.d = d;
  k.nx = dx * inv_d;
  k.ny = dy * inv_d;
  k.h = 0.5 * d;
  k.na = k.nx * vax + k.ny * vay;
  k.nb = k.nx * vbx + k.ny * vby;
  k.ta = k.nx * vay - k.ny * vax;
  k.tb = k.nx * vby - k.ny * vbx;
  k.vn = k.nb - k.na;
  k.vs = k.tb - k.ta - k.h * (wa + wb);
  k.dw = wb - wa;
  k.sa = -k.ta - k.h * wa;
  k.sb = k.tb - k.h * wb;
}

/// @brief The bond frame of particles at xa, xb with velocities va, vb and spins wa, wb.
inline bond_pair<double> bond_pair_at(const vec2& xa, const vec2& xb, const vec2& va,
                                      const vec2& vb, double wa, double wb) {
  const double dx = xb.x() - xa.x(), dy = xb.y() - xa.y();
  bond_pair<double> k;
  bond_pair_at(dx, dy, std::sqrt(dx * dx + dy * dy), va.x(), va.y(), vb.x(), vb.y(), wa, wb, k);
  return k;
}

/// @brief The bond's kinematics as a bond law reads them (bond::BondLaw::update).
inline bond::kinematics kinematics_of(const bond_pair<double>& k) {
  return {vec2(k.nx, k.ny), k.d, k.vn, k.vs, k.dw};
}

/// @brief The bond's Jacobians at the current geometry (lever d/2).
inline pair_jacobian bond_normal_jacobian(const vec2& n) { return {-n, 0.0, n, 0.0}; }
inline pair_jacobian bond_shear_jacobian(const vec2& n, double d) {
  const vec2 t = perp(n);
  return {-t, -0.5 * d, t, -0.5 * d};
}
inline pair_jacobian bond_rotation_jacobian() { return {vec2(0, 0), -1.0, vec2(0, 0), 1.0}; }

/// @brief An unbonded disk pair in contact: the contact point sits on the overlap's midline, at
/// la = ra - delta/2 from a and lb = rb - delta/2 from b, so la + lb = d (objective).
struct contact_pair {
  vec2 n, t;             ///< unit normal a -> b, tangent perp(n)
  double delta, la, lb;  ///< overlap ra + rb - d, lever arms

  /// @brief The frame at centre offset dx = x_b - x_a of length d, with overlap `overlap`
  /// (ra + rb - d for the real contact; the time-step estimate passes a reference overlap).
  static contact_pair at(const vec2& dx, double d, double ra, double rb, double overlap) {
    const vec2 n = dx / d;
    return {n, perp(n), overlap, ra - 0.5 * overlap, rb - 0.5 * overlap};
  }
  static contact_pair at(const vec2& dx, double d, double ra, double rb) {
    return at(dx, d, ra, rb, ra + rb - d);
  }

  /// @brief The tangential rate the law reads (eq 21): (v_b - v_a) . t - la w_a - lb w_b.
  double shear_rate(const vec2& dv, double wa, double wb) const {
    return dv.dot(t) - la * wa - lb * wb;
  }
  /// @brief a's and b's parts of the normal and the shear rates.
  double normal_part_a(const vec2& va) const { return -va.dot(n); }
  double normal_part_b(const vec2& vb) const { return vb.dot(n); }
  double shear_part_a(const vec2& va, double wa) const { return -va.dot(t) - la * wa; }
  double shear_part_b(const vec2& vb, double wb) const { return vb.dot(t) - lb * wb; }

  pair_jacobian normal_jacobian() const { return {-n, 0.0, n, 0.0}; }
  pair_jacobian shear_jacobian() const { return {-t, -la, t, -lb}; }

  /// @brief The spring load of a law's force f (its fn and fs, eq 16-17 and 20-21) on a and on
  /// b: fn g_n + fs g_s, as a force and a torque per particle.
  template <class F>
  vec2 force_on_a(const F& f) const {
    return -f.fn * n - f.fs * t;
  }
  template <class F>
  vec2 force_on_b(const F& f) const {
    return f.fn * n + f.fs * t;
  }
  template <class F>
  double torque_on_a(const F& f) const {
    return -la * f.fs;
  }
  template <class F>
  double torque_on_b(const F& f) const {
    return -lb * f.fs;
  }
};

/// @brief A particle of radius r on a platen: the contact point is on the platen's surface, at
/// l = r - delta from the centre; n is the surface's normal there (into the specimen), which on
/// a curved jaw turns with the particle's place (boundary::basic_platen::normal_at).
struct wall_pair {
  vec2 n, t;        ///< the surface's normal at the contact, tangent perp(n)
  double delta, l;  ///< overlap r - distance, lever arm

  /// @brief The frame of a particle at x with overlap `overlap` (the stable step's floor on it).
  static wall_pair at(const boundary::platen& wall, const vec2& x, double r, double overlap) {
    const vec2 n = wall.normal_at(x);
    return {n, perp(n), overlap, r - overlap};
  }
  static wall_pair at(const boundary::platen& wall, const vec2& x, double r) {
    return at(wall, x, r, r - wall.distance(x));
  }
  /// @brief The frame of a contact whose normal is n and lever arm l (its overlap not kept).
  static wall_pair with_lever(const vec2& n, double l) { return {n, perp(n), 0.0, l}; }
  bool touching() const { return delta > 0; }

  /// @brief The tangential rate relative to the platen moving at `wall_velocity`.
  double shear_rate(const vec2& v, const vec2& wall_velocity, double w) const {
    return (v - wall_velocity).dot(t) - l * w;
  }
  /// @brief The particle's parts of the normal and the shear rates.
  double normal_part(const vec2& v) const { return v.dot(n); }
  double shear_part(const vec2& v, double w) const { return v.dot(t) - l * w; }
  /// @brief A displacement's or a velocity's component along the tangent (no spin).
  double tangential_part(const vec2& v) const { return v.dot(t); }

  /// @brief The platen's parts of the normal and the shear rates, moving at `wall_velocity`.
  double wall_normal_part(const vec2& wall_velocity) const { return -wall_velocity.dot(n); }
  double wall_shear_part(const vec2& wall_velocity) const { return -wall_velocity.dot(t); }

  pair_jacobian normal_jacobian() const { return {n, 0.0, vec2(0, 0), 0.0}; }
  pair_jacobian shear_jacobian() const { return {t, -l, vec2(0, 0), 0.0}; }

  /// @brief The spring load of a law's force f on the particle: fn g_n + fs g_s.
  template <class F>
  vec2 force(const F& f) const {
    return f.fn * n + f.fs * t;
  }
  template <class F>
  double torque(const F& f) const {
    return -l * f.fs;
  }
  /// @brief A normal and a shear load of size s on the particle, as forces (a dashpot's, the
  /// platen's reaction).
  vec2 along_normal(double s) const { return s * n; }
  vec2 along_shear(double s) const { return s * t; }
};

/// @brief The pair frames of a space: what the step's kernels, the energy audit, the stable
/// step and the Odeint adapter build a pair's kinematics, Jacobians and loads from. Each space
/// the engine steps supplies them beside its types (core/space.hpp); the plane's are the
/// structs above.
template <class Space>
struct pair_frames;

template <>
struct pair_frames<space<2>> {
  using jacobian = pair_jacobian;
  template <class T>
  using bond_type = bond_pair<T>;
  using contact = contact_pair;
  using wall = wall_pair;
  /// @brief A shear rate or a shear force: a number in the plane (along t).
  using shear = double;
  /// @brief A bond's Jacobians at unit normal n and centre distance d.
  static jacobian bond_normal_jacobian(const vec2& n) { return rockdem::bond_normal_jacobian(n); }
  static jacobian bond_shear_jacobian(const vec2& n, double d) {
    return rockdem::bond_shear_jacobian(n, d);
  }
  static jacobian bond_rotation_jacobian() { return rockdem::bond_rotation_jacobian(); }
  /// @brief A bond's frame from its particles' positions, velocities and spins, and the
  /// kinematics a bond law reads from it.
  static bond_type<double> bond_frame(const vec2& xa, const vec2& xb, const vec2& va,
                                      const vec2& vb, double wa, double wb) {
    return bond_pair_at(xa, xb, va, vb, wa, wb);
  }
  static rockdem::bond::kinematics bond_kinematics(const bond_type<double>& k) {
    return kinematics_of(k);
  }
};

/// @brief The pair frames of model M's space.
template <class M>
using frames_of = pair_frames<typename M::space>;

}  // namespace rockdem
