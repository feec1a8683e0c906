// Selection and id ordering of snapshot particles (see particle_selection.hpp).
#include "src/output/particle_selection.hpp"

#include <algorithm>
#include <cstdint>

namespace pollen::output {

std::vector<std::size_t> select_particles(const ParticleStore& p, const ParticleSelection& s) {
  const std::size_t stride = std::max<std::size_t>(s.stride, 1);
  const auto inside = [&](std::size_t i) {
    if (!s.region) return true;
    const auto& [lo, hi] = *s.region;
    return lo[0] <= p.x[i] && p.x[i] <= hi[0] && lo[1] <= p.y[i] && p.y[i] <= hi[1] &&
           lo[2] <= p.z[i] && p.z[i] <= hi[2];
  };
  // Sort (id, index) pairs packed in one 64-bit key: ids are unique, so the order is total
  // and the sort compares plain integers, not p.id[] through an index. The index fits in 32
  // bits: unique 32-bit ids bound the store's size.
  std::vector<std::uint64_t> keys;
  keys.reserve(p.size() / stride + 1);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] % stride == 0 && inside(i)) keys.push_back(std::uint64_t(p.id[i]) << 32 | i);
  std::sort(keys.begin(), keys.end());
  std::vector<std::size_t> out(keys.size());
  for (std::size_t n = 0; n < keys.size(); ++n) out[n] = keys[n] & 0xffffffffu;
  return out;
}

}  // namespace pollen::output
