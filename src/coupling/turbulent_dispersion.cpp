#include "src/coupling/turbulent_dispersion.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/coupling/eddy_interaction.hpp"
#include "kernels/grid/trilinear.hpp"
#include "src/coupling/wall_law_factors.hpp"
#include "src/gas/cell_loops.hpp"
#include "src/gas/grid_lattice.hpp"
#include "src/util/random.hpp"

namespace pollen::coupling {

void TurbulentDispersion::prepare(const gas::Grid& g, const gas::Boundaries& b, const gas::Field& k,
                                  const gas::Field& epsilon, double nu,
                                  const gas::KEpsilonConstants& c) {
  m_g = g;
  m_nu = nu;
  m_c_mu_quarter = std::pow(c.c_mu, 0.25);
  m_no_slip = stationary_no_slip_faces(b);
  m_two_thirds_k.assign(g.padded_size(), 0.0);
  m_diffusivity.assign(g.padded_size(), 0.0);
  for (int kk = 1; kk <= g.nz(); ++kk)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i) {
        const std::size_t at = g.index(i, j, kk);
        const double kc = gas::floor_k(k[at]), ec = gas::floor_epsilon(epsilon[at]);
        m_two_thirds_k[at] = 2.0 * kc / 3.0;
        m_diffusivity[at] = eddy_diffusivity(eddy_scales(kc, ec, c.c_mu), 1.0);
      }
  gas::copy_ghosts_from_interior(g, m_two_thirds_k);
  gas::copy_ghosts_from_interior(g, m_diffusivity);
}

// The trilinear interpolants of 2k/3 and D at x and the gradient of D's interpolant (the
// derivative of each corner weight along the axis: +-1 over the distance of the two centres
// around x, times the other two factors).
SeenTurbulence TurbulentDispersion::at(const std::array<double, 3>& x) const {
  const gas::Grid& g = m_g;
  trilinear::LatticeAxis ax[3];
  double inv_gap[3];  // 1 / the distance between the two centres of each axis's interval
  for (int a = 0; a < 3; ++a) {
    ax[a] = gas::lattice_axis(g, a, x[a], false);
    inv_gap[a] =
        1.0 / (g.graded(a) ? g.centre(a, ax[a].lo + 1) - g.centre(a, ax[a].lo) : g.spacing(a));
  }
  double variance = 0.0, diffusivity = 0.0;
  std::array<double, 3> gradient{};
  for (int corner = 0; corner < 8; ++corner) {
    const int d[3] = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
    const std::size_t at = g.index(ax[0].lo + d[0], ax[1].lo + d[1], ax[2].lo + d[2]);
    double factor[3];
    for (int a = 0; a < 3; ++a) factor[a] = d[a] ? ax[a].t : 1.0 - ax[a].t;
    const double w = factor[0] * factor[1] * factor[2];
    variance += w * m_two_thirds_k[at];
    diffusivity += w * m_diffusivity[at];
    for (int a = 0; a < 3; ++a) {
      const double dw =
          (d[a] ? inv_gap[a] : -inv_gap[a]) * factor[(a + 1) % 3] * factor[(a + 2) % 3];
      gradient[a] += dw * m_diffusivity[at];
    }
  }
  SeenTurbulence t;
  const double sigma = std::sqrt(std::max(variance, 0.0));
  t.lifetime = variance > 0.0 ? 2.0 * diffusivity / variance : 0.0;
  t.length = sigma * t.lifetime;
  for (int a = 0; a < 3; ++a) {
    t.sigma[a] = sigma;
    t.drift[a] = gradient[a];
  }
  if (!m_settings.wall_damping) return t;
  // Along each axis, the nearer stationary no-slip wall: f(y) and its derivative along +x_a.
  const double u_star = m_c_mu_quarter * std::sqrt(1.5 * std::max(variance, 0.0));
  for (int a = 0; a < 3; ++a) {
    double y = HUGE_VAL, sign = 0.0;
    if (m_no_slip[2 * a] && x[a] < y) y = std::max(x[a], 0.0), sign = 1.0;
    if (m_no_slip[2 * a + 1] && g.size[a] - x[a] < y)
      y = std::max(g.size[a] - x[a], 0.0), sign = -1.0;
    if (sign == 0.0) continue;
    const double f = wall_normal_damping(y, u_star, m_nu);
    const double df =
        sign * u_star / (m_nu * kVanDriestA) * std::exp(-u_star * y / (m_nu * kVanDriestA));
    t.sigma[a] = f * sigma;
    t.drift[a] = 2.0 * f * df * diffusivity + f * f * gradient[a];
  }
  return t;
}

void TurbulentDispersion::draw(ParticleStore& p, std::size_t i, const SeenTurbulence& t,
                               double slip, double tau_p) const {
  // Six uniforms per eddy: counter 8 n + c of the particle's own key.
  const std::uint64_t key = mix64(m_settings.seed) ^ mix64(std::uint64_t(p.id[i]) + 1);
  const std::uint64_t base = 8ull * p.eddy_count[i];
  float* u[3] = {p.eddy_ux.data(), p.eddy_uy.data(), p.eddy_uz.data()};
  for (int a = 0; a < 3; ++a) {
    const double zeta =
        standard_normal(uniform01(key, base + 2 * a), uniform01(key, base + 2 * a + 1));
    u[a][i] = static_cast<float>(zeta * t.sigma[a]);
  }
  EddyScales s;
  s.sigma = t.sigma[0];
  s.length = t.length;
  s.lifetime = t.lifetime;
  p.eddy_left[i] = static_cast<float>(eddy_interaction_time(s, tau_p, slip));
}

}  // namespace pollen::coupling
