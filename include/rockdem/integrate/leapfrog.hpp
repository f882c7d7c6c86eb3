#pragma once
/// @file
/// @brief The explicit central-difference (leapfrog) scheme of DEM codes, in translation and
/// rotation, with the dashpots of a viscous damper taken semi-implicitly.

#include "rockdem/core/lanes.hpp"
#include "rockdem/core/particles.hpp"
#include "rockdem/integrate/concepts.hpp"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>

namespace rockdem::integrate {

namespace detail {

/// @brief The velocity increment of the implicit scheme (class comment) on numbers or lanes:
/// (M + 2 dt B) du = dt F divided through by M, by Cramer's rule (the matrix is similar to a
/// positive definite one). ci = dt / m, cj = dt / I; b* are the block's entries.
template <bool Rot, class T>
[[gnu::always_inline]] inline void implicit_increment(const T& ci, const T& cj, const T& fx,
                                                      const T& fy, const T& tq, const T& bxx,
                                                      const T& bxy, const T& byy, const T& bxw,
                                                      const T& byw, const T& bww, T& u0, T& u1,
                                                      T& u2) {
  if constexpr (Rot) {
    const T r0 = ci * fx, r1 = ci * fy, r2 = cj * tq;
    const T c2 = 2.0 * ci, d2 = 2.0 * cj;
    const T a00 = 1.0 + c2 * bxx, a01 = c2 * bxy, a02 = c2 * bxw;
    const T a10 = a01, a11 = 1.0 + c2 * byy, a12 = c2 * byw;
    const T a20 = d2 * bxw, a21 = d2 * byw, a22 = 1.0 + d2 * bww;
    const T c00 = a11 * a22 - a12 * a21, c01 = a12 * a20 - a10 * a22, c02 = a10 * a21 - a11 * a20;
    const T inv_det = 1.0 / (a00 * c00 + a01 * c01 + a02 * c02);
    u0 = (r0 * c00 + a01 * (a12 * r2 - r1 * a22) + a02 * (r1 * a21 - a11 * r2)) * inv_det;
    u1 = (a00 * (r1 * a22 - a12 * r2) + r0 * c01 + a02 * (a10 * r2 - r1 * a20)) * inv_det;
    u2 = (a00 * (a11 * r2 - r1 * a21) + a01 * (r1 * a20 - a10 * r2) + r0 * c02) * inv_det;
  } else {
    (void)cj, (void)tq, (void)bxw, (void)byw, (void)bww;
    const T r0 = ci * fx, r1 = ci * fy;
    const T c2 = 2.0 * ci;
    const T a00 = 1.0 + c2 * bxx, a01 = c2 * bxy, a11 = 1.0 + c2 * byy;
    const T inv_det = 1.0 / (a00 * a11 - a01 * a01);
    u0 = (a11 * r0 - a01 * r1) * inv_det;
    u1 = (a00 * r1 - a01 * r0) * inv_det;
    u2 = T{};
  }
}

/// @brief The implicit increment (du, dw) of one particle from its block in the plane
/// (core/space.hpp), its load (f, tq) and ci = dt / m, cj = dt / I. A space whose block is
/// another type supplies its own overload beside it.
template <bool Rot>
inline void implicit_update(const damping_block& b, double ci, double cj, const vec2& f, double tq,
                            vec2& du, double& dw) {
  double u0, u1, u2;
  implicit_increment<Rot>(ci, cj, f.x(), f.y(), tq, double{b.xx}, double{b.xy}, double{b.yy},
                          double{b.xw}, double{b.yw}, double{b.ww}, u0, u1, u2);
  du = vec2(u0, u1);
  dw = u2;
}

/// @brief Cundall's local damping of a load component, f -= alpha |f| sign(u), against the
/// velocity component u: on a number, or component by component on a vector.
inline double local_sign(double v) { return (v > 0) - (v < 0); }
inline void local_damp(double& f, double u, double alpha) {
  f -= alpha * std::abs(f) * local_sign(u);
}
template <class V>
void local_damp(V& f, const V& u, double alpha) {
  for (Eigen::Index k = 0; k < f.size(); ++k) local_damp(f[k], u[k], alpha);
}

/// @brief The instability detector's bookkeeping for particle i, whose step moved it
/// move_r / r radii: the division only where a new largest is found.
inline void report_move(update_report& rep, std::size_t i, double move_r, double r) {
  if (!(move_r <= rep.max_relative_move * r)) [[unlikely]] {  // also catches NaN
    const double move = move_r / r;
    if (!std::isfinite(move)) {
      if (rep.finite) rep.worst = i;
      rep.finite = false;
    }
    if (rep.finite) {
      rep.max_relative_move = move;
      rep.worst = i;
    }
  }
}

}  // namespace detail

}  // namespace rockdem::integrate

// The implicit update in SIMD groups, for the build's own target and, where GCC builds for
// x86-64 without AVX, once more for AVX2 (4 particles a group), picked at run time as the bond
// loop is (core/lanes.hpp, ROCKDEM_AVX2_COPIES; sim/bond_loop.inl).
#if defined(__AVX__)
#define ROCKDEM_LEAPFROG_LANES 4  // a build for AVX itself: its own groups are the wide ones
#else
#define ROCKDEM_LEAPFROG_LANES 2
#endif
#define ROCKDEM_LEAPFROG_NS generic
#include "rockdem/integrate/leapfrog_group.inl"
#if defined(ROCKDEM_AVX2_COPIES)
#pragma GCC push_options
#pragma GCC target("avx2")
#define ROCKDEM_LEAPFROG_LANES 4
#define ROCKDEM_LEAPFROG_NS avx2
#include "rockdem/integrate/leapfrog_group.inl"
#pragma GCC pop_options
#endif

