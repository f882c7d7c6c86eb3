#pragma once
/// @file
/// @brief The stress-strain curve and what is read off it: UCS, secant Young's modulus and
/// Poisson's ratio (section 3.1: between the stress at radial strain -0.01% and at 50% of the
/// peak), and whether the curve is Class I, Class II along a followed post-peak fall, or a fall
/// that outran the control (Fig 1; classify).

#include "rockdem/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace rockdem::measure {

/// @brief One recorded point of a test.
struct curve_point {
  std::uint64_t step = 0;
  double time = 0;                 ///< s
  double axial_strain = 0;         ///< eq 25, positive in shortening
  double radial_strain = 0;        ///< eq 26, negative when the specimen widens
  double axial_stress = 0;         ///< Pa, positive in compression
  double platen_velocity = 0;      ///< m/s, positive when loading
  double platen_displacement = 0;  ///< m, positive when loading
  std::uint64_t tensile_cracks = 0;
  std::uint64_t shear_cracks = 0;
  double ae_energy = 0;  ///< cumulative eq 15 energy, J/m
};

/// @brief What the post-peak curve shows (Fig 1; classify): Class I, the axial strain keeps
/// growing after the peak; Class II, it falls back along a followed branch; failed_beyond_control,
/// it falls back, but the fall from the peak is not a followed branch (too few recorded points or
/// control intervals, an interval out of tolerance, or load-unload cycling): the failure outran
/// the control, and the curve does not show a Class II branch.
enum class behaviour { class_I, class_II, failed_beyond_control };

inline const char* to_string(behaviour b) {
  switch (b) {
    case behaviour::class_I:
      return "class_I";
    case behaviour::class_II:
      return "class_II";
    default:
      return "failed_beyond_control";
  }
}

/// @brief One control interval that a loading controller accepted, as the rig logs it
/// (lab::rig::interval_log; control::rollback logs every interval it accepts).
struct control_interval {
  std::uint64_t end_step = 0;  ///< the step at the end of the interval
  /// |feedback - target| at the end, relative to the controller's scale (control::
  /// sliding_rollback: the largest of the interval's checks)
  double error = 0;
  /// 1 when the interval was accepted out of tolerance (the best trial of the shortest interval,
  /// control::rollback::accept_best; a check out of it, control::sliding_rollback), else 0. An
  /// integer, not a bool: the log is written to checkpoints as raw bytes, and a bool would leave
  /// padding bytes in it.
  std::uint64_t out_of_tolerance = 0;
};

/// @brief Index of the peak stress.
inline std::size_t peak_index(const std::vector<curve_point>& c) {
  if (c.empty()) throw parameter_error("curve: no points");
  return static_cast<std::size_t>(std::max_element(c.begin(), c.end(),
                                                   [](const auto& a, const auto& b) {
                                                     return a.axial_stress < b.axial_stress;
                                                   }) -
                                  c.begin());
}

/// @brief Secant elastic constants of section 3.1.
struct elastic_constants {
  double youngs_modulus = 0;  ///< Pa
  double poissons_ratio = 0;
  double stress_low = 0, stress_high = 0;  ///< the two stresses of the secant, Pa
};

namespace detail {
/// Linear interpolation of point fields at parameter s between points i-1 and i.
inline curve_point lerp(const curve_point& a, const curve_point& b, double s) {
  curve_point p = a;
  p.axial_strain = a.axial_strain + s * (b.axial_strain - a.axial_strain);
  p.radial_strain = a.radial_strain + s * (b.radial_strain - a.radial_strain);
  p.axial_stress = a.axial_stress + s * (b.axial_stress - a.axial_stress);
  return p;
}

/// The secant of secant_moduli on `c` up to point `last`, the upper point at stress `target`.
inline elastic_constants secant_between(const std::vector<curve_point>& c, std::size_t last,
                                        double target, double radial_threshold) {
  std::optional<curve_point> lo, hi;
  for (std::size_t i = 1; i <= last; ++i) {
    const auto &a = c[i - 1], &b = c[i];
    if (!lo && b.radial_strain <= radial_threshold && a.radial_strain > radial_threshold)
      lo = lerp(a, b, (radial_threshold - a.radial_strain) / (b.radial_strain - a.radial_strain));
    if (!hi && b.axial_stress >= target && a.axial_stress < target)
      hi = lerp(a, b, (target - a.axial_stress) / (b.axial_stress - a.axial_stress));
  }
  if (!lo)
    throw parameter_error("secant moduli: the radial strain never reaches -0.01% before the peak");
  if (!hi) throw parameter_error("secant moduli: the stress never reaches 50% of the peak");
  if (!(hi->axial_strain > lo->axial_strain))
    throw parameter_error(
        "secant moduli: the radial strain reaches -0.01% only after 50% of the peak stress");
  elastic_constants e;
  const double de1 = hi->axial_strain - lo->axial_strain;
  e.youngs_modulus = (hi->axial_stress - lo->axial_stress) / de1;
  e.poissons_ratio = -(hi->radial_strain - lo->radial_strain) / de1;
  e.stress_low = lo->axial_stress;
  e.stress_high = hi->axial_stress;
  return e;
}
}  // namespace detail

