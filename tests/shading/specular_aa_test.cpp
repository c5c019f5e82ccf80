// Specular anti-aliasing against independent values: the normal's covariance over a box pixel
// against a Monte Carlo average of the tangential normal over the pixel; the widened roughness
// against its definition — an isotropic spread adds 2σ² to α², a spread along one axis widens
// only that axis, a rotated spread turns the frame to its eigenvectors, with the slope
// covariance (in 3-D) preserved — and the cap.
#include "dgtex/shading/specular_aa.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "dgtex/texture/texture.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

template <class S>
class SpecularAaTest : public ::testing::Test {};
TYPED_TEST_SUITE(SpecularAaTest, test::Scalars);

template <class S>
Mat23<S> frame_of(double angle) {
  // A tangent frame in the plane ⊥ n = (0.2, 0.3, 0.93)-ish, turned by `angle`.
  const Vec3<double> n = Vec3<double>(0.2, 0.3, 0.93).normalized();
  const Vec3<double> t0 = Vec3<double>(1, 0, 0).cross(n).normalized(), b0 = n.cross(t0);
  Mat23<double> f;
  f.row(0) = std::cos(angle) * t0 + std::sin(angle) * b0;
  f.row(1) = -std::sin(angle) * t0 + std::cos(angle) * b0;
  return f.cast<S>();
}

TYPED_TEST(SpecularAaTest, NormalCovarianceIsTheBoxPixelsSpreadOfTheNormal) {
  using S = TypeParam;
  auto g = test::rng(4101);
  const Mat23<S> f = frame_of<S>(0.4);
  // ∂n/∂(i,j): tangential (in the frame's plane), as a shape operator gives.
  const Mat2<double> m = (Mat2<double>() << 0.03, -0.01, 0.02, 0.05).finished();
  const Mat23<S> dn = Mat23<double>(m * f.template cast<double>()).template cast<S>();
  const Mat2<S> sigma = normal_covariance<S>(dn, f, S(1.0 / 12));
  // Monte Carlo over the box pixel: dn = [di dj] ∂n/∂(i,j), (di, dj) uniform in [−½, ½]².
  Mat2<double> mc = Mat2<double>::Zero();
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const Vec2<double> d(test::uniform(g, -0.5, 0.5), test::uniform(g, -0.5, 0.5));
    const Vec2<double> t = (d * dn.template cast<double>()) * f.template cast<double>().transpose();
    mc += t.transpose() * t;
  }
  mc /= n;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      EXPECT_NEAR(double(sigma(a, b)), mc(a, b), 0.01 * mc.cwiseAbs().maxCoeff()) << a << b;
}

