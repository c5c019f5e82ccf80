#include "dgtex/mesh/curvature.hpp"

#include <Eigen/LU>
#include <cstdint>
#include <cstring>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "dgtex/math/orthonormal_frame.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"
#include "internal/huge_page_allocator.hpp"
#include "vertex_normals.hpp"

namespace dgtex {

namespace {

/// Meyer et al.'s mixed Voronoi area of each corner of a triangle; `twice_area` = |e1 × e2| > 0
/// is the same for every corner, so each cotangent costs a dot product and no square root.
std::array<double, 3> mixed_areas(const Vec3<double> p[3], double twice_area) {
  std::array<double, 3> cot, out;
  const double inv = 1 / twice_area;
  for (int k = 0; k < 3; ++k)
    cot[k] = (p[(k + 1) % 3] - p[k]).dot(p[(k + 2) % 3] - p[k]) * inv;
  const double area = twice_area / 2;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    if (cot[k] < 0) {
      out[k] = area / 2;  // obtuse at this corner
    } else if (cot[i] < 0 || cot[j] < 0) {
      out[k] = area / 4;
    } else {  // Voronoi: (|p_k − p_i|² cot θ_j + |p_k − p_j|² cot θ_i) / 8
      out[k] = ((p[k] - p[i]).squaredNorm() * cot[j] + (p[k] - p[j]).squaredNorm() * cot[i]) / 8;
    }
  }
  return out;
}

/// The slot of each vertex: vertices at the same position (split UV seams) share one, so that a
/// seam does not cut the curvature estimate. Open addressing on the coordinates' bit patterns
/// (−0 folded onto +0); a NaN position never equals anything and gets a slot of its own.
std::vector<int> weld_by_position(const std::vector<Vec3<double>>& positions, std::size_t& slots) {
  const std::size_t n = positions.size();
  std::size_t capacity = 16;
  while (capacity < 2 * n)
    capacity <<= 1;
  std::vector<int> table(capacity, -1);  // a representative vertex of each occupied bucket
  std::vector<int> slot(n);
  slots = 0;
  auto bits = [](double x) {
    x += 0.0;  // −0 → +0
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
  };
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3<double>& p = positions[v];
    std::uint64_t h = bits(p(0)) * 0x9E3779B97F4A7C15ull;
    h = (h ^ bits(p(1))) * 0xC2B2AE3D27D4EB4Full;
    h = (h ^ bits(p(2))) * 0x165667B19E3779F9ull;
    h ^= h >> 32;
    for (std::size_t b = h & (capacity - 1);; b = (b + 1) & (capacity - 1)) {
      if (table[b] < 0) {
        table[b] = int(v);
        slot[v] = int(slots++);
        break;
      }
      if (positions[table[b]] == p) {
        slot[v] = slot[table[b]];
        break;
      }
    }
  }
  return slot;
}

}  // namespace

