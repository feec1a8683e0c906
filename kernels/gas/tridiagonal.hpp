#pragma once
// The Thomas algorithm for a tridiagonal system (Press et al., Numerical Recipes, 3rd ed. 2007,
// Sec. 2.4, tridag):
//   lower_j x_{j-1} + diag_j x_j + upper_j x_{j+1} = rhs_j,   j in [0, n),
// without pivoting, which is stable for the diagonally dominant rows of the finite-volume
// systems here (a_P >= sum a_nb).
#include <cstddef>

namespace pollen::gas {

/// Solves in place: rhs becomes x; upper is overwritten by the eliminated c'_j. lower[0] and
/// upper[n - 1] are not read. in: n >= 1, diag_j != 0 after elimination.
inline void solve_tridiagonal(const double* lower, const double* diag, double* upper, double* rhs,
                              std::size_t n) {
  double pivot = diag[0];
  rhs[0] /= pivot;
  for (std::size_t j = 1; j < n; ++j) {
    const double c_prev = upper[j - 1] / pivot;
    upper[j - 1] = c_prev;
    pivot = diag[j] - lower[j] * c_prev;
    rhs[j] = (rhs[j] - lower[j] * rhs[j - 1]) / pivot;
  }
  for (std::size_t j = n - 1; j-- > 0;) rhs[j] -= upper[j] * rhs[j + 1];
}

}  // namespace pollen::gas
