// paper_local_strain: the local-strain study of section 5.3 (Fig 13-14). The same specimen and
// parameters are loaded under axial strain control and under the paper's radial strain control;
// nine gauge sets in a 3 x 3 grid record the local axial strain against the axial stress.
// Writes into --out DIR: stress_strain.svg (both controls' axial stress against axial strain
// on one pair of axes), local_strain_axial.csv, local_strain_radial.csv, the two pictures
// local_strain_axial.svg and local_strain_radial.svg, and summary.json.

#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/summary.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;

struct parameters {
  lab::paper_parameters model;
  lab::loading_options loading;
  std::string out = "out/paper_local_strain";
};

int run(parameters& p, io::options& opts) {
  const fs::path out = io::make_output_directory(p.out);
  io::json j = io::json::object();
  // stress_strain.svg: the axial strain of both controls on one pair of axes, where Class I
  // (the strain goes on growing after the peak) and Class II (it retreats) part.
  std::vector<io::xy_series> curves;
  int rc = 0;
  for (const std::string control : {"axial", "radial"}) {
    lab::loading_options l = p.loading;
    l.control = control;
    std::fprintf(stderr, "%s control...\n", control.c_str());
    const lab::ucs_outcome o =
        lab::run_paper_ucs(p.model, l, true, [](const auto&, const auto&) {});
    if (!o.control_failure.empty()) {
      std::fprintf(stderr, "%s\n", o.control_failure.c_str());
      rc = 3;
    }
    const auto& r = o.test.rig;
    const lab::ucs_results res = lab::analyse(r.curve, 0, r.interval_log);
    io::write_file_atomically(out / ("local_strain_" + control + ".csv"),
                              io::local_strain_csv(r.curve, r.local_axial));
    io::write_file_atomically(
        out / ("local_strain_" + control + ".svg"),
        io::local_strain_svg(r.curve, r.local_axial,
                             "local axial strain, " + control + " control (Fig 14)"));
    char label[96];
    std::snprintf(label, sizeof label, "%s strain control, UCS %.1f MPa", control.c_str(),
                  res.ucs / 1e6);
    // The colours of paper_ucs's stress_strain.svg: blue for axial, red for radial.
    io::xy_series ea{label, {}, {}, control == "axial" ? "#1f5fa8" : "#d1495b"};
    for (const auto& c : r.curve) {
      ea.x.push_back(100 * c.axial_strain);
      ea.y.push_back(c.axial_stress / 1e6);
    }
    curves.push_back(std::move(ea));
    // Local strain change from the peak to the end, per region: which regions kept loading.
    const std::size_t end = r.curve.size() - 1;
    io::json run = io::json::object();
    run["ucs_MPa"] = res.ucs / 1e6;
    run["behaviour"] = measure::to_string(res.behaviour);
    run["wall_time_s"] = o.wall_seconds;
    run["local_axial_strain_at_peak"] = r.local_axial[res.peak];
    run["local_axial_strain_at_end"] = r.local_axial[end];
    if (!o.control_failure.empty()) run["control_failure"] = o.control_failure;
    if (o.energy_audit) lab::summarize_energy_audit(run, *o.energy_audit);
    j[control] = std::move(run);
    std::fprintf(stderr, "  UCS %.1f MPa, %s, %.1f s\n", res.ucs / 1e6,
                 measure::to_string(res.behaviour), o.wall_seconds);
  }
  io::xy_plot plot;
  plot.title = "The same specimen under axial and radial strain control";
  plot.x_label = "Axial strain (%)";
  plot.y_label = "Axial stress (MPa)";
  io::write_file_atomically(out / "stress_strain.svg", io::xy_svg(curves, plot));
  j["parameters"] = opts.to_json();
  io::write_json_file(out / "summary.json", j);
  std::printf("%s\n", io::json_text(j).c_str());
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  return rockdem::io::guarded_main("paper_local_strain", [&] {
    io::options o("paper_local_strain",
                  "Local axial strains in a 3 x 3 grid under axial and radial strain control "
                  "(Shimizu et al. 2010, section 5.3, Fig 13-14).");
    o.text("out", p.out, "output directory").run_setting();
    p.model.add_to(o);
    p.loading.add_to(o, false);
    if (!o.parse(argc, argv, std::cout)) return 0;
    return run(p, o);
  });
}
