#include "src/coupling/coupling_interval.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/coupling/coupling_interval.hpp"

namespace pollen::coupling {

int dem_steps_per_gas_step(const gas::Boundaries& boundaries, const gas::Grid& grid,
                           double particle_density, double diameter, double viscosity,
                           double dem_dt) {
  double u_ref = 1e-3;
  for (const auto& p : boundaries.patches) u_ref = std::max(u_ref, p.speed);
  // Outlets: the mean outflow speed is inflow / outlet area.
  double q = 0.0, outlet_area = 0.0;
  for (const auto& p : boundaries.patches) {
    const double area = (p.hi[0] - p.lo[0]) * (p.hi[1] - p.lo[1]);
    if (p.kind == gas::PatchKind::inlet) q += p.speed * area;
    if (p.kind == gas::PatchKind::outlet) outlet_area += area;
  }
  if (outlet_area > 0.0) u_ref = std::max(u_ref, q / outlet_area);
  // The smallest cell of any axis (a graded axis's wall cell): the gas CFL number is then
  // bounded everywhere, the jet's speed taken as if it reached that cell.
  const double h =
      std::min({grid.smallest_spacing(0), grid.smallest_spacing(1), grid.smallest_spacing(2)});
  const double tau_p = stokes_response_time(particle_density, diameter, viscosity);
  const double dt_gas = coupling_interval(h, u_ref, tau_p);
  // At least one step; at most the 1e8 that coupling.dem_steps_per_gas_step may be given
  // (a far-off case must not overflow the int).
  const double steps = std::floor(dt_gas / dem_dt);
  if (!(steps >= 1.0)) return 1;
  return static_cast<int>(std::min(steps, 1e8));
}

}  // namespace pollen::coupling
