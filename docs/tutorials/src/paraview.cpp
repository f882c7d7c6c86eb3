// docs/tutorials/paraview.md: a compression test written as ParaView time series: the particles
// (particles_NNNN.vtk, indexed by particles.pvd), the cracks so far (cracks_NNNN.vtk, indexed by
// cracks.pvd) and the bond network at the start (bonds.vtk), into the working directory.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/io/atomic_file.hpp>
#include <rockdem/io/pvd.hpp>
#include <rockdem/io/vtk.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/sim/model.hpp>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

using namespace rockdem;

// [frame]
// The particles of one frame: radius, velocity, rotation and broken bonds per particle.
std::string particles_vtk(const simulation<paper_model>& sim) {
  const auto& p = sim.st.particles;
  std::vector<int> broken(p.size(), 0);
  for (const bond::crack& c : sim.st.log.cracks) ++broken[c.a], ++broken[c.b];
  return io::vtk_particles(p.x, p.r, &p.v, &p.rot.theta, &broken);
}
// [frame]

int main() {
  lab::paper_parameters p;
  p.particles = 300;
  const lab::specimen_options so = p.make_specimen();
  const lab::packed_specimen pk = lab::pack_rectangle(so);
  auto test = lab::make_compression_test<paper_model>(
      pk.packing, so.width, so.height, p.make_laws(), p.make_settings(), p.make_platen());
  // [bonds]
  // The bond network at the start, as lines between the centres.
  io::write_file_atomically("bonds.vtk",
                            io::vtk_bonds(test.sim.st.particles.x, test.sim.st.bonds,
                                          [](const auto& b) { return std::pair(b.a, b.b); }));
  // [bonds]

  // [series]
  // Every 4th control interval (1000 steps each): a frame of the particles and one of the
  // cracks logged so far, each listed with its time in its .pvd.
  std::vector<io::pvd_entry> particles, cracks;
  const auto frame = [&](const simulation<paper_model>& sim) {
    const std::size_t k = particles.size();
    particles.push_back({sim.st.time, io::series_file_name("particles", k)});
    cracks.push_back({sim.st.time, io::series_file_name("cracks", k)});
    io::write_file_atomically(particles.back().file, particles_vtk(sim));
    io::write_file_atomically(cracks.back().file, io::vtk_cracks(sim.st.log.cracks));
  };
  frame(test.sim);  // the start
  control::axial_strain axial;
  axial.velocity = 0.1;  // m/s
  lab::run_compression(test, axial, lab::stop_options{}, [&](const auto& sim, const auto& rig) {
    if (rig.intervals % 4 == 0) frame(sim);
  });
  if (particles.back().time < test.sim.st.time) frame(test.sim);  // the end
  io::write_pvd("particles.pvd", particles);
  io::write_pvd("cracks.pvd", cracks);
  // [series]
  std::printf("wrote %zu frames: particles.pvd, cracks.pvd (%zu cracks), bonds.vtk\n",
              particles.size(), test.sim.st.log.cracks.size());
  return 0;
}
