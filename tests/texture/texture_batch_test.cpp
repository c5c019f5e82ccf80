// The batched lookup Texture::sample(span, span) against the one-lookup call, lookup by lookup:
// trilinear (its own SIMD kernel) for every wrap mode, channel count, norm and LOD bias, over
// sizes that include non-powers of two and a 1×1 texture, with bad lookups (NaN, Inf, far-out
// (u, v), missing, non-finite, zero and enormous Jacobians) mixed in and a count that is not a
// multiple of the block, and a texture too wide for the kernel's lanes; the other filters (the
// one-lookup call per lookup) exactly; a constant texture exactly; and the span contract.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <vector>

#include "dgtex/texture/texture.hpp"
#include "support/finite_differences.hpp"
#include "texture/jacobians.hpp"

namespace dgtex {
namespace {

Image random_image(std::mt19937_64& g, int w, int h, int c) {
  Image im = make_image(w, h, c);
  for (float& t : im.texels)
    t = float(test::uniform(g, 0, 1));
  return im;
}

using test::jacobian;

/// Lookups over and beyond the texture with footprints from far below a texel to beyond the
/// whole texture, every 13th one bad in one of the ways a renderer can produce.
std::vector<TextureLookup> lookups(std::mt19937_64& g, int count) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<TextureLookup> out;
  for (int k = 0; k < count; ++k) {
    TextureLookup l;
    l.uv = test::uniform_vector<2>(g, -3, 4).cast<float>();
    const double s = std::pow(10.0, test::uniform(g, -5, 1));
    const Eigen::Vector4f e = test::uniform_vector<4>(g, -s, s).transpose().cast<float>();
    l.j = jacobian(e(0), e(1), e(2), e(3));
    switch (k % 13 == 5 ? (k / 13) % 9 : -1) {
      case 0:
        l.uv(0) = nan;
        break;
      case 1:
        l.uv(1) = -inf;
        break;
      case 2:
        l.uv = Vec2<float>(3e7f, -1e9f);  // beyond float's texel precision
        break;
      case 3:
        l.j = TextureJacobian<float>{};  // no derivatives
        break;
      case 4:
        l.j.duv_dij(1, 0) = nan;
        break;
      case 5:
        l.j = jacobian(0, 0, 0, 0);
        break;
      case 6:
        l.j = jacobian(1e30f, 0, 0, 1e29f);  // squares overflow float
        break;
      case 7:
        l.j = jacobian(0.01f, 0, 0, 0.01f), l.uv = Vec2<float>(0.999f, 0.0004f);  // at an edge
        break;
      case 8:
        l.j.duv_dij(0, 1) = inf;
        break;
      default:
        break;
    }
    out.push_back(l);
  }
  return out;
}

TEST(TextureBatch, TrilinearEqualsTheOneLookupCall) {
  auto g = test::rng(901);
  struct Size {
    int w, h;
  };
  const std::vector<TextureLookup> in = lookups(g, 1003);  // 62 blocks of 16 and 11
  for (Size size : {Size{64, 64}, Size{37, 53}, Size{300, 7}, Size{1, 1}})
    for (int channels = 1; channels <= 4; ++channels)
      for (Wrap wrap : {Wrap::repeat, Wrap::clamp, Wrap::mirror, Wrap::black}) {
        const Texture t(random_image(g, size.w, size.h, channels), wrap);
        for (Norm norm : {Norm::l1, Norm::linf, Norm::heckbert, Norm::sigma1, Norm::sqrt_area})
          for (float bias : {0.0f, 0.7f, -1.5f}) {
            FilterOptions o;
            o.filter = Filter::trilinear;
            o.norm = norm;
            o.lod_bias = bias;
            std::vector<TextureSample> out(in.size());
            t.sample(std::span(in), std::span(out), o);
            for (std::size_t k = 0; k < in.size(); ++k) {
              const TextureSample want = t.sample(in[k].uv, in[k].j, o);
              // The LOD differs only by float rounding: the batch takes log2 by Eigen's
              // vectorised log2, the one-lookup call std::log2 (both take the norm by the same
              // float closed forms). Trilinear is continuous in the LOD, so values differ as
              // little. (Finite even for 10³⁰-texel footprints, whatever the norm.)
              const bool lod_ok =
                  std::abs(out[k].lod - want.lod) <= 2e-5f * std::max(1.0f, std::abs(want.lod));
              const bool ok = out[k].status == want.status && lod_ok && std::isfinite(out[k].lod) &&
                              ((out[k].value - want.value).abs() <= 2e-5f).all() &&
                              out[k].value.isFinite().all();
              if (ok) continue;  // the message below costs more than the lookups
              ADD_FAILURE() << size.w << "×" << size.h << " c" << channels << " wrap " << int(wrap)
                            << " " << to_string(norm) << " bias " << bias << " lookup " << k
                            << " uv " << in[k].uv.transpose() << " J "
                            << in[k].j.duv_dij.reshaped().transpose() << ": status "
                            << int(out[k].status) << " vs " << int(want.status) << ", lod "
                            << out[k].lod << " vs " << want.lod << ", value "
                            << out[k].value.transpose() << " vs " << want.value.transpose();
              return;
            }
          }
      }
}

TEST(TextureBatch, TrilinearBeyondTheLanesRangeIsTheOneLookupCall) {
  // 2²³ texels wide: the batch's lanes (int texel indices, floor_small) do not reach,
  // and every lookup must go through the one-lookup call — the same results, bit for bit.
  auto g = test::rng(902);
  const Texture t(random_image(g, (1 << 23) + 9, 2, 1), Wrap::repeat);
  const std::vector<TextureLookup> in = lookups(g, 203);
  FilterOptions o;
  o.filter = Filter::trilinear;
  std::vector<TextureSample> out(in.size());
  t.sample(std::span(in), std::span(out), o);
  for (std::size_t k = 0; k < in.size(); ++k) {
    const TextureSample want = t.sample(in[k].uv, in[k].j, o);
    ASSERT_EQ(out[k].status, want.status) << k;
    ASSERT_EQ(out[k].lod, want.lod) << k;
    ASSERT_TRUE((out[k].value == want.value).all()) << k;
  }
}

TEST(TextureBatch, TrilinearReproducesAConstantExactly) {
  auto g = test::rng(902);
  Image im = make_image(93, 41, 3);
  for (int k = 0; k < int(im.texels.size()); ++k)
    im.texels[std::size_t(k)] = 0.25f + 0.25f * float(k % 3);
  for (Wrap wrap : {Wrap::repeat, Wrap::clamp, Wrap::mirror}) {
    const Texture t(im, wrap);
    std::vector<TextureLookup> in = lookups(g, 500);
    for (auto& l : in)  // good lookups only: the bad ones are the other test's
      if (!(l.uv.allFinite() && std::abs(l.uv(0)) < 10 && std::abs(l.uv(1)) < 10) || !l.j.valid() ||
          !l.j.duv_dij.allFinite() || l.j.duv_dij.cwiseAbs().maxCoeff() > 1e3f)
        l = {Vec2<float>(0.5f, 0.5f), jacobian(0.01f, 0, 0, 0.01f)};
    std::vector<TextureSample> out(in.size());
    FilterOptions o;
    o.filter = Filter::trilinear;
    t.sample(std::span(in), std::span(out), o);
    for (std::size_t k = 0; k < in.size(); ++k) {
      ASSERT_EQ(out[k].status, Status::ok);
      // The pyramid of a constant is the constant to float rounding of the tent's weights.
      for (int c = 0; c < 3; ++c)
        ASSERT_NEAR(out[k].value(c), 0.25f + 0.25f * float(c), 2e-6f) << k;
      ASSERT_EQ(out[k].value(3), 0);
    }
  }
}

TEST(TextureBatch, OtherFiltersAreTheOneLookupCallExactly) {
  auto g = test::rng(903);
  const Texture t(random_image(g, 48, 40, 3), Wrap::repeat);
  const std::vector<TextureLookup> in = lookups(g, 130);
  for (Filter f :
       {Filter::nearest, Filter::bilinear, Filter::anisotropic, Filter::sat, Filter::ewa}) {
    FilterOptions o;
    o.filter = f;
    std::vector<TextureSample> out(in.size());
    t.sample(std::span(in), std::span(out), o);
    for (std::size_t k = 0; k < in.size(); ++k) {
      const TextureSample want = t.sample(in[k].uv, in[k].j, o);
      ASSERT_EQ(out[k].status, want.status) << int(f) << " " << k;
      ASSERT_EQ(out[k].lod, want.lod) << int(f) << " " << k;
      ASSERT_TRUE((out[k].value == want.value).all()) << int(f) << " " << k;
    }
  }
}

TEST(TextureBatch, SpanContract) {
  auto g = test::rng(904);
  const Texture t(random_image(g, 16, 16, 3), Wrap::repeat);
  const std::vector<TextureLookup> in = lookups(g, 10);
  FilterOptions o;
  o.filter = Filter::trilinear;
  std::vector<TextureSample> shorter(9);
  EXPECT_THROW(t.sample(std::span(in), std::span(shorter), o), std::length_error);
  // Longer output: the first in.size() results, the rest untouched.
  std::vector<TextureSample> longer(12);
  longer[10].lod = longer[11].lod = -7;
  t.sample(std::span(in), std::span(longer), o);
  EXPECT_EQ(longer[10].lod, -7);
  EXPECT_EQ(longer[11].lod, -7);
  EXPECT_EQ(longer[0].value(0), t.sample(in[0].uv, in[0].j, o).value(0));
  t.sample(std::span<const TextureLookup>(), std::span(shorter), o);  // nothing to do
  // A default texture has no levels: every lookup says so.
  const Texture empty;
  std::vector<TextureSample> out(in.size());
  empty.sample(std::span(in), std::span(out), o);
  for (const TextureSample& s : out)
    EXPECT_EQ(s.status, Status::non_finite_input);
}

}  // namespace
}  // namespace dgtex
