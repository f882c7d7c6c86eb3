// paper_tension: the uniaxial tension test of Shimizu et al. (2010), section 3.3: the bonded
// 51 x 143 mm rectangle of the UCS model pulled apart by rigid grips (the particles within
// --grip_depth of the top and bottom edges), the top grip moving up at constant speed; the
// uniaxial tensile strength is the peak of the pull on the top grip per unit width (paper,
// Case 1: 16.05 MPa). Outputs go to --out DIR: curve.csv, cracks.csv, summary.json,
// crack_map.svg and force_displacement.svg. Run with --help for every parameter.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/number.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/summary.hpp>
#include <rockdem/lab/tension.hpp>
#include <rockdem/sim/model.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;

struct parameters {
  lab::paper_parameters model;  // Table 2 (Case 1), particles, seed
  std::string out = "out/paper_tension";
  double grip_depth_mm = 0;  // 0: 3 r_max
  // numerics and loading
  double grip_velocity = 0.02;   // m/s: top and bottom grip forces agree to 1% at the peak
  std::int64_t interval = 1000;  // steps between progress reports
  std::int64_t record_every = 20;
  double stop_fraction = 0.2;
  double max_strain = 0.005;
};

io::options make_options(parameters& p) {
  io::options o("paper_tension",
                "Uniaxial tension test of Shimizu et al. (2010): a bonded rectangle pulled apart "
                "by rigid grips; the tensile strength is the peak pull on the top grip / width.");
  p.model.add_to(o, true, false);
  o.text("out", p.out, "output directory")
      .run_setting()
      .real("grip_depth_mm", p.grip_depth_mm, 0, 1e4,
            "particles with centre this close to the top / bottom edge form the grips, mm "
            "(0: 3 r_max)")
      .real("grip_velocity", p.grip_velocity, 0, 100, "top grip speed, m/s", true)
      .integer("interval", p.interval, 1, 100'000'000, "steps between progress reports")
      .integer("record_every", p.record_every, 1, 100'000'000, "steps between curve points")
      .real("stop_fraction", p.stop_fraction, 0, 0.99,
            "stop when the stress falls below this x peak (with 0.5% of the bonds broken)", true)
      .real("max_strain", p.max_strain, 0, 1, "stop at this grip strain", true);
  return o;
}

using M = paper_model;
using sim_type = simulation<M>;
using rig_type = lab::tension_rig<M>;

void progress(const sim_type& s, const rig_type& r, double elapsed, bool final = false) {
  const auto& q = r.curve.back();
  double peak = 0;
  for (const auto& c : r.curve) peak = std::max(peak, c.stress);
  std::fprintf(stderr,
               "\rstep %9llu  strain %8.5f%%  stress %7.2f MPa (peak %7.2f)  cracks %6llu t "
               "%6llu s  elapsed %6.1f s   %s",
               static_cast<unsigned long long>(s.st.step), 100 * q.strain, q.stress / 1e6,
               peak / 1e6, static_cast<unsigned long long>(q.tensile_cracks),
               static_cast<unsigned long long>(q.shear_cracks), elapsed, final ? "\n" : "");
}

// One row per recorded point; strains and stresses positive in extension and tension.
std::string tension_csv(const std::vector<lab::tension_point>& curve) {
  std::string out =
      "step,time_s,grip_displacement_m,strain,gauge_strain,radial_strain,tensile_stress_MPa,"
      "bottom_stress_MPa,tensile_cracks,shear_cracks,ae_energy_J,grip_velocity_m_s\n";
  const auto field = [&](auto v, char end = ',') {
    io::append_number(out, v);
    out += end;
  };
  for (const auto& q : curve) {
    field(q.step);
    field(q.time);
    field(q.grip_displacement);
    field(q.strain);
    field(q.gauge_strain);
    field(q.radial_strain);
    field(q.stress / 1e6);
    field(q.bottom_stress / 1e6);
    field(q.tensile_cracks);
    field(q.shear_cracks);
    field(q.ae_energy);
    field(q.grip_velocity, '\n');
  }
  return out;
}

// Secant modulus of stress against the gauge strain between 10% and 50% of the peak, Pa; NaN
// when the curve does not cross both levels before the peak.
double secant_modulus(const std::vector<lab::tension_point>& c) {
  const std::size_t ip = lab::peak_index(c);
  const auto at = [&](double level) -> std::pair<double, double> {
    for (std::size_t i = 1; i <= ip; ++i)
      if (c[i - 1].stress < level && c[i].stress >= level) {
        const double s = (level - c[i - 1].stress) / (c[i].stress - c[i - 1].stress);
        return {c[i - 1].gauge_strain + s * (c[i].gauge_strain - c[i - 1].gauge_strain), level};
      }
    return {NAN, NAN};
  };
  const auto [e1, s1] = at(0.1 * c[ip].stress);
  const auto [e2, s2] = at(0.5 * c[ip].stress);
  return (s2 - s1) / (e2 - e1);
}

