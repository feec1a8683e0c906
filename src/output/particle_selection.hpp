#pragma once
// Which particles a snapshot keeps. A full-scale run holds 2.7e7 particles, so snapshots
// usually thin them: by id (every stride-th id, the same particles in every snapshot whatever
// order the store holds them in) and optionally by a box around the region of interest.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "src/particles/particle_store.hpp"
#include "src/particles/radix_sort.hpp"

namespace pollen::output {

struct ParticleSelection {
  struct Box {
    std::array<double, 3> lo, hi;  // [m]; a particle is inside if lo <= centre <= hi per axis
  };
  std::size_t stride = 1;     // keep ids with id % stride == 0 (0 is taken as 1)
  std::optional<Box> region;  // none: the whole box
};

/// Buffers of select_particles, kept by a caller that selects repeatedly: at 1e6 particles
/// the first touch of fresh buffers cost as much as the sort itself (bench_output).
struct SelectionScratch {
  std::vector<std::uint64_t> keys;
  std::vector<std::uint32_t> index;
  RadixSortScratch sort;
};

/// Store indices of the selected particles, in ascending id order; the result lives in
/// `scratch.index` until the next call. (32-bit: unique 32-bit ids bound the store's size.)
const std::vector<std::uint32_t>& select_particles(const ParticleStore& p,
                                                   const ParticleSelection& s,
                                                   SelectionScratch& scratch);

/// The same, with buffers of its own.
std::vector<std::size_t> select_particles(const ParticleStore& p, const ParticleSelection& s);

}  // namespace pollen::output
