#include "src/coupling/particle_deposit.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/coupling/void_fraction.hpp"
#include "kernels/geometry/sphere.hpp"
#include "src/coupling/diffusion_smoothing.hpp"
#include "src/gas/cell_loops.hpp"

namespace pollen::coupling {

std::array<int, 3> cell_of(const gas::Grid& g, double x, double y, double z) {
  const double p[3] = {x, y, z};
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) c[a] = cell_of(p[a], g.spacing(a), g.cells[a]);
  return c;
}

double ParticleDeposit::void_fraction(const gas::Grid& g, const ParticleStore& p,
                                      VoidFractionMethod method, gas::Field& eps,
                                      const DiffusionSmoothing* smoothing) {
  const std::size_t cells = g.padded_size();
  m_chunk_sums.assign(kChunks * cells, 0.0);
  const double h[3] = {g.dx(), g.dy(), g.dz()};
  auto volume = [&p](std::size_t i) { return sphere_volume_from_radius(p.radius[i]); };
  // One loop per method: the choice is made once per chunk, not per particle.
  for_each_chunk(p.size(), [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    double* sum = m_chunk_sums.data() + chunk * cells;
    if (method != VoidFractionMethod::smoothed) {  // cell counting, or before the diffusion
      for (std::size_t i = begin; i < end; ++i) {
        const int ci = cell_of(p.x[i], h[0], g.nx()), cj = cell_of(p.y[i], h[1], g.ny()),
                  ck = cell_of(p.z[i], h[2], g.nz());
        sum[g.index(ci, cj, ck)] += volume(i);
      }
      return;
    }
    // Cloud-in-cell: weights to the 8 cell centres around the particle; a weight that would
    // fall in a ghost cell stays in the wall cell (clamped), so no volume is lost.
    for (std::size_t i = begin; i < end; ++i) {
      const double v = volume(i);
      const CicAxis ax = cic_axis(p.x[i], h[0]), ay = cic_axis(p.y[i], h[1]),
                    az = cic_axis(p.z[i], h[2]);
      for (int dk = 0; dk < 2; ++dk)
        for (int dj = 0; dj < 2; ++dj)
          for (int di = 0; di < 2; ++di) {
            const double weight = trilinear::weight(di, dj, dk, ax.w, ay.w, az.w);
            const int ci = cic_cell(ax.lo, di, g.nx());
            const int cj = cic_cell(ay.lo, dj, g.ny());
            const int ck = cic_cell(az.lo, dk, g.nz());
            sum[g.index(ci, cj, ck)] += weight * v;
          }
    }
  });
  reduce_chunks(m_chunk_sums, cells, 1, 0, eps);
  if (smoothing) smoothing->apply({&eps});  // the volumes: their total is conserved
  const double inv_volume = 1.0 / g.uniform_cell_volume();
  double smallest = 1.0;
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i) {
        double& e = eps[g.index(i, j, k)];
        e = void_fraction_of(e, inv_volume);
        smallest = std::min(smallest, e);
      }
  gas::copy_ghosts_from_interior(g, eps);
  return smallest;
}

// Sums the chunk copies into out, cell by cell in chunk order (components strided by cells).
void ParticleDeposit::reduce_chunks(const std::vector<double>& sums, std::size_t cells,
                                    std::size_t components, std::size_t component,
                                    gas::Field& out) {
  parallel_for(tbb::blocked_range<std::size_t>(0, cells, 4096),
               [&](const tbb::blocked_range<std::size_t>& r) {
                 for (std::size_t i = r.begin(); i != r.end(); ++i) {
                   double s = 0.0;
                   for (std::size_t c = 0; c < kChunks; ++c)
                     s += sums[(c * components + component) * cells + i];
                   out[i] = s;
                 }
               });
}

}  // namespace pollen::coupling
