// What is read off a stress-strain curve (section 3.1, Fig 1), on synthetic curves whose answers
// are known in closed form:
//  - secant E and nu between the stress at radial strain -0.01% and at 50% of the peak, on a
//    curve that is linear elastic (E = 67.4 GPa, nu = 0.27, Table 1) up to 60% of the peak and
//    nonlinear beyond, with a softening branch after the peak that falls back through 50%;
//  - the refusal when the radial strain reaches -0.01% only after 50% of the peak;
//  - Class I (axial strain keeps growing after the peak) against Class II (it falls back while
//    the stress falls, path OABDE of Fig 1), and the borderline cases of the tolerance;
//  - Class II only for a followed fall: 30 recorded points between 95% and 50% of the peak with
//    the axial strain retreating is Class II, the same fall between two recorded points, with
//    load-unload loops of 20 MPa on the way down, or hovering below 95% and then collapsing, is
//    failed_beyond_control; 19 points against 20;
//    with a log of the control intervals, 10 intervals in tolerance against 9, or one out of
//    tolerance; a curve stopped before 50% of the peak judged on what was recorded;
//  - the index of the peak;
//  - the secants on the curve averaged over a window (smoothed_secant_moduli): a linear loading
//    in time with a ringing of the stress whose period is the window gets E and nu back exactly,
//    where the raw secant misses by the ringing.
#include <rockdem/measure/curve.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace {

using rockdem::measure::behaviour;
using rockdem::measure::classify_options;
using rockdem::measure::control_interval;
using rockdem::measure::curve_point;

constexpr double E = 67.4e9;    // Pa (Table 1, Aspo diorite)
constexpr double nu = 0.27;     // (Table 1)
constexpr double peak = 200e6;  // Pa
constexpr double knee = 0.6 * peak;

curve_point pt(double eps1, double eps2, double sigma) {
  curve_point p;
  p.axial_strain = eps1;
  p.radial_strain = eps2;
  p.axial_stress = sigma;
  return p;
}

// Linear elastic to 60% of the peak, then softer axially and dilatant radially (crack growth):
// eps1 = s/E + a (s - knee)^2, eps2 = -nu s/E - b (s - knee)^2 for s > knee. `nu_elastic` is the
// elastic ratio; `b` the radial nonlinearity. Loading in `n` equal stress steps to the peak, then
// a softening branch: stress falls to 20% of the peak while the axial strain keeps growing
// (Class I) or while it falls back (Class II) by `retreat` of the peak strain.
std::vector<curve_point> synthetic(bool class_II, double nu_elastic = nu, double b = 5e-20,
                                   int n = 200, double retreat = 0.3) {
  const double a = 5e-20;  // 1/Pa^2: at the peak a (0.4 peak)^2 = 3.2e-4, 11% of s/E there
  std::vector<curve_point> c;
  const auto loading = [&](double s) {
    const double d = s > knee ? s - knee : 0.0;
    return pt(s / E + a * d * d, -nu_elastic * s / E - b * d * d, s);
  };
  for (int i = 0; i <= n; ++i) c.push_back(loading(peak * i / n));
  const curve_point top = c.back();
  for (int i = 1; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;  // 0 -> 1 along the softening branch
    const double s = peak * (1.0 - 0.8 * f);
    const double eps1 =
        class_II ? top.axial_strain * (1.0 - retreat * f) : top.axial_strain * (1.0 + 0.5 * f);
    c.push_back(pt(eps1, top.radial_strain * (1.0 + 2.0 * f), s));
  }
  return c;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

// synthetic()'s loading to the peak (point 200), then points at the stresses `s` (shares of the
// peak), the axial strain going linearly from its peak value to (1 - retreat) of it at the last
// point. The points are 100 steps apart.
std::vector<curve_point> after_peak(const std::vector<double>& s, double retreat = 0.3) {
  auto c = synthetic(false);
  c.resize(201);
  const curve_point top = c.back();
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double f = static_cast<double>(j + 1) / static_cast<double>(s.size());
    c.push_back(
        pt(top.axial_strain * (1.0 - retreat * f), top.radial_strain * (1.0 + f), s[j] * peak));
  }
  for (std::size_t i = 0; i < c.size(); ++i) c[i].step = 100 * static_cast<std::uint64_t>(i);
  return c;
}

