// Tests of make_simulation (sim/build.hpp): every invalid parameter raises parameter_error whose
// message names the parameter and its value; what a valid build sets up (masses and inertias of
// disks, stress-free bonds, the skin, the time step); and snapshot/restore reproducing a run bit
// for bit (the radial-strain controller's rollback relies on it).
#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace rockdem_test;
using rockdem::boundary::platen;
using M = rockdem::paper_model;

// Three bonded disks in a row between a bottom and a top platen.
rockdem::specimen_input row() {
  rockdem::specimen_input in;
  in.x = {0.0, 1e-3, 2e-3};
  in.y = {0.5e-3, 0.5e-3, 0.5e-3};
  in.r = {0.5e-3, 0.5e-3, 0.5e-3};
  in.bonds = {{0, 1}, {1, 2}};
  return in;
}
platen bottom() {
  platen w;
  w.point = vec2(0, 0);
  w.normal = vec2(0, 1);
  return w;
}
platen top(double y = 1e-3) {
  platen w;
  w.point = vec2(0, y);
  w.normal = vec2(0, -1);
  return w;
}

// The message of the parameter_error that building with these inputs raises ("" if none, and
// "(other exception)" if another type is thrown).
std::string build_error(const rockdem::specimen_input& in, std::vector<platen> walls,
                        const rockdem::laws<M>& law = {}, const rockdem::settings& cfg = {}) {
  try {
    (void)rockdem::make_simulation<M>(in, std::move(walls), law, cfg);
  } catch (const rockdem::parameter_error& e) {
    return e.what();
  } catch (...) {
    return "(other exception)";
  }
  return "";
}

// The message contains every one of the fragments.
bool names(const std::string& msg, std::initializer_list<const char*> fragments) {
  if (msg.empty()) return false;
  for (const char* f : fragments)
    if (msg.find(f) == std::string::npos) return false;
  return true;
}

}  // namespace

TEST_CASE("make_simulation: a valid scene builds") {
  CHECK(build_error(row(), {bottom(), top()}).empty());
  CHECK(build_error(row(), {}).empty());
}

TEST_CASE("make_simulation: particle geometry and bonds are validated") {
  auto in = row();
  in.r[1] = 0.0;
  CHECK(names(build_error(in, {}), {"radius", "particle 1", "= 0"}));
  in = row();
  in.r[2] = -2e-4;
  CHECK(names(build_error(in, {}), {"radius", "particle 2", "-0.0002"}));
  in = row();
  in.x[0] = std::nan("");
  CHECK(names(build_error(in, {}), {"position of particle 0"}));
  in = row();
  in.y.pop_back();
  CHECK(names(build_error(in, {}), {"same length"}));
  CHECK(names(build_error(rockdem::specimen_input{}, {}), {"no particles"}));

  in = row();
  in.bonds.emplace_back(1, 7);  // out of range
  CHECK(names(build_error(in, {}), {"bond (1, 7)", "[0, 3)"}));
  in = row();
  in.bonds.emplace_back(2, 2);  // a particle bonded to itself
  CHECK(names(build_error(in, {}), {"bond (2, 2)"}));
  in = row();
  in.bonds.emplace_back(1, 0);  // (0, 1) again, reversed
  CHECK(names(build_error(in, {}), {"bond (1, 0)", "twice"}));
  in = row();
  in.x[1] = in.x[0];
  in.y[1] = in.y[0];
  CHECK(names(build_error(in, {}), {"bond (0, 1)", "same position"}));
  // Bonds given to a model without a bond law.
  using granular =
      rockdem::model<rockdem::bond::none, rockdem::contact::hertz_line<>, rockdem::damping::none>;
  CHECK_THROWS_WITH_AS(rockdem::make_simulation<granular>(row(), {}),
                       doctest::Contains("bond::none"), rockdem::parameter_error);
}

