#include "src/io/gas_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "kernels/gas/sor_omega.hpp"
#include "src/gas/graded_axis.hpp"
#include "src/io/boundaries_case.hpp"
#include "src/io/probes_case.hpp"

namespace pollen::gas {

namespace {

constexpr int kMaxCellsPerAxis = 2048;
constexpr std::size_t kMaxCells = std::size_t(1) << 24;
constexpr double kMaxSorOmega = 1.99;

Grid read_grid(CaseFile& f) {
  Grid g;
  // A gas-only run holds about 800 bytes per cell (1.74 GB at 128^3), so 2^24 cells are some
  // 13 GB; 2048 per axis bounds the boundary openings (per face cell) that checking a case
  // builds: at most 0.5 GB, for 2048 x 2048 x 4.
  const auto cells = f.numbers("grid.cells", 3);
  for (int a = 0; a < 3; ++a) {
    if (cells[a] < 1 || cells[a] != std::floor(cells[a]) || cells[a] > kMaxCellsPerAxis)
      f.fail("grid.cells",
             fmt::format("expected three whole numbers of cells in [1, {}]", kMaxCellsPerAxis));
    g.cells[a] = static_cast<int>(cells[a]);
  }
  if (g.interior_cells() > kMaxCells)
    f.fail("grid.cells", fmt::format("{} cells in all, more than the {} this solver takes",
                                     g.interior_cells(), kMaxCells));
  const auto size = f.numbers("grid.size", 3);
  for (int a = 0; a < 3; ++a) {
    if (!(size[a] > 0.0)) f.fail("grid.size", "box edge lengths must be positive [m]");
    g.size[a] = size[a];
  }
  // [grid.grading.x|y|z]: cells graded towards that axis's walls (src/gas/graded_axis.hpp);
  // grid.cells then sets the spacing away from the walls.
  for (int a = 0; a < 3; ++a) {
    const std::string table = std::string("grid.grading.") + "xyz"[a];
    if (!f.has(table)) continue;
    const double h_core = g.size[a] / g.cells[a];
    AxisGrading grading;
    grading.first_cell = f.number(table + ".first_cell", std::nullopt, 0.0, 1e308);
    if (!(grading.first_cell > 0.0 && grading.first_cell < h_core))
      f.fail(table + ".first_cell",
             fmt::format("must lie in (0, {}) m, below the spacing grid.size / grid.cells of "
                         "the cells it grades towards",
                         h_core));
    // Face coordinates are doubles up to the box size: a cell much thinner than that keeps
    // its width only to ulp(size) (next to the far wall, none at all).
    if (grading.first_cell < 1e-9 * g.size[a])
      f.fail(table + ".first_cell",
             fmt::format("{} m is below 1e-9 of the box edge ({} m): such a cell's width would "
                         "be lost to round-off in its face coordinates",
                         grading.first_cell, g.size[a]));
    grading.growth = f.number(table + ".growth", 1.2, 1.0, 2.0);
    if (!(grading.growth > 1.0))
      f.fail(table + ".growth", "must exceed 1 (the ratio of neighbouring cells), at most 2");
    const std::string walls = f.choice<std::string>(
        table + ".walls", "both", {{"both", "both"}, {"min", "min"}, {"max", "max"}});
    grading.at_min = walls != "max";
    grading.at_max = walls != "min";
    g.set_faces(a, graded_faces(g.size[a], g.cells[a], grading));
    const int n = g.cells[a];
    if (n > kMaxCellsPerAxis)
      f.fail(table + ".first_cell", fmt::format("grades axis {} into {} cells, more than the {} "
                                                "this solver takes along an axis",
                                                "xyz"[a], n, kMaxCellsPerAxis));
  }
  if (g.interior_cells() > kMaxCells)
    f.fail("grid.grading", fmt::format("{} cells in all, more than the {} this solver takes",
                                       g.interior_cells(), kMaxCells));
  return g;
}

SorSettings read_sor(CaseFile& f, const std::string& prefix, const SorSettings& d) {
  SorSettings s;
  s.omega = f.number(prefix + "omega", d.omega, 0.01, kMaxSorOmega);
  s.relative_tolerance = f.number(prefix + "tolerance", d.relative_tolerance, 0.0, 1.0);
  s.max_iterations =
      static_cast<int>(f.integer(prefix + "max_iterations", d.max_iterations, 1, 10000000));
  s.check_every = d.check_every;
  return s;
}

}  // namespace

// Constant (body.frame_acceleration), or piecewise linear in time
// ([body.frame_acceleration_schedule] t = [...] with x, y, z lists of the same length, each
// defaulting to zeros), constant beyond its ends.
VectorSchedule read_frame_acceleration(CaseFile& f) {
  VectorSchedule s;
  const std::string key = "body.frame_acceleration_schedule";
  if (!f.has(key)) {
    s.t = {0.0};
    s.value = {f.vec3("body.frame_acceleration", std::array<double, 3>{})};
    return s;
  }
  if (f.has("body.frame_acceleration"))
    f.fail("body.frame_acceleration", "give either a constant or " + key + ", not both");
  const std::size_t n = f.array_length(key + ".t");
  if (n < 1) f.fail(key + ".t", "expected a non-empty array of times [s]");
  s.t = f.numbers(key + ".t", n);
  for (std::size_t i = 1; i < n; ++i)
    if (!(s.t[i] > s.t[i - 1])) f.fail(key + ".t", "times must increase strictly");
  s.value.assign(n, {0.0, 0.0, 0.0});
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const auto v = f.numbers(key + "." + names[a], n, std::vector<double>(n, 0.0));
    for (std::size_t i = 0; i < n; ++i) s.value[i][a] = v[i];
  }
  return s;
}

