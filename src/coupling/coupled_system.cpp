#include "src/coupling/coupled_system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "kernels/coupling/drag_reading.hpp"
#include "kernels/geometry/sphere.hpp"
#include "src/dem/blow_up.hpp"
#include "src/gas/cell_loops.hpp"
#include "src/gas/probes.hpp"
#include "src/util/parallel.hpp"

namespace pollen::coupling {

CoupledSystem::CoupledSystem(std::unique_ptr<DemSystem> dem, std::unique_ptr<gas::GasSolver> gas,
                             const CouplingSettings& settings)
    : m_dem(std::move(dem)),
      m_gas(std::move(gas)),
      m_settings(settings),
      m_void_fraction(gas::make_field(m_gas->grid(), 1.0)) {
  if (m_settings.dem_steps_per_gas_step < 1)
    throw std::invalid_argument("coupling: dem_steps_per_gas_step must be at least 1");
  m_dem->particles().enable_fluid_force();
  m_initial = m_dem->particles().size();
  if (m_settings.void_fraction == VoidFractionMethod::diffusion)
    m_smoothing.emplace(m_gas->grid(), m_settings.diffusion);
  if (m_settings.lift.torque) m_dem->particles().enable_fluid_torque();
  if (m_settings.dispersion.model == DispersionModel::eddy_interaction) {
    m_dem->particles().enable_eddies();
    m_dispersion.emplace(m_settings.dispersion);
  }
  // The particles are there from t = 0: the gas starts with their void fraction at both time
  // levels, so the first gas step sees no d(eps)/dt from their sudden appearance.
  if (two_way())
    m_deposit.void_fraction(m_gas->grid(), m_dem->particles(), m_settings.void_fraction,
                            m_void_fraction, smoothing());
  m_gas->set_void_fraction_ghosts(m_void_fraction);
  m_gas->initialise_void_fraction(m_void_fraction);
  for (const auto& p : m_gas->boundaries().patches) {
    if (p.kind != gas::PatchKind::outlet) continue;
    m_out.names.push_back(p.name);
    m_out.counts.push_back(0);
  }
}

// The stages of one DEM step of the coupled system (coupled_system.hpp): at the start of a
// coupling interval the particles that left go and the phases are coupled; then the DEM
// steps with the fluid force held and the particles crossing an outlet are counted.
void CoupledSystem::step() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  const bool interval_starts =
      m_dem->steps() % static_cast<std::uint64_t>(m_settings.dem_steps_per_gas_step) == 0;
  drop_leaving_particles(interval_starts);
  if (interval_starts) {
    check_particle_count(true);
    couple();
  }
  const auto t1 = clock::now();
  m_dem->step();
  count_outflow();
  m_coupling_seconds += std::chrono::duration<double>(t1 - t0).count();
  m_dem_seconds += std::chrono::duration<double>(clock::now() - t1).count();
}

// Particles that left during the last interval go at the start of the next one (a re-sort),
// so that neither the void fraction nor the drag sees them; within an interval, whenever the
// DEM re-sorts anyway (removal is then free).
void CoupledSystem::drop_leaving_particles(bool interval_starts) {
  if (m_leaving.empty()) return;
  if (interval_starts) {
    m_dem->remove(m_leaving);
    m_leaving.clear();
    m_dem->prepare_neighbours();
    m_pending = 0;
  } else if (m_dem->rebuild_due()) {
    m_dem->remove(m_leaving);
    m_leaving.clear();
    m_pending = 0;
  }
}

