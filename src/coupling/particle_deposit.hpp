#pragma once
// Particle -> gas-cell deposition (void fraction, interphase force), deterministic for any
// thread count: the particles are split into a fixed number of chunks (independent of the
// threads), each chunk sums into its own dense copy of the field in particle order, and the
// copies are added cell by cell in chunk order.
#include <array>
#include <cstddef>
#include <vector>

#include "src/gas/grid.hpp"
#include "src/particles/particle_store.hpp"
#include "src/util/parallel.hpp"

namespace pollen::coupling {

enum class VoidFractionMethod {
  cell_counting,  // each particle's volume in the cell holding its centre (the paper's)
  smoothed,       // trilinear (cloud-in-cell) over the 8 cells around the centre
  diffusion,      // cell counting, then the diffusion smoothing of Sun & Xiao 2015
                  // (diffusion_smoothing.hpp; the drag and the seen velocity as well)
};

class DiffusionSmoothing;

/// Cell of the gas grid holding a point (1-based interior indices, clamped into the box).
std::array<int, 3> cell_of(const gas::Grid& g, double x, double y, double z);

class ParticleDeposit {
 public:
  static constexpr std::size_t kChunks = 16;  // fixed: the sums must not depend on threads

  /// Void fraction eps = 1 - (particle volume in the cell) / V_cell, in every interior cell;
  /// ghost cells copy their interior neighbour. Returns the smallest eps found. With
  /// `smoothing` (the diffusion method), the volumes counted per cell are smoothed before
  /// they become eps.
  double void_fraction(const gas::Grid& g, const ParticleStore& p, VoidFractionMethod method,
                       gas::Field& eps, const DiffusionSmoothing* smoothing = nullptr);

  /// Semi-implicit drag on the gas faces. Particle i feels F_i = c_i (u_g(x_i) - v_i) with
  /// u_g(x_i) = sum_f w_if u_f over the faces of its stencil (`stencil(i, axis)`). Each face
  /// gets, per unit volume,
  ///   K_f = sum_i c_i w_if / V  [kg/(m^3 s)],   E_f = sum_i c_i (w_if / W_i) v_i / V  [N/m^3]
  /// with W_i = sum_f w_if, and the gas feels E_f - K_f u_f (K_f lumped onto the diagonal).
  /// Summed over the faces, V (E_f - K_f u_f) = -sum_i F_i exactly: the exchange balances
  /// for any gas velocity.
  /// `c` is the drag coefficient per particle [kg/s]; K and E are staggered like u, v, w.
  /// With `offset` (turbulent dispersion: the particle sees u_g(x_i) + offset_i), E takes
  /// v_i - offset_i, so that the balance still holds. With `factor` (the wall correction of
  /// the drag), component a of particle i has the coefficient c_i factor_a,i.
  template <class Stencil>
  void drag_on_faces(const gas::Grid& g, const ParticleStore& p, const Column<float>& c,
                     const Stencil& stencil, std::array<gas::Field, 3>& K,
                     std::array<gas::Field, 3>& E,
                     const std::array<Column<float>, 3>* offset = nullptr,
                     const std::array<Column<float>, 3>* factor = nullptr);

 private:
  template <class Body>
  static void for_each_chunk(std::size_t n, const Body& body);
  /// K and E of component `axis` divided by each face's control volume (graded grids).
  static void per_face_volume(const gas::Grid& g, int axis, gas::Field& K, gas::Field& E);
  static void reduce_chunks(const std::vector<double>& sums, std::size_t cells,
                            std::size_t components, std::size_t component, gas::Field& out);

  std::vector<double> m_chunk_sums;  // kChunks x components x (padded cells)
};

// Runs body(chunk, begin, end) for the fixed chunks of [0, n) in parallel.
template <class Body>
void ParticleDeposit::for_each_chunk(std::size_t n, const Body& body) {
  const std::size_t per = (n + kChunks - 1) / kChunks;
  parallel_for(tbb::blocked_range<std::size_t>(0, kChunks, 1),
               [&](const tbb::blocked_range<std::size_t>& r) {
                 for (std::size_t c = r.begin(); c != r.end(); ++c)
                   body(c, std::min(n, c * per), std::min(n, (c + 1) * per));
               });
}

template <class Stencil>
void ParticleDeposit::drag_on_faces(const gas::Grid& g, const ParticleStore& p,
                                    const Column<float>& c, const Stencil& stencil,
                                    std::array<gas::Field, 3>& K, std::array<gas::Field, 3>& E,
                                    const std::array<Column<float>, 3>* offset,
                                    const std::array<Column<float>, 3>* factor) {
  const std::size_t cells = g.padded_size();
  m_chunk_sums.assign(kChunks * 6 * cells, 0.0);
  // Per unit volume: on a uniform grid every control volume is the cell's, applied per
  // particle; on a graded one each face's own (Grid::face_volume), applied after the sums.
  const double inv_volume = g.uniform() ? 1.0 / g.uniform_cell_volume() : 1.0;
  for_each_chunk(p.size(), [&](std::size_t chunk, std::size_t begin, std::size_t end) {
    double* sums = m_chunk_sums.data() + chunk * 6 * cells;
    const double* v[3] = {p.vx.data(), p.vy.data(), p.vz.data()};
    for (std::size_t i = begin; i < end; ++i) {
      const double c_i = static_cast<double>(c[i]) * inv_volume;
      for (int a = 0; a < 3; ++a) {
        const double ci = factor ? c_i * double((*factor)[a][i]) : c_i;
        const auto st = stencil(i, a);
        double* k = sums + a * cells;
        double* e = sums + (3 + a) * cells;
        double total = 0.0;
        for (int n = 0; n < st.points; ++n) total += st.weight[n];
        const double vi = offset ? v[a][i] - double((*offset)[a][i]) : v[a][i];
        for (int n = 0; n < st.points; ++n) {
          k[st.index[n]] += ci * st.weight[n];
          e[st.index[n]] += ci * (st.weight[n] / total) * vi;
        }
      }
    }
  });
  for (std::size_t a = 0; a < 3; ++a) {
    reduce_chunks(m_chunk_sums, cells, 6, a, K[a]);
    reduce_chunks(m_chunk_sums, cells, 6, 3 + a, E[a]);
    // A stencil onto cells (the diffusion's own cell) leaves amounts per cell, which its
    // caller smooths and hands to the faces (CoupledSystem::deposit_smoothed_drag).
    if (!g.uniform() && !stencil.own_cell) per_face_volume(g, static_cast<int>(a), K[a], E[a]);
  }
}

}  // namespace pollen::coupling
