// The paper's central result on a small specimen (section 5.1, Fig 9; conclusions 1-2), as far as
// this size shows it: the same packed rock model with the same Table 2 laws and parameters is
// Class I under axial strain control, and under the radial strain control with rollback (section
// 3.2, Fig 6) the platen backs off after the peak and the axial strain falls back, though faster
// than the control follows (failed_beyond_control, not a followed Class II branch); the pre-peak
// curves of the two controls agree (secant E within 3%). Also the rollback's
// premise: restoring a snapshot and re-running an interval at the same platen rate reproduces the
// first run bit for bit, and the controller's accepted interval carries no trace of the trials
// it rejected.
//
// Specimen and rates (chosen so that this file runs in well under 2 minutes on one core):
//  - the paper's 51 mm x 143 mm rectangle with about 500 particles (radii scaled, r_max/r_min =
//    2 kept: about 15 particles across), every touching pair bonded, Table 2 Case 1 laws;
//  - axial control: the top platen at 0.1 m/s (axial strain rate 0.7 /s);
//  - radial control: target radial strain rate 0.1 /s, rate revised every 1000 steps (about
//    0.18 ms, some 8 P-wave transit times H sqrt(rho / E) of the specimen; the paper's 20000 steps
//    are for a 9457-particle model with a step 3 times shorter), 5% tolerance as in the paper,
//    first trial at 0.1 H / 0.3 m/s (elastic estimate with nu = 0.3);
//  - platen speed limit 10 m/s. With 3 m/s (the paper_ucs default) seed 1 ran away at the
//    peak: in one shortest interval (125 steps) the stress fell from 337 to 166 MPa and the
//    radial strain overshot its target by 46% with the platen backing off at the limit; the
//    controller accepted that interval out of tolerance and the "Class II" retreat was only 7.5%.
//    At 10 m/s the platen can withdraw 0.16% of the height in 125 steps, and seeds 1-6 all stay
//    in tolerance through the snap-back;
//  - both stop once the stress has fallen below 70% of its peak with 2% of the bonds broken.
//    Under radial control a 500-particle specimen snaps back, then reloads to a second peak if
//    the run goes on; 70% ends the run after the first snap-back, which is enough for Fig 1.
// Measured on seeds 1-6 with these settings (GCC, -O3, one core): the axial runs are Class I
// with no retreat of the axial strain at all; in the radial runs the axial strain falls back
// 13-156% of its peak value (more than 100% once the specimen was unloaded completely), but none
// is a followed branch (measure::classify: failed_beyond_control): seeds 2, 3, 5 and 6 have 0-3
// recorded points between 95% of the peak and the stop, the stress falling by 38-99% of the peak
// between two points; seed 4 has 13 points and 2 control intervals down to its stop at 70%;
// seed 1 hovers at 85-93% of the peak for 92 points, reloading by 7% of it, then falls by 82% of
// the peak between two points. Secant E of the two controls within 0.9% of each other (3%
// allowed). With the target rate doubled (0.2 /s) the radial peak fell up
// to 17% below the axial one (seed 4) and E differed by 2.5%, so 0.1 /s is kept.
#include <rockdem/control/axial_strain.hpp>
#include <rockdem/control/rollback.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/rockdem.hpp>

#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using namespace rockdem;
using M = paper_model;
using test_type = lab::compression_test<M>;

constexpr std::size_t particles = 500;
constexpr double axial_velocity = 0.1;       // m/s
constexpr double radial_rate = 0.1;          // 1/s, d(-radial strain)/dt
constexpr std::uint64_t interval = 1000;     // steps between rate revisions
constexpr double tolerance = 0.05;           // paper: 5%
constexpr double max_velocity = 10.0;        // m/s, platen speed limit, both directions
constexpr std::uint64_t record_every = 125;  // divides every interval length (1000 .. 125)

lab::specimen_options specimen_of(std::uint64_t seed) {
  lab::specimen_options o;  // the paper's 51 mm x 143 mm
  o.particles = particles;
  o.seed = seed;
  return o;
}

