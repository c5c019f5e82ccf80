// Test support: every built-in parametric surface and two autodiff user surfaces, in S and in
// double, with the v-range that avoids their poles/apexes. `visit(name, in_S, in_double,
// v_lo, v_hi)` is called once per surface.
#pragma once

#include <cmath>

#include "dgtex/geometry/autodiff_surface.hpp"
#include "dgtex/geometry/parametric_surfaces.hpp"

namespace dgtex::test {

inline auto wavy_graph() {
  return make_surface([](auto u, auto v) {
    using T = decltype(u);
    using std::cos, std::sin;
    const T x = u + T(0.3) * v;
    return Vec3<T>(x, v, T(0.3) * sin(T(3) * x) * cos(T(2) * v) + T(0.2) * x * v);
  });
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
}

}  // namespace dgtex::test
