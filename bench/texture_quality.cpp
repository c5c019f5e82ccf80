// dgtex_texture_quality: the published filter-quality table. For each scene (512², library-only
// geometry), every dgtex filter and OpenImageIO's TextureSystem — fed the same (s, t) and
// derivatives from the same Jacobians — are compared with the exact pixel integral: the box
// pixel filter over the bilinearly reconstructed full-resolution texture, by stratified
// supersampling of the exact ray–surface mapping (N×N per pixel, cached as EXR).
// The "dgtex TextureSystem" rows read the very .tx file OIIO reads (maketx's box-filtered levels,
// as stored) through dgtex's tile cache and its OIIO-shaped call, default filter and EWA.
// Output: a markdown table (PSNR over all surface pixels, and over the strongly minified
// pixels, σ₁ > 4 texels, where aliasing lives) and error images.
//
// usage: dgtex_texture_quality [output-dir] [supersamples-per-axis]
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/texture.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "dgtex/footprint/footprint.hpp"
#include "dgtex/shading/texture_system.hpp"
#include "dgtex/texture/texture.hpp"
#include "texture_scenes.hpp"

using namespace dgtex;

namespace {

using Pixels = std::vector<Eigen::Array3f>;

/// The pixel filter of the ground truth: the box over the pixel, or a Gaussian with the box's
/// variance (σ = 1/√12 px, EWA's default), truncated at 3σ.
enum class PixelFilter { box, gaussian };

Pixels ground_truth(const bench::Scene& scene, const Texture& tex, int n, PixelFilter filter,
                    const std::string& cache) {
  Pixels out(std::size_t(scene.width) * scene.height, Eigen::Array3f::Zero());
  if (std::filesystem::exists(cache)) {
    const ImageLoad l = load_image(cache, Transfer::linear);
    if (l.ok() && l.image.width == scene.width && l.image.height == scene.height) {
      for (std::size_t p = 0; p < out.size(); ++p)
        for (int c = 0; c < 3; ++c)
          out[p](c) = l.image.texels[p * 3 + c];
      return out;
    }
  }
  auto rows = [&](int r0, int r1) {
    for (int row = r0; row < r1; ++row)
      for (int col = 0; col < scene.width; ++col) {
        Eigen::Array3f acc = Eigen::Array3f::Zero();
        double total = 0;
        // Box: n×n strata over the pixel. Gaussian: n×n strata over ±0.87 px (3σ) around the
        // centre, weighted.
        const double sigma = 1 / std::sqrt(12.0),
                     half = filter == PixelFilter::box ? 0.5 : 3 * sigma;
        for (int a = 0; a < n; ++a)
          for (int b = 0; b < n; ++b) {
            const double dx = -half + 2 * half * (b + 0.5) / n,
                         dy = -half + 2 * half * (a + 0.5) / n;
            const double w = filter == PixelFilter::box
                                 ? 1.0
                                 : std::exp(-(dx * dx + dy * dy) / (2 * sigma * sigma));
            total += w;
            if (const auto uv = scene.uv_at(Vec2<double>(col + 0.5 + dx, row + 0.5 + dy)))
              acc += float(w) * tex.bilinear(0, float((*uv)(0)), float((*uv)(1))).head<3>();
          }
        out[std::size_t(row) * scene.width + col] = acc / float(total);
      }
  };
  const int threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back(rows, scene.height * t / threads, scene.height * (t + 1) / threads);
  for (auto& t : pool)
    t.join();
  Image im = make_image(scene.width, scene.height, 3);
  for (std::size_t p = 0; p < out.size(); ++p)
    for (int c = 0; c < 3; ++c)
      im.texels[p * 3 + c] = out[p](c);
  save_image(im, cache);
  return out;
}

struct Score {
  double psnr_all, psnr_far;
};

Score score(const Pixels& img, const Pixels& truth, const std::vector<bench::Lookup>& lookups,
            const std::vector<bool>& far) {
  double se = 0, se_far = 0;
  std::size_t n = 0, n_far = 0;
  for (std::size_t k = 0; k < lookups.size(); ++k) {
    const auto p = std::size_t(lookups[k].pixel);
    const double e = (img[p] - truth[p]).square().sum() / 3;
    se += e, ++n;
    if (far[k]) se_far += e, ++n_far;
  }
  auto psnr = [](double mse) { return mse > 0 ? 10 * std::log10(1 / mse) : 99.0; };
  return {psnr(se / n), n_far ? psnr(se_far / n_far) : 0.0};
}

void save_error(const Pixels& img, const Pixels& truth, const bench::Scene& s,
                const std::string& path) {
  Image im = make_image(s.width, s.height, 3);
  for (std::size_t p = 0; p < img.size(); ++p)
    for (int c = 0; c < 3; ++c)
      im.texels[p * 3 + c] = std::min(1.0f, 4 * std::abs(img[p](c) - truth[p](c)));
  save_image(im, path);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "texture-quality";
  const int n = argc > 2 ? std::atoi(argv[2]) : 32;
  std::filesystem::create_directories(dir);
  OIIO::TextureSystem* ts = OIIO::TextureSystem::create(false);
  ts->attribute("autotile", 0);
  dgtex::TextureSystem* dts = dgtex::TextureSystem::create();

  std::printf(
      "| scene | filter | box truth: PSNR (dB) | box, σ₁ > 4 texels | Gaussian truth: PSNR | "
      "Gaussian, σ₁ > 4 texels |\n|---|---|---:|---:|---:|---:|\n");
  for (const std::string name : {"checker-plane", "grid-plane", "checker-sphere", "earth-sphere"}) {
    if (name == "earth-sphere" && !std::filesystem::exists(bench::kEarthSpherical)) {
      std::fprintf(stderr, "skipping earth-sphere: %s is missing (Debian: assimp-testmodels)\n",
                   bench::kEarthSpherical);
      continue;
    }
    const bench::Scene scene = bench::make_scene(name);
    const Texture tex(scene.texture, Wrap::repeat);
    const auto lookups = scene.lookups();
    const std::string stem = dir + "/" + name + "-truth-" + std::to_string(n);
    const Pixels truth = ground_truth(scene, tex, n, PixelFilter::box, stem + "-box.exr");
    const Pixels gauss = ground_truth(scene, tex, n, PixelFilter::gaussian, stem + "-gaussian.exr");
    std::vector<bool> far(lookups.size());
    for (std::size_t k = 0; k < lookups.size(); ++k)
      far[k] = lookups[k].j.valid() &&
               sigma1(jacobian_in_texels(lookups[k].j.duv_dij, tex.level(0).width,
                                         tex.level(0).height)) > 4;

    struct Config {
      std::string label;
      FilterOptions options;
    };
    std::vector<Config> configs;
    auto add = [&](std::string label, Filter f, Norm norm = Norm::sigma1) {
      FilterOptions o;
      o.filter = f;
      o.norm = norm;
      configs.push_back({std::move(label), o});
    };
    add("dgtex nearest", Filter::nearest);
    add("dgtex bilinear", Filter::bilinear);
    add("dgtex trilinear σ₁", Filter::trilinear, Norm::sigma1);
    add("dgtex trilinear Heckbert", Filter::trilinear, Norm::heckbert);
    add("dgtex trilinear L1", Filter::trilinear, Norm::l1);
    add("dgtex trilinear L∞", Filter::trilinear, Norm::linf);
    add("dgtex trilinear √|det|", Filter::trilinear, Norm::sqrt_area);
    add("dgtex anisotropic", Filter::anisotropic);
    add("dgtex SAT", Filter::sat);
    add("dgtex EWA", Filter::ewa);
    add("dgtex EWA, minor σ ½ texel", Filter::ewa);
    configs.back().options.ewa_minor_texels = 0.5f;
    add("dgtex EWA, 2σ cutoff", Filter::ewa);
    configs.back().options.ewa_cutoff = 2;
    add("dgtex EWA, 2σ cutoff, minor σ ½ texel", Filter::ewa);  // the speed knobs together
    configs.back().options.ewa_cutoff = 2;
    configs.back().options.ewa_minor_texels = 0.5f;
    add("dgtex EWA, FilterOptions::fast_ewa() (2σ, minor σ ½ texel, anisotropy ≤ 8)", Filter::ewa);
    configs.back().options = FilterOptions::fast_ewa();
    add("dgtex EWA, anisotropy ≤ 8", Filter::ewa);
    configs.back().options.max_anisotropy = 8;

    for (const Config& c : configs) {
      Pixels img(truth.size(), Eigen::Array3f::Zero());
      for (const auto& l : lookups)
        img[std::size_t(l.pixel)] = tex.sample(l.uv, l.j, c.options).value.head<3>();
      const Score s = score(img, truth, lookups, far), sg = score(img, gauss, lookups, far);
      std::printf("| %s | %s | %.2f | %.2f | %.2f | %.2f |\n", name.c_str(), c.label.c_str(),
                  s.psnr_all, s.psnr_far, sg.psnr_all, sg.psnr_far);
      // The error images of the defaults only (the EWA variants wrote over EWA's before).
      if (c.label == "dgtex EWA" || c.label == "dgtex bilinear")
        save_error(img, truth, scene,
                   dir + "/" + name + "-error-" +
                       (c.options.filter == Filter::ewa ? "ewa" : "bilinear") + ".png");
    }

    // OpenImageIO: the same texture as a tiled, MIP-mapped float file.
    OIIO::ImageBuf buf(
        OIIO::ImageSpec(scene.texture.width, scene.texture.height, 3, OIIO::TypeDesc::FLOAT),
        const_cast<float*>(scene.texture.texels.data()));
    OIIO::ImageSpec config;
    config.tile_width = config.tile_height = 64;
    config.attribute("maketx:filtername", "box");
    const std::string tx = dir + "/" + name + ".exr";
    if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, buf, tx, config)) {
      std::fprintf(stderr, "make_texture failed: %s\n", OIIO::geterror().c_str());
      return 1;
    }
    const OIIO::ustring file(tx);
    struct OiioConfig {
      const char* label;
      OIIO::TextureOpt::MipMode mip;
      OIIO::TextureOpt::InterpMode interp;
    };
    for (const OiioConfig oc :
         {OiioConfig{"OIIO trilinear", OIIO::TextureOpt::MipModeTrilinear,
                     OIIO::TextureOpt::InterpBilinear},
          OiioConfig{"OIIO aniso, bilinear", OIIO::TextureOpt::MipModeAniso,
                     OIIO::TextureOpt::InterpBilinear},
          OiioConfig{"OIIO aniso, default interp", OIIO::TextureOpt::MipModeAniso,
                     OIIO::TextureOpt::InterpSmartBicubic}}) {
      OIIO::TextureOpt opt;
      opt.mipmode = oc.mip;
      opt.interpmode = oc.interp;
      opt.swrap = opt.twrap = OIIO::TextureOpt::WrapPeriodic;
      Pixels img(truth.size(), Eigen::Array3f::Zero());
      for (const auto& l : lookups) {
        float rgb[3];
        const Mat2<float>& j = l.j.duv_dij;
        // OIIO's t runs down the image: t = 1 − v, ∂t = −∂v.
        ts->texture(file, opt, l.uv(0), 1 - l.uv(1), j(0, 0), -j(0, 1), j(1, 0), -j(1, 1), 3, rgb);
        img[std::size_t(l.pixel)] = Eigen::Array3f(rgb[0], rgb[1], rgb[2]);
      }
      const Score s = score(img, truth, lookups, far), sg = score(img, gauss, lookups, far);
      std::printf("| %s | %s | %.2f | %.2f | %.2f | %.2f |\n", name.c_str(), oc.label, s.psnr_all,
                  s.psnr_far, sg.psnr_all, sg.psnr_far);
      if (oc.mip == OIIO::TextureOpt::MipModeAniso &&
          oc.interp == OIIO::TextureOpt::InterpSmartBicubic)
        save_error(img, truth, scene, dir + "/" + name + "-error-oiio-aniso.png");
    }
    // dgtex's TextureSystem on the same .tx, through its tile cache.
    for (const auto& [label, filter] :
         {std::pair{"dgtex TextureSystem, .tx, default (anisotropic)", Filter::anisotropic},
          std::pair{"dgtex TextureSystem, .tx, trilinear", Filter::trilinear},
          std::pair{"dgtex TextureSystem, .tx, EWA", Filter::ewa}}) {
      TextureOpt opt;
      opt.filter = filter;
      opt.anisotropic = 16;
      opt.swrap = opt.twrap = TextureOpt::Wrap::periodic;
      Pixels img(truth.size(), Eigen::Array3f::Zero());
      for (const auto& l : lookups) {
        float rgb[3];
        const Mat2<float>& j = l.j.duv_dij;
        dts->texture(tx, opt, l.uv(0), 1 - l.uv(1), j(0, 0), -j(0, 1), j(1, 0), -j(1, 1), 3, rgb);
        img[std::size_t(l.pixel)] = Eigen::Array3f(rgb[0], rgb[1], rgb[2]);
      }
      const Score s = score(img, truth, lookups, far), sg = score(img, gauss, lookups, far);
      std::printf("| %s | %s | %.2f | %.2f | %.2f | %.2f |\n", name.c_str(), label, s.psnr_all,
                  s.psnr_far, sg.psnr_all, sg.psnr_far);
    }
  }
  OIIO::TextureSystem::destroy(ts);
  dgtex::TextureSystem::destroy(dts);
  return 0;
}
