// The CoupledSystem's near-wall options (docs/near_wall.md): the diffusion smoothing's seen
// velocity and deposit, the eddies of the turbulent dispersion, the lift forces and the fluid
// torque, the wall correction of the drag. The scheme they plug into is coupled_system.cpp.
#include <algorithm>
#include <cmath>

#include "kernels/coupling/lift_and_spin.hpp"
#include "kernels/coupling/wall_drag.hpp"
#include "kernels/geometry/sphere.hpp"
#include "src/coupling/coupled_system.hpp"
#include "src/gas/cell_loops.hpp"
#include "src/gas/velocity_gradient.hpp"
#include "src/util/parallel.hpp"

namespace pollen::coupling {

// From the gas state at the start of the interval: the eddies age by one interval (the one that
// ended: eddies are met at coupling times, so an interaction time is rounded up to whole
// intervals); the crossing time takes the slip to the mean seen velocity and the Stokes
// response time of the real particle, rho_p d^2 / (18 mu).
void CoupledSystem::update_eddies() {
  const gas::GasFields& f = m_gas->fields();
  const gas::GasSettings& gs = m_gas->settings();
  ParticleStore& p = m_dem->particles();
  m_dispersion->prepare(m_gas->grid(), m_gas->boundaries(), f.k, f.epsilon,
                        gs.viscosity / gs.density, gs.k_eps);
  const auto seen = stencil();
  const CoarseGrain cg = m_settings.coarse_grain;
  auto slip = [&](std::size_t i) {
    const double v[3] = {p.vx[i], p.vy[i], p.vz[i]};
    double s2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double s = gas_velocity(seen(i, a), seen_velocity(a)) - v[a];
      s2 += s * s;
    }
    return std::sqrt(s2);
  };
  auto tau_p = [&](std::size_t i) {
    const double d = 2.0 * static_cast<double>(p.radius[i]);
    const double rho_p =
        1.0 / (static_cast<double>(p.inv_mass[i]) * sphere_volume_from_diameter(d));
    const double d_real = cg.real_diameter(d);
    return rho_p * d_real * d_real / (18.0 * gs.viscosity);
  };
  const double elapsed = m_settings.dem_steps_per_gas_step * m_dem->config().dt;
  m_dispersion->update(p, elapsed, slip, tau_p, m_offset);
}

// The gas vorticity at the particle: its cell's velocity gradient (velocity_gradient.hpp), and
// with the wall law, in a near-wall half cell, the wall-normal derivative of each tangential
// component from the law at the particle's height (the seen velocity times the factor's log
// slope). Parcels: the forces of alpha^3 real particles with the real diameter; the spin a
// real particle has is alpha times the parcel's (a rolling parcel turns alpha times slower),
// and the torque on the parcel is alpha^4 that on a real one at the real spin: T_parcel =
// alpha^5 c_w (W_gas / alpha - w_parcel), stored as its coefficient and target.
void CoupledSystem::add_lift_and_torque(std::size_t i, const double (&slip)[3],
                                        double (&force)[3]) {
  const gas::Grid& g = m_gas->grid();
  const gas::GasFields& f = m_gas->fields();
  const gas::GasSettings& gs = m_gas->settings();
  ParticleStore& p = m_dem->particles();
  const auto c = cell_of(g, p.x[i], p.y[i], p.z[i]);
  double grad[3][3];
  gas::cell_velocity_gradient(g, f, c, g.index(c[0], c[1], c[2]), grad);
  if (m_settings.gas_velocity == GasVelocityAtParticle::wall_law) {
    const std::array<double, 3> x{p.x[i], p.y[i], p.z[i]};
    for (int n = 0; n < 3; ++n) {
      const int side = wall_half_cell(g, m_wall_law.no_slip, n, x[n]);
      if (side < 0) continue;
      const double log_slope = (side ? -1.0 : 1.0) * double(m_wall_law.log_slope[n][i]);
      for (int a = 0; a < 3; ++a)
        if (a != n) grad[a][n] = gas_velocity(stencil()(i, a), f.velocity(a)) * log_slope;
    }
  }
  const Vec vorticity{grad[2][1] - grad[1][2], grad[0][2] - grad[2][0], grad[1][0] - grad[0][1]};
  const CoarseGrain cg = m_settings.coarse_grain;
  const double d = cg.real_diameter(2.0 * static_cast<double>(p.radius[i]));
  const double rho = gs.density, mu = gs.viscosity, per = cg.parcel_fluid_force_factor();
  const Vec s{slip[0], slip[1], slip[2]};
  const Vec spin{0.5 * vorticity[0] - cg.alpha * p.wx[i], 0.5 * vorticity[1] - cg.alpha * p.wy[i],
                 0.5 * vorticity[2] - cg.alpha * p.wz[i]};
  if (m_settings.lift.saffman) {
    const Vec l = saffman_mei_lift(d, rho, mu, s, vorticity);
    for (int a = 0; a < 3; ++a) force[a] += per * l[a];
  }
  if (m_settings.lift.magnus) {
    const Vec l = magnus_lift(d, rho, mu, s, spin);
    for (int a = 0; a < 3; ++a) force[a] += per * l[a];
  }
  if (m_settings.lift.torque) {
    const double alpha = cg.alpha;
    const double a5 = alpha * alpha * alpha * alpha * alpha;
    const double near_wall = m_settings.wall_drag_correction ? double(m_wall_torque[i]) : 1.0;
    p.torque_coefficient[i] =
        static_cast<float>(near_wall * a5 * fluid_torque_coefficient(d, rho, mu, norm(spin)));
    p.spin_target_x[i] = static_cast<float>(0.5 * vorticity[0] / alpha);
    p.spin_target_y[i] = static_cast<float>(0.5 * vorticity[1] / alpha);
    p.spin_target_z[i] = static_cast<float>(0.5 * vorticity[2] / alpha);
  }
}

