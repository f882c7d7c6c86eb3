// Tests of the PFC parallel bond (bond/parallel_bond.hpp), every expected value from the law's
// formulas written out here (A = 2R, I = (2R)^3 / 12, R = lambda min(r_a, r_b)): two bonded disks
// stretched, slid and turned by the engine, the strength criteria with the moment's bending
// stress (a bond that breaks by its moment alone at fn = 0) and in shear, the energies, the
// validation messages; the lane interface (bond::LaneBondLaw) against the scalar path bit for
// bit on random bonds, for this law and the paper's; and a bonded lattice compressed between
// platens with it.
#include "rockdem/bond/parallel_bond.hpp"

#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace {

using namespace rockdem_test;
using rockdem::bond::break_criterion;
using rockdem::bond::crack_mode;
using rockdem::bond::force;
using rockdem::bond::kinematics;
using rockdem::bond::parallel_bond;
using rockdem::bond::timoshenko_beam;

using pb_only = rockdem::model<parallel_bond, rockdem::contact::none, rockdem::damping::none>;

constexpr double ra = 0.3e-3, rb = 0.5e-3;  // unequal radii: R follows the smaller

// A law with distinct stiffnesses per area (kn_bar != ks_bar) and lambda < 1.
parallel_bond test_law() {
  parallel_bond law;
  law.normal_stiffness_per_area = 1.5e14;
  law.shear_stiffness_per_area = 0.4e14;
  law.radius_multiplier = 0.8;
  law.tensile_strength = 50e6;
  law.shear_strength = 120e6;
  return law;
}

// The section by hand: R as the state stores it (float), A = 2R, I = A^3 / 12.
struct hand_section {
  double R, A, I, kn, ks, kr;
  hand_section(const parallel_bond& law, double r1, double r2) {
    R = static_cast<float>(law.radius_multiplier * std::min(r1, r2));
    A = 2 * R;
    I = A * A * A / 12;
    kn = law.normal_stiffness_per_area * A;
    ks = law.shear_stiffness_per_area * A;
    kr = law.normal_stiffness_per_area * I;
  }
};

// Two disks on the x axis bonded at d0 = ra + rb, no contacts, no damping.
rockdem::simulation<pb_only> make_pair(const parallel_bond& law) {
  rockdem::settings cfg;
  cfg.time_step = 1e-8;
  rockdem::laws<pb_only> l;
  l.bond = law;
  return rockdem::make_simulation<pb_only>(pair_input(ra, rb, ra + rb), {}, l, cfg);
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

}  // namespace

TEST_CASE("parallel_bond: state of a new bond and its stiffnesses (A = 2R, I = (2R)^3 / 12)") {
  const parallel_bond law = test_law();
  const hand_section h(law, ra, rb);
  const auto st = law.make_state(ra, rb, 1.01 * (ra + rb));
  CHECK(sizeof st == 32);
  CHECK(st.radius == static_cast<float>(0.8 * ra));
  CHECK(st.d0 == 1.01 * (ra + rb));
  CHECK(st.fs == 0.0);
  CHECK(st.m == 0.0);
  CHECK(rel(law.normal_stiffness(st), h.kn) < 1e-15);
  CHECK(rel(law.shear_stiffness(st), h.ks) < 1e-15);
  CHECK(rel(law.rotational_stiffness(st), h.kr) < 1e-15);
  // The defaults: kn = E_p and ks = E_p / 3.88 for equal disks of radius 0.45 mm (the paper's
  // bond for D = L), and the same rotational stiffness E_p I / L.
  const parallel_bond paper_like{};
  const auto eq = paper_like.make_state(0.45e-3, 0.45e-3, 0.9e-3);
  const hand_beam beam(Ep, nup, 0.45e-3, 0.45e-3);
  CHECK(rel(paper_like.normal_stiffness(eq), beam.kn) < 1e-7);  // R as float
  CHECK(rel(paper_like.shear_stiffness(eq), beam.ks) < 1e-7);
  CHECK(rel(paper_like.rotational_stiffness(eq), beam.kt) < 3e-7);
}

