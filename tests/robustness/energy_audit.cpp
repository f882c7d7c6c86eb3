// The energy audit (observe/energy_audit.hpp): the platens' work against the stored strain
// energy, the kinetic energy, the dashpot and friction dissipation and the energy of the broken
// bonds, every term from its own forces and motions.
//
// - A linear bonded pair (normal spring only) is the case where leapfrog's centred kinetic energy
//   plus the strain energy is exactly invariant: undamped, with semi-implicit and with explicit
//   dashpots the balance closes to rounding, which tests the dashpot terms as the integrator
//   applies them (own velocity at 2 v(n+1/2) - v(n-1/2), the other's at v(n-1/2)).
// - A small UCS specimen under axial control through its peak and its collapse: the residual
//   within 1% of the platen work at every output step (the target), the crack release
//   split into the crack log's eq 15 energy and the rotational spring's part eq 15 omits.
// - Rollback: restoring a snapshot and calling the audit again rewinds it; a re-run reproduces
//   the balance exactly, a re-run at another rate equals a fresh audit of that path, and the
//   paper's radial strain control (lab/observed.hpp) keeps the balance within 1% through its
//   reruns.
// - run_paper_ucs with loading_options::energy_audit: the audit changes nothing in the run, and
//   its report is the summary.json "energy_audit" object.
#include <rockdem/control/rollback.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/lab/observed.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/summary.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/observe/energy_audit.hpp>
#include <rockdem/rockdem.hpp>

#include "support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace {

using namespace rockdem;
using rockdem_test::rel;

template <class Damper>
using pair_model = model<bond::timoshenko_beam, contact::none, Damper>;

// A bonded pair of radii 0.5 and 0.4 mm moving apart along its axis (normal spring only) or with
// a transverse velocity and spins as well (shear and rotational springs, the frame turning). No
// net momentum: all of its energy is in the vibration.
template <class M>
simulation<M> moving_pair(bool transverse) {
  laws<M> law;
  law.bond.tensile_strength = 1e30;  // unbreakable
  law.bond.shear_strength = 1e30;
  auto sim = make_simulation<M>(rockdem_test::pair_input(0.5e-3, 0.4e-3, 0.9e-3), {}, law, {});
  auto& p = sim.st.particles;
  const double ratio = p.mass(1) / p.mass(0);
  p.v[1] = vec2(0.5, transverse ? -0.2 : 0.0);
  p.v[0] = -ratio * p.v[1];
  if (transverse) p.rot.omega = {2000.0, -3500.0};
  return sim;
}

template <class M>
double pair_residual(bool transverse, observe::energy_balance& last, double& drift) {
  auto sim = moving_pair<M>(transverse);
  observe::energy_audit<M> audit(sim, 1);
  double worst = 0;
  run(sim, 20000, [&](const simulation<M>& s) {
    audit(s);
    worst = std::max(worst, std::abs(audit.points().back().residual()));
  });
  last = audit.points().back();
  // Kinetic energy of the centre of mass (started at rest).
  const auto& p = sim.st.particles;
  const vec2 P = rockdem_test::linear_momentum(sim);
  drift = 0.5 * P.squaredNorm() / (p.mass(0) + p.mass(1));
  return worst / last.initial;
}

lab::compression_test<paper_model> small_ucs(std::size_t particles, std::uint64_t seed,
                                             std::uint64_t record_every) {
  lab::specimen_options o;  // the paper's 51 mm x 143 mm
  o.particles = particles;
  o.seed = seed;
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  return lab::make_compression_test<paper_model>(pk.packing, o.width, o.height, {}, {}, {},
                                                 record_every);
}

}  // namespace

