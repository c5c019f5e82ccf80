#include "dgtex/texture/solid_texture.hpp"

#include <cmath>

#include "dgtex/math/finite.hpp"

namespace dgtex {

namespace {

/// ∫₀ˣ s, the square wave's integral: a triangle wave of period 2 (0 at even integers, 1 at odd).
template <class S>
S square_wave_integral(S x) {
  const S m = x - S(2) * std::floor(x / S(2));  // x mod 2, in [0, 2)
  return m <= S(1) ? m : S(2) - m;
}

template <class S>
S square_wave(S x) {
  return (static_cast<long long>(std::floor(x)) % 2 == 0) ? S(1) : S(-1);
}

}  // namespace

template <class S>
S solid_checker(const Vec3<S>& uvw) {
  return (S(1) - square_wave(uvw(0)) * square_wave(uvw(1)) * square_wave(uvw(2))) / S(2);
}

template <class S>
S solid_checker_box(const Vec3<S>& c, const Vec3<S>& h) {
  S product = S(1);
  for (int k = 0; k < 3; ++k) {
    // A box thinner than rounding in this axis is a point sample there.
    const S mean = h(k) > S(0)
                       ? (square_wave_integral(c(k) + h(k)) - square_wave_integral(c(k) - h(k))) /
                             (S(2) * h(k))
                       : square_wave(c(k));
    product *= mean;
  }
  return (S(1) - product) / S(2);
}

template <class S>
SolidSample filtered_solid_checker(const Vec3<S>& uvw, const SolidTextureJacobian<S>& j) {
  SolidSample s;
  if (!all_finite<S>(uvw)) {
    s.status = Status::non_finite_input;
    return s;
  }
  if (!j.valid() || !all_finite<S>(j.duvw_dij)) {
    s.status = Status::no_derivatives;
    s.value = double(solid_checker(uvw));
    return s;
  }
  const SolidFootprint<S> f = make_solid_footprint(j);
  s.value = double(solid_checker_box(uvw, footprint_half_extents(f)));
  return s;
}

#define DGTEX_INSTANTIATE(S)                                    \
  template S solid_checker(const Vec3<S>&);                     \
  template S solid_checker_box(const Vec3<S>&, const Vec3<S>&); \
  template SolidSample filtered_solid_checker(const Vec3<S>&, const SolidTextureJacobian<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
