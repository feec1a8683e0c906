#pragma once
// Standard wall functions (Launder & Spalding 1974): in the wall-adjacent cell at distance y
// from the wall the velocity follows the log law u+ = ln(E y+) / kappa for y+ > 11.63 (the
// intersection of the log law with u+ = y+), with the friction velocity taken from the
// turbulence, u_tau = C_mu^(1/4) k^(1/2); below, the linear sublayer u+ = y+.
#include <cmath>

#include "src/gas/gas_settings.hpp"

namespace pollen::gas {

inline constexpr double kLogLayerStart = 11.63;  // y+ where ln(E y+)/kappa = y+ (E = 9.793)

/// y+ of a point at distance y from the wall.
inline double wall_y_plus(double nu, double k, double y, const KEpsilonConstants& c) {
  return std::pow(c.c_mu, 0.25) * std::sqrt(std::max(k, 0.0)) * y / nu;
}

/// The kinematic viscosity nu_w for which the wall shear is tau_w = rho nu_w U_P / y.
inline double wall_viscosity(double nu, double k, double y, const KEpsilonConstants& c) {
  const double y_plus = wall_y_plus(nu, k, y, c);
  if (y_plus <= kLogLayerStart) return nu;
  return nu * y_plus * c.kappa / std::log(c.wall_e * y_plus);
}

/// Dissipation in the wall-adjacent cell: epsilon = C_mu^(3/4) k^(3/2) / (kappa y).
inline double wall_epsilon(double k, double y, const KEpsilonConstants& c) {
  return std::pow(c.c_mu, 0.75) * std::pow(std::max(k, 0.0), 1.5) / (c.kappa * y);
}

}  // namespace pollen::gas
