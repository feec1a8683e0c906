#pragma once
// The k-epsilon transport of the gas solver: the model (Launder & Spalding 1974, volume-averaged)
// and its point functions are kernels/gas/k_epsilon.hpp, the wall functions
// kernels/gas/wall_functions.hpp. Discretisation: cell-centred finite volumes, upwind
// convection with the face mass fluxes of the momentum solve, implicit Euler (or steady and
// under-relaxed), the destruction terms in the diagonal (Patankar 1980, Sec. 7.2) so that k
// and epsilon stay positive. Wall-adjacent cells of no-slip and moving walls take their
// epsilon and a blend of their production from the wall functions; with the two-layer wall
// treatment (kernels/gas/two_layer.hpp) the epsilon of the near-wall layer is pulled towards
// the length scale's and the eddy viscosity blended, both by the two-layer blend lambda.
// Boundaries: inlets a fixed value (diffusion over h/2 and the inflow), walls and outlets zero
// gradient.
#include <array>
#include <cstddef>
#include <vector>

#include "src/gas/boundaries.hpp"
#include "src/gas/fields.hpp"
#include "src/gas/gas_settings.hpp"
#include "src/gas/grid.hpp"
#include "src/gas/pressure_solver.hpp"

namespace pollen::gas {

struct KEpsilonResiduals {
  double k = 0.0, epsilon = 0.0;  // scaled residuals before the solves
};

class KEpsilonModel {
 public:
  /// Scratch for `grid`, and the wall-adjacent cells of the no-slip and moving walls of `bc`
  /// (fixed for a run: walls and openings do not change).
  KEpsilonModel(const Grid& grid, const Boundaries& bc);

  /// One update of k then epsilon in `f` (dt = 0: steady, under-relaxed), from f's velocities,
  /// void fraction and nu_t, the face mass fluxes rho eps u A and the previous time level
  /// `old` (transient). grid and bc are those the model was built with. Returns the
  /// normalised residuals.
  KEpsilonResiduals update(const Grid& grid, const GasSettings& settings, const Boundaries& bc,
                           GasFields& f, const GasFields& old,
                           const std::array<Field, 3>& mass_flux, double dt);

  /// nu_t of every interior cell from f's k and epsilon: C_mu k^2 / epsilon, blended with
  /// the two-layer value near walls when settings ask for it.
  void update_eddy_viscosity(const Grid& grid, const GasSettings& settings, GasFields& f) const;

  /// Distance of each cell centre to the nearest no-slip or moving wall (a box side with a
  /// wall part; +inf in a box without one) [m].
  const Field& wall_distance() const { return m_wall_distance; }

 private:
  // A cell next to a no-slip or moving wall: the wall fraction of each of its six faces
  // (index 2 axis + side, side 1 the max side; 0 for faces that are not wall) and their sum,
  // which is > 0.
  struct WallCell {
    std::size_t index;
    std::array<int, 3> cell;  // (i, j, k)
    std::array<double, 6> fraction{};
    double share = 0.0;
  };

  void compute_production(const Grid& grid, const GasSettings& settings, const Boundaries& bc,
                          const GasFields& f);
  double transport(const Grid& grid, const GasSettings& settings, const Boundaries& bc,
                   GasFields& f, Field& phi, const Field& phi_old,
                   const std::array<Field, 3>& mass_flux, double dt, bool is_k);

  SevenPointSystem m_system;
  Field m_production;     // P_k / rho at the cell centres [m^2/s^3]
  Field m_fixed_epsilon;  // the fixed epsilon of wall (and two-layer) cells; -1 elsewhere
  Field m_wall_distance;
  Field m_near_epsilon;  // two-layer: epsilon of the length scale near walls
  Field m_near_weight;   // two-layer: its weight (1 - lambda) / lambda; 0 in the outer flow
  std::vector<WallCell> m_wall_cells;
};

}  // namespace pollen::gas
