#pragma once
/// @file
/// @brief Calibration of the four micro parameters of section 3.3 (Fig 7): the particle Young's
/// modulus E_p and Poisson's ratio nu_p (eq 9-12, 16-21) and the bond tensile and shear
/// strengths sigma_c and tau_c (section 2.2) are adjusted until the model's UCS, Young's
/// modulus E and Poisson's ratio nu (axial-control UCS test, section 3.1 secants) and its
/// Brazilian tensile strength meet targets (Table 1 for Aspo diorite) within tolerances.
///
/// The algorithm is a damped quasi-Newton (Broyden) iteration on a map whose shape is known:
///  - coordinates z = (ln E_p, rho, ln sigma_c, ln tau_c), where rho = ks / kn of eq 9-10 for a
///    bond between equal disks, 1 / (1 + 2 (1 + nu_p) / kappa): the macro nu is close to linear
///    in rho, which it is not in nu_p (on the 2,000-disk specimen dnu/dnu_p is -0.17 between
///    nu_p 0.2 and 0, and -0.31 between 0 and -0.3; dnu/drho -0.91 and -1.17);
///  - responses w = (ln E, nu, ln UCS, ln sigma_t), so that "E scales with E_p" and "the
///    strengths scale the failure stresses" are linear statements;
///  - the first Jacobian (`calibration_options::prior`) is measured on the paper's specimen with
///    2,000 disks (seed 1): the E_p and rho columns about Table 2's Case 1 (E_p x 0.68: E ~
///    E_p^1.01, the strengths unchanged; nu_p 0.2 -> -0.3: nu falls by 1.08 per unit of rho,
///    E rises by 1.26 and sigma_t by 1.84 in log terms, stiffer shear springs), the strength
///    columns as secants over the region calibrations cross (both strengths x 0.8 at Case 1, and
///    tau_c / sigma_c 4 -> 8 at E_p 95 GPa, nu_p -0.2): UCS ~ sigma_c^0.25 tau_c^0.8, sigma_t ~
///    sigma_c^0.85 tau_c^0.05, and nu 0.20 lower per unit of ln sigma_c (fewer tensile cracks
///    open below 50% of the peak, whose dilatancy the secant nu includes) and 0.12 higher per
///    unit of ln tau_c. The local derivatives at Case 1 are no guide for the strengths: there
///    sigma_t still depends on tau_c (0.39) as much as on sigma_c (0.36), which makes UCS and
///    sigma_t move together and the first Newton step absurd (sigma_c x 5, tau_c / 5);
///  - each trial steps from the best trial so far (the least sum of squared errors in tolerance
///    units, or one that meets every target) by the Levenberg-Marquardt solution of
///    min |W (J dz - (w* - w))|^2 + mu |S dz|^2 (W = 1 / tolerance; S = 1 / the step limits
///    `max_log_step` and `max_rho_step`) on the free directions, mu the smallest that keeps every
///    |S dz| within a trust factor, which halves after a step that made things worse (down to
///    `min_trust`); nu_p is held at a bound it would cross;
///  - after each trial the Jacobian takes Broyden's rank-one update
///    J += (dw - J dz) dz^T / (dz^T dz) from the trial and the one it stepped from.
/// A target that the linear model, anchored at the best trial, predicts to stay out of
/// tolerance even when the step (within `reach` full steps) aims at it alone, on two trials in
/// a row (the best one evaluated at the bound of nu_p when a bound is in the way), is
/// unreachable: it leaves the problem, nu_p stays at that bound, and the run stops once every
/// other target is met, naming it with the closest value reached. One that can be met alone but
/// not with the others (too many parameters fixed) is reported the same way.
///
/// The simulations are a callable passed in, `macro_properties run(const micro_parameters&,
/// const measurement_request&)`, so that the algorithm can be tested with a cheap specimen or an
/// analytic map; run_macro_tests is the paper's (an axial-control UCS test and a Brazilian
/// test).

#include "rockdem/control/axial_strain.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/io/json.hpp"
#include "rockdem/lab/brazilian.hpp"
#include "rockdem/lab/paper_parameters.hpp"
#include "rockdem/lab/paper_ucs.hpp"
#include "rockdem/lab/ucs.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace rockdem::lab {

/// @brief The four tuning parameters of Table 2, SI units.
struct micro_parameters {
  double youngs_modulus = 146.0e9;   ///< E_p, Pa (eq 9-12, 16)
  double poissons_ratio = 0.2;       ///< nu_p (eq 10, 12, 16, 21)
  double tensile_strength = 60.0e6;  ///< sigma_c, Pa (bond break criterion 1)
  double shear_strength = 245.0e6;   ///< tau_c, Pa (bond break criterion 2)

  /// @brief tau_c / sigma_c, the "shear/tensile strength ratio" of Table 4.
  double strength_ratio() const { return shear_strength / tensile_strength; }
  void validate() const {
    require_positive("particle_youngs_modulus", youngs_modulus);
    require_open("particle_poissons_ratio", poissons_ratio, -1.0, 0.5);
    require_positive("bond_tensile_strength", tensile_strength);
    require_positive("bond_shear_strength", shear_strength);
  }
};

/// @brief The micro parameters of a paper_parameters (which holds them in GPa and MPa).
inline micro_parameters micro_of(const paper_parameters& p) {
  return {p.youngs_GPa * 1e9, p.poisson, p.tensile_MPa * 1e6, p.shear_MPa * 1e6};
}
/// @brief `p` with its four tuning parameters replaced by `m`.
inline paper_parameters with_micro(paper_parameters p, const micro_parameters& m) {
  p.youngs_GPa = m.youngs_modulus / 1e9;
  p.poisson = m.poissons_ratio;
  p.tensile_MPa = m.tensile_strength / 1e6;
  p.shear_MPa = m.shear_strength / 1e6;
  return p;
}

