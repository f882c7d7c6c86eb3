// paper_ucs: the uniaxial compression test of Shimizu et al. (2010) on a bonded-disk specimen,
// under axial strain control (Class I) or the paper's radial strain control with rollback (for
// Class II; summary.json's behaviour says whether the fall was followed), or a continuous servo on
// radial strain, Okubo's combination or the AE energy.
// Outputs go to --out DIR: curve.csv, cracks.csv, summary.json, stress_strain.svg,
// crack_map.svg and, for ParaView, the time series particles_NNNN.vtk indexed by particles.pvd
// and cracks_NNNN.vtk (the cracks so far) indexed by cracks.pvd. Run with --help for every
// parameter.
//
// Long runs: --checkpoint_every STEPS writes DIR/checkpoint.rdem every STEPS steps; after a crash
// or a kill, --resume DIR goes on from it with the options of the run in DIR, and writes the
// same curve.csv and cracks.csv as an uninterrupted run would have, bit for bit.

#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/checkpoint.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/pvd.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/io/vtk.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/summary.hpp>
#include <rockdem/measure/localisation.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;
using sim_type = simulation<paper_model>;
using rig_type = lab::rig<paper_model>;

constexpr const char* checkpoint_name = "checkpoint.rdem";

struct parameters {
  lab::paper_parameters model;  // Table 2 (Case 1) and the specimen
  lab::loading_options loading;
  std::string out = "out/paper_ucs";
  std::int64_t snapshots = 1;         // 1: VTK time series of the start, the peak and the end
  std::int64_t checkpoint_every = 0;  // steps between checkpoints; 0: none
  std::string resume;                 // the output directory of a run to go on with
};

io::options make_options(parameters& p) {
  io::options o("paper_ucs",
                "Uniaxial compression test of Shimizu et al. (2010): Class I under axial strain "
                "control; under radial strain control the platen backs off after the peak "
                "(Class II where the fall is followed).");
  o.text("out", p.out, "output directory").run_setting();
  p.model.add_to(o);
  p.loading.add_to(o);
  o.integer("snapshots", p.snapshots, 0, 1,
            "1: VTK snapshots of the particles and of the cracks so far at the start, the peak "
            "and the end, indexed by particles.pvd and cracks.pvd for ParaView");
  o.integer("checkpoint_every", p.checkpoint_every, 0, 1'000'000'000'000,
            std::string("steps between checkpoints OUT/") + checkpoint_name +
                ", written between control intervals (also --checkpoint-every; 0: none)");
  o.text("resume", p.resume,
         "DIR: go on with the run in DIR from its checkpoint, with its options (only "
         "--checkpoint_every and --threads may be given too)");
  return o;
}

// What the observer below keeps between intervals; saved in each checkpoint (section
// "paper_ucs.program") since summary.json and the VTK files depend on it.
struct observer_state {
  std::string start_vtk, peak_vtk;
  double start_time = 0, peak_time = 0;  // s, the simulated times of the two snapshots
  std::uint64_t start_step = 0, peak_step = 0;
  double peak_seen = 0;
  double elapsed_before = 0;  // s, the resumed run's progress clock
};

constexpr std::uint32_t program_section_version = 2;  // 2: with the snapshots' times

void add_program_section(io::run_checkpoint& c, const parameters& p, const observer_state& o,
                         double elapsed) {
  io::section_writer w;
  w(p.snapshots, "snapshots")(p.checkpoint_every, "checkpoint_every");
  w(o.start_vtk, "start_vtk")(o.peak_vtk, "peak_vtk")(o.peak_seen, "peak_seen")(elapsed, "elapsed");
  w(o.start_time, "start_time")(o.start_step, "start_step");
  w(o.peak_time, "peak_time")(o.peak_step, "peak_step");
  c.add("paper_ucs.program", program_section_version, std::move(w).bytes());
}

