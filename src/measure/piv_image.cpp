// Rendering Gaussian particle images. The profile is separable, exp(-8 (du^2 + dw^2) / d^2)
// = g(du) g(dw), so each spot costs two short 1-D tables and one product per pixel.
#include "src/measure/piv_image.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pollen::measure {

Image render_image(const PivCamera& camera, std::span<const double> x, std::span<const double> z,
                   double spot_diameter_px) {
  if (x.size() != z.size()) throw std::invalid_argument("render_image: x and z differ in size");
  if (!(spot_diameter_px > 0.0)) throw std::invalid_argument("render_image: spot diameter <= 0");
  Image img{.width = camera.width,
            .height = camera.height,
            .pixels = std::vector<float>(std::size_t(camera.width) * camera.height, 0.0f)};
  const double k = 8.0 / (spot_diameter_px * spot_diameter_px);   // I = exp(-k r^2), r in px
  const double reach = 1.5 * spot_diameter_px;                    // cut-off radius [px]
  const int span = static_cast<int>(std::ceil(2.0 * reach)) + 1;  // table length bound
  std::vector<double> gu(span), gw(span);
  for (std::size_t n = 0; n < x.size(); ++n) {
    // Continuous pixel coordinates with pixel centres at integers.
    const double u = (x[n] - camera.x_min) / camera.pixel - 0.5;
    const double w = (z[n] - camera.z_min) / camera.pixel - 0.5;
    const int c0 = std::max(0, static_cast<int>(std::ceil(u - reach)));
    const int c1 = std::min(camera.width - 1, static_cast<int>(std::floor(u + reach)));
    const int r0 = std::max(0, static_cast<int>(std::ceil(w - reach)));
    const int r1 = std::min(camera.height - 1, static_cast<int>(std::floor(w + reach)));
    if (c0 > c1 || r0 > r1) continue;  // wholly outside the field of view
    for (int c = c0; c <= c1; ++c) gu[c - c0] = std::exp(-k * (c - u) * (c - u));
    for (int r = r0; r <= r1; ++r) gw[r - r0] = std::exp(-k * (r - w) * (r - w));
    for (int r = r0; r <= r1; ++r) {
      float* row = img.pixels.data() + std::size_t(r) * img.width;
      for (int c = c0; c <= c1; ++c) row[c] += static_cast<float>(gu[c - c0] * gw[r - r0]);
    }
  }
  return img;
}

ImagePair render_image_pair(const ParticleView& p, const PivCamera& camera, double dt,
                            const LitSlab& slab, double spot_diameter_px) {
  if (!p.has_velocity()) throw std::invalid_argument("render_image_pair: view has no velocity");
  std::vector<double> xa, za, xb, zb;
  for (std::size_t n = 0; n < p.size(); ++n) {
    if (!slab.contains(p.y[n])) continue;
    xa.push_back(p.x[n]);
    za.push_back(p.z[n]);
    xb.push_back(p.x[n] + p.vx[n] * dt);
    zb.push_back(p.z[n] + p.vz[n] * dt);
  }
  return {render_image(camera, xa, za, spot_diameter_px),
          render_image(camera, xb, zb, spot_diameter_px)};
}

}  // namespace pollen::measure
