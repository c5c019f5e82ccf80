// The SIMD level switch: what it reports, what it clamps, and that it restores.
#include "dgtex/math/simd_level.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string_view>

namespace dgtex {
namespace {

TEST(SimdLevelTest, NamesAndSupport) {
  EXPECT_EQ(to_string(SimdLevel::baseline), "baseline");
  EXPECT_EQ(to_string(SimdLevel::avx2), "avx2");
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  EXPECT_EQ(supported_simd_level() == SimdLevel::avx2, bool(__builtin_cpu_supports("avx2")));
#else
  EXPECT_EQ(supported_simd_level(), SimdLevel::baseline);
#endif
}

TEST(SimdLevelTest, SetClampsToWhatTheCpuRunsAndRestores) {
  const SimdLevel before = simd_level();
  EXPECT_EQ(set_simd_level(SimdLevel::baseline), SimdLevel::baseline);
  EXPECT_EQ(simd_level(), SimdLevel::baseline);
  // Asking for AVX2 gives it only where the CPU has it.
  EXPECT_EQ(set_simd_level(SimdLevel::avx2), supported_simd_level());
  EXPECT_EQ(simd_level(), supported_simd_level());
  set_simd_level(before);
  EXPECT_EQ(simd_level(), before);
}

// Run by CTest twice: as it is, and with DGTEX_SIMD=baseline in the environment
// (math_test_simd_baseline), which must start the process at the baseline level.
TEST(SimdLevelTest, TheEnvironmentCanAskForTheBaseline) {
  const char* env = std::getenv("DGTEX_SIMD");
  const bool baseline = env && std::string_view(env) == "baseline";
  EXPECT_EQ(simd_level(), baseline ? SimdLevel::baseline : supported_simd_level());
}

}  // namespace
}  // namespace dgtex
