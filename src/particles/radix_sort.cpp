#include "src/particles/radix_sort.hpp"

#include <tbb/blocked_range.h>

#include <algorithm>

#include "src/util/parallel.hpp"

namespace pollen {
namespace {
constexpr std::size_t kChunk = 1 << 16;
constexpr unsigned kDigitBits = 8;
constexpr std::size_t kBuckets = 1u << kDigitBits;
}  // namespace

void radix_sort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values,
                unsigned key_bits, RadixSortScratch& s) {
  const std::size_t n = keys.size();
  s.keys_tmp.resize(n);
  s.values_tmp.resize(n);
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  s.histograms.assign(chunks * kBuckets, 0);
  const unsigned passes = (std::max(key_bits, 1u) + kDigitBits - 1) / kDigitBits;

  std::uint64_t* src_k = keys.data();
  std::uint32_t* src_v = values.data();
  std::uint64_t* dst_k = s.keys_tmp.data();
  std::uint32_t* dst_v = s.values_tmp.data();
  for (unsigned pass = 0; pass < passes; ++pass) {
    const unsigned shift = pass * kDigitBits;
    auto digit = [shift](std::uint64_t k) { return (k >> shift) & (kBuckets - 1); };
    parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
      for (std::size_t c = r.begin(); c != r.end(); ++c) {
        std::uint32_t* h = &s.histograms[c * kBuckets];
        std::fill(h, h + kBuckets, 0u);
        const std::size_t e = std::min(n, (c + 1) * kChunk);
        for (std::size_t i = c * kChunk; i < e; ++i) ++h[digit(src_k[i])];
      }
    });
    // Exclusive prefix in (digit, chunk) order: chunk c's first slot for digit d.
    std::uint32_t running = 0;
    for (std::size_t d = 0; d < kBuckets; ++d) {
      for (std::size_t c = 0; c < chunks; ++c) {
        const std::uint32_t count = s.histograms[c * kBuckets + d];
        s.histograms[c * kBuckets + d] = running;
        running += count;
      }
    }
    parallel_for(tbb::blocked_range<std::size_t>(0, chunks, 1), [&](const auto& r) {
      for (std::size_t c = r.begin(); c != r.end(); ++c) {
        std::uint32_t* h = &s.histograms[c * kBuckets];
        const std::size_t e = std::min(n, (c + 1) * kChunk);
        for (std::size_t i = c * kChunk; i < e; ++i) {
          const std::uint32_t to = h[digit(src_k[i])]++;
          dst_k[to] = src_k[i];
          dst_v[to] = src_v[i];
        }
      }
    });
    std::swap(src_k, dst_k);
    std::swap(src_v, dst_v);
  }
  if (src_k != keys.data()) {  // odd number of passes: the result is in the scratch
    keys.swap(s.keys_tmp);
    values.swap(s.values_tmp);
  }
}

}  // namespace pollen
