#include "src/dem/contact_pass.hpp"

#include <tbb/blocked_range.h>

#include <vector>

#include "kernels/simd/lanes.hpp"
#include "src/util/parallel.hpp"

namespace pollen {
namespace {

struct Own {  // particle i's state, broadcast to every lane
  Vec3<double> x, v, w;
  double r, inv_m;
};

// Touching pairs gathered from a block of particles, evaluated a vector of pairs at a time.
// Lanes are independent and the vector body rounds exactly as the scalar tail (only + - * /
// sqrt and selects), so which lane or tail a pair lands in does not change its result.
struct PairBatch {
  std::vector<std::uint32_t> i, j, slot;
  std::vector<double> fx, fy, fz, tx, ty, tz;  // on i [N], [N m]
  void resize(std::size_t n) {
    for (auto* v : {&i, &j, &slot}) v->resize(n);
    for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz}) v->resize(n);
  }
};

// Evaluates pairs k .. k + width(T) of the batch and stores their force and torque on i.
// kUniformMass: every particle has the inverse mass `uniform_inv_mass`, so sqrt(m_eff) of a pair
// is one constant (the same bits the general path computes) and two gathers, a sqrt and a
// division per pair are saved.
template <class T, bool kUniformMass>
[[gnu::always_inline]] inline void pair_contacts(const ParticleStore& p, NeighbourList& nl,
                                                 PairBatch& b, std::size_t k,
                                                 const LinearSpringDashpot::Coefficients& law,
                                                 double dt, double uniform_inv_mass) {
  const std::uint32_t* i = b.i.data() + k;
  const std::uint32_t* j = b.j.data() + k;
  const std::uint32_t* slot = b.slot.data() + k;
  using simd::gather;
  const Vec3<T> dx{gather<T>(p.x.data(), i) - gather<T>(p.x.data(), j),
                   gather<T>(p.y.data(), i) - gather<T>(p.y.data(), j),
                   gather<T>(p.z.data(), i) - gather<T>(p.z.data(), j)};
  const T r_i = gather<T>(p.radius.data(), i);
  const T r_j = gather<T>(p.radius.data(), j);
  const T dist2 = dot(dx, dx);
  const T dist = simd::sqrt(dist2);
  const T inv_dist = simd::select(dist2 > T(0.0), T(1.0) / dist, T(0.0));  // coincident: no normal
  const Vec3<T> n = inv_dist * dx;
  const T delta = r_i + r_j - dist;

  // Velocity of i's surface relative to j's at the contact point:
  //   v_rel = (v_i - v_j) - (r_i w_i + r_j w_j) x n
  const Vec3<T> w_sum{r_i * gather<T>(p.wx.data(), i) + r_j * gather<T>(p.wx.data(), j),
                      r_i * gather<T>(p.wy.data(), i) + r_j * gather<T>(p.wy.data(), j),
                      r_i * gather<T>(p.wz.data(), i) + r_j * gather<T>(p.wz.data(), j)};
  const Vec3<T> dv{gather<T>(p.vx.data(), i) - gather<T>(p.vx.data(), j),
                   gather<T>(p.vy.data(), i) - gather<T>(p.vy.data(), j),
                   gather<T>(p.vz.data(), i) - gather<T>(p.vz.data(), j)};
  const Vec3<T> v_rel = dv - cross(w_sum, n);
  // m_eff = 1 / (1/m_i + 1/m_j), so sqrt(m_eff) = 1 / sqrt(1/m_i + 1/m_j).
  T sqrt_m_eff;
  if constexpr (kUniformMass) {
    sqrt_m_eff = T(1.0 / std::sqrt(uniform_inv_mass + uniform_inv_mass));
  } else {
    sqrt_m_eff =
        T(1.0) / simd::sqrt(gather<T>(p.inv_mass.data(), i) + gather<T>(p.inv_mass.data(), j));
  }

  Vec3<T> xi{gather<T>(nl.xi_x.data(), slot), gather<T>(nl.xi_y.data(), slot),
             gather<T>(nl.xi_z.data(), slot)};
  const auto res =
      LinearSpringDashpot::evaluate(law, delta > T(0.0), n, delta, sqrt_m_eff, r_i, v_rel, xi, dt);
  simd::scatter_narrowed(nl.xi_x.data(), slot, xi.x);
  simd::scatter_narrowed(nl.xi_y.data(), slot, xi.y);
  simd::scatter_narrowed(nl.xi_z.data(), slot, xi.z);
  const simd::Lane<T> lane{k};
  lane.store(b.fx.data(), res.force.x);
  lane.store(b.fy.data(), res.force.y);
  lane.store(b.fz.data(), res.force.z);
  lane.store(b.tx.data(), res.torque.x);
  lane.store(b.ty.data(), res.torque.y);
  lane.store(b.tz.data(), res.torque.z);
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
  const double delta = own.r - walls.gap_at(wall, pos);
  const Vec3<double> v_rel = own.v - cross(own.r * own.w, n);
  Vec3<double> xi{nl.xi_x[s], nl.xi_y[s], nl.xi_z[s]};
  const auto res = LinearSpringDashpot::evaluate(law, delta > 0.0, n, delta,
                                                 std::sqrt(1.0 / own.inv_m), own.r, v_rel, xi, dt);
  nl.xi_x[s] = static_cast<float>(xi.x);
  nl.xi_y[s] = static_cast<float>(xi.y);
  nl.xi_z[s] = static_cast<float>(xi.z);
  return res;
}

