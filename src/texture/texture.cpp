#include "dgtex/texture/texture.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "dgtex/footprint/footprint.hpp"
#include "dgtex/math/finite.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"

namespace dgtex {

namespace {

/// Index i of a row or column of n texels under the wrap mode; nullopt-like -1 for black.
int wrap_index(int i, int n, Wrap w) {
  if (i >= 0 && i < n) return i;
  switch (w) {
    case Wrap::repeat:
      return ((i % n) + n) % n;
    case Wrap::clamp:
      return std::clamp(i, 0, n - 1);
    case Wrap::mirror: {
      const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
      return m < n ? m : 2 * n - 1 - m;
    }
    case Wrap::black:
      return -1;
  }
  return -1;
}

/// One separable pass: resamples `src` along x (axis 0) or y (axis 1) to `m` texels with a tent
/// two output texels wide, centred continuously on each output texel.
Image downsample_axis(const Image& src, int axis, int m, Wrap wrap) {
  const int n = axis == 0 ? src.width : src.height;
  Image out = make_image(axis == 0 ? m : src.width, axis == 0 ? src.height : m, src.channels);
  const double s = double(n) / m;  // input texels per output texel
  std::vector<std::pair<int, double>> taps;
  for (int k = 0; k < m; ++k) {
    const double c = (k + 0.5) * s;  // output centre in input coordinates
    taps.clear();
    double total = 0;
    for (int i = int(std::floor(c - s)); i <= int(std::ceil(c + s)); ++i) {
      const double w = std::max(0.0, 1 - std::abs(i + 0.5 - c) / s);
      if (w > 0) taps.push_back({i, w}), total += w;
    }
    const int other = axis == 0 ? src.height : src.width;
    for (int o = 0; o < other; ++o)
      for (int ch = 0; ch < src.channels; ++ch) {
        double acc = 0;
        for (const auto& [i, w] : taps) {
          const int j = wrap_index(i, n, wrap);
          if (j < 0) continue;  // black border
          acc += w * (axis == 0 ? src.at(j, o, ch) : src.at(o, j, ch));
        }
        (axis == 0 ? out.at(k, o, ch) : out.at(o, k, ch)) = float(acc / total);
      }
  }
  return out;
}

[[gnu::always_inline]] inline Eigen::Array4f lerp(const Eigen::Array4f& a, const Eigen::Array4f& b,
                                                  float t) {
  return a + t * (b - a);
}

}  // namespace

Mat2<float> jacobian_in_texels(const Mat2<float>& j, int width, int height) {
  Mat2<float> t = j;
  t.col(0) *= float(width);
  t.col(1) *= -float(height);  // v up, rows down
  return t;
}

Texture::Texture(Image base, Wrap wrap) : wrap_(wrap) {
  if (base.empty()) throw std::invalid_argument("Texture: empty image");
  levels_.push_back(std::move(base));
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Image& prev = levels_.back();
    const int w = std::max(1, (prev.width + 1) / 2), h = std::max(1, (prev.height + 1) / 2);
    Image x = prev.width == w ? prev : downsample_axis(prev, 0, w, wrap);
    levels_.push_back(x.height == h ? x : downsample_axis(x, 1, h, wrap));
  }
  for (const Image& im : levels_)
    level_width_.push_back(float(im.width)), level_height_.push_back(float(im.height));
}

const double* Texture::sat() const {
  // W × H sums per channel, S(x, y) = the sum of texels [0, x) × [0, y) stored at (x − 1, y − 1):
  // the zero row and column of S(0, ·) and S(·, 0) are not stored (sat_at() returns them), so
  // that the table is exactly twice the float base image.
  std::call_once(sat_->built, [this] {
    const Image& b = levels_[0];
    const int c = b.channels;
    std::vector<double>& t = sat_->sums;
    t.assign(std::size_t(b.width) * b.height * c, 0.0);
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x)
        for (int ch = 0; ch < c; ++ch)
          t[(std::size_t(y) * b.width + x) * c + ch] =
              b.at(x, y, ch) + sat_at(t.data(), x, y + 1, ch) + sat_at(t.data(), x + 1, y, ch) -
              sat_at(t.data(), x, y, ch);
  });
  return sat_->sums.data();
}

std::size_t Texture::sat_bytes() const {
  if (levels_.empty()) return 0;  // a default-constructed texture has no table
  sat();
  return sat_->sums.size() * sizeof(double);
}

double Texture::sat_at(const double* sat, int x, int y, int c) const {
  if (x == 0 || y == 0) return 0;
  const int w = levels_[0].width, ch = levels_[0].channels;
  return sat[(std::size_t(y - 1) * w + (x - 1)) * ch + c];
}

Eigen::Array4f Texture::texel(int l, int x, int y) const {
  const Image& im = levels_[std::size_t(l)];
  Eigen::Array4f v = Eigen::Array4f::Zero();
  const int xi = wrap_index(x, im.width, wrap_), yi = wrap_index(y, im.height, wrap_);
  if (xi < 0 || yi < 0) return v;
  for (int c = 0; c < im.channels; ++c)
    v(c) = im.at(xi, yi, c);
  return v;
}

