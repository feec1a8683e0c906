#include "src/coupling/coupled_system.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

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
  // The particles are there from t = 0: the gas starts with their void fraction at both time
  // levels, so the first gas step sees no d(eps)/dt from their sudden appearance.
  m_deposit.void_fraction(m_gas->grid(), m_dem->particles(), m_settings.void_fraction,
                          m_void_fraction);
  m_gas->initialise_void_fraction(m_void_fraction);
  for (const auto& p : m_gas->boundaries().patches) {
    if (p.kind != gas::PatchKind::outlet) continue;
    m_out.names.push_back(p.name);
    m_out.counts.push_back(0);
  }
}

void CoupledSystem::step() {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  if (m_dem->steps() % static_cast<std::uint64_t>(m_settings.dem_steps_per_gas_step) == 0) {
    // Particles that left during the last interval go now (a re-sort), so that neither the
    // void fraction nor the drag sees them.
    if (!m_leaving.empty()) {
      m_dem->remove(m_leaving);
      m_leaving.clear();
      m_dem->prepare_neighbours();
      m_pending = 0;
    }
    check_particle_count(true);
    couple();
  } else if (!m_leaving.empty() && m_dem->rebuild_due()) {
    m_dem->remove(m_leaving);  // the re-sort was due anyway: remove for free
    m_leaving.clear();
    m_pending = 0;
  }
  const auto t1 = clock::now();
  m_dem->step();
  remove_particles_through_outlets();
  m_coupling_seconds += std::chrono::duration<double>(t1 - t0).count();
  m_dem_seconds += std::chrono::duration<double>(clock::now() - t1).count();
}

void CoupledSystem::couple() {
  const gas::Grid& g = m_gas->grid();
  const double smallest =
      m_deposit.void_fraction(g, m_dem->particles(), m_settings.void_fraction, m_void_fraction);
  if (smallest < m_settings.min_void_fraction)
    throw std::runtime_error(fmt::format(
        "coupling at t = {:.6g} s: void fraction {:.4f} in some gas cell is below "
        "coupling.min_void_fraction = {}; the drag laws do not hold there (a gas cell smaller "
        "than a few particles, or particles packed into a corner)",
        time(), smallest, m_settings.min_void_fraction));
  // The fluid force uses the gas state at the start of the interval and the new void
  // fraction; the gas keeps the old one until its step (for d(eps)/dt).
  compute_fluid_forces();
  m_deposit.interphase_force(g, m_dem->particles(), m_gas->fields().interphase_force);
  const double dt_gas = m_settings.dem_steps_per_gas_step * m_dem->config().dt;
  m_last_gas = m_gas->step(dt_gas, &m_void_fraction);
  m_dem->set_frame_acceleration([&] {
    const auto a = m_gas->settings().frame_acceleration.at(m_dem->time());
    return Vec3<double>{a[0], a[1], a[2]};
  }());
}

void CoupledSystem::compute_fluid_forces() {
  const gas::Grid& g = m_gas->grid();
  const gas::GasFields& f = m_gas->fields();
  const double rho = m_gas->settings().density, mu = m_gas->settings().viscosity;
  ParticleStore& p = m_dem->particles();
  const bool smoothed = m_settings.void_fraction == VoidFractionMethod::smoothed;
  const bool cell_velocity = m_settings.gas_velocity == GasVelocityAtParticle::cell;
  // grad p_m on the faces, for the optional pressure-gradient force -V_p grad p.
  std::array<gas::Field, 3> grad;
  const auto body = m_gas->body_acceleration();
  if (m_settings.pressure_gradient_force) {
    for (int a = 0; a < 3; ++a) {
      grad[a] = gas::make_field(g);
      const std::size_t s = g.stride(a);
      for (std::size_t i = 0; i + s < grad[a].size(); ++i)
        grad[a][i] = (f.p[i + s] - f.p[i]) / g.spacing(a);
    }
  }
  parallel_for(
      tbb::blocked_range<std::size_t>(0, p.size(), 4096),
      [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const std::array<double, 3> x{p.x[i], p.y[i], p.z[i]};
          double eps;
          if (smoothed) {
            eps = gas::sample(g, m_void_fraction, -1, x);
          } else {
            const auto c = cell_of(g, x[0], x[1], x[2]);
            eps = m_void_fraction[g.index(c[0], c[1], c[2])];
          }
          double u_g[3];
          if (cell_velocity) {  // the cell's velocity: the mean of its two faces
            const auto c = cell_of(g, x[0], x[1], x[2]);
            const std::size_t at = g.index(c[0], c[1], c[2]);
            for (int a = 0; a < 3; ++a)
              u_g[a] = 0.5 * (f.velocity(a)[at] + f.velocity(a)[at - g.stride(a)]);
          } else {
            for (int a = 0; a < 3; ++a) u_g[a] = gas::sample(g, f.velocity(a), a, x);
          }
          const double slip[3] = {u_g[0] - p.vx[i], u_g[1] - p.vy[i], u_g[2] - p.vz[i]};
          const double speed = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
          const double d = 2.0 * static_cast<double>(p.radius[i]);
          const double c = drag_coefficient_per_particle(eps, speed, d, rho, mu, m_settings.drag);
          double force[3] = {c * slip[0], c * slip[1], c * slip[2]};
          if (m_settings.pressure_gradient_force) {
            const double volume = 3.141592653589793 / 6.0 * d * d * d;
            for (int a = 0; a < 3; ++a)
              force[a] -= volume * (gas::sample(g, grad[a], a, x) + rho * body[a]);
          }
          p.ffx[i] = static_cast<float>(force[0]);
          p.ffy[i] = static_cast<float>(force[1]);
          p.ffz[i] = static_cast<float>(force[2]);
        }
      });
}

// A particle leaves when its centre crosses an outlet rectangle (CASE.md): the wall has a
// hole there (BoxWalls openings), so nothing pushes it back. It is counted at once and
// removed at the next re-sort. Only the axes with outlets are scanned every step.
void CoupledSystem::remove_particles_through_outlets() {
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
  if (!positions) return;
  const auto& box = m_dem->config().box;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!m_leaving.empty() && m_leaving[i]) continue;
    const double x[3] = {p.x[i], p.y[i], p.z[i]};
    for (int a = 0; a < 3; ++a)
      if (!(x[a] >= box.lo[a] && x[a] <= box.hi[a]))
        throw std::runtime_error(fmt::format(
            "particle id {} is outside the box at t = {:.6g} s (x = {:.6g}, {:.6g}, {:.6g} m) "
            "but did not leave through an outlet: the contact stiffness is too low for its "
            "speed, or the time step too large",
            p.id[i], time(), x[0], x[1], x[2]));
  }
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
  const gas::Grid& g = m_gas->grid();
  std::array<double, 3> s{};
  for (int a = 0; a < 3; ++a)
    for (int k = 1; k <= g.nz(); ++k)
      for (int j = 1; j <= g.ny(); ++j)
        for (int i = 1; i <= g.nx(); ++i)
          s[a] += m_gas->fields().interphase_force[a][g.index(i, j, k)] * g.cell_volume();
  return s;
}

}  // namespace pollen::coupling
