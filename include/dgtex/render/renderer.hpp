// The renderer: a multithreaded (oneTBB, 16×16 tiles) ray tracer over a World, whose every
// texture lookup is filtered over the pixel's true footprint (seed §7–§8, §12).
//
// Per pixel sample: the camera's ray differentials (§6) are followed through mirror
// reflections and glass refractions (§12, Igehy's ray differentials with the surface's W);
// at the first diffuse surface they are slid onto its tangent plane and J = ∂(u,v)/∂(i,j)
// (§8) drives the texture filter. With --spp N the sample grid is ⌈√N⌉² stratified points
// (jittered when N > 1, the pixel centre when N = 1) and each sample's differentials are
// scaled to its sub-pixel, so that a supersampled render is a box-filtered reference of the
// same scene.
//
// Shading (docs/shading.md): diffuse = albedo·(ambient + Σ lights E·max(0, n·l)·visibility)
// with hard shadows (every object, glass included, casts them); a light's intensity is the
// radiance of a white surface facing it. Glossy: shading/glossy_brdf.hpp's GGX over a diffuse
// base, its roughness widened by the normal's spread over the footprint (specular AA). An
// environment (shading/environment.hpp) is the background and what mirrors and glass see,
// filtered over the ray's direction footprint, and a light (map and BRDF samples, MIS).
// Mirror: tint × the reflected radiance. Glass: exact dielectric Fresnel between the reflected
// and refracted rays (outside index 1), total internal reflection inside. Bump maps (the
// filtered height's derivative, Blinn 1978) and tangent-space normal maps perturb the shading
// normal through the hit's tangent frame (meshes: §2 tangents).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dgtex/render/aov.hpp"
#include "dgtex/render/world.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex::render {

/// The most worker threads a render takes: 16 per core (more only costs, and oneTBB's own
/// limits are far below an int's range). render_frame() caps RenderSettings::threads at it.
int max_threads();

struct RenderSettings {
  int threads = 0;        ///< 0: all cores; at most max_threads()
  bool progress = false;  ///< a progress bar on stderr once a render passes a second
  std::vector<Aov> aovs;
  /// Render only pixels x ∈ [x0, x1), y ∈ [y0, y1) (the rest stays black), e.g. a crop for a
  /// supersampled reference; empty: the whole image.
  std::optional<std::array<int, 4>> window;
};

struct Frame {
  Image color;  ///< linear RGB
  Image aovs;   ///< the requested AOVs' channels (named), same size; empty if none
  double seconds = 0;
};

/// Renders the world's scene (its camera, render settings and filter).
Frame render_frame(const World& world, const RenderSettings& settings = {});

/// Writes colour (and AOVs, as extra named channels) to `path`: .exr keeps linear floats and
/// every channel; other formats get 8-bit sRGB colour only. A cropped frame (crop_frame) is an
/// EXR whose data window is the crop inside the full display window. Returns an error, or
/// empty.
std::string save_frame(const Frame& frame, const std::string& path);

/// Whether window = {x0, y0, x1, y1} is a non-empty part of a width × height image:
/// 0 ≤ x0 < x1 ≤ width and 0 ≤ y0 < y1 ≤ height (what --crop and crop_frame() accept).
constexpr bool window_inside(const std::array<int, 4>& w, int width, int height) {
  return 0 <= w[0] && w[0] < w[2] && w[2] <= width && 0 <= w[1] && w[1] < w[3] && w[3] <= height;
}

/// The pixels [x0, x1) × [y0, y1) of `frame` (window = {x0, y0, x1, y1}, inside it) as a frame
/// of their own that knows where it sits (Image::x_origin, …): what a render-farm node renders
/// with RenderSettings::window and writes. Pixels do not depend on the window (each pixel's
/// samples are keyed by its own position), so crops merge into the full render bit for bit.
Frame crop_frame(const Frame& frame, const std::array<int, 4>& window);

/// The full picture from crops of it (EXR files written from crop_frame()): each crop the
/// same full size and channels (names included), the crops disjoint and together covering
/// every pixel. Errors name the file — and the overlapping pair, or the first pixel no crop
/// covers.
ImageLoad merge_crops(const std::vector<std::string>& paths);

}  // namespace dgtex::render
