// paper_brazilian: the Brazilian test of Shimizu et al. (2010), sections 3.3 and 4.2: a bonded
// disk (96 mm, the same particle count and radius distribution as the UCS model) between two
// steel platens, the top one moved down at constant speed; the Brazilian tensile strength is
// sigma_t = 2 F_peak / (pi D), F the top platen force per unit thickness (paper, Case 1:
// 15.51 MPa). Outputs go to --out DIR: curve.csv, cracks.csv, summary.json, crack_map.svg and
// force_displacement.svg. Run with --help for every parameter.

#include <rockdem/bond/criteria.hpp>
#include <rockdem/control/axial_strain.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/csv.hpp>
#include <rockdem/io/json.hpp>
#include <rockdem/io/number.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/io/svg.hpp>
#include <rockdem/lab/brazilian.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/summary.hpp>
#include <rockdem/sim/model.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;

struct parameters {
  lab::paper_parameters model;  // Table 2 (Case 1), particles, seed
  std::string out = "out/paper_brazilian";
  double diameter_mm = 96;  // section 4.2 (the laboratory disk: 50.9 mm)
  // numerics and loading
  double platen_velocity = 0.05;  // m/s: sigma_t within 1% of the value at 0.02 m/s (docs)
  std::int64_t interval = 1000;   // steps between progress reports
  std::int64_t record_every = 20;
  double stop_fraction = 0.5;
  double max_axial_strain = 0.01;
  std::string bond_tension = "paper";  // or "fibre": bond::timoshenko_beam_fibre
  double bond_shear_friction = 0;      // > 0: bond::timoshenko_beam_coulomb
  double jaw_radius_ratio = 0;         // > 1: curved jaws of this radius over D / 2 (ISRM: 1.5)
};

io::options make_options(parameters& p) {
  io::options o("paper_brazilian",
                "Brazilian test of Shimizu et al. (2010): a bonded disk split between two flat "
                "platens (or curved jaws); sigma_t = 2 F_peak / (pi D).");
  p.model.add_to(o, false, true);
  o.text("out", p.out, "output directory")
      .run_setting()
      .real("diameter_mm", p.diameter_mm, 0, 1e4, "disk diameter, mm (paper's model: 96)", true)
      .real("platen_velocity", p.platen_velocity, 0, 100, "top platen speed, m/s", true)
      .integer("interval", p.interval, 1, 100'000'000, "steps between progress reports")
      .integer("record_every", p.record_every, 1, 100'000'000, "steps between curve points")
      .real("stop_fraction", p.stop_fraction, 0, 0.99,
            "stop when the force falls below this x peak (with 0.5% of the bonds broken)", true)
      .real("max_axial_strain", p.max_axial_strain, 0, 1,
            "stop at this diametral strain (axial gauges)", true)
      .choice("bond_tension", p.bond_tension, {"paper", "fibre"},
              "the bonds' tensile stress: paper, eq 13's F_n / D; fibre, the beam's extreme "
              "fibre F_n / D - 6 |M| / D^2, bending included (bond::timoshenko_beam_fibre, a "
              "variant)")
      .real("bond_shear_friction", p.bond_shear_friction, 0, 10,
            "mu of a Coulomb shear strength tau_c + mu max(sigma, 0), sigma compressive "
            "(bond::timoshenko_beam_coulomb, a variant; over --bond_tension's tension, paper or "
            "fibre); 0: the paper's tau_c")
      .real("jaw_radius_ratio", p.jaw_radius_ratio, 0, 1000,
            "0: the paper's flat platens; above 1: curved jaws whose radius is this times the "
            "disk's, concave towards it (the ISRM suggested method's jaws: 1.5)");
  return o;
}

// sigma_t of a point: the rig records F / D as the axial stress.
double sigma_t(const measure::curve_point& q, double D) {
  return lab::brazilian_strength(q.axial_stress * D, D);
}

template <class M>
void progress(const simulation<M>& s, const lab::rig<M>& r, double elapsed, bool final = false) {
  const auto& q = r.curve.back();
  double peak = 0;
  for (const auto& c : r.curve) peak = std::max(peak, c.axial_stress);
  std::fprintf(stderr,
               "\rstep %9llu  platen %8.4f mm  sigma_t %7.2f MPa (peak %7.2f)  cracks %6llu t "
               "%6llu s  elapsed %6.1f s   %s",
               static_cast<unsigned long long>(s.st.step), 1e3 * q.platen_displacement,
               sigma_t(q, r.width) / 1e6, 2.0 * peak / std::numbers::pi / 1e6,
               static_cast<unsigned long long>(q.tensile_cracks),
               static_cast<unsigned long long>(q.shear_cracks), elapsed, final ? "\n" : "");
}

// One row per recorded point; stresses in MPa, forces per unit thickness.
std::string brazilian_csv(const std::vector<measure::curve_point>& curve, double D) {
  std::string out =
      "step,time_s,platen_displacement_m,force_N_per_m,tensile_stress_MPa,axial_strain,"
      "radial_strain,tensile_cracks,shear_cracks,ae_energy_J,platen_velocity_m_s\n";
  const auto field = [&](auto v, char end = ',') {
    io::append_number(out, v);
    out += end;
  };
  for (const auto& q : curve) {
    field(q.step);
    field(q.time);
    field(q.platen_displacement);
    field(q.axial_stress * D);
    field(sigma_t(q, D) / 1e6);
    field(q.axial_strain);
    field(q.radial_strain);
    field(q.tensile_cracks);
    field(q.shear_cracks);
    field(q.ae_energy);
    field(q.platen_velocity, '\n');
  }
  return out;
}

