#pragma once
// Counter-based random numbers: the value for (seed, stream, counter) is a pure function, so
// generation can run in any order or in parallel and still give the same particles. SplitMix64
// finaliser (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number generators").
#include <cstdint>

namespace pollen {

inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// Uniform double in [0, 1) from (seed, counter), 53 random bits.
inline double uniform01(std::uint64_t seed, std::uint64_t counter) {
  return static_cast<double>(mix64(mix64(seed) ^ counter) >> 11) * 0x1.0p-53;
}

}  // namespace pollen
