#pragma once
// Records of six doubles, (a.x, a.y, a.z, b.x, b.y, b.z), one per particle or pair: a contact
// force and torque side by side. The contact sums add a pair's force and torque to two
// particles; as one record each, that is two vector read-modify-writes per particle (a 4-lane
// and a 2-lane vector) instead of six scalar ones on six columns (bench/README.md).
//
// Record k of an array starts at element 6 k. The vector code only moves and adds lanes
// element by element, so every component's sums round exactly as scalar code would.
#include <immintrin.h>

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "kernels/simd/ops.hpp"
#include "kernels/vec3.hpp"

namespace pollen::simd {

inline constexpr std::size_t kRecord = 6;  // doubles per record

/// One record in registers, added as a whole.
struct Record {
#if defined(__AVX__)
  __m256d head;  // a.x a.y a.z b.x
  __m128d tail;  // b.y b.z
  static Record load(const double* r) {
    return {_mm256_loadu_pd(r), _mm_loadu_pd(r + 4)};
  }
  void store(double* r) const {
    _mm256_storeu_pd(r, head);
    _mm_storeu_pd(r + 4, tail);
  }
  static Record of(const Vec3<double>& a, const Vec3<double>& b) {
    return {_mm256_setr_pd(a.x, a.y, a.z, b.x), _mm_setr_pd(b.y, b.z)};
  }
  Record& operator+=(const Record& o) {
    head = _mm256_add_pd(head, o.head);
    tail = _mm_add_pd(tail, o.tail);
    return *this;
  }
  /// (-a, b): a pair's record for the partner when both see the same b (equal radii). Adding
  /// -a is subtracting a, bit for bit.
  Record with_a_negated() const {
    return {_mm256_xor_pd(head, _mm256_setr_pd(-0.0, -0.0, -0.0, 0.0)), tail};
  }
  /// Whether some element is not +0.
  bool any_bits() const {
    const __m256i h = _mm256_castpd_si256(head);
    const __m128i t = _mm_castpd_si128(tail);
    return !_mm256_testz_si256(h, h) || !_mm_testz_si128(t, t);
  }
#else
  double v[kRecord];
  static Record load(const double* r) {
    Record o;
    for (std::size_t c = 0; c < kRecord; ++c) o.v[c] = r[c];
    return o;
  }
  void store(double* r) const {
    for (std::size_t c = 0; c < kRecord; ++c) r[c] = v[c];
  }
  static Record of(const Vec3<double>& a, const Vec3<double>& b) {
    return {{a.x, a.y, a.z, b.x, b.y, b.z}};
  }
  Record& operator+=(const Record& o) {
    for (std::size_t c = 0; c < kRecord; ++c) v[c] += o.v[c];
    return *this;
  }
  Record with_a_negated() const {
    return {{-v[0], -v[1], -v[2], v[3], v[4], v[5]}};
  }
  bool any_bits() const {
    std::uint64_t bits = 0;
    for (double c : v) bits |= __builtin_bit_cast(std::uint64_t, c);
    return bits != 0;
  }
#endif
};

namespace detail {
#if defined(__AVX__)
// Lanes 0..3 of (a, b) as four records at r, r + 6, r + 12, r + 18: a 4 x 4 transpose of
// (a.x, a.y, a.z, b.x) and a 4 x 2 one of (b.y, b.z).
inline void store_records4(double* r, __m256d ax, __m256d ay, __m256d az, __m256d bx, __m256d by,
                           __m256d bz) {
  const __m256d t0 = _mm256_unpacklo_pd(ax, ay);  // ax0 ay0 ax2 ay2
  const __m256d t1 = _mm256_unpackhi_pd(ax, ay);  // ax1 ay1 ax3 ay3
  const __m256d t2 = _mm256_unpacklo_pd(az, bx);  // az0 bx0 az2 bx2
  const __m256d t3 = _mm256_unpackhi_pd(az, bx);  // az1 bx1 az3 bx3
  const __m256d u0 = _mm256_unpacklo_pd(by, bz);  // by0 bz0 by2 bz2
  const __m256d u1 = _mm256_unpackhi_pd(by, bz);  // by1 bz1 by3 bz3
  _mm256_storeu_pd(r, _mm256_permute2f128_pd(t0, t2, 0x20));
  _mm_storeu_pd(r + 4, _mm256_castpd256_pd128(u0));
  _mm256_storeu_pd(r + 6, _mm256_permute2f128_pd(t1, t3, 0x20));
  _mm_storeu_pd(r + 10, _mm256_castpd256_pd128(u1));
  _mm256_storeu_pd(r + 12, _mm256_permute2f128_pd(t0, t2, 0x31));
  _mm_storeu_pd(r + 16, _mm256_extractf128_pd(u0, 1));
  _mm256_storeu_pd(r + 18, _mm256_permute2f128_pd(t1, t3, 0x31));
  _mm_storeu_pd(r + 22, _mm256_extractf128_pd(u1, 1));
}

// The inverse of store_records4.
inline void load_records4(const double* r, __m256d& ax, __m256d& ay, __m256d& az, __m256d& bx,
                          __m256d& by, __m256d& bz) {
  const __m256d r0 = _mm256_loadu_pd(r), r1 = _mm256_loadu_pd(r + 6);
  const __m256d r2 = _mm256_loadu_pd(r + 12), r3 = _mm256_loadu_pd(r + 18);
  const __m256d t0 = _mm256_permute2f128_pd(r0, r2, 0x20);  // ax0 ay0 ax2 ay2
  const __m256d t1 = _mm256_permute2f128_pd(r1, r3, 0x20);  // ax1 ay1 ax3 ay3
  const __m256d t2 = _mm256_permute2f128_pd(r0, r2, 0x31);  // az0 bx0 az2 bx2
  const __m256d t3 = _mm256_permute2f128_pd(r1, r3, 0x31);  // az1 bx1 az3 bx3
  ax = _mm256_unpacklo_pd(t0, t1);
  ay = _mm256_unpackhi_pd(t0, t1);
  az = _mm256_unpacklo_pd(t2, t3);
  bx = _mm256_unpackhi_pd(t2, t3);
  const __m256d u0 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(r + 4)),
                                          _mm_loadu_pd(r + 16), 1);  // by0 bz0 by2 bz2
  const __m256d u1 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(r + 10)),
                                          _mm_loadu_pd(r + 22), 1);  // by1 bz1 by3 bz3
  by = _mm256_unpacklo_pd(u0, u1);
  bz = _mm256_unpackhi_pd(u0, u1);
}
#endif
}  // namespace detail