namespace {

/// Bilinear interpolation of channel k of C interleaved channels between two rows' adjacent
/// texel pairs: the same operations, in the same order, as lerp(lerp(t00, t10, tx),
/// lerp(t01, t11, tx), ty).
template <int C>
[[gnu::always_inline]] inline float bilinear_channel(const float* row0, const float* row1, float tx,
                                                     float ty, int k) {
  const float a = row0[k] + tx * (row0[C + k] - row0[k]);
  const float b = row1[k] + tx * (row1[C + k] - row1[k]);
  return a + ty * (b - a);
}

/// All C channels of it (the rest 0).
template <int C>
[[gnu::always_inline]] inline Eigen::Array4f bilinear_texels(const float* row0, const float* row1,
                                                             float tx, float ty) {
  Eigen::Array4f out = Eigen::Array4f::Zero();
  for (int k = 0; k < C; ++k)
    out(k) = bilinear_channel<C>(row0, row1, tx, ty, k);
  return out;
}

/// Calls f(std::integral_constant<int, C>{}) for the channel count C ∈ 1..4 (4 for anything
/// else), so that per-texel loops see C as a compile-time constant.
template <class F>
[[gnu::always_inline]] inline decltype(auto) with_channels(int c, F&& f) {
  switch (c) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
    default:
      return f(std::integral_constant<int, 4>{});
  }
}

/// Where (u, v) falls in a level for bilinear reconstruction: the texel (x0, y0) up and left of
/// it, kept as floats (so that far-out coordinates stay defined), and the weights (tx, ty).
struct BilinearCoords {
  float fx0, fy0, tx, ty;
};

/// The same for a level of width × height texels, with ⌊·⌋ given: std::floor here, the batch's
/// floor_small (equal to it where the batch uses it) in its lanes — one formula for both.
template <class Floor>
[[gnu::always_inline]] inline BilinearCoords bilinear_coords(float u, float v, float width,
                                                             float height, Floor floor) {
  const float x = u * width - 0.5f, y = (1 - v) * height - 0.5f;
  const float fx0 = floor(x), fy0 = floor(y);
  return {fx0, fy0, x - fx0, y - fy0};
}

BilinearCoords bilinear_coords(const Image& im, float u, float v) {
  return bilinear_coords(u, v, float(im.width), float(im.height),
                         [](float x) { return std::floor(x); });
}

/// 1 when all four texels of q lie inside a width × height level, else 0 (NaN: 0); as
/// selects, so that the batch's lane loops vectorise with it.
[[gnu::always_inline]] inline float inside_level(const BilinearCoords& q, float width,
                                                 float height) {
  float in = q.fx0 >= 0 ? 1.0f : 0.0f;
  in = q.fy0 >= 0 ? in : 0.0f;
  in = q.fx0 + 1 < width ? in : 0.0f;
  in = q.fy0 + 1 < height ? in : 0.0f;
  return in;
}

/// The common case of a bilinear lookup: all four texels inside the level, straight from
/// memory, no wrapping. False (and `out` untouched) near or beyond an edge.
[[gnu::always_inline]] inline bool bilinear_inside(const Image& im, const BilinearCoords& q,
                                                   Eigen::Array4f& out) {
  if (!(inside_level(q, float(im.width), float(im.height)) > 0)) return false;
  const int c = im.channels;
  const float* row0 = im.texels.data() + (std::size_t(q.fy0) * im.width + std::size_t(q.fx0)) * c;
  const float* row1 = row0 + std::size_t(im.width) * c;
  out = with_channels(
      c, [&](auto C)
             __attribute__((always_inline)) { return bilinear_texels<C>(row0, row1, q.tx, q.ty); });
  return true;
}

}  // namespace

Eigen::Array4f Texture::bilinear(int l, float u, float v) const {
  const Image& im = levels_[std::size_t(l)];
  const BilinearCoords q = bilinear_coords(im, u, v);
  Eigen::Array4f out;
  if (bilinear_inside(im, q, out)) return out;
  // Near or beyond an edge: through the wrap mode. Coordinates this far out have no texel
  // precision left; clamping them keeps the int conversion defined.
  const int x0 = int(std::clamp(q.fx0, -1e9f, 1e9f)), y0 = int(std::clamp(q.fy0, -1e9f, 1e9f));
  return lerp(lerp(texel(l, x0, y0), texel(l, x0 + 1, y0), q.tx),
              lerp(texel(l, x0, y0 + 1), texel(l, x0 + 1, y0 + 1), q.tx), q.ty);
}

double Texture::integral(const double* sat, double x, double y, int c) const {
  const Image& b = levels_[0];
  const int w = b.width, h = b.height;
  // S(x, y) for x ∈ [0, W], y ∈ [0, H]: the bilinear interpolation of the table is the exact
  // integral of the piecewise-constant image.
  auto s = [&](double xx, double yy) {
    const int xi = std::min(int(xx), w - 1), yi = std::min(int(yy), h - 1);
    const double fx = xx - xi, fy = yy - yi;
    const double s00 = sat_at(sat, xi, yi, c), s10 = sat_at(sat, xi + 1, yi, c);
    const double s01 = sat_at(sat, xi, yi + 1, c), s11 = sat_at(sat, xi + 1, yi + 1, c);
    return s00 + fx * (s10 - s00) + fy * (s01 - s00) + fx * fy * (s11 - s10 - s01 + s00);
  };
  if (wrap_ == Wrap::repeat) {  // the periodic extension, tile by tile
    const double qx = std::floor(x / w), qy = std::floor(y / h);
    const double rx = x - qx * w, ry = y - qy * h;
    return qx * qy * s(w, h) + qx * s(w, ry) + qy * s(rx, h) + s(rx, ry);
  }
  const double xc = std::clamp(x, 0.0, double(w)), yc = std::clamp(y, 0.0, double(h));
  if (wrap_ == Wrap::black) return s(xc, yc);
  // clamp (and mirror, integrated as clamp): beyond an edge the edge texels continue.
  const double ex = x - xc, ey = y - yc;
  const int edge_x = ex > 0 ? w - 1 : 0, edge_y = ey > 0 ? h - 1 : 0;
  const double column = s(edge_x + 1, yc) - s(edge_x, yc);  // ∫₀^yc of the edge column
  const double row = s(xc, edge_y + 1) - s(xc, edge_y);
  const double corner = b.at(edge_x, edge_y, c);
  return s(xc, yc) + ex * column + ey * row + ex * ey * corner;
}

