// A downstream program using the installed dgtex: the unit sphere's Gaussian curvature.
#include <cmath>
#include <cstdio>
#include <dgtex/geometry/neighborhood.hpp>
#include <dgtex/geometry/parametric_surfaces.hpp>

int main() {
  const auto nb = dgtex::neighborhood(dgtex::Sphere<double>{2.0}, 0.3, 0.4);
  const bool ok = nb.valid() && std::abs(nb.gaussian_curvature - 0.25) < 1e-12;
  std::printf("K = %.15g (%s)\n", nb.gaussian_curvature, ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