TEST_CASE_TEMPLATE("a linear bonded pair: the balance closes to rounding", Damper, damping::none,
                   damping::critical_viscous<>,
                   damping::critical_viscous<damping::explicit_forward>) {
  using M = pair_model<Damper>;
  observe::energy_balance e;
  double drift = 0;
  const double worst = pair_residual<M>(false, e, drift);
  MESSAGE("pair along its axis: largest |residual| / E0 = "
          << worst << ", damping " << e.damping << " of E0 " << e.initial
          << "; kinetic energy of the centre of mass at the end " << drift);
  CHECK(e.initial > 0);
  // Rounding: the stretch d - d0 (about 1e-7 m) is a difference of centre distances near 1e-3 m.
  CHECK(worst < 1e-8);
  CHECK(e.platen_work == 0);
  CHECK(e.friction == 0);
  CHECK(e.crack_release == 0);
  if constexpr (Damper::viscous) {
    // Critically damped: the vibration is gone, dissipated by the dashpots. What is left moves
    // with the centre of mass: the semi-implicit dashpots (own velocity implicit, the other's
    // explicit) do not conserve the momentum of unequal masses, and the pair, released at zero
    // momentum, drifts off (reported, not required).
    CHECK(e.strain + e.kinetic - drift < 1e-6 * e.initial);
    CHECK(rel(e.damping + drift, e.initial) < 1e-6);
    if constexpr (!M::implicit_damping) CHECK(drift < 1e-20 * e.initial);
  } else {
    CHECK(e.damping == 0);
  }

  // Shear and rotation too: the springs turn with the bond (rate form, objective), which is no
  // longer a quadratic potential in x; undamped, the balance closes to the step's truncation.
  const double worst_t = pair_residual<M>(true, e, drift);
  MESSAGE("pair with shear and spin: largest |residual| / E0 = " << worst_t);
  CHECK(worst_t < 1e-3);
}

TEST_CASE("a small UCS specimen: the balance within 1% of the platen work at every output step") {
  using M = paper_model;
  auto t = small_ucs(300, 1, 100);
  auto& sim = t.sim;
  observe::energy_audit<M> audit(sim, 100);
  t.rig.set_platen_velocity(sim, 0.1);  // axial control, 0.1 m/s (Class I)
  double peak = 0, strain_at_peak = 0;
  observe::energy_balance half_peak{};  // the first level past half the peak stress, pre-peak
  bool collapsed = false;
  while (sim.st.step < 80000 && !collapsed) {
    run(sim, 500, audit);
    const double s = t.rig.axial_stress(sim);
    if (s > peak) peak = s, strain_at_peak = audit.points().back().strain;
    if (half_peak.step == 0 && s > 100e6) half_peak = audit.points().back();
    collapsed = peak > 100e6 && s < 0.4 * peak;
  }
  REQUIRE(collapsed);
  const observe::energy_audit_report r = audit.report();
  const auto& e = r.last;
  MESSAGE("UCS 300 particles, " << sim.st.step << " steps, peak " << peak / 1e6
                                << " MPa: W = " << e.platen_work << " J/m, U = " << e.strain
                                << ", K = " << e.kinetic << ", D = " << e.damping
                                << ", F = " << e.friction << ", R = " << e.crack_release
                                << " (held " << e.crack_held << ", eq 15 " << e.crack_eq15
                                << "), C = " << e.contact_formation
                                << ", S = " << e.stiffness_change << "; residual " << e.residual()
                                << " (" << e.relative_residual() << " of W); max over " << r.points
                                << " output steps " << r.max_relative_residual << " at step "
                                << r.max_residual_step << "; W from the forces the particles felt "
                                << e.platen_work_felt);
  CHECK(r.max_relative_residual < 0.01);
  CHECK(e.relative_residual() < 1e-3);
  // The largest relative residual comes early, when W is small, and it is the platens' reaction:
  // wall.force takes the platen dashpots at v(n+1/2) - V while the particles received them at
  // 2 v(n+1/2) - v(n-1/2) - V (semi-implicit); with the force the particles felt it vanishes.
  const auto worst = std::find_if(audit.points().begin(), audit.points().end(),
                                  [&](const auto& b) { return b.step == r.max_residual_step; });
  REQUIRE(worst != audit.points().end());
  const double lag = worst->platen_work - worst->platen_work_felt;
  MESSAGE("at step " << worst->step << ": residual " << worst->residual()
                     << " J/m, W - W_felt = " << lag);
  CHECK(std::abs(worst->residual() - lag) < 0.05 * std::abs(worst->residual()));
  // Physics of the run. Before the peak the work is stored, hardly any is dissipated or moves.
  CHECK(half_peak.strain > 0.9 * half_peak.platen_work);
  CHECK(half_peak.kinetic < 1e-3 * half_peak.platen_work);
  // After the collapse most of the work is gone: to the dashpots, to sliding and to cracks.
  CHECK(e.strain < 0.8 * strain_at_peak);
  CHECK(e.damping > 0);
  CHECK(e.friction > 0);
  CHECK(e.crack_release > 0);
  // The crack log's eq 15 energy is the broken bonds' normal and shear springs; the audit adds
  // their rotational springs, which eq 15 leaves out.
  double logged = 0;  // the crack log's energy up to the last recorded level
  for (const auto& c : sim.st.log.cracks)
    if (c.step <= e.step) logged += c.energy;
  CHECK(rel(e.crack_eq15, logged) < 1e-12);
  CHECK(e.crack_held > e.crack_eq15);
  CHECK(rel(e.crack_release, e.crack_held) < 0.05);
}

