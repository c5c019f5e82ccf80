#include "dgtex/shading/ggx.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "ggx_albedo_table.hpp"

namespace dgtex {

template <class S>
S ggx_distribution(const Vec3<S>& h, const GgxRoughness<S>& a) {
  if (!(h(2) > 0)) return 0;
  const S x = h(0) / a.x, y = h(1) / a.y, z = h(2);
  const S d = x * x + y * y + z * z;  // (h_x²/α_x² + h_y²/α_y² + h_z²), h unit
  return S(1) / (std::numbers::pi_v<S> * a.x * a.y * d * d);
}

template <class S>
S ggx_lambda(const Vec3<S>& w, const GgxRoughness<S>& a) {
  const S z2 = w(2) * w(2);
  if (!(z2 > 0)) return std::numeric_limits<S>::infinity();
  const S t2 = (a.x * a.x * w(0) * w(0) + a.y * a.y * w(1) * w(1)) / z2;  // α² tan²θ
  return (std::sqrt(S(1) + t2) - S(1)) / 2;
}

template <class S>
S ggx_masking(const Vec3<S>& w, const GgxRoughness<S>& a) {
  if (!(w(2) > 0)) return 0;
  return S(1) / (S(1) + ggx_lambda(w, a));
}

template <class S>
S ggx_masking_shadowing(const Vec3<S>& wo, const Vec3<S>& wi, const GgxRoughness<S>& a) {
  if (!(wo(2) > 0) || !(wi(2) > 0)) return 0;
  return S(1) / (S(1) + ggx_lambda(wo, a) + ggx_lambda(wi, a));
}

template <class S>
S ggx_reflection_cos(const Vec3<S>& wo, const Vec3<S>& wi, const GgxRoughness<S>& a) {
  if (!(wo(2) > 0) || !(wi(2) > 0)) return 0;
  const Vec3<S> sum = wo + wi;
  const S len = sum.norm();
  if (!(len > 0)) return 0;
  return ggx_distribution<S>(sum / len, a) * ggx_masking_shadowing(wo, wi, a) / (4 * wo(2));
}

template <class S>
Vec3<S> ggx_sample_visible_normal(const Vec3<S>& wo, const GgxRoughness<S>& a, const Vec2<S>& u) {
  // Heitz 2018: stretch wo to the hemisphere configuration (α = 1), sample the projected
  // hemisphere's visible half-disk, unstretch.
  const Vec3<S> vh = Vec3<S>(a.x * wo(0), a.y * wo(1), wo(2)).normalized();
  const S len2 = vh(0) * vh(0) + vh(1) * vh(1);
  const Vec3<S> t1 =
      len2 > 0 ? Vec3<S>(Vec3<S>(-vh(1), vh(0), 0) / std::sqrt(len2)) : Vec3<S>(1, 0, 0);
  const Vec3<S> t2 = vh.cross(t1);
  const S r = std::sqrt(u(0)), phi = 2 * std::numbers::pi_v<S> * u(1);
  const S p1 = r * std::cos(phi);
  const S s = (S(1) + vh(2)) / 2;
  const S p2 = (S(1) - s) * std::sqrt(std::max(S(0), S(1) - p1 * p1)) + s * r * std::sin(phi);
  const Vec3<S> nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(S(0), S(1) - p1 * p1 - p2 * p2)) * vh;
  return Vec3<S>(a.x * nh(0), a.y * nh(1), std::max(S(0), nh(2))).normalized();
}

template <class S>
S ggx_visible_normal_pdf(const Vec3<S>& wo, const Vec3<S>& h, const GgxRoughness<S>& a) {
  if (!(wo(2) > 0)) return 0;
  return ggx_masking(wo, a) * std::max(S(0), wo.dot(h)) * ggx_distribution(h, a) / wo(2);
}

template <class S>
S ggx_reflection_pdf(const Vec3<S>& wo, const Vec3<S>& wi, const GgxRoughness<S>& a) {
  const Vec3<S> sum = wo + wi;
  const S len = sum.norm();
  if (!(len > 0) || !(wi(2) > 0)) return 0;
  const Vec3<S> h = sum / len;
  const S oh = wo.dot(h);
  if (!(oh > 0)) return 0;
  return ggx_visible_normal_pdf(wo, h, a) / (4 * oh);
}

double ggx_albedo(double mu, double alpha) {
  // The stored nodes (ggx_albedo_table.hpp), bilinearly.
  using shading_detail::kAlbedoNodes;
  const double x = std::clamp(mu, 0.0, 1.0) * (kAlbedoNodes - 1);
  const double y = std::sqrt(std::clamp(alpha, 0.0, 1.0)) * (kAlbedoNodes - 1);
  const int x0 = std::min(int(x), kAlbedoNodes - 2), y0 = std::min(int(y), kAlbedoNodes - 2);
  const double fx = x - x0, fy = y - y0;
  const auto at = [](int a, int m) {
    return shading_detail::kGgxAlbedo[std::size_t(a) * kAlbedoNodes + std::size_t(m)];
  };
  return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x0 + 1)) +
         fy * ((1 - fx) * at(y0 + 1, x0) + fx * at(y0 + 1, x0 + 1));
}

#define DGTEX_INSTANTIATE(S)                                                                 \
  template S ggx_distribution(const Vec3<S>&, const GgxRoughness<S>&);                       \
  template S ggx_lambda(const Vec3<S>&, const GgxRoughness<S>&);                             \
  template S ggx_masking(const Vec3<S>&, const GgxRoughness<S>&);                            \
  template S ggx_masking_shadowing(const Vec3<S>&, const Vec3<S>&, const GgxRoughness<S>&);  \
  template S ggx_reflection_cos(const Vec3<S>&, const Vec3<S>&, const GgxRoughness<S>&);     \
  template Vec3<S> ggx_sample_visible_normal(const Vec3<S>&, const GgxRoughness<S>&,         \
                                             const Vec2<S>&);                                \
  template S ggx_visible_normal_pdf(const Vec3<S>&, const Vec3<S>&, const GgxRoughness<S>&); \
  template S ggx_reflection_pdf(const Vec3<S>&, const Vec3<S>&, const GgxRoughness<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