/// @brief The four macroscopic properties, SI units; NaN where not measured.
struct macro_properties {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  double ucs = nan;               ///< Pa, peak axial stress under axial control
  double youngs_modulus = nan;    ///< Pa, section 3.1 secant
  double poissons_ratio = nan;    ///< section 3.1 secant
  double tensile_strength = nan;  ///< Pa, Brazilian 2 F / (pi D)
};

/// @brief One of the four macroscopic properties, in the order of macro_properties.
enum class property : std::size_t { ucs, youngs_modulus, poissons_ratio, tensile_strength };
inline constexpr std::array<property, 4> all_properties = {
    property::ucs, property::youngs_modulus, property::poissons_ratio, property::tensile_strength};

/// @brief The key of a property in calibration.json and in messages.
inline const char* key_of(property p) {
  constexpr std::array<const char*, 4> k = {"ucs_MPa", "youngs_modulus_GPa", "poissons_ratio",
                                            "tensile_strength_MPa"};
  return k[static_cast<std::size_t>(p)];
}
/// @brief The property's identifier in messages and flags (`--target_<id>...`).
inline const char* id_of(property p) {
  constexpr std::array<const char*, 4> k = {"ucs", "youngs_modulus", "poissons_ratio",
                                            "tensile_strength"};
  return k[static_cast<std::size_t>(p)];
}
/// @brief The property's name in prose.
inline const char* name_of(property p) {
  constexpr std::array<const char*, 4> k = {"UCS", "Young's modulus", "Poisson's ratio",
                                            "tensile strength"};
  return k[static_cast<std::size_t>(p)];
}
/// @brief Factor from SI to the unit in which a property is quoted (MPa, GPa, 1).
inline double display_scale(property p) {
  constexpr std::array<double, 4> s = {1e-6, 1e-9, 1.0, 1e-6};
  return s[static_cast<std::size_t>(p)];
}
inline const char* display_unit(property p) {
  constexpr std::array<const char*, 4> u = {" MPa", " GPa", "", " MPa"};
  return u[static_cast<std::size_t>(p)];
}

inline double get(const macro_properties& m, property p) {
  switch (p) {
    case property::ucs:
      return m.ucs;
    case property::youngs_modulus:
      return m.youngs_modulus;
    case property::poissons_ratio:
      return m.poissons_ratio;
    default:
      return m.tensile_strength;
  }
}
inline double& get(macro_properties& m, property p) {
  switch (p) {
    case property::ucs:
      return m.ucs;
    case property::youngs_modulus:
      return m.youngs_modulus;
    case property::poissons_ratio:
      return m.poissons_ratio;
    default:
      return m.tensile_strength;
  }
}

/// @brief A target value with its tolerance: relative (a fraction of the value) or absolute.
struct target {
  double value = 0;
  double tolerance = 0.02;
  bool relative = true;
  bool enabled = true;  ///< false: measured and reported, but not calibrated

  /// @brief Signed error of `achieved`: (a - v) / v when relative, a - v when absolute.
  double error(double achieved) const {
    return relative ? (achieved - value) / value : achieved - value;
  }
  bool met(double achieved) const {
    return std::isfinite(achieved) && std::abs(error(achieved)) <= tolerance;
  }
};

/// @brief What the model must reproduce. Defaults: Table 1 (Aspo diorite, radial strain
/// control: UCS 195.1 MPa, E 67.4 GPa, nu 0.27, Brazilian 15.5 MPa) with the tolerances UCS 2%,
/// E 2%, nu 0.01 (absolute), tensile strength 3%.
struct calibration_targets {
  target ucs{195.1e6, 0.02, true, true};
  target youngs_modulus{67.4e9, 0.02, true, true};
  target poissons_ratio{0.27, 0.01, false, true};
  target tensile_strength{15.5e6, 0.03, true, true};

  const target& operator[](property p) const {
    switch (p) {
      case property::ucs:
        return ucs;
      case property::youngs_modulus:
        return youngs_modulus;
      case property::poissons_ratio:
        return poissons_ratio;
      default:
        return tensile_strength;
    }
  }
  target& operator[](property p) { return const_cast<target&>(std::as_const(*this)[p]); }
  void validate() const {
    bool any = false;
    for (const property p : all_properties) {
      const target& t = (*this)[p];
      const std::string k = std::string("target ") + key_of(p);
      if (!t.enabled) continue;
      any = true;
      if (p == property::poissons_ratio)
        require_open(k, t.value, -1.0, 1.0);  // 2D plane stress: -1 < nu < 1
      else
        require_positive(k, t.value);
      require_positive(k + " tolerance", t.tolerance);
    }
    if (!any) throw parameter_error("calibration: no target enabled (enable at least one)");
  }
};

/// @brief Which tests a trial needs: the compression test for UCS, E and nu; the Brazilian test
/// for the tensile strength.
struct measurement_request {
  bool compression = true;
  bool tension = true;
};

inline measurement_request request_for(const calibration_targets& t) {
  return {t.ucs.enabled || t.youngs_modulus.enabled || t.poissons_ratio.enabled,
          t.tensile_strength.enabled};
}

/// @brief ks / kn of eq 9-10 for a bond between equal disks (D = L): 1 / (1 + phi) with
/// phi = 2 (1 + nu_p) / kappa; the calibration's coordinate for nu_p (the file comment).
inline double bond_stiffness_ratio(double nu_p, double kappa = 5.0 / 6.0) {
  return 1.0 / (1.0 + 2.0 * (1.0 + nu_p) / kappa);
}
/// @brief The inverse of bond_stiffness_ratio.
inline double poissons_ratio_for_stiffness_ratio(double rho, double kappa = 5.0 / 6.0) {
  return (1.0 / rho - 1.0) * kappa / 2.0 - 1.0;
}

