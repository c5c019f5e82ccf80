// The renderer end to end: its Jacobian AOV against finite differences of its uv AOV (direct,
// through a mirror and through glass), EWA against a supersampled reference, determinism,
// AOV files, and a golden image of the built-in scene.
#include "dgtex/render/renderer.hpp"
#include "dgtex/mesh/mesh.hpp"
#include "dgtex/render/render_scene.hpp"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>

#include "dgtex/mesh/mesh.hpp"
#include "dgtex/render/scene_json.hpp"
#include "dgtex/texture/image.hpp"
#include "support/psnr.hpp"

namespace dgtex::render {
namespace {

struct Rendered {
  Frame frame;
  std::vector<std::string> warnings;
};

Rendered render_json(const std::string& json, std::vector<Aov> aovs = {},
                     const std::function<void(Scene&)>& edit = {}) {
  SceneParse p = parse_scene(json, "test.json");
  EXPECT_TRUE(p.ok()) << p.error;
  if (edit) edit(p.scene);
  WorldLoad w = World::load(p.scene);
  EXPECT_TRUE(w.ok()) << w.error;
  RenderSettings s;
  s.aovs = std::move(aovs);
  return {render_frame(*w.world, s), w.world->warnings()};
}

/// The checkerboard plane to the horizon, the classic aliasing test.
const std::string plane_scene = R"({
  "camera": {"eye": [0, 1, 0], "target": [0, 0.75, -4], "up": [0, 1, 0], "fov_y": 50,
             "width": 128, "height": 96},
  "render": {"background": [0.5, 0.5, 0.5], "ambient": [1, 1, 1]},
  "textures": {"checker": {"type": "checker", "squares": 8, "colors": [[1, 1, 1], [0, 0, 0]]}},
  "materials": {"floor": {"texture": "checker", "color": [1, 1, 1], "uv_scale": [0.25, 0.25]}},
  "objects": [{"type": "plane", "material": "floor", "transform": {"rotate": [1, 0, 0, -90]}}]
})";

/// Textured surfaces seen directly, through a mirror sphere and through a glass sphere; the
/// textured wall stands behind the camera so that only the specular paths see it.
std::string specular_scene(const std::string& ball) {
  return R"({
  "camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 28,
             "width": 160, "height": 120},
  "textures": {"grid": {"type": "checker", "squares": 16}},
  "materials": {"ball": {"type": ")" +
         ball + R"("},
                "wall": {"texture": "grid", "uv_scale": [0.1, 0.1]},
                "globe": {"texture": "grid", "mapping": "spherical"}},
  "objects": [
    {"type": "sphere", "material": "ball", "radius": 1},
    {"type": "plane", "material": "wall", "transform": {"translate": [0, 0, 8]}},
    {"type": "plane", "material": "wall", "transform": {"translate": [0, 0, -6]}}
  ]
})";
}

const std::string direct_scene = R"({
  "camera": {"eye": [0, 1.5, 5], "target": [0, 0.5, 0], "up": [0, 1, 0], "fov_y": 40,
             "width": 160, "height": 120},
  "textures": {"grid": {"type": "checker", "squares": 16}},
  "materials": {"floor": {"texture": "grid", "uv_scale": [0.2, 0.2]},
                "globe": {"texture": "grid", "mapping": "spherical"},
                "column": {"texture": "grid", "mapping": "cylindrical", "uv_scale": [2, 1]}},
  "objects": [
    {"type": "plane", "material": "floor", "transform": {"rotate": [1, 0, 0, -90]}},
    {"type": "sphere", "material": "globe", "radius": 0.8,
     "transform": {"rotate": [1, 0, 0, -70], "translate": [-1, 0.8, 0]}},
    {"type": "cylinder", "material": "column", "radius": 0.5,
     "transform": {"rotate": [1, 0, 0, -90], "translate": [1.2, 1, 0]}}
  ]
})";

/// The cone and the two patches, each through its own (u, v); the patches' hits are Newton
/// refinements of Embree hits on their tessellations, so their J must agree with FD too.
const std::string surfaces_scene = R"({
  "camera": {"eye": [0.2, 0.4, 3.2], "target": [0.2, 0.4, 0], "up": [0, 1, 0], "fov_y": 40,
             "width": 160, "height": 120},
  "textures": {"grid": {"type": "checker", "squares": 16}},
  "materials": {"patch": {"texture": "grid"}, "cone": {"texture": "grid", "uv_scale": [4, 2]}},
  "objects": [
    {"type": "bezier", "material": "patch", "transform": {"translate": [-0.9, -0.6, -0.5]}},
    {"type": "bilinear", "material": "patch", "transform": {"translate": [0.8, -0.1, 0]}},
    {"type": "cone", "material": "cone", "radius": 0.4, "height": 0.9,
     "transform": {"rotate": [1, 0, 0, -90], "translate": [1.3, -0.8, 0.3]}}
  ]
})";

/// A curved mirror: the Bézier patch reflecting a textured wall behind the camera.
const std::string curved_mirror_scene = R"({
  "camera": {"eye": [0.8, 0.7, 3], "target": [0.8, 0.7, 0], "up": [0, 1, 0], "fov_y": 36,
             "width": 160, "height": 120},
  "textures": {"grid": {"type": "checker", "squares": 16}},
  "materials": {"chrome": {"type": "mirror"},
                "wall": {"texture": "grid", "uv_scale": [0.1, 0.1]}},
  "objects": [
    {"type": "bezier", "material": "chrome", "transform": {"scale": [1.2, 1.2, 0.6]}},
    {"type": "plane", "material": "wall", "transform": {"translate": [0, 0, 8]}}
  ]
})";

struct FdStats {
  int pixels = 0;
  double median = 0, p95 = 0;
};

