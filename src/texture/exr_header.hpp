// Private to the texture module: a look at an OpenEXR file's header before OpenImageIO opens
// it. OpenEXR's C++ library allocates, while opening, what the header claims — each attribute's
// value at its stated size, the chunk-offset table its data window and tiles imply — before any
// size can be checked against dgtex's budgets. So attribute sizes are checked against the file's
// and the attributes that size that table (dataWindow, tiles, compression) are read here first,
// every length bounds-checked; a file whose claims are unreasonable is refused. Pixels are still
// decoded by OpenEXR only.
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