/// The test on the model M with the laws `law`.
template <class M>
int run_with(parameters& p, const laws<M>& law) {
  const fs::path out = io::make_output_directory(p.out);

  const lab::disk_options so = p.model.make_disk(p.diameter_mm * 1e-3);
  const double D = so.diameter;
  const lab::packed_specimen pk = lab::pack_disk(so);
  std::fprintf(stderr,
               "packed %zu particles, %zu bonds in %.2f s (r %.3f-%.3f mm, porosity %.3f, "
               "coordination %.2f)\n",
               pk.stats.particles, pk.stats.bonds, pk.seconds, 1e3 * pk.r_min, 1e3 * pk.r_max,
               pk.stats.porosity, pk.stats.mean_coordination);

  const settings cfg = p.model.make_settings();
  boundary::platen steel = p.model.make_platen();
  if (p.jaw_radius_ratio > 0) {
    if (!(p.jaw_radius_ratio > 1))
      throw parameter_error("jaw_radius_ratio = " + io::format_number(p.jaw_radius_ratio) +
                            " is outside the allowed range: 0 (flat platens) or (1, 1000]");
    steel.curvature = 1.0 / (p.jaw_radius_ratio * 0.5 * D);
  }

  auto test = lab::make_brazilian_test<M>(pk.packing, D, law, cfg, steel,
                                          static_cast<std::uint64_t>(p.record_every));
  std::fprintf(stderr, "time step %.4g s, platen speed %g m/s\n", test.sim.dt, p.platen_velocity);

  lab::stop_options stop = lab::brazilian_stop();
  stop.post_peak_fraction = p.stop_fraction;
  stop.max_axial_strain = p.max_axial_strain;
  control::axial_strain c;
  c.velocity = p.platen_velocity;
  c.interval = static_cast<std::uint64_t>(p.interval);

  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const lab::stop_reason why =
      lab::run_compression(test, c, stop, [&](const auto& s, const auto& r) {
        if (r.intervals % 5 == 0) progress(s, r, elapsed());
      });
  const double wall = elapsed();
  progress(test.sim, test.rig, wall, true);

  const auto& curve = test.rig.curve;
  const std::size_t ip = measure::peak_index(curve);
  const double strength = lab::brazilian_strength(test.rig);
  const auto& log = test.sim.st.log;

  io::json j = io::json::object();
  j["tensile_strength_MPa"] = strength / 1e6;
  j["peak_force_N_per_m"] = lab::brazilian_peak_force(test.rig);
  j["peak_platen_displacement_m"] = curve[ip].platen_displacement;
  j["peak_axial_strain"] = curve[ip].axial_strain;
  j["peak_step"] = curve[ip].step;
  j["diameter_m"] = D;
  lab::summarize_run(j, pk, test.sim.dt, test.sim.st.step);
  j["stop_reason"] = std::string(lab::to_string(why));
  lab::summarize_cracks(j, log, curve[ip].step);
  j["parameters"] = make_options(p).to_json();

  std::vector<vec2> x0(pk.packing.r.size());
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i] = vec2(pk.packing.x[i], pk.packing.y[i]);
  io::xy_series force{"top platen", {}, {}, "", false, false};
  for (const auto& q : curve) {
    force.x.push_back(1e3 * q.platen_displacement);
    force.y.push_back(q.axial_stress * D / 1e6);
  }
  io::xy_series peak{
      "peak: sigma_t = " + io::format_number(std::round(strength / 1e4) / 100) + " MPa",
      {force.x[ip]},
      {force.y[ip]},
      "#111111",
      false,
      true};
  io::xy_plot plot{"paper_brazilian: D = " + io::format_number(p.diameter_mm) + " mm, " +
                       std::to_string(pk.stats.particles) + " particles",
                   "Top platen displacement, mm", "Force per unit thickness, MN/m"};

  io::write_file_atomically(out / "curve.csv", brazilian_csv(curve, D));
  io::write_file_atomically(out / "cracks.csv", io::cracks_csv(log.cracks));
  io::write_file_atomically(out / "force_displacement.svg", io::xy_svg({force, peak}, plot));
  io::write_file_atomically(
      out / "crack_map.svg",
      io::crack_map_svg(log.cracks, D, D, curve[ip].step,
                        "Brazilian test cracks (tensile filled, shear open)", &x0, &pk.packing.r));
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

/// The paper's contact and damper laws with the bond law `b`.
template <class Bond>
laws<model<Bond>> with_bond(const laws<paper_model>& paper, const Bond& b) {
  laws<model<Bond>> l;
  l.bond = b;
  l.contact = paper.contact;
  l.damper = paper.damper;
  return l;
}

int run(parameters& p) {
  const laws<paper_model> paper = p.model.make_laws();
  return bond::with_criteria(paper.bond, p.bond_tension == "fibre", p.bond_shear_friction,
                             [&](const auto& b) { return run_with(p, with_bond(paper, b)); });
}

}  // namespace

int main(int argc, char** argv) {
  parameters p;
  return rockdem::io::guarded_main("paper_brazilian", [&] {
    io::options o = make_options(p);
    if (!o.parse(argc, argv, std::cout)) return 0;
    return run(p);
  });
}
