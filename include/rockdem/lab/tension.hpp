#pragma once
/// @file
/// @brief The uniaxial tension test of section 3.3: the packed rectangle pulled apart by rigid
/// grips at its two ends, the tensile stress read off the top grip; its peak is the uniaxial
/// tensile strength (Case 1 of the paper: 16.05 MPa, Table 3, against 15.51 MPa in the
/// Brazilian test).
///
/// Grips. The paper does not say how its specimen was held. Here the grips are the particles
/// whose centre lies within `grip_depth` (default 3 r_max, about two particle layers) of the top
/// and of the bottom edge. They are made rigidly driven by setting their inverse mass and inverse
/// inertia to zero after make_simulation: the leapfrog update (1 + dt M^-1 B) u' = u + dt M^-1 F
/// then leaves u' = u, so a grip particle keeps the velocity it is given (top grip: v upwards,
/// bottom grip: at rest) and never rotates. The grips are glued to the specimen by the packing's
/// bonds, so the test is a tension test with fixed (laterally clamped) ends, as with a specimen
/// cemented into steel caps.
///
/// What zero inverse masses mean for the engine:
/// - the stable step found at build stays stable: fixing degrees of freedom takes a principal
///   submatrix of M^-1/2 K M^-1/2, whose largest eigenvalue is no larger (Cauchy interlacing);
/// - a dashpot between a grip particle and a free one has pair mass 2 m_free (eq 8 with an
///   infinite mass, damping::pair_mass); the bond dashpots, which make_simulation computed with
///   the finite masses, are recomputed here for the bonds that join a grip to a free particle.
///   Bonds inside a grip keep their coefficients: both ends move together, so they carry no
///   force at all;
/// - two rigid particles must never come into unbonded contact, nor a rigid particle touch a
///   platen: damping::pair_mass(inf, inf) is infinite and so is the wall dashpot's 2 m, and the
///   dashpot force c * 0 would be NaN. Grip particles keep their relative positions, so neither
///   happens in this test (it has no platens).
///
/// Stress. The tensile stress is the net force that the specimen exerts on the top grip, per
/// unit width, positive in tension: minus the sum over the top-grip particles of the y-loads of
/// the last step (compute_loads: bond, contact and wall springs, and every dashpot at the
/// current velocities; with semi-implicit dashpots the damping block only changes how a free
/// particle's velocity answers that load, integrate/leapfrog.hpp, and a grip particle's velocity
/// is prescribed).
/// Forces between two grip particles cancel in the sum, so what remains is the pull of the free
/// particles. The same sum over the bottom grip gives the reaction there (equal in a quasi-static
/// test).
///
/// Strain. `strain` is the top grip's displacement over the free length H - 2 grip_depth;
/// `gauge_strain` the Fig 5 axial gauge pair (90% of the free length apart, on the free part),
/// both positive in extension; `radial_strain` the radial gauge pair, eq 26 (positive when the
/// specimen narrows).

#include "rockdem/core/error.hpp"
#include "rockdem/damping/critical_viscous.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/measure/gauges.hpp"
#include "rockdem/sim/build.hpp"
#include "rockdem/specimen/constructive_packing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace rockdem::lab {

/// @brief One recorded point of a tension test; strains and stresses positive in extension and
/// tension.
struct tension_point {
  std::uint64_t step = 0;
  double time = 0;               ///< s
  double strain = 0;             ///< grip displacement / free length
  double gauge_strain = 0;       ///< axial gauges (minus eq 25)
  double radial_strain = 0;      ///< eq 26, positive when the specimen narrows
  double stress = 0;             ///< Pa: pull on the top grip / width
  double bottom_stress = 0;      ///< Pa: pull on the bottom grip / width
  double grip_velocity = 0;      ///< m/s, top grip, positive upwards (extending)
  double grip_displacement = 0;  ///< m, top grip, positive upwards
  std::uint64_t tensile_cracks = 0;
  std::uint64_t shear_cracks = 0;
  double ae_energy = 0;  ///< cumulative eq 15 energy, J/m
};

/// @brief Index of the peak tensile stress.
inline std::size_t peak_index(const std::vector<tension_point>& c) {
  if (c.empty()) throw parameter_error("tension curve: no points");
  return static_cast<std::size_t>(
      std::max_element(c.begin(), c.end(),
                       [](const auto& a, const auto& b) { return a.stress < b.stress; }) -
      c.begin());
}

