// Homogenised elastic constants of a regular bonded triangular lattice (bond/timoshenko_beam.hpp
// through the engine's own step, sim/step.hpp, with critical viscous damping and frictionless
// platens) against the uniform-strain (Cauchy-Born) solution, to 1 % in E and in nu, for three
// particle Poisson's ratios (three ratios ks / kn).
//
// Stiffness of one bond. For two equal disks of radius R the bond law's geometry (eq 4-5) is
// L = 2R, D = 2 (2 R R) / (2R) = 2R, A = D, I = D^3 / 12, so eq 9-12 give, per unit thickness,
//   kn = E_p A / L = E_p,
//   phi = 12 E_p I / (G kappa A L^2) = 2 (1 + nu_p) / kappa,
//   ks = 12 E_p I / ((1 + phi) L^3) = E_p / (1 + phi)        (kappa = 5/6, the law's default),
// whatever R. hand_stiffness below evaluates the general formulas; nothing of the library's is
// called for them.
//
// Uniform-strain solution. Under a uniform strain eps with every particle's rotation equal to the
// mean rotation (zero for a pure strain), the bond along the unit vector n (tangent t = perp(n))
// stretches by L n.eps.n and slides by L t.eps.n: eq 2 with w_a = w_b = 0, so the shear spring
// sees the full tangential relative displacement, and the rotational spring (eq 3) nothing. With
// three bond directions per particle (six bonds, each shared by two) and sqrt(3)/2 L^2 of area
// per particle, sum_n n n n n = 3/8 (I I + ...) gives the strain energy per unit area
//   W = lambda / 2 (tr eps)^2 + mu eps:eps,
//   lambda = sqrt(3)/4 (kn - ks),  mu = sqrt(3)/4 (kn + ks),
// and for uniaxial stress in 2D
//   E = 4 mu (lambda + mu) / (lambda + 2 mu) = 2 sqrt(3) kn (kn + ks) / (3 kn + ks),
//   nu = lambda / (lambda + 2 mu) = (kn - ks) / (3 kn + ks).
// With ks = 0 this is the central-force lattice, E = 2 kn / sqrt(3) and nu = 1/3 (first test
// case, which also checks the closed form against a direct sum over the bonds). Zero rotations
// are not an extra constraint: the net moment on a particle is proportional to the sum over the
// three directions a = 0, 60, 120 degrees of t.eps.n = sin(2a) (eps_yy - eps_xx) / 2
// + cos(2a) eps_xy, which vanishes, and the forces cancel by centro-symmetry, so the uniform
// strain with zero rotations is the equilibrium of the infinite lattice with free rotations:
// free and fixed rotations give the same E and nu. The engine's particles rotate freely; the
// test checks that the interior ones stay unrotated.
//
// The run. 24 x 72 disks of radius 0.5 mm (triangular_lattice without jitter: every neighbour
// pair bonded at its touching distance), unbreakable bonds, between two frictionless
// linear-spring platens that touch the bottom and top rows; unbonded pairs are sqrt(3) L apart,
// so the contact law acts on the platens only, and the sides are free. The top platen is lowered
// smoothly to an axial strain of 1e-4 (linear range: geometric effects are of that relative
// order) and then held while the critically damped run comes to rest: the test stops when the
// measured E and nu change by less than 1e-7 between checks 2,000 steps apart and both platens
// carry the same force to 1e-3.
//
// What is measured, in the middle third of the specimen in x and in y (away from the free sides
// and the platens): the strain as the least-squares affine fit of the particles' displacements,
// and the stress as the Love-Weber average of the bond forces as the engine holds them,
// sigma = -1/(N A_p) sum_p 1/2 sum_{bonds of p} F_b (x) l, with F_b = fn n + fs t the bond's force
// on its particle b (fn = -kn (d - d0) from the bond's stored kn, fs as stored), l = x_b - x_a,
// A_p = sqrt(3)/2 L^2 and N the particles of the region. E = sigma_yy / eps_yy and
// nu = -eps_xx / eps_yy; sigma_xx / sigma_yy and sigma_xy / sigma_yy show how uniaxial the
// interior is. As a cross-check that reads no bond state, the top platen's force over the
// effective width (nx - 1/2) L (2 nx - 1 bonds cross every horizontal section, each carrying
// sigma L / 2 under a uniform stress) over the interior strain gives E within 1 % as well.
//
// Why a specimen 2.6 times as tall as wide. The rows on the platens each hold half a row of
// horizontal bonds more than the homogenised continuum between the platens; when the specimen
// widens under compression those bonds are stretched, and the interior balances their pull by a
// lateral compression. That end load is self-equilibrated, so it fades within about one width of
// each platen (Saint-Venant). On a square 40 x 40 lattice it leaves sigma_xx / sigma_yy = 3.1e-3
// in the middle third and nu 1.4 % low (E +0.04 %); without the bottom row's horizontal bonds,
// which leaves exactly one row's worth of them to the continuum, the same lattice gives 1.8e-4
// and -0.07 %. On this 24 x 72 lattice, with every bond, it is 1.5e-4 and +0.08 %.
//
// Measured (24 x 72, middle third, at rest after 14,000-18,000 steps; the same to 1e-6 after
// 126,000), against the uniform-strain values:
//   nu_p =  0    (ks/kn = 0.2941): E 1.98664e11 Pa (-0.013 %), nu 0.214466 (+0.084 %),
//                                  platen E -0.22 %
//   nu_p =  0.25 (ks/kn = 0.25):   E 1.94495e11 Pa (-0.014 %), nu 0.230974 (+0.089 %),
//                                  platen E -0.26 %
//   nu_p = -0.41 (ks/kn = 0.4139): E 2.09441e11 Pa (-0.012 %), nu 0.171799 (+0.070 %),
//                                  platen E -0.13 %
// with mean |theta| / |eps_yy| = 4.4e-3 in the region. The expected values with kappa = 1 in
// eq 10 (no shear correction) are 1.7-1.8 % higher in E and 6-10 % lower in nu, and with the
// Euler-Bernoulli ks (phi = 0, ks = kn) 17-23 % higher in E: either fails the comparison.
#include "../support/scenes.hpp"
#include <Eigen/Dense>
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace {

using namespace rockdem_test;
using platen_model = rockdem::model<rockdem::bond::timoshenko_beam,
                                    rockdem::contact::linear_spring<rockdem::contact::frictionless>,
                                    rockdem::damping::critical_viscous<>>;

/// kn and ks of a bond between two disks of radius R, eq 4-5 and 9-12 by hand.
struct bond_springs {
  double kn, ks;
};
bond_springs hand_stiffness(double E, double nu, double R) {
  const double L = R + R;                    // eq 4
  const double D = 2.0 * (2.0 * R * R / L);  // eq 5
  const double A = D * 1.0, I = D * D * D / 12.0;
  const double G = E / (2.0 * (1.0 + nu));                       // eq 12
  const double phi = 12.0 * E * I / (G * kappa * A * L * L);     // eq 10
  return {E * A / L, 12.0 * E * I / ((1.0 + phi) * L * L * L)};  // eq 9, eq 10
}

/// The uniform-strain E and nu of the triangular lattice (plane, per unit thickness).
struct elastic_constants {
  double E, nu;
};
elastic_constants cauchy_born(const bond_springs& k) {
  return {2.0 * std::sqrt(3.0) * k.kn * (k.kn + k.ks) / (3.0 * k.kn + k.ks),
          (k.kn - k.ks) / (3.0 * k.kn + k.ks)};
}

struct interior {
  double E = 0, nu = 0;              // sigma_yy / eps_yy, -eps_xx / eps_yy
  double sxx = 0, syy = 0, sxy = 0;  // Love-Weber stress, Pa (tension positive)
  double exx = 0, eyy = 0, exy = 0;  // affine fit, tension positive
  double E_platen = 0;               // top platen force / ((nx - 1/2) L) / eps_yy
  double platen_balance = 0;         // top over bottom platen force
  double mean_abs_theta = 0;         // mean |rotation| of the region's particles, rad
  std::uint64_t steps = 0;
  bool converged = false;
};

/// Strain and stress of the particles flagged `inside` (see the file comment).
template <class S>
interior measure(const S& sim, const std::vector<vec2>& x0, const std::vector<char>& inside,
                 double spacing, double width_eff) {
  const auto& p = sim.st.particles;
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  Eigen::Vector3d bx = Eigen::Vector3d::Zero(), by = Eigen::Vector3d::Zero();
  double count = 0, theta = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!inside[i]) continue;
    const Eigen::Vector3d phi(1.0, x0[i].x(), x0[i].y());
    const vec2 u = p.x[i] - x0[i];
    N += phi * phi.transpose();
    bx += phi * u.x();
    by += phi * u.y();
    count += 1;
    theta += std::abs(p.rot.theta[i]);
  }
  const Eigen::Vector3d gx = N.ldlt().solve(bx), gy = N.ldlt().solve(by);
  interior m;
  m.exx = gx[1];
  m.eyy = gy[2];
  m.exy = 0.5 * (gx[2] + gy[1]);
  double sxx = 0, syy = 0, sxy = 0;
  for (const auto& bd : sim.st.bonds) {
    const int c = inside[bd.a] + inside[bd.b];  // half of the bond to each end in the region
    if (c == 0) continue;
    const vec2 l = p.x[bd.b] - p.x[bd.a];
    const double d = l.norm();
    const vec2 n = l / d, t = rockdem::perp(n);
    const double fn = -sim.law.bond.normal_stiffness(bd.s) * (d - bd.s.d0);
    const vec2 Fb = fn * n + bd.s.fs * t;
    sxx -= c * Fb.x() * l.x();
    syy -= c * Fb.y() * l.y();
    sxy -= c * 0.5 * (Fb.x() * l.y() + Fb.y() * l.x());
  }
  const double area2 = 2.0 * count * std::sqrt(3.0) / 2.0 * spacing * spacing;
  m.sxx = sxx / area2;
  m.syy = syy / area2;
  m.sxy = sxy / area2;
  m.E = m.syy / m.eyy;
  m.nu = -m.exx / m.eyy;
  // The particles push the top platen up: compression, negative in the tension-positive sign.
  m.E_platen = -sim.st.walls[1].force.y() / width_eff / m.eyy;
  m.platen_balance = sim.st.walls[1].force.y() / -sim.st.walls[0].force.y();
  m.mean_abs_theta = theta / count;
  return m;
}

