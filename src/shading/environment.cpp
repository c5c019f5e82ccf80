#include "dgtex/shading/environment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "dgtex/math/finite.hpp"
#include "dgtex/math/orthonormal_frame.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"
#include "dgtex/shading/luminance.hpp"

namespace dgtex {

namespace {

constexpr double pi = std::numbers::pi;

/// The map's frame: spherical_map (z up, u = ½ + atan2(y, x)/2π) on (z, −x, y) is OIIO's y-up
/// lat-long, s = ½ + atan2(−x, z)/2π, t = ½ − atan2(y, √(x² + z²))/π (d_local = d · M).
Mat3<double> latlong_frame() {
  Mat3<double> m = Mat3<double>::Zero();
  m(2, 0) = 1;   // x' = z
  m(0, 1) = -1;  // y' = −x
  m(1, 2) = 1;   // z' = y
  return m;
}

/// Where the unrotated map is read for world direction d: d · Rᵀ, R the right-handed turn
/// about +y (row convention: x ↦ (c, 0, −s), z ↦ (s, 0, c)).
Mat3<double> unrotate(double degrees) {
  const double t = degrees * pi / 180, c = std::cos(t), s = std::sin(t);
  Mat3<double> r;
  r << c, 0, -s, 0, 1, 0, s, 0, c;
  return r.transpose();
}

Vec3<double> rgb_of(const Eigen::Array4f& v, int channels) {
  if (channels <= 2) return Vec3<double>::Constant(v(0));
  return Vec3<double>(v(0), v(1), v(2));
}

}  // namespace

Environment::Environment(Image latlong, double rotation_degrees, double intensity)
    : intensity_(intensity), rotation_degrees_(rotation_degrees) {
  if (latlong.empty()) throw std::invalid_argument("the environment image is empty");
  if (latlong.width != 2 * latlong.height)
    throw std::invalid_argument("a lat-long environment must be 2:1 (width = 2 × height), not " +
                                std::to_string(latlong.width) + "×" +
                                std::to_string(latlong.height));
  if (latlong.channels > 4)
    throw std::invalid_argument("an environment has 1–4 channels, not " +
                                std::to_string(latlong.channels));
  if (!std::isfinite(intensity) || intensity < 0)
    throw std::invalid_argument("environment intensity must be finite and ≥ 0");
  if (!std::isfinite(rotation_degrees))
    throw std::invalid_argument("environment rotation must be finite");
  // Lossy HDR codecs (EXR's DWA, as in Blender's own HDRIs) ring slightly below zero near
  // edges: negatives within kRinging of the image's mean are clamped to 0 and counted; a texel
  // more negative than that, or not finite, is an error.
  double mean = 0;
  for (const float t : latlong.texels)
    mean += std::isfinite(t) ? std::max(0.0f, t) : 0.0f;
  mean /= double(latlong.texels.size());
  const double floor = -kRinging * mean;
  for (std::size_t k = 0; k < latlong.texels.size(); ++k) {
    float& t = latlong.texels[k];
    if (std::isfinite(t) && t >= 0) continue;
    if (std::isfinite(t) && t >= floor) {
      t = 0;
      ++clamped_;
      continue;
    }
    const std::size_t i = k / std::size_t(latlong.channels);
    std::ostringstream why;
    why << (std::isfinite(t) ? "a negative" : "a non-finite") << " texel at ("
        << i % std::size_t(latlong.width) << ", " << i / std::size_t(latlong.width) << ") channel "
        << k % std::size_t(latlong.channels) << ": " << t
        << " (radiance must be finite and ≥ 0; negatives within " << kRinging * 100
        << " % of the mean, " << floor << ", are codec ringing and read as 0)";
    throw std::invalid_argument(why.str());
  }
  width_ = latlong.width, height_ = latlong.height;
  local_from_world_ = unrotate(rotation_degrees) * latlong_frame();
  texture_ = Texture(std::move(latlong), Wrap::repeat, Wrap::clamp);
  // The sampling tables: texel weights luminance × sin θ (the texel's solid angle up to a
  // constant), a marginal CDF over rows and a conditional one per row.
  const int w = width_, h = height_;
  texel_probability_.assign(std::size_t(w) * h, 0);
  column_cdf_.assign(std::size_t(h) * (w + 1), 0);
  row_cdf_.assign(std::size_t(h) + 1, 0);
  for (int y = 0; y < h; ++y) {
    const double sin_theta = std::sin(pi * (y + 0.5) / h);
    double* cdf = &column_cdf_[std::size_t(y) * (w + 1)];
    for (int x = 0; x < w; ++x) {
      const double p = luminance(texel(x, y)) * sin_theta;
      texel_probability_[std::size_t(y) * w + x] = p;
      cdf[x + 1] = cdf[x] + p;
    }
    row_cdf_[std::size_t(y) + 1] = row_cdf_[std::size_t(y)] + cdf[w];
  }
  const double total = row_cdf_[std::size_t(h)];
  if (total > 0) {
    for (double& p : texel_probability_)
      p /= total;
    for (int y = 0; y < h; ++y) {
      double* cdf = &column_cdf_[std::size_t(y) * (w + 1)];
      const double row = cdf[w];
      for (int x = 0; x <= w; ++x)
        cdf[x] = row > 0 ? cdf[x] / row : double(x) / w;
    }
    for (double& c : row_cdf_)
      c /= total;
  }
}

Vec3<double> Environment::texel(int x, int y) const {
  return rgb_of(texture_.texel(0, x, y), texture_.channels());
}

MapSample<double> Environment::coords(const Vec3<double>& direction) const {
  MapSample<double> ms = spherical_map<double>(direction * local_from_world_);
  ms.duv_dxyz = local_from_world_ * ms.duv_dxyz;  // chain rule, pipeline order
  return ms;
}

Vec3<double> Environment::direction(const Vec2<double>& uv) const {
  const double phi = (uv(0) - 0.5) * 2 * pi, elevation = (uv(1) - 0.5) * pi;
  const Vec3<double> local(std::cos(elevation) * std::cos(phi), std::cos(elevation) * std::sin(phi),
                           std::sin(elevation));
  return local * local_from_world_.transpose();  // orthogonal: the inverse is the transpose
}

Vec3<double> Environment::lookup(const Vec3<double>& r, const Mat23<double>& dr_dij,
                                 const FilterOptions& options, Status* status) const {
  const MapSample<double> ms = coords(r);
  TextureJacobian<double> j;
  j.status = ms.status;
  if (ms.valid()) {
    j.duv_dij = dr_dij * ms.duv_dxyz;
    j.status = all_finite<double>(j.duv_dij) ? Status::ok : Status::non_finite_input;
  }
  const TextureSample s = texture_.sample(ms.uv.cast<float>(), j.cast<float>(), options);
  if (status) *status = j.valid() ? s.status : j.status;
  return intensity_ * rgb_of(s.value, texture_.channels());
}

Vec3<double> Environment::lookup(const Vec3<double>& r, const Vec3<double>& dr_dx,
                                 const Vec3<double>& dr_dy, const FilterOptions& options) const {
  Mat23<double> d;
  d << dr_dx, dr_dy;
  return lookup(r, d, options);
}

int Environment::texel_index(const Vec2<double>& uv, int& x, int& y) const {
  const double u = uv(0) - std::floor(uv(0));
  x = std::clamp(int(u * width_), 0, width_ - 1);
  y = std::clamp(int((1 - uv(1)) * height_), 0, height_ - 1);
  return y * width_ + x;
}

Vec3<double> Environment::radiance(const Vec3<double>& r) const {
  int x, y;
  texel_index(coords(r).uv, x, y);
  return intensity_ * texel(x, y);
}

Environment::Sample Environment::sample(const Vec2<double>& u) const {
  Sample s;
  if (!(row_cdf_.back() > 0)) return s;
  // The row, then the column within it, by inverting the CDFs; the remainders place the
  // direction uniformly in (u, v) within the texel.
  const auto pick = [](const double* begin, int n, double r, double& within) {
    const double* it = std::upper_bound(begin, begin + n + 1, r);
    const int k = std::clamp(int(it - begin) - 1, 0, n - 1);
    const double lo = begin[k], hi = begin[k + 1];
    within = hi > lo ? std::clamp((r - lo) / (hi - lo), 0.0, 1.0) : 0.5;
    return k;
  };
  double fy, fx;
  int y = pick(row_cdf_.data(), height_, u(1), fy);
  while (!(row_cdf_[std::size_t(y) + 1] > row_cdf_[std::size_t(y)]) && y > 0)
    --y;  // empty rows
  const int x = pick(&column_cdf_[std::size_t(y) * (width_ + 1)], width_, u(0), fx);
  const Vec2<double> uv((x + fx) / width_, 1 - (y + fy) / height_);
  s.direction = direction(uv);
  s.pdf = pdf(s.direction);
  s.radiance = s.pdf > 0 ? radiance(s.direction) : Vec3<double>::Zero();
  return s;
}

double Environment::pdf(const Vec3<double>& direction) const {
  if (!(row_cdf_.back() > 0)) return 0;
  const Vec3<double> local = direction * local_from_world_;
  const double len = local.norm();
  const double sin_theta = std::hypot(local(0), local(1)) / len;  // θ from the pole (z')
  if (!(sin_theta > 0)) return 0;
  int x, y;
  const int k = texel_index(coords(direction).uv, x, y);
  // dω = 2π² sin θ du dv, and a texel covers 1/(W H) of (u, v).
  return texel_probability_[std::size_t(k)] * width_ * height_ / (2 * pi * pi * sin_theta);
}

Mat23<double> widened_direction_footprint(const Mat23<double>& dr_dij, const Vec3<double>& r,
                                          double variance, double pixel_variance) {
  // In a basis (e1, e2) ⊥ r: C = MᵀM + (variance/σ_p²) I with M = dr_dij [e1 e2], and A = C^½.
  Vec3<double> e1, e2;
  orthonormal_frame<double>(r.normalized(), e1, e2);
  Mat32<double> basis;
  basis << e1.transpose(), e2.transpose();
  const Mat2<double> m = dr_dij * basis;
  Mat2<double> c = m.transpose() * m;
  c.diagonal().array() += variance / pixel_variance;
  const SymmetricEigen2<double> e = symmetric_eigen2(c(0, 0), c(0, 1), c(1, 1));
  const Vec2<double> v1 = e.v1, v2(-e.v1(1), e.v1(0));
  const Mat2<double> root = std::sqrt(std::max(0.0, e.lambda1)) * v1.transpose() * v1 +
                            std::sqrt(std::max(0.0, e.lambda2)) * v2.transpose() * v2;
  return root * basis.transpose();
}

EnvironmentLoad load_environment(const std::string& path, double rotation_degrees, double intensity,
                                 std::size_t max_texels) {
  EnvironmentLoad r;
  ImageLoad im = load_image(path, Transfer::automatic, ImageUse::texture, max_texels);
  if (!im.ok()) {
    r.error = im.error;
    return r;
  }
  try {
    r.environment.emplace(std::move(im.image), rotation_degrees, intensity);
  } catch (const std::invalid_argument& e) {
    r.error = path + ": " + e.what();
  }
  return r;
}

Image gradient_sky(int height, const Vec3<double>& zenith, const Vec3<double>& horizon,
                   const Vec3<double>& ground) {
  Image im = make_image(2 * height, height, 3);
  for (int y = 0; y < height; ++y) {
    const double elevation = std::sin(pi * (0.5 - (y + 0.5) / height));  // sin of the altitude
    const double t = std::sqrt(std::max(0.0, elevation));
    const Vec3<double> c = elevation >= 0 ? Vec3<double>((1 - t) * horizon + t * zenith) : ground;
    for (int x = 0; x < 2 * height; ++x)
      for (int k = 0; k < 3; ++k)
        im.at(x, y, k) = float(c(k));
  }
  return im;
}

}  // namespace dgtex
