#pragma once
// Branch-free helpers that take the same spelling for double and xsimd::batch<double>.
// xsimd 8.1 has scalar sqrt/min/max/fma but no scalar select: it is added here.
#include <cmath>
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
