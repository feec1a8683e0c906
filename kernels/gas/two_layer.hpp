#pragma once
// A wall treatment that holds wherever the first cell centre falls (gas.wall_treatment =
// "two_layer"; docs/gas.md): the two-layer model near walls, blended with the standard
// k-epsilon away from them, and the wall shear from Spalding's profile.
//
// Near a wall, where the turbulence Reynolds number Re_y = y k^(1/2) / nu (y the distance to
// the nearest wall) is below Re_y* = 200, epsilon is not transported but given by a length
// scale, and the eddy viscosity by another (the one-equation model of Wolfshtein 1969,
// Int. J. Heat Mass Transfer 12, 301-318, in the form of Chen & Patel 1988, AIAA J. 26,
// 641-648):
//   epsilon = k^(3/2) / l_eps,   l_eps = c_l y (1 - exp(-Re_y / A_eps)),
//   nu_t,2layer = C_mu k^(1/2) l_mu,   l_mu = c_l y (1 - exp(-Re_y / A_mu)),
//   c_l = kappa C_mu^(-3/4),   A_mu = 70,   A_eps = 2 c_l.
// (A_eps = 2 c_l makes epsilon tend to the exact wall limit 2 nu k / y^2; far from the wall
// l_eps -> c_l y is the log layer's epsilon = C_mu^(3/4) k^(3/2) / (kappa y).) The eddy
// viscosity is blended into the k-epsilon one (Jongen 1998, EPFL thesis 1779; the enhanced
// wall treatment of the ANSYS Fluent Theory Guide, Sec. 4.12.3):
//   nu_t = lambda C_mu k^2 / epsilon + (1 - lambda) nu_t,2layer,
//   lambda = (1 + tanh((Re_y - Re_y*) / A)) / 2,   A = Delta Re_y / artanh(0.98),
// with Delta Re_y = 0.1 Re_y* (the guide's range is 5-20 %), so lambda is within 1 % of 0 or 1
// a Delta Re_y from Re_y*. The solver blends epsilon by the same lambda (src/gas/k_epsilon.cpp:
// a fixed value below Re_y* and a transported one above it made steady SIMPLE cycle).
//
// At the wall itself the momentum equation needs the shear of the wall-adjacent node, U at
// distance y: tau_w = rho u_tau^2 with u_tau from Spalding's profile through the node (a root
// of u+ y+(u+) = U y / nu, kernels/gas/spalding.hpp), the viscous law at y+ ~ 1, the log law
// beyond 30 and the buffer layer between, instead of the standard wall function's switch at
// y+ = 11.63 with u_tau from k (which has not reached its equilibrium value C_mu^(-1/2)
// u_tau^2 in the sublayer). The wall cell's production is the turbulent shear stress times
// the profile's gradient at the centre, P_k / rho = (tau_w / rho - nu dU/dy) dU/dy
// = (u_tau^4 / nu) (1 - f') f', f' = du+/dy+: zero at the wall, u_tau^3 / (kappa y) (1 - 1 /
// (kappa y+)) in the log layer.
// Units: k [m^2/s^2], y [m], nu [m^2/s], velocities [m/s].
#include <algorithm>
#include <cmath>

#include "kernels/gas/k_epsilon.hpp"
#include "kernels/gas/spalding.hpp"

