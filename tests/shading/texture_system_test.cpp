// dgtex::TextureSystem against OpenImageIO's TextureSystem, the same files and lookups in one
// binary: nearest at level 0 reads the same texel under every wrap mode, bilinear the same
// value, t runs down the image; lat-long environments read the same texel for the same
// direction (y up, as OIIO 2.4 reads them); and the call shapes' own
// contracts — J as dgtex's Texture::sample sees it, channels and fill, missing files, the
// 16-wide batch with its run mask, ∂result/∂s of a ramp.
#include "dgtex/shading/texture_system.hpp"

#include <OpenImageIO/Imath.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/texture.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "dgtex/texture/texture.hpp"
#include "support/finite_differences.hpp"
#include "support/texture_files.hpp"

namespace dgtex {
namespace {

namespace fs = std::filesystem;

/// A float EXR of random texels (what the two systems return as stored), with optional
/// metadata.
std::string write_exr(const std::string& name, int w, int h, int c, unsigned seed,
                      const std::string& updirection = "") {
  auto g = test::rng(seed);
  std::vector<float> px(std::size_t(w) * h * c);
  for (float& v : px)
    v = float(test::uniform(g, 0, 1));
  const fs::path dir = fs::temp_directory_path() / "dgtex-texsys-test";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  OIIO::ImageSpec spec(w, h, c, OIIO::TypeDesc::FLOAT);
  if (!updirection.empty()) spec.attribute("oiio:updirection", updirection);
  auto out = OIIO::ImageOutput::create(path);
  EXPECT_TRUE(out && out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) &&
              out->close());
  return path;
}

/// OpenImageIO's shared TextureSystem, never destroyed: destroying a private one deletes it
/// through a base pointer of the wrong size (AddressSanitizer's new-delete-type-mismatch, inside
/// OpenImageIO 2.4's TextureSystem::destroy).
struct Oiio {
  OIIO::TextureSystem* ts = OIIO::TextureSystem::create(true);
};

TEST(TextureSystem, NearestAndBilinearAtLevelZeroAreOpenImageIOsWithTheSameWrapAndOrientation) {
  const std::string path = write_exr("random.exr", 13, 7, 3, 5101);
  Oiio oiio;
  TextureSystem* ours = TextureSystem::create();
  auto g = test::rng(5102);
  const std::pair<TextureOpt::Wrap, OIIO::TextureOpt::Wrap> wraps[] = {
      {TextureOpt::Wrap::black, OIIO::TextureOpt::WrapBlack},
      {TextureOpt::Wrap::clamp, OIIO::TextureOpt::WrapClamp},
      {TextureOpt::Wrap::periodic, OIIO::TextureOpt::WrapPeriodic},
      {TextureOpt::Wrap::mirror, OIIO::TextureOpt::WrapMirror}};
  int compared = 0;
  for (const auto& [mine, theirs] : wraps)
    for (const bool bilinear : {false, true}) {
      TextureOpt o;
      o.swrap = o.twrap = mine;
      o.filter = bilinear ? Filter::bilinear : Filter::nearest;
      OIIO::TextureOpt p;
      p.swrap = p.twrap = theirs;
      p.mipmode = OIIO::TextureOpt::MipModeNoMIP;
      p.interpmode = bilinear ? OIIO::TextureOpt::InterpBilinear : OIIO::TextureOpt::InterpClosest;
      for (int k = 0; k < 300; ++k) {
        const float s = float(test::uniform(g, -1.5, 2.5)), t = float(test::uniform(g, -1.5, 2.5));
        float a[3], b[3];
        ASSERT_TRUE(ours->texture(path, o, s, t, 0, 0, 0, 0, 3, a));
        ASSERT_TRUE(oiio.ts->texture(OIIO::ustring(path), p, s, t, 0, 0, 0, 0, 3, b));
        for (int c = 0; c < 3; ++c)
          ASSERT_NEAR(a[c], b[c], bilinear ? 2e-6 : 0)
              << "wrap " << int(mine) << (bilinear ? " bilinear" : " nearest") << " s " << s
              << " t " << t << " c" << c;
        ++compared;
      }
    }
  EXPECT_EQ(compared, 2400);
  // t runs down: t just below 0 of the interior is the top row; s, the columns.
  const ImageLoad im = load_image(path, Transfer::linear);
  TextureOpt o;
  o.filter = Filter::nearest;
  float v[3];
  ASSERT_TRUE(ours->texture(path, o, 2.5f / 13, 0.5f / 7, 0, 0, 0, 0, 3, v));
  EXPECT_EQ(v[1], im.image.at(2, 0, 1));
  ASSERT_TRUE(ours->texture(path, o, 12.5f / 13, 6.5f / 7, 0, 0, 0, 0, 3, v));
  EXPECT_EQ(v[2], im.image.at(12, 6, 2));
  TextureSystem::destroy(ours);
}

TEST(TextureSystem, TxFilesThroughTheTileCacheReadOpenImageIOsTexelsAndMipLevels) {
  // A maketx-style .tx (64² tiles, MIP levels as stored): the two systems read the same file.
  auto g = test::rng(5111);
  Image im = make_image(128, 128, 3);
  for (float& v : im.texels)
    v = float(test::uniform(g, 0, 1));
  const fs::path dir = test::scratch_dir("dgtex-texsys");
  test::write_texture(im, dir / "r.tx", 64);
  const std::string path = (dir / "r.tx").string();
  Oiio oiio;
  for (const int budget_mb : {1024, 1}) {  // 1 MiB: less than level 0's 192 KiB tiles × 6
    TextureSystem* ours = TextureSystem::create();
    ASSERT_TRUE(ours->attribute("max_memory_MB", budget_mb));
    int mb = 0;
    ASSERT_TRUE(ours->getattribute("max_memory_MB", mb));
    EXPECT_EQ(mb, budget_mb);
    for (const auto& [mine, theirs] :
         {std::pair{TextureOpt::Wrap::black, OIIO::TextureOpt::WrapBlack},
          std::pair{TextureOpt::Wrap::periodic, OIIO::TextureOpt::WrapPeriodic},
          std::pair{TextureOpt::Wrap::mirror, OIIO::TextureOpt::WrapMirror}}) {
      // Level 0, nearest: the same texel; level l at a whole-number LOD (2^l texels a pixel
      // along both axes), bilinear: the same stored level, to float rounding.
      for (int level = 0; level < 4; ++level)
        for (int k = 0; k < 100; ++k) {
          const float s = float(test::uniform(g, -0.5, 1.5)),
                      t = float(test::uniform(g, -0.5, 1.5));
          const float d = level == 0 ? 0.0f : float(1 << level) / 128;
          TextureOpt o;
          o.swrap = o.twrap = mine;
          o.filter = level == 0 ? Filter::nearest : Filter::trilinear;
          OIIO::TextureOpt p;
          p.swrap = p.twrap = theirs;
          p.mipmode =
              level == 0 ? OIIO::TextureOpt::MipModeNoMIP : OIIO::TextureOpt::MipModeTrilinear;
          p.interpmode =
              level == 0 ? OIIO::TextureOpt::InterpClosest : OIIO::TextureOpt::InterpBilinear;
          float a[3], b[3];
          ASSERT_TRUE(ours->texture(path, o, s, t, d, 0, 0, d, 3, a));
          ASSERT_TRUE(oiio.ts->texture(OIIO::ustring(path), p, s, t, d, 0, 0, d, 3, b));
          for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(a[c], b[c], level == 0 ? 0 : 2e-6)
                << "level " << level << " wrap " << int(mine) << " s " << s << " t " << t;
        }
    }
    const TileCacheStats st = ours->cache_stats();
    EXPECT_GT(st.misses, 0u);
    EXPECT_LE(st.peak_bytes, std::size_t(budget_mb) << 20);
    EXPECT_EQ(ours->geterror(), "");
    TextureSystem::destroy(ours);
  }
}

TEST(TextureSystem, AnUnreadableTileMakesTheLookupFalseAndGeterrorNamesIt) {
  const fs::path dir = test::scratch_dir("dgtex-texsys");
  Image im = make_image(256, 256, 3);
  for (std::size_t k = 0; k < im.texels.size(); ++k)
    im.texels[k] = float(k % 97) / 97;
  test::write_texture(im, dir / "cut.exr", 32);
  fs::resize_file(dir / "cut.exr", fs::file_size(dir / "cut.exr") / 2);
  TextureSystem* ts = TextureSystem::create();
  TextureOpt o;
  o.filter = Filter::nearest;
  bool any_false = false;
  for (int y = 0; y < 256; y += 16)
    for (int x = 0; x < 256; x += 16) {
      float v[3];
      any_false |= !ts->texture((dir / "cut.exr").string(), o, (x + 0.5f) / 256, (y + 0.5f) / 256,
                                0, 0, 0, 0, 3, v);
      ASSERT_TRUE(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]));
    }
  EXPECT_TRUE(any_false);
  const std::string e = ts->geterror();
  EXPECT_NE(e.find("cut.exr"), std::string::npos) << e;
  TextureSystem::destroy(ts);
}

