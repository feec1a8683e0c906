#pragma once
// The gas state on the MAC grid (layout in grid.hpp). Velocities are staggered to faces, every
// other field is cell-centred. Ghost cells hold boundary-consistent values after each update
// (see boundaries.hpp): linear interpolation between the first interior value and its ghost
// gives the value on the wall, so samplers and stencils need no special cases.
#include "src/gas/grid.hpp"

namespace pollen::gas {

struct GasFields {
  Field u, v, w;        // velocity components on x-, y- and z-faces [m/s]
  Field p;              // pressure [Pa], cell-centred
  Field k;              // turbulent kinetic energy [m^2/s^2]
  Field epsilon;        // its dissipation rate [m^2/s^3]
  Field nu_t;           // eddy (kinematic) viscosity mu_e / rho [m^2/s]
  Field void_fraction;  // eps_g, 1 where there are no particles
  // Interphase momentum source on the velocity faces (staggered like u, v, w), semi-implicit:
  // the gas feels interphase_force - interphase_drag * u per unit volume (coupling: E_f and
  // K_f of particle_deposit.hpp). Zero without particles.
  std::array<Field, 3> interphase_force;  // explicit part [N/m^3]
  std::array<Field, 3> interphase_drag;   // implicit coefficient K_f [kg/(m^3 s)]

  explicit GasFields(const Grid& g)
      : u(make_field(g)),
        v(make_field(g)),
        w(make_field(g)),
        p(make_field(g)),
        k(make_field(g)),
        epsilon(make_field(g)),
        nu_t(make_field(g)),
        void_fraction(make_field(g, 1.0)),
        interphase_force{make_field(g), make_field(g), make_field(g)},
        interphase_drag{make_field(g), make_field(g), make_field(g)} {}

  Field& velocity(int axis) { return axis == 0 ? u : axis == 1 ? v : w; }
  const Field& velocity(int axis) const { return axis == 0 ? u : axis == 1 ? v : w; }
};

}  // namespace pollen::gas
