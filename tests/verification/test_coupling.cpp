// CFD-DEM coupling checks (label coupling):
// - a single particle settling in still air reaches the Schiller-Naumann terminal velocity;
// - the momentum exchange balances: the fluid force on the particles and the source in the
//   gas are equal and opposite to round-off, on uniform and graded cells;
// - on graded cells, the particle cell lookup agrees with the faces and both void-fraction
//   methods keep the solid volume;
// - particles leave only through the outlet, and N_inside + N_out = N_initial at every step;
// - one-way coupling leaves the gas as without particles, bit for bit, and each particle
//   feels the drag of an isolated one;
// - paper Eq. 5 as printed (coupling.drag_reading): each particle settles under the whole
//   cell's drag, and the relaxed drag takes it to the gas velocity without overshoot.
#include <gtest/gtest.h>

#include <cmath>

#include "kernels/integrate/time_step.hpp"
#include "src/coupling/coupled_system.hpp"
#include "src/coupling/gas_velocity_stencil.hpp"
#include "src/util/random.hpp"
#include "tests/gas_support.hpp"

namespace pollen {
namespace {

constexpr double kD = 70e-6, kRhoP = 1000.0;

using test::still_air;

DemConfig dem_config(const std::array<double, 3>& size, double gz) {
  DemConfig c;
  c.contact.k_n = 4.0;
  c.contact.k_t = 4.0;
  c.contact.restitution = 0.9;
  c.contact.friction = 0.3;
  c.dt = 1e-5;
  c.gravity = {0.0, 0.0, gz};
  c.box.hi = size;
  c.skin = 0.25 * kD;
  return c;
}

// Reference: tests/data/drag_correlations.md, Schiller-Naumann terminal velocity of
// the paper particle with weight rho_p V_p g (no buoyancy: the default, pressure_gradient_force
// off), g = 9.81: 0.121941 m/s. Tolerance 1 %: after 0.1 s = 7.3 tau_p the velocity is within
// e^-7.3 = 7e-4 of terminal; the drag held over each 100-step coupling interval is exact
// once the velocity is steady, so the margin covers the approach only.
TEST(CouplingSettling, SingleParticleReachesSchillerNaumannTerminalVelocity) {
  ParticleStore p;
  p.add(0.03, 0.03, 0.11, 0.5 * kD, kRhoP * 3.141592653589793 / 6.0 * kD * kD * kD, 0);
  coupling::CouplingSettings s;
  s.dem_steps_per_gas_step = 100;
  coupling::CoupledSystem sys(
      std::make_unique<DemSystem>(dem_config({0.06, 0.06, 0.12}, -9.81), std::move(p)), still_air(),
      s);
  for (int n = 0; n < 10000; ++n) sys.step();  // 0.1 s
  const double v = -sys.dem().particles().vz[0];
  std::printf("settling: v = %.6f m/s after 0.1 s (Schiller-Naumann 0.121941)\n", v);
  EXPECT_NEAR(v, 0.121941, 0.01 * 0.121941);
}

// Equal and opposite to round-off: sum of F_i against the momentum the gas got, the sum over
// the faces of (E_f - K_f u_f) V, for a cloud of 2,000 particles falling through still air.
// The drag is one linear map evaluated twice (particle_deposit.hpp), so the only difference
// is the rounding of each F_i to the float it is stored as: at most 2^-24 of each |F_i|, so
// the tolerance per axis is 2^-24 sum |F_i| (a bound, not a fit).
void expect_exchange_balances(coupling::CoupledSystem& sys) {
  for (int n = 0; n < 2000; ++n) sys.step();
  sys.couple();
  const auto on_particles = sys.fluid_force_on_particles();
  const auto on_gas = sys.interphase_force_on_gas();
  const ParticleStore& q = sys.dem().particles();
  const float* f[3] = {q.ffx.data(), q.ffy.data(), q.ffz.data()};
  ASSERT_GT(std::abs(on_particles[2]), 0.0);
  for (int a = 0; a < 3; ++a) {
    double magnitude = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) magnitude += std::abs(double(f[a][i]));
    const double bound = std::ldexp(magnitude, -24);
    std::printf("axis %d: on particles %.17g N, on gas %.17g N, difference %.3g (bound %.3g)\n", a,
                on_particles[a], on_gas[a], on_particles[a] + on_gas[a], bound);
    EXPECT_LE(std::abs(on_particles[a] + on_gas[a]), bound) << "axis " << a;
  }
}

ParticleStore falling_cloud(double z_lo, double z_span) {
  ParticleStore p;
  const double mass = kRhoP * 3.141592653589793 / 6.0 * kD * kD * kD;
  for (std::uint32_t i = 0; i < 2000; ++i)
    p.add(0.005 + 0.05 * uniform01(7, 3 * i), 0.005 + 0.05 * uniform01(7, 3 * i + 1),
          z_lo + z_span * uniform01(7, 3 * i + 2), 0.5 * kD, mass, i);
  return p;
}

// The exchange for a cloud falling_cloud(z_lo, z_span) in `gas` under settings `s`.
void expect_cloud_exchange_balances(const coupling::CouplingSettings& s,
                                    std::unique_ptr<gas::GasSolver> gas, double z_lo,
                                    double z_span) {
  coupling::CoupledSystem sys(std::make_unique<DemSystem>(dem_config({0.06, 0.06, 0.12}, -9.81),
                                                          falling_cloud(z_lo, z_span)),
                              std::move(gas), s);
  expect_exchange_balances(sys);
}

// The diffusion smoothing with b = 30 mm, 50 DEM steps per gas step.
coupling::CouplingSettings diffusion_settings() {
  coupling::CouplingSettings s;
  s.dem_steps_per_gas_step = 50;
  s.void_fraction = coupling::VoidFractionMethod::diffusion;
  s.diffusion.bandwidth = 0.03;
  return s;
}

TEST(CouplingMomentum, ExchangeBalancesToRoundOff) {
  coupling::CouplingSettings s;
  s.dem_steps_per_gas_step = 50;
  expect_cloud_exchange_balances(s, still_air(), 0.02, 0.09);
}

std::unique_ptr<gas::GasSolver> turbulent_still_air() {
  CaseFile file = CaseFile::parse(test::still_air_box().toml(), "still_air_k_epsilon");
  file.set("gas.turbulence=\"k-epsilon\"");
  auto gas = test::make_gas_run(std::move(file)).solver;
  std::fill(gas->fields().k.begin(), gas->fields().k.end(), 0.01);
  std::fill(gas->fields().epsilon.begin(), gas->fields().epsilon.end(), 0.05);
  return gas;
}

// The same with coupling.gas_velocity = "wall_law" in a k-epsilon gas started with k = 0.01
// m^2/s^2 (so the factors are those of a turbulent profile and k changes in every gas step,
// between the deposit and the force), the cloud reaching down to the floor: half of it in the
// near-wall halves of the 20 mm cells along some wall. The factors are taken once per
// interval (wall_law_factors.hpp), so the bound is the same.
TEST(CouplingMomentum, WallLawExchangeBalancesToRoundOff) {
  coupling::CouplingSettings s;
  s.dem_steps_per_gas_step = 50;
  s.gas_velocity = coupling::GasVelocityAtParticle::wall_law;
  expect_cloud_exchange_balances(s, turbulent_still_air(), 0.001, 0.03);
}

// The same gas with the turbulent dispersion on (coupling.dispersion = "eddy_interaction",
// drift correction and wall damping; src/coupling/turbulent_dispersion.hpp) and the wall
// correction of the drag, on top of the wall law: each particle sees u_g + u' + u_d, and the
// deposit takes v_i minus that offset and the same per-axis wall factor, so the bound is the
// same.
// The wall law, the dispersion with its drift correction and wall damping, and the drag's wall
// correction, 50 DEM steps per gas step.
coupling::CouplingSettings near_wall_settings() {
  coupling::CouplingSettings s;
  s.dem_steps_per_gas_step = 50;
  s.gas_velocity = coupling::GasVelocityAtParticle::wall_law;
  s.dispersion = {.model = coupling::DispersionModel::eddy_interaction,
                  .drift_correction = true,
                  .wall_damping = true};
  s.wall_drag_correction = true;
  return s;
}

TEST(CouplingMomentum, DispersionExchangeBalancesToRoundOff) {
  const coupling::CouplingSettings s = near_wall_settings();
  expect_cloud_exchange_balances(s, turbulent_still_air(), 0.001, 0.03);
}

// The same with coupling.void_fraction = "diffusion" (b = 30 mm over the 20 mm cells, so every
// particle's drag reaches the walls' no-flux rows): the particles see D M u and the gas gets
// M^T D of the drag per cell (coupled_system.cpp), one map and its transpose, so the bound is
// the same.
TEST(CouplingMomentum, DiffusionExchangeBalancesToRoundOff) {
  const coupling::CouplingSettings s = diffusion_settings();
  expect_cloud_exchange_balances(s, still_air(), 0.001, 0.03);
}

// --- graded gas cells (grid.grading; docs/gas.md "Graded cells")

// The still-air box graded towards its x and z walls (first cells 5 and 4 mm, growth 1.5,
// against the core's 20 mm), laminar or k-epsilon as `turbulent`.
std::unique_ptr<gas::GasSolver> graded_still_air(bool turbulent) {
  CaseFile file = CaseFile::parse(test::still_air_box().toml(), "still_air_graded");
  file.set("grid.grading.x.first_cell=0.005");
  file.set("grid.grading.x.growth=1.5");
  file.set("grid.grading.z.first_cell=0.004");
  file.set("grid.grading.z.growth=1.5");
  if (turbulent) file.set("gas.turbulence=\"k-epsilon\"");
  auto gas = test::make_gas_run(std::move(file)).solver;
  if (turbulent) {
    std::fill(gas->fields().k.begin(), gas->fields().k.end(), 0.01);
    std::fill(gas->fields().epsilon.begin(), gas->fields().epsilon.end(), 0.05);
  }
  return gas;
}

// The cell lookup of a graded axis (Grid::cell_index: bins, no search) against the faces it
// must agree with: every face itself (a point on face i lies in cell i + 1, the last face in
// the last cell), the points just below and above each face, 10,000 random points, and points
// outside the box and NaN (clamped into the wall cells). Exact: integers.
TEST(GradedCoupling, CellLookupAgreesWithTheFaces) {
  const gas::Grid g = graded_still_air(false)->grid();
  for (int a : {0, 2}) {
    ASSERT_TRUE(g.graded(a));
    const int n = g.cells[a];
    auto by_search = [&](double x) {  // the cell whose [face(c - 1), face(c)) holds x
      int c = 1;
      while (c < n && x >= g.face(a, c)) ++c;
      return c;
    };
    for (int i = 0; i <= n; ++i) {
      const double f = g.face(a, i);
      for (double x : {f, std::nextafter(f, -1.0), std::nextafter(f, 1.0)})
        EXPECT_EQ(g.cell_index(a, x), by_search(x)) << "axis " << a << " x " << x;
    }
    for (std::uint32_t i = 0; i < 10000; ++i) {
      const double x = g.size[a] * uniform01(5, i);
      ASSERT_EQ(g.cell_index(a, x), by_search(x)) << "axis " << a << " x " << x;
    }
    EXPECT_EQ(g.cell_index(a, -1.0), 1);
    EXPECT_EQ(g.cell_index(a, 2.0 * g.size[a]), n);
    EXPECT_EQ(g.cell_index(a, std::nan("")), 1);
  }
}

// Both void-fraction methods on graded cells keep the particles' volume: sum (1 - eps_c) V_c
// over the cells equals sum V_i to round-off, for a cloud reaching into the thin wall cells
// of x and z (cell counting: each particle in one cell; cloud-in-cell: its trilinear weights
// on the cell centres' lattice sum to 1, those beyond the wall centres kept by the wall
// cells). Bound: eps is stored next to 1, so 1 - eps carries up to 2^-52 per cell, 2^-52 of
// the box's volume in all (1e-19 m^3; one particle is 1.8e-13 m^3).
TEST(GradedCoupling, VoidFractionKeepsTheSolidVolume) {
  const gas::Grid g = graded_still_air(false)->grid();
  const ParticleStore p = falling_cloud(0.0005, 0.03);
  double volume = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    volume += 4.0 / 3.0 * M_PI * std::pow(static_cast<double>(p.radius[i]), 3);
  for (auto method :
       {coupling::VoidFractionMethod::cell_counting, coupling::VoidFractionMethod::smoothed}) {
    coupling::ParticleDeposit deposit;
    gas::Field eps = gas::make_field(g);
    deposit.void_fraction(g, p, method, eps);
    double solid = 0.0;
    for (int k = 1; k <= g.nz(); ++k)
      for (int j = 1; j <= g.ny(); ++j)
        for (int i = 1; i <= g.nx(); ++i)
          solid += (1.0 - eps[g.index(i, j, k)]) * g.cell_volume(i, j, k);
    std::printf(
        "graded, %s: solid volume %.17g m^3, particles %.17g m^3\n",
        method == coupling::VoidFractionMethod::smoothed ? "cloud-in-cell" : "cell counting", solid,
        volume);
    EXPECT_NEAR(solid, volume, std::ldexp(g.size[0] * g.size[1] * g.size[2], -52));
  }
}

// The exchange balances on graded cells as on uniform ones (the bound of
// expect_exchange_balances): the deposit divides each face's sums by that face's own control
// volume and interphase_force_on_gas multiplies by the same one. With the cell's velocity,
// with the diffusion smoothing, and with the wall law, the dispersion, the drag's wall
// correction and cloud-in-cell on the k-epsilon gas, a cloud reaching into the thin cells of
// the floor.
TEST(GradedCoupling, ExchangeBalancesToRoundOff) {
  coupling::CouplingSettings cell;
  cell.dem_steps_per_gas_step = 50;
  expect_cloud_exchange_balances(cell, graded_still_air(false), 0.001, 0.09);
  // The diffusion smoothing: M u seen, M^T of the drag per cell to the gas.
  expect_cloud_exchange_balances(diffusion_settings(), graded_still_air(false), 0.001, 0.03);
  coupling::CouplingSettings near_wall = near_wall_settings();
  near_wall.void_fraction = coupling::VoidFractionMethod::smoothed;
  expect_cloud_exchange_balances(near_wall, graded_still_air(true), 0.001, 0.03);
}

// Particles rising (gravity reversed) in still air towards a 12 x 12 mm outlet in the ceiling
// of an otherwise closed box: those below the outlet leave through it, the others stay under
// the ceiling; N_inside + N_out = N_initial is checked at every step (and that no particle is
// outside the box unless it left through the outlet).
TEST(CouplingOutlets, ParticlesLeaveOnlyThroughTheOutletAndAreCounted) {
  test::GasBox box = test::still_air_box();
  box.ceiling_hole = test::GasBox::Hole{.x = 0.03, .y = 0.03, .side = 0.012};
  ParticleStore p;
  const double mass = kRhoP * 3.141592653589793 / 6.0 * kD * kD * kD;
  std::uint64_t below_outlet = 0;
  std::uint32_t id = 0;
  // A sparse lattice (2 mm apart: no contacts), positions at least 0.5 mm from the outlet's
  // edges so that lateral drift cannot decide which side a particle is on.
  for (double x = 0.0015; x < 0.06; x += 0.002)
    for (double y = 0.0015; y < 0.06; y += 0.002) {
      p.add(x, y, 0.1, 0.5 * kD, mass, id++);
      if (std::abs(x - 0.03) < 0.006 && std::abs(y - 0.03) < 0.006) ++below_outlet;
    }
  const std::uint64_t n0 = p.size();
  coupling::CouplingSettings s;
  s.dem_steps_per_gas_step = 100;
  auto dem = std::make_unique<DemSystem>(
      [&] {
        auto c = dem_config({0.06, 0.06, 0.12}, +9.81);
        c.box.openings.push_back({5, {0.024, 0.024}, {0.036, 0.036}});
        return c;
      }(),
      std::move(p));
  coupling::CoupledSystem sys(std::move(dem), box.solver("still_air"), s);
  for (int n = 0; n < 30000; ++n) {  // 0.3 s: 20 mm at 0.12 m/s takes 0.17 s
    sys.step();
    sys.check_particle_count(false);
    ASSERT_EQ(sys.inside() + sys.outlet_counts().total(), n0);
  }
  sys.check_particle_count(true);
  std::printf("outlet: %llu of %llu particles left (%llu were below the outlet)\n",
              static_cast<unsigned long long>(sys.outlet_counts().total()),
              static_cast<unsigned long long>(n0), static_cast<unsigned long long>(below_outlet));
  EXPECT_EQ(sys.outlet_counts().total(), below_outlet);
  EXPECT_GT(below_outlet, 0u);
}

// coupling.mode = "one_way" (docs/coupling.md): the gas never sees the particles, so after 0.1 s
// of a cloud of 500 particles falling through still air its fields are, bit for bit, those
// of the same gas stepped alone; each particle feels the drag of an isolated one, so the
// cloud settles at the Schiller-Naumann terminal velocity of one particle (0.121941 m/s, as
// in CouplingSettling: 1 %). Two-way, the same cloud sets the gas moving (the control: the
// bitwise comparison can fail) and falls a little faster.
TEST(CouplingMode, OneWayLeavesTheGasAsWithoutParticles) {
  const double mass = kRhoP * 3.141592653589793 / 6.0 * kD * kD * kD;
  auto run = [&](coupling::CouplingMode mode) {
    ParticleStore p;
    for (std::uint32_t i = 0; i < 500; ++i)
      p.add(0.015 + 0.03 * uniform01(11, 3 * i), 0.015 + 0.03 * uniform01(11, 3 * i + 1),
            0.06 + 0.05 * uniform01(11, 3 * i + 2), 0.5 * kD, mass, i);
    coupling::CouplingSettings s;
    s.mode = mode;
    s.dem_steps_per_gas_step = 100;
    auto sys = std::make_unique<coupling::CoupledSystem>(
        std::make_unique<DemSystem>(dem_config({0.06, 0.06, 0.12}, -9.81), std::move(p)),
        still_air(), s);
    for (int n = 0; n < 10000; ++n) sys->step();  // 0.1 s, 100 gas steps of 1 ms
    return sys;
  };
  const auto mean_settling = [](const coupling::CoupledSystem& sys) {
    const ParticleStore& q = sys.dem().particles();
    double sum = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) sum -= q.vz[i];
    return sum / double(q.size());
  };
  const auto one_way = run(coupling::CouplingMode::one_way);
  const auto two_way = run(coupling::CouplingMode::two_way);

