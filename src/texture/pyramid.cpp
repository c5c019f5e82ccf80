// The MIP pyramid (texture.hpp): levels made by a separable tent filter.
#include "dgtex/texture/texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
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
/// indices and weights) are worked out once per output texel; each output value is its taps'
/// weighted sum in double, in tap order. The loops run in memory order — along y, whole source
/// rows times a weight into a row of sums, where walking down columns missed the cache at
/// every tap.
Image downsample_axis(const Image& src, int axis, int m, Wrap wrap) {
  const int n = axis == 0 ? src.width : src.height;
  Image out = make_image(axis == 0 ? m : src.width, axis == 0 ? src.height : m, src.channels);
  const double s = double(n) / m;  // input texels per output texel
  struct Tap {
    int index;  ///< wrapped source index along the axis (black border taps are left out)
    double weight;
  };
  std::vector<Tap> taps;                                  // every output texel's, one after another
  std::vector<std::size_t> first(std::size_t(m) + 1, 0);  // output k's taps: [first[k], first[k+1])
  std::vector<double> total(static_cast<std::size_t>(m), 0.0);
  for (int k = 0; k < m; ++k) {
    const double c = (k + 0.5) * s;  // output centre in input coordinates
    for (int i = int(std::floor(c - s)); i <= int(std::ceil(c + s)); ++i) {
      const double w = tent_tap(i, c, s);
      if (!(w > 0)) continue;
      total[std::size_t(k)] += w;  // black taps count in the total: the border is black
      const int j = wrap_index(i, n, wrap);
      if (j >= 0) taps.push_back({j, w});
    }
    first[std::size_t(k) + 1] = taps.size();
  }
  const std::size_t channels = std::size_t(src.channels);
  if (axis == 0) {
    for (int y = 0; y < src.height; ++y) {
      const float* row = src.texels.data() + std::size_t(y) * src.width * channels;
      float* o = out.texels.data() + std::size_t(y) * m * channels;
      for (int k = 0; k < m; ++k, o += channels)
        for (std::size_t ch = 0; ch < channels; ++ch) {
          double acc = 0;
          for (std::size_t t = first[std::size_t(k)]; t < first[std::size_t(k) + 1]; ++t)
            acc += taps[t].weight * row[std::size_t(taps[t].index) * channels + ch];
          o[ch] = float(acc / total[std::size_t(k)]);
        }
    }
    return out;
  }
  const std::size_t row_floats = std::size_t(src.width) * channels;
  std::vector<double> acc(row_floats);
  for (int k = 0; k < m; ++k) {
    std::fill(acc.begin(), acc.end(), 0.0);
    for (std::size_t t = first[std::size_t(k)]; t < first[std::size_t(k) + 1]; ++t) {
      const float* row = src.texels.data() + std::size_t(taps[t].index) * row_floats;
      const double w = taps[t].weight;
      for (std::size_t i = 0; i < row_floats; ++i)
        acc[i] += w * row[i];
    }
    float* o = out.texels.data() + std::size_t(k) * row_floats;
    const double norm = total[std::size_t(k)];
    for (std::size_t i = 0; i < row_floats; ++i)
      o[i] = float(acc[i] / norm);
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
  channels_ = base.channels;
  levels_.push_back(std::move(base));
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Image& prev = levels_.back();
    const int w = std::max(1, (prev.width + 1) / 2), h = std::max(1, (prev.height + 1) / 2);
    Image x = prev.width == w ? prev : downsample_axis(prev, 0, w, wrap_u);
    levels_.push_back(x.height == h ? x : downsample_axis(x, 1, h, wrap_v));
  }
  std::vector<std::pair<int, int>> sizes;
  for (const Image& im : levels_)
    sizes.emplace_back(im.width, im.height);
  set_level_sizes(sizes);
}