// Per particle, the centre's distance h_n to the nearer stationary no-slip wall along each axis
// n: component a of the drag gets the product of f_F(a / h_n) over n != a (the walls it is
// parallel to), the fluid torque the product of f_T over all three. A parcel counts as one
// sphere of its own radius (its bottom layer of real particles touches the wall: an upper
// bound on the wall's effect).
void CoupledSystem::compute_wall_drag_factors() {
  const gas::Grid& g = m_gas->grid();
  const ParticleStore& p = m_dem->particles();
  const auto no_slip = stationary_no_slip_faces(m_gas->boundaries());
  for (auto& f : m_wall_drag) f.resize(p.size());
  m_wall_torque.resize(p.size());
  parallel_for(tbb::blocked_range<std::size_t>(0, p.size(), 4096),
               [&](const tbb::blocked_range<std::size_t>& r) {
                 for (std::size_t i = r.begin(); i != r.end(); ++i) {
                   const double x[3] = {p.x[i], p.y[i], p.z[i]};
                   const double a = static_cast<double>(p.radius[i]);
                   double drag[3], torque = 1.0;
                   for (int n = 0; n < 3; ++n) {
                     double h = HUGE_VAL;
                     if (no_slip[2 * n]) h = std::min(h, x[n]);
                     if (no_slip[2 * n + 1]) h = std::min(h, g.size[n] - x[n]);
                     const double proximity = h < HUGE_VAL ? wall_proximity(a, h) : 0.0;
                     drag[n] = wall_drag_factor(proximity);
                     torque *= wall_torque_factor(proximity);
                   }
                   for (int c = 0; c < 3; ++c)
                     m_wall_drag[c][i] = static_cast<float>(drag[(c + 1) % 3] * drag[(c + 2) % 3]);
                   m_wall_torque[i] = static_cast<float>(torque);
                 }
               });
}

// u_c = (u_lo + u_hi) / 2 per cell (the plain mean: the smoothed eps has no jumps for the
// eps-weighted mean of the cell method to bridge), smoothed. With the deposit below this is
// one linear map and its transpose: particle i sees (D M u)_c(i) and the gas gets M^T D of
// the drag per cell, so sum_f V (E_f - K_f u_f) = -sum_i F_i as for the other stencils
// (D symmetric and sum-preserving, M^T sum-preserving).
void CoupledSystem::smooth_seen_velocity() {
  const gas::Grid& g = m_gas->grid();
  const gas::GasFields& f = m_gas->fields();
  for (int a = 0; a < 3; ++a) {
    gas::Field& seen = m_seen_velocity[a];
    seen.assign(g.padded_size(), 0.0);
    const gas::Field& u = f.velocity(a);
    const std::size_t s = g.stride(a);
    gas::for_each_cell(g,
                       [&](const gas::Cell&, std::size_t i) { seen[i] = 0.5 * (u[i - s] + u[i]); });
  }
  m_smoothing->apply(DiffusionSmoothing::Content::values,
                     {&m_seen_velocity[0], &m_seen_velocity[1], &m_seen_velocity[2]});
  m_seen_velocity_current = true;
}

// The drag per cell (the own-cell stencil puts K and E at cell indices; K is the same for the
// three axes, so it is smoothed once), smoothed, then handed to the faces: each cell gives
// half to each of its two faces along the axis (boundary faces get half of their one cell).
void CoupledSystem::deposit_smoothed_drag() {
  const gas::Grid& g = m_gas->grid();
  ParticleStore& p = m_dem->particles();
  gas::GasFields& f = m_gas->fields();
  auto& K = f.interphase_drag;
  auto& E = f.interphase_force;
  m_deposit.drag_on_faces(g, p, p.drag_coefficient, stencil(), K, E, offsets(), drag_factors());
  m_smoothing->apply(DiffusionSmoothing::Content::amounts, {&K[0], &E[0], &E[1], &E[2]});
  const gas::Field cell_k = K[0];
  for (int a = 0; a < 3; ++a) {
    const gas::Field cell_e = E[a];
    std::fill(K[a].begin(), K[a].end(), 0.0);
    std::fill(E[a].begin(), E[a].end(), 0.0);
    const std::size_t s = g.stride(a);
    // Faces of axis a: layers 0..n along a (the ghost cells beside them hold no deposit).
    const int lo[3] = {a == 0 ? 0 : 1, a == 1 ? 0 : 1, a == 2 ? 0 : 1};
    for (int k = lo[2]; k <= g.nz(); ++k)
      for (int j = lo[1]; j <= g.ny(); ++j)
        for (int i = lo[0]; i <= g.nx(); ++i) {
          const std::size_t at = g.index(i, j, k);
          // Graded cells: the cells held amounts (drag_on_faces), each face's share is one
          // per unit volume of its own control volume.
          const double inv = g.uniform() ? 1.0 : 1.0 / g.face_volume(a, i, j, k);
          K[a][at] = 0.5 * (cell_k[at] + cell_k[at + s]) * inv;
          E[a][at] = 0.5 * (cell_e[at] + cell_e[at + s]) * inv;
        }
  }
}

}  // namespace pollen::coupling
