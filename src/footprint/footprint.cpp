#include "dgtex/footprint/footprint.hpp"

#include <cmath>
#include <limits>

#include "dgtex/math/finite.hpp"
#include "dgtex/math/symmetric_eigen2.hpp"

namespace dgtex {

template <class S>
Eigen::Matrix<S, 4, 2> Footprint<S>::parallelogram() const {
  Eigen::Matrix<S, 4, 2> q;  // §1.10: the unit pixel's corners, cyclic
  q << S(0.5), S(0.5), S(0.5), S(-0.5), S(-0.5), S(-0.5), S(-0.5), S(0.5);
  return q * duv_dij;
}

template <class S>
Vec2<S> Footprint<S>::rectangle() const {
  return duv_dij.cwiseAbs().colwise().sum();  // §1.11: (|u_i| + |u_j|, |v_i| + |v_j|)
}

template <class S>
Ellipse<S> Footprint<S>::ellipse() const {
  // The image of the unit circle x·J has |xJ|² = x JJᵀ xᵀ; its axes in texture space are the
  // eigenvectors of JᵀJ, with lengths σ₁ ≥ σ₂ (the inscribed disc halves them: diameters σ).
  // J is scaled by a power of two to unit-range entries first — exactly, so the result has the
  // batched lanes' bits wherever their unscaled squares stay in range, and the squares of a
  // huge (or tiny) footprint cannot overflow (underflow) S.
  int e = 0;
  const S largest = duv_dij.cwiseAbs().maxCoeff();
  if (largest > S(0) && largest < std::numeric_limits<S>::infinity()) std::frexp(largest, &e);
  const Mat2<S> j =
      duv_dij.unaryExpr([e](S x) { return std::ldexp(x, -e); });  // 2^−e can overflow S
  const detail::EllipseScalars<S> k = detail::ellipse_scalars(j(0, 0), j(0, 1), j(1, 0), j(1, 1));
  Ellipse<S> out;
  out.major_diameter = std::ldexp(k.major, e);
  out.minor_diameter = std::ldexp(k.minor, e);
  out.major_axis = Vec2<S>(k.v0, k.v1);
  out.minor_axis = Vec2<S>(-k.v1, k.v0);
  return out;
}

template <class S>
Footprint<S> make_footprint(const TextureJacobian<S>& j) {
  Footprint<S> f;
  f.status = j.status;
  if (!j.valid()) return f;
  // Valid means every size derived from it is finite. Entries up to max/4 keep every sum and
  // σ₁ (≤ 2 max|J|) in range; beyond that (rare), the derived sizes are checked themselves.
  // (A NaN entry first: maxCoeff() can skip it, as every comparison with NaN is false.)
  if (!all_finite<S>(j.duv_dij)) return failed<Footprint<S>>(Status::non_finite_input);
  const S largest = j.duv_dij.cwiseAbs().maxCoeff();
  if (!(largest <= std::numeric_limits<S>::max() / 4)) {
    Footprint<S> probe;
    probe.duv_dij = j.duv_dij;
    const Ellipse<S> e = probe.ellipse();
    const Eigen::Matrix<S, 2, 1> row_sums = j.duv_dij.cwiseAbs().rowwise().sum();
    if (!all_finite<S>(probe.rectangle(), row_sums, e.major_diameter, e.minor_diameter,
                       norm_heckbert(j.duv_dij), sqrt_area_scale(j.duv_dij)))
      return failed<Footprint<S>>(Status::non_finite_result);
  }
  f.duv_dij = j.duv_dij;
  return f;
}

template <class S>
Vec3<S> SolidFootprint<S>::major_axis() const {
  // Left singular vector u1 (screen space, eigenvector of J Jᵀ); the texture axis is u1·J/σ₁.
  const Mat2<S> m = duvw_dij * duvw_dij.transpose();
  const SymmetricEigen2<S> eig = symmetric_eigen2(m(0, 0), (m(0, 1) + m(1, 0)) / 2, m(1, 1));
  const Vec3<S> axis = eig.v1 * duvw_dij;
  const S len = axis.norm();
  return len > S(0) ? Vec3<S>(axis / len) : Vec3<S>(1, 0, 0);
}

template <class S>
SolidFootprint<S> make_solid_footprint(const SolidTextureJacobian<S>& j) {
  SolidFootprint<S> f;
  f.status = j.status;
  if (j.valid()) f.duvw_dij = j.duvw_dij;
  return f;
}

#define DGTEX_INSTANTIATE(S)                                       \
  template struct Footprint<S>;                                    \
  template struct SolidFootprint<S>;                               \
  template Footprint<S> make_footprint(const TextureJacobian<S>&); \
  template SolidFootprint<S> make_solid_footprint(const SolidTextureJacobian<S>&);
DGTEX_INSTANTIATE(float)
DGTEX_INSTANTIATE(double)
#undef DGTEX_INSTANTIATE

}  // namespace dgtex
