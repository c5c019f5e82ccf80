// GGX and the glossy BRDF against independent values: the distribution's normalisation
// ∫ D h_z dω = 1 and the visible-normal identity ∫ G1(wo) ⟨wo·h⟩ D dω_h = wo_z by quadrature
// (the second ties Smith's Λ to D); the visible-normal sampler against the density it states
// (moments of drawn normals vs quadrature of the pdf); the white furnace — the single-
// scattering albedo by quadrature and by the sampler agree, never exceed 1, and approach 1 as
// α → 0; the glossy BRDF's sampler against its pdf and eval, and its energy ≤ 1.
#include "dgtex/shading/ggx.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "dgtex/shading/glossy_brdf.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

constexpr double pi = std::numbers::pi;

template <class S>
class GgxTest : public ::testing::Test {};
TYPED_TEST_SUITE(GgxTest, test::Scalars);

/// ∫ f(w) dω over the upper hemisphere by the midpoint rule in (cos θ, φ), with the cos θ
/// nodes packed towards the pole (x = cos θ = 1 − s², ds) where GGX peaks for small α.
template <class F>
double hemisphere(const F& f, int n_theta = 1200, int n_phi = 256) {
  double sum = 0;
  for (int a = 0; a < n_theta; ++a) {
    const double s = (a + 0.5) / n_theta, z = 1 - s * s, dz = 2 * s / n_theta;
    const double r = std::sqrt(std::max(0.0, 1 - z * z));
    for (int b = 0; b < n_phi; ++b) {
      const double phi = 2 * pi * (b + 0.5) / n_phi;
      sum += f(Vec3<double>(r * std::cos(phi), r * std::sin(phi), z)) * dz * (2 * pi / n_phi);
    }
  }
  return sum;
}

Vec3<double> from_angles(double theta, double phi) {
  return Vec3<double>(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                      std::cos(theta));
}

const GgxRoughness<double> kRoughness[] = {{0.1, 0.1}, {0.3, 0.8}, {1, 1}, {0.05, 0.4}};

TYPED_TEST(GgxTest, DistributionIsNormalisedAndSmithMatchesItsVisibleNormals) {
  using S = TypeParam;
  const double tol = std::is_same_v<S, float> ? 2e-3 : 1e-3;
  for (const GgxRoughness<double>& ad : kRoughness) {
    const GgxRoughness<S> a{S(ad.x), S(ad.y)};
    const double norm = hemisphere(
        [&](const Vec3<double>& h) { return double(ggx_distribution<S>(h.cast<S>(), a)) * h(2); });
    EXPECT_NEAR(norm, 1, tol) << ad.x << " " << ad.y;
    for (const double theta : {0.0, 0.7, 1.3}) {
      const Vec3<double> wo = from_angles(theta, 0.4);
      const double projected = hemisphere([&](const Vec3<double>& h) {
        return double(ggx_visible_normal_pdf<S>(wo.cast<S>(), h.cast<S>(), a)) * wo(2);
      });
      EXPECT_NEAR(projected, wo(2), tol) << ad.x << " " << ad.y << " θ " << theta;
    }
  }
}

