#pragma once
// Synthetic PIV images: the lit particles projected onto the XZ plane (piv_windows.hpp gives
// the pixel convention) and drawn as Gaussian particle images,
//   I(r) = exp(-8 r^2 / d_tau^2),
// intensity 1 at the spot centre and e^-2 at r = d_tau / 2, d_tau the particle-image
// diameter in pixels (the usual synthetic particle image: Raffel et al., "Particle Image
// Velocimetry", Springer, 2nd ed. 2007; d_tau ~ 2-3 px keeps peak locking small). Each pixel takes
// the profile's value at its centre; overlapping spots add (no saturation, no noise, no
// background), so an image pair is the ideal input on which to test the correlation alone.
//
// An image pair is A at time t from the positions and B at t + dt from the positions
// advanced by v dt (the pulse separation dt): one straight step, so B's displacement field
// is v dt exactly, the reference of the correlation tests.
#include <span>
#include <vector>

#include "src/measure/particle_view.hpp"
#include "src/measure/piv_projection.hpp"
#include "src/measure/piv_windows.hpp"

namespace pollen::measure {

/// A grey-level image, row-major: pixel (col, row) at pixels[row * width + col], row 0 at z_min.
struct Image {
  int width = 0, height = 0;
  std::vector<float> pixels;
  float at(int col, int row) const { return pixels[std::size_t(row) * width + col]; }
};

/// Draws spots of diameter `spot_diameter_px` at the projected centres (x[i], z[i]) [m].
/// Spots are cut off at 1.5 d_tau from the centre (I < 2e-8 beyond), so a particle up to
/// that distance outside the field of view still lights the edge pixels. Serial, in particle
/// order: deterministic.
Image render_image(const PivCamera& camera, std::span<const double> x, std::span<const double> z,
                   double spot_diameter_px = 2.5);

struct ImagePair {
  Image a, b;  // at t and at t + dt
};

/// Renders the lit particles of `p` at t (A) and at positions + v dt (B). Assumption: the lit
/// set is chosen by y at time t and kept for B (no particle leaves the slab between pulses).
ImagePair render_image_pair(const ParticleView& p, const PivCamera& camera, double dt,
                            const LitSlab& slab = {}, double spot_diameter_px = 2.5);

}  // namespace pollen::measure
