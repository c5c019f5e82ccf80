#include "dgtex/math/status.hpp"

namespace dgtex {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::non_finite_input:
      return "non-finite input";
    case Status::degenerate_tangents:
      return "degenerate tangents (x_u x x_v = 0)";
    case Status::zero_gradient:
      return "zero gradient";
    case Status::singular:
      return "singular matrix";
    case Status::pole:
      return "on the axis of the map (angle undefined)";
    case Status::non_finite_result:
      return "non-finite result";
    case Status::no_derivatives:
      return "no derivatives available";
    case Status::behind_eye:
      return "behind the eye";
    case Status::at_infinity:
      return "at infinity (w = 0)";
    case Status::edge_on:
      return "surface seen edge-on (singular screen Jacobian)";
    case Status::total_internal_reflection:
      return "total internal reflection";
    case Status::focus:
      return "wavefront at a focus or caustic";
    case Status::missed:
      return "the ray hit nothing";
    case Status::invalid_parameter:
      return "a parameter outside its documented range";
  }
  return "unknown status";
}

}  // namespace dgtex
