// Loading controllers on a small compression test (the paper's 51 mm x 143 mm specimen with
// about 500 particles, Table 2 Case 1 laws, seed 1):
//  - control::servo<radial_strain> holds the radial strain on its ramp before the peak;
//  - control::servo<okubo> holds Okubo's variable, axial strain - alpha stress / E, on its ramp
//    before the peak;
//  - control::servo<ae_energy> holds the cumulative AE energy (eq 15) on its ramp once cracking
//    has started;
//  - a rollback that runs out of reruns stops with control_error and leaves the test exactly at
//    the start of the failed interval;
//  - every controller refuses a bad parameter with a parameter_error that names it.
//
// Tuning rule (one response time tau for every servo, then the gain from the elastic response
// of the feedback to platen travel): a platen displacement u changes the axial strain by u / H,
// and the feedback y by g u / H, g = dy / d(axial strain). A proportional gain
//   kp = H / (g tau)   [m/s per unit of y]
// then corrects an error in y with time constant tau, and ti = 4 tau makes the closed loop
// critically damped (PI on an integrating plant: s^2 + s / tau + 1 / (tau ti) = 0 has a double
// root at ti = 4 tau). tau = 0.5 ms (about 20 P-wave transit times of the specimen, 55 servo
// updates of 50 steps). Tried on the radial servo, seed 1, with ti = 5 tau: at 0.2 ms it drove
// the specimen to an early failure at 197 MPa (the axial-control peak is 339 MPa), at 0.3 ms
// its worst excursion was 9% of y*(peak), at 0.5 ms 7%, at 1 ms 23%. The response slopes g:
//  - radial strain: g = nu = 0.3 (the specimen's ratio is 0.24-0.45 for seeds 1-6);
//  - Okubo: g = 1 - alpha E_t / E with E_t the specimen's tangent modulus. alpha = 0.5 with
//    E = 100 GPa (the secant modulus is 93-104 GPa for seeds 1-6) gives g = 0.5; alpha = 0.7
//    and 0.9 made the loop unstable: the tangent modulus under a rising platen speed reached
//    130-140 GPa (the stress read on the platen includes the wall dashpots' force, which grows
//    with the platen speed), so g turned negative (y fell while the platen advanced) and the
//    servo ran the specimen to failure at 93-195 MPa;
//  - AE energy: g = dE_AE / d(axial strain) between the first crack and the peak, about 2e4 J/m;
//    the gain is set for G = 4e4 J/m (half of it), because the energy arrives in bursts: with
//    G = 1e4 and 2e4 the servo overreacted to them (errors up to 27% of the ramp, seed 1), with
//    8e4 it lagged (up to 43%, seed 5).
// Tolerances, set from seeds 1-6 with exactly these settings (observed ranges in brackets; the
// test runs seed 1). Errors e = y - y*, relative ones to the ramp's rise y* - y0 at that time;
// for the first two servos after a start-up of 8 tau, up to the peak:
//  - radial servo: |e| within 5% at >= 85% of the recorded points [91.4 - 96.6%], median below
//    2% [0.6 - 1.4%], maximum below 25% of y*(peak) [5.5 - 18.1%]. Every large excursion is a
//    crack burst: the radial strain jumps by 3-6e-5 within one record and the servo brings it
//    back within about 2 tau; no platen motion can close an opened crack, so the maximum is set
//    by the bursts, not by the tuning;
//  - Okubo servo: within 5% at >= 95% of the points [99.7 - 100%], median below 1% [0.24 -
//    0.37%], maximum below 10% of y*(peak) [1.9 - 4.5%]. After the peak it does not hold the
//    variable: it falls behind by 8-13% of y*(peak) before the stress is down to 90% of the peak
//    (by 30-50% in runs taken down to half the peak), as the specimen fails faster than the
//    servo unloads it. Reported, not checked;
//  - AE servo, in the 12 ms after the hand-over (ramp 2000 J/m/s, a rise of 24 J/m), from 8 tau
//    on: median relative error below 15% [3.0 - 13.8%], maximum below 30% of the 24 J/m
//    [7.9 - 25.1%], and the energy at the end within 30% of the rise of its target. The limit is
//    the Kaiser effect: when a burst has put the energy ahead, the PI servo unloads (its speed
//    limits are symmetric), and no crack, hence no energy, comes until the stress is back above
//    its previous maximum, so the energy then lags for a few ms (seed 4: 5.7 J/m behind after a
//    44 MPa unloading). A servo that may only hold, not unload, when ahead would avoid this.
#include <rockdem/control/axial_strain.hpp>
#include <rockdem/control/concepts.hpp>
#include <rockdem/control/feedback.hpp>
#include <rockdem/control/rollback.hpp>
#include <rockdem/control/servo.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/rockdem.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace {

