#pragma once
// Physical and numerical settings of the gas solver (read from a case file's [gas] table by
// src/io/gas_case.cpp; every default is documented there and in docs/gas.md).
#include <array>
#include <vector>

#include "kernels/gas/k_epsilon.hpp"
#include "src/gas/pressure_solver.hpp"

namespace pollen::gas {

enum class TurbulenceModel { laminar, k_epsilon };
/// The k-epsilon model at walls: the standard wall functions (log layer, y+ above about 30:
/// kernels/gas/wall_functions.hpp) or the two-layer treatment that holds at any first-cell
/// height (kernels/gas/two_layer.hpp).
enum class WallTreatment { standard, two_layer };

/// Piecewise-linear in time, constant beyond its ends; a single point is a constant.
struct VectorSchedule {
  std::vector<double> t;
  std::vector<std::array<double, 3>> value;
  std::array<double, 3> at(double time) const;
};

struct GasSettings {
  double density = 1.205;     // rho [kg/m^3]
  double viscosity = 2.0e-5;  // dynamic mu [Pa s]
  TurbulenceModel turbulence = TurbulenceModel::k_epsilon;
  KEpsilonConstants k_eps;                                 // kernels/gas/k_epsilon.hpp
  WallTreatment wall_treatment = WallTreatment::standard;  // gas.wall_treatment
  bool kato_launder = false;  // production nu_t S Omega (Kato & Launder 1993), gas.kato_launder
  std::array<double, 3> gravity{0.0, 0.0, -9.8};  // [m/s^2]
  VectorSchedule frame_acceleration;              // a of the box; the gas feels -a [m/s^2]
  // Outlets vent to an ambient at rest in the lab (false, docs/case.md's assumption) or to one
  // that shares the box's body force (true): see GasSolver::outlet_modified_pressure.
  bool outlet_in_box_frame = false;

  // Convection: implicit first-order upwind plus a deferred correction towards central
  // differences, blended by this factor (0 = upwind, 1 = central; Khosla & Rubin 1974).
  double central_blend = 0.0;

  // SIMPLE (Patankar & Spalding 1972): under-relaxation and convergence per step.
  bool simplec = true;  // SIMPLEC (Van Doormaal & Raithby 1984); false: SIMPLE
  double relax_velocity = 0.9;
  double relax_pressure = 1.0;  // SIMPLE needs about 1 - relax_velocity
  double relax_turbulence = 0.7;
  double tolerance = 1e-6;        // normalised continuity and momentum residuals
  int max_outer_iterations = 50;  // per time step (transient)
  SorSettings pressure_sor{1.8, 1e-2, 0.0, 300, 10};
  SorSettings momentum_sor{1.0, 1e-2, 0.0, 50, 5};
};

}  // namespace pollen::gas