/// @brief How the calibration proceeds.
struct calibration_options {
  /// Parameters held at their starting values. `fix_strength_ratio` keeps tau_c / sigma_c
  /// (Table 4) and scales both strengths together.
  bool fix_youngs_modulus = false, fix_poissons_ratio = false, fix_tensile_strength = false,
       fix_shear_strength = false, fix_strength_ratio = false;
  std::size_t max_trials = 20;       ///< simulations (trials) at most, the first one included
  double min_poissons_ratio = -0.9;  ///< bounds of nu_p
  double max_poissons_ratio = 0.49;
  double max_log_step = 0.7;  ///< largest change of ln E_p, ln sigma_c or ln tau_c in one trial
  double max_rho_step = 0.1;  ///< largest change of rho (bond_stiffness_ratio) in one trial
  double min_trust = 0.25;    ///< the trust factor on the step limits halves down to this
  double reach = 3;           ///< reachability is judged within this many full steps
  /// The first Jacobian d(ln E, nu, ln UCS, ln sigma_t) / d(ln E_p, rho, ln sigma_c, ln tau_c),
  /// row by row (the file comment: measured on 2,000 disks).
  std::array<std::array<double, 4>, 4> prior = {{{1.01, 1.26, 0.06, -0.08},
                                                 {0.01, -1.08, -0.20, 0.12},
                                                 {0.00, 0.06, 0.25, 0.80},
                                                 {-0.05, 1.84, 0.85, 0.05}}};

  void validate() const {
    if (max_trials < 1) throw parameter_error("max_trials = 0; allowed range [1, inf)");
    require_open("min_particle_poissons_ratio", min_poissons_ratio, -1.0, 0.5);
    require_open("max_particle_poissons_ratio", max_poissons_ratio, min_poissons_ratio, 0.5);
    require_positive("max_log_step", max_log_step);
    require_positive("max_rho_step", max_rho_step);
    for (const auto& row : prior)
      for (const double v : row)
        if (!std::isfinite(v)) throw parameter_error("calibration prior: non-finite entry");
  }
};

/// @brief One simulation of the calibration (a UCS test and, when asked, a Brazilian test).
struct calibration_trial {
  micro_parameters parameters;
  macro_properties results;
  double seconds = 0;                                      ///< wall time of the runner
  double merit = std::numeric_limits<double>::infinity();  ///< max |error| / tolerance
  bool met = false;                                        ///< every target still required is met
};

/// @brief A target the calibration did not meet.
struct unmet_target {
  property which = property::ucs;
  double target = 0;         ///< SI
  double closest = 0;        ///< the achieved value closest to the target over all trials, SI
  std::size_t trial = 0;     ///< where it was reached (0-based)
  bool unreachable = false;  ///< declared unreachable (rather than out of trials)
  std::string reason;
};

/// @brief The outcome: the best trial's parameters and results, every trial, and what was not
/// met.
struct calibration_result {
  bool converged = false;  ///< every enabled target met
  std::size_t best = 0;    ///< index of the best trial
  micro_parameters parameters;
  macro_properties achieved;
  std::vector<calibration_trial> trials;
  std::vector<unmet_target> unmet;
  std::string message;  ///< empty when converged; one line per unmet target otherwise
};