/// Compress the nx x ny lattice of particle Poisson's ratio nu_p to `strain` between frictionless
/// platens, run it to rest and measure its middle third.
interior compress_to_rest(double nu_p, int nx, int ny, double strain) {
  const double s = 1e-3, R = s / 2, h = s * std::sqrt(3.0) / 2;
  const auto in = triangular_lattice(nx, ny, s, 0.0, 1);  // no jitter: every radius s / 2
  rockdem::laws<platen_model> law;
  law.bond.youngs_modulus = Ep;
  law.bond.poissons_ratio = nu_p;
  law.bond.tensile_strength = 1e300;  // elastic: nothing breaks
  law.bond.shear_strength = 1e300;
  law.contact.normal_stiffness = Ep;  // platen contacts as stiff as a bond
  rockdem::boundary::platen bottom, top;
  bottom.point = vec2(0, -R);
  bottom.normal = vec2(0, 1);
  top.point = vec2(0, (ny - 1) * h + R);
  top.normal = vec2(0, -1);
  auto sim = rockdem::make_simulation<platen_model>(in, {bottom, top}, law);

  const std::vector<vec2> x0 = sim.st.particles.x;
  const double W = (nx - 0.5) * s, H = (ny - 1) * h;  // centre-to-centre extents
  std::vector<char> inside(x0.size(), 0);
  for (std::size_t i = 0; i < x0.size(); ++i)
    inside[i] = std::abs(x0[i].x() - W / 2) <= W / 6 && std::abs(x0[i].y() - H / 2) <= H / 6;

  // Lower the top platen by strain * (H + 2R) with the velocity sin^2 (pi k / K): a smooth start
  // and stop, so little of the specimen's slow modes is excited.
  const std::uint64_t K = 6000;
  const double v_peak = 2.0 * strain * (H + 2 * R) / (static_cast<double>(K) * sim.dt);
  for (std::uint64_t k = 0; k < K; ++k) {
    const double a = std::sin(std::numbers::pi * static_cast<double>(k) / static_cast<double>(K));
    sim.st.walls[1].velocity = vec2(0, -v_peak * a * a);
    rockdem::step(sim);
  }
  sim.st.walls[1].velocity = vec2(0, 0);

  interior last = measure(sim, x0, inside, s, (nx - 0.5) * s);
  for (int block = 0; block < 60; ++block) {
    rockdem::run(sim, 2000);
    interior now = measure(sim, x0, inside, s, (nx - 0.5) * s);
    now.steps = sim.st.step;
    now.converged = rel(now.E, last.E) < 1e-7 && std::abs(now.nu - last.nu) < 1e-7 &&
                    std::abs(now.platen_balance - 1) < 1e-3;
    last = now;
    if (now.converged) break;
  }
  return last;
}

