#pragma once
// The standard k-epsilon model (Launder & Spalding 1974), volume-averaged like the momentum
// equations:
//   d(eps rho k)/dt + div(eps rho u k) = div(eps (mu + mu_e / sigma_k) grad k)
//                                        + eps (P_k - rho epsilon)
//   d(eps rho e)/dt + div(eps rho u e) = div(eps (mu + mu_e / sigma_e) grad e)
//                                        + eps (e / k) (C_1 P_k - C_2 rho e)
// with P_k = mu_e 2 S:S and mu_e = rho C_mu k^2 / e. Cell-centred finite volumes, upwind
// convection, implicit Euler; destruction terms linearised into the diagonal (Patankar 1980,
// Sec. 7.2) so that k and epsilon stay positive. Wall-adjacent cells of no-slip and moving
// walls use the standard wall functions (wall_function.hpp): epsilon fixed there, and the
// production from the wall shear instead of the resolved gradient.
namespace pollen::gas {

class GasSolver;

/// One update of k then epsilon (dt = 0: steady, under-relaxed); normalised residuals out.
void solve_k_epsilon(GasSolver& solver, double dt, double& residual_k, double& residual_epsilon);

}  // namespace pollen::gas
