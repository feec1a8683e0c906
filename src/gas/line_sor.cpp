#include "src/gas/line_sor.hpp"

#include <tbb/blocked_range.h>

#include <array>
#include <vector>

#include "kernels/gas/tridiagonal.hpp"
#include "src/util/parallel.hpp"

namespace pollen::gas {

namespace {

// Lines along x: contiguous in memory, one Thomas solve each.
void relax_colour_x(const Grid& g, const SevenPointSystem& s, Field& x, double omega, int colour) {
  const int n = g.nx();
  const std::size_t sy = g.stride(1), sz = g.stride(2);
  parallel_for(tbb::blocked_range<int>(1, g.nz() + 1), [&](const tbb::blocked_range<int>& r) {
    const std::size_t len = static_cast<std::size_t>(n);
    std::vector<double> lower(len), diag(len), upper(len), rhs(len);
    for (int k = r.begin(); k != r.end(); ++k)
      for (int j = 1; j <= g.ny(); ++j) {
        if ((j + k) % 2 != colour) continue;
        const std::size_t first = g.index(1, j, k);
        for (std::size_t m = 0; m < len; ++m) {
          const std::size_t i = first + m;
          lower[m] = -s.a_w[i];
          diag[m] = s.a_p[i];
          upper[m] = -s.a_e[i];
          rhs[m] = s.b[i] + s.a_s[i] * x[i - sy] + s.a_n[i] * x[i + sy] + s.a_b[i] * x[i - sz] +
                   s.a_t[i] * x[i + sz];
        }
        solve_tridiagonal(lower.data(), diag.data(), upper.data(), rhs.data(), len);
        for (std::size_t m = 0; m < len; ++m) {
          const std::size_t i = first + m;
          x[i] = (1.0 - omega) * x[i] + omega * rhs[m];
        }
      }
  });
}

// Lines along y or z: every line of the colour in one x-row of the transverse plane solved
// together, the Thomas recurrences running over whole rows, so memory is read row by row
// (the same arithmetic as solve_tridiagonal, line by line).
void relax_colour_yz(const Grid& g, const SevenPointSystem& s, Field& x, double omega, int axis,
                     int colour) {
  const int q_axis = axis == 1 ? 2 : 1;  // the transverse axis other than x
  const int n = g.cells[axis], nx = g.nx(), nq = g.cells[q_axis];
  const std::size_t sl = g.stride(axis), sq = g.stride(q_axis);
  const Field& lo = axis == 1 ? s.a_s : s.a_b;
  const Field& hi = axis == 1 ? s.a_n : s.a_t;
  const Field& q_lo = axis == 1 ? s.a_b : s.a_s;
  const Field& q_hi = axis == 1 ? s.a_t : s.a_n;
  parallel_for(tbb::blocked_range<int>(1, nq + 1), [&](const tbb::blocked_range<int>& r) {
    const std::size_t row = static_cast<std::size_t>(nx) + 2;
    std::vector<double> c_prime(static_cast<std::size_t>(n) * row), d(c_prime.size());
    for (int q = r.begin(); q != r.end(); ++q) {
      const int i0 = 1 + ((1 + q + colour) % 2);  // first i with (i + q) % 2 == colour
      std::array<int, 3> c{1, 1, 1};
      c[q_axis] = q;
      const std::size_t base = g.index(0, c[1], c[2]);  // i = 0 of line position 1
      for (int m = 0; m < n; ++m) {
        const std::size_t at = base + static_cast<std::size_t>(m) * sl;
        double* cp = c_prime.data() + static_cast<std::size_t>(m) * row;
        double* dm = d.data() + static_cast<std::size_t>(m) * row;
        const double* cp_prev = cp - row;
        const double* d_prev = dm - row;
        for (int i = i0; i <= nx; i += 2) {
          const std::size_t idx = at + static_cast<std::size_t>(i);
          const double rhs = s.b[idx] + s.a_w[idx] * x[idx - 1] + s.a_e[idx] * x[idx + 1] +
                             q_lo[idx] * x[idx - sq] + q_hi[idx] * x[idx + sq];
          const double lower = -lo[idx], upper = -hi[idx];
          const double pivot = m == 0 ? s.a_p[idx] : s.a_p[idx] - lower * cp_prev[i];
          cp[i] = upper / pivot;
          dm[i] = m == 0 ? rhs / pivot : (rhs - lower * d_prev[i]) / pivot;
        }
      }
      for (int m = n - 2; m >= 0; --m) {
        double* dm = d.data() + static_cast<std::size_t>(m) * row;
        const double* cp = c_prime.data() + static_cast<std::size_t>(m) * row;
        const double* d_next = dm + row;
        for (int i = i0; i <= nx; i += 2) dm[i] -= cp[i] * d_next[i];
      }
      for (int m = 0; m < n; ++m) {
        const std::size_t at = base + static_cast<std::size_t>(m) * sl;
        const double* dm = d.data() + static_cast<std::size_t>(m) * row;
        for (int i = i0; i <= nx; i += 2) {
          const std::size_t idx = at + static_cast<std::size_t>(i);
          x[idx] = (1.0 - omega) * x[idx] + omega * dm[i];
        }
      }
    }
  });
}

void relax_colour(const Grid& g, const SevenPointSystem& s, Field& x, double omega, int axis,
                  int colour) {
  if (axis == 0) {
    relax_colour_x(g, s, x, omega, colour);
  } else {
    relax_colour_yz(g, s, x, omega, axis, colour);
  }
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
