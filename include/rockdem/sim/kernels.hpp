#pragma once
/// @file
/// @brief The per-pair force kernels of the step: the bond pass (bond_loop.inl, once per
/// instruction set), the contact pass and the wall pass, and the platens' reactions.

#include "rockdem/core/lanes.hpp"
#include "rockdem/damping/critical_viscous.hpp"
#include "rockdem/sim/neighbors.hpp"
#include "rockdem/sim/pair_kinematics.hpp"
#include "rockdem/sim/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

namespace rockdem {

namespace detail {

/// @brief A dashpot between a and b with coefficient c along Jacobian g, given the current
/// parts wa = g_a . u_a and wb = g_b . u_b of its relative velocity: its force at the current
/// velocities, and with implicit damping its own blocks c g g^T (the integrator takes each
/// particle's own part at the new velocity, integrate/leapfrog.hpp).
template <class M, class Jacobian>
inline void add_dashpot_blocks(scratch<M>& w, index_t a, index_t b, const Jacobian& g, double c) {
  if constexpr (M::implicit_damping) {
    w.load.add_block(a, c, g.ga, g.gra);
    w.load.add_block(b, c, g.gb, g.grb);
  }
}
template <class M, class Jacobian>
inline void add_dashpot(scratch<M>& w, index_t a, index_t b, const Jacobian& g, double c, double wa,
                        double wb) {
  auto& l = w.load;
  l.add(a, -c * (wa + wb), g.ga, g.gra);
  l.add(b, -c * (wa + wb), g.gb, g.grb);
  add_dashpot_blocks<M>(w, a, b, g, c);
}

/// @brief A one-sided dashpot between particle p and a platen along Jacobian g (its particle
/// side), the particle's part wp and the platen's part `wwall` of the relative velocity.
template <class M, class Jacobian>
inline void add_wall_dashpot(scratch<M>& w, index_t p, const Jacobian& g, double c, double wp,
                             double wwall) {
  auto& l = w.load;
  l.add(p, -c * (wp + wwall), g.ga, g.gra);
  if constexpr (M::implicit_damping) l.add_block(p, c, g.ga, g.gra);
}

template <class M>
inline double pair_mass_of(const particle_store<M::rotational, typename M::space>& p, index_t a,
                           index_t b) {
  return damping::pair_mass(p.mass(a), p.mass(b));
}

/// @brief What the bond loop stopped at: a bond that is deferred or that breaks (with its
/// kinematics, spring forces and the crack the law's check_failure gave, to which the pass adds
/// time, step, place and particles).
struct bond_event {
  double d = 0, nx = 0, ny = 0;
  bond::force fr;
  bond::crack c;
};

/// @brief A bond's loads on its two particles and, with implicit dashpots, its block c g g^T
/// (the same for both but for the signs of the xw, yw terms), on numbers or on lanes.
template <class T>
struct bond_terms {
  T fax, fay, fbx, fby, ta, tb;
  T bxx, bxy, byy, bxw, byw, bww;
};

/// @brief The loads of one bond (or of W bonds, lane by lane) in frame k from its spring forces
/// (fn, fs, m) and, with a viscous damper, its dashpots cn, cs at the current velocities (eq 6-7),
/// along the bond's Jacobians (sim/pair_kinematics.hpp).
template <bool Viscous, bool Implicit, class T>
[[gnu::always_inline]] inline void bond_loads(const bond_pair<T>& k, const T& fn, const T& fs,
                                              const T& m, const T& cn, const T& cs,
                                              bond_terms<T>& o) {
  const T &nx = k.nx, &ny = k.ny, &h = k.h;
  o = bond_terms<T>{};
  T Fa_n = -fn, Fa_t = -fs, Fb_n = fn, Fb_t = fs;
  o.ta = -h * fs - m;
  o.tb = -h * fs + m;
  if constexpr (Viscous) {
    // With implicit damping the integrator takes each particle's own part at the new velocity
    // through its block.
    const T wn = k.vn, ws = k.sa + k.sb;
    Fa_n += cn * wn;
    Fb_n -= cn * wn;
    Fa_t += cs * ws;
    o.ta += cs * h * ws;
    Fb_t -= cs * ws;
    o.tb += cs * h * ws;
    if constexpr (Implicit) {  // t t^T = [ny^2, -nx ny; -nx ny, nx^2]
      const T nxx = nx * nx, nyy = ny * ny, nxy = nx * ny;
      o.bxx = cn * nxx + cs * nyy;
      o.byy = cn * nyy + cs * nxx;
      o.bxy = (cn - cs) * nxy;
      const T csh = cs * h;
      o.bxw = -csh * ny;
      o.byw = csh * nx;
      o.bww = csh * h;
    }
  }
  o.fax = Fa_n * nx - Fa_t * ny;
  o.fay = Fa_n * ny + Fa_t * nx;
  o.fbx = Fb_n * nx - Fb_t * ny;
  o.fby = Fb_n * ny + Fb_t * nx;
}

/// @brief Add lane i of a bond's terms to its particles a and b. The block is rounded to float
/// once and summed in float (core/particles.hpp).
template <bool Rot, bool Implicit, class T>
[[gnu::always_inline]] inline void scatter_bond(const bond_terms<T>& o, int i, index_t a, index_t b,
                                                vec2* __restrict f, double* __restrict tq,
                                                damping_block* __restrict blk) {
  auto lane = [i](const T& v) -> double {
    if constexpr (std::is_same_v<T, double>)
      return v;
    else
      return v[i];
  };
  if constexpr (Implicit) {
    damping_block& A = blk[a];
    damping_block& B = blk[b];
    const float fxx = static_cast<float>(lane(o.bxx)), fxy = static_cast<float>(lane(o.bxy)),
                fyy = static_cast<float>(lane(o.byy));
    A.xx += fxx, A.xy += fxy, A.yy += fyy;
    B.xx += fxx, B.xy += fxy, B.yy += fyy;
    if constexpr (Rot) {
      const float fxw = static_cast<float>(lane(o.bxw)), fyw = static_cast<float>(lane(o.byw)),
                  fww = static_cast<float>(lane(o.bww));
      A.xw += fxw, A.yw += fyw, A.ww += fww;
      B.xw -= fxw, B.yw -= fyw, B.ww += fww;
    }
  }
  f[a].x() += lane(o.fax);
  f[a].y() += lane(o.fay);
  f[b].x() += lane(o.fbx);
  f[b].y() += lane(o.fby);
  if constexpr (Rot) {
    tq[a] += lane(o.ta);
    tq[b] += lane(o.tb);
  }
}

}  // namespace detail

}  // namespace rockdem

