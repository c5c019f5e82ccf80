// Texture filtering against independent computations: a constant texture is reproduced
// exactly by every filter; a linear ramp is reproduced by bilinear and trilinear lookups in the
// interior (the tent-filtered pyramid of a ramp is the same ramp); SAT box averages against
// brute-force integration of the piecewise-constant image (every wrap mode); EWA against a
// brute-force Gaussian average over level 0, converging as the footprint grows; the trilinear
// LOD against each norm's value (formulas.md §13); pyramid sizes and means; and bad input.
#include "dgtex/texture/texture.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "support/finite_differences.hpp"
#include "texture/jacobians.hpp"

namespace dgtex {
namespace {

constexpr Filter kAll[] = {Filter::nearest,     Filter::bilinear, Filter::trilinear,
                           Filter::anisotropic, Filter::sat,      Filter::ewa};

Image filled(int w, int h, int c, auto&& f) {
  Image im = make_image(w, h, c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int ch = 0; ch < c; ++ch)
        im.at(x, y, ch) = float(f(x, y, ch));
  return im;
}

using test::jacobian;

TextureJacobian<float> random_jacobian(std::mt19937_64& g, double scale) {
  const Eigen::Vector4f e = test::uniform_vector<4>(g, -scale, scale).transpose().cast<float>();
  return jacobian(e(0), e(1), e(2), e(3));
}

TEST(Texture, PyramidSizesAndMeans) {
  auto g = test::rng(501);
  const Image base = filled(100, 37, 1, [&](int, int, int) { return test::uniform(g, 0, 1); });
  const Texture t(base, Wrap::repeat);
  EXPECT_EQ(t.levels(), 8);  // 100×37, 50×19, 25×10, 13×5, 7×3, 4×2, 2×1, 1×1
  EXPECT_EQ(t.level(1).width, 50);
  EXPECT_EQ(t.level(1).height, 19);
  EXPECT_EQ(t.level(7).width, 1);
  std::size_t texels = 0;
  for (int l = 0; l < t.levels(); ++l)
    texels += std::size_t(t.level(l).width) * t.level(l).height;
  EXPECT_LE(texels, 4 * 100 * 37 / 3 + 100);  // ≤ 4/3 of the base, plus odd-size rounding
  // The summed-area table: exactly twice the float base image (W·H doubles per channel).
  EXPECT_EQ(t.sat_bytes(), 2 * sizeof(float) * 100 * 37);
  EXPECT_EQ(Texture().sat_bytes(), 0u);
  // Power-of-two sizes with repeat: every level keeps the mean exactly ([1 3 3 1]/8 tent).
  const Image pot = filled(64, 32, 2, [&](int, int, int) { return test::uniform(g, 0, 1); });
  const Texture tp(pot, Wrap::repeat);
  auto mean = [](const Image& im, int c) {
    double s = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x)
        s += im.at(x, y, c);
    return s / (im.width * im.height);
  };
  for (int l = 1; l < tp.levels(); ++l)
    for (int c = 0; c < 2; ++c)
      EXPECT_NEAR(mean(tp.level(l), c), mean(pot, c), 1e-6);
}

TEST(Texture, EveryFilterReproducesAConstant) {
  auto g = test::rng(502);
  for (Wrap wrap : {Wrap::repeat, Wrap::clamp, Wrap::mirror}) {
    const Texture t(filled(37, 53, 3, [](int, int, int c) { return 0.25 + 0.25 * c; }), wrap);
    for (int k = 0; k < 2000; ++k) {
      const Vec2<float> uv = test::uniform_vector<2>(g, -2, 3).cast<float>();
      const auto j = random_jacobian(g, std::pow(10.0, test::uniform(g, -4, 1)));
      for (Filter f : kAll) {
        FilterOptions o;
        o.filter = f;
        const TextureSample s = t.sample(uv, j, o);
        ASSERT_EQ(s.status, Status::ok);
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(s.value(c), 0.25 + 0.25 * c, 4e-6) << int(f);  // float sums, ≤ 10⁴ terms
        ASSERT_EQ(s.value(3), 0);
      }
    }
  }
}

TEST(Texture, BilinearAndTrilinearReproduceALinearRamp) {
  // texel (x, y) = 0.3 + 0.01 x + 0.02 y; its continuous value at texel-space (X, Y) is
  // 0.3 + 0.01 (X − ½) + 0.02 (Y − ½). The tent pyramid of a ramp is the same ramp (clamp wrap,
  // away from the borders), so every level reconstructs the same value.
  const int n = 256;
  const Texture t(filled(n, n, 1, [](int x, int y, int) { return 0.3 + 0.01 * x + 0.02 * y; }),
                  Wrap::clamp);
  auto g = test::rng(503);
  for (int k = 0; k < 2000; ++k) {
    const double u = test::uniform(g, 0.3, 0.7), v = test::uniform(g, 0.3, 0.7);
    const double x = u * n, y = (1 - v) * n;
    const double want = 0.3 + 0.01 * (x - 0.5) + 0.02 * (y - 0.5);
    const TextureSample b =
        t.sample(Vec2<float>(float(u), float(v)), TextureJacobian<float>{}, {Filter::bilinear});
    ASSERT_NEAR(b.value(0), want, 2e-5);
    FilterOptions o;
    o.filter = Filter::trilinear;
    const TextureSample tl = t.sample(Vec2<float>(float(u), float(v)), random_jacobian(g, 0.05), o);
    ASSERT_NEAR(tl.value(0), want, 2e-4) << "lod " << tl.lod;
  }
}

TEST(Texture, SummedAreaTableMatchesBruteForce) {
  auto g = test::rng(504);
  const int w = 23, h = 17;
  const Image im = filled(w, h, 2, [&](int, int, int) { return test::uniform(g, 0, 1); });
  for (Wrap wrap_u : {Wrap::repeat, Wrap::clamp, Wrap::black})
    for (Wrap wrap_v : {Wrap::repeat, Wrap::clamp, Wrap::black}) {
      const Texture t(im, wrap_u, wrap_v);  // a mode per axis, as a lat-long environment has
      for (int k = 0; k < (wrap_u == wrap_v ? 500 : 150); ++k) {
        // Rectangles inside, across the borders and several periods wide.
        const double x0 = test::uniform(g, -30, 40), y0 = test::uniform(g, -30, 40);
        const double x1 = x0 + test::uniform(g, 0.1, 50), y1 = y0 + test::uniform(g, 0.1, 50);
        const Eigen::Array4f got = t.box_average(x0, y0, x1, y1);
        // Brute force: ∫ of the extended piecewise-constant image, texel by texel.
        for (int c = 0; c < 2; ++c) {
          double sum = 0;
          for (int y = int(std::floor(y0)); y < int(std::ceil(y1)); ++y)
            for (int x = int(std::floor(x0)); x < int(std::ceil(x1)); ++x) {
              const double ox = std::min(x1, x + 1.0) - std::max(x0, double(x));
              const double oy = std::min(y1, y + 1.0) - std::max(y0, double(y));
              if (ox > 0 && oy > 0) sum += ox * oy * t.texel(0, x, y)(c);
            }
          ASSERT_NEAR(got(c), sum / ((x1 - x0) * (y1 - y0)), 1e-5) << int(wrap_u) << int(wrap_v);
        }
      }
    }
}

TEST(Texture, AWrapModePerAxisActsAlongItsAxisOnly) {
  // Repeat along u and clamp along v (a lat-long environment): texels wrap along rows and
  // clamp along columns; a lookup across the u seam away from the v edges is the repeat
  // texture's, one at a v edge away from the u seam the clamp texture's — bit for bit, for
  // every filter and for the batched call.
  auto g = test::rng(905);
  const int w = 32, h = 16;
  const Image im = filled(w, h, 3, [&](int, int, int) { return test::uniform(g, 0, 1); });
  const Texture mixed(im, Wrap::repeat, Wrap::clamp), repeat(im, Wrap::repeat),
      clamp(im, Wrap::clamp);
  EXPECT_EQ(mixed.wrap_u(), Wrap::repeat);
  EXPECT_EQ(mixed.wrap_v(), Wrap::clamp);
  for (int y = 0; y < h; ++y) {
    EXPECT_EQ(mixed.texel(0, -1, y)(1), im.at(w - 1, y, 1));
    EXPECT_EQ(mixed.texel(0, w + 2, y)(1), im.at(2, y, 1));
  }
  for (int x = 0; x < w; ++x) {
    EXPECT_EQ(mixed.texel(0, x, -3)(2), im.at(x, 0, 2));
    EXPECT_EQ(mixed.texel(0, x, h + 1)(2), im.at(x, h - 1, 2));
  }
  const TextureJacobian<float> j = jacobian(1.3f / w, 0.4f / h, -0.3f / w, 0.9f / h);
  for (Filter f : kAll) {
    FilterOptions o;
    o.filter = f;
    for (const float u : {0.004f, 0.999f, 1.02f}) {  // across the seam, v in the middle
      const Vec2<float> uv(u, 0.47f);
      EXPECT_EQ(mixed.sample(uv, j, o).value.matrix(), repeat.sample(uv, j, o).value.matrix())
          << int(f) << " u " << u;
    }
    for (const float v : {0.003f, 0.995f, 1.2f}) {  // at a pole, u in the middle
      const Vec2<float> uv(0.53f, v);
      EXPECT_EQ(mixed.sample(uv, j, o).value.matrix(), clamp.sample(uv, j, o).value.matrix())
          << int(f) << " v " << v;
    }
  }
  FilterOptions o;
  o.filter = Filter::trilinear;
  std::vector<TextureLookup> in;
  for (int k = 0; k < 40; ++k)
    in.push_back({Vec2<float>(float(test::uniform(g, -1.5, 2.5)), float(test::uniform(g, -1, 2))),
                  random_jacobian(g, 0.05)});
  std::vector<TextureSample> out(in.size());
  mixed.sample(std::span(in), std::span(out), o);
  for (std::size_t k = 0; k < in.size(); ++k)
    EXPECT_NEAR((out[k].value - mixed.sample(in[k].uv, in[k].j, o).value).abs().maxCoeff(), 0,
                2e-5)  // as TextureBatch.TrilinearEqualsTheOneLookupCall: log2 rounding
        << k;
}

TEST(Texture, TrilinearLodFollowsTheChosenNorm) {
  const Texture t(filled(512, 512, 1, [](int, int, int) { return 1.0; }));
  // A thin ellipse rotated 45° in screen space: the norms differ (formulas.md §13).
  const double c = std::cos(std::numbers::pi / 4);
  Mat2<float> j;
  j << float(c * 8 / 512), float(-c * 1 / 512), float(c * 8 / 512), float(c * 1 / 512);
  TextureJacobian<float> tj;
  tj.duv_dij = j;
  tj.status = Status::ok;
  const Mat2<float> jt = jacobian_in_texels(j, 512, 512);
  for (Norm n : {Norm::l1, Norm::linf, Norm::heckbert, Norm::sigma1, Norm::sqrt_area}) {
    FilterOptions o;
    o.filter = Filter::trilinear;
    o.norm = n;
    EXPECT_NEAR(t.sample(Vec2<float>(0.5f, 0.5f), tj, o).lod, std::log2(norm(jt, n)), 1e-5);
  }
  // σ1 = 8 texels: LOD 3. Heckbert = √(32.5) < 8.
  FilterOptions o;
  o.filter = Filter::trilinear;
  EXPECT_NEAR(t.sample(Vec2<float>(0.5f, 0.5f), tj, o).lod, 3, 1e-5);
  o.norm = Norm::heckbert;
  EXPECT_LT(t.sample(Vec2<float>(0.5f, 0.5f), tj, o).lod, 3);
  o.lod_bias = 1;
  EXPECT_NEAR(t.sample(Vec2<float>(0.5f, 0.5f), tj, o).lod, std::log2(norm(jt, Norm::heckbert)) + 1,
              1e-5);
}

TEST(Texture, EwaLevelIsTheCoarsestWhoseGaussianKeepsEwaMinorTexels) {
  // J = s·R (a rotation) in texels, anisotropy 4 along one axis: the minor variance of the
  // pixel's Gaussian over the bilinear texture is (ewa_sigma·s/4)² + 1/6 level-0 texels². The
  // tent pyramid's level l already averages level 0 over (4^l − 1)/4 texels² (each [1 3 3 1]/8
  // step adds ¾ of its input texel²), so the Gaussian left to sum there has minor variance
  // (that − (4^l − 1)/4)/4^l of its own texels². EWA reads, and reports, the coarsest level
  // where that is at least ewa_minor_texels².
  const Texture t(filled(1024, 1024, 1, [](int, int, int) { return 1.0; }));
  const double s = 64, a = 0.3;
  Mat2<float> jt;
  jt << float(s * std::cos(a)), float(s * std::sin(a)), float(-s / 4 * std::sin(a)),
      float(s / 4 * std::cos(a));
  Mat2<float> j = jt;
  j.col(0) /= 1024.0f;
  j.col(1) /= -1024.0f;
  const double sigma = FilterOptions{}.ewa_sigma;
  const double minor = std::pow(sigma * s / 4, 2) + 1.0 / 6;
  const auto left_at = [&](double l) {
    return (minor - (std::pow(4, l) - 1) / 4) / std::pow(4, l);
  };
  for (const float m : {0.25f, 0.5f, 1.0f, 2.0f}) {
    FilterOptions o;
    o.ewa_minor_texels = m;
    const float lod =
        t.sample(Vec2<float>(0.4f, 0.6f), jacobian(j(0, 0), j(0, 1), j(1, 0), j(1, 1)), o).lod;
    EXPECT_EQ(lod, std::floor(lod)) << m;
    EXPECT_GE(left_at(lod), double(m) * m) << m;
    EXPECT_LT(left_at(lod + 1), double(m) * m) << m;
  }
  // Out of range or NaN: clamped, or the default.
  FilterOptions o;
  o.ewa_minor_texels = 100;
  const auto lod = [&] {
    return t.sample(Vec2<float>(0.4f, 0.6f), jacobian(j(0, 0), j(0, 1), j(1, 0), j(1, 1)), o).lod;
  };
  EXPECT_GE(left_at(lod()), 16);
  EXPECT_LT(left_at(lod() + 1), 16);
  o.ewa_minor_texels = std::numeric_limits<float>::quiet_NaN();
  EXPECT_GE(left_at(lod()), 1);
  EXPECT_LT(left_at(lod() + 1), 1);
}

TEST(Texture, EwaHasTheStatedWidthAtAnEdge) {
  // The filter EWA stands for: the pixel's Gaussian (σ = ewa_sigma pixels) over the bilinearly
  // reconstructed texture. A vertical edge between texel columns 511 and 512 of a 1024² texture;
  // a pixel d pixels from it, minified k texels per pixel (tilted, anisotropic). The truth is
  // the Gaussian's marginal across the edge, σ_x² = σ²(JᵀJ)₀₀ texels², integrated over the
  // bilinear interpolant of the texels (a ramp between the two texel centres) by quadrature —
  // no pyramid. A level's own blur or the reconstruction term counted on top of σ widens the
  // filter well past the bound, which leaves room only for the 3σ truncation and the weight
  // table.
  // A LOD bias of 1 must double the Gaussian.
  const int n = 1024;
  const Texture t(filled(n, n, 1, [](int x, int, int) { return x >= n / 2 ? 1.0 : 0.0; }),
                  Wrap::clamp);
  const double sigma = FilterOptions{}.ewa_sigma;
  const auto ramp = [&](double x) { return std::clamp(x - (n / 2 - 0.5), 0.0, 1.0); };
  for (const float minor_texels : {1.0f, 0.5f})
    for (const double k : {2.5, 5.0, 11.0, 23.0, 47.0})
      for (const float bias : {0.0f, 1.0f})  // a LOD bias of 1 doubles the Gaussian
        for (const double aniso : {1.0, 3.0})
          for (const double d : {-1.5, -0.5, 0.5, 1.0, 1.5}) {
            SCOPED_TRACE(testing::Message()
                         << "minor texels " << minor_texels << " k " << k << " aniso " << aniso
                         << " d " << d << " bias " << bias);
            const double a = 0.4;  // the pixel's i step k texels at 0.4 rad, its j step k/aniso
            Mat2<double> jt;
            jt << k * std::cos(a), k * std::sin(a), -k / aniso * std::sin(a),
                k / aniso * std::cos(a);
            const double texels = std::sqrt((jt.transpose() * jt)(0, 0));  // a pixel, along x
            const double sx = std::exp2(bias) * sigma * texels;
            const double cx = n / 2 + d * texels;  // the pixel centre d pixels from the edge
            double truth = 0, weight = 0;
            for (int q = -6000; q <= 6000; ++q) {
              const double z = q / 1000.0, wq = std::exp(-0.5 * z * z);
              truth += wq * ramp(cx + z * sx), weight += wq;
            }
            truth /= weight;
            FilterOptions o;
            o.ewa_minor_texels = minor_texels;
            o.lod_bias = bias;
            const TextureSample s = t.sample(Vec2<float>(float(cx / n), 0.5f),
                                             jacobian(float(jt(0, 0) / n), float(-jt(0, 1) / n),
                                                      float(jt(1, 0) / n), float(-jt(1, 1) / n)),
                                             o);
            ASSERT_EQ(s.status, Status::ok);
            // At ewa_minor_texels ½ (a speed knob) the Gaussian left at a coarse level is half a
            // texel wide, where the texel lattice shows in its sum.
            EXPECT_NEAR(s.value(0), truth, minor_texels == 1 ? 0.006 : 0.02);
          }
}

TEST(Texture, EwaOnAnyLevelIsTheExactGaussianAverage) {
  // Random texels; the reference is the filter EWA stands for (σ = ewa_sigma·J in texels, plus
  // the bilinear tent's 1/6 texel²), truncated at the same cutoff (3σ, the default, and 2σ),
  // summed over level 0 by brute force. EWA reads a coarser level (minor σ ≥ 1 texel, the
  // default, or ≥ ½, after the level's own blur), which must give the same sum.
  auto g = test::rng(505);
  const int n = 256;
  const Texture t(filled(n, n, 1, [&](int, int, int) { return test::uniform(g, 0, 1); }));
  for (const float minor_texels : {1.0f, 0.5f})
    for (const float cutoff : {3.0f, 2.0f}) {
      SCOPED_TRACE(testing::Message() << "cutoff " << cutoff << " minor texels " << minor_texels);
      FilterOptions o;
      o.ewa_cutoff = cutoff;
      o.ewa_minor_texels = minor_texels;
      for (double scale : {4.0, 16.0, 64.0}) {
        double worst = 0;
        for (int k = 0; k < 20; ++k) {
          const float u = float(test::uniform(g, 0, 1)), v = float(test::uniform(g, 0, 1));
          const float a = float(test::uniform(g, 0, 2 * std::numbers::pi));
          Mat2<float> jt;  // texels per pixel, anisotropy 2
          jt << float(scale * std::cos(a)), float(scale * std::sin(a)),
              float(-0.5 * scale * std::sin(a)), float(0.5 * scale * std::cos(a));
          Mat2<float> j = jt;
          j.col(0) /= float(n);
          j.col(1) /= -float(n);
          const TextureSample s =
              t.sample(Vec2<float>(u, v), jacobian(j(0, 0), j(0, 1), j(1, 0), j(1, 1)), o);
          worst = std::max(worst,
                           std::abs(s.value(0) - test::gaussian_average(t, n, u, v, jt, cutoff)));
        }
        // The worst of 20 on white noise, where a coarser level's prefilter shows most. Bounds:
        // the worst over 41 seeds (DGTEX_TEST_SEED 0–40) with ~50 % margin; at 2σ the cut of the
        // narrower Gaussian left at a coarse level differs from the cut of the whole.
        EXPECT_LT(worst, cutoff == 3 ? 0.0025 : 0.011) << "scale " << scale;
      }
    }
}

TEST(Texture, EwaAtLevelZeroIsTheTruncatedGaussianSum) {
  // Footprints whose minor σ is under a texel (so EWA reads level 0 alone) and whose major σ is
  // past the magnification blend: thin, tilted ones, up to the anisotropy bound (16, where it
  // does not clamp), anywhere in the texture — across its edges too, under every wrap mode —
  // for 1–4 channels and a non-power-of-two size. The reference sums exp(−q/2) over the
  // truncated Gaussian (covariance σ² JᵀJ plus the bilinear tent's 1/6 texel², cut at 3σ)
  // texel by texel, through texel(), which applies the wrap mode. EWA's weights come from
  // Heckbert's 512-step table (±0.44 % a weight), hence the tolerance (measured ≤ 7.3e-4); every
  // row cut short by one texel costs 0.036–0.47 here.
  auto g = test::rng(507);
  const int w = 61, h = 47;
  const double sigma = FilterOptions{}.ewa_sigma;
  for (const Wrap wrap : {Wrap::repeat, Wrap::clamp, Wrap::mirror, Wrap::black})
    for (int c = 1; c <= 4; ++c) {
      SCOPED_TRACE(testing::Message() << "wrap " << int(wrap) << " channels " << c);
      const Texture t(filled(w, h, c, [&](int, int, int) { return test::uniform(g, 0, 1); }), wrap);
      double worst = 0;
      for (int k = 0; k < 60; ++k) {
        const double major = test::uniform(g, 0.6, 12), minor = major / test::uniform(g, 1, 15);
        if (minor >= 0.95) continue;  // level 0 only
        const double a = test::uniform(g, 0, std::numbers::pi);
        Mat2<double> jt;  // rows: the pixel's i and j steps in texels
        jt << major / sigma * std::cos(a), major / sigma * std::sin(a),
            -minor / sigma * std::sin(a), minor / sigma * std::cos(a);
        float u = float(test::uniform(g, -0.1, 1.1)), v = float(test::uniform(g, -0.1, 1.1));
        if (k % 2) {  // on a texel's centre, where q = 0 up to rounding, of either sign
          // (until this test, EWA dropped the texel when the rounding was below 0: errors to 0.1)
          u = (std::floor(u * w) + 0.5f) / float(w);
          v = 1 - (std::floor((1 - v) * h) + 0.5f) / float(h);
        }
        const TextureSample s = t.sample(Vec2<float>(u, v),
                                         jacobian(float(jt(0, 0) / w), float(-jt(0, 1) / h),
                                                  float(jt(1, 0) / w), float(-jt(1, 1) / h)),
                                         FilterOptions{});
        ASSERT_EQ(s.status, Status::ok);
        ASSERT_EQ(s.lod, 0.0f);
        const Mat2<double> cov =
            sigma * sigma * (jt.transpose() * jt) + (1.0 / 6) * Mat2<double>::Identity();
        const Mat2<double> inv = cov.inverse();
        // (u, v) as sample() reduces it: into one period, or to the texture's neighbourhood.
        const auto reduced = [&](double x) {
          return wrap == Wrap::repeat   ? x - std::floor(x)
                 : wrap == Wrap::mirror ? x - 2 * std::floor(x / 2)
                                        : std::clamp(x, -2.0, 3.0);
        };
        const double cx = reduced(u) * w, cy = (1 - reduced(v)) * h;
        const int r = int(3 * std::sqrt(cov.diagonal().maxCoeff())) + 2;
        Eigen::Array4d acc = Eigen::Array4d::Zero();
        double total = 0;
        for (int y = int(std::floor(cy)) - r; y <= int(std::floor(cy)) + r; ++y)
          for (int x = int(std::floor(cx)) - r; x <= int(std::floor(cx)) + r; ++x) {
            const Vec2<double> d(x + 0.5 - cx, y + 0.5 - cy);
            const double q = (d * inv * d.transpose())(0);
            if (q >= 9) continue;
            acc += std::exp(-0.5 * q) * t.texel(0, x, y).cast<double>();
            total += std::exp(-0.5 * q);
          }
        for (int ch = 0; ch < c; ++ch)
          worst = std::max(worst, std::abs(s.value(ch) - acc(ch) / total));
      }
      EXPECT_LT(worst, 0.002);
    }
}

TEST(Texture, EwaReadsNoTexelOutsideItsEllipse) {
  // EWA at level 0 over a texture whose texels are NaN wherever the truncated Gaussian is
  // plainly zero (q ≥ 9.5; the cut is at 9): a NaN that leaked into the sums — the texel just
  // past a row's end, which the four-float loads of three-channel texels read and must not
  // use, or a row cut too long — would make the result NaN. Thin, tilted footprints inside
  // the level, for 3 and 4 channels; case 0 is an upright one whose bounding box is inside
  // the level and whose last row ends on the level's last texel, where a four-float load
  // would end past the image (so that row is summed one texel at a time; the sanitizer build
  // reports the read if it is not).
  auto g = test::rng(513);
  const int w = 40, h = 30;
  const double sigma = FilterOptions{}.ewa_sigma;
  for (int c = 3; c <= 4; ++c)
    for (int k = 0; k < 40; ++k) {
      SCOPED_TRACE(testing::Message() << "channels " << c << " case " << k);
      double major = test::uniform(g, 0.6, 4), minor = major / test::uniform(g, 1, 8);
      double a = test::uniform(g, 0, std::numbers::pi);
      double cx = test::uniform(g, 14, w - 14), cy = test::uniform(g, 14, h - 14);
      if (k == 0)  // σ 1 texel down, 0.1 across: box x ≤ cx + 1.23, y ≤ cy + 3.24
        major = 1, minor = 0.1, a = std::numbers::pi / 2, cx = w - 1.25, cy = h - 2.75;
      if (minor >= 0.95) continue;  // level 0 only
      Mat2<double> jt;
      jt << major / sigma * std::cos(a), major / sigma * std::sin(a), -minor / sigma * std::sin(a),
          minor / sigma * std::cos(a);
      const Mat2<double> inv =
          (sigma * sigma * (jt.transpose() * jt) + (1.0 / 6) * Mat2<double>::Identity()).inverse();
      const auto q = [&](int x, int y) {
        const Vec2<double> d(x + 0.5 - cx, y + 0.5 - cy);
        return (d * inv * d.transpose())(0);
      };
      Image im = filled(w, h, c, [&](int, int, int) { return test::uniform(g, 0, 1); });
      Eigen::Array4d acc = Eigen::Array4d::Zero();
      double total = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const double qx = q(x, y);
          for (int ch = 0; ch < c && qx >= 9.5; ++ch)
            im.at(x, y, ch) = std::numeric_limits<float>::quiet_NaN();
          if (qx >= 9) continue;
          for (int ch = 0; ch < c; ++ch)
            acc(ch) += std::exp(-0.5 * qx) * im.at(x, y, ch);
          total += std::exp(-0.5 * qx);
        }
      const Texture t(im, Wrap::clamp);
      const TextureSample s = t.sample(Vec2<float>(float(cx / w), float(1 - cy / h)),
                                       jacobian(float(jt(0, 0) / w), float(-jt(0, 1) / h),
                                                float(jt(1, 0) / w), float(-jt(1, 1) / h)),
                                       FilterOptions{});
      ASSERT_EQ(s.lod, 0.0f);
      for (int ch = 0; ch < c; ++ch)  // the weights' table: ±0.44 % (as the test above)
        EXPECT_NEAR(s.value(ch), acc(ch) / total, 0.002) << "channel " << ch;
    }
}

