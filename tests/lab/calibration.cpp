// The calibration of section 3.3 (lab/calibration.hpp): the micro parameters E_p, nu_p, sigma_c
// and tau_c are found back from the macro properties they produced, in a bounded number of
// trials, on an analytic map (exact, any number of runs) and on the paper's tests on a small
// specimen (the real thing); a target the model cannot give ends with a message that names it and
// the closest value reached; fixed parameters stay fixed; the nu_p coordinate is eq 9-10's
// ks / kn.
//
// Parameter tolerances. The targets' tolerances (UCS 2%, E 2%, nu 0.01, sigma_t 3%) map back to
// the parameters through the inverse of the map's Jacobian (calibration_options::prior, measured
// on 2,000 disks): E ~ E_p (2%, plus 1.26 per unit of rho: about 3%), nu changes by about 0.17-0.36
// per unit of nu_p (dnu/drho = -1.08, drho/dnu_p = -2.4 / (1 + 2.4 (1 + nu_p))^2), so 0.01 in nu
// allows 0.03-0.06 in nu_p, the UCS goes as tau_c^0.8 (2% / 0.8 = 2.5%) and sigma_t as
// sigma_c^0.85 (3% / 0.85 = 3.5%), and nu's dependence on the strengths (0.1-0.2 per unit of
// their logarithms) couples them. The small specimen's responses are moreover rough: a 5% change of
// sigma_c can move its UCS by 4% either way. Hence E_p 5%, nu_p 0.1, sigma_c 12%, tau_c 6% on
// the specimen (measured: 1.4%, 0.041, 6.3%, 1.1% at worst over four parameter sets, seeds 1-3)
// and half of that on the analytic map, which has no noise.
#include <rockdem/bond/timoshenko_beam.hpp>
#include <rockdem/lab/calibration.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace {

using namespace rockdem;
using lab::micro_parameters;

// An analytic map with the shape of the measured one but not its numbers (it is not the
// prior): E ~ E_p, nu falling with rho (curved) and with sigma_c, the strengths as power laws
// with a cross term, sigma_t rising with rho.
lab::macro_properties analytic(const micro_parameters& m, const lab::measurement_request& req) {
  const double d = lab::bond_stiffness_ratio(m.poissons_ratio) - lab::bond_stiffness_ratio(0.2);
  const double e = std::log(m.youngs_modulus / 146e9);
  const double x = std::log(m.tensile_strength / 60e6), y = std::log(m.shear_strength / 245e6);
  lab::macro_properties r;
  if (req.compression) {
    r.youngs_modulus = 104e9 * std::exp(e + 1.4 * d + 0.04 * x - 0.06 * y);
    r.poissons_ratio = 0.37 - 1.0 * d - 0.8 * d * d - 0.12 * x + 0.08 * y;
    r.ucs = 302e6 * std::exp(0.3 * x + 0.72 * y + 0.05 * d + 0.05 * x * y);
  }
  if (req.tension) r.tensile_strength = 28.7e6 * std::exp(0.8 * x + 0.12 * y + 1.7 * d);
  return r;
}

void check_recovered(const micro_parameters& got, const micro_parameters& want, double scale) {
  CHECK(got.youngs_modulus == doctest::Approx(want.youngs_modulus).epsilon(0.05 * scale));
  CHECK(std::abs(got.poissons_ratio - want.poissons_ratio) <= 0.1 * scale);
  CHECK(got.tensile_strength == doctest::Approx(want.tensile_strength).epsilon(0.12 * scale));
  CHECK(got.shear_strength == doctest::Approx(want.shear_strength).epsilon(0.06 * scale));
}

// The targets a parameter set produces, with the default tolerances.
lab::calibration_targets targets_of(const lab::macro_properties& m) {
  lab::calibration_targets t;
  t.ucs.value = m.ucs;
  t.youngs_modulus.value = m.youngs_modulus;
  t.poissons_ratio.value = m.poissons_ratio;
  t.tensile_strength.value = m.tensile_strength;
  return t;
}

lab::macro_test_settings small_specimen(std::int64_t seed) {
  lab::macro_test_settings s;
  s.model.particles = 400;  // 51 x 143 mm, about 8 disks across (r 1.5-3 mm)
  s.model.seed = seed;
  return s;
}

}  // namespace

TEST_CASE("the nu_p coordinate is ks / kn of eq 9-10 for equal disks") {
  // phi = 12 E I / (G kappa A L^2) = 2 (1 + nu) / kappa with D = L; ks / kn = 1 / (1 + phi).
  CHECK(lab::bond_stiffness_ratio(0.2) == doctest::Approx(1.0 / (1.0 + 2.4 * 1.2)));
  for (const double nu : {-0.9, -0.3, 0.0, 0.2, 0.49}) {
    const bond::beam_stiffness k = bond::timoshenko_stiffness(146e9, nu, 5.0 / 6.0, 1e-3, 1e-3);
    CHECK(lab::bond_stiffness_ratio(nu) == doctest::Approx(k.ks / k.kn).epsilon(1e-12));
    CHECK(lab::poissons_ratio_for_stiffness_ratio(lab::bond_stiffness_ratio(nu)) ==
          doctest::Approx(nu).epsilon(1e-12).scale(1));
  }
}

