#include "src/coupling/diffusion_smoothing.hpp"

#include <stdexcept>

#include "src/util/parallel.hpp"

namespace pollen::coupling {
namespace {

NeumannLineSolver line_solver(const gas::Grid& g, const DiffusionSettings& s, int axis) {
  const double dtau = s.bandwidth * s.bandwidth / (4.0 * s.steps);
  if (g.graded(axis)) {
    std::vector<double> w(static_cast<std::size_t>(g.cells[axis]));
    for (int i = 1; i <= g.cells[axis]; ++i) w[std::size_t(i) - 1] = g.width(axis, i);
    return NeumannLineSolver(w, dtau);
  }
  const double h = g.spacing(axis);
  return NeumannLineSolver(g.cells[axis], dtau / (h * h));
}

}  // namespace

DiffusionSmoothing::DiffusionSmoothing(const gas::Grid& g, const DiffusionSettings& s)
    : m_g(g),
      m_steps(s.steps),
      m_line{line_solver(g, s, 0), line_solver(g, s, 1), line_solver(g, s, 2)} {
  if (!(s.bandwidth > 0.0) || s.steps < 1)
    throw std::invalid_argument("diffusion smoothing: bandwidth > 0 and steps >= 1 needed");
}

void DiffusionSmoothing::apply(Content content, std::initializer_list<gas::Field*> fields) const {
  for (int step = 0; step < m_steps; ++step)
    for (int axis = 0; axis < 3; ++axis)
      for (gas::Field* f : fields) {
        const bool graded = m_g.graded(axis);
        if (graded && content == Content::values) scale_by_width(axis, *f);  // A^-1 W
        solve_axis(axis, *f);
        if (graded && content == Content::amounts) scale_by_width(axis, *f);  // W A^-1
      }
}

// Every interior value times the width of its cell along `axis` (graded axes).
void DiffusionSmoothing::scale_by_width(int axis, gas::Field& f) const {
  const gas::Grid& g = m_g;
  const std::vector<double>& w = m_line[axis].width;
  parallel_for(tbb::blocked_range<int>(1, g.nz() + 1, 1), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k != r.end(); ++k)
      for (int j = 1; j <= g.ny(); ++j)
        for (int i = 1; i <= g.nx(); ++i) {
          const int c[3] = {i, j, k};
          f[g.index(i, j, k)] *= w[std::size_t(c[axis]) - 1];
        }
  });
}

// One tridiagonal solve along `axis` for every line of interior cells. Along x a line is
// contiguous and solved alone; along y and z the sweeps run over the lines of one x-row at a
// time, so that the innermost loop is over contiguous i (the same arithmetic per line).
void DiffusionSmoothing::solve_axis(int axis, gas::Field& f) const {
  const gas::Grid& g = m_g;
  const NeumannLineSolver& line = m_line[axis];
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  if (g.cells[axis] == 1) return;  // one cell: nothing to exchange with
  double* v = f.data();
  if (axis == 0) {
    parallel_for(tbb::blocked_range<int>(0, ny * nz, 16), [&](const tbb::blocked_range<int>& r) {
      for (int l = r.begin(); l != r.end(); ++l)
        line.solve(v + g.index(1, 1 + l % ny, 1 + l / ny), 1);
    });
    return;
  }
  // Along y: independent planes k; along z: independent rows j.
  const int outer = axis == 1 ? nz : ny, n = g.cells[axis];
  const std::size_t stride = g.stride(axis);
  parallel_for(tbb::blocked_range<int>(1, outer + 1, 1), [&](const tbb::blocked_range<int>& r) {
    for (int o = r.begin(); o != r.end(); ++o) {
      double* base = v + (axis == 1 ? g.index(1, 1, o) : g.index(1, o, 1));
      for (int i = 0; i < nx; ++i) base[i] *= line.inv_pivot[0];
      for (int j = 1; j < n; ++j) {
        double* row = base + std::size_t(j) * stride;
        const double* prev = row - stride;
        const double inv = line.inv_pivot[std::size_t(j)], lower = line.lower[std::size_t(j)];
        for (int i = 0; i < nx; ++i) row[i] = (row[i] + lower * prev[i]) * inv;
      }
      for (int j = n - 1; j-- > 0;) {
        double* row = base + std::size_t(j) * stride;
        const double* next = row + stride;
        const double c = line.c_prime[std::size_t(j)];
        for (int i = 0; i < nx; ++i) row[i] -= c * next[i];
      }
    }
  });
}

}  // namespace pollen::coupling
