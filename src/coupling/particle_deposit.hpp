#pragma once
// Particle -> gas-cell deposition (void fraction, interphase force), deterministic for any
// thread count: the particles are split into a fixed number of chunks (independent of the
// threads), each chunk sums into its own dense copy of the field in particle order, and the
// copies are added cell by cell in chunk order.
#include <array>
#include <cstddef>
#include <vector>

#include "src/gas/grid.hpp"
#include "src/particles/particle_store.hpp"

namespace pollen::coupling {

enum class VoidFractionMethod {
  cell_counting,  // each particle's volume in the cell holding its centre (the paper's)
  smoothed,       // trilinear (cloud-in-cell) over the 8 cells around the centre
};

/// Cell of the gas grid holding a point (1-based interior indices, clamped into the box).
std::array<int, 3> cell_of(const gas::Grid& g, double x, double y, double z);

class ParticleDeposit {
 public:
  static constexpr std::size_t kChunks = 16;  // fixed: the sums must not depend on threads

  /// Void fraction eps = 1 - (particle volume in the cell) / V_cell, in every interior cell;
  /// ghost cells copy their interior neighbour. Returns the smallest eps found.
  double void_fraction(const gas::Grid& g, const ParticleStore& p, VoidFractionMethod method,
                       gas::Field& eps);

  /// Force per unit volume on the gas in each cell, -sum of the fluid force on the particles
  /// whose centre is in the cell (cell counting, so the sum balances exactly) [N/m^3].
  void interphase_force(const gas::Grid& g, const ParticleStore& p,
                        std::array<gas::Field, 3>& force_on_gas);

 private:
  std::vector<double> m_chunk_sums;  // kChunks x (padded cells) x components
};

}  // namespace pollen::coupling
