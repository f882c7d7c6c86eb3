#pragma once
/// @file
/// @brief Helpers for the short SIMD groups of the hot loops (GCC/Clang vector types of doubles).

#include <cmath>
#include <cstddef>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

/// Defined where rockdem's hot SIMD loops are compiled a second time for AVX2 (GCC on x86-64,
/// the build not targeting AVX itself), to be picked at run time where the processor has it:
/// sim/bond_loop.inl, integrate/leapfrog_group.inl, settings::wide_lanes.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX__)
#define ROCKDEM_AVX2_COPIES 1
#endif

namespace rockdem::detail {

#if defined(ROCKDEM_AVX2_COPIES)
/// @brief Whether this processor (and its operating system) runs AVX2; asked once.
inline bool processor_has_avx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

#if defined(__GNUC__)
/// @brief Lane-wise square root of a vector of doubles: one sqrtpd where the target has it (IEEE
/// square roots are correctly rounded, so the bits are std::sqrt's lane by lane, without the
/// errno branch that a scalar std::sqrt keeps).
template <class V>
[[gnu::always_inline]] inline V lane_sqrt(const V& v) {
  constexpr std::size_t W = sizeof(V) / sizeof(double);
#if defined(__SSE2__)
  if constexpr (W == 2) return V(_mm_sqrt_pd(__m128d(v)));
#endif
#if defined(__AVX__)
  if constexpr (W == 4) return V(_mm256_sqrt_pd(__m256d(v)));
#endif
  V r;
  for (std::size_t i = 0; i < W; ++i) r[i] = std::sqrt(v[i]);
  return r;
}
#endif

}  // namespace rockdem::detail
