#pragma once
// Zebra line SOR for the seven-point systems of src/gas/pressure_solver.hpp on graded grids.
// Graded cells couple a cell far more strongly to its neighbours across the thin direction
// than along it (the coefficients scale as area / distance: a 0.04 mm by 4 mm cell is 10^4
// times stiffer across), and point SOR then leaves the error along the thin direction nearly
// untouched, and an odd-even pattern there when over-relaxed. Line relaxation solves each line
// of cells along such an axis at once (a tridiagonal solve, kernels/gas/tridiagonal.hpp), the
// neighbours across the line taken at their current values, then over-relaxes:
//   x_line <- (1 - omega) x_line + omega solve(line, b + sum_transverse a_nb x_nb).
// The lines are coloured like a chessboard by their two transverse indices (zebra ordering,
// the line analogue of red-black: Trottenberg, Oosterlee & Schueller, Multigrid, 2001, Sec.
// 5.1), so that every transverse neighbour of a line has the other colour: the lines of one
// colour are independent, relaxed in parallel, and the result is the same for any thread count.
// One iteration relaxes the two colours along each graded axis in turn.
#include <array>

#include "src/gas/pressure_solver.hpp"

namespace pollen::gas {

/// `iterations` zebra line SOR iterations along every axis in `axes` (in order).
void line_sor_iterate(const Grid& grid, const SevenPointSystem& system, Field& x, double omega,
                      const std::array<bool, 3>& axes, int iterations = 1);

}  // namespace pollen::gas