void check_against_cauchy_born(double nu_p) {
  const bond_springs k = hand_stiffness(Ep, nu_p, 0.5e-3);
  const elastic_constants expected = cauchy_born(k);
  const interior m = compress_to_rest(nu_p, 24, 72, 1e-4);
  MESSAGE("nu_p = " << nu_p << ": ks/kn = " << k.ks / k.kn << "; E " << m.E << " Pa against "
                    << expected.E << " (" << 100 * (m.E / expected.E - 1) << " %), nu " << m.nu
                    << " against " << expected.nu << " (" << 100 * (m.nu / expected.nu - 1)
                    << " %); platen E " << m.E_platen << " (" << 100 * (m.E_platen / expected.E - 1)
                    << " %); sxx/syy " << m.sxx / m.syy << ", sxy/syy " << m.sxy / m.syy
                    << ", mean |theta| / |eps_yy| " << m.mean_abs_theta / std::abs(m.eyy)
                    << "; at rest after " << m.steps << " steps");
  REQUIRE(m.converged);
  CHECK(m.eyy == doctest::Approx(-1e-4).epsilon(0.05));  // compressed as prescribed
  CHECK(rel(m.E, expected.E) < 0.01);
  CHECK(rel(m.nu, expected.nu) < 0.01);
  CHECK(rel(m.E_platen, expected.E) < 0.01);
  // The interior is in uniaxial stress and its particles follow the mean rotation (zero).
  CHECK(std::abs(m.sxx / m.syy) < 1e-3);
  CHECK(std::abs(m.sxy / m.syy) < 1e-3);
  CHECK(m.mean_abs_theta < 0.01 * std::abs(m.eyy));
}

}  // namespace

