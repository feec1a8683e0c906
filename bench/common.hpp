#pragma once
// Shared set-up and byte counts for the kernel benchmarks. Byte counts are the columns each
// kernel must stream per particle (or per list slot), assuming gathered partner data hits the
// cache; see bench/README.md.
#include <benchmark/benchmark.h>

#include "src/dem/dem_system.hpp"
#include "src/dem/workloads.hpp"

namespace pollen::bench {

inline DemSystem make_system(WorkloadKind kind, std::size_t n, int settle_steps = 2) {
  Workload w = make_workload(kind, n);
  DemSystem dem(w.config, std::move(w.particles));
  for (int s = 0; s < settle_steps; ++s) dem.step();
  return dem;
}

inline void set_rate(benchmark::State& st, double particles, double bytes_per_particle) {
  st.counters["particle_steps/s"] =
      benchmark::Counter(particles, benchmark::Counter::kIsIterationInvariantRate);
  st.counters["bytes/particle_step"] = bytes_per_particle;
  st.SetBytesProcessed(static_cast<int64_t>(st.iterations() * particles * bytes_per_particle));
}

// integrate: read x, v, w, F, T (15 doubles) + radius, 1/m (2 floats); write x, v, w (9 doubles).
inline constexpr double kIntegrateBytes = 15 * 8 + 2 * 4 + 9 * 8;  // 200
// contact, per particle: offsets (4), own x, v, w (72), radius and 1/m (8), F and T written (48);
// per slot: partner (4), stretch read and written (2 x 12).
inline constexpr double kContactBytesPerParticle = 4 + 72 + 8 + 48;  // 132
inline constexpr double kContactBytesPerSlot = 4 + 24;

}  // namespace pollen::bench