// Particles are processed in blocks whose touching pairs fill about this many batch entries.
constexpr std::size_t kBatchTarget = 512;

// Phase 1: collects the touching pairs of particles [first, ...) into b until about
// kBatchTarget are found; contacts that ended lose their history. Returns the end of the block.
[[gnu::noinline]] std::uint32_t find_touching(const ParticleStore& p, NeighbourList& nl,
                                              PairBatch& b, std::uint32_t first, std::uint32_t end,
                                              std::size_t& count) {
  const auto n = static_cast<std::uint32_t>(p.size());
  std::uint32_t i = first;
  count = 0;
  for (; i < end && count < kBatchTarget; ++i) {
    const std::uint32_t s_begin = nl.offsets[i], s_end = nl.offsets[i + 1];
    if (b.i.size() < count + (s_end - s_begin)) b.resize(2 * (count + (s_end - s_begin)));
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
    for (std::uint32_t s = s_begin; s < s_end; ++s) {
      const std::uint32_t j = nl.partner[s];
      if (j >= n) break;  // walls come last
      const double dx = xi - p.x[j], dy = yi - p.y[j], dz = zi - p.z[j];
      const double reach = ri + double(p.radius[j]);
      const bool touching = dx * dx + dy * dy + dz * dz < reach * reach;
      b.i[count] = i;  // written always, kept only if touching: no branch to mispredict
      b.j[count] = j;
      b.slot[count] = s;
      count += touching;
      if (!touching) nl.xi_x[s] = nl.xi_y[s] = nl.xi_z[s] = 0.0f;
    }
  }
  return i;
}

// Phase 2: the contact law on every collected pair, a vector of pairs at a time.
template <bool kUniformMass>
[[gnu::noinline]] void evaluate_pairs(const ParticleStore& p, NeighbourList& nl, PairBatch& b,
                                      std::size_t count,
                                      const LinearSpringDashpot::Coefficients& law, double dt,
                                      double uniform_inv_mass) {
  std::size_t k = 0;
  for (; k + simd::kWidth <= count; k += simd::kWidth)
    pair_contacts<simd::Batch, kUniformMass>(p, nl, b, k, law, dt, uniform_inv_mass);
  for (; k < count; ++k)
    pair_contacts<double, kUniformMass>(p, nl, b, k, law, dt, uniform_inv_mass);
}

// Phase 3: each particle of [first, last) sums its pairs in list order, then its walls.
[[gnu::noinline]] void sum_forces(ParticleStore& p, NeighbourList& nl, const PairBatch& b,
                                  std::size_t count, std::uint32_t first, std::uint32_t last,
                                  const BoxWalls& walls,
                                  const LinearSpringDashpot::Coefficients& law, double dt) {
  const auto n = static_cast<std::uint32_t>(p.size());
  std::size_t k = 0;
  for (std::uint32_t i = first; i < last; ++i) {
    Vec3<double> f{0.0, 0.0, 0.0}, t{0.0, 0.0, 0.0};
    for (; k < count && b.i[k] == i; ++k) {
      f += Vec3<double>{b.fx[k], b.fy[k], b.fz[k]};
      t += Vec3<double>{b.tx[k], b.ty[k], b.tz[k]};
    }
    const std::uint32_t s_begin = nl.offsets[i], s_end = nl.offsets[i + 1];
    // No partner in the list: the force stays the zero that the list build wrote (lists do
    // not change between builds), which saves the dilute majority a 48-byte store.
    if (s_end == s_begin) continue;
    if (nl.partner[s_end - 1] >= n) {
      std::uint32_t s = s_end;
      while (s > s_begin && nl.partner[s - 1] >= n) --s;
      const Own own{{p.x[i], p.y[i], p.z[i]},
                    {p.vx[i], p.vy[i], p.vz[i]},
                    {p.wx[i], p.wy[i], p.wz[i]},
                    double(p.radius[i]),
                    double(p.inv_mass[i])};
      for (; s < s_end; ++s) {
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
}

}  // namespace

void contact_pass(ParticleStore& p, NeighbourList& nl, const BoxWalls& walls,
                  const LinearSpringDashpot::Coefficients& law, double dt,
                  double uniform_inv_mass) {
  const auto n = static_cast<std::uint32_t>(p.size());
  parallel_for(tbb::blocked_range<std::uint32_t>(0, n, 1024), [&](const auto& range) {
    PairBatch b;
    for (std::uint32_t first = range.begin(); first < range.end();) {
      std::size_t count = 0;
      const std::uint32_t last = find_touching(p, nl, b, first, range.end(), count);
      if (uniform_inv_mass > 0.0) {
        evaluate_pairs<true>(p, nl, b, count, law, dt, uniform_inv_mass);
      } else {
        evaluate_pairs<false>(p, nl, b, count, law, dt, 0.0);
      }
      sum_forces(p, nl, b, count, first, last, walls, law, dt);
      first = last;
    }
  });
}

}  // namespace pollen
