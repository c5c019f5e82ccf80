// libFuzzer target for texture files: arbitrary bytes as a tiled, MIP-mapped file
// (DGTEX_FUZZ_FORMAT = ".tx": TIFF, ".exr": OpenEXR), opened through a tile cache of a few tiles
// and whole. Opening must either fail with an error naming the file or give a texture whose
// every lookup — every filter, inside and outside [0, 1]², magnified to far minified — is
// finite, with any tile that could not be read named in texture_errors(); never a crash, a
// sanitizer report or a NaN.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "dgtex/texture/texture_file.hpp"

#ifndef DGTEX_FUZZ_FORMAT
#error "define DGTEX_FUZZ_FORMAT as the file extension"
#endif

namespace {

void check(const dgtex::TextureLoad& l, const std::string& path) {
  using namespace dgtex;
  if (!l.ok()) {
    if (l.error.find(path) == std::string::npos) std::abort();  // errors must name the file
    return;
  }
  const Texture& t = l.texture;
  if (t.levels() < 1 || t.channels() < 1 || t.channels() > 4) std::abort();
  constexpr Filter kFilters[] = {Filter::nearest,     Filter::bilinear, Filter::trilinear,
                                 Filter::anisotropic, Filter::sat,      Filter::ewa};
  std::vector<TextureLookup> batch;
  for (int k = 0; k < 24; ++k) {
    const float u = -1.3f + 0.17f * k, v = 2.1f - 0.13f * k, s = std::exp2(-12.0f + 0.6f * k);
    TextureJacobian<float> j;
    j.duv_dij << s, 0.3f * s, -0.2f * s, 0.7f * s;
    j.status = Status::ok;
    batch.push_back({{u, v}, j});
  }
  std::vector<TextureSample> out(batch.size());
  for (const Filter f : kFilters) {
    FilterOptions o;
    o.filter = f;
    for (const TextureLookup& q : batch)
      if (!t.sample(q.uv, q.j, o).value.isFinite().all()) std::abort();
    t.sample(batch, out, o);
    for (const TextureSample& s : out)
      if (!s.value.isFinite().all()) std::abort();
  }
  for (const std::string& e : texture_errors(t))
    if (e.find(path) == std::string::npos) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/dgtex-fuzz-" + std::to_string(getpid()) + DGTEX_FUZZ_FORMAT;
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  dgtex::TextureFileOptions o;
  o.cache = std::make_shared<dgtex::TileCache>(std::size_t(64) << 10);  // a few tiles
  check(dgtex::load_texture(path, o), path);
  o.cache = nullptr;  // read whole: the stored levels in memory
  check(dgtex::load_texture(path, o), path);
  return 0;
}
