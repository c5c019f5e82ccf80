#include "figure.hpp"

#include "dgtex/texture/image.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace dgtex::cli {

std::string to_svg(const Figure& f) {
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << f.width << "\" height=\"" << f.height
    << "\" viewBox=\"0 0 " << f.width << ' ' << f.height << "\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const Stroke& k : f.strokes) {
    char color[16];
    std::snprintf(color, sizeof color, "#%02x%02x%02x", int(255 * k.rgb[0]), int(255 * k.rgb[1]),
                  int(255 * k.rgb[2]));
    s << "<" << (k.closed ? "polygon" : "polyline") << " fill=\"none\" stroke=\"" << color
      << "\" stroke-width=\"" << k.width << "\" points=\"";
    for (const auto& p : k.points)
      s << p[0] << ',' << p[1] << ' ';
    s << "\"><title>" << k.label << "</title></" << (k.closed ? "polygon" : "polyline") << ">\n";
  }
  for (const auto& [p, text] : f.texts)
    s << "<text x=\"" << p[0] << "\" y=\"" << p[1]
      << "\" font-family=\"sans-serif\" font-size=\"14\">" << text << "</text>\n";
  s << "</svg>\n";
  return s.str();
}

std::string write_raster(const Figure& f, const std::string& path) {
  std::vector<float> rgb(std::size_t(f.width) * f.height * 3, 1.0f);
  for (const Stroke& k : f.strokes) {
    const std::size_t n = k.points.size();
    const std::size_t segments = k.closed ? n : n - 1;
    for (std::size_t s = 0; s < segments; ++s) {
      const auto& a = k.points[s];
      const auto& b = k.points[(s + 1) % n];
      const double half = k.width / 2 + 1;
      const int x0 = std::max(0, int(std::floor(std::min(a[0], b[0]) - half)));
      const int x1 = std::min(f.width - 1, int(std::ceil(std::max(a[0], b[0]) + half)));
      const int y0 = std::max(0, int(std::floor(std::min(a[1], b[1]) - half)));
      const int y1 = std::min(f.height - 1, int(std::ceil(std::max(a[1], b[1]) + half)));
      const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5 - a[0], py = y + 0.5 - a[1];
          const double t = len2 > 0 ? std::clamp((px * dx + py * dy) / len2, 0.0, 1.0) : 0.0;
          const double d = std::hypot(px - t * dx, py - t * dy);
          // Coverage of a pixel by a line of the stroke's width: a 1-pixel linear ramp.
          const float alpha = float(std::clamp(k.width / 2 + 0.5 - d, 0.0, 1.0));
          float* p = &rgb[(std::size_t(y) * f.width + x) * 3];
          for (int c = 0; c < 3; ++c)
            p[c] = p[c] * (1 - alpha) + alpha * k.rgb[c];  // "over"
        }
    }
  }
  // Display values already: written as they are, atomically, by the image module.
  Image im = make_image(f.width, f.height, 3);
  im.texels = std::move(rgb);
  return save_image(im, path, Transfer::linear);
}

}  // namespace dgtex::cli