GasCase read_gas_case(CaseFile& f) {
  GasCase c;
  c.grid = read_grid(f);
  GasSettings& s = c.settings;
  const GasSettings d;
  s.density = f.number("gas.density", d.density, 1e-6, 1e6);
  s.viscosity = f.number("gas.viscosity", d.viscosity, 1e-12, 1e6);
  s.turbulence = f.choice<TurbulenceModel>(
      "gas.turbulence", "k-epsilon",
      {{"k-epsilon", TurbulenceModel::k_epsilon}, {"laminar", TurbulenceModel::laminar}});
  // The stagnation-point limiter of k's production (kernels/gas/k_epsilon.hpp): where a jet
  // impinges, standard k-epsilon overpredicts k, which drives the turbulent dispersion.
  s.kato_launder = f.boolean("gas.kato_launder", d.kato_launder);
  // The wall treatment of k-epsilon (kernels/gas/two_layer.hpp): "standard" wall functions
  // for first cells in the log layer, "two_layer" for any first-cell height (graded cells).
  s.wall_treatment = f.choice<WallTreatment>(
      "gas.wall_treatment", "standard",
      {{"standard", WallTreatment::standard}, {"two_layer", WallTreatment::two_layer}});
  if (s.wall_treatment != WallTreatment::standard && s.turbulence != TurbulenceModel::k_epsilon)
    f.fail("gas.wall_treatment", "is a k-epsilon option: gas.turbulence is \"laminar\"");
  if (s.kato_launder && s.turbulence != TurbulenceModel::k_epsilon)
    f.fail("gas.kato_launder", "is a k-epsilon option: gas.turbulence is \"laminar\"");
  s.gravity = f.vec3("body.gravity", std::array<double, 3>{0.0, 0.0, -9.8});
  s.frame_acceleration = read_frame_acceleration(f);

  // "ambient": the outlets vent to still air in the lab; "box_frame": to an ambient that
  // shares the box's body force.
  s.outlet_in_box_frame =
      f.choice<bool>("gas.outlet_pressure", "ambient", {{"ambient", false}, {"box_frame", true}});
  c.mode = f.choice<RunMode>("gas.mode", "steady",
                             {{"steady", RunMode::steady}, {"transient", RunMode::transient}});
  // Read in both modes, so that --set gas.mode="transient" works on a steady case file.
  c.max_iterations =
      static_cast<int>(f.integer("gas.max_iterations", c.max_iterations, 1, 100000000));
  if (c.mode == RunMode::transient) {
    c.dt = f.number("gas.dt", std::nullopt, 1e-12, 1e6);
    c.end_time = f.number("gas.end_time", std::nullopt, 0.0, 1e9);
    c.output_interval = f.number("gas.output_interval", 0.0, 0.0, 1e9);
  }
  c.verbosity = static_cast<int>(f.integer("gas.verbosity", 1, 0, 2));

  // Numerics.
  s.central_blend = f.number("gas.solver.central_blend", d.central_blend, 0.0, 1.0);
  s.simplec = f.choice<bool>("gas.solver.algorithm", d.simplec ? "SIMPLEC" : "SIMPLE",
                             {{"SIMPLE", false}, {"SIMPLEC", true}});
  s.relax_velocity = f.number("gas.solver.relax_velocity", d.relax_velocity, 0.01, 1.0);
  s.relax_pressure = f.number("gas.solver.relax_pressure", d.relax_pressure, 0.01, 1.0);
  s.relax_turbulence = f.number("gas.solver.relax_turbulence", d.relax_turbulence, 0.01, 1.0);
  s.tolerance = f.number("gas.solver.tolerance", d.tolerance, 0.0, 1.0);
  s.max_outer_iterations = static_cast<int>(
      f.integer("gas.solver.max_outer_iterations", d.max_outer_iterations, 1, 100000));
  // Pressure SOR: by default the optimum of the model problem for the largest cell count,
  // within the range the key allows (the optimum passes 1.99 beyond 625 cells).
  SorSettings pressure = d.pressure_sor;
  pressure.omega =
      std::min(optimal_sor_omega(std::max({c.grid.nx(), c.grid.ny(), c.grid.nz()})), kMaxSorOmega);
  s.pressure_sor = read_sor(f, "gas.solver.pressure_", pressure);
  s.momentum_sor = read_sor(f, "gas.solver.momentum_", d.momentum_sor);

  c.boundaries = read_boundaries(f, c.grid);
  c.probes = read_probes(f, c.grid);
  return c;
}

std::string gas_state_key(const CaseFile& resolved, const GasSettings& settings) {
  return resolved.resolved_tables(
             {"grid", "body", "walls", "patches", "gas"},
             {"gas.max_iterations", "gas.mode", "gas.verbosity", "gas.dt", "gas.end_time",
              "gas.output_interval", "gas.solver", "gas.establish"}) +
         fmt::format("\ncentral_blend = {}\n", settings.central_blend);
}

}  // namespace pollen::gas
