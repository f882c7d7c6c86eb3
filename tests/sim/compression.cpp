// A small bonded rectangle compressed between two platens with the paper's full model (Timoshenko
// bonds, Hertz contacts with friction, critical viscous damping; sim/step.hpp's wall pass and
// platen reactions): the run is stable at 0.05 m/s, the stress-strain curve (stress = top platen
// force / width, strain = platen displacement / height) has an initial slope that does not
// depend on the time step (dt against dt/2 within 1 %), of the size a bonded triangular lattice
// should have, with the two platens in equilibrium and the time step still below the stable
// bound of the loaded specimen.
#include "../support/scenes.hpp"
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace rockdem_test;
using M = rockdem::paper_model;

struct curve {
  std::vector<double> strain, stress, bottom_stress;
  double slope = 0;  ///< least-squares slope on the fit window, Pa
  double final_bound = 0, dt = 0;
  std::uint64_t broken = 0;
};

// 15 x 20 disks, 1 mm spacing, radii 0.45-0.5 mm (the bottom and top rows exactly 0.5 mm, so
// that the platens touch every disk of those rows), every lattice neighbour bonded. The top
// platen moves down at `speed` until the strain reaches `strain_end`; the step is `dt_factor`
// times the default (0.8 of the stable bound).
curve compress(double dt_factor, double speed = 0.05, double strain_end = 3e-4) {
  const auto in = triangular_lattice(15, 20, 1e-3, 0.1, 7, true);
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (std::size_t i = 0; i < in.r.size(); ++i) {
    xmin = std::min(xmin, in.x[i] - in.r[i]);
    xmax = std::max(xmax, in.x[i] + in.r[i]);
    ymin = std::min(ymin, in.y[i] - in.r[i]);
    ymax = std::max(ymax, in.y[i] + in.r[i]);
  }
  const double width = xmax - xmin, height = ymax - ymin;
  rockdem::boundary::platen lo, hi;  // steel, wall friction 0.3 (Table 2)
  lo.point = vec2(0, ymin);
  lo.normal = vec2(0, 1);
  hi.point = vec2(0, ymax);
  hi.normal = vec2(0, -1);
  hi.velocity = vec2(0, -speed);
  auto sim = rockdem::make_simulation<M>(in, {lo, hi});
  sim.dt *= dt_factor;
  curve c;
  c.dt = sim.dt;
  const auto steps = static_cast<std::uint64_t>(strain_end * height / speed / sim.dt);
  rockdem::run(sim, steps, [&](const auto& s) {
    c.strain.push_back((ymax - s.st.walls[1].point.y()) / height);
    c.stress.push_back(s.st.walls[1].force.y() / width);          // particles push the top up
    c.bottom_stress.push_back(-s.st.walls[0].force.y() / width);  // and the bottom down
  });
  c.broken = sim.st.broken;
  c.final_bound = rockdem::stable_time_step(sim).bound;
  // Least squares on the elastic part after the start-up transient, strain 1e-4 to 3e-4.
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < c.strain.size(); ++k) {
    if (c.strain[k] < 1e-4 || c.strain[k] > 3e-4) continue;
    n += 1, sx += c.strain[k], sy += c.stress[k];
    sxx += c.strain[k] * c.strain[k], sxy += c.strain[k] * c.stress[k];
  }
  c.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return c;
}

}  // namespace

TEST_CASE("bonded rectangle under platen compression: initial slope independent of the step") {
  curve full, half;
  CHECK_NOTHROW(full = compress(1.0));
  CHECK_NOTHROW(half = compress(0.5));
  REQUIRE(full.strain.size() > 1000);
  REQUIRE(half.strain.size() > 2000);
  const double ratio = half.slope / full.slope;
  // Central-force triangular lattice: E = 2 k / sqrt(3) with k = kn = E_p (D = L, eq 9).
  const double lattice_modulus = 2 * Ep / std::sqrt(3.0);
  MESSAGE("compression: dt = " << full.dt << " s, slope " << full.slope / 1e9 << " GPa; dt/2: "
                               << half.slope / 1e9 << " GPa; ratio " << ratio << "; stress at "
                               << "strain 3e-4: " << full.stress.back() / 1e6 << " MPa; slope / "
                               << "(2 E_p/sqrt 3) = " << full.slope / lattice_modulus);
  CHECK(std::abs(ratio - 1) < 0.01);
  // Plausible size: the Hertz platen contacts and free sides soften, shear springs stiffen.
  CHECK(full.slope > 0.6 * lattice_modulus);
  CHECK(full.slope < 1.3 * lattice_modulus);
  // Quasi-static at 0.05 m/s: the two platens carry the same load at the end (to 1 %), nothing
  // broke at these stresses, and the step chosen at build is still below the stable bound of the
  // loaded specimen (its platen and contact stiffnesses grew with the load).
  CHECK(std::abs(full.stress.back() - full.bottom_stress.back()) < 0.01 * full.stress.back());
  CHECK(full.broken == 0);
  CHECK(full.dt < full.final_bound);
  // The stress rises monotonically on the fit window (no ringing left).
  std::size_t drops = 0;
  for (std::size_t k = 1; k < full.strain.size(); ++k)
    if (full.strain[k] > 1e-4 && full.stress[k] < full.stress[k - 1]) ++drops;
  CHECK(drops == 0);
}
