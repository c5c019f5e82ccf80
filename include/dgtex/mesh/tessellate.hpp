// Meshes from parametric surfaces, for ground truth and benchmarks: an nu × nv grid over
// (u, v) ∈ [0,1] × [v_lo, v_hi] with exact positions, normals and uvs at the vertices; the last
// row/column is duplicated with its own uvs (a UV seam), evaluated at the seam's start for
// periodic directions so that split vertices coincide exactly; interior vertices optionally
// jittered by a fraction of the spacing.
#pragma once

#include <random>

#include "dgtex/geometry/neighborhood.hpp"
#include "dgtex/mesh/mesh.hpp"

namespace dgtex {

struct TessellateOptions {
  double v_lo = 0, v_hi = 1;
  bool periodic_u = true;   ///< the u = 1 column coincides with u = 0 (sphere, cylinder, torus)
  bool periodic_v = false;  ///< the v = 1 row coincides with v = 0 (torus)
  double jitter = 0;        ///< interior vertices moved by up to ±jitter/2 of the spacing
  unsigned seed = 1;
};

template <class Surface>
Mesh tessellate(const Surface& s, int nu, int nv, const TessellateOptions& o = {}) {
  std::mt19937_64 g(o.seed);
  std::uniform_real_distribution<double> jit(-0.5, 0.5);
  Mesh m;
  m.positions.reserve(std::size_t(nu + 1) * (nv + 1));
  m.normals.reserve(m.positions.capacity());
  m.uvs.reserve(m.positions.capacity());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      double u = double(i) / nu, v = o.v_lo + (o.v_hi - o.v_lo) * j / nv;
      if (o.jitter > 0 && i > 0 && i < nu && j > 0 && j < nv) {
        u += o.jitter * jit(g) / nu;
        v += o.jitter * (o.v_hi - o.v_lo) * jit(g) / nv;
      }
      const bool seam_u = o.periodic_u && i == nu, seam_v = o.periodic_v && j == nv;
      const Neighborhood<double> nb = neighborhood(s, seam_u ? 0.0 : u, seam_v ? o.v_lo : v);
      m.positions.push_back(nb.position);
      m.normals.push_back(nb.normal);
      m.uvs.emplace_back(u, v);
    }
  auto id = [&](int i, int j) { return j * (nu + 1) + i; };
  m.triangles.reserve(std::size_t(2) * nu * nv);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

}  // namespace dgtex
