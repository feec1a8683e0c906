// Near-wall coupling options (label coupling, docs/coupling.md "Near walls"):
// - coupling.gas_velocity = "wall_law": Spalding's profile against its closed form; the seen
//   velocity continuous at the first cell centre and scaled below it as the profile says; in a
//   k-epsilon channel at Re_tau about 550 the velocity seen below the first cell centre against
//   the channel DNS of Lee & Moser 2015;
// - coupling.void_fraction = "diffusion": a point source spreads as the Gaussian of variance
//   b^2 / 2 per axis and mirrors at a wall; the solid volume is conserved.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "kernels/coupling/drag.hpp"
#include "kernels/coupling/eddy_interaction.hpp"
#include "kernels/coupling/lift_and_spin.hpp"
#include "kernels/coupling/wall_drag.hpp"
#include "kernels/coupling/wall_law.hpp"
#include "src/coupling/coupled_system.hpp"
#include "src/coupling/diffusion_smoothing.hpp"
#include "src/coupling/gas_velocity_stencil.hpp"
#include "src/coupling/turbulent_dispersion.hpp"
#include "src/coupling/wall_law_factors.hpp"
#include "src/gas/graded_axis.hpp"
#include "src/io/coupled_case.hpp"
#include "src/util/random.hpp"
#include "tests/gas_support.hpp"