TEST_CASE("make_simulation: material parameters name themselves and their values") {
  using law_t = rockdem::laws<M>;
  auto with = [](auto edit) {
    law_t law;
    edit(law);
    return build_error(row(), {bottom(), top()}, law);
  };
  CHECK(
      names(with([](law_t& l) { l.bond.youngs_modulus = 0; }), {"particle_youngs_modulus", "= 0"}));
  CHECK(names(with([](law_t& l) { l.bond.youngs_modulus = -146e9; }),
              {"particle_youngs_modulus", "-1.46e+11"}));
  CHECK(names(with([](law_t& l) { l.contact.youngs_modulus = -3; }),
              {"particle_youngs_modulus", "-3"}));
  for (double nu : {0.5, 0.7, -1.0, -1.5}) {
    CAPTURE(nu);
    std::ostringstream v;
    v << nu;
    CHECK(names(with([&](law_t& l) { l.bond.poissons_ratio = nu; }),
                {"particle_poissons_ratio", v.str().c_str(), "(-1, 0.5)"}));
    CHECK(names(with([&](law_t& l) { l.contact.poissons_ratio = nu; }),
                {"particle_poissons_ratio", v.str().c_str()}));
  }
  // Just inside the open interval is fine.
  CHECK(with([](law_t& l) { l.bond.poissons_ratio = l.contact.poissons_ratio = 0.499; }).empty());
  CHECK(with([](law_t& l) { l.bond.poissons_ratio = l.contact.poissons_ratio = -0.99; }).empty());
  CHECK(
      names(with([](law_t& l) { l.bond.tensile_strength = 0; }), {"bond_tensile_strength", "= 0"}));
  CHECK(names(with([](law_t& l) { l.bond.shear_strength = -5e6; }),
              {"bond_shear_strength", "-5e+06"}));
  CHECK(names(with([](law_t& l) { l.contact.friction = -0.1; }), {"particle_friction", "-0.1"}));
  CHECK(with([](law_t& l) { l.contact.friction = 0; }).empty());  // frictionless is allowed
  CHECK(names(with([](law_t& l) { l.damper.ratio = -1; }), {"damping_ratio", "-1"}));
}

TEST_CASE("make_simulation: settings name themselves and their values") {
  auto with = [](auto edit) {
    rockdem::settings cfg;
    edit(cfg);
    return build_error(row(), {}, {}, cfg);
  };
  CHECK(names(with([](rockdem::settings& c) { c.density = 0; }), {"density", "= 0"}));
  CHECK(names(with([](rockdem::settings& c) { c.density = -2742; }), {"density", "-2742"}));
  CHECK(names(with([](rockdem::settings& c) { c.time_step = -1e-8; }), {"time_step", "-1e-08"}));
  CHECK(names(with([](rockdem::settings& c) { c.time_step_fraction = 0; }),
              {"time_step_fraction", "= 0"}));
  CHECK(names(with([](rockdem::settings& c) { c.time_step_fraction = 1.5; }),
              {"time_step_fraction", "1.5"}));
  CHECK(names(with([](rockdem::settings& c) { c.skin = -1e-4; }), {"skin", "-0.0001"}));
  CHECK(names(with([](rockdem::settings& c) { c.max_relative_move = 0; }),
              {"max_relative_move", "= 0"}));
}

TEST_CASE("make_simulation: platens are validated") {
  auto w = bottom();
  w.youngs_modulus = -1;
  CHECK(names(build_error(row(), {w}), {"platen 0", "youngs_modulus", "-1"}));
  w = top();
  w.poissons_ratio = 0.5;
  CHECK(names(build_error(row(), {bottom(), w}), {"platen 1", "poissons_ratio", "0.5"}));
  w = top();
  w.friction = -0.3;
  CHECK(names(build_error(row(), {bottom(), w}), {"platen 1", "friction", "-0.3"}));
  w = bottom();
  w.normal = vec2(0, 2);
  CHECK(names(build_error(row(), {w}), {"platen 0", "normal", "2"}));
  // Inverted: the top platen below the bottom one, facing each other's backs.
  CHECK(names(build_error(row(), {bottom(), top(-1e-3)}), {"platens 0 and 1", "-0.001"}));
  // Overlapping: both planes at the same height.
  CHECK(names(build_error(row(), {bottom(), top(0.0)}), {"platens 0 and 1", "gap 0"}));
  // A particle behind a platen (centre below the bottom plane, or above the top one).
  auto in = row();
  in.y[2] = -1e-4;
  CHECK(
      names(build_error(in, {bottom(), top(2e-3)}), {"particle 2", "behind platen 0", "-0.0001"}));
  CHECK(names(build_error(row(), {bottom(), top(0.4e-3)}),
              {"particle 0", "behind platen 1", "-0.0001"}));
}