// The bond loop for the build's own target, and where GCC builds for x86-64 without AVX, once
// more for AVX2, picked at run time (bond_loop.inl).
#if defined(__AVX__)
#define ROCKDEM_BOND_LANES 4
#else
#define ROCKDEM_BOND_LANES 2
#endif
#define ROCKDEM_BOND_NS generic
#include "rockdem/sim/bond_loop.inl"

#if defined(ROCKDEM_AVX2_COPIES)
#pragma GCC push_options
#pragma GCC target("avx2")
#define ROCKDEM_BOND_LANES 4
#define ROCKDEM_BOND_NS avx2
#include "rockdem/sim/bond_loop.inl"
#pragma GCC pop_options
#endif

namespace rockdem {

namespace detail {

/// @brief The part g . (u, w) of a particle's velocity u and spin w along one side (gt, gr) of a
/// Jacobian.
template <class Vector, class Spin>
double jacobian_part(const Vector& gt, const Spin& gr, const Vector& u, const Spin& w) {
  return gt.dot(u) + dot_of(gr, w);
}

/// @brief The bond kernel of any space, from its pair frames alone (sim/pair_kinematics.hpp):
/// the frame and the kinematics a law reads (frames::bond_frame, bond_kinematics), the law's
/// update and its breakage test, the spring loads fn g_n + fs g_s + m g_theta and the dashpots
/// along g_n and g_s (eq 6-8), on bonds [first, last), as bond_range does them; a bond whose b is
/// outside [lo, limit) is deferred. It is the contact pass's form: each term s g along its
/// Jacobian, a dashpot's s = -c (g . u) and its blocks c g g^T (add_dashpot), summed per particle
/// before they are added to its load. A space without a fused kernel runs it, and the plane runs it
/// where settings::fused_bond_kernel is false (tests/sim/space_kernels.cpp holds it against the
/// plane's fused kernel).
template <class M>
void bond_range_jacobian(simulation<M>& sim, std::size_t first, std::size_t last, std::size_t limit,
                         std::vector<bond::crack>& cracks, std::vector<std::size_t>& deferred) {
  using frames = frames_of<M>;
  auto& st = sim.st;
  auto& p = st.particles;
  auto& w = sim.work;
  auto& l = w.load;
  const auto& law = sim.law.bond;
  const double dt = st.step == 0 ? 0.0 : sim.dt;  // as in bond_range
  for (std::size_t q = first; q < last; ++q) {
    auto& bd = st.bonds[q];
    const index_t a = bd.a, b = bd.b;
    if (b >= limit) {
      deferred.push_back(q);
      continue;
    }
    const auto wa = p.omega(a), wb = p.omega(b);
    const auto k = frames::bond_frame(p.x[a], p.x[b], p.v[a], p.v[b], wa, wb);
    const bond::kinematics kin = frames::bond_kinematics(k);
    const bond::force fr = law.update(bd.s, kin, dt);
    if (std::optional<bond::crack> c = law.check_failure(std::as_const(bd.s), fr)) [[unlikely]] {
      c->time = st.time;
      c->step = st.step;
      c->position = p.x[a] + (0.5 * kin.distance) * kin.n;
      c->a = a;
      c->b = b;
      cracks.push_back(*c);
      bd.b = bd.a;  // mark, as bond_range does
      continue;
    }
    const auto gn = frames::bond_normal_jacobian(kin.n);
    const auto gs = frames::bond_shear_jacobian(kin.n, kin.distance);
    const auto gr = frames::bond_rotation_jacobian();
    // The bond's load on a and on b: the sum of s g over its terms.
    auto fa = zero_of<decltype(gn.ga)>(), fb = fa;
    auto ta = zero_of<decltype(gn.gra)>(), tb = ta;
    const auto term = [&](const auto& g, double s) {
      fa += s * g.ga;
      ta += s * g.gra;
      fb += s * g.gb;
      tb += s * g.grb;
    };
    term(gn, fr.fn);
    term(gs, fr.fs);
    term(gr, fr.m);
    if constexpr (M::damper::viscous) {
      const auto dashpot = [&](const auto& g, double c) {
        term(g, -c * (jacobian_part(g.ga, g.gra, p.v[a], wa) +
                      jacobian_part(g.gb, g.grb, p.v[b], wb)));
        add_dashpot_blocks<M>(w, a, b, g, c);
      };
      dashpot(gn, bd.c.cn);
      dashpot(gs, bd.c.cs);
    }
    l.add(a, 1.0, fa, ta);
    l.add(b, 1.0, fb, tb);
  }
}

/// @brief The bond kernel on bonds [first, last): eq 1-3 for every intact bond, breakage
/// (section 2.2) in the step where the strength is reached, the bond's loads and dashpots
/// (eq 6-8), by bond_loop. A bond whose a is outside [lo, hi) or whose b is outside [lo, limit)
/// is not computed but appended to `deferred` (it would write outside this chunk's colour).
/// Cracks go to `cracks` in bond order; a broken bond is marked b = a.
template <class M>
void bond_range(simulation<M>& sim, std::size_t first, std::size_t last, std::size_t lo,
                std::size_t hi, std::size_t limit, std::vector<bond::crack>& cracks,
                std::vector<std::size_t>& deferred) {
  if constexpr (M::has_bonds) {
    if constexpr (std::is_same_v<typename M::space, space<2>>) {
      if (!sim.config.fused_bond_kernel) {
        bond_range_jacobian(sim, first, last, limit, cracks, deferred);
        return;
      }
    } else {
      bond_range_jacobian(sim, first, last, limit, cracks, deferred);
      return;
    }
    auto& st = sim.st;
    auto& p = st.particles;
    auto& w = sim.work;
    const auto& law = sim.law.bond;
    // The rate-form springs (eq 2-3) add the motion from x(n-1) to x(n), v(n-1/2) dt. The bonds
    // form at x(0), so at the first step there is no earlier motion to add: the velocities given
    // at the start are v(-1/2) only for the integrator.
    const double dt = st.step == 0 ? 0.0 : sim.dt;
    constexpr bool rot = M::rotational;
    const double* om = nullptr;
    double* tq = nullptr;
    if constexpr (rot) {
      om = p.rot.omega.data();
      tq = w.load.torque.data();
    }
    damping_block* blk = M::implicit_damping ? w.load.block.data() : nullptr;
    (void)lo;
    (void)hi;
    bond_event ev;
    [[maybe_unused]] const bool wide = use_avx2_lanes(sim.config);
    for (std::size_t q = first; q < last; ++q) {
#if defined(ROCKDEM_AVX2_COPIES)
      if (wide)
        q = avx2::bond_loop<rot, M::damper::viscous, M::implicit_damping>(
            law, st.bonds.data(), q, last, limit, p.x.data(), p.v.data(), om, w.load.f.data(), tq,
            blk, dt, &ev);
      else
#endif
        q = generic::bond_loop<rot, M::damper::viscous, M::implicit_damping>(
            law, st.bonds.data(), q, last, limit, p.x.data(), p.v.data(), om, w.load.f.data(), tq,
            blk, dt, &ev);
      if (q == last) break;
      auto& bd = st.bonds[q];
      if (bd.b >= limit) {
        deferred.push_back(q);
        continue;
      }
      bond::crack c = ev.c;
      c.time = st.time;
      c.step = st.step;
      c.position = p.x[bd.a] + (0.5 * ev.d) * vec2(ev.nx, ev.ny);
      c.a = bd.a;
      c.b = bd.b;
      cracks.push_back(c);
      bd.b = bd.a;  // mark: a bond with a == b is dropped after the pass
    }
  }
}

}  // namespace detail

/// @brief Bonds per SIMD group of the step's bond loop with these settings on this processor:
/// 4 on AVX2 (settings::wide_lanes) or where the build enables AVX, else 2; 1 without GCC's
/// vector extension. The results do not depend on it.
inline std::size_t bond_loop_lanes(const settings& config) {
#if defined(__GNUC__)
  return detail::use_avx2_lanes(config) ? 4 : detail::generic::bond_lanes;
#else
  (void)config;
  return 1;
#endif
}

namespace detail {

/// @brief The contact pass: every candidate pair that overlaps gets the contact law (eq 16-17,
/// 20-21, 24) and its dashpots (eq 22-23). The contact point sits on the overlap's midline, at
/// la = ra - delta/2 from a and lb = rb - delta/2 from b, so la + lb = d (objective).
/// Pairs [first, last) of the contact list; a pair outside [lo, hi) x [lo, limit) is deferred
/// as in bond_range. The pairs that the gap filter cannot rule out (scratch::gap_filter; all of
/// them without valid gaps) are taken 64 at a time as a bit mask. Most candidates do not touch:
/// their test reads the positions and radii through local pointers (a store to a contact's
/// history cannot move them).
template <class M>
void contact_range(simulation<M>& sim, std::size_t first, std::size_t last, std::size_t lo,
                   std::size_t hi, std::size_t limit, std::vector<std::size_t>& deferred) {
  if constexpr (M::has_contacts) {
    using vector = typename M::space::vector;
    using frames = frames_of<M>;
    contact_record<M>* const cs = sim.st.contacts.data();
    const vector* const x = sim.st.particles.x.data();
    const double* const r = sim.st.particles.r.data();
    const auto& law = sim.law.contact;
    const auto& gaps = sim.work.gaps;
    const std::uint8_t* const gap = gaps.limit == 255 ? nullptr : gaps.gap.data();
    for (std::size_t q0 = first; q0 < last; q0 += 64) {
      for (std::uint64_t m =
               gap_mask(gap == nullptr ? nullptr : gap + q0, std::min<std::size_t>(64, last - q0),
                        gaps.limit, gap == nullptr ? 0 : gaps.gap.size() - q0);
           m != 0; m &= m - 1) {
        const std::size_t q = q0 + static_cast<std::size_t>(std::countr_zero(m));
        contact_record<M>& c = cs[q];
        const index_t a = c.a, b = c.b;
        if (a < lo || a >= hi || b < lo || b >= limit) [[unlikely]] {
          deferred.push_back(q);
          continue;
        }
        const vector dx = x[b] - x[a];
        const double d2 = dx.squaredNorm();
        const double reach = r[a] + r[b];
        if (d2 >= reach * reach) {
          law.reset(c.s);
          continue;
        }
        auto& p = sim.st.particles;
        auto& w = sim.work;
        const double d = std::sqrt(d2);
        const typename frames::contact k = frames::contact::at(dx, d, r[a], r[b], reach - d);
        const auto wa = p.omega(a), wb = p.omega(b);
        typename frames::shear vs{};
        if constexpr (M::tangential) vs = k.shear_rate(p.v[b] - p.v[a], wa, wb);
        const contact::force f = law.update(c.s, k.delta, vs, sim.dt);
        w.load.add(a, 1.0, k.force_on_a(f), k.torque_on_a(f));
        w.load.add(b, 1.0, k.force_on_b(f), k.torque_on_b(f));
        if constexpr (M::damper::viscous) {
          const double mij = detail::pair_mass_of<M>(p, a, b);
          const auto& dmp = sim.law.damper;
          detail::add_dashpot<M>(w, a, b, k.normal_jacobian(), dmp.coefficient(mij, f.kn),
                                 k.normal_part_a(p.v[a]), k.normal_part_b(p.v[b]));
          if constexpr (M::tangential)
            detail::add_dashpot<M>(w, a, b, k.shear_jacobian(), dmp.coefficient(mij, f.ks),
                                   k.shear_part_a(p.v[a], wa), k.shear_part_b(p.v[b], wb));
        }
      }
    }
  }
}

/// @brief The wall contacts [first, last): particles on the platens (eq 18-19 with the wall's
/// modulus, the wall's friction). The contact point is on the wall surface, at r - delta from
/// the centre. Each contact writes only its own particle's loads and its own slot k of the
/// reaction scratch (the spring force, kept so that the platen's reaction can be completed with
/// the dashpots at the new velocities after the update), so ranges of contacts whose particles
/// lie in one chunk run in parallel with the chunk's pairs.
template <class M>
void wall_range(simulation<M>& sim, std::size_t first, std::size_t last) {
  if constexpr (M::has_contacts) {
    auto& st = sim.st;
    auto& w = sim.work;
    auto& p = st.particles;
    const auto& law = sim.law.contact;
    const double dt = sim.dt;
    using frames = frames_of<M>;
    for (std::size_t k = first; k < last; ++k) {
      auto& c = st.wall_contacts[k];
      const boundary::platen& wall = st.walls[c.wall];
      const index_t i = c.p;
      const typename frames::wall g = frames::wall::at(wall, p.x[i], p.r[i]);
      auto& term = w.wall[k];
      term.touching = g.touching();
      if (!g.touching()) {
        law.reset_wall(c.s);
        continue;
      }
      const auto wi = p.omega(i);
      typename frames::shear vs{};
      if constexpr (M::tangential) vs = g.shear_rate(p.v[i], wall.velocity, wi);
      const contact::force f = law.update_wall(c.s, wall, g.delta, vs, dt);
      const auto spring = g.force(f);
      w.load.add(i, 1.0, spring, g.torque(f));
      term.spring = spring;
      double cn = 0, cs = 0;
      if constexpr (M::damper::viscous) {
        const auto& dmp = sim.law.damper;
        const double m = damping::pair_mass(p.mass(i), INFINITY);  // eq 8, rigid wall: 2 m
        cn = dmp.coefficient(m, f.kn);
        detail::add_wall_dashpot<M>(w, i, g.normal_jacobian(), cn, g.normal_part(p.v[i]),
                                    g.wall_normal_part(wall.velocity));
        if constexpr (M::tangential) {
          cs = dmp.coefficient(m, f.ks);
          detail::add_wall_dashpot<M>(w, i, g.shear_jacobian(), cs, g.shear_part(p.v[i], wi),
                                      g.wall_shear_part(wall.velocity));
        }
      }
      term.cn = cn;
      term.cs = cs;
      term.lever = g.l;
      term.normal = g.n;
    }
  }
}

/// @brief Size the wall contacts' reaction scratch for this step.
template <class M>
void prepare_wall_scratch(simulation<M>& sim) {
  // Every slot is written by wall_range before wall_reactions reads it (touching first).
  sim.work.wall.resize(sim.st.wall_contacts.size());
}

}  // namespace detail

/// @brief The wall pass alone, serially: every wall contact's loads (detail::wall_range). The
/// step runs the same contacts inside the chunk plan, beside the pairs of their particles.
template <class M>
void wall_pass(simulation<M>& sim) {
  detail::prepare_wall_scratch(sim);
  detail::wall_range(sim, 0, sim.st.wall_contacts.size());
}

/// @brief The platens' reactions: minus the spring forces on their particles, minus the dashpot
/// forces at the velocities just computed (what the particles actually received).
template <class M>
void wall_reactions(simulation<M>& sim) {
  auto& st = sim.st;
  auto& w = sim.work;
  for (auto& wall : st.walls) wall.force = zero_of<typename M::space::vector>();
  if constexpr (M::has_contacts) {
    using frames = frames_of<M>;
    const auto& p = st.particles;
    for (std::size_t k = 0; k < w.wall.size(); ++k) {
      const auto& term = w.wall[k];
      if (!term.touching) continue;
      const auto& c = st.wall_contacts[k];
      boundary::platen& wall = st.walls[c.wall];
      auto f = term.spring;
      if constexpr (M::damper::viscous) {
        // The contact's frame as wall_range had it: the surface's normal, the lever arm.
        const typename frames::wall g = frames::wall::with_lever(term.normal, term.lever);
        const auto dv = p.v[c.p] - wall.velocity;
        f -= g.along_normal(term.cn * g.normal_part(dv));
        if constexpr (M::tangential) f -= g.along_shear(term.cs * g.shear_part(dv, p.omega(c.p)));
      }
      wall.force -= f;
    }
  }
}

}  // namespace rockdem
