// paper_ucs: the uniaxial compression test of Shimizu et al. (2010) on a bonded-disk specimen,
// under axial strain control (Class I) or the paper's radial strain control with rollback
// (Class II), or a continuous servo on radial strain, Okubo's combination or the AE energy.
// Outputs go to --out DIR: curve.csv, cracks.csv, summary.json, stress_strain.svg,
// crack_map.svg and particles_*.vtk. Run with --help for every parameter.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/control/rollback.hpp>
#include <rockdem/control/servo.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/io/vtk.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/rockdem.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;

struct parameters {
  std::string control = "radial";
  std::int64_t particles = 2000;
  std::int64_t seed = 1;
  std::string out = "out/paper_ucs";
  // Table 2 (Case 1)
  double width_mm = 51, height_mm = 143;
  double youngs_GPa = 146, poisson = 0.2, tensile_MPa = 60, shear_MPa = 245;
  double density = 2742, friction = 0.5;
  double wall_youngs_GPa = 200, wall_poisson = 0.3, wall_friction = 0.3;
  double damping_ratio = 1.0;
  // numerics and loading
  double time_step_fraction = 0.8;
  double platen_velocity = 0.1;       // m/s, axial control
  double radial_strain_rate = 0.1;    // 1/s, radial controls
  std::int64_t interval = 1000;       // steps between rate revisions (paper: 20000)
  double tolerance = 0.05;            // rollback tolerance (paper: 5%)
  double max_velocity = 3.0;          // m/s
  double servo_time = 2e-4;           // s, servo response time
  double okubo_alpha = 1.0;
  double ae_rate = 0.05;              // J/m/s, AE-rate control
  std::int64_t record_every = 200;
  double stop_fraction = 0.5;
  double max_axial_strain = 0.02;
  std::int64_t snapshots = 4;         // VTK snapshots over the run (0: none)
};

io::options make_options(parameters& p) {
  io::options o("paper_ucs",
                "Uniaxial compression test of Shimizu et al. (2010): Class I under axial strain "
                "control, Class II under radial strain control.");
  o.choice("control", p.control, {"axial", "radial", "servo", "okubo", "ae"},
           "loading control: axial strain; radial strain with rollback (paper); PI servo on "
           "radial strain; servo on Okubo's strain - alpha stress/E; servo on AE energy")
      .integer("particles", p.particles, 50, 5'000'000,
               "particle count (radii scaled, r_max/r_min kept; 9457 = the paper's size)")
      .integer("seed", p.seed, 0, std::numeric_limits<std::int64_t>::max(), "packing seed")
      .text("out", p.out, "output directory")
      .real("width_mm", p.width_mm, 0, 1e4, "specimen width, mm", true)
      .real("height_mm", p.height_mm, 0, 1e4, "specimen height, mm", true)
      .real("particle_youngs_modulus_GPa", p.youngs_GPa, 0, 1e4, "E_p (Table 2)", true)
      .real("particle_poissons_ratio", p.poisson, -0.999, 0.499, "nu_p (Table 2)")
      .real("bond_tensile_strength_MPa", p.tensile_MPa, 0, 1e6, "sigma_c (Table 2)", true)
      .real("bond_shear_strength_MPa", p.shear_MPa, 0, 1e6, "tau_c (Table 2)", true)
      .real("density", p.density, 0, 1e6, "particle density, kg/m^3", true)
      .real("particle_friction", p.friction, 0, 10, "friction between particles")
      .real("wall_youngs_modulus_GPa", p.wall_youngs_GPa, 0, 1e5, "platen E_w", true)
      .real("wall_poissons_ratio", p.wall_poisson, -0.999, 0.499, "platen nu_w")
      .real("wall_friction", p.wall_friction, 0, 10, "friction on the platens")
      .real("damping_ratio", p.damping_ratio, 0, 10, "fraction of critical damping (eq 6, 22)")
      .real("time_step_fraction", p.time_step_fraction, 0, 1, "time step / stable bound", true)
      .real("platen_velocity", p.platen_velocity, 0, 100, "axial control platen speed, m/s", true)
      .real("radial_strain_rate", p.radial_strain_rate, 0, 1e3, "target radial strain rate, 1/s",
            true)
      .integer("interval", p.interval, 1, 100'000'000, "steps between platen-rate revisions")
      .real("tolerance", p.tolerance, 0, 1, "rollback tolerance on the radial strain", true)
      .real("max_velocity", p.max_velocity, 0, 1000, "platen speed limit, m/s", true)
      .real("servo_time", p.servo_time, 0, 1, "servo response time, s", true)
      .real("okubo_alpha", p.okubo_alpha, 0, 10, "Okubo's alpha")
      .real("ae_rate", p.ae_rate, 0, 1e6, "target AE energy rate, J/m/s", true)
      .integer("record_every", p.record_every, 1, 100'000'000, "steps between curve points")
      .real("stop_fraction", p.stop_fraction, 0, 1, "stop when the stress falls below this x peak",
            true)
      .real("max_axial_strain", p.max_axial_strain, 0, 1, "stop at this axial strain", true)
      .integer("snapshots", p.snapshots, 0, 1000, "VTK particle snapshots over the run");
  return o;
}

