// The MIP pyramid (texture.hpp): levels made by a separable tent filter.
#include "dgtex/texture/texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "texel_kernels.hpp"

namespace dgtex {

using namespace texture_detail;

namespace {

/// The weight of source texel i (centre i + ½) in the tent two output texels wide centred at
/// c, with s source texels per output texel.
double tent_tap(int i, double c, double s) {
  return std::max(0.0, 1 - std::abs(i + 0.5 - c) / s);
}

/// The variance, in source texels², of one output texel's taps (the one nearest the middle of
/// the axis: for non-power-of-two steps the taps' spread varies slightly along it).
double tent_variance(int n, int m) {
  const double s = double(n) / m, c = (m / 2 + 0.5) * s;
  double total = 0, mean = 0, second = 0;
  for (int i = int(std::floor(c - s)); i <= int(std::ceil(c + s)); ++i) {
    const double w = tent_tap(i, c, s), d = i + 0.5 - c;
    total += w, mean += w * d, second += w * d * d;
  }
  mean /= total;
  return second / total - mean * mean;
}

/// One separable pass: resamples `src` along x (axis 0) or y (axis 1) to `m` texels with a tent
/// two output texels wide, centred continuously on each output texel. The taps (wrapped source
/// indices and weights) are worked out once per output texel, then applied row by row in
/// memory order.
Image downsample_axis(const Image& src, int axis, int m, Wrap wrap) {
  const int n = axis == 0 ? src.width : src.height;
  Image out = make_image(axis == 0 ? m : src.width, axis == 0 ? src.height : m, src.channels);
  const double s = double(n) / m;  // input texels per output texel
  struct Tap {
    int index;  ///< wrapped source index along the axis (black border taps are left out)
    double weight;
  };
  std::vector<std::vector<Tap>> taps(static_cast<std::size_t>(m));
  std::vector<double> total(static_cast<std::size_t>(m), 0.0);
  for (int k = 0; k < m; ++k) {
    const double c = (k + 0.5) * s;  // output centre in input coordinates
    for (int i = int(std::floor(c - s)); i <= int(std::ceil(c + s)); ++i) {
      const double w = tent_tap(i, c, s);
      if (!(w > 0)) continue;
      total[std::size_t(k)] += w;  // black taps count in the total: the border is black
      const int j = wrap_index(i, n, wrap);
      if (j >= 0) taps[std::size_t(k)].push_back({j, w});
    }
  }
  const int channels = src.channels;
  const int other = axis == 0 ? src.height : src.width;
  for (int o = 0; o < other; ++o)
    for (int k = 0; k < m; ++k)
      for (int ch = 0; ch < channels; ++ch) {
        double acc = 0;
        for (const Tap& t : taps[std::size_t(k)])
          acc += t.weight * (axis == 0 ? src.at(t.index, o, ch) : src.at(o, t.index, ch));
        (axis == 0 ? out.at(k, o, ch) : out.at(o, k, ch)) = float(acc / total[std::size_t(k)]);
      }
  return out;
}

}  // namespace

Mat2<float> jacobian_in_texels(const Mat2<float>& j, int width, int height) {
  Mat2<float> t = j;
  t.col(0) *= float(width);
  t.col(1) *= -float(height);  // v up, rows down
  return t;
}

Texture::Texture(Image base, Wrap wrap_u, Wrap wrap_v) : wrap_u_(wrap_u), wrap_v_(wrap_v) {
  if (base.empty()) throw std::invalid_argument("Texture: empty image");
  if (base.channels > 4) throw std::invalid_argument("Texture: more than 4 channels");
  levels_.push_back(std::move(base));
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Image& prev = levels_.back();
    const int w = std::max(1, (prev.width + 1) / 2), h = std::max(1, (prev.height + 1) / 2);
    Image x = prev.width == w ? prev : downsample_axis(prev, 0, w, wrap_u);
    levels_.push_back(x.height == h ? x : downsample_axis(x, 1, h, wrap_v));
  }
  for (const Image& im : levels_)
    level_width_.push_back(float(im.width)), level_height_.push_back(float(im.height));
  // Each level's blur: the variance its texels' taps spread over level 0's texel centres, one
  // level's tent after another (variances add), in base texels² and per axis.
  level_blur_.assign(levels_.size(), Vec2<double>::Zero());
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    const Image &a = levels_[l - 1], &b = levels_[l];
    const double rx = double(levels_[0].width) / a.width, ry = double(levels_[0].height) / a.height;
    level_blur_[l] = level_blur_[l - 1];
    if (b.width < a.width) level_blur_[l](0) += tent_variance(a.width, b.width) * rx * rx;
    if (b.height < a.height) level_blur_[l](1) += tent_variance(a.height, b.height) * ry * ry;
  }
}

Eigen::Array4f Texture::texel(int l, int x, int y) const {
  const Image& im = levels_[std::size_t(l)];
  Eigen::Array4f v = Eigen::Array4f::Zero();
  const int xi = wrap_index(x, im.width, wrap_u_), yi = wrap_index(y, im.height, wrap_v_);
  if (xi < 0 || yi < 0) return v;
  for (int c = 0; c < im.channels; ++c)
    v(c) = im.at(xi, yi, c);
  return v;
}

}  // namespace dgtex
