// GasSolver: the pressure correction of SIMPLE / SIMPLEC (kernels/gas/simple.hpp), its SOR
// solve, and the corrections of velocity and pressure.
#include <algorithm>
#include <cmath>

#include "kernels/gas/simple.hpp"
#include "src/gas/cell_loops.hpp"
#include "src/gas/gas_solver.hpp"
#include "src/gas/line_sor.hpp"

namespace pollen::gas {

// Pressure correction (SIMPLE): a_P p'_P = sum a_nb p'_nb + b, a_nb = rho eps_f A d, b the
// mass imbalance of the predicted velocities. Returns the normalised continuity residual.
double GasSolver::solve_pressure_correction(double dt, int& sweeps) {
  const Grid& g = m_grid;
  const double rho = m_settings.density;
  SevenPointSystem& sys = m_pressure;
  Field* nb[3][2] = {{&sys.a_w, &sys.a_e}, {&sys.a_s, &sys.a_n}, {&sys.a_b, &sys.a_t}};
  const Field& eps = m_f.void_fraction;
  const Field& eps_old = m_old.void_fraction;
  for_each_cell(g, [&](const Cell& c, std::size_t i) {
    double a_p = 0.0, imbalance = 0.0;
    for (int d = 0; d < 3; ++d) {
      const std::size_t sd = g.stride(d);
      const double area = g.face_area(d, c[0], c[1], c[2]);
      imbalance += m_mass_flux[d][i] - m_mass_flux[d][i - sd];
      // Plus face i, minus face i - sd. Interior faces couple to the neighbour; boundary
      // faces only where open to an outlet (p' = 0 outside, stored d of the open part).
      const double plus =
          pressure_correction_coefficient(rho, eps[i], eps[i + sd], area, m_d[d][i]);
      const double minus =
          pressure_correction_coefficient(rho, eps[i], eps[i - sd], area, m_d[d][i - sd]);
      const bool plus_boundary = c[d] == g.cells[d], minus_boundary = c[d] == 1;
      (*nb[d][1])[i] = plus_boundary ? 0.0 : plus;
      (*nb[d][0])[i] = minus_boundary ? 0.0 : minus;
      a_p += plus + minus;  // boundary faces: d is 0 on walls and inlets
    }
    if (dt > 0.0) imbalance += rho * (eps[i] - eps_old[i]) * g.cell_volume(c[0], c[1], c[2]) / dt;
    sys.a_p[i] = a_p > 0.0 ? a_p : 1.0;
    sys.b[i] = -imbalance;
  });
  // p' starts from zero each outer iteration (it is a correction, not a field to continue).
  std::fill(m_p_correction.begin(), m_p_correction.end(), 0.0);
  sweeps = solve_pressure_system().iterations;
  const double continuity =
      sum_over_cells(g, [&](const Cell&, std::size_t i) { return std::abs(sys.b[i]); }) /
      m_reference_mass_flow;

  // Correct velocities on interior faces and on the open part of outlets, then pressure.
  const double alpha_p = m_settings.relax_pressure;
  Field& pc = m_p_correction;
  for (int a = 0; a < 3; ++a) {
    Field& u = m_f.velocity(a);
    const std::size_t sa = g.stride(a);
    for_each_cell(g, [&](const Cell& c, std::size_t i) {
      if (c[a] < g.cells[a]) {
        u[i] += m_d[a][i] * (pc[i] - pc[i + sa]);
      } else if (m_d[a][i] > 0.0) {
        u[i] += m_d[a][i] * pc[i];  // max-side outlet: p' = 0 outside
      }
      if (c[a] == 1 && m_d[a][i - sa] > 0.0) u[i - sa] -= m_d[a][i - sa] * pc[i];
    });
  }
  if (!m_has_outlet) {
    // Closed box: pressure is defined up to a constant; keep the correction's mean at zero.
    const double mean = sum_over_cells(g, [&](const Cell&, std::size_t i) { return pc[i]; }) /
                        static_cast<double>(g.interior_cells());
    for_each_cell(g, [&](const Cell&, std::size_t i) { pc[i] -= mean; });
  }
  for_each_cell(g, [&](const Cell&, std::size_t i) { m_f.p[i] += alpha_p * pc[i]; });
  return continuity;
}

// Red-black SOR with an additive correction of the constant mode (Settari & Aziz 1973, the
// one-block case): the pressure correction is a Neumann problem except at the outlets, and its
// slowest SOR mode is a near-constant shift of p' that only the small outlet conductances can
// fix. Before each block of sweeps, p' is shifted by the constant c that zeroes the summed
// residual: c = sum r / sum (a_P - sum a_nb), the denominator being the cells' conductance to
// fixed values (outlets; zero in a closed box, where the mean is removed instead). The norm is
// the L1 sum over cells by k-planes (sum_over_cells); the first block always runs, p' starting
// from zero.
SorResult GasSolver::solve_pressure_system() {
  const Grid& g = m_grid;
  const SevenPointSystem& sys = m_pressure;
  Field& x = m_p_correction;
  if (!m_pressure_sor) {
    m_pressure_sor = std::make_unique<RedBlackSor>(g, sys);
  } else {
    m_pressure_sor->repack();
  }
  const std::size_t sy = g.stride(1), sz = g.stride(2);
  auto residual = [&](std::size_t i) {
    return sys.b[i] + sys.a_e[i] * x[i + 1] + sys.a_w[i] * x[i - 1] + sys.a_n[i] * x[i + sy] +
           sys.a_s[i] * x[i - sy] + sys.a_t[i] * x[i + sz] + sys.a_b[i] * x[i - sz] -
           sys.a_p[i] * x[i];
  };
  const double leak = sum_over_cells(g, [&](const Cell&, std::size_t i) {
    return sys.a_p[i] -
           (sys.a_e[i] + sys.a_w[i] + sys.a_n[i] + sys.a_s[i] + sys.a_t[i] + sys.a_b[i]);
  });
  const SorSettings& set = m_settings.pressure_sor;
  // Graded axes: relaxed by lines along them (src/gas/line_sor.hpp), point SOR elsewhere.
  const std::array<bool, 3> line_axes{g.graded(0), g.graded(1), g.graded(2)};
  const bool shift = m_has_outlet && leak > 0.0;
  return sor_convergence_loop(
      set, SorFirstCheck::after_first_block,
      [&] {
        return sum_over_cells(g, [&](const Cell&, std::size_t i) { return std::abs(residual(i)); });
      },
      [&](int n) {
        if (shift) {
          const double c =
              sum_over_cells(g, [&](const Cell&, std::size_t i) { return residual(i); }) / leak;
          for_each_cell(g, [&](const Cell&, std::size_t i) { x[i] += c; });
        }
        if (line_axes[0] || line_axes[1] || line_axes[2]) {
          line_sor_iterate(g, sys, x, set.omega, line_axes, n);
        } else {
          m_pressure_sor->iterate(x, set.omega, n);
        }
      });
}

}  // namespace pollen::gas