TEST_CASE("parallel_bond, two disks: pure stretch gives fn = -kn_bar A (d - d0), nothing else") {
  const parallel_bond law = test_law();
  const hand_section h(law, ra, rb);
  for (double u : {2e-9, -3e-9}) {  // stretch (tension: fn < 0), then compression
    CAPTURE(u);
    auto sim = make_pair(law);
    sim.st.particles.x[1].x() += u;
    rockdem::compute_loads(sim);
    const double d = sim.st.particles.x[1].x() - sim.st.particles.x[0].x();
    const double fn = -h.kn * (d - (ra + rb));
    const auto& l = sim.work.load;
    CHECK(rel(l.f[1].x(), fn) < 1e-14);  // compression pushes b along +n
    CHECK(rel(l.f[0].x(), -fn) < 1e-14);
    CHECK(l.f[0].y() == 0.0);
    CHECK(l.torque[0] == 0.0);
    CHECK(l.torque[1] == 0.0);
    CHECK(sim.st.bonds[0].s.fs == 0.0);
    CHECK(sim.st.bonds[0].s.m == 0.0);
    CHECK(rel(rockdem::bond_energy(sim), fn * fn / (2 * h.kn)) < 1e-14);
  }
}

TEST_CASE("parallel_bond, two disks: a shear slip of n steps gives fs = -ks_bar A n u dt") {
  const parallel_bond law = test_law();
  const hand_section h(law, ra, rb);
  auto sim = make_pair(law);
  const int n = 400;
  const double u = 0.002;  // b slides along t = +y at u m/s
  drive(sim, n, {vec2::Zero(), vec2(0, u)}, {0.0, 0.0});
  // The pair turns by n u dt / d ~ 1e-5 rad: the slip rate seen along the turned tangent changes
  // by a relative (1 - cos) ~ 5e-11.
  const double fs = -h.ks * n * u * sim.dt;
  CHECK(rel(sim.st.bonds[0].s.fs, fs) < 1e-9);
  CHECK(sim.st.bonds[0].s.m == 0.0);
  // The force on b is fs along t, the torques -(d/2) fs on both.
  const auto& l = sim.work.load;
  const vec2 dx = sim.st.particles.x[1] - sim.st.particles.x[0];
  const vec2 t = rockdem::perp(dx / dx.norm());
  CHECK(rel(l.f[1].dot(t), fs) < 1e-9);
  CHECK(rel(l.torque[0], -(dx.norm() / 2) * fs) < 1e-9);
}

TEST_CASE("parallel_bond, two disks: a relative rotation gives m = -kn_bar I dtheta") {
  const parallel_bond law = test_law();
  const hand_section h(law, ra, rb);
  auto sim = make_pair(law);
  const int n = 300;
  const double w = 3.0;  // rad/s, opposite spins: no shear velocity, d stays d0
  drive(sim, n, {vec2::Zero(), vec2::Zero()}, {-w, w});
  const double m = -h.kr * (2 * w) * n * sim.dt;
  CHECK(rel(sim.st.bonds[0].s.m, m) < 1e-12);
  CHECK(sim.st.bonds[0].s.fs == 0.0);
  CHECK(rel(sim.work.load.torque[1], m) < 1e-12);
  CHECK(rel(sim.work.load.torque[0], -m) < 1e-12);
  CHECK(sim.work.load.f[1].norm() == 0.0);
  CHECK(rel(rockdem::bond_energy(sim), m * m / (2 * h.kr)) < 1e-12);
}

