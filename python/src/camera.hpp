// The Python Camera: a Camera<double>, and the float instance of the same matrices for float32
// calls (A and B = A⁻¹ rounded from the double ones, not re-inverted in float).
#pragma once

#include <type_traits>

#include "arrays.hpp"
#include "dgtex/camera/camera.hpp"

namespace dgtex::python {

using ScreenPoints = Batch<ScreenPoint>;

struct PyCamera {
  explicit PyCamera(const Camera<double>& c);
  Camera<double> camera;
  Camera<float> camera32;
  template <class S>
  const Camera<S>& in() const {
    if constexpr (std::is_same_v<S, float>)
      return camera32;
    else
      return camera;
  }
};

}  // namespace dgtex::python
