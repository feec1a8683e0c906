#include "src/gas/line_sor.hpp"

#include <tbb/blocked_range.h>

#include <vector>

#include "kernels/gas/tridiagonal.hpp"
#include "src/util/parallel.hpp"

namespace pollen::gas {

namespace {

// The coefficient arrays towards the minus and plus neighbours along each axis.
struct AxisCoefficients {
  const Field* minus;
  const Field* plus;
};

void relax_colour(const Grid& g, const SevenPointSystem& s, Field& x, double omega, int axis,
                  int colour) {
  const AxisCoefficients along[3] = {{&s.a_w, &s.a_e}, {&s.a_s, &s.a_n}, {&s.a_b, &s.a_t}};
  const int p_axis = axis == 0 ? 1 : 0, q_axis = axis == 2 ? 1 : 2;  // transverse axes
  const int n = g.cells[axis], np = g.cells[p_axis], nq = g.cells[q_axis];
  const std::size_t sl = g.stride(axis);
  const std::size_t sp = g.stride(p_axis), sq = g.stride(q_axis);
  const Field& lo = *along[axis].minus;
  const Field& hi = *along[axis].plus;
  const Field& p_lo = *along[p_axis].minus;
  const Field& p_hi = *along[p_axis].plus;
  const Field& q_lo = *along[q_axis].minus;
  const Field& q_hi = *along[q_axis].plus;
  parallel_for(tbb::blocked_range<int>(1, nq + 1), [&](const tbb::blocked_range<int>& r) {
    const std::size_t len = static_cast<std::size_t>(n);
    std::vector<double> lower(len), diag(len), upper(len), rhs(len);
    for (int q = r.begin(); q != r.end(); ++q)
      for (int p = 1; p <= np; ++p) {
        if ((p + q) % 2 != colour) continue;
        std::array<int, 3> c{};
        c[axis] = 1;
        c[p_axis] = p;
        c[q_axis] = q;
        const std::size_t first = g.index(c[0], c[1], c[2]);
        for (int j = 0; j < n; ++j) {
          const std::size_t i = first + std::size_t(j) * sl;
          lower[std::size_t(j)] = -lo[i];
          diag[std::size_t(j)] = s.a_p[i];
          upper[std::size_t(j)] = -hi[i];
          rhs[std::size_t(j)] = s.b[i] + p_lo[i] * x[i - sp] + p_hi[i] * x[i + sp] +
                                q_lo[i] * x[i - sq] + q_hi[i] * x[i + sq];
        }
        solve_tridiagonal(lower.data(), diag.data(), upper.data(), rhs.data(), std::size_t(n));
        for (int j = 0; j < n; ++j) {
          const std::size_t i = first + std::size_t(j) * sl;
          x[i] = (1.0 - omega) * x[i] + omega * rhs[std::size_t(j)];
        }
      }
  });
}

}  // namespace

void line_sor_iterate(const Grid& grid, const SevenPointSystem& system, Field& x, double omega,
                      const std::array<bool, 3>& axes, int iterations) {
  for (int it = 0; it < iterations; ++it)
    for (int a = 0; a < 3; ++a) {
      if (!axes[a]) continue;
      relax_colour(grid, system, x, omega, a, 0);
      relax_colour(grid, system, x, omega, a, 1);
    }
}

}  // namespace pollen::gas