TEST(Texture, FastEwaBoundsTheAnisotropyAtEightAndKeepsConstants) {
  const FilterOptions f = FilterOptions::fast_ewa();
  // Its anisotropy bound: a footprint 30 times longer than wide filters as the one whose minor
  // axis is widened to ⅛ of its major (blur rather than alias), at every angle; and a constant
  // texture comes back (to float rounding: 3/8 times a weight rounds).
  auto g = test::rng(515);
  const int n = 256;
  const Texture t(filled(n, n, 3, [&](int, int, int) { return test::uniform(g, 0, 1); }));
  const Texture constant(filled(n, n, 3, [](int, int, int) { return 0.375; }));
  for (int k = 0; k < 50; ++k) {
    const float u = float(test::uniform(g, 0, 1)), v = float(test::uniform(g, 0, 1));
    const double a = test::uniform(g, 0, std::numbers::pi), major = test::uniform(g, 1, 40);
    const auto at = [&](const Texture& tx, double minor) {
      return tx.sample(Vec2<float>(u, v),
                       jacobian(float(major * std::cos(a) / n), float(-major * std::sin(a) / n),
                                float(-minor * std::sin(a) / n), float(-minor * std::cos(a) / n)),
                       f);
    };
    const TextureSample thin = at(t, major / 30), widened = at(t, major / 8);
    EXPECT_NEAR(thin.lod, widened.lod, 1e-4) << "case " << k;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(thin.value(c), widened.value(c), 1e-4) << "case " << k;
      EXPECT_FLOAT_EQ(at(constant, major / 30).value(c), 0.375f) << "case " << k;
    }
  }
}

