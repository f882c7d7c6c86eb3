#pragma once
/// @file
/// @brief Energies of the state, J/m: kinetic, stored in bonds, stored in contacts.

#include "rockdem/sim/simulation.hpp"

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
        e += 0.5 * p.rot.omega[i] * p.rot.omega[i] / p.rot.inv_inertia[i];
  }
  return e;
}

/// @brief Elastic energy of the intact bonds (normal, shear, rotational springs).
template <class M>
double bond_energy(const simulation<M>& sim) {
  double e = 0;
  if constexpr (M::has_bonds) {
    const auto& p = sim.st.particles;
    for (const auto& bd : sim.st.bonds) {
      e += sim.law.bond.strain_energy(bd.s, (p.x[bd.b] - p.x[bd.a]).norm());
    }
  }
  return e;
}

/// @brief Elastic energy of the unbonded contacts and the platen contacts.
template <class M>
double contact_energy(const simulation<M>& sim) {
  double e = 0;
  if constexpr (M::has_contacts) {
    const auto& p = sim.st.particles;
    for (const auto& c : sim.st.contacts) {
      const double delta = p.r[c.a] + p.r[c.b] - (p.x[c.b] - p.x[c.a]).norm();
      e += sim.law.contact.strain_energy(c.s, delta);
    }
    for (const auto& c : sim.st.wall_contacts) {
      const double delta = p.r[c.p] - sim.st.walls[c.wall].distance(p.x[c.p]);
      e += sim.law.contact.wall_strain_energy(c.s, delta);
    }
  }
  return e;
}

}  // namespace rockdem
