#pragma once
// Stable least-significant-digit radix sort of 64-bit keys carrying 32-bit values, parallel
// over fixed chunks with oneTBB. The result does not depend on the thread count: chunk
// boundaries are fixed, and every digit's scatter offsets come from per-chunk histograms
// summed in chunk order.
#include <cstdint>
#include <vector>

namespace pollen {

struct RadixSortScratch {
  std::vector<std::uint64_t> keys_tmp;
  std::vector<std::uint32_t> values_tmp;
  std::vector<std::uint32_t> histograms;  // chunk x 256
};

/// Sorts keys[0..n) ascending (stable), permuting values alongside. Only the low `key_bits`
/// bits of the keys are examined, rounded up to whole bytes.
void radix_sort(std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& values,
                unsigned key_bits, RadixSortScratch& scratch);

}  // namespace pollen