TEST(Texture, EwaMagnificationIsBilinearThenBlendsIn) {
  // A footprint whose major σ is at most ¼ texel is the bilinear reconstruction itself, exactly
  // (σ² JᵀJ's trace bounds the major variance, so most such lookups never reach the
  // eigen-decomposition); from ¼ to ½ texel EWA blends in, continuously.
  auto g = test::rng(511);
  const int n = 64;
  const Texture t(filled(n, n, 3, [&](int, int, int) { return test::uniform(g, 0, 1); }));
  const double sigma = FilterOptions{}.ewa_sigma;
  FilterOptions bilinear;
  bilinear.filter = Filter::bilinear;
  for (int k = 0; k < 200; ++k) {
    const float u = float(test::uniform(g, 0, 1)), v = float(test::uniform(g, 0, 1));
    const double a = test::uniform(g, 0, std::numbers::pi), ratio = test::uniform(g, 0, 1);
    const auto at = [&](double major) {  // major σ in texels; the minor, a fraction of it
      const double s = major / sigma, m = ratio * s;
      return t.sample(Vec2<float>(u, v),
                      jacobian(float(s * std::cos(a) / n), float(-s * std::sin(a) / n),
                               float(-m * std::sin(a) / n), float(-m * std::cos(a) / n)),
                      FilterOptions{});
    };
    const TextureSample b = t.sample(Vec2<float>(u, v), jacobian(0, 0, 0, 0), bilinear);
    for (const double major : {0.0, 0.1, 0.2, 0.2499}) {
      const TextureSample s = at(major);
      EXPECT_EQ(s.lod, 0.0f);
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(s.value(c), b.value(c)) << "major σ " << major;
    }
    const TextureSample just_past = at(0.2501), past = at(0.3), blended = at(0.45);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(just_past.value(c), b.value(c), 1e-3);
      EXPECT_NE(past.value(c), b.value(c));
      EXPECT_NE(blended.value(c), b.value(c));
    }
  }
}

