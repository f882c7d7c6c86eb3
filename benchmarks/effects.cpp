// What an effect costs when a scene leaves it out: the same paper-size packing stepped with the
// paper's full model and with models that drop bonds, friction (and with it rotation), damping
// or the crack log. Counters: ns per particle-step and the bytes per particle of the state and
// scratch the scene actually holds (memory_of, sim/memory.hpp).

#include <rockdem/lab/ucs.hpp>
#include <rockdem/rockdem.hpp>

#include <benchmark/benchmark.h>

namespace {

using namespace rockdem;

const specimen::packing& paper_packing() {
  static const specimen::packing pk = lab::pack_rectangle(lab::specimen_options{}).packing;
  return pk;
}

template <class M>
void scene(benchmark::State& state) {
  auto t =
      lab::make_compression_test<M>(paper_packing(), 0.051, 0.143, {}, settings{}, {}, 1u << 30);
  t.rig.set_platen_velocity(t.sim, 0.1);
  for (auto _ : state) step(t.sim);
  const double n = static_cast<double>(t.sim.st.particles.size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * n));
  state.counters["particles"] = n;
  state.counters["bonds"] = static_cast<double>(t.sim.st.bonds.size());
  state.counters["contacts"] = static_cast<double>(t.sim.st.contacts.size());
  state.counters["rotational"] = M::rotational;
  state.counters["bytes_per_particle"] = static_cast<double>(memory_of(t.sim).total()) /
                                         static_cast<double>(t.sim.st.particles.size());
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(n * static_cast<double>(state.iterations()) * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

using full = paper_model;
using no_crack_log = model<bond::timoshenko_beam, contact::hertz_line<>,
                           damping::critical_viscous<>, integrate::leapfrog, observe::no_crack_log>;
using no_damping = model<bond::timoshenko_beam, contact::hertz_line<>, damping::none>;
using no_contacts = model<bond::timoshenko_beam, contact::none>;
using bonds_only_lean = model<bond::timoshenko_beam, contact::none, damping::none,
                              integrate::leapfrog, observe::no_crack_log>;
using granular = model<bond::none, contact::hertz_line<>>;
using granular_frictionless =
    model<bond::none, contact::hertz_line<contact::frictionless>>;  // no rotation at all
using granular_frictionless_undamped =
    model<bond::none, contact::hertz_line<contact::frictionless>, damping::none>;

BENCHMARK(scene<full>)->Name("Effects/full_paper_model")->Unit(benchmark::kMicrosecond);
BENCHMARK(scene<no_crack_log>)->Name("Effects/no_crack_log")->Unit(benchmark::kMicrosecond);
BENCHMARK(scene<no_damping>)->Name("Effects/no_damping")->Unit(benchmark::kMicrosecond);
BENCHMARK(scene<no_contacts>)->Name("Effects/no_contacts")->Unit(benchmark::kMicrosecond);
BENCHMARK(scene<bonds_only_lean>)
    ->Name("Effects/bonds_no_contacts_damping_log")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(scene<granular>)->Name("Effects/no_bonds")->Unit(benchmark::kMicrosecond);
BENCHMARK(scene<granular_frictionless>)
    ->Name("Effects/no_bonds_no_friction_no_rotation")
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(scene<granular_frictionless_undamped>)
    ->Name("Effects/no_bonds_friction_rotation_damping")
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
