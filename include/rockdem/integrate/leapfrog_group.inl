// The leapfrog's implicit update in SIMD groups, compiled once per instruction set. No include
// guard: integrate/leapfrog.hpp includes this file once for the build's own target (namespace
// `generic`, 2 particles a group) and, where core/lanes.hpp defines ROCKDEM_AVX2_COPIES, once
// more inside `#pragma GCC target("avx2")` (namespace `avx2`, 4 a group), which leapfrog::advance
// takes when its caller says the processor has AVX2 (settings::wide_lanes). Before each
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

/// @brief The implicit update of particles [i, i + lanes) at once, lane by lane the same
/// operations as the scalar loop of leapfrog::update (so the same bits).
template <bool Rot>
[[gnu::always_inline]] inline void implicit_group(particle_store<Rot>& p, loads<Rot, true>& l,
                                                  double dt, std::size_t i, update_report& rep) {
  constexpr std::size_t W = lanes;
  vd im, ij{}, fx, fy, tq{}, bxx, bxy, byy, bxw{}, byw{}, bww{};
  for (std::size_t k = 0; k < W; ++k) {
    const std::size_t j = i + k;
    im[k] = p.inv_mass[j];
    fx[k] = l.f[j].x(), fy[k] = l.f[j].y();
    const damping_block& b = l.block[j];
    bxx[k] = b.xx, bxy[k] = b.xy, byy[k] = b.yy;
    if constexpr (Rot) {
      ij[k] = p.rot.inv_inertia[j];
      tq[k] = l.torque[j];
      bxw[k] = b.xw, byw[k] = b.yw, bww[k] = b.ww;
    }
  }
  const vd ci = dt * im, cj = dt * ij;
  vd u0, u1, u2;
  implicit_increment<Rot>(ci, cj, fx, fy, tq, bxx, bxy, byy, bxw, byw, bww, u0, u1, u2);
  // The new velocities and leapfrog::move, lane by lane the same operations.
  vd vx, vy, w{}, r;
  for (std::size_t k = 0; k < W; ++k) {
    const std::size_t j = i + k;
    vx[k] = p.v[j].x() + u0[k];
    vy[k] = p.v[j].y() + u1[k];
    if constexpr (Rot) w[k] = p.rot.omega[j] + u2[k];
    r[k] = p.r[j];
  }
  vd move_r = dt * sqrt_lanes(vx * vx + vy * vy);
  if constexpr (Rot) {
    vd aw;
    for (std::size_t k = 0; k < W; ++k) aw[k] = std::abs(w[k]);
    move_r += dt * aw * r;
  }
  for (std::size_t k = 0; k < W; ++k) {
    const std::size_t j = i + k;
    p.v[j] = vec2(vx[k], vy[k]);
    p.x[j] += dt * p.v[j];
    if constexpr (Rot) {
      p.rot.omega[j] = w[k];
      p.rot.theta[j] += dt * w[k];
    }
    report_move(rep, j, move_r[k], r[k]);
  }
}

/// @brief The implicit groups over particles [first, last): returns where the whole groups end
/// (leapfrog::update does the rest one at a time).
template <bool Rot>
[[gnu::hot]] std::size_t implicit_groups(particle_store<Rot>& p, loads<Rot, true>& l, double dt,
                                         std::size_t first, std::size_t last, update_report& rep) {
  std::size_t i = first;
  for (; i + lanes <= last; i += lanes) implicit_group<Rot>(p, l, dt, i, rep);
  return i;
}

}  // namespace rockdem::integrate::detail::ROCKDEM_LEAPFROG_NS
#endif

#undef ROCKDEM_LEAPFROG_NS
#undef ROCKDEM_LEAPFROG_LANES
