#pragma once
#include "src/dem/dem_system.hpp"

namespace pollen {

struct EnergyBudget {
  double kinetic = 0.0;        // translational + rotational [J]
  double elastic = 0.0;        // normal and tangential springs, each contact once [J]
  double gravitational = 0.0;  // -m g_body . x [J]
  double total() const { return kinetic + elastic + gravitational; }
};

/// Energy at step n. Call between compute_forces() and integrate(): positions are x^n, the
/// stored velocities v^{n-1/2}, and the forces F^n, so that v^n = v^{n-1/2} + dt/2 a^n.
EnergyBudget energy_budget(const DemSystem& dem);

}  // namespace pollen
