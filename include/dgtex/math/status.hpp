// Why a computed quantity is not usable. Every value type that can fail carries one of these
// instead of silently holding NaN or zero (non-negotiable: bad input never crashes or lies).
#pragma once

#include <string_view>

#include "dgtex/math/enum_names.hpp"

namespace dgtex {

enum class Status {
  ok,
  non_finite_input,     ///< a parameter, point or coefficient was NaN or ±Inf
  degenerate_tangents,  ///< x_u × x_v ≈ 0 (a pole, a cone apex, a collapsed patch edge)
  zero_gradient,        ///< ∇f ≈ 0 at an implicit-surface point: no normal is defined
  singular,             ///< a matrix that must be inverted is singular (e.g. §11.1's F)
  pole,                 ///< on the axis of a functional map, where the angle is undefined
  non_finite_result,    ///< the inputs were finite but the result overflowed
  no_derivatives,       ///< no screen derivatives are available (never a silent zero Jacobian)
  behind_eye,           ///< the point projects with w ≤ 0: it is behind the eye (invisible)
  at_infinity,          ///< w = 0: the point or the whole screen line is at infinity (§5.1 case 4)
  edge_on,              ///< the surface is seen edge-on: ∂(i,j)/∂(u,v) is singular (silhouette)
  total_internal_reflection,  ///< refraction impossible: the ray reflects totally (§12)
  focus,              ///< a wavefront transferred onto a focus or caustic: 1 − dκ = 0 (§12)
  missed,             ///< a traced ray hit nothing
  invalid_parameter,  ///< a parameter outside its documented range (η ≤ 0, a negative size, …)
};

/// Each status's identifier (the Python package's dgtex.Status names; JSON uses to_string()).
inline constexpr std::array<NamedValue<Status>, 15> kStatusNames{{
    {"ok", Status::ok},
    {"non_finite_input", Status::non_finite_input},
    {"degenerate_tangents", Status::degenerate_tangents},
    {"zero_gradient", Status::zero_gradient},
    {"singular", Status::singular},
    {"pole", Status::pole},
    {"non_finite_result", Status::non_finite_result},
    {"no_derivatives", Status::no_derivatives},
    {"behind_eye", Status::behind_eye},
    {"at_infinity", Status::at_infinity},
    {"edge_on", Status::edge_on},
    {"total_internal_reflection", Status::total_internal_reflection},
    {"focus", Status::focus},
    {"missed", Status::missed},
    {"invalid_parameter", Status::invalid_parameter},
}};
static_assert(kStatusNames.back().value == Status::invalid_parameter, "a Status without a name");

/// A short English phrase for messages and JSON ("degenerate tangents", ...).
std::string_view to_string(Status s);

/// A default (zero) result that carries `why`: how every kernel reports a failure.
template <class Result>
Result failed(Status why) {
  Result r;
  r.status = why;
  return r;
}

}  // namespace dgtex
