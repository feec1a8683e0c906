// GasSolver: the face mass fluxes and the momentum equations on the staggered control volumes
// (paper Eq. 4, volume-averaged; Versteeg & Malalasekera 2007, Secs. 5.6 and 6.3), assembled
// with kernels/gas/simple.hpp. Convection: upwind plus a deferred correction towards central
// differences. The assembly also leaves the d coefficients of the pressure correction.
#include <algorithm>
#include <cmath>

#include "kernels/gas/simple.hpp"
#include "kernels/gas/two_layer.hpp"
#include "kernels/gas/wall_functions.hpp"
#include "src/gas/cell_loops.hpp"
#include "src/gas/face_diffusivity.hpp"
#include "src/gas/gas_solver.hpp"

namespace pollen::gas {

// Mass fluxes rho eps_f u A on every face, boundary faces included.
void GasSolver::compute_mass_fluxes() {
  const Grid& g = m_grid;
  const double rho = m_settings.density;
  for (int a = 0; a < 3; ++a) {
    const std::size_t s = g.stride(a);
    const Field& u = m_f.velocity(a);
    const Field& eps = m_f.void_fraction;
    Field& flux = m_mass_flux[a];
    for_each_cell(g, [&](const Cell& c, std::size_t i) {
      const double area = g.face_area(a, c[0], c[1], c[2]);
      flux[i] = face_mass_flux(rho, eps[i], eps[i + s], u[i], area);
      if (c[a] == 1) flux[i - s] = face_mass_flux(rho, eps[i - s], eps[i], u[i - s], area);
    });
  }
}

// Momentum (finite volume on the staggered control volume of component `axis`; Versteeg &
// Malalasekera 2007, Secs. 5.6 and 6.3). Convection: upwind + deferred correction to central.
// The control volume of the face between cells c and c + e_a spans the centres of the two
// cells along a (gap) and cell c across; on graded axes its neighbours lie a cell width
// (along a) or a centre gap (across) away, and face values are the means of the two cells
// (eps, the fluxes split over the half cells: exact for the fluxes, whose halves add).
void GasSolver::assemble_momentum(int a, double dt) {
  const Grid& g = m_grid;
  const GasSettings& set = m_settings;
  const double rho = set.density, nu = set.viscosity / set.density;
  const std::size_t sa = g.stride(a);
  const Field& u = m_f.velocity(a);
  const Field& u_old = m_old.velocity(a);
  const Field& eps = m_f.void_fraction;
  const Field& nut = m_f.nu_t;
  const Field& tke = m_f.k;
  const Field& p = m_f.p;
  const Field& src = m_f.interphase_force[a];
  const Field& drag = m_f.interphase_drag[a];
  const bool turbulent = set.turbulence == TurbulenceModel::k_epsilon;
  const double alpha = set.relax_velocity;
  const double gamma = set.central_blend;
  // Across the faces between two interior centres the two-layer treatment takes the span's
  // conductance (face_diffusivity.hpp); the standard wall functions the plain mean of 4 cells.
  const bool wall_span = turbulent && set.wall_treatment == WallTreatment::two_layer;
  SevenPointSystem& sys = m_momentum[a];
  Field* nb[3][2] = {{&sys.a_w, &sys.a_e}, {&sys.a_s, &sys.a_n}, {&sys.a_b, &sys.a_t}};
  auto diffusivity = [&](std::size_t j) { return eps[j] * (nu + nut[j]); };  // eps (nu + nu_t)
  // On the edge of 4 cells along d above cell j (stride sd): the plain mean.
  auto edge_mean = [&](std::size_t j, std::size_t sd) {
    return 0.25 *
           (diffusivity(j) + diffusivity(j + sa) + diffusivity(j + sd) + diffusivity(j + sa + sd));
  };
  if (wall_span) {
    for (int d = 0; d < 3; ++d) {
      if (d == a) continue;
      Field& span = m_span_diffusivity[d];
      if (span.size() != eps.size()) span.assign(eps.size(), 0.0);
      const std::size_t sd = g.stride(d);
      for_each_cell(g, [&](const Cell& c, std::size_t j) {
        if (c[d] == g.cells[d]) return;  // the box surface: the wall law's
        const double lo = 0.5 * (diffusivity(j) + diffusivity(j + sa));
        const double hi = 0.5 * (diffusivity(j + sd) + diffusivity(j + sa + sd));
        span[j] = face_diffusivity(g, d, c[d], lo, hi, 0.5 * (tke[j] + tke[j + sa]),
                                   0.5 * (tke[j + sd] + tke[j + sa + sd]), nu, set.k_eps);
      });
    }
  }

  for_each_cell(g, [&](const Cell& c, std::size_t i) {
    for (int d = 0; d < 3; ++d) (*nb[d][0])[i] = (*nb[d][1])[i] = 0.0;
    if (c[a] == g.cells[a]) {  // the boundary face on the max side: a fixed value
      sys.a_p[i] = 1.0;
      sys.b[i] = u[i];
      return;
    }
    const double eps_f = 0.5 * (eps[i] + eps[i + sa]);
    double extent[3];  // of the control volume along each axis
    for (int d = 0; d < 3; ++d) extent[d] = d == a ? g.gap(a, c[a]) : g.width(d, c[d]);
    const double vol = extent[0] * extent[1] * extent[2];
    double a_p = 0.0, b = 0.0, net_out = 0.0, sum_nb = 0.0;
    for (int d = 0; d < 3; ++d) {
      const std::size_t sd = g.stride(d);
      const double area = d == 0   ? extent[1] * extent[2]
                          : d == 1 ? extent[0] * extent[2]
                                   : extent[0] * extent[1];
      // Node distances to the plus and minus neighbours (to the wall: half a cell).
      const double h_plus = d == a ? g.width(a, c[a] + 1) : g.gap(d, c[d]);
      const double h_minus = d == a ? g.width(a, c[a]) : g.gap(d, c[d] - 1);
      const Field& flux = m_mass_flux[d];
      // Outward mass fluxes through the plus and minus faces of the control volume.
      double f_plus, f_minus, gam_plus, gam_minus;
      if (d == a) {
        f_plus = 0.5 * (flux[i] + flux[i + sa]);
        f_minus = -0.5 * (flux[i - sa] + flux[i]);
        gam_plus = rho * eps[i + sa] * (nu + nut[i + sa]);
        gam_minus = rho * eps[i] * (nu + nut[i]);
      } else {
        f_plus = 0.5 * (flux[i] + flux[i + sa]);
        f_minus = -0.5 * (flux[i - sd] + flux[i - sd + sa]);
        if (wall_span) {  // on the box surface (c[d] at 1 or n) not used: the wall law's
          const Field& span = m_span_diffusivity[d];
          gam_plus = c[d] < g.cells[d] ? rho * span[i] : 0.0;
          gam_minus = c[d] > 1 ? rho * span[i - sd] : 0.0;
        } else {
          gam_plus = rho * edge_mean(i, sd);
          gam_minus = rho * edge_mean(i - sd, sd);
        }
      }
      net_out += f_plus + f_minus;
      for (int side = 0; side < 2; ++side) {
        const double f_out = side == 1 ? f_plus : f_minus;
        const double gam = side == 1 ? gam_plus : gam_minus;
        const double h = side == 1 ? h_plus : h_minus;
        const bool on_boundary = d != a && c[d] == (side == 1 ? g.cells[d] : 1);
        if (!on_boundary) {
          const std::size_t j = side == 1 ? i + sd : i - sd;
          const double coeff = face_coefficient(gam, area, h, f_out);
          (*nb[d][side])[i] = coeff;
          a_p += coeff;
          sum_nb += coeff;
          b -= deferred_correction(gamma, f_out, u[i], u[j]);
          continue;
        }
        // A control-volume face on the box surface, across the two boundary faces under
        // cells i and i + e_a: wall part (no-slip/moving: the wall value at h/2; slip: no
        // stress), inlet part (value 0: normal inflow), outlet part (zero gradient).
        const Face face = side == 1 ? max_face(d) : min_face(d);
        const auto& o = m_bc.openings[static_cast<int>(face)];
        const auto t = tangential_axes(face);
        auto opening = [&](const std::vector<double>& v) {
          const int ca = c[t[0]] - 1, cb = c[t[1]] - 1;
          const int ea = t[0] == a ? 1 : 0, eb = t[1] == a ? 1 : 0;
          return 0.5 * (v[o.at(ca, cb)] + v[o.at(ca + ea, cb + eb)]);
        };
        const double f_in = opening(o.inlet_fraction), f_outlet = opening(o.outlet_fraction);
        const WallCondition& wall = m_bc.walls[static_cast<int>(face)];
        const double f_wall = std::max(0.0, 1.0 - f_in - f_outlet);
        const double f_stress = (wall.kind == WallKind::slip ? 0.0 : f_wall) + f_in;
        const double u_wall = wall.kind == WallKind::moving ? wall.velocity[a] : 0.0;
        const double y_wall = 0.5 * g.width(d, c[d]);  // node to wall
        double gam_wall = gam;
        if (turbulent && set.wall_treatment == WallTreatment::two_layer) {
          // The tangential speed at the node: its own component and the mean of the four
          // faces of the third axis around it.
          const int b3 = 3 - a - d;
          const Field& ub = m_f.velocity(b3);
          const std::size_t sb = g.stride(b3);
          const double u_b = 0.25 * (ub[i] + ub[i - sb] + ub[i + sa] + ub[i + sa - sb]) -
                             (wall.kind == WallKind::moving ? wall.velocity[b3] : 0.0);
          const double u_a = u[i] - u_wall;
          const double u_t = std::sqrt(u_a * u_a + u_b * u_b);
          gam_wall = rho * eps_f * spalding_wall_viscosity(nu, u_t, y_wall, set.k_eps);
        } else if (turbulent) {
          const double k_p = 0.5 * (m_f.k[i] + m_f.k[i + sa]);
          gam_wall = rho * eps_f * wall_viscosity(nu, k_p, y_wall, set.k_eps);
        }
        const double d_wall = diffusion_conductance(gam_wall, area, y_wall);
        const double coeff = f_stress * d_wall + upwind_inflow(f_out);
        a_p += coeff;
        b += (wall.kind == WallKind::moving ? f_wall : 0.0) * d_wall * u_wall;
      }
    }
    a_p += net_out;
    double a_time = 0.0;
    if (dt > 0.0) {
      a_time = time_coefficient(rho, eps_f, vol, dt);
      b += a_time * u_old[i];
    }
    a_p += a_time;
    const double area_a = g.face_area(a, c[0], c[1], c[2]);
    b += eps_f * area_a * (p[i] - p[i + sa]);  // -eps grad p
    // Interphase force on the gas, implicit in u (stable for any gas step, however short the
    // gas's own drag response time rho eps / K). The share on a boundary face (the half
    // control volume against a wall or inlet) is held by the boundary's pressure, as the
    // floor holds a bed: nothing of it reaches the interior faces.
    b += vol * src[i];
    a_p += vol * drag[i];
    const RelaxedDiagonal relaxed = under_relax(a_p, b, u[i], alpha);
    sys.a_p[i] = relaxed.a_p;
    sys.b[i] = relaxed.b;
    m_d[a][i] = set.simplec ? simplec_d(eps_f, area_a, relaxed.a_p, sum_nb)
                            : simple_d(eps_f, area_a, relaxed.a_p);
  });
}

}  // namespace pollen::gas
