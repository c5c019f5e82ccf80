// What a texture lookup is asked to do — the wrap mode, the filter and its knobs — as plain
// value types, with the one name table per enum that the CLI, the scene parser and the bindings
// read. Light on purpose: scenes and options carry these without the Texture class.
#pragma once

#include <array>

#include "dgtex/math/enum_names.hpp"
#include "dgtex/math/norms.hpp"

namespace dgtex {

enum class Wrap { repeat, clamp, mirror, black };

enum class Filter {
  nearest,      ///< level 0, nearest texel; ignores the footprint
  bilinear,     ///< level 0, bilinear; ignores the footprint
  trilinear,    ///< MIP, LOD = log2 of the circle diameter under FilterOptions::norm
  anisotropic,  ///< trilinear probes along the ellipse's major axis (as GPUs do)
  sat,          ///< summed-area table over the §1.11 rectangle (box filter)
  ewa,          ///< elliptical weighted average, Gaussian over J's ellipse (Heckbert 1989)
};

struct FilterOptions {
  Filter filter = Filter::ewa;
  /// trilinear: which circle sizes the LOD (formulas.md §13: sigma1 never aliases; heckbert is
  /// the GL/D3D choice and may under-filter by up to √2; area matches the ellipse's area).
  Norm norm = Norm::sigma1;
  /// anisotropic and ewa: the largest major/minor ratio honoured; beyond it the minor axis is
  /// widened (blur rather than alias, and the cost stays bounded). 16, as common GPUs.
  float max_anisotropy = 16;
  /// Added to every LOD (log2 units): > 0 blurs, < 0 sharpens (and aliases). EWA, whose level
  /// follows its Gaussian, scales that Gaussian's σ by 2^bias instead: the same in effect.
  float lod_bias = 0;
  /// ewa: standard deviation of the Gaussian pixel filter, in pixels. 1/√12 ≈ 0.2887 is the
  /// box pixel's own standard deviation; σ = 0.5 would make ±1σ span the pixel and over-blur
  /// (the quality table in bench/RESULTS.md compares them against the box-pixel truth).
  float ewa_sigma = 0.2887f;
  /// ewa: where the Gaussian is truncated, in standard deviations, clamped to [1, 3]. 3 keeps
  /// 98.9% of its weight; 2 reads 4/9 of the texels — faster, at some quality.
  float ewa_cutoff = 3;
  /// ewa: the level is the one where the Gaussian's minor standard deviation spans at least
  /// this many texels (clamped to [0.25, 4]). 0.5 reads about ¼ of the texels per level: a
  /// speed knob; the default keeps quality.
  float ewa_minor_texels = 1;

  /// EWA's speed settings: `ewa_cutoff` 2, `ewa_minor_texels` ½ and `max_anisotropy` 8 — the
  /// three knobs that bound how many texels a lookup reads. What they trade (speed against
  /// OpenImageIO, PSNR on the quality table) is in bench/RESULTS.md; the defaults keep quality.
  static FilterOptions fast_ewa() {
    FilterOptions o;
    o.ewa_cutoff = 2;
    o.ewa_minor_texels = 0.5f;
    o.max_anisotropy = 8;
    return o;
  }
};

/// A knob's documented range [lo, hi] (lo itself excluded when open_below); NaN is in no range.
/// One table that the scene parser, the CLI and the Python package all check against.
struct KnobRange {
  double lo, hi;
  bool open_below = false;
  constexpr bool contains(double x) const { return (open_below ? x > lo : x >= lo) && x <= hi; }
};
inline constexpr KnobRange kMaxAnisotropyRange{1, 1024};
inline constexpr KnobRange kLodBiasRange{-16, 16};
inline constexpr KnobRange kEwaSigmaRange{0, 8, true};
inline constexpr KnobRange kEwaCutoffRange{1, 3};
inline constexpr KnobRange kEwaMinorTexelsRange{0.25, 4};

inline constexpr std::array<NamedValue<Wrap>, 4> kWrapNames{{{"repeat", Wrap::repeat},
                                                             {"clamp", Wrap::clamp},
                                                             {"mirror", Wrap::mirror},
                                                             {"black", Wrap::black}}};

inline constexpr std::array<NamedValue<Filter>, 6> kFilterNames{{{"nearest", Filter::nearest},
                                                                 {"bilinear", Filter::bilinear},
                                                                 {"trilinear", Filter::trilinear},
                                                                 {"aniso", Filter::anisotropic},
                                                                 {"sat", Filter::sat},
                                                                 {"ewa", Filter::ewa}}};

/// Whether the wrap mode repeats the texture (repeat: period 1; mirror: period 2).
constexpr bool periodic(Wrap wrap) {
  return wrap == Wrap::repeat || wrap == Wrap::mirror;
}

/// A coordinate reduced to one period of the wrap mode — [0, 1) for repeat (exact: x − ⌊x⌋
/// has no rounding), [0, 2) for mirror — and unchanged for clamp and black, with ⌊·⌋ given
/// (std::floor, or a lane's vectorisable floor). The one formula for the renderer (in double,
/// before its float lookups: an unbounded plane reaches (u, v) where float would have lost
/// whole texels), the one-lookup path and the batched lanes (with W known at compile time).
template <Wrap W, class T, class Floor>
T reduce_to_period(T x, Floor floor) {
  if constexpr (W == Wrap::repeat) return x - floor(x);
  if constexpr (W == Wrap::mirror) return x - T(2) * floor(x / T(2));
  return x;
}
template <class T, class Floor>
T reduce_to_period(T x, Wrap wrap, Floor floor) {
  switch (wrap) {
    case Wrap::repeat:
      return reduce_to_period<Wrap::repeat>(x, floor);
    case Wrap::mirror:
      return reduce_to_period<Wrap::mirror>(x, floor);
    default:
      return x;
  }
}

}  // namespace dgtex