/// @brief The rig of a tension test: the two grips, the gauges and the recorded curve. It has
/// the interface a loading controller needs (set_platen_velocity, advance, intervals), so
/// control::axial_strain drives it: its "platen velocity" is the top grip's speed, positive when
/// pulling.
template <class M>
struct tension_rig {
  std::vector<index_t> top_grip, bottom_grip;  ///< particle indices, ascending
  double width = 0, height = 0;                ///< specimen size, m
  double grip_depth = 0;                       ///< m
  double free_length = 0;                      ///< H - 2 grip_depth, m
  index_t reference = 0;                       ///< a top-grip particle whose motion is the grip's
  double reference_y0 = 0;                     ///< its initial y, m
  measure::region_gauges gauges;
  std::uint64_t record_every = 100;
  std::vector<tension_point> curve;
  std::uint64_t intervals = 0;  ///< control intervals run (the controller counts them)

  /// @brief Speed of the top grip, m/s, positive upwards.
  double platen_velocity(const simulation<M>& s) const { return s.st.particles.v[reference].y(); }
  /// @brief Move the top grip at `v` upwards (the bottom grip stays at rest).
  void set_platen_velocity(simulation<M>& s, double v) const {
    for (const index_t i : top_grip) s.st.particles.v[i] = vec2(0.0, v);
  }
  double platen_displacement(const simulation<M>& s) const {
    return s.st.particles.x[reference].y() - reference_y0;
  }

  /// @brief The y-force the specimen exerts on a grip in the last step, N/m: the sum of its
  /// particles' loads (springs and dashpots, the file comment). Zero before the first step.
  double grip_force(const simulation<M>& s, const std::vector<index_t>& grip) const {
    const auto& l = s.work.load;
    if (l.f.size() != s.st.particles.size()) return 0.0;
    double fy = 0;
    for (const index_t i : grip) fy += l.f[i].y();
    return fy;
  }
  /// @brief Tensile stress, Pa: the specimen pulls the top grip down.
  double stress(const simulation<M>& s) const {
    return 0.0 - grip_force(s, top_grip) / width;  // 0 - x: +0 rather than -0 before any load
  }
  /// @brief The same at the bottom grip, which the specimen pulls up.
  double bottom_stress(const simulation<M>& s) const { return grip_force(s, bottom_grip) / width; }

  tension_point point(const simulation<M>& s) const {
    tension_point q;
    q.step = s.st.step;
    q.time = s.st.time;
    q.grip_displacement = platen_displacement(s);
    q.grip_velocity = platen_velocity(s);
    q.strain = q.grip_displacement / free_length;
    q.gauge_strain = -gauges.axial_strain(s.st.particles.x);
    q.radial_strain = gauges.radial_strain(s.st.particles.x);
    q.stress = stress(s);
    q.bottom_stress = bottom_stress(s);
    if constexpr (M::log_type::enabled) {
      q.tensile_cracks = s.st.log.tensile;
      q.shear_cracks = s.st.log.shear;
      q.ae_energy = s.st.log.energy;
    }
    return q;
  }
  void record(const simulation<M>& s) { curve.push_back(point(s)); }

  /// @brief Run `n` steps, recording every `record_every`-th.
  void advance(simulation<M>& s, std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) {
      step(s);
      if (s.st.step % record_every == 0) record(s);
    }
  }
};

/// @brief The simulation and rig of a tension test, ready to load.
template <class M>
struct tension_test {
  simulation<M> sim;
  tension_rig<M> rig;
};

/// @brief Make particle i rigidly driven: zero inverse mass and inertia, at rest.
template <class M>
void make_rigid(simulation<M>& sim, index_t i) {
  auto& p = sim.st.particles;
  p.inv_mass[i] = 0.0;
  p.v[i] = vec2::Zero();
  if constexpr (M::rotational) {
    p.rot.inv_inertia[i] = 0.0;
    p.rot.omega[i] = 0.0;
  }
}

