#pragma once
// The gas solver: transient (implicit Euler) or steady volume-averaged incompressible
// Navier-Stokes on the MAC grid (paper Eqs. 3-4, volume-averaged after Anderson & Jackson 1967):
//   d(eps rho)/dt + div(eps rho u) = 0
//   d(eps rho u)/dt + div(eps rho u u) = -eps grad p + div(eps (mu + mu_e) grad u)
//                                       + eps rho (g - a_frame) + f_interphase
// coupled by SIMPLE (Patankar & Spalding 1972) with the pressure correction solved by red-black
// SOR; k-epsilon (Launder & Spalding 1974) with standard wall functions for mu_e.
// Neglected: the transposed part of the viscous stress, div(eps mu_e (grad u)^T), which
// vanishes for uniform viscosity and void fraction.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "src/gas/boundaries.hpp"
#include "src/gas/fields.hpp"
#include "src/gas/gas_settings.hpp"
#include "src/gas/k_epsilon.hpp"
#include "src/gas/pressure_solver.hpp"
#include "src/util/binary_io.hpp"

namespace pollen::gas {

struct Residuals {
  double continuity = 0.0;           // sum |mass imbalance| / reference mass flow
  std::array<double, 3> momentum{};  // sum |r| / sum |a_p u| per component
  double k = 0.0, epsilon = 0.0;
  int pressure_sweeps = 0;
  double max(bool with_turbulence) const;
};

struct StepReport {
  int outer_iterations = 0;
  bool converged = false;
  Residuals residuals;
};

/// The two directions of the flow through a patch [m^3/s]: out of the box and back into it
/// (an outlet's zero-gradient velocity lets gas return where the flow next to it points
/// inwards), with the patch area that carries the inflow [m^2].
struct PatchFlowParts {
  double outflow = 0.0, backflow = 0.0;
  double backflow_area = 0.0, area = 0.0;
};

class GasNotConverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GasSolver {
 public:
  GasSolver(const Grid& grid, const GasSettings& settings, Boundaries boundaries);

  const Grid& grid() const { return m_grid; }
  const GasSettings& settings() const { return m_settings; }
  const Boundaries& boundaries() const { return m_bc; }
  GasFields& fields() { return m_f; }
  const GasFields& fields() const { return m_f; }
  double time() const { return m_time; }
  std::int64_t steps() const { return m_steps; }

  /// Sets eps at the current and the previous time level (no d(eps)/dt from it): for
  /// particles that are there from the start.
  void initialise_void_fraction(const Field& void_fraction);

  /// Ghost void fractions: equal to the interior (walls, outlets) except on inlets, where
  /// the face value is 1: the gas arriving carries no particles, so an inlet's speed is the
  /// superficial velocity whatever the particles next to it. Applied to the gas's own eps by
  /// every ghost update; the coupling applies it to the eps it deposits.
  void set_void_fraction_ghosts(Field& eps) const;

  /// One implicit time step of size dt: SIMPLE outer iterations until every residual is
  /// below the tolerance (or max_outer_iterations). Throws GasNotConverged naming the field,
  /// cell and step if a field turns non-finite. `void_fraction`, if given, becomes eps at the
  /// new time level (the old one stays for the d(eps)/dt term).
  StepReport step(double dt, const Field* void_fraction = nullptr);

  /// One steady SIMPLE iteration (no time term).
  StepReport iterate_steady();

  /// Iterates steady SIMPLE until the residuals fall below the tolerance; false if
  /// max_iterations pass first. `progress` (may be null) is called every `every` iterations.
  template <class Progress>
  bool solve_steady(int max_iterations, int every, Progress&& progress);

  /// Sets the clock back to t = 0, keeping the fields: a flow established by time steps
  /// becomes the state a run starts from (establish_flow.hpp).
  void restart_clock() { m_time = 0.0; }