/// Compares J (the jacobian AOV) with central differences of the uv AOV wherever the 3×3
/// neighbourhood is textured and smooth (forward and backward differences agree).
FdStats jacobian_vs_finite_differences(const Frame& f) {
  const Image& a = f.aovs;  // uv.u uv.v jacobian.dudi dvdi dudj dvdj
  const auto uv = [&](int x, int y) { return Vec2<double>(a.at(x, y, 0), a.at(x, y, 1)); };
  std::vector<double> errors;
  for (int y = 1; y + 1 < a.height; ++y)
    for (int x = 1; x + 1 < a.width; ++x) {
      bool ok = std::isfinite(a.at(x, y, 2));
      for (int dy = -1; dy <= 1 && ok; ++dy)
        for (int dx = -1; dx <= 1 && ok; ++dx)
          ok = uv(x + dx, y + dy).allFinite();
      if (!ok) continue;
      Mat2<double> fd, j;
      double worst = 0;
      for (int r = 0; r < 2; ++r) {
        const int dx = r == 0, dy = r == 1;
        const Vec2<double> fwd = uv(x + dx, y + dy) - uv(x, y), bwd = uv(x, y) - uv(x - dx, y - dy);
        fd.row(r) = (fwd + bwd) / 2;
        worst = std::max(worst, (fwd - bwd).norm() / std::max(fd.row(r).norm(), 1e-12));
        if (fwd.cwiseAbs().maxCoeff() > 0.25) worst = 1e9;  // a repeat's wrap
      }
      if (worst > 0.05) continue;  // an edge, seam or silhouette: not smooth
      j << a.at(x, y, 2), a.at(x, y, 3), a.at(x, y, 4), a.at(x, y, 5);
      errors.push_back((fd - j).norm() / j.norm());
    }
  FdStats s;
  s.pixels = int(errors.size());
  if (errors.empty()) return s;
  std::sort(errors.begin(), errors.end());
  s.median = errors[errors.size() / 2];
  s.p95 = errors[errors.size() * 95 / 100];
  return s;
}

TEST(Renderer, JacobianAovMatchesFiniteDifferencesOfUvAov) {
  const std::vector<std::pair<std::string, std::string>> scenes = {
      {"direct", direct_scene},
      {"mirror", specular_scene("mirror")},
      {"glass", specular_scene("glass")},
      {"surfaces", surfaces_scene},
      {"curved mirror", curved_mirror_scene}};
  for (const auto& [name, json] : scenes) {
    const Rendered r = render_json(json, {Aov::uv, Aov::jacobian});
    const FdStats s = jacobian_vs_finite_differences(r.frame);
    std::printf("%-13s %5d smooth pixels: |FD − J|/|J| median %.2e, 95th percentile %.2e\n",
                name.c_str(), s.pixels, s.median, s.p95);
    EXPECT_GT(s.pixels, 2000) << name;
    EXPECT_LT(s.median, 1e-3) << name;  // measured: ≤ 2.4e-4
    EXPECT_LT(s.p95, 5e-3) << name;     // measured: ≤ 9.2e-4
  }
}

using test::psnr;

TEST(Renderer, OneSampleEwaIsCloserToTheSupersampledReferenceThanBilinear) {
  const auto with = [](Filter f, int spp) {
    return [=](Scene& s) {
      s.render.filter.filter = f;
      s.render.spp = spp;
    };
  };
  const Image reference = render_json(plane_scene, {}, with(Filter::bilinear, 256)).frame.color;
  const double ewa =
      psnr(render_json(plane_scene, {}, with(Filter::ewa, 1)).frame.color, reference);
  const double tri =
      psnr(render_json(plane_scene, {}, with(Filter::trilinear, 1)).frame.color, reference);
  const double bil =
      psnr(render_json(plane_scene, {}, with(Filter::bilinear, 1)).frame.color, reference);
  std::printf("PSNR vs 256-spp box reference: ewa %.2f dB, trilinear %.2f dB, bilinear %.2f dB\n",
              ewa, tri, bil);
  EXPECT_GT(ewa, bil + 10);  // the stated margin (measured: +18 dB)
  EXPECT_GT(ewa, tri);
}

/// The issue's plane to the horizon (4 checks per unit, eye (0,1,0) towards (0,0.8,4), 40°),
/// unlit: a pixel's radiance is its texture value.
std::string horizon_scene(int width, int height) {
  return R"({
  "camera": {"eye": [0, 1, 0], "target": [0, 0.8, 4], "up": [0, 1, 0], "fov_y": 40,
             "width": )" +
         std::to_string(width) + R"(, "height": )" + std::to_string(height) + R"(},
  "render": {"background": [0, 0, 0], "ambient": [1, 1, 1]},
  "textures": {"checker": {"type": "checker", "squares": 8, "colors": [[1, 1, 1], [0, 0, 0]]}},
  "materials": {"floor": {"texture": "checker", "color": [1, 1, 1], "uv_scale": [0.5, 0.5]}},
  "objects": [{"type": "plane", "material": "floor", "transform": {"rotate": [1, 0, 0, -90]}}]
})";
}