test_type make_test(const lab::specimen_options& o) {
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  const laws<M> law;  // Table 2, Case 1 (the library's defaults, checked below)
  CHECK(law.bond.youngs_modulus == 146e9);
  CHECK(law.bond.tensile_strength == 60e6);
  CHECK(law.bond.shear_strength == 245e6);
  CHECK(law.contact.friction == 0.5);
  return lab::make_compression_test<M>(pk.packing, o.width, o.height, law, settings{}, {},
                                       record_every);
}

lab::stop_options stop_rule() {
  lab::stop_options s;
  s.post_peak_fraction = 0.7;
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct outcome {
  std::vector<measure::curve_point> curve;
  measure::elastic_constants elastic;
  measure::behaviour kind{};
  measure::post_peak_fall fall;  ///< what `kind` was read from
  lab::stop_reason why{};
  double ucs = 0, seconds = 0;
  std::uint64_t steps = 0, intervals = 0, reruns = 0, rerun_steps = 0, misses = 0;
  double max_error = 0;           ///< controller's largest accepted relative error
  std::uint64_t off_target = 0;   ///< intervals ending more than 5% off the target (our count)
  double worst_in_tolerance = 0;  ///< our largest relative error among the others
};

outcome finish(const test_type& t, lab::stop_reason why, double seconds) {
  outcome o;
  o.curve = t.rig.curve;
  o.why = why;
  o.seconds = seconds;
  o.ucs = o.curve[measure::peak_index(o.curve)].axial_stress;
  o.elastic = measure::secant_moduli(o.curve);
  o.fall = measure::describe_fall(o.curve, {}, t.rig.interval_log);
  o.kind = measure::classify(o.fall);
  o.steps = t.sim.st.step;
  o.intervals = t.rig.intervals;
  o.reruns = t.rig.reruns;
  o.rerun_steps = t.rig.rerun_steps;
  return o;
}

outcome run_axial(std::uint64_t seed) {
  test_type t = make_test(specimen_of(seed));
  control::axial_strain c;
  c.velocity = axial_velocity;
  c.interval = interval;
  const auto t0 = std::chrono::steady_clock::now();
  const auto why = lab::run_compression(t, c, stop_rule(), [](const auto&, const auto&) {});
  return finish(t, why, seconds_since(t0));
}

outcome run_radial(std::uint64_t seed) {
  const auto o = specimen_of(seed);
  test_type t = make_test(o);
  control::rollback<> c;
  c.rate = radial_rate;
  c.interval = interval;
  c.tolerance = tolerance;
  c.max_velocity = max_velocity;
  c.initial_velocity = radial_rate * o.height / 0.3;
  // After every accepted interval: the radial strain against the target rate * t (the run
  // starts at t = 0 with zero radial strain), measured here from the gauges, not from the
  // controller.
  std::uint64_t off = 0;
  double worst = 0;
  const auto watch = [&](const simulation<M>& s, const lab::rig<M>& r) {
    const double target = radial_rate * s.st.time;
    const double err = std::abs(-r.radial_strain(s) - target) / target;
    if (err > tolerance * (1 + 1e-9))
      ++off;
    else
      worst = std::max(worst, err);
  };
  const auto t0 = std::chrono::steady_clock::now();
  const auto why = lab::run_compression(t, c, stop_rule(), watch);
  outcome out = finish(t, why, seconds_since(t0));
  out.misses = c.misses;
  out.max_error = c.max_error;
  out.off_target = off;
  out.worst_in_tolerance = worst;
  return out;
}

// ---- exact state comparison --------------------------------------------------------------------

void check_same_state(const state<M>& a, const state<M>& b) {
  CHECK(a.step == b.step);
  CHECK(a.time == b.time);
  CHECK(a.rebuilds == b.rebuilds);
  CHECK(a.broken == b.broken);
  CHECK(a.particles == b.particles);  // positions, velocities, radii, masses, rotations
  CHECK(a.x_at_rebuild == b.x_at_rebuild);
  CHECK(a.wall_at_rebuild == b.wall_at_rebuild);
  CHECK(a.log == b.log);  // every crack: time, place, mode, stresses, energy
  REQUIRE(a.bonds.size() == b.bonds.size());
  std::size_t bond_diff = 0;
  for (std::size_t k = 0; k < a.bonds.size(); ++k) {
    const auto &p = a.bonds[k], &q = b.bonds[k];
    if (!(p.a == q.a && p.b == q.b && p.s.kn == q.s.kn && p.s.diameter == q.s.diameter &&
          p.s.d0 == q.s.d0 && p.s.fs == q.s.fs && p.s.m == q.s.m && p.c == q.c))
      ++bond_diff;
  }
  CHECK(bond_diff == 0);
  REQUIRE(a.contacts.size() == b.contacts.size());
  std::size_t contact_diff = 0;
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const auto &p = a.contacts[k], &q = b.contacts[k];
    if (!(p.a == q.a && p.b == q.b && p.s.beta == q.s.beta &&
          p.s.tangential.fs == q.s.tangential.fs))
      ++contact_diff;
  }
  CHECK(contact_diff == 0);
  REQUIRE(a.wall_contacts.size() == b.wall_contacts.size());
  std::size_t wall_diff = 0;
  for (std::size_t k = 0; k < a.wall_contacts.size(); ++k) {
    const auto &p = a.wall_contacts[k], &q = b.wall_contacts[k];
    if (!(p.wall == q.wall && p.p == q.p && p.s.alpha == q.s.alpha && p.s.beta == q.s.beta &&
          p.s.tangential.fs == q.s.tangential.fs))
      ++wall_diff;
  }
  CHECK(wall_diff == 0);
  REQUIRE(a.walls.size() == b.walls.size());
  for (std::size_t k = 0; k < a.walls.size(); ++k) {
    CHECK(a.walls[k].point == b.walls[k].point);
    CHECK(a.walls[k].velocity == b.walls[k].velocity);
    CHECK(a.walls[k].force == b.walls[k].force);
  }
}