TYPED_TEST(GgxTest, VisibleNormalSamplesFollowTheirStatedDensity) {
  // The mean of h and of h_x h_y over drawn normals against the same moments of
  // ggx_visible_normal_pdf by quadrature; and the reflected directions' pdf likewise.
  using S = TypeParam;
  auto g = test::rng(2401);
  for (const GgxRoughness<double>& ad : kRoughness) {
    const GgxRoughness<S> a{S(ad.x), S(ad.y)};
    const Vec3<double> wo = from_angles(0.9, 2.1);
    const int n = 40000;
    Vec3<double> mean_h = Vec3<double>::Zero(), mean_wi = Vec3<double>::Zero();
    double above = 0;
    for (int k = 0; k < n; ++k) {
      const Vec2<S> u(S(test::uniform(g, 0, 1)), S(test::uniform(g, 0, 1)));
      const Vec3<S> h = ggx_sample_visible_normal<S>(wo.cast<S>(), a, u);
      ASSERT_NEAR(double(h.norm()), 1, 1e-5);
      ASSERT_GE(double(h(2)), 0);
      mean_h += h.template cast<double>();
      const Vec3<double> wi =
          2 * wo.dot(h.template cast<double>()) * h.template cast<double>() - wo;
      if (wi(2) > 0) mean_wi += wi, above += 1;
    }
    mean_h /= n;
    const auto moment = [&](auto&& pdf, int c) {
      return hemisphere([&](const Vec3<double>& w) { return pdf(w) * w(c); });
    };
    for (int c = 0; c < 3; ++c) {
      const double want = moment(
          [&](const Vec3<double>& h) {
            return double(ggx_visible_normal_pdf<S>(wo.cast<S>(), h.cast<S>(), a));
          },
          c);
      EXPECT_NEAR(mean_h(c), want, 0.01) << ad.x << " " << ad.y << " c" << c;
      const double want_wi = moment(
          [&](const Vec3<double>& wi) {
            return double(ggx_reflection_pdf<S>(wo.cast<S>(), wi.cast<S>(), a));
          },
          c);
      EXPECT_NEAR(mean_wi(c) / n, want_wi, 0.01) << ad.x << " " << ad.y << " wi c" << c;
    }
    const double mass = hemisphere([&](const Vec3<double>& wi) {
      return double(ggx_reflection_pdf<S>(wo.cast<S>(), wi.cast<S>(), a));
    });
    EXPECT_NEAR(mass, above / n, 0.01);  // the share of reflections that stay above
    EXPECT_LE(mass, 1 + 1e-3);
  }
}

TYPED_TEST(GgxTest, WhiteFurnaceSingleScatteringAlbedo) {
  // E(wo) = ∫ D G2 / (4 wo_z) dω_i with F = 1: by quadrature and by the visible-normal
  // sampler (weight G2/G1(wo), Heitz 2018), ≤ 1, → 1 as α → 0.
  using S = TypeParam;
  auto g = test::rng(2402);
  for (const double alpha : {0.02, 0.2, 0.5, 1.0})
    for (const double theta : {0.0, 0.8, 1.4}) {
      const GgxRoughness<S> a{S(alpha), S(alpha)};
      const Vec3<double> wo = from_angles(theta, 0.3);
      // Over half-vectors, where the lobe peaks at the pole for every wo: dω_i = 4 wo·h dω_h.
      const double quad = hemisphere([&](const Vec3<double>& h) {
        const Vec3<double> wi = 2 * wo.dot(h) * h - wo;
        if (!(wi(2) > 0) || !(wo.dot(h) > 0)) return 0.0;
        return double(ggx_distribution<S>(h.cast<S>(), a) *
                      ggx_masking_shadowing<S>(wo.cast<S>(), wi.cast<S>(), a)) *
               wo.dot(h) / wo(2);
      });
      double mc = 0;
      const int n = 20000;
      for (int k = 0; k < n; ++k) {
        const Vec2<S> u(S(test::uniform(g, 0, 1)), S(test::uniform(g, 0, 1)));
        const Vec3<double> h =
            ggx_sample_visible_normal<S>(wo.cast<S>(), a, u).template cast<double>();
        const Vec3<double> wi = 2 * wo.dot(h) * h - wo;
        const double p = ggx_reflection_pdf<S>(wo.cast<S>(), wi.cast<S>(), a);
        if (p > 0) mc += ggx_reflection_cos<S>(wo.cast<S>(), wi.cast<S>(), a) / p;
      }
      mc /= n;
      EXPECT_LE(quad, 1 + 2e-3) << alpha << " " << theta;
      EXPECT_NEAR(mc, quad, 0.01) << alpha << " " << theta;
      if (alpha <= 0.02 && theta < 1) {
        EXPECT_GT(quad, 0.99) << theta;
      }
      if (alpha >= 1) {
        EXPECT_LT(quad, 0.9) << theta;  // the single-scattering loss is real
      }
    }
}

