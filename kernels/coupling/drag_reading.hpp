#pragma once
// Two readings of paper Eq. 5, f_a,i = beta (v_p - u_i) dV (docs/coupling.md, "Readings of
// Eq. 5"):
//   cell_share (the default): the drag of the cell, beta dV (u - <v>), is shared among the n
//     particles it holds; particle i gets c_i (u - v_i) with c_i = beta V_p / (1 - eps)
//     (drag.hpp; n V_p = (1 - eps) dV), the form of Tsuji et al. 1993 and Kawaguchi et al.
//     2000, and the gas's source in Eq. 4 is their sum per unit volume;
//   eq5_as_printed: Eq. 5 read literally, each particle gets the whole cell's drag,
//     c = beta dV = n c_i (n appears in the paper's nomenclature but not in the equation),
//     while the gas keeps the source beta (u - <v>) per unit volume that Eq. 4 carries. The
//     particles then get n times the momentum the gas gives up: a named reading of the
//     paper's model, never a default, and not a physical model.
#include <cmath>

namespace pollen::coupling {

/// n of Eq. 5 as printed: the real particles a cell of volume V_cell and void fraction eps
/// holds, (1 - eps) V_cell / V_p (V_p one real particle's volume). The parcel's c_i already
/// carries its alpha^3 real particles, so c_i n is alpha^3 beta dV.
inline double particles_in_cell(double eps, double cell_volume, double real_particle_volume) {
  return (1.0 - eps) * cell_volume / real_particle_volume;
}

/// The coefficient which, held over an interval dt, gives a particle of mass m the velocity
/// change of dv/dt = c (u - v) / m with u fixed over the interval (its exact solution,
/// v(dt) - u = (v(0) - u) e^-x, x = c dt / m):
///   c_eff = c (1 - e^-x) / x.
/// It is c where x is small and m / dt where the particle's response time m / c is far below
/// dt: the particle then reaches the gas velocity within the interval and never overshoots
/// it, where F = c (u - v) held constant would reverse the slip, magnified x - 1 times. Other
/// forces (the weight) act beside it; the slip they leave is at most their acceleration times
/// dt instead of times m / c.
inline double relaxed_drag_coefficient(double c, double m, double dt) {
  const double x = c * dt / m;
  return x > 0.0 ? c * (-std::expm1(-x)) / x : c;
}

}  // namespace pollen::coupling
