// Google Benchmarks of the gas solver's red-black SOR (src/gas/pressure_solver.hpp), with
// cell_updates/s and bytes/cell_update, on the paper grid (50 x 20 x 20), a 2-D 128 x 128 x 1,
// a 100^3 (1 million cells) and a 128^3 grid:
//   - BM_Sor: the solver's iteration (colour-packed coefficients, fused red/black row walk);
//   - BM_SorUnpacked: the same driver on the padded arrays (whole mixed vectors, sor_row);
//   - BM_SorUnfused: sor_row in the plain order, a full red sweep then a full black sweep;
//   - BM_SorTextbookSerial: the textbook scalar loop (serial, a parity test per cell);
//   - BM_SorRepack: packing the coefficients again (once per solve);
//   - BM_Residual: the L1 residual the solver evaluates every `check_every` iterations;
//   - BM_CopyRoof: a copy kernel, the memory-bandwidth roof, in the same binary.
// Bytes per cell update: the 8 coefficient and source doubles read, x read and written once:
// 80 B, the floor (no write-allocate: x is read anyway). Unpacked sweeps touch every cache line
// of the coefficients in both colours' sweeps, so they move more than this unless the lines
// survive in cache between the two.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <memory>
#include <vector>

#include "kernels/gas/red_black_sor.hpp"
#include "src/gas/pressure_solver.hpp"
#include "src/util/parallel.hpp"

namespace pollen::gas {
namespace {

constexpr double kSorBytes = 8 * 8 + 8 + 8;   // coefficients + source, x read, x written
constexpr double kResidualBytes = 8 * 8 + 8;  // coefficients + source, x read
constexpr double kOmega = 1.8;

// Seven-point Laplacian with unit face coefficients, Dirichlet (zero) walls by the half-cell
// rule, b = 1: x approaches a positive solution, no denormals.
struct Case {
  Grid grid;
  SevenPointSystem system;
  Field x;
};

Case make_case(const benchmark::State& st) {
  Grid g;
  g.cells = {int(st.range(0)), int(st.range(1)), int(st.range(2))};
  Case c{g, SevenPointSystem(g), make_field(g)};
  auto& s = c.system;
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i) {
        const std::size_t p = g.index(i, j, k);
        double a_p = 0.0;
        auto face = [&](Field& a, bool interior) {
          a[p] = interior ? 1.0 : 0.0;
          a_p += interior ? 1.0 : 2.0;
        };
        face(s.a_e, i < g.nx());
        face(s.a_w, i > 1);
        face(s.a_n, j < g.ny());
        face(s.a_s, j > 1);
        // 2-D: no z-neighbours and no z-walls.
        if (g.nz() > 1) {
          face(s.a_t, k < g.nz());
          face(s.a_b, k > 1);
        }
        s.a_p[p] = a_p;
        s.b[p] = 1.0;
      }
  return c;
}

void set_rate(benchmark::State& st, const Grid& g, double bytes) {
  const double cells = double(g.interior_cells());
  st.counters["cell_updates/s"] =
      benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate);
  st.counters["bytes/cell_update"] = bytes;
  st.SetBytesProcessed(static_cast<int64_t>(double(st.iterations()) * cells * bytes));
  st.SetLabel(std::to_string(g.nx()) + "x" + std::to_string(g.ny()) + "x" + std::to_string(g.nz()));
}

