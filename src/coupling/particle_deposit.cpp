#include "src/coupling/particle_deposit.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/coupling/void_fraction.hpp"
#include "kernels/geometry/sphere.hpp"
#include "src/coupling/diffusion_smoothing.hpp"
#include "src/gas/cell_loops.hpp"
#include "src/gas/grid_lattice.hpp"

namespace pollen::coupling {

std::array<int, 3> cell_of(const gas::Grid& g, double x, double y, double z) {
  return {g.cell_index(0, x), g.cell_index(1, y), g.cell_index(2, z)};
}

namespace {

// Cloud-in-cell along one axis: on a uniform axis the lattice arithmetic of cic_axis, on a
// graded one the cell centres' lattice (ghost centres included, so lo is the cell index) and
// the fraction of the interval between the two centres.
CicAxis cic_on_axis(const gas::Grid& g, int axis, double x) {
  if (!g.graded(axis)) return cic_axis(x, g.spacing(axis));
  const trilinear::LatticeAxis l = gas::lattice_axis(g, axis, x, false);
  return {l.lo, l.t};
}

}  // namespace

double ParticleDeposit::void_fraction(const gas::Grid& g, const ParticleStore& p,
                                      VoidFractionMethod method, gas::Field& eps,
                                      const DiffusionSmoothing* smoothing) {
  const std::size_t cells = g.padded_size();
  m_chunk_sums.assign(kChunks * cells, 0.0);
  auto volume = [&p](std::size_t i) { return sphere_volume_from_radius(p.radius[i]); };
  // One loop per method: the choice is made once per chunk, not per particle.
  for_each_chunk(p.size(), [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    double* sum = m_chunk_sums.data() + chunk * cells;
    if (method != VoidFractionMethod::smoothed) {  // cell counting, or before the diffusion
      for (std::size_t i = begin; i < end; ++i) {
        const int ci = g.cell_index(0, p.x[i]), cj = g.cell_index(1, p.y[i]),
                  ck = g.cell_index(2, p.z[i]);
        sum[g.index(ci, cj, ck)] += volume(i);
      }
      return;
    }
    // Cloud-in-cell: weights to the 8 cell centres around the particle; a weight that would
    // fall in a ghost cell stays in the wall cell (clamped), so no volume is lost.
    for (std::size_t i = begin; i < end; ++i) {
      const double v = volume(i);
      const CicAxis ax = cic_on_axis(g, 0, p.x[i]), ay = cic_on_axis(g, 1, p.y[i]),
                    az = cic_on_axis(g, 2, p.z[i]);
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
  if (smoothing)
    smoothing->apply(DiffusionSmoothing::Content::amounts,
                     {&eps});  // the volumes: their total is conserved
  double smallest = 1.0;
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i) {
        double& e = eps[g.index(i, j, k)];
        e = void_fraction_of(e, 1.0 / g.cell_volume(i, j, k));
        smallest = std::min(smallest, e);
      }
  gas::copy_ghosts_from_interior(g, eps);
  return smallest;
}

void ParticleDeposit::per_face_volume(const gas::Grid& g, int axis, gas::Field& K, gas::Field& E) {
  parallel_for(tbb::blocked_range<int>(0, g.nz() + 2, 1), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k != r.end(); ++k)
      for (int j = 0; j <= g.ny() + 1; ++j)
        for (int i = 0; i <= g.nx() + 1; ++i) {
          const std::size_t at = g.index(i, j, k);
          if (K[at] == 0.0 && E[at] == 0.0) continue;  // outside every stencil
          const double inv = 1.0 / g.face_volume(axis, i, j, k);
          K[at] *= inv;
          E[at] *= inv;
        }
  });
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
