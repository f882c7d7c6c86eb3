// Mass breakage: every bond of a prestressed specimen breaks in one step (the strengths set to
// zero after loading it to 150 MPa between fixed platens). What the bonds held is released
// (crack release, observe/energy_audit.hpp); the particles are then pushed only by the Hertz
// contacts (eq 16-19) that already existed and those that replace the broken bonds. So the
// kinetic energy that follows can never exceed the strain energy stored before, and is bounded
// more sharply by the energy the contacts hold after the breakage: no energy is created.
#include <rockdem/lab/ucs.hpp>
#include <rockdem/observe/energy_audit.hpp>
#include <rockdem/rockdem.hpp>

#include "support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>

using namespace rockdem;
using rockdem_test::rel;

TEST_CASE("all bonds of a prestressed specimen broken in one step: no energy is created") {
  using M = paper_model;
  lab::specimen_options o;  // 51 mm x 143 mm, about 200 particles
  o.particles = 200;
  o.seed = 3;
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  auto t = lab::make_compression_test<M>(pk.packing, o.width, o.height, {}, {}, {}, 100);
  auto& sim = t.sim;
  observe::energy_audit<M> audit(sim, 1);
  t.rig.set_platen_velocity(sim, 0.1);
  while (t.rig.axial_stress(sim) < 150e6) run(sim, 100, audit);
  t.rig.set_platen_velocity(sim, 0.0);  // hold: the specimen settles under the fixed platens
  run(sim, 5000, audit);
  const observe::energy_balance before = audit.points().back();
  const std::size_t bonds = sim.st.bonds.size();
  const std::uint64_t broken = sim.st.broken;
  const std::size_t logged = sim.st.log.cracks.size();
  REQUIRE(bonds > 300);
  CHECK(before.kinetic < 1e-5 * before.strain);  // at rest

  // Strengths to zero: sigma_c D = 0 breaks every bond not in compression, tau_c D = 0 all.
  sim.law.bond.tensile_strength = 0;
  sim.law.bond.shear_strength = 0;
  const std::uint64_t break_step = sim.st.step;
  run(sim, 1, audit);
  CHECK(sim.st.bonds.empty());
  CHECK(sim.st.broken - broken == bonds);
  REQUIRE(sim.st.log.cracks.size() - logged == bonds);
  for (std::size_t k = logged; k < sim.st.log.cracks.size(); ++k)
    CHECK(sim.st.log.cracks[k].step == break_step);

  double kinetic_max = 0;
  bool finite = true;
  for (int k = 0; k < 20000; ++k) {
    run(sim, 1, audit);
    kinetic_max = std::max(kinetic_max, audit.points().back().kinetic);
    finite = finite && rockdem_test::state_is_finite(sim);
  }
  CHECK(finite);
  const observe::energy_balance& e = audit.points().back();
  const double released = e.crack_release - before.crack_release;
  const double held = e.crack_held - before.crack_held;
  const double formed = e.contact_formation - before.contact_formation;
  const double in_contacts = before.strain - before.strain_bonds;  // contacts and platens
  MESSAGE("stored before: " << before.strain << " J/m (bonds " << before.strain_bonds
                            << "); released by " << bonds << " bonds " << released << " (held "
                            << held << ", eq 15 " << e.crack_eq15 - before.crack_eq15
                            << "); contacts formed loaded " << formed
                            << "; largest kinetic energy after " << kinetic_max << "; residual "
                            << e.residual() - before.residual());
  // No energy created: the motion is bounded by the strain energy stored before the breakage,
  // and by what the contacts hold once the bonds are gone (the platens do no work: fixed).
  CHECK(e.platen_work == before.platen_work);
  CHECK(kinetic_max < before.strain);
  CHECK(kinetic_max <= in_contacts + formed);
  // What the bonds held is what broke: the strain energy of the bonds just before (one step's
  // motion apart), of which eq 15 leaves out the rotational springs.
  CHECK(rel(held, before.strain_bonds) < 1e-3);
  CHECK(e.crack_eq15 - before.crack_eq15 < held);
  // And the whole balance still closes.
  CHECK(std::abs(e.residual() - before.residual()) < 1e-4 * before.strain);
}
