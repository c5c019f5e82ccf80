// A tiny vector figure — coloured polylines with labels — written as SVG and, rasterised with
// analytic anti-aliasing (coverage from the distance to each segment), as PNG through
// OpenImageIO. Used by `dgtex footprint` for the §13 norm figures.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace dgtex::cli {

struct Stroke {
  std::vector<std::array<double, 2>> points;  ///< figure pixels, y down
  std::array<float, 3> rgb;                   ///< linear-ish 0..1 (written as-is)
  double width = 2;
  bool closed = true;
  std::string label;  ///< SVG only
};

struct Figure {
  int width = 0, height = 0;
  std::vector<Stroke> strokes;
  std::vector<std::pair<std::array<double, 2>, std::string>> texts;  ///< SVG only
};

std::string to_svg(const Figure& f);

/// Writes the rasterised figure to `path` (format from the extension) via OpenImageIO.
/// Returns an error message, or an empty string on success.
std::string write_raster(const Figure& f, const std::string& path);

}  // namespace dgtex::cli