TEST(TextureSystem, LatLongEnvironmentsReadOpenImageIOsTexelForTheSameDirection) {
  Oiio oiio;
  TextureSystem* ours = TextureSystem::create();
  auto g = test::rng(5103);
  for (const std::string up : {"", "y"}) {  // OIIO reads both y-up
    const std::string path = write_exr("env" + up + ".exr", 32, 16, 3, 5104, up);
    TextureOpt o;
    o.filter = Filter::nearest;
    OIIO::TextureOpt p;
    p.mipmode = OIIO::TextureOpt::MipModeNoMIP;
    p.interpmode = OIIO::TextureOpt::InterpClosest;
    int differ = 0;
    for (int k = 0; k < 400; ++k) {
      const double z = test::uniform(g, -0.95, 0.95),
                   phi = test::uniform(g, 0, 2 * std::numbers::pi);
      const Vec3<float> r = Vec3<double>(std::sqrt(1 - z * z) * std::cos(phi),
                                         std::sqrt(1 - z * z) * std::sin(phi), z)
                                .cast<float>();
      float a[3], b[3];
      ASSERT_TRUE(ours->environment(path, o, r, Vec3<float>::Zero(), Vec3<float>::Zero(), 3, a));
      const Imath::V3f R(r(0), r(1), r(2)), zero(0, 0, 0);
      ASSERT_TRUE(oiio.ts->environment(OIIO::ustring(path), p, R, zero, zero, 3, b));
      differ += a[0] != b[0] || a[1] != b[1] || a[2] != b[2];
    }
    // The same texel but where a direction falls within float rounding of a texel edge.
    EXPECT_LE(differ, 2) << "up '" << up << "'";
  }
  TextureSystem::destroy(ours);
}