  auto alone = still_air();
  gas::Field eps = gas::make_field(alone->grid(), 1.0);
  alone->set_void_fraction_ghosts(eps);
  alone->initialise_void_fraction(eps);
  for (int n = 0; n < 100; ++n) alone->step(1e-3, &eps);
  double moved = 0.0;
  for (int a = 0; a < 3; ++a) {
    EXPECT_TRUE(one_way->gas().fields().velocity(a) == alone->fields().velocity(a)) << "axis " << a;
    for (double w : two_way->gas().fields().velocity(a)) moved = std::max(moved, std::abs(w));
  }
  EXPECT_TRUE(one_way->gas().fields().p == alone->fields().p);
  EXPECT_GT(moved, 1e-6);  // two-way: the cloud moved the gas

  const double v1 = mean_settling(*one_way), v2 = mean_settling(*two_way);
  std::printf(
      "one-way: cloud settles at %.6f m/s (Schiller-Naumann 0.121941); two-way %.6f m/s, "
      "gas up to %.3g m/s\n",
      v1, v2, moved);
  EXPECT_NEAR(v1, 0.121941, 0.01 * 0.121941);
  EXPECT_GT(v2, v1);
}

// A 3 x 3 x 3 cluster of paper particles, 4 mm apart, around the centre of gas cell
// (2, 2, 4) of still_air() (20 mm cells), at velocity (vx, 0, 0); apart, so no contacts.
struct Cluster {
  static constexpr int kCount = 27;
  static constexpr std::array<int, 3> kCell{2, 2, 4};
  static ParticleStore make(double vx) {
    ParticleStore p;
    const double mass = kRhoP * 3.141592653589793 / 6.0 * kD * kD * kD;
    std::uint32_t id = 0;
    for (int k = -1; k <= 1; ++k)
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          p.add(0.03 + 0.004 * i, 0.03 + 0.004 * j, 0.07 + 0.004 * k, 0.5 * kD, mass, id++);
          p.vx.back() = vx;
        }
    return p;
  }
  // The cell's void fraction by cell counting, 1 elsewhere.
  static gas::Field void_fraction(const gas::Grid& g) {
    gas::Field eps = gas::make_field(g, 1.0);
    const double vp = 3.141592653589793 / 6.0 * kD * kD * kD;
    eps[g.index(kCell[0], kCell[1], kCell[2])] = 1.0 - kCount * vp / g.cell_volume(2, 2, 4);
    return eps;
  }
};

