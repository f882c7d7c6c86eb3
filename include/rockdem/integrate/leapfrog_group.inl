// The leapfrog's implicit update in SIMD groups, compiled once per instruction set. No include
// guard: integrate/leapfrog.hpp includes this file once for the build's own target (namespace
// `generic`, 2 particles a group, or 4 where the build enables AVX itself, as the bond loop)
// and, where core/lanes.hpp defines ROCKDEM_AVX2_COPIES, once more inside
// `#pragma GCC target("avx2")` (namespace `avx2`, 4 a group), which leapfrog::advance takes
// when its caller says the processor has AVX2 (settings::wide_lanes). Before each
// inclusion: ROCKDEM_LEAPFROG_NS and ROCKDEM_LEAPFROG_LANES; both are undefined at the end. AVX2
// without FMA contracts nothing and every lane does the scalar path's operations in the same
// order, so both give the same bits.

#if defined(__GNUC__)
namespace rockdem::integrate::detail::ROCKDEM_LEAPFROG_NS {

inline constexpr std::size_t lanes = ROCKDEM_LEAPFROG_LANES;
using vd = double __attribute__((vector_size(lanes * sizeof(double))));

/// @brief Lane-wise square root: one sqrtpd (the bits of std::sqrt lane by lane).
[[gnu::always_inline]] inline vd sqrt_lanes(const vd& v) {
#if ROCKDEM_LEAPFROG_LANES == 4
  return vd(_mm256_sqrt_pd(__m256d(v)));
#else
  return rockdem::detail::lane_sqrt(v);
#endif
}

// The pair shuffles need __builtin_shufflevector (GCC 12, Clang); without it the lanes are
// sorted out one number at a time (the same bits).
#if defined(__has_builtin)
#if __has_builtin(__builtin_shufflevector)
#define ROCKDEM_LEAPFROG_SHUFFLE ROCKDEM_LEAPFROG_LANES
#endif
#endif
#if !defined(ROCKDEM_LEAPFROG_SHUFFLE)
#define ROCKDEM_LEAPFROG_SHUFFLE 0
#endif

/// @brief The x and y of the `lanes` consecutive pairs from q (positions, velocities, forces):
/// loaded whole, the lanes sorted out by shuffles.
[[gnu::always_inline]] inline void load_pairs(const double* __restrict q, vd& xs, vd& ys) {
#if ROCKDEM_LEAPFROG_SHUFFLE == 4
  vd lo, hi;
  std::memcpy(&lo, q, sizeof lo);      // x0 y0 x1 y1
  std::memcpy(&hi, q + 4, sizeof hi);  // x2 y2 x3 y3
  // Halves swapped across (vperm2f128), then unpacked: four shuffles.
  const vd a = __builtin_shufflevector(lo, hi, 0, 1, 4, 5);  // x0 y0 x2 y2
  const vd b = __builtin_shufflevector(lo, hi, 2, 3, 6, 7);  // x1 y1 x3 y3
  xs = __builtin_shufflevector(a, b, 0, 4, 2, 6);
  ys = __builtin_shufflevector(a, b, 1, 5, 3, 7);
#elif ROCKDEM_LEAPFROG_SHUFFLE == 2
  vd lo, hi;
  std::memcpy(&lo, q, sizeof lo);
  std::memcpy(&hi, q + 2, sizeof hi);
  xs = __builtin_shufflevector(lo, hi, 0, 2);
  ys = __builtin_shufflevector(lo, hi, 1, 3);
#else
  for (std::size_t k = 0; k < lanes; ++k) xs[k] = q[2 * k], ys[k] = q[2 * k + 1];
#endif
}

/// @brief load_pairs' inverse: the lanes back into `lanes` consecutive pairs.
[[gnu::always_inline]] inline void store_pairs(double* __restrict q, const vd& xs, const vd& ys) {
#if ROCKDEM_LEAPFROG_SHUFFLE == 4
  const vd a = __builtin_shufflevector(xs, ys, 0, 4, 2, 6);  // x0 y0 x2 y2
  const vd b = __builtin_shufflevector(xs, ys, 1, 5, 3, 7);  // x1 y1 x3 y3
  const vd lo = __builtin_shufflevector(a, b, 0, 1, 4, 5);
  const vd hi = __builtin_shufflevector(a, b, 2, 3, 6, 7);
  std::memcpy(q, &lo, sizeof lo);
  std::memcpy(q + 4, &hi, sizeof hi);
#elif ROCKDEM_LEAPFROG_SHUFFLE == 2
  const vd lo = __builtin_shufflevector(xs, ys, 0, 2);
  const vd hi = __builtin_shufflevector(xs, ys, 1, 3);
  std::memcpy(q, &lo, sizeof lo);
  std::memcpy(q + 2, &hi, sizeof hi);
#else
  for (std::size_t k = 0; k < lanes; ++k) q[2 * k] = xs[k], q[2 * k + 1] = ys[k];
#endif
}

/// @brief `lanes` consecutive numbers as a vector.
[[gnu::always_inline]] inline vd load_lanes(const double* __restrict q) {
  vd v;
  std::memcpy(&v, q, sizeof v);
  return v;
}

[[gnu::always_inline]] inline void store_lanes(double* __restrict q, const vd& v) {
  std::memcpy(q, &v, sizeof v);
}

/// @brief Floats to doubles, lane by lane (exact).
template <class F>
[[gnu::always_inline]] inline void widen(const F& f, vd& d) {
#if ROCKDEM_LEAPFROG_LANES == 4
  d = vd(_mm256_cvtps_pd(__m128(f)));  // one vcvtps2pd (GCC 12 splits the generic form)
#else
  d = __builtin_convertvector(f, vd);
#endif
}

/// @brief The entries of the `lanes` consecutive damping blocks from b as lanes of doubles
/// (exact): each block's head (xx, xy, yy, xw) and tail (yw, ww) loaded whole and transposed by
/// shuffles, instead of one insert per number.
template <bool Rot>
[[gnu::always_inline]] inline void load_blocks(const damping_block* __restrict b, vd& xx, vd& xy,
                                               vd& yy, vd& xw, vd& yw, vd& ww) {
#if ROCKDEM_LEAPFROG_SHUFFLE != 0
  using f4 = float __attribute__((vector_size(4 * sizeof(float))));
  using f2 = float __attribute__((vector_size(2 * sizeof(float))));
  using fv = float __attribute__((vector_size(lanes * sizeof(float))));
  static_assert(offsetof(damping_block, yw) == 4 * sizeof(float));
  f4 h[lanes];
  [[maybe_unused]] f2 t[lanes];
  for (std::size_t k = 0; k < lanes; ++k) {
    std::memcpy(&h[k], &b[k].xx, sizeof h[k]);
    if constexpr (Rot) std::memcpy(&t[k], &b[k].yw, sizeof t[k]);
  }
#if ROCKDEM_LEAPFROG_SHUFFLE == 4
  const f4 p0 = __builtin_shufflevector(h[0], h[1], 0, 4, 1, 5);  // xx0 xx1 xy0 xy1
  const f4 p1 = __builtin_shufflevector(h[2], h[3], 0, 4, 1, 5);  // xx2 xx3 xy2 xy3
  const f4 p2 = __builtin_shufflevector(h[0], h[1], 2, 6, 3, 7);  // yy0 yy1 xw0 xw1
  const f4 p3 = __builtin_shufflevector(h[2], h[3], 2, 6, 3, 7);  // yy2 yy3 xw2 xw3
  const fv fxx = __builtin_shufflevector(p0, p1, 0, 1, 4, 5);
  const fv fxy = __builtin_shufflevector(p0, p1, 2, 3, 6, 7);
  const fv fyy = __builtin_shufflevector(p2, p3, 0, 1, 4, 5);
  [[maybe_unused]] const fv fxw = __builtin_shufflevector(p2, p3, 2, 3, 6, 7);
#else
  const fv fxx = __builtin_shufflevector(h[0], h[1], 0, 4);
  const fv fxy = __builtin_shufflevector(h[0], h[1], 1, 5);
  const fv fyy = __builtin_shufflevector(h[0], h[1], 2, 6);
  [[maybe_unused]] const fv fxw = __builtin_shufflevector(h[0], h[1], 3, 7);
#endif
  widen(fxx, xx);
  widen(fxy, xy);
  widen(fyy, yy);
  if constexpr (Rot) {
#if ROCKDEM_LEAPFROG_SHUFFLE == 4
    const f4 q0 = __builtin_shufflevector(t[0], t[1], 0, 2, 1, 3);  // yw0 yw1 ww0 ww1
    const f4 q1 = __builtin_shufflevector(t[2], t[3], 0, 2, 1, 3);  // yw2 yw3 ww2 ww3
    const fv fyw = __builtin_shufflevector(q0, q1, 0, 1, 4, 5);
    const fv fww = __builtin_shufflevector(q0, q1, 2, 3, 6, 7);
#else
    const fv fyw = __builtin_shufflevector(t[0], t[1], 0, 2);
    const fv fww = __builtin_shufflevector(t[0], t[1], 1, 3);
#endif
    widen(fxw, xw);
    widen(fyw, yw);
    widen(fww, ww);
  }
#else
  for (std::size_t k = 0; k < lanes; ++k) {
    xx[k] = b[k].xx, xy[k] = b[k].xy, yy[k] = b[k].yy;
    if constexpr (Rot) xw[k] = b[k].xw, yw[k] = b[k].yw, ww[k] = b[k].ww;
  }
#endif
}

/// @brief Whether a <= b in every lane (false where either is NaN): one compare and one
/// movemask.
[[gnu::always_inline]] inline bool all_within(const vd& a, const vd& b) {
#if ROCKDEM_LEAPFROG_LANES == 4
  return _mm256_movemask_pd(_mm256_cmp_pd(__m256d(a), __m256d(b), _CMP_LE_OQ)) == 0xf;
#elif defined(__SSE2__)
  return _mm_movemask_pd(_mm_cmple_pd(__m128d(a), __m128d(b))) == 0x3;
#else
  bool all = true;
  for (std::size_t k = 0; k < lanes; ++k) all = all && a[k] <= b[k];
  return all;
#endif
}

/// @brief The arrays one implicit update reads and writes, as plain pointers (no aliasing
/// between them, so the loop keeps them in registers).
template <bool Rot>
struct implicit_arrays {
  double* __restrict x;
  double* __restrict v;
  const double* __restrict r;
  const double* __restrict inv_mass;
  const double* __restrict f;
  const damping_block* __restrict block;
  double* __restrict theta = nullptr;
  double* __restrict omega = nullptr;
  const double* __restrict inv_inertia = nullptr;
  const double* __restrict torque = nullptr;
};

/// @brief The implicit update of particles [i, i + lanes) at once, lane by lane the same
/// operations as the scalar loop of leapfrog::update (so the same bits). The move check is
/// done on all lanes at once; only a group where some lane may set a new largest move (or is
/// not finite) goes through report_move lane by lane, in order, which is what the scalar loop
/// does (a lane within the old largest is within any later one).
template <bool Rot>
[[gnu::always_inline]] inline void implicit_group(const implicit_arrays<Rot>& a, double dt,
                                                  std::size_t i, update_report& rep) {
  constexpr std::size_t W = lanes;
  vd ij{}, fx, fy, tq{}, bxx, bxy, byy, bxw{}, byw{}, bww{};
  const vd im = load_lanes(a.inv_mass + i);
  load_pairs(a.f + 2 * i, fx, fy);
  load_blocks<Rot>(a.block + i, bxx, bxy, byy, bxw, byw, bww);
  if constexpr (Rot) {
    ij = load_lanes(a.inv_inertia + i);
    tq = load_lanes(a.torque + i);
  }
  const vd ci = dt * im, cj = dt * ij;
  vd u0, u1, u2;
  implicit_increment<Rot>(ci, cj, fx, fy, tq, bxx, bxy, byy, bxw, byw, bww, u0, u1, u2);
  // The new velocities and leapfrog::move, lane by lane the same operations.
  vd vx, vy, px, py;
  load_pairs(a.v + 2 * i, vx, vy);
  load_pairs(a.x + 2 * i, px, py);
  vx += u0;
  vy += u1;
  store_pairs(a.v + 2 * i, vx, vy);
  store_pairs(a.x + 2 * i, px + dt * vx, py + dt * vy);
  const vd r = load_lanes(a.r + i);
  vd move_r = dt * sqrt_lanes(vx * vx + vy * vy);
  if constexpr (Rot) {
    const vd w = load_lanes(a.omega + i) + u2;
    store_lanes(a.omega + i, w);
    store_lanes(a.theta + i, load_lanes(a.theta + i) + dt * w);
    vd aw;
    for (std::size_t k = 0; k < W; ++k) aw[k] = std::abs(w[k]);
    move_r += dt * aw * r;
  }
  if (!all_within(move_r, rep.max_relative_move * r)) [[unlikely]] {
    for (std::size_t k = 0; k < W; ++k) report_move(rep, i + k, move_r[k], r[k]);
  }
}

/// @brief The implicit groups over particles [first, last): returns where the whole groups end
/// (leapfrog::update does the rest one at a time).
template <bool Rot>
[[gnu::hot]] std::size_t implicit_groups(particle_store<Rot>& p, loads<Rot, true>& l, double dt,
                                         std::size_t first, std::size_t last, update_report& rep) {
  static_assert(sizeof(vec2) == 2 * sizeof(double), "vec2 is two packed doubles");
  implicit_arrays<Rot> a{p.x.data()->data(), p.v.data()->data(), p.r.data(),
                         p.inv_mass.data(),  l.f.data()->data(), l.block.data()};
  if constexpr (Rot) {
    a.theta = p.rot.theta.data();
    a.omega = p.rot.omega.data();
    a.inv_inertia = p.rot.inv_inertia.data();
    a.torque = l.torque.data();
  }
  std::size_t i = first;
  for (; i + lanes <= last; i += lanes) implicit_group<Rot>(a, dt, i, rep);
  return i;
}

}  // namespace rockdem::integrate::detail::ROCKDEM_LEAPFROG_NS
#endif

#undef ROCKDEM_LEAPFROG_NS
#undef ROCKDEM_LEAPFROG_LANES
#undef ROCKDEM_LEAPFROG_SHUFFLE
