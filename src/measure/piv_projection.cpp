// Ensemble-averaged projected velocity per interrogation window.
#include "src/measure/piv_projection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pollen::measure {

namespace {
// The windows [lo, lo + w) along one axis that hold coordinate s, as [first, last]; empty
// (first > last) outside the grid. The floor guesses are widened by one and each window is
// then tested by the same half-open rule, so round-off in the division cannot drop a window.
struct IndexRange {
  int first, last;
};
IndexRange windows_holding(double s, double origin, double step, double window, int n) {
  const double u = (s - origin) / step;
  if (!(u > -2.0) || !(u < n + 2.0)) return {1, 0};  // far outside (or NaN)
  const int hi = std::min(n - 1, static_cast<int>(std::floor(u)) + 1);
  const int lo = std::max(0, static_cast<int>(std::floor((s - origin - window) / step)));
  IndexRange r{n, -1};
  for (int i = lo; i <= hi; ++i) {
    const double a = origin + i * step;
    if (s >= a && s < a + window) r.first = std::min(r.first, i), r.last = std::max(r.last, i);
  }
  return r;
}
}  // namespace

ProjectedVelocity projected_velocity(const ParticleView& p, const WindowGrid& grid,
                                     const LitSlab& slab) {
  if (!p.has_velocity()) throw std::invalid_argument("projected_velocity: view has no velocity");
  ProjectedVelocity out{.grid = grid,
                        .vx = std::vector<double>(grid.size(), 0.0),
                        .vz = std::vector<double>(grid.size(), 0.0),
                        .count = std::vector<std::uint32_t>(grid.size(), 0)};
  for (std::size_t n = 0; n < p.size(); ++n) {
    if (!slab.contains(p.y[n])) continue;
    const auto ri = windows_holding(p.x[n], grid.x_min, grid.step, grid.window, grid.nx);
    const auto rk = windows_holding(p.z[n], grid.z_min, grid.step, grid.window, grid.nz);
    for (int k = rk.first; k <= rk.last; ++k)
      for (int i = ri.first; i <= ri.last; ++i) {
        const std::size_t w = grid.index(i, k);
        out.vx[w] += p.vx[n];
        out.vz[w] += p.vz[n];
        ++out.count[w];
      }
  }
  for (std::size_t w = 0; w < grid.size(); ++w)
    if (out.count[w] > 0) out.vx[w] /= out.count[w], out.vz[w] /= out.count[w];
  return out;
}

}  // namespace pollen::measure
