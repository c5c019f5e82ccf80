// Batched trilinear lookups (Texture::sample(span)): LODs and texel addresses across 16
// lookups at a time, then the texel rows prefetched before they are read.
#include "dgtex/texture/texture.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cached_levels.hpp"
#include "dgtex/math/finite.hpp"
#include "texel_kernels.hpp"

namespace dgtex {

using namespace texture_detail;

namespace {

/// The batch's lanes: 16 lookups, so that the lane loops' chains interleave. Their texels are
/// prefetched and read in runs of 8: prefetching all 16 lookups' rows before reading any
/// leaves more misses outstanding than the core tracks (bench/RESULTS.md has the A/B).
constexpr int kLookupBlock = 16;
constexpr int kPrefetchRun = 8;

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
  int x0[2][N], y0[2][N];  ///< the up-left texel, clamped into the level (cached textures)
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
void lookup_lanes(const TextureLookup* in, int count, const LevelSizes& sizes, Wrap wrap_u,
                  Wrap wrap_v, float lod_bias, LookupLanes& __restrict r) {
  constexpr int N = kLookupBlock;
  constexpr float kBigUV = 4194304.0f, kBigJ = 1e18f;
  const float width = sizes.width[0], height = sizes.height[0];
  float a[N], b[N], c[N], d[N];
  auto& [u, v, lod, fast, frac, level, offset, x0, y0, inside, tx, ty] = r;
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
  const auto reduce = [&](float* __restrict x, Wrap wrap) {
    switch (wrap) {
      case Wrap::repeat:
        for (int k = 0; k < N; ++k)
          x[k] = reduce_to_period<Wrap::repeat>(x[k], small_floor);
        break;
      case Wrap::mirror:
        for (int k = 0; k < N; ++k)
          x[k] = reduce_to_period<Wrap::mirror>(x[k], small_floor);
        break;
      default:
        for (int k = 0; k < N; ++k)
          x[k] = std::clamp(x[k], -2.0f, 3.0f);
        break;
    }
  };
  reduce(u, wrap_u);
  reduce(v, wrap_v);
  for (int k = 0; k < N; ++k)
    lod[k] = std::max(lane_norm<Which>(a[k], b[k], c[k], d[k]), 1e-30f);
  log2_block(lod, lod);
  for (int k = 0; k < N; ++k)
    lod[k] = std::max(0.0f, lod[k] + lod_bias);
  // The two levels and where in them, as Texture::trilinear() and bilinear() find them. The
  // caller guarantees (lanes_fit, checked by sample(span)) that u·width stays within floor_small's
  // exact range and that texel indices fit an int. A slow lane's LOD may be NaN: it reads level 0.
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
      x0[s][k] = int(cx), y0[s][k] = int(cy);
    }
}

}  // namespace

namespace {

/// Whether a texture whose level 0 is width × height × channels fits the lanes: their int texel
/// indices and floor_small need one no wider or taller than 2²⁰ texels and with fewer than 2³¹
/// floats (a larger one takes the one-lookup path throughout).
bool lanes_fit(float width, float height, int channels) {
  return width <= float(1 << 20) && height <= float(1 << 20) &&
         double(width) * height * channels < double(1u << 31);
}

/// The block's lanes for the options' norm, on levels of `widths` × `heights` texels (which
/// lanes_fit()).
template <int C>
void block_lanes(const TextureLookup* in, int count, const FilterOptions& o,
                 const std::vector<float>& widths, const std::vector<float>& heights, Wrap wrap_u,
                 Wrap wrap_v, LookupLanes& r) {
  const LevelSizes sizes{widths.data(), heights.data(), int(widths.size()) - 1, C};
  // Baseline only: an AVX2 instance (dispatch.hpp) is slower here (the level sizes' lookups
  // by lane do not become gathers, and their emulation costs more at 256 bits).
  with_norm(o.norm, [&](auto n) {
    lookup_lanes<decltype(n)::value>(in, count, sizes, wrap_u, wrap_v, o.lod_bias, r);
  });
}

}  // namespace

template <int C>
void Texture::trilinear_block(const TextureLookup* in, int count, const FilterOptions& o,
                              TextureSample* out) const {
  constexpr int N = kLookupBlock;
  LookupLanes r;
  block_lanes<C>(in, count, o, level_width_, level_height_, wrap_u_, wrap_v_, r);
  const auto& [u, v, lod, fast, frac, level, offset, x0, y0, inside, tx, ty] = r;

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

template <int C>
void Texture::cached_trilinear_block(const TextureLookup* in, int count, const FilterOptions& o,
                                     TextureSample* out) const {
  LookupLanes r;
  block_lanes<C>(in, count, o, level_width_, level_height_, wrap_u_, wrap_v_, r);
  const auto& [u, v, lod, fast, frac, level, offset, x0, y0, inside, tx, ty] = r;
  const texture_detail::CachedLevels& c = *cached_;
  for (int k = 0; k < count; ++k) {
    if (!(fast[k] > 0)) {
      out[k] = sample(in[k].uv, in[k].j, o);
      continue;
    }
    const bool two = frac[k] > 0;
    Eigen::Array4f t[2];
    for (int s = 0; s < (two ? 2 : 1); ++s) {
      const int l = level[s][k];
      if (inside[s][k] > 0) {
        const texture_detail::CachedLevels::Level& lv = c.levels[std::size_t(l)];
        const int ax = x0[s][k], ay = y0[s][k];
        if (ax / lv.tile_width == (ax + 1) / lv.tile_width &&
            ay / lv.tile_height == (ay + 1) / lv.tile_height) {
          const int cx = ax / lv.tile_width, cy = ay / lv.tile_height;
          const Tile& tile = c.tile_ref(l, cx, cy);
          const float* row0 = tile.at(ax - cx * lv.tile_width, ay - cy * lv.tile_height);
          t[s] = bilinear_texels<C>(row0, row0 + std::size_t(tile.stride) * C, tx[s][k], ty[s][k]);
          continue;
        }
      }
      t[s] = bilinear(l, u[k], v[k]);  // across a tile's or the level's edge
    }
    out[k].value = two ? lerp(t[0], t[1], frac[k]) : t[0];
    out[k].lod = lod[k], out[k].status = Status::ok;
  }
}

void Texture::sample(std::span<const TextureLookup> lookups, std::span<TextureSample> out,
                     const FilterOptions& o) const {
  if (out.size() < lookups.size())
    throw std::length_error("Texture::sample: " + std::to_string(lookups.size()) +
                            " lookups but room for " + std::to_string(out.size()) + " results");
  if (o.filter != Filter::trilinear || udim_ || level_width_.empty() ||
      !lanes_fit(level_width_[0], level_height_[0], channels())) {
    for (std::size_t k = 0; k < lookups.size(); ++k)
      out[k] = sample(lookups[k].uv, lookups[k].j, o);
    return;
  }
  with_channels(channels(), [&](auto C) {
    for (std::size_t first = 0; first < lookups.size(); first += kLookupBlock) {
      const int count = int(std::min<std::size_t>(kLookupBlock, lookups.size() - first));
      if (cached_)
        cached_trilinear_block<C>(lookups.data() + first, count, o, out.data() + first);
      else
        trilinear_block<C>(lookups.data() + first, count, o, out.data() + first);
    }
  });
}

}  // namespace dgtex
