// Synthetic laser tomography: counting particle centres in each beam's prism (see the header
// for why that is the beam's line integral of number density).
#include "src/measure/laser_absorbance.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace pollen::measure {

LaserAbsorbance laser_absorbance(const ParticleView& p, const LaserTomographySpec& spec) {
  if (!(spec.beam_width > 0.0) || !(spec.alpha > 0.0))
    throw std::invalid_argument("laser_absorbance: beam_width and alpha must be > 0");
  const double half = 0.5 * spec.beam_width;
  const double beam_area = spec.beam_width * spec.beam_width;  // square cross-section A_b
  // C_ext / A_b per unit D^2, with the coarse-grain weight alpha^3 / alpha^2 = alpha.
  const double per_d2 = spec.alpha * spec.q_ext * std::numbers::pi / 4.0 / beam_area;
  // Half-open [c - w/2, c + w/2): a centre exactly on a shared edge counts in one beam only.
  auto inside = [half](double s, double c) { return s >= c - half && s < c + half; };

  LaserAbsorbance out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!inside(p.x[i], spec.x_plane)) continue;  // both arrays lie in the plane x = x_plane
    const double d = 2.0 * static_cast<double>(p.radius[i]);
    const double a = per_d2 * d * d;
    for (int k = 0; k < kBeamsPerArray; ++k) {
      if (inside(p.z[i], spec.z_of_y_beams[k])) out.along_y[k] += a, ++out.parcels_y[k];
      if (inside(p.y[i], spec.y_of_z_beams[k])) out.along_z[k] += a, ++out.parcels_z[k];
    }
  }
  return out;
}

}  // namespace pollen::measure
