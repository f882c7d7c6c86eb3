// peer_work: rockdem on the peers' common job (benchmarks/data/peers/README.md: the bonded
// specimen LAMMPS, LIGGGHTS, YADE and ESyS-Particle are timed on), timed and reported in the
// peers' one-line format
//
//   PEER=rockdem particles=9501 bonds=17856 contacts=C steps=S threads=T wall_s=W
//   particle_steps_per_s=P
//
// The packing (packing_2d.txt: id x y r, m), the bond list (bonds_2d.txt: i j dist) and the
// loading are the peers': bottom platen fixed at y = 0, top platen at y = height
// (packing_2d.json) moving down at 0.1 m/s from step 0, no side walls, no gravity, the
// fixed step 1e-8 s, I/O off in the timed loop. The laws are rockdem's, the paper's (Table 2,
// lab/paper_parameters.hpp): Timoshenko three-spring bonds (eq 1-12, stress-free at the bonded
// distance), 2D Hertz contacts with Coulomb friction (eq 16-24) against each other and against
// steel platens, critical viscous damping of bonds and contacts (eq 6-8, 22-23, semi-implicit),
// disk mass per unit thickness (rho pi r^2). The bonds may break (section 2.2) but do not in
// this elastic window. Where 1e-8 s is above rockdem's stable bound the program uses 0.8 of the
// bound instead and says so on stderr.
//
// stdout: exactly the one line above. stderr: the step used, the stable bound, and the sanity
// figures every peer's run is checked with (max |u|, mean dy of the top and bottom 1 mm layers,
// mean |dx|, NaN count). `--final FILE` writes the final `id x y r` table in the files' ids, as the
// peers write theirs; `contacts` is counted with the peers' definition (pairs that overlap at the
// end and are not in the bond list). `--order rows` (the default) renumbers the disks by rows
// before the run (specimen::row_order; `hilbert`: along a Hilbert curve), as LAMMPS sorts its
// atoms; the files' random order (`--order file`) leaves bonded neighbours far apart in the chunk
// plan. The final table keeps the files' ids either way.

#include <rockdem/core/error.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/options.hpp>
#include <rockdem/io/program.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/sim/build.hpp>
#include <rockdem/sim/step.hpp>
#include <rockdem/sim/time_step.hpp>
#include <rockdem/specimen/constructive_packing.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#ifndef ROCKDEM_PEERS_COMMON
#define ROCKDEM_PEERS_COMMON "benchmarks/data/peers"
#endif

