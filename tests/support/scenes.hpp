#pragma once
/// @file
/// @brief Shared scenes and helpers of the core tests: a portable random stream, bonded pairs,
/// triangular lattices, a kinematic driver for prescribed motions, momenta, energies, and the
/// paper's parameters (Table 2, Case 1) written out once.
///
/// Every expected value of a test is computed in the test from the paper's formulas; nothing
/// here calls into the library to produce a reference.

#include <rockdem/rockdem.hpp>
#include <rockdem/specimen/constructive_packing.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace rockdem_test {

using rockdem::index_t;
using rockdem::vec2;

// --- the paper's numbers (Table 2, Case 1; steel platens) ---------------------------------------
inline constexpr double pi = std::numbers::pi;
inline constexpr double Ep = 146.0e9;       ///< particle Young's modulus, Pa
inline constexpr double nup = 0.2;          ///< particle Poisson's ratio
inline constexpr double sigma_c = 60.0e6;   ///< bond tensile strength, Pa
inline constexpr double tau_c = 245.0e6;    ///< bond shear strength, Pa
inline constexpr double rho = 2742.0;       ///< density, kg/m^3
inline constexpr double Ew = 200.0e9;       ///< platen Young's modulus, Pa
inline constexpr double nuw = 0.3;          ///< platen Poisson's ratio
inline constexpr double kappa = 5.0 / 6.0;  ///< shear correction factor, rectangle

/// @brief Relative difference |a - b| / |b| (b != 0).
inline double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

/// @brief splitmix64: the same stream with every standard library (std::uniform_real_distribution
/// is not specified bit for bit).
struct rng {
  std::uint64_t s;
  explicit rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// @brief Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// @brief Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

/// @brief Two disks on the x axis, a at the origin and b at (d, 0), optionally bonded.
inline rockdem::specimen_input pair_input(double ra, double rb, double d, bool bonded = true) {
  rockdem::specimen_input in;
  in.x = {0.0, d};
  in.y = {0.0, 0.0};
  in.r = {ra, rb};
  if (bonded) in.bonds = {{0, 1}};
  return in;
}

/// @brief A triangular lattice of nx x ny disks with lattice spacing `s` (rows s sqrt(3)/2 apart,
/// odd rows shifted by s/2), lower-left centre at `origin`. Radii are s/2 (1 - jitter u) with u
/// uniform in [0, 1), so neighbours touch or nearly touch; `exact_rows` keeps the radius s/2 in
/// the bottom and top rows (so that flat platens touch every disk of those rows). Every pair of
/// lattice neighbours (centre distance s) is bonded.
inline rockdem::specimen_input triangular_lattice(int nx, int ny, double s, double jitter,
                                                  std::uint64_t seed, bool exact_rows = false,
                                                  vec2 origin = vec2(0, 0)) {
  rockdem::specimen_input in;
  rng g(seed);
  const double h = s * std::sqrt(3.0) / 2.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      in.x.push_back(origin.x() + s * (i + 0.5 * (j % 2)));
      in.y.push_back(origin.y() + h * j);
      const bool edge_row = exact_rows && (j == 0 || j == ny - 1);
      in.r.push_back(edge_row ? 0.5 * s : 0.5 * s * (1.0 - jitter * g.uniform()));
    }
  // Neighbours by brute force over all pairs: every pair at distance s (to rounding).
  const std::size_t n = in.r.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double d = std::hypot(in.x[b] - in.x[a], in.y[b] - in.y[a]);
      if (d < 1.001 * s) in.bonds.emplace_back(static_cast<index_t>(a), static_cast<index_t>(b));
    }
  return in;
}

/// @brief A granular gas's disks: a side x side grid of spacing s, each centre jittered by up to
/// +-5e-5 m, radii uniform in [rmin, rmax), no bonds.
inline rockdem::specimen_input jittered_grid(int side, double s, double rmin, double rmax,
                                             std::uint64_t seed) {
  rockdem::specimen_input in;
  rng g(seed);
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      in.x.push_back(s * (i + 0.5) + g.uniform(-5e-5, 5e-5));
      in.y.push_back(s * (j + 0.5) + g.uniform(-5e-5, 5e-5));
      in.r.push_back(g.uniform(rmin, rmax));
    }
  return in;
}

