// GasSolver: the boundary values (normal velocities of the boundary faces, ghost cells, the
// outlets' velocity and pressure) and the body force folded into the modified pressure. The
// conditions themselves are described in boundaries.hpp.
#include <algorithm>

#include "kernels/gas/simple.hpp"
#include "src/gas/boundary_faces.hpp"
#include "src/gas/gas_solver.hpp"

namespace pollen::gas {

void GasSolver::apply_boundaries() {
  // Normal velocity on every boundary face: walls 0, inlets their inflow (into the box), the
  // open part of outlets as last computed (update_outlet_velocities).
  for_each_box_face(m_grid, m_bc, [&](const BoxFace& side) {
    Field& u = m_f.velocity(side.axis);
    const FaceOpenings& o = side.openings;
    for_each_boundary_face(side, [&](const BoundaryFace& f) {
      if (o.outlet_fraction[f.at] > 0.0) return;  // set by update_outlet_velocities
      u[f.at_layer(side.boundary)] = side.into * o.inflow_velocity[f.at];
    });
  });
  update_ghosts();
}

// Ghost cells: for each field, the value beyond the wall such that the average of ghost and
// first interior value is the boundary value (or equal to the interior for zero gradient).
void GasSolver::update_ghosts() {
  for_each_box_face(m_grid, m_bc, [&](const BoxFace& side) {
    const FaceOpenings& o = side.openings;
    const WallCondition& wall = side.wall;
    for_each_boundary_face(side, [&](const BoundaryFace& f) {
      const std::size_t gi = f.at_layer(side.ghost), ii = f.at_layer(side.inner);
      const std::size_t at = f.at;
      const double f_in = o.inlet_fraction[at], f_out = o.outlet_fraction[at];
      const double f_wall = std::max(0.0, 1.0 - f_in - f_out);
      // Tangential velocity components: wall value on the wall part (or slip), 0 on
      // inlets (normal inflow), zero gradient on outlets.
      for (int a : side.t) {
        Field& u = m_f.velocity(a);
        const double ui = u[ii];
        const double uw = wall.kind == WallKind::moving ? wall.velocity[a] : 0.0;
        const double wall_value = wall.kind == WallKind::slip ? ui : 2.0 * uw - ui;
        u[gi] = f_wall * wall_value + f_in * (-ui) + f_out * ui;
      }
      // Cell-centred scalars. Pressure: zero gradient at walls and inlets, the outlet
      // pressure on outlets. k, epsilon: inlet values, zero gradient elsewhere (wall
      // functions fix the wall-adjacent cells themselves).
      const double p_out = f_out > 0.0 ? outlet_modified_pressure(side.face, f.ia, f.ib,
                                                                  o.outlet_pressure[at] / f_out)
                                       : 0.0;
      m_f.p[gi] = (1.0 - f_out) * m_f.p[ii] + f_out * (2.0 * p_out - m_f.p[ii]);
      if (f_in > 0.0) {
        const double k_in = o.inlet_k[at] / f_in, e_in = o.inlet_epsilon[at] / f_in;
        m_f.k[gi] = (1.0 - f_in) * m_f.k[ii] + f_in * (2.0 * k_in - m_f.k[ii]);
        m_f.epsilon[gi] = (1.0 - f_in) * m_f.epsilon[ii] + f_in * (2.0 * e_in - m_f.epsilon[ii]);
      } else {
        m_f.k[gi] = m_f.k[ii];
        m_f.epsilon[gi] = m_f.epsilon[ii];
      }
      m_f.nu_t[gi] = m_f.nu_t[ii];
    });
  });
  set_void_fraction_ghosts(m_f.void_fraction);
}

void GasSolver::set_void_fraction_ghosts(Field& eps) const {
  for_each_box_face(m_grid, m_bc, [&](const BoxFace& side) {
    for_each_boundary_face(side, [&](const BoundaryFace& f) {
      const double inner = eps[f.at_layer(side.inner)];
      const double f_in = side.openings.inlet_fraction[f.at];
      eps[f.at_layer(side.ghost)] = inner + f_in * 2.0 * (1.0 - inner);
    });
  });
}

// Outlet faces: the velocity of the open part is the zero-gradient extrapolation of the first
// interior face, plus the SIMPLE pressure-driven part d (p_P - p_out) (OpenFOAM's fixed
// pressure / zero-gradient velocity outlet in its SIMPLE form). The d coefficient of an outlet
// face is stored in m_d at the face position (distance from the cell centre: h / 2).
void GasSolver::update_outlet_velocities() {
  if (!m_has_outlet) return;
  const Grid& g = m_grid;
  for_each_box_face(g, m_bc, [&](const BoxFace& side) {
    const int a = side.axis;
    Field& u = m_f.velocity(a);
    const FaceOpenings& o = side.openings;
    const int adjacent = side.is_max ? g.cells[a] - 1 : 1;  // first interior face
    const double out = side.is_max ? 1.0 : -1.0;            // sign of a velocity out of the box
    for_each_boundary_face(side, [&](const BoundaryFace& f) {
      const std::size_t at = f.at;
      const double f_out = o.outlet_fraction[at];
      if (f_out <= 0.0) return;
      const std::size_t bi = f.at_layer(side.boundary);
      const std::size_t ni = f.at_layer(adjacent);
      const std::size_t ci = f.at_layer(side.inner);
      const double p_out =
          outlet_modified_pressure(side.face, f.ia, f.ib, o.outlet_pressure[at] / f_out);
      // SIMPLE d with the a_p of the adjacent interior momentum node; twice the void
      // fraction as the pressure difference acts over half a cell.
      const double area = g.boundary_face_area(a, f.ia, f.ib);
      const double a_p = g.cells[a] > 1 ? m_momentum[a].a_p[ni] : 0.0;
      const double d_open = a_p > 0.0 ? simple_d(2.0 * m_f.void_fraction[ci], area, a_p) : 0.0;
      const double u_open = (g.cells[a] > 1 ? u[ni] : 0.0) + out * d_open * (m_f.p[ci] - p_out);
      u[bi] = -out * o.inflow_velocity[at] + f_out * u_open;
      m_d[a][bi] = f_out * d_open;
    });
  });
}

// The uniform body force rho (g - a_frame) is absorbed into the modified pressure
// p_m = p - rho (g - a_frame).x: since it is multiplied by eps like grad p, the two combine
// exactly, -eps grad p + eps rho b = -eps grad p_m, and a hydrostatic state costs SIMPLE
// nothing. It returns at the outlets: by default (docs/case.md) they vent to an ambient at rest in
// the lab, p_ambient = pressure + rho g.x, so p_m = pressure + rho a_frame.x there; with
// gas.outlet_pressure = "box_frame" the ambient shares the box's body force and p_m = pressure.
std::array<double, 3> GasSolver::body_acceleration() const {
  const auto a = m_settings.frame_acceleration.at(m_time);
  return {m_settings.gravity[0] - a[0], m_settings.gravity[1] - a[1], m_settings.gravity[2] - a[2]};
}

double GasSolver::outlet_modified_pressure(Face face, int ia, int ib, double pressure) const {
  if (m_settings.outlet_in_box_frame) return pressure;
  const Grid& g = m_grid;
  const auto t = tangential_axes(face);
  std::array<double, 3> x{};
  x[face_axis(face)] = face_is_max(face) ? g.size[face_axis(face)] : 0.0;
  x[t[0]] = g.centre(t[0], ia + 1);
  x[t[1]] = g.centre(t[1], ib + 1);
  const auto a = m_settings.frame_acceleration.at(m_time);
  return pressure + m_settings.density * (a[0] * x[0] + a[1] * x[1] + a[2] * x[2]);
}

Field GasSolver::static_pressure() const {
  const Grid& g = m_grid;
  const auto b = body_acceleration();
  Field p = m_f.p;
  for (int k = 0; k <= g.nz() + 1; ++k)
    for (int j = 0; j <= g.ny() + 1; ++j)
      for (int i = 0; i <= g.nx() + 1; ++i) {
        const double x = g.centre(0, i), y = g.centre(1, j), z = g.centre(2, k);
        p[g.index(i, j, k)] += m_settings.density * (b[0] * x + b[1] * y + b[2] * z);
      }
  return p;
}

}  // namespace pollen::gas
