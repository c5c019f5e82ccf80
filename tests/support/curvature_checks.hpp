// Test support: what every per-vertex curvature of a real asset must satisfy where no closed
// form exists (the closed forms are checked on tessellated surfaces): an invalid vertex holds
// zeros, never NaN or leftovers; a valid one is finite with κ1 ≥ κ2 and unit principal
// directions ⊥ each other (in the tangent plane of the welded vertex normal, which at a split
// normal is not the file's). Returns how many vertices were valid, for a bound the caller
// states — a kernel that gives up on real meshes fails that.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dgtex/mesh/curvature.hpp"

namespace dgtex::test {

inline std::size_t expect_consistent_curvatures(const Mesh& mesh,
                                                const std::vector<VertexCurvature>& c) {
  EXPECT_EQ(c.size(), mesh.vertex_count());
  std::size_t valid = 0;
  for (std::size_t v = 0; v < c.size(); ++v) {
    const VertexCurvature& k = c[v];
    if (!k.valid) {
      EXPECT_TRUE(k.kappa1 == 0 && k.kappa2 == 0 && k.mean == 0 && k.gaussian == 0 &&
                  k.direction1.isZero(0) && k.direction2.isZero(0))
          << "invalid vertex " << v << " holds values";
      continue;
    }
    ++valid;
    EXPECT_TRUE(std::isfinite(k.kappa1) && std::isfinite(k.kappa2) && std::isfinite(k.mean) &&
                std::isfinite(k.gaussian))
        << "vertex " << v;
    EXPECT_GE(k.kappa1, k.kappa2) << "vertex " << v;
    EXPECT_NEAR(k.direction1.norm(), 1, 1e-9) << "vertex " << v;
    EXPECT_NEAR(k.direction2.norm(), 1, 1e-9) << "vertex " << v;
    EXPECT_NEAR(k.direction1.dot(k.direction2), 0, 1e-9) << "vertex " << v;
  }
  return valid;
}

}  // namespace dgtex::test
