#pragma once
// The coupled CFD-DEM step (paper Eqs. 1-5): the DEM engine and the gas solver, exchanging
// the void fraction and the interphase force both ways.
//
// Time coupling (first order, drag semi-implicit in the gas, as CFDEMcoupling's Ksl
// treatment): every `dem_steps_per_gas_step` DEM steps, at the start of the interval,
//   1. the void fraction eps of every gas cell is deposited from the particles;
//   2. each particle's drag coefficient c_i = beta V_p / (1 - eps) (Eq. 5, model A form,
//      Ergun / Wen-Yu after Kawaguchi et al. 2000) is evaluated at its slip velocity and
//      deposited onto the gas faces through the stencil by which it sees the gas velocity:
//      K_f = sum c_i w_if / V and E_f = sum c_i w_if v_i / V (particle_deposit.hpp);
//   3. the gas advances one step of dt_gas = n dt_dem with eps and the source E_f - K_f u_f,
//      implicit in u: stable even where the gas's response time rho eps / K (12 us in a
//      fluidised bed of the paper's particles) is far below dt_gas;
//   4. the force F_i = c_i (u_g - v_i), with u_g after the gas step, plus optionally
//      -V_p grad p, is held constant over the next n DEM steps (with
//      DragReading::eq5_as_printed, c_i n relaxed over the interval instead of c_i).
// The drag the particles get and the source the gas got are the same linear map and its
// transpose: their totals are equal and opposite (to the float rounding of the stored F_i;
// not with DragReading::eq5_as_printed, whose particles get n times the gas's share).
// Both phases feel the same uniform body force of the accelerated frame. One-way coupling
// (CouplingMode::one_way) leaves the gas without the particles: step 1 and the deposit of 2
// are skipped.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kernels/coupling/coarse_grain.hpp"
#include "kernels/coupling/drag.hpp"
#include "src/coupling/diffusion_smoothing.hpp"
#include "src/coupling/gas_velocity_stencil.hpp"
#include "src/coupling/particle_deposit.hpp"
#include "src/coupling/turbulent_dispersion.hpp"
#include "src/dem/dem_system.hpp"
#include "src/gas/gas_solver.hpp"

namespace pollen::coupling {

/// Lift forces and the fluid torque (kernels/coupling/lift_and_spin.hpp, docs/near_wall.md),
/// each off by default (paper Eq. 1: the drag alone).
struct LiftSettings {
  bool saffman = false;  // shear lift, Saffman 1965 with Mei 1992
  bool magnus = false;   // rotational lift, Oesterle & Bui Dinh 1998
  bool torque = false;   // fluid torque, Dennis et al. 1980
  bool any() const { return saffman || magnus || torque; }
};

/// Which way the phases act on each other (coupling.mode, docs/coupling.md).
enum class CouplingMode {
  two_way,  // the gas sees the particles' void fraction and the drag's reaction (Eqs. 1-5)
  one_way,  // it does not: steps 1 and the deposit of 2 are left out, eps = 1 everywhere, so
            // the gas flows as without particles and each particle feels the drag of an
            // isolated one; a diagnostic of what the two-way coupling does, and a bound
  frozen,   // one way, and the gas is not stepped either: particles move through the flow
            // as it is (a prescribed or converged steady field)
};

/// Which reading of paper Eq. 5 gives the particles their drag (coupling.drag_reading,
/// kernels/coupling/drag_reading.hpp). The gas's source is the same in both.
enum class DragReading {
  cell_share,      // the cell's drag shared among its particles: c_i = beta V_p / (1 - eps)
  eq5_as_printed,  // each particle the whole cell's: beta dV = n c_i, held over the interval
                   // by relaxed_drag_coefficient (a reading of the paper, not physics)
};

struct CouplingSettings {
  CouplingMode mode = CouplingMode::two_way;
  DragReading drag_reading = DragReading::cell_share;
  VoidFractionMethod void_fraction = VoidFractionMethod::cell_counting;
  DiffusionSettings diffusion;  // bandwidth and pseudo-time steps of VoidFractionMethod::diffusion
  DispersionSettings dispersion;      // stochastic turbulent dispersion (turbulent_dispersion.hpp)
  LiftSettings lift;                  // lift forces and the fluid torque (lift_and_spin.hpp)
  bool wall_drag_correction = false;  // O'Neill 1968 near walls (kernels/coupling/wall_drag.hpp)
  GasVelocityAtParticle gas_velocity = GasVelocityAtParticle::cell;
  ErgunWenYuSwitch drag;                 // exponent 2.7 and switch at eps = 0.8 by default
  bool pressure_gradient_force = false;  // add -V_p grad p (buoyancy included) on particles
  int dem_steps_per_gas_step = 100;
  double min_void_fraction = 0.2;  // below: an error (the drag laws are not valid there)
  CoarseGrain coarse_grain;        // parcels: drag of alpha^3 real particles (coarse_grain.hpp)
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

