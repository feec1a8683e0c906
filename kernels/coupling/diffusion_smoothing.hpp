#pragma once
// Diffusion-based smoothing of cell fields (Sun & Xiao 2015, "Diffusion-based coarse graining
// in hybrid continuum-discrete solvers: theoretical formulation and a priori tests", Int. J.
// Multiphase Flow 77, 142-157; coupling.void_fraction = "diffusion", docs/near_wall.md). A
// field phi deposited by cell counting is diffused in a pseudo time tau,
//
//   d phi / d tau = laplacian(phi),   tau from 0 to T = b^2 / 4,   no flux through walls,
//
// whose Green's function away from walls is the Gaussian of variance 2 T = b^2 / 2 per axis
// (b the bandwidth, a length independent of the cell size), mirrored at a wall. The pseudo
// time is taken in N implicit (backward Euler) steps of dtau = T / N, each split into one
// tridiagonal solve per axis,
//
//   (1 + 2 r) phi_j - r (phi_{j-1} + phi_{j+1}) = phi_j^old,   r = dtau / h^2,
//
// with the wall rows (1 + r) phi_1 - r phi_2 (the mirror ghost phi_0 = phi_1). Each matrix
// has columns summing to 1 (the total is conserved to round-off) and is symmetric; the axes
// act on different indices, so their solves commute and the whole smoothing is one symmetric
// matrix: the transpose by which particles see a smoothed gas field is the smoothing itself.
// One implicit step alone would give the exponential kernel e^(-|x| / sqrt(dtau)); the sum of N
// of them tends to the Gaussian (every step adds 2 dtau to the variance, on the grid too).
//
// Graded cells (widths w_j, centre gaps g_j = (w_j + w_{j+1}) / 2): the finite-volume form of
// the same step, A phi = W phi^old with A = W - dtau D,
//
//   (w_j + dtau / g_{j-1} + dtau / g_j) phi_j - dtau (phi_{j-1} / g_{j-1} + phi_{j+1} / g_j),
//
// the wall rows without the term across the wall. A is symmetric with w^T A^-1 = 1^T (the
// columns of D sum to 0), so a value field (a velocity) is smoothed by M = A^-1 W, which keeps
// sum w_j phi_j, and an amount per cell (a volume, a drag sum) by the transpose M^T = W A^-1
// (solve, then multiply by w_j), which keeps sum phi_j; particles seeing M u and the gas
// getting M^T of their drag stay one map and its transpose. With w_j = h this is h times the
// uniform matrix, and M = M^T the uniform smoothing.
#include <cstddef>
#include <vector>

namespace pollen::coupling {

/// The forward-elimination coefficients of the Thomas algorithm for the matrix above on n
/// points: they depend on the axis only, so one set serves every line of an axis and every
/// field (Press et al., Numerical Recipes, 3rd ed. 2007, Sec. 2.4, tridag).
struct NeumannLineSolver {
  std::vector<double> lower;      // -a_j: r (uniform), dtau / g_{j-1} (graded); lower[0] = 0
  std::vector<double> c_prime;    // c'_j = c_j / m_j
  std::vector<double> inv_pivot;  // 1 / m_j, m_j = b_j - a_j c'_{j-1}
  std::vector<double> width;      // w_j of a graded axis (empty: uniform)

  /// Uniform cells: r = dtau / h^2.
  NeumannLineSolver(int n, double r) {
    std::vector<double> coupling(std::size_t(n > 1 ? n - 1 : 0), r);
    factor(std::vector<double>(std::size_t(n), 1.0), coupling);
  }
  /// Graded cells of widths w (all n of them) and the pseudo-time step dtau.
  NeumannLineSolver(const std::vector<double>& w, double dtau) : width(w) {
    std::vector<double> coupling(w.size() > 1 ? w.size() - 1 : 0);
    for (std::size_t j = 0; j < coupling.size(); ++j)
      coupling[j] = dtau / (0.5 * (w[j] + w[j + 1]));
    factor(w, coupling);
  }

  /// Solves A x = v in place on the n values v[0], v[stride], ..., v[(n - 1) stride].
  void solve(double* v, std::size_t stride) const {
    const std::size_t n = c_prime.size();
    // Forward: d'_j = (d_j - a_j d'_{j-1}) / m_j.
    v[0] *= inv_pivot[0];
    for (std::size_t j = 1; j < n; ++j)
      v[j * stride] = (v[j * stride] + lower[j] * v[(j - 1) * stride]) * inv_pivot[j];
    // Back: x_j = d'_j - c'_j x_{j+1}.
    for (std::size_t j = n - 1; j-- > 0;) v[j * stride] -= c_prime[j] * v[(j + 1) * stride];
  }

 private:
  // diagonal_j = d_j + coupling_{j-1} + coupling_j, off-diagonals -coupling_j between j, j + 1.
  void factor(const std::vector<double>& d, const std::vector<double>& coupling) {
    const std::size_t n = d.size();
    lower.assign(n, 0.0);
    c_prime.assign(n, 0.0);
    inv_pivot.assign(n, 0.0);
    double c_prev = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double below = j > 0 ? coupling[j - 1] : 0.0, above = j + 1 < n ? coupling[j] : 0.0;
      const double diagonal = d[j] + below + above;
      const double pivot = diagonal + below * c_prev;  // b_j - a_j c'_{j-1}
      inv_pivot[j] = 1.0 / pivot;
      lower[j] = below;
      c_prev = -above / pivot;
      c_prime[j] = c_prev;
    }
  }
};

}  // namespace pollen::coupling