namespace {

using namespace rockdem;
namespace fs = std::filesystem;

constexpr double peer_time_step = 1e-8;  // s, the peers' fixed step
constexpr double platen_speed = 0.1;     // m/s, the top platen, downwards

struct parameters {
  std::string common = ROCKDEM_PEERS_COMMON;
  std::int64_t threads = 1;
  std::int64_t steps = 6000;  // the README's "about 6000 steps" (LAMMPS' count)
  std::string final_file;     // empty: not written
  std::string order = "rows";
  std::string lanes = "auto";
};

io::options make_options(parameters& p) {
  io::options o("peer_work",
                "rockdem on the peers' common job (9,501 disks, 17,856 bonds, platen compression "
                "at 0.1 m/s, dt 1e-8 s) with the paper's laws; prints the peers' one-line "
                "format.");
  o.text("common", p.common,
         "the folder of the peers' common job (packing_2d.txt, bonds_2d.txt, packing_2d.json; "
         "the default: the copy in benchmarks/data/peers)")
      .integer("threads", p.threads, 1, 256, "worker threads of the step (settings::threads)")
      .integer("steps", p.steps, 1, 1'000'000'000, "time steps to time")
      .text("final", p.final_file, "write the final 'id x y r' table to this file (optional)")
      .choice("order", p.order, {"rows", "hilbert", "file"},
              "particle numbering for the run: 'rows' (rows two diameters high along the "
              "shorter side, specimen::row_order), 'hilbert' (specimen::spatial_order) or 'file' "
              "(the ids of packing_2d.txt, in random order)")
      .choice("lanes", p.lanes, {"auto", "build"},
              "the bond loop's SIMD groups: 'auto' (4 bonds on AVX2 where the processor has it, "
              "settings::wide_lanes) or 'build' (the build's own, 2 without -mavx); the same "
              "results");
  return o;
}

/// The numeric rows of a whitespace table: lines starting with '#' and blank lines are skipped,
/// every other line must hold at least `columns` numbers.
std::vector<std::vector<double>> read_table(const fs::path& path, std::size_t columns) {
  std::ifstream in(path);
  if (!in)
    throw parameter_error("--common: cannot read " + path.string() +
                          " (give the folder of the peers' common job with --common DIR)");
  std::vector<std::vector<double>> rows;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    std::vector<double> row(columns);
    for (auto& v : row)
      if (!(s >> v) || !std::isfinite(v))
        throw io_error(path.string() + ":" + std::to_string(number) + ": expected " +
                       std::to_string(columns) + " numbers");
    rows.push_back(std::move(row));
  }
  return rows;
}

/// The common packing and bonds as rockdem input; ids must be 0..N-1, each once.
specimen_input read_common(const fs::path& dir, double& width, double& height) {
  const auto pk = read_table(dir / "packing_2d.txt", 4);
  const auto bonds = read_table(dir / "bonds_2d.txt", 2);
  const fs::path meta = dir / "packing_2d.json";
  width = height = 0;
  for (const auto& [k, v] : io::parse_json_object(io::read_file(meta), meta.string())) {
    if (const double* d = std::get_if<double>(&v)) {
      if (k == "width_mm") width = *d * 1e-3;
      if (k == "height_mm") height = *d * 1e-3;
    }
  }
  if (!(width > 0) || !(height > 0))
    throw io_error(meta.string() + ": needs positive width_mm and height_mm");
  const std::size_t n = pk.size();
  if (n == 0) throw io_error((dir / "packing_2d.txt").string() + ": no particles");
  specimen_input in;
  in.x.assign(n, NAN);
  in.y.assign(n, NAN);
  in.r.assign(n, NAN);
  for (const auto& row : pk) {
    const double id = row[0];
    if (!(id >= 0 && id < static_cast<double>(n) && id == std::floor(id)) ||
        !std::isnan(in.r[static_cast<std::size_t>(id)]))
      throw io_error((dir / "packing_2d.txt").string() + ": particle id " +
                     detail::format_value(id) + " is out of [0, " + std::to_string(n) +
                     ") or repeated");
    const auto i = static_cast<std::size_t>(id);
    in.x[i] = row[1];
    in.y[i] = row[2];
    in.r[i] = row[3];
  }
  for (const auto& row : bonds) {
    const double a = row[0], b = row[1];
    if (!(a >= 0 && b >= 0 && a < static_cast<double>(n) && b < static_cast<double>(n)) ||
        a != std::floor(a) || b != std::floor(b))
      throw io_error((dir / "bonds_2d.txt").string() + ": bond (" + detail::format_value(a) + ", " +
                     detail::format_value(b) + ") is not a pair of particle ids");
    in.bonds.emplace_back(static_cast<index_t>(a), static_cast<index_t>(b));
  }
  return in;
}

/// The peers' sanity figures: displacement from the initial packing, mean dy of the particles
/// whose initial centre is within 1 mm of the highest (lowest) centre, mean |dx|, NaN count.
void print_check(const specimen_input& in, const std::vector<vec2>& x) {
  const std::size_t n = in.r.size();
  const double ytop = *std::max_element(in.y.begin(), in.y.end());
  const double ybot = *std::min_element(in.y.begin(), in.y.end());
  std::size_t nan = 0, ntop = 0, nbot = 0, nok = 0;
  double umax = 0, top = 0, bot = 0, dxsum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const vec2 d = x[i] - vec2(in.x[i], in.y[i]);
    if (!d.allFinite()) {
      ++nan;
      continue;
    }
    ++nok;
    umax = std::max(umax, d.norm());
    dxsum += std::abs(d.x());
    if (in.y[i] > ytop - 1e-3) top += d.y(), ++ntop;
    if (in.y[i] < ybot + 1e-3) bot += d.y(), ++nbot;
  }
  std::fprintf(stderr,
               "check (the peers' figures): n=%zu nan=%zu max|u|=%.3fum top_dy=%.3fum "
               "bottom_dy=%.3fum mean|dx|=%.4fum\n",
               n, nan, umax * 1e6, ntop ? top / ntop * 1e6 : NAN, nbot ? bot / nbot * 1e6 : NAN,
               nok ? dxsum / nok * 1e6 : NAN);
}

