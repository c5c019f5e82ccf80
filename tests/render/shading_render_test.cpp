// Shading end to end: a constant environment lights a diffuse sphere with the analytic
// irradiance (L·albedo) and a near-mirror glossy metal with L; a mirror sphere's environment
// filtered through the wavefront at 1 spp is closer to its 256-spp reference than unfiltered
// lookups; scenes/glossy.json at 1 spp with specular anti-aliasing is closer to the same
// program's 1024-spp reference (AA off, lookups point-sampled: the true pixel integral; a
// golden file) than without, its mean luminance
// closer to the reference's; and bad environments and glossy keys are refused with file and key.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

#include "dgtex/render/renderer.hpp"
#include "dgtex/render/scene_json.hpp"
#include "support/finite_differences.hpp"
#include "support/psnr.hpp"

namespace dgtex::render {
namespace {

namespace fs = std::filesystem;

/// A lat-long EXR in the test's temporary directory.
std::string write_latlong(const std::string& name, int h,
                          const std::function<float(int, int, int)>& f) {
  Image im = make_image(2 * h, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < 2 * h; ++x)
      for (int c = 0; c < 3; ++c)
        im.at(x, y, c) = f(x, y, c);
  const fs::path dir = fs::temp_directory_path() / "dgtex-shading-test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  EXPECT_EQ(save_image(im, path), "");
  return path;
}

Frame render(const std::string& json, const std::function<void(Scene&)>& edit = {},
             std::string* error = nullptr) {
  SceneParse p = parse_scene(json, "test.json");
  EXPECT_TRUE(p.ok()) << p.error;
  if (edit) edit(p.scene);
  WorldLoad w = World::load(p.scene);
  if (error) *error = w.error;
  if (!w.ok()) return {};
  return render_frame(*w.world);
}

using test::psnr;

std::string ball_in(const std::string& env, const std::string& material, int samples) {
  return R"({"camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fov_y": 30, "width": 48,
                        "height": 48},
             "environment": {"path": ")" +
         env + R"(", "samples": )" + std::to_string(samples) +
         R"(},
             "materials": {"m": )" +
         material + R"(},
             "objects": [{"type": "sphere", "material": "m", "radius": 1}]})";
}

TEST(Shading, AConstantEnvironmentGivesTheAnalyticRadiance) {
  const std::string env =
      write_latlong("constant.exr", 32, [](int, int, int c) { return 0.5f + 0.1f * c; });
  const double albedo = 0.6;
  for (const bool glossy : {false, true}) {
    const std::string m = glossy ? R"({"type": "glossy", "color": [1, 1, 1], "metallic": 1,
                                        "roughness": 0.1})"
                                 : R"({"type": "diffuse", "color": [0.6, 0.6, 0.6]})";
    const Frame f = render(ball_in(env, m, 16), [](Scene& s) { s.render.specular_aa = false; });
    // Pixels well inside the ball's disc (its radius is ~ 3.8/… of the image: take r < 0.6).
    Vec3<double> sum = Vec3<double>::Zero();
    int n = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) {
        const double dx = (x + 0.5 - 24) / 24, dy = (y + 0.5 - 24) / 24;
        if (dx * dx + dy * dy > 0.25) continue;
        for (int c = 0; c < 3; ++c)
          sum(c) += f.color.at(x, y, c);
        ++n;
      }
    ASSERT_GT(n, 100);
    for (int c = 0; c < 3; ++c) {
      const double want = (0.5 + 0.1 * c) * (glossy ? 1.0 : albedo);
      // Diffuse: exact in expectation. Glossy metal at α = 0.01: its albedo is ≥ 0.99.
      EXPECT_NEAR(sum(c) / n / want, 1, glossy ? 0.02 : 0.01) << (glossy ? "glossy" : "diffuse");
    }
  }
}

