// Difference of the image-based and particle-based PIV vectors, window by window.
#include "src/measure/piv_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pollen::measure {

namespace {
bool same_grid(const WindowGrid& g, const WindowGrid& h) {
  const double tol = 1e-9 * std::max(g.window, h.window);
  return g.nx == h.nx && g.nz == h.nz && std::abs(g.x_min - h.x_min) <= tol &&
         std::abs(g.z_min - h.z_min) <= tol && std::abs(g.window - h.window) <= tol &&
         std::abs(g.step - h.step) <= tol;
}
}  // namespace

PivDifference piv_difference(const ProjectedVelocity& particles, const PivVectors& piv) {
  if (!same_grid(particles.grid, piv.grid))
    throw std::invalid_argument("piv_difference: the two evaluations use different windows");
  const std::size_t n = piv.grid.size();
  PivDifference d{.grid = piv.grid,
                  .dvx = std::vector<double>(n, 0.0),
                  .dvz = std::vector<double>(n, 0.0),
                  .valid = std::vector<std::uint8_t>(n, 0)};
  double sum_sq = 0.0;
  for (std::size_t w = 0; w < n; ++w) {
    if (particles.count[w] == 0 || !piv.valid[w]) continue;
    d.dvx[w] = piv.vx[w] - particles.vx[w];
    d.dvz[w] = piv.vz[w] - particles.vz[w];
    d.valid[w] = 1;
    ++d.compared;
    const double m2 = d.dvx[w] * d.dvx[w] + d.dvz[w] * d.dvz[w];
    sum_sq += m2;
    d.max_abs = std::max(d.max_abs, std::sqrt(m2));
  }
  if (d.compared > 0) d.rms = std::sqrt(sum_sq / d.compared);
  return d;
}

}  // namespace pollen::measure