TEST_CASE("an analytic map: the parameters that produced the targets are found back") {
  const micro_parameters want{85e9, -0.35, 27e6, 165e6};
  const lab::calibration_targets t = targets_of(analytic(want, {}));
  lab::calibration_options o;
  std::size_t calls = 0, reported = 0;
  const lab::calibration_result r = lab::calibrate(
      micro_parameters{}, t, o,
      [&](const micro_parameters& m, const lab::measurement_request& q) {
        ++calls;
        CHECK(q.compression);
        CHECK(q.tension);
        return analytic(m, q);
      },
      [&](const lab::calibration_trial& tr, std::size_t k) {
        CHECK(k == reported++);
        CHECK(!lab::describe(tr, k, o.max_trials, t).empty());
      });
  REQUIRE(r.converged);
  CHECK(r.message.empty());
  CHECK(r.unmet.empty());
  CHECK(calls == r.trials.size());
  CHECK(reported == r.trials.size());
  CHECK(r.trials.size() <= 8);
  CHECK(r.trials.front().parameters.youngs_modulus == 146e9);  // the start: Table 2, Case 1
  // The best trial is the reported one and meets every target.
  const lab::calibration_trial& best = r.trials[r.best];
  CHECK(best.met);
  CHECK(best.merit <= 1.0);
  CHECK(r.achieved.ucs == best.results.ucs);
  for (const lab::property p : lab::all_properties) CHECK(t[p].met(lab::get(r.achieved, p)));
  check_recovered(r.parameters, want, 0.5);
  MESSAGE("analytic map: " << r.trials.size() << " trials");
}

TEST_CASE("an analytic map: fixed parameters and the fixed strength ratio of Table 4") {
  SUBCASE("nu_p and tau_c / sigma_c fixed; UCS and E calibrated (Table 4)") {
    const micro_parameters start{146e9, 0.2, 32e6, 320e6};  // Case 2's ratio, 10
    lab::calibration_targets t;
    t.poissons_ratio.enabled = false;
    t.tensile_strength.enabled = false;
    lab::calibration_options o;
    o.fix_poissons_ratio = true;
    o.fix_strength_ratio = true;
    const lab::calibration_result r = lab::calibrate(
        start, t, o, [&](const micro_parameters& m, const lab::measurement_request& q) {
          CHECK(q.compression);
          CHECK(!q.tension);  // no tensile target: no Brazilian test
          return analytic(m, q);
        });
    REQUIRE(r.converged);
    CHECK(r.trials.size() <= 6);
    for (const auto& tr : r.trials) {
      CHECK(tr.parameters.poissons_ratio == doctest::Approx(0.2).epsilon(1e-12));
      CHECK(tr.parameters.strength_ratio() == doctest::Approx(10.0).epsilon(1e-12));
      CHECK(std::isnan(tr.results.tensile_strength));
    }
    CHECK(t.ucs.met(r.achieved.ucs));
    CHECK(t.youngs_modulus.met(r.achieved.youngs_modulus));
  }
  SUBCASE("E_p fixed: E is then out of reach and says so") {
    lab::calibration_targets t;
    t.youngs_modulus.value = 40e9;  // the start gives 104 GPa and only E_p moves E far
    t.poissons_ratio.enabled = false;
    t.tensile_strength.enabled = false;
    lab::calibration_options o;
    o.fix_youngs_modulus = true;
    o.fix_poissons_ratio = true;
    const lab::calibration_result r = lab::calibrate(micro_parameters{}, t, o, analytic);
    CHECK(!r.converged);
    for (const auto& tr : r.trials) CHECK(tr.parameters.youngs_modulus == 146e9);
    REQUIRE(r.unmet.size() == 1);
    CHECK(r.unmet[0].which == lab::property::youngs_modulus);
    CHECK(r.unmet[0].unreachable);
    CHECK(r.message.find("youngs_modulus target 40 GPa cannot be reached") != std::string::npos);
    CHECK(t.ucs.met(r.achieved.ucs));  // the reachable target is still met
    CHECK(r.trials.size() <= 6);
  }
}