TEST(TextureSystem, ItsFootprintIsDgtexsJAndItsChannelsMissingFilesAndBatchKeepTheirContract) {
  const std::string path = write_exr("j.exr", 64, 32, 3, 5105);
  TextureSystem* ts = TextureSystem::create();
  TextureSystem::Perthread* thread = ts->get_perthread_info();
  TextureSystem::TextureHandle* h = ts->get_texture_handle(path, thread);
  ASSERT_TRUE(ts->good(h));
  // J = [[dsdx, −dtdx], [dsdy, −dtdy]] through Texture::sample, bit for bit (EWA, aniso).
  const ImageLoad im = load_image(path, Transfer::linear);
  const Texture tex(im.image, Wrap::repeat);
  for (const Filter f : {Filter::ewa, Filter::anisotropic, Filter::trilinear}) {
    TextureOpt o;
    o.filter = f;
    o.swrap = o.twrap = TextureOpt::Wrap::periodic;
    float a[3];
    ASSERT_TRUE(ts->texture(h, thread, o, 0.3f, 0.6f, 0.05f, 0.01f, -0.02f, 0.03f, 3, a));
    TextureJacobian<float> j;
    j.duv_dij << 0.05f, -0.01f, -0.02f, -0.03f;
    j.status = Status::ok;
    FilterOptions fo;
    fo.filter = f;
    fo.max_anisotropy = 32;
    const Eigen::Array4f want = tex.sample(Vec2<float>(0.3f, 1 - 0.6f), j, fo).value;
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(a[c], want(c)) << int(f);
  }
  // firstchannel and fill: 4 asked from channel 1 of a 3-channel file.
  TextureOpt o;
  o.filter = Filter::nearest;
  o.firstchannel = 1;
  o.fill = -7;
  float v[4];
  ASSERT_TRUE(ts->texture(h, thread, o, 0.5f / 64, 0.5f / 32, 0, 0, 0, 0, 4, v));
  EXPECT_EQ(v[0], im.image.at(0, 0, 1));
  EXPECT_EQ(v[1], im.image.at(0, 0, 2));
  EXPECT_EQ(v[2], -7);
  EXPECT_EQ(v[3], -7);
  // A missing file: false, its missing colour, and the error names it.
  const float missing[3] = {0.1f, 0.2f, 0.3f};
  o = TextureOpt{};
  o.missingcolor = missing;
  ASSERT_FALSE(ts->texture("/nonexistent/tex.exr", o, 0.5f, 0.5f, 0, 0, 0, 0, 3, v));
  EXPECT_EQ(v[2], 0.3f);
  EXPECT_NE(ts->geterror().find("/nonexistent/tex.exr"), std::string::npos);
  EXPECT_EQ(ts->geterror(), "");  // cleared
  // The batch: each running lane is the one-lookup call; the others are untouched.
  constexpr int W = kTextureBatchWidth;
  auto g = test::rng(5106);
  float s[W], t[W], dsdx[W], dtdx[W], dsdy[W], dtdy[W], out[3 * W], ds[3 * W];
  for (int k = 0; k < W; ++k) {
    s[k] = float(test::uniform(g, 0, 1)), t[k] = float(test::uniform(g, 0, 1));
    dsdx[k] = float(test::uniform(g, -0.02, 0.02)), dtdx[k] = float(test::uniform(g, -0.02, 0.02));
    dsdy[k] = float(test::uniform(g, -0.02, 0.02)), dtdy[k] = float(test::uniform(g, -0.02, 0.02));
  }
  std::fill(std::begin(out), std::end(out), -1.0f);
  const RunMask mask = 0b1011'0110'1101'0111;
  o = TextureOpt{};
  ASSERT_TRUE(ts->texture(h, thread, o, mask, s, t, dsdx, dtdx, dsdy, dtdy, 3, out, ds));
  for (int k = 0; k < W; ++k) {
    float one[3], one_ds[3];
    ts->texture(h, thread, o, s[k], t[k], dsdx[k], dtdx[k], dsdy[k], dtdy[k], 3, one, one_ds);
    for (int c = 0; c < 3; ++c) {
      if (mask >> k & 1) {
        EXPECT_EQ(out[c * W + k], one[c]) << k;
        EXPECT_EQ(ds[c * W + k], one_ds[c]) << k;
      } else {
        EXPECT_EQ(out[c * W + k], -1.0f) << k;
      }
    }
  }
  // Without derivatives asked for, the running lanes are one Texture::sample(span): trilinear
  // lookups take its SIMD LOD, equal to the one-lookup call's to float rounding.
  std::fill(std::begin(out), std::end(out), -1.0f);
  o.filter = Filter::trilinear;
  ASSERT_TRUE(ts->texture(h, thread, o, mask, s, t, dsdx, dtdx, dsdy, dtdy, 3, out));
  for (int k = 0; k < W; ++k) {
    float one[3];
    ts->texture(h, thread, o, s[k], t[k], dsdx[k], dtdx[k], dsdy[k], dtdy[k], 3, one);
    for (int c = 0; c < 3; ++c)
      if (mask >> k & 1)
        EXPECT_NEAR(out[c * W + k], one[c], 1e-5) << k;
      else
        EXPECT_EQ(out[c * W + k], -1.0f) << k;
  }
  TextureSystem::destroy(ts);
}

