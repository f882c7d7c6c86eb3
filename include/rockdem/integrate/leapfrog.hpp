#pragma once
/// @file
/// @brief The explicit central-difference (leapfrog) scheme of DEM codes, in translation and
/// rotation, with the dashpots of a viscous damper taken semi-implicitly.

#include <cmath>
#include <cstddef>
#include <limits>

#include "rockdem/core/particles.hpp"
#include "rockdem/integrate/concepts.hpp"

namespace rockdem::integrate {

/// @brief What one velocity/position update saw: the largest displacement of a step relative to
/// the particle's radius (the instability detector) and where it happened.
struct update_report {
  double max_relative_move = 0;
  std::size_t worst = 0;
  bool finite = true;
};

/// @brief Leapfrog: v(n+1/2) = v(n-1/2) + dt F(n) / m, x(n+1) = x(n) + dt v(n+1/2).
///
/// With implicit dashpots, each particle solves (M + dt B) u' = M u + dt F, where B is its own
/// damping block and F already holds the neighbours' dashpot terms at the old velocities
/// (block-Jacobi). For one oscillator with critical damping this is stable up to
/// omega dt = 2 + 2 sqrt(2), against 2 undamped and about 0.83 explicit; on a lattice the
/// block-Jacobi split is unconditionally stable as a damping operator (docs/laws.md).
struct leapfrog {
  static constexpr int order = 2;
  static constexpr const char* name = "leapfrog";

  template <bool Rot, bool Implicit>
  static update_report advance(particle_store<Rot>& p, loads<Rot, Implicit>& l, double dt,
                               double local_alpha) {
    update_report rep;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
      vec2 f = l.f[i];
      double tq = 0;
      if constexpr (Rot) tq = l.torque[i];
      if (local_alpha > 0) {  // Cundall's local damping, against the current velocity
        f.x() -= local_alpha * std::abs(f.x()) * sign(p.v[i].x());
        f.y() -= local_alpha * std::abs(f.y()) * sign(p.v[i].y());
        if constexpr (Rot) tq -= local_alpha * std::abs(tq) * sign(p.rot.omega[i]);
      }
      const double im = p.inv_mass[i];
      if constexpr (Implicit) {
        const damping_block& b = l.block[i];
        const double m = 1.0 / im;
        if constexpr (Rot) {
          const double I = 1.0 / p.rot.inv_inertia[i];
          const double w = p.rot.omega[i];
          const double r0 = m * p.v[i].x() + dt * f.x();
          const double r1 = m * p.v[i].y() + dt * f.y();
          const double r2 = I * w + dt * tq;
          const double a00 = m + dt * b.xx, a01 = dt * b.xy, a02 = dt * b.xw;
          const double a11 = m + dt * b.yy, a12 = dt * b.yw, a22 = I + dt * b.ww;
          // Symmetric 3x3 solve by cofactors (the matrix is positive definite).
          const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22,
                       c02 = a01 * a12 - a02 * a11;
          const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12,
                       c22 = a00 * a11 - a01 * a01;
          const double inv_det = 1.0 / (a00 * c00 + a01 * c01 + a02 * c02);
          p.v[i] = vec2(c00 * r0 + c01 * r1 + c02 * r2, c01 * r0 + c11 * r1 + c12 * r2) * inv_det;
          p.rot.omega[i] = (c02 * r0 + c12 * r1 + c22 * r2) * inv_det;
        } else {
          const double r0 = m * p.v[i].x() + dt * f.x();
          const double r1 = m * p.v[i].y() + dt * f.y();
          const double a00 = m + dt * b.xx, a01 = dt * b.xy, a11 = m + dt * b.yy;
          const double inv_det = 1.0 / (a00 * a11 - a01 * a01);
          p.v[i] = vec2(a11 * r0 - a01 * r1, a00 * r1 - a01 * r0) * inv_det;
        }
      } else {
        p.v[i] += (dt * im) * f;
        if constexpr (Rot) p.rot.omega[i] += dt * p.rot.inv_inertia[i] * tq;
      }
      p.x[i] += dt * p.v[i];
      if constexpr (Rot) p.rot.theta[i] += dt * p.rot.omega[i];
      double move = dt * p.v[i].norm() / p.r[i];
      if constexpr (Rot) move += dt * std::abs(p.rot.omega[i]);
      if (!(move <= rep.max_relative_move)) {  // also catches NaN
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
    return rep;
  }

private:
  static double sign(double v) { return (v > 0) - (v < 0); }
};

static_assert(Integrator<leapfrog>);

}  // namespace rockdem::integrate