TEST(Texture, BadInputHasDocumentedOutcomes) {
  const Texture t(filled(64, 64, 1, [](int x, int, int) { return x % 2; }));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (Filter f : kAll) {
    FilterOptions o;
    o.filter = f;
    const TextureSample s = t.sample(Vec2<float>(nan, 0.5f), jacobian(0.01f, 0, 0, 0.01f), o);
    EXPECT_EQ(s.status, Status::non_finite_input);
    EXPECT_EQ(s.value(0), 0);
  }
  FilterOptions o;  // EWA
  // No derivatives (a default Jacobian, or NaN in J): bilinear at level 0, said so.
  EXPECT_EQ(t.sample(Vec2<float>(0.3f, 0.3f), TextureJacobian<float>{}, o).status,
            Status::no_derivatives);
  EXPECT_EQ(t.sample(Vec2<float>(0.3f, 0.3f), jacobian(nan, 0, 0, 1), o).status,
            Status::no_derivatives);
  // A zero Jacobian is a valid, magnified lookup.
  const TextureSample z = t.sample(Vec2<float>(0.3f, 0.3f), jacobian(0, 0, 0, 0), o);
  EXPECT_EQ(z.status, Status::ok);
  EXPECT_TRUE(std::isfinite(z.value(0)));
  // An enormous footprint reads the top level (the mean, 0.5) at bounded cost, for every filter.
  for (Filter f : {Filter::trilinear, Filter::anisotropic, Filter::sat, Filter::ewa}) {
    o.filter = f;
    const TextureSample s = t.sample(Vec2<float>(0.3f, 0.3f), jacobian(1e30f, 0, 0, 1e29f), o);
    EXPECT_EQ(s.status, Status::ok);
    EXPECT_NEAR(s.value(0), 0.5, 1e-3) << int(f);
  }
}