/// @brief Build a tension test of the packed rectangle [0, width] x [0, height]
/// (specimen::pack(rectangle{...})): every touching pair bonded, no platens, the grips as in
/// the file comment. `grip_depth` <= 0 takes 3 r_max of the packing. Load it with
/// control::axial_strain (the top grip moves up at constant speed) through run_tension.
/// @throws parameter_error if a grip is empty or the grips leave no free length.
template <class M>
tension_test<M> make_tension_test(const specimen::packing& pk, double width, double height,
                                  const laws<M>& law, const settings& cfg, double grip_depth = 0,
                                  std::uint64_t record_every = 100) {
  static_assert(M::has_bonds, "a tension test needs a bond law to hold the specimen together");
  require_positive("width", width);
  require_positive("height", height);
  if (record_every == 0) throw parameter_error("record_every = 0 steps; allowed range [1, inf)");
  if (grip_depth <= 0) {
    double r_max = 0;
    for (double r : pk.r) r_max = std::max(r_max, r);
    grip_depth = 3.0 * r_max;
  }
  if (!(2.0 * grip_depth < height))
    rockdem::detail::throw_range("grip_depth", grip_depth,
                                 "(0, height / 2) m: the grips must leave a free length");

  specimen_input in{pk.x, pk.y, pk.r, pk.bonds};
  tension_test<M> t{make_simulation<M>(in, {}, law, cfg), {}};
  auto& sim = t.sim;
  auto& r = t.rig;
  const auto& x = sim.st.particles.x;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i].y() > height - grip_depth) r.top_grip.push_back(static_cast<index_t>(i));
    if (x[i].y() < grip_depth) r.bottom_grip.push_back(static_cast<index_t>(i));
  }
  if (r.top_grip.empty() || r.bottom_grip.empty())
    throw parameter_error("tension test: grip_depth " + rockdem::detail::format_value(grip_depth) +
                          " m leaves a grip without particles");

  std::vector<char> rigid(x.size(), 0);
  for (const auto* grip : {&r.top_grip, &r.bottom_grip})
    for (const index_t i : *grip) {
      rigid[i] = 1;
      make_rigid(sim, i);
    }
  if constexpr (M::damper::viscous) {
    // Eq 8 with one infinite mass: m_ij = 2 m of the free particle.
    const auto& p = sim.st.particles;
    for (auto& bd : sim.st.bonds) {
      if (rigid[bd.a] == rigid[bd.b]) continue;
      const double mij = damping::pair_mass(p.mass(bd.a), p.mass(bd.b));
      bd.c.cn =
          static_cast<float>(law.damper.coefficient(mij, law.bond.normal_stiffness(bd.s)));  // eq 6
      bd.c.cs =
          static_cast<float>(law.damper.coefficient(mij, law.bond.shear_stiffness(bd.s)));  // eq 7
    }
  }

  r.width = width;
  r.height = height;
  r.grip_depth = grip_depth;
  r.free_length = height - 2.0 * grip_depth;
  r.record_every = record_every;
  r.reference = r.top_grip.front();
  r.reference_y0 = x[r.reference].y();
  r.gauges = measure::place_gauges(x, 0.0, grip_depth, width, r.free_length);
  r.record(sim);
  return t;
}

/// @brief When to stop a tension test: once the stress has fallen below a fifth of its peak
/// with 0.5% of the bonds broken (the specimen has parted: the failure is abrupt, and 1-3% of
/// the bonds have broken when the stress gets there), or at 0.5% strain (about 15 times the
/// strain at the peak) whatever happens.
inline stop_options tension_stop() {
  stop_options s;
  s.post_peak_fraction = 0.2;
  s.min_peak_stress = 1e5;
  s.min_crack_fraction = 0.005;
  s.max_axial_strain = 0.005;
  return s;
}

/// @brief Drive a tension test with `controller` (control::axial_strain: the top grip moves up
/// at constant speed) until a stop criterion of `stop` (strain = grip strain);
/// `progress(sim, rig)` is called after every control interval.
template <class M, class Controller, class Progress>
stop_reason run_tension(tension_test<M>& t, Controller& controller, const stop_options& stop,
                        Progress&& progress) {
  stop.validate();
  auto& sim = t.sim;
  auto& r = t.rig;
  controller.start(sim, r);
  double peak = 0;
  const double bonds0 = static_cast<double>(sim.st.bonds.size() + sim.st.broken);
  for (;;) {
    const std::size_t seen = r.curve.size();
    controller.advance(sim, r);
    progress(static_cast<const simulation<M>&>(sim), static_cast<const tension_rig<M>&>(r));
    for (std::size_t k = seen; k < r.curve.size(); ++k) peak = std::max(peak, r.curve[k].stress);
    const auto& last = r.curve.back();
    const double broken = static_cast<double>(sim.st.broken);
    if (peak > stop.min_peak_stress && last.stress < stop.post_peak_fraction * peak &&
        broken >= stop.min_crack_fraction * bonds0)
      return stop_reason::post_peak;
    if (last.strain > stop.max_axial_strain) return stop_reason::max_strain;
    if (sim.st.step >= stop.max_steps) return stop_reason::max_steps;
  }
}

/// @brief The uniaxial tensile strength, Pa: the peak of the recorded stress.
inline double tensile_strength(const std::vector<tension_point>& c) {
  return c[peak_index(c)].stress;
}

}  // namespace rockdem::lab