TEST_CASE("parallel_bond: the moment alone breaks the bond in tension at fn = 0") {
  // sigma_max = -fn / A + |m| R / I with fn = 0: the bond breaks when |m| = sigma_c I / R.
  const parallel_bond law = test_law();
  const hand_section h(law, ra, rb);
  const double m_crit = law.tensile_strength * h.I / h.R;
  SUBCASE("the criterion on a state") {
    const auto st = law.make_state(ra, rb, ra + rb);
    for (double sign : {1.0, -1.0}) {
      CHECK_FALSE(law.check_failure(st, force{0, 0, sign * m_crit * (1 - 1e-9)}).has_value());
      const auto c = law.check_failure(st, force{0, 0, sign * m_crit * (1 + 1e-9)});
      REQUIRE(c.has_value());
      CHECK(c->criterion == break_criterion::tension);
      CHECK(c->mode == crack_mode::tensile);  // sigma = -sigma_c, tau = 0
      CHECK(rel(c->sigma, -law.tensile_strength) < 1e-8);
      CHECK(c->tau == 0.0);
      CHECK(rel(c->energy, m_crit * m_crit / (2 * h.kr)) < 1e-8);
    }
    // The paper's bond does not read the moment (section 2.2): the same moment leaves it intact.
    const timoshenko_beam beam{};
    CHECK_FALSE(
        beam.check_failure(beam.make_state(ra, rb, ra + rb), force{0, 0, 2 * m_crit}).has_value());
    // Tension and bending add: half sigma_c from each breaks.
    const double fn = -0.5 * law.tensile_strength * h.A, m = 0.5 * m_crit * (1 + 1e-9);
    CHECK_FALSE(law.check_failure(st, force{fn, 0, m * (1 - 2e-9)}).has_value());
    CHECK(law.check_failure(st, force{fn, 0, m}).has_value());
    // Compression holds against bending: 2 sigma_c of compression needs 3 sigma_c of bending.
    CHECK_FALSE(
        law.check_failure(st, force{2 * law.tensile_strength * h.A, 0, 2.9 * m_crit}).has_value());
    CHECK(
        law.check_failure(st, force{2 * law.tensile_strength * h.A, 0, 3.1 * m_crit}).has_value());
  }
  SUBCASE("two disks turned apart: the crack at the step computed by hand") {
    auto sim = make_pair(law);
    // Chosen so that m reaches m_crit after 10.5 steps: the bond breaks at the 11th.
    const double w = m_crit / (10.5 * h.kr * sim.dt) / 2;
    int k = 0;
    while (sim.st.bonds.size() == 1 && k < 100) {
      drive_step(sim, {vec2::Zero(), vec2::Zero()}, {-w, w});
      ++k;
    }
    CHECK(k == 11);
    REQUIRE(sim.st.log.cracks.size() == 1);
    const auto& c = sim.st.log.cracks[0];
    CHECK(c.criterion == break_criterion::tension);
    CHECK(c.mode == crack_mode::tensile);
    CHECK(c.step == 11);
    const double m11 = -h.kr * 2 * w * 11 * sim.dt;
    CHECK(rel(c.sigma, -std::abs(m11) * h.R / h.I) < 1e-12);  // fn = 0: bending only
    CHECK(c.tau == 0.0);
    CHECK(rel(c.energy, m11 * m11 / (2 * h.kr)) < 1e-12);
  }
}

