#pragma once
/// @file
/// @brief The loading rig of a compression test: two platens, the gauges, and the recorder of
/// the curve. Controllers move the top platen through it; measurements read through it.

#include "rockdem/measure/curve.hpp"
#include "rockdem/measure/gauges.hpp"
#include "rockdem/sim/step.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace rockdem::lab {

/// @brief Platens, gauges and the recorded curve of one test on simulation<M>.
template <class M>
struct rig {
  std::size_t bottom = 0, top = 1;  ///< platen indices; the top one moves
  double width = 0, height = 0;     ///< specimen size, m
  double top0 = 0;                  ///< initial top platen position (y), m
  measure::region_gauges gauges;
  bool local = false;  ///< record the 3 x 3 local strains too
  std::array<measure::region_gauges, 9> local_gauges{};
  std::uint64_t record_every = 100;  ///< steps between recorded points
  std::vector<measure::curve_point> curve;
  std::vector<std::array<double, 9>> local_axial;  ///< local axial strains at each point
  std::uint64_t intervals = 0, reruns = 0, rerun_steps = 0;
  /// @brief The accepted control intervals, in order, for a controller that logs them
  /// (control::rollback does; the axial and servo controls do not): measure::classify counts those
  /// that end within the post-peak fall.
  std::vector<measure::control_interval> interval_log;

  double axial_strain(const simulation<M>& s) const {
    return gauges.axial_strain(s.st.particles.x);
  }
  double radial_strain(const simulation<M>& s) const {
    return gauges.radial_strain(s.st.particles.x);
  }
  /// @brief Axial stress = total force on the upper platen / width (section 3.2), Pa.
  double axial_stress(const simulation<M>& s) const { return s.st.walls[top].force.y() / width; }
  /// @brief Loading speed of the top platen, m/s, positive downwards (compressing).
  double platen_velocity(const simulation<M>& s) const { return -s.st.walls[top].velocity.y(); }
  void set_platen_velocity(simulation<M>& s, double v) const {
    s.st.walls[top].velocity = vec2(0.0, -v);
  }
  double platen_displacement(const simulation<M>& s) const {
    return top0 - s.st.walls[top].point.y();
  }

  measure::curve_point point(const simulation<M>& s) const {
    measure::curve_point p;
    p.step = s.st.step;
    p.time = s.st.time;
    p.axial_strain = axial_strain(s);
    p.radial_strain = radial_strain(s);
    p.axial_stress = axial_stress(s);
    p.platen_velocity = platen_velocity(s);
    p.platen_displacement = platen_displacement(s);
    if constexpr (M::log_type::enabled) {
      p.tensile_cracks = s.st.log.tensile;
      p.shear_cracks = s.st.log.shear;
      p.ae_energy = s.st.log.energy;
    }
    return p;
  }

  void record(const simulation<M>& s) {
    curve.push_back(point(s));
    if (local) {
      std::array<double, 9> e{};
      for (int k = 0; k < 9; ++k) e[k] = local_gauges[k].axial_strain(s.st.particles.x);
      local_axial.push_back(e);
    }
  }
  /// @brief Drop the points recorded after the first `n` (a rolled-back interval).
  void truncate(std::size_t n) {
    curve.resize(n);
    if (local) local_axial.resize(n);
  }

  /// @brief Every field, for checkpoints (`describe(ar, rig)`, io/checkpoint.hpp). The structured
  /// binding stops the build when a field is added to the rig and not here.
  template <class Ar, class Self>
  static void describe_fields(Ar& ar, Self& r) {
    auto& [bottom_, top_, width_, height_, top0_, gauges_, local_, local_gauges_, record_every_,
           curve_, local_axial_, intervals_, reruns_, rerun_steps_, interval_log_] = r;
    ar(bottom_, "rig.bottom");
    ar(top_, "rig.top");
    ar(width_, "rig.width");
    ar(height_, "rig.height");
    ar(top0_, "rig.top0");
    describe_gauges(ar, gauges_);
    ar(local_, "rig.local");
    for (auto& g : local_gauges_) describe_gauges(ar, g);
    ar(record_every_, "rig.record_every");
    ar(curve_, "rig.curve");
    ar(local_axial_, "rig.local_axial");
    ar(intervals_, "rig.intervals");
    ar(reruns_, "rig.reruns");
    ar(rerun_steps_, "rig.rerun_steps");
    ar(interval_log_, "rig.interval_log");
  }
  template <class Ar>
  friend void describe(Ar& ar, rig& r) {
    describe_fields(ar, r);
  }
  template <class Ar>
  friend void describe(Ar& ar, const rig& r) {
    describe_fields(ar, r);
  }

  /// @brief Run `n` steps, recording every `record_every`-th.
  void advance(simulation<M>& s, std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) {
      step(s);
      if (s.st.step % record_every == 0) record(s);
    }
  }

private:
  // Field by field: a gauge's padding bytes would make two checkpoints of one state differ.
  template <class Ar, class G>
  static void describe_gauges(Ar& ar, G& g) {
    for (auto* q : {&g.axial, &g.radial}) {
      auto& [lo, hi, axis, span0] = *q;
      ar(lo, "gauge.lo");
      ar(hi, "gauge.hi");
      ar(axis, "gauge.axis");
      ar(span0, "gauge.span0");
    }
  }
};

}  // namespace rockdem::lab
