// Red-black SOR (src/gas/pressure_solver.hpp): a Poisson manufactured solution with its order
// of convergence, a pure-Neumann system (the cavity's pressure correction) solved up to a
// constant, bitwise equality with a textbook red-then-black loop and across thread counts, and
// the iteration count against omega.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <numbers>
#include <vector>

#include "src/gas/pressure_solver.hpp"

namespace pollen::gas {
namespace {

using std::numbers::pi;

enum class Boundary { kDirichlet, kNeumann };

// The standard seven-point finite-volume discretisation of -lap(phi) = f (Versteeg &
// Malalasekera 2007, Sec. 4.3): per face, a_nb = A / h; on a Dirichlet face the boundary value
// sits h/2 from the centre, so the coefficient towards the ghost is zeroed and 2 A / h goes to
// a_p and 2 A / h phi_face to b (the half-cell treatment, their Sec. 4.4). A Neumann face with
// zero gradient contributes nothing. The source is the point value at the centre times V.
struct Problem {
  Grid grid;
  SevenPointSystem system;
  Field exact;  // phi at the cell centres
};

using Fn = std::function<double(double, double, double)>;

Problem assemble(std::array<int, 3> cells, std::array<double, 3> size, Boundary bc, const Fn& phi,
                 const Fn& f) {
  Grid g;
  g.cells = cells;
  g.size = size;
  Problem p{g, SevenPointSystem(g), make_field(g)};
  const double dx = g.dx(), dy = g.dy(), dz = g.dz();
  const double ax = dy * dz / dx, ay = dx * dz / dy, az = dx * dy / dz;  // A / h per axis
  auto& s = p.system;
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i) {
        const std::size_t c = g.index(i, j, k);
        const double x = (i - 0.5) * dx, y = (j - 0.5) * dy, z = (k - 0.5) * dz;
        p.exact[c] = phi(x, y, z);
        double a_p = 0.0, b = f(x, y, z) * g.uniform_cell_volume();
        // One face: interior neighbour, or boundary (Dirichlet at the face centre fx, fy, fz).
        auto face = [&](double& a_nb, bool interior, double a, double fx, double fy, double fz) {
          if (interior) {
            a_nb = a;
            a_p += a;
          } else {
            a_nb = 0.0;
            if (bc == Boundary::kDirichlet) {
              a_p += 2.0 * a;
              b += 2.0 * a * phi(fx, fy, fz);
            }
          }
        };
        face(s.a_e[c], i < g.nx(), ax, g.size[0], y, z);
        face(s.a_w[c], i > 1, ax, 0.0, y, z);
        face(s.a_n[c], j < g.ny(), ay, x, g.size[1], z);
        face(s.a_s[c], j > 1, ay, x, 0.0, z);
        face(s.a_t[c], k < g.nz(), az, x, y, g.size[2]);
        face(s.a_b[c], k > 1, az, x, y, 0.0);
        s.a_p[c] = a_p;
        s.b[c] = b;
      }
  return p;
}

template <class F>
void for_interior(const Grid& g, F&& f) {
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i) f(g.index(i, j, k));
}

// Young's optimal omega from the Jacobi spectral radius of the seven-point Laplacian with
// homogeneous Dirichlet walls, rho = sum_a cos(pi/n_a)/h_a^2 / sum_a 1/h_a^2 (Saad 2003,
// Sec. 4.2.5); for the cube, 2 / (1 + sin(pi h)).
double young_omega(const Grid& g) {
  double num = 0.0, den = 0.0;
  for (int a = 0; a < 3; ++a) {
    if (g.cells[a] == 1) continue;
    const double w = 1.0 / (g.spacing(a) * g.spacing(a));
    num += w * std::cos(pi / g.cells[a]);
    den += w;
  }
  const double rho = num / den;
  return 2.0 / (1.0 + std::sqrt(1.0 - rho * rho));
}