/// The box-pixel integral of horizon_scene, independent of the renderer's camera, intersection,
/// texture and footprint code. The camera is a look-at pinhole written out here; a ray through
/// screen point (i, j) meets the plane y = 0 at (x, 0, z) with (u, v) = (x, −z)/2 (the plane's
/// own (x, y) after the −90° turn about x, times uv_scale). With no roll, z depends on j alone
/// and x is linear in i, so along a screen row the texture value is the bilinear interpolant of
/// one row of texels — piecewise linear in u — and its integral across the pixel is exact (a
/// prefix sum of trapezoids over the 1024 texel columns of the checker raster, whose texels
/// are its pattern at their centres, v up, repeat). Only j is sampled: s stratum centres a
/// pixel. Pixels that reach the horizon are NaN (not scored).
struct HorizonTruth {
  static constexpr int n = 1024, squares = 8;
  int width, height;
  Vec3<double> eye{0, 1, 0}, f, r, up;
  double t = std::tan(20 * std::numbers::pi / 180), aspect;
  HorizonTruth(int w, int h) : width(w), height(h), aspect(double(w) / h) {
    const Vec3<double> target(0, 0.8, 4), world_up(0, 1, 0);
    f = (target - eye).normalized(), r = f.cross(world_up).normalized(), up = r.cross(f);
  }
  Vec3<double> direction(double i, double j) const {
    return f + (2 * i / width - 1) * t * aspect * r + (1 - 2 * j / height) * t * up;
  }
  /// The (u, v) seen at screen point (i, j); nullopt at or above the horizon.
  std::optional<Vec2<double>> uv(double i, double j) const {
    const Vec3<double> d = direction(i, j);
    if (!(d(1) < 0)) return std::nullopt;
    const Vec3<double> hit = eye - eye(1) / d(1) * d;
    return Vec2<double>(hit(0) / 2, -hit(2) / 2);
  }
  static double texel(int x, int y) {
    x = ((x % n) + n) % n, y = ((y % n) + n) % n;
    const double tu = (x + 0.5) / n, tv = (n - y - 0.5) / n;
    return ((int(std::floor(tu * squares)) + int(std::floor(tv * squares))) & 1) == 0 ? 1 : 0;
  }
  Image integral(int s) const {
    Image out = make_image(width, height, 1);
    std::vector<double> row(n + 1), prefix(n + 1);
    std::vector<double> sum(static_cast<std::size_t>(width));
    for (int py = 0; py < height; ++py) {
      std::fill(sum.begin(), sum.end(), 0.0);
      const bool below = direction(0, py)(1) < 0;  // the pixel row's top edge
      for (int k = 0; k < s && below; ++k) {
        const double j = py + (k + 0.5) / s;
        const Vec2<double> a = *uv(0, j), b = *uv(width, j);  // v is the same along the row
        // The texel row pair around v, blended: the interpolant along u at this v.
        const double y = (1 - a(1)) * n - 0.5, y0 = std::floor(y), fy = y - y0;
        for (int x = 0; x <= n; ++x)
          row[std::size_t(x)] =
              (1 - fy) * texel(x, int(y0)) + fy * texel(x, int(y0) + 1);  // row[n] = row[0]
        prefix[0] = 0;
        for (int x = 0; x < n; ++x)
          prefix[std::size_t(x) + 1] =
              prefix[std::size_t(x)] + (row[std::size_t(x)] + row[std::size_t(x) + 1]) / 2;
        // ∫ of the interpolant over texel coordinate [0, τ] (τ = u·n − ½; period n).
        const auto integral_to = [&](double tau) {
          const double periods = std::floor(tau / n), in = tau - periods * n;
          const int x = std::min(int(in), n - 1);
          const double fx = in - x, r0 = row[std::size_t(x)], r1 = row[std::size_t(x) + 1];
          return periods * prefix[n] + prefix[std::size_t(x)] + r0 * fx + (r1 - r0) * fx * fx / 2;
        };
        for (int px = 0; px < width; ++px) {
          const double ta = (a(0) + (b(0) - a(0)) * px / width) * n - 0.5;
          const double tb = (a(0) + (b(0) - a(0)) * (px + 1) / width) * n - 0.5;
          sum[std::size_t(px)] += (integral_to(tb) - integral_to(ta)) / (tb - ta);
        }
      }
      for (int px = 0; px < width; ++px)
        out.at(px, py, 0) =
            below ? float(sum[std::size_t(px)] / s) : std::numeric_limits<float>::quiet_NaN();
    }
    return out;
  }
};

/// PSNR of a render's green channel against the truth, over the pixels the truth scores.
double psnr_against(const Image& render, const Image& truth) {
  double se = 0;
  int count = 0;
  for (int y = 0; y < truth.height; ++y)
    for (int x = 0; x < truth.width; ++x)
      if (std::isfinite(truth.at(x, y, 0))) {
        const double d = double(render.at(x, y, render.channels > 1 ? 1 : 0)) - truth.at(x, y, 0);
        se += d * d, ++count;
      }
  return 10 * std::log10(count / se);
}

TEST(Renderer, SupersamplingConvergesToTheTruePixelIntegralForEveryFilter) {
  // Each of the ⌈√spp⌉² samples carries its own sub-pixel's footprint, so a footprint filter's
  // sample belongs at the sub-pixel's centre (a jittered one adds point-sampling noise to a
  // pre-filtered value). For every filter, PSNR against the independent box-pixel integral must
  // rise with spp, and EWA at 4 spp must reach bilinear's 64-spp figure.
  const int w = 128, h = 72;
  const HorizonTruth exact(w, h);
  const Image truth = exact.integral(1024), coarse = exact.integral(512);
  const double truth_precision = psnr_against(coarse, truth);  // the truth at S vs 2S
  {
    // The truth's geometry is the renderer's: (u, v) at pixel centres, up to the period.
    const Frame f = render_json(horizon_scene(w, h), {Aov::uv}).frame;
    int compared = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (const auto at = exact.uv(x + 0.5, y + 0.5); at && y > h / 2 + 2) {
          const Vec2<double> d = Vec2<double>(f.aovs.at(x, y, 0), f.aovs.at(x, y, 1)) - *at;
          ASSERT_LT((d - d.array().round().matrix()).norm(), 1e-4) << x << "," << y;
          ++compared;
        }
    EXPECT_GT(compared, 3000);
  }
  const auto render = [&](Filter filter, int spp) {
    return render_json(horizon_scene(w, h), {},
                       [&](Scene& s) {
                         s.render.filter.filter = filter;
                         s.render.spp = spp;
                       })
        .frame.color;
  };
  for (const Filter filter : {Filter::nearest, Filter::bilinear, Filter::trilinear,
                              Filter::anisotropic, Filter::sat, Filter::ewa}) {
    const std::string name(name_of(kFilterNames, filter));
    double previous = -1;
    for (const int spp : {1, 4, 16}) {
      const double p = psnr_against(render(filter, spp), truth);
      std::printf("%-9s %2d spp: %5.2f dB (truth at 512 vs 1024 rows: %.1f dB)\n", name.c_str(),
                  spp, p, truth_precision);
      EXPECT_GT(p, previous + 0.5) << name << " at " << spp << " spp";
      EXPECT_LT(p, truth_precision - 3) << "the truth is not precise enough to score " << name;
      previous = p;
    }
  }
  const double ewa4 = psnr_against(render(Filter::ewa, 4), truth);
  const double bilinear64 = psnr_against(render(Filter::bilinear, 64), truth);
  std::printf("ewa 4 spp %.2f dB, bilinear 64 spp %.2f dB\n", ewa4, bilinear64);
  EXPECT_GE(ewa4, bilinear64);
}

