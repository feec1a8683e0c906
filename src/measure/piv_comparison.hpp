#pragma once
// The difference between synthetic PIV's two evaluations on one window grid: what the image
// chain (rendering, correlation, peak fit; piv_correlation.hpp) makes of the particles'
// own projected mean velocity (piv_projection.hpp). A window is compared where both have a
// value: at least one particle and a valid correlation.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "src/measure/piv_correlation.hpp"
#include "src/measure/piv_projection.hpp"

namespace pollen::measure {

struct PivDifference {
  WindowGrid grid;
  std::vector<double> dvx, dvz;     // image PIV minus projected mean, per window [m/s]
  std::vector<std::uint8_t> valid;  // 1 where both had a value; dvx = dvz = 0 elsewhere
  std::size_t compared = 0;         // windows with valid = 1
  double max_abs = 0.0;             // largest |(dvx, dvz)| over compared windows [m/s]
  double rms = 0.0;                 // root mean square of |(dvx, dvz)| over them [m/s]
};

/// piv - particles per window. Throws std::invalid_argument unless both were made on the
/// same grid (same window counts; origin, window and step equal to 1e-9 of the window).
PivDifference piv_difference(const ProjectedVelocity& particles, const PivVectors& piv);

}  // namespace pollen::measure
