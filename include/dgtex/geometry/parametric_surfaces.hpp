// Built-in parametric surfaces p(u,v) with analytic first and second derivatives (seed §1).
//
// Every built-in is parametrized over the unit square (u,v) ∈ [0,1]², ready for texturing;
// angles are φ = 2πu etc. Each has
//   - `position(u, v)`: generic in the scalar, so the same formula can be evaluated on
//     Eigen AutoDiffScalar (its "autodiff twin", used by tests and benchmarks), and
//   - `derivatives(u, v)`: the analytic SurfaceDerivatives.
// Closed surfaces have outward normals n = x_u × x_v / |x_u × x_v| (so a sphere has κ = −1/R,
// conventions.hpp §4). Degenerate points — the sphere's poles (v = 0, 1), the cone's apex
// (v = 1) — give degenerate tangents and an invalid Neighborhood, never NaN.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "dgtex/geometry/surface_derivatives.hpp"
#include "dgtex/math/simd_scalar.hpp"

namespace dgtex {

namespace detail {
template <class S>
inline constexpr S two_pi = S(2) * std::numbers::pi_v<S>;

/// The turn fraction of the angle of (x, y) about the z axis, in [0, 1): u of φ = 2πu. (An
/// angle just below the seam whose u + 1 rounds to 1 is the seam itself, 0.)
template <class S>
S turn_of(S y, S x) {
  S u = std::atan2(y, x) / two_pi<S>;
  if (u < S(0)) u += S(1);
  return u < S(1) ? u : S(0);
}
}  // namespace detail

template <class S>
struct BezierPatch;

namespace detail {
/// BezierPatch's derivatives for a whole block (block_size<S> points), compiled into the
/// library (src/geometry/bezier_block.cpp) with an AVX2 instance picked at run time: inlined
/// into the caller, its 216 multiply-adds per point ran at the baseline's two doubles (four
/// floats) an instruction and dominated a batched neighbourhood's time. The same arithmetic
/// as BezierPatch::block_derivatives_here(), so the same bits under either level.
template <class S>
void bezier_block_derivatives(const BezierPatch<S>& patch, const S (&u)[block_size<S>],
                              const S (&v)[block_size<S>], DerivativeBlock<S, block_size<S>>& d);
}  // namespace detail

/// p = origin + u·edge_u + v·edge_v.
template <class S>
struct Plane {
  Vec3<S> origin = Vec3<S>(0, 0, 0);
  Vec3<S> edge_u = Vec3<S>(1, 0, 0);
  Vec3<S> edge_v = Vec3<S>(0, 1, 0);

  template <class T>
  Vec3<T> position(const T& u, const T& v) const {
    return Vec3<T>(T(origin(0)) + u * edge_u(0) + v * edge_v(0),
                   T(origin(1)) + u * edge_u(1) + v * edge_v(1),
                   T(origin(2)) + u * edge_u(2) + v * edge_v(2));
  }
  /// The (u, v) of a point on the plane: position()'s inverse (the point's projection onto
  /// the plane, for a point off it). The edges must span a plane.
  Vec2<S> uv_of(const Vec3<S>& x) const {
    const Vec3<S> r = x - origin;
    const S g00 = edge_u.squaredNorm(), g01 = edge_u.dot(edge_v), g11 = edge_v.squaredNorm();
    const S a = r.dot(edge_u), b = r.dot(edge_v), det = g00 * g11 - g01 * g01;
    return Vec2<S>((g11 * a - g01 * b) / det, (g00 * b - g01 * a) / det);
  }
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    SurfaceDerivatives<S> d;
    d.position = origin + u * edge_u + v * edge_v;
    d.dpdu = edge_u;
    d.dpdv = edge_v;
    return d;
  }
};

/// Sphere of radius R about the origin: longitude φ = 2πu, latitude θ = π(v − ½),
/// p = R(cos θ cos φ, cos θ sin φ, sin θ). Poles at v = 0 and v = 1.
template <class S>
struct Sphere {
  S radius = S(1);

