// Selection and id ordering of snapshot particles (see particle_selection.hpp).
#include "src/output/particle_selection.hpp"

#include <algorithm>
#include <cstdint>

namespace pollen::output {

const std::vector<std::uint32_t>& select_particles(const ParticleStore& p,
                                                   const ParticleSelection& s,
                                                   SelectionScratch& scratch) {
  const std::size_t stride = std::max<std::size_t>(s.stride, 1);
  const auto inside = [&](std::size_t i) {
    if (!s.region) return true;
    const auto& [lo, hi] = *s.region;
    return lo[0] <= p.x[i] && p.x[i] <= hi[0] && lo[1] <= p.y[i] && p.y[i] <= hi[1] &&
           lo[2] <= p.z[i] && p.z[i] <= hi[2];
  };
  auto& keys = scratch.keys;
  auto& index = scratch.index;
  keys.clear();
  index.clear();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] % stride == 0 && inside(i)) {
      keys.push_back(p.id[i]);
      index.push_back(static_cast<std::uint32_t>(i));
    }
  // The cell list's radix sort (deterministic, parallel): at 1e6 particles std::sort of
  // (id, index) pairs took 2/3 of a whole snapshot's time (bench_output).
  radix_sort(keys, index, 32, scratch.sort);
  return index;
}

std::vector<std::size_t> select_particles(const ParticleStore& p, const ParticleSelection& s) {
  SelectionScratch scratch;
  const auto& index = select_particles(p, s, scratch);
  return {index.begin(), index.end()};
}

}  // namespace pollen::output
