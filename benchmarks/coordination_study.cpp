// coordination_study: the elastic constants of the paper's compression test against the mean
// coordination of the packing (docs/packing-study.md).
//
// Each variant builds the specimen as section 4.1 describes it (specimen::pack: corners, edges,
// the advancing front, the fix-up to three contacts), bonds it, and runs the paper's compression
// test on it under axial strain control at --platen_velocity with the Table 2 parameters of the
// flags (Case 1 by default); E, nu and the UCS are lab::analyse's (the secants of section 3.1).
// The variants:
//   default       every pair within the packer's default contact_tolerance (1e-9 m) bonded;
//   tol_F         every pair within F x r_min bonded (F = 0.01, 0.03, 0.1; the packer allows up
//                 to 0.1): more bonds across small gaps, the same disks;
//   remove_P      the default bonds less P% of them (P = 5, 10, 20, 25, 30, 40), drawn at
//                 random (the same disks: a disk may be left with fewer than three bonds, or
//                 none);
//   ratio_K       the default bonding on a packing with r_max / r_min = K (1.5, 3) in place of
//                 the paper's 2, radii scaled to keep about --particles disks;
//   D_25          the default bonds less the 25% whose direction is nearest to D: vertical (the
//                 loading axis), horizontal or diagonal (45 degrees): remove_25's coordination
//                 on another arrangement of the bonds.
// Each variant runs on packing seeds 1 .. --seeds, one run at a time on one thread (--threads).
//
// Outputs in --out DIR: coordination.csv (variant, seed, particles, bonds, coordination,
// porosity, E_GPa, E_over_Ep, nu, ucs_MPa, loose_fraction: the share of the disks with at most
// one bond, gauge_min_bonds: the fewest bonds of the four gauge disks) and coordination.svg
// (E / E_p and nu of every run against its coordination, the paper's Table 3 values as
// horizontal lines, and the regular triangular lattice's uniform-strain limit at coordination
// 6). --only NAME runs one variant.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/specimen/bond_removal.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;

// The paper's Table 3 (axial control) and Table 2's E_p: E / E_p = 67.63 / 146.
constexpr double paper_E_over_Ep = 0.463;
constexpr double paper_nu = 0.276;
constexpr double paper_ucs_MPa = 195.5;

struct parameters {
  lab::paper_parameters model;
  double platen_velocity = 0.1;  // m/s
  std::int64_t seeds = 3;
  std::int64_t record_every = 200;
  std::string only;  // empty: every variant
  std::string out = "out/coordination_study";
};

