// Which footprint a diffuse hit's texture lookups get (docs/footprint-accuracy.md compares them
// against the true pixel integral): the one name table that the scene parser, the CLI and the
// Python package read. Light on purpose: scenes carry it without the models' code.
#pragma once

#include <array>

#include "dgtex/math/enum_names.hpp"

namespace dgtex::render {

enum class FootprintModel {
  differentials,  ///< Igehy's ray differentials through every event (§12; the default)
  wavefront,      ///< the same bundle through §12's curvature-tensor law at each event
                  ///< (reflect_by_wavefront): a second computation, equal to rounding
  cone,           ///< isotropic ray cones (Ray Tracing Gems 2019), exact curvature at events
  aniso_cone,     ///< the same cone, its ellipse on the surface (JCGT 2021)
  camera,         ///< as if the hit were seen straight from the camera (pbrt-v4's
                  ///< Approximate_dp_dxy): the bounces' curvature ignored
};

inline constexpr std::array<NamedValue<FootprintModel>, 5> kFootprintModelNames{
    {{"differentials", FootprintModel::differentials},
     {"wavefront", FootprintModel::wavefront},
     {"cone", FootprintModel::cone},
     {"aniso-cone", FootprintModel::aniso_cone},
     {"camera", FootprintModel::camera}}};

}  // namespace dgtex::render