// Non-cubic box, different cell counts and spacings per axis. The sine product alone is an
// eigenvector of the discrete operator (its error is the eigenvalue's alone); the harmonic
// part exp(x) cos(y) + z is not, and gives non-zero, varying Dirichlet values, so b carries
// boundary terms and the half-cell treatment is tested.
constexpr std::array<double, 3> kBox{1.0, 0.5, 0.75};
double phi_dirichlet(double x, double y, double z) {
  return std::sin(pi * x / kBox[0]) * std::sin(2 * pi * y / kBox[1]) * std::sin(pi * z / kBox[2]) +
         std::exp(x) * std::cos(y) + z;
}
double f_dirichlet(double x, double y, double z) {
  const double k2 =
      pi * pi * (1 / (kBox[0] * kBox[0]) + 4 / (kBox[1] * kBox[1]) + 1 / (kBox[2] * kBox[2]));
  return k2 * std::sin(pi * x / kBox[0]) * std::sin(2 * pi * y / kBox[1]) *
         std::sin(pi * z / kBox[2]);
}
// Zero normal gradient on every wall.
double phi_neumann(double x, double y, double z) {
  return std::cos(pi * x / kBox[0]) * std::cos(2 * pi * y / kBox[1]) * std::cos(pi * z / kBox[2]);
}
double f_neumann(double x, double y, double z) {
  const double k2 =
      pi * pi * (1 / (kBox[0] * kBox[0]) + 4 / (kBox[1] * kBox[1]) + 1 / (kBox[2] * kBox[2]));
  return k2 * phi_neumann(x, y, z);
}

std::array<int, 3> level_cells(int n) {
  return {n, 3 * n / 4, n / 2};
}

TEST(RedBlackSor, ManufacturedPoissonIsSecondOrder) {
  std::vector<double> errors;
  const std::vector<int> levels{8, 16, 32};
  for (int n : levels) {
    Problem p = assemble(level_cells(n), kBox, Boundary::kDirichlet, phi_dirichlet, f_dirichlet);
    Field x = make_field(p.grid);
    SorSettings s;
    s.omega = young_omega(p.grid);
    s.relative_tolerance = 1e-12;  // algebraic error far below the discretisation error
    const SorResult r = solve_red_black_sor(p.grid, p.system, x, s);
    ASSERT_TRUE(r.converged) << n << ": " << r.iterations << " iterations, residual " << r.residual
                             << " of " << r.initial_residual;
    double e = 0.0;
    for_interior(p.grid, [&](std::size_t c) { e = std::max(e, std::fabs(x[c] - p.exact[c])); });
    errors.push_back(e);
    std::printf("n = %2d: %4d iterations (omega %.4f), max error %.3e\n", n, r.iterations, s.omega,
                e);
  }
  // Order 2 +- 0.15 on each refinement: the scheme is second order in the interior and the
  // half-cell Dirichlet treatment keeps the global error O(h^2); the margin covers the
  // pre-asymptotic coarse level (8 cells; 4 across z) and the max norm's sensitivity to where
  // the extremum falls (Basilisk's src/test/poisson.c fits order 2 likewise).
  for (std::size_t l = 1; l < errors.size(); ++l) {
    const double order = std::log2(errors[l - 1] / errors[l]);
    std::printf("order %d -> %d: %.3f\n", levels[l - 1], levels[l], order);
    EXPECT_NEAR(order, 2.0, 0.15) << levels[l - 1] << " -> " << levels[l];
  }
}

TEST(RedBlackSor, PureNeumannConvergesUpToAConstant) {
  std::vector<double> errors;
  for (int n : {16, 32}) {
    Problem p = assemble(level_cells(n), kBox, Boundary::kNeumann, phi_neumann, f_neumann);
    // Compatibility: the sources must sum to zero (the net boundary flux); remove the
    // discretisation's small imbalance as the pressure correction does with its mass defect.
    double sum = 0.0;
    for_interior(p.grid, [&](std::size_t c) { sum += p.system.b[c]; });
    const double mean = sum / double(p.grid.interior_cells());
    for_interior(p.grid, [&](std::size_t c) { p.system.b[c] -= mean; });
    Field x = make_field(p.grid);
    SorSettings s;
    s.omega = young_omega(p.grid);
    s.relative_tolerance = 1e-10;
    const SorResult r = solve_red_black_sor(p.grid, p.system, x, s);
    ASSERT_TRUE(r.converged) << n << ": " << r.iterations << " iterations, residual " << r.residual
                             << " of " << r.initial_residual;
    // Compare after removing the mean difference (the free constant).
    double shift = 0.0;
    for_interior(p.grid, [&](std::size_t c) { shift += x[c] - p.exact[c]; });
    shift /= double(p.grid.interior_cells());
    double e = 0.0;
    for_interior(p.grid,
                 [&](std::size_t c) { e = std::max(e, std::fabs(x[c] - shift - p.exact[c])); });
    errors.push_back(e);
    std::printf("Neumann n = %2d: %4d iterations, max error up to a constant %.3e\n", n,
                r.iterations, e);
  }
  // Second order here too (same +- 0.15 reasoning as the Dirichlet case).
  EXPECT_NEAR(std::log2(errors[0] / errors[1]), 2.0, 0.15);
}