io::options make_options(parameters& p) {
  io::options o("coordination_study",
                "E / E_p and nu of the paper's compression test (axial control) against the mean "
                "coordination, for packings bonded at larger tolerances, with bonds removed at "
                "random or by direction, or with another range of radii.");
  o.text("out", p.out, "output directory").run_setting();
  p.model.add_to(o);
  o.real("platen_velocity", p.platen_velocity, 0, 100, "axial control platen speed, m/s", true)
      .integer("seeds", p.seeds, 1, 1000, "packing seeds 1 .. seeds for each variant")
      .integer("record_every", p.record_every, 1, 100'000, "steps between curve points")
      .text("only", p.only, "run this variant alone (default, tol_0.01, remove_20, ratio_3, ...)");
  return o;
}

struct variant {
  std::string name;
  double tolerance_r_min = 0;  // contact_tolerance / r_min; 0: the packer's default
  double removed = 0;          // fraction of the bonds removed
  double ratio = 2;            // r_max / r_min
  double direction = NAN;      // degrees from the horizontal: remove the bonds nearest to it
};

std::vector<variant> variants() {
  return {{"default", 0, 0, 2},
          {"tol_0.01", 0.01, 0, 2},
          {"tol_0.03", 0.03, 0, 2},
          {"tol_0.1", 0.1, 0, 2},
          {"remove_5", 0, 0.05, 2},
          {"remove_10", 0, 0.10, 2},
          {"remove_20", 0, 0.20, 2},
          {"remove_25", 0, 0.25, 2},
          {"remove_30", 0, 0.30, 2},
          {"remove_40", 0, 0.40, 2},
          {"ratio_1.5", 0, 0, 1.5},
          {"ratio_3", 0, 0, 3},
          {"vertical_25", 0, 0.25, 2, 90},
          {"horizontal_25", 0, 0.25, 2, 0},
          {"diagonal_25", 0, 0.25, 2, 45}};
}

// Remove round(fraction x bonds) of the bonds, those whose direction (0-90 degrees from the
// horizontal) lies nearest to `degrees`; ties keep the packing's order.
void remove_bonds_near(specimen::packing& pk, double fraction, double degrees) {
  auto& b = pk.bonds;
  const auto drop =
      static_cast<std::size_t>(std::llround(fraction * static_cast<double>(b.size())));
  const auto off = [&](const std::pair<index_t, index_t>& bd) {
    const double dx = std::abs(pk.x[bd.second] - pk.x[bd.first]);
    const double dy = std::abs(pk.y[bd.second] - pk.y[bd.first]);
    return std::abs(std::atan2(dy, dx) * 180.0 / std::numbers::pi - degrees);
  };
  std::stable_sort(b.begin(), b.end(),
                   [&](const auto& l, const auto& r) { return off(l) < off(r); });
  b.erase(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(drop));
  std::sort(b.begin(), b.end());
}

struct row {
  std::string variant;
  std::uint64_t seed = 0;
  std::size_t particles = 0, bonds = 0;
  double coordination = 0, porosity = 0;
  double loose = 0;     // share of the disks with at most one bond
  int gauge_bonds = 0;  // the fewest bonds of the gauges' four particles
  double E_GPa = NAN, E_over_Ep = NAN, nu = NAN, ucs_MPa = NAN;
};

row run_one(const parameters& p, const variant& v, std::uint64_t seed) {
  lab::specimen_options so = p.model.make_specimen();
  so.seed = seed;
  so.r_max = v.ratio * so.r_min;
  const auto [r_min, r_max] = so.radii();
  specimen::packing_params pp{r_min, r_max, seed};
  if (v.tolerance_r_min > 0) pp.contact_tolerance = v.tolerance_r_min * r_min;
  specimen::packing pk = specimen::pack(specimen::rectangle{so.width, so.height}, pp);
  lab::apply_particle_order(pk, so.order);
  if (std::isnan(v.direction))
    specimen::remove_bonds(pk, v.removed, seed);
  else
    remove_bonds_near(pk, v.removed, v.direction);
  const specimen::packing_stats st = specimen::stats(pk);

  row out;
  out.variant = v.name;
  out.seed = seed;
  out.particles = st.particles;
  out.bonds = st.bonds;
  out.coordination = st.mean_coordination;
  out.porosity = st.porosity;

  auto t = lab::make_compression_test<paper_model>(pk, so.width, so.height, p.model.make_laws(),
                                                   p.model.make_settings(), p.model.make_platen(),
                                                   static_cast<std::uint64_t>(p.record_every));
  // What the gauges stand on: a disk left with one bond or none is loose in the packing.
  const std::vector<int> degree = measure::bond_counts(pk.x.size(), pk.bonds);
  out.loose = static_cast<double>(
                  std::count_if(degree.begin(), degree.end(), [](int d) { return d <= 1; })) /
              static_cast<double>(degree.size());
  const auto& g = t.rig.gauges;
  out.gauge_bonds =
      std::min({degree[g.radial.lo], degree[g.radial.hi], degree[g.axial.lo], degree[g.axial.hi]});
  control::axial_strain c;
  c.velocity = p.platen_velocity;
  c.interval = 1000;
  lab::stop_options stop;
  const lab::stop_reason why = lab::run_compression(t, c, stop, [](const auto&, const auto&) {});
  const lab::ucs_results res = lab::analyse(t.rig.curve);
  out.ucs_MPa = res.ucs / 1e6;
  if (res.elastic) {
    out.E_GPa = res.elastic->youngs_modulus / 1e9;
    out.E_over_Ep = res.elastic->youngs_modulus / (p.model.youngs_GPa * 1e9);
    out.nu = res.elastic->poissons_ratio;
  }
  std::fprintf(stderr,
               "%-10s seed %llu: %zu disks, %zu bonds, coordination %.3f, porosity %.4f, %.2f%% "
               "of the disks with at most one bond, gauge disks with at least %d, E %.2f "
               "GPa (E/E_p %.4f), nu %.4f, UCS %.1f MPa, %llu steps, %s%s\n",
               v.name.c_str(), static_cast<unsigned long long>(seed), out.particles, out.bonds,
               out.coordination, out.porosity, 100.0 * out.loose, out.gauge_bonds, out.E_GPa,
               out.E_over_Ep, out.nu, out.ucs_MPa, static_cast<unsigned long long>(t.sim.st.step),
               lab::to_string(why),
               res.elastic ? "" : (" (no E, nu: " + res.elastic_error + ")").c_str());
  return out;
}

// The regular triangular lattice under uniform strain (tests/sim/homogenised_lattice.cpp):
// kn = E_p, ks = E_p / (1 + 2 (1 + nu_p) / kappa), kappa = 5/6.
std::pair<double, double> lattice_limit(double nu_p) {
  const double kn = 1.0, ks = 1.0 / (1.0 + 2.0 * (1.0 + nu_p) / (5.0 / 6.0));
  return {2.0 * std::sqrt(3.0) * kn * (kn + ks) / (3.0 * kn + ks), (kn - ks) / (3.0 * kn + ks)};
}

std::string figure(const std::vector<row>& rows, double nu_p) {
  constexpr double gap = std::numeric_limits<double>::quiet_NaN();
  // One point per run: the packings bonded as section 4.1 bonds them (default, tol_F, ratio_K)
  // and those with bonds removed at random (remove_P).
  io::xy_series e{"E / E_p, every touching pair bonded", {}, {}, "#1f77b4", false, true};
  io::xy_series n{"nu, every touching pair bonded", {}, {}, "#d62728", false, true};
  io::xy_series er{"E / E_p, bonds removed at random", {}, {}, "#17becf", false, true};
  io::xy_series nr{"nu, bonds removed at random", {}, {}, "#ff7f0e", false, true};
  io::xy_series ed{"E / E_p, bonds removed by direction", {}, {}, "#2ca02c", false, true};
  io::xy_series nd{"nu, bonds removed by direction", {}, {}, "#9467bd", false, true};
  double lo = 6, hi = 6;
  for (const row& r : rows) {
    const bool removed = r.variant.starts_with("remove_");
    const bool directed =
        r.variant == "vertical_25" || r.variant == "horizontal_25" || r.variant == "diagonal_25";
    io::xy_series& se = directed ? ed : removed ? er : e;
    io::xy_series& sn = directed ? nd : removed ? nr : n;
    se.x.insert(se.x.end(), {r.coordination, gap});
    se.y.insert(se.y.end(), {r.E_over_Ep, gap});
    sn.x.insert(sn.x.end(), {r.coordination, gap});
    sn.y.insert(sn.y.end(), {r.nu, gap});
    lo = std::min(lo, r.coordination);
    hi = std::max(hi, r.coordination);
  }
  const auto [le, ln] = lattice_limit(nu_p);
  io::xy_series pe{"paper Table 3: E / E_p = 0.463",
                   {lo, hi},
                   {paper_E_over_Ep, paper_E_over_Ep},
                   "#1f77b4",
                   true,
                   false};
  io::xy_series pn{
      "paper Table 3: nu = 0.276", {lo, hi}, {paper_nu, paper_nu}, "#d62728", true, false};
  char label[96];
  std::snprintf(label, sizeof label, "lattice, uniform strain (6): E / E_p = %.3f, nu = %.3f", le,
                ln);
  io::xy_series lattice{label, {6, gap, 6}, {le, gap, ln}, "#555555", false, true};
  io::xy_plot plot{"Table 2 parameters: E / E_p and nu against mean coordination",
                   "Mean coordination (2 bonds / particles)", "E / E_p  and  nu"};
  plot.height = 600;  // room for the legend above the points
  return io::xy_svg({e, er, ed, n, nr, nd, pe, pn, lattice}, plot);
}

int run(const parameters& p) {
  const std::filesystem::path out = io::make_output_directory(p.out);
  std::vector<row> rows;
  bool found = false;
  for (const variant& v : variants()) {
    if (!p.only.empty() && v.name != p.only) continue;
    found = true;
    for (std::int64_t s = 1; s <= p.seeds; ++s)
      rows.push_back(run_one(p, v, static_cast<std::uint64_t>(s)));
  }
  if (!found) throw parameter_error("only = '" + p.only + "' is not a variant");
  std::ostringstream csv;
  csv.precision(6);
  csv << "variant,seed,particles,bonds,coordination,porosity,E_GPa,E_over_Ep,nu,ucs_MPa,"
         "loose_fraction,gauge_min_bonds\n";
  for (const row& r : rows)
    csv << r.variant << ',' << r.seed << ',' << r.particles << ',' << r.bonds << ','
        << r.coordination << ',' << r.porosity << ',' << r.E_GPa << ',' << r.E_over_Ep << ','
        << r.nu << ',' << r.ucs_MPa << ',' << r.loose << ',' << r.gauge_bonds << '\n';
  io::write_file_atomically(out / "coordination.csv", csv.str());
  io::write_file_atomically(out / "coordination.svg", figure(rows, p.model.poisson));
  std::fprintf(stderr, "paper (Table 3, axial): E / E_p %.3f, nu %.3f, UCS %.1f MPa\n",
               paper_E_over_Ep, paper_nu, paper_ucs_MPa);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return io::guarded_main("coordination_study", [&] {
    parameters p;
    if (!make_options(p).parse(argc, argv, std::cout)) return 0;
    return run(p);
  });
}
