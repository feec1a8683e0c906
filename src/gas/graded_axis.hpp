#pragma once
// Cells graded towards the walls of one axis: the gas grid resolves the few millimetres above a
// floor without refining the whole box.
//
// Away from the walls the axis keeps the spacing H = size / n of its uniform cells; towards a
// graded wall the cells shrink geometrically, h_m = h_1 r^(m - 1) from the wall's cell h_1,
// for as long as h_m < H (so every graded cell is smaller than H and neighbours differ by the
// ratio r). The length left between the graded layers is split into the fewest equal cells no
// larger than H. The axis so has more than n cells; n sets the core resolution.
#include <cstddef>
#include <vector>

namespace pollen::gas {

/// The most cells one graded layer gets (a ratio just above 1 would otherwise ask for
/// millions); far above any grid the solver takes along an axis.
inline constexpr std::size_t kMaxGradedLayer = std::size_t(1) << 16;

struct AxisGrading {
  double first_cell = 0.0;  // h_1, the height of the cell at each graded wall [m]
  double growth = 1.2;      // r > 1, the ratio of neighbouring cells
  bool at_min = true;       // grade towards the wall at 0
  bool at_max = true;       // grade towards the wall at size
};

/// The face coordinates 0 = x_0 < x_1 < ... < x_N = size of an axis of `uniform_cells` uniform
/// cells over `size` graded as `g` says. in: size > 0, uniform_cells >= 1,
/// 0 < g.first_cell < size / uniform_cells, g.growth > 1.
std::vector<double> graded_faces(double size, int uniform_cells, const AxisGrading& g);

}  // namespace pollen::gas
