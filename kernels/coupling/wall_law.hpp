#pragma once
// The gas velocity at a particle's height in a wall-adjacent cell (coupling.gas_velocity =
// "wall_law", docs/coupling.md). The gas solver knows the tangential velocity U_P only at the
// first cell centre, y_P from the wall (2 mm up in the paper's 4 mm cells), and its wall
// functions (kernels/gas/wall_functions.hpp) assume the profile below follows the law of the
// wall. A particle at y < y_P sees that profile scaled through the cell's own velocity,
//
//   u(y) = U_P f(y*) / f(y*_P),   y* = C_mu^(1/4) k_P^(1/2) y / nu,
//
// continuous at the centre (u(y_P) = U_P) and linear in the face velocities (the factor
// depends on k_P and y only), so the drag's reaction deposited through the same weights keeps
// the momentum exchange exact. f is Spalding's single formula for the sublayer, the buffer
// and the log layer (Spalding 1961, "A single formula for the law of the wall", J. Appl.
// Mech. 28, 455-458), given implicitly as
//
//   y+ = u+ + e^(-kappa B) [e^(kappa u+) - 1 - kappa u+ - (kappa u+)^2 / 2 - (kappa u+)^3 / 6]
//
// with B = ln(E) / kappa, so that its log part is the wall functions' u+ = ln(E y+) / kappa
// (kappa = 0.41, E = 9.793: B = 5.56). Near the wall it tends to u+ = y+ (so a laminar cell,
// k -> 0, gives the linear profile u = U_P y / y_P).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "kernels/gas/spalding.hpp"

namespace pollen::coupling {

using gas::spalding_u_plus;  // kernels/gas/spalding.hpp
using gas::spalding_y_plus;

/// Spalding's u+(y+) and its slope du+/dy+ from a table in s = ln y+, for the per-particle
/// factors (a Newton inversion per particle and wall was most of the option's cost): nodes
/// every 1/64 in s from y+ = 1e-4 to 1e8 holding u+ and du+/ds = y+ / (dy+/du+), exact from
/// spalding_u_plus; between nodes the cubic Hermite interpolant (Press et al., Numerical
/// Recipes, 3rd ed. 2007, Sec. 3.5), within 1e-9 of u+ and 2e-7 of du+/dy+. Below the table
/// u+ = y+ (Spalding's bracket is (kappa u+)^4 / 24 / E there: 1e-16 relative); above it the
/// Newton inversion.
class SpaldingProfile {
 public:
  SpaldingProfile(double kappa, double e_wall) : m_kappa(kappa), m_e(e_wall) {
    m_u.resize(kNodes);
    m_du_ds.resize(kNodes);
    for (int j = 0; j < kNodes; ++j) {
      const double y = std::exp(kLogLo + j * kStep);
      const double u = spalding_u_plus(y, kappa, e_wall);
      m_u[std::size_t(j)] = u;
      m_du_ds[std::size_t(j)] = y / dy_plus_du_plus(u);
    }
  }

  double kappa() const { return m_kappa; }
  double e_wall() const { return m_e; }

  /// u+ at y+ >= 0, and du+/dy+ into `slope`.
  double u_plus(double y_plus, double& slope) const {
    if (!(y_plus > kYLo)) {
      slope = 1.0;
      return std::max(y_plus, 0.0);
    }
    const double s = (std::log(y_plus) - kLogLo) / kStep;
    if (!(s < kNodes - 1)) {
      const double u = spalding_u_plus(y_plus, m_kappa, m_e);
      slope = 1.0 / dy_plus_du_plus(u);
      return u;
    }
    const int j = static_cast<int>(s);
    const double t = s - j;
    const double u0 = m_u[std::size_t(j)], u1 = m_u[std::size_t(j) + 1];
    const double d0 = m_du_ds[std::size_t(j)] * kStep, d1 = m_du_ds[std::size_t(j) + 1] * kStep;
    const double t2 = t * t, t3 = t2 * t;
    const double u = (2 * t3 - 3 * t2 + 1) * u0 + (t3 - 2 * t2 + t) * d0 + (-2 * t3 + 3 * t2) * u1 +
                     (t3 - t2) * d1;
    const double du_dt = (6 * t2 - 6 * t) * u0 + (3 * t2 - 4 * t + 1) * d0 +
                         (-6 * t2 + 6 * t) * u1 + (3 * t2 - 2 * t) * d1;
    slope = du_dt / kStep / y_plus;  // du/ds / y+, ds = dt * kStep
    return u;
  }

 private:
  static constexpr double kLogLo = -9.210340371976184;  // ln 1e-4
  static constexpr double kYLo = 1e-4;
  static constexpr double kStep = 1.0 / 64.0;
  static constexpr int kNodes = 1770;  // to ln 1e8 = 18.42

  double dy_plus_du_plus(double u) const {
    const double ku = m_kappa * u;
    return 1.0 + m_kappa * (std::exp(ku) - 1.0 - ku - 0.5 * ku * ku) / m_e;
  }

  double m_kappa, m_e;
  std::vector<double> m_u, m_du_ds;
};

/// The cell's tangential velocity's factor at distance y from the wall, f(y*) / f(y*_P), and
/// its derivative d/dy [1/m], with y* = u* y / nu; `centre` is f(y*_P), u_star =
/// C_mu^(1/4) k_P^(1/2) [m/s], nu [m^2/s]. in: 0 <= y <= y_p. Where y*_P is below 1e-9 (no
/// turbulence: f(y*) = y* to within 1e-9) the linear sublayer's y / y_p and 1 / y_p, which
/// avoid 0 / 0.
struct WallLawFactor {
  double factor = 1.0, slope = 0.0;
};
inline WallLawFactor wall_law_factor(const SpaldingProfile& f, double y, double y_p, double u_star,
                                     double nu, double centre) {
  const double y_star_p = u_star * y_p / nu;
  if (y_star_p < 1e-9) return {y / y_p, 1.0 / y_p};
  double du_dy_plus = 0.0;
  const double u = f.u_plus(u_star * y / nu, du_dy_plus);
  return {u / centre, du_dy_plus * (u_star / nu) / centre};
}

/// A boundary face partly covered by inlets or outlets (area fraction 1 - w_wall open): the
/// factor is the area-weighted mean of the wall's profile and the open part's, taken uniform
/// (no wall to slow it), 1 - w_wall (1 - f(y*) / f(y*_P)). in: w_wall in [0, 1].
inline double blended_wall_factor(double wall_fraction, double factor) {
  return 1.0 - wall_fraction * (1.0 - factor);
}

}  // namespace pollen::coupling
