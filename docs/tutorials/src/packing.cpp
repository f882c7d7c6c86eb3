// docs/tutorials/packing.md: the specimen's packing. lab::specimen_options (size, particle count
// or radii, seed, particle order), specimen::pack below it, and a specimen made from a list of
// disks of one's own (a hexagonal lattice) loaded in the paper's compression test.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/measure/curve.hpp>
#include <rockdem/sim/model.hpp>
#include <rockdem/specimen/constructive_packing.hpp>

#include <cmath>
#include <cstdio>

using namespace rockdem;

void print(const char* what, const specimen::packing_stats& s) {
  std::printf("%-9s %5zu disks, %5zu bonds, porosity %.3f, coordination %.2f\n", what, s.particles,
              s.bonds, s.porosity, s.mean_coordination);
}

int main() {
  // [options]
  lab::specimen_options so;  // the paper's 51 x 143 mm rectangle
  so.particles = 1000;       // radii scaled to give about this many, r_max / r_min = 2
  so.seed = 2;               // another packing of the same statistics
  so.order = "rows";         // disks numbered row by row ("packing": as placed, "hilbert")
  print("count:", lab::pack_rectangle(so).stats);

  so.width = 0.020;  // m: a 20 x 40 mm specimen
  so.height = 0.040;
  so.particles = 0;   // 0: the radii are given, not the count
  so.r_min = 0.5e-3;  // m
  so.r_max = 1.5e-3;  // m: a wider range, ratio 3
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  print("radii:", pk.stats);
  // [options]

  // [pack]
  // The same packer without lab: any rectangle or circle, the radii, the seed.
  specimen::packing disk =
      specimen::pack(specimen::circle{0.030}, specimen::packing_params{0.4e-3, 0.8e-3, /*seed=*/3});
  specimen::sort_by_rows(disk);  // optional: the numbering, not the disks, changes
  print("circle:", specimen::stats(disk));
  // [pack]

  // [own disks]
  // Disks of one's own: here a hexagonal lattice of equal disks in a 30 x 60 mm rectangle (or
  // read x, y, r from a file). Every touching pair (gap <= 1 nm) becomes a bond.
  const double w = 0.030, h = 0.060, R = 1.5e-3;
  specimen::packing own;
  for (int row = 0; R + row * std::sqrt(3.0) * R <= h - R; ++row)
    for (double x = R + (row % 2) * R; x <= w - R; x += 2 * R) {
      own.x.push_back(x);
      own.y.push_back(R + row * std::sqrt(3.0) * R);
      own.r.push_back(R);
    }
  own.bonds = specimen::touching_pairs(own.x, own.y, own.r, 1e-9);
  own.area = w * h;
  // [own disks]

  // [load]
  // Then as any packed specimen: the paper's laws, the platens, axial strain control.
  lab::paper_parameters p;
  auto test = lab::make_compression_test<paper_model>(own, w, h, p.make_laws(), p.make_settings(),
                                                      p.make_platen());
  control::axial_strain axial;
  axial.velocity = 0.1;  // m/s
  lab::run_compression(test, axial, lab::stop_options{}, [](const auto&, const auto&) {});
  const lab::ucs_results r = lab::analyse(test.rig.curve);
  const specimen::packing_stats s = specimen::stats(own);
  std::printf("lattice: %zu disks, %zu bonds, coordination %.2f: UCS %.1f MPa, %s\n", s.particles,
              s.bonds, s.mean_coordination, r.ucs / 1e6, measure::to_string(r.behaviour));
  // [load]
  return 0;
}