using sim_type = simulation<paper_model>;
using rig_type = lab::rig<paper_model>;

// Estimated wall time left: assumes the test ends near 1.6 x the strain at the peak so far.
void progress(const sim_type& s, const rig_type& r, double elapsed, bool final = false) {
  const auto& p = r.curve.back();
  double peak = 0, peak_strain = 0;
  for (const auto& q : r.curve)
    if (q.axial_stress > peak) peak = q.axial_stress, peak_strain = q.axial_strain;
  const double done = std::clamp(p.axial_strain / std::max(1.6 * peak_strain, 1e-12), 0.01, 1.0);
  std::fprintf(stderr,
               "\rstep %9llu  axial %7.4f%%  radial %8.4f%%  stress %7.1f MPa  cracks %6llu t "
               "%6llu s  elapsed %6.1f s  left ~%5.0f s   %s",
               static_cast<unsigned long long>(s.st.step), 100 * p.axial_strain,
               100 * p.radial_strain, p.axial_stress / 1e6,
               static_cast<unsigned long long>(p.tensile_cracks),
               static_cast<unsigned long long>(p.shear_cracks), elapsed,
               final ? 0.0 : elapsed * (1 - done) / done, final ? "\n" : "");
}

int run(const parameters& p) {
  const fs::path out(p.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out))
    throw io_error("--out " + p.out + ": cannot create the directory (" + ec.message() + ")");

  lab::specimen_options so;
  so.width = p.width_mm * 1e-3;
  so.height = p.height_mm * 1e-3;
  so.particles = static_cast<std::size_t>(p.particles);
  so.seed = static_cast<std::uint64_t>(p.seed);
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  std::fprintf(stderr, "packed %zu particles, %zu bonds in %.2f s (porosity %.3f, coordination %.2f)\n",
               pk.stats.particles, pk.stats.bonds, pk.seconds, pk.stats.porosity,
               pk.stats.mean_coordination);

  laws<paper_model> law;
  law.bond.youngs_modulus = p.youngs_GPa * 1e9;
  law.bond.poissons_ratio = p.poisson;
  law.bond.tensile_strength = p.tensile_MPa * 1e6;
  law.bond.shear_strength = p.shear_MPa * 1e6;
  law.contact.youngs_modulus = p.youngs_GPa * 1e9;
  law.contact.poissons_ratio = p.poisson;
  law.contact.friction = p.friction;
  law.damper.ratio = p.damping_ratio;
  settings cfg;
  cfg.density = p.density;
  cfg.time_step_fraction = p.time_step_fraction;
  boundary::platen steel;
  steel.youngs_modulus = p.wall_youngs_GPa * 1e9;
  steel.poissons_ratio = p.wall_poisson;
  steel.friction = p.wall_friction;

  auto test = lab::make_compression_test<paper_model>(pk.packing, so.width, so.height, law, cfg,
                                                     steel, static_cast<std::uint64_t>(p.record_every));
  std::fprintf(stderr, "time step %.4g s, control %s\n", test.sim.dt, p.control.c_str());

  lab::stop_options stop;
  stop.post_peak_fraction = p.stop_fraction;
  stop.max_axial_strain = p.max_axial_strain;

  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<std::pair<std::uint64_t, std::string>> vtk;  // written at the end
  int snap = 0;
  const auto observe = [&](const sim_type& s, const rig_type& r) {
    if (r.intervals % 5 == 0) progress(s, r, elapsed());
    (void)snap;
  };
  const double H = so.height, nu = 0.3;
  lab::stop_reason why{};
  std::string control_failure;
  double tracking_error = 0;
  try {
    if (p.control == "axial") {
      control::axial_strain c;
      c.velocity = p.platen_velocity;
      c.interval = static_cast<std::uint64_t>(p.interval);
      why = lab::run_compression(test, c, stop, observe);
    } else if (p.control == "radial") {
      control::rollback<> c;
      c.rate = p.radial_strain_rate;
      c.interval = static_cast<std::uint64_t>(p.interval);
      c.tolerance = p.tolerance;
      c.max_velocity = p.max_velocity;
      c.initial_velocity = p.radial_strain_rate * H / nu;
      why = lab::run_compression(test, c, stop, observe);
      tracking_error = c.max_error;
    } else {
      const auto servo_run = [&](auto feedback, double rate, double kp) {
        control::servo<decltype(feedback)> c;
        c.feedback = feedback;
        c.rate = rate;
        c.kp = kp;
        c.ti = 5 * p.servo_time;
        c.interval = 50;
        c.max_velocity = p.max_velocity;
        why = lab::run_compression(test, c, stop, observe);
        tracking_error = c.max_error;
      };
      if (p.control == "servo")
        servo_run(control::radial_strain{}, p.radial_strain_rate, H / (nu * p.servo_time));
      else if (p.control == "okubo")
        servo_run(control::okubo{p.okubo_alpha, 67.4e9}, p.radial_strain_rate / nu,
                  H / p.servo_time);
      else
        servo_run(control::ae_energy{}, p.ae_rate, 1e-3 * H / p.servo_time);
    }
  } catch (const control::control_error& e) {
    control_failure = e.what();
    std::fprintf(stderr, "\n%s\n", e.what());
  }
  const double wall = elapsed();
  progress(test.sim, test.rig, wall, true);

  const auto& curve = test.rig.curve;
  const std::size_t ip = measure::peak_index(curve);
  io::json_writer j;
  j.begin_object();
  j.key("ucs_MPa").value(curve[ip].axial_stress / 1e6);
  try {
    const auto e = measure::secant_moduli(curve);
    j.key("youngs_modulus_GPa").value(e.youngs_modulus / 1e9);
    j.key("poissons_ratio").value(e.poissons_ratio);
  } catch (const parameter_error& e) {
    j.key("youngs_modulus_GPa").value(nullptr);
    j.key("poissons_ratio").value(nullptr);
    j.key("elastic_constants_error").value(std::string(e.what()));
  }
  j.key("behaviour").value(std::string(measure::to_string(measure::classify(curve))));
  j.key("control").value(p.control);
  j.key("particles").value(static_cast<double>(pk.stats.particles));
  j.key("bonds").value(static_cast<double>(pk.stats.bonds));
  j.key("porosity").value(pk.stats.porosity);
  j.key("mean_coordination").value(pk.stats.mean_coordination);
  j.key("packing_time_s").value(pk.seconds);
  j.key("r_min_m").value(pk.r_min);
  j.key("r_max_m").value(pk.r_max);
  j.key("time_step_s").value(test.sim.dt);
  j.key("steps").value(static_cast<double>(test.sim.st.step));
  j.key("wall_time_s").value(wall);
  j.key("ns_per_particle_step")
      .value(wall * 1e9 / static_cast<double>(std::max<std::uint64_t>(1, test.sim.st.step)) /
             static_cast<double>(pk.stats.particles));
  j.key("stop_reason").value(control_failure.empty() ? std::string(lab::to_string(why))
                                                     : std::string("control_failure"));
  if (!control_failure.empty()) j.key("control_failure").value(control_failure);
  j.key("control_intervals").value(static_cast<double>(test.rig.intervals));
  j.key("rerun_intervals").value(static_cast<double>(test.rig.reruns));
  j.key("rerun_steps").value(static_cast<double>(test.rig.rerun_steps));
  j.key("max_tracking_error").value(tracking_error);
  j.key("tensile_cracks").value(static_cast<double>(test.sim.st.log.tensile));
  j.key("shear_cracks").value(static_cast<double>(test.sim.st.log.shear));
  j.key("ae_energy_J").value(test.sim.st.log.energy);
  j.key("peak_step").value(static_cast<double>(curve[ip].step));
  j.key("parameters").begin_object();
  for (const auto& [k, v] : make_options(const_cast<parameters&>(p)).values()) j.key(k).value(v);
  j.end_object();
  j.end_object();

  io::write_file_atomically(out / "curve.csv", io::curve_csv(curve));
  io::write_file_atomically(out / "cracks.csv", io::cracks_csv(test.sim.st.log.cracks));
  io::write_file_atomically(out / "stress_strain.svg",
                            io::stress_strain_svg(curve, "paper_ucs: " + p.control + " control, " +
                                                             std::to_string(pk.stats.particles) +
                                                             " particles"));
  io::write_file_atomically(
      out / "crack_map.svg",
      io::crack_map_svg(test.sim.st.log.cracks, so.width, so.height, curve[ip].step,
                        "cracks, " + p.control + " control (tensile filled, shear open)"));
  if (p.snapshots > 0)
    io::write_file_atomically(out / "particles_final.vtk",
                              io::vtk_particles(test.sim.st.particles.x, test.sim.st.particles.r,
                                                &test.sim.st.particles.v,
                                                &test.sim.st.particles.rot.theta));
  io::write_file_atomically(out / "summary.json", j.str());
  std::fprintf(stderr, "wrote %s/{curve.csv,cracks.csv,summary.json,stress_strain.svg,crack_map.svg%s}\n",
               p.out.c_str(), p.snapshots > 0 ? ",particles_final.vtk" : "");
  std::printf("%s\n", j.str().c_str());
  return control_failure.empty() ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  try {
    io::options o = make_options(p);
    if (!o.parse(argc, argv, std::cout)) return 0;
    return run(p);
  } catch (const parameter_error& e) {
    std::fprintf(stderr, "paper_ucs: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\npaper_ucs: error: %s\n", e.what());
    return 1;
  }
}
