#pragma once
/// @file
/// @brief The uniaxial compression test of section 3.2 (Fig 5): a packed rectangle between a
/// fixed bottom platen and a top platen driven by a loading controller, with gauges and
/// crack log, run until the stress has fallen well below its peak.

#include "rockdem/lab/rig.hpp"
#include "rockdem/measure/curve.hpp"
#include "rockdem/sim/build.hpp"
#include "rockdem/specimen/bond_removal.hpp"
#include "rockdem/specimen/constructive_packing.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>

namespace rockdem::lab {

/// @brief Check a particle-numbering name: "rows" (specimen::sort_by_rows, the default: a bond's
/// disks at most two rows apart in memory, which keeps the cost per particle-step flat with the
/// specimen's size and lets two threads share less), "packing" (pack()'s placement order, unsorted)
/// or "hilbert" (specimen::sort_spatially). The same disks and bonds either way; results differ
/// between orders by the order of the sums only (of the forces, and of the stable time step's power
/// iteration), in the last bits before the peak and chaotically after it.
inline void validate_particle_order(const std::string& order) {
  if (order != "packing" && order != "rows" && order != "hilbert")
    throw parameter_error("particle_order = '" + order +
                          "' is not one of 'packing', 'rows', 'hilbert'");
}

/// @brief Renumber a packing as validate_particle_order names it.
inline void apply_particle_order(specimen::packing& pk, const std::string& order) {
  validate_particle_order(order);
  if (order == "rows") specimen::sort_by_rows(pk);
  if (order == "hilbert") specimen::sort_spatially(pk);
}

/// @brief The specimen of a compression test (Table 2 defaults).
struct specimen_options {
  double width = 0.051;       ///< m
  double height = 0.143;      ///< m
  std::size_t particles = 0;  ///< 0: the paper's radii; else radii scaled to give about this many
  double r_min = 0.3e-3;      ///< m (used when particles = 0)
  double r_max = 0.6e-3;      ///< m (used when particles = 0; the ratio is kept when scaling)
  std::uint64_t seed = 1;
  std::string order = "rows";  ///< particle numbering (validate_particle_order)
  /// fraction of the bonds removed at random (specimen::remove_bonds); 0: every touching pair
  /// bonded, as section 4.1
  double removed_bonds = 0;

  void validate() const {
    require_positive("width", width);
    require_positive("height", height);
    require_positive("r_min", r_min);
    if (!(r_max >= r_min)) detail::throw_range("r_max", r_max, "[r_min, inf)");
    validate_particle_order(order);
    specimen::require_removed_fraction(removed_bonds);
  }
  /// @brief The radii actually used.
  std::pair<double, double> radii() const {
    if (particles == 0) return {r_min, r_max};
    return specimen::radii_for_count(width * height, particles, r_max / r_min);
  }
};

/// @brief A packed specimen with the time it took.
struct packed_specimen {
  specimen::packing packing;
  specimen::packing_stats stats{};
  double seconds = 0;
  double r_min = 0, r_max = 0;
};

inline packed_specimen pack_rectangle(const specimen_options& o) {
  o.validate();
  packed_specimen p;
  std::tie(p.r_min, p.r_max) = o.radii();
  const auto t0 = std::chrono::steady_clock::now();
  p.packing = specimen::pack(specimen::rectangle{o.width, o.height},
                             specimen::packing_params{p.r_min, p.r_max, o.seed});
  apply_particle_order(p.packing, o.order);
  specimen::remove_bonds(p.packing, o.removed_bonds, o.seed);
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  p.stats = specimen::stats(p.packing);
  return p;
}

/// @brief The simulation and rig of a compression test, ready to load.
template <class M>
struct compression_test {
  simulation<M> sim;
  lab::rig<M> rig;
};

/// @brief The height of the top platen's point on the line x = xc (side = +1), or the bottom
/// one's (side = -1), at which it just touches the packing: the highest particle top, or the
/// lowest bottom, on a flat platen; on a jaw of radius R the place where its circle first meets a
/// particle, y_i +- (R - sqrt((R - r_i)^2 - (x_i - xc)^2)).
inline double touching_height(const specimen::packing& pk, const boundary::platen& platen,
                              double xc, double side) {
  if (!platen.flat()) {
    // The circle must hold every particle across the axis: R >= r_i + |x_i - xc|.
    double need = 0;
    for (std::size_t i = 0; i < pk.r.size(); ++i)
      need = std::max(need, pk.r[i] + std::abs(pk.x[i] - xc));
    if (!(platen.curvature <= 1.0 / need))
      detail::throw_range("platen.curvature (1/m, a jaw of radius " +
                              detail::format_value(1.0 / platen.curvature) +
                              " m across a specimen " + detail::format_value(2 * need) + " m wide)",
                          platen.curvature, "[0, " + detail::format_value(1.0 / need) + "]");
  }
  double h = -side * INFINITY;
  for (std::size_t i = 0; i < pk.r.size(); ++i) {
    double reach = pk.r[i];
    if (!platen.flat()) {
      const double R = 1.0 / platen.curvature;
      const double dx = pk.x[i] - xc;
      reach = R - std::sqrt(std::max(0.0, (R - pk.r[i]) * (R - pk.r[i]) - dx * dx));
    }
    const double y = pk.y[i] + side * reach;
    h = side > 0 ? std::max(h, y) : std::min(h, y);
  }
  return h;
}

/// @brief Build a compression test: every touching pair bonded (section 4.1), platens touching
/// the lowest and highest particles, gauges at 90% span (Fig 5). `platen` gives the platen
/// material (Table 2: steel, E 200 GPa, nu 0.3, friction 0.3) and its shape: a curved platen
/// (boundary::basic_platen::curvature > 0, the jaws of a Brazilian test) has its apex on the
/// specimen's axis x = width / 2.
template <class M>
compression_test<M> make_compression_test(const specimen::packing& pk, double width, double height,
                                          const laws<M>& law, const settings& cfg,
                                          const boundary::platen& platen = {},
                                          std::uint64_t record_every = 100, bool local = false) {
  specimen_input in{pk.x, pk.y, pk.r, {}};
  if constexpr (M::has_bonds) in.bonds = pk.bonds;
  const double xc = 0.5 * width;
  const double lo = touching_height(pk, platen, xc, -1.0);
  const double hi = touching_height(pk, platen, xc, +1.0);
  boundary::platen bottom = platen, top = platen;
  bottom.point = vec2(xc, lo);
  bottom.normal = vec2(0.0, 1.0);
  bottom.velocity = vec2::Zero();
  top.point = vec2(xc, hi);
  top.normal = vec2(0.0, -1.0);
  top.velocity = vec2::Zero();
  compression_test<M> t{make_simulation<M>(in, {bottom, top}, law, cfg), {}};
  auto& r = t.rig;
  r.bottom = 0;
  r.top = 1;
  r.width = width;
  r.height = height;
  r.top0 = hi;
  r.record_every = record_every;
  const auto& x = t.sim.st.particles.x;
  r.gauges = measure::place_gauges(x, 0.0, 0.0, width, height);
  r.local = local;
  if (local) r.local_gauges = measure::place_local_gauges(x, 0.0, 0.0, width, height);
  r.record(t.sim);
  return t;
}

/// @brief When to stop a compression test.
struct stop_options {
  double post_peak_fraction = 0.5;   ///< stop once the stress falls below this fraction of the peak
  double min_peak_stress = 1e6;      ///< Pa: a peak must exceed this to count
  double min_crack_fraction = 0.02;  ///< and the specimen must have broken this fraction of bonds
  double max_axial_strain = 0.02;    ///< stop at this axial strain whatever happens
  std::uint64_t max_steps = 50'000'000;