/// Stores lane k of (a, b) as record k at r (T = double: one record).
template <class T>
void store_records(double* r, const Vec3<T>& a, const Vec3<T>& b) {
  if constexpr (std::is_same_v<T, double>) {
    r[0] = a.x, r[1] = a.y, r[2] = a.z, r[3] = b.x, r[4] = b.y, r[5] = b.z;
#if defined(__AVX512F__)
  } else if constexpr (T::size == 8) {
    const auto lo = [](const T& v) { return _mm512_castpd512_pd256(v); };
    const auto hi = [](const T& v) { return _mm512_extractf64x4_pd(v, 1); };
    detail::store_records4(r, lo(a.x), lo(a.y), lo(a.z), lo(b.x), lo(b.y), lo(b.z));
    detail::store_records4(r + 4 * kRecord, hi(a.x), hi(a.y), hi(a.z), hi(b.x), hi(b.y), hi(b.z));
#endif
#if defined(__AVX__)
  } else if constexpr (T::size == 4) {
    detail::store_records4(r, a.x, a.y, a.z, b.x, b.y, b.z);
#endif
  } else {
    const T* columns[kRecord] = {&a.x, &a.y, &a.z, &b.x, &b.y, &b.z};
    for (std::size_t c = 0; c < kRecord; ++c) {
      alignas(64) double lanes[T::size];
      columns[c]->store_aligned(lanes);
      for (std::size_t k = 0; k < T::size; ++k) r[k * kRecord + c] = lanes[k];
    }
  }
}

/// Loads records 0 .. W of r into the lanes of (a, b) (T = double: one record).
template <class T>
void load_records(const double* r, Vec3<T>& a, Vec3<T>& b) {
  if constexpr (std::is_same_v<T, double>) {
    a = {r[0], r[1], r[2]};
    b = {r[3], r[4], r[5]};
#if defined(__AVX512F__)
  } else if constexpr (T::size == 8) {
    __m256d lo[6], hi[6];
    detail::load_records4(r, lo[0], lo[1], lo[2], lo[3], lo[4], lo[5]);
    detail::load_records4(r + 4 * kRecord, hi[0], hi[1], hi[2], hi[3], hi[4], hi[5]);
    const auto join = [&](int c) {
      return T(_mm512_insertf64x4(_mm512_castpd256_pd512(lo[c]), hi[c], 1));
    };
    a = {join(0), join(1), join(2)};
    b = {join(3), join(4), join(5)};
#endif
#if defined(__AVX__)
  } else if constexpr (T::size == 4) {
    __m256d c[6];
    detail::load_records4(r, c[0], c[1], c[2], c[3], c[4], c[5]);
    a = {T(c[0]), T(c[1]), T(c[2])};
    b = {T(c[3]), T(c[4]), T(c[5])};
#endif
  } else {
    T* columns[kRecord] = {&a.x, &a.y, &a.z, &b.x, &b.y, &b.z};
    for (std::size_t c = 0; c < kRecord; ++c) {
      alignas(64) double lanes[T::size];
      for (std::size_t k = 0; k < T::size; ++k) lanes[k] = r[k * kRecord + c];
      *columns[c] = T::load_aligned(lanes);
    }
  }
}

}  // namespace pollen::simd
