// GasSolver: the outer iteration (momentum, outlet velocities, pressure correction, ghosts,
// k-epsilon, eddy viscosity) and the steps built from it, transient and steady.
#include <algorithm>

#include "kernels/gas/k_epsilon.hpp"
#include "src/gas/cell_loops.hpp"
#include "src/gas/gas_solver.hpp"

namespace pollen::gas {

void GasSolver::update_eddy_viscosity() {
  if (m_settings.turbulence != TurbulenceModel::k_epsilon) {
    std::fill(m_f.nu_t.begin(), m_f.nu_t.end(), 0.0);
    return;
  }
  m_k_epsilon.update_eddy_viscosity(m_grid, m_settings, m_f);
}

StepReport GasSolver::outer_iteration(double dt) {
  StepReport rep;
  Residuals& res = rep.residuals;
  compute_mass_fluxes();
  for (int a = 0; a < 3; ++a) {
    assemble_momentum(a, dt);
    SevenPointSystem& sys = m_momentum[a];
    Field& u = m_f.velocity(a);
    // Normalised momentum residual before the solve (Fluent-style scaled residual).
    res.momentum[a] = scaled_residual(m_grid, sys, u);
    solve_red_black_sor(m_grid, sys, u, m_settings.momentum_sor);
  }
  update_outlet_velocities();
  compute_mass_fluxes();
  res.continuity = solve_pressure_correction(dt, res.pressure_sweeps);
  update_ghosts();
  if (m_settings.turbulence == TurbulenceModel::k_epsilon) {
    compute_mass_fluxes();
    const KEpsilonResiduals r =
        m_k_epsilon.update(m_grid, m_settings, m_bc, m_f, m_old, m_mass_flux, dt);
    res.k = r.k;
    res.epsilon = r.epsilon;
    update_eddy_viscosity();
    update_ghosts();
  }
  rep.converged =
      res.max(m_settings.turbulence == TurbulenceModel::k_epsilon) < m_settings.tolerance;
  m_last = res;
  return rep;
}

void GasSolver::initialise_void_fraction(const Field& void_fraction) {
  m_f.void_fraction = void_fraction;
  update_ghosts();
  m_old.void_fraction = m_f.void_fraction;
}

StepReport GasSolver::step(double dt, const Field* void_fraction) {
  m_old = m_f;
  if (void_fraction) {
    m_f.void_fraction = *void_fraction;
    update_ghosts();
  }
  StepReport rep;
  for (int it = 1; it <= m_settings.max_outer_iterations; ++it) {
    rep = outer_iteration(dt);
    rep.outer_iterations = it;
    if (rep.converged) break;
  }
  m_time += dt;
  ++m_steps;
  check_finite();
  return rep;
}

StepReport GasSolver::iterate_steady() {
  StepReport rep = outer_iteration(0.0);
  rep.outer_iterations = 1;
  ++m_steps;
  check_finite();
  return rep;
}

}  // namespace pollen::gas
