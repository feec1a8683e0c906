// GasSolver: construction (reference mass flow, initial turbulence) and the diagnostics of a
// solution (finiteness, patch flow rates, cell divergence). The solver's other members live by
// concern in gas_boundary_values.cpp, gas_momentum.cpp, gas_pressure_correction.cpp,
// gas_advance.cpp and gas_checkpoint.cpp.
#include "src/gas/gas_solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "src/gas/boundary_faces.hpp"

namespace pollen::gas {

double Residuals::max(bool with_turbulence) const {
  double m = std::max({continuity, momentum[0], momentum[1], momentum[2]});
  if (with_turbulence) m = std::max({m, k, epsilon});
  return m;
}

GasSolver::GasSolver(const Grid& grid, const GasSettings& settings, Boundaries boundaries)
    : m_grid(grid),
      m_settings(settings),
      m_bc(std::move(boundaries)),
      m_f(grid),
      m_old(grid),
      m_mass_flux{make_field(grid), make_field(grid), make_field(grid)},
      m_momentum{SevenPointSystem(grid), SevenPointSystem(grid), SevenPointSystem(grid)},
      m_d{make_field(grid), make_field(grid), make_field(grid)},
      m_pressure(grid),
      m_p_correction(make_field(grid)),
      m_k_epsilon(grid, m_bc) {
  // Reference mass flow for the continuity residual: the inflow, or for closed boxes
  // (a lid-driven cavity) the flow a moving wall's speed would carry through the largest face.
  double inflow = 0.0, wall_speed = 0.0;
  for (int f = 0; f < 6; ++f) {
    const auto& o = m_bc.openings[f];
    for (int ib = 0; ib < o.n_b; ++ib)
      for (int ia = 0; ia < o.n_a; ++ia)
        inflow += o.inflow_velocity[o.at(ia, ib)] *
                  grid.boundary_face_area(face_axis(static_cast<Face>(f)), ia, ib);
    for (double fo : o.outlet_fraction) m_has_outlet = m_has_outlet || fo > 0.0;
    for (double v : m_bc.walls[f].velocity) wall_speed = std::max(wall_speed, std::abs(v));
  }
  const double largest_face = std::max(
      {grid.size[0] * grid.size[1], grid.size[0] * grid.size[2], grid.size[1] * grid.size[2]});
  m_reference_mass_flow =
      settings.density * std::max(inflow, std::max(wall_speed, 1e-3) * largest_face);
  // k and epsilon start from a small uniform level: the inlet's, or a laminar-like floor.
  double k0 = 1e-8, eps0 = 1e-10;
  for (const auto& p : m_bc.patches)
    if (p.kind == PatchKind::inlet)
      k0 = std::max(k0, inlet_k(p)), eps0 = std::max(eps0, inlet_epsilon(p, settings.k_eps.c_mu));
  std::fill(m_f.k.begin(), m_f.k.end(), k0);
  std::fill(m_f.epsilon.begin(), m_f.epsilon.end(), eps0);
  update_eddy_viscosity();
  apply_boundaries();
  m_old = m_f;
}

void GasSolver::check_finite() const {
  const Grid& g = m_grid;
  const std::pair<const char*, const Field*> fields[] = {
      {"u", &m_f.u},      {"v", &m_f.v}, {"w", &m_f.w},
      {"p", &m_f.p},      {"k", &m_f.k}, {"epsilon", &m_f.epsilon},
      {"nu_t", &m_f.nu_t}};
  for (const auto& [name, field] : fields)
    for (int k = 1; k <= g.nz(); ++k)
      for (int j = 1; j <= g.ny(); ++j)
        for (int i = 1; i <= g.nx(); ++i)
          if (!std::isfinite((*field)[g.index(i, j, k)]))
            throw GasNotConverged(fmt::format(
                "gas field '{}' is not finite in cell ({}, {}, {}) at gas step {} (t = {:.6g} s); "
                "reduce the time step or the under-relaxation factors",
                name, i, j, k, m_steps, m_time));
}

namespace {
// body(fraction, area, u_out) for each cell face of a patch, in the order of its face list
// (build_boundaries): the share of the face the patch covers, the face's area and the
// velocity out of the box through the covered part (-speed on an inlet; on an outlet the
// boundary velocity, an area average over the face's covered parts, split per open area).
template <class Body>
void for_each_patch_face(const Grid& g, const Boundaries& bc, const GasFields& fields,
                         std::size_t patch, Body&& body) {
  const Patch& p = bc.patches.at(patch);
  const PatchFaces& pf = bc.patch_faces.at(patch);
  const BoxFace side = box_face(g, bc, p.face);
  const double out = -side.into;
  const Field& u = fields.velocity(side.axis);
  const FaceOpenings& o = side.openings;
  for (std::size_t n = 0; n < pf.fraction.size(); ++n) {
    const double area = g.boundary_face_area(side.axis, pf.a[n], pf.b[n]);
    if (p.kind == PatchKind::inlet) {
      body(pf.fraction[n], area, -p.speed);
      continue;
    }
    const BoundaryFace f = side.face_at(pf.a[n], pf.b[n]);
    const double face_u = u[f.at_layer(side.boundary)];
    body(pf.fraction[n], area, (out * face_u + o.inflow_velocity[f.at]) / o.outlet_fraction[f.at]);
  }
}
}  // namespace

double GasSolver::patch_outflow(std::size_t patch) const {
  double q = 0.0;
  for_each_patch_face(m_grid, m_bc, m_f, patch, [&](double fraction, double area, double u_out) {
    q += fraction * u_out * area;
  });
  return q;
}

PatchFlowParts GasSolver::patch_flow_parts(std::size_t patch) const {
  PatchFlowParts parts;
  for_each_patch_face(m_grid, m_bc, m_f, patch, [&](double fraction, double area, double u_out) {
    const double a = fraction * area;
    parts.area += a;
    if (u_out >= 0.0) {
      parts.outflow += u_out * a;
    } else {
      parts.backflow -= u_out * a;
      parts.backflow_area += a;
    }
  });
  return parts;
}

double GasSolver::kinetic_energy() const {
  const Grid& g = m_grid;
  double e = 0.0;
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i) {
        const std::size_t c = g.index(i, j, k);
        double u2 = 0.0;
        for (int d = 0; d < 3; ++d) {
          const Field& u = m_f.velocity(d);
          const double uc = 0.5 * (u[c] + u[c - g.stride(d)]);
          u2 += uc * uc;
        }
        e += 0.5 * m_settings.density * m_f.void_fraction[c] * u2 * g.cell_volume(i, j, k);
      }
  return e;
}

double GasSolver::max_cell_divergence() const {
  const Grid& g = m_grid;
  double worst = 0.0;
  for (int k = 1; k <= g.nz(); ++k)
    for (int j = 1; j <= g.ny(); ++j)
      for (int i = 1; i <= g.nx(); ++i) {
        const std::size_t c = g.index(i, j, k);
        double div = 0.0;
        for (int d = 0; d < 3; ++d) {
          const std::size_t s = g.stride(d);
          const Field& u = m_f.velocity(d);
          const Field& e = m_f.void_fraction;
          const double area = g.face_area(d, i, j, k);
          div += (0.5 * (e[c] + e[c + s]) * u[c] - 0.5 * (e[c] + e[c - s]) * u[c - s]) * area;
        }
        worst = std::max(worst, std::abs(div));
      }
  return worst * m_settings.density / m_reference_mass_flow;
}

}  // namespace pollen::gas