TYPED_TEST(SpecularAaTest, WidenedRoughnessAddsTheSpreadToTheSlopeCovariance) {
  using S = TypeParam;
  const double tol = std::is_same_v<S, float> ? 1e-5 : 1e-12;
  const Mat23<S> f = frame_of<S>(0.0);
  const GgxRoughness<S> a{S(0.1), S(0.3)};
  // No spread: unchanged.
  WidenedRoughness<S> w = widen_roughness<S>(a, f, Mat2<S>::Zero());
  EXPECT_EQ(w.alpha.x, a.x);
  EXPECT_EQ(w.frame, f);
  // Isotropic σ²: α² + 2σ² on both axes.
  w = widen_roughness<S>(a, f, Mat2<S>::Identity() * S(0.01));
  const double ax = std::sqrt(0.01 + 0.02), ay = std::sqrt(0.09 + 0.02);
  EXPECT_NEAR(double(std::max(w.alpha.x, w.alpha.y)), ay, tol);
  EXPECT_NEAR(double(std::min(w.alpha.x, w.alpha.y)), ax, tol);
  // Along the tangent only: only that axis widens.
  Mat2<S> along = Mat2<S>::Zero();
  along(0, 0) = S(0.2);
  w = widen_roughness<S>(a, f, along);
  EXPECT_NEAR(double(w.alpha.x), std::sqrt(0.01 + 0.4), tol);
  EXPECT_NEAR(double(w.alpha.y), 0.3, tol);
  EXPECT_NEAR(std::abs(double(w.frame.row(0).dot(f.row(0)))), 1, tol);
  // Rotated: the slope covariance Fᵀ diag(α²/2) F (3×3) is the input's plus Σ, whatever frame.
  Mat2<S> rot;
  rot << S(0.02), S(0.015), S(0.015), S(0.05);
  w = widen_roughness<S>(a, f, rot);
  const auto slope = [](const GgxRoughness<S>& r, const Mat23<S>& fr) {
    const Mat2<double> d = Vec2<double>(double(r.x) * r.x / 2, double(r.y) * r.y / 2).asDiagonal();
    return Mat3<double>(fr.template cast<double>().transpose() * d * fr.template cast<double>());
  };
  const Mat3<double> want = slope(a, f) + f.template cast<double>().transpose() *
                                              rot.template cast<double>() *
                                              f.template cast<double>();
  EXPECT_LT((slope(w.alpha, w.frame) - want).cwiseAbs().maxCoeff(), tol);
  EXPECT_NEAR(double(w.frame.row(0).dot(w.frame.row(1))), 0, tol);
  // Handedness kept: t × b along the same normal.
  EXPECT_GT(double(w.frame.row(0).cross(w.frame.row(1)).dot(f.row(0).cross(f.row(1)))), 0);
  // The cap.
  w = widen_roughness<S>(a, f, Mat2<S>::Identity() * S(10), S(0.8));
  EXPECT_NEAR(double(w.alpha.x), 0.8, tol);
  EXPECT_NEAR(double(w.alpha.y), 0.8, tol);
}

TEST(NormalMapMoments, TheCovarianceOfStripesIsAcrossThemAndOfAConstantIsZero) {
  // Stripes of two normals t1, t2 alternating along x (ribs): under a footprint many stripes
  // wide, half of each — covariance (t1 − t2)(t1 − t2)ᵀ/4 in (x, y), zero along y; a constant
  // map: zero.
  const Vec3<double> t1 = Vec3<double>(0.4, 0.0, 1).normalized(),
                     t2 = Vec3<double>(-0.4, 0.0, 1).normalized();
  Image ribs = make_image(64, 64, 3), flat = make_image(64, 64, 3);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) {
        ribs.at(x, y, c) = float(((x % 2 ? t1 : t2)(c) + 1) / 2);
        flat.at(x, y, c) = float((t1(c) + 1) / 2);
      }
  const auto covariance = [](const Image& map) {
    const Texture t(map), m(normal_map_moments(map));
    TextureJacobian<float> j;
    j.duv_dij << 16.0f / 64, 0, 0, 16.0f / 64;  // 16 texels a pixel: many stripes
    j.status = Status::ok;
    const Vec2<float> uv(0.5f, 0.5f);
    const Eigen::Array4f first = t.sample(uv, j).value, second = m.sample(uv, j).value;
    return normal_map_covariance(Vec2<double>(2.0 * first(0) - 1, 2.0 * first(1) - 1),
                                 Vec3<double>(second(0), second(1), second(2)));
  };
  const Mat2<double> c = covariance(ribs);
  const double want = (t1(0) - t2(0)) * (t1(0) - t2(0)) / 4;
  EXPECT_NEAR(c(0, 0), want, 0.02 * want);
  EXPECT_NEAR(c(1, 1), 0, 1e-6);
  EXPECT_NEAR(c(0, 1), 0, 1e-6);
  EXPECT_LT(covariance(flat).cwiseAbs().maxCoeff(), 1e-6);
  // Positive semi-definite whatever filtering rounds to.
  const Mat2<double> psd =
      normal_map_covariance(Vec2<double>(0.5, 0.5), Vec3<double>(0.2, 0.3, 0.9));
  EXPECT_GE(psd(0, 0) * psd(1, 1) - psd(0, 1) * psd(1, 0), -1e-15);
}

}  // namespace
}  // namespace dgtex