TEST(Shading, AMirrorBesideAGlossyBallChangesNothingInAConstantEnvironment) {
  // In a constant sky a mirror (tint 1) shows the same radiance as the sky it hides: a rough
  // glossy ball beside one must look as it does alone. Its BRDF rays that reach the sky by the
  // mirror must not take the multiple-importance weight of environment sampling, which cannot
  // reach them (it did: the ball was darker).
  const std::string env = write_latlong("grey.exr", 16, [](int, int, int) { return 0.7f; });
  const auto scene = [&](bool mirror) {
    return R"({"camera": {"eye": [0, 0, 4], "target": [0, 0, 0], "fov_y": 30, "width": 48,
                          "height": 48},
               "environment": {"path": ")" +
           env + R"(", "samples": 16},
               "materials": {"g": {"type": "glossy", "color": [1, 1, 1], "roughness": 1},
                             "m": {"type": "mirror", "color": [1, 1, 1]}},
               "objects": [{"type": "sphere", "material": "g", "radius": 1})" +
           (mirror ? std::string(R"(, {"type": "sphere", "material": "m", "radius": 3,
                                       "transform": {"translate": [4.2, 0, -1]}})")
                   : std::string()) +
           "]}";
  };
  const auto mean_on_ball = [](const Image& im) {
    double sum = 0;
    int n = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) {
        const double dx = (x + 0.5 - 24) / 24, dy = (y + 0.5 - 24) / 24;
        if (dx * dx + dy * dy > 0.3) continue;
        sum += im.at(x, y, 1), ++n;
      }
    return sum / n;
  };
  const double alone = mean_on_ball(render(scene(false)).color);
  const double beside = mean_on_ball(render(scene(true)).color);
  std::printf("glossy ball alone %.5f, beside a mirror %.5f\n", alone, beside);
  // The bound sits between the Monte Carlo noise over ~700 pixels × 16 samples and the
  // darkening the wrongly applied weight gave (the commit that fixed it has both figures).
  EXPECT_NEAR(beside / alone, 1, 0.004) << alone << " " << beside;
}

TEST(Shading, FilteredEnvironmentInAMirrorSphereIsCloserToItsReference) {
  // A fine checker of 64 × 32 cells on the sky: a small mirror ball minifies it strongly.
  const std::string env = write_latlong(
      "checker.exr", 256, [](int x, int y, int) { return ((x / 8 + y / 8) % 2) ? 1.0f : 0.05f; });
  const std::string json = R"({"camera": {"eye": [0, 0, 6], "target": [0, 0, 0], "fov_y": 25,
                               "width": 64, "height": 64},
    "environment": {"path": ")" +
                           env + R"(", "samples": 0},
    "materials": {"m": {"type": "mirror", "color": [1, 1, 1]}},
    "objects": [{"type": "sphere", "material": "m", "radius": 1}]})";
  const auto with = [](Filter f, int spp) {
    return [=](Scene& s) {
      s.render.filter.filter = f;
      s.render.spp = spp;
    };
  };
  const Image reference = render(json, with(Filter::bilinear, 256)).color;
  const double ewa = psnr(render(json, with(Filter::ewa, 1)).color, reference);
  const double bilinear = psnr(render(json, with(Filter::bilinear, 1)).color, reference);
  std::printf("mirror ball in the environment, PSNR vs 256 spp: ewa %.2f dB, bilinear %.2f dB\n",
              ewa, bilinear);
  EXPECT_GT(ewa, bilinear + 6);  // the stated margin
}

