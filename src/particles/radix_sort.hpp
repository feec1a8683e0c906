#pragma once
// Stable radix sort of 64-bit keys carrying 32-bit values: one parallel pass by the most
// significant 8 bits over fixed chunks (oneTBB), then each of the 256 buckets sorted by the
// remaining bits on its own (least significant digit first), the buckets in parallel. The
// result does not depend on the thread count: chunk boundaries are fixed, every scatter offset
// comes from histograms summed in chunk order, and a bucket is sorted by one thread.
#include <cstdint>
#include <vector>

namespace pollen {

struct RadixSortScratch {
  std::vector<std::uint64_t> keys_tmp;
  std::vector<std::uint32_t> values_tmp;
  std::vector<std::uint32_t> histograms;  // chunk x 256
};

/// Sorts keys[0..n) ascending (stable), permuting values alongside. Every key must be below
/// 2^key_bits: only those bits are examined.
void radix_sort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values,
                unsigned key_bits, RadixSortScratch& scratch);

}  // namespace pollen
