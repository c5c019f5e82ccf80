// UDIM sets (texture_file.hpp): the tiles found on disk for a name.<UDIM>.ext pattern, and the
// lookup that picks a tile by (u, v).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <system_error>

#include "cached_levels.hpp"
#include "dgtex/math/finite.hpp"

namespace dgtex {

using namespace texture_detail;

namespace {

constexpr const char* kToken = "<UDIM>";

/// The tile's file name: the pattern with its number.
std::string tile_path(const std::string& pattern, int number) {
  std::string p = pattern;
  p.replace(p.find(kToken), std::string(kToken).size(), std::to_string(number));
  return p;
}

/// u's column and v's row of a tile number (1001 + u + 10 v).
std::string tile_range(int number) {
  const int u = (number - 1001) % 10, v = (number - 1001) / 10;
  return "u " + std::to_string(u) + "-" + std::to_string(u + 1) + ", v " + std::to_string(v) + "-" +
         std::to_string(v + 1);
}

}  // namespace

bool is_udim_path(const std::string& path) {
  return path.find(kToken) != std::string::npos;
}

namespace texture_detail {

void UdimTiles::warn_missing(int number) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!warned_.insert(number).second) return;
  if (number < 0) {
    warnings_.push_back(pattern + ": lookups outside the UDIM grid (u in 0-10, v >= 0) read the " +
                        "missing colour");
    return;
  }
  warnings_.push_back(pattern + ": UDIM tile " + std::to_string(number) + " (" +
                      tile_range(number) + ") has no file (" + tile_path(pattern, number) +
                      "); its lookups read the missing colour");
}

std::vector<std::string> UdimTiles::warnings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return warnings_;
}

Texture TextureAccess::udim(std::shared_ptr<const UdimTiles> tiles) {
  Texture t;
  const Texture& first = tiles->tiles.begin()->second;
  t.channels_ = first.channels();
  t.wrap_u_ = t.wrap_v_ = Wrap::clamp;
  // A tile's sizes stand for the set's (what a caller asks of level 0: the texel size).
  t.level_width_ = first.level_width_, t.level_height_ = first.level_height_;
  t.level_blur_ = first.level_blur_;
  t.udim_ = std::move(tiles);
  return t;
}

TextureLoad load_udim(const std::string& pattern, const TextureFileOptions& o) {
  TextureLoad out;
  const std::size_t at = pattern.find(kToken);
  const std::string head = pattern.substr(0, at), tail = pattern.substr(at + 6);
  if (tail.find('/') != std::string::npos || is_udim_path(tail)) {
    out.error = pattern + ": <UDIM> must appear once, in the file name";
    return out;
  }
  const std::filesystem::path head_path(head);
  const std::string stem = head_path.filename().string();
  std::filesystem::path dir = head_path.parent_path();
  if (head.empty() || head.back() == '/') dir = head.empty() ? "." : head;
  const std::string prefix = head.empty() || head.back() == '/' ? "" : stem;
  std::vector<int> numbers;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir.empty() ? "." : dir, ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() != prefix.size() + 4 + tail.size() || name.compare(0, prefix.size(), prefix) ||
        name.compare(prefix.size() + 4, tail.size(), tail))
      continue;
    const std::string digits = name.substr(prefix.size(), 4);
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return std::isdigit(c); }))
      continue;
    const int n = std::stoi(digits);
    if (n >= 1001) numbers.push_back(n);
    if (numbers.size() > std::size_t(kMaxUdimTiles)) {
      out.error = pattern + ": more than " + std::to_string(kMaxUdimTiles) + " UDIM tiles";
      return out;
    }
  }
  if (ec) {
    out.error = pattern + ": cannot list " + dir.string() + " (" + ec.message() + ")";
    return out;
  }
  if (numbers.empty()) {
    out.error = pattern + ": no UDIM tiles (no file with a number 1001-9999 in place of <UDIM>)";
    return out;
  }
  std::sort(numbers.begin(), numbers.end());
  auto tiles = std::make_shared<UdimTiles>();
  tiles->pattern = pattern;
  tiles->missing_color = o.missing_color;
  tiles->cache = o.cache;
  TextureFileOptions tile_options = o;
  tile_options.wrap_u = tile_options.wrap_v = Wrap::clamp;  // the footprint stays in its tile
  std::string first_path;
  for (const int n : numbers) {
    const std::string path = tile_path(pattern, n);
    TextureLoad t = load_texture_file(path, tile_options);
    if (!t.ok()) {
      out.error = t.error;
      return out;
    }
    if (tiles->tiles.empty()) {
      first_path = path;
    } else if (t.texture.channels() != tiles->tiles.begin()->second.channels()) {
      out.error = pattern + ": the UDIM tiles differ in channels: " + first_path + " has " +
                  std::to_string(tiles->tiles.begin()->second.channels()) + ", " + path + " has " +
                  std::to_string(t.texture.channels());
      return out;
    }
    tiles->tiles.emplace(n, std::move(t.texture));
  }
  out.texture = TextureAccess::udim(std::move(tiles));
  return out;
}

}  // namespace texture_detail

TextureSample Texture::udim_sample(Vec2<float> uv, const TextureJacobian<float>& j,
                                   const FilterOptions& o) const {
  TextureSample s;
  if (!all_finite<float>(uv)) {
    s.status = Status::non_finite_input;
    return s;
  }
  const float cu = std::floor(uv(0)), cv = std::floor(uv(1));
  const int number =
      cu >= 0 && cu <= 9 && cv >= 0 && cv <= 898 ? 1001 + int(cu) + 10 * int(cv) : -1;
  const auto it = udim_->tiles.find(number);
  if (it == udim_->tiles.end()) {
    udim_->warn_missing(number);
    for (int c = 0; c < channels_; ++c)
      s.value(c) = udim_->missing_color(c);
    return s;
  }
  // The tile's own (u, v): the same J (a tile spans one unit of u and v).
  return it->second.sample(Vec2<float>(uv(0) - cu, uv(1) - cv), j, o);
}

}  // namespace dgtex
