// Atomic writes (dgtex/io/atomic_file.hpp) and the writers built on them, against the file
// system itself: a write replaces the target whole and leaves no temporary behind; a write
// that fails — an unwritable directory, an image that cannot be encoded — leaves the previous
// file exactly as it was, and says which file.
#include "dgtex/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "dgtex/mesh/mesh.hpp"
#include "dgtex/texture/image.hpp"

namespace dgtex {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

fs::path fresh_dir(const char* name) {
  const fs::path d =
      fs::temp_directory_path() / ("dgtex-atomic-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::size_t entries(const fs::path& d) {
  return std::size_t(std::distance(fs::directory_iterator(d), fs::directory_iterator{}));
}

TEST(AtomicFile, TextReplacesTheTargetAndLeavesNoTemporary) {
  const fs::path d = fresh_dir("text");
  const std::string path = (d / "out.svg").string();
  ASSERT_EQ(write_text_atomically(path, "first"), "");
  ASSERT_EQ(write_text_atomically(path, "second, longer"), "");
  EXPECT_EQ(slurp(path), "second, longer");
  EXPECT_EQ(entries(d), 1u);
  const std::string tmp = temporary_sibling(path);
  EXPECT_EQ(fs::path(tmp).parent_path(), d);
  EXPECT_EQ(fs::path(tmp).extension(), ".svg");  // writers that pick the format by it see it
  EXPECT_NE(tmp, temporary_sibling(path));       // concurrent writers do not collide
}

TEST(AtomicFile, AFailedWriteSaysWhichFileAndKeepsNothing) {
  const fs::path d = fresh_dir("fail");
  const std::string missing = (d / "no-such-dir" / "out.txt").string();
  EXPECT_EQ(write_text_atomically(missing, "x"), missing + ": cannot write");
  EXPECT_EQ(entries(d), 0u);
}

TEST(AtomicFile, ImagesAndMeshesKeepThePreviousFileWhenAWriteFails) {
  const fs::path d = fresh_dir("image");
  const std::string png = (d / "a.png").string();
  Image im = make_image(4, 2, 3);
  ASSERT_EQ(save_image(im, png), "");
  const std::string before = slurp(png);
  Image bad = im;
  bad.channel_names = {"R"};  // three channels, one name: refused before anything is written
  EXPECT_EQ(save_image(bad, png), png + ": channel names do not match");
  Image torn = im;
  torn.texels.resize(5);  // fewer texels than its size says
  EXPECT_EQ(save_image(torn, png), png + ": image size does not match its texels");
  EXPECT_EQ(slurp(png), before);
  EXPECT_EQ(entries(d), 1u);
  EXPECT_NE(save_image(im, (d / "no-such-dir" / "b.png").string()), "");
  EXPECT_EQ(entries(d), 1u);

  Mesh m;
  m.positions = {Vec3<double>(0, 0, 0), Vec3<double>(1, 0, 0), Vec3<double>(0, 1, 0)};
  m.triangles = {{0, 1, 2}};
  const std::string ply = (d / "m.ply").string();
  ASSERT_EQ(save_ply(ply, m, {{"k", {1, 2, 3}}}), "");
  const std::string ply_before = slurp(ply);
  EXPECT_EQ(save_ply(ply, m, {{"k", {1, 2}}}), ply + ": column k has 2 values for 3 vertices");
  EXPECT_EQ(slurp(ply), ply_before);
  const MeshLoad back = load_ply(ply);  // what it wrote reads back
  ASSERT_TRUE(back.ok()) << back.error;
  EXPECT_EQ(back.mesh.positions, m.positions);
  EXPECT_EQ(back.mesh.triangles, m.triangles);
  EXPECT_EQ(entries(d), 2u);
}

}  // namespace
}  // namespace dgtex
