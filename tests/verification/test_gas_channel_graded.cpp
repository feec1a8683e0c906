// The plane channel of cases/verification/channel_two_layer.toml (Re_2h = 20,000, the bulk
// Reynolds number of Lee & Moser's 2015 DNS at Re_tau = 543.5) on cells graded towards both
// walls, k-epsilon with the two-layer wall treatment (kernels/gas/two_layer.hpp), the first
// cell centre at y+ of about 1, 5 and 30: the friction velocity from the force balance of the
// developed channel against the DNS's, and the mean velocity U+ against the DNS profile.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "src/gas/probes.hpp"
#include "tests/gas_support.hpp"

namespace pollen {
namespace {

// Lee & Moser 2015 (J. Fluid Mech. 774, 395-415), channel DNS at Re_tau = 543.496: bulk
// U_b+ = 1 / 0.0543496 (their profile file LM_Channel_0550_mean_prof.dat is normalised to
// U_b = 1 with u_tau = 0.0543496, nu = 1e-4), and U+ at y / delta from that file.
constexpr double kDnsReTau = 543.496;
constexpr double kDnsBulkPlus = 1.0 / 5.43496e-2;
struct DnsPoint {
  double y_over_delta, u_plus;
};
constexpr DnsPoint kLeeMoser550[] = {{0.01, 5.203},  {0.02, 8.917}, {0.03, 11.062}, {0.05, 13.163},
                                     {0.07, 14.178}, {0.1, 15.068}, {0.15, 16.015}, {0.2, 16.714},
                                     {0.3, 17.781},  {0.4, 18.608}, {0.5, 19.288},  {0.6, 19.856},
                                     {0.7, 20.326},  {0.8, 20.688}, {0.9, 20.919}};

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
  std::printf(
      "y+ %.0f: %d x %d cells, %d iterations, u_tau %.4f m/s (DNS %.4f, %+.2f %%), "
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

// The first cell centre at y+ 1, 5 and 30, and the tolerance of u_tau against the DNS's, 3 %
// at all three (the accuracy sought; measured +0.19, +2.11 and +2.52 %; the standard wall
// functions on the y+ 30 grid: -5.0 %). Part of each error is the channel's development: u_tau
// from the pressure gradient still falls by 0.4-0.6 % per 0.1 of the length at the measuring
// window (75-85 % of 60 half-heights).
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
// worst 2.6 %, 6.5 % and 3.7 %. At y+ 5 the worst is the row at y+ 10.9, read by linear
// interpolation between the centres at y+ 5.1 and 16 across the buffer layer's bend (the DNS's
// own profile read that way is 9 % low there): hence 8 %. At y+ 30 it is the row at y+ 54,
// between centres at y+ 31 and 98.
INSTANTIATE_TEST_SUITE_P(GasGraded, ChannelAtFirstCellHeight,
                         ::testing::Values(ChannelCase{1.0, 0.03, 0.03},
                                           ChannelCase{5.0, 0.03, 0.08},
                                           ChannelCase{30.0, 0.03, 0.045}));

}  // namespace
}  // namespace pollen
