#pragma once
// Void fraction of a gas cell from the particles in it (eps of paper Eqs. 3-4; the paper,
// Sec. 2.3: "the void fraction of each cell can be defined by the number of particles existing
// in the cell"):
//
//   eps_c = 1 - (sum_i w_ic V_i) / V_c,
//
// V_i the volume of particle i, V_c that of the cell, w_ic the share of particle i given to
// cell c (sum_c w_ic = 1, so no volume is lost). Two choices of w (header-only, point
// functions; the loops and the deterministic chunked sums are in
// src/coupling/particle_deposit.cpp):
//   cell counting:  w_ic = 1 for the cell holding the centre, else 0 (the paper's method);
//   cloud-in-cell:  trilinear weights to the 8 cell centres around the centre (Hockney &
//                   Eastwood 1988, Ch. 5; kernels/grid/trilinear.hpp), a weight that would
//                   fall in a ghost cell kept by the wall cell beside it.
// Cells are numbered 1..n along each axis (0 and n + 1 are the gas grid's ghost layers); the
// cell holding a point is the grid's (gas::Grid::cell_index, uniform or graded).
#include <algorithm>
#include <cmath>

#include "kernels/grid/trilinear.hpp"

namespace pollen::coupling {

/// Cloud-in-cell along one axis: the lower of the two cell centres around x and the weight
/// of the upper one. The lattice coordinate s = x / h - 1/2 puts cell 1's centre at s = 0.
struct CicAxis {
  int lo = 0;      // lower cell (1-based; 0 below the first centre, before clamping)
  double w = 0.0;  // weight of lo + 1, in [0, 1)
};
// in: x [m], h cell size [m]
inline CicAxis cic_axis(double x, double h) {
  const double s = x / h - 0.5;  // in cell-centre units, 0 = cell 1
  const double f = std::floor(s);
  return {static_cast<int>(f) + 1, s - f};
}

/// The cell that takes corner d (0 or 1) of a cloud-in-cell stencil along one axis: lo + d
/// clamped into [1, n], so the weight of a ghost cell stays in the wall cell.
inline int cic_cell(int lo, int d, int n) {
  return std::clamp(lo + d, 1, n);
}

/// eps_c = 1 - V_s / V_c from the particle volume V_s deposited in the cell [1].
// in: solid_volume V_s [m^3], inv_cell_volume 1 / V_c [1/m^3]
inline double void_fraction_of(double solid_volume, double inv_cell_volume) {
  return 1.0 - solid_volume * inv_cell_volume;
}

}  // namespace pollen::coupling
