#pragma once
/// @file
/// @brief A compression test (ucs.hpp) in a run checkpoint (io/checkpoint.hpp): add_compression
/// saves the simulation, the rig, the controller and the run's counters, load_compression puts
/// them back, so that run_compression goes on bit for bit as if it had never stopped.

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/lab/rig.hpp"
#include "rockdem/lab/ucs.hpp"
#include "rockdem/measure/gauges.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>

namespace rockdem::lab {

/// @brief Format of the `controller` section: 2, with control::rollback's sums of its response
/// (response_memory); a file of version 1 (without them) is refused by name, whatever the
/// controller.
inline constexpr std::uint32_t controller_section_version = 2;

/// @brief Format of the `rig` section: 2, with the rig's log of the accepted control intervals
/// (rig::interval_log); a file of version 1 (without it) is refused by name.
inline constexpr std::uint32_t rig_section_version = 2;

/// @brief Add a compression run to a run checkpoint: the simulation (sections `state` and
/// `time_step`, io::add_simulation), the rig, the controller's state and `run`. Call it where
/// run_compression calls `between`.
template <class M, class Controller>
void add_compression(io::run_checkpoint& c, const compression_test<M>& t,
                     const Controller& controller, const compression_run& run) {
  const auto fields = [](const auto& value, std::string_view name) {
    io::section_writer w;
    w(value, name);
    return std::move(w).bytes();
  };
  io::add_simulation(c, t.sim);
  c.add("rig", rig_section_version, fields(t.rig, "rig"));
  c.add("controller", controller_section_version, fields(controller, "controller"));
  c.add("compression_run", 1, fields(run, "compression_run"));
}

/// @brief Restore a compression run saved by add_compression into `t`, `controller` and `run`,
/// which must be built and set as for the saved run (same specimen, laws, settings and
/// controller settings); run_compression then goes on as if the run had not stopped. Nothing is
/// changed unless every section reads back and agrees with the test.
/// @throws io_error naming the checkpoint and the section.
template <class M, class Controller>
void load_compression(const io::run_checkpoint& c, compression_test<M>& t, Controller& controller,
                      compression_run& run) {
  io::saved_simulation<M> sim = io::read_simulation<M>(c);
  if (!(sim.st.particles.r == t.sim.st.particles.r))
    c.fail("written for another specimen (" + std::to_string(sim.st.particles.size()) +
           " particles, this test has " + std::to_string(t.sim.st.particles.size()) +
           (sim.st.particles.size() == t.sim.st.particles.size() ? ", other radii)" : ")"));
  lab::rig<M> rig;
  {
    io::section_reader in(c, "rig", rig_section_version);
    in(rig, "rig");
    in.finish();
    const std::size_t n = sim.st.particles.size();
    bool gauges_ok = true;
    const auto check = [&](const measure::region_gauges& g) {
      for (const auto* q : {&g.axial, &g.radial})
        gauges_ok =
            gauges_ok && q->lo < n && q->hi < n && (q->axis == 0 || q->axis == 1) && q->span0 > 0;
    };
    check(rig.gauges);
    if (rig.local)
      for (const auto& g : rig.local_gauges) check(g);
    if (!gauges_ok || rig.top >= sim.st.walls.size() || rig.bottom >= sim.st.walls.size() ||
        rig.record_every == 0 || rig.curve.empty() ||
        (rig.local && rig.local_axial.size() != rig.curve.size()))
      in.fail("inconsistent rig (gauges, platens, record interval or curve)");
    std::uint64_t previous = 0;
    for (const auto& k : rig.interval_log) {
      if (k.end_step < previous || k.end_step > sim.st.step || k.out_of_tolerance > 1)
        in.fail("inconsistent rig (interval log)");
      previous = k.end_step;
    }
  }
  Controller ctl = controller;
  {
    io::section_reader in(c, "controller", controller_section_version);
    in(ctl, "controller");
    in.finish();
  }
  compression_run saved;
  {
    io::section_reader in(c, "compression_run", 1);
    in(saved, "compression_run");
    in.finish();
  }
  t.sim.st = std::move(sim.st);
  t.sim.work.forget_state();  // another state: the next step examines it afresh
  t.sim.dt = sim.dt;
  t.sim.skin = sim.skin;
  t.rig = std::move(rig);
  controller = std::move(ctl);
  run = saved;
}

}  // namespace rockdem::lab
