// control::sliding_rollback on a small compression test (the paper's 51 mm x 143 mm specimen with
// about 500 particles, Table 2 Case 1 laws, seed 1; 1,000-step intervals, a check every 50 steps,
// a target radial strain rate of 0.1 /s):
//  - up to 150 MPa, every recorded point from the end of the settling intervals on is within the
//    tolerance of the target, computed here from the curve; the crack bursts on the way (this
//    specimen's first at about 104 MPa) are answered by searches that find a rate (reruns > 0, no
//    miss accepted), and the logged intervals are the steps run / interval, none out of tolerance;
//  - a target moved past reach (y0 raised by twice the band) makes every trial fail at its first
//    check: the search starts first_lookback steps back and doubles the span up to the lookback
//    (at most max_reruns trials each), then stops with control_error, leaving no curve point past
//    the state it restored;
//  - a bad parameter is refused with a parameter_error that names it.
#include <rockdem/control/concepts.hpp>
#include <rockdem/control/sliding_rollback.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/rockdem.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace {

using namespace rockdem;
using M = paper_model;
using test_type = lab::compression_test<M>;

static_assert(control::LoadingController<control::sliding_rollback<>, simulation<M>, lab::rig<M>>);

constexpr double H = 0.143;  // m, specimen height (the paper's)

test_type make_test() {
  lab::specimen_options o;  // 51 mm x 143 mm
  o.particles = 500;
  o.seed = 1;
  REQUIRE(o.height == H);
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  return lab::make_compression_test<M>(pk.packing, o.width, o.height, laws<M>{}, settings{}, {},
                                       100);
}

control::sliding_rollback<> make_control() {
  control::sliding_rollback<> c;
  c.rate = 0.1;
  c.interval = 1000;
  c.check_every = 50;
  c.lookback = 1000;
  c.first_lookback = 200;
  c.tolerance = 0.05;
  c.max_velocity = 10;
  c.initial_velocity = 0.1 * H / 0.3;  // the platen speed that gives the rate at nu = 0.3
  c.max_advance_velocity = 5 * c.initial_velocity;
  return c;
}

bool names(const std::string& message, const std::string& what) {
  return message.find(what) != std::string::npos;
}

}  // namespace

TEST_CASE("sliding_rollback: every check before the peak within the tolerance") {
  test_type t = make_test();
  control::sliding_rollback<> c = make_control();
  c.start(t.sim, t.rig);
  while (t.rig.axial_stress(t.sim) < 150e6) c.advance(t.sim, t.rig);
  CHECK(c.misses == 0);
  CHECK(t.rig.reruns > 0);  // crack bursts on the way, each answered by a search that passed
  CHECK(c.max_error <= c.tolerance);
  const double T = static_cast<double>(c.interval) * t.sim.dt;
  const std::uint64_t settled = c.settle_intervals * c.interval;
  std::size_t judged = 0;
  double worst = 0;
  for (const measure::curve_point& q : t.rig.curve) {
    if (q.step < settled) continue;
    const double goal = c.target(q.time);
    const double e = (-q.radial_strain - goal) / std::max(std::abs(goal), c.rate * T);
    worst = std::max(worst, std::abs(e));
    ++judged;
  }
  MESSAGE("points judged " << judged << ", worst |e| " << worst << ", reruns " << t.rig.reruns);
  CHECK(judged > 200);
  CHECK(worst <= c.tolerance);
  REQUIRE(t.sim.st.step % c.interval == 0);
  CHECK(t.rig.intervals == t.sim.st.step / c.interval);
  REQUIRE(t.rig.interval_log.size() == t.rig.intervals);
  for (const measure::control_interval& i : t.rig.interval_log) CHECK(i.out_of_tolerance == 0);
  // The interval log from the settling on holds each interval's largest check error.
  for (const measure::control_interval& i : t.rig.interval_log)
    if (i.end_step > settled) CHECK(i.error <= c.tolerance);
}

TEST_CASE("sliding_rollback: a search goes back first_lookback steps, then twice as far") {
  test_type t = make_test();
  control::sliding_rollback<> c = make_control();
  c.max_reruns = 2;
  c.accept_best = false;
  c.start(t.sim, t.rig);
  for (int k = 0; k < 10; ++k) c.advance(t.sim, t.rig);  // 10,000 steps, about 50 MPa
  REQUIRE(c.misses == 0);
  const std::uint64_t reruns = t.rig.reruns;
  // The target moved up by twice the band: no check can be within it any more.
  const double goal = c.target(t.sim.st.time);
  c.y0 += 2 * c.tolerance * std::abs(goal);
  std::set<double> starts;
  int trials = 0;
  c.on_trial = [&](double start, int, double, double e) {
    starts.insert(start);
    ++trials;
    CHECK(e < -c.tolerance);  // behind the target at the trial's first check
  };
  const std::uint64_t miss = t.sim.st.step + c.check_every;  // the first check after 10,000
  std::string message;
  try {
    c.advance(t.sim, t.rig);
  } catch (const control::control_error& e) {
    message = e.what();
  }
  CAPTURE(message);
  REQUIRE(!message.empty());
  CHECK(names(message, "sliding_rollback"));
  CHECK(names(message, "lookback"));
  // 200, 400, 800 and 1,000 steps back from the missed check, two trials each.
  REQUIRE(starts.size() == 4);
  std::set<std::uint64_t> back;
  for (double s : starts)
    back.insert(miss - static_cast<std::uint64_t>(std::llround(s / t.sim.dt)));
  CHECK(back == std::set<std::uint64_t>{200, 400, 800, 1000});
  // At most two each: a search that has reached a speed limit on the side it needs stops early.
  CHECK(trials >= 4);
  CHECK(trials <= 8);
  CHECK(t.rig.reruns - reruns == static_cast<std::uint64_t>(trials));
  CHECK(t.rig.curve.back().step <= t.sim.st.step);
}

TEST_CASE("sliding_rollback: bad parameters are refused by name") {
  test_type t = make_test();
  const auto refused = [&](auto set, const std::string& what) {
    control::sliding_rollback<> c = make_control();
    set(c);
    std::string message;
    try {
      c.start(t.sim, t.rig);
    } catch (const parameter_error& e) {
      message = e.what();
    }
    CAPTURE(message);
    CHECK(names(message, what));
  };
  refused([](auto& c) { c.tolerance = 0; }, "sliding_rollback_tolerance");
  refused([](auto& c) { c.rate = -1; }, "sliding_rollback_rate");
  refused([](auto& c) { c.check_every = 0; }, "check_every");
  refused([](auto& c) { c.interval = 1010; }, "interval = 1010");
  refused([](auto& c) { c.lookback = 75; }, "lookback = 75");
  refused([](auto& c) { c.first_lookback = 0; }, "first_lookback");
  refused([](auto& c) { c.correction = 0; }, "sliding_rollback_correction");
  refused([](auto& c) { c.max_reruns = 0; }, "max_reruns");
}