// The gas velocity component `axis` particle i sees (the cell method), eps as the run has it.
double seen_gas(const coupling::CoupledSystem& sys, const gas::Field& eps, int axis,
                std::size_t i) {
  const ParticleStore& q = sys.dem().particles();
  const auto st = coupling::gas_velocity_stencil(
      sys.gas().grid(), coupling::GasVelocityAtParticle::cell, axis, {q.x[i], q.y[i], q.z[i]}, eps);
  const gas::Field& u = sys.gas().fields().velocity(axis);
  double v = 0.0;
  for (int c = 0; c < st.points; ++c) v += st.weight[c] * u[st.index[c]];
  return v;
}

// coupling.drag_reading = "eq5_as_printed" (kernels/coupling/drag_reading.hpp): each particle
// gets the whole cell's drag, beta dV (u - v) = n c(eps, w) (u - v). Reference: the terminal
// slip w of paper Eq. 5 as printed, n c(eps, w) w = m g with n = 27 the particles of the
// cell and c the Ergun / Wen-Yu coefficient per particle (tests/data/drag_correlations.md;
// its own test is test_drag.cpp), solved by bisection. The settled cluster's slip against
// the gas velocity it sees: within 1 % (the scheme's bias is x / 2 = 0.4 % at x = c n dt / m
// = 0.008, 1 DEM step of 4 us per gas step; the approach over 0.012 s = 24 response times
// m / (c n) leaves e^-24). The control: in 0.004 s the default reading already has the
// cluster falling more than five times faster (its terminal slip is n = 27 times larger).
TEST(CouplingDragReading, Eq5AsPrintedSettlesUnderTheWholeCellsDrag) {
  const double mass = kRhoP * 3.141592653589793 / 6.0 * kD * kD * kD;
  auto settle = [&](coupling::DragReading reading, int steps, double& slip) {
    coupling::CouplingSettings s;
    s.drag_reading = reading;
    s.dem_steps_per_gas_step = 1;
    DemConfig c = dem_config({0.06, 0.06, 0.12}, -9.81);
    c.dt = 4e-6;
    coupling::CoupledSystem sys(std::make_unique<DemSystem>(c, Cluster::make(0.0)), still_air(), s);
    for (int n = 0; n < steps; ++n) sys.step();
    const gas::Field eps = Cluster::void_fraction(sys.gas().grid());
    const ParticleStore& q = sys.dem().particles();
    double sum = 0.0;
    for (std::size_t i = 0; i < q.size(); ++i) sum += seen_gas(sys, eps, 2, i) - q.vz[i];
    slip = sum / double(q.size());
    return eps[sys.gas().grid().index(2, 2, 4)];
  };
  double w_printed = 0.0, w_share = 0.0;
  const double eps = settle(coupling::DragReading::eq5_as_printed, 3000, w_printed);
  settle(coupling::DragReading::cell_share, 1000, w_share);

  const double rho = 1.205, mu = 2.0e-5;  // still_air()'s gas (tests/gas_support.hpp)
  auto excess = [&](double w) {
    return Cluster::kCount * coupling::drag_coefficient_per_particle(eps, w, kD, rho, mu) * w -
           mass * 9.81;
  };
  double lo = 0.0, hi = 0.2;
  for (int n = 0; n < 200; ++n) (excess(0.5 * (lo + hi)) > 0.0 ? hi : lo) = 0.5 * (lo + hi);
  const double w_ref = 0.5 * (lo + hi);
  std::printf("as printed: slip %.6g m/s (reference %.6g, n = 27, eps = %.6f); cell share %.6g\n",
              w_printed, w_ref, eps, w_share);
  EXPECT_NEAR(w_printed, w_ref, 0.01 * w_ref);
  EXPECT_GT(w_share, 5.0 * w_printed);
}