Eigen::Array4f Texture::box_average(double x0, double y0, double x1, double y1) const {
  Eigen::Array4f v = Eigen::Array4f::Zero();
  if (wrap_ == Wrap::repeat) {
    // Periodicity: move the box's corner into the first tile, so that the table differences
    // below never subtract two huge, nearly equal integrals (enormous footprints).
    const double w = levels_[0].width, h = levels_[0].height;
    const double sx = std::floor(x0 / w) * w, sy = std::floor(y0 / h) * h;
    x0 -= sx, x1 -= sx, y0 -= sy, y1 -= sy;
  }
  const double area = (x1 - x0) * (y1 - y0);
  if (!(area > 0)) return texel(0, int(std::floor(x0)), int(std::floor(y0)));
  const double* t = sat();
  for (int c = 0; c < channels(); ++c)
    v(c) = float((integral(t, x1, y1, c) - integral(t, x0, y1, c) - integral(t, x1, y0, c) +
                  integral(t, x0, y0, c)) /
                 area);
  return v;
}

Eigen::Array4f Texture::trilinear(float u, float v, float lod) const {
  lod = std::clamp(lod, 0.0f, float(levels() - 1));
  const int l0 = int(std::floor(lod));
  const int l1 = std::min(l0 + 1, levels() - 1);
  Eigen::Array4f a, b;
  const Image &i0 = levels_[std::size_t(l0)], &i1 = levels_[std::size_t(l1)];
  if (!bilinear_inside(i0, bilinear_coords(i0, u, v), a)) a = bilinear(l0, u, v);
  const float t = lod - float(l0);
  if (!(t > 0)) return a;  // a whole-number LOD (0: magnified) reads one level
  if (!bilinear_inside(i1, bilinear_coords(i1, u, v), b)) b = bilinear(l1, u, v);
  return lerp(a, b, t);
}

Eigen::Array4f Texture::ewa(float u, float v, const Mat2<float>& jt, const FilterOptions& o,
                            float& lod) const {
  // The pixel's Gaussian (σ in pixels) maps to texture covariance Σ = σ² JᵀJ (t = p·J). In
  // double: squares of float texel-space Jacobians overflow float for enormous footprints.
  const Mat2<double> jd = jt.cast<double>();
  const double sigma = o.ewa_sigma;
  const Mat2<double> c0 = sigma * sigma * (jd.transpose() * jd);
  // Most magnified lookups end here, before the eigen-decomposition: the major variance is at
  // most the trace, and a major σ ≤ ¼ texel is the bilinear reconstruction (as below).
  if (c0.trace() <= 0.0625) {
    lod = 0;
    return bilinear(0, u, v);
  }
  const SymmetricEigen2<double> e = symmetric_eigen2(c0(0, 0), (c0(0, 1) + c0(1, 0)) / 2, c0(1, 1));
  const double aniso2 = double(o.max_anisotropy) * o.max_anisotropy;
  const double lambda2 = std::max(e.lambda2, e.lambda1 / aniso2);  // blur rather than alias
  const double lambda1 = std::max(e.lambda1, lambda2);
  const Vec2<double> a = e.v1, b(-e.v1(1), e.v1(0));
  const Mat2<double> cov = lambda1 * a.transpose() * a + lambda2 * b.transpose() * b;
  // Magnification (the whole footprint within a texel's reconstruction kernel): the bilinear
  // reconstruction itself, blended into EWA as the footprint grows from ¼ to ½ texel (σ).
  const double major = std::sqrt(std::max(lambda1, 0.0));
  if (major < 0.5 && std::isfinite(major)) {
    lod = 0;
    const Eigen::Array4f bl = bilinear(0, u, v);
    if (major <= 0.25) return bl;
    return lerp(bl, ewa_level(0, u, v, cov, o.ewa_cutoff), float((major - 0.25) / 0.25));
  }
  // The level where the minor standard deviation is at least ewa_minor_texels texels.
  const double minor_texels = std::isfinite(o.ewa_minor_texels)
                                  ? std::clamp(double(o.ewa_minor_texels), 0.25, 4.0)
                                  : double(FilterOptions{}.ewa_minor_texels);
  const double lod_d = std::max(
      0.0, 0.5 * std::log2(std::max(lambda2, 1e-300)) - std::log2(minor_texels) + o.lod_bias);
  if (!std::isfinite(lod_d) || !all_finite<double>(cov) || lod_d >= levels() - 1) {
    lod = float(levels() - 1);  // the whole texture: the top level
    return trilinear(u, v, lod);
  }
  lod = float(lod_d);
  // Blend the two levels around the LOD, as trilinear does: a hard level switch shows as
  // bands along edges where the LOD crosses an integer.
  const int l0 = int(std::floor(lod));
  const int l1 = std::min(l0 + 1, levels() - 1);
  // (Not when the LOD is a whole number — at 0 for every footprint whose minor axis is under
  // ewa_minor_texels — where the coarser level would weigh 0.)
  const Eigen::Array4f a0 = ewa_level(l0, u, v, cov, o.ewa_cutoff);
  const float t = lod - float(l0);
  return l1 == l0 || t == 0 ? a0 : lerp(a0, ewa_level(l1, u, v, cov, o.ewa_cutoff), t);
}