int run(const parameters& p) {
  const fs::path dir(p.common);
  if (!fs::is_directory(dir))
    throw parameter_error("--common " + p.common +
                          ": not a directory (the folder of the peers' common job, as "
                          "benchmarks/data/peers)");
  double width = 0, height = 0;
  specimen_input in = read_common(dir, width, height);
  // id[k]: the common files' id of rockdem's particle k.
  std::vector<index_t> id(in.r.size());
  for (std::size_t k = 0; k < id.size(); ++k) id[k] = static_cast<index_t>(k);
  if (p.order != "file") {
    // The files number the disks in random order, so bonded neighbours are far apart in memory
    // and in the step's chunk plan (sim/parallel.hpp): nearly every bond would be deferred to
    // the serial pass. Renumbered by rows (or along a Hilbert curve), neighbours are near in
    // index, as LAMMPS sorts its atoms spatially.
    specimen::packing pk;
    pk.x = in.x, pk.y = in.y, pk.r = in.r, pk.bonds = in.bonds;
    id = p.order == "hilbert" ? specimen::spatial_order(pk) : specimen::row_order(pk);
    specimen::detail::permute(pk, id);
    in.x = pk.x, in.y = pk.y, in.r = pk.r, in.bonds = pk.bonds;
  }

  const lab::paper_parameters paper;  // Table 2, Case 1
  settings cfg = paper.make_settings();
  cfg.threads = static_cast<unsigned>(p.threads);
  cfg.wide_lanes = p.lanes == "auto";
  boundary::platen bottom = paper.make_platen(), top = paper.make_platen();
  bottom.point = vec2(0.0, 0.0);
  bottom.normal = vec2(0.0, 1.0);
  top.point = vec2(0.0, height);
  top.normal = vec2(0.0, -1.0);
  top.velocity = vec2(0.0, -platen_speed);
  auto sim = make_simulation<paper_model>(in, {bottom, top}, paper.make_laws(), cfg);
  const double bound = stable_time_step(sim).bound;
  if (peer_time_step <= bound) {
    set_time_step(sim, peer_time_step);
    std::fprintf(stderr,
                 "time step %.4g s (the peers' step; %.3f of rockdem's stable bound %.4g s)\n",
                 sim.dt, sim.dt / bound, bound);
  } else {
    std::fprintf(stderr,
                 "time step %.4g s (0.8 of rockdem's stable bound; the peers' 1e-8 s is above "
                 "it)\n",
                 sim.dt);
  }
  const std::size_t n = sim.st.particles.size();
  const std::size_t bonds0 = sim.st.bonds.size();
  {
    const auto plan = parallel::plan_chunks(n, sim.chunk);
    std::size_t far = 0;
    for (const auto& bd : sim.st.bonds) far += bd.b >= plan.limit(bd.a / plan.size);
    std::fprintf(stderr,
                 "chunk plan: %zu chunks of %zu disks; %zu of %zu bonds run serially; bond loop "
                 "%zu lanes\n",
                 plan.count, plan.size, far, bonds0, bond_loop_lanes(sim.config));
  }

  const std::uint64_t rebuilds0 = sim.st.rebuilds;
  const auto t0 = std::chrono::steady_clock::now();
  run(sim, static_cast<std::uint64_t>(p.steps));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::uint64_t rebuilds = sim.st.rebuilds - rebuilds0;

  // Contacts as the peers count them: overlapping pairs not in the bond list. The
  // candidate list (every unbonded pair within the skin) holds all of them after a rebuild.
  rebuild_neighbors(sim);
  const auto& x = sim.st.particles.x;
  const auto& r = sim.st.particles.r;
  std::size_t contacts = 0;
  for (const auto& c : sim.st.contacts)
    if ((x[c.b] - x[c.a]).norm() < r[c.a] + r[c.b]) ++contacts;
  print_check(in, x);
  std::fprintf(stderr,
               "top platen moved %.3f um; %llu bonds broken; %llu neighbour rebuilds in the timed "
               "loop; top platen force %.4g N/m\n",
               platen_speed * sim.st.time * 1e6, static_cast<unsigned long long>(sim.st.broken),
               static_cast<unsigned long long>(rebuilds), sim.st.walls[1].force.y());

  if (!p.final_file.empty()) {
    std::string table = "# rockdem final state after " + std::to_string(p.steps) +
                        " steps, SI units: id x[m] y[m] r[m]\n";
    char buf[128];
    std::vector<std::size_t> at(n);  // rockdem's index of the files' id i
    for (std::size_t k = 0; k < n; ++k) at[id[k]] = k;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = at[i];
      std::snprintf(buf, sizeof buf, "%zu %.10e %.10e %.10e\n", i, x[k].x(), x[k].y(), r[k]);
      table += buf;
    }
    io::write_file_atomically(p.final_file, table);
  }
  std::printf(
      "PEER=rockdem particles=%zu bonds=%zu contacts=%zu steps=%lld threads=%lld wall_s=%.4f "
      "particle_steps_per_s=%.4e\n",
      n, bonds0, contacts, static_cast<long long>(p.steps), static_cast<long long>(p.threads), wall,
      static_cast<double>(n) * static_cast<double>(p.steps) / wall);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return io::guarded_main("peer_work", [&] {
    parameters p;
    if (!make_options(p).parse(argc, argv, std::cout)) return 0;
    return run(p);
  });
}