// A fall after the peak: one point at 97% of the peak (above the 95% that starts the fall), `k`
// points evenly from 94% to 51%, and unless `stopped` a last point at 45% (the end of the fall).
std::vector<double> gradual(int k, bool stopped = false) {
  std::vector<double> s{0.97};
  for (int j = 0; j < k; ++j) s.push_back(k > 1 ? 0.94 - 0.43 * j / (k - 1) : 0.94);
  if (!stopped) s.push_back(0.45);
  return s;
}

// 97% of the peak, then straight lines through `waypoints` in steps of `step` x the peak, then
// 45%.
std::vector<double> through(const std::vector<double>& waypoints, double step) {
  std::vector<double> s{0.97, waypoints.front()};
  for (std::size_t w = 1; w < waypoints.size(); ++w) {
    const double a = waypoints[w - 1], b = waypoints[w];
    const int n = static_cast<int>(std::ceil(std::abs(b - a) / step));
    for (int j = 1; j <= n; ++j) s.push_back(a + (b - a) * j / n);
  }
  s.push_back(0.45);
  return s;
}

std::vector<curve_point> with_fall(int k, double retreat = 0.3) {
  return after_peak(gradual(k), retreat);
}

}  // namespace

TEST_CASE("secant moduli of a synthetic curve: E and nu of its linear part, to 1e-9") {
  for (bool class_II : {false, true}) {
    CAPTURE(class_II);
    const auto c = synthetic(class_II);
    const auto e = rockdem::measure::secant_moduli(c);
    CHECK(rel(e.youngs_modulus, E) < 1e-9);
    CHECK(rel(e.poissons_ratio, nu) < 1e-9);
    // The two ends of the secant: radial strain -1e-4 at s = 1e-4 E / nu, and 50% of the peak.
    CHECK(rel(e.stress_low, 1e-4 * E / nu) < 1e-9);
    CHECK(rel(e.stress_high, 0.5 * peak) < 1e-9);
  }
  // The fraction and threshold are arguments: at 80% of the peak the secant takes in the
  // nonlinear part and must differ (softer, larger ratio), so the 50% really is used above.
  const auto c = synthetic(false);
  const auto e80 = rockdem::measure::secant_moduli(c, -1e-4, 0.8);
  CHECK(e80.youngs_modulus < 0.99 * E);
  CHECK(e80.poissons_ratio > 1.01 * nu);
  // Coarse sampling: 7 points to the peak (stress steps of 33 MPa) still gives the exact answer
  // because both ends are interpolated on the straight part.
  const auto coarse = synthetic(false, nu, 5e-20, 6);
  const auto ec = rockdem::measure::secant_moduli(coarse);
  CHECK(rel(ec.youngs_modulus, E) < 1e-9);
  CHECK(rel(ec.poissons_ratio, nu) < 1e-9);
}

TEST_CASE("secant moduli: radial strain reaching -0.01% only after 50% of the peak is refused") {
  // nu = 0.05 in the linear part: at 50% of the peak eps2 = -0.05 * 100 MPa / E = -7.4e-5, not
  // yet -1e-4; the dilatant term b (s - knee)^2 takes it past -1e-4 before the peak
  // (at the peak: -1.48e-4 - 6.4e-4).
  const auto c = synthetic(false, 0.05, 1e-19);
  REQUIRE(c[200].radial_strain < -1e-4);  // reached before the peak, but only after 50% of it
  REQUIRE(c[100].radial_strain > -1e-4);
  try {
    (void)rockdem::measure::secant_moduli(c);
    FAIL("no error");
  } catch (const rockdem::parameter_error& e) {
    MESSAGE(std::string(e.what()));
    CHECK(std::string(e.what()).find("after 50%") != std::string::npos);
  }
  // Never reached before the peak at all: also refused.
  std::vector<curve_point> stiff;
  for (int i = 0; i <= 10; ++i) stiff.push_back(pt(1e-4 * i, -1e-6 * i, 1e7 * i));
  CHECK_THROWS_AS((void)rockdem::measure::secant_moduli(stiff), rockdem::parameter_error);
  CHECK_THROWS_AS((void)rockdem::measure::secant_moduli({}), rockdem::parameter_error);
}