using namespace rockdem;
using M = paper_model;
using sim_type = simulation<M>;
using rig_type = lab::rig<M>;
using test_type = lab::compression_test<M>;

static_assert(control::LoadingController<control::axial_strain, sim_type, rig_type>);
static_assert(control::LoadingController<control::rollback<>, sim_type, rig_type>);
static_assert(control::LoadingController<control::servo<control::okubo>, sim_type, rig_type>);
static_assert(control::LoadingController<control::servo<control::ae_energy>, sim_type, rig_type>);
static_assert(!control::LoadingController<control::radial_strain, sim_type, rig_type>);
static_assert(control::Feedback<control::radial_strain, sim_type, rig_type>);
static_assert(control::Feedback<control::okubo, sim_type, rig_type>);
static_assert(control::Feedback<control::ae_energy, sim_type, rig_type>);
static_assert(!control::Feedback<control::axial_strain, sim_type, rig_type>);

constexpr double tau = 5e-4;  // s, servo response time (see the tuning rule above)
constexpr double H = 0.143;   // m, specimen height (the paper's)
constexpr std::uint64_t record_every = 100;

test_type make_test(std::uint64_t seed = 1) {
  lab::specimen_options o;  // 51 mm x 143 mm
  o.particles = 500;
  o.seed = seed;
  REQUIRE(o.height == H);
  const lab::packed_specimen pk = lab::pack_rectangle(o);
  return lab::make_compression_test<M>(pk.packing, o.width, o.height, laws<M>{}, settings{}, {},
                                       record_every);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// How closely y(t) followed y0 + rate (t - t0) over the recorded points in [from, to].
struct tracking {
  std::size_t points = 0, within = 0;  ///< points, and those within 5% of the target rise
  double median = 0;                   ///< median |e| / (y* - y0)
  double max_abs = 0;                  ///< max |e|, units of y
  double fraction() const { return points ? static_cast<double>(within) / points : 0.0; }
};

tracking track(const std::vector<measure::curve_point>& c, std::size_t from, std::size_t to,
               double t0, double y0, double rate, double t_start,
               const std::function<double(const measure::curve_point&)>& y) {
  tracking r;
  std::vector<double> rel;
  for (std::size_t i = from; i <= to && i < c.size(); ++i) {
    if (c[i].time < t_start) continue;
    const double rise = rate * (c[i].time - t0);
    const double e = std::abs(y(c[i]) - (y0 + rise));
    ++r.points;
    r.within += e <= 0.05 * rise;
    r.max_abs = std::max(r.max_abs, e);
    rel.push_back(e / rise);
  }
  if (!rel.empty()) {
    std::nth_element(rel.begin(), rel.begin() + rel.size() / 2, rel.end());
    r.median = rel[rel.size() / 2];
  }
  return r;
}

lab::stop_options just_past_the_peak() {
  lab::stop_options s;
  s.post_peak_fraction = 0.9;  // stop soon after the peak (with 2% of the bonds broken)
  return s;
}

// ---- exact state comparison (as in tests/lab/ucs_classes.cpp) -------------------------------

void check_same_state(const state<M>& a, const state<M>& b) {
  CHECK(a.step == b.step);
  CHECK(a.time == b.time);
  CHECK(a.rebuilds == b.rebuilds);
  CHECK(a.broken == b.broken);
  CHECK(a.particles == b.particles);
  CHECK(a.x_at_rebuild == b.x_at_rebuild);
  CHECK(a.wall_at_rebuild == b.wall_at_rebuild);
  CHECK(a.log == b.log);
  REQUIRE(a.bonds.size() == b.bonds.size());
  std::size_t diff = 0;
  for (std::size_t k = 0; k < a.bonds.size(); ++k) {
    const auto &p = a.bonds[k], &q = b.bonds[k];
    diff += !(p.a == q.a && p.b == q.b && p.s.kn == q.s.kn && p.s.diameter == q.s.diameter &&
              p.s.d0 == q.s.d0 && p.s.fs == q.s.fs && p.s.m == q.s.m && p.c == q.c);
  }
  REQUIRE(a.contacts.size() == b.contacts.size());
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    const auto &p = a.contacts[k], &q = b.contacts[k];
    diff += !(p.a == q.a && p.b == q.b && p.s.beta == q.s.beta &&
              p.s.tangential.fs == q.s.tangential.fs);
  }
  REQUIRE(a.wall_contacts.size() == b.wall_contacts.size());
  for (std::size_t k = 0; k < a.wall_contacts.size(); ++k) {
    const auto &p = a.wall_contacts[k], &q = b.wall_contacts[k];
    diff += !(p.wall == q.wall && p.p == q.p && p.s.alpha == q.s.alpha && p.s.beta == q.s.beta &&
              p.s.tangential.fs == q.s.tangential.fs);
  }
  CHECK(diff == 0);
  REQUIRE(a.walls.size() == b.walls.size());
  for (std::size_t k = 0; k < a.walls.size(); ++k) {
    CHECK(a.walls[k].point == b.walls[k].point);
    CHECK(a.walls[k].velocity == b.walls[k].velocity);
    CHECK(a.walls[k].force == b.walls[k].force);
  }
}