TEST_CASE("rollback: the audit rewinds with the state") {
  using M = paper_model;
  auto t = small_ucs(200, 2, 50);
  auto& sim = t.sim;
  observe::energy_audit<M> audit(sim, 50);
  t.rig.set_platen_velocity(sim, 0.2);
  run(sim, 3000, audit);
  const state<M> saved = snapshot(sim);
  const auto audit_at_save = audit;
  const auto sim_at_save = sim;

  run(sim, 1500, audit);
  const observe::energy_balance first = audit.points().back();
  restore(sim, saved);
  audit(sim);  // sees the step go back
  CHECK(audit.rewinds() == 1);
  run(sim, 1500, audit);
  const observe::energy_balance again = audit.points().back();
  // The same path again: every sum bit for bit.
  CHECK(again.step == first.step);
  CHECK(again.platen_work == first.platen_work);
  CHECK(again.damping == first.damping);
  CHECK(again.friction == first.friction);
  CHECK(again.strain == first.strain);
  CHECK(again.kinetic == first.kinetic);

  // Another rate from the snapshot: the rewound audit equals a fresh copy taken at the snapshot.
  restore(sim, saved);
  audit(sim);
  t.rig.set_platen_velocity(sim, -0.1);
  run(sim, 1500, audit);
  auto other = sim_at_save;
  auto other_audit = audit_at_save;
  other.st.walls[t.rig.top].velocity = sim.st.walls[t.rig.top].velocity;
  run(other, 1500, other_audit);
  const auto& a = audit.points().back();
  const auto& b = other_audit.points().back();
  CHECK(a.step == b.step);
  CHECK(rel(a.platen_work, b.platen_work) < 1e-12);
  CHECK(rel(a.damping, b.damping) < 1e-12);
  CHECK(a.strain == b.strain);
  CHECK(std::abs(a.residual() - b.residual()) < 1e-9 * a.strain);
  CHECK(audit.points().size() == other_audit.points().size());

  // Going back further than it keeps is refused by name, and so are steps it did not see.
  auto short_memory = observe::energy_audit<M>(sim_at_save, 50, 100);
  auto ahead = sim_at_save;
  run(ahead, 100, short_memory);
  const auto mid = ahead;
  run(ahead, 200, short_memory);
  CHECK_THROWS_WITH_AS(short_memory(mid), doctest::Contains("max_rewind = 100"), parameter_error);
  auto skipped = sim;
  run(skipped, 2);
  CHECK_THROWS_WITH_AS(audit(skipped), doctest::Contains("steps were taken without the audit"),
                       parameter_error);
}

