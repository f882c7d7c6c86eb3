// paper_ucs: the uniaxial compression test of Shimizu et al. (2010) on a bonded-disk specimen,
// under axial strain control (Class I) or the paper's radial strain control with rollback
// (Class II), or a continuous servo on radial strain, Okubo's combination or the AE energy.
// Outputs go to --out DIR: curve.csv, cracks.csv, summary.json, stress_strain.svg,
// crack_map.svg and particles_*.vtk. Run with --help for every parameter.

#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/io/vtk.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/summary.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;
using sim_type = simulation<paper_model>;
using rig_type = lab::rig<paper_model>;

struct parameters {
  lab::paper_parameters model;  // Table 2 (Case 1) and the specimen
  lab::loading_options loading;
  std::string out = "out/paper_ucs";
  std::int64_t snapshots = 1;  // 1: VTK particle snapshots at the start, peak and end
};

io::options make_options(parameters& p) {
  io::options o("paper_ucs",
                "Uniaxial compression test of Shimizu et al. (2010): Class I under axial strain "
                "control, Class II under radial strain control.");
  o.text("out", p.out, "output directory");
  p.model.add_to(o);
  p.loading.add_to(o);
  o.integer("snapshots", p.snapshots, 0, 1, "1: VTK snapshots at the start, the peak and the end");
  return o;
}

// One progress line; the time left assumes the test ends near 1.6 x the peak strain so far.
void progress(const rig_type& r, double elapsed, bool final = false) {
  const auto& p = r.curve.back();
  double peak = 0, peak_strain = 0;
  for (const auto& q : r.curve)
    if (q.axial_stress > peak) peak = q.axial_stress, peak_strain = q.axial_strain;
  const double done = std::clamp(p.axial_strain / std::max(1.6 * peak_strain, 1e-12), 0.01, 1.0);
  std::fprintf(stderr,
               "\rstep %9llu  axial %7.4f%%  radial %8.4f%%  stress %7.1f MPa  cracks %6llu t "
               "%6llu s  elapsed %6.1f s  left ~%5.0f s   %s",
               static_cast<unsigned long long>(p.step), 100 * p.axial_strain, 100 * p.radial_strain,
               p.axial_stress / 1e6, static_cast<unsigned long long>(p.tensile_cracks),
               static_cast<unsigned long long>(p.shear_cracks), elapsed,
               final ? 0.0 : elapsed * (1 - done) / done, final ? "\n" : "");
}

std::string snapshot_vtk(const sim_type& s) {
  std::vector<int> broken(s.st.particles.size(), 0);
  for (const auto& c : s.st.log.cracks) ++broken[c.a], ++broken[c.b];
  return io::vtk_particles(s.st.particles.x, s.st.particles.r, &s.st.particles.v,
                           &s.st.particles.rot.theta, &broken);
}

int run(parameters& p) {
  const fs::path out = io::make_output_directory(p.out);

  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // VTK: the state at the highest stress seen is kept in memory and written at the end.
  std::string start_vtk, peak_vtk;
  double peak_seen = 0;
  const auto observe = [&](const sim_type& s, const rig_type& r) {
    if (p.snapshots > 0 && start_vtk.empty()) start_vtk = snapshot_vtk(s);
    if (r.intervals % 5 == 0) progress(r, elapsed());
    if (p.snapshots > 0 && r.curve.back().axial_stress > peak_seen) {
      peak_seen = r.curve.back().axial_stress;
      if (r.intervals % 5 == 0) peak_vtk = snapshot_vtk(s);
    }
  };
  lab::ucs_outcome o = lab::run_paper_ucs(p.model, p.loading, false, observe);
  const auto& test = o.test;
  const auto& pk = o.specimen;
  if (!o.control_failure.empty()) std::fprintf(stderr, "\n%s\n", o.control_failure.c_str());
  progress(test.rig, o.wall_seconds, true);

  const auto& curve = test.rig.curve;
  const lab::ucs_results res = lab::analyse(curve);
  io::json_writer j;
  j.begin_object();
  j.key("ucs_MPa").value(res.ucs / 1e6);
  j.key("youngs_modulus_GPa").value(res.elastic ? res.elastic->youngs_modulus / 1e9 : NAN);
  j.key("poissons_ratio").value(res.elastic ? res.elastic->poissons_ratio : NAN);
  if (!res.elastic) j.key("elastic_constants_error").value(res.elastic_error);
  j.key("behaviour").value(measure::to_string(res.behaviour));
  j.key("control").value(p.loading.control);
  lab::summarize_run(j, pk, test.sim.dt, test.sim.st.step, o.wall_seconds, test.rig.rerun_steps);
  j.key("stop_reason").value(o.control_failure.empty() ? lab::to_string(o.why) : "control_failure");
  if (!o.control_failure.empty()) j.key("control_failure").value(o.control_failure);
  j.key("control_intervals").value(test.rig.intervals);
  j.key("rerun_intervals").value(test.rig.reruns);
  j.key("rerun_steps").value(test.rig.rerun_steps);
  j.key("max_tracking_error").value(o.tracking_error);
  j.key("tensile_cracks").value(test.sim.st.log.tensile);
  j.key("shear_cracks").value(test.sim.st.log.shear);
  j.key("ae_energy_J").value(test.sim.st.log.energy);
  j.key("peak_step").value(curve[res.peak].step);
  j.key("parameters").begin_object();
  for (const auto& [k, v] : make_options(p).values()) j.key(k).value(v);
  j.end_object();
  j.end_object();

  const std::string title =
      p.loading.control + " control, " + std::to_string(pk.stats.particles) + " particles";
  io::write_file_atomically(out / "curve.csv", io::curve_csv(curve));
  io::write_file_atomically(out / "cracks.csv", io::cracks_csv(test.sim.st.log.cracks));
  io::write_file_atomically(out / "stress_strain.svg",
                            io::stress_strain_svg(curve, "paper_ucs: " + title));
  io::write_file_atomically(
      out / "crack_map.svg",
      io::crack_map_svg(test.sim.st.log.cracks, test.rig.width, test.rig.height,
                        curve[res.peak].step,
                        "cracks, " + title + " (tensile filled, shear open)"));
  if (p.snapshots > 0) {
    if (!start_vtk.empty()) io::write_file_atomically(out / "particles_0_start.vtk", start_vtk);
    if (!peak_vtk.empty()) io::write_file_atomically(out / "particles_1_peak.vtk", peak_vtk);
    io::write_file_atomically(out / "particles_2_end.vtk", snapshot_vtk(test.sim));
  }
  io::write_file_atomically(out / "summary.json", j.str());
  std::fprintf(stderr,
               "wrote %s/{curve.csv,cracks.csv,summary.json,stress_strain.svg,crack_map.svg%s}\n",
               p.out.c_str(), p.snapshots > 0 ? ",particles_*.vtk" : "");
  std::printf("%s\n", j.str().c_str());
  return o.control_failure.empty() ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  return rockdem::io::guarded_main("paper_ucs", [&] {
    io::options o = make_options(p);
    if (!o.parse(argc, argv, std::cout)) return 0;
    return run(p);
  });
}