namespace pollen::gas {

inline constexpr double kTwoLayerReynolds = 200.0;  // Re_y*: the edge of the near-wall layer
inline constexpr double kTwoLayerAMu = 70.0;        // A_mu (Chen & Patel 1988)

/// c_l = kappa C_mu^(-3/4).
inline double two_layer_cl(const KEpsilonConstants& c) {
  return c.kappa * std::pow(c.c_mu, -0.75);
}

/// Re_y = y k^(1/2) / nu.
inline double turbulence_reynolds(double y, double k, double nu) {
  return y * std::sqrt(std::max(k, 0.0)) / nu;
}

/// lambda of the blend (1 in the outer flow, 0 at the wall).
inline double two_layer_blend(double re_y) {
  const double width = 0.1 * kTwoLayerReynolds / std::atanh(0.98);
  return 0.5 * (1.0 + std::tanh((re_y - kTwoLayerReynolds) / width));
}

/// The conductance of the span between two cell centres at distances y_lo and y_hi from a
/// wall, as a diffusivity, from the centres' values g_lo and g_hi. The shear between two nodes
/// is nearly constant, so the velocity difference is the shear times the integral of 1 / g
/// over the span, and the diffusivity to use is its mean in that sense (the principle by which
/// Patankar 1980, Numerical Heat Transfer and Fluid Flow, Sec. 4.2-3, takes the harmonic mean
/// for a diffusivity constant on either side of the face):
///   g_f = (y_hi - y_lo) / integral_{y_lo}^{y_hi} dy / g(y),
/// with g taken as a power of the wall distance through both values, g = g_lo (y / y_lo)^m,
/// m = ln(g_hi / g_lo) / ln(r), r = y_hi / y_lo:
///   g_f = g_lo (r - 1) / ln(r) * q / (e^q - 1),   q = (1 - m) ln(r).
/// It is exact wherever g varies as a power of y: in the log layer (nu_t = kappa u_tau y,
/// m = 1, g_f the logarithmic mean of g_lo and g_hi) it gives across any span the log law's
/// U_hi - U_lo = (u_tau / kappa) ln(r); where nu dominates (m = 0) it is g; through the buffer
/// layer, where nu_t rises faster than y, it lies below the plain mean, which passes too much
/// shear between the wall cell and its neighbour (the wall cell then runs too fast: a first
/// cell at y+ 5 gave u_tau 7 % high with the plain mean).
inline double wall_span_diffusivity(double g_lo, double g_hi, double y_lo, double y_hi) {
  if (!(g_lo > 0.0 && g_hi > 0.0 && y_lo > 0.0 && y_hi > 0.0) || y_lo == y_hi)
    return 0.5 * (g_lo + g_hi);
  const double log_r = std::log(y_hi / y_lo);
  const double q = log_r - std::log(g_hi / g_lo);
  const double shape = q == 0.0 ? 1.0 : q / std::expm1(q);
  return g_lo * (y_hi / y_lo - 1.0) / log_r * shape;
}

/// The near-wall layer's eddy viscosity as a function of the wall distance y and of
/// s = k^(1/2): C_mu s l_mu, l_mu = c_l y (1 - exp(-y s / (nu A_mu))) (Chen & Patel 1988).
inline double two_layer_near_eddy_viscosity(double s, double y, double nu,
                                            const KEpsilonConstants& c) {
  return c.c_mu * s * two_layer_cl(c) * y * -std::expm1(-y * s / (nu * kTwoLayerAMu));
}

/// The span conductance of wall_span_diffusivity, with the diffusivity between the centres in
/// the near-wall layer shaped by the model itself rather than by a power of y: in the buffer
/// layer nu_t rises through the damping factor 1 - exp(-Re_y / A_mu), steeper than any power
/// through the two centres, and a power law still passes too much shear across a span from
/// y+ 5 to 16 (a first cell at y+ 5 gave u_tau 5 % high with it). Between the centres
///   g(y) = rho(y) (nu + C_mu s(y) l_mu(y, s(y))),
/// with s = k^(1/2) linear in y and rho linear in y through g_lo / (nu + nu_t,model) at the
/// two centres (1 in a clean channel; it carries the void fraction, and the centres' own eddy
/// viscosity where it is not the model's of this wall distance, near corners); the integral of
/// 1 / g by 4-point Gauss-Legendre. Where the centres leave the near-wall layer (the blend's
/// lambda at the larger Re_y above 0) the result goes over to wall_span_diffusivity by that
/// lambda (the layer where nu_t = kappa u_tau y, which the power law holds exactly).
inline double two_layer_span_diffusivity(double g_lo, double g_hi, double k_lo, double k_hi,
                                         double y_lo, double y_hi, double nu,
                                         const KEpsilonConstants& c) {
  if (!(g_lo > 0.0 && g_hi > 0.0 && y_lo > 0.0 && y_hi > 0.0) || y_lo == y_hi)
    return wall_span_diffusivity(g_lo, g_hi, y_lo, y_hi);
  const double s_lo = std::sqrt(std::max(k_lo, 0.0)), s_hi = std::sqrt(std::max(k_hi, 0.0));
  const double lambda =
      two_layer_blend(std::max(y_lo * s_lo, y_hi * s_hi) / nu);  // Re_y at the farther centre
  // A weight under 1e-6 is taken as none (it would change the result by 1e-6 of the two
  // forms' difference).
  if (lambda > 1.0 - 1e-6) return wall_span_diffusivity(g_lo, g_hi, y_lo, y_hi);
  const double r_lo = g_lo / (nu + two_layer_near_eddy_viscosity(s_lo, y_lo, nu, c));
  const double r_hi = g_hi / (nu + two_layer_near_eddy_viscosity(s_hi, y_hi, nu, c));
  // 4-point Gauss-Legendre on [0, 1], weights summing to 1 (Abramowitz & Stegun 25.4.30): on
  // spans from the sublayer to y+ 150 of ratio up to 3.2 within 1e-5 of the exact integral.
  constexpr double t[2] = {0.0694318442029737, 0.3300094782075719};
  constexpr double w[2] = {0.1739274225687269, 0.3260725774312731};
  double mean_resistance = 0.0;  // (1 / span) integral dy / g
  for (int n = 0; n < 2; ++n)
    for (const double f : {t[n], 1.0 - t[n]}) {
      const double y = y_lo + f * (y_hi - y_lo), s = s_lo + f * (s_hi - s_lo);
      const double r = r_lo + f * (r_hi - r_lo);
      mean_resistance += w[n] / (r * (nu + two_layer_near_eddy_viscosity(s, y, nu, c)));
    }
  const double model = 1.0 / mean_resistance;
  if (lambda < 1e-6) return model;
  return lambda * wall_span_diffusivity(g_lo, g_hi, y_lo, y_hi) + (1.0 - lambda) * model;
}

/// epsilon = k^(3/2) / l_eps in the near-wall layer. in: k > 0 (floored), y > 0.
inline double two_layer_epsilon(double k, double y, double nu, const KEpsilonConstants& c) {
  const double cl = two_layer_cl(c);
  const double re_y = turbulence_reynolds(y, k, nu);
  const double l_eps = cl * y * -std::expm1(-re_y / (2.0 * cl));
  return k * std::sqrt(k) / l_eps;
}

/// nu_t blended between the k-epsilon value and the two-layer C_mu k^(1/2) l_mu.
inline double two_layer_eddy_viscosity(double k, double epsilon, double y, double nu,
                                       const KEpsilonConstants& c) {
  const double re_y = turbulence_reynolds(y, k, nu);
  const double lambda = two_layer_blend(re_y);
  const double l_mu = two_layer_cl(c) * y * -std::expm1(-re_y / kTwoLayerAMu);
  const double near = c.c_mu * std::sqrt(std::max(k, 0.0)) * l_mu;
  return lambda * eddy_viscosity(k, epsilon, c.c_mu) + (1.0 - lambda) * near;
}

/// The kinematic viscosity nu_w for which the wall shear is tau_w = rho nu_w U / y, from
/// Spalding's profile through the node (U the tangential speed relative to the wall):
/// nu_w = u_tau^2 y / U = nu R / u+^2 with R = U y / nu; nu where U = 0.
inline double spalding_wall_viscosity(double nu, double u_t, double y, const KEpsilonConstants& c) {
  const double r = std::abs(u_t) * y / nu;
  if (!(r > 1e-12)) return nu;
  const double u_plus = spalding_u_plus_of_reynolds(r, c.kappa, c.wall_e);
  return nu * r / (u_plus * u_plus);
}

/// The wall cell's production per unit mass from the profile through its centre, times the
/// wall fraction `weight` (as wall_production of the standard wall functions).
inline double spalding_wall_production(double weight, double nu, double y, double u_t,
                                       const KEpsilonConstants& c) {
  const double r = std::abs(u_t) * y / nu;
  if (!(r > 1e-12)) return 0.0;
  const double u_plus = spalding_u_plus_of_reynolds(r, c.kappa, c.wall_e);
  const double u_tau = std::abs(u_t) / u_plus;
  const double slope = 1.0 / spalding_dy_du(u_plus, c.kappa, c.wall_e);  // du+/dy+
  const double u_tau2 = u_tau * u_tau;
  return weight * (u_tau2 * u_tau2 / nu) * (1.0 - slope) * slope;
}

}  // namespace pollen::gas
