// Arbitrary output variables of a render, written as named EXR channels.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dgtex/math/enum_names.hpp"

namespace dgtex::render {

/// Each is taken at the pixel centre; uv, jacobian, sigma and lod at the first diffuse surface
/// along the specular path (through mirrors and the refracted branch of glass) — the values its
/// texture filter used, in that texture's coordinates; normal, depth and curvature at the first
/// hit.
enum class Aov { uv, jacobian, sigma, lod, normal, depth, curvature };

inline constexpr std::array<NamedValue<Aov>, 7> kAovNames{{{"uv", Aov::uv},
                                                           {"jacobian", Aov::jacobian},
                                                           {"sigma", Aov::sigma},
                                                           {"lod", Aov::lod},
                                                           {"normal", Aov::normal},
                                                           {"depth", Aov::depth},
                                                           {"curvature", Aov::curvature}}};

/// Parses "uv", "jacobian", "sigma", "lod", "normal", "depth", "curvature": kAovNames.
inline std::optional<Aov> parse_aov(std::string_view name) {
  return parse_name(kAovNames, name);
}

/// The EXR channel names of one AOV (e.g. jacobian: jacobian.dudi, .dvdi, .dudj, .dvdj).
std::vector<std::string> aov_channels(Aov aov);

}  // namespace dgtex::render