TEST(Texture, FarCoordinatesWrapOrClampInsteadOfOverflowing) {
  // Repeat: any whole number of periods away is the same lookup (x − ⌊x⌋ is exact), however far;
  // mirror: every two periods; clamp and black: far out reads the edge or black. Every filter,
  // and coordinates far beyond int range in texels (3e9 · 64 texels) stay finite.
  auto g = test::rng(77);
  const Image im = filled(64, 32, 1, [&](int, int, int) { return test::uniform(g, 0, 1); });
  const TextureJacobian<float> j = jacobian(0.02f, 0.005f, -0.004f, 0.03f);
  for (Filter f : kAll) {
    FilterOptions o;
    o.filter = f;
    const Texture repeat(im, Wrap::repeat), mirror(im, Wrap::mirror), clamp(im, Wrap::clamp),
        black(im, Wrap::black);
    const Vec2<float> uv(0.3125f, 0.625f);
    EXPECT_EQ(repeat.sample(uv + Vec2<float>(4096, -2048), j, o).value(0),
              repeat.sample(uv, j, o).value(0))
        << int(f);
    EXPECT_EQ(mirror.sample(uv + Vec2<float>(4096, 2048), j, o).value(0),
              mirror.sample(uv, j, o).value(0))
        << int(f);
    EXPECT_EQ(clamp.sample(Vec2<float>(1e9f, 0.625f), j, o).value(0),
              clamp.sample(Vec2<float>(3, 0.625f), j, o).value(0))
        << int(f);
    EXPECT_EQ(black.sample(Vec2<float>(-1e9f, 0.625f), j, o).value(0), 0) << int(f);
    for (const Texture* t : {&repeat, &mirror, &clamp, &black})
      EXPECT_TRUE(std::isfinite(t->sample(Vec2<float>(3e9f, -3e9f), j, o).value(0))) << int(f);
  }
}