template <class Controller>
std::string start_error(Controller c) {
  test_type t = make_test();
  const vec2 v = t.sim.st.walls[t.rig.top].velocity;
  try {
    c.start(t.sim, t.rig);
  } catch (const parameter_error& e) {
    CHECK(t.sim.st.walls[t.rig.top].velocity == v);  // refused before touching the test
    return e.what();
  }
  return "no error";
}

bool names(const std::string& message, const std::string& what) {
  return message.find(what) != std::string::npos;
}

}  // namespace

TEST_CASE("servo<radial_strain> holds the radial strain on its ramp before the peak") {
  test_type t = make_test();
  const double nu = 0.3, rate = 0.1;  // 1/s, as the rollback tests
  control::servo<control::radial_strain> c;
  c.rate = rate;
  c.kp = H / (nu * tau);
  c.ti = 4 * tau;
  c.interval = 50;
  c.max_velocity = 3.0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto why =
      lab::run_compression(t, c, just_past_the_peak(), [](const auto&, const auto&) {});
  const double secs = seconds_since(t0);
  const auto& cv = t.rig.curve;
  const std::size_t ip = measure::peak_index(cv);
  const double y_peak = rate * cv[ip].time;
  REQUIRE(cv[ip].time > 10 * tau);  // a long enough ramp to judge
  const auto r = track(cv, 0, ip, cv[0].time, -cv[0].radial_strain, rate, 8 * tau,
                       [](const measure::curve_point& p) { return -p.radial_strain; });
  MESSAGE("radial servo: peak " << cv[ip].axial_stress / 1e6 << " MPa at t = " << cv[ip].time
                                << " s, target there " << y_peak << "; " << r.points
                                << " points after 8 tau: " << 100 * r.fraction()
                                << "% within 5%, median error " << 100 * r.median << "%, max |e| "
                                << r.max_abs << " = " << 100 * r.max_abs / y_peak
                                << "% of y*(peak); servo's own max |e| " << c.max_error
                                << " (start-up included); " << t.sim.st.step << " steps, " << secs
                                << " s, stop " << std::string(lab::to_string(why)));
  CHECK(why == lab::stop_reason::post_peak);
  CHECK(r.points > 100);
  CHECK(r.fraction() >= 0.85);
  CHECK(r.median <= 0.02);
  CHECK(r.max_abs <= 0.25 * y_peak);
  // Every interval is logged with its end error relative to max(|y*|, rate T), flagged when that
  // is beyond the tolerance (control::log_interval, read by measure::classify).
  REQUIRE(t.rig.interval_log.size() == t.rig.intervals);
  std::size_t off = 0;
  for (std::size_t k = 0; k < t.rig.interval_log.size(); ++k) {
    const auto& e = t.rig.interval_log[k];
    CHECK(e.end_step == (k + 1) * c.interval);
    CHECK((e.out_of_tolerance == 1) == (e.error > c.tolerance));
    off += e.out_of_tolerance;
  }
  const auto& last = t.rig.interval_log.back();
  const double goal = c.target(t.sim.st.time);
  CHECK(last.error == doctest::Approx(std::abs(-t.rig.radial_strain(t.sim) - goal) /
                                      std::max(std::abs(goal), rate * c.interval * t.sim.dt))
                          .epsilon(1e-12));
  MESSAGE("radial servo: " << off << " of " << t.rig.interval_log.size()
                           << " intervals off their ramp by more than " << 100 * c.tolerance
                           << "%");
}

