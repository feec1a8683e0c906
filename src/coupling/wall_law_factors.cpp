#include "src/coupling/wall_law_factors.hpp"

#include <algorithm>
#include <cmath>

#include "kernels/coupling/wall_law.hpp"
#include "src/coupling/particle_deposit.hpp"
#include "src/util/parallel.hpp"

namespace pollen::coupling {

std::array<bool, 6> stationary_no_slip_faces(const gas::Boundaries& b) {
  std::array<bool, 6> no_slip{};
  for (int f = 0; f < 6; ++f) no_slip[f] = b.walls[f].kind == gas::WallKind::no_slip;
  return no_slip;
}

void compute_wall_law_factors(const gas::Grid& g, const gas::Boundaries& b, const gas::Field& k,
                              double nu, const gas::KEpsilonConstants& c, const ParticleStore& p,
                              WallLawFactors& out) {
  out.no_slip = stationary_no_slip_faces(b);
  for (auto& f : out.factor) f.resize(p.size());
  for (auto& f : out.log_slope) f.resize(p.size());
  const double u_star_per_root_k = std::pow(c.c_mu, 0.25);
  auto u_star_of = [&](std::size_t cell) {
    return u_star_per_root_k * std::sqrt(std::max(k[cell], 0.0));
  };
  if (!out.profile || out.profile->kappa() != c.kappa || out.profile->e_wall() != c.wall_e)
    out.profile.emplace(c.kappa, c.wall_e);
  const SpaldingProfile& profile = *out.profile;
  // The centre's profile once per wall cell (a few thousand), not once per particle.
  for (int n = 0; n < 3; ++n) {
    out.centre[n].assign(g.padded_size(), 1.0);
    for (int side = 0; side < 2; ++side) {
      if (!out.no_slip[2 * n + side]) continue;
      const double y_p = wall_centre_distance(g, n, side);
      const int layer = side ? g.cells[n] : 1;
      const auto t = gas::tangential_axes(static_cast<gas::Face>(2 * n + side));
      for (int jb = 1; jb <= g.cells[t[1]]; ++jb)
        for (int ja = 1; ja <= g.cells[t[0]]; ++ja) {
          std::array<int, 3> c3{};
          c3[n] = layer;
          c3[t[0]] = ja;
          c3[t[1]] = jb;
          const std::size_t cell = g.index(c3[0], c3[1], c3[2]);
          double unused = 0.0;
          out.centre[n][cell] = profile.u_plus(u_star_of(cell) * y_p / nu, unused);
        }
    }
  }
  parallel_for(tbb::blocked_range<std::size_t>(0, p.size(), 4096),
               [&](const tbb::blocked_range<std::size_t>& r) {
                 for (std::size_t i = r.begin(); i != r.end(); ++i) {
                   const std::array<double, 3> x{p.x[i], p.y[i], p.z[i]};
                   const auto cell = cell_of(g, x[0], x[1], x[2]);
                   const std::size_t at_cell = g.index(cell[0], cell[1], cell[2]);
                   const double u_star = u_star_of(at_cell);
                   for (int n = 0; n < 3; ++n) {
                     const int side = wall_half_cell(g, out.no_slip, n, x[n]);
                     if (side < 0) {
                       out.factor[n][i] = 1.0f;
                       out.log_slope[n][i] = 0.0f;
                       continue;
                     }
                     const double y_p = wall_centre_distance(g, n, side);
                     const double y = std::clamp(side ? g.size[n] - x[n] : x[n], 0.0, y_p);
                     const auto face = static_cast<gas::Face>(2 * n + side);
                     const auto& o = b.openings[2 * n + side];
                     const auto t = gas::tangential_axes(face);
                     const std::size_t at = o.at(cell[t[0]] - 1, cell[t[1]] - 1);
                     const double wall =
                         std::max(0.0, 1.0 - o.inlet_fraction[at] - o.outlet_fraction[at]);
                     const WallLawFactor f =
                         wall_law_factor(profile, y, y_p, u_star, nu, out.centre[n][at_cell]);
                     const double blended = blended_wall_factor(wall, f.factor);
                     out.factor[n][i] = static_cast<float>(blended);
                     out.log_slope[n][i] = static_cast<float>(wall * f.slope / blended);
                   }
                 }
               });
}

}  // namespace pollen::coupling