TEST_CASE("make_simulation: what a valid build sets up") {
  auto in = triangular_lattice(4, 3, 1e-3, 0.3, 2);
  rockdem::settings cfg;
  cfg.density = 3000;
  const auto sim = rockdem::make_simulation<M>(in, {}, {}, cfg);
  const auto& p = sim.st.particles;
  double rsum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = 3000 * pi * in.r[i] * in.r[i];  // a disk of unit thickness
    CHECK(rel(p.mass(i), m) < 1e-14);
    CHECK(rel(1 / p.rot.inv_inertia[i], 0.5 * m * in.r[i] * in.r[i]) < 1e-14);
    CHECK(p.v[i] == vec2::Zero());
    CHECK(p.rot.theta[i] == 0.0);
    rsum += in.r[i];
  }
  CHECK(rel(sim.skin, 0.2 * rsum / p.size()) < 1e-14);
  CHECK(rel(sim.dt, 0.8 * rockdem::stable_time_step(sim).bound) < 1e-12);
  // Bonds are stress-free where they formed: no load at all before anything moves.
  auto copy = sim;
  rockdem::compute_loads(copy);
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(copy.work.load.f[i].norm() < 1e-6);
    CHECK(std::abs(copy.work.load.torque[i]) < 1e-12);
  }
  // Bonded pairs are not contact candidates.
  for (const auto& c : sim.st.contacts)
    for (const auto& bd : sim.st.bonds) CHECK_FALSE((c.a == bd.a && c.b == bd.b));
  // An explicit time step below the bound is used as given.
  cfg.time_step = 1e-9;
  CHECK(rockdem::make_simulation<M>(in, {}, {}, cfg).dt == 1e-9);
  // A scene with no stiffness at all (one free disk) cannot derive a step.
  rockdem::specimen_input one;
  one.x = {0};
  one.y = {0};
  one.r = {1e-3};
  CHECK_THROWS_WITH_AS(rockdem::make_simulation<M>(one, {}), doctest::Contains("time_step"),
                       rockdem::parameter_error);
}

TEST_CASE("snapshot and restore reproduce a run bit for bit") {
  // A loaded, cracking specimen: a lattice squeezed between platens fast enough to break bonds.
  auto in = triangular_lattice(6, 6, 1e-3, 0.1, 4, true);
  double ymin = 1e9, ymax = -1e9;
  for (std::size_t i = 0; i < in.y.size(); ++i) {
    ymin = std::min(ymin, in.y[i] - in.r[i]);
    ymax = std::max(ymax, in.y[i] + in.r[i]);
  }
  auto lo = bottom(), hi = top(ymax);
  lo.point = vec2(0, ymin);
  hi.velocity = vec2(0, -2.0);
  rockdem::laws<M> law;
  law.bond.tensile_strength = 5e6;
  auto sim = rockdem::make_simulation<M>(in, {lo, hi}, law);
  rockdem::run(sim, 300);
  const auto saved = rockdem::snapshot(sim);
  rockdem::run(sim, 700);
  const auto first = sim.st;
  REQUIRE(first.broken > 0);  // the interval saw cracks, contacts and platen loads
  REQUIRE(!first.contacts.empty());
  rockdem::restore(sim, saved);
  rockdem::run(sim, 700);
  const auto& second = sim.st;
  CHECK(second.particles == first.particles);
  CHECK(second.step == first.step);
  CHECK(second.time == first.time);
  CHECK(second.broken == first.broken);
  CHECK(second.log.cracks.size() == first.log.cracks.size());
  CHECK(second.log.energy == first.log.energy);
  REQUIRE(second.bonds.size() == first.bonds.size());
  for (std::size_t k = 0; k < first.bonds.size(); ++k) {
    CHECK(second.bonds[k].s.fs == first.bonds[k].s.fs);
    CHECK(second.bonds[k].s.m == first.bonds[k].s.m);
  }
  REQUIRE(second.contacts.size() == first.contacts.size());
  for (std::size_t k = 0; k < first.contacts.size(); ++k)
    CHECK(second.contacts[k].s.tangential.fs == first.contacts[k].s.tangential.fs);
  CHECK(second.walls[1].force == first.walls[1].force);
  CHECK(second.walls[1].point == first.walls[1].point);
}
