#pragma once
/// @file
/// @brief Helpers for the short SIMD groups of the hot loops (GCC/Clang vector types of doubles).

#include <cmath>
#include <cstddef>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace rockdem::detail {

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
