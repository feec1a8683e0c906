// Gas cells graded towards the walls (src/gas/graded_axis.hpp) and the two-layer wall treatment
// that holds at any first-cell height (kernels/gas/two_layer.hpp):
// 1. the graded axis: first cell, growth ratio, no cell above the uniform spacing, exact ends;
// 2. Spalding's profile through a node: its inverse at R = U y / nu, the wall viscosity's
//    limits (nu in the sublayer, the log law's beyond) and the production's.
// The channels at y+ 1, 5 and 30 are test_gas_channel_graded.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "kernels/gas/two_layer.hpp"
#include "src/gas/graded_axis.hpp"
#include "src/io/coupled_case.hpp"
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

// The span conductance of kernels/gas/two_layer.hpp against the integral it stands for,
// (y_hi - y_lo) / integral dy / g(y), by the midpoint rule on 10^5 steps (relative error about
// 1e-10), for g a power of y: m = 1 (the log layer, g = kappa u_tau y: the velocity difference
// across the span is then the log law's), m = 3 and 2.2 (the eddy viscosity's rise through the
// sublayer and the buffer layer), m = 0 (nu alone: g itself) and m = 0.999999 (the limit of the
// closed form's q / (e^q - 1)). Tolerance 1e-8 relative.
TEST(TwoLayer, SpanConductanceIsTheIntegralForAPowerOfTheWallDistance) {
  const double y_lo = 2e-5, y_hi = 9e-5;
  for (double m : {0.0, 1.0, 3.0, 0.999999, 2.2}) {
    auto g = [&](double y) { return 1.5e-5 * std::pow(y / y_lo, m); };
    const int n = 100000;
    double integral = 0.0;
    for (int i = 0; i < n; ++i)
      integral += (y_hi - y_lo) / n / g(y_lo + (i + 0.5) * (y_hi - y_lo) / n);
    const double expected = (y_hi - y_lo) / integral;
    const double got = gas::wall_span_diffusivity(g(y_lo), g(y_hi), y_lo, y_hi);
    EXPECT_NEAR(got, expected, 1e-8 * expected) << "m = " << m;
  }
  // Order of the arguments: the span from the other side gives the same conductance.
  EXPECT_DOUBLE_EQ(gas::wall_span_diffusivity(3.0, 5.0, 1.0, 2.0),
                   gas::wall_span_diffusivity(5.0, 3.0, 2.0, 1.0));
}

// The near-wall span: against the integral of 1 / g by the midpoint rule with g of the model's
// form, k^(1/2) and the factor rho linear between the centres (air, a span from y+ 5 to 16 at
// u_tau = 0.8 m/s, and one from the viscous sublayer; rho = 1 and a void fraction-like 0.7 to
// 0.9); beyond the near-wall layer it is the power-law span (wall_span_diffusivity).
TEST(TwoLayer, NearWallSpanConductanceIsTheIntegralOfTheModelsEddyViscosity) {
  const gas::KEpsilonConstants c;
  const double nu = 1.5e-5;
  struct Span {
    double y_lo, y_hi, k_lo, k_hi, r_lo, r_hi;
  };
  for (const Span& sp :
       {Span{9.4e-5, 3.0e-4, 0.9, 2.7, 1.0, 1.0}, Span{9.4e-5, 3.0e-4, 0.9, 2.7, 0.7, 0.9},
        Span{3.0e-4, 9.4e-5, 2.7, 0.9, 1.0, 1.0}, Span{1.0e-5, 3.0e-5, 0.01, 0.08, 1.0, 0.8}}) {
    auto g = [&](double f) {
      const double y = sp.y_lo + f * (sp.y_hi - sp.y_lo);
      const double s = std::sqrt(sp.k_lo) + f * (std::sqrt(sp.k_hi) - std::sqrt(sp.k_lo));
      const double r = sp.r_lo + f * (sp.r_hi - sp.r_lo);
      return r * (nu + gas::two_layer_near_eddy_viscosity(s, y, nu, c));
    };
    const int n = 100000;
    double mean_resistance = 0.0;
    for (int i = 0; i < n; ++i) mean_resistance += 1.0 / n / g((i + 0.5) / n);
    const double got =
        gas::two_layer_span_diffusivity(g(0.0), g(1.0), sp.k_lo, sp.k_hi, sp.y_lo, sp.y_hi, nu, c);
    // Re_y <= 100: no power-law part. 2e-5: the 4-point rule on the steepest span (y+ 5-16).
    EXPECT_NEAR(got, 1.0 / mean_resistance, 2e-5 / mean_resistance) << sp.y_lo << " " << sp.k_lo;
  }
  // Far from the wall (Re_y of thousands) the power-law span, unchanged.
  const double y_lo = 2e-3, y_hi = 3e-3, k = 2.0;
  EXPECT_EQ(gas::two_layer_span_diffusivity(4e-4, 6e-4, k, k, y_lo, y_hi, nu, c),
            gas::wall_span_diffusivity(4e-4, 6e-4, y_lo, y_hi));
}