TEST(Image, RoundTripsAndErrorsNameTheFile) {
  const std::string dir = ::testing::TempDir();
  auto g = test::rng(506);
  const Image im = filled(20, 10, 3, [&](int, int, int) { return test::uniform(g, 0, 1); });
  // EXR keeps linear floats exactly (as half or float); PNG goes through 8-bit sRGB.
  ASSERT_EQ(save_image(im, dir + "/t.exr"), "");
  const ImageLoad exr = load_image(dir + "/t.exr");
  ASSERT_TRUE(exr.ok()) << exr.error;
  ASSERT_EQ(exr.image.width, 20);
  for (std::size_t k = 0; k < im.texels.size(); ++k)
    ASSERT_NEAR(exr.image.texels[k], im.texels[k], 1e-3);
  ASSERT_EQ(save_image(im, dir + "/t.png"), "");
  const ImageLoad png = load_image(dir + "/t.png");
  ASSERT_TRUE(png.ok()) << png.error;
  for (std::size_t k = 0; k < im.texels.size(); ++k) {  // one 8-bit sRGB step, in linear
    const float l = im.texels[k];
    const float step = srgb_to_linear(std::min(1.0f, linear_to_srgb(l) + 1 / 255.0f)) - l;
    ASSERT_NEAR(png.image.texels[k], l, std::max(step, 1e-4f));
  }
  // sRGB transfer round trip and its linear segment.
  for (float x = 0; x <= 1; x += 0.01f)
    ASSERT_NEAR(linear_to_srgb(srgb_to_linear(x)), x, 1e-6);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.21404f, 1e-5);
  // Missing, corrupt and unsupported files: an error naming the file.
  const ImageLoad missing = load_image(dir + "/no-such.png");
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.error.find("no-such.png"), std::string::npos);
  std::ofstream(dir + "/corrupt.png") << "\x89PNG\r\n\x1a\n this is not a png";
  const ImageLoad corrupt = load_image(dir + "/corrupt.png");
  EXPECT_FALSE(corrupt.ok());
  EXPECT_NE(corrupt.error.find("corrupt.png"), std::string::npos);
  std::ofstream(dir + "/notes.txt") << "hello";
  EXPECT_FALSE(load_image(dir + "/notes.txt").ok());
  EXPECT_NE(save_image(Image{}, dir + "/empty.png"), "");
}

