#include "dgtex/footprint/footprint.hpp"

#include <limits>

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
  // JᵀJ of J scaled to unit largest entry: the axes do not depend on the scale, and the
  // squares of a huge (or tiny) footprint would overflow (underflow) S.
  const S scale = duv_dij.cwiseAbs().maxCoeff();
  const Mat2<S> js = scale > S(0) && scale < std::numeric_limits<S>::infinity()
                         ? Mat2<S>(duv_dij / scale)
                         : duv_dij;
  const Mat2<S> m = js.transpose() * js;
  const SymmetricEigen2<S> eig = symmetric_eigen2(m(0, 0), (m(0, 1) + m(1, 0)) / 2, m(1, 1));
  const SingularValues<S> sv = singular_values(duv_dij);
  Ellipse<S> e;
  e.major_diameter = sv.sigma1;
  e.minor_diameter = sv.sigma2;
  e.major_axis = eig.v1;
  e.minor_axis = Vec2<S>(-eig.v1(1), eig.v1(0));
  return e;
}

template <class S>
Footprint<S> make_footprint(const TextureJacobian<S>& j) {
  Footprint<S> f;
  f.status = j.status;
  if (j.valid()) f.duv_dij = j.duv_dij;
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
