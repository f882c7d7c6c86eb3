// Snap-back under the paper's radial strain control with rollback (section 3.2, Fig 6;
// control/rollback.hpp) on a small specimen, with a tight tolerance.
//
// - At 0.5% (ten times tighter than the paper's 5%) the controller holds the radial strain on
//   its ramp through the peak and the snap-back: every accepted interval within the tolerance
//   (at most a couple taken as the best of their shortest trials), the platen rate reversing
//   only a few times (no oscillation), the platen backing off so that the axial strain falls
//   back, and the run reaches its post-peak stop within a step budget (no stall). The stress
//   itself falls from the peak to nothing within one recorded interval (125 steps), with the
//   platen backing off at its 10 m/s limit: the curve shows no followed Class II branch, and
//   measure::classify says failed_beyond_control.
// - At an impossible 0.01% with two trials per interval and two misses allowed, the run ends
//   at once with control_error naming the limits (max_misses, the trials, the tolerance) and
//   what to raise.
#include <rockdem/control/rollback.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/measure/curve.hpp>
#include <rockdem/rockdem.hpp>

#include <doctest/doctest.h>

#include <cstdint>
#include <string>
#include <vector>

namespace {

using namespace rockdem;
using M = paper_model;

lab::compression_test<M> small_test() {
  lab::specimen_options o;  // the paper's 51 mm x 143 mm, about 200 particles
  o.particles = 200;
  o.seed = 1;
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  return lab::make_compression_test<M>(pk.packing, o.width, o.height, {}, {}, {}, 125);
}

control::rollback<> radial(double tolerance) {
  control::rollback<> c;
  c.rate = 0.1;  // 1/s
  c.interval = 1000;
  c.tolerance = tolerance;
  c.max_velocity = 10;
  c.initial_velocity = 0.1 * 0.143 / 0.3;  // elastic guess with nu = 0.3
  return c;
}

}  // namespace

TEST_CASE(
    "snap-back at a 0.5% tolerance: the controller follows, neither oscillating nor stalling") {
  auto t = small_test();
  auto c = radial(0.005);
  lab::stop_options stop;
  stop.post_peak_fraction = 0.7;
  stop.max_steps = 60000;  // the run takes about 25000: more would be a stall
  std::vector<double> velocity;
  const lab::stop_reason why = lab::run_compression(
      t, c, stop, [&](const auto& s, const auto& r) { velocity.push_back(r.platen_velocity(s)); });
  int reversals = 0;
  for (std::size_t k = 1; k < velocity.size(); ++k)
    reversals += (velocity[k] > 0) != (velocity[k - 1] > 0);
  const measure::post_peak_fall fall = measure::describe_fall(t.rig.curve, {}, t.rig.interval_log);
  const measure::behaviour b = measure::classify(fall);
  MESSAGE("fall from 95% of the peak to the stop: "
          << fall.points << " recorded points, " << fall.intervals << " intervals, largest drop "
          << 100 * fall.max_drop << "%, largest rise " << 100 * fall.max_rise << "% of the peak");
  MESSAGE("0.5% tolerance: " << std::string(lab::to_string(why)) << " after " << t.sim.st.step
                             << " steps, " << t.rig.intervals << " intervals, " << t.rig.reruns
                             << " reruns, " << c.misses
                             << " accepted out of tolerance, largest accepted error " << c.max_error
                             << ", " << reversals << " platen reversals, "
                             << std::string(measure::to_string(b)));
  CHECK(why == lab::stop_reason::post_peak);
  // It did snap back (the axial strain fell back), but faster than the control: no point
  // recorded between 95% and 50% of the peak.
  CHECK(b == measure::behaviour::failed_beyond_control);
  CHECK(fall.retreat > 0.02);
  CHECK(fall.points == 0);
  CHECK(c.max_error <= 0.005);
  CHECK(c.misses <= 2);
  CHECK(t.rig.reruns > 0);
  CHECK(reversals <= 10);
  CHECK(reversals >= 1);  // the platen backed off after the peak
}

TEST_CASE("an impossible tolerance ends the run with a message naming the limits") {
  auto t = small_test();
  auto c = radial(1e-4);
  c.max_reruns = 2;
  c.max_misses = 2;
  std::string error;
  try {
    lab::run_compression(t, c, lab::stop_options{}, [](const auto&, const auto&) {});
  } catch (const control::control_error& e) {
    error = e.what();
  }
  MESSAGE(error);
  CHECK(error.find("within 0.01%") != std::string::npos);
  CHECK(error.find("(2 trials each)") != std::string::npos);
  CHECK(error.find("(max_misses 2)") != std::string::npos);
  CHECK(error.find("raise max_velocity, max_reruns, max_misses or tolerance") != std::string::npos);
  CHECK(c.misses == 3);         // the third miss is the one over the limit
  CHECK(t.sim.st.step < 2000);  // and it ends at once
  // Without accepting best trials, the first interval that misses ends it.
  auto t2 = small_test();
  auto strict = radial(1e-4);
  strict.max_reruns = 2;
  strict.accept_best = false;
  CHECK_THROWS_WITH_AS(
      lab::run_compression(t2, strict, lab::stop_options{}, [](const auto&, const auto&) {}),
      doctest::Contains("(2 trials each); raise"), control::control_error);
  CHECK(strict.misses == 0);
}