// One way (CouplingMode::one_way): eps stays 1 and nothing is deposited, the interphase
// fields keep the zeros they were made with; the particles' force is computed as always.
void CoupledSystem::couple() {
  const gas::Grid& g = m_gas->grid();
  const double smallest =
      two_way() ? m_deposit.void_fraction(g, m_dem->particles(), m_settings.void_fraction,
                                          m_void_fraction, smoothing())
                : 1.0;
  m_gas->set_void_fraction_ghosts(m_void_fraction);
  if (smallest < m_settings.min_void_fraction)
    throw std::runtime_error(fmt::format(
        "coupling at t = {:.6g} s: void fraction {:.4f} in some gas cell is below "
        "coupling.min_void_fraction = {}; the drag laws do not hold there (a gas cell smaller "
        "than a few particles, or particles packed into a corner)",
        time(), smallest, m_settings.min_void_fraction));
  if (m_settings.gas_velocity == GasVelocityAtParticle::wall_law)
    compute_wall_law_factors(g, m_gas->boundaries(), m_gas->fields().k,
                             m_gas->settings().viscosity / m_gas->settings().density,
                             m_gas->settings().k_eps, m_dem->particles(), m_wall_law);
  // Drag coefficients from the gas state at the start of the interval and the new void
  // fraction (the gas keeps the old one until its step, for d(eps)/dt); the gas step takes
  // the drag implicitly; the particles' force then uses the gas velocity it ended with.
  compute_drag_coefficients();
  ParticleStore& p = m_dem->particles();
  gas::GasFields& f = m_gas->fields();
  if (two_way() && m_smoothing)
    deposit_smoothed_drag();
  else if (two_way())
    m_deposit.drag_on_faces(g, p, p.drag_coefficient, stencil(), f.interphase_drag,
                            f.interphase_force, offsets(), drag_factors());
  const double dt_gas = m_settings.dem_steps_per_gas_step * m_dem->config().dt;
  if (m_settings.mode != CouplingMode::frozen) {
    m_last_gas = m_gas->step(dt_gas, &m_void_fraction);
    m_seen_velocity_current = false;
  }
  compute_fluid_forces();
  m_dem->set_frame_acceleration([&] {
    const auto a = m_gas->settings().frame_acceleration.at(m_dem->time());
    return Vec3<double>{a[0], a[1], a[2]};
  }());
}

ParticleVelocityStencil CoupledSystem::stencil() const {
  return {m_dem->particles(),      m_gas->grid(), m_void_fraction,
          m_settings.gas_velocity, &m_wall_law,   m_smoothing.has_value()};
}

const gas::Field& CoupledSystem::seen_velocity(int axis) const {
  return m_smoothing ? m_seen_velocity[axis] : m_gas->fields().velocity(axis);
}

double CoupledSystem::void_fraction_at(std::size_t i) const {
  const ParticleStore& p = m_dem->particles();
  const gas::Grid& g = m_gas->grid();
  const std::array<double, 3> x{p.x[i], p.y[i], p.z[i]};
  if (m_settings.void_fraction == VoidFractionMethod::smoothed)
    return gas::sample(g, m_void_fraction, -1, x);
  const auto c = cell_of(g, x[0], x[1], x[2]);
  return m_void_fraction[g.index(c[0], c[1], c[2])];
}

// n of Eq. 5 as printed for particle i: the real particles of its cell, from the void
// fraction its drag law took (drag_reading.hpp).
double CoupledSystem::whole_cell_drag_factor(std::size_t i) const {
  const ParticleStore& p = m_dem->particles();
  const gas::Grid& g = m_gas->grid();
  const auto c = cell_of(g, p.x[i], p.y[i], p.z[i]);
  const double d = m_settings.coarse_grain.real_diameter(2.0 * static_cast<double>(p.radius[i]));
  return particles_in_cell(void_fraction_at(i), g.cell_volume(c[0], c[1], c[2]),
                           sphere_volume_from_diameter(d));
}

