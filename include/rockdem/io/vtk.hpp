#pragma once
/// @file
/// @brief Snapshots for ParaView or VisIt as legacy ASCII VTK files (`# vtk DataFile Version
/// 3.0`, DATASET POLYDATA): the particles as points, the bonds as lines. The plane of the model
/// is z = 0.
///
/// Seeing the disks in ParaView: open the .vtk file, Apply; add Filters > Common > Glyph with
/// Glyph Type `Sphere` (or `2D Glyph` > `Circle`, filled), Orientation Array `No orientation
/// array`, Scale Array `radius`, Scale Factor `2` (a unit sphere glyph has diameter 1, the data
/// hold radii) and Glyph Mode `All Points`; colour by `velocity` (Magnitude), `rotation` or
/// `broken_bonds`. For the bond network open the bonds file too and show it as Surface (lines)
/// or apply Tube. A series `name_0000.vtk`, `name_0001.vtk`, ... opens as one time series; a
/// `.pvd` collection (pvd.hpp) gives each file its simulated time. vtk_cracks writes the crack
/// log as points of its own (colour by `mode`, size by `energy`).
///
/// Numbers are written in the shortest round-trip form (number.hpp). Legacy VTK is chosen over
/// XML .vtp because it is a few lines to write, diff-able, and read by every VTK version.

#include "rockdem/bond/crack.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/core/types.hpp"
#include "rockdem/io/number.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace rockdem::io {

namespace detail::vtk {

template <class T>
inline void check_size(const std::vector<T>* v, std::size_t n, const char* what) {
  if (v != nullptr && v->size() != n)
    throw parameter_error(std::string("vtk_particles: ") + what + " has " +
                          std::to_string(v->size()) + " entries for " + std::to_string(n) +
                          " particles");
}

inline void header(std::string& out, const char* title) {
  out += "# vtk DataFile Version 3.0\n";
  out += title;  // line 2: a title of at most 256 characters
  out += "\nASCII\nDATASET POLYDATA\n";
}

/// One vertex cell per point, then the POINT_DATA header of the `n` points' data:
/// VERTICES <cells> <ints>, each cell "1 i", two ints.
inline void vertices(std::string& out, std::size_t n) {
  out += "VERTICES ";
  append_number(out, n);
  out += ' ';
  append_number(out, 2 * n);
  out += '\n';
  for (std::size_t i = 0; i < n; ++i) {
    out += "1 ";
    append_number(out, i);
    out += '\n';
  }
  out += "POINT_DATA ";
  append_number(out, n);
  out += '\n';
}

inline void points(std::string& out, const std::vector<vec2>& x) {
  out += "POINTS ";
  append_number(out, x.size());
  out += " double\n";
  for (const auto& p : x) {
    append_number(out, p.x());
    out += ' ';
    append_number(out, p.y());
    out += " 0\n";
  }
}

template <class T>
inline void scalars(std::string& out, const char* name, const char* type, const std::vector<T>& s) {
  out += "SCALARS ";
  out += name;
  out += ' ';
  out += type;
  out += " 1\nLOOKUP_TABLE default\n";
  for (const auto& v : s) {
    append_number(out, v);
    out += '\n';
  }
}

}  // namespace detail::vtk

/// @brief The particles as a legacy VTK POLYDATA: one point (x, y, 0) and one vertex cell per
/// particle, POINT_DATA `radius` (m) and, where given, `velocity` (m/s, z = 0), `rotation`
/// (rad) and `broken_bonds` (per particle, int). Every given array must have one entry per
/// particle (parameter_error otherwise).
inline std::string vtk_particles(const std::vector<vec2>& x, const std::vector<double>& r,
                                 const std::vector<vec2>* v = nullptr,
                                 const std::vector<double>* theta = nullptr,
                                 const std::vector<int>* broken_bonds_per_particle = nullptr) {
  using namespace detail::vtk;
  const std::size_t n = x.size();
  check_size(&r, n, "radius");
  check_size(v, n, "velocity");
  check_size(theta, n, "rotation");
  check_size(broken_bonds_per_particle, n, "broken_bonds");

  std::string out;
  out.reserve(128 + n * (v != nullptr ? 110 : 60));
  header(out, "rockdem particles");
  points(out, x);
  vertices(out, n);
  scalars(out, "radius", "double", r);
  if (v != nullptr) {
    out += "VECTORS velocity double\n";
    for (const auto& u : *v) {
      append_number(out, u.x());
      out += ' ';
      append_number(out, u.y());
      out += " 0\n";
    }
  }
  if (theta != nullptr) scalars(out, "rotation", "double", *theta);
  if (broken_bonds_per_particle != nullptr)
    scalars(out, "broken_bonds", "int", *broken_bonds_per_particle);
  return out;
}