  template <class T>
  Vec3<T> position(const T& u, const T& v) const {
    using std::cos, std::sin;
    const T phi = detail::two_pi<S> * u;
    const T theta = std::numbers::pi_v<S> * (v - S(0.5));
    const T ct = cos(theta);
    return Vec3<T>(radius * ct * cos(phi), radius * ct * sin(phi), radius * sin(theta));
  }
  /// The (u, v) of a point on the sphere, u ∈ [0, 1): position()'s inverse.
  Vec2<S> uv_of(const Vec3<S>& x) const {
    const S sin_theta = std::clamp(x(2) / radius, S(-1), S(1));
    return Vec2<S>(detail::turn_of(x(1), x(0)),
                   std::asin(sin_theta) / std::numbers::pi_v<S> + S(0.5));
  }
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    const S a = detail::two_pi<S>, b = std::numbers::pi_v<S>;
    const S phi = a * u, theta = b * (v - S(0.5));
    const S cp = std::cos(phi), sp = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
    const Vec3<S> radial(ct * cp, ct * sp, st), east(-sp, cp, 0), horiz(cp, sp, 0);
    SurfaceDerivatives<S> d;
    d.position = radius * radial;
    d.dpdu = a * radius * ct * east;
    d.dpdv = b * radius * Vec3<S>(-st * cp, -st * sp, ct);
    d.d2pdu2 = -a * a * radius * ct * horiz;
    d.d2pdudv = -a * b * radius * st * east;
    d.d2pdv2 = -b * b * radius * radial;
    return d;
  }
  /// The same for N points, the sines and cosines N at a time (see DerivativeBlock).
  template <int N>
  void derivatives(const S (&u)[N], const S (&v)[N], DerivativeBlock<S, N>& d) const {
    const S a = detail::two_pi<S>, b = std::numbers::pi_v<S>;
    S phi[N], theta[N], cp[N], sp[N], ct[N], st[N];
    for (int k = 0; k < N; ++k)
      phi[k] = a * u[k], theta[k] = b * (v[k] - S(0.5));
    detail::sincos_block(phi, sp, cp);
    detail::sincos_block(theta, st, ct);
    for (int k = 0; k < N; ++k) {
      const S ru = a * radius * ct[k], rv = b * radius, ruu = -a * a * radius * ct[k];
      const S ruv = -a * b * radius * st[k], rvv = -b * b * radius;
      d.position[0][k] = radius * (ct[k] * cp[k]), d.position[1][k] = radius * (ct[k] * sp[k]);
      d.position[2][k] = radius * st[k];
      d.dpdu[0][k] = -ru * sp[k], d.dpdu[1][k] = ru * cp[k], d.dpdu[2][k] = 0;
      d.dpdv[0][k] = rv * (-st[k] * cp[k]), d.dpdv[1][k] = rv * (-st[k] * sp[k]);
      d.dpdv[2][k] = rv * ct[k];
      d.d2pdu2[0][k] = ruu * cp[k], d.d2pdu2[1][k] = ruu * sp[k], d.d2pdu2[2][k] = 0;
      d.d2pdudv[0][k] = -ruv * sp[k], d.d2pdudv[1][k] = ruv * cp[k], d.d2pdudv[2][k] = 0;
      d.d2pdv2[0][k] = rvv * (ct[k] * cp[k]), d.d2pdv2[1][k] = rvv * (ct[k] * sp[k]);
      d.d2pdv2[2][k] = rvv * st[k];
    }
  }
};

/// Open cylinder about the z axis: φ = 2πu, p = (r cos φ, r sin φ, h·v).
template <class S>
struct Cylinder {
  S radius = S(1);
  S height = S(2);

  template <class T>
  Vec3<T> position(const T& u, const T& v) const {
    using std::cos, std::sin;
    const T phi = detail::two_pi<S> * u;
    return Vec3<T>(radius * cos(phi), radius * sin(phi), height * v);
  }
  /// The (u, v) of a point on the cylinder, u ∈ [0, 1): position()'s inverse.
  Vec2<S> uv_of(const Vec3<S>& x) const {
    return Vec2<S>(detail::turn_of(x(1), x(0)), x(2) / height);
  }
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    const S a = detail::two_pi<S>, phi = a * u;
    const S cp = std::cos(phi), sp = std::sin(phi);
    SurfaceDerivatives<S> d;
    d.position = Vec3<S>(radius * cp, radius * sp, height * v);
    d.dpdu = a * radius * Vec3<S>(-sp, cp, 0);
    d.dpdv = Vec3<S>(0, 0, height);
    d.d2pdu2 = -a * a * radius * Vec3<S>(cp, sp, 0);
    return d;
  }
  template <int N>
  void derivatives(const S (&u)[N], const S (&v)[N], DerivativeBlock<S, N>& d) const {
    const S a = detail::two_pi<S>;
    S phi[N], cp[N], sp[N];
    for (int k = 0; k < N; ++k)
      phi[k] = a * u[k];
    detail::sincos_block(phi, sp, cp);
    d = DerivativeBlock<S, N>{};
    for (int k = 0; k < N; ++k) {
      const S ru = a * radius, ruu = -a * a * radius;
      d.position[0][k] = radius * cp[k], d.position[1][k] = radius * sp[k];
      d.position[2][k] = height * v[k];
      d.dpdu[0][k] = -ru * sp[k], d.dpdu[1][k] = ru * cp[k];
      d.dpdv[2][k] = height;
      d.d2pdu2[0][k] = ruu * cp[k], d.d2pdu2[1][k] = ruu * sp[k];
    }
  }
};

