// A filtered texture: an Image's MIP pyramid and summed-area table, and one lookup API for
// every filter, driven by the footprint J = ∂(u,v)/∂(i,j) of the footprint module.
//
// Texture coordinates follow conventions.hpp rule 9 (v up: the spherical map's north, v → 1,
// is the top of an equirectangular image).
//
// MIP pyramid: level l has size max(1, ⌈W/2^l⌉) × max(1, ⌈H/2^l⌉); each level is made from the
// one below with a separable tent filter two output texels wide, mapped continuously so that
// non-power-of-two sizes are not shifted (for an exact 2:1 step it is the [1 3 3 1]/8 filter).
// Memory: ≤ 4/3 of the base image (plus rounding for odd sizes).
// A texture can instead hold a file's MIP levels as stored (from_levels(): maketx's, rounded
// down), keep them in a tile cache (load_texture() in texture_file.hpp: tiled files read a tile
// at a time under a memory budget), or be a UDIM set of such textures; every filter reads them
// alike (the sat filter needs level 0 in memory and is EWA on a cached texture).
// Summed-area table: double precision (a float SAT of a 2048² image holds sums ~4·10⁶, where
// float's 2⁻²⁴ relative step is ~0.25 of a texel value: box averages would be noise); memory
// exactly 2× the float base image (W×H doubles per channel).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <span>
#include <vector>

#include "dgtex/footprint/footprint.hpp"
#include "dgtex/texture/filter_options.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex {

namespace texture_detail {
struct CachedLevels;  // texture_file.cpp: a tiled file's levels, read through a TileCache
struct UdimTiles;     // udim.cpp
struct LevelView;     // texel_kernels.hpp
struct TextureAccess;
}  // namespace texture_detail

/// A filtered value: up to 4 channels (unused ones 0), the level of detail used, and why the
/// lookup fell back, if it did (no_derivatives: J unusable, bilinear at level 0 was used;
/// non_finite_input: (u, v) unusable, the value is 0).
struct TextureSample {
  Eigen::Array4f value = Eigen::Array4f::Zero();
  float lod = 0;
  Status status = Status::ok;
};

/// One lookup of a batch: what the one-lookup sample() takes.
struct TextureLookup {
  Vec2<float> uv;
  TextureJacobian<float> j;
};

class Texture {
 public:
  Texture() = default;
  /// Builds the pyramid and the summed-area table of `base` (non-empty).
  explicit Texture(Image base, Wrap wrap = Wrap::repeat) : Texture(std::move(base), wrap, wrap) {}
  /// The same with a wrap mode per axis: `wrap_u` along the rows (x, u), `wrap_v` along the
  /// columns (y, v) — e.g. a lat-long environment, periodic in u and clamped at the poles.
  Texture(Image base, Wrap wrap_u, Wrap wrap_v);

  /// Levels as stored in a MIP-mapped file (level 0 first, each level's size at most the one
  /// before's; maketx halves and rounds down), not rebuilt. Their blur, which EWA subtracts, is
  /// taken as that of maketx's default box filter (docs/texture.md). std::invalid_argument if
  /// the levels are empty, differ in channels or grow.
  static Texture from_levels(std::vector<Image> levels, Wrap wrap_u, Wrap wrap_v);

  /// The same texels under other wrap modes: levels from a file or a cache are shared (copied,
  /// for resident stored levels), a pyramid this texture built is rebuilt from level 0 (its
  /// levels depend on the wrap). A UDIM set keeps its tiles' clamp.
  Texture rewrapped(Wrap wrap_u, Wrap wrap_v) const;

  /// Where the texels are: in memory, in a tile cache, or in the tiles of a UDIM set.
  enum class Storage { resident, cached, udim };
  Storage storage() const;

  int levels() const { return int(level_width_.size()); }
  int level_width(int l) const { return int(level_width_[std::size_t(l)]); }
  int level_height(int l) const { return int(level_height_[std::size_t(l)]); }
  /// Level l in memory (std::logic_error for a cached texture or a UDIM set).
  const Image& level(int l) const;
  /// The wrap mode along u (that of both axes unless the texture was made with two).
  Wrap wrap() const { return wrap_u_; }
  Wrap wrap_u() const { return wrap_u_; }
  Wrap wrap_v() const { return wrap_v_; }
  int channels() const { return channels_; }

  /// The texel (x, y) of level l after applying the wrap mode to out-of-range coordinates.
  Eigen::Array4f texel(int l, int x, int y) const;
  /// Bilinear reconstruction of level l at texture point (u, v).
  Eigen::Array4f bilinear(int l, float u, float v) const;
  /// The average of the piecewise-constant level-0 image over the texel-space rectangle
  /// [x0, x1] × [y0, y1] (x, y in texels, y down), from the summed-area table, with the wrap mode
  /// per axis (mirror is integrated as clamp). Resident textures only (std::logic_error).
  Eigen::Array4f box_average(double x0, double y0, double x1, double y1) const;
  /// The summed-area table's size in bytes — W·H·channels doubles, twice level 0's floats —
  /// building it if no lookup has yet (0 for a default-constructed, cached or UDIM texture).
  std::size_t sat_bytes() const;

