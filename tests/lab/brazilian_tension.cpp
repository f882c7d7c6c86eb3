// The Brazilian and uniaxial tension tests of section 3.3 (lab/brazilian.hpp, lab/tension.hpp)
// on small specimens of the paper's material (Table 2, Case 1) with the same radius range, run
// to failure: the Brazilian formula against hand values, the geometry of both set-ups, the
// rigidly driven grips (zero inverse mass) moving exactly as prescribed, the two grips carrying
// the same load, strengths of the order of the bond strength, tensile cracking in tension, and
// the two tensile strengths of one material close to each other (the paper: 15.51 MPa
// Brazilian, 16.05 MPa uniaxial).
#include <rockdem/control/axial_strain.hpp>
#include <rockdem/damping/critical_viscous.hpp>
#include <rockdem/lab/brazilian.hpp>
#include <rockdem/lab/tension.hpp>
#include <rockdem/sim/model.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace {

using namespace rockdem;
using M = paper_model;

constexpr double sigma_c = 60.0e6;                 // bond tensile strength, Pa (Table 2, Case 1)
constexpr double r_min = 0.35e-3, r_max = 0.7e-3;  // m: r_max / r_min = 2 as the paper's
constexpr double diameter = 0.02;                  // m: about 300 particles
constexpr double width = 0.012, height = 0.024;    // m: about 280 particles

laws<M> table2() {
  laws<M> l;  // the defaults are Table 2, Case 1; spelled out for the reader
  l.bond.youngs_modulus = 146.0e9;
  l.bond.poissons_ratio = 0.2;
  l.bond.tensile_strength = sigma_c;
  l.bond.shear_strength = 245.0e6;
  l.contact.youngs_modulus = 146.0e9;
  l.contact.poissons_ratio = 0.2;
  l.contact.friction = 0.5;
  return l;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct brazilian_result {
  lab::packed_specimen pk;
  lab::brazilian_test<M> test;
  lab::stop_reason why{};
  double strength = 0, seconds = 0;
};

// The disk loaded at 0.1 m/s (the strength of this disk is the same to 1% at 0.003 m/s).
const brazilian_result& brazilian() {
  static const brazilian_result r = [] {
    const auto t0 = std::chrono::steady_clock::now();
    lab::disk_options o;
    o.diameter = diameter;
    o.r_min = r_min;
    o.r_max = r_max;
    brazilian_result b{lab::pack_disk(o), {}, {}, 0, 0};
    b.test = lab::make_brazilian_test<M>(b.pk.packing, diameter, table2(), settings{},
                                         boundary::platen{}, 10);
    control::axial_strain c;
    c.velocity = 0.1;
    c.interval = 500;
    b.why = lab::run_compression(b.test, c, lab::brazilian_stop(), [](const auto&, const auto&) {});
    b.strength = lab::brazilian_strength(b.test.rig);
    b.seconds = seconds_since(t0);
    return b;
  }();
  return r;
}

struct tension_result {
  lab::packed_specimen pk;
  lab::tension_test<M> test;
  lab::stop_reason why{};
  double strength = 0, seconds = 0, velocity = 0.02;
  std::vector<vec2> x0;          // positions at the start
  bool grips_exact = true;       // every recorded step: grip velocities as prescribed, no rotation
  double worst_top_error = 0;    // largest |y - y0 - v t| of a top-grip particle, m
  double worst_bottom_move = 0;  // largest |x - x0| of a bottom-grip particle, m
};

// The rectangle pulled at 0.02 m/s, checking the grips after every control interval.
const tension_result& tension() {
  static const tension_result r = [] {
    const auto t0 = std::chrono::steady_clock::now();
    lab::specimen_options o;
    o.width = width;
    o.height = height;
    o.r_min = r_min;
    o.r_max = r_max;
    tension_result t{lab::pack_rectangle(o), {}, {}, 0, 0, 0.02, {}, true, 0, 0};
    t.test = lab::make_tension_test<M>(t.pk.packing, width, height, table2(), settings{}, 0, 10);
    t.x0 = t.test.sim.st.particles.x;
    control::axial_strain c;
    c.velocity = t.velocity;
    c.interval = 200;
    const auto check = [&t](const simulation<M>& s, const lab::tension_rig<M>& rig) {
      const auto& p = s.st.particles;
      const double moved = t.velocity * s.st.time;
      for (const index_t i : rig.top_grip) {
        t.grips_exact &=
            p.v[i] == vec2(0.0, t.velocity) && p.rot.omega[i] == 0.0 && p.x[i].x() == t.x0[i].x();
        t.worst_top_error = std::max(t.worst_top_error, std::abs(p.x[i].y() - t.x0[i].y() - moved));
      }
      for (const index_t i : rig.bottom_grip) {
        t.grips_exact &= p.v[i] == vec2::Zero() && p.rot.omega[i] == 0.0;
        t.worst_bottom_move = std::max(t.worst_bottom_move, (p.x[i] - t.x0[i]).norm());
      }
    };
    t.why = lab::run_tension(t.test, c, lab::tension_stop(), check);
    t.strength = lab::tensile_strength(t.test.rig.curve);
    t.seconds = seconds_since(t0);
    return t;
  }();
  return r;
}

}  // namespace

