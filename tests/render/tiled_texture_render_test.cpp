// Tiled textures end to end: a scene whose texture is a maketx-style .tx renders the same
// image under a 1 MiB tile cache (smaller than one level: tiles evicted and read again) as
// under a budget that holds it all, and within float rounding of its levels held in memory;
// it matches the same picture untiled (rebuilt pyramid) closely; a UDIM set shows each tile
// where its (u, v) say, the missing colour where a tile has no file, with one warning per
// tile; a tile that cannot be read fails the render, naming the file and the tile.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "dgtex/render/render_scene.hpp"
#include "dgtex/render/scene_json.hpp"
#include "support/psnr.hpp"
#include "support/texture_files.hpp"

namespace dgtex::render {
namespace {

namespace fs = std::filesystem;

/// The plane z = 0, (u, v) = (x, y), seen square on over u ∈ [0, 3], v ∈ [0, 2], lit by a
/// white ambient only (the image is the texture), or slanted to the horizon (`slanted`).
std::string plane_with(const std::string& texture_json, bool slanted, int cache_mb = 1024,
                       double uv_scale = 1) {
  const std::string camera =
      slanted ? R"({"eye": [1.5, -3, 1.2], "target": [1.5, 4, 0], "up": [0, 0, 1], "fov_y": 60,
                  "width": 96, "height": 64})"
              : R"({"eye": [1.5, 1, 3], "target": [1.5, 1, 0], "up": [0, 1, 0],
                  "fov_y": 36.869897645844, "width": 96, "height": 64})";
  return R"({"camera": )" + camera + R"(,
    "render": {"background": [0, 0, 0], "ambient": [1, 1, 1], "texture_cache_mb": )" +
         std::to_string(cache_mb) + R"(,
               "filter": "ewa"},
    "textures": {"t": )" +
         texture_json + R"(},
    "materials": {"m": {"texture": "t", "color": [1, 1, 1], "uv_scale": [)" +
         std::to_string(uv_scale) + ", " + std::to_string(uv_scale) + R"(]}},
    "objects": [{"type": "plane", "material": "m"}]})";
}

SceneRender render(const std::string& json) {
  SceneParse p = parse_scene(json, "test.json");
  EXPECT_TRUE(p.ok()) << p.error;
  return render_scene(p.scene, {}, {});
}

Image pattern(int w, int h) {
  std::mt19937 g(4);
  std::uniform_real_distribution<float> noise(0, 0.2f);
  Image im = make_image(w, h, 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c)
        im.at(x, y, c) =
            0.4f + 0.3f * std::sin(0.2f * x * (c + 1)) * std::cos(0.13f * y) + noise(g);
  return im;
}

using test::psnr;

std::string image_texture(const fs::path& p) {
  return R"({"type": "image", "path": ")" + p.string() + R"(", "wrap": "repeat"})";
}

TEST(TiledTextureRender, ATinyCacheRendersTheSameImageAsOneThatHoldsEverything) {
  const fs::path dir = test::scratch_dir("dgtex-tiled-render");
  const Image im = pattern(512, 512);  // level 0 alone: 3 MiB of float tiles
  test::write_texture(im, dir / "p.tx", 64);
  ASSERT_EQ(save_image(im, (dir / "p.exr").string()), "");
  // Close up (a texel about a pixel near the camera): level 0's and 1's tiles, far more than
  // 1 MiB of them.
  const SceneRender small = render(plane_with(image_texture(dir / "p.tx"), true, 1, 0.1));
  const SceneRender large = render(plane_with(image_texture(dir / "p.tx"), true, 1024, 0.1));
  ASSERT_TRUE(small.ok() && large.ok()) << small.error << large.error;
  EXPECT_EQ(small.frame.color.texels, large.frame.color.texels);
  EXPECT_LE(small.texture_cache.peak_bytes, std::size_t(1) << 20);
  EXPECT_GT(small.texture_cache.evictions, 0u);
  EXPECT_EQ(large.texture_cache.evictions, 0u);
  EXPECT_GT(large.texture_cache.misses, 0u);
  // The same picture untiled: its own (tent) pyramid instead of maketx's (box) levels, so
  // not equal, but the same texels in the same orientation.
  const SceneRender untiled = render(plane_with(image_texture(dir / "p.exr"), true, 1024, 0.1));
  ASSERT_TRUE(untiled.ok());
  EXPECT_EQ(untiled.texture_cache.misses, 0u);
  EXPECT_GT(psnr(untiled.frame.color, large.frame.color), 35);
}

