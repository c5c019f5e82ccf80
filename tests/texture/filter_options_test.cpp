// The texture module's conventions and value types against values worked out by hand: texel
// centres and the v-up rule (conventions.hpp rule 9), the wrap reduction into one period
// against std::fmod, the name tables (every value named once, parsed back), the procedural
// rasters against their patterns' definitions, and a lookup through a Footprint equal to the
// lookup through its J.
#include "dgtex/texture/filter_options.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "dgtex/texture/procedural.hpp"
#include "dgtex/texture/texture.hpp"
#include "support/finite_differences.hpp"

namespace dgtex {
namespace {

TEST(TextureConventions, VRunsUpAndTexelCentresAreWhereConventionsSay) {
  // A 4×2 image whose texel (x, y) holds 10 y + x: nearest at ((x + ½)/W, 1 − (y + ½)/H)
  // reads exactly that texel, so v = 0 is the bottom row.
  Image im = make_image(4, 2, 1);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x)
      im.at(x, y, 0) = float(10 * y + x);
  const Texture t(im, Wrap::clamp);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      const Vec2<float> uv((x + 0.5f) / 4, 1 - (y + 0.5f) / 2);
      EXPECT_EQ(t.sample(uv, TextureJacobian<float>{}, {Filter::nearest}).value(0), 10 * y + x);
    }
  EXPECT_EQ(
      t.sample(Vec2<float>(0.1f, 0.05f), TextureJacobian<float>{}, {Filter::nearest}).value(0),
      10);  // near v = 0: the bottom row (y = 1)
}

TEST(TextureConventions, ReduceToPeriodMatchesFmod) {
  auto g = test::rng(601);
  const auto floor = [](double x) { return std::floor(x); };
  for (int k = 0; k < 10000; ++k) {
    const double x = test::uniform(g, -1e6, 1e6);
    const double r = reduce_to_period(x, Wrap::repeat, floor);
    const double m = reduce_to_period(x, Wrap::mirror, floor);
    double want_r = std::fmod(x, 1.0), want_m = std::fmod(x, 2.0);
    if (want_r < 0) want_r += 1;
    if (want_m < 0) want_m += 2;
    ASSERT_GE(r, 0);
    ASSERT_LT(r, 1);
    ASSERT_NEAR(r, want_r, 1e-9) << x;
    ASSERT_GE(m, 0);
    ASSERT_LT(m, 2);
    ASSERT_NEAR(m, want_m, 1e-9) << x;
    ASSERT_EQ(reduce_to_period(x, Wrap::clamp, floor), x);
    ASSERT_EQ(reduce_to_period(x, Wrap::black, floor), x);
  }
  EXPECT_TRUE(periodic(Wrap::repeat) && periodic(Wrap::mirror));
  EXPECT_FALSE(periodic(Wrap::clamp) || periodic(Wrap::black));
}

template <class E, std::size_t N>
void expect_round_trip(const std::array<NamedValue<E>, N>& table, std::size_t values) {
  std::set<std::string_view> names;
  std::set<int> seen;
  for (const NamedValue<E>& e : table) {
    names.insert(e.name);
    seen.insert(int(e.value));
    EXPECT_EQ(parse_name(table, e.name), e.value);
    EXPECT_EQ(name_of(table, e.value), e.name);
  }
  EXPECT_EQ(names.size(), N) << "a name twice";
  EXPECT_EQ(seen.size(), values) << "a value missing or twice";
  EXPECT_FALSE(parse_name(table, "no-such-name").has_value());
  EXPECT_EQ(all_names(table).size(), N);
}

TEST(TextureConventions, NameTablesNameEveryValueOnce) {
  expect_round_trip(kFilterNames, 6);
  expect_round_trip(kWrapNames, 4);
  expect_round_trip(kNormNames, 5);
  expect_round_trip(kTransferNames, 3);
  EXPECT_EQ(parse_name(kFilterNames, "aniso"), Filter::anisotropic);  // the CLI's spelling
  EXPECT_EQ(parse_norm("area"), Norm::sqrt_area);
}

TEST(TextureConventions, ProceduralRastersFollowTheirPatterns) {
  const Vec3<double> a(0.9, 0.5, 0.1), b(0.1, 0.2, 0.3);
  const int n = 64, squares = 4;
  const Image c = rasterize_checker(n, squares, a, b);
  const Image g = rasterize_grid(n, squares, 0.25, a, b);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      // Square (x // 16, (n − 1 − y) // 16) in v-up coordinates; colour a where the sum is even.
      const int sx = x / (n / squares), sy = (n - 1 - y) / (n / squares);
      const Vec3<double>& want = (sx + sy) % 2 == 0 ? a : b;
      for (int k = 0; k < 3; ++k)
        ASSERT_FLOAT_EQ(c.at(x, y, k), float(want(k))) << x << "," << y;
      // Grid lines: within 1/8 of a cell (2 texels of 16) of a cell border.
      const int fx = x % 16, fy = (n - 1 - y) % 16;
      const bool line = fx < 2 || fx >= 14 || fy < 2 || fy >= 14;
      ASSERT_FLOAT_EQ(g.at(x, y, 0), float((line ? a : b)(0))) << x << "," << y;
    }
}

TEST(TextureConventions, AFootprintLooksUpWhatItsJacobianDoes) {
  auto g = test::rng(602);
  Image im = make_image(64, 64, 3);
  for (float& t : im.texels)
    t = float(test::uniform(g, 0, 1));
  const Texture tex(im);
  for (const Filter f : {Filter::trilinear, Filter::anisotropic, Filter::sat, Filter::ewa})
    for (int k = 0; k < 200; ++k) {
      const Eigen::Vector4d e = test::uniform_vector<4>(g, -0.05, 0.05).transpose();
      TextureJacobian<float> j;
      j.duv_dij << float(e(0)), float(e(1)), float(e(2)), float(e(3));
      j.status = Status::ok;
      const Vec2<float> uv = test::uniform_vector<2>(g, 0, 1).cast<float>();
      const TextureSample a = tex.sample(uv, j, {f}), b = tex.sample(uv, make_footprint(j), {f});
      ASSERT_EQ(a.status, b.status);
      ASSERT_TRUE((a.value == b.value).all());
    }
}

}  // namespace
}  // namespace dgtex