// The grading keys: each bad value fails naming its key; a coupled case refuses cells thinner
// than its parcels.
std::string gas_case_error(const std::string& file, const std::vector<std::string>& sets,
                           bool coupled = false) {
  try {
    CaseFile f = test::shipped_case(file);
    for (const auto& s : sets) f.set(s);
    if (coupled) {
      coupling::read_coupled_case(f);
    } else {
      gas::read_gas_case(f);
    }
    f.reject_unknown_keys();
  } catch (const CaseError& e) {
    return e.what();
  }
  return "";
}

TEST(GradedAxis, BadGradingKeysAreErrorsNamingTheKey) {
  const std::string channel = "cases/verification/channel_two_layer.toml";
  auto fails_at = [&](const std::vector<std::string>& sets, const std::string& key) {
    const std::string e = gas_case_error(channel, sets);
    EXPECT_NE(e.find("key '" + key + "'"), std::string::npos) << key << ": " << e;
  };
  fails_at({"grid.grading.y.first_cell=0.002"}, "grid.grading.y.first_cell");  // = h_core
  fails_at({"grid.grading.y.first_cell=-1e-5"}, "grid.grading.y.first_cell");
  fails_at({"grid.grading.y.growth=1.0"}, "grid.grading.y.growth");
  fails_at({"grid.grading.y.growth=3.0"}, "grid.grading.y.growth");
  fails_at({"grid.grading.y.walls=\"top\""}, "grid.grading.y.walls");
  fails_at({"grid.grading.y.ratio=1.2"}, "grid.grading.y.ratio");  // unknown key
  fails_at({"grid.grading.y.first_cell=1e-6", "grid.grading.y.growth=1.001"},
           "grid.grading.y.first_cell");  // 2 x 2,400 cells: more than 2048 along an axis
  fails_at({"grid.grading.y.first_cell=1e-300", "grid.grading.y.growth=1.0000000001"},
           "grid.grading.y.first_cell");
  fails_at({"grid.grading.y.first_cell=1e-300", "grid.grading.y.growth=2.0"},
           "grid.grading.y.first_cell");  // few cells, but widths below round-off
  fails_at({"gas.turbulence=\"laminar\""}, "gas.wall_treatment");
  EXPECT_EQ(gas_case_error(channel, {}), "");
  // A coupled case takes graded cells no thinner than its parcels (560 um in the demo).
  const std::string coupled =
      gas_case_error("cases/demo.toml", {"grid.grading.z.first_cell=5e-4"}, true);
  EXPECT_NE(coupled.find("key 'coupling.void_fraction'"), std::string::npos) << coupled;
  EXPECT_EQ(gas_case_error("cases/demo.toml", {"grid.grading.z.first_cell=1e-3"}, true), "");
}

}  // namespace
}  // namespace pollen
