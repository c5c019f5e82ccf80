// The out-of-core benchmark's data: a UDIM set of 8k tiled, MIP-mapped .tx files (8-bit RGB,
// uncompressed, 64² tiles, as maketx makes them) totalling at least 8 GiB on disk — 32 GiB
// once decoded to the float tiles the cache holds — and the scenes that render it
// (bench/out_of_core.sh runs them under budgets and measures time and peak RSS).
//
//   dgtex_out_of_core DIR [TILES]   (default 32 tiles: 8 columns × 4 rows of UDIMs)
//
// Writes DIR/ground.<UDIM>.tx (skipping files already there), DIR/udim.json (a ground plane
// over the whole set, seen from 4 cm above it: the nearest texels about a pixel, so that
// level 0 is read there, the far tiles minified to the horizon) and DIR/baseline.json (the same
// frame with a procedural checker: the renderer's own memory without textures).
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace {

namespace fs = std::filesystem;

constexpr int kSide = 8192;

/// One UDIM tile: a checker of 64-texel squares in the tile's own hue, with texel noise (so
/// that every texel differs and nothing compresses).
bool write_tile(const fs::path& path, int index) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(kSide, kSide, 3, OIIO::TypeDesc::UINT8));
  auto* p = static_cast<unsigned char*>(buf.localpixels());
  const float hue[3] = {0.5f + 0.5f * std::sin(index * 1.7f),
                        0.5f + 0.5f * std::sin(index * 2.3f + 1),
                        0.5f + 0.5f * std::sin(index * 3.1f + 2)};
  std::minstd_rand g(unsigned(index) + 1);
  for (std::size_t y = 0; y < kSide; ++y)
    for (std::size_t x = 0; x < kSide; ++x) {
      const bool dark = ((x >> 6) + (y >> 6)) & 1;
      for (int c = 0; c < 3; ++c)
        p[(y * kSide + x) * 3 + std::size_t(c)] =
            static_cast<unsigned char>((dark ? 40 : 140) * (0.3f + 0.7f * hue[c]) + (g() & 63));
    }
  OIIO::ImageSpec config;
  config.tile_width = config.tile_height = 64;
  config.format = OIIO::TypeDesc::UINT8;
  config.attribute("compression", "none");
  const std::string tmp = path.string() + ".tmp.tx";
  if (!OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, buf, tmp, config)) {
    std::fprintf(stderr, "%s: %s\n", tmp.c_str(), OIIO::geterror().c_str());
    return false;
  }
  fs::rename(tmp, path);
  return true;
}

std::string scene(const std::string& texture, int columns, int rows) {
  // The plane is centred on the origin; (u, v) = (x, y) + (columns, rows)/2 covers the set.
  const double cx = columns / 2.0, cy = rows / 2.0;
  return R"({
  "camera": {"eye": [0, )" +
         std::to_string(-cy + 0.3) + R"(, 0.04], "target": [0, )" + std::to_string(cy) +
         R"(, 0], "up": [0, 0, 1], "fov_y": 55,
             "width": 1280, "height": 720},
  "render": {"background": [0.6, 0.7, 0.9], "ambient": [1, 1, 1], "filter": "ewa"},
  "textures": {"ground": )" +
         texture + R"(},
  "materials": {"ground": {"texture": "ground", "color": [1, 1, 1], "uv_offset": [)" +
         std::to_string(cx) + ", " + std::to_string(cy) + R"(]}},
  "objects": [{"type": "plane", "material": "ground", "size": [)" +
         std::to_string(columns) + ", " + std::to_string(rows) + R"(]}]
}
)";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: dgtex_out_of_core DIR [TILES]\n");
    return 2;
  }
  const fs::path dir = argv[1];
  const int tiles = argc > 2 ? std::atoi(argv[2]) : 32;
  if (tiles < 1 || tiles > 100) {
    std::fprintf(stderr, "dgtex_out_of_core: TILES must be 1-100\n");
    return 2;
  }
  fs::create_directories(dir);
  const int columns = std::min(tiles, 8), rows = (tiles + columns - 1) / columns;
  std::uintmax_t total = 0;
  for (int k = 0; k < tiles; ++k) {
    const int number = 1001 + k % columns + 10 * (k / columns);
    const fs::path p = dir / ("ground." + std::to_string(number) + ".tx");
    if (!fs::exists(p)) {
      std::printf("writing %s\n", p.c_str());
      std::fflush(stdout);
      if (!write_tile(p, k)) return 1;
    }
    total += fs::file_size(p);
  }
  std::printf("%d tiles, %.2f GiB on disk, %.2f GiB as float tiles\n", tiles,
              double(total) / (1 << 30), double(tiles) * kSide * kSide * 3 * 4 * 4 / 3 / (1 << 30));
  const auto write = [&](const char* name, const std::string& text) {
    std::ofstream(dir / name) << text;
  };
  write("udim.json", scene(R"({"type": "image", "path": "ground.<UDIM>.tx"})", columns, rows));
  write("baseline.json",
        scene(R"({"type": "checker", "squares": 64, "resolution": 64})", columns, rows));
  return 0;
}
