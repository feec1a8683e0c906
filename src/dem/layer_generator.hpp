#pragma once
// Random layer of equal spheres at rest: random sequential addition (each new centre uniform in
// the region, rejected if it overlaps an earlier sphere) until the target solid fraction is
// reached. Deterministic for a seed. RSA jams near 38 % solid fraction; above ~30 % the
// rejection rate climbs steeply, so the generator refuses targets above 0.30.
#include <array>
#include <cstdint>

#include "src/particles/particle_store.hpp"

namespace pollen {

struct LayerSpec {
  std::array<double, 3> lo{}, hi{};  // region that holds the sphere centres' spheres [m]
  double solid_fraction = 0.15;
  double diameter = 70e-6;  // [m]
  double density = 1000.0;  // [kg/m^3]
  std::uint64_t seed = 1;
  std::size_t max_particles = 0;  // cap (0 = none): the layer is then cut short of the fraction
};

/// Appends the layer to `p` (ids continue from p.size()). Returns the number added. Throws
/// std::invalid_argument for an impossible spec, std::runtime_error if jammed.
std::size_t generate_layer(const LayerSpec& spec, ParticleStore& p);

}  // namespace pollen
