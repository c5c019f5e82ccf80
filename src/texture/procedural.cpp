#include "dgtex/texture/procedural.hpp"

#include <cmath>

namespace dgtex {

namespace {

template <class Pattern>
Image rasterize(int n, const Vec3<double>& a, const Vec3<double>& b, Pattern is_a) {
  Image im = make_image(n, n, 3);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double u = (x + 0.5) / n, v = (n - y - 0.5) / n;  // texel centres, v up
      const Vec3<double>& c = is_a(u, v) ? a : b;
      for (int k = 0; k < 3; ++k)
        im.at(x, y, k) = float(c(k));
    }
  return im;
}

}  // namespace

Image rasterize_checker(int resolution, int squares, const Vec3<double>& a, const Vec3<double>& b) {
  return rasterize(resolution, a, b, [squares](double u, double v) {
    return ((int(std::floor(u * squares)) + int(std::floor(v * squares))) & 1) == 0;
  });
}

Image rasterize_grid(int resolution, int cells, double line_width, const Vec3<double>& a,
                     const Vec3<double>& b) {
  const double hw = line_width / 2;
  return rasterize(resolution, a, b, [cells, hw](double u, double v) {
    const double fu = u * cells - std::floor(u * cells), fv = v * cells - std::floor(v * cells);
    return fu < hw || fu > 1 - hw || fv < hw || fv > 1 - hw;
  });
}

}  // namespace dgtex