// The textbook order: every red cell, then every black cell, with the kernel's arithmetic
// spelled out in the same operation order (so equality is bitwise).
void reference_iteration(const Grid& g, const SevenPointSystem& s, Field& x, double omega) {
  const std::size_t sy = g.stride(1), sz = g.stride(2);
  for (int colour : {0, 1})
    for (int k = 1; k <= g.nz(); ++k)
      for (int j = 1; j <= g.ny(); ++j)
        for (int i = 1; i <= g.nx(); ++i) {
          if ((i + j + k) % 2 != colour) continue;
          const std::size_t c = g.index(i, j, k);
          double sum = s.a_e[c] * x[c + 1];
          sum += s.a_w[c] * x[c - 1];
          sum += s.a_n[c] * x[c + sy];
          sum += s.a_s[c] * x[c - sy];
          sum += s.a_t[c] * x[c + sz];
          sum += s.a_b[c] * x[c - sz];
          sum += s.b[c];
          x[c] = (1.0 - omega) * x[c] + omega * (sum / s.a_p[c]);
        }
}

// A diagonally dominant system with varied coefficients, including rows outside the system
// (a_p = 1, a_nb = 0, b = x) and garbage in the ghosts of x (their coefficients are zero).
Problem random_system(std::array<int, 3> cells) {
  Grid g;
  g.cells = cells;
  Problem p{g, SevenPointSystem(g), make_field(g)};
  auto& s = p.system;
  std::uint64_t state = 12345;
  auto rnd = [&] {  // xorshift, in [0, 1)
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return double(state >> 11) * 0x1p-53;
  };
  for (std::size_t c = 0; c < g.padded_size(); ++c) p.exact[c] = 100.0 * (rnd() - 0.5);
  for_interior(g, [&](std::size_t c) {
    const double solid = rnd() < 0.05;
    double a_p = 0.0;
    for (Field* a : {&s.a_e, &s.a_w, &s.a_n, &s.a_s, &s.a_t, &s.a_b}) {
      (*a)[c] = solid ? 0.0 : 0.5 + rnd();
      a_p += (*a)[c];
    }
    s.a_p[c] = solid ? 1.0 : a_p * (1.0 + 0.1 * rnd());
    s.b[c] = solid ? p.exact[c] : rnd() - 0.5;
  });
  // Zero the coefficients that point at ghosts (the assembler's contract).
  for_interior(g, [&](std::size_t c) {
    const int i = int(c % g.pitch_x()), j = int(c / g.pitch_x() % g.pitch_y()),
              k = int(c / (g.pitch_x() * g.pitch_y()));
    if (i == g.nx()) s.a_e[c] = 0.0;
    if (i == 1) s.a_w[c] = 0.0;
    if (j == g.ny()) s.a_n[c] = 0.0;
    if (j == 1) s.a_s[c] = 0.0;
    if (k == g.nz()) s.a_t[c] = 0.0;
    if (k == 1) s.a_b[c] = 0.0;
  });
  return p;
}

// Grids: odd nx (not a multiple of the SIMD width), 2-D (nz = 1), single rows and cells.
const std::vector<std::array<int, 3>> kShapes{{13, 6, 20}, {37, 50, 1}, {8, 8, 8},   {1, 1, 1},
                                              {5, 1, 1},   {1, 3, 1},   {2, 1, 2},   {7, 2, 3},
                                              {9, 4, 3},   {16, 3, 5},  {50, 20, 20}};

// Both kernels: colour-packed coefficients and the padded arrays directly.
TEST(RedBlackSor, MatchesTextbookOrderBitwise) {
  for (const auto& cells : kShapes) {
    Problem p = random_system(cells);
    Field ref = p.exact;  // random start, ghosts included
    for (int it = 0; it < 7; ++it) reference_iteration(p.grid, p.system, ref, 1.7);
    for (bool pack : {true, false}) {
      Field x = p.exact;
      RedBlackSor(p.grid, p.system, pack).iterate(x, 1.7, 7);
      EXPECT_EQ(0, std::memcmp(x.data(), ref.data(), x.size() * sizeof(double)))
          << cells[0] << "x" << cells[1] << "x" << cells[2] << (pack ? " packed" : " unpacked");
    }
    Field x = p.exact;
    sor_iterate(p.grid, p.system, x, 1.7, 7);
    EXPECT_EQ(0, std::memcmp(x.data(), ref.data(), x.size() * sizeof(double)));
  }
}

