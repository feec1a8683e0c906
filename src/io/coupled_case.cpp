#include "src/io/coupled_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "kernels/geometry/sphere.hpp"
#include "src/coupling/coupling_interval.hpp"
#include "src/io/output_case.hpp"

namespace pollen::coupling {

namespace {

// An outlet narrower than a parcel lets none out: the particles' wall has a hole its centre
// can cross (docs/coupling.md), but the parcel's rim meets the wall around it first.
void check_parcels_fit_the_gas(CaseFile& f, const CoupledCase& c) {
  const double d = c.dem.layer.diameter;
  for (const auto& p : c.gas.boundaries.patches) {
    if (p.kind != gas::PatchKind::outlet) continue;
    for (int t = 0; t < 2; ++t)
      if (p.hi[t] - p.lo[t] < d)
        f.fail("patches." + p.name + ".size",
               fmt::format("the outlet is {:.4g} mm wide along {}, less than a parcel's diameter "
                           "({:.4g} mm): no particle could leave through it",
                           1e3 * (p.hi[t] - p.lo[t]), "xyz"[gas::tangential_axes(p.face)[t]],
                           1e3 * d));
  }
}

// Both void-fraction schemes put a parcel's volume within one cell width of its centre (cell
// counting in its cell, cloud-in-cell in the eight cells whose centres surround it, all of it
// in one when it sits on a cell centre): a parcel wider than a cell, whose volume is then more
// than half the cell's, lets a cell hold more solid than its own volume.
void check_void_fraction_scheme(CaseFile& f, const CoupledCase& c, VoidFractionMethod method) {
  const double d = c.dem.layer.diameter;
  const auto& g = c.gas.grid;
  double h = HUGE_VAL;
  int axis = 0;
  for (int a = 0; a < 3; ++a)
    if (g.smallest_spacing(a) < h) h = g.smallest_spacing(a), axis = a;
  if (d > h)
    f.fail("coupling.void_fraction",
           fmt::format(
               "parcels of {:.4g} mm are wider than the smallest gas cell ({:.4g} mm "
               "along {}), which {} cannot represent: use fewer cells (grid.cells) or a "
               "smaller particles.coarse_grain",
               1e3 * d, 1e3 * h, "xyz"[axis],
               method == VoidFractionMethod::cell_counting ? "cell counting" : "cloud-in-cell"));
}

// coupling.diffusion_bandwidth b [m] and coupling.diffusion_steps N of the diffusion method
// (src/coupling/diffusion_smoothing.hpp): b is required there (no default length suits every
// grid). With another method they are not used, but accepted (a sweep may switch the method
// while keeping them) and checked all the same. A kernel narrower than the parcels would
// leave the cell-counting spikes the smoothing is for: b >= the parcel diameter.
void read_diffusion_smoothing(CaseFile& f, const CoupledCase& c, CouplingSettings& s) {
  const bool diffusion = s.void_fraction == VoidFractionMethod::diffusion;
  const double d = c.dem.layer.diameter;
  if (!diffusion) {  // checked where given, not used
    if (f.has("coupling.diffusion_bandwidth"))
      f.number("coupling.diffusion_bandwidth", std::nullopt, d, 1.0);
    if (f.has("coupling.diffusion_steps")) f.integer("coupling.diffusion_steps", 2, 1, 1000);
    return;
  }
  if (!f.has("coupling.diffusion_bandwidth"))
    f.fail("coupling.diffusion_bandwidth",
           "is required with coupling.void_fraction = \"diffusion\": the smoothing length b "
           "in metres (the kernel's variance per axis is b^2 / 2), e.g. 0.004");
  s.diffusion.bandwidth = f.number("coupling.diffusion_bandwidth", std::nullopt, d, 1.0);
  // Default: N = max(2, ceil((b / h)^2 / 2)), h the smallest cell. The kernel's error against
  // the Gaussian has a time part falling as 1 / N and a grid part set by b / h (1.6 % at
  // b / h = 8 and N = 32; 15 % at b / h = 1 for any N: docs/near_wall.md), so N grows with
  // (b / h)^2 only as far as the grid can use it; the cost is N solves per axis and field.
  double h = HUGE_VAL;
  for (int a = 0; a < 3; ++a) h = std::min(h, c.gas.grid.smallest_spacing(a));
  const double ratio = s.diffusion.bandwidth / h;
  const auto automatic = std::max<std::int64_t>(2, std::llround(std::ceil(0.5 * ratio * ratio)));
  s.diffusion.steps = static_cast<int>(
      f.integer("coupling.diffusion_steps", std::min<std::int64_t>(automatic, 1000), 1, 1000));
}

// coupling.dispersion and its options (src/coupling/turbulent_dispersion.hpp): the eddies
// come from k and epsilon, so a laminar gas has none to give. With the model off the options
// are not used, but accepted (a sweep may switch the model while keeping them) and checked.
void read_dispersion(CaseFile& f, const CoupledCase& c, CouplingSettings& s) {
  DispersionSettings& d = s.dispersion;
  d.model = f.choice<DispersionModel>(
      "coupling.dispersion", "off",
      {{"off", DispersionModel::off}, {"eddy_interaction", DispersionModel::eddy_interaction}});
  const char* keys[] = {"coupling.dispersion_drift_correction", "coupling.dispersion_wall_damping",
                        "coupling.dispersion_seed"};
  if (d.model != DispersionModel::off &&
      c.gas.settings.turbulence != gas::TurbulenceModel::k_epsilon)
    f.fail("coupling.dispersion",
           "the eddy-interaction model draws its eddies from k and epsilon: it needs "
           "gas.turbulence = \"k-epsilon\"");
  d.drift_correction = f.boolean(keys[0], d.drift_correction);
  d.wall_damping = f.boolean(keys[1], d.wall_damping);
  d.seed = static_cast<std::uint64_t>(f.integer(keys[2], 1, 0, INT64_MAX));
}

}  // namespace

bool is_coupled_case(const CaseFile& file) {
  return file.has("grid") && file.has("particles");
}

CoupledCase read_coupled_case(CaseFile& f) {
  CoupledCase c;
  c.dem = read_dem_case(f);
  c.gas = gas::read_gas_case(f);
  // One box for both phases: the gas grid spans [0, grid.size], so must the particles' box.
  for (int a = 0; a < 3; ++a) {
    if (c.dem.config.box.lo[a] != 0.0)
      f.fail("box.lo", "a coupled case's box starts at the origin, like the gas grid");
    if (std::abs(c.dem.config.box.hi[a] - c.gas.grid.size[a]) > 1e-12 * c.gas.grid.size[a])
      f.fail("box.hi", fmt::format("must equal grid.size ({}, {}, {})", c.gas.grid.size[0],
                                   c.gas.grid.size[1], c.gas.grid.size[2]));
  }
  // Outlets are holes in the particles' walls too (docs/case.md: particles leave only there).
  for (const auto& p : c.gas.boundaries.patches)
    if (p.kind == gas::PatchKind::outlet)
      c.dem.config.box.openings.push_back({static_cast<unsigned>(p.face), p.lo, p.hi});
  check_parcels_fit_the_gas(f, c);
  CouplingSettings& s = c.coupling;
  s.coarse_grain = c.dem.coarse_grain;
  // Two-way (the paper's Eqs. 1-5) or one-way: the gas without the particles (a diagnostic).
  s.mode = f.choice<CouplingMode>("coupling.mode", "two_way",
                                  {{"two_way", CouplingMode::two_way},
                                   {"one_way", CouplingMode::one_way},
                                   {"frozen", CouplingMode::frozen}});
  // Paper Eq. 5 shared among the cell's particles (the default) or as printed, the whole
  // cell's drag on each (kernels/coupling/drag_reading.hpp): a reading for the study of
  // docs/fidelity.md. As printed it needs the cell's particle count, which only two-way
  // coupling counts (one-way keeps eps = 1, n = 0).
  s.drag_reading = f.choice<DragReading>(
      "coupling.drag_reading", "cell_share",
      {{"cell_share", DragReading::cell_share}, {"eq5_as_printed", DragReading::eq5_as_printed}});
  if (s.drag_reading == DragReading::eq5_as_printed && s.mode != CouplingMode::two_way)
    f.fail("coupling.drag_reading",
           "\"eq5_as_printed\" takes n, the particles of each cell, from the void fraction, "
           "which only coupling.mode = \"two_way\" counts");
  s.void_fraction =
      f.choice<VoidFractionMethod>("coupling.void_fraction", "cell_counting",
                                   {{"cell_counting", VoidFractionMethod::cell_counting},
                                    {"smoothed", VoidFractionMethod::smoothed},
                                    {"diffusion", VoidFractionMethod::diffusion}});
  read_diffusion_smoothing(f, c, s);
  if (s.void_fraction != VoidFractionMethod::diffusion)
    check_void_fraction_scheme(f, c, s.void_fraction);
  // The gas velocity a particle sees: its cell's (u_i of paper Eq. 5, the default), or
  // interpolated to its centre, or interpolated with the law of the wall between a wall and
  // the first cell centre. Near the floor they differ most: interpolation goes to zero at
  // the wall linearly, the wall law as the wall function's profile, the cell value is that of
  // the cell centre 2 mm up.
  s.gas_velocity =
      f.choice<GasVelocityAtParticle>("coupling.gas_velocity", "cell",
                                      {{"cell", GasVelocityAtParticle::cell},
                                       {"interpolated", GasVelocityAtParticle::interpolated},
                                       {"wall_law", GasVelocityAtParticle::wall_law}});
  if (s.void_fraction == VoidFractionMethod::diffusion &&
      s.gas_velocity != GasVelocityAtParticle::cell)
    f.fail("coupling.gas_velocity",
           "with coupling.void_fraction = \"diffusion\" the particles see the smoothed cell "
           "velocity (the transpose of the smoothed deposit): leave coupling.gas_velocity at "
           "\"cell\"");
  read_dispersion(f, c, s);
  // Lift and spin (docs/near_wall.md), off by default: paper Eq. 1 has the drag alone.
  s.lift.saffman = f.boolean("coupling.saffman_lift", false);
  s.lift.magnus = f.boolean("coupling.magnus_lift", false);
  s.lift.torque = f.boolean("coupling.fluid_torque", false);
  // O'Neill's drag and torque next to a wall (kernels/coupling/wall_drag.hpp), off by default.
  s.wall_drag_correction = f.boolean("coupling.wall_drag_correction", false);
  s.drag.n = f.number("coupling.wen_yu_exponent", s.drag.n, 1.0, 5.0);
  s.drag.eps_switch = f.number("coupling.ergun_switch", s.drag.eps_switch, 0.0, 1.0);
  s.pressure_gradient_force =
      f.boolean("coupling.pressure_gradient_force", s.pressure_gradient_force);
  s.min_void_fraction = f.number("coupling.min_void_fraction", s.min_void_fraction, 0.0, 1.0);

  // DEM steps per gas step: given, or 0 = chosen from the gas's Courant number and the
  // particles' response time (coupling_interval.hpp).
  const auto n = f.integer("coupling.dem_steps_per_gas_step", 0, 0, 100000000);
  s.dem_steps_per_gas_step =
      n > 0
          ? static_cast<int>(n)
          : dem_steps_per_gas_step(c.gas.boundaries, c.gas.grid, c.dem.layer.density,
                                   c.dem.real_diameter, c.gas.settings.viscosity, c.dem.config.dt);

  c.initial_gas = f.choice<InitialGas>("coupling.initial_gas", "established",
                                       {{"established", InitialGas::established},
                                        {"at_rest", InitialGas::at_rest},
                                        {"from_run", InitialGas::from_run}});
  if (c.initial_gas == InitialGas::from_run)
    c.initial_gas_run = f.string("coupling.initial_gas_run");
  if (c.initial_gas == InitialGas::established) {
    // The steady iterations, and the time steps that take over when they stall
    // (establish_flow.hpp); by default steps of the coupled run's own gas step.
    gas::EstablishSettings& e = c.establish;
    e.max_iterations = c.gas.max_iterations;
    e.stall_iterations = static_cast<int>(
        f.integer("gas.establish.stall_iterations", e.stall_iterations, 1, 100000000));
    // Each default lies in its key's range whatever the case (a default outside would refuse
    // a key the file never gave): the window holds a step at least, the time ten windows.
    const double dt_gas = s.dem_steps_per_gas_step * c.dem.config.dt;
    e.dt = f.number("gas.establish.dt", std::clamp(dt_gas, 1e-9, 10.0), 1e-9, 10.0);
    e.window = f.number("gas.establish.window", std::max(e.window, e.dt), e.dt, 1e3);
    e.tolerance = f.number("gas.establish.tolerance", e.tolerance, 1e-9, 1.0);
    e.max_time =
        f.number("gas.establish.max_time", std::max(e.max_time, 10.0 * e.window), e.window, 1e4);
  }
  c.runout_interval = f.number("output.runout_interval", 0.1, 1e-9, 1e9);
  // Checkpoints (restart): every 0.1 s of simulated time by default, and at the end.
  c.checkpoint_interval = f.number("output.checkpoint_interval", 0.1, 0.0, 1e9);
  c.output = output::read_output_spec(f, c.gas.grid);
  // A text table of every particle is about 140 B per particle (3.7 GB at full scale): by
  // default only for runs of up to a million particles.
  const auto& l = c.dem.layer;
  const double layer_volume = (l.hi[0] - l.lo[0]) * (l.hi[1] - l.lo[1]) * (l.hi[2] - l.lo[2]);
  const double expected = l.solid_fraction * layer_volume / sphere_volume_from_diameter(l.diameter);
  c.particles_csv = f.boolean("output.particles_csv", expected <= 1e6);
  return c;
}

std::string established_gas_key(const CaseFile& resolved, const CoupledCase& c) {
  return gas::gas_state_key(resolved, c.gas.settings) + "\n# established by\n" +
         resolved.resolved_tables({"gas"}, {});
}

}  // namespace pollen::coupling
