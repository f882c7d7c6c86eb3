// The same checks on every shipped contact law (contact::hertz_line and contact::linear_spring,
// each with contact::coulomb and contact::frictionless), through the law's own interface
// (contact::ContactLaw, contact::AuditedContactLaw) on a pair of disks:
//
// - the normal force is positive and grows with the overlap;
// - the stored strain_energy of a pair without slip equals the work of the normal force over a
//   slow loading from first touch (trapezoidal sum, within 1e-4 of it);
// - tangent_stiffness is the derivative of the normal force (central difference, within 1e-4);
// - with friction, a long slip caps |fs| at mu fn and the law books the work of the slip as
//   dissipated (>= 0); without it, fs stays 0 and nothing is dissipated;
// - reset gives the same rest state, byte for byte, every time, and that state stores only the
//   normal spring's energy.
#include <rockdem/contact/hertz_line.hpp>
#include <rockdem/contact/linear_spring.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

namespace {

namespace contact = rockdem::contact;

constexpr double ra = 0.5e-3, rb = 0.4e-3;

template <class C>
C make_law() {
  C law{};
  if constexpr (requires { law.normal_stiffness; }) law.normal_stiffness = 2.0e10;
  return law;
}

/// An overlap large for the law: 1e-3 of the smaller radius.
constexpr double max_overlap = 1e-3 * rb;

template <class C>
constexpr bool has_friction = C::uses_rotation;

}  // namespace

#define ROCKDEM_CONTACT_LAWS                                                         \
  contact::hertz_line<contact::coulomb>, contact::hertz_line<contact::frictionless>, \
      contact::linear_spring<contact::coulomb>, contact::linear_spring<contact::frictionless>

TEST_CASE_TEMPLATE("contact family: the normal force is positive and grows with the overlap", C,
                   ROCKDEM_CONTACT_LAWS) {
  static_assert(contact::ContactLaw<C> && contact::AuditedContactLaw<C>);
  const C law = make_law<C>();
  auto s = law.make_state(ra, rb);
  double previous = 0;
  for (int k = 1; k <= 100; ++k) {
    const double delta = max_overlap * k / 100.0;
    const contact::force f = law.update(s, delta, 0.0, 0.0);
    CHECK(f.fn > previous);
    CHECK(f.kn > 0);
    previous = f.fn;
  }
}

TEST_CASE_TEMPLATE("contact family: strain energy is the work of the normal force", C,
                   ROCKDEM_CONTACT_LAWS) {
  const C law = make_law<C>();
  auto s = law.make_state(ra, rb);
  constexpr int n = 20000;
  double work = 0, f0 = 0;
  for (int k = 1; k <= n; ++k) {
    const double delta = max_overlap * k / n;
    const double f1 = law.update(s, delta, 0.0, 0.0).fn;
    work += 0.5 * (f0 + f1) * (max_overlap / n);
    f0 = f1;
  }
  const double stored = law.strain_energy(s, max_overlap);
  CAPTURE(stored);
  CAPTURE(work);
  CHECK(std::abs(stored - work) <= 1e-4 * work);
}

TEST_CASE_TEMPLATE("contact family: tangent_stiffness is the derivative of the normal force", C,
                   ROCKDEM_CONTACT_LAWS) {
  const C law = make_law<C>();
  for (const double delta : {0.1 * max_overlap, 0.5 * max_overlap, max_overlap}) {
    auto s = law.make_state(ra, rb);
    const double h = 1e-4 * delta;
    auto a = s, b = s;
    const double slope =
        (law.update(b, delta + h, 0.0, 0.0).fn - law.update(a, delta - h, 0.0, 0.0).fn) / (2 * h);
    const double k = law.tangent_stiffness(s, delta);
    CAPTURE(delta);
    CHECK(std::abs(k - slope) <= 1e-4 * slope);
  }
}

TEST_CASE_TEMPLATE("contact family: a long slip is capped by friction and booked as dissipation", C,
                   ROCKDEM_CONTACT_LAWS) {
  const C law = make_law<C>();
  auto s = law.make_state(ra, rb);
  const double delta = 0.5 * max_overlap, dt = 1e-8, vs = 0.5;  // 5 nm a step
  contact::force f0 = law.update(s, delta, 0.0, 0.0);
  double dissipated = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto before = s;
    const contact::force f1 = law.update(s, delta, vs, dt);
    const contact::tangential_energy e = law.tangential_work(before, f0, s, f1, vs, dt);
    CHECK(e.dissipated >= 0);
    dissipated += e.dissipated;
    f0 = f1;
  }
  if constexpr (has_friction<C>) {
    CHECK(std::abs(law.tangential_force(s)) == doctest::Approx(law.friction * f0.fn).epsilon(1e-9));
    // Past the cap the work of the slip is dissipated: most of fs * vs * dt over the run.
    const double slip_work = std::abs(law.tangential_force(s)) * vs * dt * 2000;
    CHECK(dissipated > 0.9 * slip_work);
    CHECK(dissipated < 1.0 * slip_work);
  } else {
    CHECK(f0.fs == 0);
    CHECK(dissipated == 0);
  }
}

TEST_CASE_TEMPLATE(
    "contact family: reset gives the rest state, which stores the normal energy alone", C,
    ROCKDEM_CONTACT_LAWS) {
  const C law = make_law<C>();
  const double delta = 0.5 * max_overlap;
  auto s = law.make_state(ra, rb);
  for (int k = 0; k < 50; ++k) law.update(s, delta, 0.3, 1e-8);
  auto r1 = s, r2 = s;
  law.reset(r1);
  for (int k = 0; k < 20; ++k) law.update(r2, delta, -0.7, 1e-8);
  law.reset(r2);
  CHECK(std::memcmp(&r1, &r2, sizeof r1) == 0);
  auto fresh = law.make_state(ra, rb);
  law.update(fresh, delta, 0.0, 0.0);  // no slip: the normal spring alone
  CHECK(law.strain_energy(r1, delta) == doctest::Approx(law.strain_energy(fresh, delta)));
  if constexpr (has_friction<C>) CHECK(law.strain_energy(s, delta) > law.strain_energy(r1, delta));
}