TEST(Renderer, FootprintModelsAgreeAtTheCentreAndDifferAfterACurvedMirror) {
  // The sigma AOV (the footprint's σ₁ ≥ σ₂ in (u,v)) under each model. Seen directly at the
  // image centre, where the camera's cone is that pixel's own, the anisotropic cone and the
  // camera-only model are the differentials, and the isotropic cone is a circle of their major
  // axis (w/|n·d|). In a convex mirror's reflection the camera-only model ignores how the
  // mirror spreads the footprint: far too small.
  const auto sigmas = [](const std::string& json, FootprintModel model) {
    return render_json(json, {Aov::sigma}, [&](Scene& s) { s.render.footprint = model; })
        .frame.aovs;
  };
  const std::string plane = horizon_scene(97, 61);  // odd: a pixel centre on the optical axis
  const Image d = sigmas(plane, FootprintModel::differentials);
  const int cx = 48, cy = 30;  // the pixel on the optical axis (which looks 2.9° down)
  for (const FootprintModel m : {FootprintModel::aniso_cone, FootprintModel::camera}) {
    const Image o = sigmas(plane, m);
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(o.at(cx, cy, k), d.at(cx, cy, k), 1e-4 * d.at(cx, cy, k))
          << name_of(kFootprintModelNames, m) << " sigma " << k;
  }
  const Image iso = sigmas(plane, FootprintModel::cone);
  EXPECT_NEAR(iso.at(cx, cy, 0), d.at(cx, cy, 0), 1e-4 * d.at(cx, cy, 0));
  EXPECT_EQ(iso.at(cx, cy, 0), iso.at(cx, cy, 1));

  const std::string mirror = specular_scene("mirror");
  const Image dm = sigmas(mirror, FootprintModel::differentials);
  const Image cm = sigmas(mirror, FootprintModel::camera);
  const Image am = sigmas(mirror, FootprintModel::aniso_cone);
  // The ball covers the image centre (radius 1 at distance 4, 28° field of view).
  std::vector<double> ratio;
  for (int y = 45; y < 75; ++y)
    for (int x = 65; x < 95; ++x)
      if (dm.at(x, y, 0) > 0 && cm.at(x, y, 0) > 0)
        ratio.push_back(dm.at(x, y, 0) / cm.at(x, y, 0));
  ASSERT_GT(ratio.size(), 500u);
  std::sort(ratio.begin(), ratio.end());
  EXPECT_GT(ratio[ratio.size() / 2], 3) << "camera-only should miss the mirror's spread";
  // At the ball's centre (normal incidence on an umbilic surface) the cone is exact.
  EXPECT_NEAR(am.at(80, 60, 0), dm.at(80, 60, 0), 0.05 * dm.at(80, 60, 0));
}

TEST(Renderer, TheWavefrontModelIsTheDifferentialsToRounding) {
  // The same first-order bundle through §12's curvature-tensor law at each event instead of
  // Igehy's: the footprint (jacobian AOV) in a curved mirror and through glass agrees to
  // rounding, and so do the images. (WavefrontTracing.* checks one event against traced rays.)
  for (const char* kind : {"mirror", "glass"}) {
    const std::string json = specular_scene(kind);
    const auto run = [&](FootprintModel m) {
      return render_json(json, {Aov::jacobian}, [&](Scene& s) { s.render.footprint = m; }).frame;
    };
    const Frame d = run(FootprintModel::differentials), w = run(FootprintModel::wavefront);
    int compared = 0;
    double worst = 0;
    for (std::size_t k = 0; k < d.aovs.texels.size(); k += 4) {
      const Eigen::Map<const Eigen::Vector4f> jd(&d.aovs.texels[k]), jw(&w.aovs.texels[k]);
      if (!jd.allFinite() || !(jd.norm() > 0)) continue;
      ASSERT_TRUE(jw.allFinite()) << kind << " pixel " << k / 4;
      worst = std::max(worst, double((jd - jw).norm() / jd.norm()));
      ++compared;
    }
    EXPECT_GT(compared, 5000) << kind;
    EXPECT_LT(worst, 1e-5) << kind;  // float AOVs of double footprints
    double image = 0;
    for (std::size_t k = 0; k < d.color.texels.size(); ++k)
      image = std::max(image, double(std::abs(d.color.texels[k] - w.color.texels[k])));
    EXPECT_LT(image, 1e-4) << kind;
    std::printf("%s: jacobian %.2e relative, colour %.2e\n", kind, worst, image);
  }
}

TEST(Renderer, WithoutTexturesTheFootprintModelChangesNothing) {
  // The model sizes texture lookups and nothing else: shading, shadows and the two-sided rule
  // follow the ray itself. Lit, untextured, seen directly and in a mirror and through glass —
  // and a card whose lit front the eye sees while the mirror behind it shows its unlit back
  // (the camera-only model's line of sight meets the card from the other side).
  const std::string json = R"({
    "camera": {"eye": [0, 1, 4], "target": [0, 0.3, 0], "width": 80, "height": 60},
    "materials": {"chrome": {"type": "mirror"}, "glass": {"type": "glass"},
                  "floor": {"color": [0.7, 0.6, 0.5]}, "card": {"color": [0.9, 0.9, 0.9]}},
    "lights": [{"type": "point", "position": [0.3, 1.2, 3], "intensity": 8}],
    "objects": [{"type": "sphere", "material": "chrome", "radius": 0.6,
                 "transform": {"translate": [-0.5, 0.6, 0]}},
                {"type": "sphere", "material": "glass", "radius": 0.4,
                 "transform": {"translate": [0.9, 0.4, 0.5]}},
                {"type": "plane", "material": "card", "size": [0.5, 0.5],
                 "transform": {"translate": [-0.5, 0.7, 1.2]}},
                {"type": "plane", "material": "floor", "transform": {"rotate": [1, 0, 0, -90]}}]
  })";
  const Image reference = render_json(json).frame.color;
  for (const auto& entry : kFootprintModelNames) {
    const FootprintModel model = entry.value;
    const Image other =
        render_json(json, {}, [&](Scene& s) { s.render.footprint = model; }).frame.color;
    EXPECT_EQ(other.texels, reference.texels) << entry.name;
  }
}

