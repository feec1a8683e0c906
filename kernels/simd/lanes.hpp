#pragma once
// Loop skeleton for data-parallel kernels: a vector body over whole batches and a scalar tail.
// The body is written once as a generic lambda taking a Lane<T>; T is double in the tail and
// xsimd::batch<double> in the body. Because ranges are split on batch boundaries by the callers,
// each element takes the same path (body or tail) whatever the thread partition is.
#include <immintrin.h>

#include <cstdint>
#include <type_traits>

#include "kernels/simd/ops.hpp"

namespace pollen::simd {

template <class T>
struct Lane {
  std::size_t i;
  static constexpr bool kScalar = std::is_same_v<T, double>;

  template <class U>
  T load(const U* p) const {
    if constexpr (kScalar) {
      return static_cast<double>(p[i]);
    } else if constexpr (std::is_same_v<U, double>) {
      return T::load_unaligned(p + i);
    } else {
      alignas(64) double tmp[T::size];
      for (std::size_t k = 0; k < T::size; ++k) tmp[k] = static_cast<double>(p[i + k]);
      return T::load_aligned(tmp);
    }
  }
  void store(double* p, const T& v) const {
    if constexpr (kScalar) {
      p[i] = v;
    } else {
      v.store_unaligned(p + i);
    }
  }
};

template <class Body>
void for_each_lane(std::size_t begin, std::size_t end, Body&& body) {
  std::size_t i = begin;
  for (; i + kWidth <= end; i += kWidth) body(Lane<Batch>{i});
  for (; i < end; ++i) body(Lane<double>{i});
}

/// Gathers p[idx[0..W)] into a value of type T (scalar: one element). Uses the hardware gather
/// of AVX2 / AVX-512 where the batch is 4 / 8 doubles wide; the values are the same either way.
template <class T, class U>
T gather(const U* p, const std::uint32_t* idx) {
  if constexpr (std::is_same_v<T, double>) {
    return static_cast<double>(p[idx[0]]);
  } else {
#if defined(__AVX512F__)
    if constexpr (T::size == 8) {
      const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx));
      if constexpr (std::is_same_v<U, double>) {
        return T(_mm512_i32gather_pd(vi, p, 8));
      } else {
        return T(_mm512_cvtps_pd(_mm256_i32gather_ps(p, vi, 4)));
      }
    }
#endif
#if defined(__AVX2__)
    if constexpr (T::size == 4) {
      const __m128i vi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(idx));
      if constexpr (std::is_same_v<U, double>) {
        return T(_mm256_i32gather_pd(p, vi, 8));
      } else {
        return T(_mm256_cvtps_pd(_mm_i32gather_ps(p, vi, 4)));
      }
    }
#endif
    alignas(64) double tmp[T::size];
    for (std::size_t k = 0; k < T::size; ++k) tmp[k] = static_cast<double>(p[idx[k]]);
    return T::load_aligned(tmp);
  }
}

/// Loads W contiguous floats (or one) widened to double.
template <class T>
T load_widened(const float* p) {
  if constexpr (std::is_same_v<T, double>) {
    return static_cast<double>(*p);
  } else {
    alignas(64) double tmp[T::size];
    for (std::size_t k = 0; k < T::size; ++k) tmp[k] = static_cast<double>(p[k]);
    return T::load_aligned(tmp);
  }
}

/// Stores W doubles (or one) narrowed to float.
template <class T>
void store_narrowed(float* p, const T& v) {
  if constexpr (std::is_same_v<T, double>) {
    *p = static_cast<float>(v);
  } else {
    alignas(64) double tmp[T::size];
    v.store_aligned(tmp);
    for (std::size_t k = 0; k < T::size; ++k) p[k] = static_cast<float>(tmp[k]);
  }
}

/// Scatters W doubles (or one) narrowed to float to p[idx[0..W)].
template <class T>
void scatter_narrowed(float* p, const std::uint32_t* idx, const T& v) {
  if constexpr (std::is_same_v<T, double>) {
    p[idx[0]] = static_cast<float>(v);
  } else {
    alignas(64) double tmp[T::size];
    v.store_aligned(tmp);
    for (std::size_t k = 0; k < T::size; ++k) p[idx[k]] = static_cast<float>(tmp[k]);
  }
}

}  // namespace pollen::simd