namespace detail::calibration {

using vec4 = Eigen::Vector4d;
using mat4 = Eigen::Matrix4d;

inline vec4 coordinates(const micro_parameters& m) {
  return {std::log(m.youngs_modulus), bond_stiffness_ratio(m.poissons_ratio),
          std::log(m.tensile_strength), std::log(m.shear_strength)};
}
inline micro_parameters parameters(const vec4& z) {
  return {std::exp(z[0]), poissons_ratio_for_stiffness_ratio(z[1]), std::exp(z[2]), std::exp(z[3])};
}
/// w = (ln E, nu, ln UCS, ln sigma_t): NaN where not measured (or not positive).
inline vec4 responses(const macro_properties& m) {
  const auto lg = [](double v) {
    return v > 0 && std::isfinite(v) ? std::log(v) : std::numeric_limits<double>::quiet_NaN();
  };
  return {lg(m.youngs_modulus), m.poissons_ratio, lg(m.ucs), lg(m.tensile_strength)};
}
/// Row of w for a property.
inline int row_of(property p) {
  switch (p) {
    case property::youngs_modulus:
      return 0;
    case property::poissons_ratio:
      return 1;
    case property::ucs:
      return 2;
    default:
      return 3;
  }
}

inline std::string format(double v, int digits = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
inline std::string display(property p, double si) {
  return format(si * display_scale(p)) + display_unit(p);
}

}  // namespace detail::calibration

/// @brief Signed error of a trial's property against its target, in tolerance units.
inline double normalized_error(const calibration_targets& t, const macro_properties& m,
                               property p) {
  const target& g = t[p];
  const double a = get(m, p);
  if (!std::isfinite(a)) return std::numeric_limits<double>::infinity();
  return g.error(a) / g.tolerance;
}

/// @brief One progress line of a trial: its parameters, its results and their errors.
inline std::string describe(const calibration_trial& tr, std::size_t index, std::size_t max_trials,
                            const calibration_targets& t) {
  using detail::calibration::format;
  const micro_parameters& m = tr.parameters;
  std::string s = "trial " + std::to_string(index + 1) + "/" + std::to_string(max_trials) +
                  ": E_p " + format(m.youngs_modulus / 1e9) + " GPa, nu_p " +
                  format(m.poissons_ratio, 3) + ", sigma_c " + format(m.tensile_strength / 1e6) +
                  " MPa, tau_c " + format(m.shear_strength / 1e6) + " MPa ->";
  constexpr std::array<const char*, 4> label = {" UCS ", " E ", " nu ", " sigma_t "};
  for (const property p : all_properties) {
    const double a = get(tr.results, p);
    if (!std::isfinite(a)) continue;
    const target& g = t[p];
    s += label[static_cast<std::size_t>(p)];
    s += detail::calibration::display(p, a);
    if (g.enabled) {
      char b[48];
      if (g.relative)
        std::snprintf(b, sizeof b, " (%+.1f%%)", 100 * g.error(a));
      else
        std::snprintf(b, sizeof b, " (%+.3f)", g.error(a));
      s += b;
    }
    s += ',';
  }
  if (s.back() == ',') s.pop_back();
  char b[48];
  std::snprintf(b, sizeof b, "  [%.1f s]%s", tr.seconds, tr.met ? "  all targets met" : "");
  return s + b;
}

/// @brief Calibrate the micro parameters from `start` until every enabled target is met (the
/// file comment describes the algorithm). `run(parameters, request)` performs one trial's
/// simulations and returns the macro properties (NaN where a value could not be measured);
/// `progress(trial, index)` is called after each.
/// @throws parameter_error for bad targets, options or a start outside the bounds of nu_p.
template <class Runner, class Progress>
calibration_result calibrate(const micro_parameters& start, const calibration_targets& targets,
                             const calibration_options& opt, Runner&& run, Progress&& progress) {
  using namespace detail::calibration;
  start.validate();
  targets.validate();
  opt.validate();
  if (start.poissons_ratio < opt.min_poissons_ratio ||
      start.poissons_ratio > opt.max_poissons_ratio)
    rockdem::detail::throw_range("particle_poissons_ratio (start)", start.poissons_ratio,
                                 "[" + rockdem::detail::format_value(opt.min_poissons_ratio) +
                                     ", " + rockdem::detail::format_value(opt.max_poissons_ratio) +
                                     "] (min/max_particle_poissons_ratio)");

  // Free directions in z (the columns of P): each parameter not fixed, and with the strength
  // ratio fixed the two strengths together.
  std::vector<vec4> dirs;
  if (!opt.fix_youngs_modulus) dirs.push_back(vec4::Unit(0));
  const bool rho_free = !opt.fix_poissons_ratio;
  const int rho_col = static_cast<int>(dirs.size());
  if (rho_free) dirs.push_back(vec4::Unit(1));
  const bool fs = opt.fix_tensile_strength, ft = opt.fix_shear_strength;
  if (opt.fix_strength_ratio) {
    if (!fs && !ft) dirs.push_back(vec4(0, 0, 1, 1));
  } else {
    if (!fs) dirs.push_back(vec4::Unit(2));
    if (!ft) dirs.push_back(vec4::Unit(3));
  }
  const int nf = static_cast<int>(dirs.size());
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(4, std::max(nf, 1));
  for (int j = 0; j < nf; ++j) P.col(j) = dirs[static_cast<std::size_t>(j)];
  const double rho_lo = bond_stiffness_ratio(opt.max_poissons_ratio);
  const double rho_hi = bond_stiffness_ratio(opt.min_poissons_ratio);
  const vec4 S(1.0 / opt.max_log_step, 1.0 / opt.max_rho_step, 1.0 / opt.max_log_step,
               1.0 / opt.max_log_step);

  mat4 J;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      J(i, j) = opt.prior[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];

  const measurement_request request = request_for(targets);
  vec4 wt, weight;  // target responses, and weights (0: not a target)
  for (const property p : all_properties) {
    const int r = row_of(p);
    const target& g = targets[p];
    wt[r] = p == property::poissons_ratio ? g.value : std::log(g.value);
    weight[r] = g.enabled ? 1.0 / (g.relative ? std::log1p(g.tolerance) : g.tolerance) : 0.0;
  }

  std::array<bool, 4> unreachable{};  // by property
  std::array<bool, 4> dropped{};      // out of the least-squares problem (unreachable alone)
  std::array<int, 4> miss_alone{}, miss_joint{};
  std::array<std::string, 4> why{};
  bool rho_pinned = false;  // held at the bound that made a target unreachable
  double rho_pin = 0;
  const auto required = [&](property p) {
    return targets[p].enabled && !unreachable[static_cast<std::size_t>(p)];
  };
  const auto merit_of = [&](const macro_properties& m) {
    double worst = 0;
    for (const property p : all_properties)
      if (required(p)) worst = std::max(worst, std::abs(normalized_error(targets, m, p)));
    return worst;
  };
  // The objective of the least-squares step: the sum of squared normalised errors.
  const auto objective_of = [&](const macro_properties& m) {
    double sum = 0;
    for (const property p : all_properties)
      if (required(p)) {
        const double e = normalized_error(targets, m, p);
        sum += e * e;
      }
    return sum;
  };

  calibration_result res;
  std::vector<vec4> zs, ws;
  // The parameters of z, the fixed ones exactly as given (not through exp(log(x))).
  const auto parameters_of = [&](const vec4& z) {
    micro_parameters m = parameters(z);
    if (opt.fix_youngs_modulus) m.youngs_modulus = start.youngs_modulus;
    if (opt.fix_poissons_ratio) m.poissons_ratio = start.poissons_ratio;
    const bool both = opt.fix_strength_ratio && (fs || ft);  // the ratio and one: both fixed
    if (fs || both) m.tensile_strength = start.tensile_strength;
    if (ft || both) m.shear_strength = start.shear_strength;
    if (opt.fix_strength_ratio && !fs && !ft)
      m.shear_strength = m.tensile_strength * start.strength_ratio();
    return m;
  };
  const auto evaluate = [&](const vec4& z) {
    calibration_trial tr;
    tr.parameters = res.trials.empty() ? start : parameters_of(z);  // the first: the start
    const auto t0 = std::chrono::steady_clock::now();
    tr.results = run(static_cast<const micro_parameters&>(tr.parameters), request);
    tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tr.merit = merit_of(tr.results);
    tr.met = tr.merit <= 1.0;
    res.trials.push_back(tr);
    zs.push_back(z);
    ws.push_back(responses(tr.results));
    progress(static_cast<const calibration_trial&>(res.trials.back()), res.trials.size() - 1);
  };
  // The best trial: one that meets every required target if any does, else the one with the
  // least objective (which the least-squares step minimises, so the steps and the choice of
  // base agree); among those that meet the targets, the least objective too.
  const auto best_index = [&] {
    std::size_t b = 0;
    for (std::size_t k = 0; k < res.trials.size(); ++k) {
      auto& tr = res.trials[k];
      tr.merit = merit_of(tr.results);
      tr.met = tr.merit <= 1.0;
      const auto& tb = res.trials[b];
      if (tr.met != tb.met ? tr.met : objective_of(tr.results) < objective_of(tb.results)) b = k;
    }
    return b;
  };

  // The step from a base trial (z, w) towards the targets of the rows in `rows`: the
  // Levenberg-Marquardt solution of
  //   min |W (J P dq - (w* - w))|^2 + mu |S P dq|^2,
  // S = diag(1 / max_log_step, 1 / max_rho_step, 1 / max_log_step, 1 / max_log_step), with the
  // smallest mu >= 0 that keeps |S dz|_inf <= limit (a trust region; an infinite `limit` gives
  // the plain least-squares step, mu = 0). Damping shortens the step along the Jacobian's weak
  // directions first, where scaling the whole step down would keep their direction. rho is
  // held at a bound it would cross (or where it is pinned). Returns the step in z and whether a
  // bound of rho was met.
  const auto solve_step = [&](const vec4& z, const vec4& w, double limit,
                              const std::array<bool, 4>& rows) {
    vec4 dz = vec4::Zero();
    bool bound = false;
    if (nf == 0) return std::pair{dz, bound};
    Eigen::VectorXd r(4);
    Eigen::MatrixXd A = J * P;
    for (int i = 0; i < 4; ++i) {
      const bool use = rows[static_cast<std::size_t>(i)] && weight[i] > 0 && std::isfinite(w[i]);
      r[i] = use ? weight[i] * (wt[i] - w[i]) : 0.0;
      A.row(i) *= use ? weight[i] : 0.0;
    }
    const Eigen::MatrixXd SP = S.asDiagonal() * P;
    // The columns not held, the held ones fixed at dq0.
    const auto solve = [&](double mu, const std::vector<bool>& held, const Eigen::VectorXd& dq0) {
      Eigen::VectorXd rf = r;
      Eigen::MatrixXd Af = A, Sf = SP;
      for (int j = 0; j < nf; ++j)
        if (held[static_cast<std::size_t>(j)]) {
          rf -= A.col(j) * dq0[j];
          Af.col(j).setZero();
          Sf.col(j).setZero();
        }
      Eigen::VectorXd sol;
      if (mu == 0) {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(Af, Eigen::ComputeThinU | Eigen::ComputeThinV);
        svd.setThreshold(1e-8);
        sol = svd.solve(rf);
      } else {
        Eigen::MatrixXd N = Af.transpose() * Af + mu * Sf.transpose() * Sf;
        for (int j = 0; j < nf; ++j)
          if (held[static_cast<std::size_t>(j)]) N(j, j) = 1.0;
        sol = N.ldlt().solve(Af.transpose() * rf);
      }
      Eigen::VectorXd dq = dq0;
      for (int j = 0; j < nf; ++j)
        if (!held[static_cast<std::size_t>(j)]) dq[j] = sol[j];
      return dq;
    };
    const auto size = [&](const Eigen::VectorXd& dq) { return (SP * dq).cwiseAbs().maxCoeff(); };
    const auto damped = [&](const std::vector<bool>& held, const Eigen::VectorXd& dq0) {
      Eigen::VectorXd dq = solve(0, held, dq0);
      if (!(size(dq) > limit)) return dq;
      // Bisection on log10(mu) between an undamped and an overdamped scale.
      const double scale = std::max(A.squaredNorm(), 1e-30);
      double lo = -12, hi = 12;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (size(solve(scale * std::pow(10.0, mid), held, dq0)) > limit ? lo : hi) = mid;
      }
      dq = solve(scale * std::pow(10.0, hi), held, dq0);
      if (size(dq) > limit) dq *= limit / size(dq);  // the held part too long on its own
      return dq;
    };
    std::vector<bool> held(static_cast<std::size_t>(nf), false);
    Eigen::VectorXd dq0 = Eigen::VectorXd::Zero(nf);
    if (rho_free && rho_pinned) {
      held[static_cast<std::size_t>(rho_col)] = true;
      dq0[rho_col] = rho_pin - z[1];
    }
    Eigen::VectorXd dq = damped(held, dq0);
    if (rho_free && !rho_pinned) {
      const double rho = z[1] + dq[rho_col];
      if (rho < rho_lo || rho > rho_hi) {
        dq0[rho_col] = std::clamp(rho, rho_lo, rho_hi) - z[1];
        held[static_cast<std::size_t>(rho_col)] = true;
        dq = damped(held, dq0);
        bound = true;
      }
    }
    dz = P * dq;
    return std::pair{dz, bound};
  };
  const auto at_bound = [&](const vec4& z) {
    return rho_free && (z[1] <= rho_lo * (1 + 1e-9) || z[1] >= rho_hi * (1 - 1e-9));
  };
  const auto rows_in_ls = [&] {
    std::array<bool, 4> rows{};
    for (const property p : all_properties)
      rows[static_cast<std::size_t>(row_of(p))] =
          targets[p].enabled && !dropped[static_cast<std::size_t>(p)];
    return rows;
  };
  const auto predicted_miss = [&](const vec4& wb, const vec4& dz, property p) {
    const int r = row_of(p);
    const double y = (wb + J * dz)[r];
    const double v = p == property::poissons_ratio ? y : std::exp(y);
    return std::isfinite(y) && !targets[p].met(v);
  };

