// Shared by the tests that need tiled, MIP-mapped texture files: made in the test's own
// scratch directory with OpenImageIO's make_texture (maketx's library call), so that the test
// tree holds no binary files and each test's files are its own (ctest runs in parallel).
#pragma once

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "dgtex/texture/image.hpp"

namespace dgtex::test {

/// An empty directory of the running test's own.
inline std::filesystem::path scratch_dir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + "-" + info->test_suite_name() + "-" +
                                                info->name() + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// `im` as a tiled, MIP-mapped texture file (.tx: TIFF, .exr: OpenEXR), tiles tile × tile,
/// stored as `format` (float: marked linear).
inline void write_texture(const Image& im, const std::filesystem::path& path, int tile = 64,
                          OIIO::TypeDesc format = OIIO::TypeDesc::FLOAT) {
  OIIO::ImageSpec spec(im.width, im.height, im.channels, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf buf(spec, const_cast<float*>(im.texels.data()));
  OIIO::ImageSpec config;
  config.tile_width = config.tile_height = tile;
  config.format = format;
  if (format == OIIO::TypeDesc::FLOAT) config.attribute("oiio:ColorSpace", "Linear");
  ASSERT_TRUE(OIIO::ImageBufAlgo::make_texture(OIIO::ImageBufAlgo::MakeTxTexture, buf,
                                               path.string(), config))
      << OIIO::geterror();
}

}  // namespace dgtex::test
