#pragma once
// Plane maps like the paper's Tables 2 and 3 and Figs. 3 and 4: on a plane normal to y (XZ)
// or to x (YZ), binned by the gas cells of the plane's two axes, over a slab one gas cell
// thick centred on the plane (the cell holding the plane; on a face, the cell above it):
//   solid_fraction     parcel volume with its centre in the bin / bin volume [1]
//   particle_velocity  mean velocity of those particles [m/s] (0 where the bin is empty)
//   count              particles (parcels) in the bin
//   gas_velocity       the gas velocity interpolated (probes.hpp) at the bin's centre on the
//                      plane [m/s]
// A parcel's volume is that of the real particles it stands for, so the solid fraction needs
// no coarse-graining factor. On a graded grid the bins are the graded cells: each bin's volume
// is the slab thickness times its own two widths, and a particle is binned by the face
// coordinates, so the solid volume summed over the bins is that of the particles in the slab.
#include <vector>

#include "src/gas/fields.hpp"
#include "src/gas/grid.hpp"
#include "src/particles/particle_store.hpp"

namespace pollen::output {

struct PlaneMap {
  int normal = 1;                 // 1: XZ plane (y = position), 0: YZ plane (x = position)
  double position = 0.0;          // of the plane [m]
  int n_first = 0, n_second = 0;  // bins along the first in-plane axis (x or y) and along z
  // Row-major [z][first], 3 components last for vectors.
  std::vector<double> solid_fraction, count, particle_velocity, gas_velocity;
};

/// `normal` is 0 (a YZ plane at x = position) or 1 (an XZ plane at y = position).
PlaneMap plane_map(const gas::Grid& grid, const gas::GasFields& gas, const ParticleStore& p,
                   int normal, double position);

}  // namespace pollen::output
