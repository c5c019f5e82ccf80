#include "dgtex/shading/glossy_brdf.hpp"

#include "dgtex/shading/luminance.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dgtex {

namespace {

constexpr double kDielectricF0 = 0.04;  // glTF's dielectric: ior 1.5

}  // namespace

Vec3<double> cosine_direction(double u1, double u2) {
  const double r = std::sqrt(u1), phi = 2 * std::numbers::pi * u2;
  return Vec3<double>(r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1 - u1)));
}

Vec3<double> GlossyBrdf::f0() const {
  return (1 - metallic) * Vec3<double>::Constant(kDielectricF0) + metallic * base_color;
}

Vec3<double> GlossyBrdf::eval_cos(const Vec3<double>& wo, const Vec3<double>& wi) const {
  if (!(wo(2) > 0) || !(wi(2) > 0)) return Vec3<double>::Zero();
  const Vec3<double> h = (wo + wi).normalized();
  const double oh = std::clamp(wo.dot(h), 0.0, 1.0);
  const double spec = specular_scale * ggx_reflection_cos(wo, wi, alpha);  // D G2/(4 wo_z)
  const double f_d = schlick_fresnel(kDielectricF0, oh);
  const Vec3<double> diffuse = base_color * (wi(2) / std::numbers::pi);
  const Vec3<double> dielectric = (1 - f_d) * diffuse + Vec3<double>::Constant(f_d * spec);
  Vec3<double> metal;
  for (int c = 0; c < 3; ++c)
    metal(c) = schlick_fresnel(base_color(c), oh) * spec;
  return (1 - metallic) * dielectric + metallic * metal;
}

double GlossyBrdf::specular_probability() const {
  const double spec = (1 - metallic) * kDielectricF0 + metallic * luminance(base_color);
  const double diff = (1 - metallic) * (1 - kDielectricF0) * luminance(base_color);
  if (!(diff > 0)) return 1;
  return std::clamp(spec / (spec + diff), 0.1, 1.0);
}

double GlossyBrdf::pdf(const Vec3<double>& wo, const Vec3<double>& wi) const {
  if (!(wo(2) > 0) || !(wi(2) > 0)) return 0;
  const double p = specular_probability();
  return p * ggx_reflection_pdf(wo, wi, alpha) + (1 - p) * wi(2) / std::numbers::pi;
}

GlossyBrdf::Sample GlossyBrdf::sample(const Vec3<double>& wo, const Vec3<double>& u) const {
  Sample s;
  if (!(wo(2) > 0)) return s;
  if (u(0) < specular_probability()) {
    const Vec3<double> h = ggx_sample_visible_normal(wo, alpha, Vec2<double>(u(1), u(2)));
    s.wi = 2 * wo.dot(h) * h - wo;
  } else {
    s.wi = cosine_direction(u(1), u(2));
  }
  s.pdf = pdf(wo, s.wi);
  if (!(s.pdf > 0)) {
    s.pdf = 0;
    return s;
  }
  s.weight = eval_cos(wo, s.wi) / s.pdf;
  return s;
}

Vec3<double> GlossyBrdf::ambient_reflectance() const {
  return (1 - metallic) * (1 - kDielectricF0) * base_color + f0();
}

}  // namespace dgtex