TEST_CASE("parallel_bond: shear failure at |fs| = tau_c A") {
  const parallel_bond law = test_law();
  const hand_section h(law, ra, rb);
  const auto st = law.make_state(ra, rb, ra + rb);
  const double fs_crit = law.shear_strength * h.A;
  for (double sign : {1.0, -1.0}) {
    CHECK_FALSE(law.check_failure(st, force{0, sign * fs_crit * (1 - 1e-12), 0}).has_value());
    const auto c = law.check_failure(st, force{0, sign * fs_crit, 0});
    REQUIRE(c.has_value());
    CHECK(c->criterion == break_criterion::shear);
    CHECK(c->mode == crack_mode::shear);  // sigma = 0: criterion 3's side
    CHECK(rel(c->tau, sign * law.shear_strength) < 1e-15);
    CHECK(rel(c->energy, fs_crit * fs_crit / (2 * h.ks)) < 1e-14);
  }
  // Under compression a shear crack, whatever the normal force.
  const auto c = law.check_failure(st, force{10 * fs_crit, fs_crit, 0});
  REQUIRE(c.has_value());
  CHECK(c->criterion == break_criterion::shear);
  CHECK(c->mode == crack_mode::shear);
  // Two disks slid apart: the crack at the step computed by hand.
  auto sim = make_pair(law);
  const double u = fs_crit / (20.5 * h.ks * sim.dt);  // |fs| reaches tau_c A after 20.5 steps
  int k = 0;
  while (sim.st.bonds.size() == 1 && k < 100) {
    drive_step(sim, {vec2::Zero(), vec2(0, u)}, {0.0, 0.0});
    ++k;
  }
  CHECK(k == 21);
  REQUIRE(sim.st.log.cracks.size() == 1);
  CHECK(sim.st.log.cracks[0].criterion == break_criterion::shear);
}

TEST_CASE("parallel_bond: stored energy of the three springs") {
  const parallel_bond law = test_law();
  const hand_section h(law, ra, rb);
  auto st = law.make_state(ra, rb, ra + rb);
  st.fs = 812.0;
  st.m = -0.0123;
  const double d = ra + rb + 3e-9, fn = -h.kn * (d - (ra + rb));
  CHECK(rel(law.strain_energy(st, d),
            fn * fn / (2 * h.kn) + st.fs * st.fs / (2 * h.ks) + st.m * st.m / (2 * h.kr)) < 1e-14);
}

TEST_CASE("parallel_bond: validation names the parameter, its value and its range") {
  auto msg = [](parallel_bond law) { return error_message([&] { law.validate(); }); };
  CHECK(msg(parallel_bond{}).empty());
  CHECK(msg(test_law()).empty());
  parallel_bond law{};
  law.normal_stiffness_per_area = -1.0;
  CHECK(msg(law).find("parallel_bond_normal_stiffness_per_area (kn_bar, Pa/m) = -1 is outside "
                      "the allowed range (0, inf)") != std::string::npos);
  law = {};
  law.shear_stiffness_per_area = 0.0;
  CHECK(msg(law).find("parallel_bond_shear_stiffness_per_area (ks_bar, Pa/m) = 0") !=
        std::string::npos);
  law = {};
  law.radius_multiplier = 1.5;
  CHECK(msg(law).find("parallel_bond_radius_multiplier (lambda) = 1.5 is outside the allowed "
                      "range (0, 1]") != std::string::npos);
  law.radius_multiplier = 0.0;
  CHECK(msg(law).find("parallel_bond_radius_multiplier (lambda) = 0") != std::string::npos);
  law.radius_multiplier = 1.0;
  CHECK(msg(law).empty());
  law = {};
  law.tensile_strength = std::nan("");
  CHECK(msg(law).find("parallel_bond_tensile_strength (sigma_c, Pa)") != std::string::npos);
  law = {};
  law.shear_strength = -5.0;
  CHECK(msg(law).find("parallel_bond_shear_strength (tau_c, Pa) = -5") != std::string::npos);
  // make_simulation validates the law.
  rockdem::laws<pb_only> l;
  l.bond.shear_strength = 0;
  CHECK_THROWS_AS(rockdem::make_simulation<pb_only>(pair_input(ra, rb, ra + rb), {}, l),
                  rockdem::parameter_error);
}

