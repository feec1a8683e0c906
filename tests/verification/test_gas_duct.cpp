// Laminar flow in a square duct: the fully developed axial velocity against the analytic
// series solution (White, Viscous Fluid Flow, 3rd ed. 2006, Eq. 3-48; Shah & London 1978):
//   u(y, z) = 16 a^2 G / (mu pi^3) sum_{i = 1, 3, 5, ...} (-1)^((i-1)/2)
//             [1 - cosh(i pi z / 2a) / cosh(i pi / 2)] cos(i pi y / 2a) / i^3
// on -a <= y, z <= a. Compared as u / u_mean, so G and mu drop out; the discrete mean is the
// inlet velocity exactly (mass conservation). Re = U D / nu = 100 on a 20 x 20 cross-section;
// the hydrodynamic entrance length of a square duct is about 0.09 Re D = 9 D (Shah & London
// 1978), so the profile is taken at 15 D of an 18 D duct, 3 D before the outlet.
// Tolerance: relative L2 error under 1 %: second-order central diffusion on 20 cells across
// leaves an error of order (h / D)^2 = 2.5e-3, the entrance flow decays to well below that
// by 15 D.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tests/gas_support.hpp"

namespace pollen {
namespace {

// The series above without its prefactor, for the unit half-width a = 1.
double duct_shape(double y, double z) {
  const double pi = 3.141592653589793;
  double s = 0.0;
  for (int i = 1; i < 200; i += 2) {
    const double sign = ((i - 1) / 2) % 2 == 0 ? 1.0 : -1.0;
    s += sign * (1.0 - std::cosh(i * pi * z / 2.0) / std::cosh(i * pi / 2.0)) *
         std::cos(i * pi * y / 2.0) / (i * i * i);
  }
  return s;
}

// The relative L2 error (area-weighted over the cells of the section) of u / U at x = 15 D
// against the series, and the discrete mean u / U (the inlet's, exactly, by mass conservation).
struct DuctError {
  double l2, mean;
};

DuctError duct_error(const std::vector<std::string>& sets) {
  const double side = 0.01, length = 18 * side, speed = 0.1;
  test::GasRun run =
      test::run_steady(test::shipped_case("cases/verification/square_duct.toml"), sets);
  EXPECT_TRUE(run.converged);
  const auto& g = run.config.grid;
  EXPECT_NEAR(g.size[0], length, 1e-15);
  const int face = static_cast<int>(std::lround(15 * side / g.dx()));
  // Analytic mean of the shape over the square, by fine quadrature of the series.
  const int q = 400;
  double mean = 0.0;
  for (int a = 0; a < q; ++a)
    for (int b = 0; b < q; ++b)
      mean += duct_shape(-1.0 + (a + 0.5) * 2.0 / q, -1.0 + (b + 0.5) * 2.0 / q);
  mean /= double(q) * q;
  double err2 = 0.0, ref2 = 0.0, discrete_mean = 0.0;
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j) {
      const double area = g.width(1, j) * g.width(2, k);
      const double y = (g.centre(1, j) - 0.5 * side) / (0.5 * side);
      const double z = (g.centre(2, k) - 0.5 * side) / (0.5 * side);
      const double u = run.solver->fields().u[g.index(face, j, k)] / speed;
      const double u_ref = duct_shape(y, z) / mean;
      err2 += area * (u - u_ref) * (u - u_ref);
      ref2 += area * u_ref * u_ref;
      discrete_mean += area * u;
    }
  discrete_mean /= side * side;
  const DuctError e{std::sqrt(err2 / ref2), discrete_mean};
  std::printf(
      "square duct, Re = 100, x = 15 D, %d x %d cells across: relative L2 error %.4f "
      "(mean u / U %.12f)\n",
      g.ny(), g.nz(), e.l2, e.mean);
  return e;
}

TEST(GasDuct, LaminarFullyDevelopedProfileMatchesSeries) {
  const DuctError e = duct_error({});
  EXPECT_NEAR(e.mean, 1.0, 1e-6);  // mass conservation through the section
  EXPECT_LT(e.l2, 0.01);
}

// The same duct on cells graded towards its four walls (first cell 0.2 mm, ratio 1.2, 1 mm
// away from the walls: 20 cells across, finer at the walls and coarser in the core than the
// uniform 0.5 mm): against the series within the same 1 %, and mass conserved as exactly.
TEST(GasDuct, GradedCellsMatchTheSeriesAsTheUniformDo) {
  const DuctError uniform = duct_error({});
  const DuctError graded = duct_error({"grid.cells=[72, 10, 10]", "grid.grading.y.first_cell=2e-4",
                                       "grid.grading.z.first_cell=2e-4"});
  EXPECT_NEAR(graded.mean, 1.0, 1e-6);
  EXPECT_LT(graded.l2, 0.01);
  std::printf("graded / uniform L2 error: %.3f\n", graded.l2 / uniform.l2);
}

}  // namespace
}  // namespace pollen