int run(parameters& p) {
  // What make_tension_test refuses after the packing, refused before any output or work.
  if (!(2 * p.grip_depth_mm < p.model.height_mm))
    throw parameter_error("--grip_depth_mm = " + rockdem::detail::format_value(p.grip_depth_mm) +
                          " is outside the allowed range [0, --height_mm / 2 = " +
                          rockdem::detail::format_value(p.model.height_mm / 2) +
                          "): the grips must leave a free length");
  const fs::path out = io::make_output_directory(p.out);

  const lab::specimen_options so = p.model.make_specimen();
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  std::fprintf(stderr,
               "packed %zu particles, %zu bonds in %.2f s (r %.3f-%.3f mm, porosity %.3f, "
               "coordination %.2f)\n",
               pk.stats.particles, pk.stats.bonds, pk.seconds, 1e3 * pk.r_min, 1e3 * pk.r_max,
               pk.stats.porosity, pk.stats.mean_coordination);

  const laws<M> law = p.model.make_laws();
  const settings cfg = p.model.make_settings();

  auto test =
      lab::make_tension_test<M>(pk.packing, so.width, so.height, law, cfg, p.grip_depth_mm * 1e-3,
                                static_cast<std::uint64_t>(p.record_every));
  std::fprintf(stderr,
               "time step %.4g s, grips %zu + %zu particles (depth %.3f mm), speed %g m/s\n",
               test.sim.dt, test.rig.top_grip.size(), test.rig.bottom_grip.size(),
               1e3 * test.rig.grip_depth, p.grip_velocity);

  lab::stop_options stop = lab::tension_stop();
  stop.post_peak_fraction = p.stop_fraction;
  stop.max_axial_strain = p.max_strain;
  control::axial_strain c;
  c.velocity = p.grip_velocity;
  c.interval = static_cast<std::uint64_t>(p.interval);

  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const lab::stop_reason why = lab::run_tension(test, c, stop, [&](const auto& s, const auto& r) {
    if (r.intervals % 5 == 0) progress(s, r, elapsed());
  });
  const double wall = elapsed();
  progress(test.sim, test.rig, wall, true);

  const auto& curve = test.rig.curve;
  const std::size_t ip = lab::peak_index(curve);
  const double strength = curve[ip].stress;
  const auto& log = test.sim.st.log;
  const double modulus = secant_modulus(curve);

  io::json j = io::json::object();
  j["tensile_strength_MPa"] = strength / 1e6;
  j["bottom_grip_stress_at_peak_MPa"] = curve[ip].bottom_stress / 1e6;
  j["peak_strain"] = curve[ip].strain;
  j["peak_gauge_strain"] = curve[ip].gauge_strain;
  j["peak_step"] = curve[ip].step;
  if (std::isfinite(modulus))
    j["youngs_modulus_GPa"] = modulus / 1e9;
  else
    j["youngs_modulus_GPa"] = nullptr;
  lab::summarize_run(j, pk, test.sim.dt, test.sim.st.step);
  j["grip_particles_top"] = test.rig.top_grip.size();
  j["grip_particles_bottom"] = test.rig.bottom_grip.size();
  j["grip_depth_m"] = test.rig.grip_depth;
  j["free_length_m"] = test.rig.free_length;
  j["stop_reason"] = std::string(lab::to_string(why));
  lab::summarize_cracks(j, log, curve[ip].step);
  j["parameters"] = make_options(p).to_json();

  std::vector<vec2> x0(pk.packing.r.size());
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] = vec2(pk.packing.x[i], pk.packing.y[i]);
  io::xy_series top{"top grip", {}, {}, "", false, false};
  io::xy_series bottom{"bottom grip", {}, {}, "", true, false};
  for (const auto& q : curve) {
    top.x.push_back(1e3 * q.grip_displacement);
    top.y.push_back(q.stress * so.width / 1e6);
    bottom.y.push_back(q.bottom_stress * so.width / 1e6);
  }
  bottom.x = top.x;
  io::xy_series peak{"peak: " + io::format_number(std::round(strength / 1e4) / 100) + " MPa",
                     {top.x[ip]},
                     {top.y[ip]},
                     "#111111",
                     false,
                     true};
  io::xy_plot plot{"paper_tension: " + std::to_string(pk.stats.particles) + " particles",
                   "Top grip displacement, mm", "Pull on the grip per unit thickness, MN/m"};

  io::write_file_atomically(out / "curve.csv", tension_csv(curve));
  io::write_file_atomically(out / "cracks.csv", io::cracks_csv(log.cracks));
  io::write_file_atomically(out / "force_displacement.svg", io::xy_svg({top, bottom, peak}, plot));
  io::write_file_atomically(
      out / "crack_map.svg",
      io::crack_map_svg(log.cracks, so.width, so.height, curve[ip].step,
                        "Tension test cracks (tensile filled, shear open)", &x0, &pk.packing.r));
  io::write_json_file(out / "summary.json", j);
  io::write_json_file(out / "timing.json", lab::timing(pk, test.sim.st.step, wall, 0,
                                                       make_options(p).run_settings_json()));
  std::fprintf(stderr,
               "wrote %s/{curve.csv,cracks.csv,summary.json,timing.json,crack_map.svg,"
               "force_displacement.svg}\n",
               p.out.c_str());
  std::printf("%s\n", io::json_text(j).c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  return rockdem::io::guarded_main("paper_tension", [&] {
    io::options o = make_options(p);
    if (!o.parse(argc, argv, std::cout)) return 0;
    return run(p);
  });
}
