#pragma once
/// @file
/// @brief The stable time step, from masses, inertias, bond and contact stiffnesses and the
/// damping in use.
///
/// The undamped leapfrog is stable for dt < 2 / omega_max, omega_max^2 the largest eigenvalue of
/// M^{-1/2} K M^{-1/2} over all translational and rotational degrees of freedom. It is found by
/// power iteration on the tangent stiffness (bonds: k_n, k_s, k_theta along their Jacobians;
/// contacts and platens: the Hertz tangent dP/d delta, at least at an overlap of 1e-3 radii),
/// which converges from below; the
/// residual |K x - lambda x| is added to stay on the safe side, and Gershgorin's bound caps it. The
/// damper then changes the bound:
/// - semi-implicit viscous dashpots (the default): 2 / omega_max (the one-oscillator bound with
///   critical damping, 4.83 / omega, is higher still; the tests check the lattice at the bound);
/// - explicit dashpots: (2 / omega)(sqrt(1 + zeta^2) - zeta) with zeta = c_max / (2 omega_max),
///   c_max the largest eigenvalue of M^{-1/2} C M^{-1/2} (a lower, safe estimate);
/// - local or no damping: 2 / omega_max.

#include "rockdem/sim/pair_kinematics.hpp"
#include "rockdem/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rockdem {

/// @brief What the time-step analysis found.
struct time_step_report {
  double bound = 0;             ///< stable step, s
  double omega_max = 0;         ///< rad/s, from power iteration
  double omega_gershgorin = 0;  ///< rad/s, an upper bound on omega_max
  double damping_max = 0;       ///< largest eigenvalue of M^{-1/2} C M^{-1/2}, 1/s (explicit only)
  int iterations = 0;
};

