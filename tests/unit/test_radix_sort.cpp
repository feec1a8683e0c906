// Radix sort against std::stable_sort, for several key widths and sizes across chunk edges.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <numeric>

#include "src/particles/radix_sort.hpp"
#include "src/util/random.hpp"

namespace pollen {
namespace {

TEST(RadixSort, MatchesStableSortForManyKeyWidths) {
  for (unsigned bits : {1u, 7u, 8u, 13u, 33u, 40u}) {
    for (std::size_t n : {0ul, 1ul, 1000ul, 65536ul, 200001ul}) {
      std::vector<std::uint64_t> keys(n);
      for (std::size_t i = 0; i < n; ++i)
        keys[i] = mix64(i * 31 + bits) & ((std::uint64_t{1} << bits) - 1);
      std::vector<std::uint32_t> values(n);
      std::iota(values.begin(), values.end(), 0u);
      std::vector<std::uint32_t> expected = values;
      std::stable_sort(expected.begin(), expected.end(),
                       [&](auto a, auto b) { return keys[a] < keys[b]; });
      RadixSortScratch scratch;
      auto sorted = keys;
      radix_sort(sorted, values, bits, scratch);
      ASSERT_EQ(values, expected) << bits << " bits, n = " << n;
      ASSERT_TRUE(std::is_sorted(sorted.begin(), sorted.end()));
    }
  }
}

}  // namespace
}  // namespace pollen