/// @brief E and nu as secants between the point where the radial strain first reaches
/// `radial_threshold` (paper: -0.01% = -1e-4) and the point where the stress first reaches
/// `fraction` (paper: 0.5) of the peak, both on the pre-peak branch, linearly interpolated.
inline elastic_constants secant_moduli(const std::vector<curve_point>& c,
                                       double radial_threshold = -1e-4, double fraction = 0.5) {
  const std::size_t ip = peak_index(c);
  return detail::secant_between(c, ip, fraction * c[ip].axial_stress, radial_threshold);
}

/// @brief The curve with its two strains and its stress replaced, point by point, by their mean
/// over the points within `window` / 2 seconds on either side, the half-width shrunk at the two
/// ends so that it stays centred (a straight stretch of the curve is kept exactly). The curve is
/// taken as recorded at a fixed number of steps (lab::rig); the half-width in points is
/// floor(window / 2 / (mean spacing)). A window of 0 (or under two spacings) returns the curve;
/// a negative or infinite one is refused (parameter_error).
inline std::vector<curve_point> moving_average(const std::vector<curve_point>& c, double window) {
  require_non_negative("smoothing_window", window);
  const std::size_t n = c.size();
  if (n < 3 || window == 0) return c;
  const double spacing = (c.back().time - c.front().time) / static_cast<double>(n - 1);
  if (!(spacing > 0)) throw parameter_error("moving_average: the curve's time does not advance");
  const auto h = static_cast<std::size_t>(std::floor(0.5 * window / spacing));
  if (h == 0) return c;
  std::vector<double> se(n + 1, 0.0), sr(n + 1, 0.0), ss(n + 1, 0.0);  // prefix sums
  for (std::size_t i = 0; i < n; ++i) {
    se[i + 1] = se[i] + c[i].axial_strain;
    sr[i + 1] = sr[i] + c[i].radial_strain;
    ss[i + 1] = ss[i] + c[i].axial_stress;
  }
  std::vector<curve_point> out = c;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = std::min({h, i, n - 1 - i});
    const std::size_t a = i - k, b = i + k + 1;
    const auto m = static_cast<double>(b - a);
    out[i].axial_strain = (se[b] - se[a]) / m;
    out[i].radial_strain = (sr[b] - sr[a]) / m;
    out[i].axial_stress = (ss[b] - ss[a]) / m;
  }
  return out;
}

/// @brief secant_moduli read on the curve averaged over `window` seconds (moving_average), with
/// the upper point at `fraction` of the recorded curve's own peak (the UCS). With the window one
/// period of the specimen's axial mode, the ringing that a change of the platen's speed starts
/// (about 1% of the stress at the paper's size, under the radial control's interval by interval
/// rate) no longer moves the secant's points; on a smooth curve the reading is unchanged.
inline elastic_constants smoothed_secant_moduli(const std::vector<curve_point>& c, double window,
                                                double radial_threshold = -1e-4,
                                                double fraction = 0.5) {
  const std::size_t ip = peak_index(c);
  return detail::secant_between(moving_average(c, window), ip, fraction * c[ip].axial_stress,
                                radial_threshold);
}

