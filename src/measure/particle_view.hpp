#pragma once
// What the synthetic measurements read of the particles: non-owning spans over the columns
// they need. A view lets the same measurement run on a ParticleStore, on a snapshot read from
// a file, or on a test's hand-made columns. All spans of one view have the same length;
// the velocity spans may be empty for a measurement that needs no velocity (laser tomography).
#include <cstddef>
#include <span>

#include "src/particles/particle_store.hpp"

namespace pollen::measure {

struct ParticleView {
  std::span<const double> x, y, z;     // centre position [m]
  std::span<const double> vx, vy, vz;  // velocity [m/s]
  std::span<const float> radius;       // radius of the particle or parcel [m]

  std::size_t size() const { return x.size(); }
  bool has_velocity() const { return vx.size() == x.size() && vz.size() == x.size(); }
};

/// A view of every particle of `p`. ParticleStore velocities are those of the half step
/// (leapfrog), which is what a snapshot between steps holds.
inline ParticleView view_of(const ParticleStore& p) {
  return {.x = p.x, .y = p.y, .z = p.z, .vx = p.vx, .vy = p.vy, .vz = p.vz, .radius = p.radius};
}

}  // namespace pollen::measure