// 8-bit files are read as bytes and decoded by a table: every value, in every transfer, must be
// what OpenImageIO's own floats of the file give through srgb_to_linear (the colour channels;
// alpha stays as stored), bit for bit.
TEST(Image, EightBitFilesDecodeAsOpenImageIOsFloatsThroughTheSrgbCurve) {
  const std::string path = ::testing::TempDir() + "/dgtex-all-bytes.png";
  std::vector<unsigned char> bytes(256 * 4);
  for (int k = 0; k < 256; ++k)
    for (int c = 0; c < 4; ++c)
      bytes[std::size_t(4 * k + c)] = static_cast<unsigned char>((k + 85 * c) % 256);
  {
    auto out = OIIO::ImageOutput::create(path);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(path, OIIO::ImageSpec(16, 16, 4, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, bytes.data()));
    ASSERT_TRUE(out->close());
  }
  std::vector<float> floats(bytes.size());
  {
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in);
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, floats.data()));
  }
  for (const Transfer t : {Transfer::automatic, Transfer::srgb, Transfer::linear}) {
    const ImageLoad l = load_image(path, t);
    ASSERT_TRUE(l.ok()) << l.error;
    ASSERT_EQ(l.image.texels.size(), floats.size());
    for (std::size_t i = 0; i < floats.size(); ++i) {
      const bool colour = i % 4 < 3 && t != Transfer::linear;
      ASSERT_EQ(l.image.texels[i], colour ? srgb_to_linear(floats[i]) : floats[i])
          << "transfer " << int(t) << " value " << i;
    }
  }
}

// 8-bit outputs are encoded by a table: every byte must be what OpenImageIO makes of the float
// linear_to_srgb(clamp(x, 0, 1)) — at random values, out of range, and within 64 floats either
// side of every byte's boundary, where a rounding slip would show.
TEST(Image, EightBitOutputsEncodeAsOpenImageIODoesTheSrgbCurve) {
  std::vector<float> values = {0.0f, -0.0f,  -1.0f,  1.0f,
                               2.0f, 1e-30f, 1e-45f, std::numeric_limits<float>::infinity()};
  for (int k = 0; k < 255; ++k) {
    float x = srgb_to_linear((k + 0.5f) / 255);
    for (int j = 0; j < 64; ++j)
      x = std::nextafter(x, 0.0f);
    for (int j = 0; j < 129; ++j, x = std::nextafter(x, 1.0f))
      values.push_back(x);
  }
  auto g = test::rng(907);
  while (values.size() % 3 != 0 || values.size() < 300000)
    values.push_back(test::uniform(g, 0, 1));
  const int width = 500, height = int(values.size() / 3 + width - 1) / width;
  Image im = make_image(width, height, 3);
  std::copy(values.begin(), values.end(), im.texels.begin());
  const std::string path = ::testing::TempDir() + "/dgtex-encode.png";
  ASSERT_EQ(save_image(im, path), "");
  std::vector<unsigned char> bytes(im.texels.size());
  {
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in);
    ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, bytes.data()));
  }
  int wrong = 0;
  for (std::size_t i = 0; i < im.texels.size(); ++i) {
    const float e = linear_to_srgb(std::clamp(im.texels[i], 0.0f, 1.0f));
    unsigned char expected;
    OIIO::convert_pixel_values(OIIO::TypeDesc::FLOAT, &e, OIIO::TypeDesc::UINT8, &expected, 1);
    if (bytes[i] != expected && ++wrong < 5)
      ADD_FAILURE() << "x = " << im.texels[i] << ": byte " << int(bytes[i]) << ", OIIO's "
                    << int(expected);
  }
  EXPECT_EQ(wrong, 0);
}

