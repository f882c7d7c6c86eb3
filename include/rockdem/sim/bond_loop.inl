// The hot loop of the bond pass, compiled once per instruction set. No include guard: sim/kernels.hpp
// includes this file once for the build's own target (namespace `generic`) and, with GCC on
// x86-64 where the build has not enabled AVX itself, once more inside `#pragma GCC target("avx2")`
// (namespace `avx2`), which the step picks at run time where the processor has AVX2
// (sim/simulation.hpp, settings::wide_lanes). Before each inclusion: ROCKDEM_BOND_NS, the
// namespace, and ROCKDEM_BOND_LANES, the bonds per SIMD group (2 or 4); both are undefined at
// the end. Neither target contracts a multiply and an add (AVX2 without FMA), and every lane
// does the scalar path's operations in the same order, so both give the same bits.

// The shuffles below need __builtin_shufflevector (GCC 12, Clang); without it the lanes are
// sorted out one number at a time (the same bits).
#if defined(__has_builtin)
#if __has_builtin(__builtin_shufflevector)
#define ROCKDEM_BOND_SHUFFLE ROCKDEM_BOND_LANES
#endif
#endif
#if !defined(ROCKDEM_BOND_SHUFFLE)
#define ROCKDEM_BOND_SHUFFLE 0
#endif