TEST_CASE("brazilian_strength is 2 F / (pi D)") {
  // F = 1 MN/m on D = 50 mm: 2e6 / (0.05 pi) = 12.732395447351628 MPa.
  CHECK(lab::brazilian_strength(1.0e6, 0.05) ==
        doctest::Approx(12.732395447351628e6).epsilon(1e-15));
  // The paper's 96 mm disk at 15.51 MPa carries F = 15.51e6 pi 0.096 / 2 = 2.3388 MN/m.
  CHECK(lab::brazilian_strength(2.33883e6, 0.096) == doctest::Approx(15.51e6).epsilon(1e-5));
  CHECK(lab::brazilian_strength(0.0, 0.1) == 0.0);
  CHECK_THROWS_AS(lab::brazilian_strength(1.0e6, 0.0), parameter_error);
  CHECK_THROWS_AS(lab::brazilian_strength(1.0e6, -1.0), parameter_error);

  // From a rig: the curve holds F / D as the axial stress, so sigma_t = (2 / pi) max(F / D).
  lab::rig<M> r;
  r.width = 0.04;
  for (const double s : {0.0, 5.0e6, 20.0e6, 12.0e6}) {
    measure::curve_point q;
    q.axial_stress = s;
    r.curve.push_back(q);
  }
  CHECK(lab::brazilian_peak_force(r) == doctest::Approx(20.0e6 * 0.04));
  CHECK(lab::brazilian_strength(r) == doctest::Approx(2.0 * 20.0e6 / std::numbers::pi));
}

TEST_CASE("a rigidly driven particle: eq 8 leaves 2 m of the other, leapfrog keeps its velocity") {
  constexpr double inf = std::numeric_limits<double>::infinity();
  CHECK(damping::pair_mass(inf, 3.0) == 6.0);
  CHECK(damping::pair_mass(3.0, inf) == 6.0);

  // Two bonded disks; disk 0 made rigid and driven at 0.5 m/s away from disk 1 for 2000 steps:
  // its velocity stays exactly what it was given, disk 1 follows, and nothing goes non-finite.
  specimen_input in{{0.0, 1e-3}, {0.0, 0.0}, {0.5e-3, 0.5e-3}, {{0, 1}}};
  auto sim = make_simulation<M>(in, {});
  lab::make_rigid(sim, 0);
  auto& p = sim.st.particles;
  p.v[0] = vec2(-0.5, 0.0);
  const double x0 = p.x[0].x();
  for (int k = 0; k < 2000; ++k) step(sim);
  CHECK(p.v[0] == vec2(-0.5, 0.0));
  CHECK(p.rot.omega[0] == 0.0);
  CHECK(p.x[0].x() == doctest::Approx(x0 - 0.5 * sim.st.time).epsilon(1e-12));
  CHECK(std::isfinite(p.v[1].x()));
  CHECK(p.v[1].x() < 0.0);  // pulled along by the bond
  CHECK(sim.st.broken == 0);
}