  /// Volume flow rate through a patch, positive out of the box [m^3/s].
  double patch_outflow(std::size_t patch) const;
  /// patch_outflow() split by direction, face by face.
  PatchFlowParts patch_flow_parts(std::size_t patch) const;
  /// Kinetic energy of the gas in the box, sum of rho eps |u|^2 / 2 V over the cells, with the
  /// cell velocity averaged from its faces [J].
  double kinetic_energy() const;
  /// Largest |div(eps u)| * V / reference flow over the cells (after a converged step).
  double max_cell_divergence() const;
  /// Reference mass flow [kg/s] that normalises the continuity residual.
  double reference_mass_flow() const { return m_reference_mass_flow; }

  /// Sets the fixed boundary velocities, ghost cells and inlet turbulence from the
  /// boundary conditions (done by the constructor; again after editing fields by hand).
  void apply_boundaries();

  /// The static pressure p = p_m + rho (g - a_frame).x (fields().p holds the modified
  /// pressure p_m; see gas_solver.cpp), ghost cells included [Pa].
  Field static_pressure() const;
  /// g - a_frame at the current time [m/s^2].
  std::array<double, 3> body_acceleration() const;

  /// Throws GasNotConverged if any field is non-finite (names field, cell, step).
  void check_finite() const;

  /// The fields, time and step count: all a step starts from (every coefficient system is
  /// assembled afresh in each outer iteration; gas_checkpoint.cpp).
  void save_state(BinaryWriter& out) const;
  void load_state(BinaryReader& in);
  /// Passes over a state that save_state wrote for `grid`, checking the name and length of
  /// every block without loading any (`pollen check` of a gas state file).
  static void skip_state(BinaryReader& in, const Grid& grid);
  /// At least the bytes save_state writes for `grid`.
  static std::uint64_t state_bytes_bound(const Grid& grid);

 private:
  // Defined by concern: gas_advance.cpp (outer_iteration, update_eddy_viscosity),
  // gas_momentum.cpp (compute_mass_fluxes, assemble_momentum), gas_boundary_values.cpp
  // (update_outlet_velocities, update_ghosts, outlet_modified_pressure),
  // gas_pressure_correction.cpp (solve_pressure_correction, solve_pressure_system).
  StepReport outer_iteration(double dt);
  void compute_mass_fluxes();
  void assemble_momentum(int axis, double dt);
  void update_outlet_velocities();
  double solve_pressure_correction(double dt, int& sweeps);
  SorResult solve_pressure_system();
  void update_ghosts();
  void update_eddy_viscosity();
  double outlet_modified_pressure(Face face, int ia, int ib, double pressure) const;

  Grid m_grid;
  GasSettings m_settings;
  Boundaries m_bc;
  GasFields m_f;
  GasFields m_old;                   // the previous time step's fields (transient)
  std::array<Field, 3> m_mass_flux;  // rho eps u A on every face [kg/s]
  std::array<SevenPointSystem, 3> m_momentum;
  std::array<Field, 3> m_d;  // d of the velocity correction per face (kernels/gas/simple.hpp)
  SevenPointSystem m_pressure;
  Field m_p_correction;
  // The two-layer treatment's diffusivity on the plus face of each cell along each axis
  // across a momentum component (assemble_momentum): each face's span conductance once, not
  // for both cells that share it. Empty with the standard wall functions.
  std::array<Field, 3> m_span_diffusivity;
  std::unique_ptr<RedBlackSor> m_pressure_sor;  // packed copy of m_pressure's coefficients
  KEpsilonModel m_k_epsilon;                    // k and epsilon transport and its scratch
  double m_time = 0.0;
  std::int64_t m_steps = 0;
  double m_reference_mass_flow = 1.0;
  bool m_has_outlet = false;
  Residuals m_last;
};

template <class Progress>
bool GasSolver::solve_steady(int max_iterations, int every, Progress&& progress) {
  for (int it = 1; it <= max_iterations; ++it) {
    const StepReport r = iterate_steady();
    if (every > 0 && (it % every == 0 || r.converged)) progress(it, r);
    if (r.converged) return true;
  }
  return false;
}

}  // namespace pollen::gas
