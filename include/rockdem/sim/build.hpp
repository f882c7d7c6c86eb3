#pragma once
/// @file
/// @brief Building a simulation: validation of every parameter, bonds from the given pairs, the
/// first neighbour lists and the time step.

#include "rockdem/sim/step.hpp"
#include "rockdem/sim/time_step.hpp"

#include <set>
#include <string>

namespace rockdem {

namespace detail {

inline void validate_geometry(const specimen_input& in) {
  const std::size_t n = in.r.size();
  if (in.x.size() != n || in.y.size() != n)
    throw parameter_error("specimen: x, y and r must have the same length (" +
                          std::to_string(in.x.size()) + ", " + std::to_string(in.y.size()) + ", " +
                          std::to_string(n) + ")");
  if (n == 0) throw parameter_error("specimen: no particles");
  for (std::size_t i = 0; i < n; ++i) {
    require_positive("radius of particle " + std::to_string(i), in.r[i]);
    if (!std::isfinite(in.x[i]) || !std::isfinite(in.y[i]))
      throw parameter_error("position of particle " + std::to_string(i) + " is not finite");
  }
  std::set<std::pair<index_t, index_t>> seen;
  for (const auto& [a, b] : in.bonds) {
    if (a >= n || b >= n || a == b)
      throw parameter_error("bond (" + std::to_string(a) + ", " + std::to_string(b) +
                            ") must join two different particles in [0, " + std::to_string(n) +
                            ")");
    if (!seen.insert(std::minmax(a, b)).second)
      throw parameter_error("bond (" + std::to_string(a) + ", " + std::to_string(b) +
                            ") is given twice");
  }
}

inline void validate_walls(const std::vector<boundary::platen>& walls, const specimen_input& in) {
  for (std::size_t k = 0; k < walls.size(); ++k) walls[k].validate("platen " + std::to_string(k));
  for (std::size_t k = 0; k < walls.size(); ++k)
    for (std::size_t q = k + 1; q < walls.size(); ++q) {
      const auto& a = walls[k];
      const auto& b = walls[q];
      if (a.normal.dot(b.normal) < -0.999 && !(a.distance(b.point) > 0))
        throw parameter_error("platens " + std::to_string(k) + " and " + std::to_string(q) +
                              " are inverted or overlap: gap " +
                              detail::format_value(a.distance(b.point)) +
                              " m is outside the allowed range (0, inf)");
    }
  for (std::size_t k = 0; k < walls.size(); ++k)
    for (std::size_t i = 0; i < in.r.size(); ++i) {
      if (!(in.r[i] * walls[k].curvature < 1.0))
        throw parameter_error("platen " + std::to_string(k) + ".curvature " +
                              format_value(walls[k].curvature) + " 1/m is outside the allowed " +
                              "range [0, " + format_value(1.0 / in.r[i]) + ") for particle " +
                              std::to_string(i) + " (its radius must be below the platen's)");
      if (!(walls[k].distance(vec2(in.x[i], in.y[i])) > 0))
        throw parameter_error("particle " + std::to_string(i) + " lies behind platen " +
                              std::to_string(k) + " (signed distance " +
                              format_value(walls[k].distance(vec2(in.x[i], in.y[i]))) +
                              " m; allowed range (0, inf))");
    }
}

}  // namespace detail

/// @brief Use `dt` from now on, refusing one above the stable bound unless the settings say not
/// to check (the instability tests do that on purpose).
template <class M>
void set_time_step(simulation<M>& sim, double dt) {
  require_positive("time_step", dt);
  if (sim.config.check_time_step) {
    const time_step_report rep = stable_time_step(sim);
    if (dt > rep.bound)
      detail::throw_range("time_step", dt,
                          "(0, " + detail::format_value(rep.bound) +
                              "] s: the stable bound from stiffness, mass and damping");
  }
  sim.dt = dt;
}

/// @brief Build a simulation of model M: disks from `in`, a bond for every pair in `in.bonds`
/// (stress-free at its current length), the platens, the laws and settings. Every parameter is
/// validated; a bad one raises parameter_error naming it, its value and the allowed range.
template <class M>
simulation<M> make_simulation(const specimen_input& in,
                              // a sink, moved into st.walls (clang-tidy 14 misses the move)
                              // NOLINTNEXTLINE(performance-unnecessary-value-param)
                              std::vector<boundary::platen> walls, const laws<M>& law = {},
                              const settings& config = {}) {
  law.bond.validate();
  law.contact.validate();
  law.damper.validate();
  config.validate();
  detail::validate_geometry(in);
  detail::validate_walls(walls, in);
  if constexpr (!M::has_bonds)
    if (!in.bonds.empty())
      throw parameter_error("specimen: bonds given but the model has no bond law (bond::none)");

  simulation<M> sim;
  sim.law = law;
  sim.config = config;
  auto& st = sim.st;
  auto& p = st.particles;
  const std::size_t n = in.r.size();
  p.x.resize(n);
  p.v.assign(n, vec2::Zero());
  p.r = in.r;
  p.inv_mass.resize(n);
  if constexpr (M::rotational) {
    p.rot.theta.assign(n, 0.0);
    p.rot.omega.assign(n, 0.0);
    p.rot.inv_inertia.resize(n);
  }
  double rsum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = vec2(in.x[i], in.y[i]);
    const double m = M::shape::mass(config.density, in.r[i]);
    p.inv_mass[i] = 1.0 / m;
    if constexpr (M::rotational) p.rot.inv_inertia[i] = 1.0 / M::shape::inertia(m, in.r[i]);
    rsum += in.r[i];
  }
  if constexpr (M::has_bonds) {
    st.bonds.reserve(in.bonds.size());
    for (auto [a, b] : in.bonds) {
      if (a > b) std::swap(a, b);
      const double d0 = (p.x[b] - p.x[a]).norm();
      if (!(d0 > 0))
        throw parameter_error("bond (" + std::to_string(a) + ", " + std::to_string(b) +
                              ") joins two particles at the same position");
      bond_record<M> bd{a, b, law.bond.make_state(p.r[a], p.r[b], d0), {}};
      if constexpr (M::damper::viscous) {
        const double mij = damping::pair_mass(p.mass(a), p.mass(b));  // eq 8
        bd.c.cn = static_cast<float>(
            law.damper.coefficient(mij, law.bond.normal_stiffness(bd.s)));  // eq 6
        bd.c.cs = static_cast<float>(
            law.damper.coefficient(mij, law.bond.shear_stiffness(bd.s)));  // eq 7
      }
      st.bonds.push_back(bd);
    }
  }
  st.walls = std::move(walls);
  sim.skin = config.skin > 0 ? config.skin : 0.2 * rsum / static_cast<double>(n);
  if constexpr (M::has_bonds)
    sim.chunk = parallel::choose_chunk_size(n, st.bonds, [](const bond_record<M>& bd) {
      return std::pair<std::size_t, std::size_t>{bd.a, bd.b};
    });
  rebuild_neighbors(sim);
  if (config.time_step > 0) {
    set_time_step(sim, config.time_step);
  } else {
    const time_step_report rep = stable_time_step(sim);
    if (!std::isfinite(rep.bound))
      throw parameter_error(
          "time_step: the scene has no stiffness to derive a stable step from; give time_step");
    sim.dt = config.time_step_fraction * rep.bound;
  }
  return sim;
}

/// @brief A copy of the state: restore it with `restore` to roll back exactly.
template <class M>
state<M> snapshot(const simulation<M>& sim) {
  return sim.st;
}
template <class M>
void restore(simulation<M>& sim, const state<M>& s) {
  sim.st = s;
  sim.work.forget_state();  // another state: the next step examines it afresh
}

}  // namespace rockdem
