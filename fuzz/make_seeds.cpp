// Writes the valid checkpoint seeds of fuzz/corpus/checkpoint_reader, each with the leading
// byte that picks its framing in checkpoint_reader.cpp ('0' whole file, '1' state<paper_model>
// payload, '2' bare-model payload, '3' run checkpoint sections):
//
//   make_seeds DIR [[NAME=]RUN_CHECKPOINT...]
//
// The states are small runs made here: a bonded 5 x 5 lattice squeezed between platens until
// bonds break (bonds, contacts, wall contacts, cracks), and two free disks of a model without
// bonds, contacts or rotation; each RUN_CHECKPOINT given is added whole (run-NAME) and as its
// sections (sections-NAME). The corpus holds paper_ucs-100: the checkpoint.rdem of
//   paper_ucs --particles 100 --checkpoint_every 1000 --max_axial_strain 0.0005 --snapshots 0
//             --control radial --out DIR
#include "rockdem/bond/none.hpp"
#include "rockdem/contact/none.hpp"
#include "rockdem/damping/none.hpp"
#include "rockdem/io/atomic_file.hpp"
#include "rockdem/io/checkpoint.hpp"
#include "rockdem/sim/build.hpp"
#include "rockdem/sim/step.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace {

using namespace rockdem;
namespace fs = std::filesystem;
using bare_model = model<bond::none, contact::none, damping::none>;

void seed(const fs::path& dir, const std::string& name, char mode, std::string_view bytes) {
  io::write_file_atomically(dir / name, std::string(1, mode) + std::string(bytes));
  std::printf("%s: %zu bytes\n", (dir / name).c_str(), bytes.size() + 1);
}

std::string_view state_payload(std::string_view file) {
  return file.substr(io::checkpoint_header_size,
                     file.size() - io::checkpoint_header_size - io::checkpoint_checksum_size);
}

/// Section count and sections: what checkpoint_reader frames in mode '3'.
std::string run_body(std::string_view file) {
  return std::string(file.substr(12, 4)) +
         std::string(file.substr(
             io::run_checkpoint_header_size,
             file.size() - io::run_checkpoint_header_size - io::checkpoint_checksum_size));
}

simulation<paper_model> lattice() {
  constexpr double radius = 0.45e-3;  // m
  constexpr int side = 5;
  specimen_input in;
  const double row = std::sqrt(3.0) * radius;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) {
      in.x.push_back((2 * i + j % 2) * radius);
      in.y.push_back(j * row);
      in.r.push_back(radius);
    }
  for (index_t a = 0; a < in.r.size(); ++a)
    for (index_t b = a + 1; b < in.r.size(); ++b)
      if (std::hypot(in.x[b] - in.x[a], in.y[b] - in.y[a]) < 2.02 * radius)
        in.bonds.emplace_back(a, b);
  boundary::platen bottom;
  bottom.point = vec2(0, -radius);
  bottom.normal = vec2(0, 1);
  boundary::platen top;
  top.point = vec2(0, (side - 1) * row + radius);
  top.normal = vec2(0, -1);
  top.velocity = vec2(0, -0.5);
  laws<paper_model> law;
  law.bond.tensile_strength = 5.0e6;  // weak bonds: they break within the run
  law.bond.shear_strength = 20.0e6;
  return make_simulation<paper_model>(in, {bottom, top}, law, settings{});
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_seeds DIR [[NAME=]RUN_CHECKPOINT...]\n");
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir);

  simulation<paper_model> sim = lattice();
  for (int k = 0; k < 3000 && sim.st.log.cracks.size() < 3; ++k) step(sim);
  std::printf("lattice: %zu bonds, %zu contacts, %zu wall contacts, %zu cracks at step %llu\n",
              sim.st.bonds.size(), sim.st.contacts.size(), sim.st.wall_contacts.size(),
              sim.st.log.cracks.size(), static_cast<unsigned long long>(sim.st.step));
  const std::string lattice_state = io::serialize(sim.st);
  seed(dir, "state-lattice", '0', lattice_state);
  seed(dir, "payload-lattice", '1', state_payload(lattice_state));

  rockdem::state<bare_model> bare;
  bare.particles.x = {vec2(1, 2), vec2(-0.0, 3)};
  bare.particles.v = {vec2(0.5, 0), vec2(0, -0.25)};
  bare.particles.r = {0.1, 0.2};
  bare.particles.inv_mass = {2.0, 4.0};
  bare.x_at_rebuild = bare.particles.x;
  bare.log.record(bond::crack{});
  bare.time = 1.5e-3;
  bare.step = 42;
  seed(dir, "payload-bare", '2', state_payload(io::serialize(bare)));

  io::run_checkpoint c;
  io::add_simulation(c, sim);
  const std::string run = io::serialize(c);
  seed(dir, "run-lattice", '0', run);
  seed(dir, "sections-lattice", '3', run_body(run));

  for (int k = 2; k < argc; ++k) {
    // NAME=FILE, or FILE (named by its position)
    const std::string arg = argv[k];
    const std::size_t eq = arg.find('=');
    const std::string name = eq == std::string::npos ? std::to_string(k - 1) : arg.substr(0, eq);
    const std::string path = eq == std::string::npos ? arg : arg.substr(eq + 1);
    const std::string file = io::read_file(path);
    (void)io::parse_run_checkpoint(file, path);  // a run checkpoint, or an io_error here
    seed(dir, "run-" + name, '0', file);
    seed(dir, "sections-" + name, '3', run_body(file));
  }
  return 0;
}
