// A downstream program using the installed dgtex: a built-in sphere's Gaussian curvature, and
// the README's AutoDiff example (the saddle z = uv has K = −1/(1 + u² + v²)²).
#include <cmath>
#include <cstdio>
#include <dgtex/geometry/autodiff_surface.hpp>
#include <dgtex/geometry/neighborhood.hpp>
#include <dgtex/geometry/parametric_surfaces.hpp>

int main() {
  const auto sphere = dgtex::neighborhood(dgtex::Sphere<double>{2.0}, 0.3, 0.4);
  const bool sphere_ok = sphere.valid() && std::abs(sphere.gaussian_curvature - 0.25) < 1e-12;

  auto saddle = dgtex::make_surface([](auto u, auto v) {
    using T = decltype(u);
    return dgtex::Vec3<T>(u, v, u * v);
  });
  const dgtex::Neighborhood<double> nb = dgtex::neighborhood(saddle, 0.3, 0.4);
  const double expected = -1 / std::pow(1 + 0.09 + 0.16, 2);
  const bool saddle_ok = nb.valid() && std::abs(nb.gaussian_curvature - expected) < 1e-12;

  std::printf("sphere K = %.15g (%s), saddle K = %.15g (%s)\n", sphere.gaussian_curvature,
              sphere_ok ? "ok" : "WRONG", nb.gaussian_curvature, saddle_ok ? "ok" : "WRONG");
  return sphere_ok && saddle_ok ? 0 : 1;
}