TEST_CASE("the paper's radial strain control with rollback: the audit follows every rerun") {
  using M = paper_model;
  auto t = small_ucs(300, 1, 125);
  observe::energy_audit<M> audit(t.sim, 125);
  control::rollback<> c;
  c.rate = 0.1;  // 1/s
  c.interval = 1000;
  c.tolerance = 0.01;  // tight: some intervals are re-run
  c.max_velocity = 10;
  c.initial_velocity = 0.1 * 0.143 / 0.3;
  lab::observed_controller oc{c, audit};
  oc.start(t.sim, t.rig);
  while (t.sim.st.step < 20000) oc.advance(t.sim, t.rig);
  const observe::energy_audit_report r = audit.report();
  MESSAGE("radial control, " << t.rig.intervals << " intervals, " << t.rig.reruns
                             << " reruns, audit rewinds " << r.rewinds
                             << "; W = " << r.last.platen_work << " J/m, residual "
                             << r.last.relative_residual() << " of W, max "
                             << r.max_relative_residual);
  CHECK(t.rig.reruns > 0);
  CHECK(r.rewinds == t.rig.reruns);  // each rerun starts from a restored state
  CHECK(r.last.step % 125 == 0);
  CHECK(r.last.step < t.sim.st.step);
  CHECK(r.last.step + 125 >= t.sim.st.step);
  CHECK(r.max_relative_residual < 0.01);
  // The recorded levels are the accepted path only: one per 125 steps, none of a rejected trial.
  for (std::size_t k = 1; k < audit.points().size(); ++k)
    CHECK(audit.points()[k].step == audit.points()[k - 1].step + 125);
}

TEST_CASE("run_paper_ucs with energy_audit = 1: the same run, its balance in summary.json") {
  lab::paper_parameters p;
  p.particles = 120;
  lab::loading_options l;
  l.control = "axial";
  l.record_every = 100;
  const auto nothing = [](const auto&, const auto&) {};
  const lab::ucs_outcome plain = lab::run_paper_ucs(p, l, false, nothing);
  l.energy_audit = 1;
  const lab::ucs_outcome audited = lab::run_paper_ucs(p, l, false, nothing);
  CHECK(!plain.energy_audit);
  REQUIRE(audited.energy_audit);
  // An observer only: bit for bit the same curve.
  REQUIRE(audited.test.rig.curve.size() == plain.test.rig.curve.size());
  for (std::size_t k = 0; k < plain.test.rig.curve.size(); ++k)
    CHECK(audited.test.rig.curve[k].axial_stress == plain.test.rig.curve[k].axial_stress);
  const observe::energy_audit_report& r = *audited.energy_audit;
  MESSAGE("run_paper_ucs, " << audited.test.sim.st.step << " steps: residual "
                            << r.last.relative_residual() << " of W, max "
                            << r.max_relative_residual);
  CHECK(r.last.step + l.record_every >= audited.test.sim.st.step);
  CHECK(r.max_relative_residual < 0.01);
  io::json j = io::json::object();
  lab::summarize_energy_audit(j, r);
  const std::string text = io::json_text(j);
  for (const char* key :
       {"\"energy_audit\"", "\"platen_work_J\"", "\"strain_J\"", "\"kinetic_J\"", "\"damping_J\"",
        "\"friction_J\"", "\"crack_release_J\"", "\"max_relative_residual\""})
    CHECK(text.find(key) != std::string::npos);
  // The text reads back as the very numbers of the report.
  const io::json back = io::json::parse(text).at("energy_audit");
  CHECK(back.at("platen_work_J").get<double>() == r.last.platen_work);
  CHECK(back.at("max_relative_residual").get<double>() == r.max_relative_residual);
  CHECK(back.at("max_residual_step").get<std::uint64_t>() == r.max_residual_step);
}