#if defined(__GNUC__)
namespace {

using v4 = double __attribute__((vector_size(4 * sizeof(double))));
static_assert(rockdem::bond::LaneBondLaw<parallel_bond, v4>);
static_assert(rockdem::bond::LaneBondLaw<timoshenko_beam, v4>);
static_assert(!rockdem::bond::LaneBondLaw<rockdem::bond::none, v4>);

// The lanes compared here: 4 doubles where the build has AVX, else 2 (SSE2, native on x86-64).
// A 32-byte vector in a build without AVX is emulated, and GCC 12 fails on it (an internal
// compiler error under the sanitizers); the engine runs its 4-lane groups only in its AVX2 copy,
// which tests/sim/threads.cpp and the lattice test below hold to the 2-lane copy's bits.
#if defined(__AVX__)
constexpr std::size_t W = 4;
#else
constexpr std::size_t W = 2;
#endif
using vw = double __attribute__((vector_size(W * sizeof(double))));
static_assert(rockdem::bond::LaneBondLaw<parallel_bond, vw>);

// One step of W bonds through the lane interface, with the numbers in and out as arrays
// (vectors built whole from memory, not lane by lane).
template <class Law>
[[gnu::noinline]] void lane_step(const Law& law, typename Law::state_type* const (&s)[W],
                                 const double (&d)[W], const double (&vs)[W], const double (&dw)[W],
                                 double dt, double (&fn)[W], double (&fs)[W], double (&m)[W],
                                 bool (&broke)[W]) {
  rockdem::bond::lane_kinematics<vw> k;
  std::memcpy(&k.distance, d, sizeof d);
  std::memcpy(&k.vs, vs, sizeof vs);
  std::memcpy(&k.dw, dw, sizeof dw);
  const typename Law::state_type* in[W];
  for (std::size_t i = 0; i < W; ++i) in[i] = s[i];
  typename Law::template lanes<vw> l;
  law.template gather<vw, W>(in, l);
  rockdem::bond::lane_force<vw> f;
  law.template update_lanes<vw>(l, k, dt, f);
  rockdem::bond::lane_mask<vw> mask;
  law.template fails_lanes<vw>(l, f, mask);
  law.template store<vw, W>(s, l);
  std::memcpy(fn, &f.fn, sizeof fn);
  std::memcpy(fs, &f.fs, sizeof fs);
  std::memcpy(m, &f.m, sizeof m);
  std::int64_t b[W];
  std::memcpy(b, &mask, sizeof b);
  for (std::size_t i = 0; i < W; ++i) broke[i] = b[i] != 0;
}

// W random bonds near their strengths: the lane interface against the scalar update and
// check_failure of each bond, bit for bit. Returns the bonds that broke.
template <class Law, class MakeState>
int lanes_against_scalar(const Law& law, MakeState make_state, std::uint64_t seed, int groups) {
  rng g(seed);
  int broken = 0;
  for (int group = 0; group < groups; ++group) {
    typename Law::state_type st[W], ref[W];
    kinematics k[W];
    double d[W], vs[W], dw[W];
    for (std::size_t i = 0; i < W; ++i) {
      const double r1 = g.uniform(0.3e-3, 0.6e-3), r2 = g.uniform(0.3e-3, 0.6e-3);
      st[i] = make_state(g, r1, r2);
      ref[i] = st[i];
      d[i] = st[i].d0 * (1 + g.uniform(-1.5e-3, 1.5e-3));
      vs[i] = g.uniform(-2.0, 2.0);
      dw[i] = g.uniform(-4e3, 4e3);
      k[i] = {vec2(1, 0), d[i], 0.0, vs[i], dw[i]};
    }
    const double dt = g.uniform(1e-9, 2e-8);
    typename Law::state_type* s[W];
    for (std::size_t i = 0; i < W; ++i) s[i] = &st[i];
    double fn[W], fs[W], m[W];
    bool broke[W];
    lane_step(law, s, d, vs, dw, dt, fn, fs, m, broke);
    for (std::size_t i = 0; i < W; ++i) {
      CAPTURE(group);
      CAPTURE(i);
      const force fr = law.update(ref[i], k[i], dt);
      CHECK(bits(fn[i]) == bits(fr.fn));
      CHECK(bits(fs[i]) == bits(fr.fs));
      CHECK(bits(m[i]) == bits(fr.m));
      CHECK(bits(st[i].fs) == bits(ref[i].fs));
      CHECK(bits(st[i].m) == bits(ref[i].m));
      const bool scalar_breaks = law.check_failure(ref[i], fr).has_value();
      CHECK(broke[i] == scalar_breaks);
      broken += scalar_breaks;
    }
  }
  return broken;
}

}  // namespace