TEST_CASE("an analytic map: a Poisson's ratio above what the model gives") {
  // With the strengths fixed nu is at most 0.37 + 1.0 |d| - 0.8 d^2 at nu_p = 0.49, the upper
  // bound (d = rho(0.49) - rho(0.2) = -0.0392): 0.4080.
  const double d = lab::bond_stiffness_ratio(0.49) - lab::bond_stiffness_ratio(0.2);
  const double nu_max = 0.37 - 1.0 * d - 0.8 * d * d;
  lab::calibration_targets t;
  t.poissons_ratio.value = 0.6;
  t.ucs.enabled = false;
  t.tensile_strength.enabled = false;
  lab::calibration_options o;
  o.fix_tensile_strength = true;
  o.fix_shear_strength = true;
  const lab::calibration_result r = lab::calibrate(micro_parameters{}, t, o, analytic);
  CHECK(!r.converged);
  REQUIRE(r.unmet.size() == 1);
  const lab::unmet_target& u = r.unmet[0];
  CHECK(u.which == lab::property::poissons_ratio);
  CHECK(u.unreachable);
  CHECK(u.closest == doctest::Approx(nu_max).epsilon(1e-9));
  CHECK(r.trials[u.trial].parameters.poissons_ratio == doctest::Approx(0.49).epsilon(1e-9));
  CHECK(r.message.find("poissons_ratio target 0.6 cannot be reached") != std::string::npos);
  CHECK(r.message.find("upper bound 0.49") != std::string::npos);
  CHECK(r.message.find("closest value reached is 0.408") != std::string::npos);
  CHECK(t.youngs_modulus.met(r.achieved.youngs_modulus));  // E, reachable, is met
  CHECK(r.trials.size() <= 6);
}

TEST_CASE("bad calibration input is refused with the parameter named") {
  lab::calibration_targets none;
  for (const lab::property p : lab::all_properties) none[p].enabled = false;
  CHECK_THROWS_WITH_AS(lab::calibrate(micro_parameters{}, none, {}, analytic),
                       doctest::Contains("no target"), parameter_error);
  lab::calibration_options o;
  o.max_poissons_ratio = 0.1;  // the start, 0.2, lies outside
  CHECK_THROWS_WITH_AS(lab::calibrate(micro_parameters{}, lab::calibration_targets{}, o, analytic),
                       doctest::Contains("particle_poissons_ratio"), parameter_error);
  lab::calibration_targets bad;
  bad.ucs.tolerance = 0;
  CHECK_THROWS_WITH_AS(lab::calibrate(micro_parameters{}, bad, {}, analytic),
                       doctest::Contains("ucs_MPa tolerance"), parameter_error);
}

TEST_CASE(
    "the paper's tests on 400 disks: known parameters found back in a bounded number of "
    "trials") {
  // Two parameter sets, neither the start: a soft, negative-nu_p one and a stiff, strong one.
  struct known {
    micro_parameters p;
    std::int64_t seed;
  };
  for (const known& k :
       {known{{80e9, -0.3, 30e6, 150e6}, 2}, known{{120e9, 0.2, 50e6, 300e6}, 3}}) {
    const lab::macro_test_settings s = small_specimen(k.seed);
    const auto runner = [&](const micro_parameters& m, const lab::measurement_request& q) {
      return lab::run_macro_tests(s, m, q);
    };
    const lab::macro_properties made = runner(k.p, {});
    const lab::calibration_targets t = targets_of(made);
    lab::calibration_options o;
    o.max_trials = 12;
    const lab::calibration_result r = lab::calibrate(micro_parameters{}, t, o, runner);
    INFO("seed " << k.seed << ": " << r.trials.size() << " trials; " << r.message);
    REQUIRE(r.converged);
    for (const lab::property p : lab::all_properties) CHECK(t[p].met(lab::get(r.achieved, p)));
    check_recovered(r.parameters, k.p, 1.0);
    MESSAGE("400 disks, seed " << k.seed << ": " << r.trials.size() << " trials");
  }
}

TEST_CASE("the paper's tests on 400 disks: nu = 0.6 cannot be reached") {
  // E and nu calibrated with the strengths fixed: nu_p goes to its upper bound (0.49), where this
  // specimen gives nu of about 0.26, and the calibration stops saying so.
  const lab::macro_test_settings s = small_specimen(1);
  lab::calibration_targets t;
  t.poissons_ratio.value = 0.6;
  t.ucs.enabled = false;
  t.tensile_strength.enabled = false;
  lab::calibration_options o;
  o.fix_tensile_strength = true;
  o.fix_shear_strength = true;
  o.max_trials = 8;
  const lab::calibration_result r = lab::calibrate(
      micro_parameters{}, t, o, [&](const micro_parameters& m, const lab::measurement_request& q) {
        CHECK(!q.tension);
        return lab::run_macro_tests(s, m, q);
      });
  INFO(r.message);
  CHECK(!r.converged);
  REQUIRE(r.unmet.size() == 1);
  const lab::unmet_target& u = r.unmet[0];
  CHECK(u.which == lab::property::poissons_ratio);
  CHECK(u.unreachable);
  CHECK(r.trials.size() < o.max_trials);  // declared, not run out of trials
  double closest = 0;
  for (const auto& tr : r.trials) closest = std::max(closest, tr.results.poissons_ratio);
  CHECK(u.closest == closest);
  CHECK(u.closest < 0.5);
  CHECK(r.trials[u.trial].parameters.poissons_ratio == doctest::Approx(0.49).epsilon(1e-9));
  CHECK(r.message.find("poissons_ratio target 0.6 cannot be reached") != std::string::npos);
  CHECK(r.message.find(lab::detail::calibration::format(u.closest)) != std::string::npos);
}
