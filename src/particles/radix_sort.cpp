#include "src/particles/radix_sort.hpp"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

#include "src/util/parallel.hpp"

namespace pollen {
namespace {
constexpr std::size_t kChunk = 1 << 16;
constexpr unsigned kDigitBits = 8;
constexpr std::size_t kBuckets = 1u << kDigitBits;
// Buckets this small are sorted by insertion (stable) instead of by digit passes, whose
// histograms would cost more than the elements.
constexpr std::size_t kInsertionMax = 32;

// The first pass, by the most significant digit (bits [shift, shift + 8) of every key): a
// stable scatter of src into dst over fixed chunks in parallel, each digit's slots from the
// per-chunk histograms summed in (digit, chunk) order. bucket_start[d] is digit d's first slot.
void top_digit_pass(const std::uint64_t* src_k, const std::uint32_t* src_v, std::uint64_t* dst_k,
                    std::uint32_t* dst_v, std::size_t n, unsigned shift,
                    std::vector<std::uint32_t>& histograms,
                    std::array<std::uint32_t, kBuckets + 1>& bucket_start) {
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  histograms.assign(chunks * kBuckets, 0);
  auto digit = [shift](std::uint64_t k) { return (k >> shift) & (kBuckets - 1); };
  parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      std::uint32_t* h = &histograms[c * kBuckets];
      const std::size_t e = std::min(n, (c + 1) * kChunk);
      for (std::size_t i = c * kChunk; i < e; ++i) ++h[digit(src_k[i])];
    }
  });
  std::uint32_t running = 0;
  for (std::size_t d = 0; d < kBuckets; ++d) {
    bucket_start[d] = running;
    for (std::size_t c = 0; c < chunks; ++c) {
      const std::uint32_t count = histograms[c * kBuckets + d];
      histograms[c * kBuckets + d] = running;
      running += count;
    }
  }
  bucket_start[kBuckets] = running;
  parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
    for (std::size_t c = r.begin(); c != r.end(); ++c) {
      std::uint32_t* h = &histograms[c * kBuckets];
      const std::size_t e = std::min(n, (c + 1) * kChunk);
      for (std::size_t i = c * kChunk; i < e; ++i) {
        const std::uint32_t to = h[digit(src_k[i])]++;
        dst_k[to] = src_k[i];
        dst_v[to] = src_v[i];
      }
    }
  });
}

// Sorts one bucket of m elements stably by bits [0, bits), serially: digit passes of up to 8
// bits that alternate between (a_k, a_v) and (b_k, b_v), which must both hold m elements.
// The result lands in b if `want_b`, else in a (a bucket fits in the cache: a copy is cheap).
void sort_bucket(std::uint64_t* a_k, std::uint32_t* a_v, std::uint64_t* b_k, std::uint32_t* b_v,
                 std::size_t m, unsigned bits, bool want_b) {
  std::uint64_t* src_k = a_k;
  std::uint32_t* src_v = a_v;
  if (m <= kInsertionMax) {
    for (std::size_t i = 1; i < m; ++i) {
      const std::uint64_t k = a_k[i];
      const std::uint32_t v = a_v[i];
      std::size_t j = i;
      for (; j > 0 && a_k[j - 1] > k; --j) {
        a_k[j] = a_k[j - 1];
        a_v[j] = a_v[j - 1];
      }
      a_k[j] = k;
      a_v[j] = v;
    }
  } else {
    std::uint64_t* dst_k = b_k;
    std::uint32_t* dst_v = b_v;
    std::array<std::uint32_t, kBuckets> h;
    for (unsigned shift = 0; shift < bits; shift += kDigitBits) {
      const std::uint64_t mask = (std::uint64_t{1} << std::min(kDigitBits, bits - shift)) - 1;
      h.fill(0);
      for (std::size_t i = 0; i < m; ++i) ++h[(src_k[i] >> shift) & mask];
      std::uint32_t running = 0;
      for (auto& c : h) running += std::exchange(c, running);
      for (std::size_t i = 0; i < m; ++i) {
        const std::uint32_t to = h[(src_k[i] >> shift) & mask]++;
        dst_k[to] = src_k[i];
        dst_v[to] = src_v[i];
      }
      std::swap(src_k, dst_k);
      std::swap(src_v, dst_v);
    }
  }
  std::uint64_t* to_k = want_b ? b_k : a_k;
  std::uint32_t* to_v = want_b ? b_v : a_v;
  if (src_k != to_k) {
    std::memcpy(to_k, src_k, m * sizeof(std::uint64_t));
    std::memcpy(to_v, src_v, m * sizeof(std::uint32_t));
  }
}
}  // namespace

void radix_sort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values,
                unsigned key_bits, RadixSortScratch& s) {
  const std::size_t n = keys.size();
  s.keys_tmp.resize(n);
  s.values_tmp.resize(n);
  if (n == 0) return;
  const unsigned bits = std::max(key_bits, 1u);
  const unsigned top_shift = bits > kDigitBits ? bits - kDigitBits : 0;
  std::array<std::uint32_t, kBuckets + 1> bucket_start;
  top_digit_pass(keys.data(), values.data(), s.keys_tmp.data(), s.values_tmp.data(), n, top_shift,
                 s.histograms, bucket_start);
  // The rest of the key per bucket, in parallel: with a slowest key dimension of a few hundred
  // cells a bucket is about a plane of particles, which fits in the cache, so only the first
  // pass moves the keys through memory (least-significant-digit passes over the whole array
  // took one trip each). The buckets' passes end in `keys` where their count is odd, which
  // then needs no copy.
  const unsigned passes = (top_shift + kDigitBits - 1) / kDigitBits;
  const bool in_keys = passes % 2 == 1;
  if (top_shift > 0) {
    parallel_for(tbb::blocked_range<std::size_t>(0, kBuckets, 1), [&](const auto& r) {
      for (std::size_t d = r.begin(); d != r.end(); ++d) {
        const std::size_t b0 = bucket_start[d], m = bucket_start[d + 1] - b0;
        sort_bucket(s.keys_tmp.data() + b0, s.values_tmp.data() + b0, keys.data() + b0,
                    values.data() + b0, m, top_shift, in_keys);
      }
    });
  }
  if (top_shift == 0 || !in_keys) {
    keys.swap(s.keys_tmp);
    values.swap(s.values_tmp);
  }
}

}  // namespace pollen