TEST_CASE("uniform-strain constants: the closed form, a direct sum over the bonds, ks = 0") {
  // Central springs only: E = 2 kn / sqrt(3), nu = 1/3.
  const elastic_constants central = cauchy_born({Ep, 0.0});
  CHECK(central.E == doctest::Approx(2 * Ep / std::sqrt(3.0)).epsilon(1e-14));
  CHECK(central.nu == doctest::Approx(1.0 / 3.0).epsilon(1e-14));
  // Equal disks: kn = E_p and ks = E_p / (1 + 2 (1 + nu_p) / kappa), whatever the radius.
  for (double R : {0.5e-3, 2e-3}) {
    const bond_springs k = hand_stiffness(Ep, 0.25, R);
    CHECK(k.kn == doctest::Approx(Ep).epsilon(1e-14));
    CHECK(k.ks == doctest::Approx(Ep / (1 + 2 * 1.25 / kappa)).epsilon(1e-14));
  }
  // The stress of a uniform strain summed over a particle's six bonds (each half its own),
  // sigma = 1/A_p sum 1/2 (kn L (n.eps.n) n + ks L (t.eps.n) t) (x) L n, against
  // lambda tr(eps) I + 2 mu eps for a general strain, and under uniaxial stress
  // (eps_xx = -nu eps_yy) sigma_xx = 0 and sigma_yy = E eps_yy.
  const bond_springs k = hand_stiffness(Ep, 0.0, 0.5e-3);
  const elastic_constants c = cauchy_born(k);
  const double L = 1e-3, Ap = std::sqrt(3.0) / 2 * L * L;
  const double lambda = std::sqrt(3.0) / 4 * (k.kn - k.ks), mu = std::sqrt(3.0) / 4 * (k.kn + k.ks);
  auto bond_sum = [&](const Eigen::Matrix2d& eps) {
    Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
    for (int j = 0; j < 6; ++j) {
      const double a = j * std::numbers::pi / 3;
      const Eigen::Vector2d n(std::cos(a), std::sin(a)), t(-n.y(), n.x());
      const Eigen::Vector2d f = k.kn * L * n.dot(eps * n) * n + k.ks * L * t.dot(eps * n) * t;
      sigma += 0.5 * f * (L * n).transpose() / Ap;
    }
    return sigma;
  };
  Eigen::Matrix2d general;
  general << 0.7e-4, -0.4e-4, -0.4e-4, 1.3e-4;
  const Eigen::Matrix2d law =
      lambda * general.trace() * Eigen::Matrix2d::Identity() + 2 * mu * general;
  CHECK((bond_sum(general) - law).norm() < 1e-12 * law.norm());
  Eigen::Matrix2d uniaxial;
  uniaxial << -c.nu * 1e-4, 0, 0, 1e-4;
  const Eigen::Matrix2d sigma = bond_sum(uniaxial);
  CHECK(std::abs(sigma(0, 0)) < 1e-12 * std::abs(sigma(1, 1)));
  CHECK(sigma(1, 1) == doctest::Approx(c.E * 1e-4).epsilon(1e-12));
}

TEST_CASE("bonded lattice under uniaxial stress: E and nu of the uniform-strain solution") {
  SUBCASE("nu_p = 0") { check_against_cauchy_born(0.0); }
  SUBCASE("nu_p = 0.25") { check_against_cauchy_born(0.25); }
  SUBCASE("nu_p = -0.41 (the calibrated value, README)") { check_against_cauchy_born(-0.41); }
}
