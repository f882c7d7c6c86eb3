// paper_local_strain: the local-strain study of section 5.3 (Fig 13-14). The same specimen and
// parameters are loaded under axial strain control and under the paper's radial strain control;
// nine gauge sets in a 3 x 3 grid record the local axial strain against the axial stress.
// Writes into --out DIR: local_strain_axial.csv, local_strain_radial.csv, the two pictures
// local_strain_axial.svg and local_strain_radial.svg, and summary.json.

#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/paper_ucs.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>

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
  io::json_writer j;
  j.begin_object();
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
    const lab::ucs_results res = lab::analyse(r.curve);
    io::write_file_atomically(out / ("local_strain_" + control + ".csv"),
                              io::local_strain_csv(r.curve, r.local_axial));
    io::write_file_atomically(
        out / ("local_strain_" + control + ".svg"),
        io::local_strain_svg(r.curve, r.local_axial,
                             "local axial strain, " + control + " control (Fig 14)"));
    // Local strain change from the peak to the end, per region: which regions kept loading.
    const std::size_t end = r.curve.size() - 1;
    j.key(control).begin_object();
    j.key("ucs_MPa").value(res.ucs / 1e6);
    j.key("behaviour").value(measure::to_string(res.behaviour));
    j.key("wall_time_s").value(o.wall_seconds);
    j.key("local_axial_strain_at_peak").begin_array();
    for (double e : r.local_axial[res.peak]) j.value(e);
    j.end_array();
    j.key("local_axial_strain_at_end").begin_array();
    for (double e : r.local_axial[end]) j.value(e);
    j.end_array();
    j.end_object();
    std::fprintf(stderr, "  UCS %.1f MPa, %s, %.1f s\n", res.ucs / 1e6,
                 measure::to_string(res.behaviour), o.wall_seconds);
  }
  j.key("parameters").begin_object();
  for (const auto& [k, v] : opts.values()) j.key(k).value(v);
  j.end_object();
  j.end_object();
  io::write_file_atomically(out / "summary.json", j.str());
  std::printf("%s\n", j.str().c_str());
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  return rockdem::io::guarded_main("paper_local_strain", [&] {
    io::options o("paper_local_strain",
                  "Local axial strains in a 3 x 3 grid under axial and radial strain control "
                  "(Shimizu et al. 2010, section 5.3, Fig 13-14).");
    o.text("out", p.out, "output directory");
    p.model.add_to(o);
    p.loading.add_to(o, false);
    if (!o.parse(argc, argv, std::cout)) return 0;
    return run(p, o);
  });
}