TEST(Renderer, EveryFootprintModelRendersFiniteImagesThroughGlass) {
  for (const auto& entry : kFootprintModelNames) {
    const FootprintModel model = entry.value;  // (clang 14 cannot capture a structured binding)
    const std::string_view name = entry.name;
    const Frame f = render_json(specular_scene("glass"), {}, [&](Scene& s) {
                      s.render.footprint = model;
                    }).frame;
    for (const float v : f.color.texels)
      ASSERT_TRUE(std::isfinite(v)) << name;
  }
}

TEST(Renderer, ImagesDoNotDependOnTheThreadCount) {
  SceneParse p = parse_scene(specular_scene("glass"), "t.json");
  ASSERT_TRUE(p.ok());
  p.scene.render.spp = 4;
  const WorldLoad w = World::load(p.scene);
  RenderSettings one, two;
  one.threads = 1;
  two.threads = 2;
  EXPECT_EQ(render_frame(*w.world, one).color.texels, render_frame(*w.world, two).color.texels);
}

TEST(Renderer, EveryPixelIsFiniteThroughGlassBumpsAndSolidTextures) {
  const std::string json = R"({
    "camera": {"eye": [0, 1, 4], "target": [0, 0.5, 0], "width": 96, "height": 64},
    "textures": {"c": {"type": "checker", "squares": 32},
                 "g": {"type": "grid", "squares": 8, "transfer": "linear"}},
    "materials": {"glass": {"type": "glass", "ior": 2.4},
                  "bumpy": {"texture": "c", "bump": "g", "bump_scale": 0.02},
                  "mapped": {"texture": "c", "normal_map": "g", "mapping": "cube"},
                  "solid": {"mapping": "solid", "solid_scale": 6}},
    "objects": [
      {"type": "plane", "material": "bumpy", "transform": {"rotate": [1, 0, 0, -90]}},
      {"type": "sphere", "material": "glass", "radius": 0.6, "transform": {"translate": [0, 0.6, 0]}},
      {"type": "sphere", "material": "mapped", "radius": 0.4, "transform": {"translate": [1, 0.4, 0]}},
      {"type": "cylinder", "material": "solid", "radius": 0.3, "transform": {"translate": [-1, 0.5, 0]}}
    ],
    "lights": [{"type": "point", "position": [0, 3, 2], "intensity": 8},
               {"type": "directional", "direction": [0, -1, -1]}]
  })";
  const Rendered r = render_json(json, {Aov::uv, Aov::jacobian, Aov::sigma, Aov::lod, Aov::normal,
                                        Aov::depth, Aov::curvature});
  for (const float v : r.frame.color.texels)
    ASSERT_TRUE(std::isfinite(v) && v >= 0);
}

/// A normal-mapped quad in the z = 0 plane facing the camera, written as glTF with the given
/// TANGENT per vertex (none: empty), u mirrored or not. The map tilts the normal towards +x
/// (red) on its left half and towards +y (green) on its right half, so a wrong tangent or a
/// wrong handedness lights it differently.
std::string normal_mapped_quad(const std::string& name, const std::vector<Vec4<double>>& tangents,
                               bool mirrored) {
  const std::string dir = ::testing::TempDir();
  Image map = make_image(8, 8, 3);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const bool left = mirrored ? x >= 4 : x < 4;  // the same half of the quad either way
      const Vec3<double> n = Vec3<double>(left ? 0.6 : 0, left ? 0 : 0.6, 0.8);
      for (int c = 0; c < 3; ++c)
        map.at(x, y, c) = float(0.5 * (n(c) + 1));
    }
  EXPECT_EQ(save_image(map, dir + "/quad-normals.png", Transfer::linear), "");
  Mesh m;
  m.positions = {Vec3<double>(-1, -1, 0), Vec3<double>(1, -1, 0), Vec3<double>(1, 1, 0),
                 Vec3<double>(-1, 1, 0)};
  m.normals.assign(4, Vec3<double>(0, 0, 1));
  const double u0 = mirrored ? 1 : 0, u1 = mirrored ? 0 : 1;
  m.uvs = {Vec2<double>(u0, 0), Vec2<double>(u1, 0), Vec2<double>(u1, 1), Vec2<double>(u0, 1)};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::string path = dir + "/" + name + ".gltf";
  EXPECT_EQ(save_gltf(m, tangents, path), "");
  return R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "width": 32, "height": 32},
    "textures": {"n": {"type": "image", "path": ")" +
         dir + R"(/quad-normals.png", "transfer": "linear"}},
    "materials": {"m": {"color": [1, 1, 1], "normal_map": "n"}},
    "objects": [{"type": "mesh", "path": ")" +
         path + R"(", "material": "m"}],
    "lights": [{"type": "directional", "direction": [-1, -0.5, -1]}]})";
}

TEST(Renderer, NormalMapsOnMeshesUseTheFilesTangentsOrMikkTSpace) {
  for (const bool mirrored : {false, true}) {
    SCOPED_TRACE(mirrored ? "mirrored u" : "plain");
    // The analytic frame of the quad: ∂p/∂u = ±x, and w · n × t = +y (= +v, up the image).
    const double s = mirrored ? -1 : 1;
    const std::vector<Vec4<double>> exact(4, Vec4<double>(s, 0, 0, s));
    const Image with_file = render_json(normal_mapped_quad("file", exact, mirrored)).frame.color;
    const Image computed = render_json(normal_mapped_quad("mikk", {}, mirrored)).frame.color;
    ASSERT_EQ(with_file.texels.size(), computed.texels.size());
    double worst = 0, spread = 0;
    for (std::size_t i = 0; i < computed.texels.size(); ++i) {
      worst = std::max(worst, double(std::abs(with_file.texels[i] - computed.texels[i])));
      spread = std::max(spread, double(std::abs(computed.texels[i] - computed.texels[0])));
    }
    EXPECT_LT(worst, 1e-5);
    EXPECT_GT(spread, 0.05);  // the two halves shade differently: the map is seen
    // The file's tangents are used: with the handedness flipped, the +y half turns to −y.
    const std::vector<Vec4<double>> flipped(4, Vec4<double>(s, 0, 0, -s));
    const Image wrong = render_json(normal_mapped_quad("flipped", flipped, mirrored)).frame.color;
    double differs = 0;
    for (std::size_t i = 0; i < wrong.texels.size(); ++i)
      differs = std::max(differs, double(std::abs(wrong.texels[i] - computed.texels[i])));
    EXPECT_GT(differs, 0.05);
  }
}