TEST(Ggx, TheAlbedoTableIsTheWhiteFurnaceQuadrature) {
  // ggx_albedo against the half-vector quadrature of WhiteFurnaceSingleScatteringAlbedo, between
  // the table's nodes too.
  for (const double alpha : {0.02, 0.1, 0.27, 0.5, 0.73, 1.0})
    for (const double mu : {0.05, 0.31, 0.6, 0.87, 1.0}) {
      const Vec3<double> wo(std::sqrt(1 - mu * mu), 0, mu);
      const GgxRoughness<double> a{alpha, alpha};
      const double quad = hemisphere([&](const Vec3<double>& h) {
        const Vec3<double> wi = 2 * wo.dot(h) * h - wo;
        if (!(wi(2) > 0) || !(wo.dot(h) > 0)) return 0.0;
        return ggx_distribution(h, a) * ggx_masking_shadowing(wo, wi, a) * wo.dot(h) / wo(2);
      });
      EXPECT_NEAR(ggx_albedo(mu, alpha), quad, 0.01) << "α " << alpha << " μ " << mu;
    }
  EXPECT_LE(ggx_albedo(1, 1), ggx_albedo(1, 0.1));  // rougher loses more
}

/// What ggx_albedo's table holds at its nodes (src/shading/ggx_albedo_table.hpp): E(μ, α) by
/// the midpoint rule over half-vectors (dω_i = 4 wo·h dω_h), in u with tan θ_h = α tan u:
/// GGX's peak, α wide in tan θ_h, becomes smooth in u for every α.
double albedo_by_quadrature(double mu, double alpha) {
  const double pi = std::numbers::pi;
  const Vec3<double> wo(std::sqrt(std::max(0.0, 1 - mu * mu)), 0, mu);
  const GgxRoughness<double> a{alpha, alpha};
  constexpr int nt = 96, np = 48;
  const double du = (pi / 2) / nt;
  double sum = 0;
  for (int i = 0; i < nt; ++i) {
    const double tu = std::tan((i + 0.5) * du);
    const double theta = std::atan(alpha * tu);
    const double dtheta = alpha * (1 + tu * tu) / (1 + alpha * alpha * tu * tu) * du;
    const double z = std::cos(theta), r = std::sin(theta);
    for (int j = 0; j < np; ++j) {
      const double phi = pi * (j + 0.5) / np;  // symmetric in φ: half the circle, twice
      const Vec3<double> h(r * std::cos(phi), r * std::sin(phi), z);
      const double oh = wo.dot(h);
      const Vec3<double> wi = 2 * oh * h - wo;
      if (!(oh > 0) || !(wi(2) > 0)) continue;
      sum += ggx_distribution(h, a) * ggx_masking_shadowing(wo, wi, a) * oh / mu * r * dtheta *
             (2 * pi / np);
    }
  }
  return sum;
}

TEST(Ggx, TheAlbedoTableHoldsItsQuadratureAtTheNodes) {
  // Nodes μ_m = max(m/16, 0.02), α_a = max((a/16)², 0.001), √α uniform; the lookup at a node is
  // the node's value. On a mismatch (the BRDF changed), the failure prints the table to paste.
  constexpr int n = 17;
  std::ostringstream table;
  table << std::setprecision(17);
  for (int a = 0; a < n; ++a) {
    table << "\n   ";
    for (int m = 0; m < n; ++m) {
      const double r = double(a) / (n - 1), mu = double(m) / (n - 1);
      const double e = albedo_by_quadrature(std::max(0.02, mu), std::max(0.001, r * r));
      table << " " << e << ",";
      EXPECT_NEAR(ggx_albedo(mu, r * r), e, 1e-15) << "α node " << a << " μ node " << m;
    }
  }
  if (HasFailure()) ADD_FAILURE() << "the table, α rows by μ columns:" << table.str();
}