TEST_CASE("Brazilian test: set-up, failure by splitting, strength of the order of sigma_c") {
  const auto& b = brazilian();
  const auto& pk = b.pk.packing;
  const auto& sim = b.test.sim;
  MESSAGE("Brazilian disk D = " << diameter * 1e3 << " mm: " << pk.r.size() << " particles, "
                                << pk.bonds.size() << " bonds; sigma_t = " << b.strength / 1e6
                                << " MPa (" << b.strength / sigma_c << " sigma_c); " << sim.st.step
                                << " steps, " << b.seconds << " s; cracks " << sim.st.log.tensile
                                << " tensile, " << sim.st.log.shear << " shear; stop "
                                << std::string(lab::to_string(b.why)));
  REQUIRE(pk.r.size() > 200);
  REQUIRE(pk.r.size() < 500);
  CHECK(sim.st.bonds.size() + sim.st.broken == pk.bonds.size());  // every touching pair bonded

  // Platens: the bottom one at the lowest particle, the top one at the highest, facing each
  // other; the bottom one fixed, the top one moved down by v t.
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < pk.r.size(); ++i) {
    lo = std::min(lo, pk.y[i] - pk.r[i]);
    hi = std::max(hi, pk.y[i] + pk.r[i]);
  }
  const auto& w = sim.st.walls;
  REQUIRE(w.size() == 2);
  CHECK(w[0].point.y() == lo);
  CHECK(w[0].normal == vec2(0.0, 1.0));
  CHECK(w[1].normal == vec2(0.0, -1.0));
  CHECK(w[0].velocity == vec2::Zero());
  CHECK(w[1].velocity == vec2(0.0, -0.1));
  CHECK(w[1].point.y() == doctest::Approx(hi - 0.1 * sim.st.time).epsilon(1e-9));
  CHECK(w[0].friction == 0.3);  // Table 2 steel
  CHECK(w[0].youngs_modulus == 200.0e9);

  // It failed: the force fell to half its peak after bonds broke.
  CHECK(b.why == lab::stop_reason::post_peak);
  const auto& curve = b.test.rig.curve;
  const std::size_t ip = measure::peak_index(curve);
  CHECK(curve.back().axial_stress < 0.5 * curve[ip].axial_stress);
  // A bonded packing cannot hold more than its bonds: cut by a line, the bonds crossing it at
  // sigma_c carry about Z phi sigma_c / pi = 1.2 sigma_c (Z = 4.6 bonds a particle, area
  // fraction phi = 0.84) if all broke at once, and they do not; the disk splits at 0.4-0.7
  // sigma_c for 8 seeds. A broad range that catches a wrong factor of 2 or pi.
  CHECK(b.strength > 0.1 * sigma_c);
  CHECK(b.strength < 1.0 * sigma_c);
  // Splitting: before the peak the cracks are tensile.
  std::size_t tensile = 0, shear = 0;
  for (const auto& k : sim.st.log.cracks)
    if (k.step <= curve[ip].step) ++(k.mode == bond::crack_mode::tensile ? tensile : shear);
  MESSAGE("pre-peak cracks: " << tensile << " tensile, " << shear << " shear");
  CHECK(tensile > 2 * shear);
}

