#pragma once
// How a particle sees the gas velocity: a fixed linear combination of face velocities. The
// same weights carry the particle's drag back to those faces (particle_deposit.hpp), so the
// force on the particles and the source in the gas are one linear map and its transpose:
// their totals are equal and opposite whatever the weights.
#include "src/coupling/particle_deposit.hpp"
#include "src/coupling/wall_law_factors.hpp"
#include "src/gas/grid.hpp"
#include "src/gas/probes.hpp"

namespace pollen::coupling {

enum class GasVelocityAtParticle {
  cell,          // the velocity of the particle's cell, u_i of paper Eq. 5 (the default)
  interpolated,  // trilinear from the staggered faces (goes to zero towards a wall)
  wall_law,      // interpolated, but between a no-slip wall and the first cell centre the
                 // law of the wall's profile scaled through the cell (wall_law_factors.hpp)
};

/// Faces and weights of component `axis` of the gas velocity seen at `x`; `eps` is the void
/// fraction with the gas's ghost rule (GasSolver::set_void_fraction_ghosts).
///   cell:          the interstitial velocity of the particle's cell from the superficial
///                  velocities eps_f u_f of its two faces, (eps_lo u_lo + eps_hi u_hi) /
///                  (2 eps_c), eps_f the face means the gas solver uses. Where eps is
///                  uniform this is the plain mean of the two faces; at a jump in eps (a
///                  bed's surface, a bed on an inlet) it keeps the flux the cell passes,
///                  whereas the plain mean mixes interstitial speeds of two packings.
///   interpolated:  trilinear in the face velocities (weights summing to 1).
///   wall_law:      see wall_law_stencil.
inline gas::SampleStencil gas_velocity_stencil(const gas::Grid& g, GasVelocityAtParticle method,
                                               int axis, const std::array<double, 3>& x,
                                               const gas::Field& eps) {
  if (method != GasVelocityAtParticle::cell) return gas::sample_stencil(g, axis, x);
  const auto c = cell_of(g, x[0], x[1], x[2]);
  const std::size_t at = g.index(c[0], c[1], c[2]), s = g.stride(axis);
  const double eps_c = eps[at];
  gas::SampleStencil st;
  st.points = 2;
  st.index[0] = at - s;
  st.index[1] = at;
  st.weight[0] = 0.5 * (eps[at - s] + eps_c) / (2.0 * eps_c);
  st.weight[1] = 0.5 * (eps_c + eps[at + s]) / (2.0 * eps_c);
  return st;
}

/// The wall-law stencil of component `axis` at x for particle i: for each wall-normal axis
/// n != axis along which x lies between a stationary no-slip wall and the first cell centre,
/// the coordinate is moved onto the centre's plane (the trilinear weights then use no ghost
/// value across that wall) and the weights are multiplied by the particle's factor
/// f(y*) / f(y*_P) for that wall; elsewhere the trilinear stencil unchanged. At the centre
/// plane the factor is 1, so the seen velocity is continuous there; a component normal to a
/// wall keeps its interpolation to the wall's zero.
inline gas::SampleStencil wall_law_stencil(const gas::Grid& g, int axis, std::array<double, 3> x,
                                           const WallLawFactors& wall, std::size_t i) {
  double scale = 1.0;
  for (int n = 0; n < 3; ++n) {
    if (n == axis) continue;
    const int side = wall_half_cell(g, wall.no_slip, n, x[n]);
    if (side < 0) continue;
    const double y_p = wall_centre_distance(g, n, side);
    x[n] = side ? g.size[n] - y_p : y_p;
    scale *= static_cast<double>(wall.factor[n][i]);
  }
  gas::SampleStencil st = gas::sample_stencil(g, axis, x);
  if (scale != 1.0)
    for (int c = 0; c < st.points; ++c) st.weight[c] *= scale;
  return st;
}

/// The stencils of the particles of a store: what the deposit and the force loops call per
/// particle and axis (a plain function object, no indirect call). `wall` is read by the
/// wall_law method only.
struct ParticleVelocityStencil {
  const ParticleStore& p;
  const gas::Grid& g;
  const gas::Field& eps;
  GasVelocityAtParticle method;
  const WallLawFactors* wall = nullptr;
  /// The diffusion smoothing's: the particle's own cell of a cell-centred field, weight 1
  /// (its smoothed seen velocity; the deposit per cell before the smoothing).
  bool own_cell = false;
  gas::SampleStencil operator()(std::size_t i, int axis) const {
    if (own_cell) {
      const auto c = cell_of(g, p.x[i], p.y[i], p.z[i]);
      gas::SampleStencil st;
      st.points = 1;
      st.index[0] = g.index(c[0], c[1], c[2]);
      st.weight[0] = 1.0;
      return st;
    }
    if (method == GasVelocityAtParticle::wall_law)
      return wall_law_stencil(g, axis, {p.x[i], p.y[i], p.z[i]}, *wall, i);
    return gas_velocity_stencil(g, method, axis, {p.x[i], p.y[i], p.z[i]}, eps);
  }
};

inline double gas_velocity(const gas::SampleStencil& st, const gas::Field& component) {
  double u = 0.0;
  for (int n = 0; n < st.points; ++n) u += st.weight[n] * component[st.index[n]];
  return u;
}

}  // namespace pollen::coupling
