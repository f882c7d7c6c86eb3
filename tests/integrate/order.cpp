// Order of convergence: for every integrator in the type list, the order measured on a small
// undamped bonded lattice equals the order it declares (odeint's order_of_convergence test, for
// rockdem; STYLE.md: the integrator missing from such a list is the one whose bug nobody sees).
//
// Method. A 4 x 4 triangular lattice of bonded disks (model<timoshenko_beam, contact::none,
// damping::none>) starts stress-free with random velocities and spins and is integrated to a
// fixed time T = 1000 dt with dt, dt/2 and dt/4 (dt = 0.1 of the stable bound 2/omega_max). With
// e1 = |q(dt) - q(dt/2)| and e2 = |q(dt/2) - q(dt/4)| (Euclidean norm over the particles'
// positions and their rotations times the mean radius) the measured order is log2(e1 / e2);
// it must be within 0.3 of the declared one.
//
// Only positions are compared: the leapfrog's velocities live at the half steps.
//
// Starting the leapfrog. rockdem's leapfrog takes the stored velocities as v(-dt/2). The true
// v(-dt/2) is v(0) - (dt/2) a(0) + O(dt^2), and a(0) = 0 here (the lattice starts stress-free),
// so giving v(0) costs O(dt^2): second order is kept. The bonds need care too: in step n the
// engine adds to its rate-form springs (shear force and moment, eq 2-3) the motion that brought
// the particles from x(n-1) to x(n), computed from v(n-1/2). In step 0 that is the motion from
// x(-1) = x(0) - dt v(-1/2), which never happened after the bonds formed at x(0), so the springs
// would start loaded by ks dt vs: an O(dt) error that makes the run first order (orders of 1.1
// to 1.4 measured with it). The engine skips that increment at step 0; the last case checks it.
#include <rockdem/integrate/external/odeint.hpp>

#include "support/scenes.hpp"
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/symplectic_rkn_sb3a_mclachlan.hpp>
#include <boost/numeric/odeint/stepper/velocity_verlet.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <vector>

