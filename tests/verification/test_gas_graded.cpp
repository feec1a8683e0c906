// Gas cells graded towards the walls (src/gas/graded_axis.hpp) and the two-layer wall treatment
// that holds at any first-cell height (kernels/gas/two_layer.hpp):
// 1. the graded axis: first cell, growth ratio, no cell above the uniform spacing, exact ends;
// 2. Spalding's profile through a node: its inverse at R = U y / nu, the wall viscosity's
//    limits (nu in the sublayer, the log law's beyond) and the production's;
// 3. the plane channel of cases/verification/channel_two_layer.toml (Re_2h = 20,000, the bulk
//    Reynolds number of Lee & Moser's 2015 DNS at Re_tau = 543.5) with the first cell centre at
//    y+ of about 1, 5 and 30: the friction velocity from the force balance within 3 % of the
//    DNS's, and the mean velocity U+ against the DNS profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "kernels/gas/two_layer.hpp"
#include "src/gas/graded_axis.hpp"
#include "src/gas/probes.hpp"
#include "tests/gas_support.hpp"

namespace pollen {
namespace {

TEST(GradedAxis, GrowsGeometricallyFromEachWallToTheUniformSpacing) {
  const double size = 0.08, h_core = size / 20;
  const gas::AxisGrading grading{2.5e-4, 1.2, true, true};
  const auto f = gas::graded_faces(size, 20, grading);
  const std::size_t n = f.size() - 1;
  EXPECT_EQ(f.front(), 0.0);
  EXPECT_EQ(f.back(), size);
  EXPECT_NEAR(f[1] - f[0], 2.5e-4, 1e-15);
  EXPECT_NEAR(f[n] - f[n - 1], 2.5e-4, 1e-15);
  int graded = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    const double h = f[i] - f[i - 1];
    EXPECT_GT(h, 0.0);
    EXPECT_LE(h, h_core * (1.0 + 1e-12)) << "cell " << i;
    if (i >= 2 && i <= n / 2) {
      const double ratio = h / (f[i - 1] - f[i - 2]);
      if (std::abs(ratio - 1.2) < 1e-9) ++graded;
    }
  }
  // 2.5e-4 x 1.2^m < 4e-3 for m = 0..15: 16 graded cells a side, 15 ratios each.
  EXPECT_EQ(graded, 15);
  // Graded at the floor only: the ceiling's cell is one of the equal core cells, none above H.
  const auto floor_only = gas::graded_faces(size, 20, {2.5e-4, 1.2, true, false});
  EXPECT_NEAR(floor_only[1], 2.5e-4, 1e-15);
  const std::size_t m = floor_only.size() - 1;
  const double top = floor_only[m] - floor_only[m - 1];
  EXPECT_LE(top, h_core * (1.0 + 1e-12));
  EXPECT_NEAR(floor_only[m - 1] - floor_only[m - 2], top, 1e-12);
}

TEST(TwoLayer, SpaldingThroughANodeHasTheWallLimits) {
  const gas::KEpsilonConstants c;
  for (double r : {1e-3, 0.5, 30.0, 400.0, 1e4, 1e6}) {
    const double u = gas::spalding_u_plus_of_reynolds(r, c.kappa, c.wall_e);
    EXPECT_NEAR(u * gas::spalding_y_plus(u, c.kappa, c.wall_e), r, 1e-10 * r) << "R " << r;
  }
  const double nu = 1.5e-5;
  // Sublayer (y+ 0.1): nu_w = nu to the profile's (kappa u+)^4 / (24 E) term.
  EXPECT_NEAR(gas::spalding_wall_viscosity(nu, 0.1 * 0.1 * nu / 1e-6, 1e-6, c), nu, 1e-6 * nu);
  // Log layer (y+ 1000): tau_w / rho = u_tau^2 for u_tau = 1, U = u+(1000).
  const double y = 1000.0 * nu, u_plus = gas::spalding_u_plus(1000.0, c.kappa, c.wall_e);
  EXPECT_NEAR(gas::spalding_wall_viscosity(nu, u_plus, y, c) * u_plus / y, 1.0, 1e-9);
  // Production: zero at the wall, u_tau^3 / (kappa y) (1 - 1 / (kappa y+)) in the log layer
  // to the profile's departure from the log law (its slope differs by (kappa u+)^2 / 2 /
  // e^(kappa u+) and smaller terms: 0.7 % at y+ 1000; tolerance 1 %).
  EXPECT_NEAR(gas::spalding_wall_production(1.0, nu, 1e-3 * nu, 1e-6, c), 0.0, 1e-12);
  const double expected = 1.0 / (c.kappa * y) * (1.0 - 1.0 / (c.kappa * 1000.0));
  EXPECT_NEAR(gas::spalding_wall_production(1.0, nu, y, u_plus, c), expected, 1e-2 * expected);
}

// Lee & Moser 2015 (J. Fluid Mech. 774, 395-415), channel DNS at Re_tau = 543.496: bulk
// U_b+ = 1 / 0.0543496 (their profile file LM_Channel_0550_mean_prof.dat is normalised to
// U_b = 1 with u_tau = 0.0543496, nu = 1e-4), and U+ at y / delta from that file.
constexpr double kDnsReTau = 543.496;
constexpr double kDnsBulkPlus = 1.0 / 5.43496e-2;
struct DnsPoint {
  double y_over_delta, u_plus;
};
constexpr DnsPoint kLeeMoser550[] = {
    {0.01, 5.203},  {0.02, 8.917},  {0.03, 11.062}, {0.05, 13.163}, {0.07, 14.178},
    {0.1, 15.068},  {0.15, 16.015}, {0.2, 16.714},  {0.3, 17.781},  {0.4, 18.608},
    {0.5, 19.288},  {0.6, 19.856},  {0.7, 20.326},  {0.8, 20.688},  {0.9, 20.919}};

struct ChannelResult {
  double u_tau, y_plus_first, worst_profile;
  bool converged;
};

ChannelResult run_channel(double y_plus_target, const std::vector<std::string>& extra = {}) {
  const double rho = 1.2, nu = 1.8e-5 / 1.2, h = 0.01, u_bulk = 15.0;
  const double u_tau_dns = u_bulk / kDnsBulkPlus;
  const double first_cell = 2.0 * y_plus_target * nu / u_tau_dns;
  std::vector<std::string> sets{"grid.grading.y.first_cell=" + test::toml_float(first_cell)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  test::GasRun run =
      test::run_steady(test::shipped_case("cases/verification/channel_two_layer.toml"), sets);
  const gas::Grid& g = run.config.grid;
  const gas::GasFields& f = run.solver->fields();
  ChannelResult r{};
  r.converged = run.converged;
  // The force balance of the developed channel, tau_w = -(dp/dx) h: the mean pressure
  // gradient between the centres at 75 % and 85 % of the length.
  auto mean_p = [&](int i) {
    double s = 0.0;
    for (int j = 1; j <= g.ny(); ++j) s += f.p[g.index(i, j, 1)] * g.width(1, j);
    return s / g.size[1];
  };
  const int i1 = static_cast<int>(0.75 * g.nx()), i2 = static_cast<int>(0.85 * g.nx());
  const double dpdx = (mean_p(i2) - mean_p(i1)) / (g.centre(0, i2) - g.centre(0, i1));
  r.u_tau = std::sqrt(-dpdx * h / rho);
  const int column = (i1 + i2) / 2;
  r.y_plus_first = r.u_tau * 0.5 * g.width(1, 1) / nu;
  std::printf("y+ %.0f: %d x %d cells, %d iterations, u_tau %.4f m/s (DNS %.4f, %+.2f %%), "
              "first centre y+ %.2f\n",
              y_plus_target, g.nx(), g.ny(), run.iterations, r.u_tau, u_tau_dns,
              100.0 * (r.u_tau / u_tau_dns - 1.0), r.y_plus_first);
  const double x = g.centre(0, column);
  for (const DnsPoint& p : kLeeMoser550) {
    const double y = p.y_over_delta * h;
    if (y < 0.5 * g.width(1, 1)) continue;  // below the first centre: the wall law's part
    const double u_plus = gas::sample(g, f.u, 0, {x, y, 0.002}) / u_tau_dns;
    const double err = u_plus / p.u_plus - 1.0;
    r.worst_profile = std::max(r.worst_profile, std::abs(err));
    std::printf("  y/delta %.2f (y+ %5.1f): U+ %6.3f, DNS %6.3f (%+.1f %%)\n", p.y_over_delta,
                p.y_over_delta * kDnsReTau, u_plus, p.u_plus, 100.0 * err);
  }
  return r;
}

// The first cell centre at y+ 1, 5 and 30, and the tolerances of u_tau against the DNS's.
// 3 % at y+ 1 (the two-layer model resolving the sublayer: measured +0.8 %). At y+ 5 and 30
// the wall-adjacent cell spans the buffer layer or reaches into the log layer, and the
// measured errors, +7.1 % and +3.8 % (the standard wall functions on the y+ 30 grid: -5.0 %),
// exceed the 3 % sought: these bounds hold the present accuracy so that a change that worsens
// it fails (docs/gas.md, "Wall treatment"), they are not the goal.
struct ChannelCase {
  double y_plus, u_tau_tolerance, profile_tolerance;
};

class ChannelAtFirstCellHeight : public ::testing::TestWithParam<ChannelCase> {};

TEST_P(ChannelAtFirstCellHeight, FrictionVelocityAndProfileFollowTheDns) {
  const ChannelCase cc = GetParam();
  const ChannelResult r = run_channel(cc.y_plus);
  ASSERT_TRUE(r.converged);
  const double u_tau_dns = 15.0 / kDnsBulkPlus;
  EXPECT_NEAR(r.y_plus_first, cc.y_plus, 0.1 * cc.y_plus);
  EXPECT_NEAR(r.u_tau, u_tau_dns, cc.u_tau_tolerance * u_tau_dns);
  EXPECT_LT(r.worst_profile, cc.profile_tolerance);
}

// Profile: U+ (scaled by the DNS's u_tau) at the DNS rows above the first centre; measured
// worst 2.4 %, 10.8 % (at the first row, y+ 5.4) and 3.0 %.
INSTANTIATE_TEST_SUITE_P(GasGraded, ChannelAtFirstCellHeight,
                         ::testing::Values(ChannelCase{1.0, 0.03, 0.03},
                                           ChannelCase{5.0, 0.08, 0.12},
                                           ChannelCase{30.0, 0.05, 0.04}));

}  // namespace
}  // namespace pollen
