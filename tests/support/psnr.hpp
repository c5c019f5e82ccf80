// Shared by the render tests: the peak signal-to-noise ratio of two images of the same size
// (peak 1, every texel), in dB.
#pragma once

#include <cmath>
#include <cstddef>

#include "dgtex/texture/image.hpp"

namespace dgtex::test {

inline double psnr(const Image& a, const Image& b) {
  double se = 0;
  for (std::size_t k = 0; k < a.texels.size(); ++k)
    se += (double(a.texels[k]) - b.texels[k]) * (double(a.texels[k]) - b.texels[k]);
  return 10 * std::log10(1 / (se / double(a.texels.size())));
}

}  // namespace dgtex::test