Texture Texture::from_levels(std::vector<Image> levels, Wrap wrap_u, Wrap wrap_v) {
  if (levels.empty() || levels[0].empty()) throw std::invalid_argument("Texture: no levels");
  std::vector<std::pair<int, int>> sizes;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const Image& im = levels[l];
    if (im.empty() || im.channels != levels[0].channels ||
        im.texels.size() != std::size_t(im.width) * im.height * im.channels)
      throw std::invalid_argument("Texture: level " + std::to_string(l) +
                                  " is empty or differs from level 0 in channels");
    if (l > 0 && (im.width > levels[l - 1].width || im.height > levels[l - 1].height))
      throw std::invalid_argument("Texture: level " + std::to_string(l) +
                                  " is larger than the level before");
    sizes.emplace_back(im.width, im.height);
  }
  if (levels[0].channels > 4) throw std::invalid_argument("Texture: more than 4 channels");
  Texture t;
  t.wrap_u_ = wrap_u, t.wrap_v_ = wrap_v;
  t.channels_ = levels[0].channels;
  t.levels_ = std::move(levels);
  t.stored_levels_ = true;
  t.set_level_sizes(sizes);
  return t;
}

Texture Texture::rewrapped(Wrap wrap_u, Wrap wrap_v) const {
  if (udim_ || (wrap_u == wrap_u_ && wrap_v == wrap_v_)) return *this;
  if (!stored_levels_) return levels_.empty() ? Texture() : Texture(levels_[0], wrap_u, wrap_v);
  Texture t = *this;  // the SAT (of level 0, wrapped as it is integrated) is shared
  t.wrap_u_ = wrap_u, t.wrap_v_ = wrap_v;
  return t;
}

void Texture::set_level_sizes(const std::vector<std::pair<int, int>>& sizes) {
  level_width_.clear(), level_height_.clear();
  for (const auto& [w, h] : sizes)
    level_width_.push_back(float(w)), level_height_.push_back(float(h));
  // Each level's blur: the variance its texels' taps spread over level 0's texel centres, one
  // level's filter after another (variances add), in base texels² and per axis. Our own
  // levels: the tent's taps. Stored ones: a box s = n/m source texels wide, whose taps at
  // texel centres have variance (s² − 1)/12 (¼ for 2:1), maketx's default filter.
  const auto step_variance = [box = stored_levels_](int n, int m) {
    if (m >= n) return 0.0;
    if (!box) return tent_variance(n, m);
    const double s = double(n) / m;
    return (s * s - 1) / 12;
  };
  level_blur_.assign(sizes.size(), Vec2<double>::Zero());
  for (std::size_t l = 1; l < sizes.size(); ++l) {
    const auto [aw, ah] = sizes[l - 1];
    const auto [bw, bh] = sizes[l];
    const double rx = double(sizes[0].first) / aw, ry = double(sizes[0].second) / ah;
    level_blur_[l] = level_blur_[l - 1];
    level_blur_[l](0) += step_variance(aw, bw) * rx * rx;
    level_blur_[l](1) += step_variance(ah, bh) * ry * ry;
  }
}

Texture::Storage Texture::storage() const {
  return udim_ ? Storage::udim : cached_ ? Storage::cached : Storage::resident;
}

const Image& Texture::level(int l) const {
  if (levels_.empty() && (cached_ || udim_))
    throw std::logic_error("Texture::level: the texture's levels are not in memory (" +
                           std::string(udim_ ? "a UDIM set" : "a tile cache") + ")");
  return levels_.at(std::size_t(l));
}

Eigen::Array4f Texture::texel(int l, int x, int y) const {
  if (udim_) throw std::logic_error("Texture::texel: a UDIM set has no texels of its own");
  Eigen::Array4f v = Eigen::Array4f::Zero();
  if (cached_) {
    const Region r = region(l, x, y, x, y);
    const float* t = r.view.at(x - r.view.x0, y - r.view.y0);
    for (int c = 0; c < channels_; ++c)
      v(c) = t[c];
    return v;
  }
  const Image& im = levels_[std::size_t(l)];
  const int xi = wrap_index(x, im.width, wrap_u_), yi = wrap_index(y, im.height, wrap_v_);
  if (xi < 0 || yi < 0) return v;
  for (int c = 0; c < im.channels; ++c)
    v(c) = im.at(xi, yi, c);
  return v;
}

}  // namespace dgtex
