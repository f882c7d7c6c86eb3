// Compile-time tests of the policy concepts (shape, bond, contact, damping, integrate), both ways:
// every shipped model satisfies its concept, and near misses (one member missing or of the wrong
// type) do not; a contact law without energy accounting is a ContactLaw, not an
// AuditedContactLaw. Then the zero-cost promises: a frictionless, bondless scene stores no
// tangential history, no bond list and no rotational state. The static_asserts fail the build; the
// test case repeats the layout facts at run time so that ctest reports them.
#include <rockdem/rockdem.hpp>

#include <doctest/doctest.h>

#include <cstddef>
#include <optional>
#include <type_traits>

// A named namespace: the probe types' members are never used, and at namespace scope with
// external linkage no compiler warns about that.
namespace rockdem_concept_probes {

using namespace rockdem;

// --- Shape -----------------------------------------------------------------------------------
static_assert(shape::Shape<shape::disk>);
static_assert(!shape::Shape<int>);
struct shape_no_inertia {
  static constexpr int dimension = 2;
  static double mass(double, double) { return 1; }
};
struct shape_float_mass {
  static constexpr int dimension = 2;
  static float mass(double, double) { return 1; }
  static double inertia(double, double) { return 1; }
};
struct shape_no_dimension {
  static double mass(double, double) { return 1; }
  static double inertia(double, double) { return 1; }
};
static_assert(!shape::Shape<shape_no_inertia>);
static_assert(!shape::Shape<shape_float_mass>);
static_assert(!shape::Shape<shape_no_dimension>);
// A shape of a dimension the engine does not step is a Shape, but model<> refuses it.
struct shape_sphere {
  static constexpr int dimension = 3;
  static double mass(double rho, double r) {
    return rho * 4.0 / 3.0 * 3.14159265358979 * r * r * r;
  }
  static double inertia(double m, double r) { return 0.4 * m * r * r; }
};
static_assert(shape::Shape<shape_sphere>);
template <class S>
concept model_takes = requires {
  typename model<bond::timoshenko_beam, contact::hertz_line<>, damping::critical_viscous<>,
                 integrate::leapfrog, observe::crack_log, S>;
};
static_assert(model_takes<shape::disk>);
static_assert(!model_takes<shape_sphere>);

// --- BondLaw ---------------------------------------------------------------------------------
static_assert(bond::BondLaw<bond::timoshenko_beam>);
static_assert(bond::BondLaw<bond::none>);
static_assert(!bond::BondLaw<int>);
static_assert(!bond::BondLaw<contact::hertz_line<>>);  // a contact law is not a bond law
// A complete bond law, then variants that each break one requirement.
struct bond_ok {
  static constexpr bool has_bonds = true;
  static constexpr bool uses_rotation = false;
  struct state_type {};
  void validate() const {}
  state_type make_state(double, double, double) const { return {}; }
  bond::force update(state_type&, const bond::kinematics&, double) const { return {}; }
  std::optional<bond::crack> check_failure(const state_type&, const bond::force&) const {
    return std::nullopt;
  }
  double normal_stiffness(const state_type&) const { return 0; }
  double shear_stiffness(const state_type&) const { return 0; }
  double rotational_stiffness(const state_type&) const { return 0; }
  double strain_energy(const state_type&, double) const { return 0; }
};
static_assert(bond::BondLaw<bond_ok>);
struct bond_update_returns_double : bond_ok {
  double update(state_type&, const bond::kinematics&, double) const { return 0; }
};
struct bond_failure_returns_bool : bond_ok {
  bool check_failure(const state_type&, const bond::force&) const { return false; }
};
struct bond_state_mismatch : bond_ok {
  int make_state(double, double, double) const { return 0; }
};
struct bond_no_flags {
  struct state_type {};
  void validate() const {}
  state_type make_state(double, double, double) const { return {}; }
  bond::force update(state_type&, const bond::kinematics&, double) const { return {}; }
  std::optional<bond::crack> check_failure(const state_type&, const bond::force&) const {
    return std::nullopt;
  }
  double normal_stiffness(const state_type&) const { return 0; }
  double shear_stiffness(const state_type&) const { return 0; }
  double rotational_stiffness(const state_type&) const { return 0; }
  double strain_energy(const state_type&, double) const { return 0; }
};
static_assert(!bond::BondLaw<bond_update_returns_double>);
static_assert(!bond::BondLaw<bond_failure_returns_bool>);
static_assert(!bond::BondLaw<bond_state_mismatch>);
static_assert(!bond::BondLaw<bond_no_flags>);
static_assert(bond::BondLaw<bond::parallel_bond>);

// --- LaneBondLaw, TotalFormBondLaw: the optional refinements ----------------------------------
static_assert(bond::LaneBondLaw<bond::timoshenko_beam, double>);
static_assert(bond::LaneBondLaw<bond::parallel_bond, double>);
static_assert(!bond::LaneBondLaw<bond::none, double>);
static_assert(!bond::LaneBondLaw<bond_ok, double>);  // a plain BondLaw runs bond by bond
static_assert(bond::TotalFormBondLaw<bond::timoshenko_beam>);
static_assert(bond::TotalFormBondLaw<bond::parallel_bond>);
static_assert(!bond::TotalFormBondLaw<bond::none>);
static_assert(!bond::TotalFormBondLaw<bond_ok>);
#if defined(__GNUC__)
using lane_v2 = double __attribute__((vector_size(2 * sizeof(double))));
static_assert(bond::LaneBondLaw<bond::timoshenko_beam, lane_v2>);
static_assert(bond::LaneBondLaw<bond::parallel_bond, lane_v2>);
#endif
// Near misses: the paper's bond with one lane member hidden or retyped.
struct lanes_no_store : bond::timoshenko_beam {
  template <class T, std::size_t W>
  static void store(state_type* const (&)[W], int) {}
};
struct lanes_breakage_without_load : bond::timoshenko_beam {
  template <class T, class Mask>
  void fails_lanes(const lanes<T>&, const T&, Mask&) const {}
};
struct total_form_no_setter : bond::timoshenko_beam {
  void set_shear_and_moment() const {}
};
static_assert(!bond::LaneBondLaw<lanes_no_store, double>);
static_assert(!bond::LaneBondLaw<lanes_breakage_without_load, double>);
static_assert(!bond::TotalFormBondLaw<total_form_no_setter>);

// --- ContactLaw ------------------------------------------------------------------------------
static_assert(contact::ContactLaw<contact::hertz_line<contact::coulomb>>);
static_assert(contact::ContactLaw<contact::hertz_line<contact::frictionless>>);
static_assert(contact::ContactLaw<contact::linear_spring<contact::coulomb>>);
static_assert(contact::ContactLaw<contact::linear_spring<contact::frictionless>>);
static_assert(contact::ContactLaw<contact::none>);
static_assert(!contact::ContactLaw<int>);
static_assert(!contact::ContactLaw<bond::timoshenko_beam>);  // a bond law is not a contact law
// Near misses: derived from a real law, with one member hidden or retyped.
struct contact_update_returns_double : contact::linear_spring<> {
  double update(state_type&, double, double, double) const { return 0; }
};
struct contact_energy_returns_void : contact::linear_spring<> {
  void strain_energy(const state_type&, double) const {}
};
struct contact_no_wall_state {
  struct state_type {};
  static constexpr bool has_contacts = true;
  static constexpr bool uses_rotation = false;
  void validate() const {}
  state_type make_state(double, double) const { return {}; }
};
static_assert(!contact::ContactLaw<contact_update_returns_double>);
static_assert(!contact::ContactLaw<contact_energy_returns_void>);
static_assert(!contact::ContactLaw<contact_no_wall_state>);

// --- AuditedContactLaw: the energy accounting observe::energy_audit requires ------------------
static_assert(contact::AuditedContactLaw<contact::hertz_line<contact::coulomb>>);
static_assert(contact::AuditedContactLaw<contact::hertz_line<contact::frictionless>>);
static_assert(contact::AuditedContactLaw<contact::linear_spring<contact::coulomb>>);
static_assert(contact::AuditedContactLaw<contact::linear_spring<contact::frictionless>>);
static_assert(contact::AuditedContactLaw<contact::none>);
static_assert(!contact::AuditedContactLaw<int>);
// A complete contact law written from ContactLaw alone: the engine runs it (a model takes it),
// the audit does not (its static_assert names AuditedContactLaw).
struct contact_plain {
  static constexpr bool has_contacts = true;
  static constexpr bool uses_rotation = true;
  struct state_type {
    double us = 0;
  };
  using wall_state_type = state_type;
  void validate() const {}
  state_type make_state(double, double) const { return {}; }
  state_type make_wall_state(double, const boundary::platen&) const { return {}; }
  contact::force update(state_type&, double, double, double) const { return {}; }
  contact::force update_wall(state_type&, const boundary::platen&, double, double, double) const {
    return {};
  }
  void reset(state_type&) const {}
  void reset_wall(state_type&) const {}
  double tangent_stiffness(const state_type&, double) const { return 0; }
  double wall_tangent_stiffness(const state_type&, double) const { return 0; }
  double strain_energy(const state_type&, double) const { return 0; }
  double wall_strain_energy(const state_type&, double) const { return 0; }
};
static_assert(contact::ContactLaw<contact_plain>);
static_assert(!contact::AuditedContactLaw<contact_plain>);
template <class C>
concept contact_model_takes = requires {
  typename model<bond::none, C, damping::none>;
};
static_assert(contact_model_takes<contact_plain>);
// Near misses: the accounting of a real law with one member retyped or hidden.
struct contact_work_returns_double : contact::linear_spring<> {
  double tangential_work(const state_type&, const contact::force&, const state_type&,
                         const contact::force&, double, double) const {
    return 0;
  }
};
struct contact_no_wall_opening : contact::hertz_line<> {
  void wall_opening_energy() const = delete;
};
struct contact_no_tangential_force : contact::hertz_line<> {
  void tangential_force() const = delete;
};
static_assert(!contact::AuditedContactLaw<contact_work_returns_double>);
static_assert(!contact::AuditedContactLaw<contact_no_wall_opening>);
static_assert(!contact::AuditedContactLaw<contact_no_tangential_force>);

// --- Damper ----------------------------------------------------------------------------------
static_assert(damping::Damper<damping::critical_viscous<damping::semi_implicit>>);
static_assert(damping::Damper<damping::critical_viscous<damping::explicit_forward>>);
static_assert(damping::Damper<damping::local_cundall>);
static_assert(damping::Damper<damping::none>);
static_assert(!damping::Damper<int>);
struct damper_no_local_factor {
  static constexpr bool viscous = true, local = false, implicit = false;
  void validate() const {}
  double coefficient(double, double) const { return 0; }
};
struct damper_coefficient_returns_int {
  static constexpr bool viscous = true, local = false, implicit = false;
  void validate() const {}
  int coefficient(double, double) const { return 0; }
  double local_factor() const { return 0; }
};
struct damper_no_flags {
  void validate() const {}
  double coefficient(double, double) const { return 0; }
  double local_factor() const { return 0; }
};
static_assert(!damping::Damper<damper_no_local_factor>);
static_assert(!damping::Damper<damper_coefficient_returns_int>);
static_assert(!damping::Damper<damper_no_flags>);

// --- Integrator ------------------------------------------------------------------------------
static_assert(integrate::Integrator<integrate::leapfrog>);
static_assert(!integrate::Integrator<int>);
struct integrator_no_name {
  static constexpr int order = 2;
};
struct integrator_no_order {
  static constexpr const char* name = "x";
};
static_assert(!integrate::Integrator<integrator_no_name>);
static_assert(!integrate::Integrator<integrator_no_order>);
// order and name alone are not an integrator: the step calls advance.
struct integrator_no_advance {
  static constexpr int order = 2;
  static constexpr const char* name = "x";
};
static_assert(!integrate::Integrator<integrator_no_advance>);
// The whole update alone is an integrator, without the threaded step's range refinement.
struct integrator_whole_only : integrator_no_advance {
  template <bool Rot, bool Implicit>
  static integrate::update_report advance(particle_store<Rot>&, loads<Rot, Implicit>&, double,
                                          double) {
    return {};
  }
};
static_assert(integrate::Integrator<integrator_whole_only>);
static_assert(!integrate::RangeIntegrator<integrator_whole_only, true, false>);
static_assert(integrate::LaneIntegrator<integrate::leapfrog, true, false>);

// --- zero-cost layouts -----------------------------------------------------------------------
using granular = model<bond::none, contact::hertz_line<contact::frictionless>, damping::none>;
static_assert(!granular::rotational);
static_assert(!granular::has_bonds && granular::has_contacts && !granular::tangential);
static_assert(sizeof(contact_record<granular>) == 2 * sizeof(index_t) + sizeof(double));
static_assert(std::is_empty_v<decltype(state<granular>::bonds)>);
static_assert(sizeof(particle_store<false>) < sizeof(particle_store<true>));
static_assert(std::is_same_v<decltype(state<granular>::particles), particle_store<false>>);
static_assert(std::is_empty_v<rotation_fields<false>>);
// Friction adds exactly its tangential spring force to a contact.
using frictional = model<bond::none, contact::hertz_line<contact::coulomb>, damping::none>;
static_assert(frictional::rotational);
static_assert(sizeof(contact_record<frictional>) == 2 * sizeof(index_t) + 2 * sizeof(double));
// Bond records carry dashpots only with a viscous damper (eq 6-7).
using beam_undamped = model<bond::timoshenko_beam, contact::none, damping::none>;
static_assert(sizeof(bond_record<beam_undamped>) ==
              2 * sizeof(index_t) + sizeof(bond::timoshenko_beam::state_type));
static_assert(sizeof(bond_record<paper_model>) ==
              sizeof(bond_record<beam_undamped>) + 2 * sizeof(float));
// The paper's bond: d0, fs, m (double) and kn, D (float); with its dashpots 48 bytes.
static_assert(sizeof(bond::timoshenko_beam::state_type) == 32);
static_assert(sizeof(bond_record<paper_model>) == 48);
// A bond-only scene has no contact lists.
static_assert(std::is_empty_v<decltype(state<beam_undamped>::contacts)>);
static_assert(std::is_empty_v<decltype(state<beam_undamped>::wall_contacts)>);
// The paper's model has every effect.
static_assert(paper_model::rotational && paper_model::has_bonds && paper_model::has_contacts &&
              paper_model::tangential && paper_model::implicit_damping);
static_assert(!model<bond::timoshenko_beam, contact::hertz_line<>,
                     damping::critical_viscous<damping::explicit_forward>>::implicit_damping);

// --- the space: the stores take their types from the shape's dimension (core/space.hpp) ------
static_assert(std::is_same_v<paper_model::space, space<2>>);
static_assert(
    std::is_same_v<decltype(state<paper_model>::particles), particle_store<true, space<2>>>);
static_assert(std::is_same_v<decltype(simulation<paper_model>{}.work.load.block)::value_type,
                             space<2>::block>);
static_assert(supported_dimension<2> && !supported_dimension<3>);
// A space the engine does not step, written here: the particle store and the loads take its
// vector, spin and block types (exercised at run time below).
struct probe_block3 {
  double trace = 0;
  template <bool Rotational>
  void add(double c, const Eigen::Vector3d& gt, const Eigen::Vector3d& gr) {
    trace += c * gt.squaredNorm() + (Rotational ? c * gr.squaredNorm() : 0.0);
  }
};
struct probe_space3 {
  static constexpr int dimension = 3;
  using vector = Eigen::Vector3d;
  using angle = Eigen::Vector3d;  // a rotation vector
  using spin = Eigen::Vector3d;
  using block = probe_block3;
};
static_assert(
    std::is_same_v<decltype(particle_store<true, probe_space3>::x)::value_type, Eigen::Vector3d>);
static_assert(std::is_same_v<decltype(particle_store<true, probe_space3>::rot.omega)::value_type,
                             Eigen::Vector3d>);

}  // namespace rockdem_concept_probes