/// @brief Four platens facing into the box [0, side]^2: bottom, top, left, right.
inline std::vector<rockdem::boundary::platen> box_walls(double side) {
  std::vector<rockdem::boundary::platen> walls(4);
  walls[0].point = vec2(0, 0), walls[0].normal = vec2(0, 1);
  walls[1].point = vec2(0, side), walls[1].normal = vec2(0, -1);
  walls[2].point = vec2(0, 0), walls[2].normal = vec2(1, 0);
  walls[3].point = vec2(side, 0), walls[3].normal = vec2(-1, 0);
  return walls;
}

/// @brief A bottom platen at rest and a top platen moving down at `speed`, touching the
/// specimen's lowest and highest disk.
inline std::vector<rockdem::boundary::platen> compression_platens(const rockdem::specimen_input& in,
                                                                  double speed) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i < in.r.size(); ++i) {
    lo = std::min(lo, in.y[i] - in.r[i]);
    hi = std::max(hi, in.y[i] + in.r[i]);
  }
  rockdem::boundary::platen bottom, top;
  bottom.point = vec2(0.0, lo);
  bottom.normal = vec2(0.0, 1.0);
  top.point = vec2(0.0, hi);
  top.normal = vec2(0.0, -1.0);
  top.velocity = vec2(0.0, -speed);
  return {bottom, top};
}

/// @brief A bonded 25 x 50 mm rectangle (radii 0.25-0.5 mm, packing seed 3: about 2,000 disks)
/// with its bonds weakened to 2 MPa in tension and 8 MPa in shear, between compression platens
/// whose top one moves down at 2 m/s: bonds break and contacts form within a few hundred steps.
/// `rows`: numbered by rows (specimen::sort_by_rows).
template <class Model>
rockdem::simulation<Model> breaking_rectangle(const rockdem::settings& cfg, bool rows = false) {
  auto pk = rockdem::specimen::pack(rockdem::specimen::rectangle{0.025, 0.05},
                                    rockdem::specimen::packing_params{0.25e-3, 0.5e-3, 3});
  if (rows) rockdem::specimen::sort_by_rows(pk);
  const rockdem::specimen_input in{pk.x, pk.y, pk.r, pk.bonds};
  rockdem::laws<Model> law;
  law.bond.tensile_strength = 2e6;
  law.bond.shear_strength = 8e6;
  return rockdem::make_simulation<Model>(in, compression_platens(in, 2.0), law, cfg);
}

/// @brief Give every particle a random velocity (components uniform in [-v, v)) and, when the
/// model rotates, a random angular velocity (uniform in [-w, w)).
template <class M>
void random_velocities(rockdem::simulation<M>& sim, double v, double w, std::uint64_t seed) {
  rng g(seed);
  auto& p = sim.st.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.v[i] = vec2(g.uniform(-v, v), g.uniform(-v, v));
    if constexpr (M::rotational) p.rot.omega[i] = g.uniform(-w, w);
  }
}

/// @brief Kinematic driver: one step of a prescribed motion. Sets the velocities to `v` (and the
/// angular velocities to `w`), moves the particles by dt v (and turns them by dt w), then
/// evaluates the loads at the new positions with those velocities, exactly as step() does with
/// x(n) and v(n - 1/2): each bond sees, through its rate-form springs, precisely the motion that
/// took it to x(n). The integrator is not called, so the motion is exactly the prescribed one.
/// The step counter is advanced first: a driven step is step n >= 1 of the engine, whose bond
/// pass adds the motion x(n-1) -> x(n) (step 0 has no earlier motion to add).
template <class M>
void drive_step(rockdem::simulation<M>& sim, const std::vector<vec2>& v,
                const std::vector<double>& w) {
  auto& p = sim.st.particles;
  const double dt = sim.dt;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.v[i] = v[i];
    p.x[i] += dt * v[i];
    if constexpr (M::rotational) {
      p.rot.omega[i] = w[i];
      p.rot.theta[i] += dt * w[i];
    }
  }
  sim.st.time += dt;
  ++sim.st.step;
  rockdem::compute_loads(sim);
}

