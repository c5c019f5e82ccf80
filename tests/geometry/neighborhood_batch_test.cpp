// The batched neighbourhood, neighborhoods(), against the one-point call it must equal: every
// built-in and autodiff surface, float and double, 10³ seeded points with invalid ones mixed
// in (poles, NaN, Inf) and a block count that does not divide the number of points. The
// built-ins' block derivatives take their sines and cosines from Eigen's vectorised sin/cos,
// which is checked against std::sin/cos here too.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dgtex/geometry/neighborhood.hpp"
#include "geometry/all_surfaces.hpp"
#include "support/finite_differences.hpp"
#include "support/simd_levels.hpp"

namespace dgtex {
namespace {

template <class S>
class NeighborhoodBatchTest : public ::testing::Test {};
TYPED_TEST_SUITE(NeighborhoodBatchTest, test::Scalars);

/// |a − b| ≤ tol·(1 + |b|) entrywise.
template <class M>
bool close(const M& a, const M& b, double tol) {
  return ((a - b).array().abs() <= tol * (1 + b.array().abs())).all();
}

template <class S>
double tolerance() {
  // The block's vectorised sin/cos differ from std's by a few ulp (float: Eigen's, double:
  // libmvec's), and κ's eigen-decomposition amplifies that where κ1 ≈ κ2, g01 = x_u·x_v
  // cancels to ε·|x_u||x_v|: the same ~400 ulp in either precision.
  return std::is_same_v<S, float> ? 5e-5 : 1e-13;
}

/// 1003 points of [0,1] × [v_lo, v_hi], every 37th at v = 0 (a pole on the sphere, an edge
/// elsewhere), every 41st with a NaN u, every 43rd with an infinite v.
template <class S>
std::vector<Vec2<S>> points(double v_lo, double v_hi) {
  auto g = test::rng(21);
  std::vector<Vec2<S>> uv;
  for (int k = 0; k < 1003; ++k) {
    Vec2<S> p = test::uniform_box(g, {0, 1}, {v_lo, v_hi}).template cast<S>();
    if (k % 37 == 5) p(1) = S(0);
    if (k % 41 == 7) p(0) = std::numeric_limits<S>::quiet_NaN();
    if (k % 43 == 9) p(1) = std::numeric_limits<S>::infinity();
    uv.push_back(p);
  }
  return uv;
}

TYPED_TEST(NeighborhoodBatchTest, EqualsTheOnePointCallOnEverySurface) {
  using S = TypeParam;
  test::for_each_surface<S>([](const char* name, const auto& surface, const auto&, double v_lo,
                               double v_hi) {
    const std::vector<Vec2<S>> uv = points<S>(v_lo, v_hi);
    std::vector<Neighborhood<S>> batch(uv.size());
    neighborhoods(surface, uv, std::span(batch));
    const double tol = tolerance<S>();
    int valid = 0, invalid = 0;
    for (std::size_t k = 0; k < uv.size(); ++k) {
      const Neighborhood<S> one = neighborhood(surface, uv[k](0), uv[k](1));
      const Neighborhood<S>& b = batch[k];
      SCOPED_TRACE(testing::Message() << name << " point " << k << " uv " << uv[k]);
      ASSERT_EQ(b.status, one.status);
      EXPECT_EQ(b.normal_source, one.normal_source);
      EXPECT_EQ(b.flipped, one.flipped);
      if (!one.valid()) {
        ++invalid;
        EXPECT_TRUE(close(b.position, one.position, tol)) << b.position << " vs " << one.position;
        EXPECT_EQ(b.normal, Vec3<S>::Zero());
        EXPECT_EQ(b.gaussian_curvature, S(0));
        continue;
      }
      ++valid;
      EXPECT_TRUE(close(b.position, one.position, tol));
      EXPECT_TRUE(close(b.normal, one.normal, tol)) << b.normal << " vs " << one.normal;
      EXPECT_EQ(b.uv, one.uv);
      EXPECT_TRUE(close(b.tangents, one.tangents, tol));
      for (int h = 0; h < 3; ++h)
        EXPECT_TRUE(close(b.hessian[h], one.hessian[h], tol));
      EXPECT_TRUE(close(b.metric, one.metric, tol));
      EXPECT_TRUE(close(b.curvature, one.curvature, tol)) << b.curvature << "\nvs\n"
                                                          << one.curvature;
      const double kscale = 1 + std::abs(double(one.kappa1)) + std::abs(double(one.kappa2));
      EXPECT_NEAR(b.gaussian_curvature, one.gaussian_curvature, tol * kscale * kscale);
      EXPECT_NEAR(b.mean_curvature, one.mean_curvature, tol * kscale);
      EXPECT_NEAR(b.kappa1, one.kappa1, tol * kscale);
      EXPECT_NEAR(b.kappa2, one.kappa2, tol * kscale);
      // Principal directions are defined only where κ1 ≠ κ2 (the sphere and the plane are
      // umbilic everywhere); there they must agree, elsewhere both must be a tangent frame.
      if (one.kappa1 - one.kappa2 > 1e-2 * kscale) {
        EXPECT_TRUE(close(b.direction1, one.direction1, 100 * tol));
        EXPECT_TRUE(close(b.direction2, one.direction2, 100 * tol));
      }
      EXPECT_NEAR(b.direction1.norm(), 1, tol);
      EXPECT_NEAR(b.direction1.dot(b.normal), 0, tol);
      EXPECT_TRUE(close(b.direction2, Vec3<S>(b.normal.cross(b.direction1)), tol));
    }
    EXPECT_GT(valid, 900) << name;
    EXPECT_GT(invalid, 40) << name;  // the NaN and Inf points at least
  });
}

TYPED_TEST(NeighborhoodBatchTest, TheKernelWritesExactlyCountPoints) {
  using S = TypeParam;
  constexpr int n = block_size<S>;
  const Torus<S> torus;
  S u[n], v[n];
  DerivativeBlock<S, n> d;
  for (int k = 0; k < n; ++k)
    u[k] = S(k) / n, v[k] = S(0.3);
  fill_derivatives(torus, u, v, d);
  for (int count : {-1, 0, 1, n - 1, n, n + 5}) {
    std::vector<Neighborhood<S>> out(n + 1);
    for (auto& nb : out)
      nb.status = Status::singular;  // a sentinel no kernel writes
    neighborhoods_from_derivatives(d, u, v, count, out.data());
    const int written = std::clamp(count, 0, n);
    for (int k = 0; k <= n; ++k) {
      SCOPED_TRACE(testing::Message() << "count " << count << " point " << k);
      if (k < written) {
        ASSERT_TRUE(out[k].valid());
        EXPECT_TRUE(close(out[k].normal, neighborhood(torus, u[k], v[k]).normal, 1e-5));
      } else {
        EXPECT_EQ(out[k].status, Status::singular);
      }
    }
  }
}

TYPED_TEST(NeighborhoodBatchTest, AShortOutputIsAnErrorNotAnOverrun) {
  using S = TypeParam;
  const std::vector<Vec2<S>> uv(9, Vec2<S>(0.3, 0.4));
  std::vector<Neighborhood<S>> out(8);
  EXPECT_THROW(neighborhoods(Torus<S>{}, std::span(uv), std::span(out)), std::length_error);
}

TYPED_TEST(NeighborhoodBatchTest, TheBlockKernelEqualsTheOnePointKernel) {
  // The same derivatives into both: no sin/cos difference, so the two agree to rounding
  // (bit for bit without FMA contraction), statuses included — on every surface.
  using S = TypeParam;
  constexpr int n = block_size<S>;
  test::for_each_surface<S>([](const char* name, const auto& surface, const auto&, double v_lo,
                               double v_hi) {
    const std::vector<Vec2<S>> uv = points<S>(v_lo, v_hi);
    for (std::size_t first = 0; first + n <= uv.size(); first += n) {
      S u[n], v[n];
      DerivativeBlock<S, n> d;
      for (int k = 0; k < n; ++k) {
        u[k] = uv[first + k](0), v[k] = uv[first + k](1);
        d.set(k, surface.derivatives(u[k], v[k]));
      }
      Neighborhood<S> out[n];
      neighborhoods_from_derivatives(d, u, v, n, out);
      for (int k = 0; k < n; ++k) {
        SCOPED_TRACE(testing::Message() << name << " point " << first + k);
        const Neighborhood<S> one = neighborhood_from_derivatives(d.get(k), Vec2<S>(u[k], v[k]));
        ASSERT_EQ(out[k].status, one.status);
        const double tol = 4 * std::numeric_limits<S>::epsilon();
        EXPECT_TRUE(close(out[k].normal, one.normal, tol));
        EXPECT_TRUE(close(out[k].curvature, one.curvature, tol));
        EXPECT_TRUE(close(out[k].direction1, one.direction1, tol));
        EXPECT_TRUE(close(out[k].direction2, one.direction2, tol));
        EXPECT_NEAR(out[k].kappa1, one.kappa1, tol * (1 + std::abs(one.kappa1)));
        EXPECT_NEAR(out[k].kappa2, one.kappa2, tol * (1 + std::abs(one.kappa2)));
        EXPECT_NEAR(out[k].gaussian_curvature, one.gaussian_curvature,
                    tol * (1 + std::abs(one.gaussian_curvature)));
      }
    }
  });
}

TYPED_TEST(NeighborhoodBatchTest, TheArrayFormEqualsTheOnePointKernel) {
  // Derivatives handed over as six arrays (how the Python package passes numpy's), a length
  // that is not a multiple of the block, invalid points mixed in, (u, v) carried through.
  using S = TypeParam;
  test::for_each_surface<S>(
      [](const char* name, const auto& surface, const auto&, double v_lo, double v_hi) {
        const std::vector<Vec2<S>> uv = points<S>(v_lo, v_hi);
        std::vector<Vec3<S>> p, pu, pv, puu, puv, pvv;
        for (const Vec2<S>& x : uv) {
          const SurfaceDerivatives<S> d = surface.derivatives(x(0), x(1));
          p.push_back(d.position), pu.push_back(d.dpdu), pv.push_back(d.dpdv);
          puu.push_back(d.d2pdu2), puv.push_back(d.d2pdudv), pvv.push_back(d.d2pdv2);
        }
        const DerivativeArrays<S> arrays{p, pu, pv, puu, puv, pvv};
        std::vector<Neighborhood<S>> out(uv.size());
        neighborhoods_from_derivatives(arrays, std::span<const Vec2<S>>(uv), std::span(out));
        for (std::size_t k = 0; k < uv.size(); ++k) {
          SCOPED_TRACE(testing::Message() << name << " point " << k);
          const Neighborhood<S> one = neighborhood_from_derivatives(
              SurfaceDerivatives<S>{p[k], pu[k], pv[k], puu[k], puv[k], pvv[k]}, uv[k]);
          ASSERT_EQ(out[k].status, one.status);
          const double tol = 4 * std::numeric_limits<S>::epsilon();
          EXPECT_TRUE(close(out[k].normal, one.normal, tol));
          EXPECT_TRUE(close(out[k].metric, one.metric, tol));
          EXPECT_TRUE(close(out[k].curvature, one.curvature, tol));
          EXPECT_NEAR(out[k].kappa1, one.kappa1, tol * (1 + std::abs(one.kappa1)));
          EXPECT_NEAR(out[k].mean_curvature, one.mean_curvature,
                      tol * (1 + std::abs(one.mean_curvature)));
          if (one.valid()) {
            EXPECT_EQ(out[k].uv, uv[k]);
          }
        }
        // Without (u, v): every uv is (0, 0), the geometry unchanged.
        neighborhoods_from_derivatives(arrays, std::span<const Vec2<S>>(), std::span(out));
        EXPECT_EQ(out[3].uv, Vec2<S>(0, 0));
      });
}

TYPED_TEST(NeighborhoodBatchTest, TheArrayFormRejectsMismatchedLengths) {
  using S = TypeParam;
  const std::vector<Vec3<S>> five(5, Vec3<S>(1, 0, 0)), four(4, Vec3<S>(0, 1, 0));
  std::vector<Neighborhood<S>> out(5);
  const std::vector<Vec2<S>> uv(5, Vec2<S>(0, 0)), uv4(4, Vec2<S>(0, 0));
  EXPECT_THROW(
      neighborhoods_from_derivatives(DerivativeArrays<S>{five, five, four, five, five, five},
                                     std::span<const Vec2<S>>(uv), std::span(out)),
      std::length_error);
  EXPECT_THROW(
      neighborhoods_from_derivatives(DerivativeArrays<S>{five, five, five, five, five, five},
                                     std::span<const Vec2<S>>(uv4), std::span(out)),
      std::length_error);
  std::vector<Neighborhood<S>> short_out(4);
  EXPECT_THROW(
      neighborhoods_from_derivatives(DerivativeArrays<S>{five, five, five, five, five, five},
                                     std::span<const Vec2<S>>(uv), std::span(short_out)),
      std::length_error);
}

TYPED_TEST(NeighborhoodBatchTest, TheAvx2InstanceEqualsTheBaselineBitForBit) {
  // neighborhoods() under every SIMD level this CPU has (dgtex/math/simd_level.hpp), on every
  // surface, invalid points included: the same operations at another width, so the same bits.
  // (From the one-point derivatives: the block evaluation's sin/cos is compared to a few ulp
  // below.)
  using S = TypeParam;
  int compared = 0;
  test::for_each_surface<S>(
      [&](const char* name, const auto& surface, const auto&, double v_lo, double v_hi) {
        const std::vector<Vec2<S>> uv = points<S>(v_lo, v_hi);
        std::vector<std::vector<Neighborhood<S>>> out;
        const auto levels = test::for_each_simd_level([&](SimdLevel) {
          out.emplace_back(uv.size());
          test::with_level_independent_derivatives(surface, [&](const auto& s) {
            neighborhoods(s, std::span<const Vec2<S>>(uv), std::span(out.back()));
          });
        });
        for (std::size_t l = 1; l < levels.size(); ++l)
          for (std::size_t k = 0; k < uv.size(); ++k) {
            ASSERT_TRUE(test::same_neighborhood(out[l][k], out[0][k]))
                << name << " point " << k << " under " << to_string(levels[l]);
            ++compared;
          }
      });
  if (compared == 0) GTEST_SKIP() << "this CPU has no AVX2: nothing to compare";
}

TYPED_TEST(NeighborhoodBatchTest, FullBlocksAreWrittenByTilesOnX86) {
  // The tiled write-out (AVX2, or SSE2 at the baseline level) is compiled for Neighborhood's
  // memory layout (Eigen's column-major matrices, the padding before the aligned G) and falls
  // back to field by field if the layout differs: this says so if a new Eigen or ABI ever
  // turns it off. TheAvx2InstanceEqualsTheBaselineBitForBit compares the two levels' values,
  // EqualsTheOnePointCallOnEverySurface both with the one-point call.
  using S = TypeParam;
#if defined(__x86_64__)
  test::for_each_simd_level(
      [](SimdLevel level) { EXPECT_TRUE(detail::tiled_write_out<S>()) << to_string(level); });
#else
  GTEST_SKIP() << "the tiles are x86-64 only";
#endif
}

TYPED_TEST(NeighborhoodBatchTest, BlockDerivativesAgreeUnderEverySimdLevel) {
  // The surfaces' block evaluation (fill_derivatives) under every SIMD level: within 4 ulp of
  // each quantity's scale (libmvec's AVX2 sin/cos and the SSE or, in float, Eigen's differ in
  // the last bit for many arguments), and NaN or the same infinity where not finite (the
  // variants' NaNs need not have the same bits).
  using S = TypeParam;
  constexpr int n = block_size<S>;
  constexpr double eps = std::numeric_limits<S>::epsilon();
  int compared = 0;
  test::for_each_surface<S>([&](const char* name, const auto& surface, const auto&, double v_lo,
                                double v_hi) {
    const std::vector<Vec2<S>> uv = points<S>(v_lo, v_hi);
    for (std::size_t first = 0; first + n <= uv.size(); first += n) {
      S u[n], v[n];
      for (int k = 0; k < n; ++k)
        u[k] = uv[first + std::size_t(k)](0), v[k] = uv[first + std::size_t(k)](1);
      std::vector<DerivativeBlock<S, n>> d;
      const auto levels = test::for_each_simd_level([&](SimdLevel) {
        d.emplace_back();
        fill_derivatives(surface, u, v, d.back());
      });
      for (std::size_t l = 1; l < levels.size(); ++l)
        for (int k = 0; k < n; ++k) {
          const auto a = d[l].get(k), b = d[0].get(k);
          const auto close = [&](const auto& x, const auto& y) {
            double scale = 1;  // the largest finite magnitude (NaN lanes: u = NaN)
            for (int c = 0; c < int(y.size()); ++c)
              if (std::isfinite(double(y.data()[c])))
                scale = std::max(scale, std::abs(double(y.data()[c])));
            for (int c = 0; c < int(x.size()); ++c) {
              const double p = double(x.data()[c]), q = double(y.data()[c]);
              if (std::isfinite(q) ? !(std::abs(p - q) <= 4 * eps * scale)
                                   : !(p == q || (std::isnan(p) && std::isnan(q))))
                return false;
            }
            return true;
          };
          ASSERT_TRUE(close(a.position, b.position) && close(a.dpdu, b.dpdu) &&
                      close(a.dpdv, b.dpdv) && close(a.d2pdu2, b.d2pdu2) &&
                      close(a.d2pdudv, b.d2pdudv) && close(a.d2pdv2, b.d2pdv2))
              << name << " point " << first + std::size_t(k) << " under " << to_string(levels[l]);
          ++compared;
        }
    }
  });
  if (compared == 0) GTEST_SKIP() << "this CPU has no AVX2: nothing to compare";
}

TEST(NeighborhoodBatchTest, AnEmptyInputWritesNothing) {
  std::vector<Vec2<float>> none;
  std::vector<Neighborhood<float>> out(1);
  out[0].status = Status::singular;
  neighborhoods(Sphere<float>{}, none, std::span(out));
  EXPECT_EQ(out[0].status, Status::singular);
}

void float_sincos_agree_with_the_standard_library() {
  constexpr double kPi = std::numbers::pi;
  // Over the angles the built-ins use (2π·u for u in [−2, 3], beyond one period on purpose)
  // and a few large ones: within 2 float ulp of 1, absolutely (what the derivatives see).
  constexpr int n = block_size<float>;
  auto g = test::rng(5);
  double worst = 0;
  for (int rep = 0; rep < 20000; ++rep) {
    float x[n], s[n], c[n];
    for (int k = 0; k < n; ++k)
      x[k] = float(rep < 19000 ? test::uniform(g, -4 * kPi, 6 * kPi) : test::uniform(g, -1e4, 1e4));
    detail::sincos_block(x, s, c);
    for (int k = 0; k < n; ++k) {
      worst = std::max(worst, std::abs(double(s[k]) - std::sin(double(x[k]))));
      worst = std::max(worst, std::abs(double(c[k]) - std::cos(double(x[k]))));
    }
  }
  EXPECT_LE(worst, 2 * std::numeric_limits<float>::epsilon());
  // exact at the angles where the built-ins' seams and poles are; NaN and ±∞ give NaN
  const float inf = std::numeric_limits<float>::infinity();
  float x[n] = {0, float(kPi / 2), -float(kPi / 2), float(kPi), std::nanf(""), inf, -inf, 1e30f},
        s[n], c[n];
  detail::sincos_block(x, s, c);
  EXPECT_EQ(s[0], 0.0f);
  EXPECT_EQ(c[0], 1.0f);
  EXPECT_NEAR(s[1], 1.0f, 1e-7);
  EXPECT_NEAR(s[2], -1.0f, 1e-7);
  EXPECT_NEAR(c[3], -1.0f, 1e-7);
  for (int k = 4; k < 7; ++k)
    EXPECT_TRUE(std::isnan(s[k]) && std::isnan(c[k])) << k;
  EXPECT_NEAR(s[7], std::sin(1e30f), 2e-7);
  EXPECT_NEAR(c[7], std::cos(1e30f), 2e-7);
}

TEST(NeighborhoodBatchTest, FloatSinCosAgreeWithTheStandardLibrary) {
  // sincos_block for floats under every SIMD level: libmvec's AVX2 entry points eight at a
  // time where the level is AVX2, Eigen's vectorised sin/cos otherwise.
  test::for_each_simd_level([](SimdLevel level) {
    SCOPED_TRACE(to_string(level));
    float_sincos_agree_with_the_standard_library();
  });
}

void double_sincos_agree_with_the_standard_library() {
  constexpr double kPi = std::numbers::pi;
  constexpr double eps = std::numeric_limits<double>::epsilon();
  auto g = test::rng(6);
  double worst = 0;
  for (int rep = 0; rep < 20000; ++rep) {
    const int n = 1 + rep % 7;
    double x[7], s[7], c[7];
    for (int k = 0; k < n; ++k)
      x[k] = rep < 19000 ? test::uniform(g, -4 * kPi, 6 * kPi) : test::uniform(g, -1e6, 1e6);
    detail::sincos_doubles(x, s, c, n);
    for (int k = 0; k < n; ++k) {
      worst = std::max(worst, std::abs(s[k] - std::sin(x[k])));
      worst = std::max(worst, std::abs(c[k] - std::cos(x[k])));
    }
  }
  EXPECT_LE(worst, 4 * eps);
  const double inf = std::numeric_limits<double>::infinity();
  double x[5] = {0, std::numeric_limits<double>::quiet_NaN(), inf, -inf, 1e300}, s[5], c[5];
  detail::sincos_doubles(x, s, c, 5);
  EXPECT_EQ(s[0], 0.0);  // the poles' sin θ and the seams' sin φ are exact
  EXPECT_EQ(c[0], 1.0);
  for (int k = 1; k < 4; ++k)
    EXPECT_TRUE(std::isnan(s[k]) && std::isnan(c[k])) << k;
  EXPECT_NEAR(s[4], std::sin(1e300), 4 * eps);
  EXPECT_NEAR(c[4], std::cos(1e300), 4 * eps);
}

TEST(NeighborhoodBatchTest, DoubleSinCosAgreeWithTheStandardLibrary) {
  // sincos_doubles (glibc's libmvec where built with it: four at a time with AVX2, two with
  // SSE; std::sin/cos for the rest), under every SIMD level: within 4 ulp of 1, absolutely,
  // over the built-ins' angles and large ones; NaN and ±∞ give NaN as std::sin/cos do; counts
  // of 1 to 7 reach every tail.
  test::for_each_simd_level([](SimdLevel level) {
    SCOPED_TRACE(to_string(level));
    double_sincos_agree_with_the_standard_library();
  });
}

}  // namespace
}  // namespace dgtex