namespace {

namespace ode = boost::numeric::odeint;
using lattice_model =
    rockdem::model<rockdem::bond::timoshenko_beam, rockdem::contact::none, rockdem::damping::none>;
using sim_type = rockdem::simulation<lattice_model>;
using coor = std::vector<double>;

constexpr double spacing = 1e-3;  // m

/// @brief The test lattice with time step dt: 16 disks (radius jitter 10%), 33 bonds, random
/// velocities up to 0.1 m/s and spins up to 200 rad/s (displacements ~1e-4 of the spacing).
sim_type lattice(double dt) {
  rockdem::settings cfg;
  cfg.time_step = dt;
  auto sim = rockdem::make_simulation<lattice_model>(
      rockdem_test::triangular_lattice(4, 4, spacing, 0.1, 1), {}, {}, cfg);
  rockdem_test::random_velocities(sim, 0.1, 200.0, 7);
  return sim;
}

/// @brief rockdem's own leapfrog, through rockdem::run.
struct leapfrog_engine {
  static constexpr int order = rockdem::integrate::leapfrog::order;
  static void run(sim_type& sim, std::size_t steps) { rockdem::run(sim, steps); }
};

/// @brief An odeint stepper through the adapter (integrate_odeint), with its declared order.
template <class Stepper, int Order>
struct odeint_stepper {
  static constexpr int order = Order;
  static void run(sim_type& sim, std::size_t steps) {
    rockdem::integrate::integrate_odeint(sim, Stepper{}, sim.dt, steps);
  }
};

// Boost 1.74 declares velocity_verlet::order_value = 1. The scheme is second order for a(q),
// which is what the lattice has (measured here); with velocity-dependent forces odeint's
// implementation is first order (it evaluates a(q(t + dt), u(t))), see the damped case below.
using velocity_verlet = odeint_stepper<ode::velocity_verlet<coor>, 2>;
using runge_kutta4 = odeint_stepper<ode::runge_kutta4<coor>, ode::runge_kutta4<coor>::order_value>;
using mclachlan = odeint_stepper<ode::symplectic_rkn_sb3a_mclachlan<coor>,
                                 ode::symplectic_rkn_sb3a_mclachlan<coor>::order_value>;

static_assert(runge_kutta4::order == 4);
static_assert(mclachlan::order == 4);

/// @brief Positions and rotations (times the mean radius, as arc lengths) of the particles.
coor configuration(const sim_type& sim) {
  const auto& p = sim.st.particles;
  double rmean = 0;
  for (double r : p.r) rmean += r / static_cast<double>(p.size());
  coor q;
  for (std::size_t i = 0; i < p.size(); ++i) {
    q.push_back(p.x[i].x());
    q.push_back(p.x[i].y());
    q.push_back(rmean * p.rot.theta[i]);
  }
  return q;
}

double distance(const coor& a, const coor& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

struct convergence {
  double e1, e2, order;
};

/// @brief Integrate to T = steps0 * dt0 with dt0, dt0/2, dt0/4 and measure the order.
template <class Run>
convergence measure(Run&& integrate, double dt0, std::size_t steps0) {
  std::vector<coor> q;
  for (int k = 0; k < 3; ++k) {
    sim_type sim = lattice(dt0 / (1 << k));
    integrate(sim, steps0 << k);
    q.push_back(configuration(sim));
  }
  const double e1 = distance(q[0], q[1]), e2 = distance(q[1], q[2]);
  return {e1, e2, std::log2(e1 / e2)};
}

double stable_bound() { return rockdem::stable_time_step(lattice(1e-9)).bound; }

}  // namespace

TEST_CASE_TEMPLATE("measured order of convergence equals the declared order", I, leapfrog_engine,
                   velocity_verlet, runge_kutta4, mclachlan) {
  const double dt0 = 0.1 * stable_bound();
  const convergence c = measure([](sim_type& sim, std::size_t n) { I::run(sim, n); }, dt0, 1000);
  CAPTURE(I::order);
  CAPTURE(c.e1);
  CAPTURE(c.e2);
  MESSAGE("declared order ", I::order, ", measured ", c.order, " (e1 = ", c.e1, " m, e2 = ", c.e2,
          " m)");
  // Above rounding: positions are ~1e-3 m, their rounding ~1e-19 m a step.
  CHECK(c.e2 > 1e-15);
  CHECK(std::abs(c.order - I::order) < 0.3);
}

TEST_CASE("the adapter's velocity_verlet, and the engine's leapfrog started consistently, agree") {
  // Both are Stoermer-Verlet in positions; they differ only by the bond law's form (rate form
  // against total form: a second-order term in the amplitude, file comment of the adapter).
  const double dt = 0.1 * stable_bound();
  sim_type a = lattice(dt), b = lattice(dt);
  leapfrog_engine::run(a, 1000);
  velocity_verlet::run(b, 1000);
  const coor qa = configuration(a), qb = configuration(b), q0 = configuration(lattice(dt));
  CHECK(distance(qa, qb) < 1e-3 * distance(qa, q0));
}

TEST_CASE("with dashpots odeint's velocity_verlet is first order, runge_kutta4 stays fourth") {
  // Explicit viscous dashpots (critical_viscous<explicit_forward>, 10% of critical): a(q, u)
  // depends on the velocity, which odeint's velocity_verlet takes at the old time.
  using damped =
      rockdem::model<rockdem::bond::timoshenko_beam, rockdem::contact::none,
                     rockdem::damping::critical_viscous<rockdem::damping::explicit_forward>>;
  const auto make = [](double dt) {
    rockdem::settings cfg;
    cfg.time_step = dt;
    rockdem::laws<damped> law;
    law.damper.ratio = 0.1;
    auto sim = rockdem::make_simulation<damped>(
        rockdem_test::triangular_lattice(4, 4, spacing, 0.1, 1), {}, law, cfg);
    rockdem_test::random_velocities(sim, 0.1, 200.0, 7);
    return sim;
  };
  // Each stepper from a step where its error is far above round-off at the finest level (the
  // same end time, 100 stable bounds): RK4's errors at 0.1 of the bound were 9e-16
  // and 7e-17 m, the round-off floor of millimetre positions, and its measured order moved with
  // the last bits of the stiffnesses (3.6 to 4.1).
  const auto order_of = [&](auto stepper, double fraction) {
    const double dt0 = fraction * stable_bound();
    const auto steps = static_cast<std::size_t>(std::lround(100.0 / fraction));
    std::vector<coor> q;
    for (int k = 0; k < 3; ++k) {
      auto sim = make(dt0 / (1 << k));
      rockdem::integrate::integrate_odeint(sim, stepper, sim.dt, steps << k);
      coor c;
      for (const auto& x : sim.st.particles.x) c.insert(c.end(), {x.x(), x.y()});
      q.push_back(c);
    }
    MESSAGE("differences between levels ", distance(q[0], q[1]), " m, ", distance(q[1], q[2]),
            " m");
    return std::log2(distance(q[0], q[1]) / distance(q[1], q[2]));
  };
  const double vv = order_of(ode::velocity_verlet<coor>{}, 0.1);
  const double rk = order_of(ode::runge_kutta4<coor>{}, 0.4);
  MESSAGE("damped lattice: velocity_verlet order ", vv, ", runge_kutta4 order ", rk);
  CHECK(std::abs(vv - 1.0) < 0.3);
  CHECK(std::abs(rk - 4.0) < 0.3);
}

TEST_CASE("engine start: rockdem::run straight from make_simulation with initial velocities") {
  // Regression: the first bond pass once added the motion x(-1) -> x(0), which never happened,
  // to the rate-form springs; the measured order was then 1.43 here, tending to 1 as dt shrinks.
  const double dt0 = 0.1 * stable_bound();
  const convergence c =
      measure([](sim_type& sim, std::size_t n) { rockdem::run(sim, n); }, dt0, 1000);
  MESSAGE("leapfrog from make_simulation: measured order ", c.order);
  CHECK(std::abs(c.order - 2.0) < 0.3);
}
