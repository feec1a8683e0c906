#include "src/dem/contact_pass.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "kernels/simd/lanes.hpp"

namespace pollen {
namespace {

struct Own {  // particle i's state, broadcast to every lane
  Vec3<double> x, v, w;
  double r, inv_m;
};

// Pair contacts of i in the list slots slot[0 .. width(T)): gathers partners and their
// history, evaluates the law lane-wise, scatters the history back and returns the force and
// torque on i (per lane).
template <class T>
LinearSpringDashpot::Result<T> pair_contacts(const ParticleStore& p, NeighbourList& nl,
                                             const std::uint32_t* slot, const std::uint32_t* j,
                                             const Own& own,
                                             const LinearSpringDashpot::Coefficients& law,
                                             double dt) {
  const Vec3<T> dx{T(own.x.x) - simd::gather<T>(p.x.data(), j),
                   T(own.x.y) - simd::gather<T>(p.y.data(), j),
                   T(own.x.z) - simd::gather<T>(p.z.data(), j)};
  const T r_j = simd::gather<T>(p.radius.data(), j);
  const T dist2 = dot(dx, dx);
  const T dist = simd::sqrt(dist2);
  const T inv_dist = simd::select(dist2 > T(0.0), T(1.0) / dist, T(0.0));  // coincident: no normal
  const Vec3<T> n = inv_dist * dx;
  const T r_i(own.r);
  const T delta = r_i + r_j - dist;

  // Velocity of i's surface relative to j's at the contact point:
  //   v_rel = (v_i - v_j) - (r_i w_i + r_j w_j) x n
  const Vec3<T> w_j{simd::gather<T>(p.wx.data(), j), simd::gather<T>(p.wy.data(), j),
                    simd::gather<T>(p.wz.data(), j)};
  const Vec3<T> w_sum{r_i * T(own.w.x) + r_j * w_j.x, r_i * T(own.w.y) + r_j * w_j.y,
                      r_i * T(own.w.z) + r_j * w_j.z};
  const Vec3<T> dv{T(own.v.x) - simd::gather<T>(p.vx.data(), j),
                   T(own.v.y) - simd::gather<T>(p.vy.data(), j),
                   T(own.v.z) - simd::gather<T>(p.vz.data(), j)};
  const Vec3<T> v_rel = dv - cross(w_sum, n);
  // m_eff = 1 / (1/m_i + 1/m_j), so sqrt(m_eff) = 1 / sqrt(1/m_i + 1/m_j).
  const T sqrt_m_eff = T(1.0) / simd::sqrt(T(own.inv_m) + simd::gather<T>(p.inv_mass.data(), j));

  Vec3<T> xi{simd::gather<T>(nl.xi_x.data(), slot), simd::gather<T>(nl.xi_y.data(), slot),
             simd::gather<T>(nl.xi_z.data(), slot)};
  const auto res = LinearSpringDashpot::evaluate(law, delta > T(0.0), n, delta, sqrt_m_eff, r_i,
                                                 v_rel, xi, dt);
  simd::scatter_narrowed(nl.xi_x.data(), slot, xi.x);
  simd::scatter_narrowed(nl.xi_y.data(), slot, xi.y);
  simd::scatter_narrowed(nl.xi_z.data(), slot, xi.z);
  return res;
}

// Contact of i with box wall `wall` (infinite mass, at rest), history slot s.
LinearSpringDashpot::Result<double> wall_contact(NeighbourList& nl, std::uint32_t s, unsigned wall,
                                                 const BoxWalls& walls, const Own& own,
                                                 const LinearSpringDashpot::Coefficients& law,
                                                 double dt) {
  const unsigned axis = BoxWalls::axis(wall);
  const double pos[3] = {own.x.x, own.x.y, own.x.z};
  const double sign = BoxWalls::is_high(wall) ? -1.0 : 1.0;
  Vec3<double> n{0.0, 0.0, 0.0};
  (axis == 0 ? n.x : axis == 1 ? n.y : n.z) = sign;
  const double delta = own.r - walls.gap(wall, pos[axis]);
  const Vec3<double> v_rel = own.v - cross(own.r * own.w, n);
  Vec3<double> xi{nl.xi_x[s], nl.xi_y[s], nl.xi_z[s]};
  const auto res = LinearSpringDashpot::evaluate(law, delta > 0.0, n, delta,
                                                 std::sqrt(1.0 / own.inv_m), own.r, v_rel, xi, dt);
  nl.xi_x[s] = static_cast<float>(xi.x);
  nl.xi_y[s] = static_cast<float>(xi.y);
  nl.xi_z[s] = static_cast<float>(xi.z);
  return res;
}

// Up to this many touching partners are evaluated per batch of a particle's list.
constexpr unsigned kTouchBatch = 64;

}  // namespace

void contact_pass(ParticleStore& p, NeighbourList& nl, const BoxWalls& walls,
                  const LinearSpringDashpot::Coefficients& law, double dt) {
  const auto n = static_cast<std::uint32_t>(p.size());
  tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n, 1024), [&](const auto& range) {
    std::uint32_t touch_slot[kTouchBatch], touch_j[kTouchBatch];
    for (std::uint32_t i = range.begin(); i != range.end(); ++i) {
      const std::uint32_t begin = nl.offsets[i];
      const std::uint32_t end = nl.offsets[i + 1];
      Vec3<double> f{0.0, 0.0, 0.0}, t{0.0, 0.0, 0.0};
      if (begin != end) {
        const Own own{{p.x[i], p.y[i], p.z[i]},
                      {p.vx[i], p.vy[i], p.vz[i]},
                      {p.wx[i], p.wy[i], p.wz[i]},
                      double(p.radius[i]),
                      double(p.inv_mass[i])};
        // Phase 1 finds the partners that touch (most list entries are only within the skin);
        // contacts that ended lose their history. Phase 2 evaluates the law on the touching
        // ones only, a vector of them at a time. The order of summation is fixed by the list.
        Vec3<simd::Batch> fb{0.0, 0.0, 0.0}, tb{0.0, 0.0, 0.0};
        auto evaluate_touching = [&](unsigned count) {
          unsigned k = 0;
          for (; k + simd::kWidth <= count; k += simd::kWidth) {
            const auto r = pair_contacts<simd::Batch>(p, nl, touch_slot + k, touch_j + k, own, law, dt);
            fb += r.force;
            tb += r.torque;
          }
          for (; k < count; ++k) {
            const auto r = pair_contacts<double>(p, nl, touch_slot + k, touch_j + k, own, law, dt);
            f += r.force;
            t += r.torque;
          }
        };
        unsigned touching = 0;
        std::uint32_t s = begin;
        for (; s < end && nl.partner[s] < n; ++s) {
          const std::uint32_t j = nl.partner[s];
          const double dx = own.x.x - p.x[j], dy = own.x.y - p.y[j], dz = own.x.z - p.z[j];
          const double reach = own.r + double(p.radius[j]);
          if (dx * dx + dy * dy + dz * dz < reach * reach) {
            touch_slot[touching] = s;
            touch_j[touching] = j;
            if (++touching == kTouchBatch) {
              evaluate_touching(touching);
              touching = 0;
            }
          } else {
            nl.xi_x[s] = nl.xi_y[s] = nl.xi_z[s] = 0.0f;
          }
        }
        evaluate_touching(touching);
        f += Vec3<double>{simd::lane_sum(fb.x), simd::lane_sum(fb.y), simd::lane_sum(fb.z)};
        t += Vec3<double>{simd::lane_sum(tb.x), simd::lane_sum(tb.y), simd::lane_sum(tb.z)};
        for (; s < end; ++s) {
          const auto r = wall_contact(nl, s, nl.partner[s] - n, walls, own, law, dt);
          f += r.force;
          t += r.torque;
        }
      }
      p.fx[i] = f.x;
      p.fy[i] = f.y;
      p.fz[i] = f.z;
      p.tx[i] = t.x;
      p.ty[i] = t.y;
      p.tz[i] = t.z;
    }
  });
}

}  // namespace pollen