TEST_CASE("servo<okubo> holds axial strain - alpha stress / E on its ramp before the peak") {
  test_type t = make_test();
  const double alpha = 0.5, E = 100e9, rate = 0.15;  // rate: 1/s
  control::servo<control::okubo> c;
  c.feedback = control::okubo{alpha, E};
  c.rate = rate;
  c.kp = H / ((1 - alpha) * tau);
  c.ti = 4 * tau;
  c.interval = 50;
  c.max_velocity = 3.0;
  const auto y = [&](const measure::curve_point& p) {
    return p.axial_strain - alpha * p.axial_stress / E;  // Okubo (1985), by hand
  };
  const double y0 = y(t.rig.curve.front());
  const auto t0 = std::chrono::steady_clock::now();
  const auto why =
      lab::run_compression(t, c, just_past_the_peak(), [](const auto&, const auto&) {});
  const double secs = seconds_since(t0);
  const auto& cv = t.rig.curve;
  const std::size_t ip = measure::peak_index(cv);
  const double y_peak = rate * cv[ip].time;
  REQUIRE(cv[ip].time > 10 * tau);
  const auto r = track(cv, 0, ip, cv[0].time, y0, rate, 8 * tau, y);
  const auto post = track(cv, ip + 1, cv.size() - 1, cv[0].time, y0, rate, 0, y);
  MESSAGE("Okubo servo (alpha " << alpha << ", E " << E / 1e9 << " GPa): peak "
                                << cv[ip].axial_stress / 1e6 << " MPa at t = " << cv[ip].time
                                << " s; " << r.points << " points after 8 tau: "
                                << 100 * r.fraction() << "% within 5%, median " << 100 * r.median
                                << "%, max |e| " << r.max_abs << " = " << 100 * r.max_abs / y_peak
                                << "% of y*(peak); after the peak (" << post.points
                                << " points to 90% of it): max |e| " << 100 * post.max_abs / y_peak
                                << "% of y*(peak); " << t.sim.st.step << " steps, " << secs
                                << " s, stop " << std::string(lab::to_string(why)));
  CHECK(why == lab::stop_reason::post_peak);
  CHECK(r.points > 100);
  CHECK(r.fraction() >= 0.95);
  CHECK(r.median <= 0.01);
  CHECK(r.max_abs <= 0.1 * y_peak);
}