/// Cone with base radius r at z = 0 and apex at z = h (v = 1):
/// p = ((1 − v) r cos φ, (1 − v) r sin φ, h v), φ = 2πu.
template <class S>
struct Cone {
  S radius = S(1);
  S height = S(2);

  template <class T>
  Vec3<T> position(const T& u, const T& v) const {
    using std::cos, std::sin;
    const T phi = detail::two_pi<S> * u;
    const T rho = radius * (S(1) - v);
    return Vec3<T>(rho * cos(phi), rho * sin(phi), height * v);
  }
  /// The (u, v) of a point on the cone, u ∈ [0, 1), v clamped to [0, 1]: position()'s
  /// inverse (at the apex u is 0).
  Vec2<S> uv_of(const Vec3<S>& x) const {
    return Vec2<S>(detail::turn_of(x(1), x(0)), std::clamp(x(2) / height, S(0), S(1)));
  }
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    const S a = detail::two_pi<S>, phi = a * u;
    const S cp = std::cos(phi), sp = std::sin(phi), rho = radius * (S(1) - v);
    const Vec3<S> east(-sp, cp, 0);
    SurfaceDerivatives<S> d;
    d.position = Vec3<S>(rho * cp, rho * sp, height * v);
    d.dpdu = a * rho * east;
    d.dpdv = Vec3<S>(-radius * cp, -radius * sp, height);
    d.d2pdu2 = -a * a * rho * Vec3<S>(cp, sp, 0);
    d.d2pdudv = -a * radius * east;
    return d;
  }
  template <int N>
  void derivatives(const S (&u)[N], const S (&v)[N], DerivativeBlock<S, N>& d) const {
    const S a = detail::two_pi<S>;
    S phi[N], cp[N], sp[N];
    for (int k = 0; k < N; ++k)
      phi[k] = a * u[k];
    detail::sincos_block(phi, sp, cp);
    d = DerivativeBlock<S, N>{};
    for (int k = 0; k < N; ++k) {
      const S rho = radius * (S(1) - v[k]), ru = a * rho, ruu = -a * a * rho, ruv = -a * radius;
      d.position[0][k] = rho * cp[k], d.position[1][k] = rho * sp[k];
      d.position[2][k] = height * v[k];
      d.dpdu[0][k] = -ru * sp[k], d.dpdu[1][k] = ru * cp[k];
      d.dpdv[0][k] = -radius * cp[k], d.dpdv[1][k] = -radius * sp[k], d.dpdv[2][k] = height;
      d.d2pdu2[0][k] = ruu * cp[k], d.d2pdu2[1][k] = ruu * sp[k];
      d.d2pdudv[0][k] = -ruv * sp[k], d.d2pdudv[1][k] = ruv * cp[k];
    }
  }
};

/// Torus about the z axis, major radius R, minor (tube) radius r: φ = 2πu around z,
/// ψ = 2πv around the tube, p = ((R + r cos ψ) cos φ, (R + r cos ψ) sin φ, r sin ψ).
/// With the outward normal κ_tube = −1/r and κ_around = −cos ψ / (R + r cos ψ).
template <class S>
struct Torus {
  S major_radius = S(3);
  S minor_radius = S(1);

