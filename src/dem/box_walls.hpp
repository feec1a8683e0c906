#pragma once
// The six plane walls of the axis-aligned box [lo, hi]. Wall w = 2 * axis + side; side 0 is the
// low wall (normal +e_axis into the box), side 1 the high wall (normal -e_axis). Walls have
// infinite mass and use the particle-particle contact law (paper Sec. 2.3).
#include <array>

namespace pollen {

struct BoxWalls {
  std::array<double, 3> lo{0.0, 0.0, 0.0};
  std::array<double, 3> hi{1.0, 1.0, 1.0};
  static constexpr unsigned kCount = 6;

  static unsigned axis(unsigned wall) { return wall / 2; }
  static bool is_high(unsigned wall) { return (wall & 1u) != 0; }
  /// Distance from a point's coordinate along the wall's axis to the wall (positive inside).
  double gap(unsigned wall, double coord) const {
    return is_high(wall) ? hi[axis(wall)] - coord : coord - lo[axis(wall)];
  }
};

}  // namespace pollen