void check_same_curve(const std::vector<measure::curve_point>& a,
                      const std::vector<measure::curve_point>& b) {
  REQUIRE(a.size() == b.size());
  std::size_t diff = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto &p = a[k], &q = b[k];
    if (!(p.step == q.step && p.time == q.time && p.axial_strain == q.axial_strain &&
          p.radial_strain == q.radial_strain && p.axial_stress == q.axial_stress &&
          p.platen_velocity == q.platen_velocity &&
          p.platen_displacement == q.platen_displacement && p.tensile_cracks == q.tensile_cracks &&
          p.shear_cracks == q.shear_cracks && p.ae_energy == q.ae_energy))
      ++diff;
  }
  CHECK(diff == 0);
}

// Load under axial control until the stress passes `stress` (Pa): cracking is then under way.
void preload(test_type& t, double stress) {
  control::axial_strain c;
  c.velocity = axial_velocity;
  c.interval = 250;
  c.start(t.sim, t.rig);
  while (t.rig.axial_stress(t.sim) < stress) {
    c.advance(t.sim, t.rig);
    REQUIRE(t.sim.st.step < 200'000);
  }
}

}  // namespace

TEST_CASE(
    "same specimen, same laws: axial control is Class I, under the radial rollback control the "
    "axial strain falls back faster than the control follows") {
  for (std::uint64_t seed : {1u, 2u}) {
    CAPTURE(seed);
    const outcome ax = run_axial(seed);
    const outcome rad = run_radial(seed);
    const auto& ca = ax.curve;
    const auto& cr = rad.curve;
    const std::size_t ia = measure::peak_index(ca), ir = measure::peak_index(cr);
    MESSAGE("seed " << seed << ", " << particles << " particles requested");
    MESSAGE("axial control:  UCS " << ax.ucs / 1e6 << " MPa, E " << ax.elastic.youngs_modulus / 1e9
                                   << " GPa, nu " << ax.elastic.poissons_ratio << ", "
                                   << std::string(measure::to_string(ax.kind)) << ", " << ax.steps
                                   << " steps, " << ax.seconds << " s, stop "
                                   << std::string(lab::to_string(ax.why)));
    MESSAGE("radial control: UCS "
            << rad.ucs / 1e6 << " MPa, E " << rad.elastic.youngs_modulus / 1e9 << " GPa, nu "
            << rad.elastic.poissons_ratio << ", " << std::string(measure::to_string(rad.kind))
            << ", " << rad.steps << " steps, " << rad.seconds << " s, stop "
            << std::string(lab::to_string(rad.why)));
    MESSAGE("rollback: " << rad.intervals << " intervals accepted, " << rad.reruns
                         << " reruns costing " << rad.rerun_steps << " steps ("
                         << 100.0 * rad.rerun_steps / rad.steps << "% on top of the " << rad.steps
                         << " kept), " << rad.misses
                         << " accepted out of tolerance; largest error of the others "
                         << 100 * rad.worst_in_tolerance
                         << "% (controller's own: " << 100 * rad.max_error << "%)");
    MESSAGE("axial strain at the peak / lowest after it with the stress below 95%: radial control "
            << 100 * cr[ir].axial_strain << "% / " <<
            [&] {
              double m = cr[ir].axial_strain;
              for (std::size_t i = ir; i < cr.size(); ++i)
                if (cr[i].axial_stress < 0.95 * cr[ir].axial_stress)
                  m = std::min(m, cr[i].axial_strain);
              return 100 * m;
            }()
            << "%");
    MESSAGE("radial control's fall from 95% of the peak to the stop: "
            << rad.fall.points << " recorded points (" << rad.fall.end - rad.fall.first
            << " in all), " << rad.fall.intervals << " accepted intervals ending in it ("
            << rad.fall.intervals_out_of_tolerance << " out of tolerance), largest reloading "
            << 100 * rad.fall.max_rise << "% of the peak, axial strain retreat "
            << 100 * rad.fall.retreat << "% of its peak value");

    // Both runs found a peak and went well past it (not stopped by the strain or step limit).
    CHECK(ax.why == lab::stop_reason::post_peak);
    CHECK(rad.why == lab::stop_reason::post_peak);

    // Class I: after the peak the axial strain keeps growing (Fig 9a) -- checked here directly:
    // no point after the peak lies below the peak strain by more than 2% of it.
    CHECK(ax.kind == measure::behaviour::class_I);
    double min_after_axial = ca[ia].axial_strain;
    for (std::size_t i = ia; i < ca.size(); ++i)
      min_after_axial = std::min(min_after_axial, ca[i].axial_strain);
    CHECK(min_after_axial > 0.98 * ca[ia].axial_strain);
    CHECK(ca.back().axial_strain > ca[ia].axial_strain);

    // After the peak the axial strain falls back while the stress falls (as on Fig 9b, OABDE of
    // Fig 1): a point with the stress below 80% of the peak and the axial strain 10% or more
    // below the peak strain. But the fall outruns the control at this size (the file comment):
    // not a followed Class II branch.
    CHECK(rad.kind == measure::behaviour::failed_beyond_control);
    CHECK(rad.fall.retreat > 0.1);
    bool bent_back = false;
    for (std::size_t i = ir; i < cr.size(); ++i)
      bent_back |= cr[i].axial_stress < 0.8 * cr[ir].axial_stress &&
                   cr[i].axial_strain < 0.9 * cr[ir].axial_strain;
    CHECK(bent_back);
    // The platen did back off (negative loading speed) to get there.
    double slowest = INFINITY;
    for (std::size_t i = ir; i < cr.size(); ++i) slowest = std::min(slowest, cr[i].platen_velocity);
    CHECK(slowest < 0);
    // The radial strain was held on its ramp: every interval the controller accepted in
    // tolerance ended within 5% of the target, the others are the controller's own count.
    CHECK(rad.off_target <= rad.misses);
    CHECK(rad.worst_in_tolerance <= tolerance * (1 + 1e-9));
    CHECK(rad.misses <= 5);

    // Same pre-peak behaviour (conclusion 2): secant E within 3%.
    const double dE = std::abs(rad.elastic.youngs_modulus - ax.elastic.youngs_modulus) /
                      ax.elastic.youngs_modulus;
    MESSAGE("secant E: axial " << ax.elastic.youngs_modulus / 1e9 << " GPa, radial "
                               << rad.elastic.youngs_modulus / 1e9 << " GPa, difference "
                               << 100 * dE << "%");
    CHECK(dE < 0.03);
  }
}