TEST(Image, AnExrWindowKeepsItsPlaceInTheFullImage) {
  Image im = make_image(5, 3, 2);
  for (std::size_t k = 0; k < im.texels.size(); ++k)
    im.texels[k] = float(k);
  im.x_origin = 7, im.y_origin = 2, im.full_width = 20, im.full_height = 10;
  const std::string path =
      (std::filesystem::temp_directory_path() / "dgtex-window-test.exr").string();
  ASSERT_EQ(save_image(im, path), "");
  const ImageLoad back = load_image(path, Transfer::linear, ImageUse::data);
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.image.width, 5);
  EXPECT_EQ(back.image.x_origin, 7);
  EXPECT_EQ(back.image.y_origin, 2);
  EXPECT_EQ(back.image.full_width, 20);
  EXPECT_EQ(back.image.full_height, 10);
  EXPECT_EQ(back.image.texels, im.texels);
  // Not EXR, or not inside its full image: refused, the file named.
  EXPECT_NE(save_image(im, path + ".png").find(".png"), std::string::npos);
  im.x_origin = 17;
  EXPECT_NE(save_image(im, path).find("inside"), std::string::npos);
  // A whole image is no window.
  ASSERT_EQ(save_image(make_image(4, 4, 1), path), "");
  EXPECT_FALSE(load_image(path, Transfer::linear, ImageUse::data).image.is_window());
}

TEST(Image, DataImagesKeepEveryChannelAndNonFiniteValues) {
  // A data image (the renderer's AOVs: NaN where there is none, more than 4 channels) reads
  // back whole only when asked; as a texture it is refused.
  const std::string path = ::testing::TempDir() + "/nan.exr";
  Image im = make_image(3, 2, 6);
  im.at(1, 0, 0) = std::numeric_limits<float>::quiet_NaN();
  im.at(2, 1, 0) = std::numeric_limits<float>::infinity();
  ASSERT_EQ(save_image(im, path), "");
  const ImageLoad refused = load_image(path);
  EXPECT_FALSE(refused.ok());
  EXPECT_NE(refused.error.find("non-finite"), std::string::npos);
  const ImageLoad kept = load_image(path, Transfer::automatic, ImageUse::data);
  ASSERT_TRUE(kept.ok()) << kept.error;
  EXPECT_EQ(kept.image.channels, 6);
  EXPECT_TRUE(std::isnan(kept.image.at(1, 0, 0)));
  EXPECT_EQ(kept.image.at(2, 1, 0), std::numeric_limits<float>::infinity());
  EXPECT_EQ(kept.image.at(0, 0, 0), 0.0f);
  im.at(1, 0, 0) = im.at(2, 1, 0) = 0;
  im.at(0, 1, 5) = 7;
  ASSERT_EQ(save_image(im, path), "");
  EXPECT_EQ(load_image(path).image.channels, 4);  // a texture: the first four
  EXPECT_EQ(load_image(path, Transfer::automatic, ImageUse::data).image.at(0, 1, 5), 7.0f);
}

TEST(Image, AHeaderOverTheBudgetIsAnErrorNotAnAllocation) {
  // A 70000² RGB PPM header with no pixels: 14.7·10⁹ values asked for, refused before reading.
  const std::string path = ::testing::TempDir() + "/huge.ppm";
  std::ofstream(path, std::ios::binary) << "P6\n70000 70000\n255\n";
  const ImageLoad l = load_image(path);
  ASSERT_FALSE(l.ok());
  EXPECT_NE(l.error.find("huge.ppm"), std::string::npos) << l.error;
  EXPECT_NE(l.error.find("budget"), std::string::npos) << l.error;
}

TEST(Image, LoadsTheRealTexturesOfAssimpTestmodels) {
  // Installed by scripts/install-deps (Debian's assimp-testmodels).
  const std::string earth = "/usr/share/assimp/models/LWO/LWO2/MappingModes/earthSpherical.jpg";
  const std::string grid = "/usr/share/assimp/models/LWO/LWO2/uvtest.png";
  if (!std::ifstream(earth) || !std::ifstream(grid))
    GTEST_SKIP() << "assimp-testmodels is not installed (scripts/install-deps installs it)";
  const ImageLoad e = load_image(earth);
  ASSERT_TRUE(e.ok()) << e.error;
  EXPECT_EQ(e.image.width, 2048);
  EXPECT_EQ(e.image.height, 1024);
  EXPECT_EQ(e.image.channels, 3);
  const ImageLoad g = load_image(grid);
  ASSERT_TRUE(g.ok()) << g.error;
  EXPECT_EQ(g.image.width, 512);
  // sRGB-decoded: linear values in [0, 1], with a mean well below the encoded mean.
  double mean = 0, encoded = 0;
  for (float t : e.image.texels) {
    ASSERT_GE(t, 0.0f);
    ASSERT_LE(t, 1.0f);
    mean += t, encoded += linear_to_srgb(t);
  }
  EXPECT_LT(mean, encoded);
  const Texture tex(e.image, Wrap::repeat);
  EXPECT_EQ(tex.levels(), 12);  // 2048×1024 … 1×1
  EXPECT_EQ(tex.level(11).width, 1);
}

}  // namespace
}  // namespace dgtex
