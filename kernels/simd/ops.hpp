#pragma once
// Branch-free helpers that take the same spelling for double and xsimd::batch<double>.
// xsimd 8.1 has scalar sqrt/min/max/fma but no scalar select: it is added here.
#include <immintrin.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <xsimd/xsimd.hpp>

namespace pollen::simd {

using Batch = xsimd::batch<double>;
inline constexpr std::size_t kWidth = Batch::size;
/// Lanes of T: 1 for the scalar tail (double), kWidth for a Batch.
template <class T>
constexpr std::uint32_t width() {
  if constexpr (std::is_same_v<T, double>) {
    return 1;
  } else {
    return T::size;
  }
}

inline double select(bool mask, double a, double b) {
  return mask ? a : b;
}
template <class A>
xsimd::batch<double, A> select(const xsimd::batch_bool<double, A>& mask,
                               const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b) {
  return xsimd::select(mask, a, b);
}

/// Lane-wise a and b.
inline bool both(bool a, bool b) {
  return a && b;
}
template <class A>
xsimd::batch_bool<double, A> both(const xsimd::batch_bool<double, A>& a,
                                  const xsimd::batch_bool<double, A>& b) {
  return a & b;
}

/// A mask as bits, lane k in bit k.
inline std::uint64_t bits(bool mask) {
  return mask ? 1u : 0u;
}
template <class A>
std::uint64_t bits(const xsimd::batch_bool<double, A>& mask) {
  using B = xsimd::batch_bool<double, A>;
#if defined(__AVX512F__)
  if constexpr (B::size == 8) return static_cast<std::uint64_t>(__mmask8(mask));
#endif
#if defined(__AVX__)
  if constexpr (B::size == 4) return static_cast<std::uint64_t>(_mm256_movemask_pd(__m256d(mask)));
#endif
  alignas(64) bool lanes[B::size];
  mask.store_aligned(lanes);
  std::uint64_t out = 0;
  for (std::size_t k = 0; k < B::size; ++k) out |= std::uint64_t(lanes[k]) << k;
  return out;
}

/// Whether any lane of a mask is set.
inline bool any(bool mask) {
  return mask;
}
template <class A>
bool any(const xsimd::batch_bool<double, A>& mask) {
  return xsimd::any(mask);
}

inline double sqrt(double a) {
  return std::sqrt(a);
}
template <class A>
xsimd::batch<double, A> sqrt(const xsimd::batch<double, A>& a) {
  return xsimd::sqrt(a);
}

inline double max(double a, double b) {
  return a > b ? a : b;
}
template <class A>
xsimd::batch<double, A> max(const xsimd::batch<double, A>& a, const xsimd::batch<double, A>& b) {
  return xsimd::max(a, b);
}

/// Sum of the lanes in a fixed order (so that a result does not depend on scheduling).
inline double lane_sum(double a) {
  return a;
}
template <class A>
double lane_sum(const xsimd::batch<double, A>& a) {
  alignas(64) double lanes[xsimd::batch<double, A>::size];
  a.store_aligned(lanes);
  double s = 0.0;
  for (double v : lanes) s += v;
  return s;
}

/// Largest lane (exact, so order does not matter).
inline double lane_max(double a) {
  return a;
}
template <class A>
double lane_max(const xsimd::batch<double, A>& a) {
  alignas(64) double lanes[xsimd::batch<double, A>::size];
  a.store_aligned(lanes);
  double m = lanes[0];
  for (double v : lanes) m = v > m ? v : m;
  return m;
}

}  // namespace pollen::simd
