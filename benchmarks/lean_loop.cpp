// lean_loop: the paper's bond work as a single-purpose, hand-written loop, the speed to hold
// rockdem's step against (scripts/bench_vs_lean.sh divides core_step's PaperSpecimenBondStep and
// the full steps by it). No rockdem header: plain C++, one thread, scalar code, built with the
// same flags as the other benchmarks.
//
// What it computes: side x side disks of unit thickness (density 2742 kg/m^3, m = rho pi r^2,
// I = m r^2 / 2) on a triangular lattice of spacing 0.9 mm, radii uniform in [0.405, 0.45] mm
// (fixed seed), each bonded to its lattice neighbours (about 3 bonds a disk; 10,000 disks and
// 29,601 bonds at the default side of 100). Every bond is the paper's three-spring beam with
// Timoshenko stiffnesses (E = 146 GPa, nu = 0.2, kappa = 5/6; eq 4-5, 9-12): the normal force
// from the total stretch, fn = -kn (d - d0), the shear force and the moment in rate form (eq 2-3,
// lever arms d/2), and critical viscous dashpots on both (eq 6-8, explicit: from the current
// velocities). Leapfrog in translation and rotation. The specimen starts stress-free with a
// uniform vertical compression rate (v_y = -1e-3 m/s at the top, 0 at the bottom). No contacts,
// no walls, no breakage, no output in the loop.
//
// Build: the target benchmark.lean_loop (ROCKDEM_BUILD_BENCHMARKS), build/benchmarks/lean_loop.
// Run:   build/benchmarks/lean_loop [side=100] [steps=2000]
// It prints one line:
//   particles=N bonds=B steps=S wall_s=W ns_per_particle_step=X particle_steps_per_s=P
//   kinetic_J_per_m=K
// where X = 1e9 W / (N S); K, the kinetic energy at the end, keeps the work from being optimised
// away and shows that the run stayed stable (the program fails when it is not finite).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr double density = 2742;          // kg/m^3
constexpr double youngs_modulus = 146e9;  // Pa (Table 2, Case 1)
constexpr double poissons_ratio = 0.2;
constexpr double shear_correction = 5.0 / 6.0;
constexpr double spacing = 0.9e-3;  // m, centre distance on the lattice
// dt as a fraction of sqrt(m_min / kn_max): explicit critical dashpots cut the stable step to
// about 0.067 of it on a bonded lattice (docs/laws.md, "Damping").
constexpr double step_fraction = 0.04;

// Everything one step reads of a bond: the two disks, the constants, and the springs' history.
struct bond {
  int a, b;
  double kn, ks, kr;  // eq 9-11: N/m/m, N/m/m, N m/m/rad
  double cn, cs;      // eq 6-7 with zeta = 1: N s/m/m
  double d0;          // centre distance at bonding, m
  double fs = 0;      // shear spring force, N/m (eq 2 accumulated)
  double m = 0;       // rotational spring moment, N m/m (eq 3 accumulated)
};

struct disks {
  std::vector<double> x, y, theta, vx, vy, w;  // m, rad, m/s, rad/s
  std::vector<double> fx, fy, torque;          // N/m, N m/m
  std::vector<double> inv_mass, inv_inertia;   // m/kg, 1/(kg m)
  std::vector<double> mass, radius;
};

// The k-th argument, an integer in [lo, hi], or `fallback` where there is none.
int argument(int argc, char** argv, int k, int fallback, long lo, long hi) {
  if (argc <= k) return fallback;
  char* end = nullptr;
  const long v = std::strtol(argv[k], &end, 10);
  if (end == argv[k] || *end != '\0' || v < lo || v > hi) {
    std::fprintf(stderr, "lean_loop: argument %d = '%s' is not an integer in [%ld, %ld]\n", k,
                 argv[k], lo, hi);
    std::exit(2);
  }
  return static_cast<int>(v);
}

bond make_bond(const disks& p, int a, int b) {
  const double ra = p.radius[a], rb = p.radius[b];
  const double L = ra + rb;                        // eq 4
  const double D = 2 * (2 * ra * rb / (ra + rb));  // eq 5; A = D, I = D^3 / 12 per unit thickness
  const double I = D * D * D / 12;
  const double G = youngs_modulus / (2 * (1 + poissons_ratio));  // eq 12
  const double phi = 12 * youngs_modulus * I / (G * shear_correction * D * L * L);
  bond bd{};
  bd.a = a;
  bd.b = b;
  bd.kn = youngs_modulus * D / L;                                          // eq 9
  bd.ks = 12 * youngs_modulus * I / ((1 + phi) * L * L * L);               // eq 10
  bd.kr = youngs_modulus * I / L;                                          // eq 11
  const double mij = 2 * p.mass[a] * p.mass[b] / (p.mass[a] + p.mass[b]);  // eq 8
  bd.cn = 2 * std::sqrt(mij * bd.kn);                                      // eq 6
  bd.cs = bd.cn * std::sqrt(bd.ks / bd.kn);                                // eq 7
  bd.d0 = std::hypot(p.x[b] - p.x[a], p.y[b] - p.y[a]);
  return bd;
}