/// @brief The thresholds of classify. A Class II branch is a followed one: the stress falls from
/// `upper` to `lower` x the peak through at least `min_points` recorded points, by no more than
/// `max_drop` x the peak from one point to the next, without rising again by more than `max_rise`
/// x the peak, and, where the control intervals are logged, over at least `min_intervals`
/// accepted intervals each ending within the controller's tolerance.
struct classify_options {
  /// Share of the peak's axial strain by which the axial strain must fall back below its value at
  /// the peak (at a point after the peak with the stress below `upper` x the peak) to count.
  double tolerance = 0.02;
  double upper = 0.95;  ///< the fall starts at the first point after the peak below this x peak
  double lower = 0.5;   ///< and ends at the first point after that below this x peak
  /// Recorded points of the fall (after the peak, before the end) with the stress between `lower`
  /// and `upper` x the peak.
  std::size_t min_points = 20;
  /// Load-unload cycling: the largest rise of the stress during the fall above the lowest stress
  /// of the fall so far, as a share of the peak. The radial control's ringing is about 1% of the
  /// stress; a loop of 20 MPa at a 300 MPa peak is 6.7%.
  double max_rise = 0.05;
  /// A failure that outruns the control: the largest fall of the stress from one recorded point
  /// to the next, from the last point above `upper` x the peak to the end of the fall, as a share
  /// of the peak. A fall through `min_points` points from 95% to 50% averages 2.25% a point; a
  /// specimen that hovers near 90% of the peak and then collapses has enough points, but not this.
  double max_drop = 0.1;
  /// Accepted control intervals that end within the fall (from the fall's first point to its last
  /// point above `lower` x the peak); checked only when a log of the intervals is given.
  std::size_t min_intervals = 10;
  /// An unloading, not a branch of failure: the axial strain's retreat over the fall (from the
  /// last point above `upper` x the peak to the lowest strain up to the end of the fall) times the
  /// specimen's modulus (the secant from the first point at 20% of the peak to the first at 50%
  /// before it), over the stress's fall from that point to the end. The intact specimen unloaded
  /// elastically gives 1, a damaged one more (its modulus is lower); along a branch of failure
  /// the cracks that open keep the strain from falling back as far, and it is below 1. At 0.9 the
  /// cracks account for a tenth of the stress's fall at least.
  double max_unloading = 0.9;

  void validate() const {
    require_non_negative("classify tolerance", tolerance);
    require_open("classify lower", lower, 0.0, 1.0);
    if (!(upper > lower && upper <= 1.0))
      rockdem::detail::throw_range("classify upper", upper, "(lower, 1]");
    require_non_negative("classify max_rise", max_rise);
    require_positive("classify max_drop", max_drop);
    require_positive("classify max_unloading", max_unloading);
  }
};

/// @brief The fall after the peak as classify reads it: points `first` to `end` - 1 are the
/// recorded points of the fall, `end` the first point below `lower` x the peak (the curve's size
/// when none was recorded: `complete` false).
struct post_peak_fall {
  std::size_t peak = 0;    ///< index of the peak
  std::size_t first = 0;   ///< first point after the peak below `upper` x the peak (size: none)
  std::size_t end = 0;     ///< first point from `first` on below `lower` x the peak, or size
  bool complete = false;   ///< a point below `lower` x the peak was recorded
  std::size_t points = 0;  ///< points in [first, end) with the stress in [lower, upper] x peak
  /// How far the axial strain falls back below its value at the peak, as a share of it: the
  /// lowest axial strain of the points after the peak with the stress below `upper` x the peak,
  /// to the end of the curve. Zero when it does not fall back.
  double retreat = 0;
  double max_rise = 0;  ///< largest rise of the stress above the fall's running minimum, x peak
  /// Largest fall of the stress between two consecutive points, from point `first` - 1 to point
  /// `end` (or the last), x peak.
  double max_drop = 0;
  bool intervals_logged = false;  ///< a log of control intervals was given
  std::size_t intervals = 0;      ///< logged intervals ending from step(first) to step(end - 1)
  std::size_t intervals_out_of_tolerance = 0;  ///< of those, accepted out of tolerance
  /// The fall's retreat times the specimen's modulus over its stress fall
  /// (classify_options::max_unloading); 0 when the fall is not complete or the curve before the
  /// peak does not cross 20% and 50% of it.
  double unloading = 0;
};

