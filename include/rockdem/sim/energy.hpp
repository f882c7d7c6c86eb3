#pragma once
/// @file
/// @brief Energies of the state, J/m: kinetic, stored in bonds, stored in contacts.
///
/// Time levels. After step n the particles are at x(n+1) with velocities v(n+1/2), while the
/// spring histories of the bonds and contacts (shear forces, moments) were advanced to x(n) in
/// that step. A strain energy that belongs to one configuration is therefore the one taken with
/// the positions x(n) (the overloads with explicit positions); the plain overloads use the
/// current positions and mix the two levels, by one step's motion. For leapfrog and linear
/// springs `kinetic_energy_centred(v(n-1/2), v(n+1/2)) + strain at x(n)` is exactly invariant
/// (observe/energy_audit.hpp builds the full balance on these).

#include "rockdem/sim/simulation.hpp"

#include <vector>

namespace rockdem {

/// @brief Translational plus rotational kinetic energy. With leapfrog the velocities are at the
/// half step, so this is the energy at t - dt/2.
template <class M>
double kinetic_energy(const simulation<M>& sim) {
  const auto& p = sim.st.particles;
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0) continue;  // rigidly driven (grips): their motion is prescribed
    e += 0.5 * p.mass(i) * p.v[i].squaredNorm();
    if constexpr (M::rotational)
      if (p.rot.inv_inertia[i] > 0)
        e += 0.5 * dot_of(p.rot.omega[i], p.rot.omega[i]) / p.rot.inv_inertia[i];
  }
  return e;
}

/// @brief Kinetic energy at the whole time level between two sets of half-step velocities:
/// sum 1/2 m v(n-1/2).v(n+1/2) + 1/2 I w(n-1/2) w(n+1/2), with `v_before`, `omega_before` the
/// velocities one step earlier than the current ones (`omega_before` is ignored without
/// rotation). Leapfrog conserves this plus the strain energy at x(n) exactly for linear springs.
template <class M>
double kinetic_energy_centred(const simulation<M>& sim,
                              const std::vector<typename M::space::vector>& v_before,
                              const std::vector<typename M::space::spin>& omega_before) {
  const auto& p = sim.st.particles;
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] == 0) continue;
    e += 0.5 * p.mass(i) * p.v[i].dot(v_before[i]);
    if constexpr (M::rotational)
      if (p.rot.inv_inertia[i] > 0)
        e += 0.5 * dot_of(p.rot.omega[i], omega_before[i]) / p.rot.inv_inertia[i];
  }
  return e;
}

/// @brief Elastic energy of the intact bonds (normal, shear, rotational springs) with the
/// particles at `x` (the bond histories as they stand).
template <class M>
double bond_energy(const simulation<M>& sim, const std::vector<typename M::space::vector>& x) {
  double e = 0;
  if constexpr (M::has_bonds) {
    for (const auto& bd : sim.st.bonds)
      e += sim.law.bond.strain_energy(bd.s, (x[bd.b] - x[bd.a]).norm());
  }
  return e;
}

/// @brief Elastic energy of the intact bonds at the current positions.
template <class M>
double bond_energy(const simulation<M>& sim) {
  return bond_energy(sim, sim.st.particles.x);
}

/// @brief Elastic energy of the unbonded contacts (eq 16-17) and the platen contacts (eq 18-19)
/// with the particles at `x` and the platens through `wall_points` (one per platen; their
/// normals as they stand).
template <class M>
double contact_energy(const simulation<M>& sim, const std::vector<typename M::space::vector>& x,
                      const std::vector<typename M::space::vector>& wall_points) {
  double e = 0;
  if constexpr (M::has_contacts) {
    const auto& p = sim.st.particles;
    for (const auto& c : sim.st.contacts) {
      const double delta = p.r[c.a] + p.r[c.b] - (x[c.b] - x[c.a]).norm();
      e += sim.law.contact.strain_energy(c.s, delta);
    }
    for (const auto& c : sim.st.wall_contacts) {
      auto w = sim.st.walls[c.wall];
      w.point = wall_points[c.wall];
      const double delta = p.r[c.p] - w.distance(x[c.p]);
      e += sim.law.contact.wall_strain_energy(c.s, delta);
    }
  }
  return e;
}

/// @brief Elastic energy of the unbonded contacts and the platen contacts as they stand.
template <class M>
double contact_energy(const simulation<M>& sim) {
  std::vector<typename M::space::vector> points;
  points.reserve(sim.st.walls.size());
  for (const auto& w : sim.st.walls) points.push_back(w.point);
  return contact_energy(sim, sim.st.particles.x, points);
}

}  // namespace rockdem
