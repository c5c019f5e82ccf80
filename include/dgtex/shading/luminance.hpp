// Luminance of linear Rec. 709 / sRGB primaries (the weights of ITU-R BT.709): what the
// environment's importance sampling, the glossy BRDF's lobe choice and bump maps' heights read
// from a colour.
#pragma once

#include "dgtex/math/conventions.hpp"

namespace dgtex {

inline double luminance(const Vec3<double>& rgb) {
  return 0.2126 * rgb(0) + 0.7152 * rgb(1) + 0.0722 * rgb(2);
}

}  // namespace dgtex