/// @brief Drive a prescribed constant motion for `steps` steps.
template <class M>
void drive(rockdem::simulation<M>& sim, std::uint64_t steps, const std::vector<vec2>& v,
           const std::vector<double>& w) {
  for (std::uint64_t k = 0; k < steps; ++k) drive_step(sim, v, w);
}

/// @brief Total linear momentum sum m v, kg m/s per m.
template <class M>
vec2 linear_momentum(const rockdem::simulation<M>& sim) {
  const auto& p = sim.st.particles;
  vec2 P = vec2::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) P += p.mass(i) * p.v[i];
  return P;
}

/// @brief Angular momentum about the origin, sum m x cross v + I omega, and the sum of the
/// magnitudes of its terms (the scale a relative error refers to).
template <class M>
std::pair<double, double> angular_momentum(const rockdem::simulation<M>& sim) {
  const auto& p = sim.st.particles;
  double L = 0, scale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double orbital = p.mass(i) * rockdem::cross(p.x[i], p.v[i]);
    L += orbital;
    scale += std::abs(orbital);
    if constexpr (M::rotational) {
      const double spin = p.rot.omega[i] / p.rot.inv_inertia[i];
      L += spin;
      scale += std::abs(spin);
    }
  }
  return {L, scale};
}

/// @brief True when every position and velocity (and rotation) is finite.
template <class M>
bool state_is_finite(const rockdem::simulation<M>& sim) {
  const auto& p = sim.st.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.x[i].allFinite() || !p.v[i].allFinite()) return false;
    if constexpr (M::rotational)
      if (!std::isfinite(p.rot.theta[i]) || !std::isfinite(p.rot.omega[i])) return false;
  }
  return true;
}

/// @brief The message of the exception `f` throws ("" if none).
template <class F>
std::string error_message(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

/// @brief Mass per unit thickness of a disk, kg/m (rho pi r^2, docs/laws.md "Shape").
inline double disk_mass(double r) { return rho * pi * r * r; }
/// @brief Polar moment of inertia per unit thickness of a disk, kg m (m r^2 / 2).
inline double disk_inertia(double r) { return 0.5 * disk_mass(r) * r * r; }

/// @brief Eq 4-5 and 9-12 by hand for radii ra, rb: kn, ks, ktheta and D.
struct hand_beam {
  double E, L, D, A, I, G, phi, kn, ks, kt;
  hand_beam(double E_, double nu, double ra, double rb) : E(E_) {
    L = ra + rb;                            // eq 4
    D = 2.0 * (2.0 * ra * rb / (ra + rb));  // eq 5
    A = D * 1.0;                            // D x 1 rectangle
    I = 1.0 * D * D * D / 12.0;
    G = E / (2.0 * (1.0 + nu));                     // eq 12
    phi = 12.0 * E * I / (G * kappa * A * L * L);   // eq 10
    kn = E * A / L;                                 // eq 9
    ks = 12.0 * E * I / ((1.0 + phi) * L * L * L);  // eq 10
    kt = E * I / L;                                 // eq 11
  }
};

/// @brief The stiffnesses as the paper's bond stores them (bond/timoshenko_beam.hpp): kn and D
/// rounded to float, ks (eq 10 with D / L = kn / E) and ktheta = kn D^2 / 12 derived from those,
/// so that tests of the force assembly can stay exact; the formulas themselves are checked
/// against hand_beam in tests/bond/timoshenko_beam.cpp.
inline hand_beam as_stored(hand_beam h) {
  h.kn = static_cast<float>(h.kn);
  h.D = static_cast<float>(h.D);
  const double two_one_nu = h.E / h.G;  // 2 (1 + nu), eq 12
  h.ks = kappa * h.kn * h.kn * h.kn / (kappa * h.E * h.E + two_one_nu * h.kn * h.kn);
  h.kt = h.kn * h.D * h.D * (1.0 / 12.0);
  return h;
}

}  // namespace rockdem_test
