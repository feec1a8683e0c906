#pragma once
// The diffusion smoothing of kernels/coupling/diffusion_smoothing.hpp on the gas grid's cells:
// N implicit pseudo-time steps of dtau = b^2 / (4 N), each one tridiagonal solve per axis with
// no flux through the box's faces. Applied to the particles' solid volume and drag deposits
// and, as its transpose, to the cell velocities the particles see (docs/near_wall.md). Lines
// are independent, so the result is bitwise the same for any thread count.
#include <array>
#include <initializer_list>

#include "kernels/coupling/diffusion_smoothing.hpp"
#include "src/gas/grid.hpp"

namespace pollen::coupling {

struct DiffusionSettings {
  double bandwidth = 0.0;  // b [m]: the smoothed kernel's variance per axis is b^2 / 2
  int steps =
      32;  // N implicit pseudo-time steps (the case reader's default: max(2, ceil((b/h)^2 / 2)))
};

class DiffusionSmoothing {
 public:
  DiffusionSmoothing(const gas::Grid& g, const DiffusionSettings& s);

  /// What a field holds per cell, which sets the smoothing on graded cells (the two are the
  /// same on uniform ones): a value (a velocity: M = A^-1 W, keeping its volume integral) or
  /// an amount (a volume, a drag sum: M^T = W A^-1, keeping its total); see
  /// kernels/coupling/diffusion_smoothing.hpp.
  enum class Content { values, amounts };

  /// Smooths the interior cells of every field in place; ghost values are neither read nor
  /// written.
  void apply(Content content, std::initializer_list<gas::Field*> fields) const;

 private:
  void solve_axis(int axis, gas::Field& f) const;
  void scale_by_width(int axis, gas::Field& f) const;

  gas::Grid m_g;
  int m_steps;
  std::array<NeumannLineSolver, 3> m_line;
};

}  // namespace pollen::coupling
