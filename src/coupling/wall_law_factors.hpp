#pragma once
// The per-particle factors of coupling.gas_velocity = "wall_law" (kernels/coupling/wall_law.hpp,
// docs/coupling.md): in the half of a wall-adjacent cell between a stationary no-slip wall and
// the cell centre, the tangential gas velocity a particle sees is the velocity interpolated on
// the centre's plane times f(y*) / f(y*_P) of its distance from that wall. The factors are
// taken once per coupling interval, from the positions and the k field at its start, and used
// unchanged by the drag coefficients, the deposit and the forces: the weights of the force
// and of the deposit are then the same, so the momentum exchange stays exact although k
// changes in the gas step between the two.
#include <array>
#include <optional>
#include <vector>

#include "kernels/coupling/wall_law.hpp"
#include "kernels/gas/k_epsilon.hpp"
#include "src/gas/boundaries.hpp"
#include "src/gas/grid.hpp"
#include "src/particles/particle_store.hpp"

namespace pollen::coupling {

struct WallLawFactors {
  std::array<bool, 6> no_slip{};  // faces (x_min .. z_max) with a stationary no-slip wall
  /// Per wall-normal axis n, per particle: the factor of the wall along n whose half cell the
  /// particle is in, 1 elsewhere. Float: the factor only scales weights, and 12 bytes per
  /// particle is what the scratch costs.
  std::array<std::vector<float>, 3> factor;
  /// (d factor / dy) / factor along the wall distance y, per particle and wall-normal axis
  /// (0 outside the near-wall halves): the wall law's shear at the particle is the seen
  /// velocity times this (the lift's vorticity, docs/near_wall.md).
  std::array<std::vector<float>, 3> log_slope;
  /// Per wall-normal axis, per cell (padded layout): f(y*_P) of the cell centre, computed for
  /// the cells next to a stationary no-slip wall along that axis only.
  std::array<gas::Field, 3> centre;
  /// Spalding's profile, tabulated for the constants in use (built at the first use).
  std::optional<SpaldingProfile> profile;
};

/// The wall distance of the centre of the cell next to the wall at 0 (side 0) or at size[n]
/// (side 1) along axis n: half that cell's width.
inline double wall_centre_distance(const gas::Grid& g, int n, int side) {
  return 0.5 * g.width(n, side ? g.cells[n] : 1);
}

/// Which wall's half cell a coordinate x along axis n lies in: 0 for the face at 0, 1 for the
/// face at size[n], -1 for none (or a face that is not a stationary no-slip wall).
inline int wall_half_cell(const gas::Grid& g, const std::array<bool, 6>& no_slip, int n, double x) {
  if (no_slip[2 * n] && x < wall_centre_distance(g, n, 0)) return 0;
  if (no_slip[2 * n + 1] && x > g.size[n] - wall_centre_distance(g, n, 1)) return 1;
  return -1;
}

/// The faces whose walls are no-slip and at rest (moving and slip walls are left to the
/// interpolation: their profile is not the law of the wall at rest).
std::array<bool, 6> stationary_no_slip_faces(const gas::Boundaries& b);

/// The factors of every particle from the k of its cell (u* = C_mu^(1/4) k^(1/2)), the
/// kinematic viscosity nu and the wall area fraction of the boundary face under its cell
/// (kernels/coupling/wall_law.hpp: blended_wall_factor).
void compute_wall_law_factors(const gas::Grid& g, const gas::Boundaries& b, const gas::Field& k,
                              double nu, const gas::KEpsilonConstants& c, const ParticleStore& p,
                              WallLawFactors& out);

}  // namespace pollen::coupling
