#pragma once
/// @file
/// @brief The simulation: its laws (immutable), its state (everything a restart needs) and its
/// scratch (rebuilt every step). Stepping, time-step selection and measurement are free functions
/// in other headers; nothing here does I/O.

#include "rockdem/bond/crack.hpp"
#include "rockdem/boundary/platen.hpp"
#include "rockdem/core/error.hpp"
#include "rockdem/core/particles.hpp"
#include "rockdem/neighbor/pairs.hpp"
#include "rockdem/sim/model.hpp"
#include "rockdem/sim/parallel.hpp"

#include <array>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

namespace rockdem {

/// @brief Dashpot coefficients of one bond (eq 6-7), stored only with a viscous damper; constants,
/// so float (relative rounding 6e-8) keeps the paper's bond record at 48 bytes.
template <bool Viscous>
struct bond_dashpots {
  float cn = 0, cs = 0;
  bool operator==(const bond_dashpots&) const = default;
};
template <>
struct bond_dashpots<false> {
  bool operator==(const bond_dashpots&) const = default;
};

/// @brief One intact bond: its particles, its law's state, its dashpots. Broken bonds are removed
/// from the list (order kept), so the bond loop only sees live bonds.
template <class M>
struct bond_record {
  index_t a, b;
  typename M::bond_law::state_type s;
  [[no_unique_address]] bond_dashpots<M::damper::viscous> c;
};

/// @brief One candidate contact pair (within the Verlet skin, not bonded), sorted by (a, b).
template <class M>
struct contact_record {
  index_t a, b;
  typename M::contact_law::state_type s;
};

/// @brief One particle within reach of a platen.
template <class M>
struct wall_contact_record {
  index_t wall, p;
  typename M::contact_law::wall_state_type s;
};

struct empty_list {
  bool empty() const { return true; }
  static constexpr std::size_t size() { return 0; }
};

/// @brief Everything that defines where a run is: restoring a copy of it and stepping on
/// reproduces the original run bit for bit (the radial-strain controller rolls back on this).
template <class M>
struct state {
  particle_store<M::rotational, typename M::space> particles;
  [[no_unique_address]] std::conditional_t<M::has_bonds, std::vector<bond_record<M>>, empty_list>
      bonds;
  [[no_unique_address]] std::conditional_t<M::has_contacts, std::vector<contact_record<M>>,
                                           empty_list>
      contacts;
  [[no_unique_address]] std::conditional_t<M::has_contacts, std::vector<wall_contact_record<M>>,
                                           empty_list>
      wall_contacts;
  std::vector<boundary::basic_platen<typename M::space::vector>> walls;
  [[no_unique_address]] typename M::log_type log;
  std::vector<typename M::space::vector> x_at_rebuild;     ///< positions at the last rebuild
  std::vector<typename M::space::vector> wall_at_rebuild;  ///< platen points at the last rebuild
  double time = 0;                                         ///< s
  std::uint64_t step = 0;
  std::uint64_t rebuilds = 0;
  std::uint64_t broken = 0;  ///< bonds broken so far
};

/// @brief Scratch reused every step; never part of a snapshot.
template <class M>
struct scratch {
  loads<M::rotational, M::implicit_damping, typename M::space> load;
  typename neighbor::grid_of<typename M::space>::type cells;  ///< the space's neighbour grid
  neighbor::exclusion excluded;
  neighbor::pair_list pairs;
  neighbor::pair_list broken;  ///< bonds broken in this step
  /// What the platen's reaction needs of one wall contact in this step (wall_reactions).
  struct wall_term {
    using vector = typename M::space::vector;
    vector spring = zero_of<vector>();  ///< spring force on the particle, N/m
    vector normal = zero_of<vector>();  ///< the surface's normal at the contact
    double cn = 0, cs = 0, lever = 0;   ///< dashpot coefficients, contact lever
    bool touching = false;
  };
  std::vector<wall_term> wall;       ///< one per wall contact, in the wall-contact list's order
  std::vector<std::size_t> wall_at;  ///< first wall contact of each (wall, chunk)
  // Threads and the chunk plan (sim/parallel.hpp).
  parallel::pool_handle pool;
  std::vector<std::size_t> bond_at, contact_at;  ///< first bond / contact of each chunk
  /// What a list's chunk offsets (bond_at, contact_at, wall_at) were found for: the plan, the
  /// list's length, the rebuild count and the step. The next step keeps them without reading
  /// the list (prepare_chunks): with several threads, reading records that another core has
  /// just written costs that core a miss when it writes them again.
  struct offsets_key {
    std::size_t n = 0, size = 0, length = ~std::size_t{0};
    std::uint64_t rebuilds = ~std::uint64_t{0}, step = ~std::uint64_t{0};
    /// @brief Whether offsets found for `*this` still hold for `now` (a step later at most).
    bool holds_for(const offsets_key& now) const {
      return n == now.n && size == now.size && length == now.length && rebuilds == now.rebuilds &&
             (step == now.step || step + 1 == now.step);
    }
  } bond_at_key, contact_at_key, wall_at_key;
  std::vector<std::vector<bond::crack>> chunk_cracks;
  std::vector<std::vector<std::size_t>> deferred_bonds, deferred_contacts;
  /// Measured time of each chunk's loads in the step's last passes, ns (smoothed), with more
  /// than two threads: the weights that split a colour between the threads. Who computes a
  /// chunk never changes the result, so timing it cannot either.
  std::vector<double> chunk_ns;
  std::uint64_t checked_step = ~std::uint64_t{0};  ///< step whose list order was last verified
  // The one-pass schedule of several threads (sim/schedule.hpp, detail::one_pass_step).
  parallel::chunk_stamps stamps;  ///< when each chunk was last done
  /// Work per second of each thread in its region at the last steps (chunk weights per ns,
  /// smoothed): the next step's split. Timing cannot change a result.
  std::array<double, parallel::max_pass_threads> thread_rate{};
  unsigned rate_threads = 0;         ///< the thread count thread_rate was measured with
  std::uint64_t one_pass_steps = 0;  ///< steps taken in one pass so far (a diagnostic)
  /// Whether every pair lies within its chunk's colour (none would be deferred), and the plan,
  /// list sizes, rebuild and step it was found for.
  struct reach_check {
    bool ok = false;
    std::size_t size = 0, n = 0, bonds = ~std::size_t{0}, contacts = ~std::size_t{0};
    std::uint64_t rebuilds = ~std::uint64_t{0}, step = ~std::uint64_t{0};
  } reach;
  /// The largest squared move of a particle since the last rebuild, found by the step right
  /// after the integrator moved the particles (each thread its own): the next step's skin check
  /// (needs_rebuild) then skips its own pass. Keyed by the rebuild count and the step it holds
  /// for; `restore` clears it (forget_state). Code that moves particles between steps by hand
  /// must clear it too (`sim.work.drift = {}`).
  struct drift_check {
    double d2 = 0;
    std::uint64_t rebuilds = ~std::uint64_t{0}, step = ~std::uint64_t{0};
  } drift;
  /// The candidate contacts' clearance at the last rebuild, one byte each in the list's order:
  /// gap = d - (ra + rb) in whole units of `unit` (skin / 254, rounded down), 0 for a pair that
  /// touched then or whose history was not at rest. No pair comes closer than its gap minus
  /// twice the largest move of a particle since the rebuild (`moved`, the largest over every
  /// pass so far), so a pair with gap > 2 moved cannot touch and its history is still at rest:
  /// the contact pass skips it without reading its record (contact_range). Valid while
  /// `rebuilds` is the state's rebuild count and the list keeps its length. The rule: gap_unit,
  /// gap_units, gap_limit, gap_may_touch (sim/neighbors.hpp).
  struct gap_filter {
    std::vector<std::uint8_t> gap;
    double unit = 0;           ///< m per gap unit
    double moved = 0;          ///< largest move since the rebuild over the passes so far, m
    std::uint8_t limit = 255;  ///< this pass tests the pairs with gap <= limit
    std::uint64_t rebuilds = ~std::uint64_t{0};
    bool valid(std::size_t candidates, std::uint64_t rebuild_count) const {
      return rebuilds == rebuild_count && gap.size() == candidates;
    }
  } gaps;

