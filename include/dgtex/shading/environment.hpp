// A distant environment: a lat-long (equirectangular, 2:1) HDR image of the radiance arriving
// from every direction, for the background, for the directions mirrors, glass and glossy
// surfaces send rays into, and as a light (importance-sampled).
//
// Orientation: OpenImageIO's and OpenEXR's y-up lat-long convention — world +y is the image's
// top row, the image's centre column looks along +z and u grows towards −x (OIIO's s; dgtex's
// v = 1 − t is up, conventions.hpp rule 9) — then the picture turned by `rotation_degrees`
// about +y, right-handed (positive turns what was seen along +z towards +x).
// The map is §11.3's spherical map on the direction expressed in the map's own frame, so its
// (u,v) and ∂(u,v)/∂direction are functional_maps.hpp's, stated once.
//
// Filtering: a lookup takes the direction's footprint ∂R/∂(i,j) — what a camera ray's
// differentials carry, and a wavefront after any number of mirrors and glass (§12) — and
// filters the map over J = ∂R/∂(i,j) · ∂(u,v)/∂R with the texture filters (texture.hpp),
// periodic in u and clamped at the poles. The same call as OpenImageIO's
// TextureSystem::environment(R, dRdx, dRdy).
//
// Importance sampling: directions are drawn texel by texel with probability ∝ luminance × the
// texel's solid angle (a marginal CDF over rows, a conditional one within each row), then
// uniformly in (u,v) within the texel; radiance() is the texel itself, so sample() and pdf()
// describe exactly what radiance() returns.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dgtex/mapping/functional_maps.hpp"
#include "dgtex/texture/texture.hpp"

namespace dgtex {

class Environment {
 public:
  /// How far below zero, as a fraction of the image's mean, a texel is taken for codec ringing.
  static constexpr double kRinging = 0.05;

  /// `latlong`: width = 2·height, 1–4 channels (1–2: grey; 3–4: RGB, alpha ignored), every
  /// texel finite and ≥ 0 — except that negatives within kRinging of the image's mean (what
  /// lossy HDR codecs leave, as Blender's HDRIs have) read as 0, counted by
  /// clamped_texels(); `intensity` ≥ 0 scales it. std::invalid_argument otherwise, saying
  /// which texel or value (load_environment() names the file as well).
  Environment(Image latlong, double rotation_degrees = 0, double intensity = 1);

  /// The lat-long coordinates of a direction (any nonzero length) and ∂(u,v)/∂direction
  /// (3×2); invalid (Status::pole, zero Jacobian) straight up or down.
  MapSample<double> coords(const Vec3<double>& direction) const;
  /// The unit direction at lat-long coordinates (u, v) (the inverse of coords()).
  Vec3<double> direction(const Vec2<double>& uv) const;

  /// The radiance along `r` filtered over the footprint ∂r/∂(i,j) (rows ∂r/∂i, ∂r/∂j), as
  /// `options` says. Without a usable footprint (at a pole, or an invalid or non-finite one)
  /// the lookup is bilinear and `status` (if given) says why.
  Vec3<double> lookup(const Vec3<double>& r, const Mat23<double>& dr_dij,
                      const FilterOptions& options = {}, Status* status = nullptr) const;
  /// OpenImageIO's call shape: R and its derivatives per screen pixel, dR/dx and dR/dy.
  Vec3<double> lookup(const Vec3<double>& r, const Vec3<double>& dr_dx, const Vec3<double>& dr_dy,
                      const FilterOptions& options = {}) const;
  /// The unfiltered radiance along `r`: its level-0 texel (what sample() and pdf() describe).
  Vec3<double> radiance(const Vec3<double>& r) const;

  struct Sample {
    Vec3<double> direction = Vec3<double>::Zero();  ///< unit, world space
    Vec3<double> radiance = Vec3<double>::Zero();   ///< radiance(direction)
    double pdf = 0;  ///< per unit solid angle; 0: nothing to sample (a black map)
  };
  /// A direction drawn ∝ radiance from two uniform numbers in [0, 1).
  Sample sample(const Vec2<double>& u) const;
  /// The density with which sample() draws `direction` (any nonzero length).
  double pdf(const Vec3<double>& direction) const;

  const Texture& texture() const { return texture_; }
  double intensity() const { return intensity_; }
  double rotation_degrees() const { return rotation_degrees_; }
  /// How many slightly negative texels were read as 0.
  std::size_t clamped_texels() const { return clamped_; }

 private:
  Texture texture_;
  double intensity_, rotation_degrees_;
  Mat3<double> local_from_world_;  ///< orthogonal: the map's frame (z' = world +y) and rotation
  int width_, height_;
  std::size_t clamped_ = 0;
  std::vector<double> row_cdf_;            ///< H + 1 entries, from 0 to 1
  std::vector<double> column_cdf_;         ///< H × (W + 1): each row's conditional CDF
  std::vector<double> texel_probability_;  ///< W × H: the discrete probability of each texel
  Vec3<double> texel(int x, int y) const;
  int texel_index(const Vec2<double>& uv, int& x, int& y) const;
};

struct EnvironmentLoad {
  std::optional<Environment> environment;
  std::string error;  ///< names the file and what is wrong with it; empty on success
  bool ok() const { return error.empty(); }
};

/// A direction footprint ∂r/∂(i,j) widened by an angular spread: the returned rows A satisfy
/// σ_p² AᵀA = σ_p² dr_dijᵀ dr_dij + variance · (I − r̂ᵀr̂) — what a lookup filtered with pixel
/// variance σ_p² (EWA's σ²) over A sees is the footprint's ellipse convolved with an isotropic
/// Gaussian of `variance` (rad²) per axis about r (e.g. a glossy lobe's). Rows ⊥ r.
Mat23<double> widened_direction_footprint(const Mat23<double>& dr_dij, const Vec3<double>& r,
                                          double variance, double pixel_variance);

/// Reads a lat-long HDR (EXR, HDR, or any load_image() format; 8/16-bit files are decoded from
/// sRGB) and checks it as Environment's constructor does; a file over `max_texels` texels
/// (image.hpp) is refused before it is read.
EnvironmentLoad load_environment(const std::string& path, double rotation_degrees = 0,
                                 double intensity = 1, std::size_t max_texels = kMaxTextureTexels);

/// A procedural sky as a 2:1 lat-long image `height` texels tall: `zenith` straight up,
/// blending to `horizon` at the horizon (smoothly, over the sine of the elevation), `ground`
/// below it. For scenes that ask for an environment that is not installed, and for tests.
Image gradient_sky(int height, const Vec3<double>& zenith, const Vec3<double>& horizon,
                   const Vec3<double>& ground);

}  // namespace dgtex