namespace detail {

/// @brief Generalized vectors over the translations and rotations of every particle (x, y,
/// theta in the plane), typed from the space.
template <class Space>
struct dof_vector {
  std::vector<typename Space::vector> t;
  std::vector<typename Space::spin> r;
  void assign(std::size_t n) {
    t.assign(n, zero_of<typename Space::vector>());
    r.assign(n, zero_of<typename Space::spin>());
  }
};

/// @brief For each stiffness (or dashpot) term k along a pair's Jacobian g
/// (sim/pair_kinematics.hpp) of particles (a, b), calls visit(a, b, g, k); for one-sided wall
/// terms b = a and g's b side is zero.
template <class M, class Visit>
void for_each_term(const simulation<M>& sim, bool damping, Visit&& visit) {
  const auto& st = sim.st;
  const auto& p = st.particles;
  const auto mij = [&](index_t a, index_t b) { return damping::pair_mass(p.mass(a), p.mass(b)); };
  using frames = frames_of<M>;
  using vector = typename M::space::vector;
  if constexpr (M::has_bonds) {
    const auto& law = sim.law.bond;
    for (const auto& bd : st.bonds) {
      const vector dx = p.x[bd.b] - p.x[bd.a];
      const double d = dx.norm();
      const vector n = dx / d;
      double kn = law.normal_stiffness(bd.s), ks = law.shear_stiffness(bd.s),
             kt = law.rotational_stiffness(bd.s);
      if (damping) {
        if constexpr (M::damper::viscous) {
          kn = bd.c.cn;
          ks = bd.c.cs;
          kt = 0;
        }
      }
      visit(bd.a, bd.b, frames::bond_normal_jacobian(n), kn);
      if constexpr (M::rotational) {
        visit(bd.a, bd.b, frames::bond_shear_jacobian(n, d), ks);
        visit(bd.a, bd.b, frames::bond_rotation_jacobian(), kt);
      }
    }
  }
  if constexpr (M::has_contacts) {
    const auto& law = sim.law.contact;
    // Contacts stiffen as they load (the Hertz tangent grows with the force), so each candidate
    // contact counts at least at a reference overlap of 1e-3 of its mean radius: a loose granular
    // scene would otherwise get the step of its unloaded contacts and blow up once compressed.
    for (const auto& c : st.contacts) {
      const vector dx = p.x[c.b] - p.x[c.a];
      const double d = dx.norm();
      const double ref = 0.5e-3 * (p.r[c.a] + p.r[c.b]);
      const typename frames::contact g =
          frames::contact::at(dx, d, p.r[c.a], p.r[c.b], std::max(p.r[c.a] + p.r[c.b] - d, ref));
      double k = law.tangent_stiffness(c.s, g.delta);
      if (damping) k = sim.law.damper.coefficient(mij(c.a, c.b), k);
      visit(c.a, c.b, g.normal_jacobian(), k);
      if constexpr (M::tangential) visit(c.a, c.b, g.shear_jacobian(), k);
    }
    for (const auto& c : st.wall_contacts) {
      const auto& wall = st.walls[c.wall];
      const typename frames::wall g = frames::wall::at(
          wall, p.x[c.p], p.r[c.p], std::max(p.r[c.p] - wall.distance(p.x[c.p]), 1e-3 * p.r[c.p]));
      double k = law.wall_tangent_stiffness(c.s, g.delta);
      if (damping) k = sim.law.damper.coefficient(2.0 * p.mass(c.p), k);
      visit(c.p, c.p, g.normal_jacobian(), k);
      if constexpr (M::tangential) visit(c.p, c.p, g.shear_jacobian(), k);
    }
  }
}

/// @brief y = M^{-1/2} K M^{-1/2} x (or with C for damping).
template <class M>
void apply_normalized(const simulation<M>& sim, bool damping,
                      const dof_vector<typename M::space>& x, dof_vector<typename M::space>& y,
                      const std::vector<double>& st, const std::vector<double>& sr) {
  y.assign(x.t.size());
  for_each_term(sim, damping, [&](index_t a, index_t b, const auto& g, double k) {
    const auto &ga = g.ga, &gb = g.gb;
    const auto &gra = g.gra, &grb = g.grb;
    const double s = st[a] * ga.dot(x.t[a]) + dot_of(sr[a] * gra, x.r[a]) + st[b] * gb.dot(x.t[b]) +
                     dot_of(sr[b] * grb, x.r[b]);
    y.t[a] += (k * s * st[a]) * ga;
    y.r[a] += k * s * sr[a] * gra;
    y.t[b] += (k * s * st[b]) * gb;
    y.r[b] += k * s * sr[b] * grb;
  });
}

template <class M>
double largest_eigenvalue(const simulation<M>& sim, bool damping, int iterations, double& gersh) {
  const auto& p = sim.st.particles;
  const std::size_t n = p.size();
  std::vector<double> st(n), sr(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    st[i] = std::sqrt(p.inv_mass[i]);
    if constexpr (M::rotational) sr[i] = std::sqrt(p.rot.inv_inertia[i]);
  }
  // Gershgorin: each term adds |k g_i g_j| scaled into the rows it touches. A particle's rows
  // are its translations, then its rotations (x, y, theta in the plane).
  using vector = typename M::space::vector;
  using spin = typename M::space::spin;
  constexpr int nt = components_of<vector>, nr = components_of<spin>, dofs = nt + nr;
  std::vector<double> row(dofs * n, 0.0);
  for_each_term(sim, damping, [&](index_t a, index_t b, const auto& g, double k) {
    double ea[dofs], eb[dofs];
    for (int q = 0; q < nt; ++q)
      ea[q] = st[a] * component(g.ga, q), eb[q] = st[b] * component(g.gb, q);
    for (int q = 0; q < nr; ++q)
      ea[nt + q] = sr[a] * component(g.gra, q), eb[nt + q] = sr[b] * component(g.grb, q);
    double sa = 0, sb = 0;
    for (int q = 0; q < dofs; ++q) sa += std::abs(ea[q]), sb += std::abs(eb[q]);
    for (int q = 0; q < dofs; ++q) {
      row[dofs * a + q] += k * std::abs(ea[q]) * (sa + sb);
      row[dofs * b + q] += k * std::abs(eb[q]) * (sa + sb);
    }
  });
  gersh = row.empty() ? 0.0 : *std::max_element(row.begin(), row.end());

  dof_vector<typename M::space> x, y;
  x.assign(n);
  std::uint64_t seed = 0x9e3779b97f4a7c15ULL;
  const auto next = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) * 0x1.0p-53 - 0.5;
  };
  for (std::size_t i = 0; i < n; ++i) {
    // The last component first: the order the start vector has always been drawn in (so the
    // estimate, and every time step taken from it, keep their bits).
    for (int q = nt - 1; q >= 0; --q) component(x.t[i], q) = next();
    for (int q = 0; q < nr; ++q) component(x.r[i], q) = M::rotational ? next() : 0.0;
  }
  double lambda = 0, residual = 0;
  for (int it = 0; it < iterations; ++it) {
    double xx = 0;
    for (std::size_t i = 0; i < n; ++i) xx += x.t[i].squaredNorm() + dot_of(x.r[i], x.r[i]);
    if (xx == 0) return 0;
    apply_normalized(sim, damping, x, y, st, sr);
    double xy = 0, yy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      xy += x.t[i].dot(y.t[i]) + dot_of(x.r[i], y.r[i]);
      yy += y.t[i].squaredNorm() + dot_of(y.r[i], y.r[i]);
    }
    lambda = xy / xx;
    // |A x - lambda x| / |x|: an eigenvalue lies within it of lambda (Krylov-Bogoliubov).
    residual = std::sqrt(std::max(0.0, yy / xx - lambda * lambda));
    if (yy == 0) return 0;
    const double s = 1.0 / std::sqrt(yy);
    for (std::size_t i = 0; i < n; ++i) {
      x.t[i] = s * y.t[i];
      x.r[i] = s * y.r[i];
    }
  }
  // Power iteration approaches omega_max^2 from below; adding the residual covers the gap to the
  // eigenvalue it is converging to, and Gershgorin caps it.
  return std::min(lambda + residual, gersh);
}

}  // namespace detail

/// @brief The stable time step of the scene as it stands (see the file comment).
template <class M>
time_step_report stable_time_step(const simulation<M>& sim, int iterations = 300) {
  time_step_report rep;
  rep.iterations = iterations;
  double g = 0;
  const double lambda = detail::largest_eigenvalue(sim, false, iterations, g);
  rep.omega_max = std::sqrt(std::max(lambda, 0.0));
  rep.omega_gershgorin = std::sqrt(g);
  if (!(rep.omega_max > 0)) {
    rep.bound = INFINITY;
    return rep;
  }
  rep.bound = 2.0 / rep.omega_max;
  if constexpr (M::damper::viscous && !M::damper::implicit) {
    double gc = 0;
    rep.damping_max = detail::largest_eigenvalue(sim, true, iterations, gc);
    const double zeta = rep.damping_max / (2.0 * rep.omega_max);
    rep.bound *= std::sqrt(1.0 + zeta * zeta) - zeta;
  }
  return rep;
}

}  // namespace rockdem