// The relaxed drag over a long interval (200 DEM steps of 10 us, x = c n dt / m of 4 to 5):
// a cluster moving at 0.1 m/s through still air, without gravity, ends the first interval
// with the slip of the exact solution of dv/dt = c n (u - v) / m, (v0 - u) e^-x, u the gas
// velocity it saw (tolerance 1e-4 of v0 - u: the force is stored as float). Held constant,
// F = c n (u - v) would have reversed the slip x - 1 times over (the control: x > 2).
TEST(CouplingDragReading, Eq5AsPrintedRelaxesToTheGasWithoutOvershoot) {
  coupling::CouplingSettings s;
  s.drag_reading = coupling::DragReading::eq5_as_printed;
  s.dem_steps_per_gas_step = 200;
  coupling::CoupledSystem sys(
      std::make_unique<DemSystem>(dem_config({0.06, 0.06, 0.12}, 0.0), Cluster::make(0.1)),
      still_air(), s);
  sys.step();  // couples: the gas step, then the force held over the interval
  const gas::Field eps = Cluster::void_fraction(sys.gas().grid());
  const ParticleStore& q = sys.dem().particles();
  const double dt = 200 * 1e-5;
  std::vector<double> u(q.size()), x(q.size()), v0(q.size(), 0.1);
  for (std::size_t i = 0; i < q.size(); ++i) {
    u[i] = seen_gas(sys, eps, 0, i);
    const double n = 1.0 - eps[sys.gas().grid().index(2, 2, 4)];
    const double cells =
        n * sys.gas().grid().cell_volume(2, 2, 4) / (3.141592653589793 / 6.0 * kD * kD * kD);
    x[i] = double(q.drag_coefficient[i]) * cells * dt * double(q.inv_mass[i]);
  }
  for (int n = 1; n < 200; ++n) sys.step();
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double expected = (v0[i] - u[i]) * std::exp(-x[i]);
    EXPECT_GT(x[i], 2.0);
    EXPECT_NEAR(q.vx[i] - u[i], expected, 1e-4 * (v0[i] - u[i])) << "particle " << i;
  }
  std::printf("x = %.4g: slip %.6g m/s after the interval, exact %.6g\n", x[0], q.vx[0] - u[0],
              (v0[0] - u[0]) * std::exp(-x[0]));
}

}  // namespace
}  // namespace pollen
