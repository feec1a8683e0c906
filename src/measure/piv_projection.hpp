#pragma once
// Synthetic PIV, evaluation (a): the ensemble-averaged projected particle velocity per
// interrogation window, straight from the particles (paper Sec. 3.3: with no light sheet the
// camera sees the lit volume projected onto the XZ plane). The average is over the particles
// whose projected centre (x, z) lies in the window, each counted once whatever its size (a
// coarse-grained parcel has the velocity of the alpha^3 particles it stands for, so the mean
// is the same). It is what an ideal PIV would measure, against which piv_correlation.hpp's
// image-based estimate is compared (piv_comparison.hpp).
#include <cstdint>
#include <limits>
#include <vector>

#include "src/measure/particle_view.hpp"
#include "src/measure/piv_windows.hpp"

namespace pollen::measure {

/// The lit volume seen by the camera: particles with y in [y_lo, y_hi). Default: the whole
/// depth of the box (paper Sec. 3.3: LED back-light, no sheet).
struct LitSlab {
  double y_lo = -std::numeric_limits<double>::infinity();
  double y_hi = std::numeric_limits<double>::infinity();
  bool contains(double y) const { return y >= y_lo && y < y_hi; }
};

struct ProjectedVelocity {
  WindowGrid grid;
  std::vector<double> vx, vz;        // mean projected velocity per window [m/s]
  std::vector<std::uint32_t> count;  // particles in the window; 0: empty, vx = vz = 0 there
};

/// Mean (vx, vz) of the lit particles of `p` in each window of `grid`; a window is
/// [x_lo, x_lo + window) x [z_lo, z_lo + window), so with 50 % overlap a particle counts in
/// up to four windows. Serial, summed in particle order: deterministic.
ProjectedVelocity projected_velocity(const ParticleView& p, const WindowGrid& grid,
                                     const LitSlab& slab = {});

}  // namespace pollen::measure