  /// One DEM step, in stages: drop the particles that left, couple (at the start of each
  /// coupling interval: steps 1-4 above), the DEM step, count the particles leaving through
  /// the outlets.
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
  /// momentum given to the gas (sum over faces of (E_f - K_f u_f) V) [N]; equal and
  /// opposite (without the optional pressure-gradient force, whose reaction is in the gas's
  /// -eps grad p).
  std::array<double, 3> fluid_force_on_particles() const;
  std::array<double, 3> interphase_force_on_gas() const;

  /// Steps 1-4 of the scheme; done by step() when an interval starts.
  void couple();

  /// Wall-clock seconds spent in the coupling and gas steps (couple()) and in the DEM steps
  /// with the outlet scan, since construction.
  double coupling_seconds() const { return m_coupling_seconds; }
  double dem_seconds() const { return m_dem_seconds; }

  /// Particles that left but are still stored (removed at the next re-sort).
  std::uint64_t pending_removal() const { return m_pending; }
  /// Throws unless stored particles - pending = initial - counted out (nothing lost or
  /// invented); with `positions`, also runs the DEM's state scan (check_dem_state: every
  /// particle not leaving inside the box, overlaps within the bound), which throws BlowUp.
  /// Done at the start of every coupling interval, before the deposit.
  void check_particle_count(bool positions) const;

  /// The DEM's and the gas's state plus the outlet counts and the particles leaving: a
  /// system built from the same case and given this continues bit for bit, from any step.
  void save_state(BinaryWriter& out) const;
  void load_state(BinaryReader& in);

 private:
  bool two_way() const { return m_settings.mode == CouplingMode::two_way; }
  /// The lift forces of particle i (added to `force`) and its fluid torque's coefficient and
  /// target spin (stored), from the gas after the step; `slip` = u_seen - v.
  void add_lift_and_torque(std::size_t i, const double (&slip)[3], double (&force)[3]);
  const DiffusionSmoothing* smoothing() const { return m_smoothing ? &*m_smoothing : nullptr; }
  void drop_leaving_particles(bool interval_starts);
  void compute_drag_coefficients();
  /// Turbulent dispersion: the eddies of the interval and the offsets they give.
  void update_eddies();
  /// The wall correction's factors of every particle (kernels/coupling/wall_drag.hpp).
  void compute_wall_drag_factors();
  double drag_factor(int axis, std::size_t i) const {
    return m_settings.wall_drag_correction ? double(m_wall_drag[axis][i]) : 1.0;
  }
  const std::array<Column<float>, 3>* drag_factors() const {
    return m_settings.wall_drag_correction ? &m_wall_drag : nullptr;
  }
  /// The offset particle i sees on top of the gas velocity (0 without dispersion).
  double offset(int axis, std::size_t i) const {
    return m_dispersion ? double(m_offset[axis][i]) : 0.0;
  }
  const std::array<Column<float>, 3>* offsets() const { return m_dispersion ? &m_offset : nullptr; }
  void compute_fluid_forces();
  /// The diffusion method: the cell velocities (plain means of each cell's two faces)
  /// smoothed, what the particles see; and the drag deposited per cell, smoothed and handed
  /// to the faces (docs/near_wall.md).
  void smooth_seen_velocity();
  void deposit_smoothed_drag();
  /// The gas velocity component the particles read through stencil(): the face velocities,
  /// or the smoothed cell velocities of the diffusion method.
  const gas::Field& seen_velocity(int axis) const;
  /// The faces and weights through which particle i sees gas velocity component `axis`.
  ParticleVelocityStencil stencil() const;
  double void_fraction_at(std::size_t i) const;
  /// DragReading::eq5_as_printed: n of particle i's cell (drag_reading.hpp).
  double whole_cell_drag_factor(std::size_t i) const;
  void count_outflow();

  std::unique_ptr<DemSystem> m_dem;
  std::unique_ptr<gas::GasSolver> m_gas;
  CouplingSettings m_settings;
  ParticleDeposit m_deposit;
  WallLawFactors m_wall_law;  // scratch of the wall_law gas velocity, per coupling interval
  std::optional<DiffusionSmoothing> m_smoothing;  // the diffusion method's
  std::array<gas::Field, 3> m_seen_velocity;      // its smoothed cell velocities
  bool m_seen_velocity_current = false;           // they are of the gas as it is now
  std::optional<TurbulentDispersion> m_dispersion;
  std::array<Column<float>, 3> m_offset;     // its seen-velocity offsets of the interval
  std::array<Column<float>, 3> m_wall_drag;  // the drag's wall factor per axis, this interval
  Column<float> m_wall_torque;               // and the fluid torque's
  gas::Field m_void_fraction;
  std::uint64_t m_initial = 0;
  OutletCounts m_out;
  std::vector<std::uint8_t> m_leaving;
  std::uint64_t m_pending = 0;
  double m_coupling_seconds = 0.0, m_dem_seconds = 0.0;
  gas::StepReport m_last_gas;
};

}  // namespace pollen::coupling
