#include "src/gas/graded_axis.hpp"

#include <algorithm>
#include <cmath>

#include "src/gas/grid.hpp"

namespace pollen::gas {

std::vector<double> graded_faces(double size, int uniform_cells, const AxisGrading& g) {
  const double h_core = size / uniform_cells;
  const int sides = (g.at_min ? 1 : 0) + (g.at_max ? 1 : 0);
  // The graded layer of one wall: h_1, h_1 r, ... while below H and while the layers of both
  // walls leave room between them.
  std::vector<double> layer;
  double layer_length = 0.0;
  for (double h = g.first_cell; h < h_core; h *= g.growth) {
    if (sides * (layer_length + h) >= size) break;
    if (layer.size() >= kMaxGradedLayer) break;  // the caller refuses so many cells
    layer.push_back(h);
    layer_length += h;
  }
  const double middle = size - sides * layer_length;
  const int core_cells = std::max(1, static_cast<int>(std::ceil(middle / h_core * (1.0 - 1e-12))));
  std::vector<double> widths;
  if (g.at_min)
    for (double h : layer) widths.push_back(h);
  for (int i = 0; i < core_cells; ++i) widths.push_back(middle / core_cells);
  if (g.at_max)
    for (auto it = layer.rbegin(); it != layer.rend(); ++it) widths.push_back(*it);
  std::vector<double> faces(widths.size() + 1, 0.0);
  for (std::size_t i = 0; i < widths.size(); ++i) faces[i + 1] = faces[i] + widths[i];
  faces.back() = size;  // the sum's round-off: the box edge is exact
  return faces;
}

// Grid::set_faces (src/gas/grid.hpp): the bins are no wider than the smallest cell, so a bin
// overlaps at most two cells; each bin's entry is the cell holding a point just below its
// start, a lower bound whatever the rounding of x * inv_bin, which cell_index corrects by
// stepping up along the faces. Capped at 2^20 bins (4 MiB): below a cell of size / 2^20 a
// bin spans several cells and the step takes a few more faces.
void Grid::set_faces(int axis, std::vector<double> f) {
  const auto a = static_cast<std::size_t>(axis);
  cells[a] = static_cast<int>(f.size()) - 1;
  double smallest = size[a];
  for (std::size_t i = 1; i < f.size(); ++i) smallest = std::min(smallest, f[i] - f[i - 1]);
  const double ratio = size[a] / smallest;  // not finite or below 1 only for a refused grading
  const auto bins =
      static_cast<std::size_t>(ratio >= 1.0 && ratio < 1048576.0 ? std::ceil(ratio) : 1048576.0);
  inv_bin[a] = static_cast<double>(bins) / size[a];
  bin_cell[a].resize(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    const double start = static_cast<double>(b) / inv_bin[a] * (1.0 - 1e-12);
    const auto above = std::upper_bound(f.begin(), f.end(), start) - f.begin();
    bin_cell[a][b] = std::clamp(static_cast<int>(above), 1, cells[a]);
  }
  faces[a] = std::move(f);
}

}  // namespace pollen::gas
