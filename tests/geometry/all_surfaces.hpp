// Test support: every built-in parametric surface and three autodiff user surfaces (two of them
// SIMD-evaluated in the batched calls), in S and in double, with the v-range that avoids their
// poles/apexes. `visit(name, in_S, in_double, v_lo, v_hi)` is called once per surface.
#pragma once

#include <cmath>

#include "dgtex/geometry/autodiff_surface.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"

namespace dgtex::test {

/// z = 0.3 sin(3x) cos(2y) + 0.2 x y over x = u + 0.3 v, y = v.
inline constexpr auto wavy_position = [](auto u, auto v) {
  using T = decltype(u);
  using std::cos, std::sin;
  const T x = u + T(0.3) * v;
  return Vec3<T>(x, v, T(0.3) * sin(T(3) * x) * cos(T(2) * v) + T(0.2) * x * v);
};

inline auto wavy_graph() {
  return make_surface(wavy_position);
}

/// A built-in's autodiff twin, evaluated on SIMD lanes in the batched calls.
template <class Builtin>
auto simd_twin(const Builtin& surface) {
  return make_simd_surface([surface](auto u, auto v) { return surface.position(u, v); });
}

template <class S, class Visit>
void for_each_surface(Visit&& visit) {
  visit("plane", Plane<S>{}, Plane<double>{}, 0.0, 1.0);
  visit("sphere", Sphere<S>{S(2.5)}, Sphere<double>{2.5}, 0.02, 0.98);
  visit("cylinder", Cylinder<S>{S(0.7), S(3)}, Cylinder<double>{0.7, 3}, 0.0, 1.0);
  visit("cone", Cone<S>{S(1.5), S(2)}, Cone<double>{1.5, 2}, 0.0, 0.95);
  visit("torus", Torus<S>{S(3), S(1)}, Torus<double>{3, 1}, 0.0, 1.0);
  visit("bilinear", BilinearPatch<S>{}, BilinearPatch<double>{}, 0.0, 1.0);
  visit("bezier", BezierPatch<S>::example(), BezierPatch<double>::example(), 0.0, 1.0);
  visit("wavy (autodiff)", wavy_graph(), wavy_graph(), 0.0, 1.0);
  visit("wavy (SIMD autodiff)", make_simd_surface(wavy_position), wavy_graph(), 0.0, 1.0);
  visit("torus twin (SIMD autodiff)", simd_twin(Torus<S>{S(3), S(1)}), Torus<double>{3, 1}, 0.0,
        1.0);
}

}  // namespace dgtex::test
