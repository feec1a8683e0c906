// Lid-driven cavity against Ghia, Ghia & Shin (1982), J. Comput. Phys. 48:387-411, Tables I
// and II (tests/data/ghia1982_cavity_*.csv), on the shipped 128 x 128 cases.
// Tolerance: 2 % of the lid speed at every tabulated point (Ghia's own
// solution is a 129 x 129 vorticity-stream-function result, so agreement beyond about 1 % is
// not expected from a different second-order discretisation on a comparable grid).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "tests/gas_support.hpp"

namespace pollen {
namespace {

double expect_matches_ghia(const std::string& case_file, const std::string& re,
                           const std::vector<std::string>& sets = {}) {
  test::GasRun run = test::run_steady(test::shipped_case(case_file), sets);
  EXPECT_TRUE(run.converged) << case_file << " did not converge";
  const auto& g = run.config.grid;
  const auto& f = run.solver->fields();
  const double z = 0.5 * g.size[2];
  double worst = 0.0;
  for (const auto& row : test::read_reference_csv("ghia1982_cavity_u_vertical_centreline.csv")) {
    if (row.at("Re") != re) continue;
    const double y = std::stod(row.at("y")), u_ref = std::stod(row.at("u"));
    const double u = gas::sample(g, f.u, 0, {0.5, y, z});
    EXPECT_NEAR(u, u_ref, 0.02) << "u at y = " << y << ", Re = " << re;
    worst = std::max(worst, std::abs(u - u_ref));
  }
  for (const auto& row : test::read_reference_csv("ghia1982_cavity_v_horizontal_centreline.csv")) {
    if (row.at("Re") != re) continue;
    const double x = std::stod(row.at("x")), v_ref = std::stod(row.at("v"));
    const double v = gas::sample(g, f.v, 1, {x, 0.5, z});
    EXPECT_NEAR(v, v_ref, 0.02) << "v at x = " << x << ", Re = " << re;
    worst = std::max(worst, std::abs(v - v_ref));
  }
  std::printf(
      "Re = %s, %d x %d cells: largest centreline error %.4f of the lid speed, %d "
      "iterations\n",
      re.c_str(), g.nx(), g.ny(), worst, run.iterations);
  return worst;
}

TEST(GasCavity, Re100MatchesGhia) {
  expect_matches_ghia("cases/verification/cavity_re100.toml", "100");
}

TEST(GasCavity, Re1000MatchesGhia) {
  expect_matches_ghia("cases/verification/cavity_re1000.toml", "1000");
}

// Re = 1000 on 64 x 64 uniform cells graded towards all four walls (first cell 2 mm of the
// unit cavity, ratio 1.1, to the uniform 1/64 away from them: 90 cells per axis): within
// Ghia's 2 % like the uniform 128 x 128 (measured 1.85 %; the uniform 64 x 64 it refines, 1.80 %:
// the tabulated centreline points lie mostly in the core the two share).
TEST(GasCavity, Re1000OnGradedCellsMatchesGhia) {
  expect_matches_ghia("cases/verification/cavity_re1000.toml", "1000",
                      {"grid.cells=[64, 64, 1]", "grid.size=[1.0, 1.0, 0.015625]",
                       "grid.grading.x.first_cell=0.002", "grid.grading.y.first_cell=0.002",
                       "grid.grading.x.growth=1.1", "grid.grading.y.growth=1.1"});
}

}  // namespace
}  // namespace pollen