namespace {

/// exp(−q/2) for q ∈ [0, 9) (up to the 3σ cutoff) in 512 steps, as Heckbert's weight table.
struct GaussianTable {
  static constexpr int kSize = 512;
  static constexpr float kScale = kSize / 9.0f;
  float w[kSize + 1];
  GaussianTable() {
    for (int k = 0; k <= kSize; ++k)
      w[k] = std::exp(-0.5f * (k + 0.5f) / kScale);
  }
};
const GaussianTable kGaussian;

/// A texel's weight at q < 9 (q < 0 is rounding at the centre: the table's first entry, not a
/// texel dropped).
[[gnu::always_inline]] inline float gaussian_weight(float q) {
  return kGaussian.w[int(std::max(q, 0.0f) * GaussianTable::kScale)];
}

/// Four floats in one register (GCC/Clang vector extensions: SSE2, NEON).
using Float4 = float __attribute__((vector_size(16)));

/// The ellipse's extent and quadratic form at one level, in that level's texel coordinates:
/// q(d) = a dx² + b dx dy + c dy² about the centre (cx, cy), texel rows y0..y1 and columns
/// xb0..xb1 (its bounding box).
struct EwaEllipse {
  double a, b, c, cx, cy;
  int y0, y1, xb0, xb1;
  float cut2;  ///< the truncation, q < cut2 (the cutoff in σ, squared)
};

/// Σ w·texel and Σ w over the ellipse's texels, with C channels; `Inside`: the bounding box lies
/// within the level, so texels come straight from memory (otherwise through the wrap mode).
/// Rows are cut to the ellipse analytically; along a row q advances by forward differences.
template <int C, bool Inside>
float ewa_accumulate(const Texture& tex, int l, const EwaEllipse& e, float (&acc)[4]) {
  const Image& im = tex.level(l);
  float total = 0;
  const float ddq = float(2 * e.a);
  // Two sums each, for even and odd texels: a texel's additions wait only for the one two
  // texels back, where one chain of them was the texel loop's bound.
  Float4 acc4 = {}, acc4_odd = {};
  float total_odd = 0;
  // Rows in chunks: first every row's extent, with a prefetch of its texels, then the sums —
  // so that the rows' cache misses overlap instead of each row waiting for its own.
  struct Row {
    int y, x0, x1;
    float q, dq;
  };
  constexpr int kChunk = 16;
  Row rows[kChunk];
  // The extents in float, for sixteen rows at once, straight-line so that it vectorises (a
  // scalar row set-up cost as much as its ~7 texels): offsets from the texel the centre is in,
  // (cxi, cyi), so that they are small and exact, and the centre's fraction (fx, fy) in [0, 1).
  const int cxi = int(std::floor(e.cx)), cyi = int(std::floor(e.cy));
  const float fx = float(e.cx - cxi), fy = float(e.cy - cyi);
  // This row's extent of the ellipse: a dx² + b dy dx + (c dy² − cut²) < 0, i.e.
  // dx = −b dy/2a ± √((b² − 4ac) dy² + 4a cut²)/2a.
  const float k1 = float(e.b * e.b - 4 * e.a * e.c), k2 = float(4 * e.a * e.cut2);
  const float inv_2a = float(1 / (2 * e.a)), slope = float(-e.b / (2 * e.a));
  const int rx0 = e.xb0 - cxi, rx1 = e.xb1 - cxi;  // the bounding box, relative
  for (int first = e.y0; first <= e.y1; first += kChunk) {
    int x0s[kChunk], x1s[kChunk];
    for (int k = 0; k < kChunk; ++k) {
      const float dy = float(first + k - cyi) + 0.5f - fy, disc = k1 * dy * dy + k2;
      const float half = std::sqrt(std::max(disc, 0.0f)) * inv_2a, mid = slope * dy + fx - 0.5f;
      // Texels xr with xr + ½ − fx within the roots, in the box (±1, so that the conversions
      // stay in int range).
      const float lo = std::clamp(mid - half, float(rx0 - 1), float(rx1 + 1));
      const float hi = std::clamp(mid + half, float(rx0 - 1), float(rx1 + 1));
      const int tl = int(lo), th = int(hi);
      const int x0 = std::max(rx0, tl + (float(tl) < lo ? 1 : 0));  // ⌈lo⌉
      const int x1 = std::min(rx1, th - (float(th) > hi ? 1 : 0));  // ⌊hi⌋
      x0s[k] = x0;
      x1s[k] = disc > 0 ? x1 : x0 - 1;
    }
    int n = 0;
    for (int k = 0; k < std::min(kChunk, e.y1 - first + 1); ++k) {
      if (x1s[k] < x0s[k]) continue;
      // q at the row's first texel and its first difference along the row, in double: its
      // terms grow with the ellipse and cancel (a thin, tilted one), and along the row it
      // advances in float, whose rounding over a row is far below the table's step. The
      // extent is only a bound: each texel is still tested against the cutoff.
      Row& r = rows[n++];
      const double dy = first + k + 0.5 - e.cy, dx = x0s[k] + cxi + 0.5 - e.cx;
      r = {first + k, x0s[k] + cxi, x1s[k] + cxi, float((e.a * dx + e.b * dy) * dx + e.c * dy * dy),
           float(2 * e.a * dx + e.a + e.b * dy)};
      if constexpr (Inside) {
        const float* t = &im.texels[(std::size_t(r.y) * im.width + std::size_t(r.x0)) * C];
        const std::size_t floats = std::size_t(r.x1 - r.x0 + 1) * C;
        // Its first, middle and last lines, unconditionally (a loop over the lines costs a
        // mispredicted exit a row; the hardware prefetcher follows a longer row).
        __builtin_prefetch(t);
        __builtin_prefetch(t + floats / 2);
        __builtin_prefetch(t + floats - 1);
      }
    }
    for (int k = 0; k < n; ++k) {
      const Row& r = rows[k];
      float q = r.q, dq = r.dq;
      if constexpr (Inside && C >= 3) {
        // A texel's channels as one four-float load and multiply-add (for three channels the
        // fourth lane reads the next texel's first and is never used), where the scalar sums
        // were three loads, multiplies and adds a texel — most of the row's instructions. Not
        // for the level's very last texel, whose fourth float is past the image.
        const std::size_t at = (std::size_t(r.y) * im.width + std::size_t(r.x0)) * C;
        if (at + std::size_t(r.x1 - r.x0 + 1) * C + 1 <= im.texels.size()) {
          const float* t = &im.texels[at];
          const auto add = [&](float qx, const float* tx, float& sum, Float4& sums) {
            if (!(qx < e.cut2)) return;
            const float w = gaussian_weight(qx);
            sum += w;
            Float4 texel;
            std::memcpy(&texel, tx, sizeof texel);
            sums += w * texel;
          };
          int x = r.x0;
          for (; x < r.x1; x += 2, t += 2 * C) {
            add(q, t, total, acc4);
            q += dq, dq += ddq;
            add(q, t + C, total_odd, acc4_odd);
            q += dq, dq += ddq;
          }
          if (x == r.x1) add(q, t, total, acc4);
          continue;
        }
      }
      // Across an edge: the row wrapped once, each column by the inline wrap_index (a black
      // border's texels weigh in with value 0).
      const int yi = Inside ? r.y : wrap_index(r.y, im.height, tex.wrap());
      const float* row = yi >= 0 ? &im.texels[std::size_t(yi) * im.width * C] : nullptr;
      for (int x = r.x0; x <= r.x1; ++x, q += dq, dq += ddq) {
        if (!(q < e.cut2)) continue;
        const float w = gaussian_weight(q);
        total += w;
        const int xi = Inside ? x : wrap_index(x, im.width, tex.wrap());
        if constexpr (!Inside)
          if (!row || xi < 0) continue;
        const float* t = row + std::size_t(xi) * C;
        for (int ch = 0; ch < C; ++ch)
          acc[ch] += w * t[ch];
      }
    }
  }
  acc4 += acc4_odd;
  for (int ch = 0; ch < C; ++ch)
    acc[ch] += acc4[ch];
  return total + total_odd;
}

}  // namespace

