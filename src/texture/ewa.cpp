// Elliptical weighted averaging (Heckbert 1989) over J's ellipse (texture.hpp).
#include "dgtex/texture/texture.hpp"

#include <algorithm>
#include <cmath>

#include "dgtex/math/finite.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"
#include "texel_kernels.hpp"

namespace dgtex {

using namespace texture_detail;

namespace {

/// The bilinear tent's variance, texel²: what reconstruction adds to the pixel's Gaussian.
constexpr double kReconstructionVariance = 1.0 / 6;
/// The narrowest Gaussian summed at any level (σ = ¼ texel, ewa_minor_texels' lower bound).
constexpr double kMinLevelVariance = 1.0 / 16;

}  // namespace

Eigen::Array4f Texture::ewa(float u, float v, const Mat2<float>& jt, const FilterOptions& o,
                            float& lod) const {
  // The pixel's Gaussian (σ in pixels) maps to texture covariance Σ = σ² JᵀJ (t = p·J); a LOD
  // bias scales σ by 2^bias. In double: squares of float texel-space Jacobians overflow float
  // for enormous footprints.
  const Mat2<double> jd = jt.cast<double>();
  const double sigma = o.ewa_sigma * std::exp2(double(o.lod_bias));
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
  // The level: the coarsest where the Gaussian left after the level's own blur still has a
  // minor standard deviation of ewa_minor_texels of its texels. ewa_level makes every level's
  // sum the same filter, so no blend between two levels is needed to hide a switch.
  const double minor_texels = std::isfinite(o.ewa_minor_texels)
                                  ? std::clamp(double(o.ewa_minor_texels), 0.25, 4.0)
                                  : double(FilterOptions{}.ewa_minor_texels);
  const double m2 = minor_texels * minor_texels;
  const double target_minor = lambda2 + kReconstructionVariance;  // in level-0 texels²
  // For exact 2:1 levels the minor left at level l is (target_minor − (4^l − 1)/4)/4^l, so the
  // level where it equals m² is this; the loops below settle it on the real level sizes.
  const double lod_d = std::max(0.0, 0.5 * std::log2((target_minor + 0.25) / (m2 + 0.25)));
  if (!std::isfinite(lod_d) || !all_finite<double>(cov) || lod_d >= levels() - 1) {
    lod = float(levels() - 1);  // the whole texture: the top level
    return trilinear(u, v, lod);
  }
  const auto minor_at = [&](int l) {
    return (target_minor - level_blur_[std::size_t(l)].maxCoeff()) *
           level_scale(l).array().square().minCoeff();
  };
  int l = int(lod_d);
  while (l > 0 && minor_at(l) < m2)
    --l;
  while (l + 1 < levels() - 1 && minor_at(l + 1) >= m2)
    ++l;
  lod = float(l);  // the level read
  return ewa_level(l, u, v, cov, o.ewa_cutoff);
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
/// within the view, so texels come straight from memory (otherwise the view is a whole level,
/// read through the wrap modes). The ellipse is in the view's texel coordinates.
/// Rows are cut to the ellipse analytically; along a row q advances by forward differences.
template <int C, bool Inside>
float ewa_accumulate(const LevelView& im, Wrap wrap_u, Wrap wrap_v, const EwaEllipse& e,
                     float (&acc)[4]) {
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
        const float* t = im.at(r.x0, r.y);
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
        const std::size_t at = (std::size_t(r.y) * im.stride + std::size_t(r.x0)) * C;
        if (at + std::size_t(r.x1 - r.x0 + 1) * C + 1 <= im.floats) {
          const float* t = im.texels + at;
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
      const int yi = Inside ? r.y : wrap_index(r.y, im.height, wrap_v);
      const float* row = yi >= 0 ? im.at(0, yi) : nullptr;
      for (int x = r.x0; x <= r.x1; ++x, q += dq, dq += ddq) {
        if (!(q < e.cut2)) continue;
        const float w = gaussian_weight(q);
        total += w;
        const int xi = Inside ? x : wrap_index(x, im.width, wrap_u);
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

Vec2<double> Texture::level_scale(int l) const {
  return Vec2<double>(double(level_width_[std::size_t(l)]) / level_width_[0],
                      double(level_height_[std::size_t(l)]) / level_height_[0]);
}

Eigen::Array4f Texture::ewa_level(int l, float u, float v, const Mat2<double>& cov,
                                  float cutoff) const {
  const int width = level_width(l), height = level_height(l);
  // The filter asked for is the pixel's Gaussian Σ over the bilinearly reconstructed level 0:
  // Σ plus the tent's variance (1/6 texel²) over level 0's texels. Level l's texels already
  // average level 0's over level_blur_[l], so its Gaussian is what is left of that, in its own
  // texels (§ "EWA" in docs/texture.md). At level 0 this is Heckbert's reconstruction term.
  const Vec2<double> scale = level_scale(l);
  Mat2<double> left = cov;
  left.diagonal() += Vec2<double>::Constant(kReconstructionVariance) - level_blur_[std::size_t(l)];
  Mat2<double> cl = scale.asDiagonal() * left * scale.asDiagonal();
  // Where the level's blur exceeds the filter along some axis (the coarser levels of very
  // anisotropic footprints on non-square levels), the level cannot be exact: its Gaussian is
  // kept at least a quarter texel wide (σ), as the LOD choice keeps it everywhere else.
  const SymmetricEigen2<double> ce =
      symmetric_eigen2(cl(0, 0), (cl(0, 1) + cl(1, 0)) / 2, cl(1, 1));
  if (!(ce.lambda2 >= kMinLevelVariance)) {
    const Vec2<double> p = ce.v1, q(-ce.v1(1), ce.v1(0));
    cl = std::max(ce.lambda1, kMinLevelVariance) * p.transpose() * p +
         kMinLevelVariance * q.transpose() * q;
  }
  const double cut = std::isfinite(cutoff) ? std::clamp(double(cutoff), 1.0, 3.0) : 3.0;
  const double hx = cut * std::sqrt(cl(0, 0)), hy = cut * std::sqrt(cl(1, 1));
  if (hx > 4.0 * width || hy > 4.0 * height)  // the whole level, many times over
    return trilinear(u, v, float(levels() - 1));
  // q(d) = d Σ⁻¹ dᵀ = a dx² + b dx dy + c dy²; the Gaussian is cut at q = cut² (3σ: 9).
  const Mat2<double> inv = cl.inverse();
  EwaEllipse e;
  e.a = inv(0, 0), e.b = inv(0, 1) + inv(1, 0), e.c = inv(1, 1);
  e.cut2 = float(cut * cut);
  e.cx = double(u) * width, e.cy = (1 - double(v)) * height;
  e.y0 = int(std::ceil(e.cy - hy - 0.5)), e.y1 = int(std::floor(e.cy + hy - 0.5));
  e.xb0 = int(std::ceil(e.cx - hx - 0.5)), e.xb1 = int(std::floor(e.cx + hx - 0.5));
  // A cached level's patch of the bounding box is at most kMaxPatchTexels (only enormous
  // anisotropic footprints reach it): beyond, the trilinear lookup at the level.
  if (cached_ && double(e.xb1 - e.xb0 + 1) * double(e.y1 - e.y0 + 1) > kMaxPatchTexels)
    return trilinear(u, v, float(l));
  const Region r = region(l, e.xb0, e.y0, e.xb1, e.y1);
  // Into the view's coordinates (a tile's or a patch's origin; 0 for a resident level).
  e.cx -= r.view.x0, e.cy -= r.view.y0;
  e.xb0 -= r.view.x0, e.xb1 -= r.view.x0, e.y0 -= r.view.y0, e.y1 -= r.view.y0;
  const int nc = channels_;
  float acc[4] = {0, 0, 0, 0};
  const float total = with_channels(nc, [&](auto C) {
    return r.inside ? ewa_accumulate<C, true>(r.view, wrap_u_, wrap_v_, e, acc)
                    : ewa_accumulate<C, false>(r.view, wrap_u_, wrap_v_, e, acc);
  });
  if (!(total > 0)) return bilinear(l, u, v);
  Eigen::Array4f out = Eigen::Array4f::Zero();
  for (int ch = 0; ch < nc; ++ch)
    out(ch) = acc[ch] / total;
  return out;
}

}  // namespace dgtex
