#pragma once
// The geometry that synthetic PIV shares between its two evaluations (piv_projection.hpp from
// the particles, piv_correlation.hpp from rendered images): the camera's field of view on the
// XZ plane and the grid of interrogation windows over it. Both evaluations take their
// WindowGrid from the same `window_grid(camera, windows)`, so their vectors refer to the
// same windows and can be subtracted (piv_comparison.hpp).
//
// Conventions: the camera looks along y, so a particle at (x, y, z) projects to (x, z).
// Pixel (col, row) covers x in [x_min + col p, x_min + (col + 1) p) and z in
// [z_min + row p, z_min + (row + 1) p): rows count upwards with z (not top-down as on a
// sensor), so a displacement of +1 row is +p in z. Window (i, k) covers columns
// [i s, i s + N) and rows [k s, k s + N), N = window_px, s = N (no overlap) or N/2 (50 %).
#include <cstddef>
#include <stdexcept>

namespace pollen::measure {

struct PivCamera {
  // Assumption (the paper gives its camera, 1016 x 1016 px, but not the field of view): the
  // camera images the whole XZ face of the 0.2 m x 0.08 m box at 0.2 mm per pixel.
  double x_min = 0.0, z_min = 0.0;  // lower-left corner of the field of view [m]
  double pixel = 2e-4;              // pixel edge in the object plane [m]
  int width = 1000, height = 400;   // columns (along x), rows (along z)
};

struct PivWindowSpec {
  int window_px = 32;        // interrogation window edge [px]
  bool half_overlap = true;  // 50 % overlap: windows every window_px / 2
  int step_px() const { return half_overlap ? window_px / 2 : window_px; }
};

/// Interrogation windows in metres on the XZ plane, window (i, k) at index k nx + i.
struct WindowGrid {
  double x_min = 0.0, z_min = 0.0;  // lower-left corner of window (0, 0) [m]
  double window = 0.0;              // window edge [m]
  double step = 0.0;                // distance between neighbouring windows [m]
  int nx = 0, nz = 0;               // windows along x and z

  std::size_t size() const { return std::size_t(nx) * std::size_t(nz); }
  std::size_t index(int i, int k) const { return std::size_t(k) * std::size_t(nx) + i; }
  double x_lo(int i) const { return x_min + i * step; }
  double z_lo(int k) const { return z_min + k * step; }
  double centre_x(int i) const { return x_lo(i) + 0.5 * window; }
  double centre_z(int k) const { return z_lo(k) + 0.5 * window; }
};

/// The window grid of `camera` divided into `windows`: as many whole windows as fit, from the
/// lower-left pixel. Throws std::invalid_argument for a window of fewer than 4 px or an odd
/// window with overlap (the step must be a whole number of pixels).
inline WindowGrid window_grid(const PivCamera& camera, const PivWindowSpec& windows) {
  const int n = windows.window_px, s = windows.step_px();
  if (n < 4 || (windows.half_overlap && n % 2 != 0))
    throw std::invalid_argument("PIV window must be >= 4 px, and even with 50 % overlap");
  auto count = [n, s](int extent) { return extent < n ? 0 : (extent - n) / s + 1; };
  return {.x_min = camera.x_min,
          .z_min = camera.z_min,
          .window = n * camera.pixel,
          .step = s * camera.pixel,
          .nx = count(camera.width),
          .nz = count(camera.height)};
}

/// A window grid given in metres alone, for the particle projection without images: windows
/// of edge `window` [m] from (x_min, z_min) over x_len x z_len [m], as many as fit (a window
/// that reaches the far edge to within 1e-9 of its size still counts).
inline WindowGrid window_grid(double x_min, double z_min, double x_len, double z_len, double window,
                              bool half_overlap) {
  if (!(window > 0.0)) throw std::invalid_argument("PIV window must be > 0 m");
  const double step = half_overlap ? 0.5 * window : window;
  auto count = [&](double extent) {
    return extent < window * (1.0 - 1e-9) ? 0 : int((extent - window) / step + 1e-9) + 1;
  };
  return {.x_min = x_min,
          .z_min = z_min,
          .window = window,
          .step = step,
          .nx = count(x_len),
          .nz = count(z_len)};
}

}  // namespace pollen::measure
