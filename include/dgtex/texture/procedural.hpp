// Procedural patterns rasterised into images, so that every filter applies to them exactly as
// to a photograph: texel centres in [0,1)², v up (texture.hpp).
#pragma once

#include "dgtex/math/conventions.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex {

/// A `squares` × `squares` checkerboard in RGB at resolution² texels; colour a where
/// ⌊u·squares⌋ + ⌊v·squares⌋ is even.
Image rasterize_checker(int resolution, int squares, const Vec3<double>& a, const Vec3<double>& b);

/// A grid of `cells` × `cells` cells whose lines, `line_width` of a cell wide and centred on the
/// cell borders, have colour a on background b.
Image rasterize_grid(int resolution, int cells, double line_width, const Vec3<double>& a,
                     const Vec3<double>& b);

}  // namespace dgtex
