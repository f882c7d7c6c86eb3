// minimal: the paper's uniaxial compression test in one page. It packs the 51 x 143 mm specimen
// (500 disks by default, a few seconds), bonds every touching pair, loads it under the paper's
// radial strain control with rollback (section 3.2, Fig 6) with exactly the settings of
// paper_ucs at its defaults, and prints UCS, E, nu and the class (Class I or II, Fig 1, or
// "Failed beyond control" when the strain falls back but the fall outran the control).
// `minimal --particles 9457` is the paper's size; --help lists the Table 2 parameters.

#include <rockdem/control/rollback.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/measure/curve.hpp>

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
  using namespace rockdem;
  return io::guarded_main("minimal", [&] {
    lab::paper_parameters p;  // Table 2 (Case 1): the paper's bond, contact and platen laws
    p.particles = 500;
    io::options o("minimal", "The paper's UCS test under radial strain control, in one page.");
    p.add_to(o);
    if (!o.parse(argc, argv, std::cout)) return 0;

    // The specimen: pack the rectangle, bond every touching pair, put it between two platens.
    const lab::specimen_options so = p.make_specimen();
    const lab::packed_specimen pk = lab::pack_rectangle(so);
    const lab::loading_options l;  // paper_ucs's loading defaults: radial strain rate 0.1 /s
    auto test = lab::make_compression_test<paper_model>(
        pk.packing, so.width, so.height, p.make_laws(), p.make_settings(), p.make_platen(),
        static_cast<std::uint64_t>(l.record_every));

    // The paper's radial strain control with rollback (Fig 6), set as paper_ucs sets it: a
    // target radial strain rate of 0.1 /s, the platen rate revised every lab::rollback_interval
    // steps (1000 at this size), an interval that misses its target by more than 5% restored and
    // re-run.
    control::rollback<> radial = lab::radial_rollback(l, p, so.height, test.sim.dt);

    lab::stop_options stop;  // until the stress falls below half its peak
    stop.post_peak_fraction = l.stop_fraction;
    stop.max_axial_strain = l.max_axial_strain;
    lab::run_compression(test, radial, stop, [](const auto&, const auto&) {});

    // Section 3.1: UCS, secant E and nu; the class from the shape of the post-peak curve.
    const auto& curve = test.rig.curve;
    const lab::ucs_results r =
        lab::analyse(curve, lab::four_transits(p, so.height), test.rig.interval_log);
    std::printf("%zu particles, %zu bonds, %llu steps\n", pk.stats.particles, pk.stats.bonds,
                static_cast<unsigned long long>(test.sim.st.step));
    std::printf("UCS %.1f MPa\n", r.ucs / 1e6);
    if (r.elastic)
      std::printf("E %.2f GPa, nu %.3f\n", r.elastic->youngs_modulus / 1e9,
                  r.elastic->poissons_ratio);
    if (r.elastic_smoothed)  // the reading to take under a radial control (docs/laboratory.md)
      std::printf("E %.2f GPa, nu %.3f on the curve averaged over %.0f us\n",
                  r.elastic_smoothed->youngs_modulus / 1e9, r.elastic_smoothed->poissons_ratio,
                  r.smoothing_window * 1e6);
    // Class II only for a post-peak branch the control followed (measure::classify): a fall that
    // outran the control is "failed beyond control", whatever the axial strain did.
    const measure::behaviour b = r.behaviour;
    std::printf("%s\n", b == measure::behaviour::class_I    ? "Class I"
                        : b == measure::behaviour::class_II ? "Class II"
                                                            : "Failed beyond control");
    return 0;
  });
}