TEST(RedBlackSor, ResidualMatchesDirectSum) {
  for (const auto& cells : kShapes) {
    Problem p = random_system(cells);
    const Grid& g = p.grid;
    const auto& s = p.system;
    const Field& x = p.exact;
    double direct = 0.0;
    for_interior(g, [&](std::size_t c) {
      const std::size_t sy = g.stride(1), sz = g.stride(2);
      direct += std::fabs(s.b[c] + s.a_e[c] * x[c + 1] + s.a_w[c] * x[c - 1] +
                          s.a_n[c] * x[c + sy] + s.a_s[c] * x[c - sy] + s.a_t[c] * x[c + sz] +
                          s.a_b[c] * x[c - sz] - s.a_p[c] * x[c]);
    });
    // Only the summation order differs: a few ulp of the sum.
    EXPECT_NEAR(residual_l1(g, s, x), direct, 1e-12 * direct);
  }
}

TEST(RedBlackSor, BitwiseEqualFor1To3Threads) {
  for (const auto& cells : kShapes) {
    Problem p = random_system(cells);
    // The unpacked kernel across threads too (the solver itself packs).
    {
      std::vector<Field> xs;
      for (int threads : {1, 3}) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        tbb::task_arena arena(threads);
        Field x = p.exact;
        arena.execute([&] { RedBlackSor(p.grid, p.system, false).iterate(x, 1.6, 9); });
        xs.push_back(std::move(x));
      }
      EXPECT_EQ(0, std::memcmp(xs[0].data(), xs[1].data(), xs[0].size() * sizeof(double)));
    }
    std::vector<Field> results;
    std::vector<SorResult> stats;
    for (int threads : {1, 2, 3}) {
      // global_control caps the threads; the arena gives 3 slots even on a 2-core machine, so
      // the solver really splits into 3 blocks.
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      tbb::task_arena arena(threads);
      Field x = p.exact;
      SorSettings s;
      s.omega = 1.6;
      s.max_iterations = 40;
      s.relative_tolerance = 0.0;
      s.check_every = 7;
      arena.execute([&] { stats.push_back(solve_red_black_sor(p.grid, p.system, x, s)); });
      results.push_back(std::move(x));
    }
    for (std::size_t t = 1; t < results.size(); ++t) {
      EXPECT_EQ(
          0, std::memcmp(results[0].data(), results[t].data(), results[0].size() * sizeof(double)))
          << cells[0] << "x" << cells[1] << "x" << cells[2] << ", " << t + 1 << " threads";
      EXPECT_EQ(0, std::memcmp(&stats[0].residual, &stats[t].residual, sizeof(double)));
      EXPECT_EQ(stats[0].iterations, stats[t].iterations);
    }
  }
}

TEST(RedBlackSor, IterationsAgainstOmega) {
  const int n = 32;
  auto phi = [](double x, double y, double z) {
    return std::sin(pi * x) * std::sin(2 * pi * y) * std::sin(pi * z);
  };
  auto f = [&](double x, double y, double z) { return 6 * pi * pi * phi(x, y, z); };
  Problem p = assemble({n, n, n}, {1.0, 1.0, 1.0}, Boundary::kDirichlet, phi, f);
  const double omega_opt = 2.0 / (1.0 + std::sin(pi / n));  // Young, for the cube
  std::printf("Red-black SOR, %d^3 Dirichlet Poisson, residual reduced 1e-6 (L1):\n", n);
  std::printf("| omega | iterations |\n|---|---|\n");
  int at_one = 0, at_opt = 0;
  for (double omega : {1.0, 1.5, 1.8, omega_opt, 1.9, 1.95}) {
    Field x = make_field(p.grid);
    SorSettings s;
    s.omega = omega;
    s.relative_tolerance = 1e-6;
    s.check_every = 1;
    const SorResult r = solve_red_black_sor(p.grid, p.system, x, s);
    ASSERT_TRUE(r.converged) << omega;
    std::printf("| %.4f%s | %d |\n", omega, omega == omega_opt ? " (opt)" : "", r.iterations);
    if (omega == 1.0) at_one = r.iterations;
    if (omega == omega_opt) at_opt = r.iterations;
  }
  // Theory: Gauss-Seidel needs O(h^-2) iterations, optimal SOR O(h^-1) (Saad Sec. 4.2.5); at
  // n = 32 the ratio is about 20, so a factor of 5 is a safe floor.
  EXPECT_LE(5 * at_opt, at_one);
}

}  // namespace
}  // namespace pollen::gas