/// @brief Bonds (or contacts) as a legacy VTK POLYDATA of LINES between particle centres.
/// `get(p)` gives the two particle indices of an element `p` of `pairs` as something that
/// binds to `auto [a, b]`. An index outside the particles throws parameter_error.
template <class PairRange, class GetPair>
inline std::string vtk_bonds(const std::vector<vec2>& x, const PairRange& pairs, GetPair get) {
  using namespace detail::vtk;
  std::size_t m = 0;
  for (const auto& p : pairs) {
    const auto [a, b] = get(p);
    if (static_cast<std::size_t>(a) >= x.size() || static_cast<std::size_t>(b) >= x.size())
      throw parameter_error("vtk_bonds: pair (" + std::to_string(a) + ", " + std::to_string(b) +
                            ") refers past the " + std::to_string(x.size()) + " particles");
    ++m;
  }
  std::string out;
  out.reserve(128 + x.size() * 48 + m * 24);
  header(out, "rockdem bonds");
  points(out, x);
  // LINES <cells> <ints>: each cell is "2 a b", three ints.
  out += "LINES ";
  append_number(out, m);
  out += ' ';
  append_number(out, 3 * m);
  out += '\n';
  for (const auto& p : pairs) {
    const auto [a, b] = get(p);
    out += "2 ";
    append_number(out, a);
    out += ' ';
    append_number(out, b);
    out += '\n';
  }
  return out;
}

/// @brief Bonds given as index pairs, e.g. specimen::packing::bonds.
inline std::string vtk_bonds(const std::vector<vec2>& x,
                             const std::vector<std::pair<index_t, index_t>>& pairs) {
  return vtk_bonds(x, pairs, [](const std::pair<index_t, index_t>& p) { return p; });
}

/// @brief Cracks (bond breakages, observe::crack_log) as a legacy VTK POLYDATA: one point
/// (x, y, 0) at each crack's position (the broken bond's midpoint) and one vertex cell per crack,
/// in the order given, with POINT_DATA `time` (s), `step` (as a double, exact below 2^53),
/// `mode` (int: 0 tensile, 1 shear; section 2.2, criteria 1-3), `criterion` (int: 0 the tensile
/// strength reached, 1 the shear strength), `sigma` and `tau` (Pa, eq 13-14, sigma < 0 in
/// tension) and `energy` (J/m, eq 15). No cracks give a valid file of no points.
inline std::string vtk_cracks(const std::vector<bond::crack>& cracks) {
  using namespace detail::vtk;
  const std::size_t n = cracks.size();
  std::vector<vec2> x(n);
  std::vector<double> time(n), step(n), sigma(n), tau(n), energy(n);
  std::vector<int> mode(n), criterion(n);
  for (std::size_t k = 0; k < n; ++k) {
    const bond::crack& c = cracks[k];
    x[k] = c.position;
    time[k] = c.time;
    step[k] = static_cast<double>(c.step);
    mode[k] = c.mode == bond::crack_mode::tensile ? 0 : 1;
    criterion[k] = c.criterion == bond::break_criterion::tension ? 0 : 1;
    sigma[k] = c.sigma;
    tau[k] = c.tau;
    energy[k] = c.energy;
  }
  std::string out;
  out.reserve(256 + n * 160);
  header(out, "rockdem cracks");
  points(out, x);
  vertices(out, n);
  scalars(out, "time", "double", time);
  scalars(out, "step", "double", step);
  scalars(out, "mode", "int", mode);
  scalars(out, "criterion", "int", criterion);
  scalars(out, "sigma", "double", sigma);
  scalars(out, "tau", "double", tau);
  scalars(out, "energy", "double", energy);
  return out;
}

}  // namespace rockdem::io
