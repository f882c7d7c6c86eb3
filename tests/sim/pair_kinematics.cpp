// The pair kinematics that every consumer shares (sim/pair_kinematics.hpp), on random pairs:
// each rate a law reads is the sum of the particles' parts along the pair's Jacobians (so the
// dashpots, the stable step's stiffness terms and the laws act along the same vectors), a rigid
// motion of the pair gives zero normal and shear rates (objectivity), a contact's lever arms add
// up to the centre distance, and the bond frame on SIMD lanes gives the scalar frame's bits lane
// by lane.
#include <rockdem/sim/pair_kinematics.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <random>

namespace {

using rockdem::contact_pair;
using rockdem::pair_jacobian;
using rockdem::vec2;
using rockdem::wall_pair;

// g . (v_a, w_a, v_b, w_b)
double project(const pair_jacobian& g, const vec2& va, double wa, const vec2& vb, double wb) {
  return g.ga.dot(va) + g.gra * wa + g.gb.dot(vb) + g.grb * wb;
}

struct random_pair {
  vec2 xa, xb, va, vb;
  double ra, rb, wa, wb;
};

random_pair draw(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), r(0.3e-3, 0.6e-3);
  random_pair p;
  p.ra = r(rng);
  p.rb = r(rng);
  p.xa = vec2(u(rng), u(rng)) * 1e-2;
  const double phi = 3.14159265358979 * u(rng);
  const double d = (p.ra + p.rb) * (0.9 + 0.1 * (u(rng) + 1.0) / 2.0);  // overlapping
  p.xb = p.xa + d * vec2(std::cos(phi), std::sin(phi));
  p.va = vec2(u(rng), u(rng));
  p.vb = vec2(u(rng), u(rng));
  p.wa = 1e3 * u(rng);
  p.wb = 1e3 * u(rng);
  return p;
}

}  // namespace

TEST_CASE("pair kinematics: every rate is its Jacobian's projection") {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 1000; ++k) {
    const random_pair p = draw(rng);
    const vec2 dx = p.xb - p.xa;
    const double d = dx.norm();
    const double tol =
        1e-12 * (p.va.norm() + p.vb.norm() + 1e-3 * (std::abs(p.wa) + std::abs(p.wb)));

    const contact_pair c = contact_pair::at(dx, d, p.ra, p.rb);
    CHECK(c.la + c.lb == doctest::Approx(d).epsilon(1e-14));
    CHECK(c.delta == doctest::Approx(p.ra + p.rb - d).epsilon(1e-14));
    const double vs = c.shear_rate(p.vb - p.va, p.wa, p.wb);
    CHECK(std::abs(vs - project(c.shear_jacobian(), p.va, p.wa, p.vb, p.wb)) <= tol);
    CHECK(std::abs(c.shear_part_a(p.va, p.wa) + c.shear_part_b(p.vb, p.wb) - vs) <= tol);
    CHECK(std::abs(c.normal_part_a(p.va) + c.normal_part_b(p.vb) -
                   project(c.normal_jacobian(), p.va, p.wa, p.vb, p.wb)) <= tol);

    const rockdem::bond_pair<double> b = rockdem::bond_pair_at(p.xa, p.xb, p.va, p.vb, p.wa, p.wb);
    const vec2 n(b.nx, b.ny);
    CHECK(b.d == doctest::Approx(d).epsilon(1e-14));
    CHECK(std::abs(b.vn - project(rockdem::bond_normal_jacobian(n), p.va, p.wa, p.vb, p.wb)) <=
          tol);
    CHECK(std::abs(b.vs - project(rockdem::bond_shear_jacobian(n, b.d), p.va, p.wa, p.vb, p.wb)) <=
          tol);
    CHECK(std::abs(b.sa + b.sb - b.vs) <= tol);
    CHECK(b.dw == project(rockdem::bond_rotation_jacobian(), p.va, p.wa, p.vb, p.wb));
  }
}

