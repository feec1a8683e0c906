// FFT cross-correlation of interrogation windows with a three-point Gaussian peak fit.
#include "src/measure/piv_correlation.hpp"

#include <tbb/blocked_range.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

#include "src/util/parallel.hpp"

namespace pollen::measure {

namespace {

using Complex = std::complex<double>;

// In-place 2-D FFT of an n x n row-major block: the rows, then the columns (fwd2/inv2 of the
// kissfft back-end do nothing). The inverse carries Eigen's 1/n per pass, a constant factor
// that the peak search and the (log-ratio) peak fit do not see.
class Fft2 {
 public:
  explicit Fft2(int n) : m_n(n), m_in(n), m_out(n) {}
  void transform(std::vector<Complex>& data, bool inverse) {
    for (int r = 0; r < m_n; ++r) pass(data.data() + std::size_t(r) * m_n, 1, inverse);
    for (int c = 0; c < m_n; ++c) pass(data.data() + c, m_n, inverse);
  }

 private:
  void pass(Complex* line, int stride, bool inverse) {
    for (int i = 0; i < m_n; ++i) m_in[i] = line[std::size_t(i) * stride];
    if (inverse)
      m_fft.inv(m_out.data(), m_in.data(), m_n);
    else
      m_fft.fwd(m_out.data(), m_in.data(), m_n);
    for (int i = 0; i < m_n; ++i) line[std::size_t(i) * stride] = m_out[i];
  }
  int m_n;
  Eigen::FFT<double> m_fft;
  std::vector<Complex> m_in, m_out;
};

// The window's pixels minus their mean; false when the window is uniform (nothing to track).
bool load_window(const Image& img, int c0, int r0, int n, std::vector<Complex>& out) {
  double sum = 0.0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) sum += img.at(c0 + c, r0 + r);
  const double mean = sum / (double(n) * n);
  double var = 0.0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double v = img.at(c0 + c, r0 + r) - mean;
      out[std::size_t(r) * n + c] = v;
      var += v * v;
    }
  return var > 0.0;
}

// Sub-pixel offset of the peak from three samples (minus, centre, plus), centre the largest.
double peak_offset(double rm, double r0, double rp) {
  if (rm > 0.0 && r0 > 0.0 && rp > 0.0) {  // Gaussian: a parabola through the logarithms
    const double lm = std::log(rm), l0 = std::log(r0), lp = std::log(rp);
    const double den = 2.0 * lm - 4.0 * l0 + 2.0 * lp;
    if (den < 0.0) return (lm - lp) / den;
  }
  const double den = 2.0 * rm - 4.0 * r0 + 2.0 * rp;  // parabola through the samples
  return den < 0.0 ? (rm - rp) / den : 0.0;
}

// One window pair: correlation, integer peak, unbiased Gaussian fit. Holds its FFT and
// buffers, so each parallel task owns one.
class WindowCorrelator {
 public:
  explicit WindowCorrelator(int n) : m_n(n), m_fft(n), m_fa(std::size_t(n) * n), m_fb(m_fa) {}

  /// Displacement [px] of b's window at (c0 + ox, r0 + oz) against a's at (c0, r0), offset
  /// included; false when either window is uniform.
  bool displacement(const Image& a, const Image& b, int c0, int r0, int ox, int oz, double& dx,
                    double& dz) {
    const int n = m_n;
    if (!load_window(a, c0, r0, n, m_fa) || !load_window(b, c0 + ox, r0 + oz, n, m_fb))
      return false;
    m_fft.transform(m_fa, false);
    m_fft.transform(m_fb, false);
    for (std::size_t m = 0; m < m_fa.size(); ++m) m_fa[m] = std::conj(m_fa[m]) * m_fb[m];
    m_fft.transform(m_fa, true);  // m_fa now holds R(s) at (wrap(s_z), wrap(s_x))
    auto wrap = [n](int s) { return s < 0 ? s + n : s; };
    auto corr = [&](int sx, int sz) { return m_fa[std::size_t(wrap(sz)) * n + wrap(sx)].real(); };
    const int smax = n / 2 - 1;  // largest lag searched, so that both neighbours are distinct
    int px = 0, pz = 0;
    double best = -std::numeric_limits<double>::infinity();
    for (int sz = -smax; sz <= smax; ++sz)
      for (int sx = -smax; sx <= smax; ++sx)
        if (corr(sx, sz) > best) best = corr(sx, sz), px = sx, pz = sz;
    // Overlap weight of lag s along one axis; the other axis's factor is common to the three
    // samples of a fit and cancels in it.
    auto unbias = [n](double r, int s) { return r / (n - std::abs(s)); };
    dx = ox + px +
         peak_offset(unbias(corr(px - 1, pz), px - 1), unbias(best, px),
                     unbias(corr(px + 1, pz), px + 1));
    dz = oz + pz +
         peak_offset(unbias(corr(px, pz - 1), pz - 1), unbias(best, pz),
                     unbias(corr(px, pz + 1), pz + 1));
    return true;
  }

 private:
  int m_n;
  Fft2 m_fft;
  std::vector<Complex> m_fa, m_fb;
};

}  // namespace

PivVectors cross_correlate(const Image& a, const Image& b, const PivCamera& camera,
                           const PivWindowSpec& windows, double dt,
                           const PivCorrelationSpec& options) {
  for (const Image* img : {&a, &b})
    if (img->width != camera.width || img->height != camera.height ||
        img->pixels.size() != std::size_t(camera.width) * camera.height)
      throw std::invalid_argument("cross_correlate: image size differs from the camera's");
  if (!(dt > 0.0)) throw std::invalid_argument("cross_correlate: pulse separation must be > 0");
  const WindowGrid grid = window_grid(camera, windows);
  const int n = windows.window_px, step = windows.step_px();
  PivVectors out{.grid = grid,
                 .dx_px = std::vector<double>(grid.size(), 0.0),
                 .dz_px = std::vector<double>(grid.size(), 0.0),
                 .vx = std::vector<double>(grid.size(), 0.0),
                 .vz = std::vector<double>(grid.size(), 0.0),
                 .valid = std::vector<std::uint8_t>(grid.size(), 0)};

  pollen::parallel_for(tbb::blocked_range<std::size_t>(0, grid.size()), [&](const auto& range) {
    WindowCorrelator correlator(n);
    for (std::size_t w = range.begin(); w != range.end(); ++w) {
      const int c0 = static_cast<int>(w % grid.nx) * step,
                r0 = static_cast<int>(w / grid.nx) * step;
      double dx = 0.0, dz = 0.0;
      if (!correlator.displacement(a, b, c0, r0, 0, 0, dx, dz)) continue;
      if (options.window_offset) {
        // Whole-pixel offset of B's window, kept inside the image (a window at the edge
        // takes the largest offset that fits, and the correlation finds the rest).
        const int ox = std::clamp(static_cast<int>(std::lround(dx)), -c0, camera.width - n - c0);
        const int oz = std::clamp(static_cast<int>(std::lround(dz)), -r0, camera.height - n - r0);
        double dx2 = 0.0, dz2 = 0.0;
        if ((ox != 0 || oz != 0) && correlator.displacement(a, b, c0, r0, ox, oz, dx2, dz2))
          dx = dx2, dz = dz2;
      }
      out.dx_px[w] = dx;
      out.dz_px[w] = dz;
      out.vx[w] = dx * camera.pixel / dt;
      out.vz[w] = dz * camera.pixel / dt;
      out.valid[w] = 1;
    }
  });
  return out;
}

}  // namespace pollen::measure