  void validate() const {
    require_open("post_peak_fraction", post_peak_fraction, 0.0, 1.0);
    require_positive("max_axial_strain", max_axial_strain);
  }
};

/// @brief Why a test ended.
enum class stop_reason { post_peak, max_strain, max_steps };

inline const char* to_string(stop_reason r) {
  switch (r) {
    case stop_reason::post_peak:
      return "post_peak";
    case stop_reason::max_strain:
      return "max_axial_strain";
    default:
      return "max_steps";
  }
}

/// @brief What run_compression keeps from one control interval to the next besides the test
/// and the controller: with them it is where a run stands, and a checkpoint saves it.
struct compression_run {
  bool started = false;      ///< the controller has been started
  std::uint64_t bonds0 = 0;  ///< bonds at the start (stop_options::min_crack_fraction counts them)

  template <class Ar, class Self>
  static void describe_fields(Ar& ar, Self& r) {
    auto& [started_, bonds0_] = r;
    ar(started_, "compression_run.started");
    ar(bonds0_, "compression_run.bonds0");
  }
  template <class Ar>
  friend void describe(Ar& ar, compression_run& r) {
    describe_fields(ar, r);
  }
  template <class Ar>
  friend void describe(Ar& ar, const compression_run& r) {
    describe_fields(ar, r);
  }
};

/// @brief Drive the test with `controller` until a stop criterion, going on from where `run`
/// stands: unless `run.started`, the controller is started first. `progress(sim, rig)` is called
/// after every control interval; `between(sim, rig, run)` after every interval that does not end
/// the test, where test, controller and `run` may be saved and later restored to go on exactly
/// as if the run had not stopped (the rollback controller is between two accepted intervals).
template <class M, class Controller, class Progress, class Between>
stop_reason run_compression(compression_test<M>& t, Controller& controller,
                            const stop_options& stop, Progress&& progress, compression_run& run,
                            Between&& between) {
  stop.validate();
  auto& sim = t.sim;
  auto& r = t.rig;
  if (!run.started) {
    run.bonds0 = sim.st.bonds.size();
    controller.start(sim, r);
    run.started = true;
  }
  const double bonds0 = static_cast<double>(run.bonds0);
  for (;;) {
    controller.advance(sim, r);
    progress(static_cast<const simulation<M>&>(sim), static_cast<const lab::rig<M>&>(r));
    double peak = 0;
    for (const auto& p : r.curve) peak = std::max(peak, p.axial_stress);
    const auto& last = r.curve.back();
    const double broken = static_cast<double>(sim.st.broken);
    if (peak > stop.min_peak_stress && last.axial_stress < stop.post_peak_fraction * peak &&
        broken >= stop.min_crack_fraction * bonds0)
      return stop_reason::post_peak;
    if (last.axial_strain > stop.max_axial_strain) return stop_reason::max_strain;
    if (sim.st.step >= stop.max_steps) return stop_reason::max_steps;
    between(static_cast<const simulation<M>&>(sim), static_cast<const lab::rig<M>&>(r),
            static_cast<const compression_run&>(run));
  }
}

/// @brief Drive the test with `controller` until a stop criterion; `progress(sim, rig)` is
/// called after every control interval.
template <class M, class Controller, class Progress>
stop_reason run_compression(compression_test<M>& t, Controller& controller,
                            const stop_options& stop, Progress&& progress) {
  compression_run run;
  return run_compression(t, controller, stop, std::forward<Progress>(progress), run,
                         [](const auto&, const auto&, const auto&) {});
}

}  // namespace rockdem::lab