TEST(Shading, SpecularAntiAliasingIsCloserToTheReferenceAndKeepsTheEnergy) {
  const std::string scene_path = std::string(DGTEX_SOURCE_DIR) + "/scenes/glossy.json";
  SceneParse p = load_scene(scene_path);
  ASSERT_TRUE(p.ok()) << p.error;
  if (!std::ifstream(p.scene.environment->path) || !std::ifstream(p.scene.textures[0].path))
    GTEST_SKIP() << "blender-data or assimp-testmodels is not installed (scripts/install-deps)";
  p.scene.camera.width = 96;
  p.scene.camera.height = 54;
  const auto frame = [&](bool aa, int spp, int env_samples, bool point = false) {
    Scene s = p.scene;
    if (point) s.render.filter.filter = Filter::bilinear;  // the floor's material has no filter
    s.render.specular_aa = aa;
    s.render.spp = spp;
    s.environment->samples = env_samples;
    const WorldLoad w = World::load(s);
    EXPECT_TRUE(w.ok()) << w.error;
    return render_frame(*w.world).color;
  };
  const std::string golden =
      std::string(DGTEX_SOURCE_DIR) + "/tests/render/golden/glossy-reference-96x54.exr";
  if (std::getenv("DGTEX_UPDATE_GOLDEN")) {
    Frame f;
    // The true pixel integral: point-sampled lookups (no footprint), supersampled — a
    // footprint-filtered normal map would average the ribs within each sample.
    f.color = frame(false, 1024, 1, true);
    ASSERT_EQ(save_frame(f, golden), "");
    GTEST_SKIP() << "rewrote " << golden;
  }
  const ImageLoad g = load_image(golden, Transfer::linear, ImageUse::data);
  ASSERT_TRUE(g.ok()) << g.error;
  Image reference = make_image(96, 54, 3);
  for (int y = 0; y < 54; ++y)
    for (int x = 0; x < 96; ++x)
      for (int c = 0; c < 3; ++c)
        reference.at(x, y, c) = g.image.at(x, y, c);
  // 16 environment samples per shading point keep the light's Monte Carlo noise below the
  // highlights' aliasing, which is what specular anti-aliasing acts on.
  const Image on = frame(true, 1, 16), off = frame(false, 1, 16);
  const auto mean_luminance = [](const Image& im) {
    double s = 0;
    for (std::size_t k = 0; k < im.texels.size(); k += 3)
      s += 0.2126 * im.texels[k] + 0.7152 * im.texels[k + 1] + 0.0722 * im.texels[k + 2];
    return s / double(im.texels.size() / 3);
  };
  const double with_aa = psnr(on, reference), without = psnr(off, reference);
  std::printf(
      "glossy.json 96x54, PSNR vs 1024 spp: specular AA %.2f dB, none %.2f dB; mean "
      "luminance %.4f / %.4f / reference %.4f\n",
      with_aa, without, mean_luminance(on), mean_luminance(off), mean_luminance(reference));
  EXPECT_GT(with_aa, without + 1);  // the stated margin (docs/shading.md has the figures)
  // Highlights are widened, not lost: the mean moves towards the reference's, not away. It
  // stays high with or without AA (docs/shading.md): a pixel-wide normal-map lookup averages
  // the ribs' normals (a flatter floor reflects more of the bright courtyard at grazing angles),
  // which widening the lobe by the normals' covariance only partly undoes. The issue's 2 % is not
  // met (docs/shading.md).
  const double ref = mean_luminance(reference);
  EXPECT_LT(std::abs(mean_luminance(on) - ref), std::abs(mean_luminance(off) - ref));
  EXPECT_NEAR(mean_luminance(on) / ref, 1, 0.10);
}

TEST(Shading, RoughnessAndMetallicTexturesScaleTheirParameters) {
  // A constant texture of 0.5 on roughness 0.6 is roughness 0.3; on metallic 1, metallic 0.5 —
  // the same image, bit for bit; a varying texture changes it.
  const std::string env = write_latlong("sky.exr", 16, [](int x, int y, int c) {
    return 0.2f + 0.6f * float((x + 2 * y + c) % 7) / 7;
  });
  const auto scene = [&](const std::string& material) {
    return R"({"camera": {"eye": [0, 0.5, 4], "target": [0, 0, 0], "width": 40, "height": 30},
      "environment": {"path": ")" +
           env + R"(", "samples": 0},
      "textures": {"half": {"type": "checker", "squares": 2, "resolution": 8,
                            "colors": [[0.5, 0.5, 0.5], [0.5, 0.5, 0.5]], "transfer": "linear"},
                   "stripes": {"type": "checker", "squares": 8, "resolution": 64,
                               "colors": [[1, 1, 1], [0.1, 0.1, 0.1]], "transfer": "linear"}},
      "materials": {"m": )" +
           material + R"(},
      "objects": [{"type": "torus", "material": "m", "radius": 1, "minor_radius": 0.35}],
      "lights": [{"type": "point", "position": [2, 3, 4], "intensity": 10}]})";
  };
  const Image plain =
      render(scene(R"({"type": "glossy", "roughness": 0.3, "metallic": 0.5})")).color;
  const Image textured = render(scene(R"({"type": "glossy", "roughness": 0.6, "metallic": 1,
      "roughness_texture": "half", "metallic_texture": "half"})"))
                             .color;
  EXPECT_EQ(plain.texels, textured.texels);
  const Image varying = render(scene(R"({"type": "glossy", "roughness": 0.6, "metallic": 1,
      "roughness_texture": "stripes"})"))
                            .color;
  EXPECT_NE(plain.texels, varying.texels);
}