namespace rockdem::detail::ROCKDEM_BOND_NS {

#if defined(__GNUC__)
/// @brief Bonds per SIMD group: vectors of doubles with GCC/Clang's vector extension.
inline constexpr std::size_t bond_lanes = ROCKDEM_BOND_LANES;
using bond_vec = double __attribute__((vector_size(bond_lanes * sizeof(double))));
/// @brief The same lanes as floats (the damping blocks' entries).
using bond_fvec = float __attribute__((vector_size(bond_lanes * sizeof(float))));

/// @brief Lane-wise square root: one sqrtpd (IEEE square roots are correctly rounded, so the
/// bits are std::sqrt's lane by lane).
[[gnu::always_inline]] inline bond_vec sqrt_lanes(const bond_vec& v) {
#if ROCKDEM_BOND_LANES == 4
  return bond_vec(_mm256_sqrt_pd(__m256d(v)));
#else
  return lane_sqrt(v);
#endif
}

/// @brief The x and y of the pairs p[idx[i]] (particles' positions or velocities) as two vectors
/// of lanes: each pair loaded whole and the lanes sorted out by shuffles (4 lanes: two pairs a
/// 256-bit register, then unpack), instead of one insert per number.
[[gnu::always_inline]] inline void gather_pairs(const vec2* __restrict p,
                                                const index_t (&idx)[bond_lanes], bond_vec& xs,
                                                bond_vec& ys) {
  using d2 = double __attribute__((vector_size(2 * sizeof(double))));
  d2 q[bond_lanes];
  for (std::size_t i = 0; i < bond_lanes; ++i) std::memcpy(&q[i], p[idx[i]].data(), sizeof q[i]);
#if ROCKDEM_BOND_SHUFFLE == 4
  const bond_vec lo = __builtin_shufflevector(q[0], q[2], 0, 1, 2, 3);  // x0 y0 x2 y2
  const bond_vec hi = __builtin_shufflevector(q[1], q[3], 0, 1, 2, 3);  // x1 y1 x3 y3
  xs = __builtin_shufflevector(lo, hi, 0, 4, 2, 6);
  ys = __builtin_shufflevector(lo, hi, 1, 5, 3, 7);
#elif ROCKDEM_BOND_SHUFFLE == 2
  xs = __builtin_shufflevector(q[0], q[1], 0, 2);
  ys = __builtin_shufflevector(q[0], q[1], 1, 3);
#else
  for (std::size_t i = 0; i < bond_lanes; ++i) xs[i] = q[i][0], ys[i] = q[i][1];
#endif
}

/// @brief W numbers v[idx[i]] as a vector of lanes, built whole.
template <std::size_t... I>
[[gnu::always_inline]] inline bond_vec gather_lanes(const double* __restrict v,
                                                    const index_t (&idx)[sizeof...(I)],
                                                    std::index_sequence<I...>) {
  return bond_vec{v[idx[I]]...};
}

/// @brief A lane mask (all ones where a comparison holds) of bond_vec.
using bond_mask = decltype(bond_vec{} <= bond_vec{});

/// @brief Whether any lane of the mask is set: one vptest (AVX) or movmskpd (SSE2) and a branch,
/// instead of extracting and or-ing the lanes.
[[gnu::always_inline]] inline bool any_lane(const bond_mask& m) {
#if ROCKDEM_BOND_LANES == 4
  return !_mm256_testz_si256(__m256i(m), __m256i(m));
#elif ROCKDEM_BOND_LANES == 2 && defined(__SSE2__)
  return _mm_movemask_pd(__m128d(m)) != 0;
#else
  bool any = false;
  for (std::size_t i = 0; i < bond_lanes; ++i) any |= m[i] != 0;
  return any;
#endif
}

/// @brief Add the W bonds' terms to their particles in list order, one load at a time: a force
/// as a pair of doubles, a damping block as four floats and two (b's with xw and yw negated,
/// which is exact). The pairs and blocks are sorted out of the lanes by shuffles (a transpose).
/// Every entry gets the same additions in the same order as from detail::scatter_bond, so the
/// same bits, in about a third of the instructions.
template <bool Rot, bool Implicit>
[[gnu::always_inline]] inline void scatter_group(const bond_terms<bond_vec>& o,
                                                 const index_t (&a)[bond_lanes],
                                                 const index_t (&b)[bond_lanes], vec2* __restrict f,
                                                 double* __restrict tq,
                                                 damping_block* __restrict blk) {
  constexpr std::size_t W = bond_lanes;
  using d2 = double __attribute__((vector_size(2 * sizeof(double))));
  using f4 = float __attribute__((vector_size(4 * sizeof(float))));
  using f2 = float __attribute__((vector_size(2 * sizeof(float))));
  static_assert(offsetof(damping_block, yw) == 4 * sizeof(float));
  // The bonds' force pairs (fx, fy), block heads (xx, xy, yy, xw) and tails (yw, ww).
  d2 pair[W];
  [[maybe_unused]] f4 head[W];
  [[maybe_unused]] f2 tail[W];
  [[maybe_unused]] bond_fvec bxx{}, bxy{}, byy{}, bxw{}, byw{}, bww{};
  if constexpr (Implicit) {
    bxx = __builtin_convertvector(o.bxx, bond_fvec);
    bxy = __builtin_convertvector(o.bxy, bond_fvec);
    byy = __builtin_convertvector(o.byy, bond_fvec);
    if constexpr (Rot) {
      bxw = __builtin_convertvector(o.bxw, bond_fvec);
      byw = __builtin_convertvector(o.byw, bond_fvec);
      bww = __builtin_convertvector(o.bww, bond_fvec);
    }
  }
#if ROCKDEM_BOND_SHUFFLE == 4
  {
    const bond_vec u = __builtin_shufflevector(o.fax, o.fay, 0, 4, 2, 6);  // x0 y0 x2 y2
    const bond_vec w = __builtin_shufflevector(o.fax, o.fay, 1, 5, 3, 7);  // x1 y1 x3 y3
    pair[0] = __builtin_shufflevector(u, u, 0, 1), pair[2] = __builtin_shufflevector(u, u, 2, 3);
    pair[1] = __builtin_shufflevector(w, w, 0, 1), pair[3] = __builtin_shufflevector(w, w, 2, 3);
  }
  if constexpr (Implicit) {
    const f4 t0 = __builtin_shufflevector(bxx, bxy, 0, 4, 1, 5);  // xx0 xy0 xx1 xy1
    const f4 t1 = __builtin_shufflevector(byy, bxw, 0, 4, 1, 5);  // yy0 xw0 yy1 xw1
    const f4 t2 = __builtin_shufflevector(bxx, bxy, 2, 6, 3, 7);
    const f4 t3 = __builtin_shufflevector(byy, bxw, 2, 6, 3, 7);
    head[0] = __builtin_shufflevector(t0, t1, 0, 1, 4, 5);
    head[1] = __builtin_shufflevector(t0, t1, 2, 3, 6, 7);
    head[2] = __builtin_shufflevector(t2, t3, 0, 1, 4, 5);
    head[3] = __builtin_shufflevector(t2, t3, 2, 3, 6, 7);
    const f4 u0 = __builtin_shufflevector(byw, bww, 0, 4, 1, 5);  // yw0 ww0 yw1 ww1
    const f4 u1 = __builtin_shufflevector(byw, bww, 2, 6, 3, 7);
    tail[0] = __builtin_shufflevector(u0, u0, 0, 1),
    tail[1] = __builtin_shufflevector(u0, u0, 2, 3);
    tail[2] = __builtin_shufflevector(u1, u1, 0, 1),
    tail[3] = __builtin_shufflevector(u1, u1, 2, 3);
  }
#elif ROCKDEM_BOND_SHUFFLE == 2
  pair[0] = __builtin_shufflevector(o.fax, o.fay, 0, 2);
  pair[1] = __builtin_shufflevector(o.fax, o.fay, 1, 3);
  if constexpr (Implicit) {
    const f4 t0 = __builtin_shufflevector(bxx, bxy, 0, 2, 1, 3);  // xx0 xy0 xx1 xy1
    const f4 t1 = __builtin_shufflevector(byy, bxw, 0, 2, 1, 3);  // yy0 xw0 yy1 xw1
    head[0] = __builtin_shufflevector(t0, t1, 0, 1, 4, 5);
    head[1] = __builtin_shufflevector(t0, t1, 2, 3, 6, 7);
    const f4 u = __builtin_shufflevector(byw, bww, 0, 2, 1, 3);  // yw0 ww0 yw1 ww1
    tail[0] = __builtin_shufflevector(u, u, 0, 1), tail[1] = __builtin_shufflevector(u, u, 2, 3);
  }
#else
  for (std::size_t i = 0; i < W; ++i) {
    pair[i] = d2{o.fax[i], o.fay[i]};
    head[i] = f4{bxx[i], bxy[i], byy[i], bxw[i]};
    tail[i] = f2{byw[i], bww[i]};
  }
#endif
  [[maybe_unused]] double ta[W], tb[W];
  if constexpr (Rot) {
    std::memcpy(ta, &o.ta, sizeof ta);
    std::memcpy(tb, &o.tb, sizeof tb);
  }
  for (std::size_t i = 0; i < W; ++i) {
    const index_t ai = a[i], bi = b[i];
    if constexpr (Implicit) {
      f4 h;
      std::memcpy(&h, &blk[ai].xx, sizeof h);
      h += head[i];
      std::memcpy(&blk[ai].xx, &h, sizeof h);
      std::memcpy(&h, &blk[bi].xx, sizeof h);
      h += head[i] * f4{1.0f, 1.0f, 1.0f, -1.0f};
      std::memcpy(&blk[bi].xx, &h, sizeof h);
      if constexpr (Rot) {
        f2 t;
        std::memcpy(&t, &blk[ai].yw, sizeof t);
        t += tail[i];
        std::memcpy(&blk[ai].yw, &t, sizeof t);
        std::memcpy(&t, &blk[bi].yw, sizeof t);
        t += tail[i] * f2{-1.0f, 1.0f};
        std::memcpy(&blk[bi].yw, &t, sizeof t);
      }
    }
    // b's force is -a's to the bit (bond_loads: Fb = -Fa term by term, and IEEE rounding is
    // symmetric), so f[b] - p adds exactly what scatter_bond adds.
    d2 s;
    std::memcpy(&s, f[ai].data(), sizeof s);
    s += pair[i];
    std::memcpy(f[ai].data(), &s, sizeof s);
    std::memcpy(&s, f[bi].data(), sizeof s);
    s -= pair[i];
    std::memcpy(f[bi].data(), &s, sizeof s);
    if constexpr (Rot) {
      tq[ai] += ta[i];
      tq[bi] += tb[i];
    }
  }
}

/// @brief The W = bond_lanes bonds g[0..W) at once, through the law's lane interface
/// (bond::LaneBondLaw) only. Returns false, having changed nothing, when one of them is deferred
/// (b >= limit) or breaks: the caller then takes them one at a time. The loads are added bond by
/// bond in list order, as the scalar loop adds them.
template <bool Rot, bool Viscous, bool Implicit, class Law, class Rec>
[[gnu::always_inline]] inline bool bond_group(const Law& law, Rec* __restrict g,
                                              const std::size_t limit, const vec2* __restrict x,
                                              const vec2* __restrict v, const double* __restrict om,
                                              vec2* __restrict f, double* __restrict tq,
                                              damping_block* __restrict blk, const double dt) {
  constexpr std::size_t W = bond_lanes;
  using T = bond_vec;
  index_t a[W], b[W];
  for (std::size_t i = 0; i < W; ++i) {
    a[i] = g[i].a;
    b[i] = g[i].b;
  }
  bool outside = false;
  for (std::size_t i = 0; i < W; ++i) outside |= b[i] >= limit;
  if (outside) [[unlikely]]
    return false;
  T xax, xay, xbx, xby, vax, vay, vbx, vby, wa{}, wb{};
  gather_pairs(x, a, xax, xay);
  gather_pairs(x, b, xbx, xby);
  gather_pairs(v, a, vax, vay);
  gather_pairs(v, b, vbx, vby);
  if constexpr (Rot) {
    wa = gather_lanes(om, a, std::make_index_sequence<W>{});
    wb = gather_lanes(om, b, std::make_index_sequence<W>{});
  }
  const T dx = xbx - xax, dy = xby - xay;
  bond_pair<T> k;
  bond_pair_at(dx, dy, sqrt_lanes(dx * dx + dy * dy), vax, vay, vbx, vby, wa, wb, k);
  typename Law::state_type* s[W];
  for (std::size_t i = 0; i < W; ++i) s[i] = &g[i].s;
  typename Law::template lanes<T> l;
  law.template gather<T, W>(s, l);
  bond::lane_force<T> fr;
  law.template update_lanes<T>(l, bond::lane_kinematics<T>{k.d, k.vs, k.dw}, dt, fr);
  bond_mask broke;
  law.template fails_lanes<T>(std::as_const(l), std::as_const(fr), broke);
  if (any_lane(broke)) [[unlikely]]
    return false;
  law.template store<T, W>(s, std::as_const(l));
  // The scatter reads the indices again from the records. Kept from the gathers, they and their
  // scaled copies are spilled to the stack and read back; the empty asm makes the compiler
  // forget that it has them (2% of the paper's step on one thread, the same bits).
  const Rec* gr = g;
  asm("" : "+r"(gr));
  for (std::size_t i = 0; i < W; ++i) {
    a[i] = gr[i].a;
    b[i] = gr[i].b;
  }
  T cn{}, cs{};
  if constexpr (Viscous)
    for (std::size_t i = 0; i < W; ++i) cn[i] = g[i].c.cn, cs[i] = g[i].c.cs;
  bond_terms<T> o;
  bond_loads<Viscous, Implicit>(k, fr.fn, fr.fs, fr.m, cn, cs, o);
  scatter_group<Rot, Implicit>(o, a, b, f, tq, blk);
  return true;
}
#endif

/// @brief The hot loop of the bond pass over bonds [q, last): eq 1-3, the loads and dashpots
/// (eq 6-8) of every intact bond, in SIMD groups (bond_group) where the law has the lane
/// interface (bond::LaneBondLaw). It returns at the first bond that is deferred (b >= limit) or
/// that breaks (whose springs are updated, its loads not added, its event filled with the
/// law's crack), or at `last`. A free function with
/// restrict-qualified parameters and the law by value, so that the compiler keeps the law's
/// constants and the bond's kinematics in registers across the stores.
template <bool Rot, bool Viscous, bool Implicit, class Law, class Rec>
[[gnu::hot]] std::size_t bond_loop(const Law law, Rec* __restrict bonds, std::size_t q,
                                   const std::size_t last, const std::size_t limit,
                                   const vec2* __restrict x, const vec2* __restrict v,
                                   const double* __restrict om, vec2* __restrict f,
                                   double* __restrict tq, damping_block* __restrict blk,
                                   const double dt, bond_event* __restrict ev) {
  while (q < last) {
#if defined(__GNUC__)
    if constexpr (bond::LaneBondLaw<Law, bond_vec>) {
      if (q + bond_lanes <= last &&
          bond_group<Rot, Viscous, Implicit>(law, bonds + q, limit, x, v, om, f, tq, blk, dt)) {
        q += bond_lanes;
        continue;
      }
    }
#endif
    // One bond, on plain scalars (Eigen's 2-vectors cost shuffles here). The pair order a < b and
    // the chunk's bond range (a in [lo, hi)) are invariants of the caller, so only b is checked.
    auto& bd = bonds[q];
    const index_t a = bd.a, b = bd.b;
    if (b >= limit) [[unlikely]]
      return q;
    double wa = 0, wb = 0;
    if constexpr (Rot) wa = om[a], wb = om[b];
    const double dx = x[b].x() - x[a].x(), dy = x[b].y() - x[a].y();
    bond_pair<double> k;
    bond_pair_at(dx, dy, std::sqrt(dx * dx + dy * dy), v[a].x(), v[a].y(), v[b].x(), v[b].y(), wa,
                 wb, k);
    const bond::force fr = law.update(bd.s, kinematics_of(k), dt);
    // The one breakage test of the contract (bond::BondLaw): the bond breaks exactly when it
    // gives a crack, and that crack is the one recorded.
    std::optional<bond::crack> c = law.check_failure(std::as_const(bd.s), fr);
    if (c) [[unlikely]] {
      *ev = {k.d, k.nx, k.ny, fr, *c};
      return q;
    }
    double cn = 0, cs = 0;
    if constexpr (Viscous) cn = bd.c.cn, cs = bd.c.cs;
    bond_terms<double> o;
    bond_loads<Viscous, Implicit>(k, fr.fn, fr.fs, fr.m, cn, cs, o);
    scatter_bond<Rot, Implicit>(o, 0, a, b, f, tq, blk);
    ++q;
  }
  return last;
}

}  // namespace rockdem::detail::ROCKDEM_BOND_NS

#undef ROCKDEM_BOND_NS
#undef ROCKDEM_BOND_LANES
#undef ROCKDEM_BOND_SHUFFLE