void read_program_section(const io::run_checkpoint& c, parameters& p, observer_state& o,
                          bool keep_checkpoint_every) {
  io::section_reader in(c, "paper_ucs.program", program_section_version);
  std::int64_t every = 0;
  in(p.snapshots, "snapshots")(every, "checkpoint_every");
  in(o.start_vtk, "start_vtk")(o.peak_vtk, "peak_vtk")(o.peak_seen, "peak_seen");
  in(o.elapsed_before, "elapsed");
  in(o.start_time, "start_time")(o.start_step, "start_step");
  in(o.peak_time, "peak_time")(o.peak_step, "peak_step");
  in.finish();
  if ((p.snapshots != 0 && p.snapshots != 1) || every < 0)
    in.fail("corrupted (snapshots " + std::to_string(p.snapshots) + ", checkpoint_every " +
            std::to_string(every) + ")");
  if (!keep_checkpoint_every) p.checkpoint_every = every;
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

// The ParaView time series (io/pvd.hpp): the particles at the start, the peak and the end, and
// the cracks of the log up to each of them (a snapshot at step S holds the steps before S), as
// particles_NNNN.vtk and cracks_NNNN.vtk, indexed with their times by particles.pvd and
// cracks.pvd. A snapshot at the instant of the one before it is left out.
void write_time_series(const fs::path& out, const observer_state& st, const sim_type& s) {
  struct frame {
    const std::string* vtk;
    double time;
    std::uint64_t step;
  };
  const std::string end_vtk = snapshot_vtk(s);
  std::vector<frame> frames;
  if (!st.start_vtk.empty()) frames.push_back({&st.start_vtk, st.start_time, st.start_step});
  if (!st.peak_vtk.empty()) frames.push_back({&st.peak_vtk, st.peak_time, st.peak_step});
  frames.push_back({&end_vtk, s.st.time, s.st.step});
  std::vector<io::pvd_entry> particles, cracks;
  std::vector<bond::crack> so_far;
  for (const frame& f : frames) {
    if (!particles.empty() && !(f.time > particles.back().time)) continue;
    const std::size_t k = particles.size();
    particles.push_back({f.time, io::series_file_name("particles", k)});
    cracks.push_back({f.time, io::series_file_name("cracks", k)});
    so_far.clear();
    for (const bond::crack& c : s.st.log.cracks)
      if (c.step < f.step) so_far.push_back(c);
    io::write_file_atomically(out / particles.back().file, *f.vtk);
    io::write_file_atomically(out / cracks.back().file, io::vtk_cracks(so_far));
  }
  io::write_pvd(out / "particles.pvd", particles);
  io::write_pvd(out / "cracks.pvd", cracks);
}

int run(parameters& p, const io::run_checkpoint* resume, observer_state st) {
  const fs::path out = io::make_output_directory(p.out);
  const fs::path checkpoint = out / checkpoint_name;
  // A fresh run leaves no checkpoint of an earlier run in its directory for --resume to find.
  if (!resume) {
    std::error_code ec;
    fs::remove(checkpoint, ec);
    if (ec) throw io_error("cannot remove " + checkpoint.string() + ": " + ec.message());
  }

  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return st.elapsed_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  // VTK: the state at the highest stress seen is kept in memory and written at the end.
  const auto observe = [&](const sim_type& s, const rig_type& r) {
    if (p.snapshots > 0 && st.start_vtk.empty()) {
      st.start_vtk = snapshot_vtk(s);
      st.start_time = s.st.time;
      st.start_step = s.st.step;
    }
    if (r.intervals % 5 == 0) progress(r, elapsed());
    if (p.snapshots > 0 && r.curve.back().axial_stress > st.peak_seen) {
      st.peak_seen = r.curve.back().axial_stress;
      if (r.intervals % 5 == 0) {
        st.peak_vtk = snapshot_vtk(s);
        st.peak_time = s.st.time;
        st.peak_step = s.st.step;
      }
    }
  };
  lab::checkpoint_options ck;
  ck.every = static_cast<std::uint64_t>(p.checkpoint_every);
  ck.file = checkpoint;
  ck.resume = resume;
  ck.add_sections = [&](io::run_checkpoint& c) { add_program_section(c, p, st, elapsed()); };
  lab::ucs_outcome o = lab::run_paper_ucs(p.model, p.loading, false, observe, ck);
  const auto& test = o.test;
  const auto& pk = o.specimen;
  if (!o.control_failure.empty()) std::fprintf(stderr, "\n%s\n", o.control_failure.c_str());
  progress(test.rig, o.wall_seconds, true);

  const auto& curve = test.rig.curve;
  const lab::ucs_results res =
      lab::analyse(curve, lab::four_transits(p.model, test.rig.height), test.rig.interval_log);
  io::json j = io::json::object();
  j["ucs_MPa"] = res.ucs / 1e6;
  j["youngs_modulus_GPa"] = res.elastic ? res.elastic->youngs_modulus / 1e9 : NAN;
  j["poissons_ratio"] = res.elastic ? res.elastic->poissons_ratio : NAN;
  if (!res.elastic) j["elastic_constants_error"] = res.elastic_error;
  // The same secants on the curve averaged over the axial mode's period (four P-wave transits):
  // the reading to use under a radial control, whose rate changes set the stress ringing.
  const auto& sm = res.elastic_smoothed;
  j["youngs_modulus_smoothed_GPa"] = sm ? sm->youngs_modulus / 1e9 : NAN;
  j["poissons_ratio_smoothed"] = sm ? sm->poissons_ratio : NAN;
  j["smoothing_window_s"] = res.smoothing_window;
  j["behaviour"] = measure::to_string(res.behaviour);
  // What the verdict was read from (measure::describe_fall): the fall from 95% to 50% of the peak.
  j["fall_points"] = res.fall.points;
  if (res.fall.intervals_logged) {
    j["fall_control_intervals"] = res.fall.intervals;
    j["fall_control_intervals_out_of_tolerance"] = res.fall.intervals_out_of_tolerance;
  } else {
    j["fall_control_intervals"] = nullptr;
    j["fall_control_intervals_out_of_tolerance"] = nullptr;
  }
  j["fall_axial_strain_retreat"] = res.fall.retreat;
  j["fall_max_rise"] = res.fall.max_rise;
  j["fall_max_drop"] = res.fall.max_drop;
  j["fall_unloading"] = res.fall.unloading;
  j["control"] = p.loading.control;
  lab::summarize_run(j, pk, test.sim.dt, test.sim.st.step);
  j["stop_reason"] = o.control_failure.empty() ? lab::to_string(o.why) : "control_failure";
  if (!o.control_failure.empty()) j["control_failure"] = o.control_failure;
  j["interval_steps"] = o.interval;  // --interval, or the automatic choice for 0
  j["control_intervals"] = test.rig.intervals;
  j["rerun_intervals"] = test.rig.reruns;
  j["rerun_steps"] = test.rig.rerun_steps;
  j["max_tracking_error"] = o.tracking_error;
  lab::summarize_cracks(j, test.sim.st.log, curve[res.peak].step);
  {
    // Shear localisation of the post-peak cracks, in a band of a fifth of the width (as
    // `reproduce` measures Fig 10 and 12).
    const double w = 0.2 * test.rig.width;
    const measure::band_measure b = measure::crack_band(
        test.sim.st.log.cracks, curve[res.peak].step, test.rig.width, test.rig.height, w);
    io::json& band = j["post_peak_band"];
    band["band_width_m"] = w;
    band["cracks"] = b.cracks;
    band["energy_J"] = b.energy;
    band["fraction"] = b.fraction;
    band["two_bands_fraction"] = b.two_bands;
    band["uniform_fraction"] = b.uniform_fraction;
    band["angle_deg"] = b.angle_deg;
  }
  j["peak_step"] = curve[res.peak].step;
  j["checkpoints_written"] = o.checkpoints;
  j["resumed_from_step"] = o.resumed_from_step;
  if (o.energy_audit) lab::summarize_energy_audit(j, *o.energy_audit);
  j["parameters"] = make_options(p).to_json();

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
  if (p.snapshots > 0) write_time_series(out, st, test.sim);
  io::write_json_file(out / "summary.json", j);
  io::write_json_file(out / "timing.json",
                      lab::timing(pk, test.sim.st.step, o.wall_seconds, test.rig.rerun_steps,
                                  make_options(p).run_settings_json()));
  std::fprintf(
      stderr,
      "wrote "
      "%s/{curve.csv,cracks.csv,summary.json,timing.json,stress_strain.svg,crack_map.svg%s}\n",
      p.out.c_str(),
      p.snapshots > 0 ? ",particles.pvd,particles_*.vtk,cracks.pvd,cracks_*.vtk" : "");
  std::printf("%s\n", io::json_text(j).c_str());
  return o.control_failure.empty() ? 0 : 3;
}

// The flag names given on the command line ("--name value" or "--name=value").
std::vector<std::string> flag_names(const std::vector<std::string>& args) {
  std::vector<std::string> names;
  for (std::size_t k = 0; k < args.size(); ++k) {
    const std::string& a = args[k];
    if (a.size() < 3 || a.compare(0, 2, "--") != 0) continue;
    const auto eq = a.find('=');
    names.push_back(a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2));
    if (eq == std::string::npos) ++k;  // skip the value
  }
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  return rockdem::io::guarded_main("paper_ucs", [&] {
    // --checkpoint-every is accepted as another spelling of --checkpoint_every.
    std::vector<std::string> args(argv + 1, argv + argc);
    for (std::string& a : args)
      if (a == "--checkpoint-every" || a.starts_with("--checkpoint-every="))
        a.replace(0, 18, "--checkpoint_every");
    std::vector<const char*> argv2{argv[0]};
    for (const std::string& a : args) argv2.push_back(a.c_str());
    io::options o = make_options(p);
    if (!o.parse(static_cast<int>(argv2.size()), argv2.data(), std::cout)) return 0;
    if (p.resume.empty()) return run(p, nullptr, {});

    // Resuming: every option comes from the checkpoint, so that the run goes on as it began.
    bool every_given = false, threads_given = false;
    const std::int64_t threads = p.model.threads;
    for (const std::string& name : flag_names(args)) {
      if (name == "checkpoint_every") {
        every_given = true;
      } else if (name == "threads") {
        threads_given = true;  // the results do not depend on it
      } else if (name != "resume") {
        throw parameter_error("--" + name +
                              " cannot be given with --resume: a resumed run takes its options "
                              "from its checkpoint (only --checkpoint_every and --threads may "
                              "change)");
      }
    }
    const fs::path dir = p.resume;
    // Everything is read and checked before anything in DIR is written.
    const io::run_checkpoint c = io::load_run_checkpoint(dir / checkpoint_name);
    const lab::paper_ucs_setup setup = lab::read_paper_ucs_setup(c);
    p.model = setup.model;
    if (threads_given) p.model.threads = threads;
    p.loading = setup.loading;
    observer_state st;
    read_program_section(c, p, st, every_given);
    p.out = dir.string();
    return run(p, &c, std::move(st));
  });
}