TEST(TextureSystem, TheResultsDerivativeIsTheRampsSlope) {
  // value = 3 s along the rows (t constant): ∂/∂s = 3, ∂/∂t = 0 in the interior.
  const fs::path dir = fs::temp_directory_path() / "dgtex-texsys-test";
  fs::create_directories(dir);
  Image ramp = make_image(64, 16, 1);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 64; ++x)
      ramp.at(x, y, 0) = 3 * (x + 0.5f) / 64;
  const std::string path = (dir / "ramp.exr").string();
  ASSERT_EQ(save_image(ramp, path), "");
  TextureSystem* ts = TextureSystem::create();
  for (const Filter f : {Filter::bilinear, Filter::trilinear, Filter::ewa}) {
    TextureOpt o;
    o.filter = f;
    float v, ds, dt;
    ASSERT_TRUE(ts->texture(path, o, 0.4f, 0.5f, 0.01f, 0, 0, 0.01f, 1, &v, &ds, &dt));
    EXPECT_NEAR(v, 1.2f, 1e-4) << int(f);
    EXPECT_NEAR(ds, 3, 1e-3) << int(f);
    EXPECT_NEAR(dt, 0, 1e-3) << int(f);
  }
  TextureSystem::destroy(ts);
}

}  // namespace
}  // namespace dgtex