TEST_CASE("snapshot and restore: re-running an interval at the same rate is bit-identical") {
  test_type t = make_test(specimen_of(1));
  preload(t, 150e6);  // beyond the onset of cracking (about 100 MPa), below the peak (~340 MPa)
  const auto saved = snapshot(t.sim);
  const std::size_t points = t.rig.curve.size();
  // 10000 steps at 0.1 m/s: 0.18 mm of platen travel, more than half the Verlet skin (0.2 mean
  // radii), so the neighbour lists are rebuilt inside the interval; the stress rises to ~280 MPa.
  const std::uint64_t n = 10000;
  const double v = 0.1;

  t.rig.set_platen_velocity(t.sim, v);
  t.rig.advance(t.sim, n);
  const state<M> first = t.sim.st;
  const auto first_curve = t.rig.curve;
  // The interval exercises everything a restore must bring back: bonds broke (crack log and
  // bond list changed), the neighbour lists were rebuilt, contacts carry friction history.
  REQUIRE(first.broken > saved.broken);
  REQUIRE(first.log.cracks.size() > saved.log.cracks.size());
  REQUIRE(first.rebuilds > saved.rebuilds);
  std::size_t sliding = 0;
  for (const auto& c : first.contacts) sliding += c.s.tangential.fs != 0;
  REQUIRE(sliding > 0);
  MESSAGE("interval of " << n << " steps from step " << saved.step << ": "
                         << first.broken - saved.broken << " bonds broke, "
                         << first.rebuilds - saved.rebuilds << " rebuilds, " << sliding
                         << " contacts with tangential force");

  restore(t.sim, saved);
  t.rig.truncate(points);
  check_same_state(t.sim.st, saved);
  t.rig.set_platen_velocity(t.sim, v);
  t.rig.advance(t.sim, n);
  check_same_state(t.sim.st, first);
  check_same_curve(t.rig.curve, first_curve);

  // A different rate gives a different state (the comparison above can tell states apart).
  restore(t.sim, saved);
  t.rig.truncate(points);
  t.rig.set_platen_velocity(t.sim, v * (1 + 1e-12));
  t.rig.advance(t.sim, n);
  CHECK_FALSE(t.sim.st.particles == first.particles);
}