std::vector<VertexCurvature> vertex_curvatures(const Mesh& m) {
  std::vector<Vec3<double>> computed_normals;
  const std::vector<Vec3<double>>& normals = detail::vertex_normals(m, computed_normals);
  std::size_t slots = 0;
  const std::vector<int> slot = weld_by_position(m.positions, slots);
  detail::LargeVector<Vec3<double>> slot_normal(slots, Vec3<double>::Zero());
  for (std::size_t v = 0; v < m.positions.size(); ++v)
    slot_normal[slot[v]] += normals[v];
  detail::LargeVector<Vec3<double>> e1(slots), e2(slots);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, slots), [&](const auto& r) {
    for (std::size_t s = r.begin(); s != r.end(); ++s) {
      slot_normal[s].normalize();
      orthonormal_frame(slot_normal[s], e1[s], e2[s]);
    }
  });

  // Each face's say at its three corners, in parallel: the face's shape operator projected
  // into each corner's vertex frame, weighted by the corner's mixed area (area 0: no say).
  // Then each vertex sums its corners in corner order — the order a single loop over the
  // faces would add them in, so the result is the same bits for any number of threads.
  struct Corner {
    Mat2<double> tensor = Mat2<double>::Zero();  ///< area × the face tensor in the vertex frame
    double area = 0;
  };
  const std::size_t faces = m.triangles.size();
  detail::LargeVector<Corner> corners(3 * faces);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, faces), [&](const auto& range) {
    for (std::size_t f = range.begin(); f != range.end(); ++f) {
      const auto& t = m.triangles[f];
      const Vec3<double> p[3] = {m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
      const int s[3] = {slot[t[0]], slot[t[1]], slot[t[2]]};
      const Vec3<double> n[3] = {slot_normal[s[0]], slot_normal[s[1]], slot_normal[s[2]]};
      const Vec3<double> fn_raw = (p[1] - p[0]).cross(p[2] - p[0]);
      const double twice_area = fn_raw.norm();
      if (!(twice_area > 0)) continue;
      const Vec3<double> fn = fn_raw / twice_area;
      const Vec3<double> ft = (p[1] - p[0]).normalized(), fb = fn.cross(ft);
      // Least squares over the three edges for the face's shape operator W (Δn = Δx W in the
      // face frame): unknowns (w00, w01, w11), two equations per edge (e_t, e_b), accumulated
      // straight into the 3×3 normal equations.
      Mat3<double> ata = Mat3<double>::Zero();
      Vec3<double> atr = Vec3<double>::Zero();
      for (int k = 0; k < 3; ++k) {
        const Vec3<double> e = p[(k + 2) % 3] - p[(k + 1) % 3];
        const Vec3<double> dn = n[(k + 2) % 3] - n[(k + 1) % 3];
        const double et = e.dot(ft), eb = e.dot(fb), dt = dn.dot(ft), db = dn.dot(fb);
        ata(0, 0) += et * et;
        ata(0, 1) += et * eb;
        ata(2, 2) += eb * eb;
        atr += Vec3<double>(dt * et, dt * eb + db * et, db * eb);
      }
      ata(1, 1) = ata(0, 0) + ata(2, 2);
      ata(1, 0) = ata(1, 2) = ata(2, 1) = ata(0, 1);
      const Vec3<double> w = atr * ata.inverse();  // symmetric: row or column form alike
      if (!w.allFinite()) continue;  // a sliver too thin for its normal equations: no say
      Mat2<double> d_face;           // this library's sign: D = −W (κ = −dn·dx/dx·dx)
      d_face << -w(0), -w(1), -w(1), -w(2);
      const std::array<double, 3> areas = mixed_areas(p, twice_area);
      for (int k = 0; k < 3; ++k) {
        // Rotate the vertex frame (e1, e2) into the face plane by the minimal rotation taking
        // n_v to fn (trimesh2's rot_coord_sys: no square root), then project the face tensor.
        const Vec3<double>& nv = n[k];
        const double ndot = nv.dot(fn);
        Vec3<double> r1 = e1[s[k]], r2 = e2[s[k]];
        if (1 + ndot > 1e-12) {
          const Vec3<double> perp = fn - ndot * nv, dperp = (nv + fn) / (1 + ndot);
          r1 -= dperp * perp.dot(r1);
          r2 -= dperp * perp.dot(r2);
        }  // antiparallel: the rotation by π negates both, which leaves pr·D·prᵀ unchanged
        Mat2<double> pr;  // rows: the rotated e1, e2 in the face frame
        pr << r1.dot(ft), r1.dot(fb), r2.dot(ft), r2.dot(fb);
        corners[3 * f + std::size_t(k)] = {areas[k] * (pr * d_face * pr.transpose()), areas[k]};
      }
    }
  });
  // The corners of each slot, in corner order (a counting sort).
  detail::LargeVector<std::size_t> first(slots + 1, 0);
  for (std::size_t c = 0; c < 3 * faces; ++c)
    ++first[std::size_t(slot[m.triangles[c / 3][c % 3]]) + 1];
  for (std::size_t s = 0; s < slots; ++s)
    first[s + 1] += first[s];
  detail::LargeVector<std::size_t> members(3 * faces), fill(first.begin(), first.end() - 1);
  for (std::size_t c = 0; c < 3 * faces; ++c)
    members[fill[std::size_t(slot[m.triangles[c / 3][c % 3]])]++] = c;

  std::vector<VertexCurvature> per_slot(slots);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, slots), [&](const auto& range) {
    for (std::size_t s = range.begin(); s != range.end(); ++s) {
      Mat2<double> acc = Mat2<double>::Zero();
      double weight = 0;
      for (std::size_t i = first[s]; i < first[s + 1]; ++i) {
        const Corner& c = corners[members[i]];
        if (!(c.area != 0)) continue;  // (a face with no say adds nothing, as before)
        acc += c.tensor;
        weight += c.area;
      }
      if (!(weight > 0)) continue;
      const Mat2<double> d = acc / weight;
      const SymmetricEigen2<double> e = symmetric_eigen2(d(0, 0), (d(0, 1) + d(1, 0)) / 2, d(1, 1));
      VertexCurvature& c = per_slot[s];
      c.kappa1 = e.lambda1, c.kappa2 = e.lambda2;
      c.direction1 = e.v1(0) * e1[s] + e.v1(1) * e2[s];
      c.direction2 = slot_normal[s].cross(c.direction1);
      c.mean = (c.kappa1 + c.kappa2) / 2;
      c.gaussian = c.kappa1 * c.kappa2;
      c.valid = std::isfinite(c.kappa1) && std::isfinite(c.kappa2);
    }
  });
  std::vector<VertexCurvature> out(m.positions.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, out.size()), [&](const auto& r) {
    for (std::size_t v = r.begin(); v != r.end(); ++v)
      out[v] = per_slot[std::size_t(slot[v])];
  });
  return out;
}

}  // namespace dgtex
