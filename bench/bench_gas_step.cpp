// Google Benchmark of one transient SIMPLE step of the gas solver (k-epsilon, dt = 1 ms, the
// coupled cases' gas step) on the paper's box: its 50 x 20 x 20 grid, started from the
// converged steady jet (the state of a coupled run), and a 1.28-million-cell grid (1 mm
// cells), started from rest after one warm-up step, at most 5 outer iterations per step. Counters:
// outer iterations and pressure SOR sweeps per step, cells, and cell-steps/s.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include "src/coupling/diffusion_smoothing.hpp"
#include "src/gas/gas_solver.hpp"
#include "src/io/case_file.hpp"
#include "src/io/gas_case.hpp"

namespace pollen::gas {
namespace {

int threads() {
  const char* t = std::getenv("POLLEN_THREADS");
  return t ? std::atoi(t) : 2;
}

std::unique_ptr<GasSolver> make_solver(const std::vector<std::string>& sets) {
  CaseFile f = CaseFile::load(std::string(POLLEN_SOURCE_DIR) + "/cases/gas/paper_box.toml");
  for (const auto& s : sets) f.set(s);
  const GasCase c = read_gas_case(f);
  return std::make_unique<GasSolver>(c.grid, c.settings, c.boundaries);
}

void run_steps(benchmark::State& st, GasSolver& s) {
  double outer = 0.0, sweeps = 0.0;
  for (auto _ : st) {
    const auto r = s.step(1e-3);
    outer += r.outer_iterations;
    sweeps += r.residuals.pressure_sweeps;
  }
  const double n = double(st.iterations());
  st.counters["outer_per_step"] = outer / n;
  st.counters["last_pressure_sweeps"] = sweeps / n;
  st.counters["cells"] = double(s.grid().interior_cells());
  st.counters["cell_steps/s"] =
      benchmark::Counter(double(s.grid().interior_cells()) * n, benchmark::Counter::kIsRate);
}

// Tolerance 1e-4 per step (scaled residuals), as in the coupled cases.
const std::vector<std::string> kStep = {"gas.solver.tolerance=1e-4",
                                        "gas.solver.max_outer_iterations=100"};

void BM_GasStepPaperGrid(benchmark::State& st) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads());
  static std::unique_ptr<GasSolver> solver = [] {
    auto s = make_solver(kStep);
    s->solve_steady(20000, 0, [](int, const StepReport&) {});
    return s;
  }();
  run_steps(st, *solver);
}
BENCHMARK(BM_GasStepPaperGrid)->Unit(benchmark::kMillisecond)->Iterations(20)->UseRealTime();

void BM_GasStepMillionCells(benchmark::State& st) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads());
  // Capped at 5 outer iterations per step: a step of this grid from rest does not converge in
  // that, so the figure is the cost of 5 outer iterations (per-iteration cost x 5).
  std::vector<std::string> sets = {"gas.solver.tolerance=1e-4", "gas.solver.max_outer_iterations=5",
                                   "grid.cells=[200, 80, 80]"};
  static std::unique_ptr<GasSolver> solver = [&] {
    auto s = make_solver(sets);
    s->step(1e-3);
    return s;
  }();
  run_steps(st, *solver);
}
BENCHMARK(BM_GasStepMillionCells)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

// The paper box graded towards its floor and ceiling (first cell Arg / 100 mm: 0.25 and 0.5
// mm, ratio 1.2, to the uniform 4 mm), two-layer wall treatment, from the converged steady jet:
// its cost beside BM_GasStepPaperGrid (the same 50 x 20 cells across, more in z, and the
// pressure correction relaxed by lines along z).
void BM_GasStepGradedFloor(benchmark::State& st) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads());
  std::vector<std::string> sets = kStep;
  sets.push_back("grid.grading.z.first_cell=" + std::to_string(st.range(0) * 1e-5));
  sets.push_back("gas.wall_treatment=\"two_layer\"");
  auto solver = make_solver(sets);
  solver->solve_steady(20000, 0, [](int, const StepReport&) {});
  run_steps(st, *solver);
}
BENCHMARK(BM_GasStepGradedFloor)
    ->Arg(25)
    ->Arg(50)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(20)
    ->UseRealTime();

// The diffusion smoothing of coupling.void_fraction = "diffusion" (docs/near_wall.md) per
// coupling interval, to set beside the gas step: 8 cell fields (the solid volume, the drag
// coefficient and three drag sources, the three components of the seen velocity), b = 4 mm,
// the default N = max(2, ceil((b/h)^2 / 2)) pseudo-time steps (2, 2, 8), on the paper grid
// (4 mm cells) and on 2 mm and 1 mm cells. Counter: cell-fields smoothed per second.
void BM_DiffusionSmoothing(benchmark::State& st) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads());
  const int scale = static_cast<int>(st.range(0));  // cells per 4 mm
  Grid g;
  g.cells = {50 * scale, 20 * scale, 20 * scale};
  g.size = {0.2, 0.08, 0.08};
  const double ratio = 4e-3 / g.dx();
  const int steps = std::max(2, static_cast<int>(std::ceil(0.5 * ratio * ratio)));
  const coupling::DiffusionSmoothing smoothing(g, {.bandwidth = 4e-3, .steps = steps});
  std::vector<Field> fields(8, make_field(g));
  for (std::size_t f = 0; f < fields.size(); ++f)
    for (std::size_t i = 0; i < fields[f].size(); ++i) fields[f][i] = double((i * 7 + f) % 13);
  for (auto _ : st) {
    smoothing.apply(coupling::DiffusionSmoothing::Content::amounts,
                    {&fields[0]});  // the solid volume
    smoothing.apply(coupling::DiffusionSmoothing::Content::amounts,
                    {&fields[1], &fields[2], &fields[3], &fields[4]});  // K and E
    smoothing.apply(coupling::DiffusionSmoothing::Content::values,
                    {&fields[5], &fields[6], &fields[7]});  // the seen velocity
    benchmark::DoNotOptimize(fields[0][g.index(1, 1, 1)]);
  }
  st.counters["cells"] = double(g.interior_cells());
  st.counters["steps"] = steps;
  st.counters["cell_fields/s"] = benchmark::Counter(
      double(g.interior_cells()) * 8.0 * double(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DiffusionSmoothing)
    ->Arg(1)
    ->Arg(2)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace pollen::gas

BENCHMARK_MAIN();