using namespace rockdem_concept_probes;

TEST_CASE("zero-cost layouts of a frictionless, bondless scene") {
  CHECK(sizeof(contact_record<granular>) == 2 * sizeof(index_t) + sizeof(double));
  CHECK(std::is_empty_v<decltype(state<granular>::bonds)>);
  CHECK_FALSE(granular::rotational);
  CHECK(sizeof(particle_store<false>) < sizeof(particle_store<true>));
  MESSAGE("sizeof contact_record: frictionless "
          << sizeof(contact_record<granular>) << ", Coulomb " << sizeof(contact_record<frictional>)
          << "; particle_store<false> " << sizeof(particle_store<false>) << ", <true> "
          << sizeof(particle_store<true>));
}

TEST_CASE("the particle store and the loads take their types from the space") {
  loads<true, true, probe_space3> l;
  l.reset(3);
  CHECK(l.f[2] == Eigen::Vector3d::Zero());
  CHECK(l.torque[2] == Eigen::Vector3d::Zero());
  l.add(1, 2.0, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0.5));
  CHECK(l.f[1] == Eigen::Vector3d(2, 0, 0));
  CHECK(l.torque[1] == Eigen::Vector3d(0, 0, 1));
  l.add_block(1, 3.0, Eigen::Vector3d(1, 2, 0), Eigen::Vector3d(0, 0, 1));
  CHECK(l.block[1].trace == doctest::Approx(3.0 * 5 + 3.0 * 1));
  l.zero(0, 3);
  CHECK(l.f[1] == Eigen::Vector3d::Zero());
  CHECK(l.block[1].trace == 0.0);
  particle_store<false, probe_space3> p;
  p.x.assign(2, Eigen::Vector3d(1, 2, 3));
  CHECK(p.omega(0) == Eigen::Vector3d::Zero());
  // The plane's loads: a block from a dashpot along (g_t, g_r), in float.
  loads<true, true> q;
  q.reset(1);
  q.add_block(0, 2.0, vec2(1, 2), -0.5);
  CHECK(q.block[0].xx == 2.0f);
  CHECK(q.block[0].xy == 4.0f);
  CHECK(q.block[0].yy == 8.0f);
  CHECK(q.block[0].xw == -1.0f);
  CHECK(q.block[0].yw == -2.0f);
  CHECK(q.block[0].ww == 0.5f);
}