Eigen::Array4f Texture::ewa_level(int l, float u, float v, const Mat2<double>& cov,
                                  float cutoff) const {
  const Image& im = levels_[std::size_t(l)];
  const double scale = std::ldexp(1.0, -l);
  // At level l, plus the bilinear tent's variance (1/6 texel²) as the reconstruction term, so
  // that magnified lookups still cover a texel neighbourhood (Heckbert's EWA adds one).
  const Mat2<double> cl = cov * (scale * scale) + (1.0 / 6) * Mat2<double>::Identity();
  const double cut = std::isfinite(cutoff) ? std::clamp(double(cutoff), 1.0, 3.0) : 3.0;
  const double hx = cut * std::sqrt(cl(0, 0)), hy = cut * std::sqrt(cl(1, 1));
  if (hx > 4.0 * im.width || hy > 4.0 * im.height)  // the whole level, many times over
    return trilinear(u, v, float(levels() - 1));
  // q(d) = d Σ⁻¹ dᵀ = a dx² + b dx dy + c dy²; the Gaussian is cut at q = cut² (3σ: 9).
  const Mat2<double> inv = cl.inverse();
  EwaEllipse e;
  e.a = inv(0, 0), e.b = inv(0, 1) + inv(1, 0), e.c = inv(1, 1);
  e.cut2 = float(cut * cut);
  e.cx = double(u) * im.width, e.cy = (1 - double(v)) * im.height;
  e.y0 = int(std::ceil(e.cy - hy - 0.5)), e.y1 = int(std::floor(e.cy + hy - 0.5));
  e.xb0 = int(std::ceil(e.cx - hx - 0.5)), e.xb1 = int(std::floor(e.cx + hx - 0.5));
  const bool inside = e.xb0 >= 0 && e.xb1 < im.width && e.y0 >= 0 && e.y1 < im.height;
  const int nc = im.channels;
  float acc[4] = {0, 0, 0, 0};
  const float total = with_channels(nc, [&](auto C) {
    return inside ? ewa_accumulate<C, true>(*this, l, e, acc)
                  : ewa_accumulate<C, false>(*this, l, e, acc);
  });
  if (!(total > 0)) return bilinear(l, u, v);
  Eigen::Array4f out = Eigen::Array4f::Zero();
  for (int ch = 0; ch < nc; ++ch)
    out(ch) = acc[ch] / total;
  return out;
}

