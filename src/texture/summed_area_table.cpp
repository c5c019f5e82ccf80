// The summed-area table (texture.hpp) and its exact box averages, for the sat filter.
#include "dgtex/texture/texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "texel_kernels.hpp"

namespace dgtex {

using namespace texture_detail;

const double* Texture::sat() const {
  // W × H sums per channel, S(x, y) = the sum of texels [0, x) × [0, y) stored at (x − 1, y − 1):
  // the zero row and column of S(0, ·) and S(·, 0) are not stored (sat_at() returns them), so
  // that the table is exactly twice the float base image.
  std::call_once(sat_->built, [this] {
    const Image& b = levels_[0];
    const int c = b.channels;
    std::vector<double>& t = sat_->sums;
    t.assign(std::size_t(b.width) * b.height * c, 0.0);
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x)
        for (int ch = 0; ch < c; ++ch)
          t[(std::size_t(y) * b.width + x) * c + ch] =
              b.at(x, y, ch) + sat_at(t.data(), x, y + 1, ch) + sat_at(t.data(), x + 1, y, ch) -
              sat_at(t.data(), x, y, ch);
  });
  return sat_->sums.data();
}

std::size_t Texture::sat_bytes() const {
  if (levels_.empty()) return 0;  // a default-constructed texture has no table
  sat();
  return sat_->sums.size() * sizeof(double);
}

double Texture::sat_at(const double* sat, int x, int y, int c) const {
  if (x == 0 || y == 0) return 0;
  const int w = levels_[0].width, ch = levels_[0].channels;
  return sat[(std::size_t(y - 1) * w + (x - 1)) * ch + c];
}

double Texture::integral(const double* sat, double x, double y, int c) const {
  const Image& b = levels_[0];
  const int w = b.width, h = b.height;
  // S(x, y) for x ∈ [0, W], y ∈ [0, H]: the bilinear interpolation of the table is the exact
  // integral of the piecewise-constant image.
  auto s = [&](double xx, double yy) {
    const int xi = std::min(int(xx), w - 1), yi = std::min(int(yy), h - 1);
    const double fx = xx - xi, fy = yy - yi;
    const double s00 = sat_at(sat, xi, yi, c), s10 = sat_at(sat, xi + 1, yi, c);
    const double s01 = sat_at(sat, xi, yi + 1, c), s11 = sat_at(sat, xi + 1, yi + 1, c);
    return s00 + fx * (s10 - s00) + fy * (s01 - s00) + fx * fy * (s11 - s10 - s01 + s00);
  };
  // Axis by axis, the extension's integral from the image's over [0, n]: repeat adds whole
  // periods (tile by tile), black stops at the edge, clamp (and mirror, integrated as clamp)
  // continues the edge texels beyond it.
  const auto along = [](double t, int n, Wrap wrap, const auto& f) {
    if (wrap == Wrap::repeat) {
      const double q = std::floor(t / n);
      return q * f(double(n)) + f(t - q * n);
    }
    const double tc = std::clamp(t, 0.0, double(n));
    if (wrap == Wrap::black || tc == t) return f(tc);
    const int edge = t > tc ? n - 1 : 0;
    return f(tc) + (t - tc) * (f(double(edge + 1)) - f(double(edge)));
  };
  return along(x, w, wrap_u_, [&](double xx) {
    return along(y, h, wrap_v_, [&](double yy) { return s(xx, yy); });
  });
}

Eigen::Array4f Texture::box_average(double x0, double y0, double x1, double y1) const {
  if (levels_.empty())
    throw std::logic_error("Texture::box_average: needs the texture in memory (it is " +
                           std::string(udim_     ? "a UDIM set"
                                       : cached_ ? "in a tile cache"
                                                 : "empty") +
                           ")");
  Eigen::Array4f v = Eigen::Array4f::Zero();
  // Periodicity: move the box's corner into the first tile, so that the table differences
  // below never subtract two huge, nearly equal integrals (enormous footprints).
  if (wrap_u_ == Wrap::repeat) {
    const double w = levels_[0].width, sx = std::floor(x0 / w) * w;
    x0 -= sx, x1 -= sx;
  }
  if (wrap_v_ == Wrap::repeat) {
    const double h = levels_[0].height, sy = std::floor(y0 / h) * h;
    y0 -= sy, y1 -= sy;
  }
  const double area = (x1 - x0) * (y1 - y0);
  if (!(area > 0)) return texel(0, int(std::floor(x0)), int(std::floor(y0)));
  const double* t = sat();
  for (int c = 0; c < channels(); ++c)
    v(c) = float((integral(t, x1, y1, c) - integral(t, x0, y1, c) - integral(t, x1, y0, c) +
                  integral(t, x0, y0, c)) /
                 area);
  return v;
}

}  // namespace dgtex