  evaluate(coordinates(start));
  double trust = 1.0;
  bool stalled = false;
  while (true) {
    std::size_t b = best_index();
    if (res.trials[b].met || res.trials.size() >= opt.max_trials) break;
    // Reachability, from the model anchored at the best trial and the least-squares step within
    // `reach` full steps (as far as a linear model is worth extrapolating):
    //  - alone: a target that stays out of tolerance even when the step aims at it alone, on
    //    two trials in a row (the best one evaluated at the bound of nu_p when a bound is in the
    //    way), is unreachable; it leaves the least-squares problem, and nu_p stays at that bound;
    //  - jointly: a target that the step aiming at all of them leaves out of tolerance, on two
    //    trials in a row, cannot be met together with the others by the parameters left free;
    //    it stays in the least-squares compromise.
    const double reach = opt.reach;
    for (const property p : all_properties) {
      const std::size_t k = static_cast<std::size_t>(p);
      if (!required(p)) continue;
      std::array<bool, 4> alone{};
      alone[static_cast<std::size_t>(row_of(p))] = true;
      const auto [dz, bound] = solve_step(zs[b], ws[b], reach, alone);
      const bool anchored = bound ? at_bound(zs[b]) : res.trials.size() >= 2;
      miss_alone[k] = anchored && predicted_miss(ws[b], dz, p) ? miss_alone[k] + 1 : 0;
      if (miss_alone[k] >= 2) {
        unreachable[k] = dropped[k] = true;
        if (bound) {
          const bool upper = zs[b][1] <= rho_lo * (1 + 1e-9);
          why[k] = "particle_poissons_ratio at its " + std::string(upper ? "upper" : "lower") +
                   " bound " + format(upper ? opt.max_poissons_ratio : opt.min_poissons_ratio, 3);
          rho_pinned = true;
          rho_pin = upper ? rho_lo : rho_hi;
        } else {
          why[k] = "the parameters left free do not move it enough";
        }
      }
    }
    {
      const auto [dz, bound] = solve_step(zs[b], ws[b], reach, rows_in_ls());
      (void)bound;
      for (const property p : all_properties) {
        const std::size_t k = static_cast<std::size_t>(p);
        if (!required(p)) continue;
        miss_joint[k] =
            res.trials.size() >= 2 && predicted_miss(ws[b], dz, p) ? miss_joint[k] + 1 : 0;
        if (miss_joint[k] >= 2) {
          unreachable[k] = true;
          why[k] = "not together with the other targets, with the parameters left free";
        }
      }
    }
    b = best_index();
    bool left = false;
    for (const property p : all_properties) left = left || required(p);
    if (res.trials[b].met || !left) break;
    const auto [dz, unused] = solve_step(zs[b], ws[b], trust, rows_in_ls());
    (void)unused;
    if (!((weight.asDiagonal() * (J * dz)).cwiseAbs().maxCoeff() > 1e-3)) {
      stalled = true;
      break;
    }
    evaluate(zs[b] + dz);
    // Broyden's update from the pair (base, new), on the responses both measured.
    const vec4 dzt = zs.back() - zs[b];
    const vec4 dw = ws.back() - ws[b];
    if (const double nz = dzt.squaredNorm(); nz > 0) {
      const vec4 mismatch = dw - J * dzt;
      for (int i = 0; i < 4; ++i)
        if (std::isfinite(mismatch[i])) J.row(i) += mismatch[i] * dzt.transpose() / nz;
    }
    // Trust region: a step that lowered the objective may grow again, one that did not is
    // halved (down to `min_trust`: a step much shorter than the noise of the responses
    // teaches nothing).
    const bool better =
        objective_of(res.trials.back().results) < objective_of(res.trials[b].results);
    trust = better ? std::min(1.0, 2.0 * trust) : std::max(opt.min_trust, 0.5 * trust);
  }