/// @brief Read the fall after the peak of `c` (post_peak_fall), with the accepted control
/// intervals of the run in `intervals` if they are logged (none: not counted).
inline post_peak_fall describe_fall(const std::vector<curve_point>& c,
                                    const classify_options& o = {},
                                    const std::vector<control_interval>& intervals = {}) {
  o.validate();
  post_peak_fall f;
  f.peak = peak_index(c);
  const double s_peak = c[f.peak].axial_stress;
  const double eps_peak = c[f.peak].axial_strain;
  const double hi = o.upper * s_peak, lo = o.lower * s_peak;
  const std::size_t n = c.size();
  f.first = f.peak + 1;
  while (f.first < n && !(c[f.first].axial_stress < hi)) ++f.first;
  f.end = f.first;
  while (f.end < n && !(c[f.end].axial_stress < lo)) ++f.end;
  f.complete = f.end < n;
  double eps_min = eps_peak;
  for (std::size_t i = f.first; i < n; ++i)
    if (c[i].axial_stress < hi) eps_min = std::min(eps_min, c[i].axial_strain);
  f.retreat = eps_peak != 0 ? (eps_peak - eps_min) / std::abs(eps_peak) : 0.0;
  double s_min = INFINITY;
  for (std::size_t i = f.first; i < f.end; ++i) {
    const double s = c[i].axial_stress;
    if (s <= hi) ++f.points;
    s_min = std::min(s_min, s);
    f.max_rise = std::max(f.max_rise, (s - s_min) / s_peak);
  }
  for (std::size_t i = f.first; i < std::min(f.end + 1, n); ++i)
    f.max_drop = std::max(f.max_drop, (c[i - 1].axial_stress - c[i].axial_stress) / s_peak);
  if (f.complete && f.first > f.peak) {
    std::size_t i20 = 0;
    while (i20 < f.peak && c[i20].axial_stress < 0.2 * s_peak) ++i20;
    std::size_t i50 = i20;
    while (i50 < f.peak && c[i50].axial_stress < 0.5 * s_peak) ++i50;
    const double de = c[i50].axial_strain - c[i20].axial_strain;
    const std::size_t a = f.first - 1;  // the last point above `upper` x the peak
    const double ds = c[a].axial_stress - c[f.end].axial_stress;
    if (i50 < f.peak && de > 0.0 && ds > 0.0) {
      const double modulus = (c[i50].axial_stress - c[i20].axial_stress) / de;
      double lowest = c[a].axial_strain;
      for (std::size_t i = a; i <= f.end; ++i) lowest = std::min(lowest, c[i].axial_strain);
      f.unloading = modulus * (c[a].axial_strain - lowest) / ds;
    }
  }
  f.intervals_logged = !intervals.empty();
  if (f.end > f.first)
    for (const auto& k : intervals)
      if (k.end_step >= c[f.first].step && k.end_step <= c[f.end - 1].step) {
        ++f.intervals;
        f.intervals_out_of_tolerance += k.out_of_tolerance != 0;
      }
  return f;
}

/// @brief The verdict on a fall read by describe_fall: Class I when the axial strain does not
/// fall back by more than `o.tolerance` of the peak's; else Class II when the fall is a followed
/// branch (classify_options: at least `min_points` points, no fall between two points above
/// `max_drop`, no rise above `max_rise`, a retreat short of an elastic unloading's,
/// `max_unloading`, and with a log at least `min_intervals` intervals, none out of tolerance); else
/// failed_beyond_control.
inline behaviour classify(const post_peak_fall& f, const classify_options& o = {}) {
  if (!(f.retreat > o.tolerance)) return behaviour::class_I;
  const bool followed = f.points >= o.min_points && f.max_drop <= o.max_drop &&
                        f.max_rise <= o.max_rise && f.unloading <= o.max_unloading &&
                        (!f.intervals_logged ||
                         (f.intervals >= o.min_intervals && f.intervals_out_of_tolerance == 0));
  return followed ? behaviour::class_II : behaviour::failed_beyond_control;
}

/// @brief Class I, Class II or failed_beyond_control (Fig 1) from the curve and, where given, the
/// log of the accepted control intervals (lab::rig::interval_log). Class I: after the peak the
/// axial strain does not fall back below its value at the peak (by more than `tolerance` of it) at
/// any point with the stress below `upper` x the peak. Class II: it falls back, and the fall from
/// `upper` to `lower` x the peak (describe_fall: from the first point below `upper` to the first
/// below `lower`) is followed: at least `min_points` recorded points with the stress between
/// `lower` and `upper` x the peak, the stress never falling by more than `max_drop` x the peak
/// from one point to the next (the failure does not outrun the recording), never rising again by
/// more than `max_rise` x the peak (no load-unload cycling), and, with a log, at least
/// `min_intervals` accepted intervals
/// ending within the fall, none of them accepted out of the controller's tolerance. Otherwise
/// failed_beyond_control. A curve that ends before its stress falls below `lower` x the peak (a
/// run stopped at 70% of the peak, say) is judged on the part that was recorded
/// (post_peak_fall::complete tells). Without a log (an axial or servo control, a curve read from a
/// file) the intervals are not checked; nor is the tracking between two interval ends.
inline behaviour classify(const std::vector<curve_point>& c, const classify_options& o = {},
                          const std::vector<control_interval>& intervals = {}) {
  return classify(describe_fall(c, o, intervals), o);
}

}  // namespace rockdem::measure