TEST_CASE("servo<ae_energy> holds the cumulative AE energy on its ramp once cracking started") {
  test_type t = make_test();
  // Load at 0.1 m/s until the first crack (about 100 MPa), then hand over to the servo.
  control::axial_strain pre;
  pre.velocity = 0.1;
  pre.interval = 200;
  pre.start(t.sim, t.rig);
  while (t.sim.st.log.energy == 0) {
    pre.advance(t.sim, t.rig);
    REQUIRE(t.sim.st.step < 100'000);
  }
  const double E0 = t.sim.st.log.energy, t_switch = t.sim.st.time;
  const double switch_stress = t.rig.axial_stress(t.sim);
  const std::size_t first = t.rig.curve.size();
  const double rate = 2000.0;  // J/m/s: 24 J/m in the 12 ms window (about 35 J/m by the peak)
  const double G = 4e4;        // J/m per unit axial strain, see the tuning rule
  control::servo<control::ae_energy> c;
  c.rate = rate;
  c.kp = H / (G * tau);
  c.ti = 4 * tau;
  c.interval = 50;
  c.max_velocity = 3.0;
  const double window = 0.012;
  const auto t0 = std::chrono::steady_clock::now();
  c.start(t.sim, t.rig);
  while (t.sim.st.time < t_switch + window) c.advance(t.sim, t.rig);
  const double secs = seconds_since(t0);
  const auto& cv = t.rig.curve;
  const double rise = rate * window;
  const auto r = track(cv, first, cv.size() - 1, t_switch, E0, rate, t_switch + 8 * tau,
                       [](const measure::curve_point& p) { return p.ae_energy; });
  double v_min = INFINITY, s_max = 0;
  for (std::size_t i = first; i < cv.size(); ++i) {
    v_min = std::min(v_min, cv[i].platen_velocity);
    s_max = std::max(s_max, cv[i].axial_stress);
  }
  MESSAGE("AE servo: switched at t = "
          << t_switch << " s, " << switch_stress / 1e6 << " MPa, " << E0 << " J/m; after " << window
          << " s: " << t.sim.st.log.energy << " J/m (target " << E0 + rise << "), "
          << t.sim.st.log.cracks.size() << " cracks, stress max " << s_max / 1e6 << " MPa; "
          << r.points << " points: median |e| " << r.median * 100 << "% of the rise, max |e| "
          << r.max_abs << " J/m = " << 100 * r.max_abs / rise << "% of the " << rise
          << " J/m rise; slowest platen " << v_min << " m/s; " << t.sim.st.step << " steps, "
          << secs << " s");
  REQUIRE(E0 > 0);
  CHECK(r.points > 100);
  CHECK(r.median <= 0.15);
  CHECK(r.max_abs <= 0.3 * rise);
  CHECK(std::abs(t.sim.st.log.energy - (E0 + rise)) <= 0.3 * rise);
}

TEST_CASE(
    "rollback: the rerun limit ends with control_error, the state left at the interval start") {
  test_type t = make_test();
  control::axial_strain pre;
  pre.velocity = 0.1;
  pre.interval = 5000;
  pre.start(t.sim, t.rig);
  pre.advance(t.sim, t.rig);  // 5000 steps: about 40 MPa, no crack yet

  control::rollback<> c;
  c.rate = 0.1;
  c.interval = 1000;   // halved on failure to 500, 250, 125 (interval / 8)
  c.tolerance = 1e-7;  // unreachable
  c.max_reruns = 2;
  c.accept_best = false;
  c.start(t.sim, t.rig);
  const state<M> before = t.sim.st;
  const rig_type rig_before = t.rig;
  std::string message;
  try {
    c.advance(t.sim, t.rig);
  } catch (const control::control_error& e) {
    message = e.what();
  }
  MESSAGE("control_error: " << message);
  REQUIRE(!message.empty());
  CHECK(names(message, "rollback"));
  CHECK(names(message, "max_reruns"));
  CHECK(names(message, "125 steps"));  // the shortest interval it tried
  // 2 trials at each of 1000, 500, 250 and 125 steps, every one rolled back.
  CHECK(t.rig.reruns - rig_before.reruns == 8);
  CHECK(t.rig.rerun_steps - rig_before.rerun_steps == 2 * (1000 + 500 + 250 + 125));
  CHECK(t.rig.intervals == rig_before.intervals);
  // Restored, not corrupted: the state and the curve are those at the start of the interval...
  check_same_state(t.sim.st, before);
  REQUIRE(t.rig.curve.size() == rig_before.curve.size());
  CHECK(t.rig.curve.back().step == rig_before.curve.back().step);
  CHECK(t.rig.curve.back().axial_stress == rig_before.curve.back().axial_stress);
  // ...and the test goes on exactly as one that never tried the rollback.
  simulation<M> fresh = t.sim;
  restore(fresh, before);
  rig_type rig_fresh = rig_before;
  t.rig.set_platen_velocity(t.sim, 0.1);
  rig_fresh.set_platen_velocity(fresh, 0.1);
  t.rig.advance(t.sim, 3000);
  rig_fresh.advance(fresh, 3000);
  check_same_state(t.sim.st, fresh.st);
}

TEST_CASE("rollback: the platen never advances faster than max_advance_velocity") {
  // A target far beyond reach (a radial strain rate of 100 /s needs the platen at about
  // 100 * H / nu = 48 m/s): every trial asks for more, and the limit on the advance, not the
  // symmetric max_velocity, is what holds it. Backing off keeps the full max_velocity.
  test_type t = make_test();
  control::rollback<> c;
  c.rate = 100.0;
  c.interval = 400;
  c.tolerance = 0.05;
  c.max_reruns = 4;
  c.accept_best = false;
  c.max_velocity = 10.0;
  c.max_advance_velocity = 0.2;
  std::vector<double> trials;
  c.on_trial = [&](double, int, double v, double) { trials.push_back(v); };
  c.start(t.sim, t.rig);
  std::string message;
  try {
    c.advance(t.sim, t.rig);
  } catch (const control::control_error& e) {
    message = e.what();
  }
  REQUIRE(!trials.empty());
  const double fastest = *std::max_element(trials.begin(), trials.end());
  CHECK(fastest == 0.2);  // the secant asked for more and was held at the limit
  CHECK(*std::min_element(trials.begin(), trials.end()) >= -10.0);
  CAPTURE(message);
  CHECK(names(message, "[-10, 0.2] m/s"));
}

TEST_CASE("rollback: ramp_steps takes the platen's speed linearly from the last accepted one") {
  // Over an interval of L steps after an accepted speed v1, a trial at v2 with a ramp of n steps
  // runs step k (1..n) at v1 + k / (n + 1) (v2 - v1) and the rest at v2, so the platen travels
  // dt (n v1 + (v2 - v1) n / 2 + (L - n) v2). With no ramp the same interval travels dt L v2.
  for (const std::uint64_t n : {std::uint64_t{0}, std::uint64_t{150}}) {
    CAPTURE(n);
    test_type t = make_test();
    control::rollback<> c;
    c.rate = 0.1;
    c.interval = 400;
    c.tolerance = 0.05;
    c.initial_velocity = 0.1 * H / 0.3;
    c.ramp_steps = n;
    c.start(t.sim, t.rig);
    for (int k = 0; k < 3; ++k) c.advance(t.sim, t.rig);  // the response is known from here on
    const double v1 = t.rig.platen_velocity(t.sim);
    const double u1 = t.rig.platen_displacement(t.sim);
    const std::uint64_t s1 = t.sim.st.step;
    c.advance(t.sim, t.rig);
    const double v2 = t.rig.platen_velocity(t.sim);
    const auto L = static_cast<double>(t.sim.st.step - s1);
    REQUIRE(L >= static_cast<double>(n));
    REQUIRE(v2 != v1);  // the test needs a change of speed to ramp
    const double nd = static_cast<double>(n);
    const double travel = t.sim.dt * (nd * v1 + (v2 - v1) * nd / 2 + (L - nd) * v2);
    CHECK(t.rig.platen_displacement(t.sim) - u1 == doctest::Approx(travel).epsilon(1e-9));
  }
}

namespace {
/// The platen rate of each accepted interval of a rollback run up to `stress` (Pa), and the
/// largest radial-strain error at an interval's end relative to the target's rise.
struct rate_record {
  std::vector<double> v;
  double worst = 0;
};
rate_record rollback_rates(double memory, double correction, double stress) {
  test_type t = make_test();
  control::rollback<> c;
  c.rate = 0.1;
  c.interval = 1000;
  c.tolerance = 0.05;
  c.initial_velocity = 0.1 * H / 0.3;
  c.max_advance_velocity = 5 * c.initial_velocity;
  c.response_memory = memory;
  c.correction = correction;
  c.start(t.sim, t.rig);
  rate_record out;
  while (t.rig.axial_stress(t.sim) < stress) {
    c.advance(t.sim, t.rig);
    out.v.push_back(t.rig.platen_velocity(t.sim));
    const double rise = c.rate * t.sim.st.time;
    out.worst = std::max(out.worst, std::abs(-t.rig.radial_strain(t.sim) - rise) / rise);
  }
  return out;
}
double mean(const std::vector<double>& x) {
  double s = 0;
  for (double e : x) s += e;
  return s / static_cast<double>(x.size());
}
/// Mean |v_k - v_(k-1)| over the intervals, relative to the mean rate.
double swing(const std::vector<double>& v) {
  std::vector<double> d;
  for (std::size_t k = 1; k < v.size(); ++k) d.push_back(std::abs(v[k] - v[k - 1]));
  return mean(d) / mean(v);
}
}  // namespace

TEST_CASE(
    "rollback: a first trial from a smoothed response and a partial correction keeps the "
    "platen rate steady before the peak") {
  // Up to 150 MPa (about half the peak of this specimen). The radial strain answers the platen
  // with a lag of part of an interval and rings by a few percent, so the first trial that aims
  // at the target from the latest interval's response alone (memory 0, correction 1) swings:
  // the rate alternates between fast and slow intervals and now and then backs the platen off.
  const rate_record plain = rollback_rates(0.0, 1.0, 150e6);
  const rate_record smooth = rollback_rates(0.75, 0.3, 150e6);
  const auto negatives = [](const std::vector<double>& v) {
    return std::count_if(v.begin(), v.end(), [](double x) { return x < 0; });
  };
  MESSAGE("memory 0, correction 1: " << plain.v.size() << " intervals, swing " << swing(plain.v)
                                     << ", " << negatives(plain.v) << " backing off, worst error "
                                     << plain.worst);
  MESSAGE("memory 0.75, correction 0.3: " << smooth.v.size() << " intervals, swing "
                                          << swing(smooth.v) << ", " << negatives(smooth.v)
                                          << " backing off, worst error " << smooth.worst);
  // Measured (seed 1): swing 0.31 with 1 interval backing off, against 0.124 with none (0.057
  // when a lead, too, was corrected in part; see control::rollback::correction).
  CHECK(smooth.v.size() >= 25);  // the same test, to about the same stress
  CHECK(plain.v.size() >= 25);
  CHECK(swing(smooth.v) < 0.2);
  CHECK(swing(smooth.v) < 0.5 * swing(plain.v));
  CHECK(negatives(smooth.v) == 0);
  // Both held the radial strain within the 5% tolerance at every interval's end.
  CHECK(smooth.worst <= 0.05 * (1 + 1e-9));
  CHECK(plain.worst <= 0.05 * (1 + 1e-9));
}

TEST_CASE("paper_ucs: the automatic interval is four P-wave transits, at least 1000 steps") {
  // By hand: c = sqrt(E_p / rho) = sqrt(146e9 / 2742) = 7296.9 m/s, 4 H / c = 78.39 us.
  const lab::paper_parameters p;  // Table 2
  lab::loading_options l;         // interval 0: automatic
  REQUIRE(l.interval == 0);
  const double four_transits = 4 * 0.143 / std::sqrt(146e9 / 2742.0);
  CHECK(four_transits == doctest::Approx(78.39e-6).epsilon(1e-4));
  // The same time is the window of the smoothed secant moduli (paper_ucs's summary).
  CHECK(lab::four_transits(p, 0.143) == doctest::Approx(four_transits).epsilon(1e-12));
  CHECK(lab::rollback_interval(l, p, 0.143, 9e-8) == 1000);       // 871 steps: the floor
  CHECK(lab::rollback_interval(l, p, 0.143, 4.1117e-8) == 2000);  // 1906.5 (the paper's size)
  CHECK(lab::rollback_interval(l, p, 0.143, 2e-8) == 4000);       // 3919.6, up to 500s
  l.interval = 1234;
  CHECK(lab::rollback_interval(l, p, 0.143, 2e-8) == 1234);  // given: taken as it is
}

TEST_CASE("controllers refuse bad parameters, naming them") {
  {
    control::axial_strain a;
    a.interval = 0;
    const auto m = start_error(a);
    CAPTURE(m);
    CHECK(names(m, "interval"));
    a = {};
    a.velocity = -0.1;
    const auto n = start_error(a);
    CAPTURE(n);
    CHECK(names(n, "platen_velocity"));
    CHECK(names(n, "-0.1"));
  }
  {
    control::rollback<> r;
    r.interval = 0;
    std::string m = start_error(r);
    CAPTURE(m);
    CHECK(names(m, "rollback interval"));
    r = {};
    r.rate = -1.0;
    m = start_error(r);
    CHECK(names(m, "rollback_rate"));
    r = {};
    r.tolerance = 0;
    m = start_error(r);
    CHECK(names(m, "rollback_tolerance"));
    r = {};
    r.max_reruns = 0;
    m = start_error(r);
    CHECK(names(m, "max_reruns"));
    r = {};
    r.max_velocity = -1;
    m = start_error(r);
    CHECK(names(m, "rollback_max_velocity"));
    r = {};
    r.max_advance_velocity = 0;
    m = start_error(r);
    CHECK(names(m, "rollback_max_advance_velocity"));
    r = {};
    r.initial_velocity = 0;
    m = start_error(r);
    CHECK(names(m, "rollback_initial_velocity"));
    r = {};
    r.response_memory = 1;
    m = start_error(r);
    CHECK(names(m, "rollback_response_memory"));
    CHECK(names(m, "[0, 1)"));
    r = {};
    r.correction = 0;
    m = start_error(r);
    CHECK(names(m, "rollback_correction"));
    CHECK(names(m, "(0, 1]"));
  }
  {
    control::rollback<control::okubo> r;  // the same checks whatever the feedback
    r.interval = 0;
    CHECK(names(start_error(r), "interval"));
  }
  const auto servo_checks = [](auto s) {
    using S = decltype(s);
    S z = s;
    z.interval = 0;
    std::string m = start_error(z);
    CAPTURE(m);
    CHECK(names(m, "servo interval"));
    z = s;
    z.rate = -0.1;
    m = start_error(z);
    CHECK(names(m, "servo_rate"));
    z = s;
    z.kp = 0;
    m = start_error(z);
    CHECK(names(m, "servo_gain"));
    z = s;
    z.ti = -1e-3;
    m = start_error(z);
    CHECK(names(m, "servo_integral_time"));
    z = s;
    z.max_velocity = 0;
    m = start_error(z);
    CHECK(names(m, "servo_max_velocity"));
    CHECK(start_error(s) == "no error");  // the defaults are valid
  };
  servo_checks(control::servo<control::radial_strain>{});
  servo_checks(control::servo<control::okubo>{});
  servo_checks(control::servo<control::ae_energy>{});
  // A valid controller after all: no error.
  CHECK(start_error(control::axial_strain{}) == "no error");
  CHECK(start_error(control::rollback<>{}) == "no error");
}