TEST(GlossyBrdf, SamplerMatchesItsPdfAndEnergyIsConserved) {
  auto g = test::rng(2403);
  for (const double metallic : {0.0, 0.5, 1.0})
    for (const double alpha : {0.15, 0.3, 0.9}) {
      GlossyBrdf f;
      f.base_color = Vec3<double>(1, 1, 1);
      f.metallic = metallic;
      f.alpha = {alpha, alpha * 0.7};
      const Vec3<double> wo = from_angles(0.6, 1.0);
      // Albedo by quadrature (≤ 1 for a white base) and by the sampler.
      // (A white base: every channel is the same.)
      const double quad = hemisphere([&](const Vec3<double>& wi) { return f.eval_cos(wo, wi)(1); });
      Vec3<double> mc = Vec3<double>::Zero();
      const int n = 20000;
      double drawn = 0;
      for (int k = 0; k < n; ++k) {
        const Vec3<double> u(test::uniform(g, 0, 1), test::uniform(g, 0, 1),
                             test::uniform(g, 0, 1));
        const GlossyBrdf::Sample s = f.sample(wo, u);
        if (!(s.pdf > 0)) continue;
        drawn += 1;
        ASSERT_NEAR(s.pdf, f.pdf(wo, s.wi), 1e-9 * s.pdf);
        ASSERT_LT((s.weight - f.eval_cos(wo, s.wi) / s.pdf).cwiseAbs().maxCoeff(), 1e-9);
        mc += s.weight;
      }
      mc /= n;
      EXPECT_LE(quad, 1 + 2e-3) << metallic << " " << alpha;
      EXPECT_NEAR(mc(1), quad, 0.015) << metallic << " " << alpha;
      // The pdf integrates to at most 1 (specular reflections below the horizon are lost).
      const double mass = hemisphere([&](const Vec3<double>& wi) { return f.pdf(wo, wi); });
      // The pdf's mass is the share of samples that land above the surface (specular
      // reflections below it are lost, most at high α).
      EXPECT_NEAR(mass, drawn / n, 0.01) << metallic << " " << alpha;
      EXPECT_LE(mass, 1 + 2e-3);
    }
}

TEST(GlossyBrdf, AMetalIsItsFresnelTimesGgxAndADielectricKeepsItsBase) {
  const Vec3<double> wo = from_angles(0.5, 0.2), wi = from_angles(0.4, 3.0);
  GlossyBrdf f;
  f.base_color = Vec3<double>(0.9, 0.5, 0.2);
  f.alpha = {0.3, 0.3};
  f.metallic = 1;
  const Vec3<double> h = (wo + wi).normalized();
  const double spec = ggx_reflection_cos(wo, wi, f.alpha);
  for (int c = 0; c < 3; ++c) {
    const double fresnel = f.base_color(c) + (1 - f.base_color(c)) * std::pow(1 - wo.dot(h), 5);
    EXPECT_NEAR(f.eval_cos(wo, wi)(c), fresnel * spec, 1e-12);
  }
  f.metallic = 0;
  const double fd = 0.04 + 0.96 * std::pow(1 - wo.dot(h), 5);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(f.eval_cos(wo, wi)(c), (1 - fd) * f.base_color(c) * wi(2) / pi + fd * spec, 1e-12);
  EXPECT_EQ(f.eval_cos(wo, Vec3<double>(0.3, 0, -0.5)).maxCoeff(), 0);  // below: nothing
  EXPECT_EQ(f.pdf(wo, Vec3<double>(0.3, 0, -0.5)), 0);
}

}  // namespace
}  // namespace dgtex
