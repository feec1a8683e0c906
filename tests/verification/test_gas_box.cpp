// The paper's box without particles (cases/gas/paper_box.toml): the features the paper reports
// for the gas flow (Table 2 and Figs. 3-4 of "Investigation of the Dispersion Behavior of
// Inertial Particles within Accelerated Domain"; docs/case.md) and mass conservation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "tests/gas_support.hpp"

namespace pollen {
namespace {

// One steady solution (about half a minute on 2 cores) checked for everything below, in one
// test so that CTest's one process per test computes it once.
test::GasRun* run_ = nullptr;

double u(int axis, double x, double y, double z) {
  const auto& f = run_->solver->fields();
  return gas::sample(run_->config.grid, f.velocity(axis), axis, {x, y, z});
}

void check_Converges() {
  ASSERT_TRUE(run_->converged);
  std::printf("paper box: %d SIMPLE iterations\n", run_->iterations);
}

// Mass conservation of the converged state: inflow equals outflow to 1e-10 relative, and no cell's
// divergence exceeds 1e-10 of the inflow (the converged state; the continuity residual is 1e-9
// before the last correction).
void check_MassIsConserved() {
  const auto& s = *run_->solver;
  double in = 0.0, out = 0.0;
  for (std::size_t p = 0; p < s.boundaries().patches.size(); ++p) {
    const double q = s.patch_outflow(p);
    (q < 0.0 ? in : out) += std::abs(q);
  }
  EXPECT_NEAR(in, 0.024 * 0.024 * 1.0, 1e-15);  // the exact inlet area x 1 m/s
  EXPECT_LT(std::abs(out - in) / in, 1e-10);
  EXPECT_LT(s.max_cell_divergence(), 1e-10);
}

// docs/case.md: mean outlet velocity 2.0 m/s (5.76e-4 m^3/s through 2 x 144 mm^2); for Case 2 the
// box is symmetric about x = 0.1 m, so each outlet carries half, within 1 %.
void check_MeanOutletVelocityIsTwoMetresPerSecond() {
  const auto& s = *run_->solver;
  for (std::size_t p = 0; p < s.boundaries().patches.size(); ++p) {
    const auto& patch = s.boundaries().patches[p];
    if (patch.kind != gas::PatchKind::outlet) continue;
    const double area = (patch.hi[0] - patch.lo[0]) * (patch.hi[1] - patch.lo[1]);
    const double mean = s.patch_outflow(p) / area;
    std::printf("outlet %s: mean velocity %.5f m/s\n", patch.name.c_str(), mean);
    EXPECT_NEAR(mean, 2.0, 0.02) << patch.name;
  }
}

// The jet reaches the floor: downward along its axis down to one cell above the floor, and
// a stagnation point on the floor under the inlet (the floor-parallel velocity changes sign
// there, flowing away on both sides).
void check_JetReachesTheFloorAndTurns() {
  const double y = 0.04;
  for (double z = 0.07; z >= 0.006; z -= 0.008)
    EXPECT_LT(u(2, 0.10, y, z), -0.05) << "w on the jet axis at z = " << z;
  const double z_floor = 0.002;  // first cell centre
  EXPECT_LT(u(0, 0.08, y, z_floor), -0.05);
  EXPECT_GT(u(0, 0.12, y, z_floor), 0.05);
  EXPECT_LT(std::abs(u(0, 0.10, y, z_floor)), 0.05 * std::abs(u(0, 0.08, y, z_floor)) + 1e-3);
}

// Two counter-rotating recirculations either side of the jet in the XZ plane y = 0.04: on a
// vertical line through each half the horizontal velocity flows away from the jet near the
// floor and back towards it higher up, and the circulation (the integral of the vorticity
// omega_y = du/dz - dw/dx over the half plane, i.e. the line integral of u around it) has
// opposite signs in the two halves.
void check_TwoCounterRotatingRecirculations() {
  const double y = 0.04;
  for (double x : {0.05, 0.15}) {
    const double away = x < 0.1 ? -1.0 : 1.0;
    double low = 0.0, high = 0.0;
    for (double z = 0.002; z < 0.079; z += 0.002) {
      const double ux = away * u(0, x, y, z);
      if (z < 0.04) low = std::max(low, ux);
      if (z > 0.04) high = std::min(high, ux);
    }
    EXPECT_GT(low, 0.05) << "outward flow near the floor at x = " << x;
    EXPECT_LT(high, -0.01) << "return flow above at x = " << x;
  }
  // Circulation around each half: the boundary of [x0, x1] x [0, 0.08], counter-clockwise
  // in the (x, z) plane; the walls contribute nothing (no slip), so take it just inside.
  auto circulation = [&](double x0, double x1) {
    const double e = 0.002, n = 200;
    double c = 0.0;
    for (int i = 0; i < n; ++i) {
      const double s = (i + 0.5) / n;
      const double x = x0 + (x1 - x0) * s, z = e + (0.08 - 2 * e) * s;
      c += u(0, x, y, e) * (x1 - x0) / n;         // bottom, +x
      c += u(2, x1, y, z) * (0.08 - 2 * e) / n;   // right side, +z
      c -= u(0, x, y, 0.08 - e) * (x1 - x0) / n;  // top, -x
      c -= u(2, x0, y, z) * (0.08 - 2 * e) / n;   // left side, -z
    }
    return c;
  };
  const double left = circulation(0.002, 0.1), right = circulation(0.1, 0.198);
  std::printf("circulation in the plane y = 0.04: left %.5f, right %.5f m^2/s\n", left, right);
  EXPECT_LT(left * right, 0.0);
  EXPECT_GT(std::abs(left), 1e-3);
  EXPECT_GT(std::abs(right), 1e-3);
}

TEST(GasPaperBox, FlowFeaturesAndMassBalance) {
  // Converged tighter than the shipped case (1e-6) so that the global balance can be held to
  // 1e-10.
  test::GasRun run = test::run_steady(test::shipped_case("cases/gas/paper_box.toml"),
                                      {"gas.solver.tolerance=1e-9"});
  run_ = &run;
  check_Converges();
  if (!run.converged) return;
  {
    SCOPED_TRACE("MassIsConserved");
    check_MassIsConserved();
  }
  {
    SCOPED_TRACE("MeanOutletVelocityIsTwoMetresPerSecond");
    check_MeanOutletVelocityIsTwoMetresPerSecond();
  }
  {
    SCOPED_TRACE("JetReachesTheFloorAndTurns");
    check_JetReachesTheFloorAndTurns();
  }
  {
    SCOPED_TRACE("TwoCounterRotatingRecirculations");
    check_TwoCounterRotatingRecirculations();
  }
  run_ = nullptr;
}

// The same box on cells graded towards the floor and the ceiling (first cell 0.5 mm, ratio
// 1.2, to the uniform 4 mm: 35 cells in z), both grids with the two-layer wall treatment (the
// 4 mm grid's first centre lies below the log layer under the wall jet, y+ about 6 by an
// estimate, where the standard wall functions do not hold): mass conserved as exactly; each
// outlet's flow within 1 % of the uniform grid's (measured 1e-5); the wall jet along the floor (u
// at x = 0.15 m, y = 0.04 m) from 8 mm up, where the two grids have the same cells, within 8 % of
// the jet's peak of the uniform grid's (measured 5.2 %: the graded grid resolves the jet's inner
// layer below, which the 4 mm grid's wall cell spans).
TEST(GasPaperBox, GradedFloorAndCeilingKeepTheOutletsAndTheJetAboveTheFloor) {
  const std::vector<std::string> tight{"gas.solver.tolerance=1e-9",
                                       "gas.wall_treatment=\"two_layer\""};
  test::GasRun uniform = test::run_steady(test::shipped_case("cases/gas/paper_box.toml"), tight);
  test::GasRun graded =
      test::run_steady(test::shipped_case("cases/gas/paper_box.toml"),
                       {"gas.solver.tolerance=1e-9", "grid.grading.z.first_cell=5e-4",
                        "gas.wall_treatment=\"two_layer\""});
  ASSERT_TRUE(uniform.converged);
  ASSERT_TRUE(graded.converged);
  std::printf(
      "paper box: uniform %d x %d x %d cells, %d iterations; graded %d x %d x %d cells, %d "
      "iterations\n",
      uniform.config.grid.nx(), uniform.config.grid.ny(), uniform.config.grid.nz(),
      uniform.iterations, graded.config.grid.nx(), graded.config.grid.ny(), graded.config.grid.nz(),
      graded.iterations);
  const auto& s = *graded.solver;
  double in = 0.0, out = 0.0;
  for (std::size_t p = 0; p < s.boundaries().patches.size(); ++p) {
    const double q = s.patch_outflow(p);
    (q < 0.0 ? in : out) += std::abs(q);
    const double q_uniform = uniform.solver->patch_outflow(p);
    std::printf("patch %s: %.6e m^3/s graded, %.6e uniform\n",
                s.boundaries().patches[p].name.c_str(), q, q_uniform);
    EXPECT_NEAR(q / q_uniform, 1.0, 0.01) << s.boundaries().patches[p].name;
  }
  EXPECT_LT(std::abs(out - in) / in, 1e-10);
  EXPECT_LT(s.max_cell_divergence(), 1e-10);
  double worst = 0.0, peak = 0.0;
  for (double z = 0.008; z <= 0.0401; z += 0.004) {
    const std::array<double, 3> x{0.15, 0.04, z};
    const double ug = gas::sample(graded.config.grid, graded.solver->fields().u, 0, x);
    const double uu = gas::sample(uniform.config.grid, uniform.solver->fields().u, 0, x);
    std::printf("  z = %.3f m: u %.4f m/s graded, %.4f uniform\n", z, ug, uu);
    worst = std::max(worst, std::abs(ug - uu));
    peak = std::max(peak, std::abs(uu));
  }
  std::printf("wall jet from 8 mm up: largest difference %.4f m/s of a peak %.4f m/s\n", worst,
              peak);
  EXPECT_LT(worst, 0.08 * peak);
}

}  // namespace
}  // namespace pollen
