#pragma once
// The coupled CFD-DEM step (paper Eqs. 1-5): the DEM engine and the gas solver, exchanging
// the void fraction and the interphase force both ways.
//
// Time coupling (explicit, first order; the scheme of CFDEMcoupling and of most unresolved
// CFD-DEM codes): every `dem_steps_per_gas_step` DEM steps, at the start of the interval,
//   1. the void fraction eps of every gas cell is deposited from the particles;
//   2. the fluid force on every particle, F_i = beta V_p / (1 - eps) (u_g - v_i) (Eq. 5 in
//      model A form, Ergun / Wen-Yu after Kawaguchi et al. 2000; u_g and eps interpolated to
//      the particle), is computed and then held constant over the interval;
//   3. the gas advances one step of dt_gas = n dt_dem with eps and the source -sum F_i / V
//      of the particles in each cell (so the momentum exchange balances to round-off);
//   4. the DEM advances n steps with F_i added to the contact forces.
// Both phases feel the same uniform body force of the accelerated frame.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "kernels/coupling/drag.hpp"
#include "src/coupling/particle_deposit.hpp"
#include "src/dem/dem_system.hpp"
#include "src/gas/gas_solver.hpp"

namespace pollen::coupling {

enum class GasVelocityAtParticle {
  cell,          // the velocity of the particle's cell, u_i of paper Eq. 5 (the default)
  interpolated,  // trilinear from the staggered faces (goes to zero towards a wall)
};

struct CouplingSettings {
  VoidFractionMethod void_fraction = VoidFractionMethod::cell_counting;
  GasVelocityAtParticle gas_velocity = GasVelocityAtParticle::cell;
  ErgunWenYuSwitch drag;                 // exponent 2.7 and switch at eps = 0.8 by default
  bool pressure_gradient_force = false;  // add -V_p grad p (buoyancy included) on particles
  int dem_steps_per_gas_step = 100;
  double min_void_fraction = 0.2;  // below: an error (the drag laws are not valid there)
};

/// Counts of particles that left through each outlet patch.
struct OutletCounts {
  std::vector<std::string> names;
  std::vector<std::uint64_t> counts;
  std::uint64_t total() const {
    std::uint64_t t = 0;
    for (auto c : counts) t += c;
    return t;
  }
};

class CoupledSystem {
 public:
  CoupledSystem(std::unique_ptr<DemSystem> dem, std::unique_ptr<gas::GasSolver> gas,
                const CouplingSettings& settings);

  /// One DEM step (and, at the start of each coupling interval, the gas step).
  void step();

  DemSystem& dem() { return *m_dem; }
  const DemSystem& dem() const { return *m_dem; }
  gas::GasSolver& gas() { return *m_gas; }
  const gas::GasSolver& gas() const { return *m_gas; }
  const CouplingSettings& settings() const { return m_settings; }
  double time() const { return m_dem->time(); }
  std::uint64_t initial_particles() const { return m_initial; }
  /// Particles inside the box now (those marked as gone are not counted).
  std::uint64_t inside() const { return m_initial - m_out.total(); }
  const OutletCounts& outlet_counts() const { return m_out; }
  /// The last gas step's report.
  const gas::StepReport& last_gas_step() const { return m_last_gas; }

  /// Momentum given to the particles by the fluid in the last coupling (sum of F_i) and
  /// momentum given to the gas (sum over cells of source x V) [N]; equal and opposite.
  std::array<double, 3> fluid_force_on_particles() const;
  std::array<double, 3> interphase_force_on_gas() const;

  /// Steps 1-3 of the scheme; done by step() when an interval starts.
  void couple();

  /// Wall-clock seconds spent in the coupling and gas steps (couple()) and in the DEM steps
  /// with the outlet scan, since construction.
  double coupling_seconds() const { return m_coupling_seconds; }
  double dem_seconds() const { return m_dem_seconds; }

  /// Particles that left but are still stored (removed at the next re-sort).
  std::uint64_t pending_removal() const { return m_pending; }
  /// Throws unless stored particles - pending = initial - counted out (nothing lost or
  /// invented); with `positions`, also unless every stored particle not leaving is inside
  /// the box (nothing escaped through a wall).
  void check_particle_count(bool positions) const;

 private:
  void compute_fluid_forces();
  void remove_particles_through_outlets();

  std::unique_ptr<DemSystem> m_dem;
  std::unique_ptr<gas::GasSolver> m_gas;
  CouplingSettings m_settings;
  ParticleDeposit m_deposit;
  gas::Field m_void_fraction;
  std::uint64_t m_initial = 0;
  OutletCounts m_out;
  std::vector<std::uint8_t> m_leaving;
  std::uint64_t m_pending = 0;
  double m_coupling_seconds = 0.0, m_dem_seconds = 0.0;
  gas::StepReport m_last_gas;
};

}  // namespace pollen::coupling