TEST_CASE("smoothed secant moduli: a ringing whose period is the window averages out exactly") {
  // By hand: stress s(t) = R t + A sin(2 pi t / P), strains e1 = R t / E, e2 = -nu e1, sampled
  // every dt with P = 11 dt. The window P gives a half-width of floor(5.5) = 5 points: 11
  // samples, one whole period, over which the sine sums to 0 (equally spaced samples of a full
  // period), and a centred mean keeps the straight part. So E and nu come back to rounding.
  // The raw secant's upper point falls where R t + A sin(...) first reaches half the peak, off
  // the straight line by up to A.
  constexpr double dt = 8e-6, P = 11 * dt, R = 6.25e10;  // Pa/s: 200 MPa at point 400
  constexpr double A = 3e6;                              // Pa, 1.5% of the peak
  constexpr double pi = 3.141592653589793;
  std::vector<curve_point> c;
  const int n = 400;  // to the peak, then a drop
  for (int i = 0; i <= n + 20; ++i) {
    const double t = i * dt;
    const double ramp = i <= n ? R * t : R * n * dt * (1.0 - 0.02 * (i - n));
    curve_point q = pt(ramp / E, -nu * ramp / E, ramp + A * std::sin(2 * pi * t / P + 0.7));
    q.time = t;
    q.step = static_cast<std::uint64_t>(i) * 200;
    c.push_back(q);
  }
  const auto raw = rockdem::measure::secant_moduli(c);
  const auto sm = rockdem::measure::smoothed_secant_moduli(c, P);
  MESSAGE("raw E " << raw.youngs_modulus / 1e9 << " GPa, nu " << raw.poissons_ratio
                   << "; smoothed E " << sm.youngs_modulus / 1e9 << " GPa, nu "
                   << sm.poissons_ratio);
  CHECK(rel(raw.youngs_modulus, E) > 0.005);  // the case is one the smoothing has to fix
  CHECK(rel(sm.youngs_modulus, E) < 1e-9);
  CHECK(rel(sm.poissons_ratio, nu) < 1e-9);
  // The upper point is at half the recorded peak (the UCS, ringing included).
  double top = 0;
  for (const auto& q : c) top = std::max(top, q.axial_stress);
  CHECK(rel(sm.stress_high, 0.5 * top) < 1e-12);
  // A window of less than two spacings, or none, leaves the curve as it is.
  const auto same = rockdem::measure::moving_average(c, 1.9 * dt);
  const auto none = rockdem::measure::moving_average(c, 0);
  int changed = 0;
  for (std::size_t i = 0; i < c.size(); ++i)
    changed +=
        (same[i].axial_stress != c[i].axial_stress) + (none[i].axial_stress != c[i].axial_stress);
  CHECK(changed == 0);
  // A negative or infinite window is refused by name, with the range.
  for (double bad :
       {-1e-6, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    try {
      (void)rockdem::measure::moving_average(c, bad);
      FAIL("no error for window " << bad);
    } catch (const rockdem::parameter_error& e) {
      const std::string m = e.what();
      CHECK(m.find("smoothing_window") != std::string::npos);
      CHECK(m.find("[0, inf)") != std::string::npos);
    }
  }
  // The half-width shrinks at the ends to stay centred: point 0 as it was, point 1 the mean of
  // points 0-2, point 7 the mean of points 2-12.
  const auto avg = rockdem::measure::moving_average(c, P);
  CHECK(avg[0].axial_stress == c[0].axial_stress);
  CHECK(avg[1].axial_stress ==
        doctest::Approx((c[0].axial_stress + c[1].axial_stress + c[2].axial_stress) / 3));
  double m7 = 0;
  for (int i = 2; i <= 12; ++i) m7 += c[static_cast<std::size_t>(i)].axial_stress / 11;
  CHECK(avg[7].axial_stress == doctest::Approx(m7));
  // On a curve without ringing (the synthetic one, 1 us apart) the smoothed reading is the raw.
  auto smooth = synthetic(false);
  for (std::size_t i = 0; i < smooth.size(); ++i) smooth[i].time = 1e-6 * static_cast<double>(i);
  CHECK(rel(rockdem::measure::smoothed_secant_moduli(smooth, 9e-6).youngs_modulus, E) < 1e-9);
}

TEST_CASE("classify: Class I when the axial strain keeps growing, Class II when it falls back") {
  using rockdem::measure::classify;
  CHECK(classify(synthetic(false)) == behaviour::class_I);
  CHECK(classify(synthetic(true)) == behaviour::class_II);
  CHECK(std::string(rockdem::measure::to_string(behaviour::class_II)) == "class_II");
  // A specimen that bends back by 10% of the peak strain is Class II (tolerance 2%).
  CHECK(classify(synthetic(true, nu, 5e-20, 200, 0.10)) == behaviour::class_II);
}

TEST_CASE("classify: an elastic unloading after the peak is not a branch of failure") {
  using rockdem::measure::classify;
  // synthetic()'s loading to the peak (linear with modulus E up to 60% of it), then 32 points from
  // 97% to 45% of the peak with the axial strain falling back by m (peak - s) / E: m = 1 unloads
  // the intact specimen elastically, m = 1.25 a damaged one (modulus 0.8 E), m = 0.5 is a branch
  // along which cracks hold half of the strain. The unloading share is m, and only the branch is
  // Class II.
  const auto fall = [](double m) {
    auto c = synthetic(false);
    c.resize(201);
    const curve_point top = c.back();
    for (double s : gradual(30)) {
      const double eps = top.axial_strain - m * (1.0 - s) * peak / E;
      c.push_back(pt(eps, top.radial_strain * (2.0 - s), s * peak));
    }
    return c;
  };
  for (double m : {1.0, 1.25, 0.5}) {
    CAPTURE(m);
    const auto f = describe_fall(fall(m));
    CHECK(f.complete);
    CHECK(f.points == 30);
    CHECK(rel(f.unloading, m) < 1e-9);
    CHECK(classify(fall(m)) == (m < 0.9 ? behaviour::class_II : behaviour::failed_beyond_control));
  }
  // The threshold is an option: at 1.3 the damaged specimen's unloading passes.
  CHECK(classify(fall(1.25), classify_options{.max_unloading = 1.3}) == behaviour::class_II);
  // A fall that does not reach 50% of the peak is not judged on it.
  auto stopped = fall(1.0);
  stopped.pop_back();
  CHECK(describe_fall(stopped).unloading == 0.0);
}

TEST_CASE("classify: borderline curves") {
  using rockdem::measure::classify;
  const auto base = synthetic(false);
  const std::size_t ip = 200;  // the peak of synthetic()
  const double eps_peak = base[ip].axial_strain;

  SUBCASE("post-peak noise smaller than the tolerance stays Class I") {
    // A steep Class I softening (stress -0.8% of the peak a point, strain +0.05% of the peak
    // strain a point) with an axial-strain jitter of -1% of the peak strain on every other point:
    // the first point below 95% of the peak (i = 7) lies 1% - 0.35% = 0.65% below the peak
    // strain, under the 2% tolerance.
    auto c = std::vector<curve_point>(base.begin(), base.begin() + ip + 1);
    for (int i = 1; i <= 100; ++i)
      c.push_back(pt(eps_peak * (1.0 + 0.0005 * i - (i % 2 ? 0.01 : 0.0)), base[ip].radial_strain,
                     peak * (1.0 - 0.008 * i)));
    REQUIRE(c[ip + 7].axial_strain < eps_peak);  // the noise does bring the strain back
    REQUIRE(c[ip + 7].axial_stress < 0.95 * peak);
    CHECK(classify(c) == behaviour::class_I);
    // The same curve with a 0.5% tolerance is Class II (0.65% > 0.5%; the fall from 95% to 50%
    // has 56 recorded points, no reloading): the tolerance decides.
    CHECK(classify(c, classify_options{.tolerance = 0.005}) == behaviour::class_II);
    CHECK(classify(c, classify_options{.tolerance = 0.007}) == behaviour::class_I);
  }
  SUBCASE("a retreat of 1.5% of the peak strain is below the 2% tolerance, 2.5% above it") {
    CHECK(classify(synthetic(true, nu, 5e-20, 200, 0.015)) == behaviour::class_I);
    CHECK(classify(synthetic(true, nu, 5e-20, 200, 0.025)) == behaviour::class_II);
  }
  SUBCASE("a retreat while the stress is still above 95% of the peak does not count") {
    // Just after the peak the strain falls back 10% while the stress stays at 97% of the peak,
    // then the specimen softens with growing strain: Class I (the drop rule of Fig 1: the
    // strain must fall while the stress falls).
    auto c = std::vector<curve_point>(base.begin(), base.begin() + ip + 1);
    c.push_back(pt(0.95 * eps_peak, base[ip].radial_strain, 0.98 * peak));
    c.push_back(pt(0.90 * eps_peak, base[ip].radial_strain, 0.97 * peak));
    for (int i = 1; i <= 50; ++i)
      c.push_back(
          pt(eps_peak * (1.0 + 0.01 * i), base[ip].radial_strain, peak * (0.97 - 0.01 * i)));
    CHECK(classify(c) == behaviour::class_I);
    // With the fall starting at 99% of the peak the retreat counts (49 points from 99% to 50%).
    CHECK(classify(c, classify_options{.upper = 0.99}) == behaviour::class_II);
  }
  SUBCASE("a curve that ends at its peak is Class I") {
    auto c = std::vector<curve_point>(base.begin(), base.begin() + ip + 1);
    CHECK(classify(c) == behaviour::class_I);
  }
}

TEST_CASE("classify: Class II only for a followed fall, failed_beyond_control otherwise") {
  using rockdem::measure::classify;
  using rockdem::measure::describe_fall;
  CHECK(std::string(rockdem::measure::to_string(behaviour::failed_beyond_control)) ==
        "failed_beyond_control");
  CHECK(std::string(rockdem::measure::to_string(behaviour::class_I)) == "class_I");

  SUBCASE("30 points falling gradually from 95% to 50%, the strain retreating: Class II") {
    const auto c = with_fall(30);
    const auto f = describe_fall(c);
    CHECK(f.peak == 200);
    CHECK(f.first == 202);  // the point at 97% is not yet in the fall
    CHECK(f.end == 232);    // the point at 45%
    CHECK(f.complete);
    CHECK(f.points == 30);
    CHECK(f.retreat == doctest::Approx(0.3));
    CHECK(f.max_rise == 0);
    CHECK(f.max_drop == doctest::Approx(0.06));  // 51% to 45%, the point that ends the fall
    CHECK_FALSE(f.intervals_logged);
    CHECK(classify(c) == behaviour::class_II);
  }
  SUBCASE("the same fall between two recorded points: failed_beyond_control") {
    // 97% of the peak, then 45%: the stress passed 95% to 50% with nothing recorded.
    const auto c = with_fall(0);
    const auto f = describe_fall(c);
    CHECK(f.points == 0);
    CHECK(f.retreat == doctest::Approx(0.3));
    CHECK(classify(c) == behaviour::failed_beyond_control);
    // Seven points (the fall of the 2,001-disk radial run at its defaults) are not enough either.
    CHECK(classify(with_fall(7)) == behaviour::failed_beyond_control);
  }
  SUBCASE("load-unload loops of 20 MPa on the way down: failed_beyond_control") {
    // Down to 80% of the 200 MPa peak, up 20 MPa to 90%, down to 72%, up to 82%, ... in steps of
    // at most 2% of the peak: plenty of points, no large drop, but reloading by 10% of the peak,
    // more than the 5% allowed.
    const auto loops = after_peak(through({0.94, 0.80, 0.90, 0.72, 0.82, 0.64, 0.74, 0.51}, 0.02));
    const auto f = describe_fall(loops);
    CHECK(f.points >= 40);
    CHECK(f.max_drop <= 0.06);  // the last step, 51% to 45%
    CHECK(f.max_rise == doctest::Approx(0.10));
    CHECK(classify(loops) == behaviour::failed_beyond_control);
    // A ringing of 2% of the peak on the way down is not cycling: Class II.
    const auto ringing =
        after_peak(through({0.94, 0.80, 0.82, 0.72, 0.74, 0.64, 0.66, 0.51}, 0.02));
    CHECK(describe_fall(ringing).max_rise == doctest::Approx(0.02));
    CHECK(classify(ringing) == behaviour::class_II);
    // The threshold is an option: with 1% the ringing counts as cycling.
    CHECK(classify(ringing, classify_options{.max_rise = 0.01}) ==
          behaviour::failed_beyond_control);
  }
  SUBCASE("hovering below 95% with enough points, then a collapse: failed_beyond_control") {
    // 30 points between 93% and 90% of the peak, then 88% and 2%: the points are there, but the
    // stress falls by 86% of the peak between two of them.
    std::vector<double> s{0.97};
    for (int j = 0; j < 30; ++j) s.push_back(0.93 - 0.001 * j);
    s.push_back(0.88);
    s.push_back(0.02);
    const auto c = after_peak(s);
    const auto f = describe_fall(c);
    CHECK(f.points == 31);
    CHECK(f.max_drop == doctest::Approx(0.86));
    CHECK(classify(c) == behaviour::failed_beyond_control);
    // A sudden fall with the strain growing stays Class I: the drop is not read then.
    CHECK(classify(after_peak(s, -0.1)) == behaviour::class_I);
  }
  SUBCASE("Class I: the strain keeps growing, followed or not") {
    CHECK(classify(with_fall(30, -0.2)) == behaviour::class_I);
    CHECK(classify(with_fall(0, -0.2)) == behaviour::class_I);  // a sudden fall, strain growing
    CHECK(classify(synthetic(false)) == behaviour::class_I);
  }
  SUBCASE("19 points between 95% and 50% are too few, 20 enough") {
    CHECK(describe_fall(with_fall(19)).points == 19);
    CHECK(classify(with_fall(19)) == behaviour::failed_beyond_control);
    CHECK(describe_fall(with_fall(20)).points == 20);
    CHECK(classify(with_fall(20)) == behaviour::class_II);
    CHECK(classify(with_fall(20), classify_options{.min_points = 21}) ==
          behaviour::failed_beyond_control);
  }
  SUBCASE("with a log of the control intervals: 10 in tolerance within the fall, not 9") {
    const auto c = with_fall(30);  // fall points 202..231, steps 20200..23100
    std::vector<control_interval> log;
    for (std::uint64_t k = 1; k <= 50; ++k) log.push_back({400 * k, 0.01, 0});  // before the fall
    for (std::uint64_t k = 0; k < 10; ++k) log.push_back({20200 + 300 * k, 0.02, 0});
    log.push_back({23200, 0.01, 0});  // at the point below 50%: after the fall
    auto f = describe_fall(c, {}, log);
    CHECK(f.intervals_logged);
    CHECK(f.intervals == 10);
    CHECK(f.intervals_out_of_tolerance == 0);
    CHECK(classify(c, {}, log) == behaviour::class_II);
    // One interval fewer within the fall: not followed.
    auto nine = log;
    nine.erase(nine.begin() + 50);
    CHECK(describe_fall(c, {}, nine).intervals == 9);
    CHECK(classify(c, {}, nine) == behaviour::failed_beyond_control);
    // Ten, but one accepted out of tolerance: not followed.
    auto missed = log;
    missed[55].out_of_tolerance = 1;
    missed[55].error = 0.2;
    CHECK(describe_fall(c, {}, missed).intervals_out_of_tolerance == 1);
    CHECK(classify(c, {}, missed) == behaviour::failed_beyond_control);
    // An interval out of tolerance outside the fall does not count.
    auto before = log;
    before[3].out_of_tolerance = 1;
    CHECK(classify(c, {}, before) == behaviour::class_II);
    // The curve criteria still apply with a log: the sudden fall has no interval in it.
    CHECK(classify(with_fall(0), {}, log) == behaviour::failed_beyond_control);
  }
  SUBCASE("a curve stopped before 50% of the peak is judged on what was recorded") {
    // 20 points from 94% to 51%, no point below 50%.
    const auto c = after_peak(gradual(20, true));
    const auto f = describe_fall(c);
    CHECK_FALSE(f.complete);
    CHECK(f.end == c.size());
    CHECK(f.points == 20);
    CHECK(classify(c) == behaviour::class_II);
    CHECK(classify(after_peak(gradual(5, true))) == behaviour::failed_beyond_control);
  }
  SUBCASE("thresholds out of range are refused by name") {
    const auto c = with_fall(30);
    CHECK_THROWS_WITH_AS((void)classify(c, classify_options{.lower = 0}),
                         doctest::Contains("classify lower"), rockdem::parameter_error);
    CHECK_THROWS_WITH_AS((void)classify(c, classify_options{.upper = 0.4}),
                         doctest::Contains("classify upper"), rockdem::parameter_error);
    CHECK_THROWS_WITH_AS((void)classify(c, classify_options{.max_rise = -1}),
                         doctest::Contains("classify max_rise"), rockdem::parameter_error);
    CHECK_THROWS_WITH_AS((void)classify(c, classify_options{.max_drop = 0}),
                         doctest::Contains("classify max_drop"), rockdem::parameter_error);
  }
}

TEST_CASE("peak_index") {
  using rockdem::measure::peak_index;
  const auto c = synthetic(true);
  CHECK(peak_index(c) == 200);
  std::vector<curve_point> v{pt(0, 0, 1), pt(0, 0, 5), pt(0, 0, 3), pt(0, 0, 7), pt(0, 0, 2)};
  CHECK(peak_index(v) == 3);
  v[0].axial_stress = 9;
  CHECK(peak_index(v) == 0);
  v.back().axial_stress = 10;
  CHECK(peak_index(v) == 4);
  CHECK(peak_index({pt(0, 0, -1)}) == 0);
  CHECK_THROWS_AS((void)peak_index({}), rockdem::parameter_error);
}
