// Private to the texture module: a look at an OpenEXR file's header before OpenImageIO opens
// it. OpenEXR's C++ library allocates, while opening, the chunk-offset table the header implies
// (a 200-byte file claiming a huge tiled image: 1.8 GB and 8 s, found by the exr fuzzer),
// before any size can be checked against dgtex's budgets. So the few attributes that size that
// table — dataWindow, tiles — are read here first, with every length bounds-checked, and a file
// whose table would be unreasonable is refused. Pixels are still decoded by OpenEXR only.
#pragma once

#include <cstddef>
#include <string>

namespace dgtex::texture_detail {

/// The most chunks (scanline blocks or tiles, all levels) an EXR part may have: 2²⁴, a 128 MiB
/// offset table (a 16k² tiled image with 16² tiles and all its MIP levels has 1.4 M).
inline constexpr double kMaxExrChunks = double(1 << 24);

/// Empty if `path` is not an OpenEXR file or its header is within bounds; otherwise the reason
/// (without the path). Reads at most the header (bounded), never the pixels.
std::string exr_header_problem(const std::string& path);

}  // namespace dgtex::texture_detail