namespace rockdem::integrate {

/// @brief Leapfrog: v(n+1/2) = v(n-1/2) + dt F(n) / m, x(n+1) = x(n) + dt v(n+1/2).
///
/// With implicit dashpots, F holds the springs and every dashpot's force at the old velocities,
/// and each particle solves (M + 2 dt B) (u' - u) = dt F, where B is its own damping block (the
/// sum of c g g^T over its dashpots). This equals (M + 2 dt B) u' = (M + dt B) u + dt F_nb with
/// F_nb the springs and only the neighbours' dashpot terms (the block-Jacobi form): writing the
/// damping matrix C = D + O (D its diagonal blocks, the B of every particle), the damping operator
/// alone is u' = (M + 2 dt D)^-1 (M + dt D - dt O) u; since D - O is positive semi-definite (each
/// dashpot couples two blocks), its eigenvalues lie in [0, 1] for any dt: unconditionally stable
/// and never oscillating. At steady state C u = F, as it must (docs/laws.md). The increment form
/// keeps a rigid motion exact whatever the rounding of B (stored in float): its dashpot forces
/// are exactly zero, so u' = u.
struct leapfrog {
  static constexpr int order = 2;
  static constexpr const char* name = "leapfrog";

  template <bool Rot, bool Implicit, class Space>
  static update_report advance(particle_store<Rot, Space>& p, loads<Rot, Implicit, Space>& l,
                               double dt, double local_alpha) {
    return advance(p, l, dt, local_alpha, 0, p.size());
  }

  /// @brief The update of particles [first, last) only (the step runs ranges in parallel).
  /// wide_lanes: the implicit groups may run on AVX2, 4 particles a group (the caller has
  /// checked the processor: settings::wide_lanes); the same bits either way.
  template <bool Rot, bool Implicit, class Space>
  static update_report advance(particle_store<Rot, Space>& p, loads<Rot, Implicit, Space>& l,
                               double dt, double local_alpha, std::size_t first, std::size_t last,
                               bool wide_lanes = false) {
    if (local_alpha > 0) return update<true>(p, l, dt, local_alpha, first, last, wide_lanes);
    return update<false>(p, l, dt, 0.0, first, last, wide_lanes);
  }

private:
  /// @brief x += dt v (and theta += dt w) for particle i at its new velocity, and the instability
  /// detector's bookkeeping: the step's move in radii, dt |v| / r + dt |w|, compared as
  /// dt |v| + dt |w| r against the largest so far times r.
  template <bool Rot, class Space>
  [[gnu::always_inline]] static void move(particle_store<Rot, Space>& p, std::size_t i, double dt,
                                          update_report& rep) {
    p.x[i] += dt * p.v[i];
    if constexpr (Rot) p.rot.theta[i] += dt * p.rot.omega[i];
    const double r = p.r[i];
    double move_r = dt * p.v[i].norm();
    if constexpr (Rot) move_r += dt * magnitude(p.rot.omega[i]) * r;
    detail::report_move(rep, i, move_r, r);
  }

  template <bool Local, bool Rot, bool Implicit, class Space>
  static update_report update(particle_store<Rot, Space>& p, loads<Rot, Implicit, Space>& l,
                              double dt, double local_alpha, std::size_t first, std::size_t last,
                              [[maybe_unused]] bool wide_lanes) {
    using vector = typename Space::vector;
    using spin = typename Space::spin;
    update_report rep;
    rep.worst = first;
    std::size_t i = first;
#if defined(__GNUC__)
    // The implicit groups are the plane's lanes (leapfrog_group.inl); any other space runs the
    // particle loop below.
    if constexpr (Implicit && !Local && std::is_same_v<Space, space<2>>) {
#if defined(ROCKDEM_AVX2_COPIES)
      if (wide_lanes)
        i = detail::avx2::implicit_groups(p, l, dt, first, last, rep);
      else
#endif
        i = detail::generic::implicit_groups(p, l, dt, first, last, rep);
    }
#endif
    for (; i < last; ++i) {
      vector f = l.f[i];
      spin tq = zero_of<spin>();
      if constexpr (Rot) tq = l.torque[i];
      if constexpr (Local) {  // Cundall's local damping, against the current velocity
        detail::local_damp(f, p.v[i], local_alpha);
        if constexpr (Rot) detail::local_damp(tq, p.rot.omega[i], local_alpha);
      }
      const double im = p.inv_mass[i];
      if constexpr (Implicit) {
        // (M + 2 dt B) (u' - u) = dt F (F holds every dashpot at the old velocities), divided
        // through by M. The doubled own block makes every mode of the damping operator decay
        // monotonically (eigenvalues in [0, 1]: no sign flip, so a critically damped pair does
        // not overshoot) and an isolated dashpot exactly implicit.
        const double ci = dt * im;
        double cj = 0;
        if constexpr (Rot) cj = dt * p.rot.inv_inertia[i];
        vector du;
        spin dw;
        detail::implicit_update<Rot>(l.block[i], ci, cj, f, tq, du, dw);
        p.v[i] += du;
        if constexpr (Rot) p.rot.omega[i] += dw;
      } else {
        p.v[i] += (dt * im) * f;
        if constexpr (Rot) p.rot.omega[i] += dt * p.rot.inv_inertia[i] * tq;
      }
      move(p, i, dt, rep);
    }
    return rep;
  }
};

static_assert(Integrator<leapfrog>);
static_assert(LaneIntegrator<leapfrog, true, true> && LaneIntegrator<leapfrog, false, false>);

}  // namespace rockdem::integrate