TEST_CASE("rollback: the accepted interval carries no trace of the rejected trials") {
  const auto o = specimen_of(2);
  test_type t = make_test(o);
  preload(t, 150e6);
  control::rollback<> c;
  c.rate = radial_rate;
  c.interval = interval;
  c.tolerance = tolerance;
  c.max_velocity = max_velocity;
  c.initial_velocity = 0.02;  // deliberately off: the first trials miss and are rolled back
  c.start(t.sim, t.rig);
  std::uint64_t total_reruns = 0, total_rerun_steps = 0;
  for (int k = 0; k < 5; ++k) {
    CAPTURE(k);
    const state<M> before = t.sim.st;
    const lab::rig<M> rig_before = t.rig;
    c.advance(t.sim, t.rig);
    const std::uint64_t reruns = t.rig.reruns - rig_before.reruns;
    const std::uint64_t rerun_steps = t.rig.rerun_steps - rig_before.rerun_steps;
    const std::uint64_t steps = t.sim.st.step - before.step;
    total_reruns += reruns;
    total_rerun_steps += rerun_steps;
    MESSAGE("interval " << k << ": " << steps << " steps accepted at " << c.velocity
                        << " m/s after " << reruns << " reruns (" << rerun_steps << " steps)");
    CHECK(t.rig.intervals == rig_before.intervals + 1);
    CHECK(t.rig.platen_velocity(t.sim) == c.velocity);
    // The rig logs the accepted interval (and only it): its end, and its end error in tolerance.
    REQUIRE(t.rig.interval_log.size() == rig_before.interval_log.size() + 1);
    const auto& logged = t.rig.interval_log.back();
    CHECK(logged.end_step == t.sim.st.step);
    CHECK(logged.out_of_tolerance == 0);
    CHECK(logged.error <= tolerance * (1 + 1e-12));
    CHECK(logged.error <= c.max_error);

    // Replay the accepted interval from the saved state with the accepted rate, no rollback.
    simulation<M> replay = t.sim;
    restore(replay, before);
    lab::rig<M> rig2 = rig_before;
    rig2.set_platen_velocity(replay, c.velocity);
    rig2.advance(replay, steps);
    check_same_state(replay.st, t.sim.st);
    check_same_curve(rig2.curve, t.rig.curve);
  }
  MESSAGE("5 intervals: " << total_reruns << " reruns, " << total_rerun_steps << " rerun steps");
  CHECK(total_reruns > 0);  // there was something to leave a trace
}