TEST(Renderer, SupersamplingAConstantImageIsExact) {
  const std::string json = R"({"camera": {"width": 24, "height": 16},
    "render": {"spp": 9, "ambient": [0.25, 0.5, 1], "background": [0.25, 0.5, 1]},
    "materials": {"m": {"color": [1, 1, 1]}},
    "objects": [{"type": "plane", "material": "m", "transform": {"rotate": [1, 0, 0, -90]}}]})";
  const Frame f = render_json(json).frame;
  for (int y = 0; y < f.color.height; ++y)
    for (int x = 0; x < f.color.width; ++x)
      ASSERT_NEAR(f.color.at(x, y, 1), 0.5f, 1e-6f);
}

TEST(Renderer, AovsAreNamedExrChannels) {
  const Rendered r = render_json(direct_scene, {Aov::jacobian, Aov::depth});
  const std::string path = (std::filesystem::temp_directory_path() / "dgtex-aovs.exr").string();
  ASSERT_EQ(save_frame(r.frame, path), "");
  auto in = OIIO::ImageInput::open(path);
  ASSERT_TRUE(in);
  const std::vector<std::string> expected = {
      "R", "G", "B", "jacobian.dudi", "jacobian.dvdi", "jacobian.dudj", "jacobian.dvdj", "Z"};
  std::vector<std::string> names = in->spec().channelnames;
  // EXR stores channels sorted by name; compare as sets.
  std::sort(names.begin(), names.end());
  std::vector<std::string> sorted = expected;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(names, sorted);
  EXPECT_EQ(save_frame(r.frame, "x.png"), "x.png: AOVs need an .exr output");
}

TEST(Renderer, BuiltInSceneSaysWhatIsMissingWithoutAssimpTestmodelsOrBlenderData) {
  SceneParse p = default_scene();
  ASSERT_TRUE(p.ok());
  for (TextureDesc& t : p.scene.textures)
    if (t.kind == TextureDesc::Kind::image) t.path = "/nonexistent/" + t.name + ".jpg";
  for (ObjectDesc& o : p.scene.objects)
    if (o.kind == ObjectDesc::Kind::mesh) o.path = "/nonexistent/spider.obj";
  ASSERT_TRUE(p.scene.environment);
  p.scene.environment->path = "/nonexistent/courtyard.exr";
  p.scene.camera.width = 64;
  p.scene.camera.height = 36;
  const WorldLoad w = World::load(p.scene);
  ASSERT_TRUE(w.ok()) << w.error;
  // Three textures replaced, a procedural sky, the spider left out.
  const std::vector<std::string>& warnings = w.world->warnings();
  ASSERT_EQ(warnings.size(), 5u);
  for (const std::size_t k : {0, 1, 2, 4})
    EXPECT_NE(warnings[k].find("assimp-testmodels"), std::string::npos) << warnings[k];
  EXPECT_NE(warnings[3].find("courtyard.exr"), std::string::npos) << warnings[3];
  EXPECT_NE(warnings[3].find("blender-data"), std::string::npos) << warnings[3];
  const Frame f = render_frame(*w.world);
  for (const float v : f.color.texels)
    ASSERT_TRUE(std::isfinite(v));
}

TEST(Renderer, CropsRenderedSeparatelyMergeIntoTheFullRenderBitForBit) {
  // A render farm's frame: four windows rendered apart (each its own render_frame with
  // RenderSettings::window), written as EXR crops, merged — equal to one full render, colour
  // and AOVs; and every malformed set of crops refused with the files named.
  SceneParse p = default_scene();
  ASSERT_TRUE(p.ok());
  p.scene.camera.width = 50;
  p.scene.camera.height = 30;
  p.scene.render.spp = 4;
  const WorldLoad w = World::load(p.scene);
  ASSERT_TRUE(w.ok()) << w.error;
  RenderSettings s;
  s.aovs = {Aov::uv, Aov::depth};
  const Frame full = render_frame(*w.world, s);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dgtex-crop-test";
  std::filesystem::create_directories(dir);
  const std::array<std::array<int, 4>, 4> windows{
      {{0, 0, 17, 11}, {17, 0, 50, 11}, {0, 11, 33, 30}, {33, 11, 50, 30}}};
  std::vector<std::string> paths;
  for (std::size_t k = 0; k < windows.size(); ++k) {
    RenderSettings part = s;
    part.threads = 1 + int(k % 2);  // and any thread count
    part.window = windows[k];
    const Frame f = crop_frame(render_frame(*w.world, part), windows[k]);
    paths.push_back((dir / ("crop" + std::to_string(k) + ".exr")).string());
    ASSERT_EQ(save_frame(f, paths.back()), "");
  }
  const ImageLoad merged = merge_crops(paths);
  ASSERT_TRUE(merged.ok()) << merged.error;
  ASSERT_EQ(merged.image.width, 50);
  ASSERT_EQ(merged.image.channels, 3 + full.aovs.channels);
  EXPECT_FALSE(merged.image.is_window());
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 50; ++x) {
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(merged.image.at(x, y, c), full.color.at(x, y, c)) << x << " " << y;
      for (int c = 0; c < full.aovs.channels; ++c) {
        // (EXR keeps channels in name order after R, G, B: matched by name.)
        const auto& names = merged.image.channel_names;
        const int m =
            int(std::find(names.begin(), names.end(), full.aovs.channel_names[c]) - names.begin());
        ASSERT_LT(m, merged.image.channels);
        const float a = merged.image.at(x, y, m), b = full.aovs.at(x, y, c);
        ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << x << " " << y << " aov " << c;
      }
    }
  // Missing a crop, a crop twice, a crop of another frame size.
  ImageLoad bad = merge_crops({paths[0], paths[1], paths[2]});
  EXPECT_NE(bad.error.find("do not cover pixel (33, 11)"), std::string::npos) << bad.error;
  bad = merge_crops({paths[0], paths[1], paths[2], paths[3], paths[1]});
  EXPECT_NE(bad.error.find("overlaps"), std::string::npos) << bad.error;
  EXPECT_NE(bad.error.find(paths[1]), std::string::npos) << bad.error;
  Frame other;
  other.color = make_image(60, 30, 3);
  const std::string odd = (dir / "other.exr").string();
  ASSERT_EQ(save_frame(crop_frame(other, {0, 0, 10, 10}), odd), "");
  bad = merge_crops({paths[0], odd});
  EXPECT_NE(bad.error.find(odd), std::string::npos) << bad.error;
  EXPECT_NE(merge_crops({}).error, "");
  EXPECT_THROW(crop_frame(full, {10, 10, 5, 20}), std::invalid_argument);
  // A crop needs an EXR: its window has nowhere to go in a PNG.
  EXPECT_NE(save_frame(crop_frame(other, {0, 0, 10, 10}), (dir / "x.png").string()), "");
}

