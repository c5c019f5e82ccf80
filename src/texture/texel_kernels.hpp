// Private to the texture module: the texel-level kernels that the one-lookup filters and the
// batched lanes share, so that each formula — the wrap of a texel index, bilinear weights and
// texel reads, the LOD's norm in float — exists once. Inlined everywhere (the lanes must
// vectorise with them).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "dgtex/math/norms.hpp"
#include "dgtex/texture/texture.hpp"

namespace dgtex::texture_detail {

/// Index i of a row or column of n texels under the wrap mode; nullopt-like -1 for black.
inline int wrap_index(int i, int n, Wrap w) {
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

[[gnu::always_inline]] inline Eigen::Array4f lerp(const Eigen::Array4f& a, const Eigen::Array4f& b,
                                                  float t) {
  return a + t * (b - a);
}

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

/// A rectangle of one level's texels in memory: view texel (x, y) — level texel
/// (x0 + x, y0 + y) — is at texels + (y·stride + x)·channels, and `floats` floats are readable
/// from `texels` (so that a 4-wide load knows where to stop). A resident level is one view of
/// itself; a cached level's lookups see one tile, or a patch gathered from tiles
/// (Texture::region).
struct LevelView {
  const float* texels = nullptr;
  int width = 0, height = 0;  ///< the view's extent, texels
  int stride = 0;             ///< texels from one row to the next
  int channels = 0;
  std::size_t floats = 0;
  int x0 = 0, y0 = 0;  ///< the view's origin in the level, texels
  const float* at(int x, int y) const {
    return texels + (std::size_t(y) * std::size_t(stride) + std::size_t(x)) * channels;
  }
};

}  // namespace dgtex::texture_detail

namespace dgtex {
struct Texture::Region {
  texture_detail::LevelView view;
  bool inside = false;  ///< the box lies within `view` (else: a resident level, to be wrapped)
};
}  // namespace dgtex

namespace dgtex::texture_detail {

/// The largest patch a cached texture gathers for one lookup (texels).
inline constexpr double kMaxPatchTexels = 1 << 18;

inline LevelView view_of(const Image& im) {
  return {im.texels.data(), im.width, im.height, im.width, im.channels, im.texels.size(), 0, 0};
}

inline BilinearCoords bilinear_coords(float width, float height, float u, float v) {
  return bilinear_coords(u, v, width, height, [](float x) { return std::floor(x); });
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

/// The common case of a bilinear lookup: all four texels inside the view (q in the view's
/// coordinates), straight from memory, no wrapping. False (and `out` untouched) near or
/// beyond an edge.
[[gnu::always_inline]] inline bool bilinear_inside(const LevelView& im, const BilinearCoords& q,
                                                   Eigen::Array4f& out) {
  if (!(inside_level(q, float(im.width), float(im.height)) > 0)) return false;
  const float* row0 = im.at(int(q.fx0), int(q.fy0));
  const float* row1 = row0 + std::size_t(im.stride) * im.channels;
  out = with_channels(
      im.channels, [&](auto C) __attribute__((always_inline)) {
        return bilinear_texels<C>(row0, row1, q.tx, q.ty);
      });
  return true;
}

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

/// norm(jt, which) by the batch's float closed forms where their squares cannot overflow
/// (|entries| < 10¹⁸ texels), else norm() itself: the one-lookup LOD, equal to the lanes'.
inline float texel_norm(const Mat2<float>& jt, Norm which) {
  if (!(jt.cwiseAbs().maxCoeff() < 1e18f)) return norm(jt, which);
  return with_norm(which, [&](auto n) {
    return lane_norm<decltype(n)::value>(jt(0, 0), jt(0, 1), jt(1, 0), jt(1, 1));
  });
}

}  // namespace dgtex::texture_detail
