#pragma once
// Synthetic PIV, evaluation (b): the displacement per interrogation window from an image
// pair by FFT cross-correlation, the standard digital PIV estimator (Willert & Gharib 1991,
// Exp. Fluids 10:181; Raffel et al., "Particle Image Velocimetry", Springer, 2nd ed. 2007):
//   1. window a of image A and the same window b of image B (N x N px), each minus its mean;
//   2. R(s) = sum_x a(x) b(x + s) through the FFT, R = IFFT(conj(FFT a) FFT b), circular;
//   3. the integer peak s0 of R over |s| <= N/2 - 1 in each direction;
//   4. sub-pixel: a three-point Gaussian fit through R(s0 - 1), R(s0), R(s0 + 1) in each
//      direction, eps = (ln R- - ln R+) / (2 ln R- - 4 ln R0 + 2 ln R+).
// Before step 4 each R(s) is divided by the overlap (N - |s_x|)(N - |s_z|) of the window
// with its shifted self: an unweighted circular correlation has its peak multiplied by that
// triangle, which biases a displacement of a few px towards zero by ~0.04 px at N = 32 (the
// standard bias correction, Raffel et al. 2007). When a neighbour of the peak is not
// positive the Gaussian fit is undefined and that direction falls back to a parabola.
//
// With `window_offset` (default) a second pass repeats 1-4 with B's window shifted by the
// first displacement rounded to whole pixels (discrete window offset: Westerweel, Dabiri &
// Gharib 1997, Exp. Fluids 23:20). A single pass loses the particle pairs that cross the
// window edge between the pulses, the main random error (measured for a 3.3 px shift, 20
// particle images per window: rms 0.033 px, max 0.116 px over 169 windows with one pass;
// rms 0.020 px, max 0.069 px with the offset; docs/measurements.md); with the offset only
// the sub-pixel residual loses pairs.
//
// The 2-D FFT is done as 1-D FFTs of the rows and then of the columns with Eigen's
// unsupported FFT module: its fwd2/inv2 are empty stubs in the default kissfft back-end.
// Windows are independent, so they run in parallel (one FFT object per task) and the
// result does not depend on the thread count.
#include <cstdint>
#include <vector>

#include "src/measure/piv_image.hpp"
#include "src/measure/piv_windows.hpp"

namespace pollen::measure {

struct PivVectors {
  WindowGrid grid;                   // window_grid(camera, windows), in metres
  std::vector<double> dx_px, dz_px;  // displacement of B against A per window [px]
  std::vector<double> vx, vz;        // displacement x pixel / dt [m/s]
  std::vector<std::uint8_t> valid;   // 0 where a window of A or B is uniform (no particles)
};

struct PivCorrelationSpec {
  bool window_offset = true;  // second pass with B's window offset by the rounded displacement
};

/// Cross-correlates image pair (a, b) of `camera` window by window and converts the
/// displacements to velocity with the pulse separation `dt` [s]. Throws
/// std::invalid_argument when an image does not match the camera.
PivVectors cross_correlate(const Image& a, const Image& b, const PivCamera& camera,
                           const PivWindowSpec& windows, double dt,
                           const PivCorrelationSpec& options = {});

}  // namespace pollen::measure
