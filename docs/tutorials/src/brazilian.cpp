// docs/tutorials/brazilian.md: the Brazilian test of sections 3.3 and 4.2 from C++, on a small
// disk: sigma_t = 2 F_peak / (pi D), with the cracks before the peak.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/lab/brazilian.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/measure/curve.hpp>
#include <rockdem/sim/model.hpp>

#include <cstdio>

int main() {
  using namespace rockdem;
  // [disk]
  lab::paper_parameters p;  // Table 2 (Case 1): the bond, contact and platen laws
  lab::disk_options disk;   // section 4.2: D = 96 mm, r_max / r_min = 2
  disk.particles = 500;     // radii scaled to give about 500 disks (the paper: 9,401)
  disk.seed = 1;
  const lab::packed_specimen pk = lab::pack_disk(disk);
  // [disk]

  // [test]
  // Two steel platens touching the disk at its top and bottom; the rig records F / D.
  auto test = lab::make_brazilian_test<paper_model>(pk.packing, disk.diameter, p.make_laws(),
                                                    p.make_settings(), p.make_platen(),
                                                    /*record_every=*/20);
  control::axial_strain platen;  // the top platen moves down at constant speed
  platen.velocity = 0.05;        // m/s (paper_brazilian's default)
  platen.interval = 1000;        // steps between calls of the progress function
  const lab::stop_reason why = lab::run_compression(
      test, platen, lab::brazilian_stop(), [](const auto& sim, const auto& rig) {
        if (rig.intervals % 10 == 0)
          std::fprintf(stderr, "step %llu  F/D %.2f MPa\n",
                       static_cast<unsigned long long>(sim.st.step),
                       rig.curve.back().axial_stress / 1e6);
      });
  // [test]

  // [results]
  const auto& curve = test.rig.curve;
  const std::size_t peak = measure::peak_index(curve);
  std::size_t before_peak = 0;
  for (const bond::crack& c : test.sim.st.log.cracks) before_peak += c.step <= curve[peak].step;
  std::printf("%zu particles, %zu bonds, stopped: %s\n", pk.stats.particles, pk.stats.bonds,
              lab::to_string(why));
  std::printf("peak force %.4g N/m at %.4f mm of platen travel\n",
              lab::brazilian_peak_force(test.rig), 1e3 * curve[peak].platen_displacement);
  std::printf("sigma_t %.2f MPa\n", lab::brazilian_strength(test.rig) / 1e6);  // 2 F / (pi D)
  std::printf("cracks: %zu before the peak, %zu in all (%zu tensile)\n", before_peak,
              test.sim.st.log.cracks.size(), test.sim.st.log.tensile);
  // [results]
  return 0;
}