  /// @brief Forget what was found about the state's lists and positions (the order check, the
  /// pairs' reach, the chunk offsets, the swept move, the contact gaps): for a state put in place
  /// from elsewhere (restore, the checkpoint loaders), which the next step then examines afresh.
  void forget_state() {
    checked_step = ~std::uint64_t{0};
    reach = {};
    bond_at_key = contact_at_key = wall_at_key = {};
    drift = {};
    gaps.rebuilds = ~std::uint64_t{0};
  }
};

/// @brief The laws of a scene, as values.
template <class M>
struct laws {
  typename M::bond_law bond{};
  typename M::contact_law contact{};
  typename M::damper damper{};
};

/// @brief Numerical settings of a scene.
struct settings {
  double density = 2742.0;          ///< particle density, kg/m^3 (Table 2)
  double time_step = 0.0;           ///< s; 0 = time_step_fraction * the computed stable bound
  double time_step_fraction = 0.8;  ///< fraction of the stable bound used when time_step = 0
  double skin = 0.0;                ///< Verlet skin, m; 0 = 0.2 * mean radius
  bool check_time_step = true;      ///< refuse a time step above the stable bound
  double max_relative_move = 0.05;  ///< instability: a particle moving this many radii in a step
  /// Worker threads of the step (1 = the calling thread only). Results do not depend on it: the
  /// same run with any thread count is bit-identical.
  unsigned threads = 1;
  /// With several threads, take each step in one pass of the threads where that applies (no join
  /// between the colours and the integrator: sim/schedule.hpp, detail::one_pass_step); false:
  /// always the phased schedule. The same results either way; a switch for comparing the two.
  bool one_pass = true;
  /// Run the bond loop and the leapfrog's implicit update on AVX2, 4 bonds or particles a group,
  /// where the processor has it and the build has not enabled AVX itself (GCC on x86-64:
  /// sim/bond_loop.inl, integrate/leapfrog_group.inl); false: the build's own 2 lanes. The same
  /// results either way (no fused multiply-adds); a switch for comparing the two.
  bool wide_lanes = true;
  /// Run the bond pass on the space's fused kernel where it has one (the plane's:
  /// sim/bond_loop.inl, with its SIMD groups); false: the Jacobian-form kernel written for any
  /// space from its pair frames alone (sim/kernels.hpp, detail::bond_range_jacobian), which a space
  /// without a fused kernel runs. The same physics to rounding, not the same bits (the fused kernel
  /// sums the terms in another order): a switch for checking the one against the other.
  bool fused_bond_kernel = true;

  void validate() const {
    require_positive("density", density);
    require_non_negative("time_step", time_step);
    require_open("time_step_fraction", time_step_fraction, 0.0, 1.0 + 1e-12);
    require_non_negative("skin", skin);
    require_open("max_relative_move", max_relative_move, 0.0, 1.0 + 1e-12);
    require_closed("threads", threads, 1, 256);
  }
};

/// @brief A simulation of model M: laws and settings, the state, and scratch.
template <class M>
struct simulation {
  using model_type = M;
  laws<M> law;
  settings config;
  double dt = 0;    ///< time step in use, s
  double skin = 0;  ///< Verlet skin in use, m
  /// Particles per chunk of the threaded step (sim/parallel.hpp), chosen by make_simulation
  /// from the bonds; 0: parallel::default_chunk_size. Fixes the order of the force sums, so the
  /// results depend on it but not on the thread count.
  std::size_t chunk = 0;
  state<M> st;
  scratch<M> work;
};

/// @brief Input geometry: disks and the pairs to bond (usually every touching pair).
struct specimen_input {
  std::vector<double> x, y, r;  ///< m
  std::vector<std::pair<index_t, index_t>> bonds;
};

}  // namespace rockdem