/// 8-bit sRGB comparison: RMSE ≤ 2 levels and ≤ 1% of pixels off by more than 16 levels (a
/// different compiler or CPU may move a few silhouette or shadow-edge pixels; nothing more).
TEST(Renderer, BuiltInSceneMatchesTheGoldenImage) {
  SceneParse p = default_scene();
  ASSERT_TRUE(p.ok());
  p.scene.camera.width = 128;
  p.scene.camera.height = 72;
  const WorldLoad w = World::load(p.scene);
  ASSERT_TRUE(w.ok()) << w.error;
  ASSERT_TRUE(w.world->warnings().empty())
      << "assimp-testmodels and blender-data are needed for the golden image";
  const Frame f = render_frame(*w.world);
  const std::string golden =
      std::string(DGTEX_SOURCE_DIR) + "/tests/render/golden/default-128x72.png";
  if (std::getenv("DGTEX_UPDATE_GOLDEN")) {
    ASSERT_EQ(save_frame(f, golden), "");
    GTEST_SKIP() << "rewrote " << golden;
  }
  const ImageLoad g = load_image(golden, Transfer::linear);  // compare the stored 8-bit values
  ASSERT_TRUE(g.ok()) << g.error;
  ASSERT_EQ(g.image.width, 128);
  ASSERT_EQ(g.image.channels, 3);
  double se = 0;
  int far = 0;
  for (std::size_t k = 0; k < f.color.texels.size(); k += 3) {
    double worst = 0;
    for (int c = 0; c < 3; ++c) {
      const double ours =
          std::round(255 * linear_to_srgb(std::clamp(f.color.texels[k + c], 0.0f, 1.0f)));
      const double d = ours - std::round(255 * g.image.texels[k + c]);
      se += d * d;
      worst = std::max(worst, std::abs(d));
    }
    far += worst > 16;
  }
  const double rmse = std::sqrt(se / double(f.color.texels.size()));
  EXPECT_LE(rmse, 2.0);
  EXPECT_LE(far, 128 * 72 / 100);
}

TEST(Renderer, RadianceThatOverflowsFloatIsRefusedNotWritten) {
  // Within the format's ranges (colours ≤ 10⁹, 64 bounces), two facing mirrors multiply a
  // bright sphere's radiance past float: render_scene (the CLI's and Python's path) says so.
  SceneParse p = parse_scene(R"({"camera": {"eye": [0, 0, 0.5], "target": [0, 0.3, -1],
      "width": 32, "height": 18}, "render": {"max_depth": 64, "ambient": [1e9, 1e9, 1e9]},
      "materials": {"m": {"type": "mirror", "color": [1e9, 1e9, 1e9]},
                    "d": {"color": [1e9, 1e9, 1e9]}},
      "objects": [{"type": "plane", "material": "m", "transform": {"translate": [0, 0, -1]}},
                  {"type": "plane", "material": "m", "transform": {"translate": [0, 0, 1]}},
                  {"type": "sphere", "material": "d", "radius": 0.2,
                   "transform": {"translate": [0, 0.5, 0]}}]})",
                             "m.json");
  ASSERT_TRUE(p.ok()) << p.error;
  const SceneRender r = render_scene(p.scene, {}, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind("m.json: the radiance of ", 0), 0u) << r.error;
  EXPECT_NE(r.error.find("overflowed float"), std::string::npos) << r.error;
  EXPECT_TRUE(r.frame.color.texels.empty());
  // At ordinary colours the same scene renders.
  p.scene.materials[0].color = Color(0.9, 0.9, 0.9);
  p.scene.materials[1].color = Color(0.8, 0.8, 0.8);
  p.scene.render.ambient = Color(1, 1, 1);
  EXPECT_TRUE(render_scene(p.scene, {}, {}).ok());
}

TEST(Renderer, ARenderOverTheMemoryBudgetIsRefusedBeforeItStarts) {
  SceneParse p = parse_scene(R"({"camera": {"width": 16384, "height": 16384},
      "textures": {"t": {"type": "checker", "resolution": 16384}},
      "materials": {"m": {"texture": "t"}}, "objects": [{"type": "sphere", "material": "m"}]})",
                             "big.json");
  ASSERT_TRUE(p.ok()) << p.error;
  RenderSettings all;
  for (const auto& a : kAovNames)
    all.aovs.push_back(a.value);
  const MemoryEstimate m = estimate_memory(p.scene, all);
  // Colour and every AOV channel, twice (the frame and save_frame's interleaved copy).
  std::size_t channels = 3;
  for (const Aov a : all.aovs)
    channels += aov_channels(a).size();
  EXPECT_EQ(m.frame_bytes, 2 * std::size_t(16384) * 16384 * channels * 4);
  EXPECT_EQ(m.procedural_bytes, std::size_t(16384) * 16384 * 3 * 4 * 4 / 3);
  // ~50 GiB, against a budget of 4 GiB whatever this machine has.
  ::setenv("DGTEX_MEMORY_BUDGET_MB", "4096", 1);
  EXPECT_EQ(memory_budget_bytes(), std::size_t(4096) << 20);
  const SceneRender r = render_scene(p.scene, {}, all);
  ::unsetenv("DGTEX_MEMORY_BUDGET_MB");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.rfind("big.json: the render would need ", 0), 0u) << r.error;
  EXPECT_NE(r.error.find("over the budget of"), std::string::npos) << r.error;
  // An ordinary frame is far below it, and the frame part is twice what a render allocates.
  p.scene.camera.width = 64, p.scene.camera.height = 36;
  p.scene.textures[0].resolution = 64;
  const SceneRender small = render_scene(p.scene, {}, all);
  ASSERT_TRUE(small.ok()) << small.error;
  EXPECT_EQ(estimate_memory(p.scene, all).frame_bytes,
            2 * (small.frame.color.texels.size() + small.frame.aovs.texels.size()) * sizeof(float));
}