namespace {

/// The batch's lanes: 16 lookups, so that the lane loops' chains interleave (8: coherent
/// lookups 15 % slower). Their texels are prefetched and read in runs of 8: prefetching all 16
/// lookups' rows before reading any made random access 10 % slower (more misses outstanding
/// than the core tracks). Measured interleaved, bench/RESULTS.md.
constexpr int kLookupBlock = 16;
constexpr int kPrefetchRun = 8;

/// ⌊x⌋ by an int conversion, which vectorises on SSE2 (std::floor does not without SSE4.1);
/// exact for |x| < 2²², the lanes that use it. Others (NaN included: max(−b, NaN) = −b) are
/// clamped first, so that the conversion stays defined.
inline float floor_small(float x) {
  constexpr float kBound = 4194304.0f;
  const float t = float(int(std::min(kBound, std::max(-kBound, x))));
  return t > x ? t - 1 : t;
}

/// A lane's norm of J = [[a, b], [c, d]] in texels, the same closed forms as norm() — σ₁
/// through the shared detail::singular_values_2x2 — with float squares: the lane has
/// |entries| < 10¹⁸.
template <Norm Which>
inline float lane_norm(float a, float b, float c, float d) {
  if constexpr (Which == Norm::l1)
    return std::max(std::abs(a) + std::abs(b), std::abs(c) + std::abs(d));
  if constexpr (Which == Norm::linf)
    return std::max(std::abs(a) + std::abs(c), std::abs(b) + std::abs(d));
  if constexpr (Which == Norm::heckbert) return std::sqrt(std::max(a * a + b * b, c * c + d * d));
  if constexpr (Which == Norm::sigma1)
    return detail::singular_values_2x2(a, b, c, d,
                                       [](float x, float y) { return std::sqrt(x * x + y * y); })
        .sigma1;
  if constexpr (Which == Norm::sqrt_area) return std::sqrt(std::abs(a * d - b * c));
  return 0;
}

/// Calls f(std::integral_constant<Norm, N>{}) for the runtime norm `which`, so that lane loops
/// see the norm as a compile-time constant (as with_channels does for channel counts).
template <class F>
[[gnu::always_inline]] inline decltype(auto) with_norm(Norm which, F&& f) {
  switch (which) {
    case Norm::l1:
      return f(std::integral_constant<Norm, Norm::l1>{});
    case Norm::linf:
      return f(std::integral_constant<Norm, Norm::linf>{});
    case Norm::heckbert:
      return f(std::integral_constant<Norm, Norm::heckbert>{});
    case Norm::sqrt_area:
      return f(std::integral_constant<Norm, Norm::sqrt_area>{});
    default:
      return f(std::integral_constant<Norm, Norm::sigma1>{});
  }
}

/// log2 of N positive values at once: Eigen's vectorised log2. Flattened, as sincos_block.
template <int N>
[[gnu::flatten]] void log2_block(const float (&x)[N], float (&out)[N]) {
  Eigen::Map<Eigen::Array<float, N, 1>>{out} =
      Eigen::Map<const Eigen::Array<float, N, 1>>(x).log2();
}

/// What the batch's lane loops work out for each lookup of a block: (u, v) reduced into one
/// period (or near the texture), the LOD, whether the lookup takes the fast path, and where it
/// reads on its two levels (s = 0: ⌊LOD⌋, s = 1: the next coarser): the level, bilinear_coords()'
/// weights, whether all four texels are inside the level, and then the up-left texel's index
/// in the level's texel array.
struct LookupLanes {
  static constexpr int N = kLookupBlock;
  float u[N], v[N], lod[N], fast[N], frac[N];
  int level[2][N], offset[2][N];
  float inside[2][N], tx[2][N], ty[2][N];  ///< inside: 1 or 0
};

/// The levels' sizes, for the lane loops to look up by level.
struct LevelSizes {
  const float* width;
  const float* height;
  int top;       ///< the coarsest level
  int channels;  ///< C, the interleaved channels per texel
};

/// The batch's lane loops for the first `count` lookups of `in` (a short block repeats its
/// first lookup): straight-line arithmetic and selects, so that they vectorise across the
/// lookups. A lookup that is not finite, too far out for floor_small (|u|, |v| ≥ 2²²), too
/// large for the float squares of the norms (|J| ≥ 10¹⁸ texels) or without derivatives is
/// marked slow (fast = 0): the one-lookup path handles those.
template <Norm Which>
void lookup_lanes(const TextureLookup* in, int count, const LevelSizes& sizes, Wrap wrap,
                  float lod_bias, LookupLanes& __restrict r) {
  constexpr int N = kLookupBlock;
  constexpr float kBigUV = 4194304.0f, kBigJ = 1e18f;
  const float width = sizes.width[0], height = sizes.height[0];
  float a[N], b[N], c[N], d[N];
  auto& [u, v, lod, fast, frac, level, offset, inside, tx, ty] = r;
  for (int k = 0; k < N; ++k) {
    const TextureLookup& q = in[k < count ? k : 0];
    const Mat2<float>& j = q.j.duv_dij;
    u[k] = q.uv(0), v[k] = q.uv(1);
    a[k] = j(0, 0) * width, b[k] = j(0, 1) * -height;  // jacobian_in_texels
    c[k] = j(1, 0) * width, d[k] = j(1, 1) * -height;
    fast[k] = q.j.valid() ? 1.0f : 0.0f;
  }
  // Finite and in range, as selects (NaN fails every comparison).
  for (int k = 0; k < N; ++k) {
    fast[k] = std::abs(u[k]) < kBigUV ? fast[k] : 0.0f;
    fast[k] = std::abs(v[k]) < kBigUV ? fast[k] : 0.0f;
    fast[k] = std::abs(a[k]) < kBigJ ? fast[k] : 0.0f;
    fast[k] = std::abs(b[k]) < kBigJ ? fast[k] : 0.0f;
    fast[k] = std::abs(c[k]) < kBigJ ? fast[k] : 0.0f;
    fast[k] = std::abs(d[k]) < kBigJ ? fast[k] : 0.0f;
  }
  // Into one period (or near the texture), as sample() does.
  const auto small_floor = [](float x) { return floor_small(x); };
  switch (wrap) {
    case Wrap::repeat:
      for (int k = 0; k < N; ++k)
        u[k] = reduce_to_period<Wrap::repeat>(u[k], small_floor),
        v[k] = reduce_to_period<Wrap::repeat>(v[k], small_floor);
      break;
    case Wrap::mirror:
      for (int k = 0; k < N; ++k)
        u[k] = reduce_to_period<Wrap::mirror>(u[k], small_floor),
        v[k] = reduce_to_period<Wrap::mirror>(v[k], small_floor);
      break;
    default:
      for (int k = 0; k < N; ++k)
        u[k] = std::clamp(u[k], -2.0f, 3.0f), v[k] = std::clamp(v[k], -2.0f, 3.0f);
      break;
  }
  for (int k = 0; k < N; ++k)
    lod[k] = std::max(lane_norm<Which>(a[k], b[k], c[k], d[k]), 1e-30f);
  log2_block(lod, lod);
  for (int k = 0; k < N; ++k)
    lod[k] = std::max(0.0f, lod[k] + lod_bias);
  // The two levels and where in them, as Texture::trilinear() and bilinear() find them. The
  // caller guarantees (see trilinear_block) that u·width stays within floor_small's exact
  // range and that texel indices fit an int. A slow lane's LOD may be NaN: it reads level 0.
  const float top = float(sizes.top);
  for (int k = 0; k < N; ++k) {
    float l = std::min(lod[k], top);  // lod ≥ 0
    l = fast[k] > 0 ? l : 0.0f;
    const int l0 = int(l);
    frac[k] = l - float(l0);
    level[0][k] = l0;
    level[1][k] = std::min(l0 + 1, sizes.top);
  }
  // Selects only (inside_level), and the index from coordinates clamped into the level
  // (equal to the unclamped one where the lane is inside, and no int overflow where it is
  // not), so that the loop vectorises.
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < N; ++k) {
      const float w = sizes.width[level[s][k]], h = sizes.height[level[s][k]];
      const BilinearCoords q =
          bilinear_coords(u[k], v[k], w, h, [](float x) { return floor_small(x); });
      tx[s][k] = q.tx, ty[s][k] = q.ty;
      inside[s][k] = inside_level(q, w, h);
      const float cx = std::clamp(q.fx0, 0.0f, w - 1), cy = std::clamp(q.fy0, 0.0f, h - 1);
      offset[s][k] = (int(cy) * int(w) + int(cx)) * sizes.channels;
    }
}