// One step: zero the loads, add every bond's forces (springs and dashpots at the current
// velocities), then the leapfrog update v += dt F / m, x += dt v.
void step(disks& p, std::vector<bond>& bonds, double dt) {
  const std::size_t n = p.x.size();
  for (std::size_t i = 0; i < n; ++i) p.fx[i] = p.fy[i] = p.torque[i] = 0;
  for (bond& bd : bonds) {
    const int a = bd.a, b = bd.b;
    const double ex = p.x[b] - p.x[a], ey = p.y[b] - p.y[a];
    const double d = std::sqrt(ex * ex + ey * ey);
    const double nx = ex / d, ny = ey / d;  // normal from a to b; tangent (-ny, nx)
    const double dvx = p.vx[b] - p.vx[a], dvy = p.vy[b] - p.vy[a];
    const double vn = dvx * nx + dvy * ny;
    const double vs = dvy * nx - dvx * ny - 0.5 * d * (p.w[a] + p.w[b]);
    bd.fs -= bd.ks * vs * dt;                             // eq 2
    bd.m -= bd.kr * (p.w[b] - p.w[a]) * dt;               // eq 3
    const double fn = -bd.kn * (d - bd.d0) - bd.cn * vn;  // eq 1 (compression > 0) and dashpot
    const double fs = bd.fs - bd.cs * vs;
    const double gx = fn * nx - fs * ny, gy = fn * ny + fs * nx;  // on b; -g on a
    p.fx[b] += gx;
    p.fy[b] += gy;
    p.fx[a] -= gx;
    p.fy[a] -= gy;
    const double arm = -0.5 * d * fs;  // the shear force at the midpoint turns both disks alike
    p.torque[a] += arm - bd.m;
    p.torque[b] += arm + bd.m;
  }
  for (std::size_t i = 0; i < n; ++i) {
    p.vx[i] += dt * p.fx[i] * p.inv_mass[i];
    p.vy[i] += dt * p.fy[i] * p.inv_mass[i];
    p.w[i] += dt * p.torque[i] * p.inv_inertia[i];
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    p.theta[i] += dt * p.w[i];
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::printf(
        "usage: lean_loop [side=100] [steps=2000]\n"
        "The paper's bond work (Timoshenko three-spring bonds, critical viscous dashpots, "
        "leapfrog) on side x side bonded disks, as a plain hand-written loop; prints "
        "ns_per_particle_step.\n");
    return 0;
  }
  const int side = argument(argc, argv, 1, 100, 2, 30000);
  const int steps = argument(argc, argv, 2, 2000, 1, 1000000000);
  const std::size_t n = static_cast<std::size_t>(side) * static_cast<std::size_t>(side);

  disks p;
  for (auto* v : {&p.x, &p.y, &p.theta, &p.vx, &p.vy, &p.w, &p.fx, &p.fy, &p.torque, &p.inv_mass,
                  &p.inv_inertia, &p.mass, &p.radius})
    v->assign(n, 0.0);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> radius(0.45 * spacing, 0.5 * spacing);
  const double height = (side - 1) * spacing * std::sqrt(3.0) / 2;
  for (int row = 0; row < side; ++row)
    for (int col = 0; col < side; ++col) {
      const std::size_t k = static_cast<std::size_t>(row) * side + col;
      p.radius[k] = radius(random);
      p.x[k] = (col + 0.5 * (row % 2)) * spacing;
      p.y[k] = row * spacing * std::sqrt(3.0) / 2;
      p.mass[k] = density * std::numbers::pi * p.radius[k] * p.radius[k];
      p.inv_mass[k] = 1 / p.mass[k];
      p.inv_inertia[k] = 1 / (0.5 * p.mass[k] * p.radius[k] * p.radius[k]);
      p.vy[k] = -1e-3 * p.y[k] / height;
    }
  // Each disk's bonds to its right neighbour and to the two neighbours in the row above.
  std::vector<bond> bonds;
  bonds.reserve(3 * n);
  for (int row = 0; row < side; ++row)
    for (int col = 0; col < side; ++col) {
      const int k = row * side + col;
      if (col + 1 < side) bonds.push_back(make_bond(p, k, k + 1));
      if (row + 1 == side) continue;
      const int left = col - 1 + row % 2;  // the upper row's disk up and to the left
      if (left >= 0) bonds.push_back(make_bond(p, k, k + side - col + left));
      if (left + 1 < side) bonds.push_back(make_bond(p, k, k + side - col + left + 1));
    }

  double m_min = p.mass[0], kn_max = 0;
  for (double m : p.mass) m_min = std::min(m_min, m);
  for (const bond& bd : bonds) kn_max = std::max(kn_max, bd.kn);
  const double dt = step_fraction * std::sqrt(m_min / kn_max);

  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) step(p, bonds, dt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  double kinetic = 0;
  for (std::size_t i = 0; i < n; ++i)
    kinetic += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) +
               0.25 * p.mass[i] * p.radius[i] * p.radius[i] * p.w[i] * p.w[i];
  const double particle_steps = static_cast<double>(n) * steps;
  std::printf(
      "particles=%zu bonds=%zu steps=%d wall_s=%.4f ns_per_particle_step=%.2f "
      "particle_steps_per_s=%.4e kinetic_J_per_m=%.6e\n",
      n, bonds.size(), steps, wall, wall * 1e9 / particle_steps, particle_steps / wall, kinetic);
  if (!std::isfinite(kinetic)) {
    std::fprintf(stderr, "lean_loop: the run went unstable (kinetic energy %g)\n", kinetic);
    return 1;
  }
  return 0;
}