namespace pollen {
namespace {

constexpr double kKappa = 0.41, kE = 9.793;  // the wall functions' (kernels/gas/k_epsilon.hpp)

// Spalding 1961 (kernels/coupling/wall_law.hpp) is explicit in u+: y+(u+) in closed form. The
// inverse must return the u+ it came from: tolerance 1e-6 relative (the solver stops at
// 1e-14), from the sublayer (u+ = 0.01) through the buffer to the log layer (u+ = 30, y+ about
// 1e5). Its limits: u+ -> y+ at the wall (1e-6 at y+ = 1e-3), and the wall functions' log law
// far out (within 0.5 % at y+ = 1e4, where the polynomial terms still count).
TEST(WallLaw, SpaldingProfileInvertsItsClosedForm) {
  double worst = 0.0;
  for (double u_plus = 0.01; u_plus <= 30.0; u_plus *= 1.1) {
    const double y_plus = coupling::spalding_y_plus(u_plus, kKappa, kE);
    const double back = coupling::spalding_u_plus(y_plus, kKappa, kE);
    worst = std::max(worst, std::abs(back / u_plus - 1.0));
  }
  std::printf("Spalding inverse: largest relative error of u+ %.2e\n", worst);
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(coupling::spalding_u_plus(1e-3, kKappa, kE), 1e-3, 1e-9);
  const double log_law = std::log(kE * 1e4) / kKappa;
  EXPECT_NEAR(coupling::spalding_u_plus(1e4, kKappa, kE), log_law, 5e-3 * log_law);
  EXPECT_EQ(coupling::spalding_u_plus(0.0, kKappa, kE), 0.0);
}

// The table the per-particle factors read (kernels/coupling/wall_law.hpp, SpaldingProfile)
// against the closed form: u+ within 1e-6 relative from y+ = 1e-5 to 1e9 (inside the table,
// below it and above it), and its slope du+/dy+ against 1 / (dy+/du+) of the closed form.
TEST(WallLaw, TabulatedProfileFollowsTheClosedForm) {
  const coupling::SpaldingProfile table(kKappa, kE);
  double worst_u = 0.0, worst_slope = 0.0;
  for (double y_plus = 1e-5; y_plus <= 1e9; y_plus *= 1.037) {
    double slope = 0.0;
    const double u = table.u_plus(y_plus, slope);
    const double exact = coupling::spalding_u_plus(y_plus, kKappa, kE);
    const double ku = kKappa * exact;
    const double exact_slope =
        1.0 / (1.0 + kKappa * (std::exp(ku) - 1.0 - ku - 0.5 * ku * ku) / kE);
    worst_u = std::max(worst_u, std::abs(u / exact - 1.0));
    worst_slope = std::max(worst_slope, std::abs(slope / exact_slope - 1.0));
  }
  std::printf("Spalding table: largest relative error of u+ %.2e, of du+/dy+ %.2e\n", worst_u,
              worst_slope);
  EXPECT_LT(worst_u, 1e-6);
  EXPECT_LT(worst_slope, 1e-6);
}

// The wall-law stencil on a 4 x 4 x 4 box of no-slip walls, 1 cm cells, a random velocity
// field and k = 0.02 m^2/s^2 (y*_P = 58 at nu = 1.5e-5): at the first cell centre's height
// and above it the seen velocity is the trilinear one to round-off (1e-15 of the magnitude);
// below, the trilinear value on the centre's plane times f(y*) / f(y*_P), with f taken here
// from the closed form by bisection (so the solver's Newton steps are checked too): 1e-6.
// A particle in a corner (below the centre along two walls) gets both walls' factors; the
// component normal to the floor keeps its interpolation to zero.
TEST(WallLaw, StencilIsContinuousAtTheCellCentreAndScaledBelow) {
  test::GasBox box = test::still_air_box();
  box.size = {0.04, 0.04, 0.04};
  box.cells = {4, 4, 4};
  auto solver = box.solver("wall_law_stencil");
  const gas::Grid& g = solver->grid();
  gas::GasFields& f = solver->fields();
  for (int a = 0; a < 3; ++a)
    for (std::size_t i = 0; i < f.velocity(a).size(); ++i)
      f.velocity(a)[i] = 2.0 * uniform01(3, 3 * i + a) - 1.0;
  std::fill(f.k.begin(), f.k.end(), 0.02);
  const double nu = 1.5e-5, h = 0.01, u_star = std::pow(0.09, 0.25) * std::sqrt(0.02);
  auto closed_form_u_plus = [](double y_plus) {  // bisection on the explicit y+(u+)
    double lo = 0.0, hi = y_plus;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (coupling::spalding_y_plus(mid, kKappa, kE) < y_plus ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  auto f_ratio = [&](double y) {
    return closed_form_u_plus(u_star * y / nu) / closed_form_u_plus(u_star * 0.5 * h / nu);
  };
  // x, y mid-box; heights: centre plane, above it, below it; then a corner point.
  const std::array<std::array<double, 3>, 5> points{{{0.017, 0.023, 0.005},
                                                     {0.017, 0.023, 0.0071},
                                                     {0.017, 0.023, 0.0013},
                                                     {0.017, 0.023, 0.00004},
                                                     {0.017, 0.0021, 0.0009}}};
  ParticleStore p;
  for (std::uint32_t n = 0; n < points.size(); ++n)
    p.add(points[n][0], points[n][1], points[n][2], 35e-6, 1e-10, n);
  coupling::WallLawFactors wall;
  coupling::compute_wall_law_factors(g, solver->boundaries(), f.k, nu, gas::KEpsilonConstants{}, p,
                                     wall);
  const gas::Field eps = gas::make_field(g, 1.0);
  const coupling::ParticleVelocityStencil seen{p, g, eps, coupling::GasVelocityAtParticle::wall_law,
                                               &wall};
  auto seen_u = [&](std::size_t n, int a) {
    return coupling::gas_velocity(seen(n, a), f.velocity(a));
  };
  auto trilinear = [&](std::array<double, 3> x, int a) {
    return gas::sample(g, f.velocity(a), a, x);
  };
  for (std::size_t n = 0; n < 2; ++n)
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(seen_u(n, a), trilinear(points[n], a), 1e-15) << "point " << n << " axis " << a;
  for (std::size_t n = 2; n < 4; ++n) {
    auto plane = points[n];
    plane[2] = 0.5 * h;
    for (int a = 0; a < 2; ++a) {
      const double expected = trilinear(plane, a) * f_ratio(points[n][2]);
      std::printf("z = %.5f m, axis %d: seen %.9f, profile %.9f (linear %.9f)\n", points[n][2], a,
                  seen_u(n, a), expected, trilinear(points[n], a));
      EXPECT_NEAR(seen_u(n, a), expected, 1e-6 * std::abs(expected)) << "point " << n;
    }
    EXPECT_EQ(seen_u(n, 2), trilinear(points[n], 2));  // normal to the floor: interpolated
  }
  auto corner = points[4];
  corner[1] = corner[2] = 0.5 * h;
  const double expected = trilinear(corner, 0) * f_ratio(points[4][1]) * f_ratio(points[4][2]);
  EXPECT_NEAR(seen_u(4, 0), expected, 1e-6 * std::abs(expected));
}

// Lee & Moser 2015 (J. Fluid Mech. 774, 395-415), channel DNS at Re_tau = 543.496: the mean
// velocity U+ at y / delta, from their published profile LM_Channel_0550_mean_prof.dat
// (turbulence.oden.utexas.edu), the rows this test compares with (y+ 5.4 to 54).
struct DnsPoint {
  double y_over_delta, u_plus;
};
constexpr double kDnsReTau = 543.496;
constexpr DnsPoint kLeeMoser550[] = {{0.01, 5.203},  {0.02, 8.917},  {0.03, 11.062},
                                     {0.05, 13.163}, {0.07, 14.178}, {0.1, 15.068}};

// The k-epsilon channel of cases/verification/channel_log_law.toml (2h = 20 mm, 10 cells
// across: the first centre 1 mm from the wall) at a bulk speed of 16 m/s: Re_tau about 550,
// y_P+ about 55, in the log layer as the wall functions assume. With u_tau from the force
// balance of the developed channel, tau_w = -(dp/dx) h, tracers at the y+ of the DNS rows
// below the first centre see u = U_P f(y*) / f(y*_P); their u / u_tau against the DNS U+:
// within 5 %. The error is the sum of the wall function's U_P (the log law
// through k in local equilibrium: GasKEpsilon.ChannelWallCellFollowsLogLaw, 3 %) and of
// Spalding's profile against the DNS (within 3.3 % from y+ 5 to 55 with these constants).
TEST(WallLaw, ChannelVelocityBelowTheFirstCentreFollowsTheDns) {
  test::GasRun run = test::run_steady(test::shipped_case("cases/verification/channel_log_law.toml"),
                                      {"patches.inlet.speed=16.0"});
  ASSERT_TRUE(run.converged);
  const gas::Grid& g = run.config.grid;
  const gas::GasFields& f = run.solver->fields();
  const double rho = 1.2, nu = 1.8e-5 / 1.2, h = 0.01, y_p = 0.5 * g.dy();
  int column = 0;
  const double u_tau = test::channel_friction_velocity(run, h, rho, column);
  const double re_tau = u_tau * h / nu, y_p_plus = u_tau * y_p / nu;
  std::printf("channel: u_tau %.4f m/s, Re_tau %.0f, y_P+ %.1f\n", u_tau, re_tau, y_p_plus);
  ASSERT_GE(y_p_plus, 30.0);
  ASSERT_NEAR(re_tau, 550.0, 0.1 * 550.0);
  const double x = 0.5, z = 0.002;
  ParticleStore p;
  std::vector<double> dns;
  for (const DnsPoint& row : kLeeMoser550) {
    const double y = row.y_over_delta * kDnsReTau * nu / u_tau;
    if (y > y_p) continue;  // above the first centre: no longer the wall law's part
    p.add(x, y, z, 1e-6, 1e-15, static_cast<std::uint32_t>(p.size()));
    dns.push_back(row.u_plus);
  }
  ASSERT_GE(p.size(), 5u);
  coupling::WallLawFactors wall;
  coupling::compute_wall_law_factors(g, run.solver->boundaries(), f.k, nu,
                                     run.solver->settings().k_eps, p, wall);
  const gas::Field eps = gas::make_field(g, 1.0);
  const coupling::ParticleVelocityStencil seen{p, g, eps, coupling::GasVelocityAtParticle::wall_law,
                                               &wall};
  for (std::size_t n = 0; n < p.size(); ++n) {
    const double y = p.y[n], y_plus = u_tau * y / nu;
    const double u_plus = coupling::gas_velocity(seen(n, 0), f.u) / u_tau;
    const double linear = gas::sample(g, f.u, 0, {x, y, z}) / u_tau;
    std::printf("y+ %5.1f: wall law u+ %6.3f, DNS %6.3f (%+.1f %%); linear interpolation %6.3f\n",
                y_plus, u_plus, dns[n], 100.0 * (u_plus / dns[n] - 1.0), linear);
    EXPECT_NEAR(u_plus, dns[n], 0.05 * dns[n]) << "y+ " << y_plus;
  }
}

// --- coupling.void_fraction = "diffusion" (Sun & Xiao 2015; src/coupling/diffusion_smoothing.hpp)

gas::Grid cube_grid(int n, double h) {
  gas::Grid g;
  g.cells = {n, n, n};
  g.size = {n * h, n * h, n * h};
  return g;
}

// A unit point source in the middle cell of a 49^3 grid of 1 mm cells, b = 8 mm (the kernel's
// sigma 5.7 cells; the walls 24 cells = 4.2 sigma away, whose mirrored tail changes the moments
// by under 1e-3), 32 pseudo-time steps. References: the Gaussian of variance b^2 / 2 per axis
// (Sun & Xiao 2015, their Eq. 9). The second moment per axis within 1 %: every implicit step
// adds exactly 2 dtau to the discrete variance, so only the walls' mirror differs. The profile
// along each axis (the marginal: the smoothing is a product of one kernel per axis) within 2 %
// of the Gaussian's peak: measured 1.6 % at b / h = 8 and N = 32 (the error falls as 1/N and
// (h / b)^2; docs/near_wall.md). The total within 1e-13 (round-off over 1e5 cells).
TEST(DiffusionSmoothing, PointSourceSpreadsAsTheGaussian) {
  const int n = 49, mid = 25;
  const double h = 1e-3, b = 8e-3;
  const gas::Grid g = cube_grid(n, h);
  gas::Field phi = gas::make_field(g);
  phi[g.index(mid, mid, mid)] = 1.0;
  coupling::DiffusionSmoothing(g, {.bandwidth = b, .steps = 32})
      .apply(coupling::DiffusionSmoothing::Content::amounts, {&phi});
  const double variance = 0.5 * b * b;
  std::array<std::vector<double>, 3> marginal;
  for (auto& m : marginal) m.assign(n + 1, 0.0);
  double total = 0.0;
  for (int k = 1; k <= n; ++k)
    for (int j = 1; j <= n; ++j)
      for (int i = 1; i <= n; ++i) {
        const double v = phi[g.index(i, j, k)];
        total += v;
        marginal[0][i] += v;
        marginal[1][j] += v;
        marginal[2][k] += v;
      }
  EXPECT_NEAR(total, 1.0, 1e-13);
  const double peak = h / std::sqrt(2.0 * M_PI * variance);
  for (int a = 0; a < 3; ++a) {
    double second = 0.0, worst = 0.0;
    for (int c = 1; c <= n; ++c) {
      const double x = (c - mid) * h;
      second += marginal[a][c] * x * x;
      const double gauss = peak * std::exp(-x * x / (2.0 * variance));
      worst = std::max(worst, std::abs(marginal[a][c] - gauss));
    }
    std::printf(
        "axis %d: second moment %.6g m^2 (b^2/2 = %.6g), largest profile deviation %.2f %% "
        "of the peak\n",
        a, second, variance, 100.0 * worst / peak);
    EXPECT_NEAR(second / variance, 1.0, 0.01) << "axis " << a;
    EXPECT_LT(worst / peak, 0.02) << "axis " << a;
  }
}

// No flux through a wall: a source in the cell next to the wall x = 0 spreads as the free
// kernel plus its mirror image about the wall (the image source in the ghost cell), the
// discrete Neumann rows being the mirror-symmetric full-line rows. Free kernel from the same
// source 40 cells from any wall of a long grid; tolerance 1e-12 of the peak (the far wall of
// the free grid, 40 cells = 11 sigma away, adds less).
TEST(DiffusionSmoothing, SourceNextToAWallMirrors) {
  const double h = 1e-3, b = 4e-3;
  auto line_grid = [&](int nx) {
    gas::Grid g;
    g.cells = {nx, 1, 1};
    g.size = {nx * h, h, h};
    return g;
  };
  const gas::Grid wall = line_grid(40), free = line_grid(81);
  gas::Field near = gas::make_field(wall), far = gas::make_field(free);
  near[wall.index(1, 1, 1)] = 1.0;
  far[free.index(41, 1, 1)] = 1.0;
  coupling::DiffusionSmoothing(wall, {.bandwidth = b, .steps = 16})
      .apply(coupling::DiffusionSmoothing::Content::amounts, {&near});
  coupling::DiffusionSmoothing(free, {.bandwidth = b, .steps = 16})
      .apply(coupling::DiffusionSmoothing::Content::amounts, {&far});
  // Cell i of the wall grid is i - 1 cells from the source and i cells from its image.
  for (int i = 1; i <= 20; ++i) {
    const double mirrored = far[free.index(41 + i - 1, 1, 1)] + far[free.index(41 + i, 1, 1)];
    EXPECT_NEAR(near[wall.index(i, 1, 1)], mirrored, 1e-12) << "cell " << i;
  }
}

// The solid volume of 3,000 particles in the demo's 4 mm cells, cell counting then the
// diffusion with b = 4 mm (particles within a bandwidth of every wall, so the no-flux rows are
// exercised): the total solid volume sum (1 - eps) V equals the particles' to round-off
// (1e-12 relative).
TEST(DiffusionSmoothing, SolidVolumeIsConserved) {
  gas::Grid g;
  g.cells = {50, 20, 20};
  g.size = {0.2, 0.08, 0.08};
  ParticleStore p;
  double volume = 0.0;
  for (std::uint32_t i = 0; i < 3000; ++i) {
    const double r = 280e-6;
    p.add(r + (0.2 - 2 * r) * uniform01(11, 3 * i), r + (0.08 - 2 * r) * uniform01(11, 3 * i + 1),
          r + 0.01 * uniform01(11, 3 * i + 2), r, 1e-9, i);
    volume += 4.0 / 3.0 * M_PI * std::pow(static_cast<double>(p.radius[i]), 3);
  }
  const coupling::DiffusionSmoothing smoothing(g, {.bandwidth = 4e-3, .steps = 32});
  coupling::ParticleDeposit deposit;
  gas::Field eps = gas::make_field(g);
  deposit.void_fraction(g, p, coupling::VoidFractionMethod::diffusion, eps, &smoothing);
  double solid = 0.0;
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i)
        solid += (1.0 - eps[g.index(i, j, k)]) * g.uniform_cell_volume();
  std::printf("solid volume: smoothed %.17g m^3, particles %.17g m^3\n", solid, volume);
  EXPECT_NEAR(solid, volume, 1e-12 * volume);
}

// Graded cells (kernels/coupling/diffusion_smoothing.hpp, "Graded cells"): a line of cells
// graded from 0.25 mm at its walls (growth 1.1) to 2 mm, 80 mm long. Amounts keep their total
// and values a constant to round-off (1e-13: the columns and rows of the finite-volume matrix);
// a unit amount put in the cell 8 mm from a wall, where the widths change by 10 % per cell,
// spreads with the second moment b^2 / 2 of the Gaussian, b = 2 mm (the wall 5.7 sigma away):
// the finite-volume diffusion adds 2 dtau per step where widths are even and departs by the
// widths' curvature, (w_{j-1} + w_{j+1}) / (2 w_j) - 1 = 0.5 % here; tolerance 2 %.
TEST(DiffusionSmoothing, GradedCellsKeepTotalsConstantsAndTheSpread) {
  gas::Grid g;
  g.cells = {40, 1, 1};
  g.size = {0.08, 1e-3, 1e-3};
  g.set_faces(0, gas::graded_faces(0.08, 40, {.first_cell = 2.5e-4, .growth = 1.1}));
  const int n = g.nx();
  const double b = 2e-3;
  const coupling::DiffusionSmoothing smoothing(g, {.bandwidth = b, .steps = 32});
  int source = 1;
  while (g.face(0, source) <= 8e-3) ++source;
  gas::Field amount = gas::make_field(g), value = gas::make_field(g);
  amount[g.index(source, 1, 1)] = 1.0;
  for (int i = 1; i <= n; ++i) value[g.index(i, 1, 1)] = 0.37;
  smoothing.apply(coupling::DiffusionSmoothing::Content::amounts, {&amount});
  smoothing.apply(coupling::DiffusionSmoothing::Content::values, {&value});
  double total = 0.0, second = 0.0, worst = 0.0;
  const double x0 = g.centre(0, source);
  for (int i = 1; i <= n; ++i) {
    const double a = amount[g.index(i, 1, 1)], x = g.centre(0, i) - x0;
    total += a;
    second += a * x * x;
    worst = std::max(worst, std::abs(value[g.index(i, 1, 1)] - 0.37));
  }
  std::printf(
      "graded: %d cells, source at %.4g mm (width %.4g mm); total %.17g, second moment "
      "%.6g m^2 (b^2/2 = %.6g), constant kept to %.3g\n",
      n, 1e3 * x0, 1e3 * g.width(0, source), total, second, 0.5 * b * b, worst);
  EXPECT_NEAR(total, 1.0, 1e-13);
  EXPECT_LT(worst, 1e-13);
  EXPECT_NEAR(second / (0.5 * b * b), 1.0, 0.02);
}

// --- coupling.dispersion = "eddy_interaction" (Gosman & Ioannides 1983;
// kernels/coupling/eddy_interaction.hpp)

// Tracers (response time 0: they move with u + u') walked by the model itself: each step
// TurbulentDispersion::update ages the eddies by dt and gives the offsets, the tracer moves
// by offset dt (the coupled solver's drag does the same for a particle of finite response).
void walk(const coupling::TurbulentDispersion& model, ParticleStore& p, double dt, int steps,
          const std::function<void(ParticleStore&)>& boundary) {
  std::array<Column<float>, 3> offset;
  auto no_slip = [](std::size_t) { return 0.0; };
  auto tracer = [](std::size_t) { return 0.0; };
  for (int n = 0; n < steps; ++n) {
    model.update(p, dt, no_slip, tracer, offset);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += dt * double(offset[0][i]);
      p.y[i] += dt * double(offset[1][i]);
      p.z[i] += dt * double(offset[2][i]);
    }
    boundary(p);
  }
}

// Frozen uniform turbulence, k = 0.01 m^2/s^2, epsilon = 0.01 m^2/s^3, no mean flow: 10,000
// tracers from one point spread with Taylor's (1921) diffusivity of the model's velocity
// autocorrelation, D = sigma^2 tau_e / 2 (kernels/coupling/eddy_interaction.hpp; tau_e = 0.201
// s, sigma^2 = 2k/3), measured as <x^2> / (2 t) after 20 eddy lifetimes, per axis: within
// 10 % (the sampling error of 30,000 squared displacements is 0.8 %; the lifetimes rounded to
// whole steps of tau_e / 50 add at most 2 %). Reported against the gas's nu_t / sigma_k too.
TEST(TurbulentDispersion, TracersSpreadWithTheTaylorDiffusivity) {
  gas::Grid g;
  g.cells = {10, 10, 10};
  g.size = {1.0, 1.0, 1.0};
  const gas::KEpsilonConstants c;
  const double k = 0.01, e = 0.01;
  coupling::TurbulentDispersion model({.model = coupling::DispersionModel::eddy_interaction});
  model.prepare(g, gas::Boundaries{}, gas::make_field(g, k), gas::make_field(g, e), 1.5e-5, c);
  const coupling::EddyScales s = coupling::eddy_scales(k, e, c.c_mu);
  const double d_taylor = coupling::eddy_diffusivity(s, 1.0);
  ParticleStore p;
  for (std::uint32_t i = 0; i < 10000; ++i) p.add(0.5, 0.5, 0.5, 1e-6, 1e-15, i);
  p.enable_eddies();
  const double dt = s.lifetime / 50.0;
  const int steps = 1000;
  walk(model, p, dt, steps, [](ParticleStore&) {});
  const double t = dt * steps;
  const double nu_t = c.c_mu * k * k / e;
  for (int a = 0; a < 3; ++a) {
    const Column<double>& x = a == 0 ? p.x : a == 1 ? p.y : p.z;
    double sum = 0.0;
    for (double xi : x) sum += (xi - 0.5) * (xi - 0.5);
    const double d = sum / double(x.size()) / (2.0 * t);
    std::printf(
        "axis %d: D = %.4e m^2/s, Taylor sigma^2 tau_e / 2 = %.4e (%+.1f %%), nu_t / "
        "sigma_k = %.4e (D / nu_t = %.3f)\n",
        a, d, d_taylor, 100.0 * (d / d_taylor - 1.0), nu_t / c.sigma_k, d / nu_t);
    EXPECT_NEAR(d, d_taylor, 0.1 * d_taylor) << "axis " << a;
  }
}

// The k-epsilon channel of WallLaw.ChannelVelocityBelowTheFirstCentreFollowsTheDns (k and
// epsilon vary across it, tenfold in the eddy lifetime): 50,000 tracers spread uniformly over
// the height at x = 0.5 m walk across it (wall-normal motion only, reflected at the walls) for
// 10 Lagrangian time scales of the channel centre (tau_e / 2 there). Well-mixed tracers must
// stay well mixed (MacInnes & Bracco 1992): with the drift correction every one of the 10
// wall-normal bins (the gas cells) holds its share within 5 % (the sampling error of 5,000 per
// bin is 1.4 %); without it the tracers gather where the diffusivity is low (reported). The
// same with the wall damping and the drift correction.
TEST(TurbulentDispersion, ChannelTracersStayUniformWithTheDriftCorrection) {
  test::GasRun run = test::run_steady(test::shipped_case("cases/verification/channel_log_law.toml"),
                                      {"patches.inlet.speed=16.0"});
  ASSERT_TRUE(run.converged);
  const gas::Grid& g = run.config.grid;
  const gas::GasFields& f = run.solver->fields();
  const gas::KEpsilonConstants& c = run.solver->settings().k_eps;
  const double nu = 1.8e-5 / 1.2, height = g.size[1], x = 0.5, z = 0.002;
  // The centre's eddy lifetime sets the duration; the wall cell's the time step.
  const int i = static_cast<int>(x / g.dx()) + 1;
  auto lifetime = [&](int j) {
    const std::size_t at = g.index(i, j, 1);
    return coupling::eddy_scales(f.k[at], f.epsilon[at], c.c_mu).lifetime;
  };
  const double t_lagrangian = 0.5 * lifetime(g.ny() / 2), dt = lifetime(1) / 20.0;
  const int steps = static_cast<int>(10.0 * t_lagrangian / dt) + 1;
  std::printf("channel: tau_e %.3g s at the wall cell, %.3g s at the centre; %d steps of %.3g s\n",
              lifetime(1), lifetime(g.ny() / 2), steps, dt);
  auto reflect = [&](ParticleStore& p) {
    for (std::size_t n = 0; n < p.size(); ++n) {
      p.x[n] = x;
      p.z[n] = z;
      if (p.y[n] < 0.0) p.y[n] = -p.y[n];
      if (p.y[n] > height) p.y[n] = 2.0 * height - p.y[n];
    }
  };
  auto worst_bin = [&](bool drift, bool damping) {
    coupling::TurbulentDispersion model({.model = coupling::DispersionModel::eddy_interaction,
                                         .drift_correction = drift,
                                         .wall_damping = damping});
    model.prepare(g, run.solver->boundaries(), f.k, f.epsilon, nu, c);
    ParticleStore p;
    const std::uint32_t n = 50000;
    for (std::uint32_t m = 0; m < n; ++m) p.add(x, height * (m + 0.5) / n, z, 1e-6, 1e-15, m);
    p.enable_eddies();
    walk(model, p, dt, steps, reflect);
    std::vector<int> bins(std::size_t(g.ny()), 0);
    for (double y : p.y) ++bins[std::min<std::size_t>(std::size_t(y / g.dy()), bins.size() - 1)];
    double worst = 0.0;
    std::string shares;
    for (int b : bins) {
      const double share = double(b) * g.ny() / n;
      worst = std::max(worst, std::abs(share - 1.0));
      shares += fmt::format(" {:.3f}", share);
    }
    std::printf("drift correction %s, wall damping %s: bin shares%s (worst %.1f %%)\n",
                drift ? "on" : "off", damping ? "on" : "off", shares.c_str(), 100.0 * worst);
    return worst;
  };
  const double without = worst_bin(false, false);
  EXPECT_LT(worst_bin(true, false), 0.05);
  EXPECT_LT(worst_bin(true, true), 0.05);
  EXPECT_GT(without, 0.05);  // the defect the correction removes is there to remove
}

// --- Lift and spin (kernels/coupling/lift_and_spin.hpp)

constexpr double kRho = 1.205, kMu = 2.0e-5, kRhoP = 1000.0, kD = 70e-6;

DemConfig free_particle_config(double dt, double gz, const std::array<double, 3>& size) {
  DemConfig c;
  c.contact.k_n = 4.0;
  c.contact.k_t = 4.0;
  c.contact.restitution = 0.9;
  c.contact.friction = 0.3;
  c.dt = dt;
  c.gravity = {0.0, 0.0, gz};
  c.box.hi = size;
  c.skin = 0.25 * kD;
  return c;
}

// A gas held as set (coupling.mode = "frozen"): the box of still air, its fields then written.
std::unique_ptr<gas::GasSolver> frozen_box(const std::array<int, 3>& cells,
                                           const std::array<double, 3>& size) {
  test::GasBox box = test::still_air_box();
  box.cells = cells;
  box.size = size;
  box.gravity_z = 0.0;
  return box.solver("frozen");
}

// Dennis et al. 1980 at Re_R -> 0 is Stokes's T = pi mu d^3 W; Saffman's lift at Re_p, Re_G
// -> 0 with Mei's factor -> 1 is 1.615 d^2 (rho mu)^(1/2) |w|^(-1/2) (s x w), towards the
// faster gas for a lagging particle; Rubinow & Keller's (pi/8) rho d^3 W x s at low Re.
// Closed forms evaluated here; tolerance 1e-12 relative (the kernels' own arithmetic), and 2 %
// for the finite-Re corrections at Re 1e-4 (Mei: 1 - 0.3314 b^(1/2) (1 - e^(-Re_p/10)); C_LR).
TEST(LiftAndSpin, KernelsTendToTheirLowReynoldsLimits) {
  EXPECT_NEAR(coupling::fluid_torque_coefficient(kD, kRho, kMu, 10.0), M_PI * kMu * kD * kD * kD,
              1e-12 * M_PI * kMu * kD * kD * kD);
  // Shear u_x = G y: vorticity (0, 0, -G); a particle lagging (slip +x) lifts towards +y.
  const double g = 1e-3, slip = 1e-5;
  const coupling::Vec lift =
      coupling::saffman_mei_lift(kD, kRho, kMu, {slip, 0.0, 0.0}, {0, 0, -g});
  const double saffman = 1.615 * kD * kD * std::sqrt(kRho * kMu / g) * slip * g;
  EXPECT_GT(lift[1], 0.0);
  EXPECT_NEAR(lift[1], saffman, 0.02 * saffman);
  EXPECT_EQ(lift[0], 0.0);
  // Spin about +z in a stream along +x relative to the particle (s = +x): W x s along +y.
  const coupling::Vec magnus = coupling::magnus_lift(kD, kRho, kMu, {slip, 0, 0}, {0, 0, 1.0});
  const double rubinow_keller = M_PI / 8.0 * kRho * kD * kD * kD * 1.0 * slip;
  EXPECT_NEAR(magnus[1], rubinow_keller, 0.02 * rubinow_keller);
}

// A spinning particle in still air (no gravity, the frozen gas) spins down as
// w0 exp(-t / tau_w), tau_w = I / (pi mu d^3) = rho_p d^2 / (60 mu) = 4.08 ms for the real
// 70 um grain (Re_R = 0.09: Stokes), through the coupled scheme: the torque coefficient held
// over each 1 ms interval, the particle's own spin at every DEM step. Parcels of alpha = 2 and
// 4 start at the real spin over alpha and decay as the real particle (their torque alpha^4 the
// real one at the real spin: coupled_system.cpp). Tolerance 1 % at t = tau_w and 2 tau_w (the
// explicit kick's error is dt / (2 tau_w) per unit of t / tau_w: 1e-3).
TEST(LiftAndSpin, SpinningParticleSpinsDownAtAnyCoarseGraining) {
  const double tau_w = kRhoP * kD * kD / (60.0 * kMu), w0 = 300.0;
  for (double alpha : {1.0, 2.0, 4.0}) {
    const double d = alpha * kD;
    ParticleStore p;
    p.add(0.03, 0.03, 0.03, 0.5 * d, kRhoP * M_PI / 6.0 * d * d * d, 0);
    p.wz[0] = w0 / alpha;
    coupling::CouplingSettings s;
    s.mode = coupling::CouplingMode::frozen;
    s.dem_steps_per_gas_step = 100;
    s.coarse_grain.alpha = alpha;
    s.lift.torque = true;
    coupling::CoupledSystem sys(
        std::make_unique<DemSystem>(free_particle_config(1e-5, 0.0, {0.06, 0.06, 0.06}),
                                    std::move(p)),
        frozen_box({3, 3, 3}, {0.06, 0.06, 0.06}), s);
    for (int check = 1; check <= 2; ++check) {
      const int steps = static_cast<int>(std::lround(check * tau_w / 1e-5));
      while (sys.dem().steps() < std::uint64_t(steps)) sys.step();
      const double t = sys.time();
      const double real_spin = alpha * sys.dem().particles().wz[0];
      const double expected = w0 * std::exp(-t / tau_w);
      std::printf(
          "alpha %.0f, t = %.5f s: real spin %.4f rad/s, w0 exp(-t / tau_w) %.4f (%+.3f %%)\n",
          alpha, t, real_spin, expected, 100.0 * (real_spin / expected - 1.0));
      EXPECT_NEAR(real_spin, expected, 0.01 * expected) << "alpha " << alpha;
    }
  }
}

// Both lift tests compare the coupled scheme (forces held over the coupling interval, the
// DEM's leapfrog) with the same forces integrated here by RK4 at 1 us: m dv/dt = c(|s|) s +
// F(s) + m g, s = u(x) - v, c from drag.hpp.
using Force = std::function<coupling::Vec(const coupling::Vec& x, const coupling::Vec& v)>;
std::pair<coupling::Vec, coupling::Vec> integrate_rk4(coupling::Vec x, coupling::Vec v, double mass,
                                                      double t_end, const Force& force) {
  const double h = 1e-6;
  auto add = [](const coupling::Vec& a, const coupling::Vec& b, double f) {
    return coupling::Vec{a[0] + f * b[0], a[1] + f * b[1], a[2] + f * b[2]};
  };
  auto accel = [&](const coupling::Vec& xx, const coupling::Vec& vv) {
    const coupling::Vec f = force(xx, vv);
    return coupling::Vec{f[0] / mass, f[1] / mass, f[2] / mass};
  };
  for (int n = 0; n < static_cast<int>(std::lround(t_end / h)); ++n) {
    const coupling::Vec a1 = accel(x, v);
    const coupling::Vec x2 = add(x, v, 0.5 * h), v2 = add(v, a1, 0.5 * h);
    const coupling::Vec a2 = accel(x2, v2);
    const coupling::Vec x3 = add(x, v2, 0.5 * h), v3 = add(v, a2, 0.5 * h);
    const coupling::Vec a3 = accel(x3, v3);
    const coupling::Vec x4 = add(x, v3, h), v4 = add(v, a3, h);
    const coupling::Vec a4 = accel(x4, v4);
    for (int a = 0; a < 3; ++a) {
      x[a] += h / 6.0 * (v[a] + 2.0 * v2[a] + 2.0 * v3[a] + v4[a]);
      v[a] += h / 6.0 * (a1[a] + 2.0 * a2[a] + 2.0 * a3[a] + a4[a]);
    }
  }
  return {x, v};
}

// The 70 um grain released at rest in the frozen vertical shear u_z = G (x - x0), G = 508 1/s
// (Re_G = rho d^2 G / mu = 0.15), gravity -z, interpolated gas velocity (exact for a linear
// field), Saffman-Mei lift on. It falls relative to the gas (Re_p about 0.5) and the lift
// drives it towards +x, the faster upward gas, which in turn carries it up: no steady state,
// so the check is the path. After 0.05 s (3.7 response times) the lateral velocity and drift
// against the RK4 integration of the formula's forces: within 2 % (the held forces over 0.1 ms
// intervals: 0.4 %), with the sign; v_x / slip_z against the quasi-steady F_L / (c slip_z)
// reported (the lateral velocity lags the growing lift by about a response time).
TEST(LiftAndSpin, ParticleInVerticalShearDriftsAsSaffmanMeiSays) {
  const double g_shear = 508.0, x0 = 0.005, t_end = 0.05;
  const std::array<double, 3> size{0.01, 0.01, 0.06};
  auto gas = frozen_box({20, 4, 60}, size);
  const gas::Grid& grid = gas->grid();
  gas::Field& w = gas->fields().w;
  for (int k = 0; k <= grid.nz() + 1; ++k)
    for (int j = 0; j <= grid.ny() + 1; ++j)
      for (int i = 0; i <= grid.nx() + 1; ++i)
        w[grid.index(i, j, k)] = g_shear * ((i - 0.5) * grid.dx() - x0);
  ParticleStore p;
  const double mass = kRhoP * M_PI / 6.0 * kD * kD * kD;
  p.add(x0, 0.005, 0.05, 0.5 * kD, mass, 0);
  coupling::CouplingSettings s;
  s.mode = coupling::CouplingMode::frozen;
  s.gas_velocity = coupling::GasVelocityAtParticle::interpolated;
  s.dem_steps_per_gas_step = 10;
  s.lift.saffman = true;
  coupling::CoupledSystem sys(
      std::make_unique<DemSystem>(free_particle_config(1e-5, -9.81, size), std::move(p)),
      std::move(gas), s);
  while (sys.time() < t_end - 1e-9) sys.step();
  const ParticleStore& q = sys.dem().particles();
  const auto [x_ref, v_ref] = integrate_rk4(
      {x0, 0.005, 0.05}, {0, 0, 0}, mass, t_end,
      [&](const coupling::Vec& x, const coupling::Vec& v) {
        const coupling::Vec sl{-v[0], -v[1], g_shear * (x[0] - x0) - v[2]};
        const double c =
            coupling::drag_coefficient_per_particle<double>(1.0, coupling::norm(sl), kD, kRho, kMu);
        const coupling::Vec l = coupling::saffman_mei_lift(kD, kRho, kMu, sl, {0.0, -g_shear, 0.0});
        return coupling::Vec{c * sl[0] + l[0], c * sl[1] + l[1], c * sl[2] + l[2] - 9.81 * mass};
      });
  const double slip_z = g_shear * (q.x[0] - x0) - q.vz[0];
  const double c =
      coupling::drag_coefficient_per_particle<double>(1.0, std::abs(slip_z), kD, kRho, kMu);
  const coupling::Vec lift =
      coupling::saffman_mei_lift(kD, kRho, kMu, {0.0, 0.0, slip_z}, {0.0, -g_shear, 0.0});
  std::printf(
      "shear lift at %.2f s: slip %.5f m/s (Re_p %.3f); v_x %.6f m/s (RK4 %.6f, %+.2f %%), "
      "drift %.4e m (RK4 %.4e, %+.2f %%); v_x / slip %.5f, quasi-steady F_L / (c slip) %.5f\n",
      t_end, slip_z, kRho * kD * slip_z / kMu, q.vx[0], v_ref[0],
      100.0 * (q.vx[0] / v_ref[0] - 1.0), q.x[0] - x0, x_ref[0] - x0,
      100.0 * ((q.x[0] - x0) / (x_ref[0] - x0) - 1.0), q.vx[0] / slip_z, lift[0] / (c * slip_z));
  EXPECT_GT(q.vx[0], 0.0);
  EXPECT_NEAR(q.vx[0], v_ref[0], 0.02 * v_ref[0]);
  EXPECT_NEAR(q.x[0] - x0, x_ref[0] - x0, 0.02 * (x_ref[0] - x0));
}

// A particle released at rest, spinning about +z at 2000 rad/s (held: no fluid torque), in a
// frozen uniform stream of 0.5 m/s along +x, no gravity: relative to the gas it moves along -x
// while spinning about +z, so the Magnus force of Oesterle & Bui Dinh, along W x s, pushes it
// towards -y (W = -w_p, s = +x). The lateral displacement after 50 ms against RK4 of the same
// forces: within 2 %, with the sign.
TEST(LiftAndSpin, SpinningParticleInAStreamIsDeflectedAsTheMagnusForceSays) {
  const double u = 0.5, spin = 2000.0, t_end = 0.05;
  const std::array<double, 3> size{0.06, 0.02, 0.02};
  auto gas = frozen_box({6, 2, 2}, size);
  std::fill(gas->fields().u.begin(), gas->fields().u.end(), u);
  ParticleStore p;
  const double mass = kRhoP * M_PI / 6.0 * kD * kD * kD;
  p.add(0.005, 0.01, 0.01, 0.5 * kD, mass, 0);
  p.wz[0] = spin;
  coupling::CouplingSettings s;
  s.mode = coupling::CouplingMode::frozen;
  s.dem_steps_per_gas_step = 10;
  s.lift.magnus = true;
  coupling::CoupledSystem sys(
      std::make_unique<DemSystem>(free_particle_config(1e-5, 0.0, size), std::move(p)),
      std::move(gas), s);
  while (sys.time() < t_end - 1e-9) sys.step();
  const auto [x_ref, v_ref] = integrate_rk4(
      {0.005, 0.01, 0.01}, {0, 0, 0}, mass, t_end,
      [&](const coupling::Vec&, const coupling::Vec& v) {
        const coupling::Vec sl{u - v[0], -v[1], -v[2]};
        const double c =
            coupling::drag_coefficient_per_particle<double>(1.0, coupling::norm(sl), kD, kRho, kMu);
        const coupling::Vec m = coupling::magnus_lift(kD, kRho, kMu, sl, {0.0, 0.0, -spin});
        return coupling::Vec{c * sl[0] + m[0], c * sl[1] + m[1], c * sl[2] + m[2]};
      });
  const double dy = sys.dem().particles().y[0] - 0.01, dy_ref = x_ref[1] - 0.01;
  std::printf("Magnus: lateral displacement %.4e m, integrated force %.4e m (%+.2f %%)\n", dy,
              dy_ref, 100.0 * (dy / dy_ref - 1.0));
  EXPECT_LT(dy, 0.0);
  EXPECT_NEAR(dy, dy_ref, 0.02 * std::abs(dy_ref));
}

// The shear the lift sees in a wall cell with the wall law: a grain at rest 1 mm above the
// floor of a frozen box of 1 cm cells (uniform u = 0.5 m/s, k = 0.02 m^2/s^2: the central
// differences of the cell give no shear at all) feels Saffman-Mei's lift at the vorticity
// du/dz = U_P (u* / nu) f'(y*) / f(y*_P) of the law at its height, f' = 1 / (dy+/du+) from the
// closed form (bisection here), upwards (+z: s x w with s along +x, w along +y). Tolerance
// 1e-5 (the factors' float storage and the table's 2e-7).
TEST(LiftAndSpin, WallLawShearDrivesTheLiftInAWallCell) {
  const std::array<double, 3> size{0.04, 0.04, 0.04};
  auto gas = frozen_box({4, 4, 4}, size);
  std::fill(gas->fields().u.begin(), gas->fields().u.end(), 0.5);
  std::fill(gas->fields().k.begin(), gas->fields().k.end(), 0.02);
  ParticleStore p;
  const double z = 0.001, y_p = 0.005;
  p.add(0.017, 0.023, z, 0.5 * kD, kRhoP * M_PI / 6.0 * kD * kD * kD, 0);
  coupling::CouplingSettings s;
  s.mode = coupling::CouplingMode::frozen;
  s.gas_velocity = coupling::GasVelocityAtParticle::wall_law;
  s.dem_steps_per_gas_step = 10;
  s.lift.saffman = true;
  coupling::CoupledSystem sys(
      std::make_unique<DemSystem>(free_particle_config(1e-5, 0.0, size), std::move(p)),
      std::move(gas), s);
  sys.couple();
  const double nu = kMu / kRho, u_star = std::pow(0.09, 0.25) * std::sqrt(0.02);
  auto closed_form_u_plus = [](double y_plus) {
    double lo = 0.0, hi = y_plus;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (coupling::spalding_y_plus(mid, kKappa, kE) < y_plus ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  const double u_plus = closed_form_u_plus(u_star * z / nu);
  const double centre = closed_form_u_plus(u_star * y_p / nu);
  const double ku = kKappa * u_plus;
  const double dy_du = 1.0 + kKappa * (std::exp(ku) - 1.0 - ku - 0.5 * ku * ku) / kE;
  const double seen = 0.5 * u_plus / centre;
  const double shear = 0.5 * (u_star / nu) / dy_du / centre;
  const coupling::Vec lift =
      coupling::saffman_mei_lift(kD, kRho, kMu, {seen, 0.0, 0.0}, {0.0, shear, 0.0});
  const ParticleStore& q = sys.dem().particles();
  std::printf("wall-law lift: seen u %.5f m/s, shear %.2f 1/s, lift %.6e N (expected %.6e)\n", seen,
              shear, double(q.ffz[0]), lift[2]);
  EXPECT_GT(lift[2], 0.0);
  EXPECT_NEAR(q.ffz[0], lift[2], 1e-5 * lift[2]);
}

// --- coupling.wall_drag_correction (O'Neill 1968; kernels/coupling/wall_drag.hpp)

// The blends' limits: O'Neill's 1.7009 and 0.944 at contact (x = a / h = 1), the free values
// far away, with Faxen's slope 9/16 of the force at x -> 0 (finite differences at x = 1e-6:
// 1e-5); both monotonic between. Exact arithmetic to 1e-12.
TEST(WallDrag, BlendsMeetTheirLimits) {
  EXPECT_NEAR(coupling::wall_drag_factor(1.0), 1.7009, 1e-12);
  EXPECT_NEAR(coupling::wall_torque_factor(1.0), 0.944, 1e-12);
  EXPECT_EQ(coupling::wall_drag_factor(0.0), 1.0);
  EXPECT_EQ(coupling::wall_torque_factor(0.0), 1.0);
  EXPECT_NEAR((coupling::wall_drag_factor(1e-6) - 1.0) / 1e-6, 9.0 / 16.0, 1e-5);
  EXPECT_EQ(coupling::wall_proximity(1e-3, 0.5e-3), 1.0);  // overlapping: as touching
  for (double x = 0.01; x < 1.0; x += 0.01) {
    EXPECT_GT(coupling::wall_drag_factor(x + 0.01), coupling::wall_drag_factor(x));
    EXPECT_LT(coupling::wall_torque_factor(x + 0.01), coupling::wall_torque_factor(x));
  }
}

// A grain at rest touching the floor (centre at z = a) in the frozen shear u_x = G z, G = 10
// 1/s (Re_p 1.5e-3: Stokes): through the coupled scheme its fluid force is O'Neill's 1.7009
// times the free drag coefficient at the centre's velocity G a, and its torque coefficient
// 0.944 times the free pi mu d^3 (the side walls 5 mm away add Faxen's 9/16 a/h = 0.4 %: the
// reference includes the same product of factors; float storage: 1e-6).
TEST(WallDrag, GrainOnTheFloorFeelsONeillsForceAndTorque) {
  const double g_shear = 10.0, a = 0.5 * kD;
  const std::array<double, 3> size{0.01, 0.01, 0.01};
  auto gas = frozen_box({5, 5, 5}, size);
  const gas::Grid& grid = gas->grid();
  gas::Field& u = gas->fields().u;
  for (int k = 0; k <= grid.nz() + 1; ++k)
    for (int j = 0; j <= grid.ny() + 1; ++j)
      for (int i = 0; i <= grid.nx() + 1; ++i)
        u[grid.index(i, j, k)] = g_shear * (k - 0.5) * grid.dz();
  ParticleStore p;
  p.add(0.005, 0.005, a, a, kRhoP * M_PI / 6.0 * kD * kD * kD, 0);
  coupling::CouplingSettings s;
  s.mode = coupling::CouplingMode::frozen;
  s.gas_velocity = coupling::GasVelocityAtParticle::interpolated;
  s.dem_steps_per_gas_step = 10;
  s.lift.torque = true;
  s.wall_drag_correction = true;
  coupling::CoupledSystem sys(
      std::make_unique<DemSystem>(free_particle_config(1e-5, 0.0, size), std::move(p)),
      std::move(gas), s);
  sys.couple();
  const ParticleStore& q = sys.dem().particles();
  const double u_centre = g_shear * a;
  const double c_free =
      coupling::drag_coefficient_per_particle<double>(1.0, u_centre, kD, kRho, kMu);
  const double side = coupling::wall_drag_factor(coupling::wall_proximity(a, 0.005));
  const double force = 1.7009 * side * c_free * u_centre;
  const double side_torque = coupling::wall_torque_factor(coupling::wall_proximity(a, 0.005));
  const double torque = 0.944 * side_torque * side_torque * M_PI * kMu * kD * kD * kD;
  std::printf(
      "grain on the floor: force %.6e N (O'Neill %.6e), torque coefficient %.6e N m s "
      "(O'Neill %.6e)\n",
      double(q.ffx[0]), force, double(q.torque_coefficient[0]), torque);
  EXPECT_NEAR(q.ffx[0], force, 1e-6 * force);
  EXPECT_NEAR(q.torque_coefficient[0], torque, 1e-6 * torque);
}

// --- The case keys (docs/near_wall.md): every switch reads, and a bad combination is refused
// naming the key at fault, on the demo case.

std::string refusal(const std::vector<std::string>& sets) {
  CaseFile f = test::shipped_case("cases/demo.toml");
  for (const auto& s : sets) f.set(s);
  try {
    coupling::read_coupled_case(f);
    f.reject_unknown_keys();
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(NearWallKeys, SwitchesReadAndBadCombinationsAreRefused) {
  CaseFile f = test::shipped_case("cases/demo.toml");
  for (const char* s :
       {"coupling.gas_velocity=\"wall_law\"", "coupling.dispersion=\"eddy_interaction\"",
        "coupling.dispersion_drift_correction=true", "coupling.dispersion_wall_damping=true",
        "coupling.dispersion_seed=7", "coupling.saffman_lift=true", "coupling.magnus_lift=true",
        "coupling.fluid_torque=true", "coupling.wall_drag_correction=true",
        "coupling.mode=\"frozen\"", "gas.kato_launder=true"})
    f.set(s);
  const coupling::CoupledCase c = coupling::read_coupled_case(f);
  f.reject_unknown_keys();
  EXPECT_EQ(c.coupling.gas_velocity, coupling::GasVelocityAtParticle::wall_law);
  EXPECT_EQ(c.coupling.dispersion.model, coupling::DispersionModel::eddy_interaction);
  EXPECT_TRUE(c.coupling.dispersion.drift_correction && c.coupling.dispersion.wall_damping);
  EXPECT_EQ(c.coupling.dispersion.seed, 7u);
  EXPECT_TRUE(c.coupling.lift.saffman && c.coupling.lift.magnus && c.coupling.lift.torque);
  EXPECT_TRUE(c.coupling.wall_drag_correction);
  EXPECT_EQ(c.coupling.mode, coupling::CouplingMode::frozen);
  EXPECT_TRUE(c.gas.settings.kato_launder);
  // The diffusion's default N from b / h: b = 4 mm over the demo's 4 mm cells gives 2.
  CaseFile d = test::shipped_case("cases/demo.toml");
  d.set("coupling.void_fraction=\"diffusion\"");
  d.set("coupling.diffusion_bandwidth=0.004");
  EXPECT_EQ(coupling::read_coupled_case(d).coupling.diffusion.steps, 2);
  // Paper Eq. 5 as printed (kernels/coupling/drag_reading.hpp), a reading for the study.
  CaseFile e = test::shipped_case("cases/demo.toml");
  e.set("coupling.drag_reading=\"eq5_as_printed\"");
  EXPECT_EQ(coupling::read_coupled_case(e).coupling.drag_reading,
            coupling::DragReading::eq5_as_printed);
  const std::pair<std::vector<std::string>, const char*> bad[] = {
      {{"coupling.void_fraction=\"diffusion\""}, "coupling.diffusion_bandwidth"},
      {{"coupling.void_fraction=\"diffusion\"", "coupling.diffusion_bandwidth=1e-6"},
       "coupling.diffusion_bandwidth"},
      {{"coupling.void_fraction=\"diffusion\"", "coupling.diffusion_bandwidth=0.004",
        "coupling.gas_velocity=\"wall_law\""},
       "coupling.gas_velocity"},
      {{"coupling.dispersion_wall_damping=1"}, "coupling.dispersion_wall_damping"},
      {{"coupling.diffusion_bandwidth=-0.004"}, "coupling.diffusion_bandwidth"},
      {{"coupling.dispersion=\"eddy_interaction\"", "gas.turbulence=\"laminar\""},
       "coupling.dispersion"},
      {{"gas.turbulence=\"laminar\"", "gas.kato_launder=true"}, "gas.kato_launder"},
      {{"coupling.dispersion=\"random_walk\""}, "coupling.dispersion"},
      {{"coupling.saffman_lift=1"}, "coupling.saffman_lift"},
      {{"coupling.mode=\"frozn\""}, "coupling.mode"},
      {{"coupling.drag_reading=\"as_printed\""}, "coupling.drag_reading"},
      {{"coupling.mode=\"one_way\"", "coupling.drag_reading=\"eq5_as_printed\""},
       "coupling.drag_reading"},
      // Graded cells (docs/gas.md): no parcel (560 um here) wider than the smallest cell.
      {{"grid.grading.z.first_cell=0.0005"}, "coupling.void_fraction"},
  };
  for (const auto& [sets, key] : bad) {
    const std::string message = refusal(sets);
    EXPECT_NE(message.find(key), std::string::npos)
        << sets.back() << ": \"" << message << "\" does not name " << key;
  }
}

}  // namespace
}  // namespace pollen
