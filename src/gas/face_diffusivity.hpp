#pragma once
// The diffusivity on the face between two neighbouring cells, from the cells' values.
#include "kernels/gas/two_layer.hpp"
#include "src/gas/grid.hpp"

namespace pollen::gas {

/// Between cells `level` and `level + 1` along `axis` (1 <= level < n), with values `lo` and
/// `hi` there and turbulent kinetic energies k_lo and k_hi, for the two-layer wall treatment
/// (which resolves the near-wall layers): the conductance of the span between the two centres,
/// two_layer_span_diffusivity of kernels/gas/two_layer.hpp, with distances taken from the side
/// of the box nearer the face. Away from walls it differs from the plain mean by the square of
/// the values' relative difference.
inline double face_diffusivity(const Grid& g, int axis, int level, double lo, double hi,
                               double k_lo, double k_hi, double nu, const KEpsilonConstants& c) {
  const double f = g.face(axis, level);
  const bool far = f > 0.5 * g.size[axis];
  auto from_side = [&](double x) { return far ? g.size[axis] - x : x; };
  return two_layer_span_diffusivity(lo, hi, k_lo, k_hi, from_side(g.centre(axis, level)),
                                    from_side(g.centre(axis, level + 1)), nu, c);
}

}  // namespace pollen::gas
