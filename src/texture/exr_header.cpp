#include "exr_header.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

namespace dgtex::texture_detail {

namespace {

/// The most header bytes looked at (attributes such as previews can be large; a header longer
/// than this is left to OpenEXR, after the sizing attributes seen so far are checked).
constexpr std::size_t kMaxHeaderBytes = std::size_t(16) << 20;

/// One part's sizing attributes.
struct Part {
  bool has_window = false, tiled = false, has_tiles = false, deep = false;
  std::int64_t x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  std::uint32_t tile_x = 0, tile_y = 0;
  unsigned char tile_mode = 0, compression = 0;
};

/// A little-endian reader over the header bytes that never reads past them.
struct Reader {
  const std::vector<char>& b;
  std::size_t at = 0;
  bool ok = true;
  std::string cstring() {
    const std::size_t end = std::min(b.size(), at + 256);
    for (std::size_t k = at; k < end; ++k)
      if (b[k] == 0) {
        std::string s(b.data() + at, k - at);
        at = k + 1;
        return s;
      }
    ok = false;
    return {};
  }
  std::int64_t int32(std::size_t where) const {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k)
      v = (v << 8) | static_cast<unsigned char>(b[where + std::size_t(k)]);
    return static_cast<std::int32_t>(v);
  }
  std::uint32_t uint32(std::size_t where) const { return std::uint32_t(int32(where)); }
};

/// Scanlines per chunk for each of OpenEXR's compression codes (NONE … DWAB).
int lines_per_chunk(unsigned char compression) {
  static constexpr int kLines[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
  return compression < std::size(kLines) ? kLines[compression] : 1;
}

/// The chunks a part's offset table holds, as OpenEXR sizes it from the header.
double chunks_of(const Part& p) {
  const double w = double(p.x1 - p.x0 + 1), h = double(p.y1 - p.y0 + 1);
  if (!p.tiled) return std::ceil(h / (p.deep ? 1 : lines_per_chunk(p.compression)));
  const int mode = p.tile_mode & 0xf;
  const bool round_up = (p.tile_mode >> 4) == 1;
  const auto level_size = [&](double n, int l) {
    const double s = n / std::exp2(l);
    return std::max(1.0, round_up ? std::ceil(s) : std::floor(s));
  };
  const auto levels = [&](double n) {
    const double l = std::log2(n);
    return 1 + int(std::min(62.0, round_up ? std::ceil(l) : std::floor(l)));
  };
  const auto tiles = [&](double wl, double hl) {
    return std::ceil(wl / p.tile_x) * std::ceil(hl / p.tile_y);
  };
  if (mode == 0) return tiles(w, h);
  double n = 0;
  if (mode == 1) {
    for (int l = 0; l < levels(std::max(w, h)); ++l)
      n += tiles(level_size(w, l), level_size(h, l));
  } else {  // RIPMAP (and unknown modes, the larger count)
    for (int lx = 0; lx < levels(w); ++lx)
      for (int ly = 0; ly < levels(h); ++ly)
        n += tiles(level_size(w, lx), level_size(h, ly));
  }
  return n;
}

std::string check(const Part& p) {
  if (!p.has_window) return {};
  const std::int64_t w = p.x1 - p.x0 + 1, h = p.y1 - p.y0 + 1;
  if (w <= 0 || h <= 0) return "its header's data window is empty";
  if (p.tiled && (!p.has_tiles || p.tile_x == 0 || p.tile_y == 0))
    return "its header's tile size is missing or zero";
  const double chunks = chunks_of(p);
  if (!(chunks <= kMaxExrChunks))
    return "its header claims " + std::to_string(w) + "x" + std::to_string(h) + " pixels in " +
           std::to_string(static_cast<long long>(std::min(chunks, 9e18))) +
           " chunks, over the bound of " + std::to_string(static_cast<long long>(kMaxExrChunks)) +
           " (a corrupt or hostile header)";
  return {};
}

/// The header in `b` (the first bytes of a file of `file_bytes`): a problem, or empty;
/// `incomplete` when the header runs past `b`.
std::string parse(const std::vector<char>& b, std::uintmax_t file_bytes, bool& incomplete) {
  incomplete = false;
  Reader r{b, 4};
  const std::uint32_t flags = r.uint32(4);
  r.at = 8;
  const bool multipart = (flags & 0x1000) != 0;
  Part part;
  part.tiled = (flags & 0x200) != 0;
  part.deep = (flags & 0x800) != 0;
  while (true) {
    const std::string name = r.cstring();
    if (!r.ok) break;
    if (name.empty()) {  // the end of a part's header
      if (std::string e = check(part); !e.empty()) return e;
      if (!multipart || (r.at < b.size() && b[r.at] == 0)) return {};  // the last part
      if (r.at >= b.size()) break;
      part = Part{};
      continue;
    }
    const std::string type = r.cstring();
    if (!r.ok || r.at + 4 > b.size()) break;
    const std::int64_t size = r.int32(r.at);
    r.at += 4;
    // OpenEXR allocates an attribute's value as its size says: one larger than the file is
    // a corrupt header, not an allocation.
    if (size < 0 || std::uintmax_t(r.at) + std::uintmax_t(size) > file_bytes)
      return "its header's attribute " + name + " claims " + std::to_string(size) +
             " bytes, more than the file holds";
    if (r.at + std::size_t(size) > b.size()) break;
    if (name == "dataWindow" && type == "box2i" && size == 16) {
      part.has_window = true;
      part.x0 = r.int32(r.at), part.y0 = r.int32(r.at + 4);
      part.x1 = r.int32(r.at + 8), part.y1 = r.int32(r.at + 12);
    } else if (name == "tiles" && type == "tiledesc" && size == 9) {
      part.has_tiles = true;
      part.tile_x = r.uint32(r.at), part.tile_y = r.uint32(r.at + 4);
      part.tile_mode = static_cast<unsigned char>(b[r.at + 8]);
    } else if (name == "compression" && type == "compression" && size == 1) {
      part.compression = static_cast<unsigned char>(b[r.at]);
    } else if (name == "type" && type == "string") {
      const std::string t(b.data() + r.at, std::size_t(size));
      part.tiled = t == "tiledimage" || t == "deeptile";
      part.deep = t == "deepscanline" || t == "deeptile";
    }
    r.at += std::size_t(size);
  }
  incomplete = true;  // ran past the bytes read: check what was seen
  return check(part);
}

}  // namespace

std::string exr_header_problem(const std::string& path) {
  // Most headers are a few hundred bytes: 64 KiB first, the whole bound only if needed.
  for (const std::size_t bytes : {std::size_t(64) << 10, kMaxHeaderBytes}) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return {};  // OpenImageIO reports what cannot be opened
    std::vector<char> b(bytes);
    in.read(b.data(), std::streamsize(b.size()));
    b.resize(std::size_t(in.gcount()));
    if (b.size() < 8 || std::memcmp(b.data(), "v/1\x01", 4) != 0) return {};  // not OpenEXR
    std::error_code ec;
    const std::uintmax_t file_bytes = std::filesystem::file_size(path, ec);
    if (ec) return {};
    bool incomplete = false;
    std::string problem = parse(b, file_bytes, incomplete);
    if (!problem.empty() || !incomplete || b.size() < bytes) return problem;
  }
  return {};
}

}  // namespace dgtex::texture_detail
