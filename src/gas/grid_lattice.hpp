#pragma once
// Where a point lies on the lattice of a field of the gas grid, uniform or graded: the lower
// index and the fractional coordinate of trilinear interpolation (kernels/grid/trilinear.hpp).
// A uniform axis divides by its spacing; a graded axis searches its sorted node coordinates
// (a binary search, log2 of the cells) and takes the fraction of the interval, so linear
// fields are still interpolated exactly.
#include <algorithm>

#include "kernels/grid/trilinear.hpp"
#include "src/gas/grid.hpp"

namespace pollen::gas {

/// The lattice of axis `axis`: the faces (staggered, nodes 0..n) or the cell centres with their
/// ghosts (nodes 0..n + 1); x clamped into the box first, as trilinear::lattice_axis does.
inline trilinear::LatticeAxis lattice_axis(const Grid& g, int axis, double x, bool staggered) {
  const int n = g.cells[axis];
  if (!g.graded(axis))
    return trilinear::lattice_axis(x, g.spacing(axis), g.size[axis], n, staggered);
  const double xc = std::clamp(x, 0.0, g.size[axis]);
  auto node = [&](int i) { return staggered ? g.face(axis, i) : g.centre(axis, i); };
  const int top = staggered ? n : n + 1;
  int lo = 0, hi = top;  // node(lo) <= xc < node(hi), or xc at the top
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (node(mid) <= xc)
      lo = mid;
    else
      hi = mid;
  }
  const double t = std::clamp((xc - node(lo)) / (node(lo + 1) - node(lo)), 0.0, 1.0);
  return {lo, t};
}

}  // namespace pollen::gas