TEST_CASE("lane interface: the same bits as the scalar path on random bonds") {
  constexpr int groups = 2000;
  SUBCASE("parallel bond") {
    const parallel_bond law = test_law();
    const int broken = lanes_against_scalar(
        law,
        [&](rng& g, double r1, double r2) {
          auto s = law.make_state(r1, r2, r1 + r2);
          const double R = s.radius;
          s.fs = g.uniform(-1.2, 1.2) * law.shear_strength * 2 * R;
          s.m = g.uniform(-1.2, 1.2) * law.tensile_strength * R * R * 2 / 3;
          return s;
        },
        11, groups);
    // Both outcomes are exercised.
    CHECK(broken > groups / 10);
    CHECK(broken < static_cast<int>(W) * groups - groups / 10);
  }
  SUBCASE("the paper's bond") {
    const timoshenko_beam law{};
    const int broken = lanes_against_scalar(
        law,
        [&](rng& g, double r1, double r2) {
          auto s = law.make_state(r1, r2, r1 + r2);
          s.fs = g.uniform(-1.2, 1.2) * law.shear_strength * s.diameter;
          s.m = g.uniform(-1e-2, 1e-2);
          return s;
        },
        12, groups);
    CHECK(broken > groups / 10);
    CHECK(broken < static_cast<int>(W) * groups - groups / 10);
  }
}
#endif

TEST_CASE("parallel_bond: a bonded lattice under platen compression runs on the SIMD loop") {
  // 15 x 20 disks, 1 mm spacing, radii 0.45-0.5 mm; kn_bar = E_p / 1 mm so that kn = kn_bar 2R
  // is about the paper bond's E_p D / L, ks_bar = kn_bar / 3.88 as its ks for D = L. The top
  // platen moves down at 0.05 m/s for a strain of 2e-4: no bond breaks, the run stays finite,
  // the stored energy stays below the platens' work, and the platen force is that of the
  // paper's bond within the difference of their widths (2 min(r) against 4 ra rb / (ra + rb)).
  using M = rockdem::model<parallel_bond>;
  const auto in = triangular_lattice(15, 20, 1e-3, 0.1, 7, true);
  const double speed = 0.05;
  const auto platens = compression_platens(in, speed);
  const double height = platens[1].point.y() - platens[0].point.y();
  rockdem::laws<M> l;
  l.bond.normal_stiffness_per_area = Ep / 1e-3;
  l.bond.shear_stiffness_per_area = Ep / 1e-3 / 3.88;
  auto sim = rockdem::make_simulation<M>(in, platens, l);
  auto paper = rockdem::make_simulation<rockdem::paper_model>(in, platens);
  paper.dt = sim.dt;
  REQUIRE(sim.st.bonds.size() > 800);
  const auto steps = static_cast<std::uint64_t>(2e-4 * height / speed / sim.dt);
  double work = 0;  // by the top platen on the particles, J/m
  for (std::uint64_t k = 0; k < steps; ++k) {
    rockdem::step(sim);
    rockdem::step(paper);
    work += sim.st.walls[1].force.y() * speed * sim.dt;
  }
  CHECK(state_is_finite(sim));
  CHECK(sim.st.broken == 0);
  const double stored =
      rockdem::bond_energy(sim) + rockdem::contact_energy(sim) + rockdem::kinetic_energy(sim);
  CHECK(stored > 0);
  CHECK(work > 0);
  CHECK(stored < 1.05 * work);
  const double f = sim.st.walls[1].force.y(), fp = paper.st.walls[1].force.y();
  CHECK(f > 0);
  CHECK(rel(f, fp) < 0.1);
  // The top and bottom platens carry nearly the same load (quasi-static).
  CHECK(rel(-sim.st.walls[0].force.y(), f) < 0.1);
}