  template <class T>
  Vec3<T> position(const T& u, const T& v) const {
    using std::cos, std::sin;
    const T phi = detail::two_pi<S> * u, psi = detail::two_pi<S> * v;
    const T rho = major_radius + minor_radius * cos(psi);
    return Vec3<T>(rho * cos(phi), rho * sin(phi), minor_radius * sin(psi));
  }
  /// The (u, v) of a point on the torus, both in [0, 1): position()'s inverse.
  Vec2<S> uv_of(const Vec3<S>& x) const {
    const S rho = std::hypot(x(0), x(1));
    return Vec2<S>(detail::turn_of(x(1), x(0)), detail::turn_of(x(2), rho - major_radius));
  }
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    const S a = detail::two_pi<S>, phi = a * u, psi = a * v;
    const S cp = std::cos(phi), sp = std::sin(phi), cs = std::cos(psi), ss = std::sin(psi);
    const S r = minor_radius, rho = major_radius + r * cs;
    const Vec3<S> east(-sp, cp, 0), horiz(cp, sp, 0);
    SurfaceDerivatives<S> d;
    d.position = Vec3<S>(rho * cp, rho * sp, r * ss);
    d.dpdu = a * rho * east;
    d.dpdv = a * r * Vec3<S>(-ss * cp, -ss * sp, cs);
    d.d2pdu2 = -a * a * rho * horiz;
    d.d2pdudv = -a * a * r * ss * east;
    d.d2pdv2 = -a * a * r * Vec3<S>(cs * cp, cs * sp, ss);
    return d;
  }
  template <int N>
  void derivatives(const S (&u)[N], const S (&v)[N], DerivativeBlock<S, N>& d) const {
    const S a = detail::two_pi<S>, r = minor_radius;
    S phi[N], psi[N], cp[N], sp[N], cs[N], ss[N];
    for (int k = 0; k < N; ++k)
      phi[k] = a * u[k], psi[k] = a * v[k];
    detail::sincos_block(phi, sp, cp);
    detail::sincos_block(psi, ss, cs);
    for (int k = 0; k < N; ++k) {
      const S rho = major_radius + r * cs[k], ru = a * rho, rv = a * r, ruu = -a * a * rho;
      const S ruv = -a * a * r * ss[k], rvv = -a * a * r;
      d.position[0][k] = rho * cp[k], d.position[1][k] = rho * sp[k], d.position[2][k] = r * ss[k];
      d.dpdu[0][k] = -ru * sp[k], d.dpdu[1][k] = ru * cp[k], d.dpdu[2][k] = 0;
      d.dpdv[0][k] = rv * (-ss[k] * cp[k]), d.dpdv[1][k] = rv * (-ss[k] * sp[k]);
      d.dpdv[2][k] = rv * cs[k];
      d.d2pdu2[0][k] = ruu * cp[k], d.d2pdu2[1][k] = ruu * sp[k], d.d2pdu2[2][k] = 0;
      d.d2pdudv[0][k] = -ruv * sp[k], d.d2pdudv[1][k] = ruv * cp[k], d.d2pdudv[2][k] = 0;
      d.d2pdv2[0][k] = rvv * (cs[k] * cp[k]), d.d2pdv2[1][k] = rvv * (cs[k] * sp[k]);
      d.d2pdv2[2][k] = rvv * ss[k];
    }
  }
};

/// Bilinear patch through four corners: p(0,0) = p00, p(1,0) = p10, p(0,1) = p01, p(1,1) = p11.
template <class S>
struct BilinearPatch {
  Vec3<S> p00 = Vec3<S>(0, 0, 0);
  Vec3<S> p10 = Vec3<S>(1, 0, 0);
  Vec3<S> p01 = Vec3<S>(0, 1, 0);
  Vec3<S> p11 = Vec3<S>(1, 1, 1);  ///< out of the plane of the others: a hyperbolic paraboloid

  template <class T>
  Vec3<T> position(const T& u, const T& v) const {
    Vec3<T> p;
    for (int k = 0; k < 3; ++k) {
      const T bottom = p00(k) + u * (p10(k) - p00(k));
      const T top = p01(k) + u * (p11(k) - p01(k));
      p(k) = bottom + v * (top - bottom);
    }
    return p;
  }
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    SurfaceDerivatives<S> d;
    d.position = (1 - u) * (1 - v) * p00 + u * (1 - v) * p10 + (1 - u) * v * p01 + u * v * p11;
    d.dpdu = (1 - v) * (p10 - p00) + v * (p11 - p01);
    d.dpdv = (1 - u) * (p01 - p00) + u * (p11 - p10);
    d.d2pdudv = p00 - p10 - p01 + p11;
    return d;
  }
};

/// Bicubic Bézier patch: p(u,v) = Σ_ij B_i(u) B_j(v) P_ij with cubic Bernstein B_i;
/// control[i][j] is P_ij (i along u, j along v).
template <class S>
struct BezierPatch {
  std::array<std::array<Vec3<S>, 4>, 4> control;

  /// A gently curved, non-symmetric 2×2 patch (heights chosen so that K changes sign).
  static BezierPatch example() {
    static constexpr S height[4][4] = {
        {0.0, 0.4, 0.1, -0.2}, {0.3, 1.0, 0.6, 0.0}, {-0.1, 0.5, 0.9, 0.4}, {0.2, -0.3, 0.2, 0.8}};
    BezierPatch b;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        b.control[i][j] = Vec3<S>(S(2) * S(i) / 3 + S(0.1) * S(j), S(2) * S(j) / 3, height[i][j]);
    return b;
  }

