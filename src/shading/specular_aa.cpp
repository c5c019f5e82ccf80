#include "dgtex/shading/specular_aa.hpp"

#include <algorithm>
#include <cmath>

#include "dgtex/math/symmetric_eigen2.hpp"

namespace dgtex {

template <class S>
Mat2<S> normal_covariance(const Mat23<S>& dn_dij, const Mat23<S>& frame, S pixel_variance) {
  const Mat2<S> n = dn_dij * frame.transpose();  // row a: (∂n/∂a · t, ∂n/∂a · b)
  return pixel_variance * (n.transpose() * n);
}

template <class S>
WidenedRoughness<S> widen_roughness(const GgxRoughness<S>& alpha, const Mat23<S>& frame,
                                    const Mat2<S>& covariance, S max_alpha) {
  if (!(covariance.cwiseAbs().maxCoeff() > 0)) return {alpha, frame};
  // Slope covariance: the lobe's diag(α²)/2 plus the normal's spread (symmetrised).
  const S a = alpha.x * alpha.x / 2 + covariance(0, 0);
  const S c = alpha.y * alpha.y / 2 + covariance(1, 1);
  const S b = (covariance(0, 1) + covariance(1, 0)) / 2;
  const SymmetricEigen2<S> e = symmetric_eigen2(a, b, c);
  const S cap = max_alpha * max_alpha;
  WidenedRoughness<S> w;
  w.alpha.x = std::sqrt(std::min(cap, std::max(S(0), 2 * e.lambda1)));
  w.alpha.y = std::sqrt(std::min(cap, std::max(S(0), 2 * e.lambda2)));
  // The eigenvectors in the frame's coordinates, mapped back to world directions.
  const Vec2<S> v1 = e.v1, v2(-e.v1(1), e.v1(0));
  w.frame.row(0) = v1(0) * frame.row(0) + v1(1) * frame.row(1);
  w.frame.row(1) = v2(0) * frame.row(0) + v2(1) * frame.row(1);
  return w;
}

Image normal_map_moments(const Image& normal_map) {
  Image m = make_image(normal_map.width, normal_map.height, 3);
  for (int y = 0; y < normal_map.height; ++y)
    for (int x = 0; x < normal_map.width; ++x) {
      const double tx = 2.0 * normal_map.at(x, y, 0) - 1;
      const double ty = normal_map.channels > 1 ? 2.0 * normal_map.at(x, y, 1) - 1 : 0.0;
      m.at(x, y, 0) = float(tx * tx);
      m.at(x, y, 1) = float(ty * ty);
      m.at(x, y, 2) = float(tx * ty);
    }
  return m;
}

Mat2<double> normal_map_covariance(const Vec2<double>& mean, const Vec3<double>& second) {
  const double a = std::max(0.0, second(0) - mean(0) * mean(0));
  const double c = std::max(0.0, second(1) - mean(1) * mean(1));
  double b = second(2) - mean(0) * mean(1);
  const double bound = std::sqrt(a * c);  // |b| ≤ √(ac): positive semi-definite
  b = std::clamp(b, -bound, bound);
  Mat2<double> cov;
  cov << a, b, b, c;
  return cov;
}

#define DGTEX_INSTANTIATE(S)                                                            \
  template Mat2<S> normal_covariance(const Mat23<S>&, const Mat23<S>&, S);              \
  template WidenedRoughness<S> widen_roughness(const GgxRoughness<S>&, const Mat23<S>&, \
                                               const Mat2<S>&, S);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