// Bandwidth roof: b[i] = a[i] over two arrays of doubles (16 bytes per element).
void BM_CopyRoof(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  std::vector<double> a(n, 1.0), b(n, 0.0);
  using Range = tbb::blocked_range<std::size_t>;
  for (auto _ : st) {
    pollen::parallel_for(Range(0, n, 1 << 14), [&](const Range& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) b[i] = a[i];
    });
    benchmark::ClobberMemory();
  }
  st.counters["GB/s"] =
      benchmark::Counter(16.0 * double(n) * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// One SOR iteration (red + black) per benchmark iteration, prepared once.
void sor_prepared(benchmark::State& st, bool pack) {
  Case c = make_case(st);
  const RedBlackSor sor(c.grid, c.system, pack);
  for (auto _ : st) {
    sor.iterate(c.x, kOmega, 1);
    benchmark::ClobberMemory();
  }
  set_rate(st, c.grid, kSorBytes);
}
void BM_Sor(benchmark::State& st) {
  sor_prepared(st, true);
}
void BM_SorUnpacked(benchmark::State& st) {
  sor_prepared(st, false);
}

// Repacking into the solver's storage (what a solve after a new assembly costs; the first
// packing also touches fresh memory).
void BM_SorRepack(benchmark::State& st) {
  Case c = make_case(st);
  RedBlackSor sor(c.grid, c.system, true);
  for (auto _ : st) {
    sor.repack();
    benchmark::ClobberMemory();
  }
  set_rate(st, c.grid, 8 * 8 * 2);  // 8 arrays read, 8 packed values written per cell
}

// The same row kernel in the unfused order: all red rows, then all black rows.
void BM_SorUnfused(benchmark::State& st) {
  Case c = make_case(st);
  const Grid& g = c.grid;
  const auto& s = c.system;
  const std::size_t ny = std::size_t(g.ny()), rows = ny * std::size_t(g.nz());
  const std::size_t sy = g.stride(1), sz = g.stride(2);
  using Range = tbb::blocked_range<std::size_t>;
  auto sweep = [&](std::size_t colour) {
    pollen::parallel_for(Range(0, rows, 4), [&](const Range& rr) {
      for (std::size_t r = rr.begin(); r != rr.end(); ++r) {
        const std::size_t j = r % ny + 1, k = r / ny + 1, base = j * sy + k * sz;
        const SevenPointRow row{s.a_p.data() + base, s.a_e.data() + base, s.a_w.data() + base,
                                s.a_n.data() + base, s.a_s.data() + base, s.a_t.data() + base,
                                s.a_b.data() + base, s.b.data() + base};
        const std::size_t first = (1 + j + k) % 2 == colour ? 1 : 2;
        sor_row(row, c.x.data() + base, std::size_t(g.nx()), sy, sz, first, kOmega);
      }
    });
  };
  for (auto _ : st) {
    sweep(0);
    sweep(1);
    benchmark::ClobberMemory();
  }
  set_rate(st, g, kSorBytes);
}

// Textbook scalar loop, serial: the baseline the vector kernel is measured against.
void BM_SorTextbookSerial(benchmark::State& st) {
  Case c = make_case(st);
  const Grid& g = c.grid;
  const auto& s = c.system;
  const std::size_t sy = g.stride(1), sz = g.stride(2);
  double* x = c.x.data();
  for (auto _ : st) {
    for (int colour : {0, 1})
      for (int k = 1; k <= g.nz(); ++k)
        for (int j = 1; j <= g.ny(); ++j)
          for (int i = 1; i <= g.nx(); ++i) {
            if ((i + j + k) % 2 != colour) continue;
            const std::size_t p = g.index(i, j, k);
            const double sum = s.a_e[p] * x[p + 1] + s.a_w[p] * x[p - 1] + s.a_n[p] * x[p + sy] +
                               s.a_s[p] * x[p - sy] + s.a_t[p] * x[p + sz] + s.a_b[p] * x[p - sz] +
                               s.b[p];
            x[p] = (1.0 - kOmega) * x[p] + kOmega * (sum / s.a_p[p]);
          }
    benchmark::ClobberMemory();
  }
  set_rate(st, g, kSorBytes);
}

void BM_Residual(benchmark::State& st) {
  Case c = make_case(st);
  sor_iterate(c.grid, c.system, c.x, kOmega, 3);
  for (auto _ : st) benchmark::DoNotOptimize(residual_l1(c.grid, c.system, c.x));
  set_rate(st, c.grid, kResidualBytes);
}

void Grids(benchmark::internal::Benchmark* b) {
  b->Args({50, 20, 20})->Args({128, 128, 1})->Args({100, 100, 100})->Args({128, 128, 128});
  b->UseRealTime()->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_CopyRoof)->Arg(1 << 24)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Sor)->Apply(Grids);
BENCHMARK(BM_SorUnpacked)->Apply(Grids);
BENCHMARK(BM_SorUnfused)->Apply(Grids);
BENCHMARK(BM_SorTextbookSerial)->Apply(Grids);
BENCHMARK(BM_SorRepack)->Apply(Grids);
BENCHMARK(BM_Residual)->Apply(Grids);

}  // namespace
}  // namespace pollen::gas

// Threads: POLLEN_THREADS (default: all cores).
int main(int argc, char** argv) {
  const char* env = std::getenv("POLLEN_THREADS");
  const int threads = env ? std::atoi(env) : 0;
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  threads);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
