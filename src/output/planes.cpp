#include "src/output/planes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "kernels/geometry/sphere.hpp"
#include "src/gas/probes.hpp"

namespace pollen::output {

namespace {

// The 0-based cell of `axis` holding coordinate x (Grid::cell_index: a point on a face counts
// in the cell above it, one on or beyond a wall in the wall cell).
int cell_of(const gas::Grid& g, int axis, double x) {
  return g.cell_index(axis, x) - 1;
}

// The slab of one gas cell's thickness centred on the plane: the width of the cell that holds
// the plane (on a graded axis the cells differ; on a face, the cell above it).
double slab_thickness(const gas::Grid& g, int normal, double position) {
  return g.width(normal, cell_of(g, normal, position) + 1);
}

}  // namespace

PlaneMap plane_map(const gas::Grid& g, const gas::GasFields& gas, const ParticleStore& p,
                   int normal, double position) {
  if (normal != 0 && normal != 1) throw std::invalid_argument("plane normal must be x or y");
  if (!(position >= 0.0 && position <= g.size[normal]))
    throw std::invalid_argument("plane position outside the box");
  PlaneMap m;
  m.normal = normal;
  m.position = position;
  const int first = normal == 1 ? 0 : 1;  // the in-plane horizontal axis
  m.n_first = g.cells[first];
  m.n_second = g.cells[2];
  const std::size_t bins = std::size_t(m.n_first) * m.n_second;
  m.solid_fraction.assign(bins, 0.0);
  m.count.assign(bins, 0.0);
  m.particle_velocity.assign(3 * bins, 0.0);
  m.gas_velocity.assign(3 * bins, 0.0);
  const double h = slab_thickness(g, normal, position);
  const double slab_lo = position - 0.5 * h, slab_hi = position + 0.5 * h;
  const double* along[3] = {p.x.data(), p.y.data(), p.z.data()};
  const double* v[3] = {p.vx.data(), p.vy.data(), p.vz.data()};
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double s = along[normal][i];
    if (s < slab_lo || s >= slab_hi) continue;
    const int a = cell_of(g, first, along[first][i]);
    const int c = cell_of(g, 2, along[2][i]);
    const std::size_t b = std::size_t(c) * m.n_first + a;
    const double r = p.radius[i];
    m.solid_fraction[b] += sphere_volume_from_radius(r);
    m.count[b] += 1.0;
    for (int k = 0; k < 3; ++k) m.particle_velocity[3 * b + k] += v[k][i];
  }
  // The slab's part inside the box (a plane on a wall has half a slab).
  const double thickness = std::min(slab_hi, g.size[normal]) - std::max(slab_lo, 0.0);
  for (int c = 0; c < m.n_second; ++c)
    for (int a = 0; a < m.n_first; ++a) {
      const std::size_t b = std::size_t(c) * m.n_first + a;
      // Each bin its own cells' widths (a uniform axis: every width the spacing).
      m.solid_fraction[b] /= thickness * g.width(first, a + 1) * g.width(2, c + 1);
      if (m.count[b] > 0)
        for (int k = 0; k < 3; ++k) m.particle_velocity[3 * b + k] /= m.count[b];
      std::array<double, 3> x{};
      x[normal] = position;
      x[first] = g.centre(first, a + 1);
      x[2] = g.centre(2, c + 1);
      for (int k = 0; k < 3; ++k) m.gas_velocity[3 * b + k] = gas::sample(g, gas.velocity(k), k, x);
    }
  return m;
}

}  // namespace pollen::output