/// A glTF quad z = 0 over [−1, 1]², (s, t) = ((x + 1)/2, (1 − y)/2), its material's base colour
/// a checker PNG, with `transform` as its KHR_texture_transform (empty: none).
std::string write_gltf_quad(const std::string& name, const std::string& transform) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "dgtex-gltf-quad";
  std::filesystem::create_directories(dir);
  Image checker = make_image(16, 16, 3);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c)
        checker.at(x, y, c) = ((x / 4 + y / 4) % 2) ? 0.9f : 0.1f;
  EXPECT_EQ(save_image(checker, (dir / "checker.png").string()), "");
  const float pos[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const float nor[] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const float st[] = {0, 1, 1, 1, 1, 0, 0, 0};
  const std::uint16_t idx[] = {0, 1, 2, 0, 2, 3};
  std::ofstream bin(dir / (name + ".bin"), std::ios::binary);
  bin.write(reinterpret_cast<const char*>(pos), sizeof pos);
  bin.write(reinterpret_cast<const char*>(nor), sizeof nor);
  bin.write(reinterpret_cast<const char*>(st), sizeof st);
  bin.write(reinterpret_cast<const char*>(idx), sizeof idx);
  bin.close();
  const std::string ext =
      transform.empty() ? "" : R"(, "extensions": {"KHR_texture_transform": )" + transform + "}";
  std::ofstream(dir / (name + ".gltf")) << R"({"asset": {"version": "2.0"},
    "extensionsUsed": ["KHR_texture_transform"],
    "buffers": [{"uri": ")" + name + R"(.bin", "byteLength": 140}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                    {"buffer": 0, "byteOffset": 48, "byteLength": 48},
                    {"buffer": 0, "byteOffset": 96, "byteLength": 32},
                    {"buffer": 0, "byteOffset": 128, "byteLength": 12}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
       "min": [-1, -1, 0], "max": [1, 1, 0]},
      {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
      {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
      {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}],
    "images": [{"uri": "checker.png"}], "textures": [{"source": 0}],
    "materials": [{"name": "quad", "pbrMetallicRoughness":
                   {"baseColorTexture": {"index": 0)" +
                                               ext + R"(}}}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                "indices": 3, "material": 0}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})";
  return (dir / (name + ".gltf")).string();
}

TEST(Renderer, GltfTextureTransformMovesUvAndTheJacobianAsTheSpecificationSays) {
  // KHR_texture_transform on glTF's (s, t), t down: (s′, t′) = offset + R·(scale ⊙ (s, t)), with
  // the specification's shader R = mat3(cos, −sin, 0, sin, cos, 0, …) (columns), i.e.
  // R·(x, y) = (x cos + y sin, −x sin + y cos). Checked per pixel on the uv AOV of the same quad
  // without the transform, converted to dgtex's v = 1 − t here, independently of the loader;
  // and the transformed J against finite differences of the transformed uv.
  const double r = 0.3, o[2] = {-0.2, -0.1}, sc[2] = {1.5, 0.75};
  const std::string plain = write_gltf_quad("plain", "");
  const std::string moved = write_gltf_quad(
      "moved", R"({"offset": [-0.2, -0.1], "rotation": 0.3, "scale": [1.5, 0.75]})");
  const auto scene = [](const std::string& path) {
    return R"({"camera": {"eye": [0.3, -0.2, 3], "target": [0, 0, 0], "fov_y": 40,
        "width": 64, "height": 64}, "materials": {"m": {"color": [1, 1, 1]}},
        "objects": [{"type": "mesh", "path": ")" +
           path + R"(", "material": "m", "file_materials": true}]})";
  };
  const Rendered a = render_json(scene(plain), {Aov::uv, Aov::jacobian});
  const Rendered b = render_json(scene(moved), {Aov::uv, Aov::jacobian});
  int compared = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      const double u = a.frame.aovs.at(x, y, 0), v = a.frame.aovs.at(x, y, 1);
      if (!std::isfinite(u)) continue;
      const double s = u, t = 1 - v;
      const double sx = sc[0] * s, ty = sc[1] * t;
      const double s2 = o[0] + sx * std::cos(r) + ty * std::sin(r);
      const double t2 = o[1] - sx * std::sin(r) + ty * std::cos(r);
      // The AOV holds (u, v) reduced into one period (the texture repeats): up to whole units.
      const double du = b.frame.aovs.at(x, y, 0) - s2, dv = b.frame.aovs.at(x, y, 1) - (1 - t2);
      EXPECT_NEAR(du, std::round(du), 2e-6) << x << "," << y;
      EXPECT_NEAR(dv, std::round(dv), 2e-6) << x << "," << y;
      ++compared;
    }
  EXPECT_GT(compared, 1000);
  const FdStats fd = jacobian_vs_finite_differences(b.frame);
  EXPECT_GT(fd.pixels, 1000);
  EXPECT_LT(fd.median, 1e-3);
  EXPECT_LT(fd.p95, 5e-3);
}

TEST(Renderer, AMalformedGltfTextureTransformIsAnErrorNamingTheFileAndMaterial) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"offset": "x"})", "KHR_texture_transform: offset and scale must be two numbers"},
      {R"({"scale": [1, 2, 3]})", "KHR_texture_transform: offset and scale must be two numbers"},
      {R"({"rotation": [0.3]})", "KHR_texture_transform.rotation: not a number"},
  };
  int k = 0;
  for (const auto& [transform, message] : cases) {
    const std::string path = write_gltf_quad("bad" + std::to_string(k++), transform);
    EXPECT_EQ(load_mesh(path).error, path + ": material 0: " + message) << transform;
  }
  // A number beyond double never reaches the transform: the JSON itself is refused.
  const std::string huge = write_gltf_quad("huge", R"({"offset": [0, 1e400]})");
  EXPECT_EQ(load_mesh(huge).error, huge + ": malformed JSON");
}

}  // namespace
}  // namespace dgtex::render