  template <class T>
  Vec3<T> position(const T& u, const T& v) const {
    const std::array<T, 4> bu = bernstein(u), bv = bernstein(v);
    Vec3<T> p(T(0), T(0), T(0));
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        const T w = bu[i] * bv[j];
        for (int k = 0; k < 3; ++k)
          p(k) += w * control[i][j](k);
      }
    return p;
  }
  /// Contracted over u first — q_dj = Σ_i B_i⁽ᵈ⁾(u) P_ij for the derivative orders d = 0, 1, 2
  /// — then over v: 216 multiply-adds instead of 288 (and 96 basis products) term by term.
  SurfaceDerivatives<S> derivatives(S u, S v) const {
    S bu[3][4][1], bv[3][4][1];  // [derivative order][basis index][point]
    bernstein_with_derivatives<1>({u}, bu);
    bernstein_with_derivatives<1>({v}, bv);
    DerivativeBlock<S, 1> d;
    contract<1>(bu, bv, d);
    return d.get(0);
  }
  /// The same for N points at once, SIMD across the points: a whole block of float or double
  /// through the library's compiled instances (detail::bezier_block_derivatives), any other
  /// block here.
  template <int N>
  void derivatives(const S (&u)[N], const S (&v)[N], DerivativeBlock<S, N>& d) const {
    if constexpr (N == block_size<S> && (std::is_same_v<S, float> || std::is_same_v<S, double>))
      detail::bezier_block_derivatives(*this, u, v, d);
    else
      block_derivatives_here(u, v, d);
  }
  /// derivatives() for N points, inlined where it is called.
  template <int N>
  void block_derivatives_here(const S (&u)[N], const S (&v)[N], DerivativeBlock<S, N>& d) const {
    S bu[3][4][N], bv[3][4][N];
    bernstein_with_derivatives<N>(u, bu);
    bernstein_with_derivatives<N>(v, bv);
    contract<N>(bu, bv, d);
  }

 private:
  template <class T>
  static std::array<T, 4> bernstein(const T& t) {
    const T s = S(1) - t;
    return {s * s * s, S(3) * t * s * s, S(3) * t * t * s, t * t * t};
  }
  template <int N>
  static void bernstein_with_derivatives(const S (&t)[N], S (&b)[3][4][N]) {
    for (int k = 0; k < N; ++k) {
      const S x = t[k], s = 1 - x;
      b[0][0][k] = s * s * s, b[0][1][k] = 3 * x * s * s, b[0][2][k] = 3 * x * x * s;
      b[0][3][k] = x * x * x;
      b[1][0][k] = -3 * s * s, b[1][1][k] = 3 * s * (1 - 3 * x), b[1][2][k] = 3 * x * (2 - 3 * x);
      b[1][3][k] = 3 * x * x;
      b[2][0][k] = 6 * s, b[2][1][k] = 18 * x - 12, b[2][2][k] = 6 - 18 * x, b[2][3][k] = 6 * x;
    }
  }
  /// position = Σ_j B_j(v) q_0j, x_u = Σ_j B_j(v) q_1j, x_v = Σ_j B′_j(v) q_0j, x_uu = Σ_j B_j(v)
  /// q_2j, x_uv = Σ_j B′_j(v) q_1j, x_vv = Σ_j B″_j(v) q_0j; the innermost loops run over the
  /// N points.
  template <int N>
  void contract(const S (&bu)[3][4][N], const S (&bv)[3][4][N], DerivativeBlock<S, N>& d) const {
    S q[3][4][3][N];  // [u-derivative order][j][coordinate][point]
    for (int o = 0; o < 3; ++o)
      for (int j = 0; j < 4; ++j)
        for (int c = 0; c < 3; ++c)
          for (int k = 0; k < N; ++k) {
            S sum = bu[o][0][k] * control[0][j](c);
            for (int i = 1; i < 4; ++i)
              sum += bu[o][i][k] * control[i][j](c);
            q[o][j][c][k] = sum;
          }
    auto along_v = [&](const S(&bvo)[4][N], const S(&qo)[4][3][N], S(&out)[3][N]) {
      for (int c = 0; c < 3; ++c)
        for (int k = 0; k < N; ++k) {
          S sum = bvo[0][k] * qo[0][c][k];
          for (int j = 1; j < 4; ++j)
            sum += bvo[j][k] * qo[j][c][k];
          out[c][k] = sum;
        }
    };
    along_v(bv[0], q[0], d.position);
    along_v(bv[0], q[1], d.dpdu);
    along_v(bv[1], q[0], d.dpdv);
    along_v(bv[0], q[2], d.d2pdu2);
    along_v(bv[1], q[1], d.d2pdudv);
    along_v(bv[2], q[0], d.d2pdv2);
  }
};

}  // namespace dgtex