/// norm(jt, which) by the batch's float closed forms where their squares cannot overflow
/// (|entries| < 10¹⁸ texels), else norm() itself.
float texel_norm(const Mat2<float>& jt, Norm which) {
  if (!(jt.cwiseAbs().maxCoeff() < 1e18f)) return norm(jt, which);
  return with_norm(which, [&](auto n) {
    return lane_norm<decltype(n)::value>(jt(0, 0), jt(0, 1), jt(1, 0), jt(1, 1));
  });
}

}  // namespace

TextureSample Texture::sample(Vec2<float> uv, const TextureJacobian<float>& j,
                              const FilterOptions& o) const {
  TextureSample s;
  if (levels_.empty() || !all_finite<float>(uv)) {
    s.status = Status::non_finite_input;
    return s;
  }
  // Into one period (repeat: exact, x − ⌊x⌋ has no rounding; mirror: two), or near the texture
  // (clamp, black: everything farther out reads the edge or black anyway), so that texel
  // coordinates stay far inside int range whatever (u, v) a renderer passes.
  auto reduce = [this](float x) {
    const float r = reduce_to_period(x, wrap_, [](float y) { return std::floor(y); });
    return periodic(wrap_) ? r : std::clamp(r, -2.0f, 3.0f);
  };
  const float u = reduce(uv(0)), v = reduce(uv(1));
  const Image& b = levels_[0];
  if (o.filter == Filter::nearest) {
    s.value = texel(0, int(std::floor(u * b.width)), int(std::floor((1 - v) * b.height)));
    return s;
  }
  if (o.filter == Filter::bilinear) {
    s.value = bilinear(0, u, v);
    return s;
  }
  if (!j.valid() || !all_finite<float>(j.duv_dij)) {  // explicit fallback, never a zero footprint
    s.status = Status::no_derivatives;
    s.value = bilinear(0, u, v);
    return s;
  }
  const Mat2<float> jt = jacobian_in_texels(j.duv_dij, b.width, b.height);
  switch (o.filter) {
    case Filter::trilinear: {
      s.lod = std::max(0.0f, std::log2(std::max(texel_norm(jt, o.norm), 1e-30f)) + o.lod_bias);
      s.value = trilinear(u, v, s.lod);
      break;
    }
    case Filter::anisotropic: {
      Footprint<float> f;
      f.duv_dij = jt;
      f.status = Status::ok;
      const Ellipse<float> e = f.ellipse();  // diameters in texels
      const float minor = std::max(e.minor_diameter, e.major_diameter / o.max_anisotropy);
      const int probes = std::max(1, int(std::ceil(e.major_diameter / std::max(minor, 1e-30f))));
      s.lod = std::max(0.0f, std::log2(std::max(minor, 1e-30f)) + o.lod_bias);
      // Probes spread over the major diameter, converted back to (u, v).
      const Vec2<float> axis(e.major_axis(0) / b.width, -e.major_axis(1) / b.height);
      Eigen::Array4f acc = Eigen::Array4f::Zero();
      for (int k = 0; k < probes; ++k) {
        const float t = ((k + 0.5f) / probes - 0.5f) * e.major_diameter;
        acc += trilinear(u + t * axis(0), v + t * axis(1), s.lod);
      }
      s.value = acc / float(probes);
      break;
    }
    case Filter::sat: {
      // §1.11's rectangle, at least one texel wide, centred on (u, v).
      const float dx = std::max(1.0f, std::abs(jt(0, 0)) + std::abs(jt(1, 0)));
      const float dy = std::max(1.0f, std::abs(jt(0, 1)) + std::abs(jt(1, 1)));
      const double cx = double(u) * b.width, cy = (1 - double(v)) * b.height;
      s.value = box_average(cx - dx / 2, cy - dy / 2, cx + dx / 2, cy + dy / 2);
      s.lod = std::log2(std::max(dx, dy));
      break;
    }
    case Filter::ewa:
      s.value = ewa(u, v, jt, o, s.lod);
      break;
    default:
      break;
  }
  return s;
}