// c_i of F_i = c_i (u_g - v_i): beta V_p / (1 - eps) of Eq. 5 (drag.hpp), at the slip of the
// start of the interval (Re in beta), stored as float in the drag-coefficient scratch column
// for the deposit and compute_fluid_forces() of this coupling (particle_store.hpp).
void CoupledSystem::compute_drag_coefficients() {
  const double rho = m_gas->settings().density, mu = m_gas->settings().viscosity;
  ParticleStore& p = m_dem->particles();
  // Scratch: sized to the particles here (after a removal it shrinks in place; after a
  // restore, which does not carry it, it is allocated again).
  p.drag_coefficient.resize(p.size());
  const CoarseGrain cg = m_settings.coarse_grain;
  // The gas has not changed since the last interval's forces smoothed its velocity (only the
  // gas step changes it); after a restore, or at the start, it is smoothed here.
  if (m_smoothing && !m_seen_velocity_current) smooth_seen_velocity();
  if (m_dispersion) update_eddies();
  if (m_settings.wall_drag_correction) compute_wall_drag_factors();
  const auto seen = stencil();
  parallel_for(
      tbb::blocked_range<std::size_t>(0, p.size(), 4096),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const double v[3] = {p.vx[i], p.vy[i], p.vz[i]};
          double speed2 = 0.0;
          for (int a = 0; a < 3; ++a) {
            const double slip = gas_velocity(seen(i, a), seen_velocity(a)) + offset(a, i) - v[a];
            speed2 += slip * slip;
          }
          // A parcel feels the drag of the alpha^3 real particles it stands for,
          // each with the real diameter (Sakai & Koshizuka 2009; alpha = 1: one).
          const double d = 2.0 * static_cast<double>(p.radius[i]);
          p.drag_coefficient[i] = static_cast<float>(
              cg.parcel_fluid_force_factor() *
              drag_coefficient_per_particle(void_fraction_at(i), std::sqrt(speed2),
                                            cg.real_diameter(d), rho, mu, m_settings.drag));
        }
      });
}

