// Properties of the gas solver's steps rather than of a flow:
// - every converged transient step leaves no cell with a divergence above the stated
//   tolerance: 1e-9 of the inflow, for a continuity tolerance of 1e-10;
// - the result is bitwise the same for 1, 2 and 3 threads (sums in a fixed order, SOR colours
//   and the zebra lines of graded axes independent of the partition).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <string>
#include <vector>

#include "tests/gas_support.hpp"

namespace pollen {
namespace {

TEST(GasSteps, EveryConvergedTransientStepIsDivergenceFree) {
  test::GasRun run = test::make_gas_run(
      test::shipped_case("cases/verification/square_duct.toml"),
      {"grid.cells=[36, 10, 10]", "gas.mode=\"transient\"", "gas.dt=0.01", "gas.end_time=0.05",
       "gas.solver.tolerance=1e-10", "gas.solver.max_outer_iterations=500"});
  for (int n = 1; n <= 5; ++n) {
    const auto r = run.solver->step(0.01);
    ASSERT_TRUE(r.converged) << "step " << n;
    EXPECT_LT(run.solver->max_cell_divergence(), 1e-9) << "step " << n;
  }
}

// Ten steady iterations of the paper box with 1, 2 and 3 threads: every field bit for
// bit the same. `sets` picks the grid (uniform, or graded with its line relaxation). Ten:
// every kernel of the gas step runs in each iteration, and the sanitizer builds run these.
void expect_bitwise_for_any_thread_count(const std::vector<std::string>& sets) {
  std::vector<gas::GasFields> results;
  for (int threads : {1, 2, 3}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    test::GasRun run = test::make_gas_run(test::shipped_case("cases/gas/paper_box.toml"), sets);
    for (int it = 0; it < 10; ++it) run.solver->iterate_steady();
    results.push_back(run.solver->fields());
  }
  for (std::size_t r = 1; r < results.size(); ++r) {
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(0, std::memcmp(results[0].velocity(a).data(), results[r].velocity(a).data(),
                               results[0].u.size() * sizeof(double)))
          << "velocity " << a << ", run " << r;
    EXPECT_EQ(0, std::memcmp(results[0].p.data(), results[r].p.data(),
                             results[0].p.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(results[0].k.data(), results[r].k.data(),
                             results[0].k.size() * sizeof(double)));
    EXPECT_EQ(0, std::memcmp(results[0].epsilon.data(), results[r].epsilon.data(),
                             results[0].epsilon.size() * sizeof(double)));
  }
}

TEST(GasSteps, BitwiseEqualForAnyThreadCount) {
  expect_bitwise_for_any_thread_count({"gas.max_iterations=30"});
}

// Graded in y and z (lines along both) with the two-layer wall treatment, on 8 mm cells away
// from the walls.
TEST(GasSteps, GradedBitwiseEqualForAnyThreadCount) {
  expect_bitwise_for_any_thread_count(
      {"gas.max_iterations=30", "grid.cells=[25, 10, 10]", "grid.grading.z.first_cell=1e-3",
       "grid.grading.y.first_cell=2e-3", "gas.wall_treatment=\"two_layer\""});
}

}  // namespace
}  // namespace pollen
