#include "src/gas/graded_axis.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace pollen::gas