  res.best = best_index();
  const calibration_trial& best = res.trials[res.best];
  res.parameters = best.parameters;
  res.achieved = best.results;
  res.converged = true;
  for (const property p : all_properties) {
    const target& g = targets[p];
    if (!g.enabled || g.met(get(best.results, p))) continue;
    res.converged = false;
    unmet_target u;
    u.which = p;
    u.target = g.value;
    u.unreachable = unreachable[static_cast<std::size_t>(p)];
    double e_best = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < res.trials.size(); ++k) {
      const double a = get(res.trials[k].results, p);
      if (std::isfinite(a) && std::abs(g.error(a)) < e_best) {
        e_best = std::abs(g.error(a));
        u.closest = a;
        u.trial = k;
      }
    }
    u.reason = u.unreachable ? why[static_cast<std::size_t>(p)]
               : stalled     ? "the iteration stalled"
                             : "max_trials";
    res.message += std::string(res.message.empty() ? "" : "\n") + id_of(p) + " target " +
                   display(p, u.target) +
                   (u.unreachable ? " cannot be reached (" + u.reason + ")"
                    : stalled     ? " not met: the iteration stalled"
                                  : " not met after " + std::to_string(res.trials.size()) +
                                    " trials (max_trials)") +
                   ": the closest value reached is " + display(p, u.closest) + " (trial " +
                   std::to_string(u.trial + 1) + ")";
    res.unmet.push_back(std::move(u));
  }
  return res;
}

/// @brief calibrate without a progress callback.
template <class Runner>
calibration_result calibrate(const micro_parameters& start, const calibration_targets& targets,
                             const calibration_options& opt, Runner&& run) {
  return calibrate(start, targets, opt, std::forward<Runner>(run),
                   [](const calibration_trial&, std::size_t) {});
}

/// @brief How run_macro_tests measures: the specimens and loading of the paper's tests.
struct macro_test_settings {
  /// Specimen (particles, seed, size) and the parameters that are not calibrated; its four
  /// tuning parameters are replaced by those of each trial.
  paper_parameters model;
  double platen_velocity = 0.1;    ///< m/s, axial control of the UCS test
  double ucs_stop_fraction = 0.8;  ///< stop once the stress is below this x peak
  std::int64_t ucs_record_every = 200;
  double diameter = 0.096;           ///< m, Brazilian disk with the UCS model's particle count
  double brazilian_velocity = 0.05;  ///< m/s (sigma_t within 1% of the value at 0.02 m/s)
  std::int64_t brazilian_record_every = 20;
  double brazilian_stop_fraction = 0.8;
};