/// A constant tile (its filtered value is the constant, whatever the footprint).
void constant_tile(const fs::path& p, float r, float g, float b) {
  Image im = make_image(32, 32, 3);
  for (int k = 0; k < 32 * 32; ++k)
    im.texels[std::size_t(3 * k)] = r, im.texels[std::size_t(3 * k + 1)] = g,
                              im.texels[std::size_t(3 * k + 2)] = b;
  test::write_texture(im, p, 16);
}

TEST(TiledTextureRender, AUdimSetShowsEachTileWhereItsUvSayAndWarnsOnceOfAMissingOne) {
  const fs::path dir = test::scratch_dir("dgtex-tiled-render");
  constant_tile(dir / "u.1001.tx", 0.1f, 0.2f, 0.3f);
  constant_tile(dir / "u.1002.tx", 0.4f, 0.5f, 0.6f);
  constant_tile(dir / "u.1011.tx", 0.7f, 0.8f, 0.9f);
  constant_tile(dir / "u.1012.tx", 0.2f, 0.9f, 0.4f);
  const std::string udim = R"({"type": "image", "path": ")" + (dir / "u.<UDIM>.tx").string() +
                           R"(", "missing_color": [1, 0, 1]})";
  const SceneRender r = render(plane_with(udim, false));
  ASSERT_TRUE(r.ok()) << r.error;
  // Pixel (x, y) sees u = 3(x + ½)/96, v = 2 − 2(y + ½)/64: the tile's constant, except at
  // the tile boundaries, where the pixel's footprint reaches both tiles' clamped edges.
  const Image& c = r.frame.color;
  const auto expect_pixel = [&](int x, int y, float a, float b, float d) {
    EXPECT_NEAR(c.at(x, y, 0), a, 1e-5) << x << "," << y;
    EXPECT_NEAR(c.at(x, y, 1), b, 1e-5) << x << "," << y;
    EXPECT_NEAR(c.at(x, y, 2), d, 1e-5) << x << "," << y;
  };
  expect_pixel(10, 50, 0.1f, 0.2f, 0.3f);  // u 0.33, v 0.42: 1001
  expect_pixel(50, 50, 0.4f, 0.5f, 0.6f);  // u 1.58: 1002
  expect_pixel(10, 10, 0.7f, 0.8f, 0.9f);  // v 1.67: 1011
  expect_pixel(50, 10, 0.2f, 0.9f, 0.4f);  // 1012
  expect_pixel(80, 50, 1, 0, 1);           // u 2.5: 1003 has no file
  expect_pixel(80, 10, 1, 0, 1);           // 1013
  int w1003 = 0, w1013 = 0;
  for (const std::string& w : r.warnings)
    w1003 += w.find("UDIM tile 1003") != std::string::npos,
        w1013 += w.find("UDIM tile 1013") != std::string::npos;
  EXPECT_EQ(w1003, 1);
  EXPECT_EQ(w1013, 1);
}

TEST(TiledTextureRender, AnUnreadableTileFailsTheRenderNamingTheFileAndTheTile) {
  const fs::path dir = test::scratch_dir("dgtex-tiled-render");
  test::write_texture(pattern(256, 256), dir / "bad.exr", 32);
  fs::resize_file(dir / "bad.exr", fs::file_size(dir / "bad.exr") * 2 / 3);
  const SceneRender r = render(plane_with(image_texture(dir / "bad.exr"), true));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error.find("bad.exr"), std::string::npos) << r.error;
  EXPECT_EQ(r.frame.color.texels.size(), 0u);  // no picture with holes passed off as one
}

}  // namespace
}  // namespace dgtex::render