TEST_CASE("tension test: grips, equilibrium, tensile failure, strength of the order of sigma_c") {
  const auto& t = tension();
  const auto& pk = t.pk.packing;
  const auto& sim = t.test.sim;
  const auto& rig = t.test.rig;
  MESSAGE("tension specimen " << width * 1e3 << " x " << height * 1e3 << " mm: " << pk.r.size()
                              << " particles, " << pk.bonds.size() << " bonds, grips "
                              << rig.top_grip.size() << " + " << rig.bottom_grip.size()
                              << "; strength " << t.strength / 1e6 << " MPa ("
                              << t.strength / sigma_c << " sigma_c); " << sim.st.step << " steps, "
                              << t.seconds << " s; cracks " << sim.st.log.tensile << " tensile, "
                              << sim.st.log.shear << " shear; stop "
                              << std::string(lab::to_string(t.why)));
  REQUIRE(pk.r.size() > 200);
  REQUIRE(pk.r.size() < 500);

  // The grips are exactly the particles whose centre is within 3 r_max of the top and bottom
  // edges (brute force over the packing), and they are rigid.
  const double r_big = *std::max_element(pk.r.begin(), pk.r.end());
  CHECK(rig.grip_depth == 3.0 * r_big);
  std::vector<index_t> top, bottom;
  for (std::size_t i = 0; i < pk.r.size(); ++i) {
    if (pk.y[i] > height - 3.0 * r_big) top.push_back(static_cast<index_t>(i));
    if (pk.y[i] < 3.0 * r_big) bottom.push_back(static_cast<index_t>(i));
  }
  CHECK(rig.top_grip == top);
  CHECK(rig.bottom_grip == bottom);
  CHECK(rig.free_length == doctest::Approx(height - 6.0 * r_big));
  for (const auto* g : {&top, &bottom})
    for (const index_t i : *g) {
      CHECK(sim.st.particles.inv_mass[i] == 0.0);
      CHECK(sim.st.particles.rot.inv_inertia[i] == 0.0);
    }

  // The grips moved as prescribed after every interval: top at exactly (0, v), displaced by
  // v t to rounding, not rotating, not sliding sideways; bottom at rest where it started.
  CHECK(t.grips_exact);
  CHECK(t.worst_top_error < 1e-10 * height);
  CHECK(t.worst_bottom_move == 0.0);

  // Failure: the stress fell below a fifth of the peak with bonds broken.
  CHECK(t.why == lab::stop_reason::post_peak);
  const auto& curve = rig.curve;
  CHECK(curve.front().stress == 0.0);
  const std::size_t ip = lab::peak_index(curve);
  CHECK(curve.back().stress < 0.2 * curve[ip].stress);
  // Quasi-static at 0.02 m/s: on the way up the two grips carry the same pull (two separate
  // sums over different particles; measured within 0.1% at half the peak for 8 seeds). At the
  // peak itself a crack is running and they differ by up to 15%.
  std::size_t ih = 0;
  while (curve[ih].stress < 0.5 * curve[ip].stress) ++ih;
  CHECK(std::abs(curve[ih].bottom_stress - curve[ih].stress) < 0.01 * curve[ih].stress);
  // The range of the Brazilian test (measured: 0.5-0.65 sigma_c for 8 seeds).
  CHECK(t.strength > 0.1 * sigma_c);
  CHECK(t.strength < 1.0 * sigma_c);
  // The strain from the grips and from the gauges agree before failure (the grips do not slip).
  CHECK(curve[ip].gauge_strain == doctest::Approx(curve[ip].strain).epsilon(0.2));
  // Cracks in tension are tensile (criterion 1 of section 2.2).
  const double all = static_cast<double>(sim.st.log.tensile + sim.st.log.shear);
  REQUIRE(all > 0);
  CHECK(static_cast<double>(sim.st.log.tensile) > 0.8 * all);
}

TEST_CASE("the uniaxial and Brazilian tensile strengths of one material are close") {
  const double st = tension().strength, sb = brazilian().strength;
  // The paper: 16.05 against 15.51 MPa (ratio 1.03). Here 8 seeds give 0.72-1.28 (the small
  // disk's strength scatters most, 26-48 MPa); a factor of 1.5 either way is what is robust for
  // specimens of 300 particles.
  MESSAGE("uniaxial " << st / 1e6 << " MPa, Brazilian " << sb / 1e6 << " MPa, ratio " << st / sb);
  CHECK(st / sb > 1.0 / 1.5);
  CHECK(st / sb < 1.5);
}

TEST_CASE("make_tension_test refuses grips that leave no free length or hold no particle") {
  lab::specimen_options o;
  o.width = width;
  o.height = height;
  o.r_min = r_min;
  o.r_max = r_max;
  const auto pk = lab::pack_rectangle(o);
  CHECK_THROWS_AS(
      lab::make_tension_test<M>(pk.packing, width, height, table2(), settings{}, 0.5 * height),
      parameter_error);
  CHECK_THROWS_AS(lab::make_tension_test<M>(pk.packing, width, height, table2(), settings{}, 1e-6),
                  parameter_error);
}
