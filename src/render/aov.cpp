#include "dgtex/render/aov.hpp"

#include <limits>

#include "path_aov.hpp"

namespace dgtex::render {

std::vector<std::string> aov_channels(Aov aov) {
  switch (aov) {
    case Aov::uv:
      return {"uv.u", "uv.v"};
    case Aov::jacobian:
      return {"jacobian.dudi", "jacobian.dvdi", "jacobian.dudj", "jacobian.dvdj"};
    case Aov::sigma:
      return {"sigma.1", "sigma.2"};
    case Aov::lod:
      return {"lod"};
    case Aov::normal:
      return {"N.x", "N.y", "N.z"};
    case Aov::depth:
      return {"Z"};
    case Aov::curvature:
      return {"curvature.K", "curvature.H"};
  }
  return {};
}

void detail::write_aov(const PathAov& a, const std::vector<Aov>& aovs, float* out) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const bool j_valid = a.textured && a.footprint.valid();
  for (const Aov which : aovs) {
    switch (which) {
      case Aov::uv:
        *out++ = a.textured ? float(a.uv(0)) : nan;
        *out++ = a.textured ? float(a.uv(1)) : nan;
        break;
      case Aov::jacobian:
        for (int r = 0; r < 2; ++r)
          for (int c = 0; c < 2; ++c)
            *out++ = j_valid ? float(a.footprint.duv_dij(r, c)) : nan;
        break;
      case Aov::sigma: {
        const Ellipse<double> e = j_valid ? a.footprint.ellipse() : Ellipse<double>{};
        *out++ = j_valid ? float(e.major_diameter) : nan;
        *out++ = j_valid ? float(e.minor_diameter) : nan;
        break;
      }
      case Aov::lod:
        *out++ = a.textured ? float(a.lod) : nan;
        break;
      case Aov::normal:
        for (int k = 0; k < 3; ++k)
          *out++ = a.primary ? float(a.normal(k)) : 0.0f;
        break;
      case Aov::depth:
        *out++ = float(a.depth);
        break;
      case Aov::curvature:
        *out++ = a.primary ? float(a.gaussian) : 0.0f;
        *out++ = a.primary ? float(a.mean) : 0.0f;
        break;
    }
  }
}

}  // namespace dgtex::render