// F_i = c_i (u_g - v_i) with the gas velocity after the step, through the same stencil the
// deposit used (so sum_i F_i = -sum_f V (E_f - K_f u_f) exactly), plus the optional
// pressure-gradient force -V_p grad p. That one is not deposited: the gas already feels its
// reaction through -eps grad p (model A; the two add up to the mixture's -grad p).
void CoupledSystem::compute_fluid_forces() {
  const gas::Grid& g = m_gas->grid();
  const gas::GasFields& f = m_gas->fields();
  const double rho = m_gas->settings().density;
  ParticleStore& p = m_dem->particles();
  if (m_smoothing && !m_seen_velocity_current) smooth_seen_velocity();
  const auto seen = stencil();
  const bool lift = m_settings.lift.any();
  const bool whole_cell = m_settings.drag_reading == DragReading::eq5_as_printed;
  const double interval = m_settings.dem_steps_per_gas_step * m_dem->config().dt;
  // grad p_m on the faces, for the pressure-gradient force: on the interior faces from the
  // pressures either side; on a boundary face from the balance of the half control volume
  // between it and the cell centre, -eps_c grad p + 2 S_f = 0 with S_f = E_f - K_f u_f the
  // drag on the gas there (its reaction is the boundary's pressure; the ghost pressure is
  // only a boundary device); in the ghost columns beside the box (read by the tangential
  // interpolation) that of the face next to them. With these, the gas's eps grad p and the
  // particles' share add up to the mixture's grad p on every face, boundary faces included.
  std::array<gas::Field, 3> grad;
  const auto body = m_gas->body_acceleration();
  if (m_settings.pressure_gradient_force) {
    for (int a = 0; a < 3; ++a) {
      grad[a] = gas::make_field(g);
      const int n = g.cells[a];
      const std::size_t s = g.stride(a);
      const gas::Field& u = f.velocity(a);
      auto boundary = [&](std::size_t face, std::size_t cell) {
        const double source = f.interphase_force[a][face] - f.interphase_drag[a][face] * u[face];
        return 2.0 * source / m_void_fraction[cell];
      };
      gas::for_each_cell(g, [&](const gas::Cell& c, std::size_t i) {
        if (c[a] < n) grad[a][i] = (f.p[i + s] - f.p[i]) / g.gap(a, c[a]);
        if (c[a] == 1) grad[a][i - s] = boundary(i - s, i);
        if (c[a] == n) grad[a][i] = boundary(i, i);
      });
      for (int k = 0; k <= g.nz() + 1; ++k)
        for (int j = 0; j <= g.ny() + 1; ++j)
          for (int i = 0; i <= g.nx() + 1; ++i) {
            gas::Cell at{i, j, k}, from{};
            for (int b = 0; b < 3; ++b)
              from[b] = std::clamp(at[b], b == a ? 0 : 1, b == a ? n : g.cells[b]);
            if (from != at) grad[a][g.index(i, j, k)] = grad[a][g.index(from[0], from[1], from[2])];
          }
    }
  }
  parallel_for(
      tbb::blocked_range<std::size_t>(0, p.size(), 4096),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const double c = static_cast<double>(p.drag_coefficient[i]) *
                           (whole_cell ? whole_cell_drag_factor(i) : 1.0);
          const double v[3] = {p.vx[i], p.vy[i], p.vz[i]};
          double force[3], slip[3];
          for (int a = 0; a < 3; ++a) {
            slip[a] = gas_velocity(seen(i, a), seen_velocity(a)) + offset(a, i) - v[a];
            const double c_a = c * drag_factor(a, i);
            force[a] = (whole_cell ? relaxed_drag_coefficient(
                                         c_a, 1.0 / static_cast<double>(p.inv_mass[i]), interval)
                                   : c_a) *
                       slip[a];
          }
          if (lift) add_lift_and_torque(i, slip, force);
          if (m_settings.pressure_gradient_force) {  // the parcel's volume: alpha^3 real ones
            const std::array<double, 3> x{p.x[i], p.y[i], p.z[i]};
            const double d = 2.0 * static_cast<double>(p.radius[i]);
            const double volume = sphere_volume_from_diameter(d);
            for (int a = 0; a < 3; ++a) {
              // The cell's gradient: the plain mean of its two faces, the weights by which
              // the gas's face void fraction counts the particle (so the gas's eps grad p
              // and the particles' share add up to grad p face by face).
              double gp;
              if (m_settings.gas_velocity == GasVelocityAtParticle::cell) {
                const auto cc = cell_of(g, x[0], x[1], x[2]);
                const std::size_t at = g.index(cc[0], cc[1], cc[2]);
                gp = 0.5 * (grad[a][at - g.stride(a)] + grad[a][at]);
              } else {
                gp = gas::sample(g, grad[a], a, x);
              }
              force[a] -= volume * (gp + rho * body[a]);
            }
          }
          p.ffx[i] = static_cast<float>(force[0]);
          p.ffy[i] = static_cast<float>(force[1]);
          p.ffz[i] = static_cast<float>(force[2]);
        }
      });
}

// A particle leaves when its centre crosses an outlet rectangle (docs/case.md): the wall has a
// hole there (BoxWalls openings), so nothing pushes it back. It is counted at once and
// removed at the next re-sort (drop_leaving_particles). Only the axes with outlets are
// scanned every step.
void CoupledSystem::count_outflow() {
  const auto& patches = m_gas->boundaries().patches;
  ParticleStore& p = m_dem->particles();
  const gas::Grid& g = m_gas->grid();
  const double* coord[3] = {p.x.data(), p.y.data(), p.z.data()};
  std::size_t outlet = 0;
  for (const auto& patch : patches) {
    if (patch.kind != gas::PatchKind::outlet) continue;
    const int a = gas::face_axis(patch.face);
    const bool high = gas::face_is_max(patch.face);
    const double plane = high ? g.size[a] : 0.0;
    const auto t = gas::tangential_axes(patch.face);
    const double* c = coord[a];
    auto beyond = [&](std::size_t i) { return high ? c[i] > plane : c[i] < plane; };
    const std::size_t crossing = parallel_reduce(
        tbb::blocked_range<std::size_t>(0, p.size(), 8192), std::size_t{0},
        [&](const auto& r, std::size_t n) {
          for (std::size_t i = r.begin(); i != r.end(); ++i) n += beyond(i) ? 1 : 0;
          return n;
        },
        [](std::size_t x, std::size_t y) { return x + y; });
    if (crossing > 0) {
      if (m_leaving.empty()) m_leaving.assign(p.size(), 0);
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (m_leaving[i] || !beyond(i)) continue;
        const double ta = coord[t[0]][i], tb = coord[t[1]][i];
        if (ta >= patch.lo[0] && ta <= patch.hi[0] && tb >= patch.lo[1] && tb <= patch.hi[1]) {
          m_leaving[i] = 1;
          ++m_out.counts[outlet];
          ++m_pending;
        }
      }
    }
    ++outlet;
  }
}