/// @brief One simulation of a calibration trial: the compression test (UCS, E, nu) or the
/// Brazilian test (tensile strength) of one packing. A trial's simulations do not depend on each
/// other: a runner may run them in any order, anywhere (ensemble/work_queue.hpp,
/// ensemble/mpi_work_queue.hpp), and combine_macro_tests gives the same bits.
struct macro_test {
  std::int64_t seed = 1;
  bool tension = false;  ///< the Brazilian test; otherwise the compression test
  /// @brief Its expected length relative to the other (for handing out the longest first): the
  /// Brazilian disk of the same particle count needs about half the steps.
  double cost() const { return tension ? 0.5 : 1.0; }
};

/// @brief The simulations of one trial on `packings` packings (seeds s.model.seed, +1, ...):
/// for each packing the compression test when `req` asks for it, then the Brazilian test.
inline std::vector<macro_test> macro_tests(const macro_test_settings& s,
                                           const measurement_request& req, std::int64_t packings) {
  if (packings < 1)
    throw parameter_error("packings = " + std::to_string(packings) +
                          " is outside the allowed range [1, inf)");
  std::vector<macro_test> t;
  for (std::int64_t k = 0; k < packings; ++k) {
    if (req.compression) t.push_back({s.model.seed + k, false});
    if (req.tension) t.push_back({s.model.seed + k, true});
  }
  return t;
}

/// @brief Run one simulation `t` of micro parameters `m`: an axial-control UCS test (section 3.1
/// secants) or a Brazilian test on a disk with the UCS model's particle count (section 4.2).
/// Only the properties that test measures are set.
inline macro_properties run_macro_test(const macro_test_settings& s, const micro_parameters& m,
                                       const macro_test& t) {
  macro_properties out;
  paper_parameters p = with_micro(s.model, m);
  p.seed = t.seed;
  if (!t.tension) {
    loading_options l;
    l.control = "axial";
    l.platen_velocity = s.platen_velocity;
    l.stop_fraction = s.ucs_stop_fraction;
    l.record_every = s.ucs_record_every;
    const ucs_outcome o = run_paper_ucs(p, l, false, [](const auto&, const auto&) {});
    const ucs_results r = analyse(o.test.rig.curve);
    out.ucs = r.ucs;
    if (r.elastic) {
      out.youngs_modulus = r.elastic->youngs_modulus;
      out.poissons_ratio = r.elastic->poissons_ratio;
    }
  } else {
    const packed_specimen pk = pack_disk(p.make_disk(s.diameter));
    auto test = make_brazilian_test<paper_model>(
        pk.packing, s.diameter, p.make_laws(), p.make_settings(), p.make_platen(),
        static_cast<std::uint64_t>(s.brazilian_record_every));
    stop_options stop = brazilian_stop();
    stop.post_peak_fraction = s.brazilian_stop_fraction;
    control::axial_strain c;
    c.velocity = s.brazilian_velocity;
    run_compression(test, c, stop, [](const auto&, const auto&) {});
    out.tensile_strength = brazilian_strength(test.rig);
  }
  return out;
}

/// @brief One packing's results within a trial: its compression and Brazilian tests together.
struct packing_result {
  std::int64_t seed = 0;
  macro_properties properties;  ///< NaN where the packing's tests did not measure it
};

/// @brief The results of a trial's simulations (`results[k]` of `tests[k]`) by packing, in the
/// order the packings first appear in `tests` (seed order for macro_tests).
inline std::vector<packing_result> results_by_packing(
    const std::vector<macro_test>& tests, const std::vector<macro_properties>& results) {
  if (tests.size() != results.size())
    throw std::invalid_argument("results_by_packing: one result per test");
  std::vector<packing_result> runs;
  for (std::size_t k = 0; k < tests.size(); ++k) {
    const auto at = std::find_if(runs.begin(), runs.end(),
                                 [&](const packing_result& r) { return r.seed == tests[k].seed; });
    packing_result& r =
        at == runs.end() ? runs.emplace_back(packing_result{tests[k].seed, {}}) : *at;
    const macro_properties& x = results[k];
    if (tests[k].tension) {
      r.properties.tensile_strength = x.tensile_strength;
    } else {
      r.properties.ucs = x.ucs;
      r.properties.youngs_modulus = x.youngs_modulus;
      r.properties.poissons_ratio = x.poissons_ratio;
    }
  }
  return runs;
}

/// @brief The trial's properties from the results of its simulations (`results[k]` of
/// `tests[k]`): each property averaged, in seed order, over the packings where it could be
/// measured (NaN where none could).
inline macro_properties combine_macro_tests(const std::vector<macro_test>& tests,
                                            const std::vector<macro_properties>& results) {
  macro_properties mean;
  const std::vector<packing_result> runs = results_by_packing(tests, results);
  for (const property p : all_properties) {
    double sum = 0;
    int n = 0;
    for (const auto& r : runs)
      if (std::isfinite(get(r.properties, p))) sum += get(r.properties, p), ++n;
    if (n > 0) get(mean, p) = sum / n;
  }
  return mean;
}

/// @brief How the simulations of a trial run when no other way is given: one after the other.
struct run_in_order {
  template <class Task>
  std::vector<macro_properties> operator()(std::size_t n, const std::vector<double>&,
                                           Task&& task) const {
    std::vector<macro_properties> out;
    for (std::size_t k = 0; k < n; ++k) out.push_back(task(k));
    return out;
  }
};

