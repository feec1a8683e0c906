#pragma once
// The gas velocity gradient of a cell from the staggered velocities: du_a/dx_a across the
// cell's own faces, the cross derivatives by central differences of the neighbours' centre
// velocities (the ghost cells' beside a wall). Used by k-epsilon's production and by the
// particles' lift (the vorticity at their cell).
#include <array>
#include <cstddef>

#include "src/gas/fields.hpp"
#include "src/gas/grid.hpp"

namespace pollen::gas {

/// The velocity component a at the centre of cell j (padded index): the mean of its faces.
inline double centre_velocity(const Grid& g, const GasFields& f, int a, std::size_t j) {
  const Field& u = f.velocity(a);
  return 0.5 * (u[j] + u[j - g.stride(a)]);
}

/// grad[a][d] = du_a / dx_d of interior cell `c` (padded index i) [1/s]. The cross
/// derivatives on a graded axis: the difference of the neighbours' centres over their distance
/// (first order where the widths change, second order on uniform axes).
inline void cell_velocity_gradient(const Grid& g, const GasFields& f, const std::array<int, 3>& c,
                                   std::size_t i, double (&grad)[3][3]) {
  for (int a = 0; a < 3; ++a)
    for (int d = 0; d < 3; ++d) {
      const Field& u = f.velocity(a);
      const std::size_t sd = g.stride(d);
      if (a == d) {
        grad[a][d] = (u[i] - u[i - sd]) / g.width(d, c[d]);
      } else {
        const double span = g.gap(d, c[d] - 1) + g.gap(d, c[d]);
        grad[a][d] = (centre_velocity(g, f, a, i + sd) - centre_velocity(g, f, a, i - sd)) / span;
      }
    }
}

}  // namespace pollen::gas