void CoupledSystem::check_particle_count(bool positions) const {
  const ParticleStore& p = m_dem->particles();
  if (p.size() - m_pending != m_initial - m_out.total())
    throw std::logic_error(fmt::format(
        "particle count broken at t = {:.6g} s: {} stored - {} leaving != {} initial - {} out",
        time(), p.size(), m_pending, m_initial, m_out.total()));
  // The state scan (blow_up.hpp): positions in the box unless leaving through an outlet,
  // overlaps within the bound.
  if (positions) check_dem_state(*m_dem, m_leaving);
}

void CoupledSystem::save_state(BinaryWriter& out) const {
  m_dem->save_state(out);
  m_gas->save_state(out);
  out.value("coupling.initial", m_initial);
  out.vector("coupling.outlet_counts", m_out.counts);
  out.vector("coupling.leaving", m_leaving);
  out.value("coupling.pending", m_pending);
}

void CoupledSystem::load_state(BinaryReader& in) {
  m_dem->load_state(in);
  m_gas->load_state(in);
  m_seen_velocity_current = false;
  m_initial = in.value<std::uint64_t>("coupling.initial");
  in.vector("coupling.outlet_counts", m_out.counts, m_out.names.size());
  in.vector("coupling.leaving", m_leaving);
  if (!m_leaving.empty() && m_leaving.size() != m_dem->particles().size())
    in.fail("coupling.leaving does not have one flag per particle (the file is damaged)");
  m_pending = in.value<std::uint64_t>("coupling.pending");
  check_particle_count(false);
}

std::array<double, 3> CoupledSystem::fluid_force_on_particles() const {
  const ParticleStore& p = m_dem->particles();
  std::array<double, 3> s{};
  for (std::size_t i = 0; i < p.size(); ++i) {
    s[0] += p.ffx[i];
    s[1] += p.ffy[i];
    s[2] += p.ffz[i];
  }
  return s;
}

std::array<double, 3> CoupledSystem::interphase_force_on_gas() const {
  const gas::GasFields& f = m_gas->fields();
  const gas::Grid& g = m_gas->grid();
  const bool uniform = g.uniform();
  const double uniform_volume = uniform ? g.uniform_cell_volume() : 0.0;
  std::array<double, 3> s{};
  // Every face, boundary faces included (their share is held by the boundary's pressure);
  // outside the stencils K and E are zero. Each face's control volume, the one the deposit
  // divided by (ParticleDeposit::drag_on_faces).
  for (int a = 0; a < 3; ++a) {
    const gas::Field& u = f.velocity(a);
    for (int k = 0; k <= g.nz() + 1; ++k)
      for (int j = 0; j <= g.ny() + 1; ++j)
        for (int i = 0; i <= g.nx() + 1; ++i) {
          const std::size_t at = g.index(i, j, k);
          const double volume = uniform ? uniform_volume : g.face_volume(a, i, j, k);
          s[a] += volume * (f.interphase_force[a][at] - f.interphase_drag[a][at] * u[at]);
        }
  }
  return s;
}

}  // namespace pollen::coupling