template <int C>
void Texture::trilinear_block(const TextureLookup* in, int count, const FilterOptions& o,
                              TextureSample* out) const {
  constexpr int N = kLookupBlock;
  const Image& base = levels_[0];
  LookupLanes r;
  // The lanes' int texel indices and floor_small need a texture no wider or taller than 2²⁰
  // and with fewer than 2³¹ floats; a larger one takes the one-lookup path throughout.
  const bool lanes_fit = base.width <= (1 << 20) && base.height <= (1 << 20) &&
                         std::size_t(base.width) * std::size_t(base.height) * C < (1u << 31);
  if (!lanes_fit) {
    for (int k = 0; k < count; ++k)
      out[k] = sample(in[k].uv, in[k].j, o);
    return;
  }
  const LevelSizes sizes{level_width_.data(), level_height_.data(), levels() - 1, C};
  // Baseline only: an AVX2 instance (dispatch.hpp) measured 10–15 % slower here (the level
  // sizes' lookups by lane do not become gathers, and the emulation costs more at 256 bits).
  with_norm(o.norm, [&](auto n) {
    lookup_lanes<decltype(n)::value>(in, count, sizes, wrap_, o.lod_bias, r);
  });
  const auto& [u, v, lod, fast, frac, level, offset, inside, tx, ty] = r;

  // In runs of kPrefetchRun lookups, every row of the run prefetched before any is read. A
  // whole-number LOD (0: a magnified lookup, the common case up close) reads one level.
  const float* row0[2][N];
  for (int run = 0; run < N; run += kPrefetchRun) {
    const int run_end = std::min(count, run + kPrefetchRun);
    for (int k = run; k < run_end; ++k) {
      if (!(fast[k] > 0)) continue;
      for (int s = 0; s < (frac[k] > 0 ? 2 : 1); ++s) {
        const Image& im = levels_[std::size_t(level[s][k])];
        row0[s][k] = im.texels.data() + offset[s][k];
        if (!(inside[s][k] > 0)) continue;
        const float* row1 = row0[s][k] + std::size_t(im.width) * C;
        __builtin_prefetch(row0[s][k]), __builtin_prefetch(row0[s][k] + 2 * C - 1);
        __builtin_prefetch(row1), __builtin_prefetch(row1 + 2 * C - 1);
      }
    }
    for (int k = run; k < run_end; ++k) {
      if (!(fast[k] > 0)) {
        out[k] = sample(in[k].uv, in[k].j, o);
        continue;
      }
      const bool two = frac[k] > 0;
      if (inside[0][k] > 0 && (!two || inside[1][k] > 0)) {
        // Channel by channel into the result, the same operations as trilinear(): assembling
        // each level's Array4f first (GCC builds it on the stack) stalls on store-to-load
        // forwarding when it is read back as a vector.
        float* value = out[k].value.data();
        const float* r00 = row0[0][k];
        const float* r01 = r00 + std::size_t(levels_[std::size_t(level[0][k])].width) * C;
        const float* r10 = two ? row0[1][k] : r00;
        const float* r11 =
            two ? r10 + std::size_t(levels_[std::size_t(level[1][k])].width) * C : r01;
        for (int ch = 0; ch < 4; ++ch) {
          if (ch >= C) {
            value[ch] = 0;
            continue;
          }
          const float t0 = bilinear_channel<C>(r00, r01, tx[0][k], ty[0][k], ch);
          if (!two) {
            value[ch] = t0;
            continue;
          }
          const float t1 = bilinear_channel<C>(r10, r11, tx[1][k], ty[1][k], ch);
          value[ch] = t0 + frac[k] * (t1 - t0);
        }
      } else {  // near or beyond an edge of a level: through the wrap mode
        Eigen::Array4f t[2];
        for (int s = 0; s < (two ? 2 : 1); ++s) {
          const float* r0 = row0[s][k];
          t[s] = inside[s][k] > 0
                     ? bilinear_texels<C>(
                           r0, r0 + std::size_t(levels_[std::size_t(level[s][k])].width) * C,
                           tx[s][k], ty[s][k])
                     : bilinear(level[s][k], u[k], v[k]);
        }
        out[k].value = two ? lerp(t[0], t[1], frac[k]) : t[0];
      }
      out[k].lod = lod[k], out[k].status = Status::ok;
    }
  }
}

void Texture::sample(std::span<const TextureLookup> lookups, std::span<TextureSample> out,
                     const FilterOptions& o) const {
  if (out.size() < lookups.size())
    throw std::length_error("Texture::sample: " + std::to_string(lookups.size()) +
                            " lookups but room for " + std::to_string(out.size()) + " results");
  if (o.filter != Filter::trilinear || levels_.empty()) {
    for (std::size_t k = 0; k < lookups.size(); ++k)
      out[k] = sample(lookups[k].uv, lookups[k].j, o);
    return;
  }
  with_channels(channels(), [&](auto C) {
    for (std::size_t first = 0; first < lookups.size(); first += kLookupBlock) {
      const int count = int(std::min<std::size_t>(kLookupBlock, lookups.size() - first));
      trilinear_block<C>(lookups.data() + first, count, o, out.data() + first);
    }
  });
}

}  // namespace dgtex