/// @brief The macro properties of micro parameters `m` on `packings` packings (seeds
/// s.model.seed, +1, ...), each averaged over those where it could be measured: a calibration on
/// this runner fits the model rather than one packing of it. `map(n, cost, task)` runs task(k)
/// for k < n (`cost[k]`: its expected length) and returns the results by k: one after the other
/// (run_in_order), on threads or over MPI ranks; the results are the same bits. `by_packing`,
/// where given, receives each packing's own results (results_by_packing), for their spread.
template <class Map = run_in_order>
macro_properties run_macro_tests_averaged(const macro_test_settings& s, const micro_parameters& m,
                                          const measurement_request& req, std::int64_t packings,
                                          Map&& map = {},
                                          std::vector<packing_result>* by_packing = nullptr) {
  const std::vector<macro_test> tests = macro_tests(s, req, packings);
  std::vector<double> cost;
  cost.reserve(tests.size());
  for (const macro_test& t : tests) cost.push_back(t.cost());
  const std::vector<macro_properties> results =
      map(tests.size(), cost, [&](std::size_t k) { return run_macro_test(s, m, tests[k]); });
  if (by_packing) *by_packing = results_by_packing(tests, results);
  return combine_macro_tests(tests, results);
}

/// @brief The macro properties of micro parameters `m` on the packing s.model.seed, each only
/// when `req` asks for it: run_macro_tests_averaged on one packing.
inline macro_properties run_macro_tests(const macro_test_settings& s, const micro_parameters& m,
                                        const measurement_request& req) {
  return run_macro_tests_averaged(s, m, req, 1);
}

/// @brief The four properties as a JSON object in the units of Table 1 (MPa, GPa); null where
/// not measured (NaN, io/json.hpp).
inline io::json to_json(const macro_properties& m) {
  io::json j = io::json::object();
  for (const property p : all_properties) j[key_of(p)] = get(m, p) * display_scale(p);
  return j;
}
/// @brief The four tuning parameters as a JSON object under the option names of
/// paper_parameters (GPa, MPa), with tau_c / sigma_c.
inline io::json to_json(const micro_parameters& m) {
  io::json j = io::json::object();
  j["particle_youngs_modulus_GPa"] = m.youngs_modulus / 1e9;
  j["particle_poissons_ratio"] = m.poissons_ratio;
  j["bond_tensile_strength_MPa"] = m.tensile_strength / 1e6;
  j["bond_shear_strength_MPa"] = m.shear_strength / 1e6;
  j["strength_ratio"] = m.strength_ratio();
  return j;
}
/// @brief The members `targets`, `tolerances`, `tolerance_kind`, `calibrated`, `achieved`,
/// `parameters`, `converged`, `message`, `unmet`, `best_trial` and `trials` (one entry per
/// trial: its parameters, results, errors, merit; the wall times are the caller's, for a
/// timing.json: they differ from run to run) of a calibration, added to
/// the object `j`.
inline void add_json_members(io::json& j, const calibration_result& r,
                             const calibration_targets& t) {
  // Each container is filled before it is added: an io::json object keeps its members in a
  // vector, so a reference to one member does not survive adding the next.
  io::json targets = io::json::object(), tolerances = io::json::object();
  io::json kinds = io::json::object(), calibrated = io::json::array();
  for (const property p : all_properties) {
    targets[key_of(p)] = t[p].value * display_scale(p);
    tolerances[key_of(p)] = t[p].relative ? t[p].tolerance : t[p].tolerance * display_scale(p);
    kinds[key_of(p)] = t[p].relative ? "relative" : "absolute";
  }
  for (const property p : all_properties)
    if (t[p].enabled) calibrated.push_back(id_of(p));
  j["targets"] = std::move(targets);
  j["tolerances"] = std::move(tolerances);
  j["tolerance_kind"] = std::move(kinds);
  j["calibrated"] = std::move(calibrated);
  j["achieved"] = to_json(r.achieved);
  j["parameters"] = to_json(r.parameters);
  j["converged"] = r.converged;
  j["message"] = r.message;
  io::json unmet = io::json::array();
  for (const auto& u : r.unmet) {
    io::json e = io::json::object();
    e["property"] = id_of(u.which);
    e["target"] = u.target * display_scale(u.which);
    e["closest"] = u.closest * display_scale(u.which);
    e["closest_trial"] = u.trial + 1;
    e["unreachable"] = u.unreachable;
    e["reason"] = u.reason;
    unmet.push_back(std::move(e));
  }
  j["unmet"] = std::move(unmet);
  j["best_trial"] = r.best + 1;
  io::json trials = io::json::array();
  for (std::size_t k = 0; k < r.trials.size(); ++k) {
    const calibration_trial& tr = r.trials[k];
    io::json e = io::json::object();
    e["trial"] = k + 1;
    e["parameters"] = to_json(tr.parameters);
    e["results"] = to_json(tr.results);
    io::json errors = io::json::object();
    for (const property p : all_properties)
      if (t[p].enabled) errors[key_of(p)] = t[p].error(get(tr.results, p));
    e["errors"] = std::move(errors);
    e["merit"] = tr.merit;
    e["met"] = tr.met;
    trials.push_back(std::move(e));
  }
  j["trials"] = std::move(trials);
}

/// @brief Mean and sample standard deviation of each property over several runs (NaN-free
/// values only; the deviation is 0 for one value).
struct macro_statistics {
  macro_properties mean, deviation, min, max;
  std::size_t count = 0;
};

inline macro_statistics statistics(const std::vector<macro_properties>& runs) {
  macro_statistics s;
  s.count = runs.size();
  for (const property p : all_properties) {
    double sum = 0, lo = INFINITY, hi = -INFINITY;
    std::size_t n = 0;
    for (const auto& r : runs)
      if (const double v = get(r, p); std::isfinite(v)) {
        sum += v;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        ++n;
      }
    if (n == 0) continue;
    const double mean = sum / static_cast<double>(n);
    double ss = 0;
    for (const auto& r : runs)
      if (const double v = get(r, p); std::isfinite(v)) ss += (v - mean) * (v - mean);
    get(s.mean, p) = mean;
    get(s.deviation, p) = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
    get(s.min, p) = lo;
    get(s.max, p) = hi;
  }
  return s;
}

}  // namespace rockdem::lab
