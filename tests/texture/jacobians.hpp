// Shared by the texture tests: a valid Jacobian from its four entries, and the brute-force
// Gaussian average EWA stands for.
#pragma once

#include <cmath>

#include "dgtex/footprint/texture_jacobian.hpp"
#include "dgtex/texture/texture.hpp"

namespace dgtex::test {

/// J = [[a, b], [c, d]] = ∂(u,v)/∂(i,j), status ok.
inline TextureJacobian<float> jacobian(float a, float b, float c, float d) {
  TextureJacobian<float> j;
  j.duv_dij << a, b, c, d;
  j.status = Status::ok;
  return j;
}

/// The filter EWA stands for, by brute force over level 0 of `t` (n × n texels), channel 0:
/// the Gaussian of covariance σ² JᵀJ (J in texels, σ = ewa_sigma) plus the bilinear tent's
/// 1/6 texel², truncated at `cutoff` σ, centred on (u, v), each texel through texel() (the
/// wrap mode applied).
inline double gaussian_average(const Texture& t, int n, double u, double v, const Mat2<float>& jt,
                               double cutoff) {
  const double sigma = FilterOptions{}.ewa_sigma;
  const Mat2<double> cov =
      sigma * sigma * (jt.transpose() * jt).cast<double>() + (1.0 / 6) * Mat2<double>::Identity();
  const Mat2<double> inv = cov.inverse();
  const double cx = u * n, cy = (1 - v) * n, r = 3 * std::sqrt(cov.diagonal().maxCoeff());
  double acc = 0, total = 0;
  for (int y = int(cy - r) - 1; y <= int(cy + r) + 1; ++y)
    for (int x = int(cx - r) - 1; x <= int(cx + r) + 1; ++x) {
      const Vec2<double> d(x + 0.5 - cx, y + 0.5 - cy);
      const double q = (d * inv * d.transpose())(0);
      if (q >= cutoff * cutoff) continue;
      acc += std::exp(-0.5 * q) * t.texel(0, x, y)(0), total += std::exp(-0.5 * q);
    }
  return acc / total;
}

}  // namespace dgtex::test
