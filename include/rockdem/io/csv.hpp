#pragma once
/// @file
/// @brief CSV tables of a test: the stress-strain curve (Fig 9), the crack log (Fig 10) and the
/// local strains of the nine regions (Figs 13-14). One header row, then one row per record,
/// comma-separated, `\n` line ends, no quoting (no field contains a comma). Every double is
/// written in its shortest round-trip form (append_number, number.hpp): read back with strtod,
/// std::from_chars, numpy or pandas (`float_precision="round_trip"`) it is the same double.
///
/// Units are in the column names. Stresses are in MPa: the Pa value divided by 1e6 and that
/// quotient written exactly, so it reads back to within one rounding of the Pa value. Energies
/// are the 2D energies of eq 15, per metre of specimen thickness (J/m) although the column says
/// `_J`. Strains are fractions (not %), positive in shortening (eq 25-26).

#include "rockdem/bond/crack.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/io/number.hpp"
#include "rockdem/measure/curve.hpp"

#include <array>
#include <string>
#include <vector>

namespace rockdem::io {

namespace detail::csv {

inline constexpr double pa_per_mpa = 1e6;

template <class T>
inline void field(std::string& out, T v) {
  append_number(out, v);
  out += ',';
}
template <class T>
inline void last(std::string& out, T v) {
  append_number(out, v);
  out += '\n';
}

}  // namespace detail::csv

/// @brief The header row of curve_csv, newline included.
inline constexpr const char* curve_csv_header =
    "step,time_s,axial_strain,radial_strain,axial_stress_MPa,tensile_cracks,shear_cracks,"
    "ae_energy_J,platen_velocity_m_s,platen_displacement_m\n";

/// @brief The header row of cracks_csv, newline included.
inline constexpr const char* cracks_csv_header =
    "step,time_s,x_m,y_m,mode,energy_J,sigma_MPa,tau_MPa,criterion\n";

/// @brief The recorded curve, one row per point: step, time (s), axial and radial strain
/// (fractions, eq 25-26), axial stress (MPa), cumulative tensile and shear crack counts,
/// cumulative AE energy (eq 15, J/m), platen velocity (m/s) and displacement (m).
inline std::string curve_csv(const std::vector<measure::curve_point>& curve) {
  using namespace detail::csv;
  std::string out = curve_csv_header;
  out.reserve(out.size() + curve.size() * 192);
  for (const auto& p : curve) {
    field(out, p.step);
    field(out, p.time);
    field(out, p.axial_strain);
    field(out, p.radial_strain);
    field(out, p.axial_stress / pa_per_mpa);
    field(out, p.tensile_cracks);
    field(out, p.shear_cracks);
    field(out, p.ae_energy);
    field(out, p.platen_velocity);
    last(out, p.platen_displacement);
  }
  return out;
}

/// @brief The crack log, one row per broken bond: step, time (s), bond midpoint (m), mode by
/// criteria 1-3 (`tensile`/`shear`), eq 15 energy (J/m), eq 13-14 stresses at failure (MPa,
/// sigma < 0 in tension), and which breakage criterion fired (`tension`/`shear`).
inline std::string cracks_csv(const std::vector<bond::crack>& cracks) {
  using namespace detail::csv;
  std::string out = cracks_csv_header;
  out.reserve(out.size() + cracks.size() * 160);
  for (const auto& c : cracks) {
    field(out, c.step);
    field(out, c.time);
    field(out, c.position.x());
    field(out, c.position.y());
    out += c.mode == bond::crack_mode::tensile ? "tensile," : "shear,";
    field(out, c.energy);
    field(out, c.sigma / pa_per_mpa);
    field(out, c.tau / pa_per_mpa);
    out += c.criterion == bond::break_criterion::tension ? "tension\n" : "shear\n";
  }
  return out;
}

/// @brief Local axial strains of the nine regions of Fig 13 against the axial stress of the
/// whole specimen (Fig 14): columns step, axial_stress_MPa, region_1 .. region_9 (fractions,
/// positive in shortening; element k-1 of each array is region k, numbered as in
/// measure::place_local_gauges). `local[i]` belongs to `curve[i]`; the sizes must match.
inline std::string local_strain_csv(const std::vector<measure::curve_point>& curve,
                                    const std::vector<std::array<double, 9>>& local) {
  using namespace detail::csv;
  if (curve.size() != local.size())
    throw parameter_error("local_strain_csv: " + std::to_string(curve.size()) +
                          " curve points but " + std::to_string(local.size()) +
                          " local strain records");
  std::string out = "step,axial_stress_MPa";
  for (int k = 1; k <= 9; ++k) out += ",region_" + std::to_string(k);
  out += '\n';
  out.reserve(out.size() + curve.size() * 256);
  for (std::size_t i = 0; i < curve.size(); ++i) {
    field(out, curve[i].step);
    field(out, curve[i].axial_stress / pa_per_mpa);
    for (std::size_t k = 0; k < 8; ++k) field(out, local[i][k]);
    last(out, local[i][8]);
  }
  return out;
}

}  // namespace rockdem::io
