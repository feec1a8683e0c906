#pragma once
// The diffusivity on the face between two neighbouring cells, from the cells' values.
#include "kernels/gas/two_layer.hpp"
#include "src/gas/grid.hpp"

namespace pollen::gas {

/// Between cells `level` and `level + 1` along `axis` (1 <= level < n), with values `lo` and
/// `hi` there, for the two-layer wall treatment (which resolves the layers where the eddy
/// viscosity rises as a power of the wall distance): the conductance of the span between the
/// two centres, wall_span_diffusivity of kernels/gas/two_layer.hpp, with distances taken from
/// the side of the box nearer the face. Away from walls it differs from the plain mean by the
/// square of the values' relative difference.
inline double face_diffusivity(const Grid& g, int axis, int level, double lo, double hi) {
  const double f = g.face(axis, level);
  const bool far = f > 0.5 * g.size[axis];
  auto from_side = [&](double x) { return far ? g.size[axis] - x : x; };
  return wall_span_diffusivity(lo, hi, from_side(g.centre(axis, level)),
                               from_side(g.centre(axis, level + 1)));
}

}  // namespace pollen::gas
