// Tests of crack classification and AE energy (bond/crack.hpp): the paper's classification
// criteria 1-3 on both sides of |tau/sigma| = 1 and for compressive sigma, eq 15, and a
// breakage whose mode and criterion differ (a shear crack by the tensile criterion).
#include "rockdem/bond/crack.hpp"

#include "rockdem/bond/timoshenko_beam.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

namespace {
using namespace rockdem_test;
using rockdem::bond::classify;
using rockdem::bond::crack_mode;
}  // namespace

TEST_CASE("classify: criterion 1, tension with |tau/sigma| <= 1 is a tensile crack") {
  const double sigma = -50e6;
  CHECK(classify(sigma, 0.0) == crack_mode::tensile);
  CHECK(classify(sigma, 0.5 * 50e6) == crack_mode::tensile);
  CHECK(classify(sigma, -0.999 * 50e6) == crack_mode::tensile);
  CHECK(classify(sigma, 50e6) == crack_mode::tensile);   // |tau/sigma| = 1 exactly
  CHECK(classify(sigma, -50e6) == crack_mode::tensile);  // either sign of tau
  CHECK(classify(-1e-300, 0.0) == crack_mode::tensile);
}

TEST_CASE("classify: criterion 2, tension with |tau/sigma| > 1 is a shear crack") {
  const double sigma = -50e6;
  const double above = std::nextafter(50e6, 1e9);  // the next double above |sigma|
  CHECK(classify(sigma, above) == crack_mode::shear);
  CHECK(classify(sigma, -above) == crack_mode::shear);
  CHECK(classify(sigma, 1.001 * 50e6) == crack_mode::shear);
  CHECK(classify(sigma, 1e3 * 50e6) == crack_mode::shear);
}

TEST_CASE("classify: criterion 3, compressive sigma is a shear crack whatever tau") {
  CHECK(classify(+50e6, 0.0) == crack_mode::shear);
  CHECK(classify(+50e6, 1e3) == crack_mode::shear);
  CHECK(classify(+1e-300, -1e-301) == crack_mode::shear);
  CHECK(classify(+1e9, 1e12) == crack_mode::shear);
  // sigma = 0 is neither tension nor compression in the paper; it cannot be a tensile crack
  // (criterion 1 needs sigma < 0), so it is a shear crack.
  CHECK(classify(0.0, 0.0) == crack_mode::shear);
  CHECK(classify(0.0, 1.0) == crack_mode::shear);
}

TEST_CASE("ae_energy: eq 15, the energy of the normal and shear springs") {
  const double kn = 1.46e11, ks = 3.76e10;
  const double fn = -4.2e4, fs = 1.1e5;
  CHECK(rel(rockdem::bond::ae_energy(fn, fs, kn, ks), fn * fn / (2 * kn) + fs * fs / (2 * ks)) <
        1e-15);
  CHECK(rockdem::bond::ae_energy(0, 0, kn, ks) == 0.0);
  // Only squares: the sign of either force does not matter.
  CHECK(rockdem::bond::ae_energy(fn, fs, kn, ks) == rockdem::bond::ae_energy(-fn, -fs, kn, ks));
  // Stiffer springs store less for the same force.
  CHECK(rockdem::bond::ae_energy(fn, 0, 2 * kn, ks) == doctest::Approx(fn * fn / (4 * kn)));
}

TEST_CASE("check_failure: mode by criteria 1-3 whichever breakage criterion fired") {
  // The paper classifies by |tau/sigma| "regardless of broken spring type": a bond that fails
  // in tension while |tau| > |sigma| is a shear crack, and one that fails in shear under
  // tension with |tau| <= |sigma| would be tensile.
  rockdem::bond::timoshenko_beam law{};
  law.tensile_strength = 60e6;
  law.shear_strength = 245e6;
  const rockdem::bond::timoshenko_beam::state_type st{1.0, 0, 0, 1e10f, 0.25f};
  const double D = st.diameter;
  using rockdem::bond::break_criterion;
  using rockdem::bond::force;

  // Tension criterion with |tau/sigma| = 100/60 > 1: shear crack.
  auto c = law.check_failure(st, force{-60e6 * D, 100e6 * D, 0});
  REQUIRE(c.has_value());
  CHECK(c->criterion == break_criterion::tension);
  CHECK(c->mode == crack_mode::shear);

  // Tension criterion with |tau/sigma| = 55/60 < 1: tensile crack.
  c = law.check_failure(st, force{-60e6 * D, -55e6 * D, 0});
  REQUIRE(c.has_value());
  CHECK(c->criterion == break_criterion::tension);
  CHECK(c->mode == crack_mode::tensile);

  // Shear criterion under tension below sigma_c, |tau/sigma| > 1: shear crack.
  c = law.check_failure(st, force{-30e6 * D, 245e6 * D, 0});
  REQUIRE(c.has_value());
  CHECK(c->criterion == break_criterion::shear);
  CHECK(c->mode == crack_mode::shear);

  // A weak shear spring fails first under tension with |tau/sigma| < 1: tensile crack by the
  // shear criterion.
  law.shear_strength = 10e6;
  c = law.check_failure(st, force{-40e6 * D, 10e6 * D, 0});
  REQUIRE(c.has_value());
  CHECK(c->criterion == break_criterion::shear);
  CHECK(c->mode == crack_mode::tensile);
}