TEST_CASE("pair kinematics: a rigid motion gives no normal or shear rate (objectivity)") {
  std::mt19937_64 rng(11);
  for (int k = 0; k < 1000; ++k) {
    const random_pair p = draw(rng);
    // A rigid motion: translation V plus spin W about the origin, both disks turning with W.
    const vec2 V(0.3, -0.2);
    const double W = 250.0 * (k % 2 == 0 ? 1.0 : -1.0);
    const vec2 va = V + W * vec2(-p.xa.y(), p.xa.x());
    const vec2 vb = V + W * vec2(-p.xb.y(), p.xb.x());
    const vec2 dx = p.xb - p.xa;
    const double d = dx.norm();
    const double scale = std::abs(W) * d;
    const contact_pair c = contact_pair::at(dx, d, p.ra, p.rb);
    CHECK(std::abs(c.shear_rate(vb - va, W, W)) <= 1e-12 * scale);
    CHECK(std::abs((vb - va).dot(c.n)) <= 1e-12 * scale);
    const rockdem::bond_pair<double> b = rockdem::bond_pair_at(p.xa, p.xb, va, vb, W, W);
    CHECK(std::abs(b.vs) <= 1e-12 * scale);
    CHECK(std::abs(b.vn) <= 1e-12 * scale);
    CHECK(b.dw == 0.0);
  }
}

TEST_CASE("pair kinematics: a particle on a platen") {
  rockdem::boundary::platen wall;
  wall.point = vec2(0, 0);
  wall.normal = vec2(0, 1);
  wall.velocity = vec2(0.1, -0.05);
  const double r = 0.5e-3;
  const wall_pair g = wall_pair::at(wall, vec2(2e-3, 0.4e-3), r);
  CHECK(g.touching());
  CHECK(g.delta == doctest::Approx(0.1e-3).epsilon(1e-12));
  CHECK(g.l == doctest::Approx(0.4e-3).epsilon(1e-12));  // centre to the platen's surface
  // Rolling without slip: the centre moves at the platen's velocity plus w l along x and the
  // disk spins at -w, so that its contact point moves with the platen.
  const double w = 40.0;
  const vec2 v = wall.velocity + vec2(w * g.l, 0.0);
  CHECK(std::abs(g.shear_rate(v, wall.velocity, -w)) <= 1e-15);
  CHECK(g.shear_part(v, -w) == doctest::Approx(project(g.shear_jacobian(), v, -w, vec2(0, 0), 0)));
  CHECK_FALSE(wall_pair::at(wall, vec2(0, 0.6e-3), r).touching());
}

#if defined(__GNUC__)
TEST_CASE("pair kinematics: the bond frame on lanes gives the scalar frame's bits") {
  using V = double __attribute__((vector_size(2 * sizeof(double))));
  std::mt19937_64 rng(3);
  for (int k = 0; k < 500; ++k) {
    const random_pair p = draw(rng), q = draw(rng);
    const V dx = {p.xb.x() - p.xa.x(), q.xb.x() - q.xa.x()};
    const V dy = {p.xb.y() - p.xa.y(), q.xb.y() - q.xa.y()};
    const V d = {std::sqrt(dx[0] * dx[0] + dy[0] * dy[0]),
                 std::sqrt(dx[1] * dx[1] + dy[1] * dy[1])};
    rockdem::bond_pair<V> l;
    rockdem::bond_pair_at(dx, dy, d, V{p.va.x(), q.va.x()}, V{p.va.y(), q.va.y()},
                          V{p.vb.x(), q.vb.x()}, V{p.vb.y(), q.vb.y()}, V{p.wa, q.wa},
                          V{p.wb, q.wb}, l);
    const rockdem::bond_pair<double> s[2] = {
        rockdem::bond_pair_at(p.xa, p.xb, p.va, p.vb, p.wa, p.wb),
        rockdem::bond_pair_at(q.xa, q.xb, q.va, q.vb, q.wa, q.wb)};
    for (int i = 0; i < 2; ++i) {
      CHECK(l.nx[i] == s[i].nx);
      CHECK(l.ny[i] == s[i].ny);
      CHECK(l.vn[i] == s[i].vn);
      CHECK(l.vs[i] == s[i].vs);
      CHECK(l.sa[i] == s[i].sa);
      CHECK(l.sb[i] == s[i].sb);
    }
  }
}
#endif
