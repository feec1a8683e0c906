#include "src/gas/probes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "kernels/grid/trilinear.hpp"
#include "src/gas/grid_lattice.hpp"
#include "src/util/write_text.hpp"

namespace pollen::gas {

std::array<double, 3> ProbeLine::point(int i) const {
  // The last point is `end` exactly (t = 1), not start + (points - 1) x step.
  const double t = points > 1 ? static_cast<double>(i) / (points - 1) : 0.0;
  std::array<double, 3> x{};
  for (int a = 0; a < 3; ++a) x[a] = start[a] + (end[a] - start[a]) * t;
  return x;
}

SampleStencil sample_stencil(const Grid& grid, int staggered_axis, std::array<double, 3> point) {
  trilinear::LatticeAxis axis[3];
  for (int a = 0; a < 3; ++a) axis[a] = lattice_axis(grid, a, point[a], a == staggered_axis);
  SampleStencil st;
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    st.weight[c] = trilinear::weight(di, dj, dk, axis[0].t, axis[1].t, axis[2].t);
    st.index[c] = grid.index(axis[0].lo + di, axis[1].lo + dj, axis[2].lo + dk);
  }
  return st;
}

double sample(const Grid& grid, const Field& field, int staggered_axis,
              std::array<double, 3> point) {
  // A NaN point has no cell (and floor(NaN) to int is undefined): NaN out.
  for (double x : point)
    if (std::isnan(x)) return std::numeric_limits<double>::quiet_NaN();
  const SampleStencil st = sample_stencil(grid, staggered_axis, point);
  double value = 0.0;
  for (int c = 0; c < st.points; ++c) value += st.weight[c] * field[st.index[c]];
  return value;
}

void write_probe_csv(const std::filesystem::path& dir, const Grid& grid, const GasFields& fields,
                     const ProbeLine& line) {
  std::string text = "x,y,z,u,v,w,p,k,epsilon\n";
  for (int i = 0; i < line.points; ++i) {
    const auto x = line.point(i);
    // {} is fmt's shortest representation that reads back to the same double.
    text += fmt::format("{},{},{},{},{},{},{},{},{}\n", x[0], x[1], x[2],
                        sample(grid, fields.u, 0, x), sample(grid, fields.v, 1, x),
                        sample(grid, fields.w, 2, x), sample(grid, fields.p, -1, x),
                        sample(grid, fields.k, -1, x), sample(grid, fields.epsilon, -1, x));
  }
  write_text(dir / ("probe_" + line.name + ".csv"), text);
}

}  // namespace pollen::gas