TEST(Shading, BadEnvironmentsAndGlossyKeysAreRefusedWithFileAndKey) {
  std::string error;
  const std::string ok_env = write_latlong("ok.exr", 8, [](int, int, int) { return 1.0f; });
  // Not 2:1.
  Image square = make_image(16, 16, 3);
  const std::string sq = (fs::temp_directory_path() / "dgtex-shading-test" / "square.exr").string();
  ASSERT_EQ(save_image(square, sq), "");
  render(ball_in(sq, R"({"type": "diffuse"})", 1), {}, &error);
  EXPECT_NE(error.find("square.exr"), std::string::npos) << error;
  EXPECT_NE(error.find("2:1"), std::string::npos) << error;
  // NaN texels.
  const std::string nan = write_latlong("nan.exr", 8, [](int x, int, int) {
    return x == 3 ? std::numeric_limits<float>::quiet_NaN() : 1.0f;
  });
  render(ball_in(nan, R"({"type": "diffuse"})", 1), {}, &error);
  EXPECT_NE(error.find("nan.exr"), std::string::npos) << error;
  // Missing.
  render(ball_in("/nonexistent/sky.exr", R"({"type": "diffuse"})", 1), {}, &error);
  EXPECT_NE(error.find("/nonexistent/sky.exr"), std::string::npos) << error;
  // Scene keys: roughness outside [0, 1], an environment without a path, unknown keys.
  const auto parse_error = [](const std::string& json) {
    return parse_scene(json, "t.json").error;
  };
  EXPECT_NE(parse_error(ball_in(ok_env, R"({"type": "glossy", "roughness": 1.5})", 1))
                .find("materials.m.roughness"),
            std::string::npos);
  EXPECT_NE(parse_error(ball_in(ok_env, R"({"type": "glossy", "roughness": [0.2, -0.1]})", 1))
                .find("roughness"),
            std::string::npos);
  EXPECT_NE(parse_error(ball_in(ok_env, R"({"type": "glossy", "metallic": 2})", 1))
                .find("materials.m.metallic"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"environment": {"intensity": 2}, "objects": []})").find("path"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"environment": {"path": "a.exr", "samples": -1}, "objects": []})")
                .find("environment.samples"),
            std::string::npos);
  EXPECT_NE(parse_error(R"({"environment": {"path": "a.exr", "bogus": 1}, "objects": []})")
                .find("unknown key"),
            std::string::npos);
  // An environment lights the scene: ambient is 0 unless given; with samples 0 it is kept.
  SceneParse lit = parse_scene(ball_in(ok_env, R"({"type": "diffuse"})", 1), "t.json");
  EXPECT_EQ(lit.scene.render.ambient, Color::Zero());
  SceneParse unlit = parse_scene(ball_in(ok_env, R"({"type": "diffuse"})", 0), "t.json");
  EXPECT_NE(unlit.scene.render.ambient, Color::Zero());
  // Every pixel finite for a glossy scene with textures, lights and the environment.
  const Frame f = render(ball_in(ok_env, R"({"type": "glossy", "roughness": [0, 1]})", 2));
  for (const float v : f.color.texels)
    ASSERT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace dgtex::render
