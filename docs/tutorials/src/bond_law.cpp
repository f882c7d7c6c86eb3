// docs/tutorials/bond-law.md: the linear bond of linear_bond.hpp in the paper's engine, beside
// the paper's Timoshenko bond, on the same small specimen under axial strain control: both
// print UCS, E, nu and the class.

#include <rockdem/control/axial_strain.hpp>
#include <rockdem/lab/paper_parameters.hpp>
#include <rockdem/lab/paper_ucs.hpp>
#include <rockdem/lab/ucs.hpp>
#include <rockdem/measure/curve.hpp>
#include <rockdem/sim/model.hpp>

#include "linear_bond.hpp"

#include <cstdio>

using namespace rockdem;

// [model]
// The paper's model with the bond law swapped: Hertz contacts with Coulomb friction, critical
// viscous damping, leapfrog and the crack log stay the defaults of model<>.
using linear_model = model<tutorial::linear_bond>;
// [model]

// Load `test` under axial strain control until the stress falls below half its peak; print
// what lab::analyse reads off the curve.
template <class M>
void run_and_print(const char* name, lab::compression_test<M>& test) {
  control::axial_strain axial;
  axial.velocity = 0.1;  // m/s
  lab::run_compression(test, axial, lab::stop_options{}, [](const auto&, const auto&) {});
  const lab::ucs_results r = lab::analyse(test.rig.curve);
  std::printf("%-10s UCS %6.1f MPa  E %6.2f GPa  nu %5.3f  %s  cracks %zu tensile, %zu shear\n",
              name, r.ucs / 1e6, r.elastic ? r.elastic->youngs_modulus / 1e9 : 0.0,
              r.elastic ? r.elastic->poissons_ratio : 0.0, measure::to_string(r.behaviour),
              test.sim.st.log.tensile, test.sim.st.log.shear);
}

int main() {
  lab::paper_parameters p;  // Table 2 (Case 1)
  p.particles = 300;
  const lab::specimen_options so = p.make_specimen();
  const lab::packed_specimen pk = lab::pack_rectangle(so);

  // The paper's laws.
  auto paper = lab::make_compression_test<paper_model>(
      pk.packing, so.width, so.height, p.make_laws(), p.make_settings(), p.make_platen());
  run_and_print("timoshenko", paper);

  // [laws]
  // The same contacts and damping, the linear bond with the stiffnesses of a Timoshenko bond
  // between two disks of the middle radius of the specimen (eq 9-11, r_a = r_b = r: D = L = 2 r).
  const laws<paper_model> paper_laws = p.make_laws();
  laws<linear_model> law;
  law.contact = paper_laws.contact;
  law.damper = paper_laws.damper;
  const double r = 0.5 * (pk.r_min + pk.r_max);
  const bond::beam_stiffness k = bond::timoshenko_stiffness(146e9, 0.2, 5.0 / 6.0, r, r);
  law.bond.kn = k.kn;
  law.bond.ks = k.ks;
  law.bond.ktheta = k.ktheta;
  law.bond.tensile_strength = 60e6;  // Table 2: sigma_c
  law.bond.shear_strength = 245e6;   // tau_c
  auto linear = lab::make_compression_test<linear_model>(pk.packing, so.width, so.height, law,
                                                         p.make_settings(), p.make_platen());
  // [laws]
  run_and_print("linear", linear);
  return 0;
}
