#include "src/gas/k_epsilon.hpp"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "kernels/gas/k_epsilon.hpp"
#include "kernels/gas/simple.hpp"
#include "kernels/gas/two_layer.hpp"
#include "kernels/gas/wall_functions.hpp"
#include "src/gas/boundary_faces.hpp"
#include "src/gas/cell_loops.hpp"
#include "src/gas/velocity_gradient.hpp"
#include "src/util/parallel.hpp"

namespace pollen::gas {

KEpsilonModel::KEpsilonModel(const Grid& g, const Boundaries& bc)
    : m_system(g),
      m_production(make_field(g)),
      m_fixed_epsilon(make_field(g, -1.0)),
      m_wall_distance(make_field(g, std::numeric_limits<double>::infinity())),
      m_near_epsilon(make_field(g)),
      m_near_weight(make_field(g)) {
  // Each boundary face writes only its own slot (axis, side) of its inner cell, so the table
  // does not depend on the order of the faces; the share is summed over the slots in order.
  std::vector<int> slot(g.padded_size(), -1);
  for_each_box_face(g, bc, [&](const BoxFace& side) {
    if (side.wall.kind == WallKind::slip) return;
    const FaceOpenings& o = side.openings;
    for_each_boundary_face(side, [&](const BoundaryFace& f) {
      const double fw = std::max(0.0, 1.0 - o.inlet_fraction[f.at] - o.outlet_fraction[f.at]);
      if (fw <= 0.0) return;  // all opening: no wall part
      const std::size_t i = f.at_layer(side.inner);
      if (slot[i] < 0) {
        slot[i] = static_cast<int>(m_wall_cells.size());
        std::array<int, 3> cell{};
        cell[side.axis] = side.inner;
        cell[side.t[0]] = f.ia + 1;
        cell[side.t[1]] = f.ib + 1;
        m_wall_cells.push_back({i, cell, {}, 0.0});
      }
      m_wall_cells[static_cast<std::size_t>(slot[i])].fraction[2 * side.axis + side.is_max] = fw;
    });
  });
  for (WallCell& w : m_wall_cells)
    for (double fw : w.fraction) w.share += fw;
  // The wall distance: to the nearest side that has a wall part (an opening in it is taken
  // as wall, a simplification that only matters next to the opening).
  bool wall_side[6] = {};
  for_each_box_face(g, bc, [&](const BoxFace& side) {
    if (side.wall.kind == WallKind::slip) return;
    const FaceOpenings& o = side.openings;
    for_each_boundary_face(side, [&](const BoundaryFace& f) {
      if (o.inlet_fraction[f.at] + o.outlet_fraction[f.at] < 1.0)
        wall_side[static_cast<int>(side.face)] = true;
    });
  });
  for_each_cell(g, [&](const Cell& c, std::size_t i) {
    double y = std::numeric_limits<double>::infinity();
    for (int d = 0; d < 3; ++d) {
      const double x = g.centre(d, c[d]);
      if (wall_side[2 * d]) y = std::min(y, x);
      if (wall_side[2 * d + 1]) y = std::min(y, g.size[d] - x);
    }
    m_wall_distance[i] = y;
  });
}

void KEpsilonModel::update_eddy_viscosity(const Grid& g, const GasSettings& set,
                                          GasFields& f) const {
  const KEpsilonConstants& c = set.k_eps;
  if (set.wall_treatment == WallTreatment::two_layer) {
    const double nu = set.viscosity / set.density;
    for_each_cell(g, [&](const Cell&, std::size_t i) {
      f.nu_t[i] = two_layer_eddy_viscosity(f.k[i], f.epsilon[i], m_wall_distance[i], nu, c);
    });
    return;
  }
  for_each_cell(g, [&](const Cell&, std::size_t i) {
    f.nu_t[i] = eddy_viscosity(f.k[i], f.epsilon[i], c.c_mu);
  });
}

// Production P_k / rho = nu_t 2 S:S at cell centres from the resolved velocity gradient; in
// wall cells blended with the wall-function production (wall_cell_production), and their
// epsilon fixed to the wall-function value.
void KEpsilonModel::compute_production(const Grid& g, const GasSettings& set, const Boundaries& bc,
                                       const GasFields& f) {
  const KEpsilonConstants& c = set.k_eps;
  const double nu = set.viscosity / set.density;
  for_each_cell(g, [&](const Cell& cell, std::size_t i) {
    double grad[3][3];  // grad[a][d] = d u_a / d x_d (velocity_gradient.hpp)
    cell_velocity_gradient(g, f, cell, i, grad);
    m_production[i] = set.kato_launder
                          ? kato_launder_production_per_mass(f.nu_t[i], strain_rate_invariant(grad),
                                                             rotation_rate_invariant(grad))
                          : production_per_mass(f.nu_t[i], strain_rate_invariant(grad));
  });
  const bool two_layer = set.wall_treatment == WallTreatment::two_layer;
  if (two_layer) {  // the near-wall layer: epsilon from the length scale
    for_each_cell(g, [&](const Cell&, std::size_t i) {
      const double k = floor_k(f.k[i]), y = m_wall_distance[i];
      const double lambda = two_layer_blend(turbulence_reynolds(y, k, nu));
      m_near_epsilon[i] = lambda < 0.999 ? floor_epsilon(two_layer_epsilon(k, y, nu, c)) : 0.0;
      m_near_weight[i] = lambda < 0.999 ? (1.0 - lambda) / std::max(lambda, 1e-12) : 0.0;
    });
  }
  // Wall cells: each writes only its own cell.
  using Range = tbb::blocked_range<std::size_t>;
  parallel_for(Range(0, m_wall_cells.size(), 64), [&](const Range& r) {
    for (std::size_t n = r.begin(); n != r.end(); ++n) {
      const WallCell& w = m_wall_cells[n];
      const std::size_t i = w.index;
      const double k = floor_k(f.k[i]);
      double p_wall = 0.0, e_wall = 0.0;  // sums over the wall faces, weighted by fraction
      for (int d = 0; d < 3; ++d)
        for (int side = 0; side < 2; ++side) {
          const double fw = w.fraction[2 * d + side];
          if (fw <= 0.0) continue;
          const double y = 0.5 * g.width(d, w.cell[d]);
          double u_t2 = 0.0;  // tangential speed squared, relative to the wall
          const WallCondition& wall =
              bc.walls[static_cast<int>(side == 1 ? max_face(d) : min_face(d))];
          for (int a = 0; a < 3; ++a) {
            if (a == d) continue;
            const double rel = centre_velocity(g, f, a, i) -
                               (wall.kind == WallKind::moving ? wall.velocity[a] : 0.0);
            u_t2 += rel * rel;
          }
          if (two_layer) {
            p_wall += spalding_wall_production(fw, nu, y, std::sqrt(u_t2), c);
            e_wall += fw * two_layer_epsilon(k, y, nu, c);
          } else {
            p_wall += wall_production(fw, nu, k, y, std::sqrt(u_t2), c);
            e_wall += fw * wall_epsilon(k, y, c);
          }
        }
      m_production[i] = wall_cell_production(m_production[i], p_wall, w.share);
      m_fixed_epsilon[i] = two_layer ? floor_epsilon(wall_cell_epsilon(e_wall, w.share))
                                     : wall_cell_epsilon(e_wall, w.share);
    }
  });
}

// Assembles and solves one cell-centred transport equation for phi (k or epsilon).
double KEpsilonModel::transport(const Grid& g, const GasSettings& set, const Boundaries& bc,
                                GasFields& f, Field& phi, const Field& phi_old,
                                const std::array<Field, 3>& mass_flux, double dt, bool is_k) {
  const KEpsilonConstants& c = set.k_eps;
  const double rho = set.density, nu = set.viscosity / set.density;
  const double sigma = is_k ? c.sigma_k : c.sigma_eps;
  const double alpha = set.relax_turbulence;
  SevenPointSystem& sys = m_system;
  Field* nb[3][2] = {{&sys.a_w, &sys.a_e}, {&sys.a_s, &sys.a_n}, {&sys.a_b, &sys.a_t}};
  for_each_cell(g, [&](const Cell& cell, std::size_t i) {
    const double eps_g = f.void_fraction[i];
    if (!is_k && m_fixed_epsilon[i] >= 0.0) {  // wall function: epsilon fixed
      for (int d = 0; d < 3; ++d) (*nb[d][0])[i] = (*nb[d][1])[i] = 0.0;
      sys.a_p[i] = 1.0;
      sys.b[i] = m_fixed_epsilon[i];
      return;
    }
    double a_p = 0.0, b = 0.0, net_out = 0.0;
    const double vol = g.cell_volume(cell[0], cell[1], cell[2]);
    for (int d = 0; d < 3; ++d) {
      const std::size_t sd = g.stride(d);
      const double area = g.face_area(d, cell[0], cell[1], cell[2]);
      const Field& flux = mass_flux[d];
      for (int side = 0; side < 2; ++side) {
        const std::size_t j = side == 1 ? i + sd : i - sd;
        const double f_out = side == 1 ? flux[i] : -flux[i - sd];
        net_out += f_out;
        const double gam =
            rho * 0.5 *
            (eps_g * (nu + f.nu_t[i] / sigma) + f.void_fraction[j] * (nu + f.nu_t[j] / sigma));
        const bool boundary = cell[d] == (side == 1 ? g.cells[d] : 1);
        if (!boundary) {
          const double h = side == 1 ? g.gap(d, cell[d]) : g.gap(d, cell[d] - 1);
          const double coeff = face_coefficient(gam, area, h, f_out);
          (*nb[d][side])[i] = coeff;
          a_p += coeff;
          continue;
        }
        (*nb[d][side])[i] = 0.0;
        // Boundary: inlet part has a fixed value (diffusion over h/2 and the inflow);
        // walls and outlets zero gradient (an outflow leaves with the cell value).
        const Face face = side == 1 ? max_face(d) : min_face(d);
        const auto t = tangential_axes(face);
        const auto& o = bc.openings[static_cast<int>(face)];
        const std::size_t at = o.at(cell[t[0]] - 1, cell[t[1]] - 1);
        const double f_in = o.inlet_fraction[at];
        if (f_in > 0.0) {
          const double value = (is_k ? o.inlet_k[at] : o.inlet_epsilon[at]) / f_in;
          // Diffusion over h / 2 of the inlet part f_in of the face.
          const double coeff = face_coefficient(f_in * 2.0 * gam, area, g.width(d, cell[d]), f_out);
          a_p += coeff;
          b += coeff * value;
        }
      }
    }
    // The net outflow: the upwind coefficients above count only inflows.
    a_p += net_out;
    const double k = floor_k(f.k[i]), e = floor_epsilon(f.epsilon[i]);
    const LinearisedSource source = is_k
                                        ? k_source(eps_g, rho, m_production[i], k, e, vol)
                                        : epsilon_source(eps_g, rho, m_production[i], k, e, vol, c);
    b += source.b;
    a_p += source.a_p;
    if (dt > 0.0) {
      const double a_time = time_coefficient(rho, eps_g, vol, dt);
      a_p += a_time;
      b += a_time * phi_old[i];
    }
    if (!is_k && m_near_weight[i] > 0.0) {
      // Two-layer: the transported epsilon pulled towards the length scale's by the weight
      // (1 - lambda) / lambda of the diagonal, so the result is about lambda e_transport +
      // (1 - lambda) e_two_layer, continuous across Re_y* (a switch between a fixed and a
      // transported epsilon there left steady SIMPLE in a limit cycle).
      const double pull = m_near_weight[i] * a_p;
      a_p += pull;
      b += pull * m_near_epsilon[i];
    }
    const RelaxedDiagonal relaxed = under_relax(a_p, b, phi[i], alpha);
    sys.a_p[i] = relaxed.a_p;
    sys.b[i] = relaxed.b;
  });
  const double residual = scaled_residual(g, sys, phi);
  solve_red_black_sor(g, sys, phi, set.momentum_sor);
  if (is_k) {
    for_each_cell(g, [&](const Cell&, std::size_t i) { phi[i] = floor_k(phi[i]); });
  } else {
    for_each_cell(g, [&](const Cell&, std::size_t i) { phi[i] = floor_epsilon(phi[i]); });
  }
  return residual;
}

KEpsilonResiduals KEpsilonModel::update(const Grid& g, const GasSettings& set, const Boundaries& bc,
                                        GasFields& f, const GasFields& old,
                                        const std::array<Field, 3>& mass_flux, double dt) {
  compute_production(g, set, bc, f);
  KEpsilonResiduals r;
  r.k = transport(g, set, bc, f, f.k, old.k, mass_flux, dt, true);
  r.epsilon = transport(g, set, bc, f, f.epsilon, old.epsilon, mass_flux, dt, false);
  return r;
}

}  // namespace pollen::gas