  /// The one lookup: (u, v) and J = ∂(u,v)/∂(i,j) (§7, §8) filtered as `options` says.
  TextureSample sample(Vec2<float> uv, const TextureJacobian<float>& j,
                       const FilterOptions& options = {}) const;
  /// The same lookup over a Footprint (the data path's stage after J; make_footprint()).
  TextureSample sample(Vec2<float> uv, const Footprint<float>& footprint,
                       const FilterOptions& options = {}) const {
    return sample(uv, footprint.jacobian(), options);
  }

  /// Many lookups with one set of options: out[k] is sample(lookups[k].uv, lookups[k].j,
  /// options), same status and level of detail (std::length_error if out is shorter than
  /// lookups). Trilinear lookups run 16 at a time — their levels of detail and texel
  /// addresses SIMD across the lookups (vectorised log2: equal to the one-lookup call to float
  /// rounding of the LOD), then, 8 lookups at a time, every texel row on both levels
  /// prefetched before any is read, so that their cache misses overlap. A cached texture's
  /// trilinear lookups take the same lanes, then read each lookup's texels from its tiles.
  /// Other filters, and UDIM sets: the one-lookup call per lookup.
  void sample(std::span<const TextureLookup> lookups, std::span<TextureSample> out,
              const FilterOptions& options = {}) const;

 private:
  friend struct texture_detail::TextureAccess;  // makes cached and UDIM textures
  std::vector<Image> levels_;                   ///< resident: the levels; else empty
  std::shared_ptr<const texture_detail::CachedLevels> cached_;
  std::shared_ptr<const texture_detail::UdimTiles> udim_;
  int channels_ = 0;
  bool stored_levels_ = false;  ///< levels from a file (from_levels, cached), not built here
  std::vector<float> level_width_, level_height_;  ///< each level's size, for the batch's lanes
  /// Each level's own blur: the variance (x, y), in level-0 texels², over which its texels
  /// average level 0's (0 at level 0; (4^l − 1)/4 for exact 2:1 steps). EWA subtracts it.
  std::vector<Vec2<double>> level_blur_;
  /// W×H×channels prefix sums of level 0 (the all-zero first row and column of the exclusive
  /// sums not stored: sat_at() gives them), built on the first SAT lookup (thread-safe): only the
  /// sat filter and box_average need it, and it is exactly 2× the float image. Shared between
  /// copies, which have the same level 0.
  struct SummedAreaTable {
    std::vector<double> sums;
    std::once_flag built;
  };
  std::shared_ptr<SummedAreaTable> sat_ = std::make_shared<SummedAreaTable>();
  const double* sat() const;
  Wrap wrap_u_ = Wrap::repeat, wrap_v_ = Wrap::repeat;

  /// The level sizes and blur (once the levels or the cached levels, and stored_levels_, are
  /// set).
  void set_level_sizes(const std::vector<std::pair<int, int>>& sizes);
  /// Level l's texels [x0, x1] × [y0, y1] (inclusive, wrapped where outside the level) as a
  /// view: a resident level is its own view (`inside` says whether the box lies within it,
  /// else the caller wraps); a cached one gives the tile that holds the box, or a patch
  /// gathered from tiles with the wrap applied (inside). Valid until the thread's next call.
  struct Region;
  Region region(int l, int x0, int y0, int x1, int y1) const;
  TextureSample udim_sample(Vec2<float> uv, const TextureJacobian<float>& j,
                            const FilterOptions& o) const;

  double sat_at(const double* sat, int x, int y, int c) const;
  double integral(const double* sat, double x, double y,
                  int c) const;  ///< ∫ over [0,x]×[0,y] of the extension
  Eigen::Array4f trilinear(float u, float v, float lod) const;
  template <int C>
  void trilinear_block(const TextureLookup* in, int count, const FilterOptions& o,
                       TextureSample* out) const;
  /// The same lanes for a cached texture: each lookup's 2×2 texels from the tile that holds
  /// them (one memo lookup a level), or through region() across a tile's edge.
  template <int C>
  void cached_trilinear_block(const TextureLookup* in, int count, const FilterOptions& o,
                              TextureSample* out) const;
  Eigen::Array4f ewa(float u, float v, const Mat2<float>& jt, const FilterOptions& o,
                     float& lod) const;
  Eigen::Array4f ewa_level(int l, float u, float v, const Mat2<double>& cov, float cutoff) const;
  /// Level l's texels per level-0 texel, (x, y).
  Vec2<double> level_scale(int l) const;
};

/// J in texel units of level 0: columns scaled by (W, −H) (v up, rows down).
Mat2<float> jacobian_in_texels(const Mat2<float>& duv_dij, int width, int height);

}  // namespace dgtex
