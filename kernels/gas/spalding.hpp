#pragma once
// Spalding's single formula for the law of the wall (Spalding 1961, "A single formula for the
// law of the wall", J. Appl. Mech. 28, 455-458): the viscous sublayer, the buffer layer and
// the log layer in one implicit profile,
//
//   y+ = u+ + (1 / E) [e^(kappa u+) - 1 - kappa u+ - (kappa u+)^2 / 2 - (kappa u+)^3 / 6],
//
// written with E = e^(kappa B), so that its log part is the wall functions' u+ = ln(E y+) /
// kappa (kappa = 0.41, E = 9.793: B = 5.56). Near the wall it tends to u+ = y+.
#include <algorithm>
#include <cmath>

namespace pollen::gas {

/// Spalding's y+(u+) for a given u+ >= 0 (the closed form above).
inline double spalding_y_plus(double u_plus, double kappa, double e_wall) {
  const double ku = kappa * u_plus;
  return u_plus + (std::exp(ku) - 1.0 - ku - 0.5 * ku * ku - ku * ku * ku / 6.0) / e_wall;
}

/// dy+/du+ of Spalding's profile at u+ (the inverse of the slope du+/dy+).
inline double spalding_dy_du(double u_plus, double kappa, double e_wall) {
  const double ku = kappa * u_plus;
  return 1.0 + kappa * (std::exp(ku) - 1.0 - ku - 0.5 * ku * ku) / e_wall;
}

/// Spalding's u+(y+), the inverse of spalding_y_plus for y+ >= 0: Newton's method kept inside
/// a bracket [lo, hi] of the root (bisection where a step would leave it). y+(u+) is
/// increasing and convex and u+ <= y+ always; for y+ > 1 the tighter upper bound
/// (ln(E y+) + 1) / kappa (where the exponential term alone is e y+) is taken when it holds,
/// so that e^(kappa u+) cannot overflow. The start is the two-layer wall function's
/// min(y+, ln(E y+) / kappa). Converged to a relative 1e-11 in u+ (the factor it makes is
/// stored as a float): 2 iterations in the sublayer, at most 6 in the buffer and log layers.
inline double spalding_u_plus(double y_plus, double kappa, double e_wall) {
  if (!(y_plus > 0.0)) return 0.0;
  double lo = 0.0, hi = y_plus, u = y_plus;
  if (y_plus > 1.0) {
    const double log_bound = (std::log(e_wall * y_plus) + 1.0) / kappa;
    if (log_bound < hi && spalding_y_plus(log_bound, kappa, e_wall) >= y_plus) hi = log_bound;
    u = std::min(hi, std::log(e_wall * y_plus) / kappa);
  }
  for (int it = 0; it < 100; ++it) {
    const double g = spalding_y_plus(u, kappa, e_wall) - y_plus;
    if (g > 0.0)
      hi = u;
    else
      lo = u;
    double next = u - g / spalding_dy_du(u, kappa, e_wall);
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);  // a NaN step bisects too
    if (std::abs(next - u) <= 1e-11 * u) return next;
    u = next;
  }
  return u;
}

/// u+ at a point where the velocity Reynolds number R = U y / nu = u+ y+ is known (U the
/// tangential speed relative to the wall at distance y): the root of u+ y+(u+) = R, which
/// increases with u+, by Newton's method inside the bracket [0, sqrt(R)] (u+ <= y+, so
/// u+^2 <= R). Relative 1e-12 in u+; 0 for R <= 0.
inline double spalding_u_plus_of_reynolds(double r, double kappa, double e_wall) {
  if (!(r > 0.0)) return 0.0;
  double lo = 0.0, hi = std::sqrt(r);
  double u = r < 130.0 ? hi : std::min(hi, std::log(e_wall * r / 20.0) / kappa);
  for (int it = 0; it < 100; ++it) {
    const double y = spalding_y_plus(u, kappa, e_wall);
    const double g = u * y - r;
    if (g > 0.0)
      hi = u;
    else
      lo = u;
    const double slope = y + u * spalding_dy_du(u, kappa, e_wall);
    double next = u - g / slope;
    if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - u) <= 1e-12 * u) return next;
    u = next;
  }
  return u;
}

}  // namespace pollen::gas
